"""Periodic direct collocation of ``ode(x, p, tau)`` over one cycle, tau in [0, 1).

Radau IIA or Gauss-Legendre collocation (``ca.collocation_points``) on ``N`` uniform intervals
of degree ``d``. Time is scaled by the period ``T = 1 / f``, so ``dx/dtau = T xdot``.
Periodicity is built in: the continuity condition of the last interval returns to ``X_0``.

Cycle averages are *quadrature states*: ``Z_{k+1} = Z_k + h sum_j B_j g(x_kj)``, ``Z_0 = 0``,
``average = Z_N``. Every equation then touches one interval only, so the KKT matrix stays
banded (``../shared/PERFORMANCE.md``: a 30x difference against averages written as grid sums).

All unknowns are scaled: ``x = state_scale * x_hat``, ``Z = quad_scale * Z_hat``; the
collocation equations are divided by ``state_scale`` so their residuals are O(1).

The collocation equations are written once, in :func:`collocation_blocks`. The interval
residual (:func:`interval_residual`) is built on them; ``ocp.floquet`` differentiates that
residual in physical units (:func:`collocation_jacobian`) for the monodromy, and the variational
rows of the spectral-radius constraint are the same blocks of the linearised rates
(:func:`variational_residual`, checked against the residual's Jacobian in
tests/ocp/test_collocation_once.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import casadi as ca
import numpy as np

from flapocp.model.components import ParameterRegistry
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

    @property
    def nodes(self) -> np.ndarray:
        """The interpolation nodes of one interval on [0, 1]: its start and the collocation points."""
        return np.concatenate([[0.0], self.points])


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
    #: :func:`interval_residual` of this grid, ``(X_k, Xc_k, X_{k+1}, Z_{k-1}, Z_k, p, T, tau_k)
    #: -> r_k`` (mapped over the intervals in ``residuals``; ``ocp.interval_rows`` differentiates
    #: it for the NLP, :func:`variational_residual` linearises it for the spectral-radius rows)
    interval: ca.Function | None = None
    #: the model's parameter registry (the names of ``p``), for the row families built on this grid
    parameters: ParameterRegistry | None = None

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
    parameters: ParameterRegistry | None = None,
) -> Transcription:
    """Collocation equations of ``ode`` with parameters ``p`` (MX); ``parameters``: the names of ``p``.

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
    interval = interval_residual(ode, coeffs, intervals, state_scale, quad_scale)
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
        parameters=parameters,
    )


def as_mx(value: object) -> ca.MX:
    """``value`` as MX: MX as is, numbers (or constant SX) as MX constants."""
    if isinstance(value, ca.MX):
        return value
    if isinstance(value, ca.SX):
        return ca.MX(ca.evalf(value))
    return ca.MX(ca.DM(value))


def collocation_blocks(
    nodes: Sequence[ca.SX], rates: Sequence[ca.SX], next_start: ca.SX, coeffs: CollocationScheme
) -> list[ca.SX]:
    """The collocation equations of one interval, the only place they are written.

    ``nodes`` are ``[x_0, x_1 .. x_d]`` (the start and the collocation points), ``rates[j]`` is
    ``h T dx/dt`` at point ``j + 1`` and ``next_start`` is ``X_{k+1}`` (any shape, the same for
    all). Returns the ``d`` blocks ``sum_r C[r,j] x_r - rates[j]`` and the continuity
    ``X_{k+1} - sum_r D_r x_r``: with the orbit's states and ``xdot``
    (:func:`interval_residual`), or with their sensitivities and the linearised ``xdot``
    (:func:`variational_residual`), they are the orbit's and the variational equations'
    collocation.
    """
    degree = len(rates)
    rows = [sum(coeffs.derivative[r, j] * nodes[r] for r in range(degree + 1)) - rates[j] for j in range(degree)]
    rows.append(next_start - sum(coeffs.continuity[r] * nodes[r] for r in range(degree + 1)))
    return rows


def interval_residual(
    ode: ca.Function,
    coeffs: CollocationScheme,
    intervals: int,
    state_scale: np.ndarray,
    quad_scale: np.ndarray,
) -> ca.Function:
    """The collocation residual of one interval: orbit rows of the NLP, and (in physical units)
    what ``ocp.floquet`` differentiates.

    Parameters
    ----------
    ode : casadi.Function
        ``(x, p, tau) -> (xdot, integrands)``, ``xdot`` per second.
    coeffs : CollocationScheme
        The interval's collocation coefficients.
    intervals : int
        ``N``, uniform intervals of ``tau`` (step ``h = 1 / N``).
    state_scale, quad_scale : numpy.ndarray
        ``x = state_scale * x_hat``, ``Z = quad_scale * Z_hat``; ones give the residual in physical
        units (what ``ocp.floquet`` differentiates).

    Returns
    -------
    casadi.Function
        SX ``(x, xc, x_next, z_prev, z, p, T, tau0) -> r`` of the scaled unknowns: ``r`` is the
        ``d`` collocation blocks ``sum_r C[r,j] x_r - h T xdot(x_j) / S`` (``x_0 = X_k``), the
        continuity ``X_{k+1} - sum_r D_r x_r`` (both :func:`collocation_blocks`) and the
        quadrature ``Z_k - Z_{k-1} - h sum_j B_j g_j / quad_scale``: ``nx (d + 1) + nq`` rows.
    """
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
    rates = []
    increment = ca.SX.zeros(nq)
    for j in range(degree):
        xdot, integrand = ode(scale * nodes[j + 1], p, tau_start + h * coeffs.points[j])
        increment += coeffs.quadrature[j] * integrand
        if nx:
            rates.append(h * period * xdot / scale)
    rows = collocation_blocks(nodes, rates, next_start, coeffs) if nx else []
    rows.append(quad - previous_quad - h * increment / ca.DM(quad_scale))
    return ca.Function(
        "interval",
        [start, colloc, next_start, previous_quad, quad, p, period, tau_start],
        [ca.vertcat(*rows)],
        ["x", "xc", "x_next", "z_prev", "z", "p", "T", "tau0"],
        ["r"],
    )


def collocation_jacobian(residual: ca.Function) -> ca.Function:
    """``dG/dXc``: the collocation blocks of :func:`interval_residual` differentiated in the
    collocation states, ``(xc, p, T, tau0) -> (nx d, nx d)`` dense (``ocp.floquet``'s method a).

    The other partials are constants of the scheme (``dG/dX_k = C[0, :] (x) I``, continuity
    ``D_r I``), which ``ocp.floquet`` uses as numbers."""
    symbols = [ca.SX.sym(name, residual.sparsity_in(i)) for i, name in enumerate(residual.name_in())]
    colloc = symbols[1]
    defects = residual(*symbols)[: colloc.numel()]
    return ca.Function(
        "collocation_jacobian", [colloc, *symbols[5:]], [ca.densify(ca.jacobian(defects, colloc))],
        ["xc", "p", "T", "tau0"], ["dG_dXc"],
    )


def variational_residual(
    ode: ca.Function, coeffs: CollocationScheme, intervals: int, state_scale: np.ndarray, columns: int
) -> ca.Function:
    """The collocated variational equations of ``m = columns`` directions on one interval:
    :func:`collocation_blocks` of the sensitivities with the linearised scaled rates.

    ``(xc, p, T, tau0, y (nx m), z (d nx m), y_next (nx m)) -> (d + 1) nx m`` rows, block by block
    (``d`` collocation blocks, then continuity) and each block the column-major ``vec`` of its
    ``nx x m`` matrix: ``sum_r C[r,j] Z_r - h T J_hat(x_j) Z_j`` (``Z_0 = Y_k``, ``J_hat = S^-1 J
    S``) and ``Y_{k+1} - sum_r D_r Z_r``. These are :func:`interval_residual`'s state rows
    linearised in ``(X_k, Xc_k, X_{k+1})`` and applied to ``(Y_k, Z_k, Y_{k+1})`` (collocation and
    linearisation commute; tests/ocp/test_collocation_once.py checks it against CasADi's Jacobian
    of that residual), so ``Y_N`` is the collocation monodromy to round-off. They are not formed as
    that Jacobian times the directions because its round-off differs (``((hT) J S) / S`` against
    ``(hT) (S^-1 J S)``) and moved the soft stable wing's IPOPT path by an iteration.
    """
    nx, degree, m = ode.size1_in(0), coeffs.points.size, columns
    h = 1.0 / intervals
    scale = ca.DM(np.asarray(state_scale, dtype=float))
    x, tau = ca.SX.sym("x_hat", nx), ca.SX.sym("tau")
    p = ca.SX.sym("p", ode.size1_in(1))
    xdot = ode(scale * x, p, tau)[0] / scale
    jacobian = ca.Function("scaled_jacobian", [x, p, tau], [ca.jacobian(xdot, x)])
    xc, period, tau0 = ca.SX.sym("xc", nx * degree), ca.SX.sym("T"), ca.SX.sym("tau0")
    size = nx * m
    y, z, y_next = ca.SX.sym("y", size), ca.SX.sym("z", degree * size), ca.SX.sym("y_next", size)
    nodes = [ca.reshape(y, nx, m)] + [ca.reshape(z[j * size : (j + 1) * size], nx, m) for j in range(degree)]
    rates = [
        h * period * ca.mtimes(jacobian(xc[j * nx : (j + 1) * nx], p, tau0 + h * coeffs.points[j]), nodes[j + 1])
        for j in range(degree)
    ]
    rows = collocation_blocks(nodes, rates, ca.reshape(y_next, nx, m), coeffs)
    return ca.Function(
        "variational_interval", [xc, p, period, tau0, y, z, y_next], [ca.vertcat(*[ca.vec(r) for r in rows])],
        ["xc", "p", "T", "tau0", "y", "z", "y_next"], ["residual"],
    )
