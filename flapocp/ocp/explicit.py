"""The NLP of a wing without dynamic states, on its explicit cycle averages.

A rigid wing under quasi-steady strips has no states (``model.state_count == 0``,
``model.dynamics.build_model``): its loads are explicit functions of ``(p, tau)``, so its cycle
averages are quadratures, not the solution of a differential equation. The collocation NLP
(``ocp.nlp``) still carries them as ``N nq`` quadrature states, with ``N`` copies of the decisions
chained by equality rows; this NLP's unknowns are the scaled decisions ``u`` alone:

    minimise   sign * M_obj(A(u), u) / r_obj
    subject to the pointwise rows (peak root stress, free-kinematics angle limits)   at every tau_kj
               lb/r <= M_i(A(u), u) / r <= ub/r,  trim rows                        (ocp.metric_rows)
    with       A(u) = sum_k S_k(u),   S_k = h sum_j B_j g(p(u), tau_kj)

``g`` is the model's ``ode`` quadrature integrand (lift, thrust, drag, the powers); ``S_k`` is
interval k's share, one SX Function mapped over the intervals (``ca.Function.map``).

**Quadrature: the collocation grid's own nodes and weights**, ``tau_kj = (k + c_j) / N`` and
``h B_j`` (Radau IIA or Gauss-Legendre, ``discretization.scheme``), rather than a separate
Gauss-Legendre rule. The averages are then the collocation's ``Z_N`` term by term (round-off
apart), so both transcriptions of one problem have the same optimum; the peak metrics and the
pointwise rows sit at the same points; and ``discretization.*`` keeps its meaning (the 2N check
halves the same step, ``auto_refine`` refines the same rule).

The built NLP is a :class:`~flapocp.ocp.periodic_nlp.PeriodicNLP` whose layout has no orbit unknowns and
one decision copy (``v = u``), so ``rebound``, IPOPT, the verification and the Solution work on
it unchanged; its derivatives come from one interval's SX derivatives (``ocp.explicit_derivatives``).
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from typing import Sequence

import casadi as ca
import numpy as np

from flapocp.model.dynamics import WingModel
from flapocp.ocp.collocation import Transcription, collocation_scheme
from flapocp.ocp.derivatives import IntervalRows
from flapocp.ocp.explicit_derivatives import explicit_derivatives
from flapocp.ocp.interval_rows import local_parameters, mapped_rows
from flapocp.ocp.layout import DecisionParameter, Layout, VectorLayout, decision_parameters
from flapocp.ocp.metric_rows import (
    POINTWISE_METRICS,
    ConstraintRows,
    add_metric_rows,
    add_pointwise_rows,
    objective_expression,
)
from flapocp.ocp.metrics import orbit_metrics
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.ocp.orbit import metric_scale
from flapocp.spec import Problem


def explicit_applies(model: WingModel, problem: Problem) -> bool:
    """Whether ``problem`` is solved on the explicit averages: a model without states and at
    least one decision variable (without one there is nothing for IPOPT to choose)."""
    return model.state_count == 0 and bool(problem.free_variables())


def explicit_grid(problem: Problem) -> Transcription:
    """The collocation grid of ``problem`` without unknowns: its layout has no states and no
    quadrature states, its scheme gives the nodes and weights of the averages."""
    disc = problem.discretization
    return Transcription(
        layout=Layout(disc.intervals, disc.degree, 0, 0),
        scheme=collocation_scheme(disc.degree, disc.scheme),
        w=ca.MX.sym("w", 0),
        residuals=ca.MX(0, 1),
        averages=ca.MX(0, 1),
        state_scale=np.zeros(0),
        quad_scale=np.zeros(0),
    )


def average_shares(model: WingModel, grid: Transcription, decisions: Sequence[DecisionParameter]) -> IntervalRows:
    """Interval k's share ``h sum_j B_j g(p(u), tau_k + h c_j)`` of the cycle averages, as an
    interval family whose every interval reads the one copy ``u`` (``v = u``)."""
    n, scheme = grid.layout.intervals, grid.scheme
    u, p, tau_start = ca.SX.sym("u", len(decisions)), ca.SX.sym("p", len(model.parameters)), ca.SX.sym("tau0")
    p_local, _ = local_parameters(p, u, decisions, model.parameters)
    share = ca.SX.zeros(model.ode.size1_out(1))
    for weight, point in zip(scheme.quadrature, scheme.points):
        share += weight / n * model.ode(ca.SX(0, 1), p_local, tau_start + point / n)[1]
    function = ca.Function("average_share", [u, p, tau_start], [share], ["z", "p", "tau0"], ["r"])
    return shared_copy(IntervalRows(function, ((),) * n, np.arange(n).reshape(1, -1) / n), len(decisions))


def shared_copy(blocks: IntervalRows, decision_count: int) -> IntervalRows:
    """``blocks`` (whose local unknowns are the decisions, as ``interval_rows.point_rows`` of a
    wing without states builds them) with every interval reading ``v = u``."""
    if blocks.function.size1_in(0) != decision_count:
        raise ValueError("a family of a wing without states reads only the decisions")
    return replace(blocks, index=(tuple(range(decision_count)),) * blocks.intervals)


def build_explicit_nlp(
    problem: Problem,
    model: WingModel,
    parameters: np.ndarray | None = None,
    references: dict[str, float] | None = None,
) -> PeriodicNLP:
    """The explicit-averages NLP of ``problem`` (module docstring).

    ``references`` are the magnitudes that scale the objective and the metric rows; when
    omitted, the metrics at ``parameters`` (default: the problem's guess) give them, floored
    by the physical scale as for the collocation NLP (``orbit.metric_scale``).
    """
    if model.state_count:
        raise ValueError("the explicit averages need a model without states (rigid, quasi-steady)")
    if problem.objective is None:
        raise ValueError("the explicit-averages NLP is an optimisation: the problem needs an objective")
    decisions = decision_parameters(problem, model.parameters)
    n_dec, nq = len(decisions), model.ode.size1_out(1)
    v, p_nlp = ca.MX.sym("u", n_dec), ca.MX.sym("p_model", len(model.parameters))
    grid = replace(explicit_grid(problem), parameters=model.parameters)
    shares = average_shares(model, grid, decisions)
    averages = ca.sum2(ca.reshape(mapped_rows(shares, v, p_nlp), nq, shares.intervals))
    grid = replace(grid, averages=averages)
    # the metrics as SX functions of z = [A; u]: their derivatives are taken once, symbolically
    z, p_sx = ca.SX.sym("z", nq + n_dec), ca.SX.sym("p", len(model.parameters))
    p_local, _ = local_parameters(p_sx, z[nq:], decisions, model.parameters)
    metrics = orbit_metrics(z[:nq], p_local, problem.power_model, model, model.kinematics.strouhal_amplitude,
                            problem.flight)
    place = partial(shared_copy, decision_count=n_dec)
    if references is None or not set(metrics) <= set(references):
        # the metrics at the guess; a peak's only when a constraint scales its rows by it (a warm
        # start's references that lack a metric keep theirs, the guess's fill the rest)
        given = dict(references or {})
        peaks: dict[str, ca.MX] = {}
        if any(metric in POINTWISE_METRICS for metric, _ in problem.constraints):
            add_pointwise_rows(ConstraintRows(), peaks, problem, model, grid, decisions, v, p_nlp, {}, False, place)
        at = model.parameter_values(problem) if parameters is None else np.asarray(parameters, dtype=float)
        guess = _metric_function(metrics, peaks, z, p_sx, averages, v, p_nlp)
        values = guess(v=[at[d.index] / d.scale for d in decisions], p=at)
        references = {**metric_scale({name: float(values[name]) for name in guess.name_out()}, problem), **given}
    rows, peaks = ConstraintRows(), {}
    add_pointwise_rows(rows, peaks, problem, model, grid, decisions, v, p_nlp, references, True, place)
    families = len(rows.families)
    objective, sign, objective_reference = objective_expression(problem, metrics, references)
    add_metric_rows(rows, metrics, problem, model, p_local, references)
    outer_rows = rows.expressions[families:]
    outer = ca.Function("outer", [z, p_sx], [objective, ca.vertcat(*outer_rows) if outer_rows else ca.SX(0, 1)])
    f, g_outer = outer(ca.vertcat(averages, v), p_nlp)
    metric_function = _metric_function(metrics, peaks, z, p_sx, averages, v, p_nlp)
    lbg, ubg = rows.bounds()
    return PeriodicNLP(
        problem=problem,
        model=model,
        transcription=grid,
        decisions=decisions,
        layout=VectorLayout(grid.layout, n_dec, copies=1),
        v=v,
        p_nlp=p_nlp,
        objective=f,
        constraints=ca.vertcat(*[values for _, values in rows.families], g_outer),
        lbg=lbg,
        ubg=ubg,
        lbv=np.array([d.lower / d.scale for d in decisions]),
        ubv=np.array([d.upper / d.scale for d in decisions]),
        constraint_labels=rows.labels,
        metric_function=metric_function,
        metric_names=tuple(metric_function.name_out()),
        derivatives=explicit_derivatives([blocks for blocks, _ in rows.families], shares, outer, v, p_nlp,
                                         problem.solver.threads),
        bounded_rows=tuple(rows.bounded),
        trim_rows=tuple(rows.trim),
        objective_sign=sign,
        objective_reference=objective_reference,
        # one copy of the decisions: no chain rows
        chain_start=rows.count,
        average_function=ca.Function("averages", [v, p_nlp], [averages], ["v", "p"], ["averages"]),
        references=dict(references),
    )


def _metric_function(
    metrics: dict[str, ca.SX], peaks: dict[str, ca.MX], z: ca.SX, p_sx: ca.SX, averages: ca.MX, v: ca.MX, p: ca.MX,
) -> ca.Function:
    """``(v, p) -> every metric``: the cycle-average metrics at ``z = [A(v); v]`` and the peaks."""
    outer = ca.Function("outer_metrics", [z, p_sx], list(metrics.values()))
    values = outer(ca.vertcat(averages, v), p)
    names = [*metrics, *peaks]
    return ca.Function("metrics", [v, p], [*values, *peaks.values()], ["v", "p"], names)
