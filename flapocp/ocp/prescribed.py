"""Collocated free kinematics in the NLP: the root-motion states' rows and bounds.

The model (:func:`flapocp.model.kinematics.collocated_root_motion`) appends six states
``(phi, phi', a_phi, theta, theta', a_theta)`` (``' = d/dtau``) whose equations ``phi'' = a`` and
``a' = 0`` the collocation integrates exactly (piecewise-quadratic angles for degree >= 2). What
makes them a free trajectory is here, as bounds of rows and unknowns of the transcription:

- the continuity rows of the two ``a`` states are free (``-inf..inf``): ``a`` at the start of
  interval ``k`` is interval ``k``'s acceleration, a control;
- optimisation: the phase anchor ``phi(0) = 0``, ``phi'(0) >= 0`` fixes the time origin;
- the square orbit system (``evaluate``, the guess orbit, the check at the optimum): the
  accelerations and ``phi(0)``, ``theta(0)`` are fixed to a given trajectory; the two rate
  periodicity rows are then implied by the accelerations' zero sum, so they are freed (otherwise the
  system would be singular). The orbit's other kinematic unknowns follow from linear equations.

A trajectory here is a :class:`~flapocp.spec.NodeTrajectory`: angles (rad), rates (rad/s) and
accelerations (rad/s^2) at the interval starts ``tau_k = k / N``, physical units.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import casadi as ca
import numpy as np

from flapocp.model.dynamics import WingModel
from flapocp.model.kinematics import COLLOCATED_STATE_NAMES
from flapocp.model.piecewise import sample, sampled_trajectory
from flapocp.ocp.collocation import Transcription
from flapocp.spec import TRAJECTORY_KEYS, NodeTrajectory, Problem

#: The angle, tau-rate and control states of the flap and the pitch, by name.
_STATES = {angle: tuple(COLLOCATED_STATE_NAMES[3 * i + j] for j in range(3)) for i, angle in enumerate(("flap", "pitch"))}


def _continuity_row(transcription: Transcription, interval: int, state: int) -> int:
    """Residual row of interval ``interval``'s continuity condition of ``state``."""
    layout = transcription.layout
    nx, d, nq = layout.state_count, layout.degree, layout.quad_count
    return interval * (d * nx + nx + nq) + d * nx + state


def _start_entry(transcription: Transcription, interval: int, state: int) -> int:
    """Index in ``w`` of ``state`` at the start of interval ``interval``."""
    return interval * transcription.layout.block + state


def prescribed_row_bounds(model: WingModel, transcription: Transcription, lbg: np.ndarray, ubg: np.ndarray,
                          square: bool) -> None:
    """Free the controls' continuity rows (and, for the square system, the rate periodicity rows)
    in place."""
    n = transcription.layout.intervals
    rows = [_continuity_row(transcription, k, i) for k in range(n) for i in model.control_states]
    if square and model.prescribed_states:
        rows += [_continuity_row(transcription, n - 1, model.layout.index(rate)) for _, rate, _ in _STATES.values()]
    lbg[rows], ubg[rows] = -np.inf, np.inf


def _entry(model: WingModel, transcription: Transcription):
    """``entry(interval, state name)``: the kinematics hooks' index into ``w``."""
    return lambda interval, name: _start_entry(transcription, interval, model.layout.index(name))


def anchor_bounds(model: WingModel, transcription: Transcription, lbv: np.ndarray, ubv: np.ndarray) -> None:
    """The kinematics' time-origin anchor as bounds on ``w`` (in place; collocated: ``phi(0) = 0``,
    ``phi'(0) >= 0``; none for the other types)."""
    model.kinematics.anchor_bounds(_entry(model, transcription), lbv, ubv)


def default_trajectory(problem: Problem) -> NodeTrajectory:
    """The start of a collocated problem without a trajectory: flap ``L/2 sin(2 pi tau)`` (``L`` the
    flap limit), pitch about ``kinematics.pitch.mean`` when the file gives one (else the middle of
    its interval) leading by a quarter cycle with a quarter of the interval's width, at the guessed
    frequency; accelerations are each interval's mean (rates periodic)."""
    limits, n = problem.kinematics.limits, problem.discretization.intervals
    lo, hi = limits.pitch_angle
    mean = pitch_mean_guess(problem)
    return sampled_trajectory(n, problem.value("kinematics.frequency"),
                              lambda tau: 0.5 * limits.flap_angle * np.sin(2 * np.pi * tau),
                              lambda tau: mean + 0.25 * (hi - lo) * np.cos(2 * np.pi * tau))


def pitch_mean_guess(problem: Problem) -> float:
    """The pitch mean a collocated problem's start flies: ``kinematics.pitch.mean`` (a guess) when
    the file gives a nonzero one, else (0, the default) the middle of the pitch limits."""
    lo, hi = problem.kinematics.limits.pitch_angle
    return float(problem.kinematics.pitch.mean) if problem.kinematics.pitch.mean != 0.0 else 0.5 * (lo + hi)


def trajectory_of(problem: Problem) -> NodeTrajectory:
    """The problem's trajectory, or :func:`default_trajectory` when it gives none."""
    given = problem.kinematics.trajectory
    return given if given.given else default_trajectory(problem)


def fixed_motion_bounds(model: WingModel, transcription: Transcription, lbv: np.ndarray, ubv: np.ndarray,
                        trajectory: Callable[[], NodeTrajectory], frequency: float) -> None:
    """Fix the accelerations and ``phi(0)``, ``theta(0)`` of ``trajectory()`` on ``w``'s bounds (in place;
    scaled like the transcription's unknowns; a no-op for kinematics without motion states). The
    accelerations are per unit ``tau`` at the trajectory's own frequency (else ``frequency``): its
    shape in ``tau`` is what is flown."""
    scale = transcription.state_scale
    model.kinematics.fixed_motion_bounds(_entry(model, transcription), lambda name: scale[model.layout.index(name)],
                                         lbv, ubv, trajectory, frequency)


def fill_motion_states(model: WingModel, problem: Problem, tau: np.ndarray, states: np.ndarray) -> None:
    """Write the motion of :func:`trajectory_of` (flown at the problem's frequency, per unit ``tau``)
    into the motion states of ``states`` (unscaled, last axis the model's states, the other axes
    those of ``tau``), in place; a no-op without motion states. A start whose prescribed motion is
    zero but at its fixed entries is far from any orbit: from it the free-flight square system
    found a bird diving backwards (u -4.5 m/s) instead of the level cruise the same motion flies."""
    if not model.prescribed_states:
        return
    frequency = problem.value("kinematics.frequency")
    motion = sample(trajectory_of(problem), frequency, np.asarray(tau, dtype=float).ravel())
    for name, (angle, rate, control) in _STATES.items():
        for state, value in ((angle, motion[f"{name}_angle"]), (rate, motion[f"{name}_rate"] / frequency),
                             (control, motion[f"{name}_acceleration"] / frequency**2)):
            states[..., model.layout.index(state)] = value.reshape(np.shape(tau))


def trajectory_from_w(model: WingModel, transcription: Transcription, w: np.ndarray, frequency: float) -> NodeTrajectory:
    """The collocated trajectory (physical units) at the interval starts of a solved ``w``."""
    starts, _ = transcription.states(w)
    values = {}
    for name, states in _STATES.items():
        angle, rate, control = (model.layout.index(state) for state in states)
        # IPOPT may end an active +-pi/2 limit a hair outside: the spec's range is closed there
        values[f"{name}_angle"] = np.clip(starts[:, angle], -np.pi / 2, np.pi / 2)
        values[f"{name}_rate"] = frequency * starts[:, rate]
        acceleration = frequency**2 * starts[:, control]
        values[f"{name}_acceleration"] = acceleration - acceleration.mean()  # the zero sum to round-off
    return NodeTrajectory(**{key: tuple(float(x) for x in values[key]) for key in TRAJECTORY_KEYS},
                          frequency=frequency)


def with_trajectory(problem: Problem, trajectory: NodeTrajectory) -> Problem:
    """``problem`` carrying ``trajectory`` (its kinematics replaced; the problem re-validated)."""
    return replace(problem, kinematics=replace(problem.kinematics, trajectory=trajectory))


def first_harmonic_amplitude(model: WingModel, transcription: Transcription) -> ca.MX:
    """``sqrt(s_1^2 + c_1^2)`` of the collocated flap angle, ``s_1 = 2 int phi sin(2 pi tau) dtau``
    by the collocation quadrature (what the Fourier representation's ``flap.sin.1`` is under its
    anchor), as an expression of ``w``: the amplitude of the Strouhal numbers."""
    layout, scheme = transcription.layout, transcription.scheme
    state = model.layout.index(_STATES["flap"][0])
    blocks = ca.reshape(transcription.w, layout.block, layout.intervals)
    rows = [layout.state_count * (j + 1) + state for j in range(layout.degree)]
    phi = blocks[rows, :] * transcription.state_scale[state]  # (d, N)
    tau = transcription.collocation_times().T  # (d, N)
    weight = 2.0 * np.repeat(scheme.quadrature[:, None], layout.intervals, axis=1) / layout.intervals
    s_1 = ca.sum2(ca.sum1(phi * ca.DM(weight * np.sin(2 * np.pi * tau))))
    c_1 = ca.sum2(ca.sum1(phi * ca.DM(weight * np.cos(2 * np.pi * tau))))
    return ca.sqrt(s_1**2 + c_1**2)
