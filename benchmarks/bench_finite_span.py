"""Section ``finite_span``: is the finite-span model the one to optimise with (issue #26 item 2)?

All in one run, each as a ratio to a baseline measured in the same run:

- the flagship (E free, tip bound) under ``aero.model: finite_span`` at its default strips (and
  lag nodes) against the quasi-steady flagship, ``repeats`` solves of each alternated, medians:
  target <= 3x. A finite-span solve starts from the quasi-steady optimum
  (``ocp.strategy.quasi_steady_start``): its time and iterations count both;
- 10 perturbed instances of the finite-span flagship (``studies.robustness.perturbed_overrides``,
  fixed seed): every one solves, none at max_iter (nor rescued by a fallback), every iteration
  count within +-30 % of their median (the row's ``median_s`` is the largest relative deviation
  from the median), counting every IPOPT iteration of the solve; a second row, without a target,
  counts the finite-span NLP's alone;
- a 20-point efficiency / net-thrust front of the finite-span flagship (2 workers) against one
  finite-span flagship solve: target <= 5x.

``--quick``: 3 instances and a 6-point front, no targets.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import flapocp.studies.pareto as pareto
from bench_common import FLAGSHIP, NO_REFINE, median_time, ratio_row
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


def finite_span_rows(repeats: int, quick: bool) -> list[dict]:
    """The three measurements of the module docstring."""
    # the two flagships alternated, so that both see the same load (the shared machine's drifts)
    times: dict[str, list[float]] = {"quasi_steady": [], "finite_span": []}
    last = {}
    for _ in range(max(repeats, 1)):
        for model in times:
            seconds, last[model] = median_time(
                lambda: solve(load_problem(FLAGSHIP, {"aero.model": model, **NO_REFINE}), workers=1), 1)
            times[model].append(seconds)
    base, seconds = (statistics.median(times[model]) for model in times)
    fs = last["finite_span"]
    rows = [{"section": "finite_span", "case": "flagship: quasi_steady, alternated with finite_span", "median_s": base,
             "iterations": last["quasi_steady"].solver["iterations"], "status": last["quasi_steady"].status,
             "objective": last["quasi_steady"].objective["value"]},
            ratio_row("finite_span", "flagship: finite_span / quasi_steady (alternated)", seconds, base,
                      None if quick else ("<=", 3.0), iterations=_iterations_text(fs),
                      objective=fs.objective["value"] if fs.objective else None, status=fs.status)]
    rows.extend(_perturbed_rows(3 if quick else 10, quick))
    points = 6 if quick else 20
    times_fs = statistics.median(times["finite_span"])
    start = time.perf_counter()
    front = pareto.front(load_problem(FLAGSHIP, {**FINITE_SPAN, **NO_REFINE}), *FRONT_OBJECTIVES, points, workers=2)
    seconds = time.perf_counter() - start
    good = [row for row in front if row.get("success")]
    rows.append(ratio_row("finite_span", f"{points}-point front / one finite_span solve", seconds, times_fs,
                          None if quick else ("<=", 5.0), status=f"{len(good)}/{len(front)} points solved",
                          iterations=sum(int(row.get("iterations") or 0) for row in front)))
    return rows


def _iterations_text(solution) -> str:
    """IPOPT iterations of a finite-span solve: the quasi-steady start's + the finite-span NLP's."""
    start = solution.solver.get("quasi_steady_start") or {}
    return f"{start.get('iterations', 0)} + {solution.solver['iterations']}"


def _spread(counts: list[int]) -> tuple[float, float]:
    """The median of ``counts`` and the largest relative deviation from it."""
    median = statistics.median(counts)
    return median, max(abs(n - median) for n in counts) / median


def _perturbed_rows(count: int, quick: bool) -> list[dict]:
    """``count`` perturbed finite-span flagships, one solve each: statuses and iteration spread,
    of every IPOPT iteration of the solve (the quasi-steady start's, a failed first attempt's
    are not counted by the solver block, so fallbacks are listed) and of the finite-span NLP's."""
    rng = np.random.default_rng(SEED)
    base = load_problem(FLAGSHIP, FINITE_SPAN)
    statuses, totals, own, fallbacks = [], [], [], 0
    for _ in range(count):
        problem = load_problem(FLAGSHIP, {**FINITE_SPAN, **perturbed_overrides(base, rng), **NO_REFINE})
        solution = solve(problem, workers=1)
        statuses.append(solution.status)
        start = int((solution.solver.get("quasi_steady_start") or {}).get("iterations", 0))
        own.append(int(solution.solver["iterations"]))
        totals.append(start + own[-1])
        fallbacks += bool(solution.solver.get("fallback"))
    solved = sum(status == "optimal" for status in statuses)
    status = f"{solved}/{count} optimal; max_iter {statuses.count('max_iter')}; fallbacks {fallbacks}"
    rows = []
    for label, counts, target in (("every IPOPT iteration of the solve", totals, True),
                                  ("the finite-span NLP's alone", own, False)):
        median, spread = _spread(counts)
        row = {"section": "finite_span", "case": f"{count} perturbed instances, {label}: max |iterations / median - 1|",
               "median_s": spread, "unit": "(fraction)", "iterations": f"{min(counts)}-{max(counts)} (median {median:g})",
               "status": status}
        if target and not quick:
            row["target"] = f"all optimal, spread <= {ITERATION_SPREAD:g}"
            row["met"] = solved == count and not fallbacks and spread <= ITERATION_SPREAD
        rows.append(row)
    return rows
