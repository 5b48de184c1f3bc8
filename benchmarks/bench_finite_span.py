"""Section ``finite_span``: is the finite-span model the one to optimise with (issue #26 item 2)?

All in one run, each as a ratio to a baseline measured in the same run:

- the flagship (E free, tip bound) under ``aero.model: finite_span`` at its default strips against
  the quasi-steady flagship (``bench_common.flagship_row``): target <= 3x;
- 10 perturbed instances of the finite-span flagship (``studies.robustness.perturbed_overrides``,
  fixed seed): every one solves, none at max_iter, every iteration count within +-30 % of their
  median (the row's ``median_s`` is the largest relative deviation from the median);
- a 20-point efficiency / net-thrust front of the finite-span flagship (2 workers) against one
  finite-span flagship solve: target <= 5x.

``--quick``: 3 instances and a 6-point front, no targets.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import flapocp.studies.pareto as pareto
from bench_common import FLAGSHIP, NO_REFINE, median_solve, ratio_row
from bench_studies import FRONT_OBJECTIVES
from flapocp.api import solve
from flapocp.spec import load_problem
from flapocp.studies.robustness import perturbed_overrides

#: The finite-span flagship: the flagship problem with the 3-D strips, its default strip count.
FINITE_SPAN = {"aero.model": "finite_span"}
#: Seed of the perturbed instances (studies.robustness uses 7 for its 100).
SEED = 26
#: Iteration counts of the perturbed instances may differ from their median by this fraction.
ITERATION_SPREAD = 0.30


def finite_span_rows(flagship_s: float, repeats: int, quick: bool) -> list[dict]:
    """The three measurements of the module docstring; ``flagship_s``: this run's quasi-steady
    flagship solve (median)."""
    solved = median_solve(FLAGSHIP, FINITE_SPAN, repeats)
    rows = [ratio_row("finite_span", "flagship: finite_span / quasi_steady", solved["median_s"], flagship_s,
                      None if quick else ("<=", 3.0), **{k: v for k, v in solved.items() if k != "median_s"})]
    rows.append(_perturbed_row(3 if quick else 10, quick))
    points = 6 if quick else 20
    start = time.perf_counter()
    front = pareto.front(load_problem(FLAGSHIP, {**FINITE_SPAN, **NO_REFINE}), *FRONT_OBJECTIVES, points, workers=2)
    seconds = time.perf_counter() - start
    good = [row for row in front if row.get("success")]
    rows.append(ratio_row("finite_span", f"{points}-point front / one finite_span solve", seconds, solved["median_s"],
                          None if quick else ("<=", 5.0), status=f"{len(good)}/{len(front)} points solved",
                          iterations=sum(int(row.get("iterations") or 0) for row in front)))
    return rows


def _perturbed_row(count: int, quick: bool) -> dict:
    """``count`` perturbed finite-span flagships, one solve each: statuses and iteration spread."""
    rng = np.random.default_rng(SEED)
    base = load_problem(FLAGSHIP, FINITE_SPAN)
    statuses, iterations = [], []
    for _ in range(count):
        problem = load_problem(FLAGSHIP, {**FINITE_SPAN, **perturbed_overrides(base, rng), **NO_REFINE})
        solution = solve(problem, workers=1)
        statuses.append(solution.status)
        iterations.append(int(solution.solver["iterations"]))
    median = statistics.median(iterations)
    spread = max(abs(n - median) for n in iterations) / median
    solved = sum(status == "optimal" for status in statuses)
    row = {"section": "finite_span", "case": f"{count} perturbed instances: max |iterations / median - 1|",
           "median_s": spread, "unit": "(fraction)", "iterations": f"{min(iterations)}-{max(iterations)} (median {median:g})",
           "status": f"{solved}/{count} optimal; max_iter {statuses.count('max_iter')}"}
    if not quick:
        row["target"] = f"all optimal, spread <= {ITERATION_SPREAD:g}"
        row["met"] = solved == count and spread <= ITERATION_SPREAD
    return row
