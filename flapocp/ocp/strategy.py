"""What ``flapocp solve`` / ``flapocp.solve`` does around single solves: starts, fallbacks, 2N.

Every solve runs on a built :class:`~flapocp.ocp.optimal_control.OCP` taken from an
``OCPCache``: starts, fallbacks and their continuations change numbers (guesses, a fixed
Young's modulus, dropped constraints), so they re-use one build; a quasi-steady continuation and
the 2N grid each build once.

- **Multi-start** (``--starts K`` / ``solver.starts``, :mod:`flapocp.ocp.starts`): the problem's
  own guess plus K-1 starts from a Latin hypercube over the box of the free variables (fixed
  seed), each with its own periodic-orbit initial guess, run on the executors of
  ``flapocp.executors``. The best successful optimum is the answer; its ``starts`` block says how
  many starts converged, which distinct local optima were found (objective, variables, how many
  starts reached each) and the spread of the objective.
- **Fallbacks**: a single solve that fails is retried from the optimum of an easier problem —
  continuation from the stiff wing, from quasi-steady aerodynamics, from the problem without
  its metric constraints — and then from ``FALLBACK_STARTS`` starts; ``solver.fallback`` records
  which path rescued it (``solver.first_attempt_status`` the first failure).
- **Discretisation check** (``discretization.refinement_check``, default on): the optimum is
  re-solved at 2N, started at the optimal variables, and ``verification.refinement_change`` is
  the larger of the relative objective change and the worst variable change (relative to the
  variable's scale). With ``discretization.auto_refine`` N is doubled until the change is below
  ``discretization.refinement_tolerance``; the answer is then the finest solve.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from flapocp.model import fourier
from flapocp.model.components import aero_model_class
from flapocp.model.kinematics import is_collocated
from flapocp.model.piecewise import sampled_trajectory
from flapocp.ocp.ipopt import SUCCESS_STATUSES
from flapocp.ocp.optimal_control import OCPCache
from flapocp.ocp.prescribed import pitch_mean_guess, with_trajectory
from flapocp.ocp.starts import TIME_LIMIT, Deadline, best_of_starts, start_of, with_guesses
from flapocp.results import Solution
from flapocp.spec import Problem, override_problem

#: Starts tried when a single solve and every continuation path fail.
FALLBACK_STARTS = 4
#: Largest N auto_refine goes to.
MAX_AUTO_INTERVALS = 1280


def refinement_changes(coarse: Solution, fine: Solution, problem: Problem) -> tuple[float, float]:
    """Relative objective change and worst variable change (relative to the variable's scale)."""
    if not (coarse.success and fine.success):
        return float("nan"), float("nan")
    value = coarse.objective["value"]
    objective = abs(fine.objective["value"] - value) / max(abs(value), 1e-12)
    variable = 0.0
    for path, box in problem.free_variables().items():
        scale = max(abs(box.min), abs(box.max)) or 1.0
        variable = max(variable, abs(fine.variables[path] - coarse.variables[path]) / scale)
    return objective, variable


def _refined(problem: Problem, solution: Solution, intervals: int, ocps: OCPCache) -> tuple[Problem, Solution]:
    overrides: dict[str, Any] = {"discretization.intervals": intervals}
    if problem.kinematics.trajectory.given:
        overrides["kinematics.trajectory"] = None  # its N nodes do not fit 2N: started_from resamples
    fine = started_from(override_problem(problem, overrides), solution)
    return fine, ocps.for_problem(fine).solve_problem(fine)


def started_from(problem: Problem, solution: Solution) -> Problem:
    """``problem`` started at ``solution``: its variables' guesses moved there and, for collocated
    kinematics, the solution's trajectory (resampled to the problem's intervals) as its start."""
    return with_guesses(problem, start_of(solution))


def solve(
    problem: Problem,
    starts: int | None = None,
    workers: int = 1,
    dask_address: str | None = None,
    warm_start: dict | Solution | None = None,
    ocps: OCPCache | None = None,
    refine: bool = True,
    report: Callable[[str], None] | None = None,
    compare_harmonic: bool = False,
    on_start: Callable[[dict], None] | None = None,
) -> Solution:
    """Solve ``problem`` with multi-start, fallbacks and the discretisation check as it asks.

    ``starts`` defaults to ``solver.starts``; ``ocps`` keeps the built OCPs (one is made when
    omitted); ``refine=False`` skips the 2N check whatever the problem says (``flapocp check``:
    a reference freezes one grid's optimum); ``report`` is told each phase as it starts (the
    one-harmonic pre-solve, starts, each fallback, the 2N check: the CLI prints them on stderr);
    ``compare_harmonic`` (free kinematics) solves the one-harmonic problem under the same limits
    when the solve did not start from it, so the solution carries it (``harmonic_reference``);
    ``on_start`` sees each start of a multi-start as it finishes (``{"index", "status",
    "solution"}``). Raises ``ProblemError`` for a problem without an objective.
    """
    ocps = ocps or OCPCache()
    report = report or _silent
    solution = _solve(problem, starts, workers, dask_address, warm_start, ocps, refine, report, on_start)
    if compare_harmonic and solution.harmonic_reference is None and problem.kinematics.type == "free":
        report("--compare harmonic: solving the one-harmonic problem under the same limits")
        one = one_harmonic_problem(problem)
        _attach_harmonic(solution, ocps.for_problem(one).solve_problem(one), problem)
    # starts and the harmonic pre-solve move guesses: the record names the problem as given
    solution.meta = {**solution.meta, "spec_sha256": problem.sha256()}
    return solution


def _silent(message: str) -> None:
    """The default ``report``: say nothing."""


def _solve(
    problem: Problem, starts: int | None, workers: int, dask_address: str | None,
    warm_start: dict | Solution | None, ocps: OCPCache, refine: bool, report: Callable[[str], None],
    on_start: Callable[[dict], None] | None = None,
) -> Solution:
    harmonic = None
    deadline = Deadline.of(problem)
    kin = problem.kinematics
    if kin.type == "free" and kin.guess_from_harmonic and (kin.harmonics > 1 or is_collocated(kin)) \
            and not kin.trajectory.given:
        report("solving the one-harmonic problem under the same limits first (its optimum starts the free one)")
        harmonic, problem = harmonic_start(problem, ocps, deadline)
    count = starts or problem.solver.starts
    presolve = None
    simpler = aero_model_class(problem.aero.model).started_from
    if count <= 1 and harmonic is None and warm_start is None and simpler and problem.free_variables():
        report(f"solving with {simpler} strips first (its optimum starts the {problem.aero.model} solve)")
        presolve, problem = quasi_steady_start(problem, ocps, deadline, simpler)
    if count > 1:
        report(f"solving from {count} starts")
        solution = best_of_starts(problem, count, workers, dask_address, ocps, deadline, on_start)
    else:
        capped = deadline.capped(near_start(problem, presolve))
        solution = ocps.for_problem(capped).solve_problem(capped, warm_start)
        if not solution.success and problem.free_variables() and not deadline.passed:
            report(f"the solve ended {solution.status} ({solution.solver['return_status']}): trying fallbacks")
            solution = _rescue(problem, solution, workers, dask_address, ocps, report, deadline)
    if harmonic is not None:
        _attach_harmonic(solution, harmonic, problem)
    if presolve is not None:
        solution.solver["quasi_steady_start"] = presolve
    if not solution.success and deadline.passed:
        report(f"solver.time_limit ({problem.solver.time_limit:g} s) reached: stopping with what the solve has")
        solution.status = TIME_LIMIT
    disc = problem.discretization
    if not refine or not (disc.refinement_check or disc.auto_refine) or not solution.success or not problem.free_variables():
        return solution
    intervals = disc.intervals
    while True:
        if deadline.passed:
            solution.verification["refinement_skipped"] = f"solver.time_limit ({problem.solver.time_limit:g} s) reached"
            return solution
        report(f"2N check: re-solving at N = {2 * intervals} from the optimum")
        fine_problem, fine = _refined(deadline.capped(problem), solution, 2 * intervals, ocps)
        objective_change, variable_change = refinement_changes(solution, fine, problem)
        change = max(objective_change, variable_change)
        solution.verification.update(refinement_change=change, refinement_objective_change=objective_change,
                                     refinement_variable_change=variable_change, refinement_intervals=2 * intervals,
                                     refinement_tolerance=disc.refinement_tolerance)
        if not fine.success:  # the changes are NaN: say why, or a failed check reads as a missing one
            solution.verification["refinement_status"] = f"the 2N solve ended {fine.status} ({fine.solver.get('return_status')})"
        converged, capped = change <= disc.refinement_tolerance, 4 * intervals > MAX_AUTO_INTERVALS
        if not disc.auto_refine or converged or capped or not fine.success:
            if disc.auto_refine and capped and not converged and fine.success:
                solution.verification["refinement_status"] = (f"auto_refine stopped at its cap, N = {intervals} checked "
                                                              f"against {2 * intervals} (MAX_AUTO_INTERVALS {MAX_AUTO_INTERVALS})")
            return solution
        fine.starts = getattr(solution, "starts", None)
        solution, problem, intervals = fine, fine_problem, 2 * intervals


def _attach_harmonic(solution: Solution, harmonic: Solution, problem: Problem) -> None:
    """``harmonic`` as the solution's one-harmonic reference, with the gain over it."""
    solution.harmonic_reference = harmonic
    if harmonic.success and solution.success:
        # >= 0 when the free optimum is at least as good as the one-harmonic one (it started there)
        sign = problem.objective.sign
        solution.verification["gain_over_harmonic"] = sign * (harmonic.objective["value"] - solution.objective["value"])


def one_harmonic_problem(problem: Problem) -> Problem:
    """Free kinematics cut to its first harmonic, same limits: the harmonic problem of the same
    constraints (phi = s_1 sin 2 pi tau, theta = mean + s_1 sin 2 pi tau + c_1 cos 2 pi tau). From
    collocated kinematics: the Fourier representation with every coefficient free (the pitch mean
    within the pitch limits)."""
    if is_collocated(problem.kinematics):
        lo, hi = problem.kinematics.limits.pitch_angle
        first = {"kinematics.representation": "fourier", "kinematics.trajectory": None,
                 "kinematics.pitch.mean": {"min": lo, "max": hi, "guess": pitch_mean_guess(problem)}}
    else:
        kinematics = problem.to_dict()["kinematics"]
        first = {f"kinematics.{angle}.{part}": kinematics[angle][part][:1]
                 for angle in ("flap", "pitch") for part in ("sin", "cos")}
    return override_problem(problem, {**first, "kinematics.harmonics": 1, "kinematics.guess_from_harmonic": False})


def harmonic_start(problem: Problem, ocps: OCPCache, deadline: Deadline = Deadline()) -> tuple[Solution, Problem]:
    """The one-harmonic optimum, and ``problem`` started from it (higher harmonics at their
    guesses; a collocated trajectory sampled from it): the free optimum then starts at a feasible
    point at least as good."""
    one = deadline.capped(one_harmonic_problem(problem))
    harmonic = ocps.for_problem(one).solve_problem(one)
    if not harmonic.success:
        return harmonic, problem
    start = with_guesses(problem, harmonic.variables)
    if is_collocated(problem.kinematics):
        block = harmonic.kinematics
        flap, pitch = block["flap"], block["pitch"]
        start = with_trajectory(start, sampled_trajectory(
            problem.discretization.intervals, block["frequency"],
            lambda tau: fourier.series(0.0, np.array(flap["sin"]), np.array(flap["cos"]), tau),
            lambda tau: fourier.series(pitch["mean"], np.array(pitch["sin"]), np.array(pitch["cos"]), tau)))
    return harmonic, start


def quasi_steady_start(problem: Problem, ocps: OCPCache, deadline: Deadline = Deadline(),
                       simpler: str = "quasi_steady") -> tuple[dict, Problem]:
    """The optimum under the ``simpler`` aero model (the aero model's ``started_from``), and
    ``problem`` started from it (issue #26, finite_span from quasi_steady): from
    the problem's own guess the finite-span NLP crossed ~3 rad of phase far from feasible in its
    first barrier problem, 17-72 of its 24-104 iterations on 10 perturbed flagships; from the
    quasi-steady optimum 15-26. What it cost is the solution's ``solver.quasi_steady_start``;
    should it fail, the solve starts from the guess."""
    easier = deadline.capped(override_problem(problem, {"aero.model": simpler}))
    start = time.perf_counter()
    solution = ocps.for_problem(easier).optimize(easier).unverified()  # a start: the answer is verified
    block = {"status": solution.status, "iterations": int(solution.solver.get("iterations") or 0),
             "wall_time_s": time.perf_counter() - start}
    return block, started_from(problem, solution) if solution.success else problem


#: IPOPT's first barrier in the solve started at the simpler model's optimum, unless the problem
#: sets ``solver.ipopt.mu_init`` (the default 0.1 pushed that near-optimal start back inside): the
#: finite-span flagship and its 10 perturbed benchmark instances took 11-18 finite-span iterations,
#: median 12, instead of 15-26, median 19 (same optima to 2e-7; 1e-3: 14-22).
START_MU_INIT = 1e-4


def near_start(problem: Problem, presolve: dict | None) -> Problem:
    """``problem`` with IPOPT's barrier starting at :data:`START_MU_INIT` when ``presolve`` (the
    :func:`quasi_steady_start` block) found the optimum it starts from; else ``problem``. Only its
    first attempt: the fallbacks and the 2N check start elsewhere and keep IPOPT's default."""
    if presolve is None or presolve["status"] not in SUCCESS_STATUSES or "mu_init" in problem.solver.ipopt:
        return problem
    return override_problem(problem, {"solver.ipopt.mu_init": START_MU_INIT})


def fallback_paths(problem: Problem) -> list[tuple[str, dict]]:
    """Easier problems whose optimum can start a failed one: (label, overrides).

    Continuation from a stiff wing (Young's modulus fixed at its upper bound), from
    quasi-steady aerodynamics, and from the problem without its metric constraints.
    """
    paths = []
    free = problem.free_variables()
    if problem.structure.model == "flexible" and "structure.youngs_modulus" in free:
        paths.append(("continuation from the stiff wing", {"structure.youngs_modulus": free["structure.youngs_modulus"].max}))
    for simpler in aero_model_class(problem.aero.model).continuation_from:
        # the aero model's simpler neighbours, as it declares them
        paths.append((f"continuation from {aero_model_class(simpler).label}", {"aero.model": simpler}))
    if problem.constraints or problem.trim:
        dropped = {f"constraints.{metric}": None for metric, _ in problem.constraints}
        if problem.trim:
            dropped["constraints.trim"] = None
        paths.append(("continuation from the unconstrained problem", dropped))
    return paths


def _rescue(
    problem: Problem, failed: Solution, workers: int, dask: str | None, ocps: OCPCache, report: Callable[[str], None],
    deadline: Deadline = Deadline(),
) -> Solution:
    """Try the fallback paths, then FALLBACK_STARTS starts, while ``deadline`` allows; record every
    attempt and what rescued the solve (``solver.fallback_attempts``, ``solver.fallback``)."""
    tried, attempts = [], []
    for label, overrides in fallback_paths(problem):
        if deadline.passed:
            failed.solver["fallback"] = "stopped by solver.time_limit after: " + (", ".join(tried) or "none")
            failed.solver["fallback_attempts"] = attempts
            return failed
        report(f"fallback: {label}")
        easier_problem = deadline.capped(override_problem(problem, overrides))
        easier = ocps.for_problem(easier_problem).solve_problem(easier_problem)
        tried.append(label)
        if not easier.success:
            attempts.append({"fallback": label, "easier_problem": easier.status})
            continue
        start = deadline.capped(started_from(problem, easier))
        rescued = ocps.for_problem(start).solve_problem(start)
        attempts.append({"fallback": label, "easier_problem": easier.status, "status": rescued.status})
        if rescued.success:
            rescued.solver.update(fallback=label, first_attempt_status=failed.status, fallback_attempts=attempts)
            return rescued
    if deadline.passed:
        failed.solver["fallback"] = "stopped by solver.time_limit after: " + ", ".join(tried)
        failed.solver["fallback_attempts"] = attempts
        return failed
    tried.append(f"{FALLBACK_STARTS} starts")
    report(f"fallback: {FALLBACK_STARTS} starts")
    best = best_of_starts(problem, FALLBACK_STARTS, workers, dask, ocps, deadline)
    attempts.append({"fallback": f"{FALLBACK_STARTS} starts", "status": best.status})
    best.solver["first_attempt_status"] = failed.status
    best.solver["fallback"] = f"{FALLBACK_STARTS} starts" if best.success else "none succeeded: " + ", ".join(tried)
    best.solver["fallback_attempts"] = attempts
    return best
