"""Section ``free_flight``: does the flying bird solve as fast as the trimmed one (issue #28 item 6)?

In one run, ``repeats`` solves of each case alternated (so that all see the same load of the
shared machine), medians; every solve is ``flapocp solve NAME`` in process (``strategy.solve``),
one worker, 2N check off:

- the trimmed pigeon (``pigeon_cruise_min_power``: cycle means balanced at 10 m/s,
  ``constraints.trim``), the baseline;
- the level-cruise pigeon under free flight (``pigeon_free_flight_min_cost``: the orbit of the
  whole bird, ``climb_rate = 0``, ``flight_speed = 10``): target <= 3x the trimmed one;
- the same with the stability bound binding (``pigeon_free_flight_stable_min_cost``): target
  <= 10x.

Then where each free-flight solve's time goes (the last run's solver block): IPOPT's iterations,
its function evaluations, the construction and the verification, and for the stable one the
spectral-radius rounds (each round builds an NLP with the variational rows and runs IPOPT again).
``--quick``: one repeat, no targets.
"""

from __future__ import annotations

import statistics
import time

from bench_common import NO_REFINE, ratio_row
from flapocp.ocp import strategy
from flapocp.ocp.optimal_control import OCPCache
from flapocp.spec import load_problem

TRIMMED = "pigeon_cruise_min_power"
LEVEL = "pigeon_free_flight_min_cost"
STABLE = "pigeon_free_flight_stable_min_cost"
#: Issue #28's targets: free flight / trimmed, stable free flight / trimmed.
TARGETS = {LEVEL: 3.0, STABLE: 10.0}
#: The solver block's figures reported per free-flight case.
SPLIT = ("ipopt_time_s", "function_evaluation_s", "construction_s", "verification_s")


def _timed_solve(name: str) -> tuple[float, object, int]:
    """Wall time of one solve of ``name`` as ``flapocp solve NAME`` runs it in process (2N check
    off), the solution and the spectral-radius rounds' NLPs built."""
    cache = OCPCache()
    start = time.perf_counter()
    solution = strategy.solve(load_problem(name, NO_REFINE), workers=1, ocps=cache, refine=False)
    seconds = time.perf_counter() - start
    return seconds, solution, cache.for_problem(load_problem(name, NO_REFINE)).spectral_builds


def free_flight_rows(repeats: int, quick: bool) -> list[dict]:
    """The rows of the module docstring."""
    names = (TRIMMED, LEVEL, STABLE)
    times: dict[str, list[float]] = {name: [] for name in names}
    last: dict[str, tuple] = {}
    for _ in range(1 if quick else max(repeats, 1)):
        for name in names:
            seconds, solution, rounds = _timed_solve(name)
            times[name].append(seconds)
            last[name] = (solution, rounds)
    base = statistics.median(times[TRIMMED])
    trimmed = last[TRIMMED][0]
    rows = [{"section": "free_flight", "case": f"trimmed pigeon ({TRIMMED})", "median_s": base,
             "iterations": trimmed.solver["iterations"], "status": trimmed.status,
             "objective": trimmed.objective["value"]}]
    for name in (LEVEL, STABLE):
        solution, rounds = last[name]
        label = "free flight" if name == LEVEL else "free flight, stability bound binding"
        rows.append(ratio_row("free_flight", f"{label} ({name}) / trimmed", statistics.median(times[name]), base,
                              None if quick else ("<=", TARGETS[name]), iterations=solution.solver["iterations"],
                              objective=solution.objective["value"], status=solution.status))
        for key in SPLIT:
            rows.append({"section": "free_flight", "case": f"{name}: {key[:-2]} (last run)",
                         "median_s": float(solution.solver.get(key, float("nan")))})
        if name == STABLE:
            rows.append({"section": "free_flight", "case": f"{name}: spectral-radius rounds (last run)",
                         "median_s": float(rounds), "unit": "(count)",
                         "iterations": solution.solver["iterations"], "status": "iterations: the last round's"})
    return rows
