"""Prescribed root motion over one cycle, as functions of the scaled time tau = f t in [0, 1).

Harmonic flapping ``phi = phi_A sin(w t)``, feathering ``theta_root = theta_0 + theta_A sin(w t +
psi)``; ``heave`` replaces the flap angle by a uniform plunge ``h = h_A sin(w t)`` of every section
(2-D validation). Free kinematics in the Fourier representation (docs/problem-file.md):
``phi = sum_k s_k sin(2 pi k tau) + c_k cos(2 pi k tau)`` and ``theta = theta_m + sum_k (...)``,
k = 1..K; in the collocated representation the root motion is six states of the model
(:func:`collocated_root_motion`). Rates are per second (``d/dt = f d/dtau``).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapocp.spec import Kinematics


@dataclass(frozen=True)
class RootMotion:
    """Root coordinates (plunge-type, feathering) with first and second time derivatives."""

    #: (r_plunge, theta_root): flap angle (rad) or heave (m), and feathering angle (rad)
    position: ca.SX
    velocity: ca.SX
    acceleration: ca.SX


def harmonic_root_motion(
    tau: ca.SX,
    frequency: ca.SX,
    plunge_amplitude: ca.SX,
    pitch_mean: ca.SX,
    pitch_amplitude: ca.SX,
    phase: ca.SX,
) -> RootMotion:
    """Root motion for harmonic flap (or heave) and feathering.

    ``plunge_amplitude`` is ``phi_A`` (rad) for flapping, ``h_A`` (m) for heave: both enter
    as ``r_plunge = A sin(2 pi tau)``.
    """
    omega = 2 * ca.pi * frequency
    wt = 2 * ca.pi * tau
    position = ca.vertcat(
        plunge_amplitude * ca.sin(wt), pitch_mean + pitch_amplitude * ca.sin(wt + phase)
    )
    velocity = ca.vertcat(
        plunge_amplitude * omega * ca.cos(wt), pitch_amplitude * omega * ca.cos(wt + phase)
    )
    acceleration = ca.vertcat(
        -plunge_amplitude * omega**2 * ca.sin(wt),
        -pitch_amplitude * omega**2 * ca.sin(wt + phase),
    )
    return RootMotion(position=position, velocity=velocity, acceleration=acceleration)


@dataclass(frozen=True)
class FourierCoefficients:
    """One angle's series ``mean + sum_k sin_k sin(2 pi k tau) + cos_k cos(2 pi k tau)``."""

    mean: ca.SX
    #: s_1..s_K and c_1..c_K
    sin: tuple[ca.SX, ...]
    cos: tuple[ca.SX, ...]


def _series(tau: ca.SX, omega: ca.SX, series: FourierCoefficients) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Value, time rate and time acceleration of one Fourier series."""
    value, rate, acceleration = series.mean, 0, 0
    for k, (s_k, c_k) in enumerate(zip(series.sin, series.cos), start=1):
        angle = 2 * ca.pi * k * tau
        sin_k, cos_k = ca.sin(angle), ca.cos(angle)
        value += s_k * sin_k + c_k * cos_k
        rate += k * omega * (s_k * cos_k - c_k * sin_k)
        acceleration += -((k * omega) ** 2) * (s_k * sin_k + c_k * cos_k)
    return value, rate, acceleration


def fourier_root_motion(
    tau: ca.SX, frequency: ca.SX, flap: FourierCoefficients, pitch: FourierCoefficients
) -> RootMotion:
    """Root motion of free kinematics in the Fourier representation (the flap series has no mean)."""
    omega = 2 * ca.pi * frequency
    flap_motion, pitch_motion = _series(tau, omega, flap), _series(tau, omega, pitch)
    return RootMotion(
        position=ca.vertcat(flap_motion[0], pitch_motion[0]),
        velocity=ca.vertcat(flap_motion[1], pitch_motion[1]),
        acceleration=ca.vertcat(flap_motion[2], pitch_motion[2]),
    )


#: The root-motion states of collocated free kinematics, in order (per unit ``tau``: ``' = d/dtau``).
COLLOCATED_STATE_NAMES: tuple[str, ...] = (
    "kinematic flap angle",
    "kinematic flap angle tau-rate",
    "kinematic flap acceleration (control)",
    "kinematic pitch angle",
    "kinematic pitch angle tau-rate",
    "kinematic pitch acceleration (control)",
)
#: Positions of the controls among :data:`COLLOCATED_STATE_NAMES`.
COLLOCATED_CONTROLS: tuple[int, ...] = (2, 5)


def collocated_root_motion(states: ca.SX, frequency: ca.SX) -> tuple[RootMotion, ca.SX]:
    """Root motion of collocated free kinematics from its six states, and their rates per second.

    ``states = (phi, phi', a_phi, theta, theta', a_theta)`` with ``' = d/dtau``: the angles obey
    ``phi'' = a_phi`` with ``a`` constant on each collocation interval (its rate is zero; the
    transcription leaves its continuity free, so it is the interval's control). Working in
    ``tau`` keeps these equations linear and independent of the (free) frequency:
    ``dphi/dt = f phi'``, ``d2phi/dt2 = f^2 a_phi``.
    """
    phi, phi_tau, a_phi, theta, theta_tau, a_theta = (states[i] for i in range(6))
    motion = RootMotion(
        position=ca.vertcat(phi, theta),
        velocity=frequency * ca.vertcat(phi_tau, theta_tau),
        acceleration=frequency**2 * ca.vertcat(a_phi, a_theta),
    )
    rates = frequency * ca.vertcat(phi_tau, a_phi, 0, theta_tau, a_theta, 0)
    return motion, rates


def collocated_state_scale(limits: object) -> np.ndarray:
    """Nominal magnitudes of the six collocated states: half the flap limit and of the pitch
    interval's reach for the angles, times ``2 pi`` per derivative in ``tau`` (one sinusoid a cycle)."""
    flap = 0.5 * limits.flap_angle  # type: ignore[attr-defined]
    pitch = 0.5 * max(abs(x) for x in limits.pitch_angle)  # type: ignore[attr-defined]
    w = 2 * np.pi
    return np.array([flap, w * flap, w * w * flap, pitch, w * pitch, w * w * pitch])


def is_collocated(kin: Kinematics) -> bool:
    """Free kinematics whose root motion is states of the model (``representation: collocated``)."""
    return kin.type == "free" and kin.representation == "collocated"
