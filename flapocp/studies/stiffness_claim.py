"""The seed's claim, tested: is the optimal elasticity set by bending rather than twisting?

    python -m flapocp.studies.stiffness_claim [--out results] [--aero quasi_steady,finite_span]

``--aero`` names the aero models solved; the CSV's rows of the other models are kept.

The seed's abstract: a critical wing elasticity maximises propulsive efficiency, "driven
primarily by the dynamics of the bending motion of the wing rather than twisting". On the
flagship wing, Young's modulus E is left free (over 1e6-5e9 Pa, wide enough for the shifted
optima) and η maximised over E and the kinematics three times per configuration: as is, with the
torsional stiffness GJ made 10x stiffer (``structure.torsion_stiffness_scale: 10``), and with the
bending stiffness EI made 10x stiffer (``bending_stiffness_scale: 10``).

If bending sets the optimum, the optimal *bending stiffness* EI* stays put — so E* falls 10x
when EI is made 10x stiffer — while making GJ 10x stiffer leaves E* (and η) unchanged. If torsion
set it, the roles swap. Configurations: the power models whose optimum is an interior E
(positive, absolute; with net power the stiffest wing wins, ``results/stiffness.csv``), with and
without the 10 % tip-deflection bound. Writes ``results/stiffness_claim.csv``.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from flapocp.api import OCP, solve
from flapocp.executors import default_workers, run_chunks
from flapocp.model.section import section_properties
from flapocp.results import csv_text
from flapocp.files import atomic_write_text
from flapocp.spec import load_problem
from flapocp.studies import unwritable_out
from flapocp.studies.stiffness import AERO_MODELS, BASE, TIP_BOUND
from flapocp.studies.sweep import rows_to_columns

#: (label, bending factor, torsion factor)
STIFFER = (("as is", 1.0, 1.0), ("torsion x10", 1.0, 10.0), ("bending x10", 10.0, 1.0))
#: E's range here, Pa: wide enough that a 10x shift of the flagship's optima stays inside.
YOUNGS_RANGE = {"min": 1.0e6, "max": 5.0e9, "guess": 1.0e8}
POWER_MODELS = ("positive", "absolute")


def configurations(aero: tuple[str, ...]) -> list[tuple[str, str, bool, str, float, float]]:
    """Every solve: (power model, aero model, tip bound, stiffer label, bending, torsion factor)."""
    return [(power, model, bound, label, bending, torsion) for model in aero for power in POWER_MODELS
            for bound in (False, True) for label, bending, torsion in STIFFER]


def solve_one(config: tuple[str, str, bool, str, float, float]) -> dict:
    """The E-free optimum of one configuration, with EI* and GJ* at the optimum."""
    power, model, bound, label, bending, torsion = config
    problem = load_problem(BASE, {
        "power_model": power, "aero.model": model, "structure.youngs_modulus": YOUNGS_RANGE,
        "structure.bending_stiffness_scale": bending, "structure.torsion_stiffness_scale": torsion,
        "constraints.peak_tip_deflection": {"max": TIP_BOUND} if bound else None,
        "discretization.refinement_check": False,
    })
    solution, retry = OCP(problem).solve(), ""
    if not solution.success:
        # a cold start that fails is retried as `flapocp solve` solves: under finite_span from the
        # quasi-steady optimum, with the fallbacks (absolute power, tip bound, GJ x10 under the
        # finite shed wake: max_iter cold, optimal so at the as-is E* to 4e-5)
        first = solution.status
        solution = solve(problem, workers=1)
        retry = f"{first} from the guess; {solution.status} as flapocp solve solves"
    youngs = solution.variables.get("structure.youngs_modulus", float("nan"))
    section = section_properties(problem.wing, problem.structure)
    return {
        "power_model": power, "aero_model": model, "tip_bound": bound, "stiffer": label,
        "status": solution.status, "success": solution.success,
        "youngs_modulus [Pa]": youngs,
        "bending_stiffness [N m^2]": section.bending_stiffness(youngs),
        "torsional_stiffness [N m^2]": section.torsional_stiffness(youngs),
        "efficiency [-]": solution.metrics.get("efficiency"),
        "peak_tip_deflection [m]": solution.metrics.get("peak_tip_deflection"),
        "peak_tip_twist [rad]": solution.metrics.get("peak_tip_twist"),
        "E_at_bound": "structure.youngs_modulus" in solution.at_bound,
        "retry": retry,
    }


def merged_rows(path: Path, rows: list[dict]) -> list[dict]:
    """``rows`` in place of the existing file's rows of the same aero models (the others kept, in
    front): ``--aero finite_span`` adds or redoes the finite-span rows alone."""
    models = {row["aero_model"] for row in rows}
    if not path.exists():
        return rows
    with path.open(newline="") as handle:
        kept = [row for row in csv.DictReader(handle) if row["aero_model"] not in models]
    return kept + rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write stiffness_claim.csv in this folder (default: results)")
    parser.add_argument("--aero", default="quasi_steady", help=f"comma list of {', '.join(AERO_MODELS)} (default: quasi_steady)")
    parser.add_argument("--workers", type=int, default=None, help="processes (>= 1; default: the cores this process may use)")
    args = parser.parse_args(argv)
    aero = tuple(args.aero.split(","))
    if not set(aero) <= set(AERO_MODELS):
        parser.error(f"--aero: {args.aero}: allowed: {', '.join(AERO_MODELS)}")
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers: {args.workers}: must be >= 1")
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    configs = configurations(aero)
    rows = [row for _, row in run_chunks(solve_one, configs, args.workers or default_workers())]
    path = args.out / "stiffness_claim.csv"
    atomic_write_text(path, csv_text(rows_to_columns(merged_rows(path, rows))))
    for row in rows:
        bound = f"|w| <= {TIP_BOUND:g} m" if row["tip_bound"] else "no bound"
        print(f"{row['power_model']:>8} {row['aero_model']:>12} {bound:>12} {row['stiffer']:>12}: "
              f"E* = {row['youngs_modulus [Pa]']:.3g} Pa  EI* = {row['bending_stiffness [N m^2]']:.3g} N m^2  "
              f"GJ* = {row['torsional_stiffness [N m^2]']:.3g} N m^2  eta = {row['efficiency [-]'] or float('nan'):.4f}"
              f"{'  (E at its bound)' if row['E_at_bound'] else ''}  {row['status']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
