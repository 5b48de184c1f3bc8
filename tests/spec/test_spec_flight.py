"""The flight block and trimmed level flight (constraints: {trim: true}) in problem files and in Python."""

from __future__ import annotations

from dataclasses import replace

import pytest
import yaml

from spec_helpers import python_message

from flapocp.spec import (
    Bound, Flight, Problem, ProblemError, Structure, apply_override, load_problem, override_problem,
    parse_problem,
)

FLAGSHIP = "bird_scale_flexible_max_efficiency"
TRIM_ALLOWED = "a flight block {mass, gravity, body_drag_area}"


def problem(**data: object) -> dict:
    """A minimal problem mapping with the given top-level keys."""
    return {"name": "p", **data}


def error(data: dict) -> ProblemError:
    """The ProblemError of parsing ``data`` as ``p.yaml``."""
    with pytest.raises(ProblemError) as info:
        parse_problem(data, "p.yaml")
    assert "\n" not in str(info.value)
    return info.value




# ------------------------------------------------------------------ flight: parsing and defaults

def test_flight_defaults() -> None:
    p = parse_problem(problem(flight={"mass": 0.3}), "p.yaml")
    assert p.flight == Flight(mass=0.3) == Flight(0.3, 9.81, 0.0)
    assert (p.flight.gravity, p.flight.body_drag_area) == (9.81, 0.0)
    assert type(parse_problem(problem(flight={"mass": 1}), "p.yaml").flight.mass) is float
    assert p.trim is False


def test_flight_absent_is_none() -> None:
    assert Problem(name="p").flight is None
    assert parse_problem(problem(), "p.yaml").flight is None
    assert parse_problem(problem(flight=None), "p.yaml") == Problem(name="p")
    assert "flight" not in Problem(name="p").to_dict()


def test_flight_values_and_round_trip() -> None:
    data = problem(flight={"body_drag_area": "2e-3", "mass": 0.35, "gravity": 9.8})
    p = parse_problem(data, "p.yaml")
    assert p.flight == Flight(mass=0.35, gravity=9.8, body_drag_area=0.002)
    d = p.to_dict()
    assert d["flight"] == {"mass": 0.35, "gravity": 9.8, "body_drag_area": 0.002}
    q = parse_problem(yaml.safe_load(yaml.safe_dump(d)), "again.yaml")
    assert q == p and q.sha256() == p.sha256() and q.to_dict() == d
    assert p.sha256() != Problem(name="p").sha256()
    assert p.value("flight.mass") == 0.35 and p.value("flight.body_drag_area") == 0.002


def test_flight_helpers() -> None:
    f = Flight(mass=2.0, gravity=10.0, body_drag_area=0.01)
    assert f.weight == 20.0
    assert f.body_drag(1.2, 10.0) == pytest.approx(0.5 * 1.2 * 100.0 * 0.01)


def test_flight_leaves_need_the_block() -> None:
    p = Problem(name="p")
    with pytest.raises(KeyError):
        p.value("flight.mass")
    with pytest.raises(KeyError):
        p.with_values({"flight.mass": 1.0})
    q = Problem(name="q", flight=Flight(mass=1.0)).with_values({"flight.mass": 2.0, "flight.gravity": 9.0})
    assert q.flight == Flight(mass=2.0, gravity=9.0)
    with pytest.raises(ProblemError, match=r"^<python>: flight.mass: must be in \(0, 1e4\], got -1"):
        q.with_values({"flight.mass": -1.0})


@pytest.mark.parametrize("flight, key_path, message, allowed", [
    ({}, "flight.mass", "required key missing in a flight block", "(0, 1e4]"),
    ({"gravity": 9.8}, "flight.mass", "required key missing in a flight block", "(0, 1e4]"),
    ({"mass": 0}, "flight.mass", "must be in (0, 1e4], got 0", "(0, 1e4]"),
    ({"mass": 2e4}, "flight.mass", "must be in (0, 1e4], got 20000", "(0, 1e4]"),
    ({"mass": True}, "flight.mass", "must be a number, got boolean True", "a number in (0, 1e4]"),
    ({"mass": float("nan")}, "flight.mass", "must be finite", "a number in (0, 1e4]"),
    ({"mass": 1, "gravity": 0}, "flight.gravity", "must be in (0, 100], got 0", "(0, 100]"),
    ({"mass": 1, "gravity": 101}, "flight.gravity", "must be in (0, 100], got 101", "(0, 100]"),
    ({"mass": 1, "body_drag_area": -0.1}, "flight.body_drag_area", "must be in [0, 100], got -0.1", "[0, 100]"),
    ({"mass": 1, "body_drag_area": 101}, "flight.body_drag_area", "must be in [0, 100], got 101", "[0, 100]"),
    ({"mass": 1, "span": 1}, "flight.span", "unknown key", "mass, gravity, body_drag_area, model, pitch_inertia, wing_root, tail"),
    (3, "flight", "must be a mapping, got int 3", "mass, gravity, body_drag_area, model, pitch_inertia, wing_root, tail"),
])
def test_flight_errors(flight: object, key_path: str, message: str, allowed: str) -> None:
    e = error(problem(flight=flight))
    assert (e.file, e.key_path, e.message, e.allowed) == ("p.yaml", key_path, message, allowed)


def test_flight_is_never_a_decision_variable() -> None:
    e = error(problem(flight={"mass": {"min": 1, "max": 2}}))
    assert (e.key_path, e.message) == ("flight.mass", "cannot be a decision variable")
    assert "flight.mass" not in e.allowed and "flight.pitch_inertia" in e.allowed  # only free flight's keys


@pytest.mark.parametrize("kwargs, flight", [
    ({"mass": -1.0}, {"mass": -1}),
    ({"mass": 1.0, "gravity": 0.0}, {"mass": 1, "gravity": 0}),
    ({"mass": 1.0, "body_drag_area": "wide"}, {"mass": 1, "body_drag_area": "wide"}),
])
def test_python_flight_errors_equal_the_yaml_ones(kwargs: dict, flight: dict) -> None:
    built = python_message(lambda: Flight(**kwargs))
    assert built.startswith("<python>: flight.")
    assert built == python_message(lambda: parse_problem(problem(flight=flight), "<python>"))


def test_python_flight_construction() -> None:
    with pytest.raises(TypeError):
        Flight()  # type: ignore[call-arg]  # mass is required, like Problem.name
    assert python_message(lambda: Problem(name="p", flight={"mass": 1.0})) == (  # type: ignore[arg-type]
        "<python>: flight: must be a Flight or None, got mapping {'mass': 1.0} (allowed: a flapocp.spec.Flight, or None)")
    with pytest.raises(ProblemError, match=r"^<python>: flight.mass: must be in"):
        replace(Flight(mass=1.0), mass=0.0)


def test_flight_overrides() -> None:
    data = {"name": "p"}
    out = apply_override(data, "flight.mass=0.4", "p.yaml")
    assert out == {"name": "p", "flight": {"mass": 0.4}}
    assert parse_problem(out, "p.yaml").flight == Flight(mass=0.4)
    assert parse_problem(apply_override(out, "flight=null", "p.yaml"), "p.yaml").flight is None
    p = Problem(name="p", flight=Flight(mass=1.0))
    assert override_problem(p, {"flight.body_drag_area": 0.01}).flight == Flight(mass=1.0, body_drag_area=0.01)
    assert override_problem(p, {"flight": None}).flight is None
    for key, key_path, fragment in [("flight.span", "flight.span", "override: unknown key"),
                                    ("flight.mass.max", "flight.mass", "override: cannot be a decision variable")]:
        with pytest.raises(ProblemError) as info:
            override_problem(p, {key: 1})
        assert (info.value.key_path, info.value.message) == (key_path, fragment)
    with pytest.raises(ProblemError, match=r"^<python>: flight.mass: required key missing"):
        override_problem(Problem(name="p"), {"flight.gravity": 9.8})


# ------------------------------------------------------------------ trim

def trimmed(**data: object) -> dict:
    """A problem with a flight block and ``constraints: {trim: true}`` plus ``data``'s constraints."""
    return problem(flight={"mass": 0.7, "body_drag_area": 0.001}, constraints={"trim": True, **data})


def test_trim_parses() -> None:
    p = parse_problem(trimmed(mean_power={"max": 5}), "p.yaml")
    assert p.trim is True and p.constraints == (("mean_power", Bound(max=5.0)),)
    d = p.to_dict()
    assert d["constraints"] == {"trim": True, "mean_power": {"max": 5.0}}
    q = parse_problem(yaml.safe_load(yaml.safe_dump(d)), "again.yaml")
    assert q == p and q.sha256() == p.sha256() and q.to_dict() == d
    assert replace(p, trim=False).sha256() != p.sha256()


def test_trim_false_is_absent() -> None:
    with_false = parse_problem(problem(flight={"mass": 1}, constraints={"trim": False}), "p.yaml")
    absent = parse_problem(problem(flight={"mass": 1}), "p.yaml")
    assert with_false == absent and with_false.trim is False
    assert with_false.to_dict()["constraints"] == {} and with_false.sha256() == absent.sha256()
    assert Problem(name="p").trim is False


def test_trim_in_python() -> None:
    p = Problem(name="p", flight=Flight(mass=0.7, body_drag_area=0.001), trim=True,
                constraints=(("mean_power", Bound(max=5.0)),))
    assert p == parse_problem(trimmed(mean_power={"max": 5}), "p.yaml")
    assert python_message(lambda: Problem(name="p", constraints={"trim": True})) == (  # type: ignore[dict-item]
        "<python>: constraints.trim: is Problem.trim in Python, not a (metric, Bound) pair "
        "(allowed: Problem(..., trim=True))")


def test_trim_needs_a_flight_block() -> None:
    e = error(problem(constraints={"trim": True}))
    assert str(e) == ("p.yaml: constraints.trim: trimmed level flight needs the flight block (the mass sets "
                      f"the lift, the body drag area the thrust) (allowed: {TRIM_ALLOWED})")
    assert python_message(lambda: Problem(name="p", trim=True)) == str(e).replace("p.yaml", "<python>", 1)
    p = Problem(name="p", flight=Flight(mass=1.0), trim=True)
    with pytest.raises(ProblemError, match="^<python>: constraints.trim: trimmed level flight needs"):
        replace(p, flight=None)


@pytest.mark.parametrize("metric, bound", [("mean_lift", {"min": 0.8}), ("net_thrust", {"min": 0.0}),
                                           ("net_thrust", {"equal": 0.1}), ("mean_lift", {"max": 3})])
def test_trim_conflicts_with_the_metrics_it_sets(metric: str, bound: dict) -> None:
    e = error(trimmed(**{metric: bound}))
    assert e.key_path == f"constraints.{metric}"
    assert e.message == "conflicts with constraints.trim (trim sets mean_lift and net_thrust)"
    assert e.allowed == f"constraints.trim or constraints.{metric}, not both"
    built = python_message(lambda: Problem(name="p", flight=Flight(mass=0.7, body_drag_area=0.001), trim=True,
                                           constraints=((metric, Bound(**bound)),)))
    assert built == str(e).replace("p.yaml", "<python>", 1)


@pytest.mark.parametrize("value, shown", [("yes", "string 'yes'"), (1, "int 1"), (None, "null"),
                                          ({"min": 1}, "mapping {'min': 1}")])
def test_trim_must_be_a_boolean(value: object, shown: str) -> None:
    e = error(problem(flight={"mass": 1}, constraints={"trim": value}))
    assert str(e) == f"p.yaml: constraints.trim: must be true or false, got {shown} (allowed: true, false)"
    built = python_message(lambda: Problem(name="p", flight=Flight(mass=1.0), trim=value))  # type: ignore[arg-type]
    assert built == str(e).replace("p.yaml", "<python>", 1)


def test_trim_with_set_and_override_problem() -> None:
    base = load_problem(FLAGSHIP)
    assert not base.trim and base.flight is None
    strings = ["flight={mass: 0.7, body_drag_area: 0.001}", "constraints.trim=true",
               "constraints.mean_lift=null", "constraints.net_thrust=null"]
    mapping = {"flight": {"mass": 0.7, "body_drag_area": 0.001}, "constraints.trim": True,
               "constraints.mean_lift": None, "constraints.net_thrust": None}
    p = load_problem(FLAGSHIP, strings)
    assert p == load_problem(FLAGSHIP, mapping) == override_problem(base, mapping) == override_problem(base, strings)
    assert p.trim and p.flight == Flight(mass=0.7, body_drag_area=0.001)
    assert [metric for metric, _ in p.constraints] == ["peak_tip_deflection"]  # the flagship's own bound stays
    assert p.to_dict()["constraints"] == {"trim": True, "peak_tip_deflection": {"max": 0.05}}
    assert parse_problem(p.to_dict(), "again.yaml") == p
    assert not override_problem(p, {"constraints.trim": None}).trim
    assert not override_problem(p, {"constraints.trim": False}).trim
    assert override_problem(p, {"constraints.trim": None}).to_dict()["constraints"] == {"peak_tip_deflection": {"max": 0.05}}
    assert override_problem(p, {"constraints": None}).trim is False


def test_trim_set_errors() -> None:
    with pytest.raises(ProblemError) as info:  # the flagship constrains mean_lift and net_thrust
        load_problem(FLAGSHIP, ["flight.mass=0.7", "constraints.trim=true"])
    assert str(info.value).startswith(
        f"problems/{FLAGSHIP}.yaml: constraints.mean_lift: conflicts with constraints.trim")
    with pytest.raises(ProblemError) as info:
        load_problem(FLAGSHIP, ["constraints.trim=true", "constraints.mean_lift=null", "constraints.net_thrust=null"])
    assert info.value.key_path == "constraints.trim" and info.value.allowed == TRIM_ALLOWED
    with pytest.raises(ProblemError) as info:
        load_problem(FLAGSHIP, ["constraints.trim.min=1"])
    assert (info.value.key_path, info.value.message) == (
        "constraints.trim.min", "--set: constraints.trim is a single value, it has no sub-keys")
    with pytest.raises(ProblemError) as info:
        load_problem(FLAGSHIP, ["constraints.trim=maybe"])
    assert (info.value.key_path, info.value.message) == (
        "constraints.trim", "must be true or false, got string 'maybe'")
    with pytest.raises(ProblemError) as info:
        load_problem(FLAGSHIP, ["constraints.trimmed=true"])
    assert info.value.key_path == "constraints.trimmed" and info.value.allowed.endswith(", trim")


def test_trim_works_with_a_flexible_wing_and_decision_variables() -> None:
    p = load_problem(FLAGSHIP, {"flight.mass": 0.7, "constraints.trim": True, "constraints.mean_lift": None,
                                "constraints.net_thrust": None, "aero.airspeed": {"min": 5, "max": 10}})
    assert p.trim and p.structure == load_problem(FLAGSHIP).structure and isinstance(p.structure, Structure)
    assert "aero.airspeed" in p.free_variables() and "flight.mass" not in p.free_variables()
