"""The optimal Strouhal number along airspeed under three aerodynamic models.

    python -m flapocp.studies.strouhal_optimum [--out results] [--quick] [--workers 1]
                                                [--cases flagship,pigeon] [--aero MODEL,...]

The seed (Paranjape, Chung & Hilton) explains why flyers cruise at St 0.2-0.4 (Taylor, Nudds &
Thomas, Nature 425, 2003). This study asks the optimiser instead: at each airspeed, which
Strouhal number does the optimum fly, and does it fall in the birds' band? Three cases:

- ``flagship``: maximum propulsive efficiency at fixed lift (``mean_lift >= 0.8 N`` per wing,
  ``net_thrust >= 0``) of the flexible flagship ``bird_scale_flexible_max_efficiency``
  (harmonic kinematics, Young's modulus free, tip deflection <= 0.05 m) at 5-12 m/s;
- ``rigid``: the same question for its rigid twin ``bird_scale_max_efficiency`` (no tip bound,
  no E), which separates the aerodynamics' answer from the structure's;
- ``pigeon``: minimum positive power of the trimmed rigid pigeon ``pigeon_cruise_min_power``
  (lift = weight, net thrust = body drag) at 6-16 m/s.

Each is solved with ``aero.model`` quasi_steady, theodorsen and finite_span, all else as in the
named problem (its own lag states, strips and grid; the 2N refinement check off). Along the
airspeed grid each point is solved from the problem's guess (cold) and, by continuation, from
the optimum of its neighbour (warm), starting at the grid point nearest the problem's own
airspeed and walking outwards; the better successful optimum is kept and both attempts'
statuses are written. A point that fails both ways is a row with its status, never dropped.

Writes ``strouhal_optimum.csv`` (one row per case, model and airspeed; headers carry units:
``strouhal [-]`` is the seed's ``f phi_A b / V``, ``strouhal_peak_to_peak [-]`` Taylor's
``f 2 b sin(phi_A) / V``; docs/metrics.md §2.5) and ``strouhal_optimum.png`` (both St against
airspeed, the 0.2-0.4 band shaded; hollow: frequency on its bound). ``warm_gain [-]`` says how
much the continuation gained over the cold solve. ``--quick``: two airspeeds per case on 20
intervals (tests).
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass
from pathlib import Path

from flapocp.api import OCP
from flapocp.executors import run_chunks
from flapocp.plots import plt, save_figure
from flapocp.results import Solution, csv_text, error_summary, with_unit
from flapocp.files import atomic_write_text, staged_folder
from flapocp.spec import METRIC_UNITS, load_problem
from flapocp.studies import unwritable_out

AERO_MODELS = ("quasi_steady", "theodorsen", "finite_span")
#: Taylor, Nudds & Thomas (2003): cruising flyers and swimmers, peak-to-peak tip excursion.
TAYLOR_BAND = (0.2, 0.4)
#: Intervals of the ``--quick`` grid (the named problems use 40).
QUICK_INTERVALS = 20


@dataclass(frozen=True)
class Case:
    """One question of the study: a named problem solved along an airspeed grid."""

    key: str
    problem: str
    question: str
    #: airspeeds of the full study, m/s
    airspeeds: tuple[float, ...]
    #: airspeeds of ``--quick``, m/s
    quick_airspeeds: tuple[float, ...]


CASES = (
    Case("flagship", "bird_scale_flexible_max_efficiency", "max efficiency at lift >= 0.8 N",
         tuple(float(v) for v in range(5, 13)), (6.0, 8.0)),
    Case("rigid", "bird_scale_max_efficiency", "rigid wing, max efficiency at lift >= 0.8 N",
         tuple(float(v) for v in range(5, 13)), (6.0, 8.0)),
    Case("pigeon", "pigeon_cruise_min_power", "trimmed pigeon, min positive power",
         tuple(float(v) for v in range(6, 17)), (10.0, 12.0)),
)
CASE_KEYS = tuple(case.key for case in CASES)


@dataclass(frozen=True)
class Curve:
    """One (case, aerodynamic model) curve along airspeed: a worker's job (picklable)."""

    case: Case
    aero_model: str
    airspeeds: tuple[float, ...]
    quick: bool = False

    def overrides(self) -> dict:
        """The named problem's overrides of this curve."""
        out: dict = {"aero.model": self.aero_model, "discretization.refinement_check": False}
        if self.quick:
            out["discretization.intervals"] = QUICK_INTERVALS
        return out


def continuation_order(airspeeds: tuple[float, ...], nominal: float) -> list[tuple[float, float | None]]:
    """``(airspeed, neighbour)`` in solve order: the point nearest ``nominal`` first (no
    neighbour), then outwards up and down, each warm-started from the point before it."""
    grid = sorted(airspeeds)
    first = min(range(len(grid)), key=lambda i: (abs(grid[i] - nominal), grid[i]))
    order: list[tuple[float, float | None]] = [(grid[first], None)]
    order += [(grid[i], grid[i - 1]) for i in range(first + 1, len(grid))]
    order += [(grid[i], grid[i + 1]) for i in range(first - 1, -1, -1)]
    return order


def _better(a: Solution, b: Solution, sense: str) -> Solution:
    """The better of two successful solutions by the objective's sense."""
    pick_b = b.objective["value"] > a.objective["value"] if sense == "maximize" else \
        b.objective["value"] < a.objective["value"]
    return b if pick_b else a


def _gain(cold: Solution, warm: Solution, sense: str) -> float:
    """How much better the warm optimum is than the cold one, relative to the cold one's objective
    (positive: warm better; 0: the same optimum)."""
    sign = 1.0 if sense == "maximize" else -1.0
    return sign * (warm.objective["value"] - cold.objective["value"]) / abs(cold.objective["value"])


def _attempt(ocp: OCP, airspeed: float, warm: Solution | None) -> tuple[Solution | None, str]:
    """One solve at ``airspeed`` (from ``warm`` when given): the Solution and its status, or
    None and ``error: ...`` when the solve raised."""
    try:
        solution = ocp.solve(values={"aero.airspeed": airspeed}, warm_start=warm)
    except RuntimeError as error:  # a failed point is a row, never the end of the study
        return None, f"error: {error_summary(error)}"
    return solution, solution.status


def run_curve(curve: Curve) -> list[dict]:
    """Every airspeed of ``curve``, cold and by continuation; rows in airspeed order."""
    problem = load_problem(curve.case.problem, curve.overrides())
    sense = problem.objective.sense
    semi_span = problem.wing.semi_span
    ocp = OCP(problem)
    optimum: dict[float, Solution] = {}
    rows = []
    for airspeed, neighbour in continuation_order(curve.airspeeds, problem.value("aero.airspeed")):
        start = time.perf_counter()
        cold, cold_status = _attempt(ocp, airspeed, None)
        warm_from = optimum.get(neighbour) if neighbour is not None else None
        warm, warm_status = _attempt(ocp, airspeed, warm_from) if warm_from is not None else (None, "")
        good = [(s, how) for s, how in ((cold, "cold"), (warm, "warm")) if s is not None and s.success]
        if len(good) == 2:
            chosen = _better(good[0][0], good[1][0], sense)
            how = "cold" if chosen is good[0][0] else "warm"
        elif good:
            chosen, how = good[0]
        else:
            chosen, how = (cold, "cold") if cold is not None else (warm, "warm")
        if chosen is not None and chosen.success:
            optimum[airspeed] = chosen
        row = point_row(curve, airspeed, semi_span, chosen, how if chosen is not None else "")
        if chosen is None:
            row["status"] = cold_status
        row["warm_gain [-]"] = _gain(cold, warm, sense) if len(good) == 2 else None
        row.update({"status_cold": cold_status, "status_warm": warm_status,
                    "warm_from [m/s]": neighbour if warm_from is not None else None,
                    "point_time [s]": time.perf_counter() - start})
        rows.append(row)
    return sorted(rows, key=lambda r: r["airspeed [m/s]"])


#: Metrics written per point (units from ``spec.METRIC_UNITS``), in this order.
ROW_METRICS = ("strouhal", "strouhal_peak_to_peak", "reduced_frequency", "efficiency", "mean_power",
               "mean_lift", "net_thrust", "mean_thrust", "mean_drag", "cost_of_transport", "peak_tip_deflection")
#: Decision variables written per point: (variable, column, unit).
ROW_VARIABLES = (("kinematics.frequency", "frequency", "Hz"), ("kinematics.flap_amplitude", "flap_amplitude", "rad"),
                 ("kinematics.pitch_mean", "pitch_mean", "rad"), ("kinematics.pitch_amplitude", "pitch_amplitude", "rad"),
                 ("kinematics.phase", "phase", "rad"), ("structure.youngs_modulus", "youngs_modulus", "Pa"))


def point_row(curve: Curve, airspeed: float, semi_span: float, solution: Solution | None, start: str) -> dict:
    """One airspeed's row: the case, model, status, Strouhal numbers, metrics and variables with
    units, and which variables end on a bound (empty cells for a solve that raised)."""
    row: dict = {"case": curve.case.key, "problem": curve.case.problem, "aero_model": curve.aero_model,
                 "airspeed [m/s]": airspeed, "semi_span [m]": semi_span,
                 "status": solution.status if solution is not None else "",
                 "success": bool(solution is not None and solution.success), "start": start}
    metrics = solution.metrics if solution is not None else {}
    variables = solution.variables if solution is not None else {}
    for name in ROW_METRICS:
        row[with_unit(name, METRIC_UNITS[name])] = metrics.get(name)
    row["objective"] = solution.objective["metric"] if solution is not None else ""
    for path, column, unit in ROW_VARIABLES:
        row[with_unit(column, unit)] = variables.get(path)
    row["in_taylor_band_pp"] = (TAYLOR_BAND[0] <= metrics["strouhal_peak_to_peak"] <= TAYLOR_BAND[1]
                                if row["success"] else "")
    row["at_bound"] = ";".join(sorted(solution.at_bound)) if solution is not None else ""
    prices = solution.constraint_prices if solution is not None else {}
    row["active_constraints"] = ";".join(sorted(key for key, entry in prices.items() if entry.get("active")))
    row["iterations"] = solution.solver.get("iterations") if solution is not None else None
    return row


def curves(quick: bool = False, cases: tuple[str, ...] = CASE_KEYS, aero: tuple[str, ...] = AERO_MODELS) -> list[Curve]:
    """The study's curves, case by case and model by model."""
    return [Curve(case, model, case.quick_airspeeds if quick else case.airspeeds, quick)
            for case in CASES if case.key in cases for model in aero]


def run(quick: bool = False, cases: tuple[str, ...] = CASE_KEYS, aero: tuple[str, ...] = AERO_MODELS,
        workers: int = 1) -> list[dict]:
    """Every row of the study, in case, model and airspeed order."""
    jobs = curves(quick, cases, aero)
    done = dict(run_chunks(run_curve, jobs, workers))
    return [row for index in range(len(jobs)) for row in done[index]]


def columns(rows: list[dict]) -> dict[str, list]:
    """Rows as CSV columns (the first row's keys, every row has them all); None as an empty cell."""
    names = list(rows[0]) if rows else []
    return {name: ["" if row.get(name) is None else row.get(name) for row in rows] for name in names}


def plot(rows: list[dict], path: Path) -> None:
    """Optimal St (seed convention, dashed; peak-to-peak, solid) against airspeed, one panel per
    case, Taylor's band shaded; a failed point is a cross on the axis."""
    keys = [case.key for case in CASES if any(r["case"] == case.key for r in rows)]
    figure, axes = plt.subplots(1, max(len(keys), 1), figsize=(6.5 * max(len(keys), 1), 4.8), squeeze=False)
    for ax, key in zip(axes[0], keys):
        case = next(c for c in CASES if c.key == key)
        ax.axhspan(*TAYLOR_BAND, color="green", alpha=0.12, label="Taylor et al. 2003: St 0.2-0.4")
        for index, model in enumerate(AERO_MODELS):
            mine = [r for r in rows if r["case"] == key and r["aero_model"] == model]
            if not mine:
                continue
            good = [r for r in mine if r["success"]]
            speeds = [r["airspeed [m/s]"] for r in good]
            ax.plot(speeds, [r["strouhal_peak_to_peak [-]"] for r in good], "-o", color=f"C{index}", markersize=4,
                    label=f"{model}: St_pp (tip, peak-to-peak)")
            held = [r for r in good if "kinematics.frequency" in r["at_bound"].split(";")]
            ax.plot([r["airspeed [m/s]"] for r in held], [r["strouhal_peak_to_peak [-]"] for r in held], "o",
                    markerfacecolor="white", markeredgecolor=f"C{index}", markersize=7,
                    label=f"{model}: frequency on its bound" if held else None)
            ax.plot(speeds, [r["strouhal [-]"] for r in good], "--s", color=f"C{index}", markersize=3,
                    label=f"{model}: St (seed, f phi_A b / V)")
            failed = [r["airspeed [m/s]"] for r in mine if not r["success"]]
            if failed:
                ax.plot(failed, [0.0] * len(failed), "x", color=f"C{index}", markersize=9, label=f"{model}: failed")
        ax.set_xlabel(with_unit("airspeed", "m/s"))
        ax.set_ylabel("optimal Strouhal number [-]")
        ax.set_title(f"{case.problem}\n{case.question}", fontsize=9)
        ax.set_ylim(bottom=0.0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    figure.tight_layout()
    save_figure(figure, path)


def _words(text: str, allowed: tuple[str, ...], option: str, parser: argparse.ArgumentParser) -> tuple[str, ...]:
    picked = tuple(word.strip() for word in text.split(",") if word.strip())
    if not picked or not set(picked) <= set(allowed):
        parser.error(f"{option}: {text}: allowed: {', '.join(allowed)}")
    return picked


def main(argv: list[str] | None = None) -> int:
    """Run the study, write the CSV and the figure, print one line per point and the run time."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write the study's table and figure in this folder (default: results)")
    parser.add_argument("--quick", action="store_true", help=f"two airspeeds per case, {QUICK_INTERVALS} intervals")
    parser.add_argument("--workers", type=int, default=1, help="processes (>= 1; default: 1)")
    parser.add_argument("--cases", default=",".join(CASE_KEYS), help=f"comma list of {', '.join(CASE_KEYS)} (default: all)")
    parser.add_argument("--aero", default=",".join(AERO_MODELS), help=f"comma list of {', '.join(AERO_MODELS)} (default: all)")
    args = parser.parse_args(argv)
    cases = _words(args.cases, CASE_KEYS, "--cases", parser)
    aero = _words(args.aero, AERO_MODELS, "--aero", parser)
    if args.workers < 1:
        parser.error("--workers: must be >= 1")
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    start = time.perf_counter()
    rows = run(args.quick, cases, aero, args.workers)
    with staged_folder(args.out, ("strouhal_optimum.csv", "strouhal_optimum.png")) as stage:
        atomic_write_text(stage / "strouhal_optimum.csv", csv_text(columns(rows)))
        plot(rows, stage / "strouhal_optimum.png")
    for row in rows:
        st, pp = row["strouhal [-]"], row["strouhal_peak_to_peak [-]"]
        numbers = f"St {st:.3f}  St_pp {pp:.3f}" if isinstance(st, float) and math.isfinite(st) else "St -"
        print(f"{row['case']:<9} {row['aero_model']:<13} V {row['airspeed [m/s]']:5.1f} m/s  {row['status']:<12} "
              f"{numbers}  ({row['start'] or '-'}; cold {row['status_cold']}, warm {row['status_warm'] or '-'})"
              f"  at bound: {row['at_bound'] or '-'}")
    print(f"{len(rows)} points, {sum(bool(r['success']) for r in rows)} solved, "
          f"run time {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
