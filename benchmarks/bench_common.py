"""What every benchmark section shares: timing, the flagship solve every ratio divides by, rows.

A row is one measurement: ``section``, ``case``, ``median_s`` (the median wall time, or a ratio
or count for the cases that say so in ``unit``), ``iterations``, ``objective``, ``status``,
``evaluations``, ``ratio`` (to the same run's flagship solve), ``target`` and ``met`` (issue #14's
target for that ratio, where it sets one). ``run.py`` writes them to ``results/benchmarks.csv``.
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable
from typing import Any, TypeVar

from flapocp.api import solve
from flapocp.spec import load_problem

#: The problem every study ratio is measured against (README: "the flagship").
FLAGSHIP = "bird_scale_flexible_max_efficiency"
#: The 2N check is off in every timed solve unless a case says otherwise: it is a second solve.
NO_REFINE = {"discretization.refinement_check": False}
#: Columns of results/benchmarks.csv, in order.
COLUMNS = ("section", "case", "median_s", "unit", "iterations", "objective", "status", "evaluations", "ratio",
           "target", "met")

T = TypeVar("T")


def median_time(run: Callable[[], T], repeats: int) -> tuple[float, T]:
    """The median wall time of ``repeats`` calls of ``run`` and the last call's result."""
    times, last = [], None
    for _ in range(max(repeats, 1)):
        start = time.perf_counter()
        last = run()
        times.append(time.perf_counter() - start)
    return statistics.median(times), last


def median_solve(name: str, overrides: dict, repeats: int) -> dict:
    """Median wall time of ``flapocp.solve`` without the 2N check (construction and, for free
    kinematics, the one-harmonic pre-solve included) and the last run's figures."""
    seconds, last = median_time(lambda: solve(load_problem(name, {**overrides, **NO_REFINE}), workers=1), repeats)
    return {
        "median_s": seconds,
        "iterations": last.solver["iterations"],
        "objective": last.objective["value"] if last.objective else None,
        "status": last.status,
    }


def flagship_row(repeats: int) -> dict:
    """The flagship solve every ratio of this run divides by: ``flapocp.solve`` in process, one
    start, one worker, 2N check off (median of ``repeats``)."""
    return {"section": "studies", "case": "flagship solve", **median_solve(FLAGSHIP, {}, repeats)}


def ratio_row(section: str, case: str, seconds: float, flagship_s: float, target: tuple[str, float] | None = None,
              **figures: Any) -> dict:
    """A timed case with its ratio to the flagship solve; ``target``: ``("<=", 3.0)`` and the like."""
    ratio = seconds / flagship_s
    row = {"section": section, "case": case, "median_s": seconds, "ratio": ratio, **figures}
    if target is not None:
        sense, value = target
        row["target"] = f"{sense} {value:g}"
        row["met"] = ratio <= value if sense == "<=" else ratio >= value
    return row


def say(row: dict) -> None:
    """One line per measurement on stderr as it finishes."""
    parts = [f"{row['section']:<10} {str(row['case']):<52} {row['median_s']:10.4g} {row.get('unit', 's')}"]
    if row.get("ratio") not in (None, ""):
        parts.append(f"ratio {row['ratio']:.2f}")
    if row.get("target"):
        parts.append(f"target {row['target']} ({'met' if row['met'] else 'NOT met'})")
    if row.get("iterations") not in (None, ""):
        parts.append(f"{row['iterations']} it")
    if row.get("status") not in (None, ""):
        parts.append(str(row["status"]))
    print("  ".join(parts), file=sys.stderr, flush=True)
