"""Periodic direct collocation of ``ode(x, p, tau)`` over one cycle, tau in [0, 1).

Radau IIA or Gauss-Legendre collocation (``ca.collocation_points``) on ``N`` uniform intervals
of degree ``d``. Time is scaled by the period ``T = 1 / f``, so ``dx/dtau = T xdot``.
Periodicity is built in: the continuity condition of the last interval returns to ``X_0``.

Cycle averages are *quadrature states*: ``Z_{k+1} = Z_k + h sum_j B_j g(x_kj)``, ``Z_0 = 0``,
``average = Z_N``. Every equation then touches one interval only, so the KKT matrix stays
banded (``../shared/PERFORMANCE.md``: a 30x difference against averages written as grid sums).

All unknowns are scaled: ``x = state_scale * x_hat``, ``Z = quad_scale * Z_hat``; the
collocation equations are divided by ``state_scale`` so their residuals are O(1).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from flapocp.ocp.layout import Layout


@dataclass(frozen=True)
class CollocationScheme:
    """Coefficients of one collocation interval on [0, 1]."""

    #: collocation points tau_1..tau_d (without the start 0)
    points: np.ndarray
    #: derivative matrix: dx/dtau at point j = sum_r derivative[r, j] x_r, r over (0, points)
    derivative: np.ndarray
    #: end value x(1) = sum_r continuity[r] x_r
    continuity: np.ndarray
    #: quadrature weights on the collocation points: int_0^1 g = sum_j quadrature[j] g_j
    quadrature: np.ndarray


@lru_cache(maxsize=None)
def collocation_scheme(degree: int, scheme: str) -> CollocationScheme:
    """Lagrange-basis coefficients for ``degree`` points of ``scheme`` (computed once per pair:
    the numpy polynomial algebra cost ~9 ms a call, paid by every NLP build; the arrays are
    read-only because the cached scheme is shared)."""
    points = np.array(ca.collocation_points(degree, scheme))
    nodes = np.concatenate([[0.0], points])
    derivative = np.zeros((degree + 1, degree + 1))
    continuity = np.zeros(degree + 1)
    for r in range(degree + 1):
        basis = np.poly1d([1.0])
        for s in range(degree + 1):
            if s != r:
                basis *= np.poly1d([1.0, -nodes[s]]) / (nodes[r] - nodes[s])
        continuity[r] = basis(1.0)
        slope = np.polyder(basis)
        derivative[r] = slope(nodes)
    quadrature = np.zeros(degree)
    for j in range(degree):
        # interpolatory weights on the collocation points alone: the Radau / Gauss rule
        basis = np.poly1d([1.0])
        for s in range(degree):
            if s != j:
                basis *= np.poly1d([1.0, -points[s]]) / (points[j] - points[s])
        integral = np.polyint(basis)
        quadrature[j] = integral(1.0) - integral(0.0)
    arrays = (points, np.ascontiguousarray(derivative[:, 1:]), continuity, quadrature)
    for array in arrays:
        array.setflags(write=False)
    return CollocationScheme(*arrays)


@dataclass(frozen=True)
class Transcription:
    """Symbolic periodic collocation: unknowns, equality residuals and cycle averages."""

    layout: Layout
    scheme: CollocationScheme
    #: scaled unknowns
    w: ca.MX
    #: equality constraints (all = 0), interval by interval
    residuals: ca.MX
    #: cycle averages of the quadrature integrands (unscaled)
    averages: ca.MX
    state_scale: np.ndarray
    quad_scale: np.ndarray
    #: the SX Function of one interval's residuals, ``(X_k, Xc_k, X_{k+1}, Z_{k-1}, Z_k, p, T,
    #: tau_k) -> r_k`` (mapped over the intervals in ``residuals``; ``ocp.derivatives`` uses it)
    interval: ca.Function | None = None

    def collocation_times(self) -> np.ndarray:
        """tau of every collocation point, interval by interval, shape (N, d)."""
        n = self.layout.intervals
        return (np.arange(n)[:, None] + self.scheme.points[None, :]) / n

    def states(self, w_value: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Unscaled states at the interval starts (N, nx) and collocation points (N, d, nx)."""
        starts, colloc, _ = self.layout.split(np.asarray(w_value).ravel())
        n, d, nx = self.layout.intervals, self.layout.degree, self.layout.state_count
        x0 = np.array(starts).reshape(n, nx) * self.state_scale
        xc = np.array(colloc).reshape(n, d, nx) * self.state_scale
        return x0, xc

    def cycle_averages(self, w_value: np.ndarray) -> np.ndarray:
        """The numbers of :attr:`averages` at ``w_value``: ``Z_N`` unscaled."""
        return np.asarray(self.layout.split(np.asarray(w_value).ravel())[2][-1]) * self.quad_scale

    def initial_w(self, x_start: np.ndarray, x_colloc: np.ndarray, quad_values: np.ndarray) -> np.ndarray:
        """Scaled ``w`` from unscaled states (N, nx), (N, d, nx) and Z_{k+1} (N, nq)."""
        parts = []
        for k in range(self.layout.intervals):
            parts.append(x_start[k] / self.state_scale)
            for j in range(self.layout.degree):
                parts.append(x_colloc[k, j] / self.state_scale)
            parts.append(quad_values[k] / self.quad_scale)
        return np.concatenate(parts) if parts else np.zeros(0)


def transcribe(
    ode: ca.Function,
    p: ca.MX,
    period: ca.MX,
    intervals: int,
    degree: int,
    scheme: str,
    state_scale: np.ndarray,
    quad_scale: np.ndarray,
) -> Transcription:
    """Collocation equations of ``ode`` with parameters ``p`` (MX).

    ``p`` is one column (the same parameters in every interval) or one column per interval
    (per-interval copies of the decision parameters, see ``ocp.problem``); ``period`` is
    ``T`` (s) as a 1x1 or 1xN expression of the same symbols.

    The equations of one interval are an SX Function mapped over the N intervals, so CasADi
    differentiates one interval once instead of an N-times larger expression graph: building
    the NLP's derivatives no longer grows with N (measured in benchmarks/).
    """
    coeffs = collocation_scheme(degree, scheme)
    nx = ode.size1_in(0)
    nq = ode.size1_out(1)
    layout = Layout(intervals, degree, nx, nq)
    state_scale = np.asarray(state_scale, dtype=float)
    quad_scale = np.asarray(quad_scale, dtype=float)
    p, period = as_mx(p), as_mx(period)
    if p.size2() == 1:
        p = ca.repmat(p, 1, intervals)
    if period.size2() == 1:
        period = ca.repmat(period, 1, intervals)
    w = ca.MX.sym("w", layout.size)
    blocks = ca.reshape(w, layout.block, intervals)  # column k: interval k's unknowns
    starts = blocks[:nx, :]
    colloc = blocks[nx : nx * (degree + 1), :]
    quads = blocks[nx * (degree + 1) :, :]
    next_starts = ca.horzcat(starts[:, 1:], starts[:, :1])  # periodic: after the last comes X_0
    previous_quads = ca.horzcat(ca.MX.zeros(nq, 1), quads[:, :-1])
    interval = _interval_equations(ode, coeffs, intervals, state_scale, quad_scale)
    tau_starts = ca.DM(np.arange(intervals).reshape(1, -1) / intervals)
    residuals = interval.map(intervals)(starts, colloc, next_starts, previous_quads, quads, p, period, tau_starts)
    return Transcription(
        layout=layout,
        scheme=coeffs,
        w=w,
        residuals=ca.vec(residuals),
        averages=quads[:, -1] * quad_scale,
        state_scale=state_scale,
        quad_scale=quad_scale,
        interval=interval,
    )


def as_mx(value: object) -> ca.MX:
    """``value`` as MX: MX as is, numbers (or constant SX) as MX constants."""
    if isinstance(value, ca.MX):
        return value
    if isinstance(value, ca.SX):
        return ca.MX(ca.evalf(value))
    return ca.MX(ca.DM(value))


def _interval_equations(
    ode: ca.Function,
    coeffs: CollocationScheme,
    intervals: int,
    state_scale: np.ndarray,
    quad_scale: np.ndarray,
) -> ca.Function:
    """Residuals of one interval: d collocation blocks, continuity, quadrature (all scaled)."""
    nx, nq, degree = ode.size1_in(0), ode.size1_out(1), coeffs.points.size
    h = 1.0 / intervals
    start = ca.SX.sym("x", nx)
    colloc = ca.SX.sym("xc", nx * degree)
    next_start = ca.SX.sym("x_next", nx)
    previous_quad = ca.SX.sym("z_prev", nq)
    quad = ca.SX.sym("z", nq)
    p = ca.SX.sym("p", ode.size1_in(1))
    period = ca.SX.sym("T")
    tau_start = ca.SX.sym("tau0")
    nodes = [start] + [colloc[j * nx : (j + 1) * nx] for j in range(degree)]
    scale = ca.DM(state_scale) if nx else ca.DM(0, 1)
    rows = []
    increment = ca.SX.zeros(nq)
    for j in range(degree):
        xdot, integrand = ode(scale * nodes[j + 1], p, tau_start + h * coeffs.points[j])
        increment += coeffs.quadrature[j] * integrand
        if nx:
            slope = sum(coeffs.derivative[r, j] * nodes[r] for r in range(degree + 1))
            rows.append(slope - h * period * xdot / scale)
    if nx:
        rows.append(next_start - sum(coeffs.continuity[r] * nodes[r] for r in range(degree + 1)))
    rows.append(quad - previous_quad - h * increment / ca.DM(quad_scale))
    return ca.Function(
        "interval",
        [start, colloc, next_start, previous_quad, quad, p, period, tau_start],
        [ca.vertcat(*rows)],
    )
