"""Section ``nsga``: pymoo's NSGA-II against flapocp's rigid Pareto front, in the same run.

A benchmark-only dependency: ``pip install pymoo`` (not a dependency of flapocp); without it the
section is skipped with a message.

**The black box** is the fastest fair one we could build for the rigid problem
(bird_scale_max_efficiency, the front of ``bench_studies.rigid_front``): one vectorised CasADi
Function of the explicit cycle averages (``ocp.explicit``, the same N = 40 Radau grid as
flapocp's front, so both optimise the same discretised model), expanded to SX and mapped over a
population: decisions (physical units) -> efficiency, net thrust, mean lift. Its construction
time is reported (and counted in no race); the per-design cost is measured, and that of the same
Function left as MX (CasADi's graph of the mapped interval Function), which it beats.

**The race.** NSGA-II (population 40, pymoo defaults otherwise) maximises both objectives
subject to ``mean_lift >= 0.8`` inside the decision box. After every generation the
hypervolume of every feasible point evaluated so far (the most favourable reading for pymoo)
is compared with the hypervolume of flapocp's 20-point front, both against the reference point
``nadir - 1 %`` of the front's range; the clock (evaluations and pymoo's own work, not the
hypervolume bookkeeping) stops at 99 %. Median over seeds of that time, and its ratio to the
wall time of flapocp's front (issue #14 target: >= 3). Every pymoo point is also checked against
flapocp's front: does any dominate one of its points by more than ``DOMINANCE_TOLERANCE`` of the
front's range?
"""

from __future__ import annotations

import importlib.util
import statistics
import time

import casadi as ca
import numpy as np

from bench_studies import FRONT_OBJECTIVES, RIGID
from flapocp.model.dynamics import build_model
from flapocp.ocp.explicit import build_explicit_nlp
from flapocp.spec import load_problem

POPULATION = 40
#: Fraction of flapocp's front hypervolume NSGA-II has to reach.
HYPERVOLUME_FRACTION = 0.99
#: A pymoo point dominates a front point only by more than this fraction of the front's range.
DOMINANCE_TOLERANCE = 1e-6
#: Seeds and the generation cap of each race (a race that has not reached 99 % by then counts as
#: not reached: infinite time).
SEEDS, QUICK_SEEDS = tuple(range(10)), (0, 1)
MAX_GENERATIONS = 400
#: The constraint of the rigid front besides the eps bound: mean lift >= 0.8 N per wing.
LIFT_MIN = 0.8


def black_box(name: str = RIGID, expand: bool = True):
    """``(function(X) -> (efficiency, net_thrust, mean_lift) per column, lower, upper, build_s)``;
    ``expand=False``: the MX Function as built."""
    start = time.perf_counter()
    problem = load_problem(name)
    model = build_model(problem)
    nlp = build_explicit_nlp(problem, model)
    scales = np.array([d.scale for d in nlp.decisions])
    x = ca.MX.sym("x", scales.size)
    values = dict(zip(nlp.metric_names, nlp.metric_function(x / scales, model.parameter_values(problem))))
    names = [objective.metric for objective in FRONT_OBJECTIVES] + ["mean_lift"]
    graph = ca.Function("design", [x], [ca.vertcat(*[values[n] for n in names])])
    design = graph.expand() if expand else graph
    maps: dict[int, ca.Function] = {}

    def evaluate(columns: np.ndarray) -> np.ndarray:
        size = columns.shape[1]
        if size not in maps:
            maps[size] = design.map(size)
        return np.array(maps[size](columns))

    lower = np.array([d.lower for d in nlp.decisions])
    upper = np.array([d.upper for d in nlp.decisions])
    return evaluate, lower, upper, time.perf_counter() - start


def hypervolume(points: np.ndarray, reference: np.ndarray) -> float:
    """Area dominated by ``points`` (rows, both objectives maximised) above ``reference``."""
    points = points[np.all(points > reference, axis=1)]
    area, best = 0.0, reference[1]
    for x, y in points[np.argsort(-points[:, 0])]:
        if y > best:
            area += (x - reference[0]) * (y - best)
            best = y
    return area


def front_points(rows: list[dict]) -> np.ndarray:
    """flapocp's solved front points as (efficiency, net_thrust) rows."""
    return np.array([[row[o.metric] for o in FRONT_OBJECTIVES] for row in rows if row.get("success")])


def race(evaluate, lower: np.ndarray, upper: np.ndarray, target: float, reference: np.ndarray, seed: int) -> dict:
    """One NSGA-II run until ``target`` hypervolume (or MAX_GENERATIONS): its time and points."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem

    seen: list[np.ndarray] = []

    class Rigid(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=lower.size, n_obj=2, n_ieq_constr=1, xl=lower, xu=upper)

        def _evaluate(self, x, out, *args, **kwargs):
            values = evaluate(np.ascontiguousarray(x.T)).T  # (designs, 3)
            out["F"] = -values[:, :2]  # pymoo minimises
            out["G"] = LIFT_MIN - values[:, 2:3]
            seen.append(values)

    algorithm = NSGA2(pop_size=POPULATION)
    algorithm.setup(Rigid(), termination=("n_gen", MAX_GENERATIONS), seed=seed, verbose=False)
    clock, reached, generations = 0.0, float("inf"), 0
    while algorithm.has_next():
        start = time.perf_counter()
        algorithm.next()
        clock += time.perf_counter() - start
        generations += 1
        values = np.concatenate(seen)
        feasible = values[values[:, 2] >= LIFT_MIN, :2]
        if hypervolume(feasible, reference) >= target:
            reached = clock
            break
    values = np.concatenate(seen)
    return {"seconds": reached, "generations": generations, "points": values[values[:, 2] >= LIFT_MIN, :2],
            "evaluations": int(values.shape[0])}


def dominating(points: np.ndarray, front: np.ndarray) -> int:
    """How many of ``points`` dominate some front point (both maximised) beyond the tolerance."""
    slack = DOMINANCE_TOLERANCE * np.maximum(np.ptp(front, axis=0), 1e-12)
    count = 0
    for point in points:
        at_least = np.all(point[None, :] >= front - 1e-15, axis=1)
        better = np.any(point[None, :] > front + slack, axis=1)
        count += bool(np.any(at_least & better))
    return count


def nsga_rows(front_s: float, front_rows: list[dict], quick: bool) -> list[dict]:
    """The section's rows; ``front_s``, ``front_rows``: flapocp's rigid front of this run."""
    if importlib.util.find_spec("pymoo") is None:
        return [{"section": "nsga", "case": "skipped: pymoo is not installed (pip install pymoo)", "median_s": float("nan")}]
    evaluate, lower, upper, build_s = black_box()
    sample = lower[:, None] + (upper - lower)[:, None] * np.random.default_rng(0).random((lower.size, POPULATION))
    per_design = {}
    for label, function in (("expanded SX map", evaluate), ("MX map", black_box(expand=False)[0])):
        function(sample)
        per_design[label] = min(_timed(lambda f=function: f(sample)) for _ in range(20)) / POPULATION
    front = front_points(front_rows)
    reference = front.min(axis=0) - 0.01 * np.ptp(front, axis=0)
    flapocp_volume = hypervolume(front, reference)
    races = [race(evaluate, lower, upper, HYPERVOLUME_FRACTION * flapocp_volume, reference, seed)
             for seed in (QUICK_SEEDS if quick else SEEDS)]
    median = statistics.median(r["seconds"] for r in races)
    reached = sum(np.isfinite(r["seconds"]) for r in races)
    points = np.concatenate([r["points"] for r in races])
    evaluations = sum(r["evaluations"] for r in races)
    beaten = dominating(points, front)
    return [
        {"section": "nsga", "case": "black box: build (explicit NLP, expanded SX map)", "median_s": build_s},
        *({"section": "nsga", "case": f"black box: one design, {label}", "median_s": seconds}
          for label, seconds in per_design.items()),
        {"section": "nsga", "case": f"flapocp: {len(front)}-point rigid front", "median_s": front_s,
         "objective": flapocp_volume, "status": "objective = its hypervolume"},
        {"section": "nsga", "case": f"NSGA-II pop {POPULATION}: time to {HYPERVOLUME_FRACTION:.0%} of that hypervolume",
         "median_s": median, "ratio": median / front_s, "status": f"{reached}/{len(races)} seeds reached it",
         "evaluations": evaluations, "iterations": statistics.median(r["generations"] for r in races),
         **({} if quick else {"target": ">= 3 (NSGA-II / flapocp)", "met": median / front_s >= 3})},
        {"section": "nsga", "case": "pymoo points dominating a flapocp front point", "median_s": beaten, "unit": "points",
         "evaluations": evaluations, "status": f"of {len(points)} feasible pymoo points"},
    ]


def _timed(run) -> float:
    start = time.perf_counter()
    run()
    return time.perf_counter() - start
