"""Sections and problems built in Python are validated like problem files (flapocp.spec)."""

from __future__ import annotations

import math
import pickle
from dataclasses import replace

import pytest

from flapocp.spec import (
    Aero, Bound, Bounded, Discretization, Kinematics, Objective, Problem, ProblemError, Solver,
    SpecError, Structure, Wing, load_problem, parse_problem,
)

SECTIONS = {"wing": Wing, "structure": Structure, "aero": Aero, "kinematics": Kinematics,
            "discretization": Discretization, "solver": Solver}


def message(build) -> str:
    """The one-line message of the ProblemError raised by ``build()``."""
    with pytest.raises(ProblemError) as info:
        build()
    text = str(info.value)
    assert "\n" not in text
    return text


def yaml_message(data: dict) -> str:
    """The message of the YAML path for the same mistake, with the file ``<python>``."""
    return message(lambda: parse_problem({"name": "p", **data}, "<python>"))


def test_spec_error_is_problem_error() -> None:
    assert SpecError is ProblemError


@pytest.mark.parametrize("build, expected", [
    (lambda: Kinematics(frequency=-3.0),
     "<python>: kinematics.frequency: must be in (0, 1000], got -3 (allowed: (0, 1000])"),
    (lambda: Structure(bending_modes=0),
     "<python>: structure.bending_modes: must be an integer in 1..8, got int 0 (allowed: 1..8)"),
    (lambda: Aero(model="x"),
     "<python>: aero.model: unknown value 'x' (allowed: quasi_steady, theodorsen, finite_span)"),
    (lambda: Kinematics(frequency=Bounded(3.0, 1.0, 2.0)),
     "<python>: kinematics.frequency.max: min (3) > max (1) (allowed: max >= min (3), in (0, 1000])"),
    (lambda: Kinematics(frequency=Bounded(1.0, 3.0, 5.0)),
     "<python>: kinematics.frequency.guess: guess (5) is outside [1, 3] (allowed: [1, 3])"),
    (lambda: Kinematics(frequency=Bounded(1.0, 3000.0, 5.0)),
     "<python>: kinematics.frequency.max: must be in (0, 1000], got 3000 (allowed: (0, 1000])"),
    (lambda: Wing(thickness=0.2),
     "<python>: wing.thickness: must be <= wing.chord (0.12), got 0.2 (allowed: (0, 0.12])"),
    (lambda: Problem(name="p", wing=Wing(chord=0.05, thickness=0.1)),
     "<python>: wing.thickness: must be <= wing.chord (0.05), got 0.1 (allowed: (0, 0.05])"),
    (lambda: Problem(name="p", structure=Structure(model="flexible"), wing=Wing(density=0.0)),
     "<python>: wing.density: must be > 0 for a flexible wing (allowed: (0, 1e5])"),
    (lambda: Problem(name="has space"),
     "<python>: name: must be a name of letters, digits, '_' and '-', got string 'has space' "
     "(allowed: [A-Za-z0-9_-]+)"),
    (lambda: Objective("spectral_radius", "maximize"),
     "<python>: objective.maximize: unknown value 'spectral_radius' (allowed: mean_lift, mean_thrust, "
     "mean_drag, net_thrust, mean_power, efficiency, strouhal, reduced_frequency, strouhal_peak_to_peak, "
     "cost_of_transport)"),
    (lambda: Problem(name="p", constraints=(("mean_lift", Bound(min=2.0, max=1.0)),)),
     "<python>: constraints.mean_lift.max: min (2) > max (1) (allowed: max >= min (2))"),
    (lambda: Problem(name="p", wing={"chord": 0.1}),  # type: ignore[arg-type]
     "<python>: wing: must be a Wing, got mapping {'chord': 0.1} (allowed: a flapocp.spec.Wing)"),
    (lambda: Problem(name="p", constraints=(("mean_lift", Bound(min=1.0)), ("mean_lift", Bound(max=2.0)))),
     "<python>: constraints.mean_lift: constrained twice (allowed: one Bound per metric (min and max in one Bound))"),
])
def test_python_construction_errors(build, expected: str) -> None:
    assert message(build) == expected


@pytest.mark.parametrize("section, key, python_value, yaml_value", [
    ("kinematics", "frequency", -3.0, -3.0),
    ("kinematics", "frequency", math.nan, math.nan),
    ("kinematics", "frequency", Bounded(3.0, 1.0, 2.0), {"min": 3, "max": 1, "guess": 2}),
    ("kinematics", "phase", Bounded(-7.0, 1.0, 0.0), {"min": -7, "max": 1, "guess": 0}),
    ("structure", "bending_modes", 0, 0),
    ("structure", "bending_modes", 2.5, 2.5),
    ("structure", "model", "elastic", "elastic"),
    ("aero", "model", "x", "x"),
    ("aero", "lag_states", 3, 3),
    ("wing", "chord", True, True),
    ("wing", "chord", "wide", "wide"),
    ("wing", "chord", Bounded(0.1, 0.2, 0.15), {"min": 0.1, "max": 0.2}),
    ("wing", "thickness", 0.2, 0.2),
    ("discretization", "scheme", "gauss", "gauss"),
    ("discretization", "refinement_check", "yes", "yes"),
    ("solver", "starts", 0, 0),
    ("solver", "ipopt", {"Tol": 1e-6}, {"Tol": 1e-6}),
    ("solver", "ipopt", {"tol": -1.0}, {"tol": -1.0}),
])
def test_python_errors_equal_the_yaml_ones(section: str, key: str, python_value: object,
                                           yaml_value: object) -> None:
    built = message(lambda: SECTIONS[section](**{key: python_value}))
    assert built == yaml_message({section: {key: yaml_value}})
    assert built.startswith(f"<python>: {section}.{key}")


@pytest.mark.parametrize("kwargs, data", [
    ({"structure": Structure(model="flexible"), "wing": Wing(density=0.0)},
     {"structure": {"model": "flexible"}, "wing": {"density": 0}}),
    ({"structure": Structure(model="flexible"), "kinematics": Kinematics(type="heave")},
     {"structure": {"model": "flexible"}, "kinematics": {"type": "heave"}}),
    ({"kinematics": Kinematics(type="heave"), "constraints": (("peak_root_stress", Bound(max=1e6)),)},
     {"kinematics": {"type": "heave"}, "constraints": {"peak_root_stress": {"max": 1e6}}}),
    ({"constraints": (("spectral_radius", Bound(min=0.5)),)}, {"constraints": {"spectral_radius": {"min": 0.5}}}),
    ({"constraints": (("spectral_radius", Bound(max=0.0)),)}, {"constraints": {"spectral_radius": {"max": 0}}}),
    ({"constraints": (("mean_lift", Bound()),)}, {"constraints": {"mean_lift": {}}}),
    ({"constraints": (("mean_lift", Bound(min=1.0, equal=2.0)),)},
     {"constraints": {"mean_lift": {"min": 1, "equal": 2}}}),
    ({"constraints": (("lift", Bound(min=1.0)),)}, {"constraints": {"lift": {"min": 1}}}),
    ({"power_model": "gross"}, {"power_model": "gross"}),
    ({"description": "two\nlines"}, {"description": "two\nlines"}),
])
def test_problem_errors_equal_the_yaml_ones(kwargs: dict, data: dict) -> None:
    assert message(lambda: Problem(name="p", **kwargs)) == yaml_message(data)


def test_objective_sense_checked() -> None:
    built = message(lambda: Objective("efficiency", "maximise"))
    assert built == yaml_message({"objective": {"maximise": "efficiency"}})


def test_python_problem_equals_the_parsed_one() -> None:
    built = Problem(name="m", structure=Structure(model="flexible", youngs_modulus=Bounded(1e7, 5e8, 1e8)),
                    kinematics=Kinematics(frequency=Bounded(1, 10, 4), pitch_mean=0.1),
                    objective=Objective("efficiency", "maximize"),
                    constraints=(("mean_lift", Bound(min=0.5)),), solver=Solver(ipopt={"tol": 1e-8}))
    parsed = parse_problem({"name": "m", "structure": {"model": "flexible", "youngs_modulus":
                                                       {"min": "1e7", "max": 5e8, "guess": 1e8}},
                            "kinematics": {"frequency": {"min": 1, "max": 10, "guess": 4}, "pitch_mean": 0.1},
                            "objective": {"maximize": "efficiency"}, "constraints": {"mean_lift": {"min": 0.5}},
                            "solver": {"ipopt": {"tol": 1e-8}}}, "m.yaml")
    assert built == parsed and built.sha256() == parsed.sha256()
    assert pickle.loads(pickle.dumps(built)) == built and hash(built) == hash(parsed)


def test_values_are_canonicalised() -> None:
    assert type(Wing(chord=1).chord) is float
    assert Aero(strips=3.0).strips == 3 and type(Aero(strips=3.0).strips) is int
    assert Kinematics(frequency=Bounded(1, 10, 4)).frequency == Bounded(1.0, 10.0, 4.0)
    assert type(Kinematics(frequency=Bounded(1, 10, 4)).frequency.min) is float
    assert Structure(youngs_modulus="1e8").youngs_modulus == 1e8
    solver = Solver(ipopt={"max_iter": "50", "warm_start_init_point": True})
    assert dict(solver.ipopt) == {"max_iter": 50, "warm_start_init_point": "yes"}
    hash(solver)
    assert Problem(name="p", description="  one line  ").description == "one line"
    assert Problem(name="p", constraints={"mean_lift": Bound(min=1)}).constraints == (("mean_lift", Bound(min=1.0)),)


def test_replace_validates() -> None:
    p = load_problem("bird_scale_max_efficiency")
    with pytest.raises(ProblemError) as info:
        replace(p, power_model="gross")
    assert info.value.file == p.error_file == "problems/bird_scale_max_efficiency.yaml"
    assert info.value.key_path == "power_model"
    with pytest.raises(ProblemError, match=r"^<python>: kinematics.frequency: must be in"):
        replace(p.kinematics, frequency=-1.0)
    with pytest.raises(ProblemError, match="wing.thickness"):
        replace(p, wing=replace(p.wing, chord=0.005))
    q = replace(p, aero=replace(p.aero, airspeed=7))
    assert q.aero.airspeed == 7.0 and (q.source, q.display_source) == (p.source, p.display_source)


def test_with_values_errors_name_the_source() -> None:
    p = load_problem("bird_scale_flexible_max_efficiency")
    for values, key_path in [({"kinematics.frequency": -3.0}, "kinematics.frequency"),
                             ({"wing.thickness": 0.2}, "wing.thickness"),
                             ({"wing.density": 0.0}, "wing.density"),
                             ({"wing.chord": 0.0078125, "aero.strips": 0.0}, "aero.strips")]:
        with pytest.raises(ProblemError) as info:
            p.with_values(values)
        assert (info.value.file, info.value.key_path) == ("problems/bird_scale_flexible_max_efficiency.yaml", key_path)
    with pytest.raises(ProblemError, match="^<python>: kinematics.frequency: must be in"):
        Problem(name="p").with_values({"kinematics.frequency": -3.0})


def test_has_decisions_is_a_free_variable_or_a_collocated_motion() -> None:
    from flapocp.spec import load_problem

    assert not load_problem("bird_scale_rigid").has_decisions()
    assert load_problem("bird_scale_max_efficiency").has_decisions()
    collocated = load_problem("bird_scale_free_collocated_max_efficiency")
    assert collocated.has_decisions() and collocated.kinematics.representation == "collocated"
