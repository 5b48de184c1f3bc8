"""``aero.model: finite_span`` against lifting-line theory and its 2-D limit.

References: the steady lift slope of a rectangular wing from Glauert's solution of Prandtl's
lifting-line equation (the monoplane equation in a sine series, solved here independently of
the model's discrete-vortex operator, with many terms); the 2-D Theodorsen strips (the model
with the finite-span correction removed) as the aspect ratio grows. The comparison with
PteraSoftware's vortex-lattice solver is in ``tests/uvlm``.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import build_model
from flapocp.model.lifting_line import downwash_matrix, lifting_line, panel_edges
from flapocp.model.structure import gauss_points

#: Steady lift of the model against Glauert's lifting line (the issue's target). Measured: 1.2 %
#: (AR 4), 0.9 % (AR 8), 0.8 % (AR 12) with 10 strips; 0.55 / 0.42 / 0.35 % with 20.
LIFTING_LINE_TOLERANCE = 0.03
#: 2-D limit (the issue's target): relative change of thrust, power and efficiency from the 2-D
#: strips at AR 1e4. Measured 7.6e-8: at a fixed chord-based k the span-based frequency
#: omega b / V = k AR grows with AR and the lagged trailing wake filters out the oscillating
#: downwash, so the oscillating loads' correction falls as ~1/AR^2 (4.7e-2, 2.3e-4, 7.1e-6 at AR
#: 10, 100, 1000); only the mean loads keep the steady 1/AR lifting-line correction.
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


def test_panels_hold_their_gauss_nodes() -> None:
    for strips in (1, 2, 5, 10, 40, 200):
        y, w = gauss_points(strips, 0.5)
        edges = panel_edges(w)
        assert edges[-1] == pytest.approx(0.5)
        assert np.all(edges[:-1] < y) and np.all(y < edges[1:])


def test_operator_is_positive_and_scales_as_one_over_aspect_ratio() -> None:
    y, w = gauss_points(10, 0.5)
    line = lifting_line(y, w, 0.12)
    assert np.all(line.eigenvalues > 0)
    # steady loading at a uniform angle: positive, falling from root to tip (tip loss), and
    # the downwash of a uniformly loaded wing is largest near its tip vortex
    loading = np.linalg.solve(np.eye(y.size) + 2 * np.pi * line.influence, np.ones(y.size))
    assert np.all(loading > 0) and np.all(np.diff(loading) < 0)
    uniform = downwash_matrix(y, w) @ np.ones(y.size)
    assert np.all(uniform > 0) and np.argmax(uniform) == y.size - 1
    wider = lifting_line(y * 10, w * 10, 0.12)
    np.testing.assert_allclose(wider.influence, line.influence / 10, rtol=1e-12)


def _steady_lift_slope(aspect_ratio: float, strips: int) -> float:
    chord = 0.12
    overrides = {
        **INVISCID,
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
    assert slope < 2 * np.pi * aspect_ratio / (aspect_ratio + 2) * 1.02  # below the elliptic bound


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


def _heave_metrics(model: str, aspect_ratio: float) -> np.ndarray:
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
    }
    metrics = flapocp.evaluate(flapocp.load("garrick_heave", overrides=overrides)).metrics
    return np.array([metrics["mean_thrust"], metrics["mean_power"], metrics["efficiency"]])


@pytest.mark.slow
def test_large_aspect_ratio_gives_the_two_dimensional_strips() -> None:
    change = {ar: np.abs(_heave_metrics("finite_span", ar) / _heave_metrics("theodorsen", ar) - 1) for ar in (10, 1e2, 1e4)}
    assert np.all(change[1e4] < TWO_D_LIMIT_TOLERANCE)
    # the correction falls by more than a decade per decade of AR, and is real at AR 10
    assert np.all(change[1e2] < change[10] / 10)
    assert np.all(change[10] > 1e-2)


def test_finite_span_has_the_theodorsen_states_and_one_induced_angle_per_strip() -> None:
    problem = flapocp.load("bird_scale_rigid", overrides={"aero.model": "finite_span", "aero.lag_states": 4})
    model = build_model(problem)
    two_d = build_model(flapocp.load("bird_scale_rigid", overrides={"aero.model": "theodorsen", "aero.lag_states": 4}))
    strips = problem.aero.strips
    assert model.state_names[: two_d.state_count] == two_d.state_names
    assert model.state_names[two_d.state_count :] == tuple(f"strip {s + 1} induced angle" for s in range(strips))
    assert model.state_count == 5 * strips and np.all(model.state_scale > 0)


def test_trailing_wake_lags_the_circulation() -> None:
    """The induced-angle states relax towards K c_l at the rates of (4 pi V / c) K: the slowest
    (elliptic) mode in about 2 b / (pi V)."""
    semi_span, chord, airspeed = 0.5, 0.12, 6.0
    y, w = gauss_points(10, semi_span)
    line = lifting_line(y, w, chord)
    slowest = 4 * np.pi * airspeed / chord * line.eigenvalues[0]
    assert 1 / slowest == pytest.approx(2 * semi_span / (np.pi * airspeed), rel=0.15)
