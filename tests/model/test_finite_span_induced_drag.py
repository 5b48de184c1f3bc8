"""The steady induced drag of ``aero.model: finite_span`` is Prandtl's (issue #26, docs/uvlm.md §7.4).

Reference: Glauert's solution of Prandtl's lifting-line equation for a rectangular wing (a sine
series of 80 odd terms collocated on the half-span, solved here independently of the model's
4-mode Galerkin operator): ``C_L = pi AR A_1`` and ``C_Di = pi AR sum_n n A_n^2``, the drag of the
lift tilted by the line's own downwash (Kutta-Joukowski at the line, equal to the Trefftz plane's).
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp

#: Steady pitch (rad). At 0.1 rad the model's drag is Prandtl's times 1 / cos(theta) = 1.005 (the
#: chord-frame strips tilt the normal force by alpha_i / cos(theta)) and the 4 modes' truncation.
STEADY_ANGLE = 0.1
#: The model's induced drag against Glauert's at STEADY_ANGLE. Measured (10 strips): +0.73 %
#: (AR 6), +0.84 % (AR 8.33), +1.03 % (AR 12); lift -0.03 / +0.00 / +0.04 %.
DRAG_TOLERANCE = 0.015
LIFT_TOLERANCE = 2.0e-3
INVISCID = {"aero.cd0": 0.0, "aero.cd_max": 0.0, "aero.stall_angle": np.pi / 2}


#: The reference itself: the elliptic limit at AR 1e5 (to 1e-4), Glauert's delta 0.048 at AR 6 (to
#: 0.003), 80 against 160 terms (to 1e-6).
ELLIPTIC_LIMIT_RTOL, REFERENCE_DELTA_ATOL, REFERENCE_SERIES_RTOL = 1e-4, 0.003, 1e-6


def glauert_rectangular(aspect_ratio: float, angle: float, terms: int = 80) -> tuple[float, float]:
    """``(C_L, C_Di)`` of a rectangular wing at ``angle`` (rad), section slope 2 pi: the monoplane
    equation ``sum_n A_n sin(n t) (2 AR / pi + n / sin t) = angle`` at ``terms`` half-span angles."""
    n = np.arange(1, 2 * terms, 2)
    t = (np.arange(1, terms + 1) - 0.5) * np.pi / (2 * terms)
    matrix = np.sin(np.outer(t, n)) * (2 * aspect_ratio / np.pi + n[None, :] / np.sin(t)[:, None])
    coefficients = np.linalg.solve(matrix, angle * np.ones(terms))
    return float(np.pi * aspect_ratio * coefficients[0]), float(np.pi * aspect_ratio * n @ coefficients**2)


def test_glauert_drag_reference_itself() -> None:
    """Large AR: the elliptic limit; AR 6: delta = C_Di pi AR / C_L^2 - 1 = 0.048 (Glauert's
    rectangular-wing factor for a0 = 2 pi at AR 6 is about 0.05)."""
    lift, drag = glauert_rectangular(1.0e5, 0.1)
    assert lift == pytest.approx(2 * np.pi * 0.1, rel=ELLIPTIC_LIMIT_RTOL)
    lift, drag = glauert_rectangular(6.0, 0.1)
    assert drag * np.pi * 6.0 / lift**2 - 1 == pytest.approx(0.048, abs=REFERENCE_DELTA_ATOL)
    assert glauert_rectangular(6.0, 0.1, terms=160) == pytest.approx((lift, drag), rel=REFERENCE_SERIES_RTOL)


@pytest.mark.parametrize("aspect_ratio", [6.0, 0.5 * 2 / 0.12, 12.0])
def test_steady_induced_drag_is_prandtls(aspect_ratio: float) -> None:
    chord = 0.12
    problem = flapocp.load("bird_scale_rigid", overrides={
        **INVISCID, "aero.model": "finite_span", "aero.strips": 10, "wing.semi_span": aspect_ratio * chord / 2,
        "kinematics.flap_amplitude": 0.0, "kinematics.pitch_amplitude": 0.0, "kinematics.pitch_mean": STEADY_ANGLE})
    metrics = flapocp.evaluate(problem).metrics
    force = 0.5 * problem.value("aero.air_density") * problem.value("aero.airspeed") ** 2 * problem.wing.semi_span * chord
    # the strips' 2 pi sin(alpha): Glauert's linear equation at the angle sin(theta)
    lift, drag = glauert_rectangular(aspect_ratio, np.sin(STEADY_ANGLE))
    assert metrics["mean_lift"] / force == pytest.approx(lift, rel=LIFT_TOLERANCE)
    assert -metrics["mean_thrust"] / force == pytest.approx(drag, rel=DRAG_TOLERANCE)
    # the model's excess is the chord-frame tilt 1 / cos(theta) and the modes' truncation, both > 0
    assert -metrics["mean_thrust"] / force > drag
