"""Quasi-steady strip aerodynamics of the seed (docs/theory.md §4, seed eqs. 2-4).

Every function works elementwise on CasADi expressions (one entry per strip), so the same
code builds the loads of all strips at once. Conventions: plunge velocity ``xi_dot`` is
normal to the wing plane, positive down; pitch ``theta`` is positive nose up; the free
stream ``V_inf`` lies in the wing plane (the wing flaps about the flight direction).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True)
class AeroCoefficients:
    """Aerodynamic constants of a section (symbolic or numeric)."""

    air_density: ca.SX
    airspeed: ca.SX
    stall_angle: ca.SX
    lift_slope: ca.SX
    cd0: ca.SX
    cd_max: ca.SX
    cm_ac: ca.SX
    #: pitch axis to quarter chord, m, positive when the quarter chord is ahead
    quarter_chord_offset: float
    chord: float


@dataclass(frozen=True)
class StripLoads:
    """Loads per unit span at each strip (N/m, N m/m)."""

    #: lift, normal to the local wind
    lift: ca.SX
    #: drag, along the local wind
    drag: ca.SX
    #: force normal to the wing plane, positive up: l cos(gamma) + d sin(gamma)
    normal: ca.SX
    #: forward component of lift: l sin(gamma) (the seed's thrust)
    thrust: ca.SX
    #: backward component of drag: d cos(gamma)
    drag_backward: ca.SX
    #: pitching moment about the pitch axis, positive nose up
    moment: ca.SX
    #: local angle of attack, rad
    alpha: ca.SX


def sinusoidal_lift_coefficient(alpha: ca.SX, coeffs: AeroCoefficients) -> ca.SX:
    """Seed's stall law, ``C_l = (a0 / 2 pi) 4 alpha_s sin(pi alpha / (2 alpha_s))``.

    Its slope at zero is ``a0``; it peaks at ``alpha = alpha_s``.
    """
    alpha_s = coeffs.stall_angle
    return coeffs.lift_slope / (2 * ca.pi) * 4 * alpha_s * ca.sin(ca.pi * alpha / (2 * alpha_s))


def drag_coefficient(alpha: ca.SX, coeffs: AeroCoefficients) -> ca.SX:
    """The drag law of docs/theory.md §4, ``C_d = c_d0 + c_dmax sin^2(alpha)`` (both aerodynamic models)."""
    return coeffs.cd0 + coeffs.cd_max * ca.sin(alpha) ** 2


def quasi_steady_loads(plunge_rate: ca.SX, pitch: ca.SX, coeffs: AeroCoefficients) -> StripLoads:
    """Sectional loads for plunge velocity ``xi_dot`` (m/s, down) and pitch ``theta`` (rad).

    ``gamma = atan2(xi_dot, V_inf)``, ``V^2 = V_inf^2 + xi_dot^2``, ``alpha = theta + gamma``;
    lift normal to the local wind, drag along it; moment ``1/2 rho V^2 c^2 (x_e C_n + C_mac)``
    with ``C_n = C_l cos(alpha) + C_d sin(alpha)`` the coefficient normal to the chord.
    """
    v_inf = coeffs.airspeed
    gamma = ca.atan2(plunge_rate, v_inf)
    speed_sq = v_inf**2 + plunge_rate**2
    alpha = pitch + gamma
    cl = sinusoidal_lift_coefficient(alpha, coeffs)
    cd = drag_coefficient(alpha, coeffs)
    dynamic = 0.5 * coeffs.air_density * speed_sq * coeffs.chord
    lift = dynamic * cl
    drag = dynamic * cd
    # cos(gamma) = V_inf / V and sin(gamma) = xi_dot / V, written without the angle
    speed = ca.sqrt(speed_sq)
    cos_g, sin_g = v_inf / speed, plunge_rate / speed
    cn = cl * ca.cos(alpha) + cd * ca.sin(alpha)
    moment = dynamic * coeffs.chord * (coeffs.quarter_chord_offset / coeffs.chord * cn + coeffs.cm_ac)
    return StripLoads(
        lift=lift,
        drag=drag,
        normal=lift * cos_g + drag * sin_g,
        thrust=lift * sin_g,
        drag_backward=drag * cos_g,
        moment=moment,
        alpha=alpha,
    )
