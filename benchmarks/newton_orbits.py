"""The flexible black box of ``bench_nsga_flexible``: design -> periodic orbit -> metrics, by Newton.

A design is the decision vector of a problem (``flapocp.ocp.layout.decision_parameters``: for the
flagship Young's modulus, frequency, flap amplitude, pitch mean and amplitude, phase). At fixed
decisions the collocation NLP's equality rows (``build_nlp(..., free=False)``: collocation
defects, continuity, periodicity and the quadrature states' rows, 2160 unknowns and rows on the
flagship) are a square system ``g(w, p) = 0``; its root is the periodic orbit flapocp's
optimiser sees at those decisions, and the NLP's own ``metric_function`` gives the metrics at it.
So the black box evaluates the same discretised model as flapocp's front, to the solver's
tolerance, and nothing in it is a cheaper model.

**Why Newton and not ``solve_orbit``** (IPOPT on the square system) or ``ca.rootfinder``: the
square system converges in 3-5 Newton steps from zero and 2-4 from a nearby orbit, and the
Jacobian is the NLP's own assembled ``jac_g`` (``ocp.derivatives``; ~3 ms). What costs is the
sparse LU: scipy's SuperLU with its default COLAMD ordering ~20 ms, with the NATURAL ordering
(the interval-by-interval layout is already nearly banded, only periodicity closes the band) and
threshold pivoting (0.1) ~4 ms, so that is used. The method is a chord (simplified) Newton: a
factor is kept while the residual contracts by ``CONTRACTION`` a step and recomputed only when it
does not, so most steps cost one residual evaluation (~0.4 ms) and one triangular solve (~0.2 ms).
The CasADi Functions are called through their buffers (``Function.buffer``): numpy arrays in
and out, none of the DM conversions that cost as much as the evaluation itself.

**Warm start**: each design starts from the orbit of the nearest design this box has evaluated
(in the decision box scaled to [0, 1]), kept in a ring of the last ``ARCHIVE`` orbits, and with
that design's LU factor when it is one of the last ``FACTORS`` (a factor is ~1.5 MB): NSGA-II's
offspring sit close to their parents, so late generations start next to their solution and
most need no factorisation at all.

**Failures**: a design whose chord Newton does not reach ``TOL`` is retried by full Newton with
backtracking from zero, then by ``flapocp.ocp.orbit.solve_orbit`` (IPOPT); one that fails all
three returns NaN metrics (the caller makes it infeasible) and is counted.
"""

from __future__ import annotations

import time
from collections import Counter

import casadi as ca
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from flapocp.model.dynamics import build_model
from flapocp.ocp.layout import decision_parameters
from flapocp.ocp.nlp import build_nlp
from flapocp.ocp.orbit import solve_orbit
from flapocp.spec import load_problem

#: The orbit is converged when the largest scaled residual row is below this (IPOPT's orbit
#: tolerance is 1e-8 on the same rows; the floor reached in practice is ~1e-14).
TOL = 1e-10
#: Steps of the chord Newton before it gives up, and a step's residual must shrink by at least
#: this factor or the Jacobian is re-factored at the current point.
MAX_STEPS, CONTRACTION = 25, 0.25
#: Orbits kept for warm starts (each 2160 floats on the flagship: 17 kB), and how many of the
#: latest keep their LU factor too.
ARCHIVE, FACTORS = 2000, 200
#: SuperLU's threshold pivoting: a diagonal pivot is kept if it is at least this fraction of the
#: column's largest (1.0: partial pivoting, ~7 ms; 0.1: ~4 ms, residuals ~1e-25 either way).
PIVOT_THRESHOLD = 0.1
#: The metrics the black box returns, in this order.
METRICS = ("efficiency", "net_thrust", "mean_lift", "peak_tip_deflection", "mean_power")


class Buffered:
    """A CasADi Function called on numpy arrays through its buffer: ``f(a, b) -> [outputs]``
    (the output arrays are re-used by the next call: copy what must be kept)."""

    def __init__(self, function: ca.Function) -> None:
        self.function = function
        # the FunctionBuffer must outlive every call of its trigger: kept on self
        self.buffer, self.trigger = function.buffer()
        self.inputs = [np.zeros(function.nnz_in(i)) for i in range(function.n_in())]
        self.outputs = [np.zeros(function.nnz_out(i)) for i in range(function.n_out())]
        for i, array in enumerate(self.inputs):
            self.buffer.set_arg(i, memoryview(array))
        for i, array in enumerate(self.outputs):
            self.buffer.set_res(i, memoryview(array))

    def __call__(self, *args: np.ndarray) -> list[np.ndarray]:
        for array, value in zip(self.inputs, args):
            array[:] = value
        self.trigger()
        return self.outputs


class NewtonOrbits:
    """Metrics of a problem's periodic orbit at any decision vector (module docstring)."""

    def __init__(self, name: str, overrides: dict | None = None) -> None:
        start = time.perf_counter()
        problem = load_problem(name, overrides or {})
        model = build_model(problem)
        self.nlp = build_nlp(problem, model, free=False)
        self.decisions = decision_parameters(problem, model.parameters)
        self.lower = np.array([d.lower for d in self.decisions])
        self.upper = np.array([d.upper for d in self.decisions])
        self.paths = tuple(d.path for d in self.decisions)
        self._index = np.array([d.index for d in self.decisions])
        self._base = model.parameter_values(problem)
        n = self.nlp.layout.size
        if self.nlp.constraints.numel() != n or not np.all(self.nlp.lbg == self.nlp.ubg):
            raise ValueError(f"{name}: the orbit system is not a square system of equations")
        x, p = ca.MX.sym("x", n), ca.MX.sym("p", self._base.size)
        g, jacobian = self.nlp.derivatives["jac_g"](x, p)
        # the Jacobian's nonzeros as one dense vector (CasADi's nonzeros are in CCS order)
        self._jacobian = Buffered(ca.Function("newton_jacobian", [x, p], [g, jacobian.nz[:]]))
        self._residual = Buffered(ca.Function("newton_residual", [self.nlp.v, self.nlp.p_nlp], [self.nlp.constraints]))
        colind, row = jacobian.sparsity().get_ccs()
        self._csc = (np.array(row), np.array(colind), jacobian.sparsity().shape)
        values = self.nlp.metric_function(x, p)
        self._metrics = Buffered(ca.Function("newton_metrics", [x, p],
                                             [ca.vertcat(*[values[self.nlp.metric_names.index(m)] for m in METRICS])]))
        self.reset()
        self.build_s = time.perf_counter() - start

    def reset(self) -> None:
        """Forget every orbit and factor (a new race starts without warm starts) and the counters."""
        self._points = np.empty((0, self.lower.size))
        self._orbits: list[np.ndarray] = []
        self._factors: dict[int, object] = {}
        self._next = 0
        self.counts: Counter = Counter()

    def parameters(self, x: np.ndarray) -> np.ndarray:
        """The model parameter vector at decisions ``x`` (physical units, ``self.paths`` order)."""
        p = self._base.copy()
        p[self._index] = x
        return p

    def _residual_at(self, w: np.ndarray, p: np.ndarray) -> np.ndarray:
        return self._residual(w, p)[0].copy()

    def _factor(self, w: np.ndarray, p: np.ndarray):
        """``(residual, LU of the Jacobian)`` at ``w``."""
        g, nonzeros = self._jacobian(w, p)
        row, colind, shape = self._csc
        matrix = sp.csc_matrix((nonzeros.copy(), row, colind), shape=shape)
        self.counts["factorisations"] += 1
        # NATURAL: the layout is already nearly banded (module docstring)
        return g.copy(), spla.splu(matrix, permc_spec="NATURAL", diag_pivot_thresh=PIVOT_THRESHOLD)

    def chord_newton(self, w: np.ndarray, p: np.ndarray, lu=None) -> tuple[np.ndarray | None, object]:
        """``(root, last factor)`` from ``w`` by chord Newton on ``lu`` (the Jacobian at ``w`` if
        None; re-factored where it stalls); the root is None when it does not converge."""
        g, lu = self._factor(w, p) if lu is None else (self._residual_at(w, p), lu)
        previous = np.inf
        for _ in range(MAX_STEPS):
            residual = np.max(np.abs(g))
            if not np.isfinite(residual):
                return None, lu
            if residual <= TOL:
                return w, lu
            if residual > CONTRACTION * previous:
                g, lu = self._factor(w, p)  # stalled: the Jacobian of this point
            w = w - lu.solve(g)
            self.counts["steps"] += 1
            previous = residual
            g = self._residual_at(w, p)
        return (w if np.max(np.abs(g)) <= TOL else None), lu

    def damped_newton(self, w: np.ndarray, p: np.ndarray) -> np.ndarray | None:
        """Full Newton with backtracking on the largest residual (the first fallback), or None."""
        for _ in range(4 * MAX_STEPS):
            g, lu = self._factor(w, p)
            residual = np.max(np.abs(g))
            if residual <= TOL:
                return w
            step, length = lu.solve(g), 1.0
            trial = w - step
            while length > 1e-4:
                trial = w - length * step
                if np.max(np.abs(self._residual_at(trial, p))) < (1 - 1e-4 * length) * residual:
                    break
                length /= 2
            w = trial
        return None

    def orbit(self, x: np.ndarray) -> np.ndarray | None:
        """The scaled collocation unknowns of the periodic orbit at decisions ``x``, or None."""
        p = self.parameters(x)
        start, lu = self._nearest(x)
        self.counts["reused factors"] += lu is not None
        w, lu = self.chord_newton(start, p, lu)
        if w is None:
            self.counts["damped"] += 1
            w, lu = self.damped_newton(np.zeros(self.nlp.layout.size), p), None
        if w is None:
            self.counts["ipopt"] += 1
            outcome = solve_orbit(self.nlp, p).outcome
            w = self.nlp.layout.orbit_part(outcome.v) if outcome.success else None
        if w is None:
            self.counts["failed"] += 1
            return None
        self._remember(x, w, lu)
        return w

    def metrics(self, x: np.ndarray) -> np.ndarray:
        """``METRICS`` at decisions ``x`` (NaN where no orbit was found)."""
        x = np.asarray(x, dtype=float)
        self.counts["designs"] += 1
        w = self.orbit(x)
        if w is None:
            return np.full(len(METRICS), np.nan)
        return self._metrics(w, self.parameters(x))[0].copy()

    def __call__(self, designs: np.ndarray) -> np.ndarray:
        """``METRICS`` (columns) of every design (rows)."""
        return np.array([self.metrics(x) for x in np.atleast_2d(designs)]).reshape(-1, len(METRICS))

    def _unit(self, x: np.ndarray) -> np.ndarray:
        return (x - self.lower) / (self.upper - self.lower)

    def _nearest(self, x: np.ndarray) -> tuple[np.ndarray, object]:
        """The orbit of the nearest evaluated design and the factor of the nearest design that
        still has one (zero and None before the first)."""
        if not self._orbits:
            return np.zeros(self.nlp.layout.size), None
        distance = np.sum((self._points - self._unit(x)) ** 2, axis=1)
        slots = np.fromiter(self._factors, dtype=int, count=len(self._factors))
        lu = self._factors[int(slots[np.argmin(distance[slots])])] if slots.size else None
        return self._orbits[int(np.argmin(distance))], lu

    def _remember(self, x: np.ndarray, w: np.ndarray, lu) -> None:
        """Keep the orbit (overwriting the oldest once ``ARCHIVE`` are kept) and its factor
        (dropping the oldest factor beyond ``FACTORS``)."""
        if len(self._orbits) < ARCHIVE:
            slot = len(self._orbits)
            self._points = np.vstack([self._points, self._unit(x)])
            self._orbits.append(w)
        else:
            slot = self._next
            self._points[slot], self._orbits[slot] = self._unit(x), w
            self._next = (self._next + 1) % ARCHIVE
        self._factors.pop(slot, None)
        if lu is not None:
            self._factors[slot] = lu  # dicts keep insertion order: the first key is the oldest
            while len(self._factors) > FACTORS:
                del self._factors[next(iter(self._factors))]
