"""Section ``free_flight``: does the flying bird solve as fast as the trimmed one (issue #28 item 6)?

In one run, ``repeats`` solves of each case alternated (so that all see the same load of the
shared machine), medians; every solve is ``flapocp solve NAME`` in process (``strategy.solve``),
one worker, 2N check off:

- the trimmed pigeon (``pigeon_cruise_min_power``: cycle means balanced at 10 m/s,
  ``constraints.trim``), the baseline: a rigid quasi-steady wing without states, so it solves on
  the explicit averages (``ocp.explicit``); the same on the collocation NLP too, for context;
- the level-cruise pigeon under free flight (``pigeon_free_flight_min_cost``: the orbit of the
  whole bird, ``climb_rate = 0``, ``flight_speed = 10``): target <= 3x the trimmed one;
- the same with the stability bound binding (``pigeon_free_flight_stable_min_cost``): target
  <= 10x;
- for context, the three with ``solver.threads: 2`` (the interval functions' maps on two threads;
  the same iterates), each against the trimmed pigeon on one thread.

Then where each solve's time goes (its last run): every IPOPT run's iterations (the ``iterations``
column: the first NLP's, then each spectral-radius round's, which builds an NLP with the
variational rows and runs IPOPT again), IPOPT's own time and its function evaluations, the
verification, and the rest (model and NLP construction, the orbit at the guess).
``--quick``: one repeat, no targets.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Iterator
from contextlib import contextmanager

from bench_common import NO_REFINE, ratio_row
from flapocp.ocp import optimal_control, spectral_rounds, strategy
from flapocp.ocp.optimal_control import OCPCache
from flapocp.spec import load_problem

TRIMMED = "pigeon_cruise_min_power"
LEVEL = "pigeon_free_flight_min_cost"
STABLE = "pigeon_free_flight_stable_min_cost"
#: Issue #28's targets: free flight / trimmed, stable free flight / trimmed.
TARGETS = {LEVEL: 3.0, STABLE: 10.0}
#: The modules whose ``run_ipopt`` a solve calls: the first NLP's (``optimal_control``) and the
#: spectral-radius rounds' (``spectral_rounds``); :func:`_recorded` counts every IPOPT run.
IPOPT_CALLERS = (optimal_control, spectral_rounds)


@contextmanager
def _recorded() -> Iterator[list]:
    """Every IPOPT run inside the block (its outcome), by wrapping the callers' ``run_ipopt``."""
    runs: list = []
    originals = [caller.run_ipopt for caller in IPOPT_CALLERS]

    def recording(original):
        def run(*args, **kwargs):
            outcome = original(*args, **kwargs)
            runs.append(outcome)
            return outcome
        return run

    try:
        for caller, original in zip(IPOPT_CALLERS, originals):
            caller.run_ipopt = recording(original)
        yield runs
    finally:
        for caller, original in zip(IPOPT_CALLERS, originals):
            caller.run_ipopt = original


def _timed_solve(name: str, explicit: bool = True, threads: int = 1) -> tuple[float, object, list]:
    """Wall time of one solve of ``name`` as ``flapocp solve NAME`` runs it in process (2N check
    off; ``explicit=False``: on the collocation NLP even for a wing without states; ``threads``:
    ``solver.threads``), the solution and every IPOPT run's outcome."""
    problem = load_problem(name, {**NO_REFINE, "solver.threads": threads})
    with _recorded() as runs:
        start = time.perf_counter()
        solution = strategy.solve(problem, workers=1, ocps=OCPCache(explicit), refine=False)
        seconds = time.perf_counter() - start
    return seconds, solution, runs


def free_flight_rows(repeats: int, quick: bool) -> list[dict]:
    """The rows of the module docstring."""
    cases = {"trimmed": (TRIMMED, True, 1), "trimmed, collocation NLP": (TRIMMED, False, 1), "level": (LEVEL, True, 1),
             "stable": (STABLE, True, 1), "trimmed, 2 threads": (TRIMMED, True, 2), "level, 2 threads": (LEVEL, True, 2),
             "stable, 2 threads": (STABLE, True, 2)}
    times: dict[str, list[float]] = {case: [] for case in cases}
    last: dict[str, tuple] = {}
    _timed_solve(TRIMMED)  # untimed: the process's first solve loads IPOPT and MUMPS
    for _ in range(1 if quick else max(repeats, 1)):
        for case, (name, explicit, threads) in cases.items():
            seconds, solution, runs = _timed_solve(name, explicit, threads)
            times[case].append(seconds)
            last[case] = (seconds, solution, runs)
    base = statistics.median(times["trimmed"])
    labels = {"trimmed": f"trimmed pigeon ({TRIMMED}, explicit averages: no states)",
              "trimmed, collocation NLP": f"trimmed pigeon on the collocation NLP ({TRIMMED}) / trimmed",
              "level": f"free flight ({LEVEL}) / trimmed",
              "stable": f"free flight, stability bound binding ({STABLE}) / trimmed",
              **{f"{case}, 2 threads": f"{case}, solver.threads 2 / trimmed (1 thread)" for case in ("trimmed", "level", "stable")}}
    rows = []
    for case, (name, _, threads) in cases.items():
        seconds, solution, runs = last[case]
        median = statistics.median(times[case])
        figures = {"iterations": " + ".join(str(run.iterations) for run in runs), "status": solution.status,
                   "objective": solution.objective["value"]}
        if case == "trimmed":
            rows.append({"section": "free_flight", "case": labels[case], "median_s": median, **figures})
        else:
            target = None if quick or name not in TARGETS or threads > 1 else ("<=", TARGETS[name])
            rows.append(ratio_row("free_flight", labels[case], median, base, target, **figures))
        rows.extend(_split_rows(case, seconds, solution, runs))
    return rows


def _split_rows(name: str, seconds: float, solution, runs: list) -> list[dict]:
    """Where the last run's time went: IPOPT (its function evaluations apart) over every run,
    the verification, and the rest (model and NLP construction, the orbit at the guess)."""
    ipopt = sum(run.wall_time_s for run in runs)
    functions = sum(run.function_time_s for run in runs)
    verification = float(solution.solver.get("verification_s", 0.0))
    figures = {f"IPOPT linear algebra and internals, {len(runs)} run(s)": ipopt - functions,
               "IPOPT function evaluations": functions, "verification": verification,
               "construction and the rest": seconds - ipopt - verification}
    return [{"section": "free_flight", "case": f"{name}, last run: {key}", "median_s": value}
            for key, value in figures.items()]
