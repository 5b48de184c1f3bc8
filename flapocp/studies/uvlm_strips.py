"""The strip columns of results/uvlm_comparison.csv's rigid rows, re-evaluated against the stored UVLM.

    python -m flapocp.studies.uvlm_strips [--out results] [--cases NAME,...] [--set KEY=VALUE ...]

On a rigid wing the UVLM flies the prescribed motion whatever the strip model, so its numbers
(``results/uvlm_reference.json``, written by :mod:`flapocp.studies.uvlm_comparison`) stay valid
when a strip model changes. This re-evaluates the strip models ``quasi_steady``, ``theodorsen``
and ``finite_span`` on every rigid case (seconds, against about 24 minutes of UVLM runs) and
rewrites only their columns (``qs_*``, ``th_*``, ``fs_*``) of those rows; the UVLM columns, the
flexible rows (whose UVLM flies each strip model's own orbit: ``uvlm_comparison --flexible``)
and every other column are kept. The figure is redrawn from the CSV.

``--set KEY=VALUE`` (repeatable, e.g. ``--set aero.shed_wake=finite_span``) evaluates a variant
of ``finite_span`` instead: only that model, with the overrides on top of each case's, against
the same stored UVLM; it prints the gaps as a table and the cases within DESIGN.md's target
(:data:`TARGET`, at AR >= 6 and k >= 0.1) and writes nothing.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import flapocp
from flapocp.results import with_unit
from flapocp.studies.uvlm_comparison import (
    CASES,
    PREFIX,
    STRIP_MODELS,
    merge_rows,
    plot,
    read_rows,
    strip_cells,
    strip_result,
    write_rows,
)
from flapocp.uvlm import METRICS


#: DESIGN.md's target for finite_span against the UVLM (|strip / UVLM - 1|), at AR >= 6, k >= 0.1.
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
    """The cases DESIGN.md's target is set on: AR >= 6, k >= 0.1."""
    return definition["aspect_ratio"] >= 6 and definition["reduced_frequency"] >= 0.1


def variant_gaps(out: Path, wanted: list[str], overrides: dict[str, Any]) -> dict[str, dict[str, float]]:
    """finite_span with ``overrides`` on every wanted case of the reference file: case -> metric -> gap."""
    reference = json.loads((out / "uvlm_reference.json").read_text(encoding="utf-8"))
    gaps = {}
    for case in reference["cases"]:
        if wanted and case["name"] not in wanted:
            continue
        problem = flapocp.load(case["problem"], {**case["overrides"], "aero.model": "finite_span", **overrides})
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


def main(argv: list[str] | None = None) -> int:
    """Refresh the strip columns, print each case's gaps."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--cases", default="", help="comma-separated case names (default: every rigid case)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a finite_span variant: print its gaps only, write nothing (repeatable)")
    args = parser.parse_args(argv)
    wanted = [name.strip() for name in args.cases.split(",") if name.strip()]
    unknown = sorted(set(wanted) - {case.name for case in CASES})
    if unknown:
        parser.error(f"unknown case(s) {', '.join(unknown)} (allowed: {', '.join(c.name for c in CASES)})")
    start = time.perf_counter()
    if args.set:
        print_variant(variant_gaps(args.out, wanted, _overrides(args.set, parser)))
        print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
        return 0
    for row in refresh(args.out, wanted):
        gaps = "  ".join(f"{PREFIX[m]} " + " ".join(_signed(row[with_unit(f"{PREFIX[m]}_gap_{n}", "")]) for n in METRICS)
                         for m in STRIP_MODELS)
        print(f"{row['case']:<18} gaps (lift thrust net power eta) {gaps}")
    print(f"done in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
