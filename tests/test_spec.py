"""Tests of flapocp.spec: problem files → validated dataclasses, --set overrides."""

from __future__ import annotations

import copy
import math
import pickle
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flapocp import spec
from flapocp.spec import (
    FREE_ALLOWED, METRICS, OBJECTIVE_METRICS, Bound, Bounded, Objective, Problem, SpecError, apply_override,
    load_problem, parse_problem,
)

EXAMPLE = """\
name: flexible_max_efficiency
description: one line a user reads in `flapocp list`
wing:        {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.4, thickness: 0.006, density: 300}
structure:   {model: flexible, bending_modes: 4, torsion_modes: 2,
              youngs_modulus: {min: 1.0e7, max: 5.0e8, guess: 1.0e8}, poisson_ratio: 0.3,
              damping_ratio: 0.02}
aero:        {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
              lift_slope: 6.2832, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics:  {type: harmonic, frequency: {min: 1, max: 10, guess: 4},
              flap_amplitude: {min: 0.1, max: 0.8, guess: 0.5}, pitch_mean: 0.1,
              pitch_amplitude: {min: 0, max: 0.6, guess: 0.2}, phase: 1.5708}
power_model: net
objective:   {maximize: efficiency}
constraints: {mean_lift: {min: 0.5}, net_thrust: {min: 0.0}, spectral_radius: {max: 0.99}}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver:      {ipopt: {tol: 1.0e-8, max_iter: 500}}
"""


@pytest.fixture
def example(tmp_path: Path) -> Path:
    path = tmp_path / "example.yaml"
    path.write_text(EXAMPLE)
    return path


def base() -> dict:
    return yaml.safe_load(EXAMPLE)


def expected_str(e: SpecError) -> str:
    tail = f" (allowed: {e.allowed})" if e.allowed else ""
    return f"{e.file}: {e.key_path}: {e.message}{tail}"


# ------------------------------------------------------------------ valid files

def test_example_parses(example: Path) -> None:
    p = load_problem(str(example))
    assert p.name == "flexible_max_efficiency"
    assert p.description == "one line a user reads in `flapocp list`"
    assert p.source == str(example)
    assert (p.wing.semi_span, p.wing.chord, p.wing.pitch_axis) == (0.5, 0.12, 0.25)
    assert (p.wing.mass_axis, p.wing.thickness, p.wing.density) == (0.4, 0.006, 300.0)
    assert p.structure.model == "flexible"
    assert p.structure.youngs_modulus == Bounded(1.0e7, 5.0e8, 1.0e8)  # "1.0e7" is a YAML 1.1 string
    assert isinstance(p.structure.bending_modes, int)
    assert p.aero.lift_slope == 6.2832 and p.aero.strips == 10 and p.aero.cm_ac == 0.0
    assert p.kinematics.frequency == Bounded(1.0, 10.0, 4.0)
    assert p.kinematics.pitch_mean == 0.1 and p.kinematics.phase == 1.5708
    assert p.power_model == "net"
    assert p.objective == Objective(metric="efficiency", sense="maximize")
    assert p.constraints == (("mean_lift", Bound(min=0.5)), ("net_thrust", Bound(min=0.0)),
                             ("spectral_radius", Bound(max=0.99)))
    assert (p.discretization.intervals, p.discretization.degree, p.discretization.scheme) == (40, 3, "radau")
    assert dict(p.solver.ipopt) == {"tol": 1e-8, "max_iter": 500}
    assert isinstance(p.solver.ipopt["max_iter"], int)
    with pytest.raises(TypeError):
        p.solver.ipopt["tol"] = 1.0  # type: ignore[index]
    hash(p)
    assert pickle.loads(pickle.dumps(p)) == p


def test_defaults() -> None:
    p = parse_problem({"name": "minimal"}, "mem")
    assert p == Problem(name="minimal")
    assert p.description == "" and p.objective is None and p.constraints == ()
    assert p.wing.semi_span == 0.5 and p.wing.chord == 0.12 and p.wing.thickness == 0.008
    assert p.wing.density == 100.0 and p.wing.mass_axis == 0.5
    assert p.structure.model == "rigid" and p.structure.youngs_modulus == 1.0e8
    assert p.structure.bending_modes == 4 and p.structure.torsion_modes == 2
    assert p.aero.model == "quasi_steady" and p.aero.lift_slope == pytest.approx(2 * math.pi)
    assert p.aero.lag_states == 2 and p.aero.stall_angle == 0.7
    assert p.kinematics.type == "harmonic" and p.kinematics.phase == pytest.approx(math.pi / 2)
    assert p.kinematics.frequency == 4.0 and p.kinematics.flap_amplitude == 0.5
    assert p.power_model == "net"
    assert p.discretization.intervals == 40 and p.discretization.scheme == "radau"
    assert dict(p.solver.ipopt) == {} and p.solver.starts == 1
    assert p.free_variables() == {}
    # null sections mean "absent"
    assert parse_problem({"name": "minimal", "wing": None, "objective": None, "constraints": None}, "m") == p


def test_lenient_numbers() -> None:
    p = parse_problem({"name": "n", "structure": {"youngs_modulus": "1e8", "bending_modes": 3.0},
                       "aero": {"strips": "12"}, "solver": {"ipopt": {"tol": "1e-6", "mu_strategy": "adaptive"}}}, "n")
    assert p.structure.youngs_modulus == 1e8 and p.structure.bending_modes == 3
    assert isinstance(p.structure.bending_modes, int) and p.aero.strips == 12
    assert p.solver.ipopt == {"tol": 1e-6, "mu_strategy": "adaptive"}


def test_free_variables_order_and_value(example: Path) -> None:
    p = load_problem(str(example))
    free = p.free_variables()
    assert list(free) == ["structure.youngs_modulus", "kinematics.frequency",
                          "kinematics.flap_amplitude", "kinematics.pitch_amplitude"]
    assert free["kinematics.pitch_amplitude"] == Bounded(0.0, 0.6, 0.2)
    assert set(free) <= set(FREE_ALLOWED)
    assert p.value("kinematics.frequency") == 4.0
    assert p.value("kinematics.pitch_mean") == 0.1
    assert p.value("aero.strips") == 10.0
    for bad in ("aero.model", "kinematics.nope", "nope", "kinematics"):
        with pytest.raises(KeyError):
            p.value(bad)


def test_all_free() -> None:
    # every scalar the model uses on a flexible flapping wing (heave_amplitude is the heave case's;
    # the flight block's are free flight's, tests/spec/test_spec_free_flight.py)
    used = [path for path in SCALAR_FREE if path != "kinematics.heave_amplitude" and not path.startswith("flight.")]
    data = {"name": "all", "structure": {"model": "flexible"}}
    for path in used:
        section, key = path.split(".")
        lo = -0.1 if key in ("pitch_mean", "phase", "cm_ac") else 0.1
        hi = 0.12 if key == "thickness" else 0.2  # at most the default chord
        data.setdefault(section, {})[key] = {"min": lo if key != "thickness" else 0.01, "max": hi}
    p = parse_problem(data, "all")
    free = p.free_variables()
    order = ["wing", "structure", "aero", "kinematics"]
    assert sorted(free, key=lambda k: order.index(k.split(".")[0])) == list(free)
    assert set(free) == set(used)
    assert free["aero.cd0"].guess == pytest.approx(0.15)  # midpoint default


@pytest.mark.parametrize("data,key_path", [
    ({"structure": {"model": "rigid", "youngs_modulus": {"min": 1e7, "max": 5e8}}}, "structure.youngs_modulus"),
    ({"kinematics": {"type": "heave", "flap_amplitude": {"min": 0.1, "max": 0.5}}}, "kinematics.flap_amplitude"),
    ({"kinematics": {"type": "harmonic", "heave_amplitude": {"min": 0.0, "max": 0.1}}}, "kinematics.heave_amplitude"),
])
def test_a_decision_variable_the_model_ignores_is_an_error(data: dict, key_path: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_problem({"name": "x", **data}, "x.yaml")
    assert str(info.value).startswith(f"x.yaml: {key_path}: is a decision variable the model ignores")


def test_with_values(example: Path) -> None:
    p = load_problem(str(example))
    q = p.with_values({"kinematics.frequency": 5.5, "structure.youngs_modulus": 2e8})
    assert q.kinematics.frequency == 5.5 and q.structure.youngs_modulus == 2e8
    assert list(q.free_variables()) == ["kinematics.flap_amplitude", "kinematics.pitch_amplitude"]
    assert p.kinematics.frequency == Bounded(1.0, 10.0, 4.0)  # original untouched
    assert q.source == p.source
    # a rounding error below a closed bound is snapped onto it
    assert p.with_values({"kinematics.pitch_amplitude": -1e-10}).kinematics.pitch_amplitude == 0.0
    assert p.with_values({"aero.strips": 20.0}).aero.strips == 20
    with pytest.raises(KeyError):
        p.with_values({"kinematics.freq": 1.0})
    with pytest.raises(KeyError):
        p.with_values({"aero.model": 1.0})
    with pytest.raises(SpecError, match="kinematics.frequency: must be in"):
        p.with_values({"kinematics.frequency": -3.0})


def test_round_trip_and_sha(example: Path, tmp_path: Path) -> None:
    p = load_problem(str(example))
    d = p.to_dict()
    assert d["structure"]["youngs_modulus"] == {"min": 1e7, "max": 5e8, "guess": 1e8}
    assert d["objective"] == {"maximize": "efficiency"}
    assert d["constraints"]["spectral_radius"] == {"max": 0.99}
    assert "source" not in d
    q = parse_problem(d, "elsewhere")
    assert q == p and q.sha256() == p.sha256() and q.source == "elsewhere"
    # through YAML text too
    other = tmp_path / "dumped.yaml"
    other.write_text(yaml.safe_dump(d))
    assert load_problem(str(other)) == p
    # the hash is stable, hexadecimal, and sensitive to content
    assert len(p.sha256()) == 64 and p.sha256() == load_problem(str(example)).sha256()
    assert p.with_values({"kinematics.pitch_mean": 0.2}).sha256() != p.sha256()
    assert parse_problem({"name": "m"}, "a").to_dict()["constraints"] == {}
    assert parse_problem(parse_problem({"name": "m"}, "a").to_dict(), "b") == Problem(name="m")


# ------------------------------------------------------------------ errors

def mutate(path: str, value: object) -> dict:
    """The example with the dotted ``path`` set to ``value`` (``DELETE`` removes it)."""
    data = base()
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node.setdefault(key, {})
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return data


DELETE = object()
FREE_LIST = spec.schema._FREE_TEXT
#: The scalar section fields that may be decision variables (FREE_ALLOWED ends with FOURIER_PATHS).
SCALAR_FREE = FREE_ALLOWED[:-len(spec.FOURIER_PATHS)]

BAD = [
    # (data, key_path, message fragment, allowed)
    (mutate("wing.span", 1.0), "wing.span", "unknown key",
     "semi_span, chord, pitch_axis, mass_axis, thickness, density"),
    (mutate("colour", "red"), "colour", "unknown key",
     "name, description, wing, structure, aero, kinematics, flight, power_model, objective, constraints, "
     "discretization, solver"),
    (mutate("name", DELETE), "name", "required key missing", "name: a name of letters, digits, '_' and '-'"),
    (mutate("name", "has space"), "name", "must be a name", "[A-Za-z0-9_-]+"),
    (mutate("description", 3), "description", "must be a string", "one line of text"),
    (mutate("wing", [1, 2]), "wing", "must be a mapping, got list [1, 2]",
     "semi_span, chord, pitch_axis, mass_axis, thickness, density"),
    (mutate("wing.chord", True), "wing.chord", "must be a number, got boolean True", "a number in (0, 5]"),
    (mutate("wing.chord", "wide"), "wing.chord", "must be a number, got string 'wide'", "a number in (0, 5]"),
    (mutate("wing.semi_span", 0), "wing.semi_span", "must be in (0, 20], got 0", "(0, 20]"),
    (mutate("wing.semi_span", 21), "wing.semi_span", "must be in (0, 20]", "(0, 20]"),
    (mutate("wing.chord", float("nan")), "wing.chord", "must be finite", "a number in (0, 5]"),
    (mutate("aero.airspeed", float("inf")), "aero.airspeed", "must be finite", "a number in (0, 1000]"),
    (mutate("structure.poisson_ratio", 0.5), "structure.poisson_ratio", "must be in [0, 0.5)", "[0, 0.5)"),
    (mutate("structure.bending_modes", 2.5), "structure.bending_modes", "must be an integer", "1..8"),
    (mutate("structure.bending_modes", 9), "structure.bending_modes", "must be an integer in 1..8", "1..8"),
    (mutate("aero.lag_states", 3), "aero.lag_states", "must be one of 2, 4, 6, 8", "2, 4, 6, 8"),
    (mutate("structure.model", "elastic"), "structure.model", "unknown value 'elastic'", "rigid, flexible"),
    (mutate("aero.model", 5), "aero.model", "unknown value 5", "quasi_steady, theodorsen, finite_span"),
    (mutate("kinematics.type", "flapping"), "kinematics.type", "unknown value 'flapping'", "harmonic, heave, free"),
    (mutate("discretization.scheme", "gauss"), "discretization.scheme", "unknown value", "radau, legendre"),
    (mutate("power_model", "gross"), "power_model", "unknown value 'gross'", "net, positive, absolute"),
    (mutate("kinematics.frequency", {"min": 3, "max": 1}), "kinematics.frequency.max", "min (3) > max (1)",
     "max >= min (3), in (0, 1000]"),
    (mutate("kinematics.frequency.max", 2000), "kinematics.frequency.max", "must be in (0, 1000]", "(0, 1000]"),
    (mutate("kinematics.frequency.guess", 11), "kinematics.frequency.guess", "guess (11) is outside [1, 10]",
     "[1, 10]"),
    (mutate("kinematics.frequency.best", 2), "kinematics.frequency.best", "unknown key", "min, max, guess"),
    (mutate("kinematics.frequency", {"max": 2}), "kinematics.frequency.min", "required key missing",
     "{min: a, max: b, guess: g} with a <= g <= b in (0, 1000] (guess optional)"),
    (mutate("kinematics.frequency.min", "low"), "kinematics.frequency.min", "must be a number", "a number in (0, 1000]"),
    (mutate("wing.chord", {"min": 0.1, "max": 0.2}), "wing.chord", "cannot be a decision variable", FREE_LIST),
    (mutate("aero.strips", {"min": 1, "max": 20}), "aero.strips", "cannot be a decision variable", FREE_LIST),
    (mutate("objective", {"maximize": "speed"}), "objective.maximize", "unknown value 'speed'", ", ".join(OBJECTIVE_METRICS)),
    (mutate("objective", {"maximise": "efficiency"}), "objective.maximise", "unknown key", "maximize, minimize"),
    (mutate("objective", {"maximize": "efficiency", "minimize": "mean_power"}), "objective",
     "exactly one key", "maximize, minimize"),
    (mutate("objective", "efficiency"), "objective", "must be a mapping", "maximize, minimize"),
    (mutate("constraints.lift", {"min": 1}), "constraints.lift", "unknown key", ", ".join((*METRICS, "trim"))),
    (mutate("constraints.mean_lift", {}), "constraints.mean_lift", "at least one", "min, max, equal"),
    (mutate("constraints.mean_lift", {"min": 1, "equal": 2}), "constraints.mean_lift.equal",
     "equal excludes min and max", "{equal: v} alone, or {min: a, max: b}"),
    (mutate("constraints.mean_lift", {"min": 2, "max": 1}), "constraints.mean_lift.max", "min (2) > max (1)", "max >= min (2)"),
    (mutate("constraints.mean_lift", {"above": 2}), "constraints.mean_lift.above", "unknown key", "min, max, equal"),
    (mutate("constraints.mean_lift", 0.5), "constraints.mean_lift", "must be a mapping", "min, max, equal"),
    (mutate("constraints.mean_lift.min", float("nan")), "constraints.mean_lift.min", "must be finite", "a number (N)"),
    (mutate("solver.ipopt.Tol", 1e-6), "solver.ipopt.Tol", "option names", "[a-z_0-9]+"),
    (mutate("solver.ipopt.tol", [1]), "solver.ipopt.tol", "must be a string, number or boolean",
     "a string, number or boolean"),
    (mutate("solver.ipopt.tol", float("inf")), "solver.ipopt.tol", "must be finite", "a finite number"),
    (mutate("solver.ipopt.foo_bar", 1), "solver.ipopt.foo_bar", "not an IPOPT option", "see IPOPT's option list"),
    (mutate("solver.ipopt.tol", -1.0), "solver.ipopt.tol", "IPOPT rejects -1.0", "0 < (1e-08) <= +inf"),
    (mutate("solver.ipopt.tol", "abc"), "solver.ipopt.tol", "wrong type for this option (str)", "see IPOPT's option list"),
    (mutate("solver.ipopt.max_iter", 1.5), "solver.ipopt.max_iter", "must be an integer, got 1.5", "an integer"),
    (mutate("solver.ipopt.mu_strategy", "fast"), "solver.ipopt.mu_strategy", "IPOPT rejects 'fast'", "monotone, adaptive"),
    # parsed by IPOPT but refused when it starts (HSL and Pardiso are not in CasADi's wheel): the
    # solve used to end 'error (Invalid_Option, <garbage> iterations)' with a nonsense table
    (mutate("solver.ipopt.linear_solver", "ma27"), "solver.ipopt.linear_solver", "'ma27' is not available in this IPOPT",
     "mumps, spral"),
    # never started without its library: IPOPT's ma97 then crashes the process (segmentation fault)
    (mutate("solver.ipopt.linear_solver", "ma97"), "solver.ipopt.linear_solver", "'ma97' is not available in this IPOPT",
     "mumps, spral"),
    (mutate("solver.ipopt.linear_solver", "pardisomkl"), "solver.ipopt.linear_solver", "IPOPT rejects 'pardisomkl'",
     "mumps, spral"),
    (mutate("constraints.spectral_radius", {"min": 0.5}), "constraints.spectral_radius.min",
     "only an upper bound", "max: a number > 0"),
    (mutate("constraints.spectral_radius", {"equal": 0.5}), "constraints.spectral_radius.equal",
     "only an upper bound", "max: a number > 0"),
    (mutate("constraints.spectral_radius", {"max": 0}), "constraints.spectral_radius.max", "must be > 0", "(0, inf)"),
    (mutate("solver.starts", 0), "solver.starts", "must be an integer in 1..1000", "1..1000"),
    (mutate("wing.thickness", 0.2), "wing.thickness", "must be <= wing.chord (0.12)", "(0, 0.12]"),
    (mutate("wing.density", 0), "wing.density", "must be > 0 for a flexible wing", "(0, 1e5]"),
    (mutate("kinematics.type", "heave"), "kinematics.type", "structure.model: rigid", "harmonic, free"),
    ({1: "x", "name": "n"}, "1", "unknown key", ", ".join(spec._TOP_KEYS)),
    ([1, 2], "(file)", "top level must be a mapping",
     "a mapping of the keys " + ", ".join(spec._TOP_KEYS) + " (name required)"),
]


def test_ipopt_yes_no_from_yaml_booleans(tmp_path: Path) -> None:
    """YAML reads ``yes`` as True; IPOPT's yes/no options need the string."""
    path = tmp_path / "p.yaml"
    path.write_text("name: p\nstructure: {model: rigid}\nsolver: {ipopt: {print_timing_statistics: yes, "
                    "warm_start_init_point: no}}\n")
    assert dict(load_problem(str(path)).solver.ipopt) == {"print_timing_statistics": "yes", "warm_start_init_point": "no"}


@pytest.mark.parametrize("data, key_path, fragment, allowed", BAD)
def test_errors(data: object, key_path: str, fragment: str, allowed: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_problem(data, "prob.yaml")
    e = info.value
    assert e.file == "prob.yaml" and e.key_path == key_path
    assert fragment in e.message
    assert e.allowed == allowed
    assert str(e) == expected_str(e) and str(e).startswith(f"prob.yaml: {key_path}: ")
    assert "\n" not in str(e)


def test_error_format() -> None:
    assert str(SpecError("f.yaml", "a.b", "bad")) == "f.yaml: a.b: bad"
    assert str(SpecError("f.yaml", "a.b", "bad", "x, y")) == "f.yaml: a.b: bad (allowed: x, y)"
    e = pickle.loads(pickle.dumps(SpecError("f", "k", "m", "a")))
    assert (e.file, e.key_path, e.message, e.allowed) == ("f", "k", "m", "a")


# ------------------------------------------------------------------ --set

def test_set_fix_and_bounds(example: Path) -> None:
    p = load_problem(str(example), ["kinematics.frequency=5"])
    assert p.kinematics.frequency == 5.0
    p = load_problem(str(example), ["kinematics.frequency.max=8", "kinematics.frequency.min=2"])
    assert p.kinematics.frequency == Bounded(2.0, 8.0, 4.0)
    p = load_problem(str(example), ["kinematics.frequency.max=3"])  # guess moved into the new box
    assert p.kinematics.frequency == Bounded(1.0, 3.0, 3.0)
    p = load_problem(str(example), ["kinematics.phase={min: 0, max: 3, guess: 1}", "structure.youngs_modulus=1e8"])
    assert p.kinematics.phase == Bounded(0.0, 3.0, 1.0) and p.structure.youngs_modulus == 1e8
    p = load_problem(str(example), ["objective.minimize=mean_power", "constraints.mean_lift.equal=1",
                                    "constraints.net_thrust=null", "solver.ipopt.tol=1e-6",
                                    "discretization.scheme=legendre", "name=renamed", "description=a: b"])
    assert p.objective == Objective("mean_power", "minimize")
    assert dict(p.constraints) == {"mean_lift": Bound(equal=1.0), "spectral_radius": Bound(max=0.99)}
    assert p.solver.ipopt["tol"] == 1e-6 and p.discretization.scheme == "legendre"
    assert p.name == "renamed" and p.description == "a: b"
    assert load_problem(str(example), ["objective=null"]).objective is None


def test_set_creates_sections() -> None:
    data = {"name": "m"}
    out = apply_override(data, "aero.airspeed=9", "m.yaml")
    assert out == {"name": "m", "aero": {"airspeed": 9}} and data == {"name": "m"}
    out = apply_override(out, "constraints.mean_lift.min=0.5", "m.yaml")
    assert parse_problem(out, "m.yaml").constraints == (("mean_lift", Bound(min=0.5)),)


@pytest.mark.parametrize("assignment, key_path, fragment", [
    ("kinematics.frequency", "--set", "expected KEY=VALUE"),
    ("=5", "--set", "'=5': expected KEY=VALUE (the KEY is empty)"),
    (" =5", "--set", "' =5': expected KEY=VALUE (the KEY is empty)"),
    ("kinematics..frequency=5", "--set", "'kinematics..frequency=5': empty key in 'kinematics..frequency'"),
    ("kinematic.frequency=5", "kinematic", "--set: unknown key"),
    ("kinematics.freq=5", "kinematics.freq", "--set: unknown key"),
    ("kinematics.phase.max=1", "kinematics.phase", "--set: is fixed (a number), not a {min, max, guess} variable"),
    ("kinematics.frequency.top=1", "kinematics.frequency.top", "--set: unknown key"),
    ("kinematics.frequency.max.x=1", "kinematics.frequency.max.x", "--set: kinematics.frequency.max is a single number"),
    ("wing.chord.max=1", "wing.chord", "--set: cannot be a decision variable"),
    ("aero.model.x=1", "aero.model.x", "--set"),
    ("objective.best=efficiency", "objective.best", "--set: unknown key"),
    ("constraints.lift.min=1", "constraints.lift", "--set: unknown key"),
    ("constraints.mean_lift.above=1", "constraints.mean_lift.above", "--set: unknown key"),
    ("power_model.x=1", "power_model.x", "--set"),
    ("kinematics.frequency={min: 1", "kinematics.frequency", "--set: cannot read the value"),
])
def test_set_errors(example: Path, assignment: str, key_path: str, fragment: str) -> None:
    with pytest.raises(SpecError) as info:
        load_problem(str(example), [assignment])
    e = info.value
    assert e.file == str(example) and e.key_path == key_path and fragment in e.message
    assert str(e) == expected_str(e)


@pytest.mark.parametrize("assignment, key_path", [
    ("kinematics.frequency=fast", "kinematics.frequency"),
    ("kinematics.frequency=-1", "kinematics.frequency"),
    ("kinematics.frequency.min=20", "kinematics.frequency.max"),
    ("wing.chord={min: 0.1, max: 0.2}", "wing.chord"),
    ("aero.strips=2.5", "aero.strips"),
])
def test_set_bad_values(example: Path, assignment: str, key_path: str) -> None:
    with pytest.raises(SpecError) as info:
        load_problem(str(example), [assignment])
    assert info.value.key_path == key_path


# ------------------------------------------------------------------ robustness (hypothesis)

scalars = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=8),
                    st.sampled_from(["1e8", "radau", "efficiency", "min", "flexible", "heave", ".5"]))
keys = st.one_of(st.sampled_from(["name", "wing", "structure", "aero", "kinematics", "objective",
                                  "constraints", "solver", "ipopt", "min", "max", "guess", "equal",
                                  "maximize", "mean_lift", "frequency", "chord", "model", "type"]),
                 st.text(max_size=6), st.integers())
junk = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                      st.dictionaries(keys, inner, max_size=5)),
                    max_leaves=25)


@settings(max_examples=300, deadline=None)
@given(junk)
def test_junk_only_raises_spec_error(data: object) -> None:
    try:
        parse_problem(data, "junk.yaml")
    except SpecError as e:
        assert "\n" not in str(e)


def _paths(d: dict, prefix: tuple = ()) -> list[tuple]:
    out = []
    for k, v in d.items():
        out.append(prefix + (k,))
        if isinstance(v, dict):
            out.extend(_paths(v, prefix + (k,)))
    return out


ALL_PATHS = _paths(base())


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(ALL_PATHS), junk)
def test_mutated_example_only_raises_spec_error(path: tuple, value: object) -> None:
    data = copy.deepcopy(base())
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    try:
        p = parse_problem(data, "m.yaml")
    except SpecError as e:
        assert "\n" not in str(e)
    else:
        assert parse_problem(p.to_dict(), "again") == p


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.one_of(st.text(max_size=80),
                 st.text(alphabet="name:{}[]-,'\"&*!|>#%@ \n\t.0123456789eE+wingchord", max_size=80)))
def test_random_yaml_text(tmp_path: Path, text: str) -> None:
    path = tmp_path / "random.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_problem(str(path))
    except SpecError as e:
        assert "\n" not in str(e)


@settings(max_examples=200, deadline=None)
@given(st.one_of(st.text(max_size=40),
                 st.tuples(st.sampled_from([p for p in map(".".join, ALL_PATHS)] + ["a.b.c", "solver.ipopt.x"]),
                           st.text(max_size=20)).map("=".join)))
def test_random_overrides(assignment: str) -> None:
    try:
        parse_problem(apply_override(base(), assignment, "o.yaml"), "o.yaml")
    except SpecError as e:
        assert "\n" not in str(e)


@pytest.mark.parametrize("assignment", ["0\n0=1", "wing.\tcord=1", "kinematics.frequency.max\n.x=1"])
def test_override_messages_are_one_line(assignment: str) -> None:
    with pytest.raises(SpecError) as info:
        apply_override(base(), assignment, "o.yaml")
    assert "\n" not in str(info.value) and "\t" not in str(info.value)


def test_override_strips_whitespace() -> None:
    out = apply_override(base(), " wing . chord =0.1", "o.yaml")
    assert parse_problem(out, "o.yaml").wing.chord == 0.1


def test_a_linear_solver_with_its_library_named_is_left_to_ipopt() -> None:
    # hsllib / pardisolib load HSL's or Pardiso's solvers at run time: with one given, the check
    # cannot know whether the library is there and leaves the solver to IPOPT
    data = mutate("solver.ipopt.linear_solver", "ma27")
    data["solver"]["ipopt"]["hsllib"] = "/opt/hsl/libcoinhsl.so"
    assert parse_problem(data, "prob.yaml").solver.ipopt["linear_solver"] == "ma27"
