"""The finite shed wake (:mod:`flapocp.model.shed_wake`, ``aero.shed_wake: finite_span``).

References: Theodorsen's C(k) from scipy's Hankel functions (the contour quadrature's 2-D limit),
scipy's bounded least squares (the constrained gain fit), and the energy inequality's conditions
(gains >= 0 summing to 1/2; Garrick's wake-energy function F - |C|^2 >= 0 at every k).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import lsq_linear
from scipy.special import hankel2

from flapocp.model.shed_wake import (
    constrained_least_squares,
    finite_span_theodorsen,
    realised_theodorsen,
    shed_wake_gains,
    span_factor,
    wake_integrals,
)
from flapocp.model.structure import gauss_points
from flapocp.model.theodorsen_function import RATIONAL_APPROXIMATIONS, rational_approximation

#: The contour quadrature against the Hankel functions (measured 3.6e-15 on C, 2.3e-14 on N / H1).
QUADRATURE_TOLERANCE = 1.0e-12
#: Relative change of the gains from the 2-D ones at the inner strips: measured 4.5e-3 (AR 1e3),
#: 4.2e-5 (AR 1e4) with 6 lag states.
TWO_D_GAIN_TOLERANCE = 1.0e-4
#: Bird-scale wing: semi-span and chord (m)
SEMI_SPAN, CHORD = 0.5, 0.12


def test_contour_quadrature_gives_theodorsen() -> None:
    k = np.geomspace(0.01, 10.0, 301)
    h1, h0 = hankel2(1, k), hankel2(0, k)
    lift, kutta = wake_integrals(k)
    np.testing.assert_allclose(lift, -0.5 * np.pi * h1, rtol=QUADRATURE_TOLERANCE)
    np.testing.assert_allclose(kutta, -0.5 * np.pi * (h1 + 1j * h0), rtol=QUADRATURE_TOLERANCE)


def test_span_factor() -> None:
    # at the plate, mid-span of a long wing: the infinite vortex; far behind: b / x
    assert span_factor(0.0, 50.0, 50.0) == pytest.approx(1.0)
    assert span_factor(1.0e4, 5.0, 5.0) == pytest.approx(5.0e-4, rel=1e-6)
    # at the tip the sheet ends: half the infinite vortex's velocity near the plate
    assert span_factor(1.0e-6, 0.0, 10.0) == pytest.approx(0.5)


def test_finite_span_theodorsen_limits() -> None:
    y = 0.3
    # steady and impulsive limits are Theodorsen's: 1 and 1/2
    assert abs(finite_span_theodorsen(np.array([1e-4]), y, SEMI_SPAN, CHORD / 2)[0] - 1) < 1e-3
    assert abs(finite_span_theodorsen(np.array([1e3]), y, SEMI_SPAN, CHORD / 2)[0] - 0.5) < 1e-3
    # the far wake fades within a semi-span: closer to quasi-steady than the 2-D function at low k
    k = np.array([0.05, 0.1, 0.2])
    two_d = np.divide(*wake_integrals(k))
    assert np.all(finite_span_theodorsen(k, y, SEMI_SPAN, CHORD / 2).real > two_d.real)
    # an enormous wing is the 2-D strip
    np.testing.assert_allclose(finite_span_theodorsen(k, y * 1e5, SEMI_SPAN * 1e5, CHORD / 2), two_d, rtol=1e-4)


@pytest.mark.parametrize("lag_states", sorted(RATIONAL_APPROXIMATIONS))
@pytest.mark.parametrize("aspect_ratio", [4.0, 8.33, 12.0])
def test_gains_keep_the_energy_inequality(lag_states: int, aspect_ratio: float) -> None:
    """Every strip's gains are >= 0 and sum to 1/2 (eq. 5.14's conditions), so its C_3D is passive:
    Garrick's wake energy F - |C|^2 >= 0 at every k (and C(0) = 1, C(inf) = 1/2)."""
    approx = rational_approximation(lag_states)
    semi_span = aspect_ratio * CHORD / 2
    gains = shed_wake_gains(gauss_points(10, semi_span)[0], semi_span, CHORD, approx)
    assert np.all(gains >= 0)
    np.testing.assert_allclose(gains.sum(axis=1), 0.5, atol=1e-13)
    c = realised_theodorsen(np.geomspace(1e-4, 1e4, 4001), gains, approx)
    assert np.all(c.real - np.abs(c) ** 2 >= -1e-15)


def test_gains_tend_to_the_two_dimensional_ones() -> None:
    approx = rational_approximation(6)
    change = {}
    for aspect_ratio in (1e3, 1e4):
        semi_span = aspect_ratio * CHORD / 2
        gains = shed_wake_gains(gauss_points(4, semi_span)[0][:2], semi_span, CHORD, approx)
        change[aspect_ratio] = np.max(np.abs(gains / np.array(approx.gains) - 1))
    assert change[1e4] < TWO_D_GAIN_TOLERANCE
    assert change[1e4] < change[1e3] / 5


def test_fit_follows_the_finite_span_function() -> None:
    """Inner strips: the fit on 6 poles within 0.5 % of C_3D on the fit range (measured 0.14 %
    at the root, 0.38 % at y = 0.72 b); the tip strip's function is steeper (7.4 % at y = 0.99 b)."""
    approx = rational_approximation(6)
    y = gauss_points(10, SEMI_SPAN)[0][:7]
    k = np.geomspace(*approx.k_range, 400)
    fitted = realised_theodorsen(k, shed_wake_gains(y, SEMI_SPAN, CHORD, approx), approx)
    exact = np.stack([finite_span_theodorsen(k, station, SEMI_SPAN, CHORD / 2) for station in y])
    assert np.max(np.abs(fitted - exact) / np.abs(exact)) < 5e-3


@pytest.mark.parametrize("seed", range(5))
def test_constrained_least_squares_is_the_optimum(seed: int) -> None:
    """Against scipy's bounded least squares with the equality as a heavily weighted row."""
    rng = np.random.default_rng(seed)
    matrix, target = rng.normal(size=(40, 5)), rng.normal(size=40)
    ours = constrained_least_squares(matrix, target, 0.5)
    assert np.all(ours >= 0) and ours.sum() == pytest.approx(0.5, abs=1e-13)
    weight = 1e6
    reference = lsq_linear(np.vstack([matrix, weight * np.ones((1, 5))]), np.append(target, weight * 0.5),
                           bounds=(0, np.inf), tol=1e-14, lsmr_tol="auto").x
    cost = lambda a: np.sum((matrix @ a - target) ** 2)  # noqa: E731
    assert cost(ours) <= cost(reference) * (1 + 1e-8)
