"""The modal lifting line of ``aero.model: finite_span`` (flapocp/model/lifting_line.py) on its own.

References, each independent of the model's operator: Glauert's solution of Prandtl's equation
(tests/model/test_finite_span.py, 80 sine terms); the elliptic loading's uniform downwash
``C_L / (pi AR)`` (Prandtl); closed-form integrals; the exact frequency response of a planar
trailing wake convected at ``U`` (every trailing filament with its exact Biot–Savart filter,
``F(kappa) = int_0^inf exp(-i kappa s) (1 + s^2)^(-3/2) ds = kappa K_1(kappa) - i (pi/2) kappa
(L_-1(kappa) - I_1(kappa))``, on 200 horseshoes).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import i1, k1, modstruve

from flapocp.model.lifting_line import chebyshev_u, first_moment_matrix, lifting_line, mode_numbers
from flapocp.model.structure import gauss_points
from flapocp.model.theodorsen_function import rational_approximation

SEMI_SPAN, CHORD, AIRSPEED, SLOPE = 0.5, 0.12, 6.0, 2 * np.pi
#: Elliptic loading at 20 strips: the downwash's deviation from uniform, relative, pointwise
#: (the loading's square root at the tip is what the strips' Gauss rule does not integrate
#: exactly; the higher modes carry that error, largest at the tip strip: measured 1.05e-2) and
#: on the span average (what the wing's lift sees: measured 3.3e-4).
ELLIPTIC_TOLERANCE = 0.02
ELLIPTIC_MEAN_TOLERANCE = 1.0e-3
#: Fastest rate of the induced-angle dynamics (lag with the lifting-line feedback): relative
#: change from 10 to 40 strips. Measured 0.4 %; the discrete-vortex version grew 190-fold.
RATE_STRIP_CHANGE = 0.02
#: Lift transfer of the trailing wake (normalised by its steady value) against the exact kernel,
#: largest relative error over a uniform and a flapping (``alpha ~ y``) angle. Measured (20 strips,
#: 400 reference panels) 2.7e-2 at omega b / U <= 1 and 6.2e-2 at <= 5; the discrete-vortex version
#: on 10 or 40 strips: the same to 1e-3. It is the first-order lag's error, not the modes'.
TRANSFER_TOLERANCE = {1.0: 0.035, 5.0: 0.075}
#: Strips of the exact-kernel reference (uniform horseshoes; 200 and 400 agree to 1e-3 here).
REFERENCE_PANELS = 200


def test_chebyshev_u_is_glauert_ratio() -> None:
    theta = np.linspace(0.05, np.pi - 0.05, 37)
    for n in mode_numbers(6):
        np.testing.assert_allclose(chebyshev_u(n - 1, np.cos(theta)), np.sin(n * theta) / np.sin(theta), rtol=1e-12, atol=1e-12)
    assert chebyshev_u(6, np.array([1.0]))[0] == pytest.approx(7.0)  # U_{n-1}(1) = n


def test_first_moment_matrix_closed_form() -> None:
    numbers = mode_numbers(5)
    numeric = np.array([[quad(lambda t: 2 / np.pi * np.sin(n * t) * np.sin(m * t) * np.sin(t), 0, np.pi)[0]
                         for m in numbers] for n in numbers])
    np.testing.assert_allclose(first_moment_matrix(numbers), numeric, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(first_moment_matrix(numbers)) > 0)


def test_first_mode_is_the_wing_lift() -> None:
    """``C_L = pi AR A_1`` for any strip loading: the n = 1 row integrates c_l exactly."""
    y, w = gauss_points(12, SEMI_SPAN)
    line = lifting_line(y, w, CHORD)
    cl = 0.3 + 0.7 * np.cos(3 * y) - 0.2 * y**5
    aspect_ratio = 2 * SEMI_SPAN / CHORD
    assert np.pi * aspect_ratio * (line.projection @ cl)[0] == pytest.approx(w @ cl / SEMI_SPAN, rel=1e-13)


def test_elliptic_loading_has_uniform_downwash() -> None:
    """Prandtl: ``alpha_i = C_L / (pi AR)`` along the span of an elliptically loaded wing."""
    y, w = gauss_points(20, SEMI_SPAN)
    line = lifting_line(y, w, CHORD)
    cl = np.sqrt(1 - (y / SEMI_SPAN) ** 2)
    induced = line.influence @ cl
    lift_coefficient = np.pi / 4
    expected = lift_coefficient / (np.pi * 2 * SEMI_SPAN / CHORD)
    np.testing.assert_allclose(induced, expected, rtol=ELLIPTIC_TOLERANCE)
    # against the lift the strips carry (their Gauss rule's C_L, 2e-4 below pi / 4)
    quadrature_lift = w @ cl / SEMI_SPAN
    assert w @ induced / SEMI_SPAN == pytest.approx(quadrature_lift / (np.pi * 2 * SEMI_SPAN / CHORD), rel=ELLIPTIC_MEAN_TOLERANCE)


@pytest.mark.parametrize("aspect_ratio", [4.0, 8.0, 12.0, 1.0e4])
def test_elliptic_wing_has_prandtl_lift_slope(aspect_ratio: float) -> None:
    """Prandtl: an elliptic planform at a uniform angle lifts ``C_L = 2 pi alpha / (1 + 2 / AR)``.
    The operator with the chord of each strip (``P_ns`` scales with the section's chord, eq. 2)
    on ``c(y) = c0 sqrt(1 - eta^2)``; the remaining error is the strips' Gauss rule on that
    square root (measured +1.1e-4 to +1.6e-4 at 10 strips, 1.9e-6 to 2.8e-6 at 40, as at AR 1e4,
    where the lifting line has no part)."""
    chord_root = 8 * SEMI_SPAN / (np.pi * aspect_ratio)  # full-span area pi c0 b / 2
    for strips, tolerance in ((10, 3.0e-4), (40, 5.0e-6)):
        y, w = gauss_points(strips, SEMI_SPAN)
        chord = chord_root * np.sqrt(1 - (y / SEMI_SPAN) ** 2)
        line = lifting_line(y, w, 1.0)
        influence = line.basis @ (line.projection * chord[None, :])
        cl = np.linalg.solve(np.eye(strips) + SLOPE * influence, SLOPE * np.ones(strips))
        lift_slope = (w * chord) @ cl / (np.pi * chord_root * SEMI_SPAN / 4)
        assert lift_slope == pytest.approx(SLOPE / (1 + 2 / aspect_ratio), rel=tolerance)


def _fastest_rate(strips: int) -> float:
    """Largest rate (1/s) of the induced-angle modes with the lifting line's instantaneous feedback
    through the shed-wake filter's direct part ``1 - sum A_i`` (the stiffest row of the model)."""
    y, w = gauss_points(strips, SEMI_SPAN)
    line = lifting_line(y, w, CHORD)
    direct = 1.0 - sum(rational_approximation(2).gains)
    system = AIRSPEED * line.rate @ (np.eye(line.modes) + SLOPE * direct * line.projection @ line.basis)
    rates = np.linalg.eigvals(system)
    assert np.all(rates.real > 0)
    return float(np.max(rates.real))


def test_rates_are_positive_and_do_not_grow_with_strips() -> None:
    assert _fastest_rate(40) == pytest.approx(_fastest_rate(10), rel=RATE_STRIP_CHANGE)
    y, w = gauss_points(10, SEMI_SPAN)
    one = lifting_line(y, w, CHORD, modes=1)
    # one mode: the elliptic lag, rate 3 pi^2 U / (16 b) (lifting_line module docstring, eq. 3)
    assert one.lag_rates(AIRSPEED)[0] == pytest.approx(3 * np.pi**2 * AIRSPEED / (16 * SEMI_SPAN), rel=1e-12)
    assert np.all(lifting_line(y, w, CHORD).lag_rates(AIRSPEED) > 0)


def filament_filter(kappa: np.ndarray) -> np.ndarray:
    """Exact response of a semi-infinite trailing filament's downwash at reduced frequency
    ``kappa = omega d / U`` (unit area at ``kappa = 0``)."""
    kappa = np.asarray(kappa, dtype=float)
    safe = np.where(kappa > 0, kappa, 1.0)
    value = safe * k1(safe) - 0.5j * np.pi * safe * (modstruve(-1, safe) - i1(safe))
    return np.where(kappa > 0, value, 1.0 + 0j)


def exact_lift_transfer(omega: float, angle: np.ndarray, edges: np.ndarray) -> complex:
    """Wing lift per unit section angle oscillating at ``omega`` with the exact planar trailing
    wake; quasi-steady sections ``c_l = a0 (alpha - alpha_i)`` on horseshoes over ``edges``."""
    y = 0.5 * (edges[1:] + edges[:-1])
    filaments = np.concatenate([edges, -edges])
    distance = y[:, None] - filaments[None, :]
    kernel = filament_filter(omega * np.abs(distance) / AIRSPEED) / (4 * np.pi * distance)
    panels = y.size
    strengths = np.zeros((2 * panels + 2, panels))  # horseshoe s: +G at inner edge, -G at outer, mirrored
    strengths[np.arange(panels), np.arange(panels)] = 1.0
    strengths[np.arange(1, panels + 1), np.arange(panels)] = -1.0
    strengths[panels + 1 + np.arange(panels), np.arange(panels)] = -1.0
    strengths[panels + 2 + np.arange(panels), np.arange(panels)] = 1.0
    influence = 0.5 * CHORD * kernel @ strengths  # alpha_i per c_l
    cl = np.linalg.solve(np.eye(panels) + SLOPE * influence, SLOPE * angle)
    return complex(np.diff(edges) @ cl / SEMI_SPAN)


def model_lift_transfer(omega: float, angle: np.ndarray, strips: int) -> complex:
    """The same with the modal lifting line's lag, eq. (3): ``a = (i omega + R)^-1 R N P c_l``."""
    y, w = gauss_points(strips, SEMI_SPAN)
    line = lifting_line(y, w, CHORD)
    rate = AIRSPEED * line.rate
    lagged = line.basis @ np.linalg.solve(1j * omega * np.eye(line.modes) + rate, rate @ line.projection)
    cl = np.linalg.solve(np.eye(strips) + SLOPE * lagged, SLOPE * angle(y / SEMI_SPAN))
    return complex(w @ cl / SEMI_SPAN)


@pytest.mark.parametrize("shape", ["uniform", "flapping"])
def test_trailing_wake_lag_against_exact_kernel(shape: str) -> None:
    angle = (lambda eta: np.ones_like(eta)) if shape == "uniform" else (lambda eta: eta)
    edges = np.linspace(0.0, SEMI_SPAN, REFERENCE_PANELS + 1)
    eta = 0.5 * (edges[1:] + edges[:-1]) / SEMI_SPAN
    exact0, model0 = exact_lift_transfer(0.0, angle(eta), edges), model_lift_transfer(0.0, angle, 20)
    for reduced in (0.5, 1.0, 3.0, 5.0):
        omega = reduced * AIRSPEED / SEMI_SPAN
        exact = exact_lift_transfer(omega, angle(eta), edges) / exact0
        model = model_lift_transfer(omega, angle, 20) / model0
        bound = TRANSFER_TOLERANCE[1.0 if reduced <= 1.0 else 5.0]
        assert abs(model - exact) <= bound * abs(exact), (reduced, model, exact)
