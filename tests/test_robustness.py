"""Robustness (issue #7): bad input always exits 2 with one line; solver failures exit 1 with
their status written; files are never half-written."""

import json
import os
import re
import signal
import string
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flapocp.files import atomic_write_text, staged_folder
from cli_runner import run_main

#: the end of every bad-input line (docs/cli.md § Exit codes and error messages)
ALLOWED_TAIL = re.compile(r" \(allowed: \S.*\)$")
KEYS = [
    "wing.semi_span", "wing.chord", "wing.thickness", "wing.density", "wing.pitch_axis",
    "structure.model", "structure.bending_modes", "structure.youngs_modulus", "structure.damping_ratio",
    "aero.airspeed", "aero.strips", "aero.model", "aero.stall_angle", "kinematics.frequency",
    "kinematics.frequency.max", "kinematics.type", "discretization.intervals", "objective.maximize",
    "constraints.mean_lift.min", "solver.ipopt.max_iter", "wing", "nonsense.key", "wing.span",
]
VALUES = st.one_of(
    st.sampled_from(["nan", ".nan", "inf", "-inf", "-1", "0", "1e400", "1e-400", "[]", "{}", "{min: 3, max: 1}",
                     "true", "null", "", "'text'", "radau", "1.5", "7", "-0.0", "{min: 1}", "[1, 2]", "1e8"]),
    st.text(alphabet=string.printable, max_size=12),
)



@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(key=st.sampled_from(KEYS), value=VALUES)
def test_fuzzed_set_values_exit_2_with_one_line(key: str, value: str, capsys: pytest.CaptureFixture) -> None:
    # `modes` parses and validates exactly like solve/evaluate, without running IPOPT
    code, out, err = run_main(["modes", "bird_scale_flexible", "--set", f"{key}={value}", "--json"], capsys)
    if code == 0:
        json.loads(out)
        return
    assert code == 2, (key, value, err)
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert ALLOWED_TAIL.search(lines[0]), err  # every bad input says what is allowed
    assert "Traceback" not in err


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.one_of(
    st.text(max_size=200),
    st.builds(lambda k, v: f"name: fuzz\n{k}: {v}\n", st.sampled_from(["wing", "aero", "kinematics", "structure", "objective", "constraints", "solver", "power_model"]), VALUES),
))
def test_fuzzed_problem_files_exit_2_with_one_line(text: str, tmp_path_factory: pytest.TempPathFactory, capsys: pytest.CaptureFixture) -> None:
    path = tmp_path_factory.mktemp("fuzz") / "problem.yaml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_main(["modes", str(path)], capsys)
    if code == 0:
        return
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ")
    assert ALLOWED_TAIL.search(lines[0]), err


def test_empty_and_binary_files_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    for name, content in (("empty.yaml", b""), ("binary.yaml", bytes(range(256))), ("list.yaml", b"- 1\n- 2\n")):
        path = tmp_path / name
        path.write_bytes(content)
        code, _, err = run_main(["evaluate", str(path)], capsys)
        assert code == 2 and len(err.strip().splitlines()) == 1, (name, err)


def _solve_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "flapocp", "solve", *args], capture_output=True, text=True, timeout=600)


def test_max_iter_is_exit_1_with_status_written(tmp_path: Path) -> None:
    result = _solve_cli("bird_scale_max_efficiency", "--set", "solver.ipopt.max_iter=2", "--out", str(tmp_path))
    assert result.returncode == 1
    doc = json.loads((tmp_path / "solution.json").read_text())
    assert doc["status"] == "max_iter" and doc["success"] is False
    assert doc["solver"]["return_status"] == "Maximum_Iterations_Exceeded"


def test_nan_in_evaluation_is_reported(monkeypatch: pytest.MonkeyPatch) -> None:
    import casadi as ca

    from flapocp.model import aero
    from flapocp import OCP
    from flapocp.spec import load_problem

    original = aero.sinusoidal_lift_coefficient

    def poisoned(alpha, coeffs):  # NaN as soon as the angle of attack exceeds 0.3 rad
        return original(alpha, coeffs) + 1e-30 * ca.sqrt(0.3 - alpha)

    monkeypatch.setattr(aero, "sinusoidal_lift_coefficient", poisoned)
    solution = OCP(load_problem("bird_scale_max_efficiency")).solve()
    assert not solution.success
    assert solution.status in ("nan_in_evaluation", "restoration_failed", "infeasible", "error", "step_failed")
    assert solution.solver["return_status"] != "Solve_Succeeded"


def test_killed_run_leaves_no_partial_file(tmp_path: Path) -> None:
    process = subprocess.Popen(
        [sys.executable, "-m", "flapocp", "solve", "bird_scale_flexible_max_efficiency", "--out", str(tmp_path)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    time.sleep(1.5)
    process.send_signal(signal.SIGKILL)
    process.wait()
    for path in tmp_path.glob("*"):
        assert not path.name.startswith("."), f"temporary file left: {path.name}"
        if path.name == "solution.json":
            json.loads(path.read_text())  # complete, if it exists at all


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "solution.json"
    atomic_write_text(target, "old\n")

    def broken_replace(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError):
        atomic_write_text(target, "new\n")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["solution.json"]


def test_staged_files_land_together_or_not_at_all(tmp_path: Path) -> None:
    # a study's CSV and its figure: a failure after the first is written leaves both old files
    (tmp_path / "table.csv").write_text("old\n")
    (tmp_path / "table.png").write_text("old png\n")
    with pytest.raises(RuntimeError):
        with staged_folder(tmp_path, ("table.csv", "table.png")) as stage:
            atomic_write_text(stage / "table.csv", "new\n")
            raise RuntimeError("the figure failed")
    assert (tmp_path / "table.csv").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table.csv", "table.png"]
    with staged_folder(tmp_path, ("table.csv", "table.png")) as stage:
        atomic_write_text(stage / "table.csv", "new\n")
        atomic_write_text(stage / "table.png", "new png\n")
    assert (tmp_path / "table.csv").read_text() == "new\n" and (tmp_path / "table.png").read_text() == "new png\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table.csv", "table.png"]


def test_a_staged_folder_it_made_goes_when_nothing_lands(tmp_path: Path) -> None:
    out = tmp_path / "new"
    with pytest.raises(RuntimeError):
        with staged_folder(out, ("table.csv",)) as stage:
            atomic_write_text(stage / "table.csv", "new\n")
            raise RuntimeError("failed")
    assert not out.exists()
    with staged_folder(out, ("table.csv", "unwritten.png")) as stage:
        atomic_write_text(stage / "table.csv", "new\n")
    assert [p.name for p in out.iterdir()] == ["table.csv"]  # a name never written is not created


def test_a_staged_move_that_cannot_be_done_stops_before_the_first(tmp_path: Path) -> None:
    (tmp_path / "table.png").mkdir()  # a folder where the figure would land
    (tmp_path / "table.csv").write_text("old\n")
    with pytest.raises(IsADirectoryError):
        with staged_folder(tmp_path, ("table.csv", "table.png")) as stage:
            atomic_write_text(stage / "table.csv", "new\n")
            atomic_write_text(stage / "table.png", "new png\n")
    assert (tmp_path / "table.csv").read_text() == "old\n" and (tmp_path / "table.png").is_dir()
    with pytest.raises(ValueError, match="plain file names"):
        with staged_folder(tmp_path, ("sub/table.csv",)):
            pass
