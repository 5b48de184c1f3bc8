"""A flapocp problem's wing as PteraSoftware objects: the airplane, its movement, the flight.

The wing is the problem's rectangle (``wing.semi_span`` b, ``wing.chord`` c), a flat plate
(PteraSoftware meshes the mean camber line, and NACA 0000 is not a valid name, so the section
is NACA 0001, whose camber line is the chord), mirrored into a symmetric pair of half-wings.
Each half flaps about the flight direction through its root and pitches about the pitch axis,
``wing.pitch_axis`` of the chord aft of the leading edge (Ptera's ``rotationPointOffset``);
the Euler angles are those of :func:`flapocp.uvlm.kinematics.ptera_motions`.

Axes (docs/uvlm.md §3): Ptera's geometry axes are x aft, y starboard, z up; flapocp's right
wing has x forward, y root to tip (starboard), z up. So ``x_flapocp = −x_G``, ``y = y_G``,
``z = z_G``: lift is ``+F_z``, thrust ``−F_x``.

Why the root sits a hair off the symmetry plane: Ptera meshes a symmetric wing whose root lies
on the symmetry plane as one panel grid (its "type 4"), and a wing may not change its symmetry
type during a run. Flapping tilts the half-wing's axes off the plane, so the wing is placed
:data:`ROOT_GAP_FRACTION` · b off it from the start ("type 5": two wings, the second the
mirror image with mirrored motion). The two root edges then nearly coincide and their trailing
vortices cancel: on a pitching wing that does not flap (which Ptera can also mesh seamlessly) the
gap changes no load by more than 1e-3 relative (``tests/uvlm/test_uvlm_runs.py``); on a steady
wing the lift slope agrees to four digits (4.8590 and 4.8591 per rad at 8x4 panels).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from flapocp.spec import Problem
from flapocp.uvlm.chain import SectionMotion
from flapocp.uvlm.errors import require_pterasoftware
from flapocp.uvlm.kinematics import AngleMotion

__all__ = ["WingGeometry", "wing_geometry", "build_airplane", "build_movement", "FLAT_PLATE_AIRFOIL",
           "ROOT_GAP_FRACTION", "operating_point"]

#: The thinnest symmetric NACA section Ptera accepts (its camber line, which Ptera meshes, is flat).
FLAT_PLATE_AIRFOIL = "naca0001"
#: Distance of each half-wing's root (and flapping hinge) from the symmetry plane, as a fraction
#: of the semi-span (see the module docstring for why it is not 0).
ROOT_GAP_FRACTION = 1.0e-6
SPANWISE_SPACING = "cosine"


@dataclass(frozen=True)
class WingGeometry:
    """The rectangular wing: semi-span b (m), chord c (m), pitch axis (fraction of c from the LE)."""

    semi_span: float
    chord: float
    pitch_axis: float
    #: ``structure.model: flexible``: the wing is replayed on a chain of cross sections
    flexible: bool = False

    @property
    def aspect_ratio(self) -> float:
        """Full span over chord, 2b/c."""
        return 2.0 * self.semi_span / self.chord

    @property
    def root_gap(self) -> float:
        """The root's distance from the symmetry plane (m)."""
        return ROOT_GAP_FRACTION * self.semi_span

    @property
    def pitch_axis_offset(self) -> float:
        """Pitch axis aft of the leading edge (m)."""
        return self.pitch_axis * self.chord


def wing_geometry(problem: Problem) -> WingGeometry:
    """The wing of ``problem`` (a flexible one is flagged: its sections move, :mod:`flapocp.uvlm.chain`)."""
    wing = problem.wing
    return WingGeometry(wing.semi_span, wing.chord, wing.pitch_axis, problem.structure.model == "flexible")


def _cross_sections(ps: Any, geometry: WingGeometry, spanwise_panels: int, gap: float) -> list[Any]:
    """Root and tip cross sections of the rectangle (flat plate), the root ``gap`` off the plane."""
    airfoil = ps.geometry.airfoil.Airfoil(name=FLAT_PLATE_AIRFOIL)
    # Ptera requires a control-surface symmetry type on a symmetric wing (none is deflected).
    surface = "symmetric"
    span = geometry.semi_span - gap  # the tip stays at y = b
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil, num_spanwise_panels=spanwise_panels, chord=geometry.chord,
        control_surface_symmetry_type=surface, spanwise_spacing=SPANWISE_SPACING)
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil, num_spanwise_panels=None, chord=geometry.chord, Lp_Wcsp_Lpp=(0.0, span, 0.0),
        control_surface_symmetry_type=surface)
    return [root, tip]


def _chain_sections(ps: Any, geometry: WingGeometry, chain: list[SectionMotion]) -> list[Any]:
    """The root and one cross section per chain station at its t = 0 place, one panel between two."""
    airfoil = ps.geometry.airfoil.Airfoil(name=FLAT_PLATE_AIRFOIL)
    sections = [ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil, num_spanwise_panels=1, chord=geometry.chord, control_surface_symmetry_type="symmetric",
        spanwise_spacing="uniform")]
    for i, motion in enumerate(chain):
        tip = i == len(chain) - 1
        sections.append(ps.geometry.wing_cross_section.WingCrossSection(
            airfoil=airfoil, num_spanwise_panels=None if tip else 1, chord=geometry.chord,
            Lp_Wcsp_Lpp=tuple(float(v) for v in motion.base[:3]), angles_Wcsp_to_Wcs_ixyz=(0.0, float(motion.base[3]), 0.0),
            control_surface_symmetry_type="symmetric", spanwise_spacing=None if tip else "uniform"))
    return sections


def build_airplane(geometry: WingGeometry, flap: AngleMotion, pitch: AngleMotion, *, spanwise_panels: int,
                   chordwise_panels: int, seamless: bool = False, chain: list[SectionMotion] | None = None) -> Any:
    """The symmetric Ptera airplane at the motions' base angles.

    Parameters
    ----------
    geometry : WingGeometry
        The wing.
    flap, pitch : AngleMotion
        Ptera x and y angle motions; their ``base_deg`` orient the base wing.
    spanwise_panels, chordwise_panels : int
        Panels per half-wing (cosine spanwise, uniform chordwise as Ptera recommends for
        unsteady runs).
    seamless : bool
        Root on the symmetry plane, both halves one panel grid (Ptera's type 4). Only valid
        when the wing never flaps; used to measure the effect of :data:`ROOT_GAP_FRACTION`.
    chain : list of SectionMotion, optional
        A flexible wing's non-root cross sections (:class:`flapocp.uvlm.chain.ChainReplay`), one
        spanwise panel each; ``spanwise_panels`` is then ``len(chain)``.

    Returns
    -------
    pterasoftware.geometry.airplane.Airplane
        Wings: the starboard half first, then its mirror image (one wing when ``seamless``).
    """
    ps = require_pterasoftware()
    gap = 0.0 if seamless else geometry.root_gap
    sections = _cross_sections(ps, geometry, spanwise_panels, gap) if chain is None else \
        _chain_sections(ps, geometry, chain)
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=sections,
        name="flapocp wing", Ler_Gs_Cgs=(0.0, gap, 0.0),
        angles_Gs_to_Wn_ixyz=(flap.base_deg, pitch.base_deg, 0.0),
        symmetric=True, symmetryNormal_G=(0.0, 1.0, 0.0), symmetryPoint_G_Cg=(0.0, 0.0, 0.0),
        num_chordwise_panels=chordwise_panels, chordwise_spacing="uniform")
    # Reference area and chord of the whole (two-half) wing; they only scale Ptera's coefficients.
    return ps.geometry.airplane.Airplane(wings=[wing], name="flapocp", s_ref=2 * geometry.semi_span * geometry.chord,
                                         c_ref=geometry.chord, b_ref=2 * geometry.semi_span)


def operating_point(air_density: float, airspeed: float) -> Any:
    """Ptera's flight condition: free stream V∞ along the wing plane (α = β = 0)."""
    ps = require_pterasoftware()
    return ps.operating_point.OperatingPoint(rho=air_density, vCg__E=airspeed, alpha=0.0, beta=0.0)


def _section_movement(ps: Any, section: Any, motion: SectionMotion | None, period: float) -> Any:
    """A cross section's Ptera movement: static (``motion`` None), else the chain's custom shapes."""
    movement = ps.movements.wing_cross_section_movement.WingCrossSectionMovement
    if motion is None:
        return movement(base_wing_cross_section=section)
    amplitude = [float(a) for a in motion.amplitude]
    periods = [period if a > 0 else 0.0 for a in amplitude]
    spacing = [shape if shape is not None else "sine" for shape in motion.shapes]
    return movement(base_wing_cross_section=section,
                    ampLp_Wcsp_Lpp=amplitude[:3], periodLp_Wcsp_Lpp=periods[:3], spacingLp_Wcsp_Lpp=spacing[:3],
                    ampAngles_Wcsp_to_Wcs_ixyz=(0.0, amplitude[3], 0.0),
                    periodAngles_Wcsp_to_Wcs_ixyz=(0.0, periods[3], 0.0),
                    spacingAngles_Wcsp_to_Wcs_ixyz=("sine", spacing[3], "sine"))


def _wing_movement(ps: Any, wing: Any, geometry: WingGeometry, flap: AngleMotion, pitch: AngleMotion,
                   chain: list[SectionMotion] | None = None, period: float = 0.0) -> Any:
    """One half-wing's rigid rotation about the root (flap) and the pitch axis (pitch), and a
    flexible wing's section motions (the mirror half's are the same in its reflected axes)."""
    motions: list[SectionMotion | None] = [None] * len(wing.wing_cross_sections)
    if chain is not None:
        motions[1:] = chain
    sections = [_section_movement(ps, s, m, period) for s, m in zip(wing.wing_cross_sections, motions)]
    return ps.movements.wing_movement.WingMovement(
        base_wing=wing, wing_cross_section_movements=sections,
        ampAngles_Gs_to_Wn_ixyz=(flap.amplitude_deg, pitch.amplitude_deg, 0.0),
        periodAngles_Gs_to_Wn_ixyz=(flap.period, pitch.period, 0.0),
        spacingAngles_Gs_to_Wn_ixyz=(flap.spacing, pitch.spacing, "sine"),
        phaseAngles_Gs_to_Wn_ixyz=(flap.phase_deg, pitch.phase_deg, 0.0),
        # The rotation point is on the flapping axis (through the root, along x) and on the
        # pitch axis, so flap rotates about the root and pitch about the pitch axis.
        rotationPointOffset_Gs_Ler=(geometry.pitch_axis_offset, 0.0, 0.0))


def build_movement(airplane: Any, geometry: WingGeometry, flap: AngleMotion, pitch: AngleMotion, flight: Any, *,
                   delta_time: float, num_steps: int, max_wake_rows: int | None = None,
                   chain: list[SectionMotion] | None = None, period: float = 0.0) -> Any:
    """The Ptera movement: both halves with the same angle motions (the mirror half's angles are
    in reflected axes, so it flaps as the mirror image), a steady flight condition, ``num_steps``
    steps of ``delta_time`` s from t = 0, keeping at most ``max_wake_rows`` wake rows (None: all).
    ``chain`` (with its ``period``, s) moves a flexible wing's sections (:func:`build_airplane`)."""
    ps = require_pterasoftware()
    wing_movements = [_wing_movement(ps, wing, geometry, flap, pitch, chain, period) for wing in airplane.wings]
    airplane_movement = ps.movements.airplane_movement.AirplaneMovement(
        base_airplane=airplane, wing_movements=wing_movements)
    flight_movement = ps.movements.operating_point_movement.OperatingPointMovement(base_operating_point=flight)
    return ps.movements.movement.Movement(
        airplane_movements=[airplane_movement], operating_point_movement=flight_movement,
        delta_time=delta_time, num_steps=num_steps, max_wake_rows=max_wake_rows)
