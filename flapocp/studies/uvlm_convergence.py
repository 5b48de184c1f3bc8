"""How converged is the UVLM reference? Richardson extrapolation of the rigid cases over three meshes.

    python -m flapocp.studies.uvlm_convergence [--out results] [--cases NAME,...] [--meshes 6x3,18x9]
    python -m flapocp.studies.uvlm_convergence --refit   # no UVLM runs: today's strip columns
    python -m flapocp.studies.uvlm_convergence --cases AR6_flap --meshes 12x6 --core-scale 0.3 [--no-core-growth]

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

``--core-scale`` / ``--no-core-growth`` (docs/uvlm.md §7.6) fly the wanted cases on ``--meshes``
(default 12 x 6) with Ptera's vortex-core radii scaled, or their age growth off
(:func:`flapocp.uvlm.cores.vortex_cores`, a study-only knob), and write ``uvlm_cores.csv``
instead: per case, mesh, core setting and metric, the UVLM, the stored run of that mesh with
Ptera's own cores and the change against it, and finite_span (default and
``aero.shed_deficit: inflow``) with its gap, the largest per-step lift (a blown-up run shows
there), and the command that made the row.
``uvlm_convergence.csv`` is then left alone.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from flapocp.results import csv_text, with_unit

from flapocp.files import atomic_write_text
from flapocp.studies.sweep import rows_to_columns
from flapocp.studies.uvlm_comparison import (
    BASE,
    CASES,
    REFINED,
    Resolution,
    _unit,
    case_problem,
    fly_uvlm,
    missing_stored_files,
    parse_resolution,
)
from flapocp.api import evaluate
from flapocp.spec import ProblemError, override_problem
from flapocp.uvlm import METRICS
from flapocp.uvlm.cores import check_core_scale, vortex_cores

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
                    mesh = parse_resolution(column[5:])
                    out.setdefault(row["case"], {}).setdefault(mesh, {})[row["metric"]] = float(cell)
    return out


def main(argv: list[str] | None = None) -> int:
    """Fly the extra meshes for every wanted case (or re-fit an earlier run's), write the CSV, print a summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="the results folder: reads uvlm_reference.json there, writes uvlm_convergence.csv (default: results)")
    parser.add_argument("--cases", default="", help="comma-separated case names (default: every rigid case)")
    parser.add_argument("--meshes", default=None,
                        help="comma-separated extra meshes SPANWISExCHORDWISE (default: "
                             + ",".join(_label(m)[5:] for m in EXTRA_MESHES) + "; with the core options 12x6)")
    parser.add_argument("--refit", action="store_true",
                        help="fly nothing: re-fit the CSV's earlier runs against today's uvlm_comparison.csv")
    parser.add_argument("--core-scale", default=None,
                        help="factor on Ptera's vortex-core radii (study-only; writes uvlm_cores.csv; default: 1, the radii as they are)")
    parser.add_argument("--no-core-growth", action="store_true",
                        help="wake cores do not grow with age (study-only; writes uvlm_cores.csv)")
    args = parser.parse_args(argv)
    cores = args.core_scale is not None or args.no_core_growth
    core_scale = 1.0
    if args.core_scale is not None:
        try:
            core_scale = check_core_scale(args.core_scale)
        except ProblemError as error:
            parser.error(f"--core-scale: {error}")
    if cores and args.refit:
        parser.error("--refit flies nothing: it takes no --core-scale or --no-core-growth")
    meshes = args.meshes if args.meshes is not None else (
        _label(REFINED)[5:] if cores else ",".join(_label(m)[5:] for m in EXTRA_MESHES))
    try:
        extra = [parse_resolution(text) for text in meshes.split(",") if text.strip()]
    except ValueError:
        extra = []
    if not extra:
        parser.error(f"--meshes: {meshes}: expected e.g. 6x3,18x9 (positive panel counts)")
    wanted = [name.strip() for name in args.cases.split(",") if name.strip()]
    unknown = sorted(set(wanted) - {case.name for case in CASES})
    if unknown:
        parser.error(f"unknown case(s) {', '.join(unknown)} (allowed: {', '.join(c.name for c in CASES)})")
    if (reason := missing_stored_files(args.out)) is not None:
        parser.error(reason)
    stored, rows = _stored(args.out)
    if cores:
        command = " ".join(["python -m flapocp.studies.uvlm_convergence", *(sys.argv[1:] if argv is None else argv)])
        return core_study(args.out, wanted, extra, core_scale, not args.no_core_growth, stored, command)
    path = args.out / "uvlm_convergence.csv"
    # cases of an earlier run are kept (a long study may run in parts)
    flown = flown_before(path)
    start = time.perf_counter()
    for case in CASES:
        if args.refit or (wanted and case.name not in wanted):
            continue
        flown[case.name] = {}
        for mesh in extra:
            run = fly_uvlm(case, mesh)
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

#: The file of the core-sensitivity rows (``--core-scale`` / ``--no-core-growth``).
CORES_FILE = "uvlm_cores.csv"
#: The finite_span variants the core rows compare: name -> overrides of the case problem.
STRIP_VARIANTS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {"default": {}, "inflow": {"aero.shed_deficit": "inflow"}})
#: The columns that identify a core row (a later run of the same key replaces it).
CORE_KEY = ("case", "mesh", "core_scale", "core_growth", "metric")


def _ptera_cores_run(name: str, mesh: Resolution, stored: dict[str, Any], out: Path) -> dict[str, float] | None:
    """The stored run of ``name`` on ``mesh`` with Ptera's own cores, or None when there is none."""
    if mesh == REFINED:
        return stored[name]["uvlm"]
    if mesh == BASE:
        return stored[name]["uvlm_base"]
    return flown_before(out / "uvlm_convergence.csv").get(name, {}).get(mesh)


def strip_variants(case: Any) -> dict[str, dict[str, float]]:
    """finite_span's metrics on ``case`` per :data:`STRIP_VARIANTS`: variant -> metric -> value."""
    out = {}
    for variant, overrides in STRIP_VARIANTS.items():
        problem = case_problem(case, "finite_span")
        if overrides:
            problem = override_problem(problem, overrides)
        solution = evaluate(problem)
        if solution.status != "converged":
            raise SystemExit(f"{case.name}: finite_span ({variant}): the orbit did not converge ({solution.status})")
        out[variant] = {name: solution.metrics[name] for name in METRICS}
    return out


def core_rows(name: str, mesh: Resolution, scale: float, growth: bool, run: dict[str, float],
              reference: dict[str, float] | None, strips: dict[str, dict[str, float]], extra: dict[str, Any]) -> list[dict]:
    """One row per metric of one cored run (module docstring)."""
    out = []
    for metric in METRICS:
        value, ptera = run[metric], (reference or {}).get(metric, math.nan)
        row = {"case": name, "mesh": _label(mesh)[5:], "core_scale": scale, "core_growth": int(growth),
               "metric": metric, "unit": _unit(metric) or "-", "uvlm": value, "uvlm_ptera_cores": ptera,
               "core_change": value / ptera - 1}
        for variant, metrics in strips.items():
            row[f"fs_{variant}"] = metrics[metric]
            row[f"fs_gap_{variant}"] = metrics[metric] / value - 1
        out.append({**row, **extra})
    return out


def _merge_core_rows(path: Path, new: list[dict]) -> list[dict]:
    """``path``'s earlier rows with ``new`` replacing those of the same :data:`CORE_KEY`, ordered."""
    def key(row: dict) -> tuple[str, ...]:
        return tuple(str(row[name]) if name != "core_scale" else f"{float(row[name]):g}" for name in CORE_KEY)

    merged: dict[tuple[str, ...], dict] = {}
    if path.exists():
        with path.open(newline="") as handle:
            merged = {key(row): row for row in csv.DictReader(handle)}
    merged.update({key(row): row for row in new})
    order = {case.name: index for index, case in enumerate(CASES)}
    return sorted(merged.values(), key=lambda r: (order[r["case"]], _mesh_size(parse_resolution(r["mesh"])) * -1,
                                                  -int(r["core_growth"]), -float(r["core_scale"]),
                                                  METRICS.index(r["metric"])))


def core_study(out: Path, wanted: list[str], meshes: list[Resolution], scale: float, growth: bool,
               stored: dict[str, Any], command: str) -> int:
    """Fly the wanted cases on ``meshes`` with scaled cores, merge the rows into :data:`CORES_FILE`."""
    path = out / CORES_FILE
    start = time.perf_counter()
    for case in CASES:
        if wanted and case.name not in wanted:
            continue
        strips = strip_variants(case)
        for mesh in meshes:
            with vortex_cores(scale, growth):
                run = fly_uvlm(case, mesh)
            print(f"{case.name}: {_label(mesh)} cores x{scale:g}{'' if growth else ' no growth'} "
                  f"{run.wall_time_s:.1f} s", file=sys.stderr)
            extra = {"last_cycle_change_max": max(run.last_cycle_change.values()),
                     "uvlm_peak_abs_lift": float(abs(run.lift).max()),
                     "uvlm_time_s": run.wall_time_s, "command": command}
            rows = core_rows(case.name, mesh, scale, growth, run.metrics(),
                             _ptera_cores_run(case.name, mesh, stored, out), strips, extra)
            atomic_write_text(path, csv_text(rows_to_columns(_merge_core_rows(path, rows))))
            for row in rows:
                print(f"{row['case']:<18} {row['mesh']:>5} x{scale:<4g} {'grow' if growth else 'fixed'} "
                      f"{row['metric']:<12} {row['uvlm']:.6g}  vs Ptera's cores {row['core_change']:+.4f}"
                      f"  fs gap default {row['fs_gap_default']:+.3f} inflow {row['fs_gap_inflow']:+.3f}")
    print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
