"""``aero.model: finite_span`` against lifting-line theory and its 2-D limit.

References: the steady lift slope of a rectangular wing from Glauert's solution of Prandtl's
lifting-line equation (the monoplane equation in a sine series collocated at 80 angles, solved
here independently of the model's 4-mode Galerkin operator); the 2-D Theodorsen strips (the model
with the finite-span correction removed) as the aspect ratio grows. The operator's own checks
(elliptic loading, exact trailing-wake kernel) are in ``test_lifting_line.py``; the comparison
with PteraSoftware's vortex-lattice solver is in ``tests/uvlm``.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import build_model
from flapocp.model.lifting_line import lifting_line
from flapocp.model.structure import gauss_points
from flapocp.results import trajectory_unit
from flapocp.spec.schema import FINITE_SPAN_LAG_NODES

#: Steady lift of the model against Glauert's lifting line. Measured with 10 strips: +0.023 %
#: (AR 4), +0.044 % (AR 8), +0.065 % (AR 12) (the 4 Glauert modes' truncation); the discrete-vortex
#: version of the model was +1.2 / +0.9 / +0.8 % (+0.55 / +0.42 / +0.35 % with 20 strips).
LIFTING_LINE_TOLERANCE = 2.0e-3
#: Steady lift slope: relative change from 10 to 40 strips (measured 1e-13: the modes do not
#: depend on the strips, and below stall the loading is a polynomial their Gauss rule integrates
#: exactly; the discrete-vortex version moved 0.7 %).
STRIP_CONVERGENCE_TOLERANCE = 2.0e-4
#: 2-D limit (the issue's target): relative change of thrust, power and efficiency from the 2-D
#: strips at AR 1e4. Measured 2.4e-7: at a fixed chord-based k the span-based frequency
#: omega b / V = k AR grows with AR and the lagged trailing wake filters out the oscillating
#: downwash, so the oscillating loads' correction falls faster than 1/AR (largest of the three:
#: 7.0e-2, 1.6e-3, 2.4e-7 at AR 10, 100, 1e4); only the mean loads keep the steady 1/AR
#: lifting-line correction.
TWO_D_LIMIT_TOLERANCE = 1.0e-4
#: small steady angle of attack, rad (the stall law 2 pi sin(alpha) is linear to 1e-4 there)
STEADY_ANGLE = 0.02
INVISCID = {"aero.cd0": 0.0, "aero.cd_max": 0.0, "aero.stall_angle": np.pi / 2}


def glauert_lift_slope(aspect_ratio: float, lift_slope: float = 2 * np.pi, terms: int = 80) -> float:
    """Lift-curve slope of a rectangular wing from the monoplane equation
    ``sum_n A_n sin(n t) (sin t + n mu) = mu alpha sin t``, ``mu = a0 c / (4 B) = a0 / (4 AR)``
    (odd ``n``: symmetric loading), collocated at ``terms`` angles; ``C_L = pi AR A_1``."""
    n = np.arange(1, 2 * terms, 2)
    angles = (np.arange(1, terms + 1) - 0.5) * np.pi / (2 * terms)
    mu = lift_slope / (4 * aspect_ratio)
    matrix = np.sin(np.outer(angles, n)) * (np.sin(angles)[:, None] + n[None, :] * mu)
    coefficients = np.linalg.solve(matrix, mu * np.sin(angles))
    return float(np.pi * aspect_ratio * coefficients[0])


def test_glauert_reference_itself() -> None:
    """The reference solver: an elliptic-like large-AR limit and a textbook value."""
    assert glauert_lift_slope(1.0e6) == pytest.approx(2 * np.pi, rel=1e-5)
    # rectangular AR 6 with a0 = 2 pi: Glauert's tau ~ 0.17 -> a = a0 / (1 + a0 (1 + tau) / (pi AR)) ~ 4.53
    assert glauert_lift_slope(6.0) == pytest.approx(4.53, rel=0.01)


def test_operator_is_positive_and_scales_as_one_over_aspect_ratio() -> None:
    y, w = gauss_points(10, 0.5)
    line = lifting_line(y, w, 0.12)
    # steady loading at a uniform angle: positive, falling from root to tip (tip loss)
    loading = np.linalg.solve(np.eye(y.size) + 2 * np.pi * line.influence, np.ones(y.size))
    assert np.all(loading > 0) and np.all(np.diff(loading) < 0)
    # the downwash of a uniformly loaded wing is largest near its tip vortex
    uniform = line.influence @ np.ones(y.size)
    assert np.all(uniform > 0) and np.argmax(uniform) == y.size - 1
    wider = lifting_line(y * 10, w * 10, 0.12)
    np.testing.assert_allclose(wider.influence, line.influence / 10, rtol=1e-12)


def _steady_lift_slope(aspect_ratio: float, strips: int, options: dict | None = None) -> float:
    chord = 0.12
    overrides = {
        **INVISCID,
        **(options or {}),
        "aero.model": "finite_span",
        "aero.strips": strips,
        "wing.semi_span": aspect_ratio * chord / 2,
        "kinematics.flap_amplitude": 0.0,
        "kinematics.pitch_amplitude": 0.0,
        "kinematics.pitch_mean": STEADY_ANGLE,
    }
    problem = flapocp.load("bird_scale_rigid", overrides=overrides)
    solution = flapocp.evaluate(problem)
    dynamic = 0.5 * problem.value("aero.air_density") * problem.value("aero.airspeed") ** 2
    area = problem.wing.semi_span * chord
    return solution.metrics["mean_lift"] / (dynamic * area * np.sin(STEADY_ANGLE))


@pytest.mark.parametrize("aspect_ratio", [4.0, 8.0, 12.0])
def test_steady_lift_matches_lifting_line_theory(aspect_ratio: float) -> None:
    slope = _steady_lift_slope(aspect_ratio, strips=10)
    assert slope == pytest.approx(glauert_lift_slope(aspect_ratio), rel=LIFTING_LINE_TOLERANCE)
    assert slope < 2 * np.pi * aspect_ratio / (aspect_ratio + 2)  # below the elliptic wing's


#: finite_span's options (docs/theory.md §5.5): none touches the steady lifting line (C_3D(0) = 1;
#: the local wind differs from U by cos(theta) - 1 = -2e-4 at STEADY_ANGLE; the circulation
#: source c_l u_e / U differs from c_l by u_e / U - 1, second order in the angle; steady, the inflow
#: deficit's tilt W u_t^3 / (u_t^4 + (eps U)^4) is tan(theta) to (eps / cos(theta))^4).
OPTIONS = [{"aero.shed_wake": "finite_span"}, {"aero.induced_wind": "local"},
           {"aero.shed_wake": "finite_span", "aero.induced_wind": "local"}, {"aero.induced_source": "circulation"},
           {"aero.shed_deficit": "inflow"}]


@pytest.mark.parametrize("options", OPTIONS)
def test_options_keep_the_steady_lifting_line(options: dict) -> None:
    assert _steady_lift_slope(8.0, strips=10, options=options) == pytest.approx(glauert_lift_slope(8.0), rel=LIFTING_LINE_TOLERANCE)


def test_steady_lift_does_not_move_with_the_strips() -> None:
    assert _steady_lift_slope(8.0, strips=40) == pytest.approx(_steady_lift_slope(8.0, strips=10), rel=STRIP_CONVERGENCE_TOLERANCE)


def test_steady_induced_drag_is_the_lift_tilt() -> None:
    """Steady: thrust = -induced drag, between the elliptic minimum C_L^2 / (pi AR) and 1.1x it."""
    chord, aspect_ratio = 0.12, 0.5 * 2 / 0.12
    problem = flapocp.load("bird_scale_rigid", overrides={
        **INVISCID, "aero.model": "finite_span", "kinematics.flap_amplitude": 0.0,
        "kinematics.pitch_amplitude": 0.0, "kinematics.pitch_mean": STEADY_ANGLE})
    metrics = flapocp.evaluate(problem).metrics
    force = 0.5 * 1.225 * 6.0**2 * 0.5 * chord
    lift_coefficient = metrics["mean_lift"] / force
    induced = -metrics["mean_thrust"] / force
    elliptic = lift_coefficient**2 / (np.pi * aspect_ratio)
    assert elliptic <= induced <= 1.1 * elliptic


def _heave_metrics(model: str, aspect_ratio: float, options: dict | None = None) -> np.ndarray:
    """Thrust, power, efficiency of Garrick's small heave at k = 0.5 on a wing of ``aspect_ratio``
    (semi-span 10 m; chord, airspeed and amplitude scaled so that k and h/b stay fixed)."""
    semi_span, reduced_frequency, frequency = 10.0, 0.5, 7.957747154594767
    chord = 2 * semi_span / aspect_ratio
    overrides = {
        "aero.model": model,
        "aero.strips": 4,
        "wing.semi_span": semi_span,
        "wing.chord": chord,
        "wing.thickness": chord / 100,
        "aero.airspeed": 2 * np.pi * frequency * chord / (2 * reduced_frequency),
        "kinematics.heave_amplitude": 0.004 * chord / 2,
        **(options or {}),
    }
    metrics = flapocp.evaluate(flapocp.load("garrick_heave", overrides=overrides)).metrics
    return np.array([metrics["mean_thrust"], metrics["mean_power"], metrics["efficiency"]])


#: How much the finite shed wake's correction must fall from AR 10 to AR 100 at least: it is
#: O(ln(AR)/AR) (a strip at distance d from the tip loses the sheet beyond ~d, weighted ~1/d, so
#: the span average is ~ln(AR)/AR), (ln 100/100)/(ln 10/10) = 1/5; measured 8.9x (power 0.0152 ->
#: 0.0017). The trailing wake alone (the 2-D sheet) falls by more than a decade.
SHED_WAKE_DECADE_FALL = 5.0


@pytest.mark.slow
@pytest.mark.parametrize("shed_wake, decade_fall", [("finite_span", SHED_WAKE_DECADE_FALL), ("infinite_span", 10.0)])
def test_large_aspect_ratio_gives_the_two_dimensional_strips(shed_wake: str, decade_fall: float) -> None:
    options = {"aero.shed_wake": shed_wake}
    change = {ar: np.abs(_heave_metrics("finite_span", ar, options) / _heave_metrics("theodorsen", ar) - 1)
              for ar in (10, 1e2, 1e4)}
    assert np.all(change[1e4] < TWO_D_LIMIT_TOLERANCE)
    # the correction falls with AR at its order (above), and is real at AR 10
    assert np.all(change[1e2] < change[10] / decade_fall), change
    assert np.all(change[10] > 1e-2)


@pytest.mark.parametrize("options", OPTIONS)
def test_options_at_large_aspect_ratio_give_the_two_dimensional_strips(options: dict) -> None:
    """AR -> inf: the shed sheet's span factor -> 1 (the 2-D gains) and the induced angle -> 0
    (measured at AR 1e4: 1.3e-6 with the finite shed wake, 2.4e-7 without)."""
    change = np.abs(_heave_metrics("finite_span", 1e4, options) / _heave_metrics("theodorsen", 1e4) - 1)
    assert np.all(change < TWO_D_LIMIT_TOLERANCE), change


def test_finite_span_has_the_theodorsen_states_and_the_induced_angle_modes() -> None:
    problem = flapocp.load("bird_scale_rigid", overrides={"aero.model": "finite_span", "aero.lag_states": 4})
    model = build_model(problem)
    # finite_span's default lag layout (FINITE_SPAN_LAG_NODES spanwise nodes) on the 2-D strips
    nodes = FINITE_SPAN_LAG_NODES
    assert problem.aero.lag_nodes == nodes < problem.aero.strips
    two_d = build_model(flapocp.load("bird_scale_rigid", overrides={"aero.model": "theodorsen", "aero.lag_states": 4,
                                                                     "aero.lag_nodes": nodes}))
    modes = 4
    assert model.state_names[: two_d.state_count] == two_d.state_names
    assert model.state_names[two_d.state_count :] == tuple(f"induced angle mode {n}" for n in (1, 3, 5, 7))
    assert model.state_count == 4 * nodes + modes and np.all(model.state_scale > 0)


def test_induced_angle_modes_have_their_unit_in_trajectories() -> None:
    """trajectories.csv names a state ``"induced angle mode 3"`` ``induced_angle_3``: an angle."""
    model = build_model(flapocp.load("bird_scale_rigid", overrides={"aero.model": "finite_span"}))
    columns = [name.replace(" mode ", "_").replace(" ", "_") for name in model.state_names]  # verify.py's rule
    induced = [name for name in columns if name.startswith("induced_angle")]
    assert induced == ["induced_angle_1", "induced_angle_3", "induced_angle_5", "induced_angle_7"]
    assert all(trajectory_unit(name) == "rad" and trajectory_unit(name + "_rate") == "rad/s" for name in induced)


def test_trailing_wake_lags_the_circulation() -> None:
    """The modes relax towards N P c_l at the rates of (pi U / 2b) N Q^-1: the slowest (about
    the elliptic one, 3 pi^2 U / (16 b)) in about b / (2 U), on any strips."""
    semi_span, chord, airspeed = 0.5, 0.12, 6.0
    for strips in (10, 40):
        y, w = gauss_points(strips, semi_span)
        slowest = lifting_line(y, w, chord).lag_rates(airspeed)[0]
        assert 1 / slowest == pytest.approx(16 * semi_span / (3 * np.pi**2 * airspeed), rel=0.15)
