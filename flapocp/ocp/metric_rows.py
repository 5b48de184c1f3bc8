"""The metric rows of an NLP's ``g`` and its objective, shared by both transcriptions.

The periodic collocation NLP (``ocp.nlp.build_nlp``) and the explicit-averages NLP of a wing
without states (``ocp.explicit.build_explicit_nlp``) bound the same metrics the same way; this
module assembles those rows once for both:

- the grid-maximum metrics (``peak_root_stress``, ``peak_tip_deflection``, ``peak_tip_twist``)
  and, under a ``{max: x}`` constraint, their ``N d`` pointwise rows ``-x/r <= q/r <= x/r``;
  the free-kinematics angle limits at every collocation point (``ocp.interval_rows``);
- a range metric's (``spec.metrics.RANGE_METRICS``) ``{max: x}`` as the rows of its band
  (``ocp.pitch_band``, collocation NLP only);
- the cycle-average metric constraints ``lb/r <= M/r <= ub/r`` and the trim rows;
- the objective ``sign * M / r``.

Every row family is given in the caller's unknowns: ``place`` maps the interval blocks of
``interval_rows`` (built for per-interval parameter copies) to where the caller's unknowns sit,
so the explicit NLP, which has one shared copy, re-uses the same families.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Sequence

import casadi as ca
import numpy as np

from flapocp.model.components import kinematics_component
from flapocp.model.dynamics import WingModel
from flapocp.ocp.collocation import Transcription
from flapocp.ocp.derivatives import IntervalRows
from flapocp.ocp.interval_rows import angle_limit_rows, mapped_rows, point_rows
from flapocp.ocp.layout import DecisionParameter
from flapocp.ocp.metrics import trim_rows
from flapocp.ocp.pitch_band import PitchBand, band_rows, band_times
from flapocp.spec import METRIC_UNITS, Bound, Problem
from flapocp.spec.metrics import RANGE_METRICS

#: Metrics that are maxima over the collocation grid: a {max} constraint on one is pointwise rows.
POINTWISE_METRICS = ("peak_root_stress", "peak_tip_deflection", "peak_tip_twist")
#: On the collocation NLP an efficiency objective keeps the mean power above this fraction of
#: its reference (the guess's power, floored by the physical scale); see :func:`add_power_floor_row`.
POWER_FLOOR_FRACTION = 0.1
POWER_FLOOR_LABEL = (f"mean_power >= {POWER_FLOOR_FRACTION:g} of its reference (the guess's, floored by the "
                     "physical power scale): efficiency needs positive power")


@dataclass(frozen=True)
class BoundedRows:
    """Rows of ``g`` whose bounds come from one metric constraint of the problem file."""

    metric: str
    #: first row in ``g`` and number of rows (1 for a cycle average, N d for pointwise rows)
    start: int
    count: int
    #: rows are ``metric / reference``
    reference: float


@dataclass
class ConstraintRows:
    """The rows of ``g`` as they are assembled, in order: expressions, bounds, physics labels.

    Rows added with a ``family`` must come first (``ocp.derivatives`` differentiates them from
    one interval's SX Function; every later row keeps CasADi's own derivatives).
    """

    expressions: list[Any] = field(default_factory=list)
    lower: list[np.ndarray] = field(default_factory=list)
    upper: list[np.ndarray] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    #: the interval families among the rows and their mapped expressions
    families: list[tuple[IntervalRows, ca.MX]] = field(default_factory=list)
    #: the rows of each metric constraint (re-targeted by ``PeriodicNLP.rebound``)
    bounded: list[BoundedRows] = field(default_factory=list)
    #: the trim rows (``metric - target = 0``), priced like the metric constraints
    trim: list[BoundedRows] = field(default_factory=list)

    @property
    def count(self) -> int:
        """Rows so far (the index of the next row)."""
        return len(self.labels)

    def add(
        self,
        expression: Any,
        lower: Sequence[float] | np.ndarray,
        upper: Sequence[float] | np.ndarray,
        labels: Sequence[str],
        family: IntervalRows | None = None,
        metric: tuple[str, float] | None = None,
    ) -> None:
        """Append rows; ``family``: their interval blocks; ``metric``: ``(name, reference)``
        of the constraint that bounds them."""
        if family is not None and len(self.families) != len(self.expressions):
            raise ValueError("interval families must be the first rows of g")
        if metric is not None:
            self.bounded.append(BoundedRows(metric[0], self.count, expression.numel(), metric[1]))
        self.expressions.append(expression)
        self.lower.append(np.asarray(lower, dtype=float).ravel())
        self.upper.append(np.asarray(upper, dtype=float).ravel())
        self.labels += list(labels)
        if family is not None:
            self.families.append((family, expression))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``lbg`` and ``ubg``."""
        if not self.lower:
            return np.zeros(0), np.zeros(0)
        return np.concatenate(self.lower), np.concatenate(self.upper)


def add_pointwise_rows(
    rows: ConstraintRows,
    metrics: dict[str, Any],
    problem: Problem,
    model: WingModel,
    transcription: Transcription,
    decisions: Sequence[DecisionParameter],
    v: ca.MX,
    p_nlp: ca.MX,
    scale: dict[str, float],
    free: bool,
    place: Callable[[IntervalRows], IntervalRows] = lambda blocks: blocks,
) -> None:
    """The grid-maximum metrics into ``metrics``; with ``free``, the pointwise rows of their
    ``{max}`` constraints and of the free-kinematics angle limits into ``rows``."""
    for metric, quantity in peak_quantities(problem, model).items():
        # maxima over the collocation grid (ocp.interval_rows): the metric, and the pointwise
        # rows of a {max: x} constraint on it right after the collocation blocks
        reference = metric_reference(scale, metric)
        blocks = place(point_rows(
            model.outputs, transcription, decisions, lambda out, q=quantity, r=reference: q(out) / r, metric,
        ))
        values = mapped_rows(blocks, v, p_nlp)
        metrics[metric] = ca.mmax(ca.fabs(values)) * reference
        limit = dict(problem.constraints).get(metric) if free else None
        if limit is not None:
            rows.add(values, np.full(values.numel(), -limit.max / reference), np.full(values.numel(), limit.max / reference),
                     pointwise_labels(metric, limit.max, transcription), family=blocks, metric=(metric, reference))
    limits = angle_limits(problem) if free else {}
    if limits:
        # free kinematics: |phi|, theta and the rates bounded at every collocation point
        limit_blocks, lower, upper, labels = angle_limit_rows(model.outputs, transcription, decisions, limits)
        limit_blocks = place(limit_blocks)
        rows.add(mapped_rows(limit_blocks, v, p_nlp), lower, upper, labels, family=limit_blocks)


def add_band_rows(rows: ConstraintRows, problem: Problem, band: PitchBand | None, transcription: Transcription,
                  v: ca.MX, p_nlp: ca.MX, scale: dict[str, float]) -> None:
    """The rows of a range metric's ``{max: x}``, ``|2 (theta_i - m)| <= x`` at every grid point
    (``ocp.pitch_band``; nothing without ``band``), bounded and priced as pointwise rows."""
    if band is None:
        return
    limit, reference = dict(problem.constraints)[band.metric].max, metric_reference(scale, band.metric)
    blocks = band_rows(band, transcription, reference)
    values = mapped_rows(blocks, v, p_nlp)
    rows.add(values, np.full(values.numel(), -limit / reference), np.full(values.numel(), limit / reference),
             pointwise_labels(band.metric, limit, transcription), family=blocks, metric=(band.metric, reference))


def add_metric_rows(rows: ConstraintRows, metrics: dict[str, Any], problem: Problem, model: WingModel, p_expr: Any,
                    scale: dict[str, float]) -> None:
    """The cycle-average metric constraints (not the pointwise ones, not the spectral radius,
    whose rows the collocation NLP appends last) and the trim rows of ``problem``."""
    for metric, bound in problem.constraints:
        if metric in POINTWISE_METRICS or metric in RANGE_METRICS or metric == "spectral_radius":
            continue  # their rows are pointwise (add_pointwise_rows, add_band_rows) or last in g
        reference = metric_reference(scale, metric)
        lower, upper = bound_interval(bound)
        rows.add(metrics[metric] / reference, [lower / reference], [upper / reference], [constraint_label(metric, bound)],
                 metric=(metric, reference))
    if problem.trim:
        # trimmed level flight: the weight and the body's drag shared by the two wings
        body = type(model.components.body).from_spec(problem.aero, problem.flight)
        lift_residual, thrust_residual, trim_labels = trim_rows(metrics, p_expr, model, body)
        for residual, metric, label in zip((lift_residual, thrust_residual), ("mean_lift", "net_thrust"), trim_labels):
            rows.trim.append(BoundedRows(metric, rows.count, 1, metric_reference(scale, metric)))
            rows.add(residual / metric_reference(scale, metric), [0.0], [0.0], [label])


def add_power_floor_row(rows: ConstraintRows, metrics: dict[str, Any], problem: Problem,
                        scale: dict[str, float]) -> None:
    """``<P> / r_P >= POWER_FLOOR_FRACTION`` when :func:`needs_power_floor` (``r_P``: the power's
    reference, the guess's mean power floored by the physical power scale).

    eta = V (T - D) / <P> is defined for positive power only. On the collocation NLP the power
    average is a quadrature state, which infeasible iterates (collocation residuals ~80) can drive
    toward zero: on the flagship with Theodorsen strips the ratio went to -2e7 and IPOPT into
    restoration, 109 iterations instead of 36 with this row, the same optimum (power 25 % of the
    guess's). Where the row binds at IPOPT's optimum, ``ocp.ipopt.without_active_floor`` solves
    again without it, so the floor never decides an answer. Only the unsteady models take it,
    because an inactive row still moves IPOPT's path: on the explicit NLP of a rigid wing it moved
    bird_scale_free_max_efficiency to another local optimum (0.8201 or 0.8165 for 0.8225), on the
    quasi-steady soft stable wing the metrics by 1.7e-5 along a flat direction of its optimum
    (objective within 2e-8); the quasi-steady named problems did not show the blow-up.
    """
    if not needs_power_floor(problem):
        return
    rows.add(metrics["mean_power"] / metric_reference(scale, "mean_power"), [POWER_FLOOR_FRACTION], [np.inf],
             [POWER_FLOOR_LABEL])


def needs_power_floor(problem: Problem) -> bool:
    """Whether the collocation NLP of ``problem`` has the power floor: an efficiency objective,
    unsteady aerodynamics, and no lower (``min`` or ``equal``) bound of its own on mean_power.
    Part of the NLP's structure (``optimal_control.structure_signature``)."""
    bounded = any(metric == "mean_power" and (bound.min is not None or bound.equal is not None)
                  for metric, bound in problem.constraints)
    efficiency = problem.objective is not None and problem.objective.metric == "efficiency"
    return efficiency and problem.aero.model != "quasi_steady" and not bounded


def objective_expression(problem: Problem, metrics: dict[str, Any], scale: dict[str, float]) -> tuple[Any, float, float]:
    """``(sign * M / r, sign, r)`` of the problem's objective (sign -1 to maximise)."""
    sign, metric = problem.objective.sign, problem.objective.metric
    reference = metric_reference(scale, metric)
    return sign * metrics[metric] / reference, sign, reference


def peak_quantities(problem: Problem, model: WingModel) -> dict[str, Callable[[dict[str, ca.SX]], ca.SX]]:
    """The grid-maximum metrics of ``problem``'s wing: name -> its quantity at one collocation
    point from the model's named outputs.

    ``peak_root_stress``: face bending stress 6 M_phi / (c t^2) of the root section (flapping
    wings); ``peak_tip_deflection`` / ``peak_tip_twist``: the elastic tip deflection w(b, t) (m)
    and tip twist (rad) of a flexible wing.
    """
    if not model.kinematics.root_bending:
        return {}
    out: dict[str, Callable[[dict[str, ca.SX]], ca.SX]] = {
        "peak_root_stress": lambda values: values["root_stress"][0],
    }
    if model.matrices.bending_modes:
        out["peak_tip_deflection"] = lambda values: values["tip_deflection"][0]
    if model.matrices.torsion_modes:
        out["peak_tip_twist"] = lambda values: values["tip_twist"][0]
    return out


def angle_limits(problem: Problem) -> dict[str, tuple[float, float]]:
    """``kinematics.limits`` of free kinematics as ``(lower, upper)`` per bounded quantity."""
    return kinematics_component(problem.kinematics).angle_limits()


def pointwise_labels(metric: str, limit: float, transcription: Transcription) -> list[str]:
    """Labels of the N d pointwise rows of ``metric <= limit`` (of a band metric: its rows' points)."""
    unit = METRIC_UNITS.get(metric, "")
    if metric in RANGE_METRICS:
        return [f"{metric} <= {limit:g} {unit}: 2 |theta_b - band mid| <= {limit:g} {unit} at tau = {tau:.4f}"
                for tau in band_times(transcription)]
    n = transcription.layout.intervals
    return [
        f"{metric} <= {limit:g} {unit} at tau = {(k + point) / n:.4f}".replace("  ", " ")
        for k in range(n) for point in transcription.scheme.points
    ]


def metric_reference(scale: dict[str, float], metric: str) -> float:
    """The reference magnitude ``r`` of a metric's rows (1 when unknown or ~0)."""
    value = abs(scale.get(metric, 1.0))
    return value if value > 1e-8 else 1.0


def bound_interval(bound: Bound) -> tuple[float, float]:
    """``(lower, upper)`` of a ``{min, max, equal}`` bound (infinite where absent)."""
    if bound.equal is not None:
        return bound.equal, bound.equal
    lower = -np.inf if bound.min is None else bound.min
    upper = np.inf if bound.max is None else bound.max
    return lower, upper


def constraint_label(metric: str, bound: Bound) -> str:
    """``"mean_lift >= 0.5 N"`` and the like (``"mean_lift (unbounded)"`` without a bound)."""
    unit = METRIC_UNITS.get(metric, "")
    unit = f" {unit}" if unit else ""
    if bound.equal is not None:
        return f"{metric} = {bound.equal:g}{unit}"
    parts = []
    if bound.min is not None:
        parts.append(f"{metric} >= {bound.min:g}{unit}")
    if bound.max is not None:
        parts.append(f"{metric} <= {bound.max:g}{unit}")
    return " and ".join(parts) or f"{metric} (unbounded)"
