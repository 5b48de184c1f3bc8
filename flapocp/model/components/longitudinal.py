"""The free-flying body (``flight.model: longitudinal``, docs/theory.md §11.1, issue #28).

:class:`LongitudinalBody` is the body component of a bird that flies: four states
``u, w, q, theta_b`` (CoM velocity in body axes, nose-up pitch rate and attitude), the strips'
inflow at each strip's own point and the rigid-body equations under the wings' loads, the
horizontal tail, the body drag and gravity. The equations themselves are the pure functions of
:mod:`flapocp.model.flight`; this class reads its sections, declares its states and parameters
and sums the strips' loads about the centre of mass.

- Inflow (:func:`flapocp.model.flight.strip_inflow`): a strip at span ``y`` of a wing hinged at
  ``(x_r, z_r)`` sits at ``z_s = z_r - y sin(phi)``; its free stream is ``U_s = u - q z_s`` and the
  body adds ``-(w + q x_r) cos(phi)`` to its plunge rate (``phi`` the root flap angle).
- Loads on the body, both wings alike (the pair is symmetric): ``X = 2 sum w_s f_x,s``,
  ``Z = 2 sum w_s f_n,s cos(phi)``, ``M = 2 sum w_s (x_r f_z,s - z_s f_x,s + M_s cos(phi))``.
- A rigid wing with mass (``wing_mass``, :mod:`flapocp.model.wing_inertia`): the body's
  equations are the whole bird's momentum (body and wings, docs/theory.md §11.2) and
  :meth:`LongitudinalBody.dynamics` also gives the generalised forces the body's motion puts on
  each wing's coordinates (the root actuators supply them). Massless wings keep the rigid-body
  equations of :func:`~flapocp.model.flight.rigid_body_rates` (the same graph as before).
- A flexible wing with mass (:meth:`LongitudinalBody.flexible_dynamics`): its elastic rows gain
  the frame forces and its elastic accelerations enter the body's momentum, so both are solved
  together (:func:`~flapocp.model.wing_inertia.coupled_elastic_rates`, one 3 x 3 linear solve).

Every number of the flight block that may be a decision variable is an entry of ``p``; the mass,
gravity and body drag area are constants (plain numbers of the spec). ``aero.airspeed`` is only
the guess (and scale) of ``u``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np

from flapocp.model.components.aero import Inflow
from flapocp.model.components.base import StateBlock, section_value
from flapocp.model.components.body import RootLoads
from flapocp.model.flight import (
    BODY_STATE_COLUMNS,
    BODY_STATE_NAMES,
    BodyState,
    TailNumbers,
    body_drag,
    drag_power,
    path_rates,
    rigid_body_rates,
    strip_height,
    strip_inflow,
    strip_inflow_rates,
    tail_drag_power,
    tail_loads,
)
from flapocp.model.kinematics import RootMotion
from flapocp.model.wing_inertia import (
    WingMassData,
    WingMotion,
    coupled_body_rates,
    coupled_elastic_rates,
    frame_forces,
    wing_motion,
)
from flapocp.spec import Aero, Flight

#: Scale of ``w`` relative to the airspeed guess: the body's incidence is a few degrees.
NORMAL_SPEED_FRACTION = 0.1
#: Scale of the pitch rate (rad/s): a flapping bird's body pitches at about a rad/s.
PITCH_RATE_SCALE = 2.0
#: Scale of the attitude (rad).
PITCH_SCALE = 0.1
#: The Floquet label of the body states: its modes (phugoid, short period) mix all four.
BODY_MODE = "flight"
#: Both wings load the body alike.
WINGS = 2

@dataclass(frozen=True)
class ElasticRows:
    """A flexible wing's elastic rows for the coupled solve: its accelerations as a pure symbol
    (``unknown``, what the wing's motion was taken at), those with the body's frame at rest
    (``free``), ``M_ee^-1`` at the reference thickness (``inverse``) and the mass factor ``mu``."""

    unknown: ca.SX
    free: ca.SX
    inverse: np.ndarray
    mu: ca.SX


#: The flight block's leaves that are entries of ``p`` (the tail's only with a tail; its lift slope
#: only when given).
_BODY_PARAMETERS = ("flight.pitch_inertia", "flight.wing_root.x", "flight.wing_root.z")
_TAIL_PARAMETERS = ("area", "aspect_ratio", "x", "z", "incidence", "cd0")


@dataclass(frozen=True)
class LongitudinalBody:
    """The body in free longitudinal flight (module docstring)."""

    #: the guess of ``u`` (``aero.airspeed``), m/s: the states' scale and the power smoothing's
    airspeed: float
    flight: Flight
    parameters: tuple[str, ...]
    #: one wing's mass integrals (None: massless wings)
    wing_mass: WingMassData | None = None
    name: ClassVar[str] = "body"
    #: the body's cycle averages (integrands of :meth:`quadratures`) and the kind of each one's
    #: scale (``ocp.layout.quadrature_scale``): horizontal speed and climb rate (m/s), attitude
    #: (rad), the drag power of the body and of the tail (W, both whole, not per wing)
    quadrature_kinds: ClassVar[dict[str, str]] = {
        "horizontal_speed": "speed", "climb_rate": "speed", "body_pitch": "angle", "body_drag_power": "power",
        "tail_drag_power": "power"}
    #: metrics that are a state's max - min over the collocation grid: metric -> state name
    ranges: ClassVar[dict[str, str]] = {"body_pitch_range": BODY_STATE_NAMES[3]}

    @classmethod
    def from_spec(cls, aero: Aero, flight: Flight, wing_mass: WingMassData | None = None) -> LongitudinalBody:
        """The body of the ``flight`` section (``aero``: the airspeed, the guess of ``u``) carrying
        wings of ``wing_mass`` (None or zero mass: massless)."""
        names = list(_BODY_PARAMETERS)
        if flight.tail is not None:
            names += [f"flight.tail.{n}" for n in _TAIL_PARAMETERS]
            if flight.tail.lift_slope is not None:
                names.append("flight.tail.lift_slope")
        if wing_mass is not None and wing_mass.total == 0:
            wing_mass = None
        return cls(airspeed=section_value(aero, "airspeed"), flight=flight, parameters=tuple(names),
                   wing_mass=wing_mass)

    def states(self) -> StateBlock:
        """``u, w, q, theta_b``, scaled by the airspeed guess, a tenth of it, a few rad/s and 0.1 rad; the
        orbit solve starts from level flight at the airspeed guess (``u = aero.airspeed``, the rest 0)."""
        scale = np.array([self.airspeed, NORMAL_SPEED_FRACTION * self.airspeed, PITCH_RATE_SCALE, PITCH_SCALE])
        return StateBlock(owner=self.name, names=BODY_STATE_NAMES, scale=scale, modes=(BODY_MODE,) * 4,
                          guess=np.array([self.airspeed, 0.0, 0.0, 0.0]), columns=BODY_STATE_COLUMNS)

    def inflow(self, par: dict, x_block: ca.SX, y: np.ndarray, root: RootMotion) -> Inflow:
        """Each strip's own free stream ``u - q z_s``, the body's plunge ``-(w + q x_r) cos(phi)`` and its
        rotation about the wing's span axis ``q cos(phi)`` (read by strips with pitch-rate terms)."""
        body, flap, root_x, root_z = BodyState.of(x_block), root.position[0], par["flight.wing_root.x"], par["flight.wing_root.z"]
        stream, plunge = strip_inflow(body, ca.DM(y), flap, root_x, root_z)
        return Inflow(speed=stream, plunge_rate=plunge,
                      speed_at=lambda points: strip_inflow(body, ca.DM(points), flap, root_x, root_z)[0],
                      pitch_rate=body.q * ca.cos(flap))

    def added_mass_acceleration(self, par: dict, x_block: ca.SX, accel: ca.SX, y: np.ndarray, root: RootMotion,
                                pitch: ca.SX) -> tuple[ca.SX, ca.SX]:
        """What the body's motion adds to the strips' plunge and pitch accelerations in their added
        mass, per strip (``accel = (u', w', q')``, docs/theory.md §11.1). To the plunge: the body's own
        ``d/dt`` of its plunge, ``-(w' + q' x_r) cos(phi) + (w + q x_r) sin(phi) phi'``; ``U_s'
        sin(theta_s)``, which completes the free-stream term ``U cos(theta) theta'`` to ``d/dt(U_s
        sin(theta_s))``; and ``-U_s cos(theta_s) q cos(phi)``, which leaves that term the rate of the
        angle to the stream (the body's rotation turns the stream in body axes through ``w'``
        already): Theodorsen's ``h'' + U alpha'`` in the inertial frame. To the pitch ``d/dt(q
        cos(phi)) = q' cos(phi) - q sin(phi) phi'``."""
        body, flap, flap_rate = BodyState.of(x_block), root.position[0], root.velocity[0]
        root_x, root_z = par["flight.wing_root.x"], par["flight.wing_root.z"]
        stream, _ = strip_inflow(body, ca.DM(y), flap, root_x, root_z)
        stream_rate, plunge_accel = strip_inflow_rates(body, accel, ca.DM(y), flap, flap_rate, root_x, root_z)
        turning = stream * ca.cos(pitch) * body.q * ca.cos(flap)
        pitch_accel = accel[2] * ca.cos(flap) - body.q * ca.sin(flap) * flap_rate
        return plunge_accel + stream_rate * ca.sin(pitch) - turning, ca.repmat(pitch_accel, len(y), 1)

    def reference_speed(self, par: dict) -> float:
        """The airspeed guess: a constant scale of the power's smoothing (the speed is a state here)."""
        return self.airspeed

    def tail(self, par: dict) -> TailNumbers | None:
        """The tail's numbers in the parameter symbols ``par`` (``None`` without a tail)."""
        if self.flight.tail is None:
            return None
        numbers = {n: par[f"flight.tail.{n}"] for n in _TAIL_PARAMETERS}
        return TailNumbers(**numbers, lift_slope=par.get("flight.tail.lift_slope"))

    def wing_loads(self, par: dict, loads: RootLoads) -> tuple[ca.SX, ca.SX, ca.SX]:
        """Both wings' ``(X, Z, M)`` on the body, about the centre of mass (module docstring)."""
        strips = loads.strips
        root_x, root_z = par["flight.wing_root.x"], par["flight.wing_root.z"]
        cos_flap = ca.cos(strips.flap)
        z_strip = strip_height(ca.DM(strips.y), strips.flap, root_z)
        weights = ca.DM(strips.weights)
        up = strips.normal * cos_flap
        force_x = ca.dot(weights, strips.forward)
        force_z = ca.dot(weights, up)
        moment = ca.dot(weights, root_x * up - z_strip * strips.forward + strips.moment * cos_flap)
        return WINGS * force_x, WINGS * force_z, WINGS * moment

    def wing_motion(self, par: dict, mu: ca.SX, r: ca.SX, r_rate: ca.SX, r_accel: ca.SX) -> WingMotion | None:
        """Both wings' mass moments along the wing's coordinates ``r`` (thickness factor ``mu``); None
        for massless wings."""
        if self.wing_mass is None:
            return None
        return wing_motion(self.wing_mass, mu, par["flight.wing_root.x"], par["flight.wing_root.z"], r, r_rate,
                           r_accel, WINGS)

    def equations(self, par: dict, x_block: ca.SX, loads: RootLoads, wing: WingMotion | None = None) -> ca.SX:
        """``(u', w', q', theta_b')`` under the wings' loads, the tail, the body drag and gravity."""
        return self.dynamics(par, x_block, loads, wing)[0]

    def dynamics(self, par: dict, x_block: ca.SX, loads: RootLoads,
                 wing: WingMotion | None = None) -> tuple[ca.SX, ca.SX | None]:
        """The body's rates and, with wings of mass (``wing``), the generalised forces of the body's
        motion and gravity on one wing's coordinates (:func:`~flapocp.model.wing_inertia.frame_forces`)."""
        body = BodyState.of(x_block)
        force_x, force_z, moment = self.external_loads(par, body, loads)
        mass, gravity, inertia = self.flight.mass, self.flight.gravity, par["flight.pitch_inertia"]
        if wing is None:
            return rigid_body_rates(body, force_x, force_z, moment, mass, gravity, inertia), None
        rates, accel_z, q_dot = coupled_body_rates(body, force_x, force_z, moment, mass, gravity, inertia, wing)
        return rates, frame_forces(wing, body, gravity, accel_z, q_dot)

    def flexible_dynamics(self, par: dict, x_block: ca.SX, loads: RootLoads, wing: WingMotion,
                          elastic: ElasticRows) -> tuple[ca.SX, ca.SX, ca.SX]:
        """A flexible wing of mass: the body's rates, the elastic accelerations and one wing's frame
        forces, solved together (:func:`~flapocp.model.wing_inertia.coupled_elastic_rates`)."""
        body = BodyState.of(x_block)
        return coupled_elastic_rates(body, self.external_loads(par, body, loads), self.flight.mass,
                                     self.flight.gravity, par["flight.pitch_inertia"], wing, elastic.unknown,
                                     elastic.free, elastic.inverse, elastic.mu)

    def external_loads(self, par: dict, body: BodyState, loads: RootLoads) -> tuple[ca.SX, ca.SX, ca.SX]:
        """``(X, Z, M)`` on the bird about O: both wings' strips, the body drag and the tail."""
        rho = par["aero.air_density"]
        force_x, force_z, moment = self.wing_loads(par, loads)
        drag_x, drag_z = body_drag(body, rho, self.flight.body_drag_area)
        force_x, force_z = force_x + drag_x, force_z + drag_z
        tail = self.tail(par)
        if tail is not None:
            tail_x, tail_z, tail_m = tail_loads(body, tail, rho)
            force_x, force_z, moment = force_x + tail_x, force_z + tail_z, moment + tail_m
        return force_x, force_z, moment

    def quadratures(self, par: dict, x_block: ca.SX) -> dict[str, ca.SX]:
        """The integrands of :attr:`quadrature_kinds`: ``u cos theta_b - w sin theta_b``,
        ``u sin theta_b + w cos theta_b``, ``theta_b``, ``1/2 rho |v|^3 (C_D S)_body`` and the
        tail's ``1/2 rho |v_t|^3 S C_D`` (0 without a tail)."""
        body = BodyState.of(x_block)
        rho = par["aero.air_density"]
        climb, horizontal = path_rates(body)
        tail = self.tail(par)
        return {"horizontal_speed": horizontal, "climb_rate": climb, "body_pitch": body.theta,
                "body_drag_power": drag_power(rho, self.flight.body_drag_area, body.u, body.w),
                "tail_drag_power": ca.SX(0) if tail is None else tail_drag_power(body, tail, rho)}
