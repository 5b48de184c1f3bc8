"""The free-flying body's equations (docs/theory.md §11.1) as CasADi expressions.

Pure functions, no problem sections: the longitudinal body component (issue #28) builds its
states, parameters and rows from them. Body axes at the centre of mass (CoM), x forward, z up;
``q`` the nose-up pitch rate, ``theta_b`` the nose-up attitude; ``(u, w)`` the CoM velocity in
body axes. A body point at ``(x, z)`` from the CoM moves at ``(u - q z, w + q x)``.

- :func:`rigid_body_rates`: ``m (u' - q w) = X - m g sin theta_b``,
  ``m (w' + q u) = Z - m g cos theta_b``, ``I q' = M``, ``theta_b' = q``;
- :func:`path_rates`: climb rate ``h' = u sin theta_b + w cos theta_b`` and horizontal speed
  ``u cos theta_b - w sin theta_b``;
- :func:`strip_inflow`: what a wing strip at span ``y`` sees of the body's motion (its own free
  stream and the body's velocity along the wing normal);
- :func:`surface_force`: lift normal to and drag along the local relative wind of a surface;
  :func:`tail_loads` (the horizontal tail, no wing downwash) and :func:`body_drag` use it;
  :func:`drag_power` and :func:`tail_drag_power`: the power body and tail dissipate (free-flight
  efficiency).

Every argument may be a float or a CasADi expression (a decision variable).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class BodyState:
    """The body's longitudinal states (m/s, m/s, rad/s, rad)."""

    u: Any
    w: Any
    q: Any
    theta: Any

    @classmethod
    def of(cls, x: Any) -> BodyState:
        """The four entries of a state vector ``(u, w, q, theta_b)``."""
        return cls(x[0], x[1], x[2], x[3])


#: Names of the body states, in state order.
BODY_STATE_NAMES: tuple[str, ...] = ("body u", "body w", "body pitch rate", "body pitch")
#: Their columns in trajectories.csv.
BODY_STATE_COLUMNS: tuple[str, ...] = ("u", "w", "q", "theta_b")


def point_velocity(body: BodyState, x: Any, z: Any) -> tuple[Any, Any]:
    """Body-axis velocity ``(u - q z, w + q x)`` of the body point at ``(x, z)`` from the CoM."""
    return body.u - body.q * z, body.w + body.q * x


def rigid_body_rates(body: BodyState, force_x: Any, force_z: Any, moment: Any, mass: Any, gravity: Any,
                     pitch_inertia: Any) -> ca.SX:
    """``(u', w', q', theta_b')`` under the body-axis force ``(X, Z)`` and nose-up moment ``M``."""
    return ca.vertcat(
        body.q * body.w + force_x / mass - gravity * ca.sin(body.theta),
        -body.q * body.u + force_z / mass - gravity * ca.cos(body.theta),
        moment / pitch_inertia,
        body.q,
    )


def path_rates(body: BodyState) -> tuple[Any, Any]:
    """``(climb rate h', horizontal speed)`` of the CoM, m/s."""
    sin, cos = ca.sin(body.theta), ca.cos(body.theta)
    return body.u * sin + body.w * cos, body.u * cos - body.w * sin


def strip_height(y: Any, flap: Any, root_z: Any) -> Any:
    """``z_s = root_z - y sin(flap)`` (m, up from the CoM) of the strips at span ``y`` of a wing
    hinged at height ``root_z`` with flap angle ``flap`` (tip down positive)."""
    return root_z - y * ca.sin(flap)


def strip_inflow(body: BodyState, y: Any, flap: Any, root_x: Any, root_z: Any) -> tuple[Any, Any]:
    """``(U_s, xi_dot_body)`` of the strips at span ``y`` (m) of a wing hinged at ``(root_x, root_z)``
    with flap angle ``flap`` (tip down positive): ``U_s`` per strip, ``xi_dot_body`` one value for all.

    The strip sits at ``z_s`` (:func:`strip_height`): its chordwise free stream is
    ``U_s = u - q z_s`` (in place of V∞) and the body's velocity along the wing normal, positive
    down as the plunge rate, ``-(w + q root_x) cos(flap)``, adds to the strip's plunge rate.
    """
    stream, _ = point_velocity(body, root_x, strip_height(y, flap, root_z))
    _, normal = point_velocity(body, root_x, 0.0)
    return stream, -normal * ca.cos(flap)


def strip_inflow_rates(body: BodyState, accel: Any, y: Any, flap: Any, flap_rate: Any, root_x: Any,
                       root_z: Any) -> tuple[Any, Any]:
    """Time derivatives of :func:`strip_inflow`'s ``(U_s, xi_dot_body)`` with the body's
    accelerations ``accel = (u', w', q')``: ``U_s' = u' - q' z_s + q y cos(phi) phi'`` per strip and
    ``xi_ddot_body = -(w' + q' root_x) cos(phi) + (w + q root_x) sin(phi) phi'`` (one value)."""
    u_dot, w_dot, q_dot = accel[0], accel[1], accel[2]
    stream_rate = u_dot - q_dot * strip_height(y, flap, root_z) + body.q * y * ca.cos(flap) * flap_rate
    plunge_accel = (-(w_dot + q_dot * root_x) * ca.cos(flap)
                    + (body.w + body.q * root_x) * ca.sin(flap) * flap_rate)
    return stream_rate, plunge_accel


def surface_force(air_density: Any, area: Any, lift_coefficient: Any, drag_coefficient: Any, velocity_x: Any,
                  velocity_z: Any) -> tuple[Any, Any]:
    """Body-axis ``(X, Z)`` of a surface moving at ``(velocity_x, velocity_z)`` through still air:
    lift ``1/2 rho |v|^2 S C_L`` normal to the relative wind (up for a forward motion), drag along it."""
    speed = ca.sqrt(velocity_x**2 + velocity_z**2)
    half = 0.5 * air_density * area * speed
    return (half * (-lift_coefficient * velocity_z - drag_coefficient * velocity_x),
            half * (lift_coefficient * velocity_x - drag_coefficient * velocity_z))


@dataclass(frozen=True)
class TailNumbers:
    """The horizontal tail (``flight.tail``): area m², aspect ratio, position (m), incidence (rad)."""

    area: Any
    aspect_ratio: Any
    x: Any
    z: Any
    incidence: Any
    cd0: Any
    #: None: the finite-wing slope ``2 pi AR / (AR + 2)``
    lift_slope: Any = None

    @property
    def slope(self) -> Any:
        """``a_t``, 1/rad."""
        if self.lift_slope is not None:
            return self.lift_slope
        return 2 * np.pi * self.aspect_ratio / (self.aspect_ratio + 2)


def _tail_aero(body: BodyState, tail: TailNumbers) -> tuple[Any, Any, Any, Any]:
    """The tail's own velocity ``(v_x, v_z)`` and its ``(C_L, C_D)`` (:func:`tail_loads`)."""
    velocity_x, velocity_z = point_velocity(body, tail.x, tail.z)
    lift_coefficient = tail.slope * (tail.incidence + ca.atan2(-velocity_z, velocity_x))
    return velocity_x, velocity_z, lift_coefficient, tail.cd0 + lift_coefficient**2 / (np.pi * tail.aspect_ratio)


def tail_loads(body: BodyState, tail: TailNumbers, air_density: Any) -> tuple[Any, Any, Any]:
    """``(X, Z, M)`` of the tail: ``alpha_t = i_t + atan2(-(w + q x_t), u - q z_t)``,
    ``C_L = a_t alpha_t``, ``C_D = cd0 + C_L^2 / (pi AR)``, at the tail's own speed."""
    velocity_x, velocity_z, lift_coefficient, drag_coefficient = _tail_aero(body, tail)
    force_x, force_z = surface_force(air_density, tail.area, lift_coefficient, drag_coefficient, velocity_x,
                                     velocity_z)
    return force_x, force_z, tail.x * force_z - tail.z * force_x


def drag_power(air_density: Any, drag_area: Any, velocity_x: Any, velocity_z: Any) -> Any:
    """The power ``1/2 rho |v|^3 (C_D S)`` (W) a drag area moving at ``(velocity_x, velocity_z)`` dissipates."""
    return 0.5 * air_density * drag_area * (velocity_x**2 + velocity_z**2) ** 1.5


def tail_drag_power(body: BodyState, tail: TailNumbers, air_density: Any) -> Any:
    """The tail's drag power ``1/2 rho |v_t|^3 S C_D`` (W) at its own speed (:func:`tail_loads`' ``C_D``)."""
    velocity_x, velocity_z, _, drag_coefficient = _tail_aero(body, tail)
    return drag_power(air_density, tail.area * drag_coefficient, velocity_x, velocity_z)


def body_drag(body: BodyState, air_density: Any, drag_area: Any) -> tuple[Any, Any]:
    """Body-axis ``(X, Z)`` of the body drag ``1/2 rho |v|^2 (C_D S)`` at the CoM, along the relative wind."""
    return surface_force(air_density, drag_area, 0.0, 1.0, body.u, body.w)
