"""Figures from result data (no CasADi): one flapping cycle, sweeps.

Matplotlib runs with the non-interactive Agg backend; every figure is saved atomically.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)


def save_figure(figure: "plt.Figure", path: Path) -> None:
    """Save through a temporary file and a rename, then close the figure."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(handle)
    try:
        figure.savefig(temp, dpi=120)
        os.replace(temp, path)
    finally:
        plt.close(figure)
        if os.path.exists(temp):
            os.unlink(temp)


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
