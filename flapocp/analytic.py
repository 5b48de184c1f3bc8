"""The seed's closed forms for a rigid wing (Paranjape, Chung & Hilton, §III, eqs. 8-16)
and what flapocp's model (docs/theory.md §4) actually gives, for alpha_stall = 45 deg (p = 2).

Model and units (seed §III, docs/metrics.md §1, docs/theory.md §4). Rigid, quasi-steady, drag-free strip theory:
``s = xi_dot/V_inf = Sr(y) cos wt``, ``Sr(y) = Sr0 y/b``, ``Sr0 = w phi_A b/V_inf = 2 pi St``,
``theta = theta0 + thA cos wt`` (flapocp's psi = pi/2), ``gamma = atan s``, ``alpha = theta +
gamma``, ``l_n = (V/V_inf)^2 sin(p alpha)/p`` so ``l = 0.5 rho V_inf^2 c 2pi l_n``. Thrust
``l_n sin gamma``, plunge power ``xi_dot l cos gamma`` (over V_inf). ``<.>`` is the cycle mean;
wing values are per unit span (``<int_0^b . dy>/b``); ``printed_*`` take ``span`` like the seed.
The seed's "lift" is ``<int l dy>``, not flapocp's ``mean_lift`` (``l cos gamma cos phi``), which
:func:`reference_averages` returns as ``vertical_force``. Verdicts below come from
:func:`reference_averages` (brute-force quadrature) and the exact p = 2 results here;
``tests/test_analytic.py`` holds the numbers.

Exact p = 2 results (new). ``l_n = sin(2 th)(1 - s^2)/2 + s cos(2 th)`` exactly, hence
``<L_n>/b = sin(2 th0)/2 [J0(2thA) - Sr0^2 (J0 - J2)/6 - Sr0 J1]`` and the mean thrust (= net
power) is exactly ``cos(2 th0)`` times a function of (Sr0, thA) alone: thrust-optimal Sr0 and
zero-lift Sr0 do not depend on theta0.

Eq. (8)/(9), lift: printed ``th0 (1 - Sr^2/2 - Sr thA)``, ``b th0 (1 - Sr0^2/6 - Sr0 thA/2)``.
  They follow from the seed's eq. (7) (consistent with each other), but (7) is not a
  consistent 3rd-order expansion: for p = 2 it has ``-(p-1) s th^2 = -s th^2`` where the exact
  identity gives ``-2 s th^2`` (sin(alpha), cos(alpha) were expanded with cos(theta) = 1), and it
  drops ``-2 th^3/3``. Corrected: ``th0 (1 - Sr0^2/6 - Sr0 thA - thA^2) - 2 th0^3/3``
  (:func:`mean_lift_series_p2`, error O(amplitude^5)). CONFIRMED within 2 % for th0 = 0.05,
  thA = 0.02 and Sr0 <= 1 (+0.3 % at Sr0 = 0.05, +0.7 % at 0.5, +1.4 % at 1); it drifts near
  zero lift (+2.7 % at 1.5, +7 % at 2, +32 % at 2.3). NOT CONFIRMED for larger angles: th0 =
  0.3 gives >= +6 % at any Sr0 (the th0^3 term); th0 = thA = 0.3 gives +17 % at Sr0 = 0.05,
  +28 % at 0.5, +51 % at 1. Relative error ~ 2 th0^2/3 + thA^2 + Sr0 thA/2.
Zero lift, printed ``Sr0 = -3 thA/2 + sqrt(6 + 9 thA^2/4)``: EXACT for thA = 0 (sqrt 6,
  St = 0.39), and rightly independent of theta0; too high otherwise because of the thA
  coefficient (+1.2 % at thA = 0.02, +6.1 % at 0.1, +12 % at 0.2, +28 % at 0.4). Exact:
  :func:`zero_lift_sr0_exact_p2`, ~ ``-3 thA + sqrt(6 + 9 thA^2)`` (St = 0.380, 0.346, 0.307,
  0.240 for those thA).
Eq. (11)/(12), low-Sr thrust, printed ``Sr thA/2 + Sr^2/2 (1 - th0^2 - 3 thA^2/8) - 3/8 Sr^3
  thA`` (the seed's own (11) actually gives ``3 thA^2/4`` in the bracket), integrated
  ``b (Sr0 thA/4 + Sr0^2/6 - 3/32 Sr0^3 thA)``. The seed drops sqrt(1 + s^2) in sin(gamma) and
  uses (7); the consistent 4th-order series (:func:`mean_thrust_series_p2`, error
  O(amplitude^6), converges only for Sr0 < 1) is ``Sr0 thA/4 + Sr0^2/6 - 9/64 Sr0^3 thA
  - 3/80 Sr0^4 - Sr0^2 th0^2/3 - Sr0^2 thA^2/4 - Sr0 th0^2 thA/2 - Sr0 thA^3/8``: the Sr0^3 thA
  coefficient is -9/64, not -3/32; -3/80 Sr0^4 (from sqrt(1 + s^2)) and all theta^2 corrections
  (``cos 2 th0 ~ 1 - 2 th0^2``) are missing. CONFIRMED within 2 % only for small th0 and
  Sr0: th0 = 0.05 and Sr0 <= 0.26 (thA = 0.02) or <= 0.16 (thA = 0.1); +5.9 % at Sr0 = 0.5,
  +20 % at 1, +59 % at 2. NOT CONFIRMED for th0 >= 0.2 at any Sr0 (+9 % to +16 % for
  Sr0 <= 0.5 at th0 = 0.2, thA = 0.1; +47 % to +58 % at th0 = 0.4, thA = 0.2).
Eq. (13), printed ``Sr0_T ~ 32/(27 thA)`` (St ~ 0.19/thA): lies outside the range of (12)
  (Sr0_T >> 1 for thA < 0.4), where (12) is off by tens of per cent, yet lands near the
  model's maximiser (the same for every theta0): numeric Sr0_T = 22.64, 11.39, 5.708, 3.772,
  2.779, 1.745 for thA = 0.05, 0.1, 0.2, 0.3, 0.4, 0.6; the root of (13) is +4.7 % ... +35 %
  off, ``32/(27 thA)`` +4 % ... +13 %. The consistent series would give ``64/(81 thA)``, worse.
Eq. (14), high-Sr thrust, printed ``(b/pi)(2 thA + Sr0 - 4 thA Sr0^2/9)`` (our reading: sin
  gamma replaced by sign(s) in (11), theta^2 terms dropped). Its maximiser
  ``Sr0_T = 9/(8 thA)`` (St = 9/(16 pi thA)) is CONFIRMED to leading order in thA: -0.6 %,
  -1.2 %, -1.5 %, -0.6 %, +1.2 %, +7.4 % for the thA above. Its magnitude is NOT:
  s/sqrt(1+s^2) = sign(s)(1 - 1/(2 s^2) + ...) turns the -s^2 th term into +th/2 (so 3 thA,
  not 2 thA), it lacks the factor cos(2 th0), and the root region (|s| < 1) adds
  O((ln Sr0)^2/Sr0). Errors (th0 = 0.05, thA = 0.02): +313 % at Sr0 = 0.5, +53 % at 2,
  +21 % at 4, +8.5 % at 8, +1.8 % at 32; worse for larger angles. Corrected large-Sr0 limit:
  :func:`mean_thrust_asymptotic_p2`; exact for any Sr0: :func:`mean_thrust_exact_p2`. The
  thrust optimum has negative lift (it lies beyond zero lift), as the seed says.
Eq. (15), printed ``P_beat/V_inf = b (Sr0 thA/4 + Sr0^2/6 + 3/32 Sr0^3 thA + 2 Sr0 th0
  + 2 Sr0^3 th0/3)`` for ``<int |xi_dot l| dy>``. Our reading: absolute values taken term by
  term of ``s l_n`` from (11), the th0 terms integrated over ``wt in [0, 2pi]`` without the
  1/(2pi), i.e. 2 pi too large (``<|c|> = 2/pi`` gives ``Sr0 th0/pi``, not ``2 Sr0 th0``).
  NOT CONFIRMED anywhere tested: it exceeds the model's ``<int |s l_n cos gamma| dy>`` (the
  plunge work is done by the normal force ``l cos gamma``) 2.2 to 29 times for St = 0.02-0.8.
  The model's leading order is :func:`mean_abs_power_leading_p2` (closed form of
  ``<|a c + beta c^2|>``; relative error O(amplitude^2)); ``where="root"`` gives flapocp's
  ``absolute`` model ``<|int . dy|>`` (root moment times flap rate, massless wing).
Eq. (16), printed ``eta = (1/pi)(2 thA + Sr0 - 4 thA Sr0^2/9) / (eq. 15 bracket)``: divides a
  high-Sr thrust by a (wrong) low-Sr power, so it mixes regimes (it even exceeds 1 at low
  Sr: 3.3 at St = 0.02 for th0 = 0.05, thA = 0.02); NOT CONFIRMED. With flapocp's
  ``net`` power the model gives eta = 1 exactly (``xi_dot l cos gamma = V_inf l sin gamma`` as
  ``tan gamma = s``; drag-free lift does no net work; feathering moment is zero for x_e = 0,
  C_mac = 0). With absolute power (seed's P_beat), eta_abs = thrust/<int|power|> < 1 only where
  the sectional power changes sign: at low Sr through the th0 term (eta_abs -> ~pi thA/(4 th0)
  as Sr0 -> 0 if thA < th0), and at high Sr where |alpha| passes 90 deg and the sine law
  reverses the lift. E.g. th0 = 0.2, thA = 0.1: eta_abs = 0.70, 0.975, 0.997, 0.90 at
  St = 0.02, 0.1, 0.3, 0.8, where (16) gives 1.84, 0.70, 0.26, 0.053. So the seed's Fig. 4
  decline of eta through St = 0.2-0.8 comes from (15)/(16); in the model eta_abs falls there
  only for large thA (thA = 0.4: 0.97 at St = 0.3, 0.05 at St = 0.8).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike

TWO_PI = 2.0 * math.pi


@functools.lru_cache(maxsize=32)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [-1, 1] (cached)."""
    return np.polynomial.legendre.leggauss(n)


# --------------------------------------------------------------------------- units
def force_scale(air_density: float, airspeed: float, chord: float,
                lift_slope: float = TWO_PI) -> float:
    """Force per unit span (N/m) of one normalised unit: ``0.5 rho V_inf^2 c a0``.

    With ``C_l = k sin(p alpha)``, ``k p = a0 = 2 pi`` (seed eq. 5), the sectional lift is
    ``l = 0.5 rho V_inf^2 c a0 l_n``.
    """
    return 0.5 * air_density * airspeed**2 * chord * lift_slope


def normalised_force_to_newtons(value: ArrayLike, air_density: float, airspeed: float,
                                chord: float, span: float = 1.0,
                                lift_slope: float = TWO_PI) -> np.ndarray:
    """Convert a normalised wing force to newtons.

    Parameters
    ----------
    value
        Normalised force. Pass ``span=b`` when ``value`` is per unit span (every ``*_p2``
        function, :func:`reference_averages`, or a ``printed_*`` function called with
        ``span=1``); pass ``span=1`` when ``value`` already carries the factor ``b``.
    air_density, airspeed, chord, lift_slope
        rho (kg/m^3), V_inf (m/s), c (m), a0 (1/rad).
    span
        Semi-span b (m) multiplying ``value``.
    """
    return force_scale(air_density, airspeed, chord, lift_slope) * span * np.asarray(value)


def normalised_power_to_watts(value: ArrayLike, air_density: float, airspeed: float,
                              chord: float, span: float = 1.0,
                              lift_slope: float = TWO_PI) -> np.ndarray:
    """Convert a normalised power (V_inf factored out, as in seed eq. 15) to watts."""
    return airspeed * normalised_force_to_newtons(value, air_density, airspeed, chord, span,
                                                  lift_slope)


def strouhal_from_sr0(sr0: ArrayLike) -> np.ndarray:
    """``St = f phi_A b / V_inf = Sr0 / (2 pi)`` (seed §III.A, docs/metrics.md §2.5)."""
    return np.asarray(sr0) / TWO_PI


def sr0_from_strouhal(strouhal: ArrayLike) -> np.ndarray:
    """``Sr0 = omega phi_A b / V_inf = 2 pi St``."""
    return TWO_PI * np.asarray(strouhal)


# ------------------------------------------------- the seed's closed forms, as printed
def printed_sectional_lift_eq8(sr: ArrayLike, theta0: ArrayLike,
                               theta_a: ArrayLike) -> np.ndarray:
    """Seed eq. (8): ``<l_n> = theta0 (1 - Sr^2/2 - Sr thetaA)`` at ``Sr = Sr(y)``."""
    sr = np.asarray(sr)
    return np.asarray(theta0) * (1.0 - sr**2 / 2.0 - sr * np.asarray(theta_a))


def printed_mean_lift_eq9(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike,
                          span: float = 1.0) -> np.ndarray:
    """Seed eq. (9): ``<L_n> = b theta0 (1 - Sr0^2/6 - Sr0 thetaA / 2)``."""
    sr0 = np.asarray(sr0)
    return span * np.asarray(theta0) * (1.0 - sr0**2 / 6.0 - sr0 * np.asarray(theta_a) / 2.0)


def printed_zero_lift_sr0_eq9(theta_a: ArrayLike) -> np.ndarray:
    """Root of eq. (9): ``Sr0(L=0) = -3 thetaA / 2 + sqrt(6 + 9 thetaA^2 / 4)``."""
    theta_a = np.asarray(theta_a)
    return -1.5 * theta_a + np.sqrt(6.0 + 2.25 * theta_a**2)


def printed_sectional_thrust_eq12(sr: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike,
                                  truncated: bool = False) -> np.ndarray:
    """Seed eq. (12), sectional mean thrust at low Strouhal number.

    Full form ``Sr thetaA/2 + Sr^2/2 (1 - theta0^2 - 3 thetaA^2/8) - 3/8 Sr^3 thetaA``;
    ``truncated=True`` gives the seed's approximation without the bracket's theta terms.
    """
    sr, theta_a = np.asarray(sr), np.asarray(theta_a)
    bracket = 1.0 if truncated else 1.0 - np.asarray(theta0)**2 - 0.375 * theta_a**2
    return sr * theta_a / 2.0 + sr**2 / 2.0 * bracket - 0.375 * sr**3 * theta_a


def printed_mean_thrust_eq12(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike,
                             span: float = 1.0, truncated: bool = True) -> np.ndarray:
    """Seed's span integral of eq. (12): ``b (Sr0 thA/4 + Sr0^2/6 - 3/32 Sr0^3 thA)``.

    ``truncated=False`` integrates the full bracket instead: ``Sr0^2/6 (1 - th0^2 - 3 thA^2/8)``.
    """
    sr0, theta_a = np.asarray(sr0), np.asarray(theta_a)
    bracket = 1.0 if truncated else 1.0 - np.asarray(theta0)**2 - 0.375 * theta_a**2
    return span * (sr0 * theta_a / 4.0 + sr0**2 / 6.0 * bracket
                   - 3.0 / 32.0 * sr0**3 * theta_a)


def printed_thrust_optimal_sr0_eq13(theta_a: ArrayLike,
                                    approximate: bool = False) -> np.ndarray:
    """Seed eq. (13): positive root of ``thA/4 + Sr0/3 - 9/32 thA Sr0^2 = 0``.

    ``approximate=True`` returns the seed's ``32 / (27 thA)`` (``St ~ 0.19 / thA``).
    """
    theta_a = np.asarray(theta_a, dtype=float)
    if approximate:
        return 32.0 / (27.0 * theta_a)
    a = 9.0 / 32.0 * theta_a
    return (1.0 / 3.0 + np.sqrt(1.0 / 9.0 + a * theta_a)) / (2.0 * a)


def printed_mean_thrust_eq14(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike,
                             span: float = 1.0) -> np.ndarray:
    """Seed eq. (14) integrated: ``(b/pi)(2 thA + Sr0 - 4 thA Sr0^2 / 9)`` (no theta0)."""
    sr0, theta_a = np.asarray(sr0), np.asarray(theta_a)
    return span / math.pi * (2.0 * theta_a + sr0 - 4.0 / 9.0 * theta_a * sr0**2)


def printed_thrust_optimal_sr0_eq14(theta_a: ArrayLike) -> np.ndarray:
    """Maximiser of eq. (14): ``Sr0 = 9 / (8 thA)``, i.e. ``St = 9 / (16 pi thA)``."""
    return 9.0 / (8.0 * np.asarray(theta_a, dtype=float))


def printed_beat_power_eq15(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike,
                            span: float = 1.0) -> np.ndarray:
    """Seed eq. (15) divided by V_inf:
    ``b (Sr0 thA/4 + Sr0^2/6 + 3 Sr0^3 thA/32 + 2 Sr0 th0 + 2 Sr0^3 th0 / 3)``."""
    sr0, th0, tha = np.asarray(sr0), np.asarray(theta0), np.asarray(theta_a)
    return span * (sr0 * tha / 4.0 + sr0**2 / 6.0 + 3.0 / 32.0 * sr0**3 * tha
                   + 2.0 * sr0 * th0 + 2.0 / 3.0 * sr0**3 * th0)


def printed_efficiency_eq16(sr0: ArrayLike, theta0: ArrayLike,
                            theta_a: ArrayLike) -> np.ndarray:
    """Seed eq. (16): eq. (14) thrust over eq. (15) power (``V_inf b`` cancels)."""
    return (printed_mean_thrust_eq14(sr0, theta0, theta_a)
            / printed_beat_power_eq15(sr0, theta0, theta_a))


# ------------------------------------------------------ re-derived from docs/theory.md §4
def bessel_j(n: int, x: ArrayLike, terms: int = 30) -> np.ndarray:
    """Bessel function ``J_n(x)`` of integer order ``n >= 0`` by its power series.

    ``J_n(x) = sum_k (-1)^k (x/2)^(2k+n) / (k! (k+n)!)``; 30 terms give round-off accuracy
    for ``|x| <= 8`` (here ``x = 2 thetaA``), larger ``|x|`` is refused.
    """
    x = np.asarray(x, dtype=float)
    if np.any(np.abs(x) > 8.0):
        raise ValueError("bessel_j: series used only for |x| <= 8")
    half_sq = (x / 2.0) ** 2
    term = (x / 2.0) ** n / math.factorial(n)
    total = term
    for k in range(terms):
        term = -term * half_sq / ((k + 1) * (k + 1 + n))
        total = total + term
    return total


def sectional_lift_p2(s: ArrayLike, theta: ArrayLike) -> np.ndarray:
    """Exact p = 2 normalised lift ``(V/V_inf)^2 sin(2 alpha)/2``, ``alpha = theta + atan s``.

    Equals ``sin(2 theta)(1 - s^2)/2 + s cos(2 theta)`` (``s = xi_dot / V_inf``), because
    ``cos 2gamma = (1 - s^2)/(1 + s^2)``, ``sin 2gamma = 2 s/(1 + s^2)``, ``(V/V_inf)^2 =
    1 + s^2``.
    Its expansion ``th + s - s^2 th - 2 s th^2 - 2 th^3/3 + ...`` differs from seed eq. (7)
    (``-(p - 1) s th^2 = -s th^2``, no ``th^3`` term).
    """
    s, theta = np.asarray(s), np.asarray(theta)
    return 0.5 * np.sin(2.0 * theta) * (1.0 - s**2) + s * np.cos(2.0 * theta)


def _lift_bracket_p2(sr_moment1: ArrayLike, sr_moment2: ArrayLike,
                     theta_a: ArrayLike) -> np.ndarray:
    z = 2.0 * np.asarray(theta_a, dtype=float)
    j0, j1, j2 = bessel_j(0, z), bessel_j(1, z), bessel_j(2, z)
    return j0 - sr_moment2 * (j0 - j2) / 2.0 - 2.0 * sr_moment1 * j1


def mean_sectional_lift_exact_p2(sr: ArrayLike, theta0: ArrayLike,
                                 theta_a: ArrayLike) -> np.ndarray:
    """Exact cycle mean of :func:`sectional_lift_p2` (corrects eq. 8).

    ``<l_n> = sin(2 theta0)/2 [J0(2thA) - Sr^2 (J0 - J2)/2 - 2 Sr J1]``, from Jacobi-Anger:
    ``<cos(z c)> = J0``, ``<c^2 cos(z c)> = (J0 - J2)/2``, ``<c sin(z c)> = J1``, ``c = cos wt``.
    """
    sr = np.asarray(sr)
    return 0.5 * np.sin(2.0 * np.asarray(theta0)) * _lift_bracket_p2(sr, sr**2, theta_a)


def mean_lift_exact_p2(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike) -> np.ndarray:
    """Exact ``<int_0^b l_n dy> / b`` for p = 2 (corrects eq. 9).

    ``sin(2 theta0)/2 [J0(2thA) - Sr0^2 (J0 - J2)/6 - Sr0 J1]`` (span moments of
    ``Sr = Sr0 y/b``: ``<Sr> = Sr0/2``, ``<Sr^2> = Sr0^2/3``).
    """
    sr0 = np.asarray(sr0)
    return 0.5 * np.sin(2.0 * np.asarray(theta0)) * _lift_bracket_p2(sr0 / 2.0, sr0**2 / 3.0,
                                                                     theta_a)


def zero_lift_sr0_exact_p2(theta_a: ArrayLike) -> np.ndarray:
    """Exact zero-lift ``Sr0`` for p = 2 (any theta0): root of the bracket of
    :func:`mean_lift_exact_p2`; ``-3 thA + sqrt(6 + 9 thA^2)`` to first order in thA."""
    z = 2.0 * np.asarray(theta_a, dtype=float)
    j0, j1, j2 = bessel_j(0, z), bessel_j(1, z), bessel_j(2, z)
    a = (j0 - j2) / 6.0
    return (-j1 + np.sqrt(j1**2 + 4.0 * a * j0)) / (2.0 * a)


def mean_lift_series_p2(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike) -> np.ndarray:
    """Consistent third-order series of :func:`mean_lift_exact_p2` (per unit span).

    ``theta0 (1 - Sr0^2/6 - Sr0 thA - thA^2) - 2 theta0^3 / 3``; error O(amplitude^5).
    """
    sr0, th0, tha = np.asarray(sr0), np.asarray(theta0), np.asarray(theta_a)
    return th0 * (1.0 - sr0**2 / 6.0 - sr0 * tha - tha**2) - 2.0 / 3.0 * th0**3


def mean_sectional_thrust_series_p2(sr: ArrayLike, theta0: ArrayLike,
                                    theta_a: ArrayLike) -> np.ndarray:
    """Consistent fourth-order series of ``<l_n s / sqrt(1 + s^2)>`` (corrects eq. 12).

    From ``f = s th + s^2 - 3/2 s^3 th - 2 s^2 th^2 - 2/3 s th^3 - s^4/2 + O(5)``:
    ``Sr thA/2 + Sr^2/2 - 9/16 Sr^3 thA - 3/16 Sr^4 - Sr^2 th0^2 - 3/4 Sr^2 thA^2
    - Sr th0^2 thA - Sr thA^3 / 4``; error O(amplitude^6).
    """
    sr, th0, tha = np.asarray(sr), np.asarray(theta0), np.asarray(theta_a)
    return (sr * tha / 2.0 + sr**2 / 2.0 - 9.0 / 16.0 * sr**3 * tha - 3.0 / 16.0 * sr**4
            - sr**2 * th0**2 - 0.75 * sr**2 * tha**2 - sr * th0**2 * tha - sr * tha**3 / 4.0)


def mean_thrust_series_p2(sr0: ArrayLike, theta0: ArrayLike, theta_a: ArrayLike) -> np.ndarray:
    """Span mean of :func:`mean_sectional_thrust_series_p2` (``Sr^n -> Sr0^n/(n+1)``)."""
    sr0, th0, tha = np.asarray(sr0), np.asarray(theta0), np.asarray(theta_a)
    return (sr0 * tha / 4.0 + sr0**2 / 6.0 - 9.0 / 64.0 * sr0**3 * tha - 3.0 / 80.0 * sr0**4
            - sr0**2 * th0**2 / 3.0 - 0.25 * sr0**2 * tha**2 - sr0 * th0**2 * tha / 2.0
            - sr0 * tha**3 / 8.0)


def mean_thrust_exact_p2(sr0: float, theta0: float, theta_a: float,
                         nodes: int | None = None) -> float:
    """Exact p = 2 mean thrust (= net power) per unit span, for any Sr0.

    Only the parts of ``l_n`` odd in ``c = cos wt`` survive, so
    ``<F>/b = cos(2 theta0) < sin(2 thA c)/2 (h1 - h3) + cos(2 thA c) h2 >`` with the span
    integrals ``h1 = int_0^1 u/q``, ``h2 = int_0^1 u^2/q``, ``h3 = int_0^1 u^3/q`` (``u = a eta``,
    ``q = sqrt(1 + u^2)``, ``a = Sr0 c``) in closed form; the remaining mean over
    ``wt in [0, pi/2]`` is done by Gauss-Legendre with ``nodes`` points (spectral; the
    default grows like sqrt(Sr0) since ``q`` has branch points at ``cos wt = +-i/Sr0``).
    """
    if sr0 < 0.0:                         # Sr0 -> -Sr0 is thA -> -thA (shift by half a cycle)
        sr0, theta_a = -sr0, -theta_a
    x, w = _gauss_legendre(nodes or int(max(64, 12 * math.sqrt(sr0))))
    c = np.cos(np.pi / 4.0 * (x + 1.0))
    a = sr0 * c
    q = np.sqrt(1.0 + a**2)
    h1 = a / (q + 1.0)
    h3 = a**3 * (q + 2.0) / (3.0 * (q + 1.0) ** 2)
    small = a < 1e-2
    a_safe = np.where(small, 1.0, a)
    h2 = np.where(small, a**2 / 3.0 - a**4 / 10.0 + 3.0 * a**6 / 56.0,
                  (a_safe * np.sqrt(1.0 + a_safe**2) - np.arcsinh(a_safe)) / (2.0 * a_safe))
    z = 2.0 * theta_a * c
    integrand = 0.5 * np.sin(z) * (h1 - h3) + np.cos(z) * h2
    return float(math.cos(2.0 * theta0) * 0.5 * (w @ integrand))


def mean_thrust_asymptotic_p2(sr0: ArrayLike, theta0: ArrayLike,
                              theta_a: ArrayLike) -> np.ndarray:
    """Large-Sr0 limit of :func:`mean_thrust_exact_p2` to O(thA^3) (corrects eq. 14).

    ``cos(2 th0)/pi [Sr0 (1 - 4 thA^2/3) + 3 thA - 8 thA^3/9 - 4/9 thA Sr0^2 (1 - 8 thA^2/15)]``;
    the neglected terms are O((ln Sr0)^2 / Sr0), so it is close only for Sr0 >~ 20; use
    :func:`mean_thrust_exact_p2` below that.
    """
    sr0, tha = np.asarray(sr0), np.asarray(theta_a)
    return np.cos(2.0 * np.asarray(theta0)) / math.pi * (
        sr0 * (1.0 - 4.0 / 3.0 * tha**2) + 3.0 * tha - 8.0 / 9.0 * tha**3
        - 4.0 / 9.0 * tha * sr0**2 * (1.0 - 8.0 / 15.0 * tha**2))


def _mean_abs_linear_quadratic(a: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """Exact ``<|a c + beta c^2|>`` over ``c = cos wt`` (closed form)."""
    a, beta = np.abs(a), np.abs(beta)
    r = -a / np.where(beta > 0, beta, 1.0)
    r = np.clip(r, -1.0, 0.0)
    root = np.sqrt(1.0 - r**2)
    part = a * root - beta * (np.arcsin(r) - r * root + np.pi / 2.0) / 2.0
    return np.where(beta > a, 2.0 * a / np.pi - 2.0 * part / np.pi, 2.0 * a / np.pi)


def mean_abs_power_leading_p2(sr0: float, theta0: float, theta_a: float,
                              where: str = "section", nodes: int = 32) -> float:
    """Leading-order (O(amplitude^2)) mean absolute aerodynamic power per unit span / V_inf.

    ``xi_dot l cos(gamma) / V_inf ~ Sr c (th0 + (thA + Sr) c)``. ``where="section"``:
    ``<int |.| dy>/b`` (the seed's P_beat), by the closed form of ``<|a c + beta c^2|>``
    and Gauss-Legendre in ``y`` split at its kinks (accurate to ~1e-9); ``where="root"``:
    ``<|int . dy|>/b`` (flapocp's ``absolute`` power of a massless rigid wing), closed form.
    """
    if where == "root":
        return float(_mean_abs_linear_quadratic(np.asarray(sr0 * theta0 / 2.0),
                                                np.asarray(sr0 * (theta_a / 2.0 + sr0 / 3.0))))
    if where != "section":
        raise ValueError("where must be 'section' or 'root'")
    if sr0 <= 0.0:
        raise ValueError("mean_abs_power_leading_p2 needs sr0 > 0")
    kinks = [(sign * abs(theta0) - theta_a) / sr0 for sign in (1.0, -1.0)]   # |beta| = |a|
    edges = [0.0, *sorted(k for k in kinks if 0.0 < k < 1.0), 1.0]
    x, w = _gauss_legendre(nodes)
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        eta = lo + (hi - lo) * (x + 1.0) / 2.0
        vals = _mean_abs_linear_quadratic(sr0 * eta * theta0, sr0 * eta * (theta_a + sr0 * eta))
        total += (hi - lo) / 2.0 * float(w @ vals)
    return total


def efficiency_abs_leading_p2(sr0: float, theta0: float, theta_a: float,
                              where: str = "section") -> float:
    """Leading-order thrust ``Sr0 thA/4 + Sr0^2/6`` over :func:`mean_abs_power_leading_p2`."""
    thrust = sr0 * theta_a / 4.0 + sr0**2 / 6.0
    return thrust / mean_abs_power_leading_p2(sr0, theta0, theta_a, where)


def reference_averages(sr0: float, theta0: float, theta_a: float, p: float = 2.0,
                       nt: int | None = None, ny: int | None = None,
                       flap_amplitude: float | None = None) -> dict[str, float]:
    """Brute-force cycle means of flapocp's rigid, quasi-steady, drag-free model.

    Sections ``y = eta b``: ``s = Sr0 eta cos wt``, ``theta = theta0 + thA cos wt``,
    ``gamma = atan s``, ``l_n = (1 + s^2) sin(p (theta + gamma)) / p``. Gauss-Legendre with
    ``ny`` nodes in ``eta``, trapezoid with ``nt`` points over one period: spectral for the
    smooth means (the defaults grow with Sr0, as ``atan s`` and ``sqrt(1 + s^2)`` have branch
    points at ``c = +-i/Sr``), only O(nt^-2) for the ``|power|`` means (kinks in time).

    Returns
    -------
    dict
        Per unit span, forces in units of ``0.5 rho V^2 c 2pi``, powers also over ``V_inf``:
        ``lift`` ``<int l_n>`` (the seed's L_n), ``normal_force`` ``<int l_n cos g>``,
        ``thrust`` ``<int l_n sin g>``, ``power_net`` ``<int s l_n cos g>``,
        ``power_abs_section`` ``<int |s l_n cos g|>`` (seed's P_beat), ``power_abs_root``
        ``<|int s l_n cos g|>`` (flapocp's ``absolute``), ``efficiency_net``,
        ``efficiency_abs`` (thrust / power_abs_section) and, if ``flap_amplitude`` is
        given, ``vertical_force`` ``<int l_n cos g cos phi>`` with ``phi = phi_A sin wt``.
    """
    nt = nt or 2 * int(max(128, 20 * abs(sr0)))
    ny = ny or int(max(32, 10 * math.sqrt(abs(sr0))))
    x, w = _gauss_legendre(ny)
    eta, w = (x + 1.0) / 2.0, w / 2.0
    phase = TWO_PI * np.arange(nt) / nt
    c = np.cos(phase)
    s = sr0 * eta[:, None] * c[None, :]
    gamma = np.arctan2(s, 1.0)
    lift = (1.0 + s**2) * np.sin(p * (theta0 + theta_a * c[None, :] + gamma)) / p
    normal = lift * np.cos(gamma)
    power = s * normal

    def mean(field: np.ndarray) -> float:
        return float(np.mean(w @ field))

    out = {"lift": mean(lift), "normal_force": mean(normal),
           "thrust": mean(lift * np.sin(gamma)), "power_net": mean(power),
           "power_abs_section": mean(np.abs(power)),
           "power_abs_root": float(np.mean(np.abs(w @ power)))}
    out["efficiency_net"] = out["thrust"] / out["power_net"]
    out["efficiency_abs"] = out["thrust"] / out["power_abs_section"]
    if flap_amplitude is not None:
        out["vertical_force"] = mean(normal * np.cos(flap_amplitude * np.sin(phase))[None, :])
    return out
