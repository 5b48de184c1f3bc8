"""Flight stability of the flying pigeon against centre-of-mass position and tail area.

    python -m flapocp.studies.flight_stability [--out results] [--quick]
                                               [--wing-root-x X,...] [--tail-area S,...]

``pigeon_free_flight`` (rigid massless quasi-steady wings, free longitudinal flight, fixed
kinematics: 6 Hz, flap 0.4 rad, feathering 0.05 + 0.1 sin) flies to its own periodic orbit at
every point of a grid of the hinge position ``flight.wing_root.x`` (the shoulder ahead of the
centre of mass; negative: the CoM ahead of the shoulder) and the tail area ``flight.tail.area``
(0 is no tail: ``flight.tail: null``; the tail stays 0.2 m behind the CoM). At each point it writes
the spectral radius of the orbit's Floquet multipliers (collocation and CVODES), the dominant
multiplier (real or complex) and whether a real multiplier exceeds 1: Ducci et al. (J. Nonlinear
Sci. 31, 2021, the multiflap code) find "one instability mode ubiquitous" for a bird without (or
with a small) tail, a real multiplier > 1.

**Continuation.** A bird has several periodic orbits (from the level-flight guess at 15 m/s a
tailless pigeon with its CoM 4 cm ahead of the shoulder lands on one that flies backwards). The
study follows the branch of the named problem's own forward flight: the point nearest
``pigeon_free_flight`` (x = -0.01 m, S = 0.02 m^2) is solved from the guess, then each point from
a solved neighbour (along x in its row, then from the same x in the row nearer the named tail
area), then from the guess: the first orbit in forward flight is kept (else the first that
converged, flagged). Each orbit is the square
collocation system of a problem without free variables, solved by ``OCP.solve`` with the
neighbour's Solution as its warm start (the objective is inert: the system has one solution near
the start) and verified like any solve (CVODES periodicity, the evaluate path's orbit from the
solved one, Floquet multipliers by collocation and by CVODES). ``forward_flight`` says whether
the air comes from ahead all cycle (u > 0 and the horizontal speed > 0), ``steep`` whether the
flight path is steeper than 20 deg (a dive or a climb, not cruise). A point whose every
attempt fails is a row with IPOPT's status, never dropped.

Writes ``flight_stability.csv`` (one row per point, units in the headers) and
``flight_stability.png`` (``flapocp.plots.plot_flight_stability``). ``--quick``: a 2 x 2 grid
(tests).
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flapocp.api import OCP
from flapocp.plots import plot_flight_stability
from flapocp.results import Solution, csv_text, error_summary, with_unit
from flapocp.files import atomic_write_text, staged_folder
from flapocp.spec import METRIC_UNITS, ProblemError, load_problem
from flapocp.studies import unwritable_out

PROBLEM = "pigeon_free_flight"
#: Hinge positions ahead of the CoM (m): the shoulder 6 cm behind to 6 cm ahead of it, every
#: centimetre, and half-centimetres next to 0 where the tailless bird's forward flight lives.
WING_ROOT_X_M = tuple(sorted({round(-0.06 + 0.01 * i, 3) for i in range(13)} | {-0.005, 0.005}))
#: Tail areas (m^2), 0 = no tail; the pigeon's is 0.02 (its wings 2 x 0.0315 m^2).
TAIL_AREAS_M2 = (0.0, 0.0025, 0.005, 0.01, 0.02, 0.03, 0.04)
QUICK_WING_ROOT_X_M = (-0.01, 0.0)
QUICK_TAIL_AREAS_M2 = (0.0, 0.02)
#: A problem without free variables needs an objective to be solved; on the square orbit system
#: it decides nothing.
INERT_OBJECTIVE = {"minimize": "mean_power"}
#: IPOPT's iteration limit per orbit: a start near the orbit converges in a few tens; one that
#: does not converge by then is a failed attempt, not a long wait.
MAX_ITERATIONS = 200
#: Steeper than this flight-path angle (rad, 20 deg) the orbit is a dive or a climb, not cruise.
STEEP_PATH_RAD = 0.35
#: A multiplier is real when its imaginary part is below this fraction of its modulus.
REAL_TOL = 1e-9
#: Metrics written per point (units from ``spec.METRIC_UNITS``).
ROW_METRICS = ("flight_speed", "climb_rate", "body_pitch_mean", "body_pitch_range", "mean_power",
               "cost_of_transport", "efficiency", "strouhal")

Point = tuple[float, float]  # (wing_root.x m, tail area m^2)


@dataclass(frozen=True)
class Step:
    """One grid point and the solved neighbours to start it from, in order of preference."""

    point: Point
    starts: tuple[Point, ...]


def _outwards(values: tuple[float, ...], first: int) -> list[tuple[int, int | None]]:
    """``(index, neighbour index)`` from ``first`` outwards, up then down, each from the one before."""
    order: list[tuple[int, int | None]] = [(first, None)]
    order += [(i, i - 1) for i in range(first + 1, len(values))]
    order += [(i, i + 1) for i in range(first - 1, -1, -1)]
    return order


def plan(wing_root_x: tuple[float, ...], tail_areas: tuple[float, ...], seed: Point) -> list[Step]:
    """The continuation order: the point nearest ``seed`` first (from the guess), its row along x,
    then every other row (outwards in area), each point from its x-neighbour in its row and from
    the same x in the row before."""
    xs, areas = tuple(sorted(wing_root_x)), tuple(sorted(tail_areas))
    x0 = min(range(len(xs)), key=lambda i: (abs(xs[i] - seed[0]), xs[i]))
    a0 = min(range(len(areas)), key=lambda i: (abs(areas[i] - seed[1]), areas[i]))
    steps = []
    for row, row_before in _outwards(areas, a0):
        for column, column_before in _outwards(xs, x0):
            starts = []
            if column_before is not None:
                starts.append((xs[column_before], areas[row]))
            if row_before is not None:
                starts.append((xs[column], areas[row_before]))
            steps.append(Step((xs[column], areas[row]), tuple(starts)))
    return steps


class Birds:
    """The two built problems (with a tail; without one) and the values of a point."""

    def __init__(self) -> None:
        base = {"objective": INERT_OBJECTIVE, "discretization.refinement_check": False,
                "solver.ipopt.max_iter": MAX_ITERATIONS}
        self.tailed = OCP(load_problem(PROBLEM, base))
        self.tailless = OCP(load_problem(PROBLEM, {**base, "flight.tail": None}))
        self.seed: Point = (self.tailed.problem.value("flight.wing_root.x"),
                            self.tailed.problem.value("flight.tail.area"))

    def solve(self, point: Point, warm: Solution | None) -> Solution:
        """The orbit at ``point`` from ``warm`` (None: from the guess)."""
        x, area = point
        if area == 0.0:
            return self.tailless.solve(values={"flight.wing_root.x": x}, warm_start=warm)
        return self.tailed.solve(values={"flight.wing_root.x": x, "flight.tail.area": area}, warm_start=warm)


def _attempt(birds: Birds, point: Point, warm: Solution | None) -> tuple[Solution | None, str]:
    """One orbit solve: the Solution and its status, or None and ``error: ...`` when it raised."""
    try:
        solution = birds.solve(point, warm)
    except (RuntimeError, ProblemError) as error:  # a failed point is a row, never the end of the study
        return None, f"error: {error_summary(error)}"
    return solution, solution.status


def _label(point: Point | None) -> str:
    return "guess" if point is None else f"x={point[0]:+.3f},S={point[1]:.4f}"


def _forward(solution: Solution) -> bool:
    """Whether the air comes from ahead all cycle: ``u > 0`` throughout and a positive horizontal speed."""
    return bool(min(solution.trajectories["u"]) > 0.0 and solution.metrics["flight_speed"] > 0.0)


def run_point(birds: Birds, step: Step, solved: dict[Point, Solution], guess: bool = True) -> tuple[dict, Solution | None]:
    """``step``'s row: from each solved neighbour in turn, then from the guess (unless
    ``guess`` is false). The first orbit
    in forward flight is kept; when none is, the first converged one (``forward_flight`` false);
    every attempt's status is written."""
    start = time.perf_counter()
    attempts, converged, failed = [], [], (None, "")
    for origin in [p for p in step.starts if p in solved] + ([None] if guess else []):
        solution, status = _attempt(birds, step.point, solved.get(origin) if origin is not None else None)
        attempts.append(f"{_label(origin)}: {status}")
        if solution is not None and solution.success:
            converged.append((solution, _label(origin)))
            if _forward(solution):
                break
        elif not failed[1]:
            failed = (solution, status)
    forward = [c for c in converged if _forward(c[0])]
    if converged:
        solution, origin = (forward or converged)[0]
        row = point_row(step.point, solution, origin)
    else:
        solution, status = failed
        row = point_row(step.point, solution, "")
        row["status"] = status
    row["attempts"] = "; ".join(attempts)
    row["point_time [s]"] = time.perf_counter() - start
    return row, solution if solution is not None and solution.success else None


def multiplier_summary(values: np.ndarray) -> dict:
    """The dominant multiplier (largest modulus; of a complex pair the one with positive
    imaginary part), whether it is real, and the largest real multiplier."""
    order = np.lexsort((-values.imag, -np.abs(values)))
    dominant = values[order[0]]
    real = values[np.abs(values.imag) <= REAL_TOL * np.maximum(np.abs(values), 1.0)].real
    largest_real = float(np.max(real)) if real.size else None
    return {"dominant_re [-]": float(dominant.real), "dominant_im [-]": float(dominant.imag),
            "dominant_real": bool(abs(dominant.imag) <= REAL_TOL * max(abs(dominant), 1.0)),
            "largest_real_multiplier [-]": largest_real,
            "real_above_one": bool(largest_real is not None and largest_real > 1.0)}


def point_row(point: Point, solution: Solution | None, start: str) -> dict:
    """One point's row: position, tail, status, stability and metrics (empty cells when the solve
    raised; a failed solve's numbers are written with ``success`` false)."""
    x, area = point
    row: dict = {"wing_root_x [m]": x, "tail_area [m^2]": area, "tail": area > 0.0,
                 "status": solution.status if solution is not None else "",
                 "return_status": solution.solver.get("return_status", "") if solution is not None else "",
                 "success": bool(solution is not None and solution.success), "start": start}
    stability = solution.stability if solution is not None else {}
    row["spectral_radius [-]"] = stability.get("spectral_radius")
    row["spectral_radius_check [-]"] = stability.get("spectral_radius_check")
    values = np.array([complex(*m) for m in stability.get("multipliers", [])])
    summary = multiplier_summary(values) if values.size else {}
    for key in ("dominant_re [-]", "dominant_im [-]", "dominant_real", "largest_real_multiplier [-]",
                "real_above_one"):
        row[key] = summary.get(key)
    radius = row["spectral_radius [-]"]
    row["stable"] = bool(radius < 1.0) if row["success"] and radius is not None else None
    row["multipliers"] = " ".join(f"{v.real:.6g}{v.imag:+.6g}j" for v in values)
    metrics = solution.metrics if solution is not None else {}
    for name in ROW_METRICS:
        row[with_unit(name, METRIC_UNITS[name])] = metrics.get(name)
    speed, climb = metrics.get("flight_speed"), metrics.get("climb_rate")
    row["flight_path_angle [rad]"] = math.atan2(climb, speed) if row["success"] else None
    row["steep"] = abs(row["flight_path_angle [rad]"]) > STEEP_PATH_RAD if row["success"] else None
    verification = solution.verification if solution is not None else {}
    row["periodicity_defect [-]"] = verification.get("periodicity_defect")
    u = solution.trajectories.get("u", []) if solution is not None else []
    row["u_min [m/s]"] = float(min(u)) if len(u) else None
    row["forward_flight"] = _forward(solution) if row["success"] else None
    row["warnings"] = " | ".join(solution.warnings) if solution is not None else ""
    return row


def _neighbours(point: Point, xs: tuple[float, ...], areas: tuple[float, ...]) -> tuple[Point, ...]:
    """The grid points next to ``point`` along x and along the tail area."""
    i, j = xs.index(point[0]), areas.index(point[1])
    near = [(xs[k], point[1]) for k in (i - 1, i + 1) if 0 <= k < len(xs)]
    return tuple(near + [(point[0], areas[k]) for k in (j - 1, j + 1) if 0 <= k < len(areas)])


def run(wing_root_x: tuple[float, ...] = WING_ROOT_X_M, tail_areas: tuple[float, ...] = TAIL_AREAS_M2,
        report=None) -> list[dict]:
    """Every point's row, sorted by tail area then hinge position (``report``: called with each row).

    After the continuation pass, a point without a forward-flight orbit is retried from each
    neighbour that has one and has not started it yet, until no point changes (its row then keeps
    every attempt of both passes)."""
    birds = Birds()
    solved: dict[Point, Solution] = {}
    rows: dict[Point, dict] = {}
    tried: dict[Point, set] = {}
    for step in plan(wing_root_x, tail_areas, birds.seed):
        rows[step.point], solution = run_point(birds, step, solved)
        tried[step.point] = set(step.starts) | {None}
        if solution is not None:
            solved[step.point] = solution
        if report is not None:
            report(rows[step.point])
    xs, areas = tuple(sorted(wing_root_x)), tuple(sorted(tail_areas))
    changed = True
    while changed:
        changed = False
        for point in sorted(rows):
            if rows[point]["forward_flight"]:
                continue
            fresh = tuple(p for p in _neighbours(point, xs, areas)
                          if rows[p]["forward_flight"] and p not in tried[point])
            if not fresh:
                continue
            tried[point] |= set(fresh)
            row, solution = run_point(birds, Step(point, fresh), solved, guess=False)
            attempts = rows[point]["attempts"] + "; then " + row["attempts"]
            if row["forward_flight"]:
                rows[point], solved[point], changed = row, solution, True
                if report is not None:
                    report(row)
            rows[point]["attempts"] = attempts
    return sorted(rows.values(), key=lambda r: (r["tail_area [m^2]"], r["wing_root_x [m]"]))


def columns(rows: list[dict]) -> dict[str, list]:
    """Rows as CSV columns (every row has the first row's keys); None as an empty cell."""
    names = list(rows[0]) if rows else []
    return {name: ["" if row.get(name) is None else row.get(name) for row in rows] for name in names}


def describe(row: dict) -> str:
    """One line per point for the console."""
    head = f"S {row['tail_area [m^2]']:.4f} m^2  x {row['wing_root_x [m]']:+.3f} m  {row['status']:<12}"
    if not row["success"]:
        return f"{head} ({row['attempts']})"
    kind = "real" if row["dominant_real"] else "complex"
    line = (f"{head} rho {row['spectral_radius [-]']:.5f} ({kind} {row['dominant_re [-]']:+.4f}"
            f"{row['dominant_im [-]']:+.4f}j)  V {row['flight_speed [m/s]']:6.2f} m/s  climb "
            f"{row['climb_rate [m/s]']:+6.2f} m/s  forward {row['forward_flight']}  from {row['start']}")
    # no forward orbit was reached: several orbits exist there, and which one a start lands on
    # depends on the neighbour it came from (measured: --quick gave rho 6.98 at S 0, x -0.01 m
    # where the full grid's path gave 3.44)
    return line if row["forward_flight"] else f"{line}  [not forward flight: another start may give another orbit]"


def branch_note(rows: list[dict], full_grid: bool) -> str | None:
    """The note printed after the points when some orbit is not forward flight (None otherwise):
    its numbers belong to whichever orbit the continuation reached, and on another grid than the
    full study's (``--quick``, ``--wing-root-x``, ``--tail-area``) the points start from other
    neighbours, so they need not match results/flight_stability.csv."""
    odd = [r for r in rows if r["success"] and not r["forward_flight"]]
    if not odd:
        return None
    where = ", ".join(f"(S {r['tail_area [m^2]']:g}, x {r['wing_root_x [m]']:+g})" for r in odd)
    note = (f"note: {len(odd)} orbit(s) not in forward flight at {where}: the bird has several orbits there "
            "and the one found depends on the continuation path")
    if not full_grid:
        note += ("; this grid is not the full study's, so these points were started from other neighbours "
                 "and may lie on another branch than in the full study (docs/flight_stability.md)")
    return note


def _numbers(text: str, option: str, parser: argparse.ArgumentParser, low: float, high: float) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        parser.error(f"{option}: {text}: comma-separated numbers")
    if not values or not all(low <= v <= high for v in values):
        parser.error(f"{option}: {text}: each in [{low:g}, {high:g}]")
    return values


def main(argv: list[str] | None = None) -> int:
    """Run the study, write the CSV and the figure, print one line per point and the run time."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write the study's table and figure in this folder (default: results)")
    parser.add_argument("--quick", action="store_true",
                        help="a 2 x 2 grid (x -0.01, 0 m; S 0, 0.02 m^2); its tailless points may follow "
                             "another orbit branch than the full grid (default: off)")
    parser.add_argument("--wing-root-x", help="comma list of flight.wing_root.x (m), each in [-0.2, 0.2] "
                        f"(default: {','.join(f'{x:g}' for x in WING_ROOT_X_M)})")
    parser.add_argument("--tail-area", help="comma list of tail areas (m^2), each in [0, 0.2]; 0 = no tail "
                        f"(default: {','.join(f'{a:g}' for a in TAIL_AREAS_M2)})")
    args = parser.parse_args(argv)
    xs = QUICK_WING_ROOT_X_M if args.quick else WING_ROOT_X_M
    areas = QUICK_TAIL_AREAS_M2 if args.quick else TAIL_AREAS_M2
    if args.wing_root_x:
        xs = _numbers(args.wing_root_x, "--wing-root-x", parser, -0.2, 0.2)
    if args.tail_area:
        areas = _numbers(args.tail_area, "--tail-area", parser, 0.0, 0.2)
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    start = time.perf_counter()
    rows = run(xs, areas, report=lambda row: print(describe(row), flush=True))
    with staged_folder(args.out, ("flight_stability.csv", "flight_stability.png")) as stage:
        atomic_write_text(stage / "flight_stability.csv", csv_text(columns(rows)))
        plot_flight_stability(columns(rows), stage / "flight_stability.png")
    good = [r for r in rows if r["success"]]
    print(f"{len(rows)} points, {len(good)} converged, {sum(bool(r['stable']) for r in good)} stable, "
          f"{sum(bool(r['real_above_one']) for r in good)} with a real multiplier > 1; "
          f"run time {time.perf_counter() - start:.0f} s")
    note = branch_note(rows, (tuple(sorted(xs)), tuple(sorted(areas))) == (WING_ROOT_X_M, TAIL_AREAS_M2))
    if note is not None:
        print(note)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
