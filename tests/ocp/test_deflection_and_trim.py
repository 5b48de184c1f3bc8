"""Deflection bounds, trimmed flight and the new metrics (issue #13)."""

import math

import numpy as np
import pytest

import flapocp
from flapocp.model.section import section_properties
from flapocp.model.structure import bending_shapes, gauss_points, structural_matrices

NO_REFINE = {"discretization.refinement_check": False}
#: Galerkin static tip deflection under a uniform load vs q b^4 / (8 EI): the exact clamped-free
#: modes are not the static shape, so truncation leaves an error falling with the mode count
#: (measured: +1.34 % with 1 mode, -0.091 % with 2, -0.0042 % with 4, -0.00015 % with 8).
STATIC_TRUNCATION = {1: 0.02, 2: 1.5e-3, 4: 1e-4, 8: 3e-6}
#: The trim equalities hold to this (N).
TRIM_TOLERANCE = 1e-8
#: A pointwise bound holds at every collocation point to IPOPT's tolerance.
POINTWISE_TOLERANCE = 1e-7


@pytest.mark.parametrize("modes", sorted(STATIC_TRUNCATION))
def test_static_tip_deflection_of_a_uniformly_loaded_cantilever(modes: int) -> None:
    problem = flapocp.load("bird_scale_flexible")
    section = section_properties(problem.wing, problem.structure)
    span, youngs, load = problem.wing.semi_span, 1e8, 2.0  # Pa, N/m
    mats = structural_matrices(section, span, modes, 0, 0.0)
    y, w = gauss_points(40, span)
    shapes = bending_shapes(y, span, modes)[0]  # unit tip value
    force = shapes @ (w * load)
    q = np.linalg.solve(youngs * mats.stiffness_per_e, force)
    tip = float(np.sum(q))
    exact = load * span**4 / (8 * youngs * section.bending_inertia)
    assert tip == pytest.approx(exact, rel=STATIC_TRUNCATION[modes])


def test_doubling_the_thickness_multiplies_ei_by_8_and_mass_by_2() -> None:
    problem = flapocp.load("bird_scale_flexible")
    thin = section_properties(problem.wing, problem.structure)
    thick_wing = flapocp.load("bird_scale_flexible", {"wing.thickness": 2 * problem.wing.thickness}).wing
    thick = section_properties(thick_wing, problem.structure)
    assert thick.bending_inertia == pytest.approx(8 * thin.bending_inertia, rel=1e-12)
    assert thick.mass_per_length == pytest.approx(2 * thin.mass_per_length, rel=1e-12)


@pytest.fixture(scope="module")
def flagship_pair(named_ocp_optimum) -> tuple[flapocp.Solution, flapocp.Solution]:
    # the bounded one is OCP(load(flagship, NO_REFINE)).solve(), shared (tests/conftest.py)
    free = flapocp.load("bird_scale_flexible_max_efficiency", {**NO_REFINE, "constraints.peak_tip_deflection": None})
    return named_ocp_optimum("bird_scale_flexible_max_efficiency"), flapocp.OCP(free).solve()


def test_the_deflection_bound_binds_and_holds_at_every_point(flagship_pair) -> None:
    bounded, free = flagship_pair
    limit = dict(flapocp.load("bird_scale_flexible_max_efficiency").constraints)["peak_tip_deflection"].max
    assert bounded.success and free.success
    # without the bound the optimum bends further and is better: the bound is what sets it
    assert free.metrics["peak_tip_deflection"] > limit * 1.05
    assert free.objective["value"] > bounded.objective["value"] + 1e-4
    assert bounded.metrics["peak_tip_deflection"] == pytest.approx(limit, rel=1e-6)
    assert max(abs(x) for x in bounded.trajectories["tip_deflection"]) <= limit + POINTWISE_TOLERANCE


@pytest.fixture(scope="module")
def pigeon(named_optimum) -> flapocp.Solution:
    # flapocp.solve(flapocp.load("pigeon_cruise_min_power", NO_REFINE), workers=1), shared (tests/conftest.py)
    return named_optimum("pigeon_cruise_min_power")


def test_the_pigeon_trims(pigeon: flapocp.Solution) -> None:
    problem = flapocp.load("pigeon_cruise_min_power")
    flight, rho, speed = problem.flight, problem.value("aero.air_density"), problem.value("aero.airspeed")
    assert pigeon.success, pigeon.status
    assert pigeon.metrics["mean_lift"] == pytest.approx(flight.mass * flight.gravity / 2, abs=TRIM_TOLERANCE)
    body_drag_share = 0.25 * rho * speed**2 * flight.body_drag_area
    assert pigeon.metrics["net_thrust"] == pytest.approx(body_drag_share, abs=TRIM_TOLERANCE)
    assert pigeon.metrics["body_drag_power"] == pytest.approx(body_drag_share * speed, rel=1e-12)
    cost = 2 * pigeon.metrics["mean_power"] / (flight.mass * flight.gravity * speed)
    assert pigeon.metrics["cost_of_transport"] == pytest.approx(cost, rel=1e-12)


def test_strouhal_conventions(pigeon: flapocp.Solution) -> None:
    problem = flapocp.load("pigeon_cruise_min_power")
    f, amplitude = pigeon.variables["kinematics.frequency"], pigeon.variables["kinematics.flap_amplitude"]
    span, speed = problem.wing.semi_span, problem.value("aero.airspeed")
    assert pigeon.metrics["strouhal"] == pytest.approx(f * amplitude * span / speed, rel=1e-12)
    assert pigeon.metrics["strouhal_peak_to_peak"] == pytest.approx(2 * f * span * math.sin(amplitude) / speed, rel=1e-12)


@pytest.mark.slow
def test_the_flexible_pigeon_trims_within_its_deflection_bound(named_optimum) -> None:
    # flapocp.solve(flapocp.load(name, NO_REFINE), workers=1), shared (tests/conftest.py)
    solution = named_optimum("pigeon_flexible_cruise_min_power")
    problem = flapocp.load("pigeon_flexible_cruise_min_power")
    limit = dict(problem.constraints)["peak_tip_deflection"].max
    assert solution.success, solution.status
    assert solution.metrics["mean_lift"] == pytest.approx(problem.flight.mass * problem.flight.gravity / 2, abs=TRIM_TOLERANCE)
    assert max(abs(x) for x in solution.trajectories["tip_deflection"]) <= limit + POINTWISE_TOLERANCE
