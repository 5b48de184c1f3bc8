"""Optimisation (issue #3): optimality checked without IPOPT's word, grid independence,
failure reporting and warm starts."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from flapocp import OCP
from flapocp.ocp.orbit import OrbitEvaluator
from flapocp.spec import load_problem

#: A feasible perturbation may not improve the objective by more than this (relative).
OPTIMALITY_TOLERANCE = 1e-7
#: Relative perturbation of each free variable (fraction of its scale).
PERTURBATION = 1e-3
#: Issue #3: degree 3 vs 5 and Radau vs Legendre optima agree within this (relative).
GRID_TOLERANCE = 1e-4
#: A warm start from the optimum converges within this many iterations.
WARM_START_ITERATIONS = 5


def _restore_lift(evaluator: OrbitEvaluator, values: dict, target: float, knob: str) -> dict | None:
    """Secant on ``knob`` until mean_lift = target; None if it does not converge."""
    x0 = values[knob]
    x1 = x0 + 1e-4
    f0 = evaluator(values)[0]["mean_lift"] - target
    for _ in range(20):
        trial = dict(values, **{knob: x1})
        f1 = evaluator(trial)[0]["mean_lift"] - target
        if abs(f1) < 1e-8 * abs(target):
            return trial
        x0, x1, f0 = x1, x1 - f1 * (x1 - x0) / (f1 - f0), f1
    return None


@pytest.fixture(scope="module")
def rigid_optimum(named_ocp_optimum):
    problem = load_problem("bird_scale_max_efficiency")
    solution = named_ocp_optimum("bird_scale_max_efficiency")  # OCP(problem).solve(), shared (tests/conftest.py)
    assert solution.status == "optimal"
    return problem, solution


def test_rigid_optimum_survives_feasible_perturbations(rigid_optimum) -> None:
    problem, solution = rigid_optimum
    evaluator = OrbitEvaluator(problem)
    best = solution.objective["value"]
    lift_min = dict(problem.constraints)["mean_lift"].min
    free = problem.free_variables()
    base_lift = evaluator(solution.variables)[0]["mean_lift"]
    sensitivity = {}
    for path in free:
        moved = dict(solution.variables, **{path: solution.variables[path] + 1e-5})
        sensitivity[path] = abs(evaluator(moved)[0]["mean_lift"] - base_lift) / 1e-5
    checked = 0
    for path, bounded in free.items():
        for sign in (-1.0, 1.0):
            step = sign * PERTURBATION * max(abs(bounded.min), abs(bounded.max))
            value = solution.variables[path] + step
            if not bounded.min <= value <= bounded.max:
                continue  # leaves the box: not a feasible direction
            values = dict(solution.variables, **{path: value})
            # keep the active lift constraint: re-balance with the variable lift is most sensitive to
            for knob in sorted((k for k in free if k != path), key=lambda k: -sensitivity[k]):
                restored = _restore_lift(evaluator, values, lift_min, knob)
                if restored is not None and free[knob].min <= restored[knob] <= free[knob].max:
                    break
            else:
                continue
            metrics = evaluator(restored)[0]
            assert metrics["net_thrust"] >= -1e-9
            assert metrics["efficiency"] <= best * (1 + OPTIMALITY_TOLERANCE), (path, sign, knob)
            checked += 1
    assert checked >= 5


def test_rigid_optimum_is_grid_independent(rigid_optimum) -> None:
    _, reference = rigid_optimum
    for overrides in (["discretization.degree=5"], ["discretization.scheme=legendre"]):
        other = OCP(load_problem("bird_scale_max_efficiency", overrides)).solve()
        assert other.objective["value"] == pytest.approx(reference.objective["value"], rel=GRID_TOLERANCE)


def test_verification_agrees_with_nlp(rigid_optimum) -> None:
    _, solution = rigid_optimum
    assert solution.verification["evaluate_mismatch"] < 1e-6
    assert solution.metrics["mean_lift"] == pytest.approx(0.8, rel=1e-7)


def test_thrust_optimal_strouhal_of_the_seed_case() -> None:
    solution = OCP(load_problem("rigid_seed_max_thrust")).solve()
    assert solution.status == "optimal"
    sr0 = 2 * np.pi * solution.metrics["strouhal"]
    # the p = 2 thrust maximiser for thetaA = 0.2 (analytic.mean_thrust_exact_p2 argmax: 5.708),
    # between the seed's eq. (14) (5.625) and eq. (13) (5.93)
    assert sr0 == pytest.approx(5.708, rel=2e-3)
    assert 9 / (8 * 0.2) < sr0 < 32 / (27 * 0.2)


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "flapocp", *args], capture_output=True, text=True, timeout=600)


def test_unreachable_lift_is_infeasible_exit_1(tmp_path: Path) -> None:
    result = _cli("solve", "bird_scale_max_efficiency", "--set", "constraints.mean_lift.min=1000", "--out", str(tmp_path))
    assert result.returncode == 1, result.stderr[-1000:]
    doc = json.loads((tmp_path / "solution.json").read_text())
    assert doc["success"] is False
    assert doc["status"] == "infeasible"
    assert any("mean_lift >= 1000 N" in line for line in doc["violations"])


def test_warm_start_converges_in_a_few_iterations(tmp_path: Path) -> None:
    no_refine = ("--set", "discretization.refinement_check=false")  # the 2N check: tests/ocp/test_strategy.py
    first = _cli("solve", "bird_scale_max_efficiency", "--out", str(tmp_path / "a"), "--json", *no_refine)
    assert first.returncode == 0, first.stderr[-1000:]
    second = _cli("solve", "bird_scale_max_efficiency", "--warm-start", str(tmp_path / "a" / "solution.json"), "--json",
                  *no_refine)
    assert second.returncode == 0
    cold, warm = json.loads(first.stdout), json.loads(second.stdout)
    assert warm["solver"]["iterations"] <= WARM_START_ITERATIONS < cold["solver"]["iterations"]
    assert warm["objective"]["value"] == pytest.approx(cold["objective"]["value"], rel=1e-8)


@pytest.mark.slow
def test_flexible_flagship_degree_and_scheme_agree(named_ocp_optimum) -> None:
    results = {}
    for overrides in ([], ["discretization.degree=5"], ["discretization.scheme=legendre"]):
        # the file's own grid: OCP(load_problem(name)).solve(), shared (tests/conftest.py)
        solution = (OCP(load_problem("bird_scale_flexible_max_efficiency", overrides)).solve() if overrides
                    else named_ocp_optimum("bird_scale_flexible_max_efficiency"))
        assert solution.success, overrides
        results[tuple(overrides)] = solution
    values = [s.objective["value"] for s in results.values()]
    assert max(values) - min(values) < GRID_TOLERANCE * abs(values[0])
