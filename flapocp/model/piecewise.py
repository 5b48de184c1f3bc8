"""Numbers of collocated free kinematics (no CasADi): the piecewise-quadratic root angles of a
trajectory, their limits between the collocation points, and how far from a sinusoid they are.

On interval ``k`` (``tau_k = k / N``, length ``h = 1 / N``) the acceleration ``a_k`` is constant,
so with ``s = t - t_k`` the angle is exactly ``phi_k + rate_k s + a_k s^2 / 2`` and the rate
``rate_k + a_k s`` (:class:`~flapocp.spec.NodeTrajectory`, physical units). Every function works
on the motion the solver flies (:func:`flown`: the nodes rebuilt from the angles at ``tau = 0``
and the accelerations), so a hand-written trajectory whose lists disagree is read as evaluate
reads it. Extremes are therefore
known in closed form: rates at the nodes, angles at the nodes or at a vertex ``s* = -rate_k / a_k``
inside the interval, so :func:`limit_excess` is exact, not sampled.
``harmonic_content`` is defined as for the Fourier representation (:mod:`flapocp.model.fourier`):
the share of both angles' variance in harmonics k >= 2, here from the FFT of the exact angles on
:data:`~flapocp.model.fourier.FINE_GRID` points.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from flapocp.model.fourier import FINE_GRID
from flapocp.spec import NodeTrajectory


def _arrays(trajectory: NodeTrajectory, angle: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (np.asarray(getattr(trajectory, f"{angle}_angle")), np.asarray(getattr(trajectory, f"{angle}_rate")),
            np.asarray(getattr(trajectory, f"{angle}_acceleration")))


def flown(trajectory: NodeTrajectory, frequency: float) -> NodeTrajectory:
    """The motion the solver flies at ``frequency``: the trajectory's shape in ``tau`` (its rates and
    accelerations written at its own ``frequency``, else at this one) rebuilt from the angles at
    ``tau = 0`` and the accelerations, the rates at the start by periodicity (what the square orbit
    system solves, ``ocp.prescribed``). A trajectory read from a solution is returned as it is, to
    round-off."""
    n = trajectory.nodes
    scale = frequency / (trajectory.frequency or frequency)
    step = 1.0 / (n * frequency)
    out: dict[str, tuple[float, ...]] = {}
    for angle in ("flap", "pitch"):
        start, _, acceleration = _arrays(trajectory, angle)
        acceleration = acceleration * scale**2
        climb = step * np.concatenate([[0.0], np.cumsum(acceleration)[:-1]])  # rate_k - rate_0
        rate_0 = -(step * climb.sum() + 0.5 * step**2 * acceleration.sum()) / (n * step)
        rate = rate_0 + climb
        value = start[0] + np.concatenate([[0.0], np.cumsum(rate * step + 0.5 * acceleration * step**2)[:-1]])
        out[f"{angle}_angle"] = tuple(float(x) for x in value)
        out[f"{angle}_rate"] = tuple(float(x) for x in rate)
        out[f"{angle}_acceleration"] = tuple(float(x) for x in acceleration)
    return NodeTrajectory(**out, frequency=frequency)


def sample(trajectory: NodeTrajectory, frequency: float, tau: np.ndarray) -> dict[str, np.ndarray]:
    """Angles, rates and accelerations at ``tau`` in [0, 1) of the motion flown at ``frequency``
    (:func:`flown`), keyed as ``kinematics.limits`` keys them."""
    trajectory = flown(trajectory, frequency)
    n = trajectory.nodes
    tau = np.asarray(tau, dtype=float) % 1.0
    k = np.minimum((tau * n).astype(int), n - 1)
    s = (tau - k / n) / frequency  # seconds into interval k
    out = {}
    for angle in ("flap", "pitch"):
        value, rate, acceleration = _arrays(trajectory, angle)
        out[f"{angle}_angle"] = value[k] + rate[k] * s + 0.5 * acceleration[k] * s**2
        out[f"{angle}_rate"] = rate[k] + acceleration[k] * s
        out[f"{angle}_acceleration"] = acceleration[k]
    return out


def _extremes(trajectory: NodeTrajectory, frequency: float, angle: str) -> tuple[np.ndarray, np.ndarray]:
    """Per interval, the exact minimum and maximum of the angle (nodes and vertex) of a trajectory
    already :func:`flown` at ``frequency``."""
    value, rate, acceleration = _arrays(trajectory, angle)
    dt = 1.0 / (trajectory.nodes * frequency)
    end = value + rate * dt + 0.5 * acceleration * dt**2
    candidates = [value, end]
    with np.errstate(divide="ignore", invalid="ignore"):
        vertex = np.where(acceleration != 0, -rate / acceleration, -1.0)
    inside = (vertex > 0) & (vertex < dt)
    candidates.append(np.where(inside, value + rate * vertex + 0.5 * acceleration * vertex**2, value))
    stack = np.vstack(candidates)
    return stack.min(axis=0), stack.max(axis=0)


def limit_excess(trajectory: NodeTrajectory, frequency: float, limits: dict[str, tuple[float, float]]) -> float:
    """Largest violation of ``limits`` (``{key: (lower, upper)}`` as in ``kinematics.limits``)
    anywhere in the cycle, exactly, in the limit's unit (<= 0 when they hold)."""
    excess = []
    trajectory = flown(trajectory, frequency)
    for key, (lower, upper) in limits.items():
        angle, kind = key.split("_", 1)
        value, rate, acceleration = _arrays(trajectory, angle)
        if kind == "angle":
            low, high = _extremes(trajectory, frequency, angle)
        elif kind == "rate":
            dt = 1.0 / (trajectory.nodes * frequency)
            low, high = np.minimum(rate, rate + acceleration * dt), np.maximum(rate, rate + acceleration * dt)
        else:
            low, high = acceleration, acceleration
        excess += [float(np.max(lower - low)), float(np.max(high - upper))]
    return max(excess) if excess else 0.0


def collocated_metrics(trajectory: NodeTrajectory, frequency: float) -> dict[str, float]:
    """``peak_flap_angle`` (rad), ``pitch_range`` (rad) and ``harmonic_content`` (-), as
    :func:`flapocp.model.fourier.free_kinematics_metrics` defines them."""
    trajectory = flown(trajectory, frequency)
    flap_low, flap_high = _extremes(trajectory, frequency, "flap")
    pitch_low, pitch_high = _extremes(trajectory, frequency, "pitch")
    series = fourier_coefficients(trajectory, frequency, FINE_GRID // 2)
    power = sum(series[f"{angle}_{part}"] ** 2 for angle in ("flap", "pitch") for part in ("sin", "cos"))
    total = float(power.sum())
    return {
        "peak_flap_angle": float(max(-flap_low.min(), flap_high.max())),
        "pitch_range": float(pitch_high.max() - pitch_low.min()),
        "harmonic_content": float(power[1:].sum() / total) if total > 0 else 0.0,
    }


def _from_node_rates(starts: dict[str, float], rates: dict[str, np.ndarray], frequency: float) -> NodeTrajectory:
    """The motion with each angle's value ``starts[angle]`` at ``tau = 0`` and each interval's
    acceleration the mean ``(rate_{k+1} - rate_k) / dt`` of the periodic node rates ``rates[angle]``
    (``N`` entries), as it flies (:func:`flown`)."""
    out: dict[str, tuple[float, ...]] = {}
    for angle in ("flap", "pitch"):
        rate = np.asarray(rates[angle], dtype=float)
        acceleration = (np.roll(rate, -1) - rate) * rate.size * frequency
        out[f"{angle}_angle"] = (float(starts[angle]),) + (0.0,) * (rate.size - 1)  # rebuilt by flown
        out[f"{angle}_rate"] = tuple(float(x) for x in rate)
        out[f"{angle}_acceleration"] = tuple(float(x) for x in acceleration - acceleration.mean())
    return flown(NodeTrajectory(**out, frequency=frequency), frequency)


def resampled(trajectory: NodeTrajectory, frequency: float, intervals: int) -> NodeTrajectory:
    """The same motion at ``intervals`` nodes: the rates sampled exactly at the new nodes, each new
    interval's acceleration their mean (exact when ``intervals`` is a multiple of the nodes, as for
    the 2N check)."""
    trajectory = flown(trajectory, frequency)
    if intervals == trajectory.nodes:
        return trajectory
    exact = sample(trajectory, frequency, np.arange(intervals) / intervals)
    return _from_node_rates({angle: exact[f"{angle}_angle"][0] for angle in ("flap", "pitch")},
                            {angle: exact[f"{angle}_rate"] for angle in ("flap", "pitch")}, frequency)


def sampled_trajectory(intervals: int, frequency: float, flap: Callable[[np.ndarray], np.ndarray],
                       pitch: Callable[[np.ndarray], np.ndarray], step: float = 1e-6) -> NodeTrajectory:
    """A trajectory from two periodic functions of ``tau`` (numpy-vectorised): the angle at ``tau = 0``
    the function's, each interval's acceleration the mean of the function's (node rates by central
    differences of ``step`` in ``tau``), the other nodes as that motion flies them (within O(h^2) of
    the function's)."""
    tau = np.arange(intervals) / intervals
    angles = {"flap": flap, "pitch": pitch}
    return _from_node_rates({name: float(angle(np.zeros(1))[0]) for name, angle in angles.items()},
                            {name: frequency * (angle(tau + step) - angle(tau - step)) / (2 * step)
                             for name, angle in angles.items()}, frequency)


def fourier_coefficients(trajectory: NodeTrajectory, frequency: float, harmonics: int) -> dict[str, np.ndarray | float]:
    """The first ``harmonics`` Fourier coefficients of both angles (``flap_sin``, ``flap_cos``,
    ``pitch_mean``, ``pitch_sin``, ``pitch_cos``), from the FFT of the exact motion on
    :data:`~flapocp.model.fourier.FINE_GRID` points: a C1 piecewise quadratic's coefficients fall
    as ``k^-3``, so a few dozen harmonics carry it to ~1e-5 of its amplitude."""
    samples = sample(trajectory, frequency, np.arange(FINE_GRID) / FINE_GRID)
    out: dict[str, np.ndarray | float] = {}
    for angle in ("flap", "pitch"):
        spectrum = np.fft.rfft(samples[f"{angle}_angle"]) / FINE_GRID
        out[f"{angle}_sin"] = -2 * spectrum[1 : harmonics + 1].imag
        out[f"{angle}_cos"] = 2 * spectrum[1 : harmonics + 1].real
        out[f"{angle}_mean"] = float(spectrum[0].real)
    return out
