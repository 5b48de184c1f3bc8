"""The power a deforming wing gives to the air, from PteraSoftware's panel loads and motion.

A rigid wing's root power is ``−ω · M_P`` (:mod:`flapocp.uvlm.run`). A flexible wing's panels
each move their own way, so its aerodynamic power is summed over the panels:

    P_air = Σ_k  F_k · v_k + (M_k − c_k × F_k) · ω_k

with ``F_k``, ``M_k`` Ptera's panel force and moment (about the CG), ``c_k`` the mean of the
panel's corners, ``v_k`` its velocity and ``ω_k`` the panel's angular velocity. The velocities
are those of the corners *Ptera moved*: over one period of steps the prescribed geometry is
periodic, so each corner's velocity is its spectral (FFT) time derivative, exact for a motion
band-limited below half the steps per period. ``ω_k`` is the least-squares rigid rotation of the
four corners, ``A ω = Σ d_j × (u_j − ū)`` with ``A = Σ (|d_j|² I − d_j d_jᵀ)``, ``d_j`` the
corners about their mean; it is exact for a rigid panel, so on a rigid wing the sum equals
``−ω · M_P`` (``tests/uvlm``). The sign: Ptera's loads act on the wing, so the power the wing
gives to the air is ``−Σ (...)``, returned here as positive when the air takes energy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["panel_power", "spectral_rate", "CORNERS"]

#: Ptera's panel corner points, in the first airplane's geometry axes about its CG.
CORNERS = ("Frpp_GP1_CgP1", "Flpp_GP1_CgP1", "Blpp_GP1_CgP1", "Brpp_GP1_CgP1")


def spectral_rate(values: np.ndarray, delta_time: float) -> np.ndarray:
    """Time derivative of samples over exactly one period (axis 0), by FFT (the Nyquist term dropped)."""
    steps = values.shape[0]
    frequencies = np.fft.fftfreq(steps, d=delta_time)
    factor = 2j * np.pi * frequencies
    if steps % 2 == 0:
        factor[steps // 2] = 0.0
    spectrum = np.fft.fft(values, axis=0)
    return np.real(np.fft.ifft(factor.reshape((-1,) + (1,) * (values.ndim - 1)) * spectrum, axis=0))


def _panel_arrays(wing: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Corners ``(n, 4, 3)``, forces ``(n, 3)`` and moments ``(n, 3)`` of a wing's panels."""
    panels = np.ravel(wing.panels)
    corners = np.array([[getattr(p, name) for name in CORNERS] for p in panels])
    return corners, np.array([p.forces_GP1 for p in panels]), np.array([p.moments_GP1_CgP1 for p in panels])


def _angular_velocity(corners: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Least-squares rigid rotation rate of each panel's corners: ``(..., 4, 3)`` → ``(..., 3)``."""
    d = corners - corners.mean(axis=-2, keepdims=True)
    u = rates - rates.mean(axis=-2, keepdims=True)
    squared = np.einsum("...ji,...ji->...", d, d)
    a = squared[..., None, None] * np.eye(3) - np.einsum("...ji,...jk->...ik", d, d)
    b = np.cross(d, u).sum(axis=-2)
    return np.linalg.solve(a, b[..., None])[..., 0]


def panel_power(steps: list[Any], delta_time: float, wing_index: int = 0) -> np.ndarray:
    """``P_air`` (W) of one wing at each of ``steps`` (Ptera's solved steady problems of exactly one period).

    Parameters
    ----------
    steps : list
        The solved problems of one full period, in order.
    delta_time : float
        Time step (s).
    wing_index : int
        Which of the airplane's wings (0: the starboard half).
    """
    data = [_panel_arrays(problem.airplanes[0].wings[wing_index]) for problem in steps]
    corners = np.array([d[0] for d in data])
    forces = np.array([d[1] for d in data])
    moments = np.array([d[2] for d in data])
    rates = spectral_rate(corners, delta_time)
    centre, velocity = corners.mean(axis=-2), rates.mean(axis=-2)
    omega = _angular_velocity(corners, rates)
    own_moment = moments - np.cross(centre, forces)
    on_wing = np.einsum("tni,tni->t", forces, velocity) + np.einsum("tni,tni->t", own_moment, omega)
    return -on_wing
