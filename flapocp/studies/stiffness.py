"""Optimal wing stiffness: is there an interior Young's modulus that maximises η?

    python -m flapocp.studies.stiffness [--out results] [--quick] [--workers 2]

The seed (Paranjape, Chung & Hilton) finds a critical elasticity at which propulsive efficiency
peaks. Here, on the flagship wing (``bird_scale_flexible_max_efficiency``), for every power model
(net, positive, absolute), aerodynamic model (quasi-steady, Theodorsen) and with or without the
tip-deflection bound that keeps the linear beam model valid (|w(b, t)| <= 10 % of the semi-span):

- η is maximised over the kinematics at each fixed E of a log grid (0.01-0.5 GPa), on one built
  OCP per configuration (E is a number outside the graph: fixing it re-uses the build), from the
  problem's guess, warm-started from the neighbour when it solved and, with the tip bound, from
  the optimum without it at the same E when that meets the bound (then the bounded optimum can
  be no worse); the best optimum is kept and ``start`` names its start (measured: a warm-start
  chain alone ended in worse local optima, e.g. eta 0.7115 instead of 0.7515 at E = 0.5 GPa with
  positive power and the tip bound, and 0.7036 instead of 0.7343 with absolute power in --quick);
- η is maximised with E free (the same OCP), and the two are compared.

Writes ``results/stiffness.csv`` (one row per configuration and E, plus the E-free optimum with
``E_free = True``) and ``results/stiffness.png``; prints each point to stderr as it finishes.

``--aero quasi_steady,finite_span`` picks the aerodynamic models (default quasi-steady and
Theodorsen). ``--split`` asks the seed's second question — is it the bending or the twisting that sets the
optimal elasticity? — on the configurations with an interior optimum (positive and absolute
power, tip bound on): with ``E`` at the flagship's 5e8 Pa, one family scales only the bending
stiffness EI (``structure.bending_stiffness_scale``) and one only the torsional stiffness GJ
(``torsion_stiffness_scale``) by the same factors ``E / 5e8`` as the E grid, beside the E grid
itself (both scaled). Each point is its own build (the scales are numbers in the structural
matrices). Writes ``results/bending_torsion.csv`` and ``results/bending_torsion.png``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flapocp.api import OCP
from flapocp.executors import default_workers, report_item, run_chunks
from flapocp.plots import plt, save_figure
from flapocp.results import Solution, csv_text, error_summary
from flapocp.files import atomic_write_text, staged_folder
from flapocp.spec import Problem, load_problem
from flapocp.studies import unwritable_out
from flapocp.studies.sweep import rows_to_columns

BASE = "bird_scale_flexible_max_efficiency"
#: Young's modulus grid, Pa (the flagship's own range is 1e7-5e8).
YOUNGS_GRID = tuple(np.geomspace(1e7, 5e8, 9))
POWER_MODELS = ("net", "positive", "absolute")
AERO_MODELS = ("quasi_steady", "theodorsen", "finite_span")
#: The models of the default run (finite_span on request: --aero).
DEFAULT_AERO = ("quasi_steady", "theodorsen")
#: The flagship's deflection bound (10 % of the 0.5 m semi-span), m.
TIP_BOUND = 0.05


#: Which stiffness a curve varies: both (Young's modulus), or EI or GJ alone (--split).
VARIED = ("both", "bending", "torsion")
#: The split families scale EI or GJ of the wing at this modulus (the flagship's upper bound), Pa.
SPLIT_YOUNGS = 5.0e8
_SCALE_KEY = {"bending": "structure.bending_stiffness_scale", "torsion": "structure.torsion_stiffness_scale"}


@dataclass(frozen=True)
class Configuration:
    """One curve of the study (picklable)."""

    power_model: str
    aero_model: str
    tip_bound: bool
    youngs: tuple[float, ...]
    #: "both": E on the grid; "bending"/"torsion": E = SPLIT_YOUNGS and only EI or GJ scaled
    #: by youngs / SPLIT_YOUNGS (the grid value is then the equivalent modulus of that stiffness)
    varied: str = "both"

    @property
    def label(self) -> str:
        """Short name of the curve."""
        bound = f"|w| <= {TIP_BOUND:g} m" if self.tip_bound else "no tip bound"
        varied = "" if self.varied == "both" else f", {self.varied} stiffness only"
        return f"{self.power_model}, {self.aero_model}, {bound}{varied}"

    def problem(self, youngs: float | None = None) -> Problem:
        """The flagship with this configuration's models and bound (refinement check off); for a
        split family, its stiffness scaled to the equivalent modulus ``youngs``."""
        overrides = {
            "power_model": self.power_model, "aero.model": self.aero_model,
            "constraints.peak_tip_deflection": {"max": TIP_BOUND} if self.tip_bound else None,
            "discretization.refinement_check": False,
        }
        if self.varied != "both" and youngs is not None:
            overrides.update({"structure.youngs_modulus": SPLIT_YOUNGS, _SCALE_KEY[self.varied]: youngs / SPLIT_YOUNGS})
        return load_problem(BASE, overrides)


def _row(config: Configuration, youngs: float | None, solution) -> dict:
    metrics = solution.metrics
    return {
        "power_model": config.power_model, "aero_model": config.aero_model, "tip_bound": config.tip_bound,
        "varied": config.varied, "E_free": youngs is None,
        "youngs_modulus": solution.variables.get("structure.youngs_modulus", youngs),
        "status": solution.status, "success": solution.success,
        "efficiency": metrics.get("efficiency"), "mean_power": metrics.get("mean_power"),
        "peak_tip_deflection": metrics.get("peak_tip_deflection"), "peak_tip_twist": metrics.get("peak_tip_twist"),
        "frequency": solution.variables.get("kinematics.frequency"),
        "flap_amplitude": solution.variables.get("kinematics.flap_amplitude"),
        "E_at_bound": "structure.youngs_modulus" in solution.at_bound,
        "iterations": solution.solver.get("iterations"),
    }


def _error_row(config: Configuration, youngs: float, error: str) -> dict:
    return {"power_model": config.power_model, "aero_model": config.aero_model, "tip_bound": config.tip_bound,
            "varied": config.varied, "E_free": False, "youngs_modulus": youngs, "status": f"error: {error}",
            "success": False, "start": ""}


def _within_bound(solution: Solution | None) -> bool:
    """Whether an optimum without the tip bound is feasible with it (then it starts the bounded
    point: the bounded optimum can be no worse than it)."""
    deflection = solution.metrics.get("peak_tip_deflection") if solution is not None and solution.success else None
    return deflection is not None and deflection <= TIP_BOUND


def _best(ocp: OCP, values: dict, starts: dict[str, Solution | None]) -> tuple[str, Solution] | str:
    """The best successful optimum over ``starts`` (name -> warm start, None: the guess) and the
    name of the start that found it; when none succeeded, the first solve's Solution (or the
    first error's text when every start raised): one failed start must not lose the point."""
    found, errors = [], []
    for name, warm in starts.items():
        try:
            found.append((name, ocp.solve(values=values, warm_start=warm)))
        except RuntimeError as error:
            errors.append(error_summary(error))
    good = [item for item in found if item[1].success]
    if good:
        return max(good, key=lambda item: item[1].objective["value"])
    return found[0] if found else errors[0]


def solve_configuration(config: Configuration, unbounded: dict[float | None, Solution] | None = None,
                        ) -> tuple[list[dict], dict[float | None, Solution]]:
    """The E grid and the E-free optimum of one configuration (a split family has no E-free
    optimum: its scales are numbers, and it builds once per point): its rows, and its successful
    optima keyed by E (None: E free) for the bounded sibling to start from.

    Each point is solved from the problem's guess, from the neighbouring E's optimum and, with
    the tip bound, from the optimum without it at the same E (``unbounded``, keyed by E, None:
    E free) when that already meets the bound; the best successful one is kept and ``start``
    names it. Measured (--quick, absolute power, E = 5e8 Pa): the guess and the chain alone ended
    at eta 0.7036 though the unbounded optimum, 0.7343, meets the bound."""
    ocp, rows, warm, unbounded = OCP(config.problem()), [], None, unbounded or {}
    solved: dict[float | None, Solution] = {}
    for youngs in config.youngs:
        values = {"structure.youngs_modulus": float(youngs)}
        if config.varied != "both":
            ocp, values = OCP(config.problem(float(youngs))), {}
        starts = {"guess": None, **({"neighbour": warm} if warm is not None else {}),
                  **_unbounded_start(config, unbounded, float(youngs))}
        best = _best(ocp, values, starts)
        if isinstance(best, str):  # a failed point is a row, never the end of the study
            rows.append(_error_row(config, youngs, best))
            _tell(rows[-1])
            continue
        start, solution = best
        warm = solution if solution.success else None
        if solution.success:
            solved[float(youngs)] = solution
        rows.append({**_row(config, float(youngs), solution), "start": start})
        _tell(rows[-1])
    if config.varied == "both":
        best = _best(ocp, {}, {"guess": None, **_unbounded_start(config, unbounded, None)})
        if not isinstance(best, str):
            solved[None] = best[1]
            rows.append({**_row(config, None, best[1]), "start": best[0]})
            _tell(rows[-1])
    return rows, solved


def _unbounded_start(config: Configuration, unbounded: dict[float | None, Solution], youngs: float | None,
                     ) -> dict[str, Solution]:
    """``{"unbounded": optimum}`` when a tip-bounded point's unbounded optimum at the same E
    (None: E free) meets the bound, else nothing."""
    found = unbounded.get(youngs)
    return {"unbounded": found} if config.tip_bound and _within_bound(found) else {}


def _tell(row: dict) -> None:
    """One finished point, to the stderr of the study's process (``executors.report_item``)."""
    report_item({"message": describe(row)})


def describe(row: dict) -> str:
    """A finished point in one line."""
    where = "E free" if row["E_free"] else f"E {row['youngs_modulus']:.3g} Pa"
    bound = f"|w| <= {TIP_BOUND:g} m" if row["tip_bound"] else "no tip bound"
    varied = "" if row["varied"] == "both" else f", {row['varied']} stiffness only"
    head = f"{row['power_model']}, {row['aero_model']}, {bound}{varied}: {where}"
    if not row.get("success"):
        return f"{head}  {row['status']}"
    return (f"{head}  {row['status']}  eta {row['efficiency']:.4f}  |w| {row['peak_tip_deflection']:.4f} m"
            f"  from {row['start']}")


def run_group(group: tuple[Configuration, ...]) -> list[dict]:
    """The configurations of one power and aerodynamic model, the one without the tip bound
    first: its optima start the bounded points (``solve_configuration``). A group runs in one
    process, so no Solution crosses processes."""
    rows, unbounded = [], None
    for config in sorted(group, key=lambda c: c.tip_bound):
        part, solved = solve_configuration(config, unbounded if config.tip_bound else None)
        rows += part
        if not config.tip_bound:
            unbounded = solved
    return rows


def groups(configs: list[Configuration]) -> list[tuple[Configuration, ...]]:
    """``configs`` gathered by everything but the tip bound, in their order."""
    out: dict[tuple, list[Configuration]] = {}
    for config in configs:
        out.setdefault((config.power_model, config.aero_model, config.youngs, config.varied), []).append(config)
    return [tuple(group) for group in out.values()]


def configurations(quick: bool = False, split: bool = False, aero: tuple[str, ...] | None = None) -> list[Configuration]:
    """Every curve; ``quick`` keeps the quasi-steady ones (unless ``aero`` names the models) on a
    5-point grid; ``split``: the bending/torsion families (and the E grid beside them) of the
    interior-optimum configurations."""
    youngs = YOUNGS_GRID[::2] if quick else YOUNGS_GRID
    aero = aero or (("quasi_steady",) if quick else DEFAULT_AERO)
    if split:
        return [Configuration(power, model, True, tuple(youngs), varied) for model in aero
                for power in ("positive", "absolute") for varied in VARIED]
    return [Configuration(power, model, bound, tuple(youngs)) for model in aero for power in POWER_MODELS
            for bound in (False, True)]


def plot_split(rows: list[dict], path: Path) -> None:
    """η against the equivalent modulus of the varied stiffness, one panel per configuration."""
    keys = sorted({(r["aero_model"], r["power_model"]) for r in rows}, key=lambda k: (AERO_MODELS.index(k[0]), k[1]))
    figure, axes = plt.subplots(1, len(keys), figsize=(5.5 * len(keys), 4.5), squeeze=False)
    for ax, (model, power) in zip(axes[0], keys):
        for index, varied in enumerate(VARIED):
            curve = [r for r in rows if (r["aero_model"], r["power_model"], r["varied"]) == (model, power, varied)
                     and r.get("success") and not r["E_free"]]
            label = {"both": "EI and GJ (E varied)", "bending": "EI only", "torsion": "GJ only"}[varied]
            ax.semilogx([r["youngs_modulus"] for r in curve], [r["efficiency"] for r in curve], "-o",
                        color=f"C{index}", markersize=3, label=label)
        _label_panel(ax, "equivalent Young's modulus of the varied stiffness (Pa)",
                     f"{model}, {power} power, |w| <= {TIP_BOUND:g} m", legend_size=8)
    figure.tight_layout()
    save_figure(figure, path)


def _label_panel(ax, xlabel: str, title: str, legend_size: int, below: bool = False) -> None:
    """Axes labels, title, grid and legend of one η-against-stiffness panel (``below``: the
    legend under the axes, where it hides no curve)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel("optimal propulsive efficiency η (-)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    # handles long enough to show a dash (the default 2 points made dashed and solid look alike)
    place = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.14), "ncol": 2} if below else {}
    ax.legend(fontsize=legend_size, handlelength=4, **place)


def plot(rows: list[dict], path: Path) -> None:
    """η against E per configuration, the E-free optimum as a star."""
    models = sorted({row["aero_model"] for row in rows}, key=AERO_MODELS.index)
    figure, axes = plt.subplots(1, len(models), figsize=(6 * len(models), 5.8), squeeze=False)
    for ax, model in zip(axes[0], models):
        any_failed = False
        for index, power in enumerate(POWER_MODELS):
            for bound, style in ((False, "--"), (True, "-")):
                curve = [r for r in rows if r["aero_model"] == model and r["power_model"] == power
                         and r["tip_bound"] == bound and r.get("success")]
                grid = [r for r in curve if not r["E_free"]]
                free = [r for r in curve if r["E_free"]]
                label = f"{power}, {f'|w| <= {TIP_BOUND:g} m' if bound else 'no tip bound'}"
                ax.semilogx([r["youngs_modulus"] for r in grid], [r["efficiency"] for r in grid], style,
                            color=f"C{index}", marker="o", markersize=3, label=label)
                if free:
                    ax.semilogx(free[0]["youngs_modulus"], free[0]["efficiency"], "*", color=f"C{index}", markersize=11)
                failed = [r["youngs_modulus"] for r in rows if r["aero_model"] == model and r["power_model"] == power
                          and r["tip_bound"] == bound and not r["E_free"] and not r.get("success")]
                # no efficiency to draw: a mark in a band below the curves (x: with the bound, +:
                # without; one height per power model, so that no colour hides another) says the
                # point was tried and failed
                ax.plot(failed, [0.02 + 0.03 * index] * len(failed), "x" if bound else "+", color=f"C{index}",
                        markersize=6, transform=ax.get_xaxis_transform())
                any_failed = any_failed or bool(failed)
        if any_failed:  # one legend entry for every colour's failures, last; the band made below the curves
            ax.plot([], [], "x", color="0.4", label="no optimum at this E (x: with the bound, +: without)")
            low, high = ax.get_ylim()
            ax.set_ylim(low - 0.12 * (high - low), high)
        _label_panel(ax, "Young's modulus E (Pa)", f"{model}: η over the kinematics at fixed E (★: E free)",
                     legend_size=7, below=True)
    figure.tight_layout()
    save_figure(figure, path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write the study's tables and figures in this folder (default: results)")
    parser.add_argument("--quick", action="store_true", help="quasi-steady only, 5 moduli")
    parser.add_argument("--workers", type=int, default=None, help="processes (>= 1; default: the cores this process may use)")
    parser.add_argument("--split", action="store_true", help="bending-only and torsion-only stiffness families")
    parser.add_argument("--aero", default=None,
                        help=f"comma list of aero models (of {', '.join(AERO_MODELS)}; default: "
                             f"{','.join(DEFAULT_AERO)}, with --quick quasi_steady)")
    args = parser.parse_args(argv)
    aero = tuple(args.aero.split(",")) if args.aero else None
    if aero and not set(aero) <= set(AERO_MODELS):
        parser.error(f"--aero: {args.aero}: allowed: {', '.join(AERO_MODELS)}")
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers: {args.workers}: must be >= 1")
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    configs = configurations(args.quick, args.split, aero)
    progress = lambda item: print(item["message"], file=sys.stderr, flush=True)  # noqa: E731
    rows = [row for _, part in run_chunks(run_group, groups(configs), args.workers or default_workers(),
                                          on_item=progress) for row in part]
    order = {(c.power_model, c.aero_model, c.tip_bound, c.varied): i for i, c in enumerate(configs)}
    key = lambda r: order[(r["power_model"], r["aero_model"], r["tip_bound"], r["varied"])]  # noqa: E731
    rows.sort(key=lambda r: (key(r), r["E_free"], r["youngs_modulus"]))
    stem = "bending_torsion" if args.split else "stiffness"
    with staged_folder(args.out, (f"{stem}.csv", f"{stem}.png")) as stage:
        atomic_write_text(stage / f"{stem}.csv", csv_text(rows_to_columns(rows)))
        (plot_split if args.split else plot)(rows, stage / f"{stem}.png")
    for index, config in enumerate(configs):
        curve = [r for r in rows if key(r) == index and r.get("success")]
        best = [r for r in curve if r["E_free"]] or sorted(curve, key=lambda r: -r["efficiency"])[:1]
        if not best:
            print(f"{config.label:<70} no successful point")
            continue
        row = best[0]
        where = "E-free optimum" if row["E_free"] else "best grid point"
        print(f"{config.label:<70} {where}: E = {row['youngs_modulus']:.3g} Pa  eta = {row['efficiency']:.4f}"
              f"  {'(at its bound)' if row.get('E_at_bound') else ''} {row['status']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
