"""``flapocp sweep`` and ``flapocp pareto``: parse their flags, run the study, print progress on
stderr as each point finishes, write the CSV, the figure and (pareto) every point's files."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from flapocp.cli.interrupt import _CtrlC
from flapocp.cli.output import _check_out, _key_unit, _staged, _study_document, price_unit, unit_headers
from flapocp.results import with_unit
from flapocp.spec import METRIC_UNITS, ProblemError, override_problem

EXIT_OK, EXIT_SOLVER_FAILED = 0, 1
#: The files each study writes to ``--out``, the main result first (moved in last).
SWEEP_FILES = ("sweep.csv", "sweep.png")
PARETO_FILES = ("front.csv", "front.png", "points")


def run_sweep(problem: Any, args: argparse.Namespace) -> int:
    """``flapocp sweep``: every value validated before any work, then the points."""
    from flapocp.studies.sweep import is_numeric, parse_values, sweep

    try:
        values = parse_values(args.values)
    except ValueError as error:
        raise ProblemError("--values", args.values, str(error), "A:B:N or v1,v2,...") from None
    for value in values:  # a bad key or value stops here, exit 2, naming the key and what it allows
        override_problem(problem, {args.param: value})
    workers = args.workers
    out = args.out or Path(f"sweep-{Path(args.problem).stem}")
    _check_out(out, SWEEP_FILES, args.force)
    numeric = is_numeric(values)
    report = progress(len(values), workers, lambda row: f"{args.param}={_show(row['value'])}")
    finished: list[dict] = []

    def collect(rows: list[dict]) -> None:
        finished.extend(rows)
        report(rows)

    try:
        rows = sweep(problem, args.param, values, workers, args.dask, collect)
    except KeyboardInterrupt:  # Ctrl-C keeps what finished: those rows, written whole, then exit 130
        if finished:
            _write_sweep(sorted(finished, key=lambda row: row["index"]), problem, args, out, numeric, _UNCHECKED,
                         summary=False)
            sys.stderr.write(f"interrupted after {len(finished)} of {len(values)} points: {out}/sweep.csv holds them\n")
        raise
    return _write_sweep(rows, problem, args, out, numeric, args.ctrl_c)


class _Unchecked:
    """A Ctrl-C flag that lets a write finish (the partial result of an interrupted sweep)."""

    def check(self) -> None:
        """Never raises."""


_UNCHECKED = _Unchecked()


def _write_sweep(rows: list[dict], problem: Any, args: argparse.Namespace, out: Path, numeric: bool, ctrl_c: Any,
                 summary: bool = True) -> int:
    """sweep.csv and sweep.png of ``rows``, then (``summary``) the summary line or --json; the exit code."""
    from flapocp.studies.sweep import rows_to_columns

    columns = rows_to_columns(rows, first=("index", "value", "status", "success"))
    units = {"value": _key_unit(args.param) if numeric else None, **_price_units(columns, problem)}
    stem = Path(args.problem).stem
    xlabel = with_unit(args.param, _key_unit(args.param) if numeric else None)
    _write_study(out, SWEEP_FILES, columns, units, lambda columns, path: _plots().plot_sweep(
        columns, args.param, f"{stem}: sweep of {args.param}", path, xlabel=xlabel, bounds=_bounds(problem)),
        ctrl_c)
    succeeded = sum(bool(row["success"]) for row in rows)
    if summary and args.json:
        print(json.dumps(_study_document(problem, columns, out, SWEEP_FILES, param=args.param)))
    elif summary:
        print(f"written  {out}/sweep.csv, sweep.png  ({succeeded}/{len(rows)} points succeeded)")
    return EXIT_OK if succeeded == len(rows) else EXIT_SOLVER_FAILED


def run_pareto(problem: Any, args: argparse.Namespace) -> int:
    """``flapocp pareto``: the anchors, the points, the repairs; then the front and every point."""
    from flapocp.studies.pareto import front, parse_objectives
    from flapocp.studies.sweep import rows_to_columns

    first, second = parse_objectives(args.objectives)
    if args.points < 2:
        raise ProblemError("--points", str(args.points), "must be >= 2")
    workers = args.workers
    out = args.out or Path(f"pareto-{Path(args.problem).stem}")
    _check_out(out, PARETO_FILES, args.force)
    report = progress(args.points, workers, lambda row: f"{second.metric} bound {row['value']:.6g}")
    try:
        rows = front(problem, first, second, args.points, workers, args.dask, report,
                     report=lambda message: _say(message))
    except RuntimeError as error:
        sys.stderr.write(f"error: {error}\n")
        return EXIT_SOLVER_FAILED
    columns = rows_to_columns(rows, first=("index", "eps", "status", "success", first.metric, second.metric, "price",
                                           "dominated", "knee", "retry"))
    eps_problem = override_problem(problem, {f"objective.{first.sense}": first.metric})
    units = {"eps": METRIC_UNITS.get(second.metric), "price": price_unit(first.metric, second.metric),
             **_price_units(columns, eps_problem)}
    stem = Path(args.problem).stem

    def write(stage: Path) -> None:
        _plots().plot_front(columns_with_units, first.metric, second.metric, f"{stem}: {first.metric} vs {second.metric}",
                            stage / "front.png", bounds=_bounds(problem))
        _write_points(stage / "points", rows, first, second, stem)

    columns_with_units = unit_headers(columns, units)
    _write_files(out, PARETO_FILES, columns_with_units, write, args.ctrl_c)
    succeeded = sum(bool(row["success"]) for row in rows)
    if args.json:
        print(json.dumps(_study_document(problem, columns, out, PARETO_FILES,
                                         objectives=[f"{first.sense}:{first.metric}", f"{second.sense}:{second.metric}"])))
    else:
        print(f"written  {out}/front.csv, front.png, points/  ({succeeded}/{len(rows)} points optimal)")
    return EXIT_OK if succeeded == len(rows) else EXIT_SOLVER_FAILED


def _write_points(folder: Path, rows: Sequence[dict], first: Any, second: Any, stem: str) -> None:
    """``points/NN/``: each point's ``solution.json`` (with its warm start), ``trajectories.csv``
    and ``problem.yaml`` (the point's problem, guesses at its optimum: ``flapocp evaluate``
    replays it, ``flapocp solve ... --warm-start .../solution.json`` re-solves it)."""
    from flapocp.results import atomic_write_text, problem_yaml_text, write_solution

    width = max(2, len(str(len(rows) - 1)))
    for row in rows:
        point = folder / f"{row['index']:0{width}d}"
        point.mkdir(parents=True, exist_ok=True)
        solution, problem = row.get("_solution"), row.get("_problem")
        if solution is not None:
            write_solution(solution, point, frequency=_frequency(solution, problem))
        if problem is not None:
            bound = f"{second.metric} {'>=' if second.sense == 'maximize' else '<='} {row['eps']:.6g}"
            comment = (f"Point {row['index']} of the {first.metric}/{second.metric} front of {stem}: {first.sense} "
                       f"{first.metric} with {bound} {METRIC_UNITS.get(second.metric) or ''}".rstrip()
                       + f"; {row['status']}. The guesses are the point's optimum: `flapocp evaluate` replays it.")
            atomic_write_text(point / "problem.yaml", problem_yaml_text(problem.to_dict(), comment))


def _frequency(solution: Any, problem: Any) -> float | None:
    """The flapping frequency of a solution (Hz): its variable, else the problem's value."""
    if "kinematics.frequency" in solution.variables:
        return solution.variables["kinematics.frequency"]
    return problem.value("kinematics.frequency") if problem is not None else None


def _price_units(columns: dict[str, list], problem: Any) -> dict[str, str | None]:
    """``price.METRIC`` -> d objective / d bound's unit (objective unit over the metric's)."""
    objective = problem.objective.metric if problem.objective is not None else None
    return {name: price_unit(objective, name.rsplit(".", 1)[-1]) for name in columns
            if name.startswith("price.") and objective is not None}


def _bounds(problem: Any) -> dict[str, tuple[float, float]]:
    """Each free variable's box, for the figures."""
    return {path: (box.min, box.max) for path, box in problem.free_variables().items()}


def _show(value: Any) -> str:
    """A swept value in a progress line: numbers with 6 digits, words as they are."""
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _say(message: str) -> None:
    sys.stderr.write(message + "\n")
    sys.stderr.flush()


def _plots() -> Any:
    import flapocp.plots

    return flapocp.plots


def _write_study(
    out: Path, files: Sequence[str], columns: dict[str, list], units: dict[str, str | None],
    plot: Callable[[dict[str, list], Path], None], ctrl_c: _CtrlC,
) -> None:
    """The study's CSV (headers with units) and its figure, all or nothing."""
    with_units = unit_headers(columns, units)
    _write_files(out, files, with_units, lambda stage: plot(with_units, stage / files[1]), ctrl_c)


def _write_files(out: Path, files: Sequence[str], columns: dict[str, list], extra: Callable[[Path], None],
                 ctrl_c: _CtrlC) -> None:
    """``files[0]`` (the CSV of ``columns``) and what ``extra`` writes into the stage, all or nothing."""
    from flapocp.results import atomic_write_text, csv_text

    with _staged(out, files, ctrl_c) as stage:
        extra(stage)
        atomic_write_text(stage / files[0], csv_text(columns))


def progress(total: int, workers: int, label: Callable[[dict], str]) -> Callable[[list[dict]], None]:
    """A stderr line per finished point of a study, with the time since the study started and
    an estimate of the time left: the mean time of the finished points times those left,
    shared by the workers."""
    started = time.perf_counter()
    done: list[float] = []

    def report(rows: list[dict]) -> None:
        for row in rows:
            seconds = float(row.get("wall_time_s") or 0.0)
            done.append(seconds)
            left = total - len(done)
            eta = sum(done) / len(done) * left / max(1, min(workers, left)) if left else 0.0
            sys.stderr.write(f"[{len(done)}/{total}] {label(row)}: {row['status']} ({seconds:.2f} s; "
                             f"elapsed {_clock(time.perf_counter() - started)}, ETA {_clock(eta)})\n")
        sys.stderr.flush()

    return report


def _clock(seconds: float) -> str:
    """``42 s``, ``3 min 05 s``, ``1 h 02 min``."""
    seconds = max(0, round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    minutes, seconds = divmod(seconds, 60)
    if minutes < 60:
        return f"{minutes} min {seconds:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"
