"""model/components/longitudinal: the free-flying body's model against the independent oracle.

Each oracle case (tests/flight_oracle.py ``CASES``: a rigid, massless, quasi-steady bird) is read
as a problem with free flight switched on (``LONGITUDINAL_AVAILABLE``, monkeypatched so that these
tests do not depend on the gate) and built by ``build_model``. Its wing has no states, so ``x`` is the
body's ``(u, w, q, theta_b)``; at random states and times ``ode(x, p, tau)`` must give the
oracle's ``rhs(tau / f, x)`` and its per-wing power. The oracle's stored orbits
(results/flight_oracle_reference.json) are orbits of the model too (CVODES on ``ode`` returns to
``x0`` after one period) with the oracle's Floquet multipliers (flapocp's CVODES monodromy). The
flight block's numbers are entries of ``p`` (changing one there is changing it in the oracle), and
what the body does not take yet is refused at its key.
"""

from __future__ import annotations

import dataclasses
import json

import casadi as ca
import numpy as np
import pytest

import flight_oracle as fo
from flapocp.model.dynamics import QUADRATURE_NAMES, build_model
from flapocp.model.flight import BODY_STATE_NAMES
from flapocp.ocp.floquet import monodromy_from_cvodes
from flapocp.spec import ProblemError, parse_problem
from flapocp.spec import problem as problem_module

#: The model and the oracle evaluate the same formulas in another order: agreement to round-off
#: (measured 1.6e-14 relative at worst, states and power, over the three cases).
ORACLE_RTOL = 1e-10
#: Absolute floor for state derivatives that vanish (theta_b' = q near q = 0), 1/s units.
ORACLE_ATOL = 1e-12
#: The stored orbit's periodicity defect under the model's flow, relative to the state's scale
#: (the oracle's Newton stops at 1e-11, both integrations run at 1e-10; measured <= 2.2e-9).
PERIODICITY_RTOL = 1e-7
#: flapocp's CVODES multipliers against the oracle's central differences (the issue asks 1e-4;
#: measured <= 7.3e-9).
MULTIPLIER_TOL = 1e-6
#: CVODES tolerance of the flow.
FLOW_TOL = 1e-11
#: Random body states and times per case.
POINTS = 25
SEED = 2028


@pytest.fixture
def available(monkeypatch: pytest.MonkeyPatch) -> None:
    """Free flight accepted by the spec (the switch the finished feature turns on)."""
    monkeypatch.setattr(problem_module, "LONGITUDINAL_AVAILABLE", True)


def _problem(name: str, **sections: dict):
    """The oracle case ``name`` as a problem, its sections updated by ``sections``."""
    data = {"name": name, **fo.CASES[name][0]}
    for key, changes in sections.items():
        data[key] = {**data[key], **changes}
    return parse_problem(data, f"{name}.yaml")


def _points(rng: np.random.Generator) -> list[tuple[np.ndarray, float]]:
    """Body states about the cases' orbits (u 8..22 m/s, |w| < 3 m/s, |q| < 4 rad/s, |theta_b| < 0.6)
    and times in the cycle."""
    return [(np.array([rng.uniform(8, 22), rng.uniform(-3, 3), rng.uniform(-4, 4), rng.uniform(-0.6, 0.6)]),
             float(rng.uniform(0, 1))) for _ in range(POINTS)]


@pytest.mark.parametrize("name", list(fo.CASES))
def test_ode_matches_the_oracle(name: str, available: None) -> None:
    """Body rates and per-wing power of ``ode`` against ``fo.rhs`` and ``fo.power`` (with wing mass too)."""
    problem = _problem(name)
    model, bird = build_model(problem), fo.Bird.from_problem(fo.CASES[name][0])
    assert model.state_names == BODY_STATE_NAMES
    assert model.layout.mode_labels == ("flight",) * 4
    p = model.parameter_values(problem)
    power = QUADRATURE_NAMES.index("power")
    for x, tau in _points(np.random.default_rng(SEED)):
        t = tau / bird.frequency
        xdot, quad = (np.asarray(v).ravel() for v in model.ode(x, p, tau))
        np.testing.assert_allclose(xdot, fo.rhs(t, x, bird), rtol=ORACLE_RTOL, atol=ORACLE_ATOL)
        assert quad[power] == pytest.approx(fo.power(bird, x, t), rel=ORACLE_RTOL)


def test_flight_numbers_are_parameters(available: None) -> None:
    """Every free-flight number is an entry of ``p``: set there, it is the oracle's bird with it."""
    problem = _problem("tail_stable")
    model = build_model(problem)
    flight_names = tuple(n for n in model.parameters.names if n.startswith("flight."))
    assert flight_names == ("flight.pitch_inertia", "flight.wing_root.x", "flight.wing_root.z", "flight.tail.area",
                            "flight.tail.aspect_ratio", "flight.tail.x", "flight.tail.z", "flight.tail.incidence",
                            "flight.tail.cd0")
    assert "aero.airspeed" not in model.parameters.names  # only the guess of u here
    bird = fo.Bird.from_problem(fo.CASES["tail_stable"][0])
    changed = dataclasses.replace(bird, pitch_inertia=5e-3, root_x=0.02, root_z=0.05,
                                  tail=dataclasses.replace(bird.tail, area=0.03, aspect_ratio=3.0, x=-0.25, z=0.01,
                                                           incidence=0.02, cd0=0.02))
    values = {"flight.pitch_inertia": 5e-3, "flight.wing_root.x": 0.02, "flight.wing_root.z": 0.05,
              "flight.tail.area": 0.03, "flight.tail.aspect_ratio": 3.0, "flight.tail.x": -0.25,
              "flight.tail.z": 0.01, "flight.tail.incidence": 0.02, "flight.tail.cd0": 0.02}
    p = model.parameter_values(lambda n: values.get(n, problem.value(n)))
    for x, tau in _points(np.random.default_rng(SEED + 1))[:5]:
        xdot = np.asarray(model.ode(x, p, tau)[0]).ravel()
        np.testing.assert_allclose(xdot, fo.rhs(tau / bird.frequency, x, changed), rtol=ORACLE_RTOL,
                                   atol=ORACLE_ATOL)


def test_variables_and_a_given_tail_slope(available: None) -> None:
    """A ``{min, max, guess}`` leaf feeds its guess; a given tail lift slope is a parameter too."""
    problem = _problem("tail_stable", flight={"tail": {**fo.CASES["tail_stable"][0]["flight"]["tail"],
                                                       "incidence": {"min": -0.2, "max": 0.2, "guess": -0.05},
                                                       "lift_slope": 3.5}})
    model = build_model(problem)
    assert model.parameters.names[-7] == "flight.tail.lift_slope"
    bird = fo.Bird.from_problem(fo.CASES["tail_stable"][0])
    bird = dataclasses.replace(bird, tail=dataclasses.replace(bird.tail, lift_slope=3.5))
    p = model.parameter_values(problem)
    x, tau = np.array([15.0, 0.5, -0.3, 0.05]), 0.3
    np.testing.assert_allclose(np.asarray(model.ode(x, p, tau)[0]).ravel(), fo.rhs(tau / bird.frequency, x, bird),
                               rtol=ORACLE_RTOL, atol=ORACLE_ATOL)


@pytest.mark.parametrize("sections, key", [
    ({"wing": {"density": 1e4}}, "wing.density"),  # the wings would outweigh the bird
    ({"kinematics": {"type": "heave", "heave_amplitude": 0.05}}, "kinematics.type"),
])
def test_what_the_body_does_not_take_yet_is_refused(sections: dict, key: str, available: None) -> None:
    """One ProblemError at the key to change (a flexible wing of mass is flown:
    tests/ocp/test_free_flight_flexible.py)."""
    problem = _problem("tail_stable", **sections)
    with pytest.raises(ProblemError) as error:
        build_model(problem)
    assert error.value.key_path == key and "longitudinal" in error.value.message


def _flow(model, p: np.ndarray, x0: np.ndarray, frequency: float) -> np.ndarray:
    """The state one period after ``x0`` at ``tau = 0`` under ``model.ode`` (CVODES)."""
    x, t = ca.SX.sym("x", model.state_count), ca.SX.sym("t")
    dae = {"x": x, "t": t, "ode": model.ode(x, p, frequency * t)[0]}
    flow = ca.integrator("flow", "cvodes", dae, 0.0, 1.0 / frequency, {"abstol": FLOW_TOL, "reltol": FLOW_TOL})
    return np.asarray(flow(x0=x0)["xf"]).ravel()


@pytest.mark.parametrize("name", list(fo.CASES))
def test_oracle_orbits_are_the_models(name: str, available: None) -> None:
    """The stored orbit closes under the model's flow; its multipliers are the oracle's."""
    reference = json.loads(fo.REFERENCE.read_text(encoding="utf-8"))["cases"][name]
    problem = _problem(name)
    model = build_model(problem)
    p, frequency = model.parameter_values(problem), problem.value("kinematics.frequency")
    x0 = np.array([reference["x0"][n] for n in fo.STATE_NAMES])
    scale = fo.state_scale(x0)
    assert np.max(np.abs(_flow(model, p, x0, frequency) - x0) / scale) < PERIODICITY_RTOL
    ours = fo.multipliers(monodromy_from_cvodes(model.ode, x0, p, 1.0 / frequency, model.state_scale))
    theirs = np.array([complex(*m) for m in reference["multipliers"]])
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=MULTIPLIER_TOL)
    assert max(abs(ours)) == pytest.approx(reference["spectral_radius"], abs=MULTIPLIER_TOL)


def test_flight_numbers_do_not_change_the_nlp_structure(available: None) -> None:
    """ocp's structure signature: the flight record's numbers (fixed or ``{min, max, guess}``) are
    entries of ``p``, not the graph; whether there is a tail or a given tail slope is the graph."""
    from flapocp.ocp.optimal_control import structure_signature

    tail = fo.CASES["tail_stable"][0]["flight"]["tail"]
    base = structure_signature(_problem("tail_stable"))
    moved = _problem("tail_stable", flight={"pitch_inertia": 4e-3, "wing_root": {"x": 0.0, "z": 0.02},
                                            "tail": {**tail, "area": {"min": 0.01, "max": 0.05, "guess": 0.03}}})
    assert structure_signature(moved) == base
    assert structure_signature(_problem("tail_stable", flight={"tail": {**tail, "lift_slope": 3.0}})) != base
    assert structure_signature(_problem("tailless_unstable", flight={"wing_root": {"x": -0.01, "z": 0.03}})) != base
