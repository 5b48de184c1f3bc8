"""Where every unknown of the NLP sits, and how the free parameters are scaled.

The bottom of ``ocp/``: plain numbers, no CasADi graph. Two layouts:

- :class:`Layout`, the scaled collocation unknowns ``w`` of one periodic transcription, interval
  by interval ``[X_k, Xc_k1..Xc_kd, Z_{k+1}]``;
- :class:`VectorLayout`, the whole NLP vector ``v = [w; u_0; ...; u_{N-1}; band; variational]``:
  ``w``, then interval k's copy ``u_k`` of the scaled free parameters (``p_i = scale_i u_i``), then
  the mid of a range constraint's band (``ocp.pitch_band``), then the unknowns of a
  spectral-radius constraint. Callers read parts by name (``orbit_part``, ``decision_part``,
  ``band_part``, ``variational_part``), never by slicing offsets themselves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapocp.model.components import ParameterRegistry
from flapocp.model.dynamics import QUADRATURE_NAMES, WingModel
from flapocp.spec import Problem


@dataclass(frozen=True)
class Layout:
    """Where each unknown sits in the scaled vector ``w`` of a transcription."""

    intervals: int
    degree: int
    state_count: int
    quad_count: int

    @property
    def block(self) -> int:
        """Unknowns per interval: X_k, the d collocation states, Z_{k+1}."""
        return self.state_count * (self.degree + 1) + self.quad_count

    @property
    def size(self) -> int:
        """Length of ``w``."""
        return self.intervals * self.block

    def split(self, w: np.ndarray) -> tuple[list, list, list]:
        """``(X[k], Xc[k][j], Z[k+1])`` views of ``w`` (scaled values)."""
        nx, d = self.state_count, self.degree
        starts, colloc, quads = [], [], []
        for k in range(self.intervals):
            base = k * self.block
            starts.append(w[base : base + nx])
            colloc.append([w[base + nx * (j + 1) : base + nx * (j + 2)] for j in range(d)])
            quads.append(w[base + nx * (d + 1) : base + self.block])
        return starts, colloc, quads


@dataclass(frozen=True)
class DecisionParameter:
    """A free scalar of the problem file, ``{min, max, guess}``."""

    path: str
    #: position in the model parameter vector p
    index: int
    lower: float
    upper: float
    guess: float
    #: p = scale * u
    scale: float


def decision_parameters(problem: Problem, parameters: ParameterRegistry) -> tuple[DecisionParameter, ...]:
    """The problem's free scalars, each scaled by ``max(|min|, |max|)`` so that ``|u| <= 1``
    (``parameters``: the model's registry, where each sits in ``p``)."""
    decisions = []
    for path, bounded in problem.free_variables().items():
        scale = max(abs(bounded.min), abs(bounded.max)) or 1.0
        decisions.append(
            DecisionParameter(
                path=path,
                index=parameters.index(path),
                lower=bounded.min,
                upper=bounded.max,
                guess=bounded.guess,
                scale=scale,
            )
        )
    return tuple(decisions)


#: Scale of an averaged angle (a free body's attitude), rad.
ANGLE_SCALE = 0.1


def quadrature_scale(problem: Problem, model: WingModel | None = None) -> np.ndarray:
    """Reference magnitudes of the averaged quantities: 1/2 rho V^2 c b (N) and times V (W); with
    ``model``, its body's own averages too (``quadrature_kinds``: a speed ``V``, an angle
    :data:`ANGLE_SCALE`, a power as the wing's), V the airspeed (under free flight its guess)."""
    rho, speed = problem.value("aero.air_density"), problem.value("aero.airspeed")
    force = max(0.5 * rho * speed**2 * problem.wing.chord * problem.wing.semi_span, 1e-3)
    scales = {"lift": force, "thrust": force, "drag": force}
    wing = [scales.get(name, force * speed) for name in QUADRATURE_NAMES]
    kinds = {} if model is None else model.components.body.quadrature_kinds
    by_kind = {"speed": speed, "angle": ANGLE_SCALE, "power": force * speed}
    return np.array(wing + [by_kind[kind] for kind in kinds.values()])


@dataclass(frozen=True)
class VectorLayout:
    """Offsets of ``v = [w; u_0; ...; u_{N-1}; band; variational]``."""

    #: the collocation unknowns ``w``
    orbit: Layout
    #: free parameters per copy
    decision_count: int
    #: per-interval copies of the free parameters (0 without free parameters)
    copies: int
    #: unknowns of a spectral-radius constraint (0 without one)
    variational_count: int = 0
    #: the band mids of range constraints (``ocp.pitch_band``; 0 without one): before the
    #: variational unknowns, so that a spectral-radius round, which rebuilds the NLP and keeps
    #: ``without_variational(v)``, carries them over
    band_count: int = 0

    @property
    def decision_offset(self) -> int:
        """Index of ``u_0`` in v."""
        return self.orbit.size

    @property
    def band_offset(self) -> int:
        """Index of the first band mid in v."""
        return self.decision_offset + self.decision_count * self.copies

    @property
    def variational_offset(self) -> int:
        """Index of the first variational unknown in v."""
        return self.band_offset + self.band_count

    @property
    def size(self) -> int:
        """Length of v."""
        return self.variational_offset + self.variational_count

    def orbit_part(self, v: np.ndarray) -> np.ndarray:
        """The scaled collocation unknowns ``w`` of ``v``."""
        return np.asarray(v, dtype=float).ravel()[: self.orbit.size]

    def decision_part(self, v: np.ndarray) -> np.ndarray:
        """``u_0``, the first interval's scaled free parameters (all copies are equal)."""
        return np.asarray(v, dtype=float).ravel()[self.decision_offset : self.decision_offset + self.decision_count]

    def band_part(self, v: np.ndarray) -> np.ndarray:
        """The scaled band mids of ``v`` (empty without a range constraint)."""
        return np.asarray(v, dtype=float).ravel()[self.band_offset : self.variational_offset]

    def without_variational(self, v: np.ndarray) -> np.ndarray:
        """``[w; u_0..u_{N-1}; band]``: ``v`` without the spectral-radius unknowns."""
        return np.asarray(v, dtype=float).ravel()[: self.variational_offset]

    def assemble(self, w: np.ndarray, u: np.ndarray, variational: np.ndarray | None = None,
                 band: np.ndarray | None = None) -> np.ndarray:
        """``v`` from ``w``, one copy ``u`` (tiled over the copies), the band mids (zeros if None)
        and the variational unknowns."""
        parts = [np.asarray(w, dtype=float).ravel(), np.tile(np.asarray(u, dtype=float).ravel(), self.copies)]
        if self.band_count:
            parts.append(np.zeros(self.band_count) if band is None else np.asarray(band, dtype=float).ravel())
        if self.variational_count:
            parts.append(np.zeros(self.variational_count) if variational is None else np.asarray(variational, dtype=float).ravel())
        return np.concatenate(parts)
