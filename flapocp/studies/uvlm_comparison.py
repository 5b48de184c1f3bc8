"""flapocp's strip models against PteraSoftware's UVLM on rigid flapping wings (docs/uvlm.md).

    python -m flapocp.studies.uvlm_comparison [--out results] [--cases NAME,...]
    python -m flapocp.studies.uvlm_comparison --flexible [--out results]

Every case of :data:`CASES` is ``bird_scale_rigid`` (c = 0.12 m, V∞ = 6 m/s, pitch axis at the
quarter chord) at another aspect ratio (the semi-span), reduced frequency (the frequency) and
amplitudes. For each case:

* the UVLM at :data:`BASE` and at :data:`REFINED` resolution (1.5 times the panels in span and
  chord, and with them the time steps): the refined run is the reference, and the relative
  change between the two is the convergence check;
* the strip models ``quasi_steady``, ``theodorsen`` and ``finite_span`` through
  ``flapocp.api.evaluate``, inviscid (:data:`flapocp.uvlm.INVISCID_STRIP_OVERRIDES`), with their
  gap ``strip / UVLM − 1``. A model the spec does not accept (yet) leaves its columns empty; the
  study can be re-run to fill them.

Writes ``uvlm_comparison.csv`` (units in the header), ``uvlm_comparison.png`` and
``uvlm_reference.json`` (the UVLM numbers per case with the case's definition: the references
that tests compare ``finite_span`` with). Progress goes to stderr.

``--flexible`` runs the flexible cases of :data:`FLEXIBLE_CASES` instead (docs/uvlm.md §9) and
replaces only their rows of an existing ``uvlm_comparison.csv`` (the rigid rows are kept as they
are), then redraws the figure from the CSV. Each strip model is evaluated inviscid with the
wing's mass kept, and the UVLM replays *that model's* orbit (its bending and twist), so every gap
compares loads on the same motion: ``uvlm_*`` columns are the UVLM on the finite_span orbit,
``qs_uvlm_*`` and ``th_uvlm_*`` on the quasi_steady and theodorsen orbits.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from flapocp.api import evaluate, solve
from flapocp.plots import plt, save_figure
from flapocp.results import with_unit
from flapocp.files import atomic_write_text, staged_folder
from flapocp.spec import METRIC_UNITS, Problem, ProblemError, load_problem, override_problem
from flapocp.studies import unwritable_out
from flapocp.studies.uvlm_check import uvlm_replay
from flapocp.uvlm import INVISCID_STRIP_OVERRIDES, METRICS, UvlmResult, evaluate_uvlm, uvlm_gap
from flapocp.uvlm.compare import INVISCID_FLEXIBLE_OVERRIDES

#: The named problem every case starts from (its chord, airspeed, density and pitch axis are kept).
BASE_PROBLEM = "bird_scale_rigid"
#: Strip models compared with the UVLM, in column order.
STRIP_MODELS: tuple[str, ...] = ("quasi_steady", "theodorsen", "finite_span")
#: Short column prefixes of the strip models.
PREFIX = {"quasi_steady": "qs", "theodorsen": "th", "finite_span": "fs"}
#: Fewest periods flown from rest; the last is averaged (on bird_scale_rigid the averages of the
#: last two of 3 differ by 0.3 % or less).
MIN_CYCLES = 3
#: Wake (in chords) behind the start of the averaged period: a fast motion (period short in
#: chords, π/k) flies more periods, so the starting vortex is as far behind at every k.
START_CHORDS = 25.0


@dataclass(frozen=True)
class Resolution:
    """UVLM panels per half-wing (time steps follow the chordwise panels, run.default_steps_per_cycle)."""

    spanwise_panels: int
    chordwise_panels: int


def parse_resolution(text: str) -> Resolution:
    """``"SPANWISExCHORDWISE"`` (e.g. ``12x6``) as a :class:`Resolution`; ValueError unless both are
    positive integers."""
    spanwise, sep, chordwise = text.strip().lower().partition("x")
    if not (sep and spanwise.isdigit() and chordwise.isdigit() and int(spanwise) > 0 and int(chordwise) > 0):
        raise ValueError(f"{text!r} is not SPANWISExCHORDWISE panels")
    return Resolution(int(spanwise), int(chordwise))


#: The base and the refined UVLM resolution.
BASE = Resolution(8, 4)
REFINED = Resolution(12, 6)


@dataclass(frozen=True)
class Case:
    """One wing and motion: ``bird_scale_rigid`` with these numbers (SI, rad).

    ``aspect_ratio`` is the full span over the chord, 2b/c (it sets the semi-span b), and
    ``reduced_frequency`` k = ω c / (2 V∞) sets the frequency f = k V∞ / (π c).
    """

    name: str
    aspect_ratio: float
    reduced_frequency: float
    flap_amplitude: float
    pitch_mean: float
    pitch_amplitude: float = 0.0
    phase: float = math.pi / 2

    def overrides(self, chord: float, airspeed: float) -> dict[str, float]:
        """The dotted-key overrides of :data:`BASE_PROBLEM` that make this case."""
        return {
            "wing.semi_span": self.aspect_ratio * chord / 2,
            "kinematics.frequency": self.reduced_frequency * airspeed / (math.pi * chord),
            "kinematics.flap_amplitude": self.flap_amplitude,
            "kinematics.pitch_mean": self.pitch_mean,
            "kinematics.pitch_amplitude": self.pitch_amplitude,
            "kinematics.phase": self.phase,
        }


_BIRD_AR = 2 * 0.5 / 0.12
_BIRD_K = math.pi * 4.0 * 0.12 / 6.0
#: The cases, in one place: k 0.1-0.6, φ_A 0.1-0.6 rad, with and without pitching, AR 4-12.
#: Each has a clear net thrust (a thrust that nearly cancels the induced drag of the mean lift
#: makes relative gaps meaningless).
CASES: tuple[Case, ...] = (
    Case("bird_scale_rigid", _BIRD_AR, _BIRD_K, 0.6, 0.3, 0.1),
    Case("k0.1_flap", _BIRD_AR, 0.1, 0.5, 0.1),
    Case("k0.2_flap", _BIRD_AR, 0.2, 0.3, 0.1),
    Case("k0.4_flap", _BIRD_AR, 0.4, 0.2, 0.1),
    Case("k0.6_flap", _BIRD_AR, 0.6, 0.1, 0.1),
    Case("k0.3_pitch", _BIRD_AR, 0.3, 0.3, 0.1, 0.1),
    Case("AR4_pitch", 4.0, 0.3, 0.5, 0.05, 0.1),
    Case("AR6_flap", 6.0, 0.3, 0.25, 0.1),
    Case("AR12_flap", 12.0, 0.2, 0.3, 0.1),
    Case("AR12_pitch", 12.0, 0.4, 0.15, 0.05, 0.1),
    Case("AR6_k0.6_pitch", 6.0, 0.6, 0.15, 0.1, 0.05),
    # feathering: pitch lags the flap by 90°, nose down on the downstroke
    Case("AR6_k0.1_feather", 6.0, 0.1, 0.6, 0.05, 0.1, -math.pi / 2),
)


def case_problem(case: Case, model: str = "quasi_steady") -> Problem:
    """The case as a validated problem, inviscid strip settings, ``aero.model`` = ``model``."""
    base = load_problem(BASE_PROBLEM)
    overrides = {**case.overrides(base.wing.chord, base.value("aero.airspeed")), **INVISCID_STRIP_OVERRIDES,
                 "aero.model": model}
    return load_problem(BASE_PROBLEM, overrides)


def cycles(case: Case) -> int:
    """Periods to fly: :data:`MIN_CYCLES`, or more so that the averaged period starts
    :data:`START_CHORDS` chords of wake after the start (a period is π/k chords long)."""
    return max(MIN_CYCLES, 1 + math.ceil(START_CHORDS * case.reduced_frequency / math.pi))


def fly_uvlm(case: Case, resolution: Resolution, problem: Problem | None = None) -> UvlmResult:
    """The UVLM run of ``case`` (its :func:`case_problem` unless ``problem`` is given) on ``resolution``,
    over its :func:`cycles`."""
    return evaluate_uvlm(case_problem(case) if problem is None else problem, spanwise_panels=resolution.spanwise_panels,
                         chordwise_panels=resolution.chordwise_panels, cycles=cycles(case))


def _relative_change(refined: UvlmResult, base: UvlmResult) -> dict[str, float]:
    """``|refined − base| / |refined|`` per metric (NaN when the refined value is 0)."""
    out = {}
    for name, value in refined.metrics().items():
        other = base.metrics()[name]
        out[name] = abs(value - other) / abs(value) if value != 0 else math.nan
    return out


def strip_result(case: Case, model: str, uvlm: UvlmResult) -> dict[str, Any]:
    """A strip model's metrics and gaps for ``case``; empty when the spec refuses the model."""
    try:
        problem = case_problem(case, model)
    except ProblemError as error:
        print(f"  {model}: not accepted: {error}", file=sys.stderr)
        return {}
    start = time.perf_counter()
    solution = evaluate(problem)
    metrics = {name: solution.metrics[name] for name in METRICS}
    print(f"  {model}: {solution.status} in {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return {"status": solution.status, "metrics": metrics, "gap": uvlm_gap(metrics, uvlm)}


def run_case(case: Case) -> dict[str, Any]:
    """Every number of one case (UVLM at both resolutions, the strip models)."""
    problem = case_problem(case)
    base = fly_uvlm(case, BASE, problem)
    print(f"  uvlm {BASE.spanwise_panels}x{BASE.chordwise_panels}: {base.wall_time_s:.1f} s", file=sys.stderr)
    refined = fly_uvlm(case, REFINED, problem)
    print(f"  uvlm {REFINED.spanwise_panels}x{REFINED.chordwise_panels}: {refined.wall_time_s:.1f} s",
          file=sys.stderr)
    return {"case": case, "problem": problem, "uvlm": refined, "uvlm_base": base,
            "convergence": _relative_change(refined, base),
            "strip": {model: strip_result(case, model, refined) for model in STRIP_MODELS}}


def _unit(name: str) -> str:
    """The unit of a compared metric (efficiency is dimensionless)."""
    return METRIC_UNITS[name]


def csv_row(result: dict[str, Any]) -> dict[str, Any]:
    """One CSV row (header names carry their units)."""
    case, uvlm, base = result["case"], result["uvlm"], result["uvlm_base"]
    row: dict[str, Any] = {
        "case": case.name,
        with_unit("aspect_ratio", ""): case.aspect_ratio,
        with_unit("reduced_frequency", ""): case.reduced_frequency,
        with_unit("flap_amplitude", "rad"): case.flap_amplitude,
        with_unit("pitch_mean", "rad"): case.pitch_mean,
        with_unit("pitch_amplitude", "rad"): case.pitch_amplitude,
        with_unit("phase", "rad"): case.phase,
        with_unit("semi_span", "m"): uvlm.case["semi_span"],
        with_unit("frequency", "Hz"): uvlm.case["frequency"],
        with_unit("strouhal", ""): uvlm.case["frequency"] * case.flap_amplitude * uvlm.case["semi_span"]
        / uvlm.case["airspeed"],
    }
    for name in METRICS:
        row[with_unit(f"uvlm_{name}", _unit(name))] = getattr(uvlm, name)
    for name in METRICS:
        row[with_unit(f"uvlm_base_{name}", _unit(name))] = getattr(base, name)
    for name in METRICS:
        row[with_unit(f"uvlm_convergence_{name}", "")] = result["convergence"][name]
    row[with_unit("uvlm_last_cycle_change_max", "")] = max(uvlm.last_cycle_change.values())
    row[with_unit("uvlm_mean_power_check", "W")] = uvlm.mean_power_check
    row[with_unit("uvlm_steps_per_cycle", "")] = uvlm.settings["steps_per_cycle"]
    row[with_unit("uvlm_base_time", "s")] = base.wall_time_s
    row[with_unit("uvlm_time", "s")] = uvlm.wall_time_s
    return {**row, **strip_cells(result["strip"])}


def strip_cells(strips: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The strip models' metric and gap cells of one row (empty cells for a model the spec refused)."""
    cells: dict[str, Any] = {}
    for model in STRIP_MODELS:
        strip = strips[model]
        for name in METRICS:
            cells[with_unit(f"{PREFIX[model]}_{name}", _unit(name))] = strip["metrics"][name] if strip else None
        for name in METRICS:
            cells[with_unit(f"{PREFIX[model]}_gap_{name}", "")] = strip["gap"][name] if strip else None
    return cells


def reference_document(results: list[dict[str, Any]]) -> dict[str, Any]:
    """The UVLM references per case, with each case's definition and how to rebuild its problem."""
    cases = []
    for result in results:
        case, uvlm = result["case"], result["uvlm"]
        base = load_problem(BASE_PROBLEM)
        cases.append({
            "name": case.name, "definition": asdict(case),
            "problem": BASE_PROBLEM,
            "overrides": {**case.overrides(base.wing.chord, base.value("aero.airspeed")), **INVISCID_STRIP_OVERRIDES},
            "uvlm": uvlm.metrics(), "uvlm_base": result["uvlm_base"].metrics(),
            "convergence": result["convergence"], "last_cycle_change": uvlm.last_cycle_change,
            "mean_power_check": uvlm.mean_power_check, "case": uvlm.case, "settings": uvlm.settings,
            "settings_base": result["uvlm_base"].settings,
        })
    return {
        "description": ("PteraSoftware UVLM (prescribed wake) cycle averages per wing over the last "
                        "period flown (settings.cycles), at the refined resolution; 'convergence' is "
                        "|refined - base| / |refined|. Compare a strip model evaluated on 'problem' with "
                        "'overrides' (inviscid) and its aero.model."),
        "generated_by": "python -m flapocp.studies.uvlm_comparison",
        "units": {name: _unit(name) or "-" for name in METRICS},
        "cases": cases,
    }


#: What the studies that re-read the stored UVLM runs need in their ``--out`` folder.
STORED_FILES = ("uvlm_reference.json", "uvlm_comparison.csv")


def missing_stored_files(out: Path) -> str | None:
    """The one-line reason why ``out`` cannot serve the stored UVLM runs, or None when it can."""
    missing = [name for name in STORED_FILES if not (out / name).is_file()]
    if not missing:
        return None
    return (f"--out {out}: no {' or '.join(missing)} there (the stored UVLM runs; "
            "written by python -m flapocp.studies.uvlm_comparison)")


def _number(row: dict[str, str], name: str) -> float:
    """A CSV cell as a float (NaN when empty or missing)."""
    cell = row.get(name, "")
    return float(cell) if cell not in ("", None) else math.nan


def plot(rows: list[dict[str, str]], path: Path) -> None:
    """strip / UVLM per case and metric (1 = agreement), the UVLM's own base/refined ratio beside,
    drawn from the CSV's rows (rigid and flexible)."""
    names = ("mean_lift", "mean_thrust", "mean_power", "efficiency")
    figure, axes = plt.subplots(len(names), 1, figsize=(13, 11), sharex=True)
    labels = [row["case"] for row in rows]
    width = 0.8 / (len(STRIP_MODELS) + 1)
    for ax, name in zip(axes, names):
        unit = _unit(name)
        for j, model in enumerate(STRIP_MODELS):
            ratios = [1 + _number(row, with_unit(f"{PREFIX[model]}_gap_{name}", "")) for row in rows]
            positions = [i + (j - len(STRIP_MODELS) / 2) * width for i in range(len(rows))]
            ax.bar(positions, ratios, width, label=model)
        base = [_number(row, with_unit(f"uvlm_base_{name}", unit)) / _number(row, with_unit(f"uvlm_{name}", unit))
                for row in rows]
        ax.plot([i + len(STRIP_MODELS) / 2 * width for i in range(len(rows))], base, "kD", markersize=4,
                label=f"UVLM {BASE.spanwise_panels}x{BASE.chordwise_panels} / "
                      f"{REFINED.spanwise_panels}x{REFINED.chordwise_panels}")
        ax.axhline(1.0, color="k", linewidth=0.8)
        ax.axhspan(0.95, 1.05, color="green", alpha=0.1)
        ax.set_ylabel(f"{name}\nstrip / UVLM [-]")
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].set_title("Inviscid strip models vs PteraSoftware UVLM (rigid wings; flex_*: flexible wings, each model "
                      "on its own orbit; band: ±5 %)")
    axes[-1].set_xticks(range(len(rows)))
    axes[-1].set_xticklabels(labels, rotation=30, ha="right", fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)


#: The named problem of the flexible cases at fixed Young's modulus (its harmonic motion: f = 4 Hz,
#: φ_A = 0.6 rad, θ = 0.3 + 0.1 sin(ωt + π/2), St 0.2, the seed's Fig. 6 set-up).
FLEXIBLE_BASE = "bird_scale_flexible"
#: The flagship whose optimum (``flapocp.solve``) is the third flexible case.
FLAGSHIP = "bird_scale_flexible_max_efficiency"
#: Flexible cases: name -> Young's modulus (Pa) of bird_scale_flexible, or None for the flagship optimum.
FLEXIBLE_CASES: dict[str, float | None] = {"flex_E0.05GPa": 0.05e9, "flex_E0.2GPa": 0.2e9,
                                           "flex_flagship_optimum": None}


def flexible_problem(name: str, model: str, variables: dict[str, float] | None = None) -> Problem:
    """A flexible case with every variable fixed, inviscid (mass kept), ``aero.model`` = ``model``."""
    youngs = FLEXIBLE_CASES[name]
    if youngs is not None:
        base = load_problem(FLEXIBLE_BASE, {"structure.youngs_modulus": youngs})
    else:
        base, _ = uvlm_replay(load_problem(FLAGSHIP), variables)
    return override_problem(base, {**INVISCID_FLEXIBLE_OVERRIDES, "aero.model": model})


def _flexible_model(name: str, model: str, variables: dict[str, float] | None,
                    resolutions: tuple[Resolution, ...]) -> dict[str, Any]:
    """One strip model's inviscid orbit of a flexible case and the UVLM on it (per resolution)."""
    problem = flexible_problem(name, model, variables)
    strip = evaluate(problem)
    runs = []
    for resolution in resolutions:
        runs.append(evaluate_uvlm(problem, orbit=strip, spanwise_panels=resolution.spanwise_panels,
                                  chordwise_panels=resolution.chordwise_panels, cycles=MIN_CYCLES))
        print(f"  {model} uvlm {resolution.spanwise_panels}x{resolution.chordwise_panels}: "
              f"{runs[-1].settings['cross_sections']} sections, {runs[-1].wall_time_s:.1f} s", file=sys.stderr)
    metrics = {n: strip.metrics[n] for n in METRICS}
    return {"problem": problem, "solution": strip, "uvlm": runs,
            "strip": {"status": strip.status, "metrics": metrics, "gap": uvlm_gap(metrics, runs[0])}}


def run_flexible_case(name: str, variables: dict[str, float] | None = None) -> dict[str, Any]:
    """Every number of one flexible case: each strip model's orbit and the UVLM on it; the
    finite_span orbit also at the base resolution (the convergence check)."""
    per_model = {model: _flexible_model(name, model, variables,
                                        (REFINED, BASE) if model == "finite_span" else (REFINED,))
                 for model in STRIP_MODELS}
    main_run = per_model["finite_span"]
    problem, (refined, base) = main_run["problem"], main_run["uvlm"]
    value = problem.value
    case = Case(name, 2 * problem.wing.semi_span / problem.wing.chord,
                math.pi * value("kinematics.frequency") * problem.wing.chord / value("aero.airspeed"),
                value("kinematics.flap_amplitude"), value("kinematics.pitch_mean"), value("kinematics.pitch_amplitude"),
                value("kinematics.phase"))
    return {"case": case, "problem": problem, "uvlm": refined, "uvlm_base": base,
            "convergence": _relative_change(refined, base),
            "strip": {model: per_model[model]["strip"] for model in STRIP_MODELS}, "per_model": per_model}


def flexible_row(result: dict[str, Any]) -> dict[str, Any]:
    """The CSV row of a flexible case: the rigid columns plus the flexible ones."""
    row = csv_row(result)
    problem, uvlm = result["problem"], result["uvlm"]
    row[with_unit("youngs_modulus", "Pa")] = problem.value("structure.youngs_modulus")
    for model in ("quasi_steady", "theodorsen"):
        other = result["per_model"][model]["uvlm"][0]
        for name in METRICS:
            row[with_unit(f"{PREFIX[model]}_uvlm_{name}", _unit(name))] = getattr(other, name)
    for model in STRIP_MODELS:
        run = result["per_model"][model]
        replay = run["uvlm"][0].replay
        row[with_unit(f"{PREFIX[model]}_peak_tip_deflection", "m")] = run["solution"].metrics["peak_tip_deflection"]
        row[with_unit(f"{PREFIX[model]}_peak_tip_twist", "rad")] = run["solution"].metrics["peak_tip_twist"]
        row[with_unit(f"{PREFIX[model]}_replay_tip_error", "")] = replay["tip_error"]
        row[with_unit(f"{PREFIX[model]}_replay_span_error", "")] = max(replay["span_plunge_error"],
                                                                        replay["span_pitch_error"])
        row[with_unit(f"{PREFIX[model]}_replay_cross_sections", "")] = replay["cross_sections"]
    row[with_unit("uvlm_mean_power_air", "W")] = uvlm.replay["mean_power_air"]
    row[with_unit("uvlm_structural_dissipation", "W")] = uvlm.replay["structural_dissipation"]
    return row


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of an existing CSV (empty when there is none)."""
    if not path.exists():
        return []
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def _format(value: Any) -> Any:
    """A cell as flapocp.results.csv_text writes it."""
    return f"{value:.12g}" if isinstance(value, float) else ("" if value is None else value)


def merge_rows(old: list[dict[str, str]], new: list[dict[str, Any]]) -> tuple[list[str], list[dict[str, Any]]]:
    """``old`` rows without the cases of ``new``, then ``new``; the header is the union (old order first)."""
    names = {row["case"] for row in new}
    header = list(old[0]) if old else []
    for row in new:
        header += [key for key in row if key not in header]
    kept = [row for row in old if row["case"] not in names]
    return header, kept + [{key: _format(value) for key, value in row.items()} for row in new]


def write_rows(path: Path, header: list[str], rows: list[dict[str, Any]]) -> None:
    """The CSV: every row under ``header`` (a missing cell is empty)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=header, restval="", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    atomic_write_text(path, buffer.getvalue())


def main_flexible(out: Path) -> int:
    """The flexible cases: solve the flagship, run every case, merge the rows, redraw the figure."""
    start = time.perf_counter()
    solution = solve(load_problem(FLAGSHIP))
    print(f"{FLAGSHIP}: {solution.status}, efficiency {solution.metrics['efficiency']:.5f}, "
          f"variables {solution.variables}", file=sys.stderr)
    rows = []
    for i, name in enumerate(FLEXIBLE_CASES, start=1):
        print(f"[{i}/{len(FLEXIBLE_CASES)}] {name}", file=sys.stderr)
        result = run_flexible_case(name, solution.variables if FLEXIBLE_CASES[name] is None else None)
        rows.append(flexible_row(result))
        gaps = "  ".join(f"{PREFIX[m]} " + " ".join(f"{result['strip'][m]['gap'][n]:+.3f}" for n in METRICS)
                         for m in STRIP_MODELS)
        print(f"{name:<22} uvlm(fs orbit) L {result['uvlm'].mean_lift:.4f} T {result['uvlm'].mean_thrust:.4f} "
              f"P {result['uvlm'].mean_power:.4f} eta {result['uvlm'].efficiency:.4f}  gaps {gaps}")
    header, merged = merge_rows(read_rows(out / "uvlm_comparison.csv"), rows)
    with staged_folder(out, ("uvlm_comparison.csv", "uvlm_comparison.png")) as stage:
        write_rows(stage / "uvlm_comparison.csv", header, merged)
        plot(read_rows(stage / "uvlm_comparison.csv"), stage / "uvlm_comparison.png")
    print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the cases, write the CSV, the figure and the reference JSON, print a summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="the results folder: uvlm_comparison.csv there is merged with the cases flown (default: results)")
    parser.add_argument("--cases", default="", help="comma-separated case names (default: all)")
    parser.add_argument("--flexible", action="store_true", help="the flexible cases only (their CSV rows replaced)")
    args = parser.parse_args(argv)
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    if args.flexible:
        return main_flexible(args.out)
    wanted = [name.strip() for name in args.cases.split(",") if name.strip()]
    unknown = sorted(set(wanted) - {case.name for case in CASES})
    if unknown:
        parser.error(f"unknown case(s) {', '.join(unknown)} (allowed: {', '.join(c.name for c in CASES)})")
    cases = [case for case in CASES if not wanted or case.name in wanted]
    start = time.perf_counter()
    results = []
    for i, case in enumerate(cases, start=1):
        print(f"[{i}/{len(cases)}] {case.name}: AR {case.aspect_ratio:.2f}, k {case.reduced_frequency:.3f}, "
              f"phi_A {case.flap_amplitude}, theta {case.pitch_mean} + {case.pitch_amplitude}", file=sys.stderr)
        results.append(run_case(case))
    # rows of other cases (the flexible ones) are kept; the three files land together
    merged = merge_rows(read_rows(args.out / "uvlm_comparison.csv"), [csv_row(r) for r in results])
    with staged_folder(args.out, ("uvlm_comparison.csv", "uvlm_comparison.png", "uvlm_reference.json")) as stage:
        write_rows(stage / "uvlm_comparison.csv", *merged)
        plot(read_rows(stage / "uvlm_comparison.csv"), stage / "uvlm_comparison.png")
        atomic_write_text(stage / "uvlm_reference.json", json.dumps(reference_document(results), indent=2) + "\n")
    for r in results:
        gaps = "  ".join(f"{PREFIX[m]} " + " ".join(f"{r['strip'][m]['gap'][n]:+.3f}" for n in METRICS)
                         if r["strip"][m] else f"{PREFIX[m]} -" for m in STRIP_MODELS)
        print(f"{r['case'].name:<16} uvlm L {r['uvlm'].mean_lift:.4f} T {r['uvlm'].mean_thrust:.4f} "
              f"P {r['uvlm'].mean_power:.4f} eta {r['uvlm'].efficiency:.4f} "
              f"(conv {max(r['convergence'].values()):.3f})  gaps {gaps}")
    print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
