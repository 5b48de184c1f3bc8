"""Galerkin structure against exact uniform-beam theory (docs/theory.md §2 and §13)."""

import numpy as np
import pytest

from flapocp.model.modes import modal_summary
from flapocp.model.section import section_properties
from flapocp.model.structure import bending_shapes, gauss_points, structural_matrices, torsion_shapes
from flapocp.spec import load_problem

#: The target: first three bending and two torsion frequencies within 0.5 % of exact.
FREQUENCY_TOLERANCE = 0.005
#: beta_n L of a clamped-free beam, as docs/theory.md §13 gives them (4-5 significant digits).
EXACT_BETA_L = (1.8751, 4.6941, 7.8548)


def _uncoupled_problem(youngs_modulus: float = 1.0e8):
    # mass axis on the elastic axis: bending and torsion decouple (x_ec = 0)
    return load_problem(
        "bird_scale_flexible",
        ["wing.mass_axis=0.25", f"structure.youngs_modulus={youngs_modulus}", "structure.bending_modes=4"],
    )


@pytest.mark.parametrize("youngs_modulus", [1.0e7, 1.0e8, 5.0e8])
def test_galerkin_frequencies_match_exact_beam(youngs_modulus: float) -> None:
    problem = _uncoupled_problem(youngs_modulus)
    summary = modal_summary(problem)
    section = section_properties(problem.wing, problem.structure)
    span = problem.wing.semi_span
    ei = youngs_modulus * problem.wing.chord * problem.wing.thickness**3 / 12.0  # E c t^3 / 12
    mass = problem.wing.density * problem.wing.chord * problem.wing.thickness
    exact_bending = [beta**2 * np.sqrt(ei / (mass * span**4)) / (2 * np.pi) for beta in EXACT_BETA_L]
    gj = section.torsional_stiffness(youngs_modulus)
    exact_torsion = [
        (2 * n - 1) * (np.pi / 2) * np.sqrt(gj / (section.polar_inertia_per_length * span**2)) / (2 * np.pi)
        for n in (1, 2)
    ]
    np.testing.assert_allclose(summary["bending_hz"][:3], exact_bending, rtol=FREQUENCY_TOLERANCE)
    np.testing.assert_allclose(summary["torsion_hz"][:2], exact_torsion, rtol=FREQUENCY_TOLERANCE)
    # with x_ec = 0 the coupled model is the union of the uncoupled ones
    np.testing.assert_allclose(
        summary["coupled_hz"], sorted(summary["bending_hz"] + summary["torsion_hz"]), rtol=1e-9
    )


def test_reference_wing_first_bending_near_5_hz() -> None:
    summary = modal_summary(load_problem("bird_scale_flexible"))
    assert 4.5 < summary["bending_hz"][0] < 5.5
    # mass centre aft of the elastic axis couples bending and torsion: coupled != uncoupled
    assert abs(summary["coupled_hz"][1] - sorted(summary["bending_hz"] + summary["torsion_hz"])[1]) > 0.01


def test_modes_are_orthogonal_and_satisfy_boundary_conditions() -> None:
    span = 0.5
    y, w = gauss_points(96, span)
    shapes, slope, curvature = bending_shapes(y, span, 8)
    gram = (shapes * w) @ shapes.T
    # clamped-free beam modes are orthogonal in mass and curvature
    assert np.max(np.abs(gram - np.diag(np.diag(gram)))) < 1e-10 * np.max(np.diag(gram))
    tip_values = bending_shapes(np.array([0.0, span]), span, 8)
    np.testing.assert_allclose(tip_values[0][:, 0], 0.0, atol=1e-12)  # w(0) = 0
    np.testing.assert_allclose(tip_values[1][:, 0], 0.0, atol=1e-9)  # w'(0) = 0
    np.testing.assert_allclose(tip_values[0][:, 1], 1.0, atol=1e-12)  # unit tip value
    np.testing.assert_allclose(tip_values[2][:, 1], 0.0, atol=1e-6)  # free end: w'' = 0
    torsion, rate = torsion_shapes(np.array([0.0, span]), span, 3)
    np.testing.assert_allclose(torsion[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(rate[:, 1], 0.0, atol=1e-12)  # free end: no torque


def test_classical_damping_gives_ratio_in_every_coupled_mode() -> None:
    problem = load_problem("bird_scale_flexible")
    section = section_properties(problem.wing, problem.structure)
    mats = structural_matrices(section, 0.5, 4, 2, 0.05)
    mass = mats.mass[2:, 2:]
    stiffness = 1e8 * mats.stiffness_per_e
    damping = 1e4 * mats.damping_per_sqrt_e
    n = mass.shape[0]
    # first-order system eigenvalues: -zeta w +- i w sqrt(1 - zeta^2)
    system = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)]])
    eigenvalues = np.linalg.eigvals(system)
    ratios = -eigenvalues.real / np.abs(eigenvalues)
    np.testing.assert_allclose(ratios, 0.05, rtol=1e-8)


@pytest.mark.parametrize("key, scaled, kept", [
    ("structure.bending_stiffness_scale", "bending_hz", "torsion_hz"),
    ("structure.torsion_stiffness_scale", "torsion_hz", "bending_hz"),
])
def test_stiffness_scales_separate_bending_from_torsion(key: str, scaled: str, kept: str) -> None:
    """A factor 4 on EI (GJ) doubles every uncoupled bending (torsion) frequency, leaves the other
    family and the mass alone, and moves the coupled frequencies."""
    base = modal_summary(load_problem("bird_scale_flexible"))
    four = modal_summary(load_problem("bird_scale_flexible", [f"{key}=4"]))
    np.testing.assert_allclose(four[scaled], 2 * np.array(base[scaled]), rtol=1e-12)
    np.testing.assert_allclose(four[kept], base[kept], rtol=1e-12)
    assert four["section"]["mass_per_length"] == base["section"]["mass_per_length"]
    assert not np.allclose(four["coupled_hz"], base["coupled_hz"])
