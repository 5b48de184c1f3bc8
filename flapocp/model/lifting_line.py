"""Prandtl's lifting line on flapocp's strips: the induced angle of a finite wing.

``aero.model: finite_span`` (DESIGN.md §2) corrects the 2-D Theodorsen strips of
:mod:`flapocp.model.unsteady` for the trailing vorticity of a wing of finite span, as the
unsteady lifting-line theory of Boutet & Dimitriadis (Aerospace 5(3):92, 2018) does: the
circulation of every strip sheds trailing vortices that induce a downwash ``w(y)`` along the
span, and each strip sees its angle of attack reduced by ``alpha_i = w / V_inf`` *before* the
shed-wake lag (Theodorsen's ``C(k)``, realised by the lag states) acts on it. The trailing wake
is taken as quasi-steady and planar (straight semi-infinite vortices along the flight direction
in the plane of the wing): at low frequency this is Prandtl's steady lifting line exactly, and as
the aspect ratio grows the induced angle vanishes as ``1 / AR`` and the model becomes the 2-D
strips.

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
``1 / AR``). The local-speed factor ``V / V_inf`` of a plunging section is left out (second
order in the plunge velocity, and it keeps the linear solve below exact).

The induced angle depends on the lift that depends on it. In the linear range
(``c_l = a0 alpha_e``) the loop closes exactly through the direct (unlagged) part ``d = 1 - sum A_i``
of the lag filter: ``(I + d a0 K) alpha_e = d alpha_qs + sum_i A_i x_i``, solved with the
eigen-decomposition of ``K`` (real, positive eigenvalues — checked when built), so the lift slope
``a0`` may stay symbolic. The sinusoidal stall law then enters through one fixed-point step,
``alpha_i = K c_l(alpha_e_linear)``, which is exact in the linear range.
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

    #: ``K``: induced angle per unit section lift coefficient, shape (n_strips, n_strips)
    influence: np.ndarray
    #: real eigenvalues and eigenvectors of ``K`` (``K = V diag(lambda) V^-1``)
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    eigenvectors_inverse: np.ndarray

    def induced_angle(self, lift_coefficient: ca.SX) -> ca.SX:
        """``alpha_i = K c_l`` (rad) for the strips' section lift coefficients."""
        return ca.mtimes(ca.DM(self.influence), lift_coefficient)

    def linear_effective_angle(self, forcing: ca.SX, direct_gain: float, lift_slope: ca.SX) -> ca.SX:
        """``(I + d a0 K)^-1 forcing``: the effective angle of the linear lifting line.

        ``forcing = d alpha_qs + sum_i A_i x_i``; ``direct_gain = d``; ``lift_slope = a0`` may be
        symbolic (the inverse is ``V diag(1 / (1 + d a0 lambda)) V^-1``).
        """
        modal = ca.mtimes(ca.DM(self.eigenvectors_inverse), forcing)
        modal = modal / (1.0 + direct_gain * lift_slope * ca.DM(self.eigenvalues))
        return ca.mtimes(ca.DM(self.eigenvectors), modal)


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
    """The induced-angle operator ``K = (c / 2) D`` and its eigen-decomposition."""
    influence = 0.5 * chord * downwash_matrix(np.asarray(y_strip, float), np.asarray(weights, float))
    eigenvalues, eigenvectors = np.linalg.eig(influence)
    scale = np.max(np.abs(eigenvalues))
    if np.max(np.abs(eigenvalues.imag)) > _EIGEN_IMAGINARY_TOLERANCE * scale or np.min(eigenvalues.real) <= 0.0:
        raise ValueError("the lifting-line operator of these strips has non-real or non-positive eigenvalues")
    eigenvectors = eigenvectors.real
    return LiftingLine(
        influence=influence,
        eigenvalues=eigenvalues.real,
        eigenvectors=eigenvectors,
        eigenvectors_inverse=np.linalg.inv(eigenvectors),
    )
