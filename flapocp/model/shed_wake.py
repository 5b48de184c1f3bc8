"""The shed wake of a wing of finite span: Theodorsen's ``C(k)`` per strip, ``aero.shed_wake: finite_span``.

Theodorsen's strips (:mod:`flapocp.model.unsteady`) shed a wake of spanwise vortices of infinite
span. On a wing of semi-span ``b`` (the flapping pair: the sheet spans ``[-b, b]``) a shed
vortex of the local strength at the wake distance ``x`` induces at span station ``y`` the
fraction (Biot–Savart of a straight segment; docs/theory.md §5.5)

``R(x, y) = 1/2 [(b - y) / sqrt(x^2 + (b - y)^2) + (b + y) / sqrt(x^2 + (b + y)^2)]``      (1)

of the infinite vortex's velocity. In Theodorsen's construction every wake element at ``x``
(semichords aft of mid-chord) comes with its image in the plate; the pair is a zero-circulation
disturbance (the velocity the element induces, and the plate's answer to it) plus a pure bound
circulation of the opposite strength (Kelvin's theorem). Only the disturbance is scaled by
``R``; the bound circulation is the strip's own. Theodorsen's two wake integrals become

``N = int_1^inf [1 + R (x / sqrt(x^2 - 1) - 1)] e^{-ikx} dx``,
``D = int_1^inf [1 + R (sqrt((x + 1)/(x - 1)) - 1)] e^{-ikx} dx``,   ``C_3D(k, y) = N / D``     (2)

(``R = 1``: ``N = -pi/2 H1(k)``, ``D = N - i pi/2 H0(k)``, Theodorsen's ``H1 / (H1 + i H0)``). ``C_3D(0)
= 1`` and ``C_3D(inf) = 1/2`` for every ``y``; the far wake's disturbance fades within about a
semi-span, so ``C_3D`` approaches its steady value sooner than ``C`` (R. T. Jones' finite-aspect-
ratio indicial lift, NACA Report 681, 1940). The integrals are taken on the contour
``x = 1 - i s^2`` (``e^{-ikx}`` decays there, ``R`` and the kernels are analytic between it and
the real axis, the square root of ``x - 1`` cancels ``ds``), by Gauss–Legendre in ``s sqrt(k)``.

Realisation. Each strip keeps the poles ``beta_i`` of ``aero.lag_states`` and gets its own gains,
``C_3D ~ 1 - sum_i A_i(y) s / (s + beta_i)``, fitted by linear least squares of the relative error
on the approximation's range of ``k`` to ``C_approx + (C_3D - C)`` (the 2-D fit's own error kept,
so that ``R -> 1`` returns the 2-D gains exactly), under ``A_i >= 0`` and ``sum A_i = 1/2``: the
conditions of the energy inequality (docs/theory.md eq. 5.14), which therefore holds strip by
strip for every periodic motion (the fit error does not enter the proof).
"""

from __future__ import annotations

from functools import lru_cache
from itertools import combinations

import numpy as np

from flapocp.model.theodorsen_function import RationalApproximation

#: Gauss-Legendre nodes on the contour; with ``CONTOUR_EXTENT`` they give Theodorsen's C(k) to
#: 5e-15 on k in [0.01, 10] against scipy's Hankel functions (tests/model/test_shed_wake.py).
CONTOUR_NODES = 160
#: The contour's end in ``u = s sqrt(k)``: ``e^{-u^2}`` below 5e-22 beyond it.
CONTOUR_EXTENT = 7.0
#: Log-spaced reduced frequencies of the gain fit over the approximation's ``k_range``.
FIT_FREQUENCIES = 120


@lru_cache(maxsize=1)
def _contour_rule() -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on ``[0, CONTOUR_EXTENT]`` (computed once: an eigenproblem)."""
    u, w = np.polynomial.legendre.leggauss(CONTOUR_NODES)
    return 0.5 * CONTOUR_EXTENT * (u + 1.0), 0.5 * CONTOUR_EXTENT * w


def span_factor(x: np.ndarray, inner_gap: float, outer_gap: float) -> np.ndarray:
    """``R`` of eq. (1) at (complex) wake distance ``x``; ``inner_gap = b - y``, ``outer_gap = b + y``
    (all in semichords). The principal square roots are analytic for ``Re x > 0``, ``Im x <= 0``."""
    x = np.asarray(x)
    return 0.5 * (inner_gap / np.sqrt(x**2 + inner_gap**2) + outer_gap / np.sqrt(x**2 + outer_gap**2))


def wake_integrals(k: np.ndarray, inner_gap: float = np.inf, outer_gap: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Theodorsen's integrals ``(N, D)`` of eq. (2) at reduced frequencies ``k > 0`` (semichord-based),
    the disturbance weighted by ``R`` of a strip with these gaps to the tips (``inf``: 2-D)."""
    k = np.atleast_1d(np.asarray(k, dtype=float))[:, None]
    u, w = _contour_rule()
    s = u[None, :] / np.sqrt(k)
    x = 1.0 - 1j * s**2
    factor = 1.0 if np.isinf(inner_gap) else span_factor(x, inner_gap, outer_gap)
    root_plus, root_minus = np.sqrt(x + 1.0), s * np.exp(-0.25j * np.pi)
    # dx = -2 i s ds; 1 / sqrt(x - 1) cancels the s; u = s sqrt(k) gives ds = du / sqrt(k)
    measure = w * (-2j * np.exp(0.25j * np.pi)) * np.exp(-1j * k - u**2) / np.sqrt(k)
    kernel_n = x / root_plus - root_minus
    kernel_d = root_plus - root_minus
    # the pure-circulation part integrates exactly: int_1^inf e^{-ikx} dx = e^{-ik} / (ik)
    circulation = np.exp(-1j * k[:, 0]) / (1j * k[:, 0])
    lift = circulation + np.sum(measure * factor * kernel_n, axis=1)
    kutta = circulation + np.sum(measure * factor * kernel_d, axis=1)
    return lift, kutta


def finite_span_theodorsen(k: np.ndarray, y: float, semi_span: float, semi_chord: float) -> np.ndarray:
    """``C_3D(k, y)`` of eq. (2) at span station ``y`` of a wing of semi-span ``semi_span`` (m)."""
    lift, kutta = wake_integrals(k, (semi_span - y) / semi_chord, (semi_span + y) / semi_chord)
    return lift / kutta


def constrained_least_squares(matrix: np.ndarray, target: np.ndarray, total: float) -> np.ndarray:
    """``argmin |matrix a - target|`` subject to ``a >= 0`` and ``sum(a) = total`` (exact: the
    optimum is the equality-constrained solution on one set of free variables; every set is tried
    unless the full one is feasible, at most ``2^n - 1`` for ``n <= 8`` gains)."""
    n = matrix.shape[1]
    best, best_cost = None, np.inf
    for size in range(n, 0, -1):
        for free in combinations(range(n), size):
            sub = matrix[:, free]
            kkt = np.block([[2 * sub.T @ sub, np.ones((size, 1))], [np.ones((1, size)), np.zeros((1, 1))]])
            rhs = np.concatenate([2 * sub.T @ target, [total]])
            values = np.linalg.solve(kkt, rhs)[:size]
            if np.any(values < 0):
                continue
            candidate = np.zeros(n)
            candidate[list(free)] = values
            cost = float(np.sum((matrix @ candidate - target) ** 2))
            if cost < best_cost:
                best, best_cost = candidate, cost
        if size == n and best is not None:
            return best
    assert best is not None  # a single free gain equal to ``total`` is always feasible
    return best


def strip_gains(y: float, semi_span: float, chord: float, approx: RationalApproximation) -> np.ndarray:
    """The gains ``A_i(y) >= 0`` (sum 1/2) on ``approx``'s poles realising ``C_3D`` at ``y``."""
    k = np.geomspace(*approx.k_range, FIT_FREQUENCIES)
    gains, poles = np.array(approx.gains), np.array(approx.poles)
    s = 1j * k[:, None]
    basis = s / (s + poles)  # C_approx = 1 - basis @ gains
    two_d = np.divide(*wake_integrals(k))
    target = 1.0 - basis @ gains + finite_span_theodorsen(k, y, semi_span, 0.5 * chord) - two_d
    # C_fit = 1 - basis @ A; relative residual (1 - target - basis @ A) / |target|
    weight = 1.0 / np.abs(target)[:, None]
    matrix = basis * weight
    rhs = (1.0 - target) * weight[:, 0]
    stacked = np.concatenate([matrix.real, matrix.imag])
    return constrained_least_squares(stacked, np.concatenate([rhs.real, rhs.imag]), float(gains.sum()))


def shed_wake_gains(y: np.ndarray, semi_span: float, chord: float, approx: RationalApproximation) -> np.ndarray:
    """Per-strip gains, shape ``(len(y), approx.states)``: row ``s`` realises ``C_3D(k, y_s)``."""
    return np.stack([strip_gains(float(station), semi_span, chord, approx) for station in np.atleast_1d(y)])


def realised_theodorsen(k: np.ndarray, gains: np.ndarray, approx: RationalApproximation) -> np.ndarray:
    """``1 - sum_i A_i (ik) / (ik + beta_i)`` of per-strip ``gains`` (strips, n): shape (strips, len(k))."""
    s = 1j * np.asarray(k, dtype=float)[None, :, None]
    return 1.0 - np.sum(np.asarray(gains)[:, None, :] * s / (s + np.array(approx.poles)), axis=-1)
