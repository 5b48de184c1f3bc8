"""``aero.shed_deficit: inflow``: the shed wake's deficit normal to the local inflow (docs/theory.md §5.5).

The nonlinear strips of :mod:`flapocp.model.unsteady` take the lag deficit ``W - W_e`` normal to
the wing plane (eq. 5.5): the effective wind is the 3/4-chord wind less ``(W - W_e) / cos(theta)``
along the plane's normal, which tilts the deficit against the chord by ``theta``, and the normal
force is ``rho sigma Gamma_e (u_t + (W - W_e) tan(theta))``. Theodorsen's sheet lies in the wing
plane. A wake shed at a large plunge speed lies along the trailing edge's path instead, inclined
to the chord by the inflow angle ``atan(W / u_t)`` (51 degrees at the bird-scale wing's tip at
mid-stroke); its induced velocity is normal to the sheet. With this option the shed part of the
deficit, ``W_in - W_e`` (``W_in`` the filter input times U: the wash less the induced angle under
``finite_span``), is tilted by the inflow angle instead of the pitch:

``N_c = rho sigma Gamma_e (u_t + (W - W_e) tan(theta) + (W_in - W_e) (t - tan(theta)))``,
``t = W u_t^3 / (u_t^4 + (eps U)^4)``  (``W / u_t`` in forward flow, 0 where ``u_t = 0``).

Energy (eq. 5.9-5.10): ``N_c (W - b theta_dot) - S u_t = rho sigma Gamma_e [U alpha_i kappa +
(W_in - W_e) kappa_t]`` with ``kappa_t = u_t + t (W - b theta_dot)``; so the shed filter runs in the
reduced time of ``sigma kappa_t`` (``sigma`` its smoothed sign), the identity (5.13) holds with
``kappa_t`` for ``kappa``, and the shed part of ``<P> - U <T>`` is ``>= 0`` for every periodic
motion, as (5.14). Steady (``W / u_t = tan(theta)``) and at small amplitude (second order) the
model is unchanged.
"""

from __future__ import annotations

import casadi as ca

#: The chordwise speed's floor in the tilt, as a fraction of U: ``t = W u_t^3 / (u_t^4 + (eps U)^4)`` is
#: ``W / u_t`` to -0.8 % at ``u_t = U``, at most ``0.57 |W| / (eps U)``, and 0 where ``W / u_t`` is singular.
#: Measured: with eps = 0.05 in the quadratic form ``W u_t / (u_t^2 + (eps U)^2)`` the orbit of
#: ``bird_scale_flexible`` (peak tip deflection 0.55 m on a 0.5 m semi-span at 4 Hz) did not converge.
TILT_FLOOR = 0.3


def inflow_tilt(wash: ca.SX, chordwise: ca.SX, airspeed: ca.SX) -> ca.SX:
    """``t = W u_t^3 / (u_t^4 + (eps U)^4)``: the tangent of the inflow angle against the chord, bounded."""
    return wash * chordwise**3 / (chordwise**4 + (TILT_FLOOR * airspeed) ** 4)


def inflow_filter_speed(wash: ca.SX, chordwise: ca.SX, pitch_rate: ca.SX, airspeed: ca.SX, semi_chord: float) -> ca.SX:
    """``kappa_t = u_t + t (W - b theta_dot)``: the speed that multiplies the tilted shed deficit in the
    power, whose reduced time the shed filter runs in (``t = tan(theta)`` would give ``kappa``)."""
    return chordwise + inflow_tilt(wash, chordwise, airspeed) * (wash - semi_chord * pitch_rate)


def tilted_normal_force(normal_c: ca.SX, circulation_term: ca.SX, wash: ca.SX, induced_angle: ca.SX | None,
                        wash_e: ca.SX, chordwise: ca.SX, pitch: ca.SX, airspeed: ca.SX) -> ca.SX:
    """``N_c`` of the wing-plane deficit plus ``rho sigma Gamma_e (W_in - W_e) (t - tan(theta))``, with
    ``circulation_term = rho sigma Gamma_e`` and ``W_in = W - U alpha_i`` (``W`` without a lifting line)."""
    wash_in = wash if induced_angle is None else wash - airspeed * induced_angle
    return normal_c + circulation_term * (wash_in - wash_e) * (inflow_tilt(wash, chordwise, airspeed) - ca.tan(pitch))
