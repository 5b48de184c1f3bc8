"""``aero.model: finite_span``: the Theodorsen strips corrected by a lifting line.

The strips' filter input is reduced by the induced angle of Prandtl's lifting line in a few
Glauert modes (:mod:`flapocp.model.lifting_line`), one state per mode after the lag states.
Two options (docs/theory.md §5.5; defaults: the model above): ``aero.shed_wake: finite_span``
gives every strip its own lag gains, realising Theodorsen's function with the span factor of the
shed sheet (:mod:`flapocp.model.shed_wake`); ``aero.induced_wind: local`` subtracts the induced
angle in the local chordwise wind, ``u_t alpha_i``.
"""

from __future__ import annotations

from functools import cached_property
from typing import Callable

import casadi as ca
import numpy as np

from flapocp.model.aero import AeroCoefficients
from flapocp.model.components.aero import AeroLoads, register_aero_model
from flapocp.model.components.base import StateBlock, StripMotion
from flapocp.model.components.theodorsen import TheodorsenAero, node_stream, wake_speed
from flapocp.model.lifting_line import LiftingLine, lifting_line
from flapocp.model.shed_wake import shed_wake_gains
from flapocp.model.unsteady import (
    LagNodes,
    filter_speed,
    lagrange_matrix,
    speed_sign,
    three_quarter_chord_inflow,
    unsteady_loads,
)


@register_aero_model
class FiniteSpanAero(TheodorsenAero):
    """Theodorsen strips with the lifting line's induced angle (its modes are states)."""

    name = "finite_span"
    label = "the lifting-line strips"
    continuation_from = ("theodorsen", "quasi_steady")
    # issue #26: from the file's guess the finite-span NLP crossed ~3 rad of phase far from
    # feasible (17-72 of 24-104 iterations on 10 perturbed flagships); from the quasi-steady optimum 15-26
    started_from = "quasi_steady"

    @cached_property
    def lifting(self) -> LiftingLine | None:  # type: ignore[override]
        """The lifting line through the strips' Gauss points."""
        return lifting_line(*self.strip_points(), self.wing.chord)

    @cached_property
    def strip_gains(self) -> np.ndarray | None:
        """Per-strip lag gains (strips, lag states) of the finite shed wake; ``None``: Theodorsen's."""
        if self.spec.shed_wake != "finite_span":
            return None
        return shed_wake_gains(self.strip_points()[0], self.wing.semi_span, self.wing.chord, self.approx)

    @property
    def local_wind(self) -> bool:
        """``aero.induced_wind: local``: the induced angle turns the local chordwise wind."""
        return self.spec.induced_wind == "local"

    def states(self, y: np.ndarray, nominal_angle: Callable[[np.ndarray], np.ndarray]) -> StateBlock:
        """The lag states, then the induced-angle modes, scaled as the modes of a wing whose strips
        all carry their largest angle at the 2-D slope."""
        lag = super().states(y, nominal_angle)
        lifting = self.lifting
        names = lifting.state_names()
        scale = lifting.state_scale(np.maximum(nominal_angle(y), 1e-6), 2 * np.pi)
        return StateBlock(owner="aero", names=lag.names + names, scale=np.concatenate([lag.scale, scale]),
                          modes=lag.modes + names)

    def loads(self, motion: StripMotion, states: ca.SX, coeffs: AeroCoefficients) -> AeroLoads:
        """Strip loads without the added mass' acceleration part; rates of the lag and induced states."""
        n_lag = self.lag_count()
        lag, induced = states[:n_lag], states[n_lag:]
        nodes = None if self.node_points is None else self._lag_nodes(motion, coeffs, induced)
        partial = unsteady_loads(motion.plunge_rate, motion.pitch, motion.pitch_rate, lag, coeffs, self.approx, self.a,
                                 self.lifting, induced, nodes, self.strip_gains, self.local_wind,
                                 wake_speed(motion, coeffs))
        return AeroLoads(normal=partial.normal, thrust=partial.thrust, drag_backward=partial.drag_backward,
                         moment=partial.moment, alpha=partial.alpha_effective,
                         state_rates=ca.vertcat(partial.lag_rate, partial.induced_rate), detail=partial)

    def _lag_nodes(self, motion: StripMotion, coeffs: AeroCoefficients, induced: ca.SX) -> LagNodes:
        """The lag filter's input (less the induced angle, in the local wind with ``local_wind``)
        and speed at the lag nodes, interpolated to the strips (``aero.lag_nodes``)."""
        y_nodes = self.node_points
        plunge_rate, pitch, pitch_rate = motion.at(y_nodes)
        stream = node_stream(motion, coeffs, y_nodes)
        node_wash, node_chordwise = three_quarter_chord_inflow(plunge_rate, pitch, pitch_rate, stream,
                                                               self.wing.chord, self.a)
        node_induced = ca.mtimes(ca.DM(self.lifting.induced_angle_at(y_nodes)), induced)
        if self.local_wind:
            node_induced = node_induced * node_chordwise / stream
        speed = filter_speed(pitch, pitch_rate, stream, coeffs.quarter_chord_offset)
        speed = speed_sign(speed, stream) * speed
        return LagNodes(filter_input=node_wash / stream - node_induced,
                        interpolation=lagrange_matrix(y_nodes, motion.y), speed=speed)
