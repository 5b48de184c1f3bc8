"""The command line as a user runs it: exit codes, one-line errors, JSON on stdout (docs/cli.md)."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SOLUTION_KEYS = {"problem", "status", "success", "objective", "variables", "metrics", "stability", "verification", "solver", "meta"}
METRIC_KEYS = {"mean_lift", "mean_thrust", "mean_drag", "net_thrust", "mean_power", "efficiency", "strouhal"}


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "flapocp", *args], capture_output=True, text=True, cwd=cwd, timeout=600
    )


def test_list_names_every_problem_file() -> None:
    result = run("list")
    assert result.returncode == 0
    names = {line.split()[0] for line in result.stdout.splitlines()}
    assert {"rigid_seed_p2", "bird_scale_rigid", "bird_scale_flexible"} <= names


def test_evaluate_json_has_design_keys() -> None:
    result = run("evaluate", "bird_scale_rigid", "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)  # exactly one JSON document, nothing else on stdout
    assert SOLUTION_KEYS - {"objective", "variables"} <= set(doc)
    assert "objective" not in doc and "variables" not in doc
    assert METRIC_KEYS <= set(doc["metrics"])
    assert {"return_status", "iterations", "wall_time_s"} <= set(doc["solver"])
    assert {"flapocp_version", "casadi_version", "spec_sha256"} <= set(doc["meta"])
    assert "periodicity_defect" in doc["verification"]


def test_modes_json_has_design_keys() -> None:
    result = run("modes", "bird_scale_flexible", "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert {"bending_hz", "torsion_hz", "coupled_hz", "section"} <= set(doc)
    assert set(doc["section"]) == {
        "bending_stiffness", "torsional_stiffness", "mass_per_length", "polar_inertia_per_length", "mass_axis_offset",
    }


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        (["wing.spann=1"], "wing.spann"),  # unknown key
        (["aero.airspeed=fast"], "aero.airspeed"),  # wrong type
        (["wing.semi_span=-0.5"], "wing.semi_span"),  # negative span
        (["kinematics.frequency={min: 5, max: 2, guess: 3}"], "kinematics.frequency"),  # min > max
        (["structure.model=floppy"], "structure.model"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(overrides: list[str], key: str) -> None:
    args = ["evaluate", "bird_scale_rigid"]
    for item in overrides:
        args += ["--set", item]
    result = run(*args)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ")
    assert key in lines[0] and "Traceback" not in result.stderr
    assert result.stdout == ""


@pytest.mark.parametrize(
    "args, key",
    [
        (["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "1,-1,2"], "kinematics.frequency"),
        (["solve", "rigid_seed_max_thrust", "--workers", "0"], "--workers"),
        (["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,net_thrust", "--points", "1", "--json"], "--points"),
        (["check", "bird_scale_rigid", "--json"], "--json"),
    ],
)
def test_bad_command_line_is_exit_2_before_any_work(tmp_path: Path, args: list[str], key: str) -> None:
    """An interior sweep value, --workers 0, --points 1 and --json where there is none (check) are bad input."""
    result = run(*args, "--out", str(tmp_path / "out"))
    assert result.returncode == 2 and key in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()


def test_solution_table_prints_failed_checks(capsys: pytest.CaptureFixture) -> None:
    """A failed 2N check is NaN in the solution (None in JSON); the table prints it as nan."""
    from flapocp.cli import _print_solution

    doc = json.loads(run("evaluate", "bird_scale_rigid", "--json").stdout)
    doc["verification"]["refinement_change"] = None
    _print_solution(doc)
    assert re.search(r"refinement_change\s+nan", capsys.readouterr().out)


def test_bad_problem_file_is_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nwing: [1, 2\n")
    result = run("evaluate", str(bad))
    assert result.returncode == 2
    assert result.stderr.startswith(f"error: {bad}") and len(result.stderr.strip().splitlines()) == 1


def test_readme_quick_start_commands_are_the_ones_ci_runs() -> None:
    readme = (REPO / "README.md").read_text()
    commands = re.findall(r"^python3 -m venv .*$", readme, flags=re.MULTILINE)
    assert len(commands) == 2
    assert commands[0].endswith("flapocp solve bird_scale_flexible_max_efficiency_3d")
    assert commands[1].endswith("pip install '.[test]' && pytest")
    assert "\npytest\n" in (REPO / ".ci" / "run").read_text()


@pytest.mark.slow
def test_readme_flagship_command_solves(tmp_path: Path) -> None:
    readme = (REPO / "README.md").read_text()
    command = re.findall(r"^python3 -m venv .*$", readme, flags=re.MULTILINE)[0].split(" && ")[-1].split()
    executable = shutil.which(command[0])
    argv = [executable, *command[1:]] if executable else [sys.executable, "-m", "flapocp", *command[1:]]
    result = subprocess.run(argv + ["--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "optimal" in result.stdout
    doc = json.loads((tmp_path / "solution.json").read_text())
    assert SOLUTION_KEYS <= set(doc) and doc["success"]
    assert (tmp_path / "cycle.png").stat().st_size > 10_000
    header = (tmp_path / "trajectories.csv").read_text().splitlines()[0].split(",")
    assert {"tau [-]", "flap_angle [rad]", "pitch_angle_root [rad]", "power [W]", "lift [N]", "thrust [N]",
            "tip_deflection [m]", "root_stress [Pa]", "stall_margin [rad]"} <= set(header)
