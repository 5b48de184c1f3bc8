"""Section properties of the wing: geometry and material -> EI, GJ, mass and inertia per length.

Section model (documented choice, README "Physics"): the wing is a uniform rectangular
planform whose structural section is a solid flat plate of chord ``c`` and thickness ``t``
made of one smeared material of density ``rho_s`` and Young's modulus ``E``
(shear modulus ``G = E / (2 (1 + nu))``). The plate's stiffness is placed on the
pitch (elastic) axis at ``pitch_axis * c`` from the leading edge — a spar idealisation —
while its mass centre sits at ``mass_axis * c`` (0.5 for a homogeneous plate).

- ``EI = E c t^3 / 12``              flapwise bending stiffness (N m^2)
- ``GJ = G c t^3 (1/3 - 0.21 (t/c)(1 - (t/c)^4 / 12))``  St-Venant torsion of a thin
  rectangle (Roark's formula; exact to < 0.5 % for c/t >= 1)
- ``m = rho_s c t``                  mass per length (kg/m)
- ``I_p = m (c^2 + t^2) / 12 + m x_ec^2``  polar mass inertia per length about the elastic axis (kg m)
- ``x_ec = (mass_axis - pitch_axis) c``    mass-centre offset, **positive when the mass centre is aft**
  of the elastic axis. (The seed's eq. 1 writes ``-m x_ec``; its x_ec is positive forward.)

Every stiffness is proportional to ``E``, so the structure module keeps ``K = E * K_hat``;
this lets Young's modulus be an optimisation variable without re-deriving the modes.
``structure.bending_stiffness_scale`` and ``torsion_stiffness_scale`` multiply ``EI`` and
``GJ`` (numbers: they separate bending from torsion stiffness, as the seed's claim that bending
drives the optimal elasticity needs; default 1).

``wing.thickness`` may be a decision variable (stiffness that costs mass): the numeric section
is built at its guess ``t0`` and the dynamics scale it symbolically (:func:`thickness_scales`):
mass by ``t / t0``, EI by ``(t / t0)^3``, GJ by Roark's ``J(t) / J(t0)``.
"""

from __future__ import annotations

from dataclasses import dataclass

from flapocp.spec import Bounded, Structure, Wing


@dataclass(frozen=True)
class SectionProperties:
    """Uniform section properties of the wing (per unit span)."""

    #: EI per unit Young's modulus, m^4 (second moment of area for flapwise bending)
    bending_inertia: float
    #: GJ per unit Young's modulus, m^4 (J / (2 (1 + nu)))
    torsion_constant_per_e: float
    #: m, kg/m
    mass_per_length: float
    #: I_p about the elastic axis, kg m
    polar_inertia_per_length: float
    #: x_ec, m, mass centre aft of the elastic axis
    mass_axis_offset: float

    def bending_stiffness(self, youngs_modulus: float) -> float:
        """EI in N m^2 for a given Young's modulus (Pa)."""
        return youngs_modulus * self.bending_inertia

    def torsional_stiffness(self, youngs_modulus: float) -> float:
        """GJ in N m^2 for a given Young's modulus (Pa)."""
        return youngs_modulus * self.torsion_constant_per_e


def reference_thickness(wing: Wing) -> float:
    """The thickness the numeric section is built at, m: the number, or a variable's guess."""
    return wing.thickness.guess if isinstance(wing.thickness, Bounded) else float(wing.thickness)


def torsion_shape_factor(thickness, chord: float):
    """``t^3 (1/3 - 0.21 (t/c)(1 - (t/c)^4 / 12))``: Roark's ``J / c`` (numbers or CasADi)."""
    ratio = thickness / chord
    return thickness**3 * (1.0 / 3.0 - 0.21 * ratio * (1.0 - ratio**4 / 12.0))


def thickness_scales(thickness, wing: Wing) -> tuple:
    """Factors on the section at :func:`reference_thickness` ``t0`` for the thickness ``t``
    (numbers or CasADi expressions): ``(mu, kappa_b, kappa_t)`` = mass ``t / t0``, bending
    stiffness ``(t / t0)^3`` and torsional stiffness (Roark's ``J`` at ``t`` over ``J`` at ``t0``).

    The mass matrix scales with ``mu`` as a whole: the pitch inertia's own-thickness term
    ``m t^2 / 12`` stays at ``t0`` (0.4 % of ``I_p`` on the flagship section).
    """
    t0 = reference_thickness(wing)
    return thickness / t0, (thickness / t0) ** 3, torsion_shape_factor(thickness, wing.chord) / torsion_shape_factor(t0, wing.chord)


def section_properties(wing: Wing, structure: Structure) -> SectionProperties:
    """Section properties of the flat-plate section model (see module docstring) at
    :func:`reference_thickness`."""
    chord = wing.chord
    thickness = reference_thickness(wing)
    second_moment = chord * thickness**3 / 12.0
    torsion_constant = chord * torsion_shape_factor(thickness, chord)
    shear_per_e = 1.0 / (2.0 * (1.0 + structure.poisson_ratio))
    mass = wing.density * chord * thickness
    offset = (wing.mass_axis - wing.pitch_axis) * chord
    polar = mass * (chord**2 + thickness**2) / 12.0 + mass * offset**2
    return SectionProperties(
        bending_inertia=second_moment * structure.bending_stiffness_scale,
        torsion_constant_per_e=torsion_constant * shear_per_e * structure.torsion_stiffness_scale,
        mass_per_length=mass,
        polar_inertia_per_length=polar,
        mass_axis_offset=offset,
    )
