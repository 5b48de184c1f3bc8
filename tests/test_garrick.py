"""Validation of ``aero.model: theodorsen`` against Theodorsen (NACA 496) and Garrick (NACA 567).

Reference theory (per unit span, ``b`` semi-chord, ``a`` pitch axis aft of mid-chord in
semi-chords, ``U`` airspeed, ``k = omega b / U``; lengths in ``b``, time in ``b / U``; motion
``h = h_A sin(wt)`` (down), ``theta = theta_A sin(wt + psi)`` (nose up); phasors
``h_hat = h_A / b``, ``theta_hat = theta_A e^{i psi}``):

- ``Q = theta (1 + i k (1/2 - a)) + i k h`` (3/4-chord downwash / U),
- ``L / (rho U^2 b) = pi (-k^2 h + i k theta + a k^2 theta) + 2 pi C Q``,
- ``M / (rho U^2 b^2) = pi (-a k^2 h - i k (1/2 - a) theta + (1/8 + a^2) k^2 theta) + 2 pi (a + 1/2) C Q``,
- suction ``S / (rho U^2 b) = 2 pi (C Q - i k theta / 2)^2`` (time domain),
- ``C_T = <S - L theta> / (rho U^2 b) = pi |C Q - i k theta / 2|^2 - Re(L conj(theta)) / 2``,
- ``C_P = <L h_dot - M theta_dot> / (rho U^3 b) = Re(L conj(i k h)) / 2 - Re(M conj(i k theta)) / 2``.

``C_T`` and ``C_P`` are per ``1/2 rho U^2 c`` and ``1/2 rho U^3 c`` (chord-based). Closed forms
derived from these (``garrick_heave``, ``garrick_pitch``): pure heave
``C_T = pi k^2 (h_A/b)^2 (F^2 + G^2)``, ``C_P = pi k^2 (h_A/b)^2 F``, ``eta = (F^2 + G^2) / F``
(per ``1/2 rho U^2 b`` — semi-chord based — the thrust coefficient is ``2 pi k^2 ...``);
pure pitch ``C_T = pi A^2 [(F - G kap)^2 + (G + F kap - k/2)^2] - pi A^2 [a k^2 + 2 (F - G kap)] / 2``,
``C_P = pi A^2 k [k (1/2 - a) - 2 (a + 1/2)(G + F kap)] / 2`` with ``kap = k (1/2 - a)``.
Cross-checks of the theory itself: the energy balance ``C_P - C_T = pi (F - F^2 - G^2) |Q|^2``
(the energy left in the wake depends on the shed circulation, i.e. on ``Q``, alone — fixed by
the heave case, it then tests every pitch term), and the limit cases ``k -> 0`` (steady pitch:
no thrust) and ``Q = 0`` (no circulation, no wake: ``eta = 1`` exactly).

The model runs through the whole pipeline (``flapocp.evaluate`` on
``problems/garrick_heave.yaml``): its error against Garrick with the exact ``C(k)`` is the model
error (rational approximation of ``C``) plus the discretisation/nonlinearity error, which is
measured separately against the same frequency-domain theory evaluated with the model's own
rational ``C(k)`` (``theodorsen_approximation``).

Run ``python tests/test_garrick.py`` for the error table, ``python tests/test_garrick.py fit``
to redo the offline fit of the rational approximations stored in ``flapocp.model.unsteady``.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

scipy_special = pytest.importorskip("scipy.special")
from scipy.special import hankel2  # noqa: E402

from flapocp.model.dynamics import build_model  # noqa: E402
from flapocp.model.theodorsen_function import RATIONAL_APPROXIMATIONS, theodorsen_approximation  # noqa: E402
from flapocp.model.unsteady import pitch_axis_position  # noqa: E402
from flapocp.spec import load_problem  # noqa: E402

# garrick_heave.yaml: b = 0.1 m, U = 10 m/s, rho = 1.225, span 1 m, one strip
SEMI_CHORD, AIRSPEED, DENSITY = 0.1, 10.0, 1.225
#: small amplitude: the largest quasi-steady angle of attack, rad (nonlinear terms ~ 1e-6)
ANGLE = 2.0e-3
K_FAST = (0.05, 0.5, 3.0)
K_SWEEP = (0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0)


# ------------------------------------------------------------------------- reference theory
def theodorsen_exact(k):
    """``C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k))``."""
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def downwash(k, h, theta_amp, psi, a):
    """Phasor of ``Q / U`` (3/4-chord downwash)."""
    theta = theta_amp * np.exp(1j * psi)
    return theta * (1 + 1j * k * (0.5 - a)) + 1j * k * h


def garrick_phasor(k, h, theta_amp, psi, a, c_of_k):
    """(C_T, C_P) of harmonic heave ``h`` (in b) and pitch by complex amplitudes."""
    ik = 1j * k
    theta = theta_amp * np.exp(1j * psi)
    q = downwash(k, h, theta_amp, psi, a)
    lift = np.pi * (-(k**2) * h + ik * theta + a * k**2 * theta) + 2 * np.pi * c_of_k * q
    moment = np.pi * (-a * k**2 * h - (0.5 - a) * ik * theta + (0.125 + a**2) * k**2 * theta)
    moment = moment + 2 * np.pi * (a + 0.5) * c_of_k * q
    power = 0.5 * np.real(lift * np.conj(ik * h)) - 0.5 * np.real(moment * np.conj(ik * theta))
    thrust = np.pi * abs(c_of_k * q - ik * theta / 2) ** 2 - 0.5 * np.real(lift * np.conj(theta))
    return thrust, power


def garrick_heave(k, h, c_of_k):
    """Closed form, pure heave: (C_T, C_P, efficiency)."""
    f, g = c_of_k.real, c_of_k.imag
    return np.pi * k**2 * h**2 * (f * f + g * g), np.pi * k**2 * h**2 * f, (f * f + g * g) / f


def garrick_pitch(k, theta_amp, a, c_of_k):
    """Closed form, pure pitch about ``a``: (C_T, C_P) (derived by hand, module docstring)."""
    f, g = c_of_k.real, c_of_k.imag
    kap = k * (0.5 - a)
    amp2 = theta_amp**2
    thrust = np.pi * amp2 * ((f - g * kap) ** 2 + (g + f * kap - k / 2) ** 2)
    thrust -= 0.5 * np.pi * amp2 * (a * k**2 + 2 * (f - g * kap))
    power = 0.5 * np.pi * amp2 * k * (k * (0.5 - a) - 2 * (a + 0.5) * (g + f * kap))
    return thrust, power


def wake_energy(k, h, theta_amp, psi, a, c_of_k):
    """``(<P> - U <T>) / (rho U^3 b) = pi (F - F^2 - G^2) |Q|^2``."""
    f, g = c_of_k.real, c_of_k.imag
    return np.pi * (f - f * f - g * g) * abs(downwash(k, h, theta_amp, psi, a)) ** 2


# --------------------------------------------------------------------------- the model run
MOTIONS = {
    # name: (pitch_axis, heave amplitude h_A/b as a function of k, pitch amplitude, phase)
    "heave": (0.25, lambda k: ANGLE / k, 0.0, 0.0),
    "pitch": (0.25, lambda k: 0.0, ANGLE, 0.0),
    # pitch about 0.4 c leading the heave by 90 deg, feathering ratio theta_A / (k h_A / b) = 1
    "combined": (0.4, lambda k: 0.5 * ANGLE / k, 0.5 * ANGLE, np.pi / 2),
}


def motion_parameters(motion, k):
    pitch_axis, heave, theta_amp, psi = MOTIONS[motion]
    return heave(k), theta_amp, psi, pitch_axis_position(pitch_axis)


def model_coefficients(motion, k, lag_states, intervals=60, degree=4):
    """(C_T, C_P, efficiency, status) of the pipeline's periodic orbit."""
    from flapocp import evaluate

    pitch_axis, _, _, _ = MOTIONS[motion]
    h, theta_amp, psi, _ = motion_parameters(motion, k)
    frequency = k * AIRSPEED / (2 * np.pi * SEMI_CHORD)
    problem = load_problem(
        "garrick_heave",
        [
            f"kinematics.frequency={frequency!r}",
            f"kinematics.heave_amplitude={h * SEMI_CHORD!r}",
            f"kinematics.pitch_amplitude={theta_amp!r}",
            f"kinematics.phase={psi!r}",
            f"wing.pitch_axis={pitch_axis}",
            f"aero.lag_states={lag_states}",
            f"discretization.intervals={intervals}",
            f"discretization.degree={degree}",
        ],
    )
    sol = evaluate(problem)
    m = sol.metrics
    assert sol.success, sol.status
    assert abs(m["reduced_frequency"] - k) < 1e-12
    c_t = m["mean_thrust"] / (DENSITY * AIRSPEED**2 * SEMI_CHORD)
    c_p = m["mean_power"] / (DENSITY * AIRSPEED**3 * SEMI_CHORD)
    return c_t, c_p, m["efficiency"], m["mean_drag"]


def errors(motion, k, c_t, c_p, c_of_k):
    """Relative errors (thrust, power, efficiency) against the phasor theory with ``c_of_k``.

    Pure pitch crosses zero thrust (near k = 0.9 about the quarter chord): there the thrust
    error is relative to ``max(|C_T|, C_P)`` and the efficiency error to ``max(|eta|, 1)``
    (the same number, as the power is exact). Heave and combined motion: plain relative errors.
    """
    h, theta_amp, psi, a = motion_parameters(motion, k)
    ref_t, ref_p = garrick_phasor(k, h, theta_amp, psi, a, c_of_k)
    ref_eta = ref_t / ref_p
    pitch = motion == "pitch"
    return (
        abs(c_t - ref_t) / (max(abs(ref_t), ref_p) if pitch else abs(ref_t)),
        abs(c_p - ref_p) / ref_p,
        abs(c_t / c_p - ref_eta) / (max(abs(ref_eta), 1.0) if pitch else abs(ref_eta)),
    )


# ------------------------------------------------------------------- the theory, no solver
@pytest.mark.parametrize("k", [0.01, 0.05, 0.3, 1.0, 3.0, 10.0])
def test_closed_forms_match_the_phasor_computation(k: float) -> None:
    c = theodorsen_exact(k)
    t, p, eta = garrick_heave(k, 0.3, c)
    t2, p2 = garrick_phasor(k, 0.3, 0.0, 0.0, -0.5, c)
    assert t == pytest.approx(t2, rel=1e-12) and p == pytest.approx(p2, rel=1e-12)
    assert eta == pytest.approx(t2 / p2, rel=1e-12)
    for a in (-1.0, -0.5, -0.2, 0.0, 0.6, 1.0):
        t, p = garrick_pitch(k, 0.1, a, c)
        t2, p2 = garrick_phasor(k, 0.0, 0.1, 0.7, a, c)
        assert t == pytest.approx(t2, rel=1e-12, abs=1e-15)
        assert p == pytest.approx(p2, rel=1e-12, abs=1e-15)


def test_energy_balance_of_the_theory() -> None:
    """P - U T is the wake's energy, a function of Q alone: tests every pitch and cross term."""
    rng = np.random.default_rng(5)
    for _ in range(200):
        k = float(np.exp(rng.uniform(np.log(0.01), np.log(10))))
        h, theta_amp, psi, a = rng.uniform(0, 1), rng.uniform(0, 0.3), rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1)
        c = theodorsen_exact(k)
        t, p = garrick_phasor(k, h, theta_amp, psi, a, c)
        assert p - t == pytest.approx(wake_energy(k, h, theta_amp, psi, a, c), rel=1e-10, abs=1e-14)
        assert p - t >= 0.0


def test_limit_cases_of_the_theory() -> None:
    # heave efficiency -> 1 (k -> 0) and -> 1/2 (k -> inf)
    assert garrick_heave(1e-5, 1.0, theodorsen_exact(1e-5))[2] == pytest.approx(1.0, abs=1e-3)
    assert garrick_heave(1e4, 1.0, theodorsen_exact(1e4))[2] == pytest.approx(0.5, abs=1e-3)
    # steady pitch about any axis: no thrust, no power, as k -> 0
    for a in (-0.5, 0.0, 0.5):
        t, p = garrick_pitch(1e-6, 0.1, a, theodorsen_exact(1e-6))
        assert abs(t) < 1e-5 and abs(p) < 1e-5
    # pitch about the quarter chord: the power is the added-mass term pi A^2 k^2 / 2 alone
    t, p = garrick_pitch(0.7, 0.1, -0.5, theodorsen_exact(0.7))
    assert p == pytest.approx(np.pi * 0.01 * 0.49 / 2, rel=1e-12)
    # motion with Q = 0 (no circulation, no wake): P = U T exactly
    k, a, theta_amp = 0.8, 0.2, 0.05
    theta = theta_amp * np.exp(0.3j)
    h = -theta * (1 + 1j * k * (0.5 - a)) / (1j * k)
    t, p = garrick_phasor(k, abs(h), theta_amp, 0.3 - np.angle(h), a, theodorsen_exact(k))
    assert abs(downwash(k, abs(h), theta_amp, 0.3 - np.angle(h), a)) < 1e-14
    assert p == pytest.approx(t, rel=1e-12)


@pytest.mark.parametrize("lag_states", sorted(RATIONAL_APPROXIMATIONS))
def test_stored_rational_approximations_within_their_stated_error(lag_states: int) -> None:
    approx = RATIONAL_APPROXIMATIONS[lag_states]
    assert approx.states == lag_states
    assert sum(approx.gains) == pytest.approx(0.5, abs=1e-15)
    assert all(beta > 0 for beta in approx.poles)
    k = np.geomspace(*approx.k_range, 20001)
    exact = theodorsen_exact(k)
    error = np.abs(theodorsen_approximation(k, lag_states) - exact) / np.abs(exact)
    assert error.max() <= approx.max_relative_error
    if approx.max_wake_energy_error is not None:
        energy = exact.real - np.abs(exact) ** 2
        fitted = theodorsen_approximation(k, lag_states)
        energy_error = np.abs(fitted.real - np.abs(fitted) ** 2 - energy) / energy
        assert energy_error.max() <= approx.max_wake_energy_error
    # the ends: C(0) = 1, C(inf) = 1/2
    assert theodorsen_approximation(0.0, lag_states) == pytest.approx(1.0)
    assert theodorsen_approximation(1e12, lag_states) == pytest.approx(0.5)


def test_model_states_and_scales() -> None:
    problem = load_problem("bird_scale_flexible", ["aero.model=theodorsen", "aero.lag_states=4"])
    model = build_model(problem)
    assert model.state_count == 12 + 4 * problem.aero.strips
    assert model.state_names[12] == "strip 1 aero lag 1"
    assert model.state_names[-1] == f"strip {problem.aero.strips} aero lag 4"
    assert np.all(model.state_scale > 0)


def test_low_frequency_limit_is_the_quasi_steady_model() -> None:
    """Large plunge velocity (45 deg inflow), k ~ 6e-4: with the lag states at their steady
    value the loads are the seed's quasi-steady ones (nonlinear inflow) up to O(k)."""
    settings = [
        "kinematics.frequency=0.01",
        "kinematics.heave_amplitude=95.0",
        "kinematics.pitch_mean=0.1",
        "kinematics.pitch_amplitude=0.05",
        "aero.cd0=0.02",
        "aero.cd_max=1.0",
        "aero.stall_angle=0.7",
        "wing.chord=0.12",
        "aero.airspeed=6.0",
    ]
    qs = build_model(load_problem("garrick_heave", settings + ["aero.model=quasi_steady"]))
    un_problem = load_problem("garrick_heave", settings)
    un = build_model(un_problem)
    p = un.parameter_values(un_problem)
    for tau in (0.0, 0.1, 0.3, 0.6, 0.85):
        out_qs = {n: float(v[0]) for n, v in zip(qs.outputs.name_out(), qs.outputs([], p, tau)) if v.numel() == 1}
        # the filter input at tau (the 3/4-chord upwash over U), the steady value of every lag state
        omega = 2 * np.pi * 0.01
        xi_dot = 95.0 * omega * np.cos(2 * np.pi * tau)
        theta = 0.1 + 0.05 * np.sin(2 * np.pi * tau + np.pi / 2)
        theta_dot = 0.05 * omega * np.cos(2 * np.pi * tau + np.pi / 2)
        wash = 6.0 * np.sin(theta) + xi_dot * np.cos(theta) + 0.06 * 1.0 * theta_dot
        out_un = {n: float(v[0]) for n, v in zip(un.outputs.name_out(), un.outputs(np.full(2, wash / 6.0), p, tau)) if v.numel() == 1}
        for name in ("lift", "thrust", "drag"):
            assert out_un[name] == pytest.approx(out_qs[name], rel=2e-3, abs=1e-3 * abs(out_qs["lift"]))


# ------------------------------------------------------------------ the model vs Garrick
def _check(motion: str, k: float, lag_states: int, thrust_tol: float, eta_tol: float, power_tol: float) -> None:
    c_t, c_p, eta, drag = model_coefficients(motion, k, lag_states)
    assert drag == 0.0
    # discretisation + nonlinearity: against the theory with the model's own C(k)
    disc = errors(motion, k, c_t, c_p, theodorsen_approximation(k, lag_states))
    assert max(disc) < 1e-4, disc
    err_t, err_p, err_eta = errors(motion, k, c_t, c_p, theodorsen_exact(k))
    assert err_t < thrust_tol and err_p < power_tol and err_eta < eta_tol, (err_t, err_p, err_eta)
    # energy balance of the model: <P> - U <T> = wake energy (+ no drag here)
    h, theta_amp, psi, a = motion_parameters(motion, k)
    wake = wake_energy(k, h, theta_amp, psi, a, theodorsen_approximation(k, lag_states))
    assert c_p - c_t == pytest.approx(wake, rel=1e-3, abs=1e-4 * c_p)


@pytest.mark.parametrize("k", K_FAST)
def test_heave_jones_two_states(k: float) -> None:
    """The target: efficiency within 3 %, thrust within 5 % with Jones' two states."""
    _check("heave", k, 2, thrust_tol=0.05, eta_tol=0.03, power_tol=0.05)


@pytest.mark.parametrize("lag_states", [4, 8])
@pytest.mark.parametrize("motion", sorted(MOTIONS))
@pytest.mark.parametrize("k", K_FAST)
def test_fitted_states_within_half_a_percent(k: float, motion: str, lag_states: int) -> None:
    _check(motion, k, lag_states, thrust_tol=0.005, eta_tol=0.005, power_tol=0.005)


@pytest.mark.slow
@pytest.mark.parametrize("k", K_SWEEP)
def test_heave_jones_two_states_sweep(k: float) -> None:
    _check("heave", k, 2, thrust_tol=0.05, eta_tol=0.03, power_tol=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("lag_states", [4, 6, 8])
@pytest.mark.parametrize("motion", sorted(MOTIONS))
@pytest.mark.parametrize("k", K_SWEEP)
def test_fitted_states_sweep(k: float, motion: str, lag_states: int) -> None:
    _check(motion, k, lag_states, thrust_tol=0.005, eta_tol=0.005, power_tol=0.005)


@pytest.mark.slow
def test_discretisation_converged() -> None:
    """Halving the interval length changes the metrics by < 1e-6 (relative)."""
    coarse = model_coefficients("combined", 3.0, 4, intervals=60, degree=4)
    fine = model_coefficients("combined", 3.0, 4, intervals=120, degree=5)
    assert coarse[0] == pytest.approx(fine[0], rel=1e-6)
    assert coarse[1] == pytest.approx(fine[1], rel=1e-6)


# ------------------------------------------------------------------- offline tools
def fit_rational(
    states: int,
    k_min: float,
    k_max: float,
    starts: int = 40,
    points: int = 400,
    seed: int = 1,
    wake_energy_target: bool = False,
):
    """Minimax-ish fit of ``C(k) ~ 1 - sum A_i ik / (ik + beta_i)``, ``sum A_i = 1/2``.

    Least squares of the complex relative error at ``points`` log-spaced k (and, with
    ``wake_energy_target``, of the relative error of ``E = F - |C|^2``), parameters ``log beta``
    and all but one ``A``; Lawson-type reweighting (30 passes) towards the minimax error; best
    of ``starts`` random starts. Returns (max error, gains, poles) sorted by pole.
    """
    from scipy.optimize import least_squares

    k = np.geomspace(k_min, k_max, points)
    exact = theodorsen_exact(k)
    rng = np.random.default_rng(seed)

    def unpack(x):
        return np.append(x[states:], 0.5 - np.sum(x[states:])), np.exp(x[:states])

    def approx(x):
        gains, poles = unpack(x)
        s = 1j * k[:, None]
        return 1 - np.sum(gains * s / (s + poles), axis=-1)

    energy = exact.real - np.abs(exact) ** 2

    def relative_errors(x):
        c = approx(x)
        e_c = (c - exact) / np.abs(exact)
        e_energy = (c.real - np.abs(c) ** 2 - energy) / energy if wake_energy_target else np.zeros(points)
        return e_c, e_energy

    def residual(x, weight):
        e_c, e_energy = relative_errors(x)
        return np.concatenate([e_c.real * weight[0], e_c.imag * weight[0], e_energy * weight[1]])

    best = None
    for _ in range(starts):
        x = np.concatenate([np.sort(rng.uniform(np.log(0.005), np.log(5.0), states)), np.full(states - 1, 0.5 / states)])
        weight = np.ones((2, points))
        for _ in range(30):
            x = least_squares(residual, x, args=(weight,), xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=4000).x
            err = np.abs(np.vstack(relative_errors(x)))
            weight = np.maximum(weight * np.sqrt(err / err.max()), 1e-3)
            weight /= weight.max()
        err = float(np.abs(np.vstack(relative_errors(x))).max())
        if best is None or err < best[0]:
            best = (err, x)
    gains, poles = unpack(best[1])
    order = np.argsort(poles)
    return best[0], gains[order], poles[order]


def _table() -> None:
    print("| motion | k | lag states | C_T | err C_T | err C_P | err eta | disc (max) |")
    print("|---|---|---|---|---|---|---|---|")
    for motion in sorted(MOTIONS):
        for lag_states in (2, 4, 6, 8):
            for k in K_SWEEP:
                c_t, c_p, eta, _ = model_coefficients(motion, k, lag_states)
                e = errors(motion, k, c_t, c_p, theodorsen_exact(k))
                d = errors(motion, k, c_t, c_p, theodorsen_approximation(k, lag_states))
                print(
                    f"| {motion} | {k} | {lag_states} | {c_t:.4e} | {e[0]:.2e} | {e[1]:.2e} | {e[2]:.2e} | {max(d):.1e} |"
                )


if __name__ == "__main__":
    if sys.argv[1:] == ["fit"]:
        for n, (lo, hi, starts, energy) in {4: (0.05, 3.0, 30, True), 6: (0.01, 10.0, 40, False), 8: (0.01, 10.0, 40, False)}.items():
            err, gains, poles = fit_rational(n, lo, hi, starts=starts, wake_energy_target=energy)
            print(n, (lo, hi), err, gains.tolist(), poles.tolist())
    else:
        _table()
