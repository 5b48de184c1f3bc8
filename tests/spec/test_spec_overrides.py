"""Overrides with Python values: flapocp.spec.apply_value, override_problem, load_problem(mapping)."""

from __future__ import annotations

import pytest
import yaml

from flapocp.spec import (
    Bound, Bounded, Objective, Problem, ProblemError, apply_override, apply_value, load_problem,
    override_problem,
)

FLAGSHIP = "bird_scale_flexible_max_efficiency"


@pytest.fixture(scope="module")
def flagship() -> Problem:
    p = load_problem(FLAGSHIP)
    assert p.kinematics.frequency == Bounded(2.0, 8.0, 4.0)  # what the expectations below assume
    assert dict(p.constraints) == {"mean_lift": Bound(min=0.8), "net_thrust": Bound(min=0.0),
                                   "peak_tip_deflection": Bound(max=0.05)}
    return p


@pytest.mark.parametrize("values, check", [
    ({"aero.airspeed": 7.0}, lambda q: q.aero.airspeed == 7.0),
    ({"kinematics.frequency": 5}, lambda q: q.kinematics.frequency == 5.0
     and "kinematics.frequency" not in q.free_variables()),
    ({"kinematics.frequency.max": 8}, lambda q: q.kinematics.frequency == Bounded(2.0, 8.0, 4.0)),
    ({"kinematics.frequency.max": 3}, lambda q: q.kinematics.frequency == Bounded(2.0, 3.0, 3.0)),
    ({"kinematics.frequency.guess": 4.2}, lambda q: q.kinematics.frequency == Bounded(2.0, 8.0, 4.2)),
    ({"kinematics.frequency": {"min": 2, "max": 8, "guess": 4}},
     lambda q: q.kinematics.frequency == Bounded(2.0, 8.0, 4.0)),
    ({"kinematics.frequency": Bounded(1, 2, 1.5)}, lambda q: q.kinematics.frequency == Bounded(1.0, 2.0, 1.5)),
    ({"constraints.mean_lift": {"min": 0.9}}, lambda q: dict(q.constraints)["mean_lift"] == Bound(min=0.9)),
    ({"constraints.mean_lift.min": 0.9}, lambda q: dict(q.constraints)["mean_lift"] == Bound(min=0.9)),
    ({"constraints.mean_lift.equal": 1}, lambda q: dict(q.constraints)["mean_lift"] == Bound(equal=1.0)),
    ({"constraints.net_thrust": None},
     lambda q: dict(q.constraints) == {"mean_lift": Bound(min=0.8), "peak_tip_deflection": Bound(max=0.05)}),
    ({"constraints.spectral_radius": Bound(max=0.98)},
     lambda q: dict(q.constraints)["spectral_radius"] == Bound(max=0.98)),
    ({"aero.model": "theodorsen"}, lambda q: q.aero.model == "theodorsen"),
    ({"objective.maximize": "net_thrust"}, lambda q: q.objective == Objective("net_thrust", "maximize")),
    ({"objective": None}, lambda q: q.objective is None),
    ({"solver.ipopt.tol": 1e-6}, lambda q: q.solver.ipopt["tol"] == 1e-6),
    ({"name": "renamed", "description": "a: b"}, lambda q: (q.name, q.description) == ("renamed", "a: b")),
])
def test_override_problem(flagship: Problem, values: dict, check) -> None:
    q = override_problem(flagship, values)
    assert check(q)
    assert (q.source, q.display_source) == (flagship.source, flagship.display_source)
    # nothing else changed
    changed = {k.split(".")[0] for k in values}
    for key in ("wing", "structure", "aero", "kinematics", "objective", "constraints", "solver", "name"):
        if key not in changed:
            assert getattr(q, key) == getattr(flagship, key), key


def test_override_problem_keeps_the_original(flagship: Problem) -> None:
    before = flagship.to_dict()
    override_problem(flagship, {"kinematics.frequency.max": 3, "constraints.net_thrust": None})
    assert flagship.to_dict() == before


@pytest.mark.parametrize("values, key_path, fragment", [
    ({"aero.airspeed": -1.0}, "aero.airspeed", "must be in (0, 1000], got -1"),
    ({"aero.model": "x"}, "aero.model", "unknown value 'x'"),
    ({"kinematics.frequency": {"min": 3, "max": 1}}, "kinematics.frequency.max", "min (3) > max (1)"),
    ({"kinematics.frequency.min": 20}, "kinematics.frequency.max", "min (20) > max (8)"),
    ({"constraints.spectral_radius": {"min": 0.5}}, "constraints.spectral_radius.min", "only an upper bound"),
    ({"objective.maximize": "spectral_radius"}, "objective.maximize", "unknown value"),
    ({"kinematics.freq": 3}, "kinematics.freq", "override: unknown key"),
    ({"kinematics.phase.top": 1}, "kinematics.phase.top", "override: unknown key"),
    ({"wing.chord.max": 1}, "wing.chord", "override: cannot be a decision variable"),
    ({"aero..airspeed": 1}, "override", "empty key"),
])
def test_override_problem_errors(flagship: Problem, values: dict, key_path: str, fragment: str) -> None:
    with pytest.raises(ProblemError) as info:
        override_problem(flagship, values)
    e = info.value
    assert (e.file, e.key_path) == (f"problems/{FLAGSHIP}.yaml", key_path) and fragment in e.message
    assert "\n" not in str(e)


def test_override_problem_from_python() -> None:
    p = Problem(name="p")
    assert override_problem(p, {"aero.airspeed": 7}).aero.airspeed == 7.0
    assert override_problem(p, {"aero.airspeed": 7}).source == ""
    with pytest.raises(ProblemError, match=r"^<python>: aero.airspeed: must be in"):
        override_problem(p, {"aero.airspeed": -7})


@pytest.mark.parametrize("name", ["bird_scale_max_efficiency", FLAGSHIP, "garrick_heave"])
def test_load_problem_with_a_mapping(name: str) -> None:
    assert load_problem(name, {"aero.airspeed": 7.0}) == load_problem(name, ["aero.airspeed=7.0"])
    assert load_problem(name, {"aero.airspeed": 7.0}).aero.airspeed == 7.0
    mapping = {"kinematics.frequency": {"min": 1, "max": 9, "guess": 3}, "constraints.mean_lift.min": 0.5}
    strings = ["kinematics.frequency={min: 1, max: 9, guess: 3}", "constraints.mean_lift.min=0.5"]
    assert load_problem(name, mapping) == load_problem(name, strings)


ASSIGNMENTS = [
    "kinematics.frequency=5", "kinematics.frequency.max=8", "kinematics.frequency.guess=4.2",
    "kinematics.frequency={min: 2, max: 8, guess: 4}", "constraints.mean_lift={min: 0.9}",
    "constraints.mean_lift.min=0.9", "constraints.net_thrust=null", "aero.model=theodorsen",
    "objective.maximize=net_thrust", "objective=null", "solver.ipopt.tol=1e-6",
    "kinematic.frequency=5", "kinematics.freq=5", "kinematics.phase.max=1", "kinematics.frequency.top=1",
    "kinematics.frequency.max.x=1", "wing.chord.max=1", "aero.model.x=1", "objective.best=efficiency",
    "constraints.lift.min=1", "constraints.mean_lift.above=1", "power_model.x=1", "=5",
    "kinematics..frequency=5",
]


#: The assignments whose --set error names the whole argument ('=5': expected KEY=VALUE).
WHOLE_ARGUMENT_ERRORS = ("=5", "kinematics..frequency=5")


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_apply_value_follows_the_set_rules(assignment: str) -> None:
    data = load_problem(FLAGSHIP).to_dict()
    key, _, text = assignment.partition("=")
    try:
        expected = apply_override(data, assignment, "f.yaml")
    except ProblemError as e:
        with pytest.raises(ProblemError) as info:
            apply_value(data, key, yaml.safe_load(text), "f.yaml")
        if assignment in WHOLE_ARGUMENT_ERRORS:  # --set names the argument it was given; apply_value has none
            assert (info.value.key_path, e.key_path) == ("--set", "--set") and e.message.startswith(f"{assignment!r}: ")
        else:
            assert str(info.value) == str(e)
    else:
        assert apply_value(data, key, yaml.safe_load(text), "f.yaml") == expected
