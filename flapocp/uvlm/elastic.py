"""A flexible wing's periodic orbit as smooth functions of time, for the UVLM to replay.

flapocp's flexible wing moves as (docs/theory.md §2, seed eq. 1) ``ξ(y, t) = y φ(t) + w(y, t)``
(positive down) and ``θ(y, t) = θ_root(t) + ϑ(y, t)`` (positive nose up), with the bending
``w = Σ W_i(y) q_bi(t)`` and the elastic twist ``ϑ = Σ T_j(y) q_tj(t)`` on the clamped-free
assumed modes of :mod:`flapocp.model.structure` (unit tip value, so ``q`` is a tip deflection
in m or a tip twist in rad). flapocp's evaluate/solve reports the modal amplitudes and rates on
its collocation grid (``Solution.trajectories``: ``bending_1``, ..., ``torsion_1_rate``).

:func:`elastic_orbit` fits each amplitude with a Fourier series in τ = f t by least squares on
that (non-uniform) grid, so the UVLM can ask for the motion at any time. :class:`ElasticOrbit`
then gives ``w``, ``ϑ``, their rates, and the power the structure itself takes from the root:
``P_struct = ṙᵀ (M r̈ + C ṙ + K r)`` over all generalised coordinates ``r = (φ, θ_root, q)``
(the time derivative of the wing's kinetic and strain energy plus the modal damping's
dissipation). The root actuators deliver ``P = P_struct + P_air``, ``P_air`` the power the
moving wing gives to the air; over a period ``⟨P_struct⟩ = ⟨q̇ᵀ C q̇⟩`` (the dissipation).

numpy only; the orbit itself is the caller's (``flapocp.evaluate`` of the problem: flapocp.uvlm
sits below flapocp.api in the import layers, pyproject's importlinter contract).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from flapocp.model import fourier
from flapocp.model.section import section_properties
from flapocp.model.structure import bending_shapes, structural_matrices, torsion_shapes
from flapocp.spec import Problem
from flapocp.uvlm.kinematics import RootKinematics

__all__ = ["ElasticOrbit", "elastic_orbit", "ORBIT_HARMONICS", "rigid_orbit"]

#: Harmonics of the Fourier fit of each modal amplitude. The orbits here are dominated by the
#: first few; measured on bird_scale_flexible (40 intervals of degree 5), 24 harmonics fit the
#: grid values to 1e-7 of the amplitude's range (``ElasticOrbit.fit_residual``).
ORBIT_HARMONICS = 24


@dataclass(frozen=True)
class ElasticOrbit:
    """The modal amplitudes as Fourier series in τ (``mean + Σ s_k sin 2πkτ + c_k cos 2πkτ``).

    Attributes
    ----------
    frequency : float
        f (Hz).
    semi_span : float
        b (m).
    mean, sin, cos : numpy.ndarray
        Per coordinate (the bending modes first, then torsion): means ``(n,)`` and
        coefficients ``(n, K)`` (m for bending, rad for torsion).
    bending_modes, torsion_modes : int
        How many of each.
    fit_residual : float
        Largest misfit at the orbit's grid points relative to the amplitude's range, over the
        coordinates (0 for a rigid orbit).
    """

    frequency: float
    semi_span: float
    mean: np.ndarray
    sin: np.ndarray
    cos: np.ndarray
    bending_modes: int
    torsion_modes: int
    fit_residual: float = 0.0

    def modal(self, tau: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Amplitudes (derivative 0), rates (1, per s) or accelerations (2) at ``tau``: ``(n, len(tau))``."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        rows = []
        for mean, s, c in zip(self.mean, self.sin, self.cos):
            if derivative == 0:
                rows.append(fourier.series(mean, s, c, tau))
            elif derivative == 1:
                rows.append(fourier.series_rate(s, c, tau, self.frequency))
            else:
                rows.append(fourier.series_acceleration(s, c, tau, self.frequency))
        return np.array(rows).reshape(len(self.mean), tau.size)

    def shapes(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bending shapes ``(nb, len(y))`` and torsion shapes ``(nt, len(y))`` at span stations ``y``."""
        y = np.atleast_1d(np.asarray(y, dtype=float))
        bending = bending_shapes(y, self.semi_span, self.bending_modes)[0] if self.bending_modes else np.zeros((0, y.size))
        torsion = torsion_shapes(y, self.semi_span, self.torsion_modes)[0] if self.torsion_modes else np.zeros((0, y.size))
        return bending, torsion

    def deflection_twist(self, y: np.ndarray, tau: np.ndarray, derivative: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """``w(y, τ)`` (m, positive down) and ``ϑ(y, τ)`` (rad, nose up), each ``(len(y), len(tau))``;
        ``derivative`` 1 gives their rates."""
        bending, torsion = self.shapes(y)
        q = self.modal(tau, derivative)
        nb = self.bending_modes
        return bending.T @ q[:nb], torsion.T @ q[nb:]


def rigid_orbit(problem: Problem, frequency: float) -> ElasticOrbit:
    """An orbit with every modal amplitude 0 (the flexible replay of a rigid wing, for checks)."""
    nb, nt = problem.structure.bending_modes, problem.structure.torsion_modes
    n = nb + nt
    return ElasticOrbit(frequency, problem.wing.semi_span, np.zeros(n), np.zeros((n, 1)), np.zeros((n, 1)), nb, nt)


def _names(bending_modes: int, torsion_modes: int) -> list[str]:
    return [f"bending_{i}" for i in range(1, bending_modes + 1)] + [f"torsion_{j}" for j in range(1, torsion_modes + 1)]


def _fit(tau: np.ndarray, values: np.ndarray, harmonics: int) -> tuple[float, np.ndarray, np.ndarray, float]:
    """Least-squares Fourier series of ``values(tau)``: mean, sin, cos and the relative misfit."""
    k = np.arange(1, harmonics + 1)[None, :]
    angle = 2 * np.pi * k * tau[:, None]
    basis = np.hstack([np.ones((tau.size, 1)), np.sin(angle), np.cos(angle)])
    coefficients, *_ = np.linalg.lstsq(basis, values, rcond=None)
    misfit = float(np.max(np.abs(basis @ coefficients - values)))
    scale = float(np.ptp(values)) or 1.0
    return float(coefficients[0]), coefficients[1:harmonics + 1], coefficients[harmonics + 1:], misfit / scale


def elastic_orbit(problem: Problem, trajectories: Mapping[str, Sequence[float]], frequency: float,
                  harmonics: int = ORBIT_HARMONICS) -> ElasticOrbit:
    """The modal amplitudes of a flexible orbit (``Solution.trajectories``) as Fourier series.

    Parameters
    ----------
    problem : Problem
        The flexible problem the orbit belongs to (its wing and mode counts).
    trajectories : mapping
        ``tau`` and ``bending_i``, ``torsion_j`` over one period (``tau`` in [0, 1]; a point at
        τ = 1 repeats τ = 0 and is left out).
    frequency : float
        f (Hz).
    harmonics : int
        Harmonics per amplitude; the grid must hold more than ``2 harmonics + 1`` points.
    """
    nb, nt = problem.structure.bending_modes, problem.structure.torsion_modes
    tau = np.asarray(trajectories["tau"], dtype=float)
    keep = tau < 1.0 - 1e-12
    if np.count_nonzero(keep) <= 2 * harmonics + 1:
        raise ValueError(f"{np.count_nonzero(keep)} orbit points cannot carry {harmonics} harmonics")
    means, sins, coss, residual = [], [], [], 0.0
    for name in _names(nb, nt):
        mean, s, c, misfit = _fit(tau[keep], np.asarray(trajectories[name], dtype=float)[keep], harmonics)
        means.append(mean)
        sins.append(s)
        coss.append(c)
        residual = max(residual, misfit)
    return ElasticOrbit(frequency, problem.wing.semi_span, np.array(means), np.array(sins), np.array(coss), nb, nt,
                        fit_residual=residual)


def _coordinates(kinematics: RootKinematics, orbit: ElasticOrbit, tau: np.ndarray, derivative: int) -> np.ndarray:
    """``r = (φ, θ_root, q)`` or its time derivatives at ``tau``: ``(2 + n, len(tau))``."""
    k = kinematics
    if derivative == 0:
        root = [fourier.series(k.flap_mean, k.flap_sin, k.flap_cos, tau),
                fourier.series(k.pitch_mean, k.pitch_sin, k.pitch_cos, tau)]
    elif derivative == 1:
        root = [fourier.series_rate(k.flap_sin, k.flap_cos, tau, k.frequency),
                fourier.series_rate(k.pitch_sin, k.pitch_cos, tau, k.frequency)]
    else:
        root = [fourier.series_acceleration(k.flap_sin, k.flap_cos, tau, k.frequency),
                fourier.series_acceleration(k.pitch_sin, k.pitch_cos, tau, k.frequency)]
    return np.vstack([np.array(root), orbit.modal(tau, derivative)])


def structural_power(problem: Problem, kinematics: RootKinematics, orbit: ElasticOrbit,
                     tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``P_struct(τ) = ṙᵀ (M r̈ + C ṙ + K r)`` and the dissipation ``q̇ᵀ C q̇`` (W) at ``tau``.

    The structure's matrices are flapocp's own (:func:`flapocp.model.structure.structural_matrices`
    at the problem's Young's modulus): ``P_struct`` is what the root delivers to the wing's mass and
    spring beyond what reaches the air.
    """
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    structure = problem.structure
    mats = structural_matrices(section_properties(problem.wing, structure), problem.wing.semi_span,
                               structure.bending_modes, structure.torsion_modes, structure.damping_ratio)
    youngs = problem.value("structure.youngs_modulus")
    r, rate, acceleration = (_coordinates(kinematics, orbit, tau, d) for d in (0, 1, 2))
    damping = np.sqrt(youngs) * mats.damping_per_sqrt_e
    elastic_force = youngs * mats.stiffness_per_e @ r[2:] + damping @ rate[2:]
    generalised = mats.mass @ acceleration
    generalised[2:] += elastic_force
    dissipation = np.einsum("it,ij,jt->t", rate[2:], damping, rate[2:])
    return np.einsum("it,it->t", rate, generalised), dissipation
