"""``wing.thickness`` as a decision variable: stiffness that costs mass.

The model is built at the thickness's guess ``t0`` and scaled symbolically (mass ~ t, EI ~ t^3,
GJ by Roark's J(t) / J(t0), damping ~ sqrt(kappa mu)); the reference is the model built
directly at the other thickness (the exact section).
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import build_model

FLAGSHIP = "bird_scale_flexible_max_efficiency"
#: Scaled model at t = 1.5 t0 against the exact section: largest state-derivative difference over
#: the largest state derivative. What is frozen at t0 — the pitch inertia's own t^2 / 12 term and
#: the damping's mode shapes — measured 0.55 % (quasi-steady and Theodorsen).
SCALING_TOLERANCE = 0.01
#: Replay of a thickness-free optimum with the thickness fixed at its optimal value (the exact
#: section): measured 1e-7 (efficiency) to 1.2e-6 (tip deflection, root stress), 9.5e-5 (tip twist).
REPLAY_TOLERANCE = 1.0e-4
THICKNESS = "wing.thickness"


def _ode(problem, thickness: float, x: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
    model = build_model(problem)
    p = model.parameter_values(problem)
    p[model.parameters.index(THICKNESS)] = thickness
    xdot, quad = model.ode(x, p, tau)
    return np.array(xdot).ravel(), np.array(quad).ravel()


@pytest.mark.parametrize("aero", ["quasi_steady", "theodorsen"])
def test_scaled_section_matches_the_exact_one(aero: str) -> None:
    built_thin = flapocp.load(FLAGSHIP, {THICKNESS: 0.008, "aero.model": aero})
    built_thick = flapocp.load(FLAGSHIP, {THICKNESS: 0.012, "aero.model": aero})
    model = build_model(built_thin)
    x = np.random.default_rng(0).normal(size=model.state_count) * model.state_scale
    for tau in (0.1, 0.37):
        scaled, scaled_quad = _ode(built_thin, 0.012, x, tau)
        exact, exact_quad = _ode(built_thick, 0.012, x, tau)
        assert np.max(np.abs(scaled - exact)) <= SCALING_TOLERANCE * np.max(np.abs(exact))
        np.testing.assert_allclose(scaled_quad, exact_quad, rtol=SCALING_TOLERANCE, atol=1e-9)


def test_inertial_root_loads_scale_with_the_mass() -> None:
    """In vacuum a rigid wing's root loads are inertial only: proportional to t."""
    problem = flapocp.load("bird_scale_rigid", {"aero.air_density": 0.0})
    model = build_model(problem)
    p = model.parameter_values(problem)
    thick = p.copy()
    thick[model.parameters.index(THICKNESS)] = 2 * problem.value(THICKNESS)
    for tau in (0.05, 0.3):
        loads = np.array(model.outputs(np.zeros(0), p, tau)[1]).ravel()
        doubled = np.array(model.outputs(np.zeros(0), thick, tau)[1]).ravel()
        np.testing.assert_allclose(doubled, 2 * loads, rtol=1e-12)
        stress = float(model.outputs(np.zeros(0), p, tau)[9])
        # root stress 6 M / (c t^2): twice the moment over four times the section modulus
        assert float(model.outputs(np.zeros(0), thick, tau)[9]) == pytest.approx(stress / 2, rel=1e-12)


def test_thickness_upper_bound_is_held_to_the_chord() -> None:
    with pytest.raises(flapocp.ProblemError, match="wing.thickness: must be <= wing.chord"):
        flapocp.load(FLAGSHIP, {THICKNESS: {"min": 0.004, "max": 0.2, "guess": 0.008}})


@pytest.mark.slow
def test_free_thickness_optimum_is_interior_and_replays() -> None:
    """Positive power, E fixed: thickness trades stiffness (the tip bound) against inertial power."""
    overrides = {THICKNESS: {"min": 0.004, "max": 0.016, "guess": 0.008}, "power_model": "positive",
                 "structure.youngs_modulus": 1e8, "discretization.refinement_check": False}
    solution = flapocp.OCP(flapocp.load(FLAGSHIP, overrides)).solve()
    assert solution.success
    assert 0.0045 < solution.variables[THICKNESS] < 0.0155
    assert THICKNESS not in solution.at_bound
    replay = flapocp.evaluate(flapocp.load(FLAGSHIP, {**overrides, **solution.variables}))
    for metric in ("efficiency", "mean_power", "mean_lift", "peak_tip_deflection", "peak_root_stress", "peak_tip_twist"):
        assert replay.metrics[metric] == pytest.approx(solution.metrics[metric], rel=REPLAY_TOLERANCE)
