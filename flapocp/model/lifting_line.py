"""Prandtl's lifting line in Glauert's spanwise modes: the induced angle of a finite wing.

``aero.model: finite_span`` (docs/theory.md §5.4) corrects the 2-D Theodorsen strips of
:mod:`flapocp.model.unsteady` for the trailing vorticity of a wing of finite span, as the
unsteady lifting-line theory of Boutet & Dimitriadis (Aerospace 5(3):92, 2018) does: the
spanwise change of the strips' circulation sheds trailing vortices that induce a downwash along
the span, and each strip sees its angle of attack reduced by the induced angle ``alpha_i = w / U``
*before* the shed-wake lag (Theodorsen's ``C(k)``, the lag states) acts on it. The trailing wake
is planar (straight semi-infinite vortices along the flight direction in the wing's plane,
convected at ``U = V_inf``); the flapping pair is symmetric. At low frequency this is Prandtl's
steady lifting line; as the aspect ratio grows the induced angle vanishes as ``1 / AR``.

Spanwise representation (independent of the strips). With ``y = b cos(theta)`` on the full span
``[-b, b]`` (``b`` the semi-span) and ``eta = y / b``, Glauert's series (e.g. Anderson,
*Fundamentals of Aerodynamics*, §5.3.2) of the symmetric circulation and its induced angle is

``Gamma = 4 b U sum_n A_n sin(n theta)``, ``alpha_i = sum_n n A_n U_{n-1}(eta)``,   (1)

odd ``n = 1, 3, ..., 2M - 1`` (``U_{n-1}(cos theta) = sin(n theta) / sin(theta)``, Chebyshev
polynomials of the second kind: ``alpha_i`` is an even polynomial in ``y``). The model carries
the ``M`` (:data:`INDUCED_MODES`) amplitudes ``a_n`` of ``alpha_i = sum_n a_n U_{n-1}(eta)`` as
states, whatever the strip count; the strips read ``alpha_i`` at their Gauss nodes.

The strips' circulation ``Gamma = c U c_l / 2`` (Kutta–Joukowski; with the local speed of a
plunging section the induced angle is measured against it too) enters through its Glauert
coefficients, by the orthogonality ``int_0^pi sin(n t) sin(m t) dt = pi/2 delta_nm``:

``A_n = (2 / pi) int_0^pi Gamma sin(n theta) dtheta / (4 b U) = (c / (2 pi b^2)) int_0^b c_l U_{n-1}(y / b) dy``,   (2)

a smooth polynomial weight that the strips' Gauss rule integrates (``A = P c_l``,
``P_ns = c w_s U_{n-1}(y_s / b) / (2 pi b^2)``). ``n = 1`` is the wing's lift: ``C_L = pi AR A_1``
exactly, for any strip loading. Steady, ``a = N A`` (``N = diag(n)``) with the strips' own
(stall-law) ``c_l``: a Galerkin solution of Prandtl's equation with the test functions
``U_{n-1}``; with 4 modes its rectangular-wing lift slope is within 6e-4 of Glauert's 80-term
solution at AR 4–12, and it does not move with the strip count (tests/model/test_lifting_line.py).

The trailing wake's lag. A trailing filament shed at ``t'`` lies ``U (t - t')`` behind the line,
so the downwash of one at lateral distance ``d`` is ``(1/4 pi d) int_0^inf g(t - s d/U)
(1 + s^2)^(-3/2) ds``: a filter of unit area and unit mean delay ``d / U``. Summed over the span,
the delay-weighted (first-moment) induced angle is local and exact for any loading (the legs of
a spanwise-uniform sheet cancel), ``int t h(t) dt = Gamma(y) / (2 pi U^2)``
``= (2 b / (pi U)) sum_m A_m sin(m theta)``. Its coefficients on ``U_{n-1}`` in their own
orthogonality (weight ``sqrt(1 - eta^2)``) are ``(2 b / (pi U)) Q A`` with

``Q_nm = (2 / pi) int_0^pi sin(n t) sin(m t) sin(t) dt = (2 / pi) [1 / (1 - (n - m)^2) - 1 / (1 - (n + m)^2)]``.

The first-order matrix lag ``T a_dot + a = N A`` whose step response has the same area (the
steady lifting line) and this first moment, ``T N = (2 b / (pi U)) Q``, is

``a_dot = (pi U / (2 b)) N Q^-1 (N P c_l(alpha_e) - a)``.   (3)

``N Q^-1`` is similar to the symmetric positive ``N^1/2 Q^-1 N^1/2`` (``Q`` is a Gram matrix of
a positive weight): real positive rates, growing as ``~ pi^2 U n / (4 b)`` (a mode of spanwise
wavelength ``4 b / n`` builds its downwash over a wake about as long), the slowest (elliptic)
one ``3 pi^2 U / (16 b)``, none depending on the strips. The earlier discrete-vortex version of
this model (one induced angle per strip on horseshoes over the Gauss panels) had the same area and
first moment per strip, but its rates grew as ``S^4`` (``(4 pi U / c) K^2``, ``K ~ 1/panel``): with
the lifting-line feedback 0.6 to 1460 times the collocation step's inverse (40 x 3 points, 4 Hz)
from 4 to 40 strips on the bird-scale wing, and no converged orbit beyond 14 strips
(docs/finite-span.md). Against the exact kernel the two lags
are equally accurate (lift transfer within 6.2 % up to ``omega b / U = 5``,
tests/model/test_lifting_line.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

#: Symmetric Glauert modes carried as induced-angle states (n = 1, 3, ..., 2M - 1), capped by the
#: strip count (their Gauss rule resolves no more). 4 is the measured trade-off (docs/finite-span.md):
#: the steady rectangular-wing lift slope within 6.5e-4 of Glauert's 80-term solution at AR 4-12
#: (3 modes: 2e-3, 6 modes: 1.1e-4); the bird-scale rigid wing's metrics within 0.3 % of 8 modes;
#: the fastest rate (with the lifting-line feedback) 2.0 / h on the bird-scale wing at 40 x 3
#: collocation points, 4 Hz (6 modes: 7.8 / h; 8 modes: 22 / h, where that orbit ends at max_iter).
INDUCED_MODES = 4
#: Smallest nominal magnitude of an induced-angle state, rad (a wing at zero angle).
_SCALE_FLOOR = 1.0e-8


def chebyshev_u(order: int, x: np.ndarray) -> np.ndarray:
    """``U_order(x)``, Chebyshev polynomial of the second kind, by its three-term recurrence
    (finite at ``x = +-1``, where ``sin(n t) / sin(t)`` is not)."""
    x = np.asarray(x, dtype=float)
    previous, current = np.ones_like(x), 2.0 * x
    if order == 0:
        return previous
    for _ in range(order - 1):
        previous, current = current, 2.0 * x * current - previous
    return current


def mode_numbers(modes: int) -> np.ndarray:
    """The odd Glauert indices ``n = 1, 3, ..., 2 modes - 1`` of a symmetric loading."""
    return np.arange(1, 2 * modes, 2)


def first_moment_matrix(numbers: np.ndarray) -> np.ndarray:
    """``Q_nm = (2/pi) int_0^pi sin(n t) sin(m t) sin(t) dt`` for odd ``n, m`` (closed form)."""
    n, m = np.meshgrid(numbers, numbers, indexing="ij")
    return (2.0 / np.pi) * (1.0 / (1.0 - (n - m) ** 2) - 1.0 / (1.0 - (n + m) ** 2))


@dataclass(frozen=True)
class LiftingLine:
    """The induced angle of a symmetric pair of wings in Glauert modes, read at given strips."""

    #: ``U_{n-1}(y_s / b)``: induced angle at strip s per unit mode amplitude, (n_strips, modes)
    basis: np.ndarray
    #: ``N P``: the steady mode amplitudes per strip lift coefficient, eq. (2), (modes, n_strips)
    projection: np.ndarray
    #: ``(pi / (2 b)) N Q^-1`` (1/m): the lag's rate matrix per unit airspeed, eq. (3)
    rate: np.ndarray
    semi_span: float
    chord: float

    @property
    def modes(self) -> int:
        """Induced-angle states."""
        return self.basis.shape[1]

    @property
    def influence(self) -> np.ndarray:
        """``K = B N P``: the steady induced angle at the strips per strip lift coefficient."""
        return self.basis @ self.projection

    def induced_angle(self, amplitudes: ca.SX) -> ca.SX:
        """``alpha_i`` (rad) at the strips from the mode amplitudes (the states)."""
        return ca.mtimes(ca.DM(self.basis), amplitudes)

    def induced_angle_at(self, y: np.ndarray) -> np.ndarray:
        """``U_{n-1}(y / b)`` at spanwise stations ``y`` (for ``aero.lag_nodes``), (len(y), modes)."""
        eta = np.asarray(y, dtype=float) / self.semi_span
        return np.stack([chebyshev_u(n - 1, eta) for n in mode_numbers(self.modes)], axis=1)

    def induced_angle_rate(self, amplitudes: ca.SX, lift_coefficient: ca.SX, airspeed: ca.SX) -> ca.SX:
        """``a_dot = U (pi / (2 b)) N Q^-1 (N P c_l - a)`` (rad/s), eq. (3)."""
        target = ca.mtimes(ca.DM(self.projection), lift_coefficient)
        return ca.mtimes(ca.DM(self.rate), target - amplitudes) * airspeed

    def state_names(self) -> tuple[str, ...]:
        """Physics names of the induced-angle states."""
        return tuple(f"induced angle mode {n}" for n in mode_numbers(self.modes))

    def state_scale(self, strip_angle: np.ndarray, lift_slope: float) -> np.ndarray:
        """Nominal amplitudes (rad): ``|N P| (a0 * strip_angle)``, the modes of a wing whose strips
        all carry their largest angle (``strip_angle``, rad) at the lift slope ``lift_slope``."""
        return np.maximum(np.abs(self.projection) @ (lift_slope * np.asarray(strip_angle, float)), _SCALE_FLOOR)

    def lag_rates(self, airspeed: float) -> np.ndarray:
        """The lag's own rates (1/s, ascending), without the lifting-line feedback."""
        return np.sort(np.linalg.eigvals(airspeed * self.rate).real)


def lifting_line(y_strip: np.ndarray, weights: np.ndarray, chord: float, modes: int = INDUCED_MODES) -> LiftingLine:
    """The modal lifting line of a wing of semi-span ``sum(weights)`` read at the strips ``y_strip``
    (Gauss nodes of ``[0, b]`` with weights ``weights``); ``modes`` is capped by the strip count."""
    y = np.asarray(y_strip, dtype=float)
    w = np.asarray(weights, dtype=float)
    semi_span = float(w.sum())
    modes = min(modes, y.size)
    numbers = mode_numbers(modes)
    eta = y / semi_span
    basis = np.stack([chebyshev_u(n - 1, eta) for n in numbers], axis=1)
    # eq. (2): A_n = (c / (2 pi b^2)) sum_s w_s U_{n-1}(eta_s) c_l,s, then a_n = n A_n
    projection = numbers[:, None] * (chord / (2.0 * np.pi * semi_span**2)) * (basis * w[:, None]).T
    rate = (np.pi / (2.0 * semi_span)) * np.diag(numbers.astype(float)) @ np.linalg.inv(first_moment_matrix(numbers))
    return LiftingLine(basis=basis, projection=projection, rate=rate, semi_span=semi_span, chord=chord)
