"""Interval-structured NLP rows in the NLP's own unknowns: collocation residuals, and quantities
at every collocation point (root stress, the root-angle limits of free kinematics).

Each is an ``ocp.derivatives.IntervalRows``: one SX Function of one interval's local unknowns
(scaled, as they sit in ``v``), mapped over the intervals, whose Jacobian and Hessian
``ocp.derivatives`` assembles. The model parameters of interval k are ``p_nlp`` with the free
ones replaced by ``scale * u_k`` (the per-interval copies of ``ocp.layout``) and ``T = 1 / f``.

Root stress (``peak_root_stress``, Pa). The flat-plate section (README "Section model") carries
the root bending moment ``M_b`` with the face stress ``sigma = M_b (t/2) / I = 6 M_b / (c t^2)``.
``M_b`` is the flap-hinge moment ``M_phi`` of the root loads: with the root clamped at the
prescribed flap angle, equilibrium of the whole wing makes the hinge moment the internal bending
moment at the root (aerodynamic, inertial and elastic loads all reach it), for the rigid and the
flexible wing alike; unlike ``EI w''(0)`` of a truncated modal sum it needs no curvature of the
assumed modes. The metric is the largest ``|sigma|`` over the collocation points; the
constraint ``{max: s}`` is the ``N d`` two-sided rows ``-s <= sigma_kj <= s`` (a smooth path
constraint; between collocation points the stress may exceed ``s`` by the interpolation error).
"""

from __future__ import annotations

from typing import Callable, Sequence

import casadi as ca
import numpy as np

from flapocp.model.components import ParameterRegistry
from flapocp.ocp.collocation import Transcription
from flapocp.ocp.derivatives import IntervalRows, interval_inputs, local_index
from flapocp.ocp.layout import DecisionParameter



def local_parameters(p: ca.SX, u: ca.SX, decisions: Sequence[DecisionParameter],
                     parameters: ParameterRegistry) -> tuple[ca.SX, ca.SX]:
    """Interval parameters ``p_k`` (free entries ``scale * u``) and the period ``T = 1 / f``
    (``parameters``: the model's registry, the names of ``p``)."""
    parts = [p[i] for i in range(len(parameters))]
    for i, decision in enumerate(decisions):
        parts[decision.index] = decision.scale * u[i]
    p_local = ca.vertcat(*parts)
    return p_local, 1.0 / p_local[parameters.index("kinematics.frequency")]


def decision_columns(transcription: Transcription, decisions: Sequence[DecisionParameter], k: int) -> list[int]:
    """Positions of interval k's parameter copies ``u_k`` in ``v = [w; vec(u)]``."""
    n_dec = len(decisions)
    return [transcription.layout.size + k * n_dec + i for i in range(n_dec)]


def orbit_interval_rows(transcription: Transcription, decisions: Sequence[DecisionParameter]) -> IntervalRows:
    """The collocation residuals; local unknowns ``[X_k, Xc_k, X_{k+1}, Z_{k-1}, Z_k, u_k]``."""
    layout = transcription.layout
    n, d, nx, nq, n_dec = layout.intervals, layout.degree, layout.state_count, layout.quad_count, len(decisions)
    z = ca.SX.sym("z", nx * (d + 2) + 2 * nq + n_dec)
    cuts = np.cumsum([0, nx, nx * d, nx, nq, nq, n_dec])
    x_start, x_colloc, x_next, z_prev, z_here, u = (z[cuts[i] : cuts[i + 1]] for i in range(6))
    p_sx, tau_start = ca.SX.sym("p", len(transcription.parameters)), ca.SX.sym("tau0")
    p_local, period = local_parameters(p_sx, u, decisions, transcription.parameters)
    residual = transcription.interval(x_start, x_colloc, x_next, z_prev, z_here, p_local, period, tau_start)
    function = ca.Function("orbit_interval", [z, p_sx, tau_start], [residual], ["z", "p", "tau0"], ["r"])
    index = tuple(
        local_index(k, n, layout.block, nx, d, nq, decision_columns(transcription, decisions, k)) for k in range(n)
    )
    return IntervalRows(function, index, np.arange(n).reshape(1, -1) / n)


def point_rows(
    outputs: ca.Function,
    transcription: Transcription,
    decisions: Sequence[DecisionParameter],
    quantities: Callable[[dict[str, ca.SX]], ca.SX],
    name: str,
) -> IntervalRows:
    """``quantities(outputs at the point)`` at the d collocation points of every interval.

    ``outputs`` is the model's ``outputs(x, p, tau)`` Function; ``quantities`` maps its named
    outputs at one point to a column of rows. Local unknowns: the interval's collocation states
    and its parameter copy.
    """
    layout, scheme = transcription.layout, transcription.scheme
    n, d, nx, n_dec = layout.intervals, layout.degree, layout.state_count, len(decisions)
    z = ca.SX.sym("z", nx * d + n_dec)
    x_colloc, u = z[: nx * d], z[nx * d :]
    p_sx, tau_start = ca.SX.sym("p", len(transcription.parameters)), ca.SX.sym("tau0")
    p_local, _ = local_parameters(p_sx, u, decisions, transcription.parameters)
    scale = ca.DM(transcription.state_scale) if nx else ca.DM(0, 1)
    rows = []
    for j in range(d):
        x = scale * x_colloc[j * nx : (j + 1) * nx] if nx else ca.SX(0, 1)
        values = outputs(x, p_local, tau_start + scheme.points[j] / n)
        rows.append(quantities(dict(zip(outputs.name_out(), values))))
    function = ca.Function(name, [z, p_sx, tau_start], [ca.vertcat(*rows)], ["z", "p", "tau0"], ["r"])
    index = []
    for k in range(n):
        base = k * layout.block + nx
        index.append(tuple(range(base, base + nx * d)) + tuple(decision_columns(transcription, decisions, k)))
    return IntervalRows(function, tuple(index), np.arange(n).reshape(1, -1) / n)


#: The quantities a free-kinematics limit bounds: (limit key, root output, row, unit).
ANGLE_LIMITS = (
    ("flap_angle", "root_angles", 0, "rad"),
    ("pitch_angle", "root_angles", 1, "rad"),
    ("flap_rate", "root_rates", 0, "rad/s"),
    ("pitch_rate", "root_rates", 1, "rad/s"),
    ("flap_acceleration", "root_accelerations", 0, "rad/s^2"),
    ("pitch_acceleration", "root_accelerations", 1, "rad/s^2"),
)


def angle_limit_rows(
    outputs: ca.Function,
    transcription: Transcription,
    decisions: Sequence[DecisionParameter],
    limits: dict[str, tuple[float, float]],
) -> tuple[IntervalRows, np.ndarray, np.ndarray, list[str]]:
    """Pointwise rows of the root-angle limits: the rows, their lower and upper bounds, labels.

    ``limits`` maps a key of :data:`ANGLE_LIMITS` to its ``(lower, upper)``; each row is the
    quantity divided by ``max(|lower|, |upper|)`` so that it is O(1).
    """
    chosen = [(key, output, row, unit) for key, output, row, unit in ANGLE_LIMITS if key in limits]
    references = [max(abs(limits[key][0]), abs(limits[key][1])) or 1.0 for key, *_ in chosen]
    blocks = point_rows(
        outputs, transcription, decisions,
        lambda out: ca.vertcat(*[out[output][row] / ref for (_, output, row, _), ref in zip(chosen, references)]),
        "angle_limits",
    )
    n, points = transcription.layout.intervals, transcription.scheme.points
    lower, upper, labels = [], [], []
    for k in range(n):
        for point in points:
            for (key, _, _, unit), ref in zip(chosen, references):
                lo, hi = limits[key]
                lower.append(lo / ref)
                upper.append(hi / ref)
                labels.append(f"kinematics.limits.{key}: {lo:g} <= {key} <= {hi:g} {unit} at tau = {(k + point) / n:.4f}")
    return blocks, np.array(lower), np.array(upper), labels


def mapped_rows(blocks: IntervalRows, v: ca.MX, p: ca.MX) -> ca.MX:
    """The rows of ``blocks`` as one MX column (interval after interval)."""
    values = blocks.function.map(blocks.intervals)(
        interval_inputs(blocks, v), ca.repmat(p, 1, blocks.intervals), ca.DM(blocks.constants)
    )
    return ca.vec(values)
