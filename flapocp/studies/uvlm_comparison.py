"""flapocp's strip models against PteraSoftware's UVLM on rigid flapping wings (docs/uvlm.md).

    python -m flapocp.studies.uvlm_comparison [--out results] [--cases NAME,...]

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
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from flapocp.api import evaluate
from flapocp.plots import plt, save_figure
from flapocp.results import atomic_write_text, csv_text, with_unit
from flapocp.spec import METRIC_UNITS, Problem, ProblemError, load_problem
from flapocp.uvlm import INVISCID_STRIP_OVERRIDES, METRICS, UvlmResult, evaluate_uvlm, uvlm_gap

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


def _uvlm(problem: Problem, resolution: Resolution, case: Case) -> UvlmResult:
    return evaluate_uvlm(problem, spanwise_panels=resolution.spanwise_panels,
                         chordwise_panels=resolution.chordwise_panels, cycles=cycles(case))


def _relative_change(refined: UvlmResult, base: UvlmResult) -> dict[str, float]:
    """``|refined − base| / |refined|`` per metric (NaN when the refined value is 0)."""
    out = {}
    for name, value in refined.metrics().items():
        other = base.metrics()[name]
        out[name] = abs(value - other) / abs(value) if value != 0 else math.nan
    return out


def _strip(case: Case, model: str, uvlm: UvlmResult) -> dict[str, Any]:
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
    base = _uvlm(problem, BASE, case)
    print(f"  uvlm {BASE.spanwise_panels}x{BASE.chordwise_panels}: {base.wall_time_s:.1f} s", file=sys.stderr)
    refined = _uvlm(problem, REFINED, case)
    print(f"  uvlm {REFINED.spanwise_panels}x{REFINED.chordwise_panels}: {refined.wall_time_s:.1f} s",
          file=sys.stderr)
    return {"case": case, "problem": problem, "uvlm": refined, "uvlm_base": base,
            "convergence": _relative_change(refined, base),
            "strip": {model: _strip(case, model, refined) for model in STRIP_MODELS}}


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
    for model in STRIP_MODELS:
        strip = result["strip"][model]
        for name in METRICS:
            row[with_unit(f"{PREFIX[model]}_{name}", _unit(name))] = strip["metrics"][name] if strip else None
        for name in METRICS:
            row[with_unit(f"{PREFIX[model]}_gap_{name}", "")] = strip["gap"][name] if strip else None
    return row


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


def plot(results: list[dict[str, Any]], path: Path) -> None:
    """strip / UVLM per case and metric (1 = agreement), the UVLM's own base/refined ratio beside."""
    names = ("mean_lift", "mean_thrust", "mean_power", "efficiency")
    figure, axes = plt.subplots(len(names), 1, figsize=(12, 11), sharex=True)
    labels = [r["case"].name for r in results]
    width = 0.8 / (len(STRIP_MODELS) + 1)
    for ax, name in zip(axes, names):
        for j, model in enumerate(STRIP_MODELS):
            ratios = [1 + r["strip"][model]["gap"][name] if r["strip"][model] else math.nan for r in results]
            positions = [i + (j - len(STRIP_MODELS) / 2) * width for i in range(len(results))]
            ax.bar(positions, ratios, width, label=model)
        base = [getattr(r["uvlm_base"], name) / getattr(r["uvlm"], name) for r in results]
        ax.plot([i + len(STRIP_MODELS) / 2 * width for i in range(len(results))], base, "kD", markersize=4,
                label=f"UVLM {BASE.spanwise_panels}x{BASE.chordwise_panels} / "
                      f"{REFINED.spanwise_panels}x{REFINED.chordwise_panels}")
        ax.axhline(1.0, color="k", linewidth=0.8)
        ax.axhspan(0.95, 1.05, color="green", alpha=0.1)
        ax.set_ylabel(f"{name}\nstrip / UVLM [-]")
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].set_title("Inviscid strip models vs PteraSoftware UVLM (rigid wing; band: ±5 %)")
    axes[-1].set_xticks(range(len(results)))
    axes[-1].set_xticklabels(labels, rotation=30, ha="right", fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)


def _columns(rows: list[dict[str, Any]]) -> dict[str, list]:
    """Rows (same keys) as CSV columns; a missing value is an empty cell."""
    return {name: ["" if row[name] is None else row[name] for row in rows] for name in rows[0]}


def main(argv: list[str] | None = None) -> int:
    """Run the cases, write the CSV, the figure and the reference JSON, print a summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--cases", default="", help="comma-separated case names (default: all)")
    args = parser.parse_args(argv)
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
    atomic_write_text(args.out / "uvlm_comparison.csv", csv_text(_columns([csv_row(r) for r in results])))
    plot(results, args.out / "uvlm_comparison.png")
    atomic_write_text(args.out / "uvlm_reference.json", json.dumps(reference_document(results), indent=2) + "\n")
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
