"""Parameter sweeps (``flapocp sweep``): evaluate or solve one problem along one parameter.

A problem without an objective is evaluated at each value; one with an objective is solved,
each point warm-started from its neighbour (within a worker's chunk). Each worker builds the
OCP once (``ocp.optimal_control.OCPCache``) and re-solves it with the point's value; only a key
that changes the NLP's graph (wing geometry, strips, modes, the grid, the aerodynamic model)
builds per point. The values are numbers (``A:B:N`` or a list) or, for a key such as
``aero.model``, the key's own words (``quasi_steady,theodorsen``). Every point is a row of
plain values: the value, status, every metric and variable, each constraint's bound and price,
the spectral radius and the verification figures; failures are rows with their status. Each
finished point is also passed to ``executors.report_item`` (progress as it happens).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml

from flapocp.executors import report_item, run_chunks, split_chunks
from flapocp.ocp.optimal_control import OCPCache
from flapocp.results import Solution, error_summary
from flapocp.spec import Problem, ProblemError, check_count, override_problem
from flapocp.spec.overrides import MAPPING_ORIGIN

#: A swept value: a number, or a word / boolean of a non-numeric key (``aero.model``).
Value = Any
#: Row keys that carry objects rather than CSV cells (``rows_to_columns`` leaves them out).
PRIVATE_PREFIX = "_"


@dataclass(frozen=True)
class SweepChunk:
    """A contiguous run of sweep points for one worker (picklable)."""

    problem: Problem
    key: str
    values: tuple[Value, ...]
    #: index of the chunk's first point in the whole sweep
    first_index: int
    #: keep each point's Solution in the row as ``_solution`` (Pareto points are written out)
    keep_solutions: bool = False


def parse_values(text: str) -> list[Value]:
    """The values of ``--values``: ``A:B:N`` (N numbers from A to B inclusive) or a list
    ``v1,v2,...`` whose items are numbers or, for non-numeric keys, words read as YAML
    scalars (``theodorsen``, ``true``). ValueError when malformed; whether a value suits the
    key is for the problem's validation to say."""
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError("expected A:B:N")
        try:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise ValueError("A:B:N takes numbers (a list v1,v2,... for words)") from None
        if count < 1:
            raise ValueError("N must be >= 1")
        values: list[Value] = np.linspace(start, stop, count).tolist()
    else:
        values = [_item(part.strip()) for part in text.split(",") if part.strip()]
    if not values:
        raise ValueError("no values")
    if any(isinstance(v, float) and not math.isfinite(v) for v in values):
        raise ValueError("values must be finite numbers")
    return values


def _item(text: str) -> Value:
    """One list item: a float when it reads as a number, else its YAML scalar (a word)."""
    try:
        return float(text)
    except ValueError:
        pass
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    return value if isinstance(value, (str, bool)) else text


def is_numeric(values: Sequence[Value]) -> bool:
    """Whether every value is a number (an axis with a unit) rather than a word."""
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def price_column(key: str, entry: dict) -> str:
    """The column of a constraint's price: ``price.METRIC`` (one column per constrained metric
    whatever its bound), ``price.trim.METRIC`` for a trim row."""
    return f"price.{key}" if key.startswith("trim.") else f"price.{entry['metric']}"


def solution_row(solution: Solution, problem: Problem | None = None) -> dict:
    """A solution as a flat row of numbers (and its status).

    Each metric constraint gets ``price.METRIC`` (d objective / d bound) and, given the
    ``problem`` it was solved for, its bound ``constraints.METRIC.min`` (``max``, ``equal``):
    one column per constraint whatever the bound's value.
    """
    row: dict = {"status": solution.status, "success": solution.success}
    row.update(solution.metrics)
    row.update({f"variables.{key}": value for key, value in solution.variables.items()})
    for metric, bound in problem.constraints if problem is not None else ():
        for side in ("min", "max", "equal"):
            if getattr(bound, side) is not None:
                row[f"constraints.{metric}.{side}"] = getattr(bound, side)
    row.update({price_column(key, entry): entry["price"] for key, entry in solution.constraint_prices.items()})
    row["spectral_radius"] = solution.stability.get("spectral_radius")
    row["spectral_radius_check"] = solution.stability.get("spectral_radius_check")
    row.update(solution.verification)
    row["iterations"] = solution.solver.get("iterations")
    row["wall_time_s"] = solution.solver.get("wall_time_s")
    return row


def run_chunk(chunk: SweepChunk, ocps: OCPCache | None = None) -> list[dict]:
    """Evaluate or solve every point of ``chunk`` in order on one built OCP, warm-starting solves."""
    ocps = ocps or OCPCache()
    rows, warm = [], None
    for offset, value in enumerate(chunk.values):
        row, solution = point_row(chunk.problem, chunk.key, value, chunk.first_index + offset, ocps, warm)
        if solution is not None and solution.success:
            warm = solution
        if chunk.keep_solutions:
            row["_solution"] = solution
        report_item(public(row))
        rows.append(row)
    return rows


def point_row(
    base: Problem, key: str, value: Value, index: int, ocps: OCPCache, warm: Solution | None = None,
    overrides: dict | None = None,
) -> tuple[dict, Solution | None]:
    """One point: ``base`` with ``key = value`` (and ``overrides``) evaluated or solved (from
    ``warm`` when given); its row and Solution (None when it raised). A failed point is a row
    with its status, never an exception."""
    start = time.perf_counter()
    row: dict = {"index": index, "value": value}
    solution = None
    try:
        problem = override_problem(base, {key: value, **(overrides or {})})
        ocp = ocps.for_problem(problem)
        if problem.objective is None:
            solution = ocp.evaluate_problem(problem)
        else:
            solution = ocp.solve_problem(problem, warm_start=warm)
        row.update(solution_row(solution, problem))
    except (ProblemError, RuntimeError) as error:
        # a failed point is recorded, never fatal to the study
        row.update({"status": f"error: {error_summary(error)}", "success": False})
    row.setdefault("wall_time_s", time.perf_counter() - start)
    return row, solution


def public(row: dict) -> dict:
    """``row`` without its objects (``_solution``): what a CSV cell or a progress line needs."""
    return {key: value for key, value in row.items() if not key.startswith(PRIVATE_PREFIX)}


def sweep(
    problem: Problem,
    key: str,
    values: Sequence[Value],
    workers: int = 1,
    dask_address: str | None = None,
    on_rows: Callable[[list[dict]], None] | None = None,
    ocps: OCPCache | None = None,
    keep_solutions: bool = False,
) -> list[dict]:
    """Rows of the sweep in value order; ``on_rows`` sees each point's row once, as it
    finishes (on dask: each chunk's rows as the chunk finishes).

    ``ocps`` (in-process runs only) lets the caller's built OCPs serve the points;
    ``keep_solutions`` keeps each point's Solution in its row as ``_solution``.

    Raises
    ------
    ProblemError
        Before any point: an unknown ``key``, a value the key does not allow, no values, or
        ``workers`` not an integer >= 1 (:func:`check_sweep`). A point that fails while it is
        evaluated or solved is a row with its status instead.
    """
    values = check_sweep(problem, key, values)
    check_count("--workers", workers)
    chunks = [
        SweepChunk(problem, key, tuple(part), first, keep_solutions)
        for part, first in _with_offsets(split_chunks(list(values), workers))
    ]
    rows: list[dict] = []
    seen: set[int] = set()

    def tell(finished: list[dict]) -> None:
        new = [public(row) for row in finished if row["index"] not in seen]
        seen.update(row["index"] for row in new)
        if new and on_rows is not None:
            on_rows(new)

    for _, chunk_rows in run_chunks(run_chunk, chunks, workers, dask_address, local=lambda c: run_chunk(c, ocps),
                                    on_item=lambda row: tell([row])):
        rows.extend(chunk_rows)
        tell(chunk_rows)  # the rows no item reported (dask), in order
    return sorted(rows, key=lambda row: row["index"])


def check_sweep(problem: Problem, key: str, values: Sequence[Value], origin: str = MAPPING_ORIGIN) -> list[Value]:
    """``values`` as a list, each one ``key`` takes, else ProblemError (before any point runs).

    Each value is applied as ``flapocp sweep --param`` applies it (``override_problem``; ``origin``
    names the argument in the message: ``--param`` from the command line), so a misspelt key or an
    out-of-range value is the one-line message of ``flapocp.load``.
    """
    # a string is iterable too: "5" would sweep the character, "5,6" its characters
    if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)) or len(values) == 0:
        raise ProblemError(problem.error_file, key, f"the sweep's values must be a non-empty list, got {values!r}",
                           "a list of the key's values, e.g. [5.0, 6.0]")
    points = values.tolist() if isinstance(values, np.ndarray) else list(values)
    for value in points:
        override_problem(problem, {key: value}, origin=origin)
    return points


def _with_offsets(parts: list[list[Value]]) -> Iterator[tuple[list[Value], int]]:
    first = 0
    for part in parts:
        yield part, first
        first += len(part)


def rows_to_columns(rows: list[dict], first: Sequence[str] = ()) -> dict[str, list]:
    """Rows as CSV columns: ``first`` columns, then every key seen, in order of appearance."""
    names: list[str] = list(first)
    for row in rows:
        names += [key for key in row if key not in names and not key.startswith(PRIVATE_PREFIX)]
    return {name: [_cell(row.get(name)) for row in rows] for name in names}


def _cell(value: object) -> object:
    return "" if value is None else value
