"""Prandtl's lifting line on flapocp's strips: the induced angle of a finite wing.

``aero.model: finite_span`` (DESIGN.md §2) corrects the 2-D Theodorsen strips of
:mod:`flapocp.model.unsteady` for the trailing vorticity of a wing of finite span, as the
unsteady lifting-line theory of Boutet & Dimitriadis (Aerospace 5(3):92, 2018) does: the
circulation of every strip sheds trailing vortices that induce a downwash ``w(y)`` along the
span, and each strip sees its angle of attack reduced by ``alpha_i = w / V_inf`` *before* the
shed-wake lag (Theodorsen's ``C(k)``, realised by the lag states) acts on it. The trailing wake
is planar (straight semi-infinite vortices along the flight direction in the plane of the wing,
convected at ``V_inf``) and its downwash lags the circulation as the wake convects (below): at
low frequency this is Prandtl's steady lifting line exactly, and as the aspect ratio grows the
induced angle vanishes as ``1 / AR`` and the model becomes the 2-D strips.

Discretisation (a discrete-vortex lifting line on the strips' own Gauss points). The strip
``s`` at the Gauss node ``y_s`` of ``[0, b]`` owns the panel ``[e_s, e_{s+1}]`` with
``e_s = sum_{j < s} w_j`` (cumulative Gauss weights; by the Chebyshev–Markov–Stieltjes
separation theorem each node lies inside its panel) and carries a horseshoe vortex of
circulation ``Gamma_s`` over it; the flapping pair is symmetric, so the left wing's mirrored
horseshoes are added (their root legs cancel the right wing's: the circulation is continuous
across the root). A semi-infinite trailing vortex of strength ``G`` at ``e`` induces the downwash
``G / (4 pi (y - e))`` on the lifting line, so

``w_s = sum_j D_sj Gamma_j``, ``D_sj = (1/4 pi) [1/(y_s - e_j) - 1/(y_s - e_{j+1})
+ 1/(y_s + e_{j+1}) - 1/(y_s + e_j)]`` (1/m),

positive down on a lifting wing. With the Kutta–Joukowski circulation of the section lift
``Gamma = l / (rho V_inf) = (1/2) c V_inf c_l`` the induced angle is linear in the strips' lift
coefficients, ``alpha_i = K c_l`` with ``K = (c / 2) D`` (dimensionless; its entries scale as
``1 / AR``). (With the local speed ``V`` of a plunging section the circulation is ``c V c_l / 2``
but the induced angle is measured against ``V`` too, so ``alpha_i = K c_l`` holds either way.)

The trailing wake is not quasi-steady: a trailing filament shed at time ``t'`` lies at
``x = U (t - t')`` behind the line, so the downwash of one at lateral distance ``d`` is
``(1/4 pi d) int_0^inf g(t - s d/U) (1 + s^2)^(-3/2) ds`` — a filter of the shed strength whose
impulse response has unit area and unit mean delay ``d / U``, and whose frequency response falls
as ``1 / (i omega d / U)``. A first-order lag with time constant ``d / U`` has the same area, the
same mean delay and the same high-frequency asymptote (and is within 0.1 of the exact response at
``omega d / U`` = 1 and 2). Summed over the filaments of the horseshoes, the delay-weighted
downwash is ``sum_e g_e sign(y - e) / (4 pi U)``, which is local: ``Gamma_s / (2 pi U)`` at strip
``s`` (the two legs of another strip's horseshoe cancel). A matrix lag with that first moment,
``T w_dot + w = D Gamma`` with ``T = D^-1 / (2 pi U)``, becomes for the induced angle
``alpha_i = w / V_inf`` (one state per strip)

``alpha_i_dot = (4 pi V_inf / c) K (K c_l(alpha_e) - alpha_i)``,

whose steady state is Prandtl's lifting line, solved exactly (stall law included), and whose
slowest mode (the elliptic one) lags by about ``2 b / (pi V_inf)``. The shed-wake (Theodorsen) lag
then acts on ``alpha_qs - alpha_i``. ``K`` has real, positive eigenvalues (checked when built), so
these states are stable filters.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

#: Largest imaginary part (relative to the largest eigenvalue) accepted in the eigenvalues of
#: ``K``; the discrete lifting-line operator is similar to a symmetric positive one in exact
#: arithmetic, so anything larger means a broken strip layout.
_EIGEN_IMAGINARY_TOLERANCE = 1.0e-9


@dataclass(frozen=True)
class LiftingLine:
    """The induced-angle operator of a symmetric pair of wings on given strips."""

    #: ``K``: steady induced angle per unit section lift coefficient, shape (n_strips, n_strips)
    influence: np.ndarray
    #: real, positive eigenvalues of ``K``
    eigenvalues: np.ndarray
    chord: float

    def induced_angle(self, lift_coefficient: ca.SX) -> ca.SX:
        """``K c_l`` (rad): the steady (quasi-steady-wake) induced angle of the strips' lift."""
        return ca.mtimes(ca.DM(self.influence), lift_coefficient)

    def induced_angle_rate(self, induced: ca.SX, lift_coefficient: ca.SX, airspeed: ca.SX) -> ca.SX:
        """``d alpha_i / dt = (4 pi V / c) K (K c_l - alpha_i)`` (rad/s): the trailing wake's lag."""
        rate = ca.DM(4.0 * np.pi / self.chord * self.influence) * airspeed
        return ca.mtimes(rate, self.induced_angle(lift_coefficient) - induced)


def panel_edges(weights: np.ndarray) -> np.ndarray:
    """Panel edges ``e_0 = 0 < e_1 < ... < e_n = b`` from the strips' quadrature weights."""
    return np.concatenate([[0.0], np.cumsum(weights)])


def downwash_matrix(y_strip: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``D`` (1/m): downwash at each strip per unit circulation of each strip's horseshoe,
    the mirrored (left) wing included (module docstring)."""
    edges = panel_edges(weights)
    y = y_strip[:, None]
    inner, outer = edges[None, :-1], edges[None, 1:]
    right = 1.0 / (y - inner) - 1.0 / (y - outer)
    left = 1.0 / (y + outer) - 1.0 / (y + inner)
    return (right + left) / (4.0 * np.pi)


def lifting_line(y_strip: np.ndarray, weights: np.ndarray, chord: float) -> LiftingLine:
    """The induced-angle operator ``K = (c / 2) D`` (its eigenvalues checked real and positive)."""
    influence = 0.5 * chord * downwash_matrix(np.asarray(y_strip, float), np.asarray(weights, float))
    eigenvalues = np.linalg.eigvals(influence)
    scale = np.max(np.abs(eigenvalues))
    if np.max(np.abs(eigenvalues.imag)) > _EIGEN_IMAGINARY_TOLERANCE * scale or np.min(eigenvalues.real) <= 0.0:
        raise ValueError("the lifting-line operator of these strips has non-real or non-positive eigenvalues")
    return LiftingLine(influence=influence, eigenvalues=np.sort(eigenvalues.real), chord=chord)
