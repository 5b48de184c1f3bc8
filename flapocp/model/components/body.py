"""The body component: what the wing flies on, the strips' inflow and the loads it receives.

Today's body is fixed (:class:`FixedBody`): it flies straight at ``aero.airspeed`` (a parameter,
so it may be a decision variable), has no states, and receives the wing root's loads only through
the cycle-mean trim rows (``constraints: {trim: true}``: the weight and the body's drag shared by
the two wings, :meth:`FixedBody.trim_targets`).

The free-flying body (the longitudinal bird of issue #28,
:class:`~flapocp.model.components.longitudinal.LongitudinalBody`) has the same methods: its
states ``u, w, q, theta_b``, an inflow that differs strip by strip (the body's velocity and pitch
rate seen at each strip's own point) and equations that take the strips' forces and moments
(:class:`StripForces`, with tail, drag and gravity) to the rates of its states.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np

from flapocp.model.components.aero import Inflow
from flapocp.model.components.base import StateBlock, section_value
from flapocp.model.kinematics import RootMotion
from flapocp.spec import Aero, Flight


@dataclass(frozen=True)
class StripForces:
    """One wing's strip loads as the body receives them (per unit span, columns root to tip).

    ``normal`` is the force normal to the wing plane (N/m, up), ``forward`` the force along the
    body's x axis (thrust less the drag's backward part, N/m), ``moment`` the section moment about
    the pitch axis (N m/m, nose up); ``flap`` the root flap angle (rad, tip down positive) that
    tilts the wing plane.
    """

    y: np.ndarray
    weights: np.ndarray
    normal: ca.SX
    forward: ca.SX
    moment: ca.SX
    flap: ca.SX


@dataclass(frozen=True)
class RootLoads:
    """What the wing hands the body: the actuator loads at the root, per wing (N m or N, N m),
    the strips' summed forces (N): the vertical force and the thrust and drag along the flight
    direction, and the strips' loads one by one (what a free body sums about its centre of mass)."""

    actuator: ca.SX
    lift: ca.SX
    thrust: ca.SX
    drag: ca.SX
    strips: StripForces | None = None


@dataclass(frozen=True)
class FixedBody:
    """A body in straight flight at the airspeed ``aero.airspeed``; ``flight`` (mass, body drag)
    gives the trim rows' data when the problem has a flight block."""

    airspeed: float
    flight: Flight | None = None
    name: ClassVar[str] = "body"
    parameters: ClassVar[tuple[str, ...]] = ("aero.airspeed",)
    #: no cycle averages of its own, no state ranges (it has no states)
    quadrature_kinds: ClassVar[dict[str, str]] = {}
    ranges: ClassVar[dict[str, str]] = {}

    @classmethod
    def from_spec(cls, aero: Aero, flight: Flight | None) -> FixedBody:
        """The fixed body of the ``aero`` (airspeed) and ``flight`` sections."""
        return cls(airspeed=section_value(aero, "airspeed"), flight=flight)

    def states(self) -> StateBlock:
        """No states: the body's motion is prescribed."""
        return StateBlock(owner=self.name)

    def inflow(self, par: dict, x_block: ca.SX, y: np.ndarray, root: RootMotion) -> Inflow:
        """The free stream at strips ``y``: the airspeed, alike at every strip (whatever the root motion)."""
        return Inflow(speed=par["aero.airspeed"])

    def reference_speed(self, par: dict) -> ca.SX:
        """The speed that scales the power's smoothing (``assembler.POWER_SMOOTHING``): the airspeed."""
        return par["aero.airspeed"]

    def equations(self, par: dict, x_block: ca.SX, loads: RootLoads) -> ca.SX:
        """Rates of the body's states under the wing's ``loads``: none (the body does not move)."""
        return ca.SX(0, 1)

    def quadratures(self, par: dict, x_block: ca.SX) -> dict[str, ca.SX]:
        """The body's own cycle-average integrands: none."""
        return {}

    def trim_targets(self, density, airspeed) -> tuple[float, object, tuple[str, str]]:
        """Per wing: the weight share ``m g / 2`` (N), the body-drag share ``1/2 rho V^2 (C_D S)_body / 2``
        (an expression of ``density`` and ``airspeed``) and the rows' labels (requires ``flight``)."""
        flight = self.flight
        weight_share = flight.weight / 2
        return weight_share, flight.body_drag(density, airspeed) / 2, (
            f"trim: mean_lift = m g / 2 = {weight_share:g} N",
            f"trim: net_thrust = body drag / 2 (C_D S = {flight.body_drag_area:g} m^2)")
