"""How converged is the UVLM reference? Richardson extrapolation of the rigid cases over three meshes.

    python -m flapocp.studies.uvlm_convergence [--out results] [--cases NAME,...] [--meshes 6x3,18x9]
    python -m flapocp.studies.uvlm_convergence --refit   # no UVLM runs: today's strip columns

The UVLM references of :mod:`flapocp.studies.uvlm_comparison` are runs at 12 x 6 panels per
half-wing (:data:`~flapocp.studies.uvlm_comparison.REFINED`, 75 steps per cycle on the bird
case) beside a base run at 8 x 4; the two differ by up to a few percent, so the reference itself
carries an error of that size. This study flies every rigid case on more meshes (``--meshes``,
default :data:`EXTRA_MESHES`: 6 x 3 and 18 x 9; the time step follows the chordwise panels,
``V∞ Δt = c / n_c``, and the wake is kept for the same 20 chords), and with the stored base and
refined runs (``results/uvlm_reference.json``) fits each metric as ``f(h) = f_0 + C h^p`` on the
mesh size ``h = 1 / chordwise panels`` through the three finest meshes (:func:`richardson`). The
extrapolated ``f_0`` is the mesh-converged UVLM; where the three values do not converge
monotonically, no order is fitted (the row says so with an empty order) and the finest run is
the best reference there is.

Writes ``uvlm_convergence.csv``: per case and metric, the UVLM on every mesh, the fitted order,
the extrapolated value, the finest run's own error against it, and the finite_span strips' gap
(``fs_*`` of ``uvlm_comparison.csv``) against the refined (stored) run, the finest run and the
extrapolation.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

from flapocp.results import atomic_write_text, csv_text, with_unit
from flapocp.studies.sweep import rows_to_columns
from flapocp.studies.uvlm_comparison import (
    BASE,
    CASES,
    REFINED,
    Resolution,
    _unit,
    case_problem,
    cycles,
)
from flapocp.uvlm import METRICS, evaluate_uvlm

#: Meshes flown beside the stored base (8 x 4) and refined (12 x 6) runs (panels per half-wing).
EXTRA_MESHES: tuple[Resolution, ...] = (Resolution(6, 3), Resolution(18, 9))
#: Orders outside this range are not fitted (the three values are then not in the asymptotic range).
ORDER_RANGE = (0.25, 4.0)


def richardson(values: tuple[float, float, float], sizes: tuple[float, float, float]) -> tuple[float, float]:
    """``(p, f_0)`` of ``f(h) = f_0 + C h^p`` through three ``(h, f)``, coarse to fine.

    ``(f_1 - f_2) / (f_2 - f_3) = (h_1^p - h_2^p) / (h_2^p - h_3^p)`` is solved for ``p`` by
    bisection (the right side grows with ``p`` for ``h_1 > h_2 > h_3``). ``(nan, nan)`` when the
    differences change sign (oscillating convergence) or the order falls outside
    :data:`ORDER_RANGE`.
    """
    (f1, f2, f3), (h1, h2, h3) = values, sizes
    if not h1 > h2 > h3 > 0:
        raise ValueError(f"mesh sizes must decrease: {sizes}")
    if f2 == f3 or (f1 - f2) * (f2 - f3) <= 0:
        return math.nan, math.nan
    ratio = (f1 - f2) / (f2 - f3)

    def excess(p: float) -> float:
        return (h1**p - h2**p) / (h2**p - h3**p) - ratio

    low, high = ORDER_RANGE
    if excess(low) > 0 or excess(high) < 0:
        return math.nan, math.nan
    for _ in range(200):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if excess(middle) < 0 else (low, middle)
    p = 0.5 * (low + high)
    slope = (f2 - f3) / (h2**p - h3**p)
    return p, f3 - slope * h3**p


def _mesh_size(resolution: Resolution) -> float:
    return 1.0 / resolution.chordwise_panels


def _stored(out: Path) -> tuple[dict[str, Any], dict[str, dict[str, str]]]:
    reference = json.loads((out / "uvlm_reference.json").read_text(encoding="utf-8"))
    with (out / "uvlm_comparison.csv").open(newline="") as handle:
        rows = {row["case"]: row for row in csv.DictReader(handle)}
    return {case["name"]: case for case in reference["cases"]}, rows


def _label(resolution: Resolution) -> str:
    return f"uvlm_{resolution.spanwise_panels}x{resolution.chordwise_panels}"


def case_rows(name: str, flown: dict[Resolution, dict[str, float]], stored: dict[str, Any],
              row: dict[str, str]) -> list[dict]:
    """One row per metric of one case (module docstring); ``flown``: this run's extra meshes."""
    for key, resolution in (("settings_base", BASE), ("settings", REFINED)):
        settings = stored[key]
        if (settings["spanwise_panels"], settings["chordwise_panels"]) != (resolution.spanwise_panels,
                                                                           resolution.chordwise_panels):
            raise SystemExit(f"uvlm_reference.json: {name}: {key} is not {resolution}: re-run uvlm_comparison")
    runs = {**flown, BASE: stored["uvlm_base"], REFINED: stored["uvlm"]}
    meshes = sorted(runs, key=_mesh_size, reverse=True)  # coarse to fine
    finest = meshes[-3:]
    out = []
    for metric in METRICS:
        order, extrapolated = richardson(tuple(runs[m][metric] for m in finest),
                                         tuple(_mesh_size(m) for m in finest))
        fitted, best = math.isfinite(extrapolated), runs[meshes[-1]][metric]
        cell = row.get(with_unit(f"fs_{metric}", _unit(metric)))
        strip = float(cell) if cell else math.nan
        out.append({
            "case": name, "metric": metric, "unit": _unit(metric) or "-",
            **{_label(m): runs[m][metric] for m in meshes},
            "fitted_on": " ".join(_label(m)[5:] for m in finest),
            "order": order, "extrapolated": extrapolated,
            "finest_error": best / extrapolated - 1 if fitted else math.nan,
            "fs_gap_refined": strip / runs[REFINED][metric] - 1,
            "fs_gap_finest": strip / best - 1,
            "fs_gap_extrapolated": strip / extrapolated - 1 if fitted else math.nan,
        })
    return out


def _resolution(text: str) -> Resolution:
    spanwise, chordwise = (int(part) for part in text.lower().split("x"))
    return Resolution(spanwise, chordwise)


def flown_before(path: Path) -> dict[str, dict[Resolution, dict[str, float]]]:
    """The extra meshes' UVLM values of an earlier run's CSV: case -> mesh -> metric -> value."""
    if not path.exists():
        return {}
    stored_meshes = {_label(BASE), _label(REFINED)}
    out: dict[str, dict[Resolution, dict[str, float]]] = {}
    with path.open(newline="") as handle:
        for row in csv.DictReader(handle):
            for column, cell in row.items():
                if column.startswith("uvlm_") and column not in stored_meshes and cell not in ("", None):
                    mesh = _resolution(column[5:])
                    out.setdefault(row["case"], {}).setdefault(mesh, {})[row["metric"]] = float(cell)
    return out


def main(argv: list[str] | None = None) -> int:
    """Fly the extra meshes for every wanted case (or re-fit an earlier run's), write the CSV, print a summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--cases", default="", help="comma-separated case names (default: every rigid case)")
    parser.add_argument("--meshes", default=",".join(_label(m)[5:] for m in EXTRA_MESHES),
                        help="comma-separated extra meshes SPANWISExCHORDWISE (default: %(default)s)")
    parser.add_argument("--refit", action="store_true",
                        help="fly nothing: re-fit the CSV's earlier runs against today's uvlm_comparison.csv")
    args = parser.parse_args(argv)
    try:
        extra = [_resolution(text) for text in args.meshes.split(",") if text.strip()]
    except ValueError:
        parser.error(f"--meshes: {args.meshes}: expected e.g. 6x3,18x9")
    wanted = [name.strip() for name in args.cases.split(",") if name.strip()]
    unknown = sorted(set(wanted) - {case.name for case in CASES})
    if unknown:
        parser.error(f"unknown case(s) {', '.join(unknown)} (allowed: {', '.join(c.name for c in CASES)})")
    stored, rows = _stored(args.out)
    path = args.out / "uvlm_convergence.csv"
    # cases of an earlier run are kept (a long study may run in parts)
    flown = flown_before(path)
    start = time.perf_counter()
    for case in CASES:
        if args.refit or (wanted and case.name not in wanted):
            continue
        flown[case.name] = {}
        for mesh in extra:
            run = evaluate_uvlm(case_problem(case), spanwise_panels=mesh.spanwise_panels,
                                chordwise_panels=mesh.chordwise_panels, cycles=cycles(case))
            print(f"{case.name}: {_label(mesh)} {run.wall_time_s:.1f} s", file=sys.stderr)
            flown[case.name][mesh] = run.metrics()
        _write(path, flown, stored, rows)
    out = _write(path, flown, stored, rows)
    for row in out:
        if wanted and row["case"] not in wanted:
            continue
        print(f"{row['case']:<18} {row['metric']:<12} p {row['order']:5.2f}  finest err {row['finest_error']:+.3f}"
              f"  fs gap refined {row['fs_gap_refined']:+.3f} finest {row['fs_gap_finest']:+.3f}"
              f" extrapolated {row['fs_gap_extrapolated']:+.3f}")
    print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0


def _write(path: Path, flown: dict[str, dict[Resolution, dict[str, float]]], stored: dict[str, Any],
           rows: dict[str, dict[str, str]]) -> list[dict]:
    """Every flown case's rows, in the order of CASES, written atomically; the rows."""
    out = []
    for case in CASES:
        if case.name in flown:
            out += case_rows(case.name, flown[case.name], stored[case.name], rows[case.name])
    atomic_write_text(path, csv_text(rows_to_columns(out)))
    return out


if __name__ == "__main__":
    sys.exit(main())
