"""The root angles of a problem over one period, in flapocp's and in PteraSoftware's conventions.

flapocp prescribes the flap angle φ (about the flight direction x at the root, positive tip
**down**) and the feathering angle θ (about the pitch axis, positive nose **up**), docs/metrics.md §1:

* harmonic: ``φ = φ_A sin ωt``, ``θ = θ0 + θ_A sin(ωt + ψ)``;
* free (Fourier): ``φ = Σ s_k sin 2πkτ + c_k cos 2πkτ``, ``θ = θ_m + Σ (...)``, τ = f t.

Both are held as one Fourier series per angle (a harmonic motion is the one-harmonic series
``s_1 = θ_A cos ψ``, ``c_1 = θ_A sin ψ``), evaluated with the numpy helpers of
:mod:`flapocp.model.fourier`, so the angles and rates used for the UVLM's power are the ones
flapocp's own models see.

PteraSoftware moves a wing by oscillating its Euler angles ``angles_Gs_to_Wn_ixyz`` (degrees,
intrinsic x-y'-z'') as ``base + amp · shape(2π t / period + phase)``. In its geometry axes (x
aft, y starboard, z up) a positive x angle raises the starboard tip and a positive y angle
lifts the leading edge, so the Ptera angles are ``a_x = −φ`` and ``a_y = +θ``
(:func:`ptera_motions`; docs/uvlm.md §3). Harmonic motion uses Ptera's own ``"sine"`` shape;
free motion a custom shape function (Ptera accepts any periodic callable that starts at 0 and
has unit half range), built here from the series.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from math import pi

import numpy as np

from flapocp.model import fourier, piecewise
from flapocp.spec import Problem, ProblemError

__all__ = ["RootKinematics", "AngleMotion", "root_kinematics", "ptera_motions", "SUPPORTED_TYPES"]

#: Kinematics types the UVLM evaluates (heave has no flapping hinge and is left out).
SUPPORTED_TYPES: tuple[str, ...] = ("harmonic", "free")
#: Harmonics that carry a collocated (piecewise-quadratic) motion into the UVLM.
COLLOCATED_HARMONICS = 48


@dataclass(frozen=True)
class RootKinematics:
    """Root flap and pitch angles as Fourier series in the scaled time τ = f t (rad).

    Attributes
    ----------
    frequency : float
        Flapping frequency f (Hz).
    flap_sin, flap_cos : numpy.ndarray
        ``s_k``, ``c_k`` of φ (rad), k = 1..K; the flap series has no mean.
    pitch_mean : float
        θ's mean (rad).
    pitch_sin, pitch_cos : numpy.ndarray
        ``s_k``, ``c_k`` of θ (rad).
    harmonic : tuple of float or None
        ``(φ_A, θ0, θ_A, ψ)`` for ``kinematics.type: harmonic`` (Ptera then uses its own sine
        motion); ``None`` for free kinematics.
    """

    frequency: float
    flap_sin: np.ndarray
    flap_cos: np.ndarray
    pitch_mean: float
    pitch_sin: np.ndarray
    pitch_cos: np.ndarray
    harmonic: tuple[float, float, float, float] | None = None
    #: φ's mean (rad): 0 by the Fourier anchor, a collocated motion's may differ
    flap_mean: float = 0.0

    @property
    def period(self) -> float:
        """T = 1/f (s)."""
        return 1.0 / self.frequency

    def angles(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(φ(t), θ(t))`` in rad at times ``t`` (s)."""
        tau = self.frequency * np.atleast_1d(np.asarray(t, dtype=float))
        return (fourier.series(self.flap_mean, self.flap_sin, self.flap_cos, tau),
                fourier.series(self.pitch_mean, self.pitch_sin, self.pitch_cos, tau))

    def rates(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(φ̇(t), θ̇(t))`` in rad/s at times ``t`` (s)."""
        tau = self.frequency * np.atleast_1d(np.asarray(t, dtype=float))
        return (fourier.series_rate(self.flap_sin, self.flap_cos, tau, self.frequency),
                fourier.series_rate(self.pitch_sin, self.pitch_cos, tau, self.frequency))

    @property
    def static(self) -> bool:
        """True when neither angle moves (a steady case)."""
        return not (np.any(self.flap_sin) or np.any(self.flap_cos) or np.any(self.pitch_sin)
                    or np.any(self.pitch_cos))


def root_kinematics(problem: Problem) -> RootKinematics:
    """The root motion of ``problem`` with every decision variable at its guess.

    Raises
    ------
    ProblemError
        ``kinematics.type: heave`` (no flapping hinge; the UVLM here models a wing flapping
        about its root).
    """
    kin = problem.kinematics
    value = problem.value
    if kin.type not in SUPPORTED_TYPES:
        raise ProblemError(problem.error_file, "kinematics.type",
                           f"{kin.type}: the UVLM evaluates a wing flapping about its root",
                           ", ".join(SUPPORTED_TYPES))
    frequency = value("kinematics.frequency")
    if kin.type == "harmonic":
        flap_amplitude, pitch_mean = value("kinematics.flap_amplitude"), value("kinematics.pitch_mean")
        pitch_amplitude, phase = value("kinematics.pitch_amplitude"), value("kinematics.phase")
        # θ_A sin(ωt + ψ) = θ_A cos ψ sin ωt + θ_A sin ψ cos ωt
        return RootKinematics(
            frequency, np.array([flap_amplitude]), np.array([0.0]), pitch_mean,
            np.array([pitch_amplitude * np.cos(phase)]), np.array([pitch_amplitude * np.sin(phase)]),
            harmonic=(flap_amplitude, pitch_mean, pitch_amplitude, phase))
    if kin.representation == "collocated":
        # the exact piecewise-quadratic motion as a Fourier series (coefficients fall as k^-3)
        if not kin.trajectory.given:
            raise ProblemError(problem.error_file, "kinematics.trajectory", "the UVLM flies a given collocated "
                               "motion: this problem has none", "a trajectory (solution.json's kinematics block)")
        series = piecewise.fourier_coefficients(kin.trajectory, frequency, COLLOCATED_HARMONICS)
        flap_mean = series.pop("flap_mean")
        return RootKinematics(frequency, series["flap_sin"], series["flap_cos"], series["pitch_mean"],
                              series["pitch_sin"], series["pitch_cos"], flap_mean=flap_mean)
    harmonics = kin.harmonics
    flap_sin, flap_cos = fourier.coefficients(value, "flap", harmonics)
    pitch_sin, pitch_cos = fourier.coefficients(value, "pitch", harmonics)
    return RootKinematics(frequency, flap_sin, flap_cos, value("kinematics.pitch.mean"), pitch_sin, pitch_cos)


@dataclass(frozen=True)
class AngleMotion:
    """One Ptera wing angle: ``base + amplitude · shape(2π t / period + phase)`` (degrees).

    ``spacing`` is ``"sine"`` or a callable shape of period 2π with ``shape(0) = 0`` and unit
    half range; ``period`` is 0 and ``amplitude`` and ``phase`` are 0 for an angle that does not
    move (Ptera's rule).
    """

    base_deg: float
    amplitude_deg: float
    period: float
    phase_deg: float
    spacing: str | Callable[[float], float]


def _wrap_degrees(angle: float) -> float:
    """``angle`` (deg) in Ptera's phase range (−180, 180]."""
    wrapped = (angle + 180.0) % 360.0 - 180.0
    return 180.0 if wrapped == -180.0 else wrapped


def _sine(base: float, amplitude: float, phase: float, period: float) -> AngleMotion:
    """``base + amplitude sin(ωt + phase)`` (rad in, degrees out); amplitude >= 0."""
    if amplitude == 0.0:
        return AngleMotion(float(np.degrees(base)), 0.0, 0.0, 0.0, "sine")
    if amplitude < 0.0:  # Ptera takes amplitudes >= 0: a negative one is a half-period shift
        amplitude, phase = -amplitude, phase + pi
    return AngleMotion(float(np.degrees(base)), float(np.degrees(amplitude)), period,
                       _wrap_degrees(float(np.degrees(phase))), "sine")


def _custom(angle: Callable[[np.ndarray], np.ndarray], period: float) -> AngleMotion:
    """A periodic angle ``angle(τ)`` (deg) as Ptera's custom shape: ``base = angle(0)``, the
    half range as amplitude, ``shape(x) = (angle(x / 2π) − base) / amplitude``, phase 0."""
    grid = angle(np.arange(fourier.FINE_GRID) / fourier.FINE_GRID)
    base = float(grid[0])
    amplitude = float(np.max(grid) - np.min(grid)) / 2.0
    if amplitude == 0.0:
        return AngleMotion(base, 0.0, 0.0, 0.0, "sine")

    def shape(x: float) -> float:
        # Ptera calls it with one float and requires a float back.
        return float((angle(np.array([x / (2 * pi)]))[0] - base) / amplitude)

    return AngleMotion(base, amplitude, period, 0.0, shape)


def ptera_motions(kinematics: RootKinematics) -> tuple[AngleMotion, AngleMotion]:
    """The Ptera x (flap) and y (pitch) wing-angle motions: ``a_x = −φ``, ``a_y = θ``."""
    period = kinematics.period
    if kinematics.harmonic is not None:
        flap_amplitude, pitch_mean, pitch_amplitude, phase = kinematics.harmonic
        # a_x = −φ_A sin ωt = φ_A sin(ωt + π)
        return (_sine(0.0, flap_amplitude, pi, period),
                _sine(pitch_mean, pitch_amplitude, phase, period))
    k = kinematics

    def flap(tau: np.ndarray) -> np.ndarray:
        return -np.degrees(fourier.series(k.flap_mean, k.flap_sin, k.flap_cos, tau))

    def pitch(tau: np.ndarray) -> np.ndarray:
        return np.degrees(fourier.series(k.pitch_mean, k.pitch_sin, k.pitch_cos, tau))

    return _custom(flap, period), _custom(pitch, period)
