"""Section ``rigid``: the explicit-averages NLP against the collocation NLP (issue #14 item 5).

For every named problem whose wing has no states (rigid, quasi-steady) and that has an
objective, both transcriptions in one run, their repeats interleaved so that both see the same
machine state:

- ``OCP(problem, explicit).solve()`` on a fresh OCP: model, NLPs, IPOPT, verification;
- ``flapocp.solve`` as ``flapocp solve NAME`` runs it in process (``strategy.solve`` with
  ``OCPCache(explicit)``): the problem's own 2N check and, for free kinematics, the one-harmonic
  pre-solve included;
- a re-solve on the built OCP at a 2 % higher airspeed, warm-started from the first optimum
  (what every sweep or Pareto point after the first costs).

Each case's median, its IPOPT iterations and time (single solves), and the collocation / explicit ratio.

Then how far each transcription's optimum at the default IPOPT tolerance (1e-8) lies from the
optimum at ``TIGHT_TOL`` (explicit; both transcriptions agree there to 1e-6, tests/ocp/test_explicit.py):
the relative objective difference and the worst variable difference relative to its scale.
"""

from __future__ import annotations

import statistics
import time

from bench_common import NO_REFINE
from flapocp.ocp import strategy
from flapocp.ocp.optimal_control import OCP, OCPCache
from flapocp.spec import load_problem, problem_names

#: Repeats of every case (the issue asks for the median of 5).
REPEATS = 5
#: IPOPT tolerance of the reference optimum of the accuracy rows.
TIGHT_TOL = 1e-12
PATHS = (("collocation", False), ("explicit", True))


def rigid_problems() -> list[str]:
    """Named problems with an objective whose wing has no states (a free-flying bird's body has
    states: no explicit averages, its section is ``free_flight``)."""
    names = []
    for name, _ in problem_names():
        problem = load_problem(name)
        if problem.objective is not None and problem.structure.model == "rigid" and problem.aero.model == "quasi_steady" \
                and (problem.flight is None or problem.flight.model != "longitudinal"):
            names.append(name)
    return names


def _timed(run) -> tuple[float, object]:
    start = time.perf_counter()
    result = run()
    return time.perf_counter() - start, result


def _cases(name: str, explicit: bool) -> dict[str, tuple[float, object]]:
    """One repeat of every case of ``name`` on one transcription."""
    problem = load_problem(name)
    out = {}
    ocp = OCP(problem, explicit)
    out["OCP.solve"] = _timed(ocp.solve)
    first = out["OCP.solve"][1]
    airspeed = 1.02 * problem.value("aero.airspeed")
    out["re-solve, airspeed +2 %, warm"] = _timed(lambda: ocp.solve(values={"aero.airspeed": airspeed}, warm_start=first))
    out["flapocp.solve (2N check on)"] = _timed(lambda: strategy.solve(problem, workers=1, ocps=OCPCache(explicit)))
    if problem.discretization.refinement_check:
        out["flapocp.solve (2N check off)"] = _timed(
            lambda: strategy.solve(load_problem(name, NO_REFINE), workers=1, ocps=OCPCache(explicit)))
    return out


def rigid_rows(repeats: int = REPEATS, names: list[str] | None = None) -> list[dict]:
    """The section's rows (module docstring)."""
    rows = []
    for name in names or rigid_problems():
        samples: dict[tuple[str, str], list[tuple[float, object]]] = {}
        for _ in range(repeats):
            for label, explicit in PATHS:  # interleaved: both paths see the same machine state
                for case, sample in _cases(name, explicit).items():
                    samples.setdefault((case, label), []).append(sample)
        cases = dict.fromkeys(case for case, _ in samples)
        for case in cases:
            medians = {}
            for label, _ in PATHS:
                runs = samples[(case, label)]
                solution = runs[-1][1]
                medians[label] = statistics.median(seconds for seconds, _ in runs)
                rows.append({
                    "section": "rigid", "case": f"{name}: {case}: {label}", "median_s": medians[label],
                    "iterations": solution.solver["iterations"], "objective": solution.objective["value"],
                    "status": solution.status,
                })
                if case.startswith("flapocp.solve"):
                    continue  # its solver block is the last solve's: no share of the whole
                rows.append({
                    "section": "rigid", "case": f"{name}: {case}: {label}: of which IPOPT",
                    "median_s": statistics.median(s.solver["ipopt_time_s"] for _, s in runs),
                })
            rows.append({"section": "rigid", "case": f"{name}: {case}: collocation / explicit",
                         "median_s": medians["collocation"] / medians["explicit"], "unit": "x"})
    return rows


def accuracy_rows(names: list[str] | None = None) -> list[dict]:
    """Distance of each transcription's default-tolerance optimum from the tight one (docstring)."""
    rows = []
    for name in names or rigid_problems():
        problem = load_problem(name)
        tight = OCP(load_problem(name, {"solver.ipopt.tol": TIGHT_TOL})).solve()
        for label, explicit in PATHS:
            solution = OCP(problem, explicit).solve()
            objective = abs(solution.objective["value"] - tight.objective["value"]) / abs(tight.objective["value"])
            variable = max(abs(solution.variables[path] - tight.variables[path]) / max(abs(box.min), abs(box.max))
                           for path, box in problem.free_variables().items())
            rows.append({"section": "rigid", "case": f"{name}: {label} at tol 1e-8 vs the tol-1e-12 optimum: objective",
                         "median_s": objective, "unit": "relative"})
            rows.append({"section": "rigid", "case": f"{name}: {label} at tol 1e-8 vs the tol-1e-12 optimum: worst variable",
                         "median_s": variable, "unit": "of its scale"})
    return rows
