"""Numbers of free kinematics in the Fourier representation (no CasADi): the root angles of a
parameter vector on a fine grid, and how far from a sinusoid they are.

``harmonic_content`` is the share of the flap and pitch variance carried by harmonics k >= 2:
``sum_{k>=2} (s_k^2 + c_k^2) / sum_{k>=1} (s_k^2 + c_k^2)`` over both angles (each harmonic
contributes ``(s_k^2 + c_k^2) / 2`` to an angle's variance over a cycle); 0 for a sinusoid.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

#: Points per cycle of the grid on which peak_flap_angle and pitch_range are taken.
FINE_GRID = 2048


def coefficients(value: Callable[[str], float], angle: str, harmonics: int) -> tuple[np.ndarray, np.ndarray]:
    """``(s_1..s_K, c_1..c_K)`` of ``angle`` ("flap" or "pitch"), read by dotted path."""
    k_range = range(1, harmonics + 1)
    return (np.array([value(f"kinematics.{angle}.sin.{k}") for k in k_range]),
            np.array([value(f"kinematics.{angle}.cos.{k}") for k in k_range]))


def series(mean: float, sin: np.ndarray, cos: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``mean + sum_k sin_k sin(2 pi k tau) + cos_k cos(2 pi k tau)`` at ``tau``."""
    k = np.arange(1, len(sin) + 1)[:, None]
    angle = 2 * np.pi * k * np.asarray(tau)[None, :]
    return mean + sin @ np.sin(angle) + cos @ np.cos(angle)


def series_rate(sin: np.ndarray, cos: np.ndarray, tau: np.ndarray, frequency: float) -> np.ndarray:
    """Time derivative (per second) of :func:`series` at ``tau``."""
    k = np.arange(1, len(sin) + 1)[:, None]
    angle = 2 * np.pi * k * np.asarray(tau)[None, :]
    omega_k = 2 * np.pi * frequency * k
    return (sin[:, None] * omega_k * np.cos(angle) - cos[:, None] * omega_k * np.sin(angle)).sum(axis=0)


def series_acceleration(sin: np.ndarray, cos: np.ndarray, tau: np.ndarray, frequency: float) -> np.ndarray:
    """Second time derivative (per second squared) of :func:`series` at ``tau``."""
    k = np.arange(1, len(sin) + 1)[:, None]
    angle = 2 * np.pi * k * np.asarray(tau)[None, :]
    omega_k = 2 * np.pi * frequency * k
    return -(omega_k**2 * (sin[:, None] * np.sin(angle) + cos[:, None] * np.cos(angle))).sum(axis=0)


def angle_quantities(value: Callable[[str], float], harmonics: int, tau: np.ndarray) -> dict[str, np.ndarray]:
    """The root angles, their rates and accelerations at ``tau``, keyed as ``kinematics.limits`` keys them."""
    frequency = value("kinematics.frequency")
    flap_sin, flap_cos = coefficients(value, "flap", harmonics)
    pitch_sin, pitch_cos = coefficients(value, "pitch", harmonics)
    return {
        "flap_angle": series(0.0, flap_sin, flap_cos, tau),
        "pitch_angle": series(value("kinematics.pitch.mean"), pitch_sin, pitch_cos, tau),
        "flap_rate": series_rate(flap_sin, flap_cos, tau, frequency),
        "pitch_rate": series_rate(pitch_sin, pitch_cos, tau, frequency),
        "flap_acceleration": series_acceleration(flap_sin, flap_cos, tau, frequency),
        "pitch_acceleration": series_acceleration(pitch_sin, pitch_cos, tau, frequency),
    }


def limit_margins(value: Callable[[str], float], harmonics: int, limits: dict[str, tuple[float, float]],
                  tau: np.ndarray) -> np.ndarray:
    """``quantity - lower`` and ``upper - quantity`` of every limit at ``tau`` (>= 0 when it holds)."""
    quantity = angle_quantities(value, harmonics, tau)
    return np.concatenate([np.concatenate([quantity[key] - lower, upper - quantity[key]])
                           for key, (lower, upper) in limits.items()] or [np.zeros(0)])


def limit_excess(value: Callable[[str], float], harmonics: int, limits: dict[str, tuple[float, float]]) -> float:
    """Largest violation of the pointwise ``limits`` (``{key: (lower, upper)}``, keys as in
    ``kinematics.limits``) on the fine grid, in the limit's unit (<= 0 when they hold)."""
    margins = limit_margins(value, harmonics, limits, np.arange(FINE_GRID) / FINE_GRID)
    return float(-np.min(margins)) if margins.size else 0.0


def free_kinematics_metrics(value: Callable[[str], float], harmonics: int) -> dict[str, float]:
    """``peak_flap_angle`` (rad), ``pitch_range`` (rad) and ``harmonic_content`` (-)."""
    quantity = angle_quantities(value, harmonics, np.arange(FINE_GRID) / FINE_GRID)
    flap, pitch = quantity["flap_angle"], quantity["pitch_angle"]
    power = sum(c**2 for angle in ("flap", "pitch") for c in coefficients(value, angle, harmonics))
    total = float(np.sum(power))
    return {
        "peak_flap_angle": float(np.max(np.abs(flap))),
        "pitch_range": float(np.max(pitch) - np.min(pitch)),
        "harmonic_content": float(np.sum(power[1:]) / total) if total > 0 else 0.0,
    }


def kinematics_document(value: Callable[[str], float], harmonics: int) -> dict:
    """The optimum in the problem file's own form (every value a plain Python number): paste it
    back as ``kinematics`` to replay it with ``flapocp evaluate``."""
    flap_sin, flap_cos = coefficients(value, "flap", harmonics)
    pitch_sin, pitch_cos = coefficients(value, "pitch", harmonics)
    return plain_numbers({
        "type": "free",
        "representation": "fourier",
        "harmonics": harmonics,
        "frequency": value("kinematics.frequency"),
        "flap": {"sin": flap_sin, "cos": flap_cos},
        "pitch": {"mean": value("kinematics.pitch.mean"), "sin": pitch_sin, "cos": pitch_cos},
    })


def plain_numbers(value: Any) -> Any:
    """``value`` with every NumPy number or array inside (dicts, lists, tuples) as Python floats,
    ints and lists, so that ``yaml.safe_dump`` and ``json.dumps`` write it."""
    # the parameter vector's entries are numpy.float64: safe_dump refuses them, and a solution's
    # kinematics block is meant to be pasted into a problem file
    if isinstance(value, dict):
        return {k: plain_numbers(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [plain_numbers(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return value
