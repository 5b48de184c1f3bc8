"""Tests of flapocp.ocp.stability: Floquet multipliers by collocation sensitivities (method a)
and by CVODES variational equations (method b), against closed forms (damped oscillator,
docs/theory.md §7's exp(-zeta omega_1 T) for the wing in vacuum), the Mathieu stability chart,
scipy's solve_ivp, and each other (docs/theory.md §13)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flapocp.ocp import floquet as st
from flapocp.ocp import stability_constraint as sc
from flapocp.ocp.collocation import Transcription, transcribe

RESULTS = Path(__file__).resolve().parents[1] / "results"
#: the stability-constrained flagship with an inactive bound vs the flagship's reference optimum
FLAGSHIP_TOL = 1e-6


# ------------------------------------------------------------------ tiny models and orbits
def oscillator(forcing: float = 1.0) -> ca.Function:
    """x'' + 2 zeta w x' + w^2 x = F cos(2 pi tau) + F/2 sin(4 pi tau); p = [w, zeta, F]."""
    x, p, tau = ca.SX.sym("x", 2), ca.SX.sym("p", 3), ca.SX.sym("tau")
    w, zeta, amp = p[0], p[1], p[2] * forcing
    push = amp * (ca.cos(2 * ca.pi * tau) + 0.5 * ca.sin(4 * ca.pi * tau))
    xdot = ca.vertcat(x[1], -2 * zeta * w * x[1] - w**2 * x[0] + push)
    return ca.Function("oscillator", [x, p, tau], [xdot, x[0] ** 2])


def duffing() -> ca.Function:
    """Forced damped Duffing x'' + c x' + k x + b x^3 = F cos(2 pi tau); p = [c, k, b, F]."""
    x, p, tau = ca.SX.sym("x", 2), ca.SX.sym("p", 4), ca.SX.sym("tau")
    xdot = ca.vertcat(x[1], -p[0] * x[1] - p[1] * x[0] - p[2] * x[0] ** 3 + p[3] * ca.cos(2 * ca.pi * tau))
    return ca.Function("duffing", [x, p, tau], [xdot, x[0] ** 2])


def mathieu() -> ca.Function:
    """x'' + (delta + eps cos t) x = 0, t = 2 pi tau (period 2 pi); p = [delta, eps]."""
    x, p, tau = ca.SX.sym("x", 2), ca.SX.sym("p", 2), ca.SX.sym("tau")
    xdot = ca.vertcat(x[1], -(p[0] + p[1] * ca.cos(2 * ca.pi * tau)) * x[0])
    return ca.Function("mathieu", [x, p, tau], [xdot, x[0] ** 2])


def periodic_orbit(
    ode: ca.Function, p: np.ndarray, period: float, intervals: int, degree: int, scheme: str
) -> tuple[Transcription, np.ndarray]:
    """The collocation's periodic orbit by Newton's method from zero."""
    scale = np.ones(ode.size1_in(0))
    tr = transcribe(ode, ca.SX(ca.DM(p)), period, intervals, degree, scheme, scale, np.ones(1))
    fg = ca.Function("g", [tr.w], [tr.residuals, ca.jacobian(tr.residuals, tr.w)])
    w = np.zeros(tr.w.numel())
    for _ in range(30):
        g, jac = fg(w)
        step = np.linalg.solve(np.array(jac), np.array(g).ravel())
        w -= step
        if np.max(np.abs(step)) < 1e-13:
            break
    assert np.max(np.abs(np.array(fg(w)[0]))) < 1e-10
    return tr, w


def scipy_monodromy(ode: ca.Function, x0: np.ndarray, p: np.ndarray, period: float) -> np.ndarray:
    """Variational equations in physical time with DOP853 (an independent third method)."""
    nx = x0.size
    x = ca.SX.sym("x", nx)
    t = ca.SX.sym("t")
    xdot = ode(x, ca.DM(p), t / period)[0]
    rhs = ca.Function("rhs", [t, x], [xdot, ca.jacobian(xdot, x)])

    def f(time: float, z: np.ndarray) -> np.ndarray:
        value, jac = rhs(time, z[:nx])
        return np.concatenate([np.array(value).ravel(), (np.array(jac) @ z[nx:].reshape(nx, nx)).ravel()])

    z0 = np.concatenate([x0, np.eye(nx).ravel()])
    sol = solve_ivp(f, (0.0, period), z0, method="DOP853", rtol=1e-12, atol=1e-12)
    return sol.y[nx:, -1].reshape(nx, nx)


def radius(phi: np.ndarray) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(phi))))


def both(ode, p, period, intervals=40, degree=4, scheme="radau"):
    tr, w = periodic_orbit(ode, p, period, intervals, degree, scheme)
    phi_a = st.monodromy_from_collocation(ode, tr, w, p, period)
    x0 = tr.states(w)[0][0]
    phi_b = st.monodromy_from_cvodes(ode, x0, p, period)
    return tr, w, x0, phi_a, phi_b


def relative(a: float, b: float) -> float:
    return abs(a / b - 1.0)


# ------------------------------------------------------------------ damped oscillator
@pytest.mark.parametrize("intervals,degree,scheme", [(40, 4, "radau"), (20, 5, "radau"), (40, 3, "legendre")])
def test_damped_oscillator_multipliers(intervals: int, degree: int, scheme: str) -> None:
    """|mu| = exp(-zeta w T) for both multipliers of the forced damped oscillator."""
    w, zeta, period = 2 * np.pi * 1.3, 0.05, 1.0
    p = np.array([w, zeta, 1.0])
    tr, wv, x0, phi_a, phi_b = both(oscillator(), p, period, intervals, degree, scheme)
    assert np.max(np.abs(x0)) > 1e-3  # the orbit is not trivial
    exact = math.exp(-zeta * w * period)
    for phi in (phi_a, phi_b):
        moduli = np.abs(np.linalg.eigvals(phi))
        assert np.max(np.abs(moduli / exact - 1.0)) < 1e-6
    summary = st.floquet_summary(phi_a, phi_b, ["x", "x rate"])
    assert relative(summary["spectral_radius"], exact) < 1e-6
    assert relative(summary["spectral_radius_check"], exact) < 1e-6
    assert summary["multiplier_modes"] == ["x", "x"]
    (re0, im0), (re1, im1) = summary["multipliers"]
    assert re0 == pytest.approx(re1) and im0 == pytest.approx(-im1) and im0 > 0


def test_collocation_converges_at_radau_order() -> None:
    """Method (a) is Radau IIA on the variational equations: error ~ h^(2d-1) at the nodes."""
    w, zeta = 2 * np.pi * 1.3, 0.05
    p, exact = np.array([w, zeta, 1.0]), math.exp(-zeta * w)
    errors = []
    for n in (20, 40):
        tr, wv = periodic_orbit(oscillator(), p, 1.0, n, 3, "radau")
        errors.append(abs(radius(st.monodromy_from_collocation(oscillator(), tr, wv, p, 1.0)) / exact - 1))
    assert 2**5 * 0.8 < errors[0] / errors[1] < 2**5 * 1.2


def test_scaled_unknowns_and_trailing_entries() -> None:
    """Phi is physical whatever the state scaling; trailing NLP unknowns in w are ignored."""
    ode, p = oscillator(), np.array([2 * np.pi * 1.3, 0.05, 1.0])
    tr, w = periodic_orbit(ode, p, 1.0, 40, 4, "radau")
    scale = np.array([0.02, 3.0])
    scaled = transcribe(ode, ca.SX(ca.DM(p)), 1.0, 40, 4, "radau", scale, np.ones(1))
    x_start, x_colloc = tr.states(w)
    quads = np.array(tr.layout.split(w)[2]).reshape(40, -1)
    w_scaled = np.concatenate([scaled.initial_w(x_start, x_colloc, quads), [7.0, -3.0]])
    phi = st.monodromy_from_collocation(ode, tr, w, p, 1.0)
    phi_scaled = st.monodromy_from_collocation(ode, scaled, w_scaled, p, 1.0)
    assert np.allclose(phi, phi_scaled, rtol=1e-12, atol=1e-12)
    phi_b = st.monodromy_from_cvodes(ode, x_start[0], p, 1.0, state_scale=scale)
    assert np.max(np.abs(phi_b - phi)) < 1e-6 * np.max(np.abs(phi))


# ------------------------------------------------------------------ nonlinear orbit
def test_duffing_nonlinear_orbit() -> None:
    """A strongly nonlinear forced Duffing orbit (Jacobian varies along it): methods (a), (b)
    and scipy agree, and det Phi = exp(-c T) (Liouville, trace J = -c)."""
    c, period = 0.5, 1.0
    p = np.array([c, 1.0, 5.0, 30.0])
    tr, w, x0, phi_a, phi_b = both(duffing(), p, period)
    assert np.max(np.abs(tr.states(w)[1][..., 0])) > 0.8  # b x^3 = 2.6 > k x = 0.8
    phi_s = scipy_monodromy(duffing(), x0, p, period)
    size = np.max(np.abs(phi_s))
    assert np.max(np.abs(phi_a - phi_s)) < 1e-6 * size
    assert np.max(np.abs(phi_b - phi_s)) < 1e-6 * size
    assert relative(np.linalg.det(phi_a), math.exp(-c * period)) < 1e-8
    assert relative(radius(phi_a), radius(phi_b)) < 1e-6


# ------------------------------------------------------------------ Mathieu chart
MATHIEU = [
    # delta, eps, stable: first tongue 1/4 +- eps/2 - eps^2/8, second 1 - eps^2/12 .. 1 + 5 eps^2/12
    (0.25, 0.1, False),
    (0.5, 0.1, True),
    (0.15, 0.3, False),
    (0.35, 0.3, False),
    (0.8, 0.3, True),
    (1.0, 0.3, False),
    (1.1, 0.3, True),
]


@pytest.mark.parametrize("delta,eps,stable", MATHIEU)
def test_mathieu_chart(delta: float, eps: float, stable: bool) -> None:
    """x'' + (delta + eps cos t) x = 0: the chart's tongues; (a), (b), scipy agree to 1e-6."""
    period, p = 2 * np.pi, np.array([delta, eps])
    tr, w, x0, phi_a, phi_b = both(mathieu(), p, period)
    phi_s = scipy_monodromy(mathieu(), x0, p, period)
    size = np.max(np.abs(phi_s))
    assert np.max(np.abs(phi_a - phi_s)) < 1e-6 * size
    assert np.max(np.abs(phi_b - phi_s)) < 1e-6 * size
    for phi in (phi_a, phi_b):
        assert abs(np.linalg.det(phi) - 1.0) < 1e-6  # Hamiltonian: area preserving
        if stable:
            assert np.allclose(np.abs(np.linalg.eigvals(phi)), 1.0, atol=1e-6)
        else:
            assert radius(phi) > 1.01
    assert relative(radius(phi_a), radius(phi_b)) < 1e-6


def test_mathieu_first_tongue_growth_rate() -> None:
    """At delta = 1/4 the Floquet exponent is eps/2 to first order in eps."""
    eps = 0.02
    tr, w, x0, phi_a, phi_b = both(mathieu(), np.array([0.25, eps]), 2 * np.pi)
    exponent = math.log(radius(phi_a)) / (2 * np.pi)
    assert exponent == pytest.approx(eps / 2, rel=0.01)


# ------------------------------------------------------------------ labels and summary
def test_mode_labels() -> None:
    assert st.mode_label("bending mode 2 rate") == "bending 2"
    assert st.mode_label("torsion mode 1") == "torsion 1"
    assert st.mode_label("aero lag 1, strip 3") == "aero lag"
    assert st.mode_label("strip 3 aero lag 1") == "aero lag"  # the names model.dynamics gives
    assert st.mode_label("x rate") == "x"


def test_participation_labels_ignore_units() -> None:
    """Two decoupled oscillators in wing-like state order, one with states in tiny units:
    each multiplier is labelled with its own mode whatever the units."""
    def block(w: float, zeta: float, period: float) -> np.ndarray:
        a = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
        values, vectors = np.linalg.eig(a * period)
        return np.real(vectors @ np.diag(np.exp(values)) @ np.linalg.inv(vectors))

    slow, fast = block(30.0, 0.02, 0.25), block(600.0, 0.02, 0.25)  # radii 0.861, 0.050
    phi = np.zeros((4, 4))
    # states: bending 1, torsion 1, bending 1 rate, torsion 1 rate
    phi[np.ix_([1, 3], [1, 3])] = slow
    phi[np.ix_([0, 2], [0, 2])] = fast
    names = ["bending mode 1", "torsion mode 1", "bending mode 1 rate", "torsion mode 1 rate"]
    for units in (np.ones(4), np.array([1e-6, 1.0, 1e3, 1e-4])):
        scaled = units[:, None] * phi / units[None, :]
        summary = st.floquet_summary(scaled, scaled, names)
        assert summary["multiplier_modes"] == ["torsion 1", "torsion 1", "bending 1", "bending 1"]
        assert summary["spectral_radius"] == pytest.approx(math.exp(-0.02 * 30 * 0.25), rel=1e-12)
        moduli = np.hypot(*np.array(summary["multipliers"]).T)
        assert np.all(np.diff(moduli) <= 1e-15)


def test_no_states() -> None:
    """A rigid quasi-steady wing has no states: radius 0.0 and empty lists."""
    x, p, tau = ca.SX.sym("x", 0), ca.SX.sym("p", 1), ca.SX.sym("tau")
    ode = ca.Function("rigid", [x, p, tau], [ca.SX(0, 1), p[0] * ca.sin(2 * ca.pi * tau)])
    assert st.monodromy_from_cvodes(ode, np.zeros(0), np.ones(1), 1.0).shape == (0, 0)
    tr = transcribe(ode, ca.SX(ca.DM([1.0])), 1.0, 4, 3, "radau", np.ones(0), np.ones(1))
    phi = st.monodromy_from_collocation(ode, tr, np.zeros(tr.layout.size), np.ones(1), 1.0)
    assert phi.shape == (0, 0)
    assert st.floquet_summary(phi, phi, []) == {
        "spectral_radius": 0.0, "spectral_radius_check": 0.0, "multipliers": [], "multiplier_modes": []}


# ------------------------------------------------------------------ the flexible wing
def wing_stability(overrides: list[str]) -> tuple[dict, float, np.ndarray, np.ndarray]:
    """(summary, exp(-zeta omega_1 T), Phi_a, Phi_b) of bird_scale_flexible's orbit at its guess."""
    from flapocp.model.dynamics import build_model
    from flapocp.ocp.orbit import solve_orbit
    from flapocp.ocp.nlp import build_nlp
    from flapocp.spec import load_problem

    problem = load_problem("bird_scale_flexible", overrides=overrides)
    model = build_model(problem)
    nlp = build_nlp(problem, model, free=False)
    p = model.parameter_values(problem)
    orbit = solve_orbit(nlp, p)
    assert orbit.outcome.success
    period = 1.0 / p[model.parameters.index("kinematics.frequency")]
    tr = nlp.transcription
    phi_a = st.monodromy_from_collocation(model.ode, tr, orbit.w, p, period)
    x0 = tr.states(orbit.w)[0][0]
    phi_b = st.monodromy_from_cvodes(model.ode, x0, p, period, tr.state_scale)
    youngs = p[model.parameters.index("structure.youngs_modulus")]
    omega_1 = math.sqrt(youngs) * model.matrices.coupled_omega_per_sqrt_e[0]
    vacuum = math.exp(-problem.structure.damping_ratio * omega_1 * period)
    return st.floquet_summary(phi_a, phi_b, model.state_names), vacuum, phi_a, phi_b


def test_wing_in_vacuum_decays_at_first_mode_damping() -> None:
    """docs/theory.md §7: rho = 0, modal damping zeta: spectral radius = exp(-zeta omega_1 T), already
    on the coarse grid N = 40, Radau degree 3 (method (a) 3.7e-7 off, method (b) 1e-13)."""
    summary, vacuum, _, _ = wing_stability(
        ["aero.air_density=0", "discretization.intervals=40", "discretization.degree=3"])
    assert relative(summary["spectral_radius"], vacuum) < 1e-6
    assert relative(summary["spectral_radius_check"], vacuum) < 1e-6
    assert summary["multiplier_modes"][:2] == ["bending 1", "bending 1"]
    assert len(summary["multipliers"]) == 12


def test_wing_in_air_methods_agree() -> None:
    """In air the two methods agree to 1e-6 from Radau degree 4 on 40 intervals (5e-7; the
    default degree 3 gives 2e-5, see the slow convergence test)."""
    summary, vacuum, phi_a, phi_b = wing_stability(["discretization.intervals=40", "discretization.degree=4"])
    assert relative(summary["spectral_radius"], summary["spectral_radius_check"]) < 1e-6
    assert summary["spectral_radius"] < 0.5 * vacuum  # the air damps the flapping wing strongly
    # the second pair (a faster mode) converges more slowly: 7e-5 here
    second_a = np.sort(np.abs(np.linalg.eigvals(phi_a)))[::-1][2]
    second_b = np.sort(np.abs(np.linalg.eigvals(phi_b)))[::-1][2]
    assert relative(second_a, second_b) < 3e-4


@pytest.mark.slow
@pytest.mark.parametrize("intervals,degree,bound", [(40, 3, 5e-5), (80, 3, 3e-6), (80, 4, 1e-8), (40, 5, 1e-9)])
def test_wing_in_air_convergence(intervals: int, degree: int, bound: float) -> None:
    """Agreement of (a) with (b) in air as the grid is refined (measured: 2.3e-5, 1.0e-6,
    3.5e-9, 2.1e-10)."""
    summary, _, _, _ = wing_stability([f"discretization.intervals={intervals}", f"discretization.degree={degree}"])
    assert relative(summary["spectral_radius"], summary["spectral_radius_check"]) < bound


# ------------------------------------------------------------------ the NLP constraint
def test_spectral_radius_rows_in_an_nlp() -> None:
    """The NLP rows on the oscillator with free damping: minimise zeta subject to
    spectral_radius <= 0.9. The variational unknowns reproduce method (a) exactly, and the
    optimum sits on the bound: exp(-zeta w T) = r, i.e. zeta = -ln(r) / (w T)."""
    from flapocp.stdio import stdout_to_stderr

    ode, w0, r, n, d = oscillator(), 2 * np.pi * 1.3, 0.9, 20, 4
    u = ca.MX.sym("u")
    p_expr = ca.vertcat(w0, u, 1.0)
    tr = transcribe(ode, p_expr, 1.0, n, d, "radau", np.ones(2), np.ones(1))
    guess = np.array([w0, 0.05, 1.0])
    tr_g, w_g = periodic_orbit(ode, guess, 1.0, n, d, "radau")
    phi_g = st.monodromy_from_collocation(ode, tr_g, w_g, guess, 1.0)
    extra = sc.spectral_radius_rows(ode, tr, p_expr, 1.0, r, similarity=sc.modal_similarity(phi_g),
                                    state_names=["x", "x rate"], leading=sc.dominant_modes(phi_g, 1))
    assert extra.unknowns.numel() == 4 * n * (d + 1) == extra.rows.numel() - 1 == len(extra.labels) - 1
    assert extra.labels[-1] == "spectral_radius <= 0.9"
    y0 = extra.initial_unknowns(ode, tr, w_g, guess, 1.0)
    phi_y = np.array(ca.Function("phi", [tr.w, u, extra.unknowns], [extra.phi_columns])(w_g, 0.05, y0))
    assert np.max(np.abs(phi_y - phi_g @ extra.similarity)) < 1e-12
    residual = ca.Function("rows", [tr.w, u, extra.unknowns], [extra.rows[:-1]])(w_g, 0.05, y0)
    assert np.max(np.abs(np.array(residual))) < 1e-12
    v = ca.vertcat(tr.w, u, extra.unknowns)
    g = ca.vertcat(tr.residuals, extra.rows)
    n_eq = tr.residuals.numel()
    with stdout_to_stderr():
        solver = ca.nlpsol("s", "ipopt", {"x": v, "f": u**2, "g": g},
                           {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-10}})
        result = solver(x0=np.concatenate([w_g, [0.05], y0]),
                        lbg=np.concatenate([np.zeros(n_eq), extra.lower]),
                        ubg=np.concatenate([np.zeros(n_eq), extra.upper]),
                        lbx=np.r_[np.full(tr.w.numel(), -np.inf), 0.0, np.full(extra.unknowns.numel(), -np.inf)])
    assert solver.stats()["success"]
    x = np.array(result["x"]).ravel()
    zeta = x[tr.w.numel()]
    p_opt = np.array([w0, zeta, 1.0])
    rho = radius(st.monodromy_from_collocation(ode, tr, x[: tr.w.numel()], p_opt, 1.0))
    assert 0.999 * r < rho <= r * (1 + 1e-8)
    assert zeta == pytest.approx(-math.log(r) / w0, rel=2e-3)


def test_matrix_power_bound() -> None:
    """rho <= bound; exact for a normal complex pair with leading = 2."""
    rotation = 0.5 * np.array([[math.cos(0.7), -math.sin(0.7)], [math.sin(0.7), math.cos(0.7)]])
    exact = sc.matrix_power_bound(2, 1.0, leading=2)(rotation.ravel(order="F"))
    assert math.exp(float(exact)) == pytest.approx(0.5, rel=1e-12)
    rng = np.random.default_rng(3)
    for _ in range(5):
        b = rng.normal(size=(4, 4))
        bound = math.exp(float(sc.matrix_power_bound(4, 1.0)(b.ravel(order="F"))))
        assert radius(b) <= bound * (1 + 1e-12)


def test_no_constraint_leaves_the_nlp_unchanged() -> None:
    """Without a spectral_radius constraint (or with stability=False) no unknown or row is added."""
    from flapocp.model.dynamics import build_model
    from flapocp.ocp.nlp import build_nlp
    from flapocp.spec import load_problem

    plain = load_problem("bird_scale_flexible_max_efficiency", overrides=["discretization.intervals=8"])
    stable = load_problem("bird_scale_flexible_stable_max_efficiency", overrides=["discretization.intervals=8"])
    model = build_model(plain)
    reference = build_nlp(plain, model)
    assert reference.stability_rows is None and reference.v.numel() == reference.layout.variational_offset
    dropped = build_nlp(stable, model, stability=False)
    assert dropped.v.numel() == reference.v.numel() and dropped.constraint_labels == reference.constraint_labels
    with_rows = build_nlp(stable, model, modes=4)
    assert with_rows.constraint_labels[-1] == "spectral_radius <= 0.98"
    assert with_rows.v.numel() == reference.v.numel() + 8 * 4 * 12 * 4


def test_custom_derivatives_match_casadi() -> None:
    """The hand-assembled jac_g / hess_lag of the NLP with the constraint equal CasADi's AD."""
    from flapocp.model.dynamics import build_model
    from flapocp.ocp.nlp import build_nlp
    from flapocp.spec import load_problem

    problem = load_problem("bird_scale_flexible_stable_max_efficiency", overrides=["discretization.intervals=3"])
    model = build_model(problem)
    rng = np.random.default_rng(0)
    nlp = build_nlp(problem, model, modes=4, similarity=np.linalg.qr(rng.normal(size=(12, 12)))[0], leading=2)
    v = 0.1 * rng.normal(size=nlp.v.numel())
    v[nlp.layout.decision_offset : nlp.layout.variational_offset] = 0.5
    p, lam = model.parameter_values(problem), rng.normal(size=nlp.constraints.numel())
    g, jac = nlp.derivatives["jac_g"](v, p)
    hess = nlp.derivatives["hess_lag"](v, p, 0.7, lam)
    lam_f, lam_g = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.constraints.numel())
    ref = ca.Function("ref", [nlp.v, nlp.p_nlp, lam_f, lam_g], [
        ca.jacobian(nlp.constraints, nlp.v),
        ca.triu(ca.hessian(lam_f * nlp.objective + ca.dot(lam_g, nlp.constraints), nlp.v)[0])])
    jac_ref, hess_ref = ref(v, p, 0.7, lam)
    assert float(ca.mmax(ca.fabs(jac - jac_ref))) < 1e-9 * float(ca.mmax(ca.fabs(jac_ref)))
    assert float(ca.mmax(ca.fabs(hess - hess_ref))) < 1e-9 * float(ca.mmax(ca.fabs(hess_ref)))


def test_flagship_with_inactive_bound(named_ocp_optimum) -> None:
    """The flagship plus spectral_radius <= 0.98: the optimum is the flagship's (radius 0.019),
    found without the variational rows, confirmed by CVODES."""
    # OCP(load_problem(name)).solve(), shared with tests/studies/test_check.py (tests/conftest.py)
    solution = named_ocp_optimum("bird_scale_flexible_stable_max_efficiency")
    assert solution.success
    assert solution.stability["spectral_radius_check"] < 0.05
    assert solution.verification["spectral_radius_check_margin"] > 0.9
    reference = json.loads((RESULTS / "bird_scale_flexible_max_efficiency" / "solution.json").read_text())
    assert solution.metrics["efficiency"] == pytest.approx(reference["metrics"]["efficiency"], abs=FLAGSHIP_TOL)


@pytest.mark.slow
def test_soft_wing_bound_is_active(named_ocp_optimum) -> None:
    """bird_scale_soft_stable_max_efficiency: the unconstrained optimum is unstable (radius 1.26,
    torsion 1); the constrained one ends on the bound and CVODES confirms it."""
    # OCP(load_problem(name)).solve(), shared with tests/studies/test_check.py (tests/conftest.py)
    solution = named_ocp_optimum("bird_scale_soft_stable_max_efficiency")
    assert solution.success, solution.status
    check = solution.stability["spectral_radius_check"]
    assert 0.95 < check <= 0.98 * (1 + 1e-6)
    assert solution.verification["spectral_radius_bound"] == pytest.approx(0.98, abs=1e-6)
    assert solution.stability["multiplier_modes"][0] == "torsion 1"
