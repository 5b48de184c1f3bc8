"""Regression on solver outputs: every named problem re-solved against results/ (issue #7)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

import flapocp.studies.check as check_module
from flapocp.results import Tolerances, compare_solutions
from flapocp.spec import load_problem
from flapocp.studies.check import check, reference_path

REFERENCES = Path(__file__).resolve().parents[2] / "results"


def _referenced_problems() -> list[str]:
    return sorted(path.parent.name for path in REFERENCES.glob("*/solution.json"))


def test_every_named_problem_has_a_reference() -> None:
    from flapocp.spec import problem_names

    names = {name for name, _ in problem_names()}
    missing = sorted(name for name in names if not reference_path(REFERENCES, name).exists())
    # problems still being validated may lack a reference; the verified core may not
    core = {"rigid_seed_p2", "bird_scale_rigid", "bird_scale_flexible", "bird_scale_max_efficiency",
            "bird_scale_flexible_max_efficiency", "rigid_seed_max_thrust", "bird_scale_min_power_cruise"}
    assert not core & set(missing)


@pytest.mark.slow
@pytest.mark.parametrize("name", _referenced_problems())
def test_named_problem_matches_reference(name: str, named_optimum, monkeypatch: pytest.MonkeyPatch) -> None:
    # check re-solves with run_problem, strategy.solve without the 2N check: the session's shared
    # optimum (tests/conftest.py) is that very solve (test_run_problem_is_the_shared_solve), so
    # check compares it instead of solving each problem once more
    real_run_problem = check_module.run_problem
    monkeypatch.setattr(check_module, "run_problem",
                        lambda n: named_optimum(n) if load_problem(n).objective is not None else real_run_problem(n))
    (row,) = check([name], REFERENCES)
    assert row.comparison is not None
    assert row.passed, row.comparison.failures


def test_run_problem_is_the_shared_solve(named_optimum) -> None:
    """run_problem of a problem with an objective is flapocp.solve with the 2N check off: the same
    optimum, to the last digit, as the session's shared solve the reference test compares."""
    name = "bird_scale_max_efficiency"
    solution, shared = check_module.run_problem(name), named_optimum(name)
    assert "refinement_change" not in solution.verification and "refinement_change" not in shared.verification
    assert solution.meta["spec_sha256"] == load_problem(name).sha256()
    assert solution.status == shared.status == "optimal"
    assert solution.objective == shared.objective and solution.variables == shared.variables
    assert solution.metrics == shared.metrics and solution.stability == shared.stability


def test_comparison_flags_a_changed_metric() -> None:
    reference = json.loads(reference_path(REFERENCES, "bird_scale_max_efficiency").read_text())
    changed = json.loads(json.dumps(reference))
    changed["metrics"]["mean_power"] *= 1 + 10 * Tolerances().metric_rtol
    result = compare_solutions(reference, changed)
    assert not result.passed and result.worst_key == "metrics.mean_power"
    assert compare_solutions(reference, reference).passed


def test_check_cli_exit_1_on_mismatch(tmp_path: Path) -> None:
    reference = json.loads(reference_path(REFERENCES, "rigid_seed_p2").read_text())
    reference["metrics"]["mean_lift"] *= 1.01
    (tmp_path / "rigid_seed_p2").mkdir()
    (tmp_path / "rigid_seed_p2" / "solution.json").write_text(json.dumps(reference))
    result = subprocess.run(
        [sys.executable, "-m", "flapocp", "check", "rigid_seed_p2", "--references", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 1
    assert "FAIL" in result.stdout and "metrics.mean_lift" in result.stdout


def test_check_finds_the_references_from_any_folder(tmp_path: Path) -> None:
    """The default references are results/ beside the named problems, not ./results: run
    elsewhere, the old default found none and every row failed with 'no reference'."""
    command = [sys.executable, "-m", "flapocp", "check", "bird_scale_rigid"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    if result.returncode == 2:
        # the flapocp a fresh process imports is an installed wheel (as CI installs it), which
        # ships no references: the default is refused with one line, and --references finds
        # them from any folder
        assert result.stderr.startswith("error: --references: (default): no results/"), result.stderr
        result = subprocess.run([*command, "--references", str(REFERENCES)], capture_output=True, text=True,
                                timeout=300, cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "pass" in result.stdout and "no reference" not in result.stdout


def test_a_references_folder_that_is_not_there_is_exit_2(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, "-m", "flapocp", "check", "bird_scale_rigid", "--references",
                             str(tmp_path / "nowhere")], capture_output=True, text=True, timeout=300)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr == f"error: {tmp_path / 'nowhere'}: --references: no such folder (allowed: a folder of NAME/solution.json references)\n"


@pytest.mark.parametrize("in_checkout", [True, False])
def test_no_default_references_suggests_the_folder_s_results(in_checkout: bool, tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch,
                                                             capsys: pytest.CaptureFixture) -> None:
    # an installed (non-editable) package has no results/ beside its problems; run from a checkout,
    # the one line names the checkout's results/ as the way out
    from cli_runner import run_main

    monkeypatch.setattr(check_module, "default_references", lambda: None)
    monkeypatch.chdir(Path(__file__).resolve().parents[2] if in_checkout else tmp_path)
    code, _, err = run_main(["check", "bird_scale_rigid"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert ("(allowed: --references results (this folder's), or --references PATH/TO/results" in err) == in_checkout
