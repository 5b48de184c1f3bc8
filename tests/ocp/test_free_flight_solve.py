"""``flapocp solve`` of a free-flying bird (flight.model: longitudinal, issue #28 deliverable 3).

The named problems ``pigeon_free_flight_min_cost`` (level cruise at 10 m/s, minimum cost of
transport) and ``pigeon_free_flight_stable_min_cost`` (the same with ``spectral_radius <= 0.999``):
the level-cruise optimum meets its exact periodic trim and is unstable; with the bound, the bound
binds (the radius at r, the bound row's multiplier nonzero) and stability costs transport; a
refreshed spectral round that fails is discarded, not reported.
"""

from __future__ import annotations

import dataclasses

import pytest

import flapocp
import flapocp.ocp.spectral_rounds as spectral_rounds
from flapocp import OCP
from flapocp.ocp import strategy
from flapocp.spec import load_problem

LEVEL = "pigeon_free_flight_min_cost"
STABLE = "pigeon_free_flight_stable_min_cost"
#: Level cruise is an equality of the NLP: IPOPT's constraint tolerance (tol 1e-8) on the scaled
#: rows leaves climb rate and speed this close to their targets (measured: 0 to round-off).
CLIMB_ATOL = 1e-6  # m/s
SPEED_RTOL = 1e-6
#: The named problems' body pitch range must stay below the issue's 0.3 rad (measured 0.003-0.005).
PITCH_RANGE_MAX = 0.3  # rad
#: The bound row's multiplier counts as nonzero above this (IPOPT's scaled row; measured ~1).
PRICE_FLOOR = 1e-6


def _solve(name: str, overrides: dict | None = None) -> flapocp.Solution:
    return strategy.solve(load_problem(name, overrides or {}), workers=1, refine=False)


def test_level_cruise_at_ten_metres_per_second() -> None:
    solution = _solve(LEVEL)
    assert solution.status == "optimal" and solution.success
    assert abs(solution.metrics["climb_rate"]) <= CLIMB_ATOL
    assert solution.metrics["flight_speed"] == pytest.approx(10.0, rel=SPEED_RTOL)
    assert solution.metrics["body_pitch_range"] < PITCH_RANGE_MAX
    # cost of transport of both wings at the flight speed (metrics.md §2.9)
    mass, gravity = 0.40, 9.81
    assert solution.metrics["cost_of_transport"] == pytest.approx(
        2 * solution.metrics["mean_power"] / (mass * gravity * solution.metrics["flight_speed"]), rel=1e-9)
    # a flying bird's wings balance the body's and tail's drag: no drag-producing-wing warning
    assert solution.metrics["net_thrust"] < 0
    assert not any("drag-producing" in line for line in solution.warnings)
    # the most economical flight is not a stable one (the tail on its lower bound)
    assert solution.stability["spectral_radius"] > 1.0
    assert "flight.tail.area" in solution.at_bound


@pytest.mark.slow
def test_the_stability_bound_binds_and_costs_transport() -> None:
    problem = load_problem(STABLE)
    limit = dict(problem.constraints)["spectral_radius"].max
    ocp = OCP(problem)
    found = ocp.optimize(problem)
    assert found.nlp.stability_rows is not None, "the optimum without the rows breaks the bound"
    assert abs(float(found.outcome.lam_g[-1])) > PRICE_FLOOR  # the bound row's price
    stable = ocp.verify(found)
    assert stable.success and stable.status == "optimal"
    radius = stable.stability["spectral_radius"]
    assert limit * (1 - spectral_rounds.REFRESH_RTOL) <= radius <= limit * (1 + spectral_rounds.STABILITY_CHECK_RTOL)
    assert stable.stability["spectral_radius_check"] <= limit * (1 + spectral_rounds.STABILITY_CHECK_RTOL)
    assert abs(stable.metrics["climb_rate"]) <= CLIMB_ATOL
    assert stable.metrics["body_pitch_range"] < PITCH_RANGE_MAX
    free = _solve(STABLE, {"constraints.spectral_radius": None})
    assert free.success and free.stability["spectral_radius"] > 1.0
    # the price of stability: more transport cost, bought with a larger tail
    assert stable.objective["value"] > free.objective["value"]
    assert stable.variables["flight.tail.area"] > free.variables["flight.tail.area"]


@pytest.mark.slow
def test_a_failed_refresh_keeps_the_last_round(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []
    original = spectral_rounds.run_ipopt

    def first_round_only(nlp, v0, p_value, *args, **kwargs):
        outcome = original(nlp, v0, p_value, *args, **kwargs)
        calls.append(outcome)
        if len(calls) > 1:  # every refreshed round fails
            return dataclasses.replace(outcome, success=False, status="max_iter")
        return outcome

    monkeypatch.setattr(spectral_rounds, "run_ipopt", first_round_only)
    problem = load_problem(STABLE)
    solution = OCP(problem).solve_problem(problem)
    assert len(calls) == 2
    assert solution.success
    limit = dict(problem.constraints)["spectral_radius"].max
    # the first round's optimum (measured radius 0.99434 for r = 0.999), not the failed refresh's
    assert solution.stability["spectral_radius_check"] < limit * (1 - spectral_rounds.REFRESH_RTOL)
