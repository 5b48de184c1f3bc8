"""``aero.model: quasi_steady``: the seed's strips (:func:`flapocp.model.aero.quasi_steady_loads`).

No states, no added mass: the loads of each strip follow from its plunge velocity and pitch at
the same instant.
"""

from __future__ import annotations

import casadi as ca

from flapocp.model.aero import AeroCoefficients, quasi_steady_loads
from flapocp.model.components.aero import AeroLoads, AeroModel, register_aero_model
from flapocp.model.components.base import StripMotion


@register_aero_model
class QuasiSteadyAero(AeroModel):
    """Quasi-steady strips: lift normal to the local wind, the seed's stall and drag laws."""

    name = "quasi_steady"
    label = "quasi-steady aerodynamics"
    # every strip's loads follow from its own free stream and plunge rate at the same instant
    strip_inflow = True

    def loads(self, motion: StripMotion, states: ca.SX, coeffs: AeroCoefficients) -> AeroLoads:
        """The seed's strip loads (no states, so no rates)."""
        loads = quasi_steady_loads(motion.plunge_rate, motion.pitch, coeffs)
        return AeroLoads(normal=loads.normal, thrust=loads.thrust, drag_backward=loads.drag_backward,
                         moment=loads.moment, alpha=loads.alpha, state_rates=ca.SX(0, 1), detail=loads)
