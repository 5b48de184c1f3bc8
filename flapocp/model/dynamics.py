"""Wing dynamics as CasADi Functions: the boundary between the model and the transcription.

``build_model(problem)`` returns a :class:`WingModel` holding

- ``ode(x, p, tau) -> (xdot, quad)``: state derivative (per second) and the integrands of the
  cycle averages (lift, thrust, drag, power and its smoothed positive part and modulus);
- ``outputs(x, p, tau) -> (root_angles, root_loads, power, lift, thrust, drag, tip_deflection,
  tip_twist, root_rates, root_stress, root_accelerations, angle_of_attack)``: what a user plots
  over a cycle (rates per second, stress in Pa; the angle of attack of every strip, root to tip,
  the one the stall law sees).

``p`` is the full parameter vector (``model.parameters``, a
:class:`~flapocp.model.components.ParameterRegistry`): every scalar that may be a decision
variable, so the same Functions serve evaluation, optimisation and sweeps.

The model is assembled from components (:mod:`flapocp.model.components`): ``build_model`` builds
each from its own sections of the problem and hands them to the assembler; this module keeps the
equations' statement and the entry point.

Equations (module ``structure`` for the coordinates): with root motion ``r_R(t)`` prescribed
and elastic coordinates ``q``,
``M_ee q_ddot + C q_dot + K q = Q_e - M_eR r_R_ddot`` and the root actuator loads
``Q_act = M_RR r_R_ddot + M_Re q_ddot - Q_R`` (the elastic forces act on elastic coordinates
only, so they reach the root through the inertia coupling and the aerodynamic loads). The input
power is ``P = Q_act . r_R_dot`` (docs/theory.md §3). Generalised aerodynamic forces follow from
virtual work: ``Q = sum_s w_s (-f_n,s d xi_s/dr + M_s d theta_s/dr)`` (``f_n`` is positive up,
``xi`` positive down).

``aero.model: theodorsen`` (:mod:`flapocp.model.unsteady`, ``components.theodorsen``) appends
``aero.lag_states`` lag states per strip to ``x`` after the elastic ones and adds the strips'
added mass ``rho A`` to the mass matrix; virtual work, root loads, power and quadratures stay.
``aero.model: finite_span`` is the same model with the strips' angles corrected by the induced
downwash of a lifting line (:mod:`flapocp.model.lifting_line`): its induced angle in a few
spanwise (Glauert) modes whatever the strip count, one state per mode (``"induced angle mode n"``,
after the lag states).

Free kinematics with ``representation: collocated`` (:func:`flapocp.model.kinematics.collocated_root_motion`)
appends the root motion itself as the last six states, ``(phi, phi', a_phi, theta, theta', a_theta)``
in derivatives per unit ``tau``; ``a`` has zero rate inside an interval and its continuity is free
(the transcription's job), so it is the acceleration held on each interval: a control.
"""

from __future__ import annotations

from flapocp.model.components import (
    QUADRATURE_NAMES,
    AeroModel,
    Components,
    FixedBody,
    LongitudinalBody,
    WingModel,
    WingStructure,
    aero_component,
    assemble,
    kinematics_component,
)
from flapocp.model.components.assembler import POWER_SMOOTHING, Body
from flapocp.model.components.kinematics import HarmonicKinematics
from flapocp.model.components.structure import elastic_state_names
from flapocp.model.section import section_properties
from flapocp.model.wing_inertia import WingMassData
from flapocp.spec import Bounded, Problem, ProblemError, Wing

__all__ = ["POWER_SMOOTHING", "QUADRATURE_NAMES", "WingModel", "build_model", "components_of", "elastic_state_names"]


def components_of(problem: Problem) -> Components:
    """The four components of ``problem``'s wing, each from its own sections; the body is free
    (:class:`LongitudinalBody`) with ``flight.model: longitudinal``, else fixed.

    Raises
    ------
    ProblemError
        For a free body with what it does not take yet (:func:`_check_free_flight`).
    """
    kinematics = kinematics_component(problem.kinematics)
    aero = aero_component(problem.aero, problem.wing)
    structure = WingStructure.from_spec(problem.wing, problem.structure, kinematics.plunge_shape)
    return Components(
        structure=structure,
        kinematics=kinematics,
        aero=aero,
        body=_body(problem, aero, kinematics, structure),
    )


def _body(problem: Problem, aero: AeroModel, kinematics: HarmonicKinematics, structure: WingStructure) -> Body:
    """The body component of ``problem`` (a free one checked by :func:`_check_free_flight`)."""
    flight = problem.flight
    if flight is None or flight.model != "longitudinal":
        return FixedBody.from_spec(problem.aero, flight)
    _check_free_flight(problem, aero, kinematics)
    section = section_properties(problem.wing, problem.structure)
    mats = structure.matrices
    wing_mass = WingMassData.of(mats.mass, section.mass_per_length, section.mass_axis_offset,
                                section.polar_inertia_per_length, problem.wing.semi_span, mats.bending_modes,
                                mats.torsion_modes)
    return LongitudinalBody.from_spec(problem.aero, flight, wing_mass)


def _check_free_flight(problem: Problem, aero: AeroModel, kinematics: HarmonicKinematics) -> None:
    """Refuse what the free body does not take yet (one line each, at the key to change):
    an aero model that assumes one airspeed along the span (``AeroModel.strip_inflow`` false; the
    built-in ones all take each strip's own stream), wings heavier than the bird, and heave
    kinematics (no flapping hinge to sit the strips at)."""
    file = problem.error_file
    if not aero.strip_inflow:
        raise ProblemError(file, "aero.model", f"{problem.aero.model} is not yet available with flight.model: "
                           "longitudinal (its formulation assumes one free-stream speed along the span)",
                           "quasi_steady, theodorsen, finite_span")
    volume = 2 * problem.wing.chord * problem.wing.semi_span * _thickest(problem.wing)  # both wings, m^3
    if problem.wing.density * volume >= problem.flight.mass:
        raise ProblemError(file, "wing.density", f"{problem.wing.density:g} kg/m^3: the two wings would weigh "
                           f"{problem.wing.density * volume:g} kg, not less than flight.mass {problem.flight.mass:g} kg "
                           "(flight.model: longitudinal: the body's own mass must be positive)", f"[0, {problem.flight.mass / volume:.6g})")
    if kinematics.plunge_shape != "flap":
        raise ProblemError(file, "kinematics.type", f"{problem.kinematics.type} is not available with "
                           "flight.model: longitudinal (the strips sit on a flapping wing)", "harmonic, free")


def _thickest(wing: Wing) -> float:
    """The wing's largest thickness (m): the number, or a variable's upper bound."""
    return wing.thickness.max if isinstance(wing.thickness, Bounded) else float(wing.thickness)


def build_model(problem: Problem) -> WingModel:
    """Build the CasADi dynamics of ``problem``'s wing (module docstring)."""
    return assemble(components_of(problem), problem.power_model)
