"""Tests of flapocp.ocp.stability: Floquet multipliers by collocation sensitivities (method a)
and by CVODES variational equations (method b), against closed forms (damped oscillator,
DESIGN.md §2's exp(-zeta omega_1 T) for the wing in vacuum), the Mathieu stability chart,
scipy's solve_ivp, and each other (DESIGN.md §7)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flapocp.ocp import stability as st
from flapocp.ocp.collocation import Transcription, transcribe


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
