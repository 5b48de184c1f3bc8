"""The body component: what the wing flies on, the strips' inflow and the loads it receives.

Today's body is fixed (:class:`FixedBody`): it flies straight at ``aero.airspeed`` (a parameter,
so it may be a decision variable), has no states, and receives the wing root's loads only through
the cycle-mean trim rows (``constraints: {trim: true}``: the weight and the body's drag shared by
the two wings, :meth:`FixedBody.trim_targets`).

A free-flying body (the longitudinal bird of issue #28) is one more class with the same methods:
its :meth:`states` (``u, w, q, theta_b``), an :meth:`inflow` that differs strip by strip (the
body's velocity and pitch rate seen at each strip's own point), and :meth:`equations` that take
the root's forces and moments (with tail, drag and gravity) to the rates of its states.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np

from flapocp.model.components.aero import Inflow
from flapocp.model.components.base import StateBlock, section_value
from flapocp.spec import Aero, Flight


@dataclass(frozen=True)
class RootLoads:
    """What the wing hands the body: the actuator loads at the root, per wing (N m or N, N m)
    and the strips' summed forces (N): the vertical force and the thrust and drag along the flight
    direction."""

    actuator: ca.SX
    lift: ca.SX
    thrust: ca.SX
    drag: ca.SX


@dataclass(frozen=True)
class FixedBody:
    """A body in straight flight at the airspeed ``aero.airspeed``; ``flight`` (mass, body drag)
    gives the trim rows' data when the problem has a flight block."""

    airspeed: float
    flight: Flight | None = None
    name: ClassVar[str] = "body"
    parameters: ClassVar[tuple[str, ...]] = ("aero.airspeed",)

    @classmethod
    def from_spec(cls, aero: Aero, flight: Flight | None) -> FixedBody:
        """The fixed body of the ``aero`` (airspeed) and ``flight`` sections."""
        return cls(airspeed=section_value(aero, "airspeed"), flight=flight)

    def states(self) -> StateBlock:
        """No states: the body's motion is prescribed."""
        return StateBlock(owner=self.name)

    def inflow(self, par: dict, x_block: ca.SX, y: np.ndarray) -> Inflow:
        """The free stream at strips ``y``: the airspeed, alike at every strip."""
        return Inflow(speed=par["aero.airspeed"])

    def equations(self, par: dict, x_block: ca.SX, loads: RootLoads) -> ca.SX:
        """Rates of the body's states under the wing's ``loads``: none (the body does not move)."""
        return ca.SX(0, 1)

    def trim_targets(self, density, airspeed) -> tuple[float, object, tuple[str, str]]:
        """Per wing: the weight share ``m g / 2`` (N), the body-drag share ``1/2 rho V^2 (C_D S)_body / 2``
        (an expression of ``density`` and ``airspeed``) and the rows' labels (requires ``flight``)."""
        flight = self.flight
        weight_share = flight.weight / 2
        return weight_share, flight.body_drag(density, airspeed) / 2, (
            f"trim: mean_lift = m g / 2 = {weight_share:g} N",
            f"trim: net_thrust = body drag / 2 (C_D S = {flight.body_drag_area:g} m^2)")
