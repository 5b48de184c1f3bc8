"""Command line (docs/cli.md): parse arguments, call the library, print. Nothing below prints.

Exit codes: 0 done; 1 the solver did not reach an optimal/feasible point (results are still
written, with their status), or stdout was closed early (a broken pipe); 2 bad input (one line
``error: FILE: key.path: ...`` on stderr); 3 an internal error (a bug: one line saying so, the
traceback only with ``FLAPOCP_TRACEBACK=1``); 130 interrupted (Ctrl-C).

stdout carries the result only (a table, or one JSON document with ``--json``); progress and
messages go to stderr.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import traceback
import warnings
from pathlib import Path
from typing import Any, Sequence

from flapocp.executors import DaskInputError, require_dask
from flapocp.spec import ProblemError, check_count, load_problem, problem_names
from flapocp.cli.interrupt import UNCHECKED, _CtrlC, _stdout_to_devnull
from flapocp.cli.parser import EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR, EXIT_OK, EXIT_SOLVER_FAILED, _parser, _subcommands
from flapocp.cli.output import _check_out, _print_solution, _print_uvlm, _staged
from flapocp.cli.study import FREEDOM_TEXT, PARETO_FILES, SWEEP_FILES, require_freedom, run_pareto, run_sweep
from flapocp.version import __version__

#: set to 1 to see the traceback of an internal error (exit 3) instead of its one line
TRACEBACK_VARIABLE = "FLAPOCP_TRACEBACK"
#: stdout closed by its reader (``flapocp list | head -1``): Python's documented recipe, exit 1
EXIT_BROKEN_PIPE = 1
#: Ctrl-C: 128 + SIGINT, as shells report a process killed by SIGINT
EXIT_INTERRUPTED = 130
#: The tail of the errors about a --warm-start FILE.
_WARM_TEXT = "a solution.json written by flapocp solve --out"
#: The files each command writes to ``--out``, the main result first (written last: a folder
#: holding it holds the whole set).
OUT_FILES: dict[str, tuple[str, ...]] = {
    "evaluate": ("solution.json", "trajectories.csv", "cycle.png", "cycle.gif"),
    "solve": ("solution.json", "trajectories.csv", "cycle.png", "cycle.gif"),
    "sweep": SWEEP_FILES,
    "pareto": PARETO_FILES,
}



def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    A reader that closes stdout early (``flapocp list | head -1``) ends the command quietly with
    exit code 1; Ctrl-C ends it with the one line ``interrupted`` and exit code 130. Neither
    prints a traceback, and neither leaves a half-written result (see :func:`_staged`).
    """
    ctrl_c = _CtrlC()
    shown = warnings.showwarning
    warnings.showwarning = _warning_line
    try:
        with ctrl_c:
            code = _run(argv, ctrl_c)
            sys.stdout.flush()  # a broken pipe shows here, inside the handlers, not at exit
        return code
    except BrokenPipeError:
        _stdout_to_devnull()
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:
        return _interrupted()
    except Exception as error:  # noqa: BLE001 (any other exception is a bug: say so in one line)
        if ctrl_c.requested:  # a Ctrl-C that surfaced as another error inside CasADi's C code
            return _interrupted()
        if os.environ.get(TRACEBACK_VARIABLE) == "1":
            traceback.print_exc()
        with contextlib.suppress(OSError, ValueError):
            sys.stderr.write(internal_error_line(error) + "\n")
        return EXIT_INTERNAL_ERROR
    finally:
        warnings.showwarning = shown


def _interrupted() -> int:
    """The one line of a Ctrl-C, and its exit code."""
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.write("interrupted\n")
        sys.stderr.flush()
    return EXIT_INTERRUPTED


def internal_error_line(error: BaseException) -> str:
    """The one line of an internal error: what failed, where, and that it is a bug to report."""
    frames = traceback.extract_tb(error.__traceback__)
    where = f" at {Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""
    message = str(error).splitlines()[0] if str(error).strip() else ""
    return (f"internal error: {error.__class__.__name__}{where}{': ' + message if message else ''} "
            f"(a bug in flapocp {__version__}, not in your input: please report it with the command line; "
            f"{TRACEBACK_VARIABLE}=1 shows the traceback)")


def _warning_line(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """A library warning (e.g. ``solver.compile`` falling back) as one ``warning:`` line on stderr."""
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.write(f"warning: {message}\n")


def _run(argv: Sequence[str] | None, ctrl_c: "_CtrlC | None" = None) -> int:
    parser = _parser()
    args, extra = parser.parse_known_args(argv)
    if extra:  # said by the command's own parser: its usage, its flags
        _subcommands(parser).get(args.command, parser).error(f"unrecognized arguments: {' '.join(extra)}")
    args.ctrl_c = ctrl_c or _CtrlC()
    samples_misuse = _samples_misuse(args)
    if samples_misuse is not None:
        sys.stderr.write(f"error: flapocp {args.command}: argument --samples: {samples_misuse}\n")
        return EXIT_BAD_INPUT
    try:
        if args.command == "list":
            return _list(args.json)
        if args.command == "check":
            return _check(args)
        problem = load_problem(args.problem, args.overrides)
        if getattr(args, "dask", None) is not None:
            require_dask()  # a missing extra is exit 2 before any work, as --verify-uvlm's is
        if args.command == "modes":
            return _modes(problem, args.json)
        if args.command == "evaluate":
            return _evaluate(problem, args)
        if args.command == "sweep":
            args.workers = _workers(args.workers)
            return run_sweep(problem, args)
        if args.command == "pareto":
            args.workers = _workers(args.workers)
            return run_pareto(problem, args)
        return _solve(problem, args)
    except (ProblemError, DaskInputError) as error:
        sys.stderr.write(f"error: {error}\n")
        return EXIT_BAD_INPUT


def _samples_misuse(args: argparse.Namespace) -> str | None:
    """Why ``--samples`` does not fit the other arguments (it sets the grid of --out's files)."""
    if getattr(args, "samples", None) is None:
        return None
    if args.out is None:
        return "needs --out DIR (it sets the grid of DIR/trajectories.csv) (allowed: --samples N with --out DIR)"
    if getattr(args, "aero", "strips") == "uvlm":
        return "not with --aero uvlm (which writes uvlm.json only) (allowed: --samples N with --aero strips)"
    return None


def _list(as_json: bool) -> int:
    names = problem_names()
    if as_json:
        print(json.dumps([{"name": name, "description": description} for name, description in names]))
        return EXIT_OK
    width = max((len(name) for name, _ in names), default=0)
    for name, description in names:
        print(f"{name:<{width}}  {description}")
    return EXIT_OK


def _modes(problem: Any, as_json: bool) -> int:
    from flapocp.model.modes import modal_summary

    summary = modal_summary(problem)
    if as_json:
        print(json.dumps(summary))
        return EXIT_OK
    rigid = "; the problem's wing is rigid (structure.model: rigid): these are the modes it would have if flexible" \
        if problem.structure.model == "rigid" else ""
    print(f"problem  {problem.name}  (E = {problem.value('structure.youngs_modulus'):.4g} Pa{rigid})")
    for key, label in (("bending_hz", "bending (uncoupled)"), ("torsion_hz", "torsion (uncoupled)"), ("coupled_hz", "coupled")):
        print(f"{label:<22}" + "  ".join(f"{value:9.3f}" for value in summary[key]) + "  Hz")
    units = {"bending_stiffness": "N m^2", "torsional_stiffness": "N m^2", "mass_per_length": "kg/m",
             "polar_inertia_per_length": "kg m", "mass_axis_offset": "m"}
    for key, value in summary["section"].items():
        print(f"  {key:<26}{value:12.5g} {units[key]}")
    return EXIT_OK


def _evaluate(problem: Any, args: argparse.Namespace) -> int:
    from flapocp.api import evaluate

    if args.aero == "uvlm":
        return _evaluate_uvlm(problem, args)
    if args.out is not None:
        _check_out(args.out, OUT_FILES["evaluate"], args.force)
    solution = evaluate(problem)
    return _report_solution(problem, solution, args)


def _evaluate_uvlm(problem: Any, args: argparse.Namespace) -> int:
    """``evaluate --aero uvlm``: the UVLM document, printed and (``--out``) written as uvlm.json."""
    from flapocp.studies.uvlm_check import uvlm_report
    from flapocp.files import atomic_write_text

    if args.out is not None:
        _check_out(args.out, ("uvlm.json",), args.force)
    document = {"problem": problem.name, **uvlm_report(problem, report=_progress)}
    args.ctrl_c.check()
    if args.out is not None:
        with _staged(args.out, ("uvlm.json",), args.ctrl_c) as stage:
            atomic_write_text(stage / "uvlm.json", json.dumps(document, indent=2) + "\n")
    if args.json:
        print(json.dumps(document))
    else:
        _print_uvlm(document)
    return EXIT_OK


def _progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _report_solution(problem: Any, solution: Any, args: argparse.Namespace) -> int:
    """Write ``--out`` (all files or none), then print the table or the JSON document."""
    args.ctrl_c.check()
    if args.out is not None:
        _write_solution_files(problem, solution, args.out, args.ctrl_c, args.exaggerate, args.samples)
    if args.json:
        print(json.dumps(solution.to_json()))
    else:
        _print_solution(solution.to_json())
        if args.out is not None:
            print(f"written  {args.out}/solution.json, trajectories.csv, cycle.png, cycle.gif")
    return EXIT_OK if solution.success else EXIT_SOLVER_FAILED


def _write_solution_files(problem: Any, solution: Any, out: Path, ctrl_c: "_CtrlC", exaggerate: float = 1.0,
                          samples: int | None = None) -> None:
    """solution.json, trajectories.csv, cycle.png and cycle.gif; with ``samples`` the last three
    on that many uniformly spaced tau (``Solution.sample``), else on the collocation grid."""
    from flapocp.animation import body_shape, write_cycle_gif
    from flapocp.plots import cycle_headline, plot_cycle
    from flapocp.results import write_solution

    harmonic = solution.harmonic_reference
    shown = harmonic is not None and harmonic.success and bool(harmonic.trajectories)
    frequency = solution.variables.get("kinematics.frequency", problem.value("kinematics.frequency"))
    columns = solution.trajectories
    if samples is not None and solution.trajectories:
        if solution.sampler is None:
            _progress(f"note: --samples: this solution has no orbit to sample (status {solution.status}); "
                      "trajectories.csv keeps the collocation grid")
        else:
            columns = solution.sample(samples)
    title = f"{problem.name}\n{cycle_headline(solution.metrics, solution.status)}"
    with _staged(out, OUT_FILES["solve"], ctrl_c) as stage:
        write_solution(solution, stage, frequency=frequency, columns=columns)
        plot_cycle(
            columns, title, stage / "cycle.png",
            reference=harmonic.trajectories if shown else None,
            reference_label=f"best one-harmonic ({harmonic.objective['value']:.4g})" if shown and harmonic.objective else "",
            elastic=problem.structure.model == "flexible",
        )
        write_cycle_gif(columns, problem.wing, stage / "cycle.gif", title, exaggerate,
                        elastic=problem.structure.model == "flexible", body=body_shape(problem, solution.variables))


def _solve(problem: Any, args: argparse.Namespace) -> int:
    from flapocp.api import solve
    from flapocp.executors import default_workers
    from flapocp.results import read_solution

    warm = None
    if args.warm_start is not None:
        try:
            warm = read_solution(args.warm_start).get("warm_start")
        except FileNotFoundError:
            raise ProblemError(str(args.warm_start), "--warm-start", "no such file", _WARM_TEXT) from None
        except (OSError, ValueError, AttributeError) as error:
            raise ProblemError(str(args.warm_start), "--warm-start", f"cannot read a solution.json ({error.__class__.__name__})",
                               _WARM_TEXT) from None
        if not isinstance(warm, dict):
            raise ProblemError(str(args.warm_start), "warm_start", "missing: not a flapocp solution.json", _WARM_TEXT)
    if problem.objective is None:
        raise ProblemError(getattr(problem, "error_file", problem.source), "objective", "solve needs an objective (use evaluate otherwise)", "maximize: METRIC or minimize: METRIC")
    require_freedom(problem, "solve", f"{FREEDOM_TEXT}, or flapocp evaluate")
    if args.out is not None:
        _check_out(args.out, OUT_FILES["solve"], args.force)
    starts = problem.solver.starts if args.starts is None else args.starts
    workers = default_workers() if args.workers is None else args.workers
    # flapocp.solve checks --starts, --workers and the warm start before it calls back
    if args.verify_uvlm:
        from flapocp.uvlm.errors import require_pterasoftware

        require_pterasoftware()  # a missing extra is exit 2 before the solve, not after it
    finished: list[dict] = []

    def keep(row: dict) -> None:
        finished.extend(args.ctrl_c.passed_on([{**row, "success": row["solution"] is not None and row["solution"].success}]))
        args.ctrl_c.check()

    try:
        solution = solve(problem, args.starts, workers, args.dask, warm, report=_progress,
                         warm_start_source=str(args.warm_start), checked=lambda: _start_line(problem, starts, workers),
                         compare_harmonic=args.compare == "harmonic", on_start=keep)
        args.ctrl_c.check()
    except BaseException as error:  # Ctrl-C in a multi-start keeps the starts that finished
        if not args.ctrl_c.interrupted_by(error):
            raise
        if finished and args.out is not None:
            _write_interrupted_starts(problem, finished, starts, args)
        raise KeyboardInterrupt from None
    if args.verify_uvlm and solution.success:
        from flapocp.studies.uvlm_check import uvlm_report

        _progress("verifying the optimum with the UVLM")
        solution.uvlm = uvlm_report(problem, solution.variables, report=_progress,
                                    trajectory=(solution.kinematics or {}).get("trajectory"))
    return _report_solution(problem, solution, args)


def _write_interrupted_starts(problem: Any, finished: list[dict], count: int, args: argparse.Namespace) -> None:
    """``--out DIR/solution.json`` of an interrupted multi-start: its best finished start (IPOPT's
    optimum, not verified), status ``interrupted``, and a ``starts`` block with every start's status."""
    from flapocp.executors import shielded
    from flapocp.files import atomic_write_text

    statuses = {row["index"]: row["status"] for row in finished}
    good = [row["solution"] for row in finished if row["solution"] is not None and row["solution"].success]
    sign = problem.objective.sign
    best = min(good, key=lambda s: sign * s.objective["value"]) if good else next(
        (row["solution"] for row in finished if row["solution"] is not None), None)
    if best is None:
        return
    best.status, best.success = "interrupted", False
    best.starts = {"count": count, "converged": len(good), "statuses": [statuses.get(i, "interrupted") for i in range(count)],
                   "best_start": next(row["index"] for row in finished if row["solution"] is best)}
    best.violations = [*best.violations, f"interrupted after {len(finished)} of {count} starts: the best finished one, "
                       "not verified (no CVODES or Floquet check)"]
    with shielded():
        with _staged(args.out, ("solution.json",), UNCHECKED) as stage:
            atomic_write_text(stage / "solution.json", json.dumps(best.to_json(include_warm_start=True), indent=2) + "\n")
    args.ctrl_c.tell(f"interrupted after {len(finished)} of {count} starts: {args.out}/solution.json holds the best "
                     "(status interrupted, unverified)")


def _start_line(problem: Any, starts: int, workers: int) -> None:
    """One stderr line before a solve: what is being solved, from the problem alone (no build)."""
    objective = problem.objective
    grid = problem.discretization
    line = (f"solving {problem.name}: {objective.sense} {objective.metric} over {len(problem.free_variables())} "
            f"free variables, {len(problem.constraints)} metric constraints, "
            f"{grid.intervals} intervals of degree {grid.degree}")
    if starts > 1:
        line += f", {starts} starts on {min(workers, starts)} workers"
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


def _workers(requested: int | None) -> int:
    from flapocp.executors import default_workers

    return default_workers() if requested is None else check_count("--workers", requested)


def _check(args: argparse.Namespace) -> int:
    from flapocp.studies.check import default_references

    for name in args.problems:
        load_problem(name)  # bad names stop here with exit 2, before any solve
    references = args.references or default_references()
    if references is None:
        here = Path("results")  # the likely case: a checkout's folder after a non-editable pip install .
        hint = "--references results (this folder's), or " if (here / "bird_scale_rigid" / "solution.json").is_file() else ""
        raise ProblemError("--references", "(default)", "no results/ beside the named problems (an installed package "
                           "ships none)", f"{hint}--references PATH/TO/results of a source checkout")
    if not args.update and not references.is_dir():
        raise ProblemError(str(references), "--references", "no such folder", "a folder of NAME/solution.json references")
    from flapocp.studies.check import check

    rows = check(args.problems or None, references, update=args.update)
    width = max([len("problem")] + [len(row.problem) for row in rows]) + 2
    print(f"{'problem':<{width}}{'status':<12}{'reference':>14}{'new':>14}{'worst rel':>11}  result")
    for row in rows:
        comparison = row.comparison
        if comparison is None:
            print(f"{row.problem:<{width}}{row.status:<12}{'-':>14}{'-':>14}{'-':>11}  FAIL ({row.note})")
            continue
        reference = "-" if comparison.reference_objective is None else f"{comparison.reference_objective:.8g}"
        new = "-" if comparison.new_objective is None else f"{comparison.new_objective:.8g}"
        verdict = row.note or ("pass" if comparison.passed else "FAIL")
        if row.spec_changed:
            verdict += " (problem file changed since the reference)"
        print(f"{row.problem:<{width}}{row.status:<12}{reference:>14}{new:>14}{comparison.worst_relative:>11.2e}  {verdict}")
        for failure in comparison.failures:
            print(f"    {failure}")
    return EXIT_OK if all(row.passed for row in rows) else EXIT_SOLVER_FAILED


if __name__ == "__main__":
    raise SystemExit(main())
