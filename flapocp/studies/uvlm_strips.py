"""The strip columns of results/uvlm_comparison.csv's rigid rows, re-evaluated against the stored UVLM.

    python -m flapocp.studies.uvlm_strips [--out results] [--cases NAME,...] [--set KEY=VALUE ...]
    python -m flapocp.studies.uvlm_strips --steady [--uvlm-meshes 12x6,...]

On a rigid wing the UVLM flies the prescribed motion whatever the strip model, so its numbers
(``results/uvlm_reference.json``, written by :mod:`flapocp.studies.uvlm_comparison`) stay valid
when a strip model changes. This re-evaluates the strip models ``quasi_steady``, ``theodorsen``
and ``finite_span`` on every rigid case (seconds, against about 24 minutes of UVLM runs) and
rewrites only their columns (``qs_*``, ``th_*``, ``fs_*``) of those rows; the UVLM columns, the
flexible rows (whose UVLM flies each strip model's own orbit: ``uvlm_comparison --flexible``)
and every other column are kept. The figure is redrawn from the CSV.

``--set KEY=VALUE`` (repeatable, e.g. ``--set aero.shed_wake=finite_span``) evaluates a variant
of ``finite_span`` instead: only that model, with the overrides on top of each case's, against
the same stored UVLM; it prints the gaps as a table and the cases within the finite_span accuracy target
(:data:`TARGET`, at AR >= 6 and k >= 0.1) and writes nothing.

``--steady`` (docs/uvlm.md §7.4) prints, for a rectangular flat wing held at
:data:`STEADY_PITCH` on each of :data:`STEADY_ASPECT_RATIOS`, the lift and induced drag per wing of
``finite_span`` (its "thrust" is minus the induced drag), of Prandtl's lifting line (Glauert's
series, :func:`glauert_lifting_line`), of Weissinger's 3/4-chord lifting line (the same series
with the induced angle read half a chord behind the line), of PteraSoftware's steady ring
vortex lattice (no vortex cores, near-field forces; the same panels as the UVLM, on
:data:`STEADY_MESHES`) and, with ``--uvlm-meshes``, of the UVLM as the study flies it (a steady
:class:`~flapocp.studies.uvlm_comparison.Case`, 20 chords of wake); writes nothing.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

import flapocp
from flapocp.results import with_unit
from flapocp.spec import Problem, ProblemError
from flapocp.studies.uvlm_comparison import (
    CASES,
    PREFIX,
    STRIP_MODELS,
    Case,
    Resolution,
    case_problem,
    fly_uvlm,
    merge_rows,
    missing_stored_files,
    parse_resolution,
    plot,
    read_rows,
    strip_cells,
    strip_result,
    write_rows,
)
from flapocp.uvlm import METRICS


#: The accuracy target for finite_span (docs/uvlm.md §7) against the UVLM (|strip / UVLM - 1|), at AR >= 6, k >= 0.1.
TARGET = {"mean_lift": 0.05, "mean_power": 0.05, "mean_thrust": 0.10, "efficiency": 0.10}


class StoredUvlm:
    """The UVLM's cycle averages of one case as read from the reference file (``uvlm_gap``'s input)."""

    def __init__(self, metrics: dict[str, float]) -> None:
        self._metrics = dict(metrics)

    def metrics(self) -> dict[str, float]:
        """Metric name -> the UVLM's value (as :meth:`flapocp.uvlm.UvlmResult.metrics`)."""
        return dict(self._metrics)


def strip_columns(case_name: str, uvlm: StoredUvlm) -> dict[str, Any]:
    """Every strip model's metrics and gaps of one rigid case, as CSV cells."""
    case = next(c for c in CASES if c.name == case_name)
    return strip_cells({model: strip_result(case, model, uvlm) for model in STRIP_MODELS})


def refresh(out: Path, wanted: list[str]) -> list[dict[str, Any]]:
    """Re-evaluate the strip columns of the wanted rigid cases (all when empty); the rows written."""
    reference = json.loads((out / "uvlm_reference.json").read_text(encoding="utf-8"))
    stored = {case["name"]: StoredUvlm(case["uvlm"]) for case in reference["cases"]}
    path = out / "uvlm_comparison.csv"
    rows = {row["case"]: row for row in read_rows(path)}
    missing = sorted(name for name in stored if name not in rows)
    if missing:
        raise SystemExit(f"{path}: no row for the reference case(s) {', '.join(missing)}: "
                         "run python -m flapocp.studies.uvlm_comparison first")
    new = []
    for name, uvlm in stored.items():
        if wanted and name not in wanted:
            continue
        print(f"{name}", file=sys.stderr)
        new.append({**rows[name], **strip_columns(name, uvlm)})
    header, merged = merge_rows(list(rows.values()), new)
    # merge_rows puts replaced rows last; keep the file's own row order
    order = {name: i for i, name in enumerate(rows)}
    write_rows(path, header, sorted(merged, key=lambda row: order[row["case"]]))
    plot(read_rows(path), out / "uvlm_comparison.png")
    return new


def _in_target_range(definition: dict[str, float]) -> bool:
    """The cases the finite_span accuracy target is set on: AR >= 6, k >= 0.1."""
    return definition["aspect_ratio"] >= 6 and definition["reduced_frequency"] >= 0.1


def variant_problems(out: Path, wanted: list[str], overrides: dict[str, Any]) -> list[tuple[dict[str, Any], Problem]]:
    """Every wanted case of the reference file with its finite_span problem under ``overrides``,
    all loaded (so validated: a bad override raises ProblemError) before any is flown."""
    reference = json.loads((out / "uvlm_reference.json").read_text(encoding="utf-8"))
    return [(case, flapocp.load(case["problem"], {**case["overrides"], "aero.model": "finite_span", **overrides}))
            for case in reference["cases"] if not wanted or case["name"] in wanted]


def variant_gaps(problems: list[tuple[dict[str, Any], Problem]]) -> dict[str, dict[str, float]]:
    """finite_span on every case of :func:`variant_problems`: case -> metric -> gap."""
    gaps = {}
    for case, problem in problems:
        solution = flapocp.evaluate(problem)
        if solution.status != "converged":  # evaluate's name for IPOPT's optimal on the orbit
            raise SystemExit(f"{case['name']}: the periodic orbit did not converge (IPOPT: {solution.status})")
        gaps[case["name"]] = {name: solution.metrics[name] / case["uvlm"][name] - 1 for name in TARGET}
        gaps[case["name"]]["in_range"] = float(_in_target_range(case["definition"]))
    return gaps


def print_variant(gaps: dict[str, dict[str, float]]) -> None:
    """The gaps as a markdown table, then the cases within :data:`TARGET` (of those in its range)."""
    print("| case | " + " | ".join(TARGET) + " |\n|---|" + "---|" * len(TARGET))
    for name, gap in gaps.items():
        print(f"| {name} | " + " | ".join(f"{100 * gap[m]:+.1f} %" for m in TARGET) + " |")
    in_range = [gap for gap in gaps.values() if gap["in_range"]]
    counts = ", ".join(f"{m} {sum(abs(g[m]) <= tol for g in in_range)}" for m, tol in TARGET.items())
    print(f"within target (of {len(in_range)} cases at AR >= 6, k >= 0.1): {counts}")


def _overrides(pairs: list[str], parser: argparse.ArgumentParser) -> dict[str, Any]:
    """``KEY=VALUE`` pairs, values read as YAML scalars would be (numbers stay numbers)."""
    result: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep:
            parser.error(f"--set {pair}: expected KEY=VALUE")
        try:
            result[key.strip()] = json.loads(value)
        except json.JSONDecodeError:
            result[key.strip()] = value.strip()
    return result


def _signed(value: Any) -> str:
    """A gap as +0.123, or - for an empty cell."""
    return "-" if value in (None, "") else f"{float(value):+.3f}"


#: --steady: the wings (AR) and the pitch (rad) of the steady comparison, docs/uvlm.md §7.4.
STEADY_ASPECT_RATIOS = (6.0, 2 * 0.5 / 0.12, 12.0)
STEADY_PITCH = 0.1
#: --steady: meshes of the steady ring lattice (panels per half-wing, as the UVLM's).
STEADY_MESHES = ((12, 6), (18, 9), (48, 24), (96, 6))
#: Glauert terms of the lifting-line references (Prandtl: 16 and 80 agree to 1e-5 at AR 6;
#: Weissinger: 16 and 32 to 1e-8) and the quadrature points of Weissinger's induced angle (20000
#: and 80000: the same lift to 2e-10 at AR 6 and 12).
GLAUERT_TERMS, WEISSINGER_POINTS = 16, 20000


def _weissinger_angle(aspect_ratio: float, numbers: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Induced angle (b = U = 1) at ``y0 = cos(angles)``, half a chord (``x0 = 1 / AR`` semi-spans)
    behind the line, per unit ``A_m`` of ``Gamma = 4 sin(m t)``: the trailing sheet from the line
    (kernel ``(1 + x0 / sqrt(x0^2 + s^2)) / s``, ``s = y0 - y``: twice Prandtl's ``m U_{m-1}`` less a
    regular part) and the bound vortex's 3-D downwash less its 2-D part (which the section's
    3/4-chord point already carries), (len(angles), len(numbers))."""
    x0 = 1.0 / aspect_ratio
    t = (np.arange(WEISSINGER_POINTS) + 0.5) * np.pi / WEISSINGER_POINTS
    dt = np.pi / WEISSINGER_POINTS
    y0, y = np.cos(angles)[:, None], np.cos(t)[None, :]
    s = y0 - y
    # R(s) ~ s / (2 x0^2) at s -> 0: 0 where a quadrature point meets a collocation point
    regular = np.divide(1 - x0 / np.sqrt(x0**2 + s**2), s, out=np.zeros_like(s), where=np.abs(s) > 1e-12)
    span = ((1 - y0) / np.sqrt(x0**2 + (1 - y0) ** 2) + (1 + y0) / np.sqrt(x0**2 + (1 + y0) ** 2)) / x0
    out = np.empty((angles.size, numbers.size))
    for j, m in enumerate(numbers):
        prandtl = m * np.sin(m * angles) / np.sin(angles)
        # int (dGamma/dy) R dy = -int (dGamma/dt) R dt
        trailing = 2 * prandtl + (regular @ (4 * m * np.cos(m * t))) * dt / (4 * np.pi)
        gamma0 = 4 * np.sin(m * angles)
        kernel = x0 / (x0**2 + s**2) ** 1.5 * np.sin(t)[None, :]
        bound = (np.sum((4 * np.sin(m * t)[None, :] - gamma0[:, None]) * kernel, axis=1) * dt
                 - gamma0 * (2 / x0 - span[:, 0])) / (4 * np.pi)
        out[:, j] = trailing + bound
    return out


def glauert_lifting_line(aspect_ratio: float, angle: float, weissinger: bool = False,
                         terms: int = GLAUERT_TERMS, flapping: bool = False) -> tuple[float, float]:
    """``(C_L, C_Di)`` of a rectangular wing at ``angle`` (rad), section slope 2 pi: Glauert's series
    ``Gamma = 4 b U sum A_n sin(n t)`` (odd n) collocated at ``terms`` half-span angles,
    ``sum_n A_n (2 AR / pi) sin(n t) + alpha_i = angle``, with Prandtl's induced angle on the line or
    (``weissinger``) Weissinger's half a chord behind it; ``C_L = pi AR A_1`` and the Trefftz-plane
    drag ``C_Di = pi AR sum_n n A_n^2`` (Kutta-Joukowski at the line). ``flapping``: the angle grows
    with the span, ``angle |y| / b`` (a flapping pair's quasi-steady incidence ``phi_dot |y| / U``)."""
    n = np.arange(1, 2 * terms, 2)
    t = (np.arange(1, terms + 1) - 0.5) * np.pi / (2 * terms)
    induced = _weissinger_angle(aspect_ratio, n, t) if weissinger else n[None, :] * np.sin(np.outer(t, n)) / np.sin(t)[:, None]
    incidence = angle * (np.cos(t) if flapping else np.ones(terms))
    coefficients = np.linalg.solve((2 * aspect_ratio / np.pi) * np.sin(np.outer(t, n)) + induced, incidence)
    return float(np.pi * aspect_ratio * coefficients[0]), float(np.pi * aspect_ratio * n @ coefficients**2)


def steady_case(aspect_ratio: float):
    """The steady wing as a study case (no flapping, no pitching; k only sets the averaged period)."""
    return Case("steady", aspect_ratio, 0.251, 0.0, STEADY_PITCH, 0.0)


def steady_lattice(aspect_ratio: float, spanwise: int, chordwise: int) -> tuple[float, float]:
    """``(lift, induced drag)`` per wing (N) of PteraSoftware's steady ring-vortex lattice (no cores)
    on the UVLM's airplane (:func:`flapocp.uvlm.geometry.build_airplane`)."""
    from flapocp.uvlm.errors import require_pterasoftware
    from flapocp.uvlm.geometry import build_airplane, operating_point, wing_geometry
    from flapocp.uvlm.kinematics import ptera_motions, root_kinematics
    ps = require_pterasoftware()
    problem = case_problem(steady_case(aspect_ratio))
    flap, pitch = ptera_motions(root_kinematics(problem))
    airplane = build_airplane(wing_geometry(problem), flap, pitch, spanwise_panels=spanwise, chordwise_panels=chordwise)
    flight = operating_point(problem.value("aero.air_density"), problem.value("aero.airspeed"))
    steady = ps.problems.SteadyProblem(airplanes=[airplane], operating_point=flight)
    ps.steady_ring_vortex_lattice_method.SteadyRingVortexLatticeMethodSolver(steady).run(calculate_streamlines=False)
    force = np.sum([p.forces_GP1 for wing in airplane.wings for p in np.ravel(wing.panels)], axis=0)
    return float(force[2] / 2), float(force[0] / 2)  # Ptera's x is aft, z up


def steady_rows(uvlm_meshes: list[Resolution]) -> list[dict[str, Any]]:
    """One row per wing and model: lift and induced drag per wing (N), and the drag factor
    ``C_Di pi AR / C_L^2`` (1 for the elliptic wing)."""
    rows = []
    for aspect_ratio in STEADY_ASPECT_RATIOS:
        case = steady_case(aspect_ratio)
        problem = case_problem(case)
        force = 0.5 * problem.value("aero.air_density") * problem.value("aero.airspeed") ** 2 * \
            problem.wing.semi_span * problem.wing.chord
        loads: dict[str, tuple[float, float]] = {}
        metrics = flapocp.evaluate(case_problem(case, "finite_span")).metrics
        loads["finite_span"] = metrics["mean_lift"], -metrics["mean_thrust"]
        for name, weissinger in (("Prandtl", False), ("Weissinger", True)):
            # the strips' 2 pi sin(alpha), the lattice's normal wash U sin(theta): both linear in sin(theta)
            lift, drag = glauert_lifting_line(aspect_ratio, math.sin(STEADY_PITCH), weissinger)
            loads[name] = lift * force, drag * force
        for spanwise, chordwise in STEADY_MESHES:
            loads[f"lattice {spanwise}x{chordwise}"] = steady_lattice(aspect_ratio, spanwise, chordwise)
        for mesh in uvlm_meshes:
            run = fly_uvlm(case, mesh, problem)
            loads[f"UVLM {mesh.spanwise_panels}x{mesh.chordwise_panels}"] = run.mean_lift, -run.mean_thrust
        for name, (lift, drag) in loads.items():
            rows.append({"AR": aspect_ratio, "model": name, "lift": lift, "drag": drag,
                         "factor": (drag / force) * math.pi * aspect_ratio / (lift / force) ** 2})
    return rows


def print_steady(rows: list[dict[str, Any]]) -> None:
    """The steady rows as a markdown table, with each model's gap against finite_span."""
    print(f"steady, pitch {STEADY_PITCH} rad; per wing; gaps finite_span / model - 1\n")
    print("| AR | model | lift (N) | induced drag (N) | C_Di pi AR / C_L^2 | finite_span lift gap | drag gap |")
    print("|---|---|---|---|---|---|---|")
    for row in rows:
        strip = next(r for r in rows if r["AR"] == row["AR"] and r["model"] == "finite_span")
        print(f"| {row['AR']:.2f} | {row['model']} | {row['lift']:.4f} | {row['drag']:.5f} | {row['factor']:.4f} | "
              f"{100 * (strip['lift'] / row['lift'] - 1):+.1f} % | {100 * (strip['drag'] / row['drag'] - 1):+.1f} % |")
    print("\nquasi-steady flapping loading (angle 0.1 |y| / b): Weissinger / Prandtl - 1, lift and induced drag\n")
    print("| AR | lift | induced drag |\n|---|---|---|")
    for aspect_ratio in STEADY_ASPECT_RATIOS:
        (lift_p, drag_p), (lift_w, drag_w) = (glauert_lifting_line(aspect_ratio, 0.1, w, flapping=True) for w in (False, True))
        print(f"| {aspect_ratio:.2f} | {100 * (lift_w / lift_p - 1):+.1f} % | {100 * (drag_w / drag_p - 1):+.1f} % |")


def main(argv: list[str] | None = None) -> int:
    """Refresh the strip columns, print each case's gaps."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="the results folder: reads uvlm_reference.json there, writes the study's files (default: results)")
    parser.add_argument("--cases", default="", help="comma-separated case names (default: every rigid case)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a finite_span variant: print its gaps only, write nothing (repeatable; default: none, the study itself)")
    parser.add_argument("--steady", action="store_true",
                        help="the steady wings of docs/uvlm.md §7.4: finite_span against lifting-line and lattice references")
    parser.add_argument("--uvlm-meshes", default="", help="--steady: also fly the UVLM on these meshes, e.g. 12x6 (default: none)")
    args = parser.parse_args(argv)
    if args.steady:
        if args.cases or args.set:
            parser.error("--steady flies its own steady wings: it takes neither --cases nor --set")
        print_steady(steady_rows(_meshes(args.uvlm_meshes, parser)))
        return 0
    wanted = [name.strip() for name in args.cases.split(",") if name.strip()]
    unknown = sorted(set(wanted) - {case.name for case in CASES})
    if unknown:
        parser.error(f"unknown case(s) {', '.join(unknown)} (allowed: {', '.join(c.name for c in CASES)})")
    if (reason := missing_stored_files(args.out)) is not None:
        parser.error(reason)
    start = time.perf_counter()
    if args.set:
        try:
            problems = variant_problems(args.out, wanted, _overrides(args.set, parser))
        except ProblemError as error:
            parser.error(f"--set: {error}")
        print_variant(variant_gaps(problems))
        print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
        return 0
    for row in refresh(args.out, wanted):
        gaps = "  ".join(f"{PREFIX[m]} " + " ".join(_signed(row[with_unit(f"{PREFIX[m]}_gap_{n}", "")]) for n in METRICS)
                         for m in STRIP_MODELS)
        print(f"{row['case']:<18} gaps (lift thrust net power eta) {gaps}")
    print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0


def _meshes(text: str, parser: argparse.ArgumentParser) -> list[Resolution]:
    """``--uvlm-meshes``, e.g. ``12x6,18x9`` (one line and exit 2 else)."""
    try:
        return [parse_resolution(part) for part in text.split(",") if part.strip()]
    except ValueError as error:
        parser.error(f"--uvlm-meshes: {error} (allowed: e.g. 12x6)")


if __name__ == "__main__":
    sys.exit(main())
