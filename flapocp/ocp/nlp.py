"""Assembly of the periodic optimal-control NLP from a problem spec and a wing model.

Unknowns ``v = [w; u_0; ...; u_{N-1}]``: ``w`` the scaled collocation unknowns
(``collocation``), ``u_k`` interval k's copy of the scaled free parameters (``p_i = scale_i
u_i``, ``scale_i = max(|min|, |max|)``), chained by ``u_{k+1} = u_k``. The copies keep every
equation local to one interval: with a single ``u`` shared by all intervals, the Lagrangian
Hessian has dense rows, its star colouring needs O(N) colours and building it grew as N^2
(44 s at N = 160 on the flagship); with copies the KKT matrix is banded. The NLP
parameter vector is the full model parameter vector ``p`` (``model.parameters``); entries
that are decision variables are ignored there, so a sweep over any fixed scalar re-uses the
same solver. With no free parameter and no objective the NLP is square: the periodic orbit
for fixed kinematics (``flapocp evaluate``). Objective and metric constraints are divided
by reference magnitudes so that IPOPT sees O(1) numbers.

Every NLP hands ``nlpsol`` its ``jac_g`` / ``hess_lag`` assembled from one interval's SX
derivatives (``ocp.derivatives``). A ``spectral_radius: {max: r}`` constraint appends
``stability_constraint.spectral_radius_rows``' unknowns and rows last (``v = [w; u; variational]``)
as row families placed the same way (``stability_constraint.spectral_radius_families``).
Without that constraint (or with ``stability=False``) nothing is added. A ``body_pitch_range:
{max: x}`` puts its band's mid before them (``v = [w; u; band; variational]``, ``ocp.pitch_band``).

The built NLP is a :class:`~flapocp.ocp.periodic_nlp.PeriodicNLP`. It is re-used
for another problem of the same structure (:meth:`PeriodicNLP.rebound`):
every entry of ``p``, every bound of a free parameter (or fixing it), and every bound of a metric
constraint (or dropping it) are numbers outside the CasADi graph, so only ``lbv/ubv/lbg/ubg`` and
the labels change. The scaling chosen at build time (free parameters, states, metric references)
stays: it affects IPOPT's path, not the optimum.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from flapocp.model.components import ParameterRegistry
from flapocp.model.dynamics import WingModel
from flapocp.ocp.collocation import Transcription, transcribe
from flapocp.ocp.derivatives import assembled_derivatives
from flapocp.ocp.interval_rows import orbit_interval_rows
from flapocp.ocp.layout import DecisionParameter, VectorLayout, decision_parameters, quadrature_scale
from flapocp.ocp.metric_rows import (
    ConstraintRows,
    add_band_rows,
    add_metric_rows,
    add_power_floor_row,
    add_pointwise_rows,
    objective_expression,
)
from flapocp.ocp.metrics import orbit_metrics, state_ranges
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.ocp.pitch_band import PitchBand, pitch_band
from flapocp.ocp.prescribed import (
    anchor_bounds,
    first_harmonic_amplitude,
    fixed_motion_bounds,
    prescribed_row_bounds,
    trajectory_of,
)
from flapocp.ocp.stability_constraint import SpectralRadiusRows, spectral_radius_families, spectral_radius_rows
from flapocp.spec import Problem


def build_nlp(
    problem: Problem,
    model: WingModel,
    free: bool = True,
    metric_scale: dict[str, float] | None = None,
    state_scale: np.ndarray | None = None,
    similarity: np.ndarray | None = None,
    modes: int | None = None,
    stability: bool = True,
    leading: int = 1,
) -> PeriodicNLP:
    """The NLP of ``problem``; with ``free=False`` the square periodic-orbit system.

    ``metric_scale`` gives reference magnitudes of the objective and constrained metrics
    (for example their values at the guess); missing entries default to 1. ``state_scale``
    replaces the model's nominal state magnitudes (for example the guess orbit's amplitudes).
    ``similarity`` is the basis ``Q`` of the spectral-radius bound (``stability_constraint.modal_similarity``
    of the start orbit's scaled monodromy); identity if omitted; ``modes`` how many of its
    leading columns the variational equations propagate (default all: a guaranteed bound);
    ``leading`` the number of multipliers of top modulus there (``stability_constraint.matrix_power_bound``).
    Both only matter with a ``spectral_radius`` constraint; without one (or with
    ``stability=False``, which drops it) the NLP has no extra unknown or row.
    """
    decisions = decision_parameters(problem, model.parameters) if free else ()
    p_nlp = ca.MX.sym("p_model", len(model.parameters))
    copies = problem.discretization.intervals if decisions else 0
    u = ca.MX.sym("u", len(decisions), copies)
    p_intervals, period = _interval_parameters(p_nlp, u, decisions, copies, model.parameters)
    transcription = _transcribe(problem, model, p_intervals, period, state_scale)
    p_expr = p_intervals[:, 0]
    metrics = orbit_metrics(
        transcription.averages, p_expr, problem.power_model, model, _flap_amplitude(model, transcription), problem.flight,
    )
    metrics.update(state_ranges(model, transcription))
    v = ca.vertcat(transcription.w, ca.vec(u))
    band = pitch_band(problem, model, v.numel()) if free else None
    v = v if band is None else ca.vertcat(v, band.unknowns)
    scale = metric_scale or {}
    rows, objective, (sign, objective_reference) = _orbit_rows(
        problem, model, transcription, decisions, metrics, v, p_nlp, scale, free
    )
    add_band_rows(rows, problem, band, transcription, v, p_nlp, scale)
    chain_start = rows.count
    _add_chain_rows(rows, u, decisions)
    spectral = _spectral_rows(problem, model, transcription, p_intervals, period, similarity, modes, leading) \
        if free and stability else None
    if free:
        add_metric_rows(rows, metrics, problem, model, p_expr, scale)
        add_power_floor_row(rows, metrics, problem, scale)
    v, derivatives = _derivatives(rows, transcription, decisions, spectral, v, p_nlp, objective,
                                  free and problem.solver.compile, problem.solver.threads)
    lbv, ubv = _variable_bounds(problem, model, transcription, decisions, copies, spectral, free, band)
    lbg, ubg = rows.bounds()
    # collocated free kinematics: controls, phase anchor, or the fixed motion of the orbit system
    prescribed_row_bounds(model, transcription, lbg, ubg, square=not free)
    names = tuple(metrics)
    return PeriodicNLP(
        problem=problem,
        model=model,
        transcription=transcription,
        decisions=decisions,
        layout=VectorLayout(transcription.layout, len(decisions), copies, 0 if spectral is None else spectral.unknowns.numel(),
                            band_count=0 if band is None else 1),
        v=v,
        p_nlp=p_nlp,
        objective=objective,
        constraints=ca.vertcat(*rows.expressions),
        lbg=lbg,
        ubg=ubg,
        lbv=lbv,
        ubv=ubv,
        constraint_labels=rows.labels,
        metric_function=ca.Function("metrics", [v, p_nlp], [metrics[name] for name in names], ["v", "p"], list(names)),
        metric_names=names,
        stability_rows=spectral,
        derivatives=derivatives,
        bounded_rows=tuple(rows.bounded),
        trim_rows=tuple(rows.trim),
        objective_sign=sign,
        objective_reference=objective_reference,
        chain_start=chain_start,
        square=not free,
        band=band,
    )


def _interval_parameters(
    p_nlp: ca.MX, u: ca.MX, decisions: tuple[DecisionParameter, ...], copies: int, parameters: ParameterRegistry
) -> tuple[ca.MX, ca.MX]:
    """Interval k's model parameters (one column per copy: ``p_nlp`` with the free entries
    ``scale * u_k``; one column without copies) and its period ``T = 1 / f``."""
    param_rows = [ca.repmat(p_nlp[i], 1, max(copies, 1)) for i in range(len(parameters))]
    for i, decision in enumerate(decisions):
        param_rows[decision.index] = decision.scale * u[i, :]
    p_intervals = ca.vertcat(*param_rows)
    return p_intervals, 1.0 / p_intervals[parameters.index("kinematics.frequency"), :]


def _transcribe(
    problem: Problem, model: WingModel, p_intervals: ca.MX, period: ca.MX, state_scale: np.ndarray | None
) -> Transcription:
    """The collocation of the model's ``ode`` on the problem's grid."""
    disc = problem.discretization
    return transcribe(
        model.ode, p_intervals, period, disc.intervals, disc.degree, disc.scheme,
        model.state_scale if state_scale is None else state_scale, quadrature_scale(problem, model), model.parameters,
    )


def _orbit_rows(
    problem: Problem,
    model: WingModel,
    transcription: Transcription,
    decisions: tuple[DecisionParameter, ...],
    metrics: dict,
    v: ca.MX,
    p_nlp: ca.MX,
    scale: dict[str, float],
    free: bool,
) -> tuple[ConstraintRows, ca.MX, tuple[float, float]]:
    """The interval families first (collocation residuals, pointwise rows; ``ConstraintRows``
    wants them first), the objective and its ``(sign, reference)``."""
    rows = ConstraintRows()
    zeros = np.zeros(transcription.residuals.numel())
    rows.add(transcription.residuals, zeros, zeros, residual_labels(model, transcription),
             family=orbit_interval_rows(transcription, decisions))
    add_pointwise_rows(rows, metrics, problem, model, transcription, decisions, v, p_nlp, scale, free)
    if free and problem.objective is not None:
        objective, sign, reference = objective_expression(problem, metrics, scale)
        return rows, objective, (sign, reference)
    return rows, ca.MX(0), (1.0, 1.0)


def _spectral_rows(
    problem: Problem,
    model: WingModel,
    transcription: Transcription,
    p_intervals: ca.MX,
    period: ca.MX,
    similarity: np.ndarray | None,
    modes: int | None,
    leading: int,
) -> SpectralRadiusRows | None:
    """The rows of the problem's ``spectral_radius: {max: r}`` constraint (None without one)."""
    bound = dict(problem.constraints).get("spectral_radius")
    if bound is None:
        return None
    return spectral_radius_rows(
        model.ode, transcription, p_intervals, period, bound.max, similarity, model.state_names, modes, leading=leading,
    )


def _add_chain_rows(rows: ConstraintRows, u: ca.MX, decisions: tuple[DecisionParameter, ...]) -> None:
    """``u_{k+1} - u_k = 0``, copy by copy, decision by decision (nothing with < 2 copies)."""
    copies = u.size2()
    if copies > 1:
        chain = ca.vec(u[:, 1:] - u[:, :-1])
        rows.add(chain, np.zeros(chain.numel()), np.zeros(chain.numel()),
                 [f"copy of {d.path}, interval {k + 2}" for k in range(copies - 1) for d in decisions])


def _derivatives(
    rows: ConstraintRows,
    transcription: Transcription,
    decisions: tuple[DecisionParameter, ...],
    spectral: SpectralRadiusRows | None,
    v: ca.MX,
    p_nlp: ca.MX,
    objective: ca.MX,
    compile_code: bool,
    threads: int = 1,
) -> tuple[ca.MX, dict[str, ca.Function]]:
    """All unknowns and ``nlpsol``'s ``jac_g`` / ``hess_lag`` (``ocp.derivatives``): the interval
    families from one interval's SX derivatives, every later row CasADi's MX derivatives, and the
    spectral-radius rows, appended last to ``v`` and to ``rows``, as trailing families.

    ``compile_code`` (``solver.compile``): the optimisation NLP only; the square orbit system
    converges in a few iterations, too few to win back even a warm cache's key
    (docs/performance.md). ``threads`` (``solver.threads``): the interval derivatives' maps."""
    other = ca.vertcat(*rows.expressions[len(rows.families):])
    trailing = ()
    if spectral is not None:
        # v = [w; u_0..u_{N-1}; variational unknowns], g = [...; variational rows; bound row]
        trailing = spectral_radius_families(spectral, transcription, decisions, v.numel())
        v = ca.vertcat(v, spectral.unknowns)
        rows.add(spectral.rows, spectral.lower, spectral.upper, spectral.labels)
    return v, assembled_derivatives(rows.families, v, p_nlp, other, objective, compile_code, trailing, threads)


def _variable_bounds(
    problem: Problem,
    model: WingModel,
    transcription: Transcription,
    decisions: tuple[DecisionParameter, ...],
    copies: int,
    spectral: SpectralRadiusRows | None,
    free: bool,
    band: PitchBand | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """``lbv`` / ``ubv``: free orbit unknowns, the decisions' scaled boxes per copy, a free band mid,
    free variational unknowns; collocated kinematics anchored (free) or fixed (orbit system)."""
    n_w = transcription.layout.size
    lower, upper = [np.full(n_w, -np.inf)], [np.full(n_w, np.inf)]
    lower.append(np.tile([d.lower / d.scale for d in decisions], copies))
    upper.append(np.tile([d.upper / d.scale for d in decisions], copies))
    lower, upper = (lower, upper) if band is None else (lower + [band.lower], upper + [band.upper])
    if spectral is not None:
        lower.append(spectral.lower_unknowns)
        upper.append(spectral.upper_unknowns)
    lbv, ubv = np.concatenate(lower), np.concatenate(upper)
    # the kinematics' hooks: no-ops without motion states
    if free:
        anchor_bounds(model, transcription, lbv, ubv)
    else:
        fixed_motion_bounds(model, transcription, lbv, ubv, lambda: trajectory_of(problem), problem.value("kinematics.frequency"))
    return lbv, ubv


def _flap_amplitude(model: WingModel, transcription: Transcription) -> str | ca.MX:
    """What the Strouhal numbers take as the flap amplitude: the kinematics' parameter, or (none:
    collocated) the first harmonic's amplitude of the flap states."""
    path = model.kinematics.strouhal_amplitude
    return first_harmonic_amplitude(model, transcription) if path is None else path


def residual_labels(model: WingModel, transcription: Transcription) -> list[str]:
    """Physics names of the collocation residual rows, in their order."""
    layout = transcription.layout
    labels: list[str] = []
    for k in range(layout.intervals):
        for j in range(layout.degree):
            labels += [f"collocation defect, interval {k + 1}, {name}" for name in model.state_names]
        if layout.state_count:
            if k == layout.intervals - 1:
                labels += [f"periodicity of {name}" for name in model.state_names]
            else:
                labels += [f"continuity, interval {k + 1}, {name}" for name in model.state_names]
        labels += [f"cycle average of {name}, interval {k + 1}" for name in model.quadrature_names]
    return labels
