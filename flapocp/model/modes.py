"""Natural frequencies of the wing (``flapocp modes``): uncoupled blocks and the coupled model.

Uncoupled frequencies are the Galerkin bending block alone and torsion block alone (mass
coupling through ``x_ec`` removed); for the uniform wing and its exact assumed modes they
equal the exact beam values of docs/theory.md §13. Coupled frequencies are those of the full
elastic mass and stiffness matrices (the root held fixed).
"""

from __future__ import annotations

import numpy as np

from flapocp.model.section import section_properties
from flapocp.model.structure import structural_matrices
from flapocp.spec import Problem


def _block_frequencies_hz(mass: np.ndarray, stiffness: np.ndarray) -> list[float]:
    if not mass.size:
        return []
    eigenvalues = np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real
    return sorted(float(np.sqrt(max(value, 0.0)) / (2 * np.pi)) for value in eigenvalues)


def modal_summary(problem: Problem) -> dict:
    """``{"bending_hz", "torsion_hz", "coupled_hz", "section"}`` at the problem's Young's modulus."""
    wing, structure = problem.wing, problem.structure
    youngs = problem.value("structure.youngs_modulus")
    section = section_properties(wing, structure)
    mats = structural_matrices(
        section, wing.semi_span, structure.bending_modes, structure.torsion_modes, structure.damping_ratio
    )
    nb = mats.bending_modes
    mass_e, stiff_e = mats.mass[2:, 2:], youngs * mats.stiffness_per_e
    return {
        "bending_hz": _block_frequencies_hz(mass_e[:nb, :nb], stiff_e[:nb, :nb]),
        "torsion_hz": _block_frequencies_hz(mass_e[nb:, nb:], stiff_e[nb:, nb:]),
        "coupled_hz": (np.sqrt(youngs) * mats.coupled_omega_per_sqrt_e / (2 * np.pi)).tolist(),
        "section": {
            "bending_stiffness": section.bending_stiffness(youngs),
            "torsional_stiffness": section.torsional_stiffness(youngs),
            "mass_per_length": section.mass_per_length,
            "polar_inertia_per_length": section.polar_inertia_per_length,
            "mass_axis_offset": section.mass_axis_offset,
        },
    }
