"""A flexible wing's motion replayed on a chain of PteraSoftware cross sections.

The half-wing keeps the rigid replay's root motion (:func:`flapocp.uvlm.kinematics.ptera_motions`:
Ptera's wing axes flap by ``a_x = −φ`` about the root and pitch by ``a_y = θ_root`` about the
pitch axis), and its root cross section is that rigid root. The other cross sections sit at
span stations ``s_1 < ... < s_N = b`` (the spanwise panel boundaries, one panel between two
sections) and carry the elastic motion of the orbit:

* in the flapped frame F (Ptera's axes turned by ``a_x``: x aft, y along the undeformed span,
  z up, origin at the root's pitch-axis point R), section i's pitch-axis point is
  ``P_i = (0, s_i, −w(s_i, t))`` (w is positive down) and its chord points along
  ``e_i = (cos θ_i, 0, −sin θ_i)``, ``θ_i = θ_root + ϑ(s_i, t)`` (nose up); its leading edge is
  ``L_i = P_i − x_p e_i`` (x_p the pitch axis aft of the leading edge);
* Ptera states a cross section relative to its parent: its leading edge ``Lp_Wcsp_Lpp`` in the
  parent's axes and its axes' Euler angles ``angles_Wcsp_to_Wcs_ixyz`` (degrees). With section
  axes ``A_i = R_y(θ_i)`` in F these are ``Lp_i = A_{i−1}ᵀ (L_i − L_{i−1})`` and
  ``(0, θ_i − θ_{i−1}, 0)``: a relative twist and an offset whose y component
  ``s_i − s_{i−1}`` is constant, while its x and z components and the twist oscillate.

Every oscillating parameter is a Ptera custom motion: ``base + amp · shape(2π t / T)`` with
``base`` its value at t = 0, ``amp`` its half range and ``shape`` the exact chain value at that
time (not a fit), so Ptera's mesh nodes are the orbit's section positions to rounding. Ptera
meshes straight panels between sections: the replay's approximation is the piecewise-linear
interpolation of w and θ between stations, measured by :meth:`ChainReplay.span_error`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from flapocp.model import fourier
from flapocp.uvlm.elastic import ElasticOrbit
from flapocp.uvlm.kinematics import RootKinematics

__all__ = ["ChainReplay", "SectionMotion", "cosine_stations", "STATIC_AMPLITUDE", "ERROR_GRID"]

#: A parameter whose half range is below this (m or degrees) is held at its base value.
STATIC_AMPLITUDE = 1.0e-12
#: Time points per period and points per segment on which the replay errors are measured.
ERROR_GRID = (256, 8)


def cosine_stations(length: float, panels: int) -> np.ndarray:
    """``panels + 1`` stations on ``[0, length]`` spaced as Ptera's cosine spanwise spacing."""
    return length / 2 - length / 2 * np.cos(np.linspace(0.0, math.pi, panels + 1))


def rotation_x(angle: np.ndarray) -> np.ndarray:
    """Active rotations about x by ``angle`` (rad), ``(..., 3, 3)``: ŷ → (0, cos a, sin a)."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([one, zero, zero], -1), np.stack([zero, c, -s], -1), np.stack([zero, s, c], -1)], -2)


@dataclass(frozen=True)
class SectionMotion:
    """One non-root cross section's Ptera motion: ``Lp_Wcsp_Lpp`` (m) and the y Euler angle (deg).

    ``base`` and ``amplitude`` hold (Lp_x, Lp_y, Lp_z, angle_y); ``shapes`` the custom shape of
    each (None where the parameter is static).
    """

    base: np.ndarray
    amplitude: np.ndarray
    shapes: tuple[Callable[[float], float] | None, ...]


class ChainReplay:
    """The orbit's section motion on Ptera cross sections at ``stations`` (module docstring).

    Parameters
    ----------
    kinematics : RootKinematics
        The root angles.
    orbit : ElasticOrbit
        The modal amplitudes.
    stations : numpy.ndarray
        ``s_0 = 0 < ... < s_N``: span positions of the cross sections from the root (m).
    pitch_axis_offset, chord : float
        x_p and c (m).
    """

    def __init__(self, kinematics: RootKinematics, orbit: ElasticOrbit, stations: np.ndarray,
                 pitch_axis_offset: float, chord: float) -> None:
        self.kinematics, self.orbit = kinematics, orbit
        self.stations = np.asarray(stations, dtype=float)
        self.pitch_axis_offset, self.chord = pitch_axis_offset, chord
        self._cache: dict[float, np.ndarray] = {}

    def section_state(self, tau: np.ndarray, stations: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``w`` (m) and ``θ = θ_root + ϑ`` (rad) at the stations and ``tau``: ``(n_s, n_t)`` each."""
        s = self.stations if stations is None else stations
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        w, twist = self.orbit.deflection_twist(s, tau)
        k = self.kinematics
        return w, fourier.series(k.pitch_mean, k.pitch_sin, k.pitch_cos, tau)[None, :] + twist

    def leading_edges(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Leading edges ``L_i`` (m) and chord directions ``e_i`` in F (about R): ``(n_s, n_t, 3)``."""
        w, theta = self.section_state(tau)
        chord_dir = np.stack([np.cos(theta), np.zeros_like(theta), -np.sin(theta)], -1)
        axis = np.stack([np.zeros_like(w), np.broadcast_to(self.stations[:, None], w.shape), -w], -1)
        return axis - self.pitch_axis_offset * chord_dir, chord_dir

    def parameters(self, tau: np.ndarray) -> np.ndarray:
        """Ptera's (Lp_x, Lp_y, Lp_z, angle_y in degrees) of sections 1..N: ``(N, n_t, 4)``."""
        lead, _ = self.leading_edges(tau)
        _, theta = self.section_state(tau)
        step = lead[1:] - lead[:-1]
        parent = theta[:-1]
        c, s = np.cos(parent), np.sin(parent)
        # A_{i-1}^T step with A = R_y(θ): columns (c, 0, -s), (0, 1, 0), (s, 0, c)
        lp_x = c * step[..., 0] - s * step[..., 2]
        lp_z = s * step[..., 0] + c * step[..., 2]
        return np.stack([lp_x, step[..., 1], lp_z, np.degrees(theta[1:] - parent)], -1)

    def _at(self, x: float) -> np.ndarray:
        """:meth:`parameters` at Ptera's phase ``x = 2π t / T`` (cached: Ptera asks for the same
        points again and again when it checks a shape)."""
        value = self._cache.get(x)
        if value is None:
            value = self.parameters(np.array([x / (2 * math.pi)]))[:, 0, :]
            self._cache[x] = value
        return value

    def motions(self) -> list[SectionMotion]:
        """The Ptera motion of each non-root section (base at t = 0, half range, exact shapes)."""
        grid = self.parameters(np.arange(fourier.FINE_GRID) / fourier.FINE_GRID)
        out = []
        for i in range(grid.shape[0]):
            base = grid[i, 0].copy()
            amplitude = (grid[i].max(axis=0) - grid[i].min(axis=0)) / 2
            amplitude[amplitude < STATIC_AMPLITUDE] = 0.0
            shapes = tuple(self._shape(i, j, base[j], amplitude[j]) if amplitude[j] > 0 else None for j in range(4))
            out.append(SectionMotion(base, amplitude, shapes))
        return out

    def _shape(self, section: int, parameter: int, base: float, amplitude: float) -> Callable[[float], float]:
        """Ptera's custom shape of one parameter: ``(value(x) − base) / amplitude``."""
        values: dict[float, float] = {}

        def shape(x: float) -> float:
            value = values.get(x)
            if value is None:  # Ptera validates a shape on the same 201 points at every step
                value = values[x] = float((self._at(float(x))[section, parameter] - base) / amplitude)
            return value
        return shape

    def tip_plunge_range(self) -> float:
        """Range over the period of the tip's plunge ``ξ = b φ + w(b)`` (m)."""
        tau = np.arange(ERROR_GRID[0]) / ERROR_GRID[0]
        k = self.kinematics
        flap = fourier.series(k.flap_mean, k.flap_sin, k.flap_cos, tau)
        w, _ = self.section_state(tau, self.stations[-1:])
        return float(np.ptp(self.stations[-1] * flap + w[0]))

    def tip_pitch_range(self) -> float:
        """Range over the period of the tip's pitch θ_root + ϑ(b) (rad)."""
        _, theta = self.section_state(np.arange(ERROR_GRID[0]) / ERROR_GRID[0], self.stations[-1:])
        return float(np.ptp(theta[0]))

    def span_error(self) -> dict[str, float]:
        """The chain's spanwise resolution error: the largest gap, over the span and the period,
        between the straight panels' w and θ (linear between stations) and the orbit's,
        relative to the tip's plunge and pitch ranges (``plunge``, ``pitch``)."""
        times, per_segment = ERROR_GRID
        tau = np.arange(times) / times
        fraction = (np.arange(per_segment) + 0.5) / per_segment
        inner, outer = self.stations[:-1], self.stations[1:]
        points = (inner[:, None] + fraction[None, :] * (outer - inner)[:, None]).ravel()
        w_node, theta_node = self.section_state(tau)
        w_exact, theta_exact = self.section_state(tau, points)

        def linear(node: np.ndarray) -> np.ndarray:
            a, b = np.repeat(node[:-1], per_segment, axis=0), np.repeat(node[1:], per_segment, axis=0)
            f = np.tile(fraction, len(inner))[:, None]
            return a + f * (b - a)

        plunge = float(np.max(np.abs(linear(w_node) - w_exact))) / self.tip_plunge_range()
        pitch_range = self.tip_pitch_range()
        pitch_gap = float(np.max(np.abs(linear(theta_node) - theta_exact)))
        pitch = pitch_gap / pitch_range if pitch_range > 0 else (0.0 if pitch_gap == 0 else math.inf)
        return {"plunge": plunge, "pitch": pitch}

    def geometry_points(self, tau: np.ndarray, hinge: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The orbit's leading and trailing edges of the starboard sections in Ptera's geometry
        axes, ``(n_s, n_t, 3)``: ``R + R_x(−φ) L_i`` and ``+ c e_i``, R = ``hinge`` (the root's
        pitch-axis point). Independent of the chain (what Ptera's mesh is checked against)."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        k = self.kinematics
        turn = rotation_x(-fourier.series(k.flap_mean, k.flap_sin, k.flap_cos, tau))  # (n_t, 3, 3)
        lead, chord_dir = self.leading_edges(tau)
        lead_g = hinge + np.einsum("tij,stj->sti", turn, lead)
        return lead_g, lead_g + self.chord * np.einsum("tij,stj->sti", turn, chord_dir)
