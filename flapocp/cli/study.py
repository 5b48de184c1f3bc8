"""``flapocp sweep`` and ``flapocp pareto``: parse their flags, run the study, print progress on
stderr as each point finishes, write the CSV, the figure and (pareto) every point's files."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from flapocp.cli.interrupt import UNCHECKED, _CtrlC
from flapocp.cli.output import _check_out, _key_unit, _staged, _study_document, unit_headers
from flapocp.results import with_unit
from flapocp.spec import METRIC_UNITS, ProblemError, check_count, override_problem, price_unit

EXIT_OK, EXIT_SOLVER_FAILED = 0, 1
#: the status of a point that a Ctrl-C stopped before it finished
INTERRUPTED = "interrupted"
#: The files each study writes to ``--out``, the main result first (moved in last).
SWEEP_FILES = ("sweep.csv", "sweep.png")
PARETO_FILES = ("front.csv", "front.png", "points")


#: The ``(allowed: ...)`` of a solve, sweep of solves or front of a problem with nothing free.
FREEDOM_TEXT = ("a problem with at least one {min, max} variable, e.g. --set 'kinematics.frequency={min: 2, max: 8, "
                "guess: 4}'")


def require_freedom(problem: Any, what: str, allowed: str = FREEDOM_TEXT) -> None:
    """Refuse (exit 2, before any work) to optimise a problem that has nothing to optimise: no
    free variable and no collocated motion. Its "optimum" would be its evaluation, reported as
    optimal (a front of N identical points, "N/N optimal", a knee and prices).

    Raises
    ------
    ProblemError
        ``problem`` has no decision.
    """
    if problem.has_decisions():
        return
    raise ProblemError(getattr(problem, "error_file", problem.source), "(variables)",
                       f"no free variables: {what} has nothing to optimise", allowed)


def run_sweep(problem: Any, args: argparse.Namespace) -> int:
    """``flapocp sweep``: every value validated before any work, then the points."""
    from flapocp.studies.sweep import check_sweep, is_numeric, parse_values, sweep

    try:
        values = parse_values(args.values)
    except ValueError as error:
        raise ProblemError("--values", args.values, str(error), "A:B:N or v1,v2,...") from None
    check_sweep(problem, args.param, values, origin="--param")  # a bad key or value: exit 2, before any work
    if problem.objective is not None:  # an evaluate sweep (no objective) of a fixed problem is fine
        require_freedom(problem, "a sweep of solves", f"{FREEDOM_TEXT}, or no objective (a sweep of evaluations)")
    workers = args.workers
    kept, again = {}, list(range(len(values)))
    if getattr(args, "resume", None) is not None:
        from flapocp.cli.resume import resumable

        if args.out is not None and args.out.resolve() != args.resume.resolve():
            raise ProblemError(str(args.out), "--out", "differs from --resume (a resumed study is written where it was)",
                               f"--out {args.resume} or no --out")
        kept, again = resumable(args.resume, SWEEP_FILES[0], "value", values)
        args.out, args.force = args.resume, True
        _say(f"resuming {args.resume}: {len(kept)} of {len(values)} points kept, {len(again)} to run")
    out = args.out or Path(f"sweep-{Path(args.problem).stem}")
    _check_out(out, SWEEP_FILES, args.force)
    numeric = is_numeric(values)
    report = progress(len(again), workers, lambda row: f"{args.param}={_show(row['value'])}")
    finished: list[dict] = list(kept.values())
    # the rows carry the whole sweep's indices
    collect = _collector(args.ctrl_c, finished, report, lambda row: {**row, "index": again[row["index"]]})

    try:
        ran = sweep(problem, args.param, [values[index] for index in again], workers, args.dask, collect) if again else []
        args.ctrl_c.check()
        rows = sorted([*kept.values(), *({**row, "index": again[row["index"]]} for row in ran)],
                      key=lambda row: row["index"])
    except BaseException as error:  # Ctrl-C keeps what finished: those rows, written whole, then exit 130
        if not args.ctrl_c.interrupted_by(error):
            raise
        if finished:
            from flapocp.executors import shielded

            with shielded():  # the Ctrl-C's re-deliveries must not stop this write half-way
                _write_sweep(with_interrupted(finished, values), problem, args, out, numeric, UNCHECKED, summary=False)
            args.ctrl_c.tell(f"interrupted after {len(finished)} of {len(values)} points: {out}/sweep.csv holds them "
                             f"(the others have status interrupted; --resume {out} runs them)")
        raise KeyboardInterrupt from None
    return _write_sweep(rows, problem, args, out, numeric, args.ctrl_c)


def with_interrupted(finished: Sequence[dict], values: Sequence[Any], key: str = "value") -> list[dict]:
    """The rows of ``finished`` points and, for every other value, a row with status ``interrupted``
    (its value under ``key``: the swept value, or a front point's index)."""
    done = {row["index"]: row for row in finished}
    return [done.get(index, {"index": index, key: value, "status": INTERRUPTED, "success": False})
            for index, value in enumerate(values)]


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

    first, second = parse_objectives(args.objectives)
    check_count("--points", args.points, minimum=2)
    require_freedom(problem, "a front")
    workers = args.workers
    kept: dict[int, dict] = {}
    if getattr(args, "resume", None) is not None:
        from flapocp.cli.resume import resumable

        if args.out is not None and args.out.resolve() != args.resume.resolve():
            raise ProblemError(str(args.out), "--out", "differs from --resume (a resumed study is written where it was)",
                               f"--out {args.resume} or no --out")
        kept, again = resumable(args.resume, PARETO_FILES[0], "index", list(range(args.points)))
        args.out, args.force = args.resume, True
        _say(f"resuming {args.resume}: {len(kept)} of {args.points} points kept, {len(again)} to solve")
    out = args.out or Path(f"pareto-{Path(args.problem).stem}")
    _check_out(out, PARETO_FILES, args.force)
    report = progress(args.points - len(kept), workers, lambda row: f"{second.metric} bound {row['value']:.6g}")
    finished: list[dict] = []
    collect = _collector(args.ctrl_c, finished, report)

    try:
        rows = front(problem, first, second, args.points, workers, args.dask, collect,
                     report=lambda message: _say(message), keep=kept)
        args.ctrl_c.check()
    except RuntimeError as error:
        sys.stderr.write(f"error: {error}\n")
        return EXIT_SOLVER_FAILED
    except BaseException as error:  # Ctrl-C keeps the points that finished: written whole, then exit 130
        if not args.ctrl_c.interrupted_by(error):
            raise
        if finished:
            from flapocp.executors import shielded

            partial = [{**row, "eps": row["value"]} for row in finished]
            with shielded():
                _write_front(with_interrupted(partial + list(kept.values()), range(args.points), key="index"),
                             problem, args, out, first, second, UNCHECKED, kept_from=args.resume)
            args.ctrl_c.tell(f"interrupted after {len(finished)} of {args.points - len(kept)} points: {out}/front.csv "
                             f"holds them (the others have status interrupted; --resume {out} solves them)")
        raise KeyboardInterrupt from None
    return _write_front(rows, problem, args, out, first, second, args.ctrl_c, kept_from=args.resume if kept else None,
                        summary=True)


def _write_front(rows: list[dict], problem: Any, args: argparse.Namespace, out: Path, first: Any, second: Any,
                 ctrl_c: Any, kept_from: Path | None = None, summary: bool = False) -> int:
    """front.csv, front.png and points/ of ``rows`` (the kept points' folders copied from
    ``kept_from``), then (``summary``) the summary line or --json; the exit code."""
    import shutil

    from flapocp.studies.sweep import rows_to_columns

    columns = rows_to_columns(rows, first=("index", "eps", "status", "success", first.metric, second.metric, "price",
                                           "dominated", "knee", "retry"))
    eps_problem = override_problem(problem, {f"objective.{first.sense}": first.metric})
    units = {"eps": METRIC_UNITS.get(second.metric), "price": price_unit(first.metric, second.metric),
             **_price_units(columns, eps_problem)}
    stem = Path(args.problem).stem

    def write(stage: Path) -> None:
        _plots().plot_front(columns_with_units, first.metric, second.metric, f"{stem}: {first.metric} vs {second.metric}",
                            stage / "front.png", bounds=_bounds(problem))
        width = max(2, len(str(len(rows) - 1)))
        for row in rows:  # a resumed front's kept points: their folders as the earlier run wrote them
            source = None if kept_from is None else kept_from / "points" / f"{row['index']:0{width}d}"
            if row.get("_solution") is None and source is not None and source.is_dir():
                shutil.copytree(source, stage / "points" / source.name)
        _write_points(stage / "points", [row for row in rows if row.get("_solution") is not None or
                                         row.get("_problem") is not None], first, second, stem, width)

    columns_with_units = unit_headers(columns, units)
    _write_files(out, PARETO_FILES, columns_with_units, write, ctrl_c)
    succeeded = sum(bool(row["success"]) for row in rows)
    if not summary:
        return EXIT_SOLVER_FAILED
    if args.json:
        print(json.dumps(_study_document(problem, columns, out, PARETO_FILES,
                                         objectives=[f"{first.sense}:{first.metric}", f"{second.sense}:{second.metric}"])))
    else:
        print(f"written  {out}/front.csv, front.png, points/  ({succeeded}/{len(rows)} points optimal)")
    return EXIT_OK if succeeded == len(rows) else EXIT_SOLVER_FAILED


def _write_points(folder: Path, rows: Sequence[dict], first: Any, second: Any, stem: str, width: int = 2) -> None:
    """``points/NN/``: each point's ``solution.json`` (with its warm start), ``trajectories.csv``
    and ``problem.yaml`` (the point's problem, guesses at its optimum: ``flapocp evaluate``
    replays it, ``flapocp solve ... --warm-start .../solution.json`` re-solves it)."""
    from flapocp.results import problem_yaml_text, write_solution
    from flapocp.files import atomic_write_text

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
    from flapocp.results import csv_text
    from flapocp.files import atomic_write_text

    with _staged(out, files, ctrl_c) as stage:
        extra(stage)
        atomic_write_text(stage / files[0], csv_text(columns))


def _collector(ctrl_c: _CtrlC, finished: list[dict], report: Callable[[list[dict]], None],
               relabel: Callable[[dict], dict] = lambda row: row) -> Callable[[list[dict]], None]:
    """The callback a sweep or a front hands each finished batch to: the rows Ctrl-C lets through,
    relabelled, kept in ``finished`` (what an interruption writes) and reported; then Ctrl-C is checked."""

    def collect(rows: list[dict]) -> None:
        rows = [relabel(row) for row in ctrl_c.passed_on(rows)]
        finished.extend(rows)
        report(rows)
        ctrl_c.check()

    return collect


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
