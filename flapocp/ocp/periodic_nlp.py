"""The built periodic NLP: its graph (unknowns, rows, objective, derivatives), bounds, labels and
scales, and what reads a point of it (metrics, prices, decisions) or re-bounds it for another
problem of the same structure without a rebuild (:meth:`PeriodicNLP.rebound`).

:mod:`flapocp.ocp.nlp` builds it (``build_nlp``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import casadi as ca
import numpy as np

from flapocp.model.dynamics import WingModel
from flapocp.ocp.collocation import Transcription
from flapocp.ocp.layout import DecisionParameter, VectorLayout
from flapocp.ocp.metric_rows import BoundedRows, bound_interval, constraint_label, pointwise_labels
from flapocp.ocp.pitch_band import PitchBand
from flapocp.ocp.prescribed import fixed_motion_bounds, trajectory_of
from flapocp.ocp.stability_constraint import SpectralRadiusRows
from flapocp.spec import Bound, Problem, price_unit


@dataclass
class PeriodicNLP:
    """The NLP of one problem, built once and solved any number of times."""

    problem: Problem
    model: WingModel
    transcription: Transcription
    decisions: tuple[DecisionParameter, ...]
    #: offsets of every part of ``v``
    layout: VectorLayout
    #: all unknowns (scaled)
    v: ca.MX
    #: NLP parameter: the full model parameter vector p
    p_nlp: ca.MX
    objective: ca.MX
    constraints: ca.MX
    lbg: np.ndarray
    ubg: np.ndarray
    lbv: np.ndarray
    ubv: np.ndarray
    #: physics name of every constraint row
    constraint_labels: list[str]
    #: metrics(v, p_nlp) -> one output per metric name
    metric_function: ca.Function
    metric_names: tuple[str, ...]
    #: the spectral-radius constraint's unknowns and rows (None without that constraint)
    stability_rows: SpectralRadiusRows | None = None
    #: ``jac_g`` / ``hess_lag`` Functions for ``nlpsol`` (``ocp.derivatives``, with a
    #: spectral-radius constraint's families from ``stability_constraint.spectral_radius_families``)
    derivatives: dict = field(default_factory=dict, repr=False)
    #: the rows of every metric constraint (cycle averages and pointwise root stress)
    bounded_rows: tuple[BoundedRows, ...] = ()
    #: the trim rows (``constraints.trim``), one per trimmed metric
    trim_rows: tuple[BoundedRows, ...] = ()
    #: the objective is ``objective_sign * metric / objective_reference``
    objective_sign: float = 1.0
    objective_reference: float = 1.0
    #: first row of the chain rows ``u_{k+1} - u_k = 0`` (copy by copy, decision by decision)
    chain_start: int = 0
    #: IPOPT Functions by option set (``ocp.ipopt.solver_for``), shared by rebound copies
    solver_cache: dict = field(default_factory=dict, repr=False)
    #: every metric reference the NLP was scaled with, where its builder knows them all (the
    #: explicit NLP; empty otherwise: ``OCP`` keeps the collocation NLP's)
    references: dict = field(default_factory=dict, repr=False)
    #: the verification's Functions of this NLP (mapped outputs, the CVODES integrator) by key,
    #: built at the first verification and shared by rebound copies (``ocp.verify``)
    function_cache: dict = field(default_factory=dict, repr=False)
    #: ``(v, p) -> cycle averages`` when they are not quadrature states in ``v`` (the explicit
    #: NLP of a wing without states, ``ocp.explicit``); None: they are ``Z_N``
    average_function: ca.Function | None = field(default=None, repr=False)
    #: the square periodic-orbit system (``free=False``): a collocated motion is fixed to the
    #: problem's trajectory, re-fixed by :meth:`rebound`
    square: bool = False
    #: the band of a range constraint (``ocp.pitch_band``; None without one)
    band: PitchBand | None = None

    def cached(self, key: tuple, build: Callable[[], ca.Function]) -> ca.Function:
        """The Function of :attr:`function_cache` under ``key``, built by ``build`` the first time."""
        if key not in self.function_cache:
            self.function_cache[key] = build()
        return self.function_cache[key]

    def cycle_averages(self, v_value: np.ndarray, p_value: np.ndarray) -> np.ndarray:
        """The cycle averages of the quadrature integrands (unscaled) at a point."""
        if self.average_function is not None:
            return np.array(self.average_function(v_value, p_value)).ravel()
        return self.transcription.cycle_averages(self.layout.orbit_part(v_value))

    def constraint_prices(self, lam_g: np.ndarray) -> dict[str, dict[str, Any]]:
        """d(objective metric)/d(bound) of every metric constraint, from IPOPT's multipliers,
        keyed by constraint and side (``mean_lift.min``, ``peak_tip_deflection.max``,
        ``trim.mean_lift``): ``{"metric", "side", "bound", "price", "unit"}``.

        IPOPT minimises ``f = s M / r_f`` subject to ``g = M_i / r_i``; the sensitivity of the
        optimum to an active bound ``b`` of ``g`` is ``-lambda``, so
        ``dM/dM_i = -s lambda r_f / r_i`` (zero for an inactive constraint). The ``N d``
        pointwise rows of ``|q| <= x`` move together with ``x`` (the upper bounds up, the lower
        ones down), so their price is ``-s r_f sum |lambda_k| / r``. A trim row prices its
        target (the weight share, the body-drag share).
        """
        lam = np.asarray(lam_g).ravel()
        objective = self.problem.objective.metric if self.problem.objective is not None else None
        scale = -self.objective_sign * self.objective_reference
        prices: dict[str, dict[str, Any]] = {}
        written = dict(self.problem.constraints)  # the bounds as the problem file gives them
        for rows in self.bounded_rows:
            lower, upper = self.lbg[rows.start], self.ubg[rows.start]
            if not (np.isfinite(lower) or np.isfinite(upper)):
                continue  # a constraint dropped by rebound (both bounds infinite) has no price
            block = lam[rows.start : rows.start + rows.count]
            if rows.count > 1:  # pointwise |q| <= x
                side, bound, price = "max", float(upper * rows.reference), float(scale * np.sum(np.abs(block)) / rows.reference)
            else:
                side = "equal" if lower == upper else "min" if not np.isfinite(upper) else (
                    "max" if not np.isfinite(lower) or block[0] > 0 else "min")
                bound = float((upper if side == "max" else lower) * rows.reference)
                price = float(scale * block[0] / rows.reference)
            if rows.metric in written and getattr(written[rows.metric], side) is not None:
                bound = float(getattr(written[rows.metric], side))
            prices[f"{rows.metric}.{side}"] = {"metric": rows.metric, "side": side, "bound": bound, "price": price,
                                               "unit": price_unit(objective, rows.metric)}
        for rows in self.trim_rows:
            prices[f"trim.{rows.metric}"] = {"metric": rows.metric, "side": "equal", "bound": None,
                                             "price": float(scale * lam[rows.start] / rows.reference),
                                             "unit": price_unit(objective, rows.metric)}
        return prices

    def unscale_decisions(self, v_value: np.ndarray) -> dict[str, float]:
        """Free parameters (physical units) by dotted path, clipped to their bounds.

        IPOPT may return a variable a hair (~1e-9) outside a bound; the clip keeps reported
        values inside the problem file's range. A decision fixed by :meth:`rebound` is not
        reported (it is not a variable of that problem).
        """
        u, free = self.layout.decision_part(v_value), self.problem.free_variables()
        return {
            d.path: float(np.clip(d.scale * u[i], d.lower, d.upper))
            for i, d in enumerate(self.decisions)
            if d.lower < d.upper or d.path in free
        }

    def full_parameters(self, v_value: np.ndarray, p_value: np.ndarray) -> np.ndarray:
        """The model parameter vector at a solution (free entries from v)."""
        p = np.array(p_value, dtype=float)
        u = self.layout.decision_part(v_value)
        for i, d in enumerate(self.decisions):
            p[d.index] = float(np.clip(d.scale * u[i], d.lower, d.upper))
        return p

    def metrics(self, v_value: np.ndarray, p_value: np.ndarray) -> dict[str, float]:
        """Metric values at a point."""
        values = self.metric_function(v_value, p_value)
        return {name: float(values[i]) for i, name in enumerate(self.metric_names)}

    def initial_v(self, w_value: np.ndarray, variational: np.ndarray | None = None) -> np.ndarray:
        """Unknowns from collocation values, the free parameters at their guesses and (with a
        spectral-radius constraint) the variational unknowns (``stability_constraint.variational_start``)."""
        band = None if self.band is None else self.band.start(self.transcription, w_value)  # centred on the orbit
        return self.layout.assemble(w_value, [d.guess / d.scale for d in self.decisions], variational, band)

    def rebound(self, problem: Problem) -> PeriodicNLP:
        """This NLP for ``problem``, a problem of the same structure (module docstring).

        Free parameters of ``problem`` must be among this NLP's, its metric constraints among
        those built; a decision fixed in ``problem`` gets ``lbv = ubv``, a constraint it drops
        infinite bounds. The symbolic graph and IPOPT Functions are shared, not rebuilt.
        """
        free = problem.free_variables()
        decisions = []
        for d in self.decisions:
            if d.path in free:
                box = free[d.path]
                decisions.append(replace(d, lower=box.min, upper=box.max, guess=box.guess))
            else:
                value = problem.value(d.path)
                decisions.append(replace(d, lower=value, upper=value, guess=value))
        missing = set(free) - {d.path for d in decisions}
        if missing and self.decisions:
            raise ValueError(f"not free in the built NLP: {', '.join(sorted(missing))}")
        lbv, ubv = self.lbv.copy(), self.ubv.copy()
        layout = self.layout
        for copy in range(layout.copies):
            for i, d in enumerate(decisions):
                lbv[layout.decision_offset + copy * layout.decision_count + i] = d.lower / d.scale
                ubv[layout.decision_offset + copy * layout.decision_count + i] = d.upper / d.scale
        lbg, ubg, labels = self.lbg.copy(), self.ubg.copy(), list(self.constraint_labels)
        # a fixed decision's copies are all fixed: its chain rows u_{k+1} - u_k = 0 would be
        # 0 = 0 rows without variables (IPOPT removes fixed variables); make them free rows
        for i, d in enumerate(decisions):
            if d.lower == d.upper:
                rows = self.chain_start + i + layout.decision_count * np.arange(max(layout.copies - 1, 0))
                lbg[rows], ubg[rows] = -np.inf, np.inf
        if self.square:  # a no-op without motion states
            fixed_motion_bounds(self.model, self.transcription, lbv, ubv, lambda: trajectory_of(problem),
                                problem.value("kinematics.frequency"))
        constraints = dict(problem.constraints)
        for rows in self.bounded_rows:
            bound = constraints.get(rows.metric, Bound())
            lower, upper = bound_interval(bound)
            span = slice(rows.start, rows.start + rows.count)
            if rows.count == 1:
                lbg[span], ubg[span] = lower / rows.reference, upper / rows.reference
                labels[rows.start] = constraint_label(rows.metric, bound)
            else:  # pointwise |sigma| <= s
                lbg[span], ubg[span] = -upper / rows.reference, upper / rows.reference
                labels[span] = pointwise_labels(rows.metric, upper, self.transcription)
        return replace(
            self, problem=problem, decisions=tuple(decisions), lbv=lbv, ubv=ubv, lbg=lbg, ubg=ubg,
            constraint_labels=labels,
        )
