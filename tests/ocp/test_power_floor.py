"""ocp.metric_rows.add_power_floor_row: an unsteady efficiency NLP keeps the mean power above a
fraction of the guess's, a row that is inactive at the optimum (docs/theory.md)."""

import pytest

from flapocp.api import evaluate
from flapocp.model.dynamics import build_model
from flapocp.ocp.metric_rows import POWER_FLOOR_FRACTION
from flapocp.ocp.nlp import build_nlp
from flapocp.spec import load_problem

FLOOR_LABEL = f"mean_power >= {POWER_FLOOR_FRACTION:g} of the guess's (efficiency needs positive power)"
#: the unsteady named optimum's power, in units of the floor: far from it
INACTIVE_MARGIN = 10.0


def _labels(name: str, **overrides: object) -> list[str]:
    problem = load_problem(name, {"discretization.intervals": 6, **overrides})
    return list(build_nlp(problem, build_model(problem)).constraint_labels)


def test_an_unsteady_efficiency_problem_has_the_floor() -> None:
    assert _labels("bird_scale_max_efficiency_unsteady")[-1] == FLOOR_LABEL


@pytest.mark.parametrize("name, overrides", [
    ("bird_scale_flexible_max_efficiency", {}),                                   # quasi-steady
    ("bird_scale_max_efficiency_unsteady", {"constraints.mean_power": {"min": 0.5}}),  # its own bound
    ("pigeon_flexible_cruise_min_power", {"aero.model": "theodorsen"}),           # another objective
])
def test_no_floor_elsewhere(name: str, overrides: dict) -> None:
    assert FLOOR_LABEL not in _labels(name, **overrides)


def test_the_floor_is_inactive_at_the_unsteady_optimum(named_optimum) -> None:  # noqa: ANN001
    solution = named_optimum("bird_scale_max_efficiency_unsteady")
    guess = load_problem("bird_scale_max_efficiency_unsteady")
    assert solution.success
    assert not any("mean_power" in label for label in solution.constraint_prices)
    guess_power = evaluate(guess).metrics["mean_power"]
    assert solution.metrics["mean_power"] >= INACTIVE_MARGIN * POWER_FLOOR_FRACTION * guess_power
