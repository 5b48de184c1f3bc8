"""Prescribed root motion over one cycle, as functions of the scaled time tau = f t in [0, 1).

DESIGN.md §1 and §5: harmonic flapping ``phi = phi_A sin(w t)``, feathering
``theta_root = theta_0 + theta_A sin(w t + psi)``; ``heave`` replaces the flap angle by a
uniform plunge ``h = h_A sin(w t)`` of every section (2-D validation). Rates are per second.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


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
