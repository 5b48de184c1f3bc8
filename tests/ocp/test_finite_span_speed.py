"""What makes a finite-span solve and front fast (issue #26, deliverable 2; docs/finite-span.md,
"Speed"): 5 lag nodes by default, the quasi-steady start, front points without CVODES'
variational equations."""

from __future__ import annotations

import pytest

import flapocp
from flapocp.model.dynamics import build_model
from flapocp.ocp.floquet import _cvodes_variational
from flapocp.ocp.function_cache import content_key
from flapocp.ocp.optimal_control import OCP
from flapocp.ocp.verify import CVODES_FLOQUET
from flapocp.spec.schema import FINITE_SPAN_LAG_NODES


def test_finite_span_defaults_to_lag_nodes_and_theodorsen_to_strips() -> None:
    finite = flapocp.load("bird_scale_rigid", {"aero.model": "finite_span"})
    assert finite.aero.lag_nodes == FINITE_SPAN_LAG_NODES < finite.aero.strips
    assert finite.to_dict()["aero"]["lag_nodes"] == FINITE_SPAN_LAG_NODES  # written out: in the sha256
    assert flapocp.load("bird_scale_rigid", {"aero.model": "theodorsen"}).aero.lag_nodes == 0
    per_strip = flapocp.load("bird_scale_rigid", {"aero.model": "finite_span", "aero.lag_nodes": 200})
    assert per_strip.aero.lag_nodes == 200 and per_strip.sha256() != finite.sha256()


def test_a_front_point_skips_only_the_cvodes_floquet_check() -> None:
    problem = flapocp.load("bird_scale_flexible")  # quasi-steady: a few seconds, and a wing with states
    ocp = OCP(problem)
    whole = ocp.evaluate_problem(problem)
    token = CVODES_FLOQUET.set(False)
    try:
        point = ocp.evaluate_problem(problem)
    finally:
        CVODES_FLOQUET.reset(token)
    assert isinstance(whole.stability["spectral_radius_check"], float) and "floquet_check" not in whole.verification
    assert point.stability["spectral_radius_check"] is None and "skipped" in point.verification["floquet_check"]
    # the rest of the verification is the same
    assert point.stability["spectral_radius"] == whole.stability["spectral_radius"]
    for key in ("periodicity_defect", "quadrature_defect"):
        assert point.verification[key] == whole.verification[key]


@pytest.mark.slow
def test_a_finite_span_solve_starts_from_the_quasi_steady_optimum() -> None:
    problem = flapocp.load("bird_scale_max_efficiency", {"aero.model": "finite_span",
                                                         "discretization.refinement_check": False})
    solution = flapocp.solve(problem)
    start = solution.solver["quasi_steady_start"]
    assert solution.status == "optimal" and start["status"] == "optimal" and start["iterations"] > 0
    # the answer is the finite-span one, verified
    assert solution.metrics_verified and isinstance(solution.stability["spectral_radius_check"], float)
    theodorsen = flapocp.solve(flapocp.load("bird_scale_max_efficiency_unsteady", {"discretization.refinement_check": False}))
    assert "quasi_steady_start" not in theodorsen.solver


def test_the_variational_integrator_is_built_once_per_model_graph() -> None:
    """Two builds of the same model (two OCPs: the 2N re-solve, a study's solves) share the CVODES
    integrator of the variational equations; another graph gets its own."""
    problem = flapocp.load("bird_scale_flexible")
    first, again = build_model(problem).ode, build_model(problem).ode
    assert first is not again and content_key(first) == content_key(again)
    assert _cvodes_variational(first, "adams") is _cvodes_variational(again, "adams")
    other = build_model(flapocp.load("bird_scale_flexible", {"structure.bending_modes": 2})).ode
    assert content_key(other) != content_key(first)
    assert _cvodes_variational(other, "adams") is not _cvodes_variational(first, "adams")
