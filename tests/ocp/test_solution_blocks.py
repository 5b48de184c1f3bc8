"""The solve's constraint blocks (flapocp/ocp/solution_blocks.py): which metric bounds are active."""

from __future__ import annotations

from flapocp import OCP
from flapocp.spec import load_problem

#: IPOPT meets a row to about its tolerance in the row's scale: a force bound of 0 N lands within this.
ZERO_BOUND_MET_N = 1e-6


def test_a_binding_bound_of_zero_is_active() -> None:
    # minimum power at mean_lift >= 0.8 N and net_thrust >= 0: both bind (the wing would rather
    # not thrust); net_thrust ends ~ -1e-8 N, which a tolerance relative to the bound 0 missed
    solution = OCP(load_problem("bird_scale_max_efficiency", {"objective": {"minimize": "mean_power"},
                                                              "discretization.refinement_check": False})).solve()
    assert solution.success
    prices = solution.constraint_prices
    assert abs(solution.metrics["net_thrust"]) < ZERO_BOUND_MET_N
    assert prices["net_thrust.min"]["active"] and prices["net_thrust.min"]["price"] > 0
    assert prices["mean_lift.min"]["active"]


def test_a_slack_bound_of_zero_is_not_active() -> None:
    # maximum efficiency: net_thrust ~ 1.4 N, far above its bound 0, its price ~ 0
    solution = OCP(load_problem("bird_scale_max_efficiency", {"discretization.refinement_check": False})).solve()
    assert solution.success and solution.metrics["net_thrust"] > 0.1
    assert not solution.constraint_prices["net_thrust.min"]["active"]
