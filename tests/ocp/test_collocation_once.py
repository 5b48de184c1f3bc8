"""The collocation residual is written once (``collocation.interval_residual`` on
``collocation.collocation_blocks``); the Floquet Jacobian and the variational rows of the
spectral-radius constraint come from it. A check_partials-style test: both agree with finite
differences of that one residual, with CasADi's Jacobian of it, and (to the bit) with the
formulas each module wrote for itself before.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from flapocp.model.dynamics import build_model
from flapocp.ocp.collocation import collocation_scheme, interval_residual, variational_residual
from flapocp.ocp.floquet import interval_jacobian
from flapocp.spec import load_problem

#: central differences of step 1e-6 on O(1) unknowns: truncation ~1e-12, round-off ~1e-10
FD_TOLERANCE = 1e-6
FD_STEP = 1e-6


def duffing() -> ca.Function:
    """Forced damped Duffing x'' + c x' + k x + b x^3 = F cos(2 pi tau); p = [c, k, b, F]."""
    x, p, tau = ca.SX.sym("x", 2), ca.SX.sym("p", 4), ca.SX.sym("tau")
    xdot = ca.vertcat(x[1], -p[0] * x[1] - p[1] * x[0] - p[2] * x[0] ** 3 + p[3] * ca.cos(2 * ca.pi * tau))
    return ca.Function("duffing", [x, p, tau], [xdot, x[0] ** 2])


def _models() -> list[tuple[str, ca.Function, np.ndarray, np.ndarray]]:
    """(name, ode, p, state_scale): a 2-state oscillator (unit and uneven scales), the wing."""
    problem = load_problem("bird_scale_flexible_max_efficiency", ["discretization.intervals=3"])
    wing = build_model(problem)
    p_duffing = np.array([0.3, 4.0, 1.5, 2.0])
    return [
        ("duffing", duffing(), p_duffing, np.ones(2)),
        ("duffing scaled", duffing(), p_duffing, np.array([0.7, 9.0])),
        ("flexible wing", wing.ode, wing.parameter_values(problem), np.asarray(wing.state_scale, dtype=float)),
    ]


MODELS = _models()
SCHEMES = [(3, "radau"), (2, "legendre")]
INTERVALS, PERIOD, TAU0 = 5, 0.31, 0.4


def _state_rows(residual: ca.Function, nx: int, degree: int, args: dict) -> np.ndarray:
    """The residual's collocation and continuity rows (not the quadrature) at ``args``."""
    return np.array(residual(*args.values())).ravel()[: nx * (degree + 1)]


def _point(ode: ca.Function, degree: int, p: np.ndarray, rng: np.random.Generator) -> dict:
    """A random interval point of :func:`interval_residual`'s inputs (scaled unknowns)."""
    nx, nq = ode.size1_in(0), ode.size1_out(1)
    return {
        "x": 0.3 * rng.normal(size=nx), "xc": 0.3 * rng.normal(size=nx * degree), "x_next": 0.3 * rng.normal(size=nx),
        "z_prev": rng.normal(size=nq), "z": rng.normal(size=nq), "p": p, "T": PERIOD, "tau0": TAU0,
    }


def _old_floquet_jacobian(ode: ca.Function, degree: int, scheme: str) -> ca.Function:
    """dG/dXc as ocp.floquet wrote it before the residual was shared (physical units)."""
    coeffs = collocation_scheme(degree, scheme)
    nx, h = ode.size1_in(0), 1.0 / INTERVALS
    xc, p = ca.SX.sym("xc", nx, degree), ca.SX.sym("p", ode.size1_in(1))
    period, tau0 = ca.SX.sym("T"), ca.SX.sym("tau0")
    rows = []
    for j in range(degree):
        slope = sum(coeffs.derivative[r + 1, j] * xc[:, r] for r in range(degree))
        rows.append(slope - h * period * ode(xc[:, j], p, tau0 + h * coeffs.points[j])[0])
    return ca.Function("old", [xc, p, period, tau0], [ca.densify(ca.jacobian(ca.vertcat(*rows), ca.vec(xc)))])


def _old_variational(ode: ca.Function, degree: int, scheme: str, scale: np.ndarray, m: int) -> ca.Function:
    """The variational rows as ocp.stability_constraint wrote them before (scaled)."""
    coeffs = collocation_scheme(degree, scheme)
    nx, h = ode.size1_in(0), 1.0 / INTERVALS
    x, tau, p = ca.SX.sym("x", nx), ca.SX.sym("tau"), ca.SX.sym("p", ode.size1_in(1))
    jacobian = ca.Function("j", [x, p, tau], [ca.jacobian(ode(ca.DM(scale) * x, p, tau)[0] / ca.DM(scale), x)])
    xc, period, tau0 = ca.SX.sym("xc", nx * degree), ca.SX.sym("T"), ca.SX.sym("tau0")
    size = nx * m
    y, z, y_next = ca.SX.sym("y", size), ca.SX.sym("z", degree * size), ca.SX.sym("y_next", size)
    nodes = [ca.reshape(y, nx, m)] + [ca.reshape(z[j * size : (j + 1) * size], nx, m) for j in range(degree)]
    rows = []
    for j in range(degree):
        slope = sum(coeffs.derivative[r, j] * nodes[r] for r in range(degree + 1))
        jac = jacobian(xc[j * nx : (j + 1) * nx], p, tau0 + h * coeffs.points[j])
        rows.append(ca.vec(slope - h * period * ca.mtimes(jac, nodes[j + 1])))
    rows.append(y_next - ca.vec(sum(coeffs.continuity[r] * nodes[r] for r in range(degree + 1))))
    return ca.Function("old", [xc, p, period, tau0, y, z, y_next], [ca.vertcat(*rows)])


@pytest.mark.parametrize("degree, scheme", SCHEMES)
@pytest.mark.parametrize("name, ode, p, scale", MODELS, ids=[m[0] for m in MODELS])
def test_floquet_jacobian_is_the_residuals(name: str, ode: ca.Function, p: np.ndarray, scale: np.ndarray,
                                           degree: int, scheme: str) -> None:
    """floquet.interval_jacobian = d(residual in physical units)/dXc: finite differences, the old
    formula to the bit; the partials floquet uses as numbers are the residual's too."""
    coeffs = collocation_scheme(degree, scheme)
    nx, rng = ode.size1_in(0), np.random.default_rng(7)
    residual = interval_residual(ode, coeffs, INTERVALS, np.ones(nx), np.ones(ode.size1_out(1)))
    args = _point(ode, degree, p, rng)
    xc = args["xc"].reshape(degree, nx).T  # (nx, d): column j is point j
    # the mapped Function repeats one interval's arguments: every block is this interval's
    block = np.array(interval_jacobian(ode, coeffs, INTERVALS)(xc, p, PERIOD, TAU0))[:, : nx * degree]
    fd = np.zeros((nx * degree, nx * degree))
    for i in range(nx * degree):
        up, down = dict(args), dict(args)
        up["xc"], down["xc"] = args["xc"].copy(), args["xc"].copy()
        up["xc"][i] += FD_STEP
        down["xc"][i] -= FD_STEP
        fd[:, i] = (_state_rows(residual, nx, degree, up) - _state_rows(residual, nx, degree, down))[: nx * degree]
    fd /= 2 * FD_STEP
    assert np.max(np.abs(block - fd)) <= FD_TOLERANCE * max(np.max(np.abs(block)), 1.0)
    assert np.array_equal(block, np.array(_old_floquet_jacobian(ode, degree, scheme)(xc, p, PERIOD, TAU0)))
    # the constant partials: dG/dX_k = C[0, :] (x) I, continuity -D_r I and +I for X_{k+1}
    symbols = [ca.SX.sym(n, residual.sparsity_in(i)) for i, n in enumerate(residual.name_in())]
    rows = residual(*symbols)[: nx * (degree + 1)]
    partial = ca.Function("partial", symbols, [ca.jacobian(rows, ca.vertcat(*symbols[:3]))])
    full = np.array(partial(*args.values()))
    eye = np.eye(nx)
    assert np.array_equal(full[: nx * degree, :nx], np.kron(coeffs.derivative[0][:, None], eye))
    continuity = np.hstack([-c * eye for c in coeffs.continuity] + [eye])
    assert np.array_equal(full[nx * degree :], continuity)


@pytest.mark.parametrize("degree, scheme", SCHEMES)
@pytest.mark.parametrize("name, ode, p, scale", MODELS, ids=[m[0] for m in MODELS])
def test_variational_rows_are_the_linearised_residual(name: str, ode: ca.Function, p: np.ndarray, scale: np.ndarray,
                                                      degree: int, scheme: str) -> None:
    """variational_residual = the residual's state rows linearised in (X_k, Xc_k, X_{k+1}) along
    (Y_k, Z_k, Y_{k+1}): CasADi's Jacobian of the residual, central differences of it, and the old
    formula to the bit."""
    coeffs = collocation_scheme(degree, scheme)
    nx, nq, rng = ode.size1_in(0), ode.size1_out(1), np.random.default_rng(11)
    m = min(nx, 3)
    size = nx * m
    residual = interval_residual(ode, coeffs, INTERVALS, scale, np.ones(nq))
    rows = variational_residual(ode, coeffs, INTERVALS, scale, m)
    args = _point(ode, degree, p, rng)
    y, z, y_next = rng.normal(size=size), rng.normal(size=degree * size), rng.normal(size=size)
    value = np.array(rows(args["xc"], p, PERIOD, TAU0, y, z, y_next)).ravel()
    # direction c of the linearisation: column c of Y_k, of every Z_kj and of Y_{k+1}
    directions = np.vstack([y.reshape(nx, m, order="F")]
                           + [z[j * size : (j + 1) * size].reshape(nx, m, order="F") for j in range(degree)]
                           + [y_next.reshape(nx, m, order="F")])
    symbols = [ca.SX.sym(n, residual.sparsity_in(i)) for i, n in enumerate(residual.name_in())]
    state = residual(*symbols)[: nx * (degree + 1)]
    jacobian = ca.Function("state_jacobian", symbols, [ca.jacobian(state, ca.vertcat(*symbols[:3]))])
    linear = np.array(jacobian(*args.values())) @ directions  # (nx (d + 1), m)
    expected = np.concatenate([linear[b * nx : (b + 1) * nx].ravel(order="F") for b in range(degree + 1)])
    assert np.max(np.abs(value - expected)) <= 1e-12 * max(np.max(np.abs(expected)), 1.0)
    fd = np.zeros_like(linear)
    for c in range(m):
        up, down = dict(args), dict(args)
        for key, part in (("x", slice(0, nx)), ("xc", slice(nx, nx * (degree + 1))), ("x_next", slice(nx * (degree + 1), None))):
            up[key], down[key] = args[key] + FD_STEP * directions[part, c], args[key] - FD_STEP * directions[part, c]
        fd[:, c] = (_state_rows(residual, nx, degree, up) - _state_rows(residual, nx, degree, down)) / (2 * FD_STEP)
    assert np.max(np.abs(linear - fd)) <= FD_TOLERANCE * max(np.max(np.abs(linear)), 1.0)
    old = np.array(_old_variational(ode, degree, scheme, scale, m)(args["xc"], p, PERIOD, TAU0, y, z, y_next)).ravel()
    assert np.array_equal(value, old)
