"""The spectral-radius rows' per-process caches (ocp.stability_constraint): one Function per model,
grid and scaling whatever the mode basis Q, and derivatives of the bound equal to a direct build."""

from __future__ import annotations

import casadi as ca
import numpy as np

from flapocp.ocp import stability_constraint as sc
from flapocp.ocp.collocation import collocation_scheme

#: The bound's derivatives through the cached B0 Functions against an inlined SX build (round-off).
DERIVATIVE_RTOL = 1e-12
INTERVALS, DEGREE = 8, 3


def _oscillator(stiffness: float) -> ca.Function:
    """A damped oscillator with a parametric forcing: ``(x, p, tau) -> (xdot, quad)``."""
    x, p, tau = ca.SX.sym("x", 2), ca.SX.sym("p", 1), ca.SX.sym("tau")
    xdot = ca.vertcat(x[1], -stiffness * (1 + p[0] * ca.cos(2 * np.pi * tau)) * x[0] - 0.1 * x[1])
    return ca.Function("oscillator", [x, p, tau], [xdot, x[0] ** 2])


def test_variational_interval_is_one_function_per_model_grid_and_scale() -> None:
    scheme = collocation_scheme(DEGREE, "radau")
    scale = np.array([1.0, 2.0])
    first = sc.variational_interval(_oscillator(4.0), scheme, INTERVALS, scale)
    # the same graph built again (a new object, as every OCP builds its own model): the cached one
    assert sc.variational_interval(_oscillator(4.0), scheme, INTERVALS, scale) is first
    # another model, grid, scaling or number of propagated columns: another Function
    assert sc.variational_interval(_oscillator(5.0), scheme, INTERVALS, scale) is not first
    assert sc.variational_interval(_oscillator(4.0), scheme, 2 * INTERVALS, scale) is not first
    assert sc.variational_interval(_oscillator(4.0), scheme, INTERVALS, 2 * scale) is not first
    assert sc.variational_interval(_oscillator(4.0), scheme, INTERVALS, scale, columns=1) is not first


def _direct_bound_derivatives(nx: int, modes: int, radius: float, similarity: np.ndarray, y: np.ndarray,
                              lam: float) -> tuple[np.ndarray, np.ndarray]:
    """The bound row's gradient and lam-weighted Hessian in Y_N, differentiated in one SX graph."""
    y_sym = ca.SX.sym("y", nx * modes)
    value, _ = sc.projected_bound(nx, modes, radius, similarity)
    row = value(y_sym)
    function = ca.Function("direct", [y_sym], [ca.jacobian(row, y_sym), lam * ca.hessian(row, y_sym)[0]])
    jac, hess = function(y)
    return np.array(jac), np.array(hess)


def test_bound_derivatives_match_a_direct_build_for_every_basis() -> None:
    rng = np.random.default_rng(20261225)
    nx = modes = 3
    y = rng.normal(size=nx * modes)
    cached = sc._bound_derivatives_in_b(modes, 0.9, sc.SQUARINGS, 1)
    for _ in range(2):  # two mode bases Q: the B0 derivatives are shared, the rows differ
        similarity = np.eye(nx) + 0.3 * rng.normal(size=(nx, nx))
        _, derivatives = sc.projected_bound(nx, modes, 0.9, similarity)
        assert sc._bound_derivatives_in_b(modes, 0.9, sc.SQUARINGS, 1) is cached
        jac, hess = (np.array(out) for out in derivatives(y, 0.7))
        jac_direct, hess_direct = _direct_bound_derivatives(nx, modes, 0.9, similarity, y, 0.7)
        np.testing.assert_allclose(jac, jac_direct, rtol=DERIVATIVE_RTOL, atol=DERIVATIVE_RTOL * np.abs(jac_direct).max())
        np.testing.assert_allclose(hess, hess_direct, rtol=DERIVATIVE_RTOL,
                                   atol=DERIVATIVE_RTOL * np.abs(hess_direct).max())
    # another radius: other Functions
    assert sc._bound_derivatives_in_b(modes, 0.8, sc.SQUARINGS, 1) is not cached
