"""The seed paper's Figs. 3-6 regenerated from the model: ``python -m flapocp.studies.figures``.

``python -m flapocp.studies.figures [--out results/figures] [--only fig3,fig4,fig5,fig6]`` writes
``figN.png`` and ``figN.csv`` (the plotted numbers; Fig. 5 also ``fig5_summary.csv``), ~1 min on
2 cores. Strouhal number St = f phi_A b / V (the seed's Sr; the seed's Sr0 = 2 pi St).

- Fig. 3: thrust-optimal St against theta_A (p = 2, drag-free): eq. (13) (root and
  ``32/(27 thA)``), eq. (14), the exact maximiser (:func:`flapocp.analytic.mean_thrust_exact_p2`)
  and IPOPT maximising ``mean_thrust`` over frequency (``rigid_seed_max_thrust``); zero-lift St.
- Fig. 4: efficiency against St (``rigid_seed_p2``: drag-free, massless): eq. (16) as printed,
  the model with ``absolute`` power, the seed's P_beat (``<int |xi_dot l| dy>``) on the exact
  model. With ``net`` power the model's efficiency is exactly 1 (a tested law).
- Fig. 5: thrust, drag, efficiency against St for alpha_s = 0.4-0.8 (``bird_scale_rigid``).
- Fig. 6: lift, drag, thrust, Floquet spectral radius against St (f = 2-8 Hz) for
  E = 0.01-0.5 GPa (``bird_scale_flexible``); unstable orbits break the curves as in the seed.

Compared with the paper (numbers of the run in ``results/figures/``, from its CSVs):
Fig. 3: IPOPT finds the exact optimum (Sr0 = 5.708 at thA = 0.2); eq. (14) is within 1.5 %
for thA <= 0.4, eq. (13) 5-17 % high. Zero lift of ``int l dy`` at St = 0.390 for thA = 0 as
eq. (9) says (0.307, not eq. (9)'s 0.345, at thA = 0.2); the vertical ``mean_lift`` vanishes
later (St = 0.478 at thA = 0). Fig. 4: eq. (16) is not flat over St 0.2-0.4 (0.16-0.38 at
theta0 = 0.2), the model's eta_abs is (0.96-1.00), and reaches 0 at St ~ 0.85 for thA = 0.4
(seed: 0.8). Fig. 5: the thrust-optimal St rises with alpha_s (0.14, 0.21, 0.33, 0.61; none
below 2.5 at 0.8) vs the seed's ~0.1 -> ~0.4; peak efficiency -0.57, 0.18, 0.43, 0.55, 0.61,
not ~0.2 throughout. Fig. 6: as in the seed E = 0.5 GPa is near rigid and E = 0.01 GPa gives
little thrust, but E = 0.1 GPa is stable everywhere (rho <= 0.32) and E = 0.01 GPa is the
unstable one (St 0.1-0.3); thrust peaks at the first bending resonance.
"""

from __future__ import annotations

import argparse
import functools
import math
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib.ticker
import numpy as np

from flapocp import analytic
from flapocp.api import OCP
from flapocp.ocp.floquet import floquet_multipliers, monodromy_from_collocation
from flapocp.ocp.orbit import OrbitEvaluator
from flapocp.plots import plt, save_figure
from flapocp.results import csv_text
from flapocp.files import atomic_write_text, staged_folder
from flapocp.spec import Problem, load_problem
from flapocp.studies import unwritable_out

FIGURES = ("fig3", "fig4", "fig5", "fig6")
THETA_A_FIG3 = tuple(np.round(np.arange(0.0, 0.601, 0.05), 3))
STALL_ANGLES = (0.4, 0.5, 0.6, 0.7, 0.8)
YOUNGS_MODULI = (1.0e7, 5.0e7, 1.0e8, 5.0e8)
_E_COLOURS = {1.0e7: "tab:blue", 2.0e7: "tab:purple", 5.0e7: "tab:red", 1.0e8: "black", 5.0e8: "tab:green"}
_ST_LABEL = "St = f φA b / V  (seed's Sr)"


def _golden_max(fn: Callable[[float], float], lo: float, hi: float, tol: float = 1e-7) -> float:
    """Maximiser of a unimodal ``fn`` on ``[lo, hi]`` by golden-section search."""
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo, hi
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = fn(c), fn(d)
    while b - a > tol * max(1.0, abs(a)):
        if fc > fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = fn(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = fn(d)
    return 0.5 * (a + b)


def _argmax(fn: Callable[[float], float], grid: np.ndarray) -> float:
    """Maximiser of ``fn`` on ``grid`` refined by golden section (``inf``: still rising at the end)."""
    k = int(np.argmax([fn(x) for x in grid]))
    if k == len(grid) - 1:
        return math.inf
    return _golden_max(fn, grid[max(k - 1, 0)], grid[k + 1], 1e-5)


def _bisect(fn: Callable[[float], float], lo: float, hi: float, tol: float = 1e-7) -> float:
    """Root of ``fn`` in ``[lo, hi]`` by bisection; NaN without a sign change."""
    f_lo = fn(lo)
    if f_lo * fn(hi) > 0.0:
        return math.nan
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        f_mid = fn(mid)
        lo, hi, f_lo = (mid, hi, f_mid) if f_lo * f_mid > 0.0 else (lo, mid, f_lo)
    return 0.5 * (lo + hi)


def _frequency(problem: Problem, strouhal: float) -> float:
    """Flapping frequency (Hz) of Strouhal number ``St = f phi_A b / V``."""
    amplitude = problem.value("kinematics.flap_amplitude")
    return strouhal * problem.value("aero.airspeed") / (amplitude * problem.wing.semi_span)


def _write(out: Path, name: str, figure: "plt.Figure", rows: list[dict], extra: dict[str, str] | None = None) -> None:
    """``name.png`` and ``name.csv`` (one row per plotted point) in ``out``, landing together, and
    the files of ``extra`` (file name -> text) with them."""
    extra = extra or {}
    with staged_folder(Path(out), (f"{name}.csv", f"{name}.png", *extra)) as stage:
        atomic_write_text(stage / f"{name}.csv", csv_text({k: [row[k] for row in rows] for k in rows[0]}))
        save_figure(figure, stage / f"{name}.png")
        for file_name, text in extra.items():
            atomic_write_text(stage / file_name, text)


def _st(sr0: float) -> float:
    return float(sr0) / analytic.TWO_PI


# ----------------------------------------------------------------------------- Fig. 3
def figure3(out: Path, theta_a: Sequence[float] = THETA_A_FIG3) -> str:
    """Thrust-optimal and zero-lift Strouhal number against theta_A (p = 2, drag-free).

    Parameters
    ----------
    out : Path
        Output folder for ``fig3.png`` and ``fig3.csv``.
    theta_a : sequence of float
        Feathering amplitudes (rad); at 0 the thrust has no maximum (zero lift only).

    Returns
    -------
    str
        One-line summary.
    """
    base = load_problem("rigid_seed_max_thrust")
    theta0 = base.value("kinematics.pitch_mean")
    lift = OrbitEvaluator(load_problem("rigid_seed_p2", {"kinematics.pitch_mean": theta0}))
    thrust = OCP(base)
    rows = []
    for tha in theta_a:
        row = {"theta_a": float(tha), **dict.fromkeys(("st_numeric", "sr0_numeric"), math.nan),
               "solve_status": "n/a: no maximum",
               **dict.fromkeys(("st_exact", "st_eq13", "st_eq13_approx", "st_eq14"), math.nan)}
        if tha > 0.0:
            guess = float(analytic.printed_thrust_optimal_sr0_eq14(tha))
            f0 = _frequency(base, _st(guess))
            solution = thrust.solve(values={
                "kinematics.pitch_amplitude": float(tha),
                "kinematics.frequency": {"min": f0 / 3, "max": 3 * f0, "guess": f0}})
            exact = _golden_max(lambda s: analytic.mean_thrust_exact_p2(s, theta0, tha), 0.3 * guess, 3.0 * guess)
            st = solution.metrics["strouhal"]
            row.update(st_numeric=st, sr0_numeric=analytic.TWO_PI * st, solve_status=solution.status,
                       st_exact=_st(exact), st_eq14=_st(guess), st_eq13=_st(analytic.printed_thrust_optimal_sr0_eq13(tha)),
                       st_eq13_approx=_st(analytic.printed_thrust_optimal_sr0_eq13(tha, approximate=True)))

        def vertical(st: float) -> float:
            values = {"kinematics.pitch_amplitude": tha, "kinematics.frequency": _frequency(lift.problem, st)}
            return lift(values)[0]["mean_lift"]

        row.update(st_zero_lift_eq9=_st(analytic.printed_zero_lift_sr0_eq9(tha)),
                   st_zero_lift_exact=_st(analytic.zero_lift_sr0_exact_p2(tha)),
                   st_zero_lift_model=_bisect(vertical, 0.02, 0.8))
        rows.append(row)
    x, col = [r["theta_a"] for r in rows], lambda key: [r[key] for r in rows]  # noqa: E731
    figure, ax = plt.subplots(figsize=(8, 5.5))
    ax.axhspan(0.2, 0.4, color="gold", alpha=0.2, label="animals cruise (St 0.2-0.4)")
    for key, style, colour, label in (
            ("st_exact", "-", "k", "exact p = 2 maximiser of mean thrust"),
            ("st_numeric", "o", "tab:orange", "IPOPT: max mean_thrust (model)"),
            ("st_eq13", "--", "tab:blue", "seed eq. (13), root"),
            ("st_eq13_approx", ":", "tab:blue", "seed eq. (13), 32/(27 θA)"),
            ("st_eq14", "--", "tab:red", "seed eq. (14), 9/(8 θA)"),
            ("st_zero_lift_exact", "-", "tab:green", "zero lift ∫l dy, exact"),
            ("st_zero_lift_eq9", "--", "tab:green", "zero lift ∫l dy, seed eq. (9)"),
            ("st_zero_lift_model", "s", "tab:green", "zero mean_lift (vertical force, model)")):
        ax.plot(x, col(key), style, color=colour, label=label, mfc="none" if style == "s" else None,
                lw=2 if key == "st_exact" else 1.5)
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_yticks([0.2, 0.3, 0.4, 0.6, 1.0, 2.0, 3.0])
    ax.set_xlabel("feathering amplitude θA (rad)")
    ax.set_ylabel("Strouhal number " + _ST_LABEL)
    ax.set_title(f"Fig. 3: thrust-optimal Strouhal number, αs = 45°, drag-free, θ0 = {theta0}\n"
                 "(the optimum does not depend on θ0; it lies beyond zero lift)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    figure.tight_layout()
    _write(out, "fig3", figure, rows)
    r = min(rows, key=lambda row: abs(row["theta_a"] - 0.2))
    return (f"fig3: thA = {r['theta_a']:.2f}: numeric Sr0_T = {r['sr0_numeric']:.4f}, exact "
            f"{analytic.TWO_PI * r['st_exact']:.4f}, eq.13 {analytic.TWO_PI * r['st_eq13']:.3f}, eq.14 "
            f"{analytic.TWO_PI * r['st_eq14']:.3f}; zero lift St(thA=0) = "
            f"{_st(analytic.zero_lift_sr0_exact_p2(0.0)):.4f}")


# ----------------------------------------------------------------------------- Fig. 4
def figure4(out: Path, strouhal: Sequence[float] | None = None,
            theta_a: Sequence[float] = (0.0, 0.1, 0.2, 0.3, 0.4), theta0: Sequence[float] = (0.2, 0.4)) -> str:
    """Propulsive efficiency against St: seed eq. (16) and the drag-free model (p = 2).

    Parameters
    ----------
    out : Path
        Output folder for ``fig4.png`` and ``fig4.csv``.
    strouhal : sequence of float, optional
        St grid (default 0.02-1.4).
    theta_a, theta0 : sequence of float
        Feathering amplitudes (one curve each) and mean angles (one panel each), rad.

    Returns
    -------
    str
        One-line summary.
    """
    st_grid = np.asarray(strouhal if strouhal is not None else np.linspace(0.02, 1.4, 47))
    evaluator = OrbitEvaluator(load_problem("rigid_seed_p2", {"power_model": "absolute"}))
    rows = []
    figure, axes = plt.subplots(1, len(theta0), figsize=(12, 5), sharey=True, squeeze=False)
    shades = plt.cm.Greys(np.linspace(0.35, 1.0, len(theta_a)))
    for ax, th0 in zip(axes[0], theta0):
        for shade, tha in zip(shades, theta_a):
            curve = []
            for st in st_grid:
                metrics, _ = evaluator({"kinematics.pitch_mean": th0, "kinematics.pitch_amplitude": tha,
                                        "kinematics.frequency": _frequency(evaluator.problem, st)})
                sr0 = analytic.TWO_PI * st
                curve.append({"theta0": float(th0), "theta_a": float(tha), "st": float(st),
                              "eta_eq16": float(analytic.printed_efficiency_eq16(sr0, th0, tha)),
                              "eta_model_absolute": metrics["efficiency"],
                              "eta_seed_pbeat_exact": analytic.reference_averages(sr0, th0, tha)["efficiency_abs"]})
            rows.extend(curve)
            for key, style, width in (("eta_model_absolute", "-", 2), ("eta_seed_pbeat_exact", ":", 1.5),
                                      ("eta_eq16", "--", 1.2)):
                ax.plot(st_grid, [r[key] for r in curve], style, color=shade, lw=width,
                        label=f"θA = {tha:.1f}" if style == "-" else None)
        ax.axhline(1.0, color="tab:blue", lw=0.8)
        ax.text(0.72, 1.005, "model, net power: η = 1 exactly", color="tab:blue", fontsize=8, va="bottom")
        ax.axvspan(0.2, 0.4, color="gold", alpha=0.15)
        ax.set(title=f"θ0 = {th0} rad", xlabel=_ST_LABEL, ylim=(0.0, 1.12))
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_ylabel("propulsive efficiency η")
    style = [plt.Line2D([], [], color="k", ls=ls, lw=lw) for ls, lw in (("-", 2), (":", 1.5), ("--", 1.2))]
    axes[0, -1].legend(style, ["model, absolute power |root moment · φ̇|",
                               "exact model, seed's P_beat = ⟨∫|ξ̇ l| dy⟩", "seed eq. (16) as printed"],
                       fontsize=8, loc="lower left")
    axes[0, 0].legend(fontsize=8, loc="lower left", title="grey: θA", title_fontsize=8)
    figure.suptitle("Fig. 4: propulsive efficiency, αs = 45°, rigid, drag-free, massless "
                    "(eq. (16) exceeds 1 at low St: clipped)", fontsize=11)
    figure.tight_layout()
    _write(out, "fig4", figure, rows)
    band = [r for r in rows if r["theta0"] == theta0[0] and 0.2 <= r["st"] <= 0.4] or rows
    e16, model = [r["eta_eq16"] for r in band], [r["eta_model_absolute"] for r in band]
    return (f"fig4: St 0.2-0.4, theta0 = {theta0[0]}: eq.16 eta {min(e16):.3f}-{max(e16):.3f}, "
            f"model |P| eta {min(model):.3f}-{max(model):.3f}")


# ----------------------------------------------------------------------------- Fig. 5
def figure5(out: Path, strouhal: Sequence[float] | None = None, stall_angles: Sequence[float] = STALL_ANGLES) -> str:
    """Thrust, drag and efficiency of the rigid bird-scale wing with drag, per stall angle.

    Parameters
    ----------
    out : Path
        Output folder for ``fig5.png``, ``fig5.csv`` and ``fig5_summary.csv``.
    strouhal : sequence of float, optional
        St grid plotted (default 0.005-0.6; the seed plots 0-0.4). The maximisers of thrust
        and net thrust are searched up to St = 2.5.
    stall_angles : sequence of float
        alpha_s values (rad), one panel each (at most five).

    Returns
    -------
    str
        One-line summary: thrust-optimal St and the peak efficiency per alpha_s.
    """
    st_grid = np.asarray(strouhal if strouhal is not None else np.linspace(0.005, 0.6, 120))
    wide = np.linspace(0.02, 2.5, 63)
    evaluator = OrbitEvaluator(load_problem("bird_scale_rigid"))
    metrics = ("mean_thrust", "mean_drag", "net_thrust", "mean_lift", "mean_power", "efficiency")

    @functools.lru_cache(maxsize=None)
    def at(alpha: float, st: float) -> dict[str, float]:
        # cached: both maximisations below scan the same wide grid (each point a cold orbit solve)
        return evaluator({"aero.stall_angle": alpha, "kinematics.frequency": _frequency(evaluator.problem, st)})[0]

    rows, summary = [], []
    figure, axes = plt.subplots(2, 3, figsize=(14, 8))
    for ax, alpha in zip(axes.flat, stall_angles):
        curve = [{"stall_angle": alpha, "st": float(st), "frequency": _frequency(evaluator.problem, st),
                  **{k: v for k, v in at(alpha, st).items() if k in metrics}} for st in st_grid]
        rows.extend(curve)
        eta = np.array([r["efficiency"] for r in curve])
        best = {"stall_angle": alpha, "st_thrust_max": _argmax(lambda s: at(alpha, s)["mean_thrust"], wide),
                "st_net_thrust_max": _argmax(lambda s: at(alpha, s)["net_thrust"], wide),
                "eta_max": float(eta.max()), "st_eta_max": float(st_grid[int(eta.argmax())])}
        summary.append(best)
        for key, colour, style, label in (("mean_thrust", "tab:blue", "-", "thrust T (N)"),
                                          ("mean_drag", "black", "-", "drag D (N)"),
                                          ("net_thrust", "tab:blue", "--", "T - D (N)")):
            ax.plot(st_grid, [r[key] for r in curve], style, color=colour, label=label, lw=1 if style == "--" else 1.5)
        ax.axhline(0.0, color="grey", lw=0.6)
        ax.axvline(0.4, color="grey", lw=0.6, ls=":")
        right = ax.twinx()
        right.plot(st_grid, eta, color="tab:red", label="efficiency η (right)")
        right.set_ylim(-1.0, 1.0)
        right.tick_params(axis="y", colors="tab:red")
        text = {k: f"= {best[k]:.2f}" if math.isfinite(best[k]) else f"> {wide[-1]:g}"
                for k in ("st_thrust_max", "st_net_thrust_max")}
        ax.set_title(f"αs = {alpha} rad (p = {math.pi / (2 * alpha):.2f}): max T at St {text['st_thrust_max']},\n"
                     f"max T - D at St {text['st_net_thrust_max']}, max η = {best['eta_max']:.2f} at "
                     f"St = {best['st_eta_max']:.2f}", fontsize=9)
        ax.set_xlabel(_ST_LABEL)
        ax.grid(True, alpha=0.3)
        if alpha == stall_angles[0]:
            handles = ax.get_legend_handles_labels()[0] + right.get_legend_handles_labels()[0]
            ax.legend(handles, [h.get_label() for h in handles], fontsize=8, loc="upper left")
    last, top, col = axes.flat[-1], wide[-1], lambda key: [s[key] for s in summary]  # noqa: E731
    last.plot(stall_angles, np.minimum(col("st_thrust_max"), top), "o-", color="tab:blue",
              label=f"model: St of max T (at {top:g}: none below)")
    last.plot(stall_angles, np.minimum(col("st_net_thrust_max"), top), "^-", color="tab:cyan",
              label="model: St of max T - D")
    last.plot([0.4, 0.8], [0.1, 0.4], "--", color="tab:blue", label="seed: max T at St ≈0.1 (0.4) → ≈0.4 (0.8)")
    last.plot(stall_angles, col("eta_max"), "s-", color="tab:red", label="model: max η")
    last.axhline(0.2, color="tab:red", ls="--", label="seed: max η ≈ 0.2")
    last.set(xlabel="stall angle αs (rad)", ylim=(-0.6, 1.1 * top), title="summary (St, or η)")
    last.grid(True, alpha=0.3)
    last.legend(fontsize=8, loc="upper left")
    figure.suptitle("Fig. 5: rigid bird-scale wing with drag (bird_scale_rigid), θ0 = 0.3, θA = 0.1, φA = 0.6, "
                    "V = 6 m/s; η = V (T - D) / ⟨P_net⟩ (η < 0: drag exceeds thrust)", fontsize=10)
    figure.tight_layout()
    _write(out, "fig5", figure, rows, extra={"fig5_summary.csv": csv_text({k: col(k) for k in summary[0]})})
    return "fig5: alpha_s " + ", ".join(f"{s['stall_angle']}: St_T {s['st_thrust_max']:.3f} St_(T-D) "
                                        f"{s['st_net_thrust_max']:.3f} eta_max {s['eta_max']:.3f}" for s in summary)


# ----------------------------------------------------------------------------- Fig. 6
def _orbit_row(evaluator: OrbitEvaluator, values: dict[str, float],
               w0: np.ndarray | None) -> tuple[dict, np.ndarray | None]:
    """Metrics and spectral radius at ``values``: from the neighbour's orbit ``w0``, else from
    rest (which may land on another periodic orbit: ``start`` says which); NaN if neither."""
    for label, start in (("warm", w0), ("cold", None)):
        if label == "warm" and w0 is None:
            continue
        try:
            metrics, orbit = evaluator(values, start)
        except RuntimeError:
            continue
        phi = monodromy_from_collocation(evaluator.model.ode, evaluator.nlp.transcription, orbit.w,
                                         orbit.parameters, 1.0 / values["kinematics.frequency"])
        radius = float(abs(floquet_multipliers(phi)[0][0])) if phi.size else 0.0
        return {**metrics, "spectral_radius": radius, "converged": True, "start": label}, orbit.w
    return {"converged": False, "spectral_radius": math.nan, "start": "failed"}, w0


def figure6(out: Path, frequencies: Sequence[float] | None = None,
            youngs_moduli: Sequence[float] = YOUNGS_MODULI, name: str = "fig6") -> str:
    """Lift, drag, thrust and spectral radius of the flexible wing against St, per E.

    Parameters
    ----------
    out : Path
        Output folder for ``fig6.png`` and ``fig6.csv``.
    frequencies : sequence of float, optional
        Flapping frequencies (Hz), default 2-8 Hz (swept downwards, each orbit from the last).
    youngs_moduli : sequence of float
        Young's moduli (Pa), one curve each; a rigid-wing reference curve is added (E = inf).
    name : str
        File stem of the outputs (``flapocp.studies.stability_map`` writes ``stability_map``).

    Returns
    -------
    str
        One-line summary.
    """
    f_grid = np.sort(np.asarray(frequencies if frequencies is not None else np.linspace(2.0, 8.0, 25)))[::-1]
    flexible = OrbitEvaluator(load_problem("bird_scale_flexible"))
    rigid = OrbitEvaluator(load_problem("bird_scale_rigid"))
    names = ("youngs_modulus", "frequency", "st", "mean_lift", "mean_drag", "mean_thrust", "efficiency",
             "spectral_radius", "stable", "converged", "start")
    rows, curves = [], {}
    for modulus in (*youngs_moduli, math.inf):
        w0, curve = None, []
        for f in f_grid:
            if math.isinf(modulus):
                row = {**rigid({"kinematics.frequency": f})[0], "spectral_radius": 0.0, "converged": True,
                       "start": "cold"}
            else:
                row, w0 = _orbit_row(flexible, {"kinematics.frequency": f, "structure.youngs_modulus": modulus}, w0)
            row.update(youngs_modulus=modulus, frequency=float(f), st=float(f) / _frequency(flexible.problem, 1.0),
                       stable=bool(row["spectral_radius"] < 1.0))
            curve.append({key: row.get(key, math.nan) for key in names})
        rows.extend(curve)
        curves[modulus] = curve[::-1]
    figure, axes = plt.subplots(2, 2, figsize=(12, 8.5), sharex=True)
    panels = (("mean_lift", "lift (N)"), ("mean_drag", "drag (N)"), ("mean_thrust", "thrust (N)"),
              ("spectral_radius", "Floquet spectral radius"))
    for ax, (key, label) in zip(axes.flat, panels):
        for modulus, curve in curves.items():
            st, y = np.array([r["st"] for r in curve]), np.array([r[key] for r in curve])
            stable = np.array([r["stable"] for r in curve])
            if math.isinf(modulus):
                if key != "spectral_radius":
                    ax.plot(st, y, "--", color="grey", label="rigid (bird_scale_rigid)")
                continue
            colour, text = _E_COLOURS.get(modulus), f"E = {modulus / 1e9:g} GPa"
            if key == "spectral_radius":
                ax.plot(st, y, ".-", color=colour, label=text)
                continue
            ax.plot(st, np.where(stable, y, np.nan), ".-", color=colour, lw=1.8, label=text)
            ax.plot(st[~stable], y[~stable], "o", color=colour, mfc="none", ms=4)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[1, 1].axhline(1.0, color="k", ls="--", lw=0.8)
    axes[1, 1].text(0.1, 1.02, "unstable above 1", fontsize=8, va="bottom")
    axes[0, 0].legend(fontsize=8)
    axes[1, 1].legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel(_ST_LABEL + f", f = {f_grid.min():g}-{f_grid.max():g} Hz")
    figure.suptitle("Fig. 6: flexible bird-scale wing (bird_scale_flexible), V = 6 m/s, αs = 0.7, θ0 = 0.3, "
                    "θA = 0.1\n"
                    "solid: stable orbit; hollow circles: dynamically unstable (ρ > 1), curve broken; "
                    "a lone dot: another periodic orbit, found from rest (CSV start = cold)", fontsize=10)
    figure.tight_layout()
    _write(out, name, figure, rows)
    parts = []
    for modulus, curve in curves.items():
        bad = [r["st"] for r in curve if r["converged"] and not r["stable"]]
        parts.append(("rigid" if math.isinf(modulus) else f"E {modulus / 1e9:g} GPa") + f": T_max {np.nanmax([r['mean_thrust'] for r in curve]):.3f} N, "
                     + (f"unstable St {min(bad):.3f}-{max(bad):.3f}" if bad else "stable"))
    return "fig6: " + "; ".join(parts)


BUILDERS: dict[str, Callable[[Path], str]] = {"fig3": figure3, "fig4": figure4, "fig5": figure5, "fig6": figure6}


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: build the selected figures, print one summary line per figure.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``): ``--out DIR``, ``--only fig3,fig5``.

    Returns
    -------
    int
        Exit code: 0 done, 2 bad arguments.
    """
    parser = argparse.ArgumentParser(prog="python -m flapocp.studies.figures",
                                     description="Regenerate the seed paper's Figs. 3-6 (PNG + CSV).")
    parser.add_argument("--out", type=Path, default=Path("results/figures"),
                        help="output folder (default: results/figures)")
    parser.add_argument("--only", default=",".join(FIGURES),
                        help="comma-separated subset of " + ",".join(FIGURES) + " (default: all)")
    args = parser.parse_args(argv)
    chosen = [name.strip() for name in args.only.split(",") if name.strip()]
    unknown = [name for name in chosen if name not in BUILDERS]
    if unknown or not chosen:
        print(f"error: --only: unknown figure {', '.join(unknown) or '(none)'} (allowed: {', '.join(FIGURES)})",
              file=sys.stderr)
        return 2
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    for name in chosen:
        start = time.perf_counter()
        summary = BUILDERS[name](args.out)
        print(f"{summary} [{args.out / name}.png, .csv; {time.perf_counter() - start:.1f} s]", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
