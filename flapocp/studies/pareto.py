"""Pareto fronts by the epsilon-constraint method (``flapocp pareto``).

For objectives (M1, M2): the two single-objective optima span the range of M2; then M1 is
optimised subject to ``M2 >= eps`` (``<=`` for a minimised M2) for N values of eps across that
range, each point warm-started from its neighbour (the sweep machinery, with the key
``constraints.M2.min`` or ``.max``). The problem's own constraint on M2, if any, is replaced
by the eps constraint; its other constraints stay. Each point reports the trade-off price
``dM1/dM2`` from the eps constraint's multiplier; points dominated by another point, and
failed points, are flagged; the knee is the point farthest from the chord between the ends
in coordinates normalised to [0, 1].
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from flapocp.ocp.pipeline import solve
from flapocp.spec import OBJECTIVE_METRICS, Objective, SpecError, load_problem
from flapocp.studies.sweep import sweep

#: The sense an objective has when ``--objectives`` does not say ``max:`` or ``min:``.
DEFAULT_SENSE = {
    "mean_power": "minimize",
    "mean_drag": "minimize",
}
#: Relative margin for "another point is at least as good".
DOMINANCE_TOLERANCE = 1e-7


def parse_objectives(text: str) -> tuple[Objective, Objective]:
    """``M1,M2`` with optional ``max:``/``min:`` prefixes; SpecError when malformed."""
    parts = [part.strip() for part in text.split(",")]
    if len(parts) != 2:
        raise SpecError("--objectives", text, "expected two metrics M1,M2", ", ".join(OBJECTIVE_METRICS))
    objectives = []
    for part in parts:
        sense = None
        if ":" in part:
            prefix, part = part.split(":", 1)
            sense = {"max": "maximize", "min": "minimize"}.get(prefix)
            if sense is None:
                raise SpecError("--objectives", text, f"unknown prefix '{prefix}'", "max:, min:")
        if part not in OBJECTIVE_METRICS:
            raise SpecError("--objectives", text, f"unknown metric '{part}'", ", ".join(OBJECTIVE_METRICS))
        objectives.append(Objective(part, sense or DEFAULT_SENSE.get(part, "maximize")))
    if objectives[0].metric == objectives[1].metric:
        raise SpecError("--objectives", text, "the two metrics must differ")
    return objectives[0], objectives[1]


def _objective_override(objective: Objective) -> str:
    return f"objective.{objective.sense}={objective.metric}"


def front(
    problem: str,
    first: Objective,
    second: Objective,
    points: int,
    overrides: tuple[str, ...] = (),
    workers: int = 1,
    dask_address: str | None = None,
    on_rows: Callable[[list[dict]], None] | None = None,
) -> list[dict]:
    """The front's rows (eps order), with ``eps``, ``price``, ``dominated`` and ``knee``."""
    base = [*overrides, f"constraints.{second.metric}=null"]
    anchor_first = solve(load_problem(problem, [*base, _objective_override(first)]))
    anchor_second = solve(load_problem(problem, [*base, _objective_override(second)]))
    for anchor in (anchor_first, anchor_second):
        if not anchor.success:
            raise RuntimeError(f"an anchor of the front did not solve: {anchor.status} ({anchor.solver['return_status']})")
    low, high = anchor_first.metrics[second.metric], anchor_second.metrics[second.metric]
    values = np.linspace(low, high, points).tolist()
    bound = "min" if second.sense == "maximize" else "max"
    rows = sweep(
        problem,
        f"constraints.{second.metric}.{bound}",
        values,
        [*base, _objective_override(first)],
        workers,
        dask_address,
        on_rows,
    )
    for row in rows:
        row["eps"] = row.pop("value")
        label = f"{second.metric} >= " if bound == "min" else f"{second.metric} <= "
        row["price"] = _price(row, label)
    mark_front(rows, first, second)
    return rows


def _price(row: dict, label_prefix: str) -> float | None:
    """dM1/dM2 at the point: the eps constraint's price, if the solve reported it."""
    for key, value in row.items():
        if key.startswith("price.") and key[len("price."):].startswith(label_prefix):
            return value
    return None


def mark_front(rows: list[dict], first: Objective, second: Objective) -> None:
    """Set ``dominated`` and ``knee`` on every row (failed points are neither)."""
    good = [row for row in rows if row.get("success")]
    for row in rows:
        row["dominated"] = False
        row["knee"] = False
    if not good:
        return
    # spec.Objective.sign is -1 to maximise: -sign * value is to be maximised
    a = np.array([-first.sign * row[first.metric] for row in good])
    b = np.array([-second.sign * row[second.metric] for row in good])
    scale_a = max(np.ptp(a), 1e-12)
    scale_b = max(np.ptp(b), 1e-12)
    for i, row in enumerate(good):
        better_a = a >= a[i] - DOMINANCE_TOLERANCE * scale_a
        better_b = b >= b[i] - DOMINANCE_TOLERANCE * scale_b
        strictly = (a > a[i] + DOMINANCE_TOLERANCE * scale_a) | (b > b[i] + DOMINANCE_TOLERANCE * scale_b)
        row["dominated"] = bool(np.any(better_a & better_b & strictly))
    candidates = [i for i, row in enumerate(good) if not row["dominated"]]
    if len(candidates) >= 3:
        na, nb = (a - a.min()) / scale_a, (b - b.min()) / scale_b
        start, end = np.argmax(na), np.argmax(nb)  # the two ends of the front
        chord = np.array([na[end] - na[start], nb[end] - nb[start]])
        norm = np.linalg.norm(chord) or 1.0
        distance = np.abs(chord[0] * (nb - nb[start]) - chord[1] * (na - na[start])) / norm
        knee = max(candidates, key=lambda i: distance[i])
        good[knee]["knee"] = True
