"""The regression rule holds anywhere and still catches regressions (issue #24, docs/regression.md).

A named problem whose optimum is flat in some directions (the flexible wing with free Fourier
kinematics: coefficients of the third harmonic move by ~1e-3 between equally good optima) must
pass ``flapocp check`` when re-solved with 1 or 2 BLAS threads, another MUMPS ordering or a
guess moved by 1 %, and fail it when the model or a constraint really changes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import flapocp
from flapocp.ocp import strategy
from flapocp.results import Tolerances, compare_solutions, lagrangian_loss, read_solution
from flapocp.spec import load_problem, problem_names
from flapocp.studies.check import at_reference_variables, compare_with_reference, reference_path

REFERENCES = Path(__file__).resolve().parents[2] / "results"
#: the named problem with the flattest optimum (the one that failed on another machine)
FLAT = "bird_scale_flexible_free_max_efficiency"
#: a real change of the model: the profile drag coefficient moved by this fraction
COEFFICIENT_CHANGE = 1e-3
#: a real change of the problem: the lift bound moved by this fraction
BOUND_CHANGE = 1e-4


def _solve_in_subprocess(name: str, overrides: list[str], env: dict[str, str]) -> dict:
    args = [sys.executable, "-m", "flapocp", "solve", name, "--workers", "1", "--json",
            "--set", "discretization.refinement_check=false"]
    for override in overrides:
        args += ["--set", override]
    result = subprocess.run(args, env={**os.environ, **env}, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    return json.loads(result.stdout)


def _guess_moved(problem: flapocp.Problem, factor: float) -> list[str]:
    """``--set PATH.guess=...`` moving every free variable's guess by ``factor`` (inside its range)."""
    overrides = []
    for path, variable in problem.free_variables().items():
        guess = variable.guess * factor if variable.guess else variable.min + (factor - 1) * (variable.max - variable.min)
        overrides.append(f"{path}.guess={min(max(guess, variable.min), variable.max)!r}")
    return overrides


def test_every_reference_belongs_to_the_current_problem_file() -> None:
    stale = [name for name, _ in problem_names() if reference_path(REFERENCES, name).exists()
             and read_solution(reference_path(REFERENCES, name))["meta"]["spec_sha256"] != load_problem(name).sha256()]
    assert not stale, f"references made from another version of the problem file: {stale}"


def test_the_lagrangian_loss_takes_out_the_constraints_first_order_effect() -> None:
    new = {"objective": {"metric": "efficiency", "value": 0.8},
           "metrics": {"efficiency": 0.8, "mean_lift": 0.8},
           "constraint_prices": {"mean_lift.min": {"metric": "mean_lift", "price": -0.05, "active": True}}}
    # the reference's variables lift 0.01 N more and so lose the efficiency that lift costs
    along_the_constraint = {"metrics": {"efficiency": 0.8 - 0.05 * 0.01, "mean_lift": 0.81}}
    assert lagrangian_loss(new, along_the_constraint) == pytest.approx(0.0, abs=1e-15)
    worse = {"metrics": {"efficiency": 0.8 - 8e-6, "mean_lift": 0.8}}
    assert lagrangian_loss(new, worse) == pytest.approx(1e-5)
    better = {"metrics": {"efficiency": 0.8 + 8e-6, "mean_lift": 0.8}}
    assert lagrangian_loss(new, better) == pytest.approx(1e-5)


@pytest.fixture(scope="module")
def flat_reference() -> dict:
    return read_solution(reference_path(REFERENCES, FLAT))


@pytest.fixture(scope="module")
def flat_problem() -> flapocp.Problem:
    return load_problem(FLAT)


@pytest.mark.slow
# one BLAS thread is the default: test_check.py's reference test re-solves every problem so
@pytest.mark.parametrize("variant", ["2 BLAS threads", "AMD ordering", "guess moved by 1 %"])
def test_a_flat_optimum_passes_on_any_machine(variant: str, flat_problem: flapocp.Problem, flat_reference: dict) -> None:
    env = {"OPENBLAS_NUM_THREADS": "2" if variant == "2 BLAS threads" else "1"}
    overrides = {"AMD ordering": ["solver.ipopt.mumps_pivot_order=0"],
                 "guess moved by 1 %": _guess_moved(flat_problem, 1.01)}.get(variant, [])
    document = _solve_in_subprocess(FLAT, overrides, env)
    at_reference = at_reference_variables(flat_problem, flat_reference)
    comparison = compare_solutions(flat_reference, document, at_reference=at_reference)
    assert comparison.passed, comparison.failures
    # ... while the old rule (every variable to 1e-4) is what failed on another machine
    assert lagrangian_loss(document, at_reference) <= Tolerances().variable_loss_rtol


@pytest.mark.slow
@pytest.mark.parametrize("change", ["model coefficient", "constraint bound"])
def test_a_real_change_fails(change: str, flat_problem: flapocp.Problem, flat_reference: dict) -> None:
    if change == "model coefficient":
        override = {"aero.cd0": flat_problem.aero.cd0 * (1 + COEFFICIENT_CHANGE)}
    else:
        override = {"constraints.mean_lift.min": dict(flat_problem.constraints)["mean_lift"].min * (1 + BOUND_CHANGE)}
    changed = flapocp.load(FLAT, overrides=override)
    solution = strategy.solve(changed, workers=1, refine=False)
    assert solution.status == "optimal"
    comparison = compare_with_reference(changed, solution, flat_reference)
    assert not comparison.passed
    expected = "at the reference's variables" if change == "model coefficient" else "metrics.mean_lift"
    assert any(expected in failure for failure in comparison.failures), comparison.failures
