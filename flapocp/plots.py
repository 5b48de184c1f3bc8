"""Figures from result data (no CasADi): one flapping cycle, sweeps.

Matplotlib runs with the non-interactive Agg backend; every figure is saved atomically.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)

from flapocp.results import atomic_path  # noqa: E402


def save_figure(figure: "plt.Figure", path: Path) -> None:
    """Save through a temporary file and a rename (``results.atomic_path``), then close the figure."""
    try:
        # the temporary name keeps the real suffix: matplotlib picks the format from it
        with atomic_path(path, suffix=Path(path).suffix) as temp:
            figure.savefig(temp, dpi=120)
    finally:
        plt.close(figure)


def plot_cycle(columns: dict[str, list[float]], title: str, path: Path) -> None:
    """Root angles, tip deflection and twist, lift, thrust and power over one cycle."""
    tau = columns["tau"]
    figure, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    plunge = "heave" if "heave" in columns else "flap_angle"
    ax = axes[0, 0]
    ax.plot(tau, columns[plunge], label="heave (m)" if plunge == "heave" else "flap angle φ (rad)")
    ax.plot(tau, columns["pitch_angle_root"], label="root pitch θ (rad)")
    ax.set_title("root motion")
    ax = axes[0, 1]
    ax.plot(tau, columns["tip_deflection"], label="tip deflection w (m)")
    ax.plot(tau, columns["tip_twist"], label="tip twist ϑ (rad)")
    ax.set_title("elastic tip motion")
    ax = axes[1, 0]
    ax.plot(tau, columns["lift"], label="lift (N)")
    ax.plot(tau, columns["thrust"], label="thrust (N)")
    ax.plot(tau, columns["drag"], label="drag (N)")
    ax.set_title("forces (one wing)")
    ax = axes[1, 1]
    ax.plot(tau, columns["power"], label="input power (W)")
    ax.set_title("root input power")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("τ = f t")
    figure.suptitle(title)
    figure.tight_layout()
    save_figure(figure, path)


def _numbers(values: list) -> list[float]:
    return [float("nan") if value in ("", None) else float(value) for value in values]


def plot_sweep(columns: dict[str, list], parameter: str, title: str, path: Path) -> None:
    """Forces, power, efficiency and spectral radius along a sweep (failed points left out)."""
    x = _numbers(columns["value"])
    ok = [bool(flag) and flag != "False" for flag in columns.get("success", [True] * len(x))]

    def series(name: str) -> list[float]:
        values = _numbers(columns.get(name, [None] * len(x)))
        return [v if good else float("nan") for v, good in zip(values, ok)]

    figure, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for name in ("mean_lift", "mean_thrust", "mean_drag", "net_thrust"):
        axes[0, 0].plot(x, series(name), marker=".", label=f"{name} (N)")
    axes[0, 0].set_title("forces (one wing)")
    axes[0, 1].plot(x, series("mean_power"), marker=".", label="mean_power (W)")
    axes[0, 1].set_title("input power")
    axes[1, 0].plot(x, series("efficiency"), marker=".", label="efficiency")
    axes[1, 0].set_title("propulsive efficiency")
    axes[1, 1].plot(x, series("spectral_radius"), marker=".", label="spectral radius")
    axes[1, 1].axhline(1.0, color="k", lw=0.8, ls="--", label="stability limit")
    axes[1, 1].set_title("Floquet spectral radius")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel(parameter)
    figure.suptitle(title)
    figure.tight_layout()
    save_figure(figure, path)


def plot_front(columns: dict[str, list], first: str, second: str, title: str, path: Path) -> None:
    """The front M2 against M1: optimal points, dominated and failed ones, the knee."""
    m1, m2 = _numbers(columns[first]), _numbers(columns[second])
    success = [flag is True or flag == "True" for flag in columns["success"]]
    dominated = [flag is True or flag == "True" for flag in columns["dominated"]]
    knee = [flag is True or flag == "True" for flag in columns["knee"]]
    figure, ax = plt.subplots(figsize=(7, 5))
    good = [(a, b) for a, b, s, d in zip(m1, m2, success, dominated) if s and not d]
    if good:
        ax.plot(*zip(*good), "o-", label="Pareto-optimal points")
    worse = [(a, b) for a, b, s, d in zip(m1, m2, success, dominated) if s and d]
    if worse:
        ax.plot(*zip(*worse), "x", color="grey", label="dominated")
    failed = [(a, b) for a, b, s in zip(m1, m2, success) if not s and a == a and b == b]
    if failed:
        ax.plot(*zip(*failed), "s", mfc="none", color="red", label="solver failed")
    for a, b, k in zip(m1, m2, knee):
        if k:
            ax.plot([a], [b], "*", ms=16, color="orange", label="knee")
    ax.set_xlabel(first)
    ax.set_ylabel(second)
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(title)
    figure.tight_layout()
    save_figure(figure, path)
