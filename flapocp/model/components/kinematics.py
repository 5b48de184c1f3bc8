"""The kinematics components: the root motion, and the hooks the NLP asks instead of ``if`` chains.

One class per kinematics type, built from the ``kinematics`` section alone
(:func:`kinematics_component`):

- :class:`HarmonicKinematics` (``harmonic``: flapping about the root), :class:`HeaveKinematics`
  (``heave``: a 2-D plunge of every section),
  :class:`FourierKinematics` (``free``, ``representation: fourier``): the root motion a function of
  ``tau`` and the parameters, no states;
- :class:`CollocatedKinematics` (``free``, ``representation: collocated``): the root motion is six
  states of the model (the last block of ``x``), two of them controls.

Every class declares the same parameters (every kinematics leaf that may be a decision variable,
:data:`KINEMATICS_PARAMETERS`), so ``p`` keeps one meaning whatever the type. The NLP hooks
(:meth:`anchor_bounds`, :meth:`fixed_motion_bounds`, :attr:`strouhal_amplitude`,
:meth:`angle_limits`) are what ocp/ asks; a type without the feature answers with a no-op.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, ClassVar

import casadi as ca
import numpy as np

from flapocp.model.components.base import StateBlock
from flapocp.model.kinematics import (
    COLLOCATED_CONTROLS,
    COLLOCATED_STATE_NAMES,
    RootMotion,
    collocated_root_motion,
    FourierCoefficients,
    collocated_state_scale,
    fourier_root_motion,
    harmonic_root_motion,
)
from flapocp.spec import FOURIER_PATHS, Bounded, Kinematics, NodeTrajectory

#: Every kinematics leaf that may be an entry of ``p``: the harmonic ones, then the Fourier series'.
KINEMATICS_PARAMETERS: tuple[str, ...] = (
    "kinematics.frequency",
    "kinematics.flap_amplitude",
    "kinematics.heave_amplitude",
    "kinematics.pitch_mean",
    "kinematics.pitch_amplitude",
    "kinematics.phase",
    *FOURIER_PATHS,
)

#: ``entry(interval, state_name)``: the index in the NLP's orbit unknowns of that state at the start
#: of that collocation interval (ocp/ passes it; the model knows no transcription).
StartEntry = Callable[[int, str], int]


@dataclass(frozen=True)
class HarmonicKinematics:
    """``harmonic`` root motion: flap ``phi_A sin(w t)`` and feathering ``theta_0 + theta_A sin(w t + psi)``."""

    spec: Kinematics
    name: ClassVar[str] = "kinematics"
    parameters: ClassVar[tuple[str, ...]] = KINEMATICS_PARAMETERS
    #: whether the motion is itself optimised under angle limits (free kinematics)
    free: ClassVar[bool] = False
    #: ``"flap"`` (rotation about the root) or ``"heave"`` (every section plunges alike)
    plunge_shape: ClassVar[str] = "flap"
    #: trajectories.csv's columns of the plunge coordinate and of its root load
    plunge_columns: ClassVar[tuple[str, str]] = ("flap_angle", "flap_moment")
    #: the parameter of the plunge coordinate's amplitude
    plunge_amplitude: ClassVar[str] = "kinematics.flap_amplitude"
    #: whether the root carries a flap (bending) moment: root stress and tip metrics exist
    root_bending: ClassVar[bool] = True

    @classmethod
    def from_spec(cls, kinematics: Kinematics) -> HarmonicKinematics:
        """The component of the ``kinematics`` section."""
        return cls(spec=kinematics)

    def value(self, name: str) -> float:
        """The number (a variable's guess) of the kinematics leaf ``"kinematics.<name>"``."""
        v = getattr(self.spec, name)
        return v.guess if isinstance(v, Bounded) else float(v)

    def states(self) -> StateBlock:
        """No states: the motion is a function of ``tau``."""
        return StateBlock(owner=self.name)

    def root_motion(self, x_block: ca.SX, par: dict, tau: ca.SX) -> tuple[RootMotion, ca.SX]:
        """The root motion and the rates of the block's states (none)."""
        root = harmonic_root_motion(tau, par["kinematics.frequency"], par[self.plunge_amplitude], par["kinematics.pitch_mean"],
                                    par["kinematics.pitch_amplitude"], par["kinematics.phase"])
        return root, ca.SX(0, 1)

    def lift_projection(self, root: RootMotion) -> ca.SX | float:
        """Factor from the strips' normal force to the vertical force: ``cos(phi)`` of the flapping wing."""
        return ca.cos(root.position[0])

    def nominal_plunge_rate(self, y: np.ndarray) -> np.ndarray:
        """The guess's largest plunge velocity (m/s) at span stations ``y``: the lag states' scale.
        It reads the harmonic amplitudes for every type (a scale for the NLP only)."""
        omega = 2 * np.pi * self.value("frequency")
        return y * self.value("flap_amplitude") * omega

    def nominal_pitch_reach(self) -> float:
        """``|theta_0| + theta_A`` of the harmonic leaves: the lag states' scale."""
        return abs(self.value("pitch_mean")) + self.value("pitch_amplitude")

    @property
    def strouhal_amplitude(self) -> str | None:
        """The parameter the Strouhal numbers take as the flap amplitude (``None``: from the states)."""
        return "kinematics.flap_amplitude"

    def strouhal(self, frequency, amplitude, semi_span: float, airspeed) -> tuple[object, object]:
        """``(f A b / V, A_tip)``: the Strouhal number of the flap amplitude ``amplitude`` and the
        peak-to-peak tip excursion ``2 b sin A`` (Taylor, Nudds & Thomas 2003)."""
        return frequency * amplitude * semi_span / airspeed, 2 * semi_span * ca.sin(amplitude)

    def angle_limits(self) -> dict[str, tuple[float, float]]:
        """``kinematics.limits`` as ``(lower, upper)`` per bounded quantity (free kinematics only)."""
        return {}

    def anchor_bounds(self, entry: StartEntry, lbv: np.ndarray, ubv: np.ndarray) -> None:
        """The time origin's anchor on the NLP's bounds (in place): none without motion states."""

    def fixed_motion_bounds(self, entry: StartEntry, scale: Callable[[str], float], lbv: np.ndarray, ubv: np.ndarray,
                            trajectory: Callable[[], NodeTrajectory], frequency: float) -> None:
        """Fix the motion states to ``trajectory()`` for the square orbit system: none to fix."""


@dataclass(frozen=True)
class HeaveKinematics(HarmonicKinematics):
    """``heave``: the uniform plunge ``h_A sin(w t)`` of every section (2-D validation) and feathering."""

    plunge_shape: ClassVar[str] = "heave"
    plunge_columns: ClassVar[tuple[str, str]] = ("heave", "heave_force")
    plunge_amplitude: ClassVar[str] = "kinematics.heave_amplitude"
    root_bending: ClassVar[bool] = False

    def lift_projection(self, root: RootMotion) -> ca.SX | float:
        """1: a heaving wing's normal force is vertical."""
        return 1.0

    def nominal_plunge_rate(self, y: np.ndarray) -> np.ndarray:
        """The guess's plunge velocity amplitude ``h_A omega``, alike at every station."""
        omega = 2 * np.pi * self.value("frequency")
        return np.full(y.size, self.value("heave_amplitude") * omega)

    @property
    def strouhal_amplitude(self) -> str | None:
        """The heave amplitude ``h_A``."""
        return "kinematics.heave_amplitude"

    def strouhal(self, frequency, amplitude, semi_span: float, airspeed) -> tuple[object, object]:
        """``(f h_A / V, 2 h_A)``."""
        return frequency * amplitude / airspeed, 2 * amplitude


@dataclass(frozen=True)
class FourierKinematics(HarmonicKinematics):
    """``free`` kinematics in the Fourier representation: flap and pitch series in ``tau``."""

    free: ClassVar[bool] = True

    def root_motion(self, x_block: ca.SX, par: dict, tau: ca.SX) -> tuple[RootMotion, ca.SX]:
        """The flap series (no mean) and the pitch series about ``kinematics.pitch.mean``; no states."""
        def series(angle: str, mean: ca.SX) -> FourierCoefficients:
            k_range = range(1, self.spec.harmonics + 1)
            return FourierCoefficients(mean=mean, sin=tuple(par[f"kinematics.{angle}.sin.{k}"] for k in k_range),
                                       cos=tuple(par[f"kinematics.{angle}.cos.{k}"] for k in k_range))

        root = fourier_root_motion(tau, par["kinematics.frequency"], series("flap", ca.SX(0)),
                                   series("pitch", par["kinematics.pitch.mean"]))
        return root, ca.SX(0, 1)

    @property
    def strouhal_amplitude(self) -> str | None:
        """The first harmonic's sine coefficient (the phase anchor makes ``flap.cos.1`` zero)."""
        return "kinematics.flap.sin.1"

    def angle_limits(self) -> dict[str, tuple[float, float]]:
        """``kinematics.limits`` as ``(lower, upper)``: flap, pitch and any bounded rate or acceleration."""
        limits = self.spec.limits
        out = {"flap_angle": (-limits.flap_angle, limits.flap_angle), "pitch_angle": tuple(limits.pitch_angle)}
        for key in ("flap_rate", "pitch_rate", "flap_acceleration", "pitch_acceleration"):
            value = getattr(limits, key)
            if value is not None:
                out[key] = (-value, value)
        return out


#: Names of the angle, tau-rate and control states of the flap and the pitch.
_ANGLES = {angle: tuple(COLLOCATED_STATE_NAMES[3 * i + j] for j in range(3)) for i, angle in enumerate(("flap", "pitch"))}


@dataclass(frozen=True)
class CollocatedKinematics(FourierKinematics):
    """``free`` kinematics, ``representation: collocated``: six states ``(phi, phi', a_phi, theta,
    theta', a_theta)`` (``' = d/dtau``), the accelerations held on each interval (controls)."""

    def states(self) -> StateBlock:
        """The six root-motion states, prescribed (no Floquet multipliers of the wing)."""
        return StateBlock(owner=self.name, names=COLLOCATED_STATE_NAMES, scale=collocated_state_scale(self.spec.limits),
                          modes=COLLOCATED_STATE_NAMES, controls=COLLOCATED_CONTROLS, prescribed=True)

    def root_motion(self, x_block: ca.SX, par: dict, tau: ca.SX) -> tuple[RootMotion, ca.SX]:
        """The root motion from the block's states, and their rates per second."""
        return collocated_root_motion(x_block, par["kinematics.frequency"])

    @property
    def strouhal_amplitude(self) -> str | None:
        """``None``: the first harmonic's amplitude of the flap states (ocp/prescribed.py forms it)."""
        return None

    def anchor_bounds(self, entry: StartEntry, lbv: np.ndarray, ubv: np.ndarray) -> None:
        """The phase anchor ``phi(0) = 0``, ``phi'(0) >= 0`` (in place)."""
        angle, rate, _ = _ANGLES["flap"]
        lbv[entry(0, angle)] = ubv[entry(0, angle)] = 0.0
        lbv[entry(0, rate)] = 0.0

    def fixed_motion_bounds(self, entry: StartEntry, scale: Callable[[str], float], lbv: np.ndarray, ubv: np.ndarray,
                            trajectory: Callable[[], NodeTrajectory], frequency: float) -> None:
        """Fix the accelerations and ``phi(0)``, ``theta(0)`` of ``trajectory()`` (in place; ``scale``:
        a state's scale in the transcription by name; the trajectory is formed only here). The accelerations are per unit ``tau`` at the trajectory's
        own frequency (else ``frequency``): its shape in ``tau`` is what is flown."""
        trajectory = trajectory()
        frequency = trajectory.frequency or frequency
        for angle, (state, _, control) in _ANGLES.items():
            start = entry(0, state)
            lbv[start] = ubv[start] = getattr(trajectory, f"{angle}_angle")[0] / scale(state)
            for k, value in enumerate(getattr(trajectory, f"{angle}_acceleration")):
                at = entry(k, control)
                lbv[at] = ubv[at] = value / frequency**2 / scale(control)


def kinematics_component(kinematics: Kinematics) -> HarmonicKinematics:
    """The component of a ``kinematics`` section: harmonic/heave, Fourier or collocated."""
    if kinematics.type != "free":
        return (HeaveKinematics if kinematics.type == "heave" else HarmonicKinematics).from_spec(kinematics)
    if kinematics.representation == "collocated":
        return CollocatedKinematics.from_spec(kinematics)
    return FourierKinematics.from_spec(kinematics)
