"""Section ``studies``: what users run, each as a ratio to one flagship solve of the same run.

The base is ``flapocp.solve`` of the flagship in process (one start, one worker, 2N check off;
``bench_common.flagship_row``). Against it, with issue #14's targets where it sets one:

- the flagship as a whole ``flapocp solve`` process (CLI, 2N check off): target <= 1.3 s; and
  with ``solver.compile`` once on an empty cache (it compiles) and on the filled cache;
- 8 starts, ``flapocp.solve(problem, starts=8, workers=2)``: target <= 3x;
- a 10-point airspeed sweep of the flagship, 5-7 m/s (``flapocp.studies.sweep.sweep``, 2
  workers): target <= 2.5x;
- a 20-point efficiency / net-thrust Pareto front of the flagship (``flapocp.studies.pareto.front``,
  2 workers): target <= 5x;
- the flagship with ``aero.model=theodorsen`` (target <= 2.5x; also with ``aero.lag_nodes=5``) and with
  ``finite_span``;
- the soft stable wing, ``bird_scale_soft_stable_max_efficiency`` (``flapocp.solve`` in process,
  median): target <= 5 s; and, one run without ``--quick``, its variant with the phase free in
  [0, 2 pi);
- the 20-point rigid front (bird_scale_max_efficiency, in process) on the explicit averages and,
  for comparison in the same run, on the collocation NLP.

Every study runs once (``--quick``: 3 starts, 4 sweep points, 6 front points, no targets).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from unittest import mock

import numpy as np

import flapocp.studies.pareto as pareto
from bench_common import FLAGSHIP, NO_REFINE, median_solve, median_time, ratio_row
from flapocp.api import solve
from flapocp.ocp.compiled import CACHE_ENV
from flapocp.ocp.optimal_control import OCPCache
from flapocp.spec import Objective, load_problem
from flapocp.studies.sweep import sweep

#: The rigid problem of the rigid front (and of the NSGA-II comparison, bench_nsga).
RIGID = "bird_scale_max_efficiency"
#: The stability-constrained soft wing (issue #14 item 4) and its variant with the phase free.
SOFT_STABLE = "bird_scale_soft_stable_max_efficiency"
PHASE_FREE = {"kinematics.phase.max": 6.28318}
#: The front's objectives: both maximised; the problem's own net_thrust >= 0 gives way to eps.
FRONT_OBJECTIVES = (Objective("efficiency", "maximize"), Objective("net_thrust", "maximize"))
#: Airspeeds of the sweep (m/s).
SWEEP_RANGE = (5.0, 7.0)


def full_sizes(quick: bool) -> dict[str, int]:
    """Starts, sweep points and front points of this run."""
    return {"starts": 3, "sweep": 4, "front": 6} if quick else {"starts": 8, "sweep": 10, "front": 20}


def rigid_front(points: int, explicit: bool = True) -> tuple[float, list[dict]]:
    """Wall time and rows of the rigid front in process; ``explicit=False``: every OCP of the
    front on the collocation NLP (the front makes its own OCPCache: it is given that default)."""
    problem = load_problem(RIGID, NO_REFINE)
    cache = partial(OCPCache, explicit=explicit)
    with mock.patch.object(pareto, "OCPCache", cache):
        start = time.perf_counter()
        rows = pareto.front(problem, *FRONT_OBJECTIVES, points, workers=1)
        return time.perf_counter() - start, rows


def flexible_front(points: int) -> tuple[float, list[dict]]:
    """Wall time and rows of the flagship's efficiency / net-thrust front (2 workers, 2N check
    off): a row of this section and the front of ``bench_nsga_flexible``."""
    problem = load_problem(FLAGSHIP, NO_REFINE)
    start = time.perf_counter()
    rows = pareto.front(problem, *FRONT_OBJECTIVES, points, workers=2)
    return time.perf_counter() - start, rows


def _seconds_target(seconds: float, limit_s: float, quick: bool) -> dict:
    """The ``target`` and ``met`` cells of a row whose target is a time, not a ratio (none with
    ``--quick``)."""
    return {} if quick else {"target": f"<= {limit_s:g} s", "met": seconds <= limit_s}


def _front_figures(rows: list[dict]) -> dict:
    solved = [row for row in rows if row.get("success")]
    return {"status": f"{len(solved)}/{len(rows)} points solved",
            "iterations": sum(int(row.get("iterations") or 0) for row in rows)}


def _cli_flagship(repeats: int, extra: tuple[str, ...] = (), env: dict[str, str] | None = None) -> float:
    """Median wall time of the whole ``flapocp solve`` process of the flagship (2N check off)."""
    command = [sys.executable, "-m", "flapocp", "solve", FLAGSHIP, "--set", "discretization.refinement_check=false",
               "--workers", "1", *extra]
    environment = {**os.environ, **(env or {})}
    seconds, _ = median_time(lambda: subprocess.run(command, check=True, capture_output=True, env=environment),
                             repeats)
    return seconds


def _compiled_flagship_rows(repeats: int, quick: bool) -> list[dict]:
    """The whole process with ``solver.compile`` (docs/performance.md): once on an empty cache
    (the compiler runs: the build cost), then the median on the filled cache (the reuse)."""
    extra = ("--set", "solver.compile=true")
    with tempfile.TemporaryDirectory() as cache:
        env = {CACHE_ENV: cache}
        cold = _cli_flagship(1, extra, env)
        warm = _cli_flagship(repeats, extra, env)
    return [
        {"section": "studies", "case": "flagship: whole process, solver.compile, empty cache (compiles)",
         "median_s": cold},
        {"section": "studies", "case": "flagship: whole process, solver.compile, filled cache", "median_s": warm,
         **_seconds_target(warm, 1.3, quick)},
    ]


def study_rows(flagship_s: float, repeats: int, quick: bool, rigid: tuple[float, list[dict]] | None = None,
               report: Callable[[dict], None] = lambda row: None,
               flexible: tuple[float, list[dict]] | None = None) -> list[dict]:
    """The section's rows (module docstring); ``rigid``, ``flexible``: the explicit rigid front
    and the flagship's front (``flexible_front``) if already run."""
    sizes = full_sizes(quick)

    def target(value: float, sense: str = "<=") -> tuple[str, float] | None:
        return None if quick else (sense, value)

    rows: list[dict] = []

    def add(row: dict) -> None:
        rows.append(row)
        report(row)

    seconds = _cli_flagship(repeats)
    add({"section": "studies", "case": "flagship: whole flapocp solve process", "median_s": seconds,
         "ratio": seconds / flagship_s, **_seconds_target(seconds, 1.3, quick)})
    for row in _compiled_flagship_rows(repeats, quick):
        add({**row, "ratio": row["median_s"] / flagship_s})
    problem = load_problem(FLAGSHIP, NO_REFINE)
    start = time.perf_counter()
    multi = solve(problem, starts=sizes["starts"], workers=2)
    add(ratio_row("studies", f"flagship: {sizes['starts']} starts, 2 workers", time.perf_counter() - start, flagship_s,
                  target(3.0), status=f"{multi.starts['converged']}/{sizes['starts']} converged"))
    values = np.linspace(*SWEEP_RANGE, sizes["sweep"]).tolist()
    start = time.perf_counter()
    points = sweep(problem, "aero.airspeed", values, workers=2)
    add(ratio_row("studies", f"flagship: {sizes['sweep']}-point airspeed sweep, 2 workers", time.perf_counter() - start,
                  flagship_s, target(2.5), **_front_figures(points)))
    front_s, front = flexible if flexible is not None else flexible_front(sizes["front"])
    add(ratio_row("studies", f"flagship: {sizes['front']}-point efficiency/net_thrust front, 2 workers",
                  front_s, flagship_s, target(5.0), **_front_figures(front)))
    # the Theodorsen flagship as the default (lag states per strip) and with lag states at 5 span
    # nodes (aero.lag_nodes, metrics within 1.1e-6 on the flagship, docs/performance.md)
    for label, overrides, goal in (("aero.model=theodorsen", {"aero.model": "theodorsen"}, 2.5),
                                   ("aero.model=theodorsen, aero.lag_nodes=5",
                                    {"aero.model": "theodorsen", "aero.lag_nodes": 5}, 2.5),
                                   ("aero.model=finite_span", {"aero.model": "finite_span"}, None)):
        row = median_solve(FLAGSHIP, overrides, repeats)
        add(ratio_row("studies", f"flagship: {label}", row.pop("median_s"), flagship_s,
                      target(goal) if goal else None, **row))
    # item 4: the soft stable wing (target 5 s, not a ratio) and, once, its phase-free variant
    soft = median_solve(SOFT_STABLE, {}, repeats)
    soft_s = soft.pop("median_s")
    add({**ratio_row("studies", f"{SOFT_STABLE}: flapocp.solve", soft_s, flagship_s, **soft),
         **_seconds_target(soft_s, 5.0, quick)})
    if not quick:
        free = median_solve(SOFT_STABLE, PHASE_FREE, 1)
        add(ratio_row("studies", f"{SOFT_STABLE}, phase in [0, 2 pi): one run", free.pop("median_s"), flagship_s,
                      **free))
    explicit_s, explicit_rows = rigid if rigid is not None else rigid_front(sizes["front"])
    add(ratio_row("studies", f"rigid: {sizes['front']}-point front, explicit averages, in process", explicit_s,
                  flagship_s, **_front_figures(explicit_rows)))
    collocation_s, collocation_rows = rigid_front(sizes["front"], explicit=False)
    add(ratio_row("studies", f"rigid: {sizes['front']}-point front, collocation NLP, in process", collocation_s,
                  flagship_s, **_front_figures(collocation_rows)))
    return rows
