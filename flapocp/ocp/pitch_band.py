"""A range metric as smooth rows: ``constraints.body_pitch_range: {max: x}`` of a free body.

``body_pitch_range`` is ``max - min`` of the body attitude ``theta_b`` over the cycle
(``ocp.metrics.state_ranges``): not differentiable where the extremes move from one point to
another. The bound is written as a band instead: one NLP unknown ``m``, the band's mid (scaled
by ``layout.ANGLE_SCALE``), and at every point of the grid the row

    -x / r  <=  2 (theta_b(t_i) - m) / r  <=  x / r        (r the metric's reference)

so that the rows hold for some ``m`` exactly when the range at the grid points is <= x; written
with the factor 2 they are the pointwise rows of a ``peak_*`` metric (``|q| <= x``), so
``PeriodicNLP.rebound`` moves their bounds and ``constraint_prices`` prices them unchanged. The
grid points are the nodes of every interval's polynomial: its collocation points, and its start
where that is not the previous interval's last collocation point (Gauss-Legendre; Radau IIA ends
on tau = 1, so its starts repeat the points and would only add dependent rows).

The rows are one interval family (``ocp.derivatives``: the interval's nodes of ``theta_b`` and
``m``); they are linear, so they add nothing to the Hessian, and the Jacobian one column, ``m``'s.

Between the points the polynomials may reach beyond the band: the reported metric samples
them finer (``RANGE_SAMPLES`` per interval), and :func:`band_verification` says by how much it
exceeds the bound (``verification.pitch_excess_between_points``, rad; <= 0: it holds there too),
as ``limit_excess_between_points`` does for the angle limits of free kinematics, beside the range
at the grid points that the rows bound (``verification.pitch_range_at_points``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from flapocp.model.dynamics import WingModel
from flapocp.ocp.collocation import Transcription
from flapocp.ocp.derivatives import IntervalRows
from flapocp.ocp.layout import ANGLE_SCALE
from flapocp.spec import Problem

#: The verification entries of a band (rad): the range at the rows' grid points, and the reported
#: metric (sampled between them) minus the bound.
AT_POINTS_KEY = "pitch_range_at_points"
EXCESS_KEY = "pitch_excess_between_points"


@dataclass(frozen=True)
class PitchBand:
    """The band of one range metric's ``{max}`` constraint: its unknown and where it reads."""

    #: the range metric (``LongitudinalBody.ranges``) and the state whose range it is
    metric: str
    state_index: int
    #: position of ``m`` (scaled: ``m = ANGLE_SCALE * v[column]``) in ``v``
    column: int
    #: the symbol of ``m``, appended to ``v`` by ``build_nlp``
    unknowns: ca.MX

    @property
    def lower(self) -> np.ndarray:
        """``m`` is free."""
        return np.full(1, -np.inf)

    @property
    def upper(self) -> np.ndarray:
        """``m`` is free."""
        return np.full(1, np.inf)

    def values_at_points(self, transcription: Transcription, w: np.ndarray) -> np.ndarray:
        """The state at every grid point of the rows (unscaled), interval by interval."""
        starts, colloc = transcription.states(w)
        nodes = np.concatenate([starts[:, None, :], colloc], axis=1)[:, :, self.state_index]
        return nodes[:, band_nodes(transcription)].ravel()

    def start(self, transcription: Transcription, w: np.ndarray) -> np.ndarray:
        """The scaled ``m`` that centres the band on the orbit ``w`` (a start of IPOPT)."""
        values = self.values_at_points(transcription, w)
        return np.array([0.5 * (values.max() + values.min()) / ANGLE_SCALE]) if values.size else np.zeros(1)


def pitch_band(problem: Problem, model: WingModel, column: int) -> PitchBand | None:
    """The band of ``problem``'s constrained range metric (None without one); ``column``: where
    ``m`` sits in ``v``. Only ``{max}`` bounds reach here (``optimal_control`` refuses the others)."""
    ranges = model.components.body.ranges
    constrained = [metric for metric, bound in problem.constraints if metric in ranges and bound.max is not None]
    if not constrained:
        return None
    metric = constrained[0]  # one range metric exists (the pitch attitude's)
    return PitchBand(metric, model.layout.index(ranges[metric]), column, ca.MX.sym(f"band_{metric}"))


def band_nodes(transcription: Transcription) -> list[int]:
    """The nodes of one interval (0: its start, j: collocation point j) that carry a row."""
    points = transcription.scheme.points
    first = 1 if np.isclose(points[-1], 1.0) else 0
    return list(range(first, points.size + 1))


def band_times(transcription: Transcription) -> np.ndarray:
    """tau of every row's grid point, interval by interval."""
    n, nodes = transcription.layout.intervals, transcription.scheme.nodes[band_nodes(transcription)]
    return ((np.arange(n)[:, None] + nodes[None, :]) / n).ravel()


def band_rows(band: PitchBand, transcription: Transcription, reference: float) -> IntervalRows:
    """``2 (theta(t_i) - m) / reference`` at the grid points of every interval, as a family."""
    layout = transcription.layout
    nodes, nx, n = band_nodes(transcription), layout.state_count, layout.intervals
    z = ca.SX.sym("z", len(nodes) + 1)  # the state at the interval's nodes, then m
    p_sx, tau_start = ca.SX.sym("p", len(transcription.parameters)), ca.SX.sym("tau0")
    scale = float(transcription.state_scale[band.state_index])
    rows = 2.0 * (scale * z[:-1] - ANGLE_SCALE * z[-1]) / reference
    function = ca.Function(f"band_{band.metric}", [z, p_sx, tau_start], [rows], ["z", "p", "tau0"], ["r"])
    # node j of interval k: X_k (j = 0) or Xc_kj, at k * block + nx * j in w
    index = tuple(tuple(k * layout.block + nx * j + band.state_index for j in nodes) + (band.column,) for k in range(n))
    return IntervalRows(function, index, np.arange(n).reshape(1, -1) / n)


def band_verification(band: PitchBand | None, problem: Problem, transcription: Transcription, w: np.ndarray,
                      metrics: dict[str, float], verification: dict[str, Any]) -> dict[str, float]:
    """Into ``verification``: the range at the grid points (what the rows bound) and by how much
    the reported metric, sampled between them, exceeds the bound (<= 0: it holds there too).
    Returns ``metrics`` with the metric at the grid points, the value whose bound is the rows'
    (the solve table's active constraints compare it)."""
    if band is None:
        return metrics
    values = band.values_at_points(transcription, w)
    at_points = float(values.max() - values.min())
    verification[AT_POINTS_KEY] = at_points
    limit = dict(problem.constraints).get(band.metric)
    if limit is not None and limit.max is not None:
        verification[EXCESS_KEY] = float(metrics[band.metric] - limit.max)
    return {**metrics, band.metric: at_points}
