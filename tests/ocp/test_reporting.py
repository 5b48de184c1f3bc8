"""What a solve reports must be true (issue #14): bounds that set the optimum, failed points."""

import numpy as np
import pytest

import flapocp

NO_REFINE = {"discretization.refinement_check": False}
#: The reported mean lift of a failed point equals the trapezoidal integral of its lift column
#: over the cycle to this (the column is on the Radau grid: the trapezoid rule's error).
INTEGRAL_TOLERANCE = 2e-3


def test_a_variable_on_its_bound_is_listed_with_its_price(named_ocp_optimum) -> None:
    # OCP(load(flagship, NO_REFINE)).solve(), shared (tests/conftest.py)
    solution = named_ocp_optimum("bird_scale_flexible_max_efficiency")
    entry = solution.at_bound["structure.youngs_modulus"]
    assert entry["bound"] == "max" and entry["bound_value"] == 5e8
    assert entry["price"] > 0  # a stiffer wing allowed would be more efficient
    # the price predicts the objective's change when the bound moves (first order)
    moved = flapocp.OCP(flapocp.load("bird_scale_flexible_max_efficiency",
                                     {**NO_REFINE, "structure.youngs_modulus.max": 5.05e8})).solve()
    change = moved.objective["value"] - solution.objective["value"]
    assert change == pytest.approx(entry["price"] * 0.05e8, rel=0.05)
    assert "kinematics.flap_amplitude" not in solution.at_bound
    assert solution.to_json()["at_bound"] == solution.at_bound


def test_an_infeasible_solve_reports_the_orbit_at_its_variables() -> None:
    problem = flapocp.load("bird_scale_max_efficiency", {**NO_REFINE, "constraints.mean_lift.min": 50.0})
    solution = flapocp.OCP(problem).solve()
    assert not solution.success and solution.status == "infeasible"
    assert solution.metrics_verified
    tau = np.array(solution.trajectories["tau"])
    lift = np.array(solution.trajectories["lift"])
    assert solution.metrics["mean_lift"] == pytest.approx(float(np.sum(np.diff(tau) * (lift[1:] + lift[:-1]) / 2)), rel=INTEGRAL_TOLERANCE)
    assert any(line.startswith("mean_lift >= 50 N not met: mean_lift = ") for line in solution.violations)
    assert solution.to_json()["metrics_verified"] is True


def test_a_zero_metric_does_not_raise_a_false_mismatch() -> None:
    # net thrust = 0 exactly at a min-power cruise: the relative check needs a floor in newtons
    solution = flapocp.OCP(flapocp.load("bird_scale_min_power_cruise", NO_REFINE)).solve()
    assert solution.success
    assert abs(solution.metrics["net_thrust"]) < 1e-6
    assert solution.verification["evaluate_mismatch"] < 1e-6
