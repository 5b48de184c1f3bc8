"""The structure component: the wing's assumed modes, its mass, elastic and damping forces.

Built from ``wing`` and ``structure`` (and the plunge shape the kinematics flies: flapping about
the root or a 2-D heave). A rigid wing has zero elastic modes, so no states; a flexible one has
``structure.bending_modes + structure.torsion_modes`` Galerkin coordinates ``q`` and their rates
(:mod:`flapocp.model.structure` for the shapes and matrices). Its equations are the internal
forces ``C q_dot + K q`` and the mass factor of the thickness (:meth:`WingStructure.internal_forces`);
the assembler solves the mass matrix with the aerodynamic loads.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapocp.model.components.base import StateBlock
from flapocp.model.section import section_properties, thickness_scales
from flapocp.model.structure import ShapeFunctions, StructuralMatrices, shape_functions, structural_matrices
from flapocp.spec import Structure, Wing

#: The structure's parameters (the thickness scales stiffness and mass, model/section.py).
STRUCTURE_PARAMETERS: tuple[str, ...] = ("structure.youngs_modulus", "wing.thickness")


def elastic_state_names(bending_modes: int, torsion_modes: int) -> tuple[str, ...]:
    """Physics names of the elastic states: amplitudes then rates."""
    modes = [f"bending mode {i + 1}" for i in range(bending_modes)]
    modes += [f"torsion mode {j + 1}" for j in range(torsion_modes)]
    return tuple(modes) + tuple(f"{mode} rate" for mode in modes)


@dataclass(frozen=True)
class WingStructure:
    """Structural matrices and mode shapes of one wing (rigid: zero elastic modes)."""

    wing: Wing
    matrices: StructuralMatrices
    plunge_shape: str
    name = "structure"
    parameters = STRUCTURE_PARAMETERS

    @classmethod
    def from_spec(cls, wing: Wing, structure: Structure, plunge_shape: str) -> WingStructure:
        """The structure of ``wing`` (``plunge_shape``: ``"flap"`` or ``"heave"``, the kinematics')."""
        matrices = structural_matrices(
            section_properties(wing, structure),
            wing.semi_span,
            structure.bending_modes,
            structure.torsion_modes,
            structure.damping_ratio,
            plunge_shape=plunge_shape,
            flexible=structure.model == "flexible",
        )
        return cls(wing=wing, matrices=matrices, plunge_shape=plunge_shape)

    @property
    def elastic_count(self) -> int:
        """Number of elastic coordinates ``q`` (zero for a rigid wing)."""
        return self.matrices.elastic_count

    def shapes_at(self, y: np.ndarray) -> ShapeFunctions:
        """Plunge and pitch of every generalised coordinate (root, then elastic) at span stations ``y``."""
        mats = self.matrices
        return shape_functions(y, self.wing.semi_span, mats.bending_modes, mats.torsion_modes, self.plunge_shape)

    def states(self, frequency: float) -> StateBlock:
        """Amplitudes then rates; scales a percent of span (bending), 0.05 rad (torsion), rates
        times ``omega = 2 pi f`` at the guessed frequency ``frequency``."""
        mats = self.matrices
        names = elastic_state_names(mats.bending_modes, mats.torsion_modes)
        omega = 2 * np.pi * frequency
        amplitude = np.concatenate(
            [np.full(mats.bending_modes, 0.01 * self.wing.semi_span), np.full(mats.torsion_modes, 0.05)]
        )
        labels = tuple(n[: -len(" rate")] if n.endswith(" rate") else n for n in names)
        modes = tuple(label.replace(" mode ", " ") for label in labels)
        return StateBlock(owner=self.name, names=names, scale=np.concatenate([amplitude, omega * amplitude]), modes=modes)

    def internal_forces(self, par: dict, q: ca.SX, q_rate: ca.SX) -> tuple[ca.SX, ca.SX]:
        """``(mu, C q_dot + K q)``: the mass factor of the thickness and the elastic and damping
        forces on the elastic coordinates.

        ``K = E (kappa_b K_b + kappa_t K_t)`` (bending and torsion blocks of ``K_hat``, scaled by the
        thickness, :func:`~flapocp.model.section.thickness_scales`), ``C = sqrt(E kappa_b mu) C_hat``:
        classical damping of ``mu M`` and ``kappa K`` is ``sqrt(kappa mu)`` times that of ``M`` and
        ``K`` (the mode shapes do not change), exact for a fixed thickness and, for a free one, to
        the extent that GJ / EI stays fixed (Roark's ``t / c`` term).
        """
        mats = self.matrices
        youngs = par["structure.youngs_modulus"]
        mu, kappa_b, kappa_t = thickness_scales(par["wing.thickness"], self.wing)
        if not mats.elastic_count:
            return mu, ca.SX(0, 1)
        nb = mats.bending_modes
        stiffness = mats.stiffness_per_e
        elastic = youngs * (kappa_b * ca.mtimes(stiffness[:, :nb], q[:nb]) + kappa_t * ca.mtimes(stiffness[:, nb:], q[nb:]))
        damping = ca.sqrt(youngs * kappa_b * mu) * ca.mtimes(mats.damping_per_sqrt_e, q_rate)
        return mu, elastic + damping

    def tip_motion(self, q: ca.SX) -> tuple[ca.SX, ca.SX]:
        """Elastic tip deflection (m, down) and twist (rad): empty 1x1 for a rigid wing."""
        if not self.elastic_count:
            return ca.SX(1, 1), ca.SX(1, 1)
        tip = self.shapes_at(np.array([self.wing.semi_span]))
        return ca.mtimes(tip.plunge[2:].T, q), ca.mtimes(tip.pitch[2:].T, q)

    def root_stress(self, par: dict, flap_moment: ca.SX) -> ca.SX:
        """Face bending stress of the root section, ``6 M_phi / (c t^2)`` (flat plate, README "Section model")."""
        return 6.0 * flap_moment / (self.wing.chord * par["wing.thickness"] ** 2)
