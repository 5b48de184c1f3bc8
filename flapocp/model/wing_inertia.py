"""The wings' mass seen by a free-flying body (docs/theory.md §11.2), as CasADi expressions.

Body axes at the body's own centre of mass O (x forward, z up, ``q`` nose up); a wing hinged at
``(x_r, z_r)``. A mass element of a wing at span ``y`` and ``x_c`` aft of the pitch axis sits, in
the longitudinal plane, at ``r_x = x_r - x_c`` and ``r_z = z_r - y sin(phi) - d cos(phi)``: the
flap rotation about the body's x axis exact, the section's normal displacement
``d = w(y) + x_c theta(y)`` (elastic deflection and pitch, down) to first order as in the
section model (its chordwise motion neglected). Over both wings the mass integrals are
closed forms of the wing's coordinates ``r = (phi, theta_root, q_e)`` and of the structure's
own mass matrix ``M`` (:class:`WingMassData`):

- :func:`mass_moments`: per wing ``S_z = int r_z dm``, ``P = int r_x r_z dm``,
  ``I_zz = int r_z^2 dm`` (functions of ``r``), with the constants ``m_w``, ``S_x`` and ``I_xx``;
- :func:`coupled_body_rates`: the whole bird's linear and angular momentum about O (body and
  wings), solved for ``(u', w', q', theta_b')``;
- :func:`frame_forces`: the generalised inertial and gravity forces the body's motion puts on a
  wing's coordinates, ``Q_k = (a_Oz - g_z) dS_z/dr_k + q' dP/dr_k - q^2/2 dI_zz/dr_k``;
- :func:`coupled_elastic_rates`: for a flexible wing, whose elastic accelerations are unknowns too,
  the body's momentum and the wing's elastic rows (with their frame forces) solved together.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from flapocp.model.flight import BodyState
from flapocp.model.structure import gauss_points, shape_functions

#: Gauss points of the first-moment integrals (the mass matrix's own count: exact for 8 modes).
_MOMENT_POINTS = 96


@dataclass(frozen=True)
class WingMassData:
    """One wing's mass integrals at the reference thickness (kg, kg m, kg m^2; scale by ``mu``).

    ``mass`` the structure's mass matrix over ``r``; ``first[k] = int (Xi_k + x_c Theta_k) dm``,
    ``chord_first[k] = int x_c (Xi_k + x_c Theta_k) dm``; ``total = int dm``, ``aft = int x_c dm``,
    ``aft_square = int x_c^2 dm``."""

    mass: np.ndarray
    first: np.ndarray
    chord_first: np.ndarray
    total: float
    aft: float
    aft_square: float

    @classmethod
    def of(cls, mass: np.ndarray, mass_per_length: float, mass_axis_offset: float, polar_inertia: float,
           semi_span: float, bending_modes: int, torsion_modes: int) -> WingMassData:
        """The integrals of a uniform section (``m``, ``x_ec``, ``I_p`` per length) of a flapping wing."""
        y, w = gauss_points(_MOMENT_POINTS, semi_span)
        shapes = shape_functions(y, semi_span, bending_modes, torsion_modes, "flap")
        plunge, pitch = shapes.plunge @ w, shapes.pitch @ w
        return cls(mass=np.asarray(mass, dtype=float),
                   first=mass_per_length * plunge + mass_per_length * mass_axis_offset * pitch,
                   chord_first=mass_per_length * mass_axis_offset * plunge + polar_inertia * pitch,
                   total=mass_per_length * semi_span, aft=mass_per_length * mass_axis_offset * semi_span,
                   aft_square=polar_inertia * semi_span)


@dataclass(frozen=True)
class MassMoments:
    """One wing's mass moments about O in the longitudinal plane (expressions of ``r``)."""

    total: Any
    s_x: Any
    s_z: Any
    p_xz: Any
    i_xx: Any
    i_zz: Any


def mass_moments(data: WingMassData, mu: Any, r: Any, root_x: Any, root_z: Any) -> MassMoments:
    """``m_w``, ``S_x``, ``S_z(r)``, ``P(r)``, ``I_xx``, ``I_zz(r)`` of one wing (module docstring),
    its mass scaled by the thickness factor ``mu``."""
    sin, cos = ca.sin(r[0]), ca.cos(r[0])
    mass = mu * ca.DM(data.mass)
    first, chord_first = mu * ca.DM(data.first), mu * ca.DM(data.chord_first)
    total, aft, aft_square = mu * data.total, mu * data.aft, mu * data.aft_square
    d_coords = ca.vertcat(0, r[1:])  # the normal displacement's coordinates (the flap is exact)
    d_first, d_chord = ca.dot(first, d_coords), ca.dot(chord_first, d_coords)
    s_z = root_z * total - first[0] * sin - d_first * cos
    # int x_c r_z dm = z_r int x_c dm - sin int x_c y dm - cos int x_c d dm
    p_xz = root_x * s_z - (root_z * aft - chord_first[0] * sin - d_chord * cos)
    i_zz = (root_z**2 * total + sin**2 * mass[0, 0] + cos**2 * ca.bilin(mass, d_coords, d_coords)
            - 2 * root_z * (sin * first[0] + cos * d_first) + 2 * sin * cos * ca.dot(mass[0, :].T, d_coords))
    return MassMoments(total=total, s_x=root_x * total - aft, s_z=s_z, p_xz=p_xz,
                       i_xx=root_x**2 * total - 2 * root_x * aft + aft_square, i_zz=i_zz)


@dataclass(frozen=True)
class WingMotion:
    """Both wings' mass moments and their time derivatives along the motion (``r``, ``r'``, ``r''``),
    and one wing's gradients of ``S_z``, ``P``, ``I_zz`` in ``r``: what the body's equations and
    :func:`frame_forces` take. ``moments`` are one wing's."""

    moments: MassMoments
    wings: int
    s_z_rate: Any
    s_z_accel: Any
    i_zz_rate: Any
    p_xz_accel: Any
    s_z_grad: Any
    p_xz_grad: Any
    i_zz_grad: Any


def wing_motion(data: WingMassData, mu: Any, root_x: Any, root_z: Any, r: Any, r_rate: Any, r_accel: Any,
                wings: int) -> WingMotion:
    """:class:`WingMotion` of ``wings`` wings at coordinates ``r`` with rates and accelerations:
    the moments' derivatives by the chain rule (CasADi's forward mode on fresh symbols, then
    evaluated at the motion)."""
    n = r.shape[0]
    rs, vs, acs = ca.SX.sym("r", n), ca.SX.sym("r_rate", n), ca.SX.sym("r_accel", n)
    numbers = ca.SX.sym("numbers", 3)  # mu, x_r, z_r
    sym = mass_moments(data, numbers[0], rs, numbers[1], numbers[2])

    def rate(ex: ca.SX) -> ca.SX:
        return ca.jtimes(ex, rs, vs)

    def accel(ex: ca.SX) -> ca.SX:
        return ca.jtimes(rate(ex), rs, vs) + ca.jtimes(ex, rs, acs)

    outputs = [sym.s_z, sym.p_xz, sym.i_zz, rate(sym.s_z), accel(sym.s_z), rate(sym.i_zz), accel(sym.p_xz),
               ca.gradient(sym.s_z, rs), ca.gradient(sym.p_xz, rs), ca.gradient(sym.i_zz, rs)]
    f = ca.Function("wing_motion", [rs, vs, acs, numbers], outputs)
    s_z, p_xz, i_zz, s_rate, s_accel, i_rate, p_accel, s_grad, p_grad, i_grad = f(
        r, r_rate, r_accel, ca.vertcat(mu, root_x, root_z))
    constant = mass_moments(data, mu, r, root_x, root_z)
    moments = MassMoments(total=constant.total, s_x=constant.s_x, s_z=s_z, p_xz=p_xz, i_xx=constant.i_xx, i_zz=i_zz)
    return WingMotion(moments=moments, wings=wings, s_z_rate=s_rate, s_z_accel=s_accel, i_zz_rate=i_rate,
                      p_xz_accel=p_accel, s_z_grad=s_grad, p_xz_grad=p_grad, i_zz_grad=i_grad)


def coupled_body_rates(body: BodyState, force_x: Any, force_z: Any, moment: Any, mass: Any, gravity: Any,
                       pitch_inertia: Any, wing: WingMotion) -> tuple[ca.SX, Any, Any]:
    """``(u', w', q', theta_b')`` of the body (own pitch inertia ``pitch_inertia`` about its own
    centre of mass O) carrying ``wing.wings`` wings, the bird's whole mass ``mass``; and the
    acceleration of O along z and ``q'`` (what :func:`frame_forces` takes).

    With ``a = (u' - q w, w' + q u)`` and both wings' moments ``S, I = I_xx + I_zz, P``:
    ``m a_x - S_z q' = X + m g_x + q^2 S_x + 2 q S_z'``,
    ``m a_z + S_x q' = Z + m g_z + q^2 S_z - S_z''``,
    ``-S_z a_x + S_x a_z + (I_b + I) q' = M + S_x g_z - S_z g_x - q I_zz' - P''``,
    ``g = -g (sin theta_b, cos theta_b)``; solved by eliminating ``a``."""
    k, mom = wing.wings, wing.moments
    s_x, s_z = k * mom.s_x, k * mom.s_z
    g_x, g_z = -gravity * ca.sin(body.theta), -gravity * ca.cos(body.theta)
    q = body.q
    rhs_x = force_x + mass * g_x + q**2 * s_x + 2 * q * k * wing.s_z_rate
    rhs_z = force_z + mass * g_z + q**2 * s_z - k * wing.s_z_accel
    rhs_m = moment + s_x * g_z - s_z * g_x - q * k * wing.i_zz_rate - k * wing.p_xz_accel
    inertia = pitch_inertia + k * (mom.i_xx + mom.i_zz) - (s_x**2 + s_z**2) / mass
    q_dot = (rhs_m + (s_z * rhs_x - s_x * rhs_z) / mass) / inertia
    a_x, a_z = (rhs_x + s_z * q_dot) / mass, (rhs_z - s_x * q_dot) / mass
    return ca.vertcat(a_x + q * body.w, a_z - q * body.u, q_dot, q), a_z, q_dot


def frame_forces(wing: WingMotion, body: BodyState, gravity: Any, accel_z: Any, q_dot: Any) -> ca.SX:
    """One wing's generalised inertial and gravity forces of the body frame on its coordinates
    ``r`` (the actuators and the elastic equations supply them): ``(a_Oz - g_z) dS_z/dr + q' dP/dr
    - q^2/2 dI_zz/dr`` with ``g_z = -g cos theta_b`` and ``a_Oz = w' + q u``."""
    g_z = -gravity * ca.cos(body.theta)
    return (accel_z - g_z) * wing.s_z_grad + q_dot * wing.p_xz_grad - 0.5 * body.q**2 * wing.i_zz_grad


def _body_residuals(body: BodyState, loads: tuple[Any, Any, Any], mass: Any, gravity: Any, pitch_inertia: Any,
                    wing: WingMotion, accel: ca.SX) -> ca.SX:
    """The whole bird's three momentum equations of :func:`coupled_body_rates` as residuals in
    ``accel = (a_x, a_z, q')`` (zero on the motion)."""
    k, mom = wing.wings, wing.moments
    s_x, s_z = k * mom.s_x, k * mom.s_z
    g_x, g_z = -gravity * ca.sin(body.theta), -gravity * ca.cos(body.theta)
    q, (force_x, force_z, moment) = body.q, loads
    a_x, a_z, q_dot = accel[0], accel[1], accel[2]
    rhs_x = force_x + mass * g_x + q**2 * s_x + 2 * q * k * wing.s_z_rate
    rhs_z = force_z + mass * g_z + q**2 * s_z - k * wing.s_z_accel
    rhs_m = moment + s_x * g_z - s_z * g_x - q * k * wing.i_zz_rate - k * wing.p_xz_accel
    inertia = pitch_inertia + k * (mom.i_xx + mom.i_zz)
    return ca.vertcat(mass * a_x - s_z * q_dot - rhs_x, mass * a_z + s_x * q_dot - rhs_z,
                      -s_z * a_x + s_x * a_z + inertia * q_dot - rhs_m)


def coupled_elastic_rates(body: BodyState, loads: tuple[Any, Any, Any], mass: Any, gravity: Any,
                          pitch_inertia: Any, wing: WingMotion, elastic_unknown: ca.SX, elastic_free: Any,
                          elastic_inverse: np.ndarray, mu: Any) -> tuple[ca.SX, ca.SX, ca.SX]:
    """The body's ``(u', w', q', theta_b')``, the wing's elastic accelerations ``q_e''`` and one
    wing's frame forces on all of ``r``, solved together (docs/theory.md §11.2, a flexible wing).

    ``wing`` is the wings' motion at ``r'' = (r_R'', elastic_unknown)`` with ``elastic_unknown`` a
    pure symbol; ``elastic_free`` the elastic accelerations with the body's frame at rest (the
    fixed-body model's ``M_ee^-1 (Q_e - C q_e' - K q_e - mu M_eR r_R'') / mu``) and
    ``elastic_inverse`` ``M_ee^-1`` (at the reference thickness; times ``1/mu``). The elastic rows
    gain the frame forces, ``mu M_ee (q_e'' - elastic_free) = -Q_frame,e(a_z, q')``, linear in
    ``(a_z, q')``; their ``q_e''`` in the body's momentum equations (through ``S_z''`` and ``P''``)
    leaves three rows linear in ``(a_x, a_z, q')``: ``A z = -b``, ``A`` their Jacobian, ``b`` their
    value at ``z = 0`` (the whole bird's mass matrix with the elastic coordinates eliminated)."""
    accel = ca.SX.sym("body_accel", 3)  # a_x, a_z, q'
    frame = frame_forces(wing, body, gravity, accel[1], accel[2])
    elastic = elastic_free - ca.mtimes(ca.DM(elastic_inverse), frame[2:]) / mu
    residuals = ca.substitute(_body_residuals(body, loads, mass, gravity, pitch_inertia, wing, accel),
                              elastic_unknown, elastic)
    solved = ca.solve(ca.jacobian(residuals, accel), -ca.substitute(residuals, accel, ca.DM.zeros(3)))
    elastic, frame = (ca.substitute(ex, accel, solved) for ex in (elastic, frame))
    a_x, a_z, q_dot = solved[0], solved[1], solved[2]
    q = body.q
    return ca.vertcat(a_x + q * body.w, a_z - q * body.u, q_dot, q), elastic, frame
