"""Section ``baseline``: the same optimum by scipy's SLSQP over the evaluate path.

SLSQP over ``OrbitEvaluator`` (the periodic orbit at each trial point, finite-difference
gradients), started from the problem's guess, against ``flapocp.solve`` of the same problem in
the same run: both times, the time ratio (issue #14 targets: >= 10 on the flagship, >= 50 on free
kinematics) and the relative objective difference. For free kinematics the pointwise angle limits
are SLSQP inequalities on a ``LIMIT_GRID``-point grid and flapocp's time includes its
one-harmonic pre-solve.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from bench_common import FLAGSHIP, median_solve
from flapocp.model.dynamics import build_model
from flapocp.model.fourier import limit_margins
from flapocp.ocp.metric_rows import angle_limits
from flapocp.ocp.orbit import OrbitEvaluator
from flapocp.spec import Problem, load_problem

#: Problems whose optimum SLSQP over the evaluate path is asked to find too, with issue #14's
#: target for the SLSQP / flapocp time ratio.
BASELINE_PROBLEMS = {FLAGSHIP: 10.0, "bird_scale_free_max_efficiency": 50.0, "bird_scale_flexible_free_max_efficiency": 50.0}
#: Grid of the SLSQP baseline's pointwise angle limits (flapocp bounds them at the N d = 120
#: collocation points).
LIMIT_GRID = 256


def slsqp_baseline(repeats: int, name: str = FLAGSHIP) -> list[dict]:
    """``name`` by SLSQP over the evaluate path, against flapocp's solve."""
    from scipy.optimize import minimize

    problem = load_problem(name)
    free = problem.free_variables()
    paths = list(free)
    scale = np.array([max(abs(free[p].min), abs(free[p].max)) for p in paths])
    bounds = [(free[p].min / s, free[p].max / s) for p, s in zip(paths, scale)]
    objective = problem.objective
    times, optimum, evaluations = [], None, 0
    for _ in range(repeats):
        evaluator = OrbitEvaluator(problem)
        cache: dict[tuple, dict] = {}
        last_w = [None]

        def metrics(u: np.ndarray) -> dict:
            key = tuple(np.round(u, 15))
            if key not in cache:
                values = dict(zip(paths, u * scale))
                result, orbit = evaluator(values, last_w[0])
                last_w[0] = orbit.w
                cache[key] = result
            return cache[key]

        start = time.perf_counter()
        result = minimize(
            lambda u: objective.sign * metrics(u)[objective.metric],
            np.array([free[p].guess for p in paths]) / scale,
            method="SLSQP",
            bounds=bounds,
            constraints=_slsqp_constraints(problem, metrics),
            options={"maxiter": 300, "ftol": 1e-10},
        )
        times.append(time.perf_counter() - start)
        optimum = objective.sign * result.fun
        evaluations = len(cache)
    ours = median_solve(name, {}, repeats)
    base = statistics.median(times)
    return [
        {"section": "baseline", "case": f"{name}: slsqp_evaluate_fd", "median_s": base, "objective": optimum,
         "evaluations": evaluations, "status": "success" if result.success else f"failed: {result.message}"},
        {"section": "baseline", "case": f"{name}: flapocp_solve", "median_s": ours["median_s"], "objective": ours["objective"],
         "iterations": ours["iterations"], "status": ours["status"]},
        {"section": "baseline", "case": f"{name}: SLSQP / flapocp", "median_s": base / ours["median_s"], "unit": "x",
         "objective": (ours["objective"] - optimum) / abs(ours["objective"]),
         "target": f">= {BASELINE_PROBLEMS.get(name, 10.0):g}", "met": base / ours["median_s"] >= BASELINE_PROBLEMS.get(name, 10.0)},
    ]


def _slsqp_constraints(problem: Problem, metrics: Callable[[np.ndarray], dict]) -> list[dict]:
    """The problem's metric constraints in SLSQP's form (``fun(u) >= 0`` or ``== 0``)."""
    rows = []
    for metric, bound in problem.constraints:
        if bound.equal is not None:
            rows.append({"type": "eq", "fun": lambda u, m=metric, b=bound.equal: metrics(u)[m] - b})
        if bound.min is not None:
            rows.append({"type": "ineq", "fun": lambda u, m=metric, b=bound.min: metrics(u)[m] - b})
        if bound.max is not None:
            rows.append({"type": "ineq", "fun": lambda u, m=metric, b=bound.max: b - metrics(u)[m]})
    limits = angle_limits(problem)
    if limits:
        # the pointwise angle limits of free kinematics, one inequality each on its grid maximum
        paths, scale = list(problem.free_variables()), np.array(
            [max(abs(b.min), abs(b.max)) for b in problem.free_variables().values()])
        fixed = {path: problem.value(path) for path in build_model(problem).parameters.names}

        tau = np.arange(LIMIT_GRID) / LIMIT_GRID
        harmonics = problem.kinematics.harmonics

        def margins(u: np.ndarray) -> np.ndarray:
            value = {**fixed, **dict(zip(paths, u * scale))}.__getitem__
            return limit_margins(value, harmonics, limits, tau)

        rows.append({"type": "ineq", "fun": margins})
    return rows
