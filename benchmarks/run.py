"""Speed benchmarks of flapocp, each against a baseline measured in the same run.

    python benchmarks/run.py [--repeats 3] [--quick] [--out results] [--sections problems,split,...]

Writes ``results/benchmarks.csv`` (one row per measurement: section, case, median wall time,
IPOPT iterations, objective, ...) and ``results/benchmarks.png``. Sections:

- ``problems``: median wall time and iterations of every named problem with an objective and a
  verified reference (``results/<name>/solution.json``).
- ``split``: where the flagship's time goes: NLP construction (model, NLP, IPOPT Function),
  CasADi function evaluation (IPOPT's callbacks), IPOPT itself (linear algebra and the rest) and
  the verification after the solve (CVODES, Floquet).
- ``intervals``: the flagship at N = 20 ... 320; the fitted exponent of solve time in N.
- ``modes``: the flagship with 1 ... 8 bending modes.
- ``baseline``: the same optimum found by scipy's SLSQP over the evaluate path (the periodic
  orbit at each trial point, finite-difference gradients), started from the same guess: the time
  ratio and the objective difference, for the flagship and for the free-kinematics problems
  (all Fourier coefficients free; the pointwise angle limits as SLSQP inequalities on a 256-point
  grid; flapocp's time includes its one-harmonic pre-solve).

Medians over ``--repeats`` runs; all numbers of one run come from the same machine state.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from flapocp.api import OCP, solve
from flapocp.model.fourier import limit_margins
from flapocp.ocp.metric_rows import angle_limits
from flapocp.model.dynamics import PARAMETER_NAMES
from flapocp.ocp.orbit import OrbitEvaluator
from flapocp.plots import plt, save_figure
from flapocp.results import atomic_write_text, csv_text
from flapocp.spec import Problem, load_problem, problem_names

FLAGSHIP = "bird_scale_flexible_max_efficiency"
#: Problems whose optimum SLSQP over the evaluate path is asked to find too.
BASELINE_PROBLEMS = (FLAGSHIP, "bird_scale_free_max_efficiency", "bird_scale_flexible_free_max_efficiency")
SECTIONS = ("problems", "split", "intervals", "modes", "baseline")
#: Grid of the SLSQP baseline's pointwise angle limits (flapocp bounds them at the N d = 120
#: collocation points).
LIMIT_GRID = 256


def median_solve(name: str, overrides: dict, repeats: int) -> dict:
    """Median wall time of ``flapocp.solve`` without the 2N check (construction and, for free
    kinematics, the one-harmonic pre-solve included) and the last run's figures."""
    times, last = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        last = solve(load_problem(name, {**overrides, "discretization.refinement_check": False}), workers=1)
        times.append(time.perf_counter() - start)
    return {
        "median_s": statistics.median(times),
        "iterations": last.solver["iterations"],
        "objective": last.objective["value"] if last.objective else None,
        "status": last.status,
    }


def split(repeats: int) -> list[dict]:
    """NLP construction / function evaluation / IPOPT time of the flagship (medians)."""
    samples: dict[str, list[float]] = {"construction": [], "function_evaluation": [], "ipopt_other": [], "verification": []}
    for _ in range(repeats):
        solver = OCP(load_problem(FLAGSHIP)).solve().solver
        samples["construction"].append(solver["construction_s"])
        samples["function_evaluation"].append(solver["function_evaluation_s"])
        samples["ipopt_other"].append(solver["ipopt_time_s"] - solver["function_evaluation_s"])
        samples["verification"].append(solver["verification_s"])
    return [{"section": "split", "case": key, "median_s": statistics.median(values)} for key, values in samples.items()]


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
        {"section": "baseline", "case": f"{name}: ratio", "median_s": base / ours["median_s"],
         "objective": (ours["objective"] - optimum) / abs(ours["objective"])},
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
        fixed = {path: problem.value(path) for path in PARAMETER_NAMES}

        tau = np.arange(LIMIT_GRID) / LIMIT_GRID
        harmonics = problem.kinematics.harmonics

        def margins(u: np.ndarray) -> np.ndarray:
            value = {**fixed, **dict(zip(paths, u * scale))}.__getitem__
            return limit_margins(value, harmonics, limits, tau)

        rows.append({"type": "ineq", "fun": margins})
    return rows


def fit_exponent(x: list[float], y: list[float]) -> float:
    """Slope of log y against log x (least squares)."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="fewer grid sizes and modes")
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--sections", default=",".join(SECTIONS), help=f"comma-separated subset of {', '.join(SECTIONS)}")
    args = parser.parse_args(argv)
    sections = set(args.sections.split(","))
    rows: list[dict] = []
    for name, _ in problem_names() if "problems" in sections else ():
        # the verified named problems: those with a regression reference in results/
        if load_problem(name).objective is None or not (args.out / name / "solution.json").exists():
            continue
        row = median_solve(name, {}, args.repeats)
        rows.append({"section": "problems", "case": name, **row})
        print(f"problems  {name:<44} {row['median_s']:7.2f} s  {row['iterations']} it", file=sys.stderr)
    if "split" in sections:
        rows += split(args.repeats)
    n_rows, m_rows, exponent = [], [], float("nan")
    for n in ([20, 40, 80] if args.quick else [20, 40, 80, 160, 320]) if "intervals" in sections else ():
        row = median_solve(FLAGSHIP, {"discretization.intervals": n}, args.repeats)
        n_rows.append({"section": "intervals", "case": n, **row})
        print(f"intervals N={n:<4} {row['median_s']:7.2f} s  {row['iterations']} it", file=sys.stderr)
    if n_rows:
        exponent = fit_exponent([r["case"] for r in n_rows], [r["median_s"] for r in n_rows])
        rows += n_rows + [{"section": "intervals", "case": "exponent", "median_s": exponent}]
    for m in ([1, 2, 4] if args.quick else [1, 2, 3, 4, 5, 6, 7, 8]) if "modes" in sections else ():
        row = median_solve(FLAGSHIP, {"structure.bending_modes": m}, args.repeats)
        m_rows.append({"section": "modes", "case": m, **row})
        print(f"modes     {m}      {row['median_s']:7.2f} s  {row['iterations']} it", file=sys.stderr)
    rows += m_rows
    for name in BASELINE_PROBLEMS if "baseline" in sections else ():
        baseline = slsqp_baseline(max(1, args.repeats // 3), name)
        rows += baseline
        print(f"baseline  {name}: SLSQP / flapocp time ratio {baseline[-1]['median_s']:.1f}, objective difference "
              f"{baseline[-1]['objective']:.2e} ({baseline[0]['status']})", file=sys.stderr)
    names = ["section", "case", "median_s", "iterations", "objective", "status", "evaluations"]
    columns = {key: [row.get(key, "") for row in rows] for key in names}
    atomic_write_text(args.out / "benchmarks.csv", csv_text(columns))
    if n_rows and m_rows:
        figure, axes = plt.subplots(1, 2, figsize=(10, 4))
        axes[0].loglog([r["case"] for r in n_rows], [r["median_s"] for r in n_rows], "o-")
        axes[0].set_xlabel("intervals N")
        axes[0].set_ylabel("median solve time (s)")
        axes[0].set_title(f"flagship: time ~ N^{exponent:.2f}")
        axes[1].plot([r["case"] for r in m_rows], [r["median_s"] for r in m_rows], "o-")
        axes[1].set_xlabel("bending modes")
        axes[1].set_title("flagship: solve time vs bending modes")
        for ax in axes:
            ax.grid(True, which="both", alpha=0.3)
        figure.tight_layout()
        save_figure(figure, args.out / "benchmarks.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
