"""The command line's argument parser: the subcommands and their flags (docs/cli.md's synopsis
is generated from it), usage errors as one line ending with what is allowed, exit code 2."""

from __future__ import annotations

import argparse
import difflib
import math
import re
import sys
from pathlib import Path

from flapocp.results import MIN_SAMPLES, sample_count_error
from flapocp.spec.checks import _did_you_mean
from flapocp.version import __version__

EXIT_OK, EXIT_SOLVER_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line on stderr and exit code 2, ending, like every
    bad-input message, with what is allowed (:func:`_usage_tail`)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"error: {self.prog}: {_usage_tail(self, message)}\n")
        raise SystemExit(EXIT_BAD_INPUT)


_CHOICES_RE = re.compile(r"invalid choice: (?P<got>'[^']*') \(choose from (?P<choices>.*)\)$")
#: argparse's messages about a flag's value → what the flag takes
_VALUE_TAILS = (("invalid int value", "an integer"), ("invalid float value", "a number"),
                ("must be a number > 0", "a number > 0"))


def _usage_tail(parser: argparse.ArgumentParser, message: str) -> str:
    """An argparse error ``message`` with an ``(allowed: ...)`` tail: the choices of an invalid
    choice (and the nearest one), what a flag's value must be, the nearest flag of an unknown one,
    else the command's usage on one line."""
    message = " ".join(message.split())
    found = _CHOICES_RE.search(message)
    if found:
        choices = [c.strip().strip("'") for c in found["choices"].split(",")]
        head = message[:found.start()] + f"invalid choice: {found['got']}"
        return f"{head}{_did_you_mean(found['got'].strip(chr(39)), choices)} (allowed: {', '.join(choices)})"
    if message.endswith(")") and "(allowed: " in message:  # a flag's own check already says it
        return message
    for text, allowed in _VALUE_TAILS:
        if text in message:
            return f"{message} (allowed: {allowed})"
    if message.startswith("unrecognized arguments: "):
        # compared without the dashes, which every flag shares
        flags = {s.lstrip("-"): s for action in parser._actions for s in action.option_strings if s.startswith("--")}
        for word in message.split(": ", 1)[1].split():
            near = difflib.get_close_matches(word.lstrip("-"), list(flags), n=1) if word.startswith("--") else []
            if near:
                message += f", did you mean {flags[near[0]]!r}?"
                break
    return f"{message} (allowed: {' '.join(_usage_tokens(parser))}; {parser.prog} --help says more)"


def _usage_tokens(parser: argparse.ArgumentParser) -> list[str]:
    """The usage of ``parser`` as tokens (a bracketed group is one), without ``[-h]``, and the
    positional arguments (``PROBLEM``, ``[NAME ...]``) right after the command, as users write them."""
    usage = " ".join(parser.format_usage().split()).removeprefix("usage: ")
    tokens = [t for t in re.findall(r"\[(?:[^\[\]]|\[[^\[\]]*\])*\]|\S+", usage) if t != "[-h]"]
    head = len(parser.prog.split())
    names = {action.metavar or action.dest for action in parser._actions if not action.option_strings}
    positional = [t for t in tokens[head:] if t.lstrip("[").split(" ")[0] in names]
    return tokens[:head] + positional + [t for t in tokens[head:] if t not in positional]


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="flapocp", description="Optimal periodic flapping of a bird-scale wing.")
    parser.add_argument("--version", action="version", version=f"flapocp {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    listing = commands.add_parser("list", help="named problems with their description")
    listing.add_argument("--json", action="store_true", help="print a JSON list of {name, description}")

    def problem_command(name: str, help_text: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help_text)
        sub.add_argument("problem", metavar="PROBLEM", help="a name from problems/ or a path to a YAML file")
        sub.add_argument(
            "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
            help="override a leaf: kinematics.frequency=5 fixes it, kinematics.frequency.max=8 changes a bound",
        )
        sub.add_argument("--json", action="store_true", help="print one JSON document on stdout (progress stays on stderr)")
        return sub

    def out_options(sub: argparse.ArgumentParser, help_text: str) -> None:
        sub.add_argument("--out", type=Path, metavar="DIR", help=help_text)
        sub.add_argument("--force", action="store_true", help="overwrite the results already in --out")

    def exaggerate_option(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("--exaggerate", type=_positive, default=1.0, metavar="K",
                         help="cycle.gif: multiply the elastic bending and twist by K > 0 (default 1)")

    def samples_option(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("--samples", type=_sample_count, default=None, metavar="N",
                         help="with --out: trajectories.csv (and the figures) on N uniformly spaced tau from 0 to 1, "
                              "evaluated from the collocation polynomials (an integer >= 2; default: the collocation grid)")

    workers_help = "processes (default: the cores this process may use)"

    def study_options(sub: argparse.ArgumentParser, out_help: str, resume_help: str) -> None:
        """The flags sweep and pareto share: workers, dask, --out and --resume."""
        sub.add_argument("--workers", type=int, default=None, metavar="N", help=workers_help)
        sub.add_argument("--dask", metavar="ADDRESS", help="run the points on a dask.distributed scheduler")
        out_options(sub, out_help)
        sub.add_argument("--resume", type=Path, metavar="DIR", help=resume_help)
    evaluate = problem_command("evaluate", "periodic orbit and metrics with every variable at its guess")
    out_options(evaluate, "write solution.json, trajectories.csv, cycle.png, cycle.gif here (uvlm.json with --aero uvlm)")
    exaggerate_option(evaluate)
    samples_option(evaluate)
    evaluate.add_argument("--aero", choices=("strips", "uvlm"), default="strips",
                          help="uvlm: fly the wing with PteraSoftware's UVLM beside the inviscid strip model "
                               "(pip install '.[uvlm]'; docs/uvlm.md)")
    solve = problem_command("solve", "optimise the problem with IPOPT")
    out_options(solve, "write solution.json, trajectories.csv, cycle.png, cycle.gif here")
    exaggerate_option(solve)
    samples_option(solve)
    solve.add_argument("--verify-uvlm", action="store_true",
                       help="re-evaluate the optimum with PteraSoftware's UVLM: the uvlm block and its gap (docs/uvlm.md)")
    solve.add_argument("--warm-start", type=Path, metavar="FILE", help="start from a previous solution.json")
    solve.add_argument("--compare", choices=("harmonic",), default=None,
                       help="free kinematics: also solve the best one-harmonic motion under the same limits and "
                            "draw it in cycle.png (automatic when the solve starts from it)")
    solve.add_argument("--starts", type=int, metavar="K", help="multi-start: the guess plus K-1 space-filling starts (default: solver.starts)")
    solve.add_argument("--workers", type=int, default=None, metavar="N", help=f"{workers_help}, for the starts")
    solve.add_argument("--dask", metavar="ADDRESS", help="run the starts on a dask.distributed scheduler")
    problem_command("modes", "natural frequencies and section properties")
    sweep = problem_command("sweep", "evaluate or solve along one parameter")
    sweep.add_argument("--param", required=True, metavar="KEY", help="dotted key path, e.g. kinematics.frequency")
    sweep.add_argument("--values", required=True, metavar="A:B:N|v1,v2,...",
                       help="N numbers from A to B, or a list: numbers, or the key's words (aero.model: quasi_steady,theodorsen)")
    study_options(sweep, "folder for sweep.csv and sweep.png (default: sweep-PROBLEM)",
                  "run only the points of DIR/sweep.csv that did not succeed (same --param and --values); writes DIR")
    pareto = problem_command("pareto", "Pareto front of two metrics by the epsilon-constraint method")
    pareto.add_argument("--objectives", required=True, metavar="M1,M2", help="e.g. efficiency,net_thrust (prefix max:/min: to choose a sense)")
    pareto.add_argument("--points", type=int, default=20, metavar="N", help="points on the front (default 20)")
    study_options(pareto, "folder for front.csv, front.png and points/NN/ (default: pareto-PROBLEM)",
                  "solve only the points of DIR/front.csv that did not succeed (same problem, --objectives and "
                  "--points); writes DIR")
    check = commands.add_parser("check", help="re-solve named problems and compare with results/")
    check.add_argument("problems", nargs="*", metavar="NAME", help="names (default: every named problem)")
    check.add_argument("--update", action="store_true", help="rewrite the references deliberately")
    check.add_argument("--references", type=Path, default=None, metavar="DIR",
                       help="folder of references (default: results/ beside the named problems of the source checkout)")
    return parser


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The parsers of the subcommands, by name."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _positive(text: str) -> float:
    """``--exaggerate K``: a finite number > 0 (else the parser's one-line error, exit 2)."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a number > 0, got {text!r}")
    return value


def _sample_count(text: str) -> int:
    """``--samples N``: an integer >= 2 (else the parser's one-line error, exit 2)."""
    try:
        count: int | None = int(text)
    except ValueError:
        count = None
    if count is None or sample_count_error(count) is not None:
        raise argparse.ArgumentTypeError(f"must be an integer >= {MIN_SAMPLES}, got {text!r} (allowed: an integer >= {MIN_SAMPLES})")
    return count
