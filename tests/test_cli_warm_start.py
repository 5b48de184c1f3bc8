"""Issue 17 (b): a --warm-start that does not fit the problem is exit 2 with one line saying why
(it was silently ignored when its size differed); one that fits starts IPOPT at its optimum,
also when the problem's guesses moved (the NLP is built with the warm start's scales)."""

import json
from pathlib import Path

import pytest

from flapocp.cli import main
from cli_runner import run_main

FAST = ["--set", "discretization.refinement_check=false", "--workers", "1"]



@pytest.fixture(scope="module")
def rigid_solution(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("warm") / "a"
    assert main(["solve", "bird_scale_max_efficiency", "--out", str(out), *FAST]) == 0
    return out / "solution.json"


@pytest.fixture(scope="module")
def unsteady_solution(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A wing with states (Theodorsen's lag states): its v holds the orbit on the grid."""
    out = tmp_path_factory.mktemp("warm") / "u"
    assert main(["solve", "bird_scale_max_efficiency_unsteady", "--out", str(out), *FAST]) == 0
    return out / "solution.json"


def test_a_warm_start_on_another_grid_is_exit_2(unsteady_solution: Path, capsys: pytest.CaptureFixture) -> None:
    code, stdout, err = run_main(["solve", "bird_scale_max_efficiency_unsteady", "--set", "discretization.intervals=20",
                                  "--warm-start", str(unsteady_solution), *FAST], capsys)
    assert code == 2 and stdout == ""
    (line,) = err.splitlines()
    assert "it was solved on 40 intervals of degree 3, this problem has 20 of degree 3" in line
    code, _, err = run_main(["solve", "bird_scale_max_efficiency", "--warm-start", str(unsteady_solution), *FAST], capsys)
    assert code == 2 and "states" in err and len(err.splitlines()) == 1  # the quasi-steady wing has none


@pytest.mark.parametrize("args, why", [
    (["bird_scale_max_efficiency", "--set", "kinematics.phase=4.7"], "its decision variables ("),
    (["bird_scale_flexible_max_efficiency"], "its decision variables ("),
    (["bird_scale_max_efficiency", "--starts", "2"], "a warm start is one start: not with multi-start"),
])
def test_a_warm_start_that_does_not_fit_is_one_line_and_exit_2(
        rigid_solution: Path, tmp_path: Path, capsys: pytest.CaptureFixture, args: list[str], why: str) -> None:
    out = tmp_path / "b"
    code, stdout, err = run_main(["solve", *args, "--warm-start", str(rigid_solution), "--out", str(out), *FAST], capsys)
    assert code == 2 and stdout == "" and not out.exists()
    (line,) = err.splitlines()  # no start line either: nothing was solved
    assert line.startswith(f"error: {rigid_solution}: --warm-start: ") and why in line


def test_an_older_solution_json_is_checked_by_its_length(unsteady_solution: Path, tmp_path: Path,
                                                         capsys: pytest.CaptureFixture) -> None:
    document = json.loads(unsteady_solution.read_text())
    del document["warm_start"]["layout"]  # written before the warm start recorded its layout
    old = tmp_path / "old.json"
    old.write_text(json.dumps(document))
    code, _, err = run_main(["solve", "bird_scale_max_efficiency_unsteady", "--set", "discretization.intervals=20",
                             "--warm-start", str(old), *FAST], capsys)
    assert code == 2 and "its v has " in err and len(err.splitlines()) == 1


def test_a_warm_start_replays_its_optimum_even_with_other_guesses(rigid_solution: Path,
                                                                  capsys: pytest.CaptureFixture) -> None:
    reference = json.loads(rigid_solution.read_text())
    for moved in ([], ["--set", "kinematics.frequency.guess=6", "--set", "kinematics.pitch_amplitude.guess=0.4"]):
        code, stdout, _ = run_main(["solve", "bird_scale_max_efficiency", *moved, "--warm-start", str(rigid_solution),
                                    "--json", *FAST], capsys)
        doc = json.loads(stdout)
        assert code == 0 and doc["solver"]["iterations"] == 0, moved
        assert doc["objective"]["value"] == pytest.approx(reference["objective"]["value"], rel=1e-10)


@pytest.mark.slow
def test_a_flexible_warm_start_replays_with_moved_guesses(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """The flexible wing's NLP is scaled by the orbit at the guess: with other guesses the old
    code took the warm start's numbers in other units (22 iterations); now 0."""
    # the scaling by the orbit at the guess is the same on any grid: both solves on 20 intervals
    grid = ["--set", "discretization.intervals=20"]
    out = tmp_path / "a"
    assert main(["solve", "bird_scale_flexible_max_efficiency", "--out", str(out), *grid, *FAST]) == 0
    capsys.readouterr()
    code, stdout, _ = run_main(["solve", "bird_scale_flexible_max_efficiency", "--set", "structure.youngs_modulus.guess=3e8",
                                "--set", "kinematics.frequency.guess=3.4", "--warm-start", str(out / "solution.json"),
                                "--json", *grid, *FAST], capsys)
    assert code == 0 and json.loads(stdout)["solver"]["iterations"] <= 2
