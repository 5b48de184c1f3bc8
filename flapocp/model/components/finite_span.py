"""``aero.model: finite_span``: the Theodorsen strips corrected by a lifting line.

The strips' filter input is reduced by the induced angle of Prandtl's lifting line in a few
Glauert modes (:mod:`flapocp.model.lifting_line`), one state per mode after the lag states.
Options (docs/theory.md §5.5; defaults: the model above): ``aero.shed_wake: finite_span``
gives every strip its own lag gains, realising Theodorsen's function with the span factor of the
shed sheet (:mod:`flapocp.model.shed_wake`); ``aero.induced_wind: local`` subtracts the induced
angle in the local chordwise wind, ``u_t alpha_i``; ``aero.induced_source: circulation`` drives the
lifting line with the strips' circulation ``Gamma_e / (b U) = c_l u_e / U`` instead of ``c_l``;
``aero.shed_deficit: inflow`` (of the strips, :mod:`flapocp.model.inflow_deficit`) tilts the shed deficit
by the inflow angle instead of the pitch.
"""

from __future__ import annotations

from functools import cached_property
from typing import Callable

import numpy as np

from flapocp.model.components.aero import register_aero_model
from flapocp.model.components.base import StateBlock
from flapocp.model.components.theodorsen import TheodorsenAero
from flapocp.model.lifting_line import LiftingLine, lifting_line
from flapocp.model.shed_wake import shed_wake_gains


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
    def strip_gains(self) -> np.ndarray | None:  # type: ignore[override]
        """Per-strip lag gains (strips, lag states) of the finite shed wake; ``None``: Theodorsen's."""
        if self.spec.shed_wake != "finite_span":
            return None
        return shed_wake_gains(self.strip_points()[0], self.wing.semi_span, self.wing.chord, self.approx)

    @property
    def local_wind(self) -> bool:
        """``aero.induced_wind: local``: the induced angle turns the local chordwise wind."""
        return self.spec.induced_wind == "local"

    @property
    def circulation_source(self) -> bool:
        """``aero.induced_source: circulation``: the lifting line is driven by the strips' circulation
        ``Gamma_e / (b U) = c_l u_e / U`` instead of their lift coefficients."""
        return self.spec.induced_source == "circulation"

    def states(self, y: np.ndarray, nominal_angle: Callable[[np.ndarray], np.ndarray]) -> StateBlock:
        """The lag states, then the induced-angle modes, scaled as the modes of a wing whose strips
        all carry their largest angle at the 2-D slope."""
        lag = super().states(y, nominal_angle)
        lifting = self.lifting
        names = lifting.state_names()
        scale = lifting.state_scale(np.maximum(nominal_angle(y), 1e-6), 2 * np.pi)
        return StateBlock(owner="aero", names=lag.names + names, scale=np.concatenate([lag.scale, scale]),
                          modes=lag.modes + names)
