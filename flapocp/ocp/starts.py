"""Where a solve starts and when it stops: guesses, multi-start, the wall-clock deadline.

- :func:`with_guesses` / :func:`start_of`: a problem started at given variables (and, for
  collocated kinematics, a trajectory), and what starts another solve at a solution;
- the multi-start (``--starts K`` / ``solver.starts``): the problem's own guess plus K-1 starts from
  a Latin hypercube over the free variables' box (fixed seed), solved in chunks on the executors of
  ``flapocp.executors`` (:func:`best_of_starts`), the best successful optimum the answer, its
  ``starts`` block the distinct local optima found (:func:`distinct_optima`);
- :class:`Deadline`: ``solver.time_limit`` as a clock every IPOPT call and worker reads.

:mod:`flapocp.ocp.strategy` runs these around single solves.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from flapocp.executors import report_item, run_chunks, split_chunks
from flapocp.model.kinematics import is_collocated
from flapocp.model.piecewise import resampled
from flapocp.ocp.optimal_control import OCPCache
from flapocp.ocp.prescribed import with_trajectory
from flapocp.results import Solution, error_summary
from flapocp.spec import Bounded, NodeTrajectory, Problem, override_problem

#: Seed of the space-filling starts (results are reproducible run to run).
START_SEED = 20261214
#: Two optima are the same when objectives agree to this (relative) ...
SAME_OBJECTIVE = 1e-6
#: ... and every variable to this fraction of its bound range.
SAME_VARIABLES = 1e-3


def latin_hypercube(free: dict[str, Bounded], count: int, seed: int = START_SEED) -> list[dict[str, float]]:
    """``count`` points of a Latin hypercube over the variables' boxes (one stratum each)."""
    rng = np.random.default_rng(seed)
    points = []
    strata = np.array([rng.permutation(count) for _ in free]).T if free else np.zeros((count, 0))
    for row in strata:
        point = {}
        for (path, box), stratum in zip(free.items(), row):
            fraction = (stratum + rng.random()) / count
            point[path] = box.min + fraction * (box.max - box.min)
        points.append(point)
    return points


def start_guesses(problem: Problem, starts: int) -> list[dict[str, float]]:
    """The problem's guess first, then ``starts - 1`` space-filling starts."""
    free = problem.free_variables()
    own = {path: box.guess for path, box in free.items()}
    return [own] + latin_hypercube(free, starts - 1) if starts > 1 else [own]


#: The key of a guesses mapping that carries a collocated trajectory (solution.json's form).
TRAJECTORY_GUESS = "kinematics.trajectory"


def with_guesses(problem: Problem, guesses: dict[str, Any]) -> Problem:
    """``problem`` with each variable's guess moved (clipped into its box); a
    :data:`TRAJECTORY_GUESS` entry (collocated kinematics) becomes its start trajectory."""
    free = problem.free_variables()
    moved = override_problem(problem, {
        f"{path}.guess": min(max(value, free[path].min), free[path].max) for path, value in guesses.items() if path in free
    })
    trajectory = guesses.get(TRAJECTORY_GUESS)
    if trajectory is None or not is_collocated(problem.kinematics):
        return moved
    nodes = NodeTrajectory(**trajectory)
    return with_trajectory(moved, resampled(nodes, nodes.frequency or moved.value("kinematics.frequency"),
                                            moved.discretization.intervals))


def start_of(solution: Solution) -> dict[str, Any]:
    """What starts another solve at ``solution``: its variables and, for collocated kinematics,
    its trajectory (under :data:`TRAJECTORY_GUESS`)."""
    start: dict[str, Any] = dict(solution.variables)
    block = solution.kinematics or {}
    if "trajectory" in block:
        start[TRAJECTORY_GUESS] = dict(block["trajectory"])
    return start


#: An IPOPT call started close to the deadline still gets this long (s).
MIN_IPOPT_S = 0.5
#: The status of a solve that ``solver.time_limit`` stopped.
TIME_LIMIT = "time_limit"


@dataclass(frozen=True)
class Deadline:
    """The wall-clock end of a solve (``solver.time_limit``; ``at`` None: no limit). Picklable:
    the starts' workers read the same clock."""

    at: float | None = None

    @classmethod
    def of(cls, problem: Problem) -> "Deadline":
        limit = problem.solver.time_limit
        return cls(time.time() + limit if limit > 0 else None)

    def left(self) -> float:
        """Seconds left (infinite without a limit)."""
        return math.inf if self.at is None else self.at - time.time()

    @property
    def passed(self) -> bool:
        return self.left() <= 0.0

    def capped(self, problem: Problem) -> Problem:
        """``problem`` whose IPOPT stops at the deadline (``max_wall_time``: the time left, never
        more than the problem's own)."""
        if self.at is None:
            return problem
        own = float(dict(problem.solver.ipopt).get("max_wall_time", math.inf))
        return override_problem(problem, {"solver.ipopt.max_wall_time": min(own, max(self.left(), MIN_IPOPT_S))})


@dataclass(frozen=True)
class StartChunk:
    """Starts for one worker (picklable)."""

    problem: Problem
    starts: tuple[tuple[int, tuple[tuple[str, float], ...]], ...]
    deadline: Deadline = Deadline()


def _solve_starts(chunk: StartChunk, ocps: OCPCache | None = None) -> list[dict]:
    """Solve a worker's starts on one built OCP. Only the worker's best optimum is verified (the
    answer is among the workers' best; a failed start is verified as every failure is): the
    other converged starts are IPOPT's optima with the NLP's metrics (``metrics_verified``
    False), which is all the ``starts`` block reports of them. Should the verification fail the
    best (a CVODES stability check), the next best is verified."""
    ocps = ocps or OCPCache()
    rows, found = [], {}
    for index, guesses in chunk.starts:
        if chunk.deadline.passed:  # solver.time_limit: the starts not begun are not run
            rows.append({"index": index, "solution": None, "status": TIME_LIMIT})
            continue
        problem = chunk.deadline.capped(with_guesses(chunk.problem, dict(guesses)))
        try:
            ocp = ocps.for_problem(problem)
            optimum = ocp.optimize(problem)
            solution = optimum.unverified() if optimum.outcome.success else ocp.verify(optimum)
        except RuntimeError as error:  # a failing start never fails the solve
            rows.append({"index": index, "solution": None, "status": f"error: {error_summary(error)}"})
            continue
        if optimum.outcome.success:
            found[index] = (ocp, optimum)
        rows.append({"index": index, "solution": solution, "status": solution.status})
        report_item(rows[-1])  # each start as it finishes: an interrupted multi-start keeps it
    sign = chunk.problem.objective.sign
    for row in sorted((row for row in rows if row["index"] in found), key=lambda r: sign * r["solution"].objective["value"]):
        ocp, optimum = found[row["index"]]
        try:
            row["solution"] = ocp.verify(optimum)
        except RuntimeError as error:  # as in a start's solve: this start fails, the next is verified
            row.update(solution=None, status=f"error: {error_summary(error)}")
            continue
        row["status"] = row["solution"].status
        if row["solution"].success:
            break
    return rows


def distinct_optima(solutions: Sequence[Solution], problem: Problem) -> list[dict]:
    """Group successful solutions into distinct optima, best first."""
    free = problem.free_variables()
    sign = problem.objective.sign
    groups: list[dict] = []
    for solution in sorted(solutions, key=lambda s: sign * s.objective["value"]):
        value = solution.objective["value"]
        for group in groups:
            same_value = abs(value - group["objective"]) <= SAME_OBJECTIVE * max(abs(group["objective"]), 1e-12)
            same_point = all(
                abs(solution.variables[p] - group["variables"][p]) <= SAME_VARIABLES * (box.max - box.min or 1.0)
                for p, box in free.items()
            )
            if same_value and same_point:
                group["starts"] += 1
                break
        else:
            groups.append({"objective": value, "variables": dict(solution.variables), "starts": 1})
    return groups


def best_of_starts(problem: Problem, count: int, workers: int, dask: str | None, ocps: OCPCache,
                   deadline: Deadline = Deadline(), on_start: Callable[[dict], None] | None = None) -> Solution:
    """The best optimum of ``count`` starts (:func:`start_guesses`) solved on ``workers`` workers, with
    its ``starts`` block; the first start's failure when none converged."""
    guesses = start_guesses(problem, count)
    items = [(i, tuple(g.items())) for i, g in enumerate(guesses)]
    chunks = [StartChunk(problem, tuple(part), deadline) for part in split_chunks(items, workers)]
    # in this process the caller's built OCPs serve every start
    results = run_chunks(_solve_starts, chunks, workers, dask, local=lambda c: _solve_starts(c, ocps), on_item=on_start)
    rows = [row for _, part in results for row in part]
    rows.sort(key=lambda row: row["index"])
    good = [row["solution"] for row in rows if row["solution"] is not None and row["solution"].success]
    sign = problem.objective.sign
    if good:
        # (a tie goes to a verified one: each worker verified its best)
        best = min(good, key=lambda s: (sign * s.objective["value"], not s.metrics_verified))
    else:  # nothing converged: report the first start's failure honestly
        best = next((row["solution"] for row in rows if row["solution"] is not None), None)
        if best is None:
            raise RuntimeError("every start failed: " + "; ".join(row["status"] for row in rows))
    optima = distinct_optima(good, problem) if good else []
    values = [s.objective["value"] for s in good]
    best.starts = {
        "count": count,
        "converged": len(good),
        "statuses": [row["status"] for row in rows],
        "best_start": next(row["index"] for row in rows if row["solution"] is best),
        "distinct_optima": optima,
        "spread": float(max(values) - min(values)) if values else None,
        "agree": len(optima) <= 1,
    }
    return best
