"""The component-assembled model (issue #25): same Functions as before, and a new aero model in a test.

``tests/model/data/components_reference.npz`` holds ``ode`` and ``outputs`` of the pre-refactor
``build_model`` (main at f888918, recorded by ``record_components_reference.py``) at random
``(x, p, tau)`` for eleven configurations; the assembled model must reproduce them. Its ``p``
is recorded in the old ``PARAMETER_NAMES`` order, mapped here by name.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import build_model
from record_components_reference import CASES, PATH, POINTS

#: relative tolerance of the reassembled Functions against the recorded values (the same SX
#: operations in the same order: equal to round-off)
REASSEMBLY_RTOL = 1e-12
#: absolute floor of that comparison, for entries that are zero up to round-off
REASSEMBLY_ATOL = 1e-12

#: ``PARAMETER_NAMES`` before the refactor, the order of the recorded ``p``
_OLD_ORDER = (
    "kinematics.frequency", "kinematics.flap_amplitude", "kinematics.heave_amplitude", "kinematics.pitch_mean",
    "kinematics.pitch_amplitude", "kinematics.phase", "structure.youngs_modulus", "aero.airspeed", "aero.air_density",
    "aero.stall_angle", "aero.lift_slope", "aero.cd0", "aero.cd_max", "aero.cm_ac", "wing.thickness",
)


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    """The recorded values."""
    with np.load(PATH) as data:
        return dict(data)


def _old_names() -> tuple[str, ...]:
    from flapocp.spec import FOURIER_PATHS

    return _OLD_ORDER + tuple(FOURIER_PATHS)


@pytest.mark.parametrize("case, name, overrides", CASES, ids=[c[0] for c in CASES])
def test_assembled_model_reproduces_build_model(reference, case, name, overrides):
    """Every output of ``ode`` and ``outputs`` at every recorded point, and the state layout."""
    model = build_model(flapocp.load(name, overrides))
    assert model.state_names == tuple(reference[f"{case}/state_names"])
    np.testing.assert_array_equal(model.state_scale, reference[f"{case}/state_scale"])
    assert model.prescribed_states == int(reference[f"{case}/prescribed_states"])
    assert model.control_states == tuple(reference[f"{case}/control_states"])
    # the same SX graphs (instruction counts), so the same derivative and compiled code
    assert [model.ode.n_instructions(), model.outputs.n_instructions()] == list(reference[f"{case}/instructions"])
    old = _old_names()
    assert sorted(model.parameters.names) == sorted(old)
    order = [old.index(n) for n in model.parameters.names]
    for k in range(POINTS):
        key = f"{case}/{k}"
        x, p, tau = reference[f"{key}/x"], reference[f"{key}/p"][order], float(reference[f"{key}/tau"])
        for fn in (model.ode, model.outputs):
            values = fn(x=x, p=p, tau=tau)
            assert set(values) == {k.split("/")[-1] for k in reference if k.startswith(f"{key}/{fn.name()}/")}
            for out, value in values.items():
                np.testing.assert_allclose(np.asarray(value, float).ravel(), reference[f"{key}/{fn.name()}/{out}"],
                                           rtol=REASSEMBLY_RTOL, atol=REASSEMBLY_ATOL, err_msg=f"{case} {out}")


@pytest.mark.parametrize("case, name, overrides", CASES, ids=[c[0] for c in CASES])
def test_layout_answers_by_name(case, name, overrides):
    """The layout's mode labels are those parsed from the names before; the prescribed states are
    the kinematics' block, last; every component's span holds its own states."""
    from flapocp.ocp.floquet import mode_label

    model = build_model(flapocp.load(name, overrides))
    layout = model.layout
    wing = layout.wing_count
    assert layout.mode_labels == tuple(mode_label(n) for n in model.state_names[:wing])
    assert layout.prescribed == tuple(range(wing, layout.size))
    assert layout.prescribed == tuple(range(layout.size)[layout.span("kinematics")]) or not layout.prescribed
    for block in layout.blocks:
        assert model.state_names[layout.span(block.owner)] == block.names
    for i in layout.controls:
        assert "(control)" in model.state_names[i]


# ------------------------------------------------------------------ a new aero model in a test
#: relative tolerance of the toy model's cycle averages from ``flapocp.evaluate`` against the
#: independent numpy quadrature below (the collocation grid's quadrature error of a smooth
#: periodic integrand, far below this)
TOY_RTOL = 1e-6
#: the toy model's name (registered for the test only)
TOY = "flat_plate_test"
#: time samples of the numpy oracle (trapezoid rule on a periodic integrand: spectrally accurate)
ORACLE_SAMPLES = 4000


def _flat_plate_class():
    """A flat plate with the thin-aerofoil slope ``c_l = 2 pi alpha``, no stall, no drag, no
    moment and no states: lift normal to the local wind of each strip."""
    import casadi as ca

    from flapocp.model.components import AeroLoads, AeroModel

    class FlatPlate(AeroModel):
        name = TOY

        def loads(self, motion, states, coeffs):
            v = coeffs.airspeed
            gamma = ca.atan2(motion.plunge_rate, v)
            alpha = motion.pitch + gamma
            lift = 0.5 * coeffs.air_density * (v**2 + motion.plunge_rate**2) * coeffs.chord * 2 * ca.pi * alpha
            zero = 0 * alpha
            return AeroLoads(normal=lift * ca.cos(gamma), thrust=lift * ca.sin(gamma), drag_backward=zero, moment=zero,
                             alpha=alpha, state_rates=ca.SX(0, 1))

    return FlatPlate


def _flat_plate_oracle(problem) -> dict[str, float]:
    """Mean lift, thrust and power of the flat plate on ``problem``'s rigid flapping wing, by numpy
    alone: ``phi = phi_A sin(2 pi tau)``, ``theta = theta_0 + theta_A sin(2 pi tau + psi)``,
    ``xi_dot = y phi_dot`` at Gauss strips; power ``-Q_phi phi_dot`` (the inertial part has zero mean)."""
    v, rho, chord, span = (problem.value(k) for k in ("aero.airspeed", "aero.air_density", "wing.chord", "wing.semi_span"))
    f, phi_a, theta_0, theta_a, psi = (problem.value(f"kinematics.{k}") for k in
                                       ("frequency", "flap_amplitude", "pitch_mean", "pitch_amplitude", "phase"))
    nodes, weights = np.polynomial.legendre.leggauss(problem.aero.strips)
    y, w = 0.5 * span * (nodes + 1), 0.5 * span * weights
    tau = np.arange(ORACLE_SAMPLES)[:, None] / ORACLE_SAMPLES
    phi = phi_a * np.sin(2 * np.pi * tau)
    phi_dot = 2 * np.pi * f * phi_a * np.cos(2 * np.pi * tau)
    theta = theta_0 + theta_a * np.sin(2 * np.pi * tau + psi)
    xi_dot = y * phi_dot
    gamma = np.arctan2(xi_dot, v)
    lift = 0.5 * rho * (v**2 + xi_dot**2) * chord * 2 * np.pi * (theta + gamma)
    normal = lift * np.cos(gamma)
    return {"mean_lift": float(np.mean(np.cos(phi[:, 0]) * (normal @ w))),
            "mean_thrust": float(np.mean((lift * np.sin(gamma)) @ w)),
            "mean_power": float(np.mean(phi_dot[:, 0] * ((normal * y) @ w)))}


@pytest.fixture
def flat_plate():
    """The toy model registered for one test (and forgotten after: other tests see the built-ins)."""
    from flapocp.model.components import register_aero_model, unregister_aero_model

    cls = register_aero_model(_flat_plate_class())
    try:
        yield cls
    finally:
        unregister_aero_model(TOY)


def test_a_new_aero_model_is_one_class_and_one_registration(flat_plate):
    """The flat plate, defined and registered here (no file of flapocp/ edited), is a valid
    ``aero.model`` and flies through ``flapocp.evaluate``: its averages match the numpy oracle,
    and differ from the quasi-steady strips' (so the toy, not a fallback, was flown)."""
    from flapocp.model.components import AERO_REGISTRY

    problem = flapocp.load("bird_scale_max_efficiency", {"aero.model": TOY})
    assert AERO_REGISTRY[problem.aero.model] is flat_plate
    model = build_model(problem)
    assert isinstance(model.components.aero, flat_plate) and model.state_count == 0
    solution = flapocp.evaluate(problem)
    assert solution.success
    oracle = _flat_plate_oracle(problem)
    for metric, expected in oracle.items():
        assert solution.metrics[metric] == pytest.approx(expected, rel=TOY_RTOL), metric
    # without drag, lift normal to the local wind does no net work on the air: P = V T
    assert solution.metrics["efficiency"] == pytest.approx(1.0, rel=TOY_RTOL)
    seed = flapocp.evaluate(flapocp.load("bird_scale_max_efficiency")).metrics
    assert abs(seed["mean_thrust"] - oracle["mean_thrust"]) > 100 * TOY_RTOL * abs(oracle["mean_thrust"])


def test_an_unregistered_aero_model_is_a_problem_error():
    """Once forgotten, the toy's name is no valid ``aero.model`` again."""
    with pytest.raises(flapocp.ProblemError, match="aero.model"):
        flapocp.load("bird_scale_max_efficiency", {"aero.model": TOY})


def test_registry_and_layout_refuse_inconsistent_blocks():
    """A parameter declared by two components, or prescribed states before the wing's own, is an error."""
    from flapocp.model.components import ParameterRegistry, StateBlock, StateLayout

    with pytest.raises(ValueError, match="twice"):
        ParameterRegistry.stacked([("a", ("x.y",)), ("b", ("x.y",))])
    registry = ParameterRegistry.stacked([("a", ("x.y", "x.z")), ("b", ("w.v",))])
    assert registry.index("w.v") == 2 and registry.of("a") == ("x.y", "x.z")
    wing = StateBlock(owner="structure", names=("q",), scale=np.ones(1), modes=("bending 1",))
    motion = StateBlock(owner="kinematics", names=("r",), scale=np.ones(1), modes=("r",), prescribed=True)
    assert StateLayout((wing, motion)).prescribed == (1,)
    with pytest.raises(ValueError, match="prescribed"):
        StateLayout((motion, wing))
    with pytest.raises(ValueError, match="length"):
        StateBlock(owner="aero", names=("a", "b"), scale=np.ones(1), modes=("a", "b"))
