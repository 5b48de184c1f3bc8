"""Section ``nsga_flexible``: pymoo's NSGA-II against flapocp's flexible Pareto front, in the same run.

The flexible half of issue #14's deliverable 6 (``bench_nsga`` is the rigid half; pymoo is a
benchmark-only dependency, the section is skipped without it).

**The front**: flapocp's 20-point efficiency / net-thrust front of the flagship
(bird_scale_flexible_max_efficiency, ``bench_studies.flexible_front``: ``pareto.front``, 2
workers, 2N check off), the same run's. Besides the eps bound on net thrust its points satisfy
the flagship's other constraints: ``mean_lift >= 0.8`` N and ``peak_tip_deflection <= 0.05`` m.

**The black box** (``newton_orbits.NewtonOrbits``): at a design (the six decisions) the square
periodic collocation system of the same N = 40 Radau grid is solved by chord Newton on the NLP's
assembled Jacobian with a sparse LU, warm-started from the nearest evaluated orbit; the metrics
are the NLP's own metric Function at that orbit. The section first checks it against flapocp:
at the decisions of every solved front point its metrics must equal the front's (the row gives
the largest difference), and times it a design from zero and inside the race.

**The race**: NSGA-II (population 40, pymoo's defaults otherwise, as the rigid race) maximises
efficiency and net thrust subject to ``mean_lift >= 0.8``, ``peak_tip_deflection <= 0.05`` and
``mean_power >= 0`` (the physical content of flapocp's power floor row: an efficiency needs
positive power; a design whose orbit is not found is infeasible) in the decision box. The
population is evaluated on ``WORKERS`` = 2 processes (as flapocp's front), each with its own
black box and warm-start archive. After every generation the hypervolume of every feasible point
so far is compared with that of flapocp's front (reference point ``nadir - 1 %`` of the front's
range, as the rigid race); the clock (evaluations, their inter-process transfer and pymoo's own
work, not the hypervolume bookkeeping) stops at 99 % or at the wall-time budget (``BUDGET_S`` a
seed). A seed that does not reach it counts as never: if the median seed does not, the ratio is
reported as the lower bound ``budget / front time``. Every feasible pymoo point of every seed is
checked against flapocp's front (``bench_nsga.dominating``).
"""

from __future__ import annotations

import importlib.util
import multiprocessing
import statistics
import time
from multiprocessing.connection import Connection

import numpy as np

from bench_common import FLAGSHIP, NO_REFINE
from bench_nsga import DOMINANCE_TOLERANCE, HYPERVOLUME_FRACTION, POPULATION, dominating, front_points, hypervolume
from flapocp.ocp.orbit import solve_orbit
from newton_orbits import METRICS, NewtonOrbits

SECTION = "nsga_flexible"
#: Seeds and each seed's wall-time budget on the race's clock (s). 120 s keeps the section at ~7
#: min and still bounds the ratio from below by ~13 on the idle machine (the front ~9 s); a
#: 300 s run on a loaded machine reached at most 94 % of the hypervolume (docs/performance.md).
SEEDS, QUICK_SEEDS = (0, 1, 2), (0,)
BUDGET_S, QUICK_BUDGET_S = 120.0, 20.0
#: Processes evaluating a population (flapocp's front runs on 2 workers).
WORKERS = 2
#: The flagship's constraints besides the eps bound: lift >= 0.8 N, |w(b, t)| <= 0.05 m.
LIFT_MIN, TIP_MAX = 0.8, 0.05
#: Hypervolume fractions whose first time each seed reports (the last one stops the race).
MILESTONES = (0.9, 0.95, HYPERVOLUME_FRACTION)
#: Random designs of the cold-cost row (besides the front's) and of the check against
#: flapocp's own orbit solve.
COLD_SAMPLES, ORBIT_CHECKS = 20, 5
_COLUMN = {name: i for i, name in enumerate(METRICS)}


def constraint_values(values: np.ndarray) -> np.ndarray:
    """pymoo's ``G <= 0`` rows of ``values`` (rows of ``METRICS``): lift, tip deflection, power;
    a design without orbit (NaN) violates all three."""
    g = np.column_stack([LIFT_MIN - values[:, _COLUMN["mean_lift"]],
                         values[:, _COLUMN["peak_tip_deflection"]] - TIP_MAX,
                         -values[:, _COLUMN["mean_power"]]])
    return np.nan_to_num(g, nan=1e3)


def objectives(values: np.ndarray) -> np.ndarray:
    """(efficiency, net thrust) rows, both maximised."""
    return values[:, [_COLUMN["efficiency"], _COLUMN["net_thrust"]]]


def _serve(connection: Connection, name: str) -> None:
    """A worker process: one black box; messages ``("reset",)``, ``("evaluate", designs)``,
    ``("report",)`` (counters and per-design seconds since the reset), ``None`` to stop."""
    box = NewtonOrbits(name, NO_REFINE)
    seconds: list[float] = []
    connection.send(box.build_s)
    while (message := connection.recv()) is not None:
        if message[0] == "reset":
            box.reset()
            seconds = []
            connection.send(None)
        elif message[0] == "evaluate":
            rows = []
            for x in message[1]:
                start = time.perf_counter()
                rows.append(box.metrics(x))
                seconds.append(time.perf_counter() - start)
            connection.send(np.array(rows).reshape(-1, len(METRICS)))
        else:
            connection.send((dict(box.counts), seconds))


class Workers:
    """``WORKERS`` processes with a black box each; a population is split between them in
    contiguous parts (each keeps its own warm-start archive)."""

    def __init__(self, count: int, name: str = FLAGSHIP) -> None:
        context = multiprocessing.get_context("fork")
        self.connections, self.processes = [], []
        for _ in range(count):
            mine, theirs = context.Pipe()
            process = context.Process(target=_serve, args=(theirs, name), daemon=True)
            process.start()
            self.connections.append(mine)
            self.processes.append(process)
        self.build_s = max(connection.recv() for connection in self.connections)

    def _all(self, message: tuple) -> list:
        for connection in self.connections:
            connection.send(message)
        return [connection.recv() for connection in self.connections]

    def reset(self) -> None:
        """Every black box without orbits, factors or counters (a new seed)."""
        self._all(("reset",))

    def __call__(self, designs: np.ndarray) -> np.ndarray:
        """``METRICS`` rows of every design (rows), the parts evaluated side by side."""
        parts = np.array_split(designs, len(self.connections))
        for connection, part in zip(self.connections, parts):
            connection.send(("evaluate", part))
        return np.concatenate([connection.recv() for connection in self.connections])

    def report(self) -> tuple[dict, list[float]]:
        """Summed counters and every per-design time since the last reset."""
        counts: dict = {}
        seconds: list[float] = []
        for worker_counts, worker_seconds in self._all(("report",)):
            for key, value in worker_counts.items():
                counts[key] = counts.get(key, 0) + value
            seconds += worker_seconds
        return counts, seconds

    def close(self) -> None:
        """Stop the processes (each by its own handle)."""
        for connection in self.connections:
            connection.send(None)
        for process in self.processes:
            process.join(timeout=10)


def staircase(points: np.ndarray) -> np.ndarray:
    """The non-dominated rows of ``points`` (both maximised): all the hypervolume needs."""
    if not len(points):
        return points
    ordered = points[np.lexsort((-points[:, 1], -points[:, 0]))]
    best = np.maximum.accumulate(ordered[:, 1])
    keep = np.concatenate([[True], ordered[1:, 1] > best[:-1]])
    return ordered[keep]


def race(evaluate, lower: np.ndarray, upper: np.ndarray, volume: float, reference: np.ndarray, seed: int,
         budget: float) -> dict:
    """One NSGA-II run until ``HYPERVOLUME_FRACTION`` of ``volume`` or ``budget`` seconds on its
    clock: the first time of each milestone, the fraction reached, its feasible points."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem

    seen: list[np.ndarray] = []

    class Flexible(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=lower.size, n_obj=2, n_ieq_constr=3, xl=lower, xu=upper)

        def _evaluate(self, x, out, *args, **kwargs):
            values = evaluate(np.ascontiguousarray(x))
            out["F"] = -np.nan_to_num(objectives(values))  # pymoo minimises
            out["G"] = constraint_values(values)
            seen.append(values)

    algorithm = NSGA2(pop_size=POPULATION)
    algorithm.setup(Flexible(), termination=("n_gen", 10**9), seed=seed, verbose=False)
    clock, generations, fraction = 0.0, 0, 0.0
    reached: dict[float, float] = {}
    front, feasible = np.empty((0, 2)), []
    while clock < budget:
        start = time.perf_counter()
        algorithm.next()
        clock += time.perf_counter() - start
        generations += 1
        new = seen[-1]
        good = objectives(new)[np.all(constraint_values(new) <= 0, axis=1)]
        feasible.append(good)
        front = staircase(np.concatenate([front, good]))
        fraction = hypervolume(front, reference) / volume
        for milestone in MILESTONES:
            if fraction >= milestone:
                reached.setdefault(milestone, clock)
        if fraction >= HYPERVOLUME_FRACTION:
            break
    return {"seconds": reached.get(HYPERVOLUME_FRACTION, float("inf")), "clock": clock, "fraction": fraction,
            "milestones": reached, "generations": generations, "points": np.concatenate(feasible),
            "evaluations": int(sum(len(v) for v in seen))}


def verification(box: NewtonOrbits, rows: list[dict]) -> tuple[dict[str, float], float, list[float]]:
    """Over the solved front points: the largest |black box - flapocp| of each metric, the
    largest relative difference of any, and the black box's seconds a design there (each from
    zero: no warm start)."""
    differences = {metric: 0.0 for metric in METRICS}
    relative, seconds = 0.0, []
    for row in rows:
        if not row.get("success"):
            continue
        box.reset()
        x = np.array([row[f"variables.{path}"] for path in box.paths])
        start = time.perf_counter()
        values = box.metrics(x)
        seconds.append(time.perf_counter() - start)
        for metric, value in zip(METRICS, values):
            differences[metric] = max(differences[metric], abs(value - row[metric]))
            relative = max(relative, abs(value - row[metric]) / max(abs(row[metric]), 1e-12))
    return differences, relative, seconds


def orbit_check(box: NewtonOrbits, designs: np.ndarray) -> float:
    """The largest relative difference between the black box's metrics and those of flapocp's
    own orbit solve (``ocp.orbit.solve_orbit``: IPOPT on the same square system) at ``designs``."""
    worst = 0.0
    for x in designs:
        box.reset()
        mine = box.metrics(x)
        orbit = solve_orbit(box.nlp, box.parameters(x))
        if not orbit.outcome.success:
            return float("nan")
        theirs = orbit.metrics()
        worst = max(worst, *(abs(a - theirs[m]) / max(abs(theirs[m]), 1e-12) for m, a in zip(METRICS, mine)))
    return worst


def _milestone_text(result: dict) -> str:
    times = ", ".join(f"{m:.0%} at {result['milestones'][m]:.1f} s" for m in MILESTONES if m in result["milestones"])
    return f"hypervolume fraction {result['fraction']:.4f} after {result['clock']:.1f} s" + (f"; {times}" if times else "")


def nsga_flexible_rows(front_s: float, front_rows: list[dict], quick: bool) -> list[dict]:
    """The section's rows; ``front_s``, ``front_rows``: flapocp's flexible front of this run."""
    if importlib.util.find_spec("pymoo") is None:
        return [{"section": SECTION, "case": "skipped: pymoo is not installed (pip install pymoo)",
                 "median_s": float("nan")}]
    box = NewtonOrbits(FLAGSHIP, NO_REFINE)
    differences, relative, front_seconds = verification(box, front_rows)
    cold = list(front_seconds)
    sample = box.lower + (box.upper - box.lower) * np.random.default_rng(0).random((COLD_SAMPLES, box.lower.size))
    against_ipopt = orbit_check(box, sample[:ORBIT_CHECKS])
    for x in sample:
        box.reset()
        start = time.perf_counter()
        box.metrics(x)
        cold.append(time.perf_counter() - start)
    front = front_points(front_rows)
    reference = front.min(axis=0) - 0.01 * np.ptp(front, axis=0)
    volume = hypervolume(front, reference)
    budget = QUICK_BUDGET_S if quick else BUDGET_S
    workers = Workers(WORKERS)
    races, counts, in_race = [], {}, []
    try:
        for seed in QUICK_SEEDS if quick else SEEDS:
            workers.reset()
            races.append(race(workers, box.lower, box.upper, volume, reference, seed, budget))
            seed_counts, seconds = workers.report()
            in_race += seconds
            for key, value in seed_counts.items():
                counts[key] = counts.get(key, 0) + value
    finally:
        workers.close()
    median = statistics.median(r["seconds"] for r in races)
    reached = sum(np.isfinite(r["seconds"]) for r in races)
    bounded = not np.isfinite(median)
    ratio = (budget if bounded else median) / front_s
    points = np.concatenate([r["points"] for r in races])
    evaluations = sum(r["evaluations"] for r in races)
    designs = max(counts.get("designs", 0), 1)
    fractions = ", ".join(f"{r['fraction']:.4f}" for r in races)
    return [
        {"section": SECTION, "case": "black box: build (square collocation NLP, Newton)", "median_s": box.build_s},
        {"section": SECTION, "case": f"black box vs flapocp's {len(front_seconds)} front points: largest rel. diff",
         "median_s": relative, "unit": "relative",
         "status": "largest |diff|: " + "; ".join(f"{m} {d:.1e}" for m, d in differences.items())},
        {"section": SECTION, "case": f"black box vs solve_orbit (IPOPT) at {ORBIT_CHECKS} random designs",
         "median_s": against_ipopt, "unit": "relative", "status": "largest relative metric difference"},
        {"section": SECTION, "case": f"black box: one design from a zero orbit (median of {len(cold)})",
         "median_s": statistics.median(cold), "evaluations": len(cold)},
        {"section": SECTION, "case": "black box: one design in the race (median, nearest orbit's start)",
         "median_s": statistics.median(in_race) if in_race else float("nan"), "evaluations": len(in_race),
         "status": (f"{counts.get('factorisations', 0) / designs:.2f} LU and {counts.get('steps', 0) / designs:.1f} "
                    f"steps a design, {counts.get('reused factors', 0) / designs:.0%} on a kept factor; "
                    f"fallbacks: {counts.get('damped', 0)} damped Newton, {counts.get('ipopt', 0)} IPOPT, "
                    f"{counts.get('failed', 0)} without orbit")},
        {"section": SECTION, "case": f"flapocp: {len(front)}-point flexible front, 2 workers", "median_s": front_s,
         "objective": volume, "status": "objective = its hypervolume",
         "iterations": sum(int(row.get("iterations") or 0) for row in front_rows)},
        *({"section": SECTION, "case": f"NSGA-II seed {seed}, {WORKERS} workers", "median_s": r["seconds"],
           "iterations": r["generations"], "evaluations": r["evaluations"], "status": _milestone_text(r)}
          for seed, r in zip(QUICK_SEEDS if quick else SEEDS, races)),
        {"section": SECTION,
         "case": f"NSGA-II pop {POPULATION}, {WORKERS} workers: time to {HYPERVOLUME_FRACTION:.0%} of that hypervolume",
         "median_s": budget if bounded else median, "ratio": ratio,
         "status": (f"{'ratio >= budget / front: ' if bounded else ''}{reached}/{len(races)} seeds reached it in "
                    f"{budget:g} s; fractions reached {fractions}"),
         "evaluations": evaluations, "iterations": statistics.median(r["generations"] for r in races),
         **({} if quick else {"target": ">= 3 (NSGA-II / flapocp)", "met": ratio >= 3})},
        {"section": SECTION, "case": "pymoo points dominating a flapocp front point", "median_s": dominating(points, front),
         "unit": "points", "evaluations": evaluations,
         "status": f"of {len(points)} feasible pymoo points (tolerance {DOMINANCE_TOLERANCE:g} of the range)"},
    ]
