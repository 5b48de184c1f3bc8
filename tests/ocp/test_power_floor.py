"""ocp.metric_rows.add_power_floor_row: an unsteady efficiency NLP keeps the mean power above a
fraction of its reference, a row that is inactive at the optimum (docs/theory.md); where it binds,
the solve is repeated without it (ocp.ipopt.without_active_floor)."""

import dataclasses

import pytest

import flapocp
import flapocp.ocp.ipopt as ipopt
import flapocp.ocp.metric_rows as metric_rows
from flapocp.api import evaluate
from flapocp.model.dynamics import build_model
from flapocp.ocp.metric_rows import POWER_FLOOR_FRACTION, POWER_FLOOR_LABEL
from flapocp.ocp.nlp import build_nlp
from flapocp.ocp.orbit import metric_scale
from flapocp.spec import load_problem

NAME = "bird_scale_max_efficiency_unsteady"
#: the unsteady named optimum's power, in units of the floor: far from it (measured 9.6)
INACTIVE_MARGIN = 5.0
#: a floor above the unsteady optimum's power (0.96 of its reference): it binds there
BINDING_FRACTION = 1.5
#: the released re-solve finds the optimum without the floor (relative objective)
SAME_OPTIMUM = 1e-7


def _labels(name: str, **overrides: object) -> list[str]:
    problem = load_problem(name, {"discretization.intervals": 6, **overrides})
    return list(build_nlp(problem, build_model(problem)).constraint_labels)


def test_an_unsteady_efficiency_problem_has_the_floor() -> None:
    assert _labels(NAME)[-1] == POWER_FLOOR_LABEL
    # an upper bound on the power is no lower bound: the floor stays
    assert POWER_FLOOR_LABEL in _labels(NAME, **{"constraints.mean_power": {"max": 50.0}})


@pytest.mark.parametrize("name, overrides", [
    ("bird_scale_flexible_max_efficiency", {}),                      # quasi-steady
    (NAME, {"constraints.mean_power": {"min": 0.5}}),                # its own lower bound
    ("pigeon_flexible_cruise_min_power", {"aero.model": "theodorsen"}),  # another objective
])
def test_no_floor_elsewhere(name: str, overrides: dict) -> None:
    assert POWER_FLOOR_LABEL not in _labels(name, **overrides)


def test_the_floor_is_part_of_the_built_structure() -> None:
    """An OCP built for a problem with its own power bound is rebuilt for one without (and the
    other way round): the floor row is in the graph."""
    bounded = flapocp.load(NAME, {"discretization.intervals": 6, "constraints.mean_power": {"min": 0.5}})
    ocp = flapocp.OCP(bounded)
    assert not ocp.reusable_for(flapocp.load(NAME, {"discretization.intervals": 6}))
    assert ocp.reusable_for(flapocp.load(NAME, {"discretization.intervals": 6, "constraints.mean_power": {"min": 1.0}}))


def test_the_floor_is_inactive_at_the_unsteady_optimum(named_optimum) -> None:  # noqa: ANN001
    solution = named_optimum(NAME)
    guess = load_problem(NAME)
    assert solution.success
    reference = metric_scale(evaluate(guess).metrics, guess)["mean_power"]
    assert solution.metrics["mean_power"] >= INACTIVE_MARGIN * POWER_FLOOR_FRACTION * reference
    assert "power_floor" not in solution.solver


def test_a_binding_floor_is_released(monkeypatch: pytest.MonkeyPatch, named_optimum) -> None:  # noqa: ANN001
    _binding_floor(monkeypatch)
    problem = load_problem(NAME)
    solution = flapocp.OCP(problem).solve()
    free = named_optimum(NAME)
    reference = _power_reference(problem)
    assert solution.success and solution.solver["power_floor"] == "released"
    # the answer lies below the floor: the problem's optimum, not the floor's
    assert solution.metrics["mean_power"] < BINDING_FRACTION * reference
    assert abs(solution.objective["value"] - free.objective["value"]) <= SAME_OPTIMUM * abs(free.objective["value"])


def _binding_floor(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(metric_rows, "POWER_FLOOR_FRACTION", BINDING_FRACTION)


def _power_reference(problem) -> float:  # noqa: ANN001
    return metric_scale(evaluate(problem).metrics, problem)["mean_power"]


def test_a_floor_put_back_by_the_spectral_rounds_is_released(monkeypatch: pytest.MonkeyPatch) -> None:
    """The rows' rounds build their NLP with the floor again: it may not decide their optimum
    either (found by review: eta 0.5457 on the floor against 0.6898 without it)."""
    _binding_floor(monkeypatch)
    problem = load_problem(NAME, {"constraints.spectral_radius": {"max": 0.3}})
    solution = flapocp.OCP(problem).solve()
    assert solution.success and solution.solver["power_floor"] == "released"
    assert solution.metrics["mean_power"] < BINDING_FRACTION * _power_reference(problem)
    assert solution.stability["spectral_radius_check"] <= 0.3


def test_a_failed_release_keeps_the_optimum_on_the_floor(monkeypatch: pytest.MonkeyPatch) -> None:
    _binding_floor(monkeypatch)
    real = ipopt.run_ipopt  # only the release calls it through the module (the solve has its own name)
    monkeypatch.setattr(ipopt, "run_ipopt", lambda *args, **kwargs: dataclasses.replace(
        real(*args, **kwargs), success=False, status="max_iter", return_status="Maximum_Iterations_Exceeded"))
    problem = load_problem(NAME)
    solution = flapocp.OCP(problem).solve()
    assert solution.success and solution.solver["power_floor"].startswith("binding: the re-solve without it ended max_iter")
    assert any(line.startswith("power floor binding") for line in solution.violations)
    assert solution.metrics["mean_power"] == pytest.approx(BINDING_FRACTION * _power_reference(problem), rel=1e-4)


def test_a_released_optimum_is_not_released_again(monkeypatch: pytest.MonkeyPatch) -> None:
    """With an inactive spectral-radius bound the rounds return the released optimum as it is:
    it is not re-solved a second time."""
    _binding_floor(monkeypatch)
    real, releases = ipopt.run_ipopt, []  # only the release calls it through the module
    monkeypatch.setattr(ipopt, "run_ipopt", lambda *args, **kwargs: releases.append(1) or real(*args, **kwargs))
    solution = flapocp.OCP(load_problem(NAME, {"constraints.spectral_radius": {"max": 0.99}})).solve()
    assert solution.success and solution.solver["power_floor"] == "released" and len(releases) == 1
