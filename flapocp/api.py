"""The public Python API, re-exported by ``flapocp`` (docs/python-api.md).

``load`` reads a named problem or YAML file with overrides; ``evaluate`` and ``solve`` do exactly
what ``flapocp evaluate`` / ``flapocp solve`` do (solve: multi-start, fallbacks, the 2N check and
the verification); ``OCP`` is the problem built once and solved many times.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from flapocp.executors import default_workers
from flapocp.ocp import strategy
from flapocp.ocp.optimal_control import OCP, OCPCache
from flapocp.results import Solution
from flapocp.spec import PYTHON_SOURCE, Problem, ProblemError, check_count, load_problem

__all__ = ["load", "evaluate", "solve", "OCP", "Problem", "ProblemError", "Solution"]


def load(name_or_path: str, overrides: Mapping[str, Any] | Sequence[str] | None = None) -> Problem:
    """A validated problem: a name from ``flapocp list`` or a YAML path, with ``overrides``.

    ``overrides`` maps dotted keys to Python values (``{"aero.airspeed": 7.0}``,
    ``{"kinematics.frequency": {"min": 2, "max": 8, "guess": 4}}``) or is a list of ``--set``
    strings. Raises :class:`ProblemError` with the CLI's one-line message.
    """
    return load_problem(name_or_path, overrides or ())


def evaluate(problem: Problem) -> Solution:
    """The periodic orbit and metrics with every variable at its guess (``flapocp evaluate``)."""
    return OCP(problem).evaluate()


def solve(
    problem: Problem,
    starts: int | None = None,
    workers: int | None = None,
    dask_address: str | None = None,
    warm_start: Solution | Mapping[str, Any] | None = None,
    report: Callable[[str], None] | None = None,
    *,
    warm_start_source: str = PYTHON_SOURCE,
    checked: Callable[[], None] | None = None,
    compare_harmonic: bool = False,
    on_start: Callable[[dict], None] | None = None,
) -> Solution:
    """Optimise ``problem`` exactly as ``flapocp solve`` does.

    ``starts`` (default ``solver.starts``) solves from the guess plus Latin-hypercube starts;
    ``workers`` processes run them (default: the usable cores); a failed single solve is retried
    by continuation and then from starts; the optimum is re-solved at 2N
    (``verification.refinement_change``) unless ``discretization.refinement_check`` is off.
    ``warm_start`` (a Solution or a solution.json's ``warm_start`` block) starts IPOPT there; it
    must fit the problem (the same decision variables, grid and model) and a single start.
    ``report`` (e.g. ``print``) is told each phase as it starts; ``checked`` is called once the
    arguments are checked, before any solve (the CLI prints its start line then).
    ``compare_harmonic`` (free kinematics only) makes sure the solution carries the best
    one-harmonic solution under the same limits (``harmonic_reference``), solving it if the solve
    did not start from it. ``on_start`` sees each start of a multi-start as it finishes
    (``{"index", "status", "solution"}``, the solution unverified), so that an interrupted
    multi-start keeps them.

    Raises
    ------
    ProblemError
        ``starts`` or ``workers`` not an integer >= 1 (a bool, float or string too), or a warm start that does not fit (why, naming
        ``warm_start_source``, its file), before any solve.
    """
    if starts is not None:
        check_count("--starts", starts)
    count = default_workers() if workers is None else check_count("--workers", workers)
    if compare_harmonic and problem.kinematics.type != "free":
        raise ProblemError("--compare", "harmonic", "needs kinematics.type: free (the problem's motion is "
                           f"{problem.kinematics.type} already)", "a problem with kinematics.type: free")
    ocps = OCPCache()
    if warm_start is not None:
        if (starts or problem.solver.starts) > 1:
            raise ProblemError(warm_start_source, "--warm-start", "a warm start is one start: not with multi-start",
                               "--starts 1")
        why = ocps.for_problem(problem).warm_start_mismatch(problem, warm_start)
        if why is not None:
            raise ProblemError(warm_start_source, "--warm-start", f"does not fit {problem.name}: {why}",
                               "a solution.json of this problem (flapocp solve --out)")
    if checked is not None:
        checked()
    return strategy.solve(problem, starts, count, dask_address, warm_start, ocps=ocps, report=report,
                          compare_harmonic=compare_harmonic, on_start=on_start)
