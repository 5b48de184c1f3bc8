"""``aero.model: theodorsen``: unsteady thin-aerofoil strips with lag states (:mod:`flapocp.model.unsteady`).

States: ``aero.lag_states`` lag states per strip, or per Gauss node with
``0 < aero.lag_nodes < aero.strips`` (the strips interpolate them); the added mass ``rho A``
joins the structural mass in the assembler, and :meth:`TheodorsenAero.with_acceleration` adds the
acceleration part of the loads once the accelerations are known.
"""

from __future__ import annotations

from typing import Callable

import casadi as ca
import numpy as np

from flapocp.model.aero import AeroCoefficients
from flapocp.model.components.aero import AeroLoads, AeroModel, register_aero_model
from flapocp.model.components.base import StateBlock, StripMotion
from flapocp.model.lifting_line import LiftingLine
from flapocp.model.inflow_deficit import inflow_filter_speed
from flapocp.model.structure import ShapeFunctions, gauss_points
from flapocp.model.theodorsen_function import rational_approximation
from flapocp.model.unsteady import (
    LagNodes,
    added_mass_matrix,
    filter_speed,
    lag_state_names,
    lagrange_matrix,
    pitch_axis_position,
    speed_sign,
    three_quarter_chord_inflow,
    unsteady_loads,
    with_added_mass,
)
from flapocp.spec import Aero, Wing


def node_stream(motion: StripMotion, coeffs: AeroCoefficients, y_nodes: np.ndarray) -> ca.SX:
    """The free stream at the lag nodes: a free body's own there (``motion.speed_at``), else the one speed."""
    return coeffs.airspeed if motion.speed_at is None else motion.speed_at(y_nodes)


def wake_speed(motion: StripMotion, coeffs: AeroCoefficients) -> ca.SX:
    """The speed the lifting line's trailing wake convects at: the one free stream of a fixed body,
    or the span mean ``sum_s w_s U_s / sum_s w_s`` of a free body's strip streams (``U_s`` linear in
    ``y``: the Gauss mean is the stream at mid semi-span)."""
    speed = coeffs.airspeed
    if speed.numel() == 1:
        return speed
    return ca.dot(ca.DM(motion.weights), speed) / float(np.sum(motion.weights))


@register_aero_model
class TheodorsenAero(AeroModel):
    """Nonlinear Theodorsen strips (module docstring); :class:`FiniteSpanAero` adds the lifting line."""

    name = "theodorsen"
    label = "the 2-D strips"
    # under free flight every strip's filter, wash, added mass and loads take its own stream
    # (docs/theory.md §11.1); the lifting line's wake convects at the span-mean stream
    strip_inflow = True
    continuation_from = ("quasi_steady",)
    own_power_only = True

    def __init__(self, aero: Aero, wing: Wing) -> None:
        super().__init__(aero, wing)
        self.approx = rational_approximation(aero.lag_states)
        self.lag_nodes = aero.lag_nodes if 0 < aero.lag_nodes < aero.strips else aero.strips
        #: Theodorsen's ``a``: pitch axis aft of mid-chord in semi-chords
        self.a = pitch_axis_position(wing.pitch_axis)

    @property
    def lifting(self) -> LiftingLine | None:
        """The lifting line of the finite-span correction (none for 2-D strips)."""
        return None

    @property
    def node_points(self) -> np.ndarray | None:
        """Spanwise positions of the lag nodes (``None``: the lag states sit at the strips)."""
        return None if self.lag_nodes == self.spec.strips else gauss_points(self.lag_nodes, self.wing.semi_span)[0]

    def states(self, y: np.ndarray, nominal_angle: Callable[[np.ndarray], np.ndarray]) -> StateBlock:
        """Lag states strip by strip (or node by node); scale: the station's largest angle of attack."""
        nodes = self.node_points
        n = self.approx.states
        names = lag_state_names(self.lag_nodes, n, nodes is not None)
        scale = np.repeat(np.maximum(nominal_angle(y if nodes is None else nodes), 1e-6), n)
        return StateBlock(owner="aero", names=names, scale=scale, modes=("aero lag",) * len(names))

    def lag_count(self) -> int:
        """Number of lag states."""
        return self.approx.states * self.lag_nodes

    @property
    def strip_gains(self) -> np.ndarray | None:
        """Per-strip lag gains (strips, lag states); ``None``: Theodorsen's (``FiniteSpanAero``'s option)."""
        return None

    @property
    def local_wind(self) -> bool:
        """Whether the induced angle turns the local chordwise wind (``FiniteSpanAero``'s option)."""
        return False

    @property
    def inflow_deficit(self) -> bool:
        """``aero.shed_deficit: inflow``: the shed deficit normal to the local inflow (both strip models)."""
        return self.spec.shed_deficit == "inflow"

    @property
    def circulation_source(self) -> bool:
        """Whether the strips' circulation, not their lift coefficient, sheds the trailing wake
        (``FiniteSpanAero``'s option)."""
        return False

    def loads(self, motion: StripMotion, states: ca.SX, coeffs: AeroCoefficients) -> AeroLoads:
        """Strip loads without the added mass' acceleration part; rates of the lag (and induced) states."""
        n_lag = self.lag_count()
        lag, induced = states[:n_lag], states[n_lag:]
        lifting = self.lifting
        nodes = None if self.node_points is None else self._lag_nodes(motion, coeffs, induced)
        partial = unsteady_loads(motion.plunge_rate, motion.pitch, motion.pitch_rate, lag, coeffs, self.approx, self.a,
                                 lifting, induced if lifting is not None else None, nodes, self.strip_gains,
                                 self.local_wind, wake_speed(motion, coeffs), self.circulation_source,
                                 self.inflow_deficit)
        return AeroLoads(normal=partial.normal, thrust=partial.thrust, drag_backward=partial.drag_backward,
                         moment=partial.moment, alpha=partial.alpha_effective,
                         state_rates=ca.vertcat(partial.lag_rate, partial.induced_rate), detail=partial)

    def _lag_nodes(self, motion: StripMotion, coeffs: AeroCoefficients, induced: ca.SX) -> LagNodes:
        """The lag filter's input (less the induced angle under finite span, in the local wind with
        :attr:`local_wind`) and speed at the lag nodes, interpolated to the strips (``aero.lag_nodes``)."""
        y_nodes = self.node_points
        plunge_rate, pitch, pitch_rate = motion.at(y_nodes)
        stream = node_stream(motion, coeffs, y_nodes)
        node_wash, node_chordwise = three_quarter_chord_inflow(plunge_rate, pitch, pitch_rate, stream,
                                                               self.wing.chord, self.a)
        node_input = node_wash / stream
        if self.lifting is not None:
            node_induced = ca.mtimes(ca.DM(self.lifting.induced_angle_at(y_nodes)), induced)
            if self.local_wind:
                node_induced = node_induced * node_chordwise / stream
            node_input = node_input - node_induced
        speed = (inflow_filter_speed(node_wash, node_chordwise, pitch_rate, stream, 0.5 * self.wing.chord)
                 if self.inflow_deficit else filter_speed(pitch, pitch_rate, stream, coeffs.quarter_chord_offset))
        speed = speed_sign(speed, stream) * speed
        return LagNodes(filter_input=node_input, interpolation=lagrange_matrix(y_nodes, motion.y), speed=speed)

    def added_mass(self, shapes: ShapeFunctions, weights: np.ndarray) -> np.ndarray | None:
        """Theodorsen's apparent mass of the strips over the generalised coordinates, per unit density."""
        return added_mass_matrix(shapes.plunge, shapes.pitch, weights, self.wing.chord, self.a)

    def with_acceleration(self, loads: AeroLoads, plunge_accel: ca.SX, pitch_accel: ca.SX, pitch: ca.SX,
                          coeffs: AeroCoefficients) -> AeroLoads:
        """``loads`` plus the added mass' acceleration part (normal to the wing plane)."""
        full = with_added_mass(loads.detail, plunge_accel, pitch_accel, pitch, coeffs.air_density, self.wing.chord, self.a)
        return AeroLoads(normal=full.normal, thrust=full.thrust, drag_backward=full.drag_backward, moment=full.moment,
                         alpha=loads.alpha, state_rates=loads.state_rates, detail=full)
