"""Randomly perturbed instances of the named problems: how often do they solve?

    python -m flapocp.studies.robustness [--count 100] [--seed 7] [--workers 2] [--out results]

Each instance takes a named optimisation problem and scales, by independent factors drawn
uniformly from [0.8, 1.2] (fixed seed), the semi-span, the chord, the airspeed and both bounds
of every free variable (guesses are kept inside the new bounds, bounds inside their allowed
ranges). Every instance is solved as ``flapocp solve`` does (refinement check off: it does not
change success). Writes ``robustness.csv`` (problem, overrides, status, objective, time).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flapocp.files import atomic_write_text
from flapocp.results import csv_text, error_summary
from flapocp.spec import Problem, load_problem
from flapocp.studies import unwritable_out
from flapocp.api import solve
from flapocp.executors import run_chunks, split_chunks
from flapocp.studies.sweep import rows_to_columns

#: The named problems with an objective that the instances are drawn from.
PROBLEMS = (
    "rigid_seed_max_thrust",
    "bird_scale_max_efficiency",
    "bird_scale_min_power_cruise",
    "bird_scale_flexible_max_efficiency",
    "bird_scale_max_efficiency_unsteady",
)
#: Perturbation: factors uniform in [1 - SPREAD, 1 + SPREAD].
SPREAD = 0.2
#: Upper limits of the ranges the spec allows for perturbed bounds.
_RANGE_MAX = {"kinematics.phase": 2 * math.pi - 1e-6, "kinematics.flap_amplitude": math.pi / 2,
              "kinematics.pitch_amplitude": math.pi / 2, "kinematics.pitch_mean": math.pi / 2}


def _rounded(x: float) -> float:
    """Six significant digits (the instances are written to robustness.csv as text)."""
    return float(f"{x:.6g}")


def perturbed_overrides(problem: Problem, rng: np.random.Generator) -> dict[str, object]:
    """Overrides (dotted key -> value) of one perturbed instance of ``problem``."""
    factor = lambda: float(rng.uniform(1 - SPREAD, 1 + SPREAD))  # noqa: E731
    overrides: dict[str, object] = {
        "wing.semi_span": _rounded(problem.wing.semi_span * factor()),
        "wing.chord": _rounded(problem.wing.chord * factor()),
        "aero.airspeed": _rounded(problem.value("aero.airspeed") * factor()),
    }
    for path, box in problem.free_variables().items():
        low, high = box.min * factor(), box.max * factor()
        low, high = min(low, high), max(low, high)
        high = min(high, _RANGE_MAX.get(path, high))
        guess = min(max(box.guess, low), high)
        overrides[path] = {"min": _rounded(low), "max": _rounded(high), "guess": _rounded(guess)}
    return overrides


@dataclass(frozen=True)
class Instance:
    """One perturbed problem (picklable)."""

    index: int
    name: str
    #: the perturbed problem (refinement check off)
    problem: Problem
    #: what was perturbed, as text for robustness.csv
    overrides: str


def instances(count: int, seed: int) -> list[Instance]:
    """``count`` instances cycling through ``PROBLEMS``."""
    rng = np.random.default_rng(seed)
    out = []
    for index in range(count):
        name = PROBLEMS[index % len(PROBLEMS)]
        overrides = perturbed_overrides(load_problem(name), rng)
        problem = load_problem(name, {**overrides, "discretization.refinement_check": False})
        text = "; ".join(f"{key}={value}" for key, value in overrides.items())
        out.append(Instance(index, name, problem, text))
    return out


def _solve_instances(chunk: list[Instance]) -> list[dict]:
    rows = []
    for instance in chunk:
        try:
            solution = solve(instance.problem, workers=1)
            status, success = solution.status, solution.success
            objective, wall = solution.objective["value"], solution.solver["wall_time_s"]
        except RuntimeError as error:
            status, success, objective, wall = f"error: {error_summary(error)}", False, None, None
        rows.append({"index": instance.index, "problem": instance.name, "status": status, "success": success,
                     "objective": objective, "wall_time_s": wall, "overrides": instance.overrides})
    return rows


def run(count: int = 100, seed: int = 7, workers: int = 1) -> list[dict]:
    """Solve ``count`` instances; rows in instance order."""
    chunks = split_chunks(instances(count, seed), workers)
    rows = [row for _, part in run_chunks(_solve_instances, chunks, workers) for row in part]
    return sorted(rows, key=lambda row: row["index"])


def main(argv: list[str] | None = None) -> int:
    """Run, write robustness.csv, print the success rate per problem."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=100, help="perturbed instances to solve, cycling through the named problems (>= 1; default: 100)")
    parser.add_argument("--seed", type=int, default=7, help="seed of the random scale factors (>= 0; default: 7)")
    parser.add_argument("--workers", type=int, default=2, help="processes (>= 1; default: 2)")
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write robustness.csv in this folder (default: results)")
    args = parser.parse_args(argv)
    for option, value in (("--count", args.count), ("--workers", args.workers)):
        if value < 1:
            parser.error(f"{option}: {value}: must be >= 1")
    if args.seed < 0:
        parser.error(f"--seed: {args.seed}: must be >= 0")
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    rows = run(args.count, args.seed, args.workers)
    atomic_write_text(args.out / "robustness.csv", csv_text(rows_to_columns(rows)))
    for name in PROBLEMS:
        mine = [row for row in rows if row["problem"] == name]
        if not mine:  # --count below len(PROBLEMS) samples only the first problems: no "0/0" lines
            continue
        print(f"{name:<38} {sum(r['success'] for r in mine)}/{len(mine)} solved")
    print(f"all {sum(r['success'] for r in rows)}/{len(rows)} solved")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
