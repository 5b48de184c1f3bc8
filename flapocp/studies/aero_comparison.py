"""Optimum of the bird-scale wing under quasi-steady and unsteady aerodynamics.

    python -m flapocp.studies.aero_comparison [--out results] [--problems NAME,...] [--uvlm]

For each problem (default: the rigid ``bird_scale_max_efficiency`` and the flexible flagship) the
optimum is solved with ``aero.model: quasi_steady``, with ``theodorsen`` at 2 (Jones) and 4
(fitted) lag states, and with ``finite_span`` (2 lag states), all else equal; ``aero_model_comparison.csv`` lists efficiency, Strouhal
number, reduced frequency and the optimal variables, and ``aero_model_comparison.png`` plots them.
``--uvlm`` flies every optimum with PteraSoftware's UVLM as well (``pip install '.[uvlm]'``):
``uvlm.*`` columns and the inviscid strips' ``uvlm_gap.*`` (docs/uvlm.md).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from flapocp.api import OCP
from flapocp.plots import plt, save_figure
from flapocp.results import csv_text
from flapocp.files import atomic_write_text, staged_folder
from flapocp.spec import ProblemError, load_problem
from flapocp.studies import unwritable_out
from flapocp.studies.sweep import rows_to_columns, solution_row
from flapocp.studies.uvlm_check import uvlm_report

#: (label, overrides) of the aerodynamic models compared.
MODELS = (
    ("quasi_steady", {"aero.model": "quasi_steady"}),
    ("theodorsen_2", {"aero.model": "theodorsen", "aero.lag_states": 2}),
    ("theodorsen_4", {"aero.model": "theodorsen", "aero.lag_states": 4}),
    ("finite_span_2", {"aero.model": "finite_span", "aero.lag_states": 2}),
)
DEFAULT_PROBLEMS = ("bird_scale_max_efficiency", "bird_scale_flexible_max_efficiency")


def compare(problems: tuple[str, ...] = DEFAULT_PROBLEMS, uvlm: bool = False) -> list[dict]:
    """One row per (problem, aerodynamic model) optimum; with ``uvlm``, each optimum also flown
    by PteraSoftware's UVLM (``uvlm.*``: its metrics and the inviscid strips' gap to them, the
    flexible wing replayed rigid; see :mod:`flapocp.studies.uvlm_check`)."""
    rows = []
    for name in problems:
        for label, overrides in MODELS:
            problem = load_problem(name, overrides)
            solution = OCP(problem).solve()
            row = {"problem": name, "aero_model": label, **solution_row(solution, problem)}
            if uvlm and solution.success:
                document = uvlm_report(problem, solution.variables)
                row.update({f"uvlm.{key}": value for key, value in document["uvlm"].items()})
                row.update({f"uvlm_gap.{key}": value for key, value in document["uvlm_gap"].items()})
                row["uvlm.replay"] = document["replay"]
            rows.append(row)
    return rows


def plot(rows: list[dict], path: Path) -> None:
    """Efficiency, Strouhal number and reduced frequency of each optimum."""
    figure, axes = plt.subplots(1, 3, figsize=(13, 4))
    problems = sorted({row["problem"] for row in rows}, key=[r["problem"] for r in rows].index)
    width = 0.8 / len(MODELS)
    for j, (label, _) in enumerate(MODELS):
        picked = [next(r for r in rows if r["problem"] == p and r["aero_model"] == label) for p in problems]
        positions = [i + (j - (len(MODELS) - 1) / 2) * width for i in range(len(problems))]
        for ax, key in zip(axes, ("efficiency", "strouhal", "reduced_frequency")):
            ax.bar(positions, [r[key] if r["success"] else float("nan") for r in picked], width, label=label)
    for ax, title in zip(axes, ("optimal efficiency", "Strouhal number at the optimum", "reduced frequency k")):
        ax.set_xticks(range(len(problems)))
        ax.set_xticklabels([p.replace("_max_efficiency", "") for p in problems], fontsize=8)
        ax.set_title(title)
        ax.grid(True, axis="y", alpha=0.3)
    axes[1].axhspan(0.2, 0.4, color="green", alpha=0.1, label="animals cruise (St 0.2-0.4)")
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)


def main(argv: list[str] | None = None) -> int:
    """Solve, write the CSV and the figure, print one line per optimum."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write the study's table and figure in this folder (default: results)")
    parser.add_argument("--problems", default=",".join(DEFAULT_PROBLEMS),
                        help="comma list of problem names or files (default: the study's own)")
    parser.add_argument("--uvlm", action="store_true", help="fly every optimum with PteraSoftware's UVLM too")
    args = parser.parse_args(argv)
    names = tuple(name.strip() for name in args.problems.split(",") if name.strip())
    if not names:
        parser.error(f"--problems: {args.problems!r}: expected a comma list of problem names or files")
    for name in names:  # every problem and model loads (is valid) before anything is solved
        try:
            [load_problem(name, overrides) for _, overrides in MODELS]
        except ProblemError as error:
            parser.error(f"--problems: {error}")
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    rows = compare(names, uvlm=args.uvlm)
    first = ("problem", "aero_model", "status", "efficiency", "strouhal", "reduced_frequency")
    with staged_folder(args.out, ("aero_model_comparison.csv", "aero_model_comparison.png")) as stage:
        atomic_write_text(stage / "aero_model_comparison.csv", csv_text(rows_to_columns(rows, first=first)))
        plot(rows, stage / "aero_model_comparison.png")
    for row in rows:
        gaps = ""
        if "uvlm.efficiency" in row:
            gaps = (f"  UVLM eta {row['uvlm.efficiency']:.4f}, gaps lift {row['uvlm_gap.mean_lift']:+.3f} "
                    f"thrust {row['uvlm_gap.mean_thrust']:+.3f} power {row['uvlm_gap.mean_power']:+.3f} "
                    f"eta {row['uvlm_gap.efficiency']:+.3f}")
        print(f"{row['problem']:<38} {row['aero_model']:<13} {row['status']:<10} "
              f"eta {row['efficiency']:.4f}  St {row['strouhal']:.3f}  k {row['reduced_frequency']:.3f}{gaps}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
