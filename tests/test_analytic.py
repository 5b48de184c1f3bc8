"""Tests of flapocp.analytic: the seed's closed forms (eqs. 8-16) against flapocp's docs/theory.md §4
rigid quasi-steady model, computed by brute-force quadrature (``reference_averages``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq, minimize_scalar
from scipy.special import jv

from flapocp import analytic as an

SMALL = dict(theta0=0.05, theta_a=0.02)


def ref(sr0: float, theta0: float, theta_a: float, **kw) -> dict[str, float]:
    return an.reference_averages(sr0, theta0, theta_a, **kw)


def rel(value: float, reference: float) -> float:
    return value / reference - 1.0


# ----------------------------------------------------------------------- exact p = 2
def test_p2_lift_identity() -> None:
    rng = np.random.default_rng(0)
    s, theta = rng.uniform(-5, 5, 200), rng.uniform(-1.5, 1.5, 200)
    brute = (1 + s**2) * np.sin(2 * (theta + np.arctan(s))) / 2
    assert np.allclose(an.sectional_lift_p2(s, theta), brute, atol=1e-12, rtol=1e-12)


def test_p2_expansion_has_minus_two_s_theta_squared() -> None:
    """The exact p = 2 lift is theta + s - s^2 theta - 2 s theta^2 - 2/3 theta^3 + O(5);
    the seed's eq. (7) has -(p-1) s theta^2 = -s theta^2 and no theta^3 term."""
    errs = []
    for lam in (1e-2, 5e-3):
        s, th = 0.7 * lam, 1.3 * lam
        series = th + s - s**2 * th - 2 * s * th**2 - 2 / 3 * th**3
        errs.append(abs(an.sectional_lift_p2(s, th) - series))
        seed = th + s - s**2 * th - s * th**2
        assert abs(an.sectional_lift_p2(s, th) - seed) > 0.5 * s * th**2
    assert 25 < errs[0] / errs[1] < 40          # O(lambda^5)


def test_bessel_series_matches_scipy() -> None:
    x = np.linspace(-8, 8, 161)
    for n in range(4):
        assert np.max(np.abs(an.bessel_j(n, x) - jv(n, x))) < 1e-13
    with pytest.raises(ValueError):
        an.bessel_j(0, 9.0)


@pytest.mark.parametrize("sr0,theta0,theta_a", [
    (0.3, 0.05, 0.02), (1.0, 0.2, 0.1), (2.0, 0.3, 0.3), (5.0, 0.2, 0.4), (12.0, 0.6, 0.8)])
def test_exact_lift_matches_reference(sr0: float, theta0: float, theta_a: float) -> None:
    assert abs(an.mean_lift_exact_p2(sr0, theta0, theta_a)
               - ref(sr0, theta0, theta_a)["lift"]) < 1e-10


def test_exact_sectional_lift_matches_time_average() -> None:
    t = 2 * np.pi * np.arange(256) / 256
    for sr, th0, tha in [(0.4, 0.1, 0.05), (3.0, 0.3, 0.5)]:
        brute = np.mean(an.sectional_lift_p2(sr * np.cos(t), th0 + tha * np.cos(t)))
        assert abs(an.mean_sectional_lift_exact_p2(sr, th0, tha) - brute) < 1e-12


# -------------------------------------------------------------------- eqs. (8), (9)
def test_eq8_integrates_to_eq9() -> None:
    eta, w = np.polynomial.legendre.leggauss(8)
    eta, w = (eta + 1) / 2, w / 2
    sr0, th0, tha = 0.8, 0.1, 0.2
    assert math.isclose(w @ an.printed_sectional_lift_eq8(sr0 * eta, th0, tha),
                        an.printed_mean_lift_eq9(sr0, th0, tha), rel_tol=1e-12)


def test_eq9_holds_for_small_angles() -> None:
    for sr0 in np.linspace(0.05, 0.5, 10):
        assert abs(rel(an.printed_mean_lift_eq9(sr0, **SMALL), ref(sr0, **SMALL)["lift"])) < 0.02


@pytest.mark.parametrize("sr0,theta0,theta_a", [(0.5, 0.3, 0.3), (1.0, 0.3, 0.3),
                                                (2.3, 0.05, 0.02), (1.0, 0.4, 0.4)])
def test_eq9_fails_outside_small_amplitude(sr0: float, theta0: float, theta_a: float) -> None:
    assert abs(rel(an.printed_mean_lift_eq9(sr0, theta0, theta_a),
                   ref(sr0, theta0, theta_a)["lift"])) > 0.10


def test_lift_series_error_orders() -> None:
    """Corrected series: error O(amplitude^5); eq. (9): O(amplitude^3)."""
    err_fix, err_seed = [], []
    for lam in (0.1, 0.05):
        args = (2 * lam, lam, 0.5 * lam)
        exact = ref(*args)["lift"]
        err_fix.append(abs(an.mean_lift_series_p2(*args) - exact))
        err_seed.append(abs(an.printed_mean_lift_eq9(*args) - exact))
    assert 25 < err_fix[0] / err_fix[1] < 40
    assert 6 < err_seed[0] / err_seed[1] < 10


def test_zero_lift_strouhal() -> None:
    assert math.isclose(an.printed_zero_lift_sr0_eq9(0.0), math.sqrt(6.0))
    assert math.isclose(an.zero_lift_sr0_exact_p2(0.0), math.sqrt(6.0))
    assert math.isclose(an.strouhal_from_sr0(math.sqrt(6.0)), 0.39, abs_tol=0.001)
    for tha, min_err in [(0.02, 0.01), (0.1, 0.05), (0.4, 0.25)]:
        exact = an.zero_lift_sr0_exact_p2(tha)
        for th0 in (0.05, 0.3):     # independent of theta0
            root = brentq(lambda s: ref(s, th0, tha)["lift"], 0.5, 3.0, xtol=1e-13)
            assert abs(root - exact) < 1e-9
        assert rel(an.printed_zero_lift_sr0_eq9(tha), exact) > min_err     # printed too high
        assert abs(exact - (-3 * tha + math.sqrt(6 + 9 * tha**2))) < tha**2


# ------------------------------------------------------------------ eqs. (11)-(13)
def test_exact_thrust_matches_reference_and_factorises() -> None:
    for sr0, tha in [(0.3, 0.02), (2.0, 0.3), (11.0, 0.1), (40.0, 0.02)]:
        for th0 in (0.0, 0.2, 0.5):
            t_ref = ref(sr0, th0, tha)["thrust"]
            assert abs(an.mean_thrust_exact_p2(sr0, th0, tha) - t_ref) < 1e-10 * max(1, t_ref)
            assert math.isclose(t_ref, math.cos(2 * th0) * ref(sr0, 0.0, tha)["thrust"],
                                rel_tol=1e-10)


def test_thrust_series_error_orders() -> None:
    """Corrected series: error O(amplitude^6); eq. (12): O(amplitude^4)."""
    err_fix, err_seed = [], []
    for lam in (0.1, 0.05):
        args = (2 * lam, lam, 0.5 * lam)
        exact = ref(*args)["thrust"]
        err_fix.append(abs(an.mean_thrust_series_p2(*args) - exact))
        err_seed.append(abs(an.printed_mean_thrust_eq12(*args) - exact))
    assert 50 < err_fix[0] / err_fix[1] < 80
    assert 12 < err_seed[0] / err_seed[1] < 20


def test_sectional_thrust_series_integrates() -> None:
    eta, w = np.polynomial.legendre.leggauss(8)
    eta, w = (eta + 1) / 2, w / 2
    args = (0.4, 0.1, 0.05)
    assert math.isclose(w @ an.mean_sectional_thrust_series_p2(args[0] * eta, *args[1:]),
                        an.mean_thrust_series_p2(*args), rel_tol=1e-12)
    assert math.isclose(w @ an.printed_sectional_thrust_eq12(args[0] * eta, *args[1:], True),
                        an.printed_mean_thrust_eq12(*args), rel_tol=1e-12)


def test_eq12_holds_for_small_sr_and_angles() -> None:
    # measured: within 2 % up to Sr0 = 0.26 (thA = 0.02) and 0.16 (thA = 0.1), theta0 = 0.05
    for tha, sr_max in [(0.02, 0.25), (0.1, 0.15)]:
        for sr0 in np.linspace(0.02, sr_max, 8):
            t_ref = ref(sr0, 0.05, tha)["thrust"]
            assert abs(rel(an.printed_mean_thrust_eq12(sr0, 0.05, tha), t_ref)) < 0.02
            assert abs(rel(an.mean_thrust_series_p2(sr0, 0.05, tha), t_ref)) < 1e-3


@pytest.mark.parametrize("sr0,theta0,theta_a", [(1.0, 0.05, 0.02), (2.0, 0.05, 0.1),
                                                (0.1, 0.4, 0.2), (0.3, 0.2, 0.4)])
def test_eq12_fails(sr0: float, theta0: float, theta_a: float) -> None:
    assert rel(an.printed_mean_thrust_eq12(sr0, theta0, theta_a),
               ref(sr0, theta0, theta_a)["thrust"]) > 0.10


def _numeric_thrust_optimum(theta_a: float) -> float:
    grid = np.geomspace(0.5, 60.0, 80)
    i = int(np.argmax([an.mean_thrust_exact_p2(s, 0.0, theta_a) for s in grid]))
    res = minimize_scalar(lambda s: -an.mean_thrust_exact_p2(s, 0.0, theta_a),
                          bracket=(grid[i - 1], grid[i], grid[i + 1]), tol=1e-10)
    return float(res.x)


@pytest.mark.parametrize("theta_a,err13,err14", [
    (0.05, (0.03, 0.07), 0.01), (0.1, (0.03, 0.07), 0.015), (0.2, (0.04, 0.08), 0.02),
    (0.4, (0.12, 0.20), 0.02), (0.6, (0.30, 0.40), 0.09)])
def test_thrust_optimal_strouhal(theta_a: float, err13: tuple[float, float],
                                 err14: float) -> None:
    """Measured: eq. (13)'s root 5-35 % too high; eq. (14)'s 9/(8 thA) within ~1.5 %
    for thA <= 0.4; the optimum is beyond zero lift and independent of theta0."""
    best = _numeric_thrust_optimum(theta_a)
    for th0 in (0.1, 0.4):
        t_best = ref(best, th0, theta_a)["thrust"]
        assert t_best >= ref(best * 1.01, th0, theta_a)["thrust"]
        assert t_best >= ref(best * 0.99, th0, theta_a)["thrust"]
        assert ref(best, th0, theta_a)["lift"] < 0.0
    lo, hi = err13
    assert lo < rel(an.printed_thrust_optimal_sr0_eq13(theta_a), best) < hi
    assert abs(rel(an.printed_thrust_optimal_sr0_eq14(theta_a), best)) < err14


def test_eq13_closed_root_and_approximation() -> None:
    tha = 0.05
    root = an.printed_thrust_optimal_sr0_eq13(tha)
    assert abs(tha / 4 + root / 3 - 9 / 32 * tha * root**2) < 1e-12
    assert math.isclose(an.printed_thrust_optimal_sr0_eq13(tha, approximate=True),
                        32 / (27 * tha))
    assert rel(root, 32 / (27 * tha)) < 0.01


# ----------------------------------------------------------------------- eq. (14)
def test_eq14_magnitude_only_at_very_high_sr() -> None:
    assert rel(an.printed_mean_thrust_eq14(2.0, **SMALL), ref(2.0, **SMALL)["thrust"]) > 0.4
    assert abs(rel(an.printed_mean_thrust_eq14(32.0, **SMALL),
                   ref(32.0, **SMALL)["thrust"])) < 0.03
    # the corrected limit carries cos(2 theta0) and 3 thA; it wins where the angles matter
    for sr0, th0, tha in [(32.0, 0.4, 0.2), (32.0, 0.2, 0.4)]:
        t_ref = ref(sr0, th0, tha)["thrust"]
        assert abs(rel(an.mean_thrust_asymptotic_p2(sr0, th0, tha), t_ref)) < 0.01
        assert abs(rel(an.printed_mean_thrust_eq14(sr0, th0, tha), t_ref)) > 0.1


def test_asymptotic_error_decays_like_log_squared_over_sr() -> None:
    scaled = [abs(an.mean_thrust_asymptotic_p2(s, 0.0, 1e-4)
                  - an.mean_thrust_exact_p2(s, 0.0, 1e-4, nodes=200)) * s / math.log(s) ** 2
              for s in (20.0, 80.0)]
    assert 0.15 < scaled[1] < scaled[0] < 0.35


# ----------------------------------------------------------------- eqs. (15), (16)
@pytest.mark.parametrize("p", [2.0, 2.6, 3.1, 4.0])
def test_net_power_efficiency_is_one(p: float) -> None:
    for sr0, th0, tha in [(0.3, 0.05, 0.02), (1.5, 0.2, 0.1), (4.0, 0.3, 0.4)]:
        r = ref(sr0, th0, tha, p=p)
        assert abs(r["efficiency_net"] - 1.0) < 1e-12


def test_mean_abs_closed_form() -> None:
    rng = np.random.default_rng(1)
    for a, beta in zip(rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)):
        kinks = sorted({0.0, math.pi / 2, math.acos(float(np.clip(-a / beta, -1, 1))), math.pi})
        brute = sum(quad(lambda t: abs(a * math.cos(t) + beta * math.cos(t) ** 2) / math.pi,
                         lo, hi, epsabs=1e-14)[0] for lo, hi in zip(kinks[:-1], kinks[1:]))
        assert abs(an._mean_abs_linear_quadratic(np.array(a), np.array(beta)) - brute) < 1e-10


@pytest.mark.parametrize("where,key", [("section", "power_abs_section"),
                                       ("root", "power_abs_root")])
def test_abs_power_leading_order(where: str, key: str) -> None:
    errs = []
    for lam in (0.1, 0.05):
        args = (2 * lam, 2 * lam, 0.5 * lam)    # theta0 large enough for sign changes
        errs.append(abs(rel(an.mean_abs_power_leading_p2(*args, where=where), ref(*args)[key])))
    assert errs[1] < 0.02 and 3 < errs[0] / errs[1] < 5        # relative error O(amp^2)


@pytest.mark.parametrize("strouhal", [0.02, 0.1, 0.3, 0.8])
def test_eq15_overestimates_the_beat_power(strouhal: float) -> None:
    sr0 = float(an.sr0_from_strouhal(strouhal))
    for th0, tha in [(0.05, 0.02), (0.2, 0.1), (0.2, 0.4)]:
        assert an.printed_beat_power_eq15(sr0, th0, tha) > 2 * ref(sr0, th0, tha)[
            "power_abs_section"]


def test_eq16_against_model_efficiencies() -> None:
    th0, tha = 0.2, 0.1
    eta = {st: ref(2 * math.pi * st, th0, tha) for st in (0.02, 0.1, 0.3, 0.8)}
    assert eta[0.3]["efficiency_abs"] > 0.99 > an.printed_efficiency_eq16(2 * math.pi * 0.3,
                                                                        th0, tha) + 0.7
    assert an.printed_efficiency_eq16(2 * math.pi * 0.02, th0, tha) > 1.0   # eta > 1 printed
    assert eta[0.02]["efficiency_abs"] < eta[0.1]["efficiency_abs"] < eta[0.3]["efficiency_abs"]
    assert abs(an.efficiency_abs_leading_p2(2 * math.pi * 0.1, th0, tha)
               - eta[0.1]["efficiency_abs"]) < 0.01


# ------------------------------------------------------------------ housekeeping
def test_reference_is_converged_at_high_sr() -> None:
    """Smooth means converge spectrally; the |power| means (kinks in time) like nt^-2."""
    a, b = ref(30.0, 0.2, 0.3), ref(30.0, 0.2, 0.3, nt=4000, ny=120)
    for key, tol in [("lift", 1e-10), ("thrust", 1e-10), ("power_abs_section", 1e-5),
                     ("power_abs_root", 1e-5)]:
        assert abs(a[key] - b[key]) < tol * max(1.0, abs(b[key]))


def test_vertical_force_and_units() -> None:
    r = ref(1.0, 0.1, 0.1, flap_amplitude=1e-9)
    assert math.isclose(r["vertical_force"], r["normal_force"], rel_tol=1e-12)
    assert ref(1.0, 0.1, 0.1, flap_amplitude=0.5)["vertical_force"] < r["normal_force"]
    newtons = an.normalised_force_to_newtons(0.1, 1.225, 6.0, 0.12, span=0.5)
    assert math.isclose(newtons, 0.5 * 1.225 * 36 * 0.12 * 2 * math.pi * 0.5 * 0.1)
    assert math.isclose(an.normalised_power_to_watts(0.1, 1.225, 6.0, 0.12, span=0.5),
                        6.0 * newtons)
    assert math.isclose(an.printed_mean_lift_eq9(0.5, 0.1, 0.1, span=0.5),
                        0.5 * an.printed_mean_lift_eq9(0.5, 0.1, 0.1))
