"""Speed benchmarks of flapocp, each against a baseline measured in the same run.

    python benchmarks/run.py [--repeats 3] [--quick] [--out results] [--sections problems,split,...]

Writes ``results/benchmarks.csv`` (one row per measurement: section, case, median wall time or
the unit the row names, IPOPT iterations, objective, the ratio to this run's flagship solve, issue
#14's target and whether it is met) and ``results/benchmarks.png``. Sections (what each measures:
docs/performance.md):

- ``problems``: median wall time and iterations of every named problem with an objective and a
  verified reference (``results/<name>/solution.json``).
- ``split``: where the flagship's time goes: NLP construction, CasADi function evaluation,
  IPOPT itself and the verification after the solve.
- ``intervals``: the flagship at N = 20 ... 320; the fitted exponent of solve time in N.
- ``modes``: the flagship with 1 ... 8 bending modes.
- ``baseline``: SLSQP over the evaluate path against flapocp's solve (``bench_baseline``).
- ``rigid``: the explicit-averages NLP against the collocation NLP on every rigid quasi-steady
  named problem, median of 5 interleaved (``bench_rigid``).
- ``studies``: multi-start, sweep, flexible Pareto front, Theodorsen and finite-span flagships,
  the rigid front, as ratios to one flagship solve (``bench_studies``).
- ``finite_span``: the flagship under ``aero.model: finite_span`` against the quasi-steady one,
  10 perturbed finite-span instances (statuses, iteration spread) and a 20-point finite-span front
  against one finite-span solve (``bench_finite_span``, issue #26's targets).
- ``free_flight``: the level-cruise pigeon under free flight and the stable one (stability bound
  binding) against the trimmed pigeon, alternated, and where their time goes
  (``bench_free_flight``, issue #28's targets).
- ``nsga``: pymoo's NSGA-II over a vectorised black box against flapocp's rigid front
  (``bench_nsga``; skipped without pymoo).
- ``nsga_flexible``: pymoo's NSGA-II over a Newton periodic-orbit black box against flapocp's
  flexible flagship front, 2 workers each, a wall-time budget a seed (``bench_nsga_flexible``;
  skipped without pymoo).

Medians over ``--repeats`` runs; all numbers of one run come from the same machine state: measure
on an otherwise idle machine. A run of some ``--sections`` replaces only those sections' rows of
an existing ``benchmarks.csv``.
"""

from __future__ import annotations

import argparse
import csv
import statistics
import sys
from pathlib import Path

import numpy as np

from bench_baseline import BASELINE_PROBLEMS, slsqp_baseline
from bench_finite_span import finite_span_rows
from bench_free_flight import free_flight_rows
from bench_common import COLUMNS, FLAGSHIP, flagship_row, median_solve, say
from bench_nsga import nsga_rows
from bench_nsga_flexible import nsga_flexible_rows
from bench_rigid import accuracy_rows, rigid_rows
from bench_studies import flexible_front, full_sizes, rigid_front, study_rows
from flapocp.api import OCP
from flapocp.plots import plt, save_figure
from flapocp.results import csv_text
from flapocp.files import atomic_write_text
from flapocp.spec import load_problem, problem_names
from flapocp.studies import unwritable_out

SECTIONS = ("problems", "split", "intervals", "modes", "baseline", "rigid", "studies", "finite_span", "free_flight",
            "nsga", "nsga_flexible")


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


def fit_exponent(x: list[float], y: list[float]) -> float:
    """Slope of log y against log x (least squares)."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def scaling(kind: str, values: list[int], repeats: int) -> list[dict]:
    """The flagship at each grid size (``intervals``) or number of bending modes (``modes``)."""
    key = {"intervals": "discretization.intervals", "modes": "structure.bending_modes"}[kind]
    rows = []
    for value in values:
        rows.append({"section": kind, "case": value, **median_solve(FLAGSHIP, {key: value}, repeats)})
        say(rows[-1])
    return rows


def plot(n_rows: list[dict], m_rows: list[dict], exponent: float, path: Path) -> None:
    """Solve time against N and against the number of bending modes."""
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
    save_figure(figure, path)


def _kept_rows(path: Path, sections: set[str]) -> list[dict]:
    """The rows of an earlier ``benchmarks.csv`` whose section this run does not measure (a run of
    some sections replaces only their rows; the kept rows keep their own run's baseline)."""
    if not path.is_file():
        return []
    with path.open(newline="") as handle:
        return [row for row in csv.DictReader(handle) if row.get("section") not in sections]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true",
                        help="fewer grid sizes, modes, starts, sweep and front points and NSGA-II seeds (no targets)")
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--sections", default=",".join(SECTIONS), help=f"comma-separated subset of {', '.join(SECTIONS)}")
    args = parser.parse_args(argv)
    sections = {name.strip() for name in args.sections.split(",") if name.strip()}
    unknown = sections - set(SECTIONS)
    if unknown or not sections:
        parser.error(f"--sections: {args.sections!r}: unknown {', '.join(sorted(unknown)) or '(none)'} "
                     f"(allowed: {', '.join(SECTIONS)})")
    if args.repeats < 1:
        parser.error(f"--repeats: {args.repeats}: must be >= 1")
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    rows: list[dict] = []

    def add(new: list[dict]) -> None:
        for row in new:
            rows.append(row)
            say(row)

    for name, _ in problem_names() if "problems" in sections else ():
        # the verified named problems: those with a regression reference in results/
        if load_problem(name).objective is None or not (args.out / name / "solution.json").exists():
            continue
        add([{"section": "problems", "case": name, **median_solve(name, {}, args.repeats)}])
    if "split" in sections:
        add(split(args.repeats))
    n_rows = scaling("intervals", [20, 40, 80] if args.quick else [20, 40, 80, 160, 320], args.repeats) \
        if "intervals" in sections else []
    exponent = float("nan")
    if n_rows:
        exponent = fit_exponent([r["case"] for r in n_rows], [r["median_s"] for r in n_rows])
        rows.extend(n_rows)
        add([{"section": "intervals", "case": "exponent", "median_s": exponent, "unit": "(slope)"}])
    m_rows = scaling("modes", [1, 2, 4] if args.quick else [1, 2, 3, 4, 5, 6, 7, 8], args.repeats) \
        if "modes" in sections else []
    rows.extend(m_rows)
    for name in BASELINE_PROBLEMS if "baseline" in sections else ():
        add(slsqp_baseline(max(1, args.repeats // 3), name))
    if "rigid" in sections:
        add(rigid_rows(2 if args.quick else 5))
        add(accuracy_rows())
    # the rigid front serves both sections
    rigid = rigid_front(full_sizes(args.quick)["front"]) if sections & {"studies", "nsga"} else None
    # and the flagship's front the studies and nsga_flexible sections
    flexible = flexible_front(full_sizes(args.quick)["front"]) if sections & {"studies", "nsga_flexible"} else None
    # every study ratio divides by this run's flagship solve (the finite_span section measures
    # its own, alternated with the finite-span flagship)
    base = flagship_row(args.repeats) if "studies" in sections else None
    if base is not None:
        add([base])
    if "studies" in sections:
        rows.extend(study_rows(base["median_s"], args.repeats, args.quick, rigid, report=say, flexible=flexible))
    if "finite_span" in sections:
        add(finite_span_rows(args.repeats, args.quick))
    if "free_flight" in sections:
        add(free_flight_rows(args.repeats, args.quick))
    if "nsga" in sections:
        add(nsga_rows(*rigid, quick=args.quick))
    if "nsga_flexible" in sections:
        add(nsga_flexible_rows(*flexible, quick=args.quick))
    rows = _kept_rows(args.out / "benchmarks.csv", sections) + rows
    columns = {key: [row.get(key, "") for row in rows] for key in COLUMNS}
    atomic_write_text(args.out / "benchmarks.csv", csv_text(columns))
    if n_rows and m_rows:
        plot(n_rows, m_rows, exponent, args.out / "benchmarks.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
