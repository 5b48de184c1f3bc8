"""Pareto fronts by the epsilon-constraint method (``flapocp pareto``).

For objectives (M1, M2): the two single-objective optima (the *anchors*, solved as
``flapocp solve`` solves, with its fallbacks but without the 2N check) span the range of M2; then
M1 is optimised subject to ``M2 >= eps`` (``<=`` for a minimised M2) for N values of eps across
that range (the key ``constraints.M2.min`` or ``.max``). The problem's own constraint on M2, if
any, is replaced by the eps constraint; its other constraints stay.

How the points are reached, so that the front reaches both ends:

1. **Continuation.** Each worker takes a contiguous run of eps values; the last worker's run
   is taken in reverse, so that the first and the last worker each start at an anchor and
   march inwards. A point at an anchor's eps starts from that anchor's optimum: the first
   anchor's primal-dual solution (it solves the same NLP, without the eps row), the second's
   variables alone (its multipliers belong to the other objective). At the far end the eps
   constraint admits only the anchor's M2, and a start from the neighbour wandered
   (``max_iter``). A run's first point elsewhere (three or more workers) starts from the
   variables interpolated between the anchors at its eps (IPOPT started cold, from the periodic
   orbit there). Each later point starts from its solved neighbour's primal-dual solution, with
   a moderate barrier (``WARM_IPOPT``) and at most ``WARM_MAX_ITER`` iterations; a warm start
   that fails is re-run cold from the neighbour's (or the anchor's) variables. On the
   flagship's 20-point efficiency / net-thrust front on 2 workers: 178 IPOPT iterations, 92 and
   86 a worker (246, 120 and 126, when both ends started cold and the second run forwards);
   with IPOPT's warm-start default of a barrier of 1e-8 most points took 4-5 iterations but one
   158, because the eps step moves the active set.
2. **Repair.** Every failed point is retried, from the far end inwards: first from the nearest
   solved point on the far side (or the second anchor), then from the nearest solved point on
   the near side with ``RETRY_ITERATIONS`` times IPOPT's ``max_iter``. The row's ``retry``
   column says what was tried and how it ended; a point that still fails stays a row with its
   IPOPT status and never stops the front.

Each point reports the trade-off price ``dM1/dM2`` from the eps constraint's multiplier;
points dominated by another point, and failed points, are flagged; the knee is the point
farthest from the chord between the ends in coordinates normalised to [0, 1]. Each row keeps
its Solution (``_solution``) and the problem it solved, with the guesses moved to its optimum
(``_problem``), so that the command line can write every point.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from flapocp.executors import report_item, run_chunks, split_chunks
from flapocp.ocp import strategy
from flapocp.ocp.starts import TRAJECTORY_GUESS, start_of, with_guesses
from flapocp.ocp.optimal_control import OCPCache
from flapocp.ocp.verify import CVODES_FLOQUET
from flapocp.results import Solution
from flapocp.spec import OBJECTIVE_METRICS, Objective, Problem, ProblemError, check_count, override_problem
from flapocp.studies.sweep import point_row, public

#: The sense an objective has when ``--objectives`` does not say ``max:`` or ``min:``.
DEFAULT_SENSE = {
    "mean_power": "minimize",
    "mean_drag": "minimize",
}
#: Relative margin for "another point is at least as good".
DOMINANCE_TOLERANCE = 1e-7
#: A repaired point's second retry runs IPOPT with this many times the problem's max_iter.
RETRY_ITERATIONS = 4
#: IPOPT's own default of max_iter (``ocp.ipopt.DEFAULT_IPOPT_OPTIONS``), when the file sets none.
DEFAULT_MAX_ITER = 500
#: IPOPT options of a point warm-started from its neighbour's primal-dual solution (over the
#: sweep's 1e-8 barrier of ``ocp.ipopt.WARM_START_OPTIONS``): 247 instead of 389 iterations
#: on the flagship's 20-point front, same optima to 1e-8 (1e-6: 254, 1e-4: 290).
WARM_IPOPT = {
    "solver.ipopt.mu_init": 1e-5,
    "solver.ipopt.warm_start_bound_push": 1e-5,
    "solver.ipopt.warm_start_slack_bound_push": 1e-5,
    "solver.ipopt.warm_start_mult_bound_push": 1e-5,
}
#: A warm-started point that needs more iterations than this is re-run cold.
WARM_MAX_ITER = 60


def parse_objectives(text: str) -> tuple[Objective, Objective]:
    """``M1,M2`` with optional ``max:``/``min:`` prefixes; ProblemError when malformed."""
    parts = [part.strip() for part in text.split(",")]
    if len(parts) != 2:
        raise ProblemError("--objectives", text, "expected two metrics M1,M2", ", ".join(OBJECTIVE_METRICS))
    objectives = []
    for part in parts:
        sense = None
        if ":" in part:
            prefix, part = part.split(":", 1)
            sense = {"max": "maximize", "min": "minimize"}.get(prefix)
            if sense is None:
                raise ProblemError("--objectives", text, f"unknown prefix '{prefix}'", "max:, min:")
        if part not in OBJECTIVE_METRICS:
            raise ProblemError("--objectives", text, f"unknown metric '{part}'", ", ".join(OBJECTIVE_METRICS))
        objectives.append(Objective(part, sense or DEFAULT_SENSE.get(part, "maximize")))
    if objectives[0].metric == objectives[1].metric:
        raise ProblemError("--objectives", text, "the two metrics must differ",
                           "two different metrics among " + ", ".join(OBJECTIVE_METRICS))
    return objectives[0], objectives[1]


@dataclass(frozen=True)
class FrontChunk:
    """A contiguous run of front points for one worker, in the order it solves them (picklable)."""

    problem: Problem
    key: str
    values: tuple[float, ...]
    #: the points' indices on the front, in solve order (the last chunk runs from the second
    #: anchor inwards)
    indices: tuple[int, ...]
    #: per point: the variables it starts from when it has no solved neighbour in the chunk
    #: (the anchors interpolated at its eps)
    starts: tuple[tuple[tuple[str, Any], ...], ...]
    #: points on the whole front (the last one starts from the second anchor)
    points: int = 0
    #: the anchors' warm starts for the points at their eps (:func:`anchor_warm_starts`)
    anchor_warm: tuple[dict | None, dict | None] = (None, None)


def run_front_chunk(chunk: FrontChunk, ocps: OCPCache | None = None) -> list[dict]:
    """Solve the chunk's points in order, each from its given start or its solved neighbour's
    variables (else the given start). Each point is verified as a solve is (the evaluate path's
    orbit, the CVODES re-simulation, the collocation's Floquet multipliers) but for the CVODES
    variational equations of the multipliers' cross-check (``verify.CVODES_FLOQUET``, run where a
    spectral-radius bound needs it): under finite_span they were 1.4 of a point's ~1.6 s of
    verification, ~60 % of the front; the anchors keep the whole check."""
    token = CVODES_FLOQUET.set(False)
    try:
        return _run_front_chunk(chunk, ocps)
    finally:
        CVODES_FLOQUET.reset(token)


def _run_front_chunk(chunk: FrontChunk, ocps: OCPCache | None = None) -> list[dict]:
    ocps = ocps or OCPCache()
    rows, neighbour, warm = [], None, None
    for offset, (index, value, start) in enumerate(zip(chunk.indices, chunk.values, chunk.starts)):
        at_anchor = index in (0, chunk.points - 1)
        from_neighbour = neighbour is not None and offset > 0 and not at_anchor
        begin = neighbour if from_neighbour else dict(start)
        # a point at an anchor's eps starts from that anchor's own optimum (module docstring)
        first = chunk.anchor_warm[0 if index == 0 else 1] if at_anchor else None
        point_warm = warm if from_neighbour else first
        row = solve_point(chunk.problem, chunk.key, value, index, ocps, begin, warm=point_warm)
        if point_warm is not None and not row.get("success"):
            warm_row = row
            row = solve_point(chunk.problem, chunk.key, value, index, ocps, begin)
            source = "the neighbour" if from_neighbour else "the anchor"
            row["retry"] = f"warm start from {source}: {warm_row['status']}; cold from its variables: {row['status']}"
            # the row's cost is both attempts'
            row["iterations"] = (row.get("iterations") or 0) + (warm_row.get("iterations") or 0)
            row["wall_time_s"] = row["wall_time_s"] + warm_row["wall_time_s"]
        solution = row["_solution"]
        if solution is not None and solution.success:
            neighbour, warm = start_of(solution), solution
        report_item(row)  # whole, so that an interrupted front still writes this point's files
        rows.append(row)
    return rows


def solve_point(
    problem: Problem, key: str, value: float, index: int, ocps: OCPCache, start: dict[str, Any] | None = None,
    overrides: dict | None = None, warm: Solution | dict | None = None,
) -> dict:
    """One front point from the variables ``start`` (and the primal-dual solution ``warm``, with
    ``WARM_IPOPT`` and ``WARM_MAX_ITER``): its row, with the Solution (``_solution``) and the
    problem with its guesses at the optimum (``_problem``)."""
    base = with_guesses(problem, start) if start else problem
    solve_overrides = dict(overrides or {})
    if warm is not None:
        max_iter = int(solve_overrides.get("solver.ipopt.max_iter", _max_iter(problem)))
        solve_overrides.update({**WARM_IPOPT, "solver.ipopt.max_iter": min(WARM_MAX_ITER, max_iter)})
    row, solution = point_row(base, key, value, index, ocps, warm, solve_overrides)
    row["_solution"] = solution
    try:
        point = override_problem(problem, {key: value, **(overrides or {})})
    except ProblemError:
        point = None  # the row says why
    if point is not None and solution is not None and solution.success:
        point = with_guesses(point, start_of(solution))
    row["_problem"] = point
    return row


def front(
    problem: Problem,
    first: Objective,
    second: Objective,
    points: int,
    workers: int = 1,
    dask_address: str | None = None,
    on_rows: Callable[[list[dict]], None] | None = None,
    report: Callable[[str], None] | None = None,
    keep: dict[int, dict] | None = None,
) -> list[dict]:
    """The front's rows (eps order), with ``eps``, ``price``, ``dominated``, ``knee`` and ``retry``.

    ``on_rows`` sees each point's row once, as it finishes (its first attempt; with its Solution
    ``_solution`` and problem ``_problem`` where the point was solved in a process of this
    machine); ``report`` is told each phase (the anchors, each retry and how it ended). ``keep``:
    rows of an earlier run of the same front by index (``--resume``), not solved again; their
    ``eps`` must be this front's. Raises RuntimeError when an anchor cannot be solved (the front
    has no range then) or a kept row belongs to another front; ProblemError before any solve
    for objectives that are not two :class:`Objective` of different metrics, ``points`` not an
    integer >= 2 or ``workers`` not one >= 1.
    """
    check_front(first, second, points, workers)
    say = report or (lambda message: None)
    bound = "min" if second.sense == "maximize" else "max"
    key = f"constraints.{second.metric}.{bound}"
    base = override_problem(problem, {f"constraints.{second.metric}": None})
    eps_problem = override_problem(base, {f"objective.{first.sense}": first.metric,
                                          f"constraints.{second.metric}": {bound: 0.0}})
    ocps = OCPCache()  # in this process the first anchor builds it for eps_problem (AnchorChunk.build_for)
    anchor_problems = (override_problem(eps_problem, {f"constraints.{second.metric}": None}),
                       override_problem(base, {f"objective.{second.sense}": second.metric}))
    anchors = _anchors(anchor_problems, eps_problem, workers, dask_address, ocps, say)
    for objective, anchor in zip((first, second), anchors):
        if not anchor.success:
            raise RuntimeError(f"an anchor of the front did not solve: {objective.sense} {objective.metric}: "
                               f"{anchor.status} ({anchor.solver['return_status']})")
    low, high = (anchor.metrics[second.metric] for anchor in anchors)
    values = np.linspace(low, high, points).tolist()
    kept = _kept_rows(keep or {}, values, second)
    chunks = front_chunks(eps_problem, key, values, _starts(values, anchors), anchors, workers, skip=set(kept))
    rows: list[dict] = list(kept.values())
    seen: set[int] = set(kept)

    def tell(finished: list[dict]) -> None:
        new = [row for row in finished if row["index"] not in seen]
        seen.update(row["index"] for row in new)
        if new and on_rows is not None:
            on_rows(new)

    for _, chunk_rows in run_chunks(run_front_chunk, chunks, workers, dask_address,
                                    local=lambda c: run_front_chunk(c, ocps), on_item=lambda row: tell([row])):
        rows.extend(chunk_rows)
        tell(chunk_rows)
    rows.sort(key=lambda row: row["index"])
    _repair(rows, eps_problem, key, anchors, ocps, second, say)
    for row in rows:
        row["eps"] = row.pop("value")
        row["price"] = row.get(f"price.{second.metric}")
        row.setdefault("retry", "")
    mark_front(rows, first, second)
    return rows


def check_front(first: Objective, second: Objective, points: int, workers: int) -> None:
    """ProblemError unless the front's arguments are what ``flapocp pareto`` would pass it."""
    # ``front(problem, "efficiency", "net_thrust", 5)`` failed on an attribute after the anchors
    # were solved, and a front of one metric against itself solved a meaningless range
    for objective in (first, second):
        if not isinstance(objective, Objective):
            raise ProblemError("--objectives", repr(objective), "must be an Objective(metric, sense)",
                               "Objective('efficiency', 'maximize'), or parse_objectives('M1,M2')")
    if first.metric == second.metric:
        raise ProblemError("--objectives", f"{first.metric},{second.metric}", "the two metrics must differ",
                           "two different metrics among " + ", ".join(OBJECTIVE_METRICS))
    check_count("--points", points, minimum=2)
    check_count("--workers", workers)


#: a kept row's eps and this front's agree to this, relative to the front's range
KEPT_EPS_RTOL = 1e-6


def _kept_rows(keep: dict[int, dict], values: Sequence[float], second: Objective) -> dict[int, dict]:
    """The rows of an earlier run, checked to be this front's points (same eps), as rows of this
    run (``value`` = eps)."""
    span = max(abs(values[-1] - values[0]), 1e-300)
    kept = {}
    for index, row in keep.items():
        eps = row.get("eps")
        if index >= len(values) or not isinstance(eps, float) or abs(eps - values[index]) > KEPT_EPS_RTOL * span:
            raise RuntimeError(f"the front being resumed is another one: its point {index} has {second.metric} bound "
                               f"{eps}, this front's is {values[index] if index < len(values) else 'none'}")
        kept[index] = {key: value for key, value in row.items() if key not in ("eps", "price", "dominated", "knee")}
        kept[index]["value"] = eps
    return kept


def anchor_warm_starts(anchors: Sequence[Solution]) -> tuple[dict | None, dict | None]:
    """Warm starts of the front's end points from the anchors: the first anchor's primal-dual
    solution (it is the eps problem without its eps row, one NLP), the second's variables alone
    (its multipliers belong to the other objective)."""
    first, second = (anchor.warm_start if anchor.success else None for anchor in anchors)
    if second is not None:
        second = {key: value for key, value in second.items() if key not in ("lam_g", "lam_x")}
    return first, second


def front_chunks(problem: Problem, key: str, values: Sequence[float], starts: Sequence[tuple], anchors: Sequence[Solution],
                 workers: int, skip: set[int] | None = None) -> list[FrontChunk]:
    """The eps values split into contiguous runs, one per worker; the last run (of two or more)
    in reverse, so that it too starts at an anchor and marches inwards. ``skip``: points already
    solved (a resumed front)."""
    parts = [part for part in split_chunks([i for i in range(len(values)) if i not in (skip or set())], workers) if part]
    if len(parts) > 1:
        parts[-1] = parts[-1][::-1]
    ends = anchor_warm_starts(anchors)
    return [FrontChunk(problem, key, tuple(values[i] for i in part), tuple(part), tuple(starts[i] for i in part),
                       len(values), ends) for part in parts]


@dataclass(frozen=True)
class AnchorChunk:
    """One anchor of the front for a worker (picklable)."""

    problem: Problem
    number: int
    #: the problem whose NLP the anchor is solved on when it serves it (the first anchor on the
    #: eps problem's, so that its multipliers fit the front's end point in any worker)
    build_for: Problem | None = None


def solve_anchor(chunk: AnchorChunk, ocps: OCPCache | None = None,
                 report: Callable[[str], None] | None = None) -> list[Solution]:
    """The anchor's optimum as ``flapocp solve`` finds it (its fallbacks, no 2N check)."""
    objective = chunk.problem.objective
    say = report or (lambda message: report_item({"message": message}))
    say(f"anchor {chunk.number}/2: {objective.sense} {objective.metric}")
    ocps = ocps or OCPCache()
    if chunk.build_for is not None:
        ocps.for_problem(chunk.build_for)
    return [strategy.solve(chunk.problem, starts=1, workers=1, ocps=ocps, refine=False, report=say)]


def _anchors(problems: Sequence[Problem], eps_problem: Problem, workers: int, dask_address: str | None,
             ocps: OCPCache, say: Callable[[str], None]) -> list[Solution]:
    """Both anchors, side by side when there are workers for them (each worker builds its OCP,
    the first anchor's for ``eps_problem``; in this process the first shares ``ocps``)."""
    chunks = [AnchorChunk(problem, number, eps_problem if number == 1 else None)
              for number, problem in enumerate(problems, start=1)]
    solved: dict[int, Solution] = {}
    for index, (solution,) in run_chunks(solve_anchor, chunks, workers, dask_address,
                                         local=lambda chunk: solve_anchor(chunk, ocps, say),
                                         on_item=lambda item: say(item["message"])):
        solved[index] = solution
    return [solved[index] for index in range(len(chunks))]


def _starts(values: Sequence[float], anchors: Sequence[Solution]) -> list[tuple[tuple[str, Any], ...]]:
    """Per point, the variables interpolated between the two anchors at its eps (the anchors'
    own at the ends)."""
    low, high = values[0], values[-1]
    one, two = (anchor.variables for anchor in anchors)
    starts = []
    for value in values:
        t = 0.0 if high == low else (value - low) / (high - low)
        start = [(path, (1 - t) * one[path] + t * two.get(path, one[path])) for path in one]
        # a collocated trajectory is not interpolated: the nearer anchor's
        nearer = start_of(anchors[0] if t < 0.5 else anchors[1])
        if TRAJECTORY_GUESS in nearer:
            start.append((TRAJECTORY_GUESS, nearer[TRAJECTORY_GUESS]))
        starts.append(tuple(start))
    return starts


def _repair(rows: list[dict], problem: Problem, key: str, anchors: Sequence[Solution], ocps: OCPCache,
            second: Objective, say: Callable[[str], None]) -> None:
    """Retry every failed point, from the far end inwards (module docstring)."""
    max_iter = _max_iter(problem)
    for i in reversed(range(len(rows))):
        if rows[i].get("success"):
            continue
        # neighbours with a Solution to start from (a resumed front's kept rows have none)
        far = next((rows[j] for j in range(i + 1, len(rows)) if rows[j].get("success") and rows[j].get("_solution")), None)
        near = next((rows[j] for j in reversed(range(i)) if rows[j].get("success") and rows[j].get("_solution")), None)
        tries = [("restart from the other end", _variables(far) if far else start_of(anchors[1]), None),
                 (f"{RETRY_ITERATIONS}x iterations from the neighbour", _variables(near) if near else start_of(anchors[0]),
                  {"solver.ipopt.max_iter": RETRY_ITERATIONS * max_iter})]
        notes = [rows[i].get("retry") or f"first attempt: {rows[i]['status']}"]
        for label, start, overrides in tries:
            say(f"retry {second.metric} bound {rows[i]['value']:.6g} ({rows[i]['status']}): {label}")
            row = solve_point(problem, key, rows[i]["value"], rows[i]["index"], ocps, start, overrides=overrides)
            notes.append(f"{label}: {row['status']}")
            say(f"  {row['status']} ({row['wall_time_s']:.2f} s)")
            if row.get("success") or label == tries[-1][0]:
                row["retry"] = "; ".join(notes)
                rows[i] = row
            if row.get("success"):
                break


def _max_iter(problem: Problem) -> int:
    """IPOPT's ``max_iter`` of ``problem`` (its file's, else IPOPT's default)."""
    return int(dict(problem.solver.ipopt).get("max_iter", DEFAULT_MAX_ITER))


def _variables(row: dict) -> dict[str, Any]:
    """The decision variables of a solved row (and a collocated trajectory)."""
    return start_of(row["_solution"])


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
