"""The free-flight keys of the flight block (flight.model: longitudinal, docs/theory.md §11.1, docs/problem-file.md).

The body model exists, so the gate ``flapocp.spec.problem.LONGITUDINAL_AVAILABLE`` is open; closed
(monkeypatched), a problem refuses ``model: longitudinal`` with one line and the keys are checked
all the same. What the free body does not take yet is refused at its key (exit code 2 from the CLI).
"""

from __future__ import annotations

import copy
import math

import pytest
import yaml

from spec_helpers import parse_error, python_message

from flapocp.spec import (
    FREE_ALLOWED, LONGITUDINAL_METRICS, Bounded, Flight, Problem, ProblemError, Tail, WingRoot, load_problem,
    override_problem, parse_problem,
)
from flapocp.spec import problem as problem_module
from flapocp.spec.reference import LONGITUDINAL_EXAMPLE

NOT_YET = ("p.yaml: flight.model: longitudinal (free flight) is not yet available: the body model of "
           "DESIGN.md §2 is not built (allowed: trim)")
TAIL = {"area": 0.02, "aspect_ratio": 2.0, "x": -0.2, "z": 0.0, "incidence": -0.05, "cd0": 0.01}
FLIGHT_PATHS = tuple(p for p in FREE_ALLOWED if p.startswith("flight."))


def longitudinal(**keys: object) -> dict:
    """A problem whose flight block flies freely, with ``keys`` in it."""
    flight = {"model": "longitudinal", "mass": 0.4, "pitch_inertia": 3e-3, "body_drag_area": 4.4e-4, **keys}
    return {"name": "p", "flight": flight}


@pytest.fixture
def available(monkeypatch: pytest.MonkeyPatch) -> None:
    """Free flight accepted, as it will be once the body model exists."""
    monkeypatch.setattr(problem_module, "LONGITUDINAL_AVAILABLE", True)


# ------------------------------------------------------------------ the gate

def test_longitudinal_is_available() -> None:
    """The body model exists: free flight parses (the gate is open)."""
    assert problem_module.LONGITUDINAL_AVAILABLE
    problem = parse_problem(longitudinal(wing_root={"x": -0.01, "z": 0.03}, tail=TAIL), "p.yaml")
    assert problem.flight.model == "longitudinal" and problem.flight.tail.area == TAIL["area"]


def test_the_gate_closed_refuses_with_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    """With the gate closed (``LONGITUDINAL_AVAILABLE`` False) free flight is refused at its key."""
    monkeypatch.setattr(problem_module, "LONGITUDINAL_AVAILABLE", False)
    e = parse_error(longitudinal(wing_root={"x": -0.01, "z": 0.03}, tail=TAIL))
    assert str(e) == NOT_YET
    flight = Flight(mass=0.4, model="longitudinal", pitch_inertia=3e-3)  # the section itself is valid
    assert python_message(lambda: Problem(name="p", flight=flight)) == NOT_YET.replace("p.yaml", "<python>", 1)
    with pytest.raises(ProblemError, match="not yet available"):
        load_problem("pigeon_cruise_min_power", ["flight.model=longitudinal", "flight.pitch_inertia=3e-3",
                                                  "constraints.trim=null"])


def test_longitudinal_keys_are_checked_before_the_gate(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(problem_module, "LONGITUDINAL_AVAILABLE", False)
    e = parse_error(longitudinal(tail={**TAIL, "area": -1}))
    assert str(e) == "p.yaml: flight.tail.area: must be in (0, 100], got -1 (allowed: (0, 100])"


@pytest.mark.parametrize("sets, message", [
    (["--set", "wing.density=0", "--set", "constraints.trim=true"],
     "constraints.trim: balances cycle means (flight.model: trim); free flight is trimmed by its own orbit "
     "(allowed: constraints {climb_rate: {equal: 0}, flight_speed: {equal: V}})"),
])
def test_cli_refuses_what_free_flight_does_not_take_with_one_line(tmp_path, capsys: pytest.CaptureFixture,
                                                                   sets: list[str], message: str) -> None:
    """What the free body does not take (the trim rows): exit 2, one line (the unsteady strips fly:
    tests/ocp/test_free_flight_unsteady.py)."""
    from cli_runner import run_main
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(longitudinal(tail=TAIL)), encoding="utf-8")
    code, out, err = run_main(["evaluate", str(path), *sets], capsys)
    assert code == 2 and out == ""
    assert err == f"error: {path}: {message}\n"


# ------------------------------------------------------------------ bad values: one line, (allowed: ...)

@pytest.mark.parametrize("keys, key_path, message, allowed", [
    ({"model": "free"}, "flight.model", "unknown value 'free'", "trim, longitudinal"),
    ({"pitch_inertia": -1}, "flight.pitch_inertia", "must be in (0, 1e4], got -1", "(0, 1e4]"),
    ({"pitch_inertia": None}, "flight.pitch_inertia", "required key missing with flight.model: longitudinal",
     "(0, 1e4]"),
    ({"pitch_inertia": {"min": 2e-3, "max": 1e-3}}, "flight.pitch_inertia.max", "min (0.002) > max (0.001)",
     "max >= min (0.002), in (0, 1e4]"),
    ({"wing_root": 3}, "flight.wing_root", "must be a mapping, got int 3", "x, z"),
    ({"wing_root": {"x": 20}}, "flight.wing_root.x", "must be in [-10, 10], got 20", "[-10, 10]"),
    ({"wing_root": {"y": 0}}, "flight.wing_root.y", "unknown key", "x, z"),
    ({"wing_root": {"z": "high"}}, "flight.wing_root.z", "must be a number, got string 'high'", "a number in [-10, 10]"),
    ({"tail": {"aspect_ratio": 2, "x": -0.2}}, "flight.tail.area", "required key missing in flight.tail", "(0, 100]"),
    ({"tail": {**TAIL, "area": 0}}, "flight.tail.area", "must be in (0, 100], got 0", "(0, 100]"),
    ({"tail": {**TAIL, "span": 1}}, "flight.tail.span", "unknown key",
     "area, aspect_ratio, x, z, incidence, cd0, lift_slope"),
    ({"tail": {**TAIL, "incidence": 2}}, "flight.tail.incidence", "must be in [-pi/2, pi/2], got 2", "[-pi/2, pi/2]"),
    ({"tail": {**TAIL, "cd0": -0.1}}, "flight.tail.cd0", "must be in [0, 10], got -0.1", "[0, 10]"),
    ({"tail": {**TAIL, "lift_slope": 0}}, "flight.tail.lift_slope", "must be in (0, 20], got 0", "(0, 20]"),
    ({"tail": {**TAIL, "aspect_ratio": True}}, "flight.tail.aspect_ratio", "must be a number, got boolean True",
     "a number in (0, 100]"),
    ({"tail": {**TAIL, "x": {"min": -0.3, "max": -0.1, "guess": 0}}}, "flight.tail.x.guess",
     "guess (0) is outside [-0.3, -0.1]", "[-0.3, -0.1]"),
    ({"tail": [1]}, "flight.tail", "must be a mapping, got list [1]",
     "area, aspect_ratio, x, z, incidence, cd0, lift_slope"),
])
def test_bad_values(keys: dict, key_path: str, message: str, allowed: str) -> None:
    e = parse_error(longitudinal(**keys))
    assert (e.file, e.key_path, e.message, e.allowed) == ("p.yaml", key_path, message, allowed)
    assert str(e).endswith(f" (allowed: {allowed})")


def test_python_records_check_like_the_file() -> None:
    assert python_message(lambda: Tail(area=0.0, aspect_ratio=2.0, x=-0.2)) == (
        "<python>: flight.tail.area: must be in (0, 100], got 0 (allowed: (0, 100])")
    assert python_message(lambda: WingRoot(x=20.0)) == (
        "<python>: flight.wing_root.x: must be in [-10, 10], got 20 (allowed: [-10, 10])")
    assert python_message(lambda: Flight(mass=0.4, model="longitudinal")) == (
        "<python>: flight.pitch_inertia: required key missing with flight.model: longitudinal (allowed: (0, 1e4])")
    built = Flight(mass=0.4, model="longitudinal", pitch_inertia=3e-3, tail=dict(TAIL))  # a mapping is read too
    assert built.tail == Tail(**TAIL) and built.wing_root == WingRoot(0.0, 0.0)
    assert Tail(area=0.01, aspect_ratio=2.0, x=-0.2).lift_slope is None


# ------------------------------------------------------------------ trim keeps today's behaviour

@pytest.mark.parametrize("key, value", [("pitch_inertia", 3e-3), ("wing_root", {"x": 0.0, "z": 0.0}), ("tail", TAIL)])
def test_free_flight_keys_need_longitudinal(key: str, value: object) -> None:
    e = parse_error({"name": "p", "flight": {"mass": 0.4, key: value}})
    assert str(e) == (f"p.yaml: flight.{key}: is used only by free flight (allowed: flight.model: longitudinal, "
                      f"or no flight.{key})")
    if key != "wing_root":  # at its default a WingRoot is indistinguishable from none in Python
        kwargs = {key: Tail(**TAIL) if key == "tail" else value}
        assert python_message(lambda: Flight(mass=0.4, **kwargs)) == str(e).replace("p.yaml", "<python>", 1)


def test_trim_is_unchanged() -> None:
    p = parse_problem({"name": "p", "flight": {"mass": 0.4, "model": "trim"}}, "p.yaml")
    assert p == parse_problem({"name": "p", "flight": {"mass": 0.4}}, "p.yaml")
    assert p.flight.model == "trim" and "model" not in p.to_dict()["flight"]
    assert list(p.to_dict()["flight"]) == ["mass", "gravity", "body_drag_area"]
    assert not set(p.free_variables()) & set(FLIGHT_PATHS)


@pytest.mark.parametrize("metric", LONGITUDINAL_METRICS)
def test_free_flight_metrics_need_longitudinal(metric: str) -> None:
    for flight in ({}, {"flight": {"mass": 0.4}}):
        e = parse_error({"name": "p", **flight, "constraints": {metric: {"equal": 0.0}}})
        assert str(e) == (f"p.yaml: constraints.{metric}: needs free flight (the body's own motion) "
                          "(allowed: flight.model: longitudinal)")
    e = parse_error({"name": "p", "objective": {"maximize": metric}})
    assert e.key_path == "objective.maximize" and e.message == f"unknown value '{metric}'"


# ------------------------------------------------------------------ once available: a full leaf of the problem

def test_round_trip_and_hash(available: None) -> None:
    data = longitudinal(wing_root={"x": {"min": -0.03, "max": 0.03}, "z": 0.03}, tail=TAIL)
    data["constraints"] = {"climb_rate": {"equal": 0.0}, "flight_speed": {"equal": 10.0}}
    p = parse_problem(data, "p.yaml")
    assert p.flight.wing_root == WingRoot(Bounded(-0.03, 0.03, 0.0), 0.03) and p.flight.tail == Tail(**TAIL)
    d = p.to_dict()
    assert d["flight"]["tail"] == TAIL and "lift_slope" not in d["flight"]["tail"]
    q = parse_problem(yaml.safe_load(yaml.safe_dump(d)), "again.yaml")
    assert q == p and q.sha256() == p.sha256()
    assert parse_problem(longitudinal(), "p.yaml").sha256() != parse_problem(longitudinal(tail=TAIL), "p.yaml").sha256()


def test_every_number_may_be_a_decision_variable(available: None) -> None:
    tail = {k: {"min": v - 0.01, "max": v + 0.01} if k not in ("area", "cd0") else {"min": v, "max": 2 * v}
            for k, v in TAIL.items()} | {"lift_slope": {"min": 2.0, "max": 4.0}}
    data = longitudinal(pitch_inertia={"min": 1e-3, "max": 5e-3}, wing_root={"x": {"min": -0.03, "max": 0.03},
                        "z": {"min": 0.0, "max": 0.05}}, tail=tail)
    p = parse_problem(data, "p.yaml")
    free = p.free_variables()
    assert tuple(free) == FLIGHT_PATHS
    assert free["flight.tail.lift_slope"] == Bounded(2.0, 4.0, 3.0)
    fixed = p.with_values({path: p.value(path) for path in FLIGHT_PATHS})
    assert fixed.free_variables() == {} and fixed.flight.tail.area == pytest.approx(0.03)
    assert fixed.value("flight.wing_root.z") == pytest.approx(0.025)
    with pytest.raises(ProblemError, match=r"^p.yaml: flight.tail.area: must be in \(0, 100\], got -1"):
        p.with_values({"flight.tail.area": -1.0})


def test_leaves_of_absent_records(available: None) -> None:
    p = parse_problem(longitudinal(), "p.yaml")
    assert p.value("flight.pitch_inertia") == 3e-3 and p.value("flight.wing_root.x") == 0.0
    for path in ("flight.tail.area", "flight.tail.nope", "flight.wing_root", "flight.mass.x"):
        with pytest.raises(KeyError):
            p.value(path)
    assert p.with_values({"flight.wing_root.x": -0.02}).flight.wing_root == WingRoot(-0.02, 0.0)
    with pytest.raises(KeyError):
        p.with_values({"flight.tail.area": 0.01})
    with pytest.raises(KeyError):
        parse_problem({"name": "p"}, "p.yaml").value("flight.pitch_inertia")


def test_overrides(available: None) -> None:
    p = parse_problem(longitudinal(), "p.yaml")
    q = override_problem(p, ["flight.tail={area: 0.02, aspect_ratio: 2, x: -0.2}", "flight.tail.incidence=-0.05",
                             "flight.wing_root.x={min: -0.03, max: 0.03}", "flight.wing_root.x.guess=-0.01"])
    assert q.flight.tail == Tail(0.02, 2.0, -0.2, incidence=-0.05)
    assert q.flight.wing_root.x == Bounded(-0.03, 0.03, -0.01)
    assert override_problem(q, {"flight.tail": None}).flight.tail is None
    for key, key_path, message in [
        ("flight.tail.span=1", "flight.tail.span", "--set: unknown key"),
        ("flight.tail.area.mn=1", "flight.tail.area.mn", "--set: unknown key, did you mean 'min'?"),
        ("flight.wing_root.z.max=1", "flight.wing_root.z", "--set: is fixed (a number), not a {min, max, guess} variable"),
    ]:
        with pytest.raises(ProblemError) as info:
            override_problem(q, [key])
        assert (info.value.key_path, info.value.message) == (key_path, message) and info.value.allowed


def test_trim_constraint_is_not_free_flight(available: None) -> None:
    data = longitudinal()
    data["constraints"] = {"trim": True}
    e = parse_error(data)
    assert e.key_path == "constraints.trim" and "trimmed by its own orbit" in e.message
    assert e.allowed == "constraints {climb_rate: {equal: 0}, flight_speed: {equal: V}}"


def test_reference_example_is_valid(available: None) -> None:
    example = yaml.safe_load(LONGITUDINAL_EXAMPLE)
    p = parse_problem({"name": "example_free_flight", **copy.deepcopy(example)}, "example.yaml")
    assert p.flight.model == "longitudinal" and set(p.free_variables()) == {"flight.wing_root.x", "flight.tail.area"}
    assert [m for m, _ in p.constraints] == ["climb_rate", "flight_speed", "spectral_radius"]
    assert math.isclose(p.value("flight.tail.x"), -0.2)


def test_a_free_airspeed_is_refused_under_free_flight() -> None:
    """The bird finds its own speed: a free aero.airspeed would be a variable nothing depends on."""
    with pytest.raises(ProblemError) as caught:
        override_problem(load_problem("pigeon_free_flight"), {"aero.airspeed": {"min": 8.0, "max": 12.0, "guess": 10.0}})
    message = str(caught.value)
    assert message.startswith("problems/pigeon_free_flight.yaml: aero.airspeed: is the guess of the forward speed u")
    assert "constraints.flight_speed" in message
