"""Bad input to the studies' Python entry points (``sweep.sweep``, ``pareto.front``): the CLI's
one-line ProblemError before any point is evaluated or solved (user review: a misspelt sweep key
gave rows of ``error: ... unknown key``, string objectives an AttributeError after the anchors)."""

from __future__ import annotations

import numpy as np
import pytest

from flapocp.spec import Objective, ProblemError, load_problem
from flapocp.studies import pareto, sweep

EFFICIENCY, THRUST = Objective("efficiency", "maximize"), Objective("net_thrust", "maximize")


@pytest.fixture
def nothing_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        pytest.fail("a point or an anchor ran before the arguments were checked")

    monkeypatch.setattr(sweep, "run_chunks", refuse)
    monkeypatch.setattr(pareto, "_anchors", refuse)


@pytest.mark.parametrize("key, values, words", [
    ("aero.airsped", [5.0], ("aero.airsped", "unknown key", "did you mean 'airspeed'")),
    ("aero.airspeed", [5.0, -1.0], ("aero.airspeed", "must be in (0, 1000], got -1")),
    ("aero.airspeed", [5.0, "fast"], ("aero.airspeed", "must be a number")),
    ("aero.model", ["theodorsn"], ("aero.model", "theodorsen")),
    ("aero.airspeed", "5", ("aero.airspeed", "non-empty list, got '5'")),
    ("aero.airspeed", [], ("aero.airspeed", "non-empty list, got []")),
])
def test_a_bad_sweep_key_or_value_raises_before_any_point(nothing_runs: None, key: str, values: object,
                                                           words: tuple[str, ...]) -> None:
    with pytest.raises(ProblemError) as error:
        sweep.sweep(load_problem("bird_scale_max_efficiency"), key, values, workers=1)  # type: ignore[arg-type]
    message = str(error.value)
    assert "\n" not in message and message.startswith("problems/bird_scale_max_efficiency.yaml: ")
    assert all(word in message for word in words), message


@pytest.mark.parametrize("workers", [0, 1.5, "2", True])
def test_sweep_workers_must_be_a_positive_integer(nothing_runs: None, workers: object) -> None:
    with pytest.raises(ProblemError, match=r"^--workers: .* \(allowed: an integer >= 1\)$"):
        sweep.sweep(load_problem("bird_scale_max_efficiency"), "aero.airspeed", [5.0], workers=workers)  # type: ignore[arg-type]


def test_a_sweep_takes_a_numpy_array() -> None:
    # the values as numpy gives them (np.linspace): an array is a list of values, not refused
    rows = sweep.sweep(load_problem("bird_scale_rigid"), "kinematics.frequency", np.array([3.0]), workers=1)
    assert [(row["value"], row["success"]) for row in rows] == [(3.0, True)]


@pytest.mark.parametrize("first, second, points, workers, words", [
    ("efficiency", THRUST, 4, 1, ("--objectives: 'efficiency': must be an Objective",)),
    (EFFICIENCY, "max:net_thrust", 4, 1, ("--objectives: 'max:net_thrust'",)),
    (EFFICIENCY, Objective("efficiency", "minimize"), 4, 1, ("efficiency,efficiency", "must differ")),
    (EFFICIENCY, THRUST, 1, 1, ("--points: 1: must be >= 2", "an integer >= 2")),
    (EFFICIENCY, THRUST, 2.5, 1, ("--points: 2.5: must be an integer, not float",)),
    (EFFICIENCY, THRUST, True, 1, ("--points: True: must be an integer, not bool",)),
    (EFFICIENCY, THRUST, 4, 0, ("--workers: 0: must be >= 1",)),
])
def test_bad_front_arguments_raise_before_the_anchors(nothing_runs: None, first: object, second: object,
                                                      points: object, workers: object, words: tuple[str, ...]) -> None:
    with pytest.raises(ProblemError) as error:
        pareto.front(load_problem("bird_scale_max_efficiency"), first, second, points, workers)  # type: ignore[arg-type]
    assert all(word in str(error.value) for word in words), str(error.value)
