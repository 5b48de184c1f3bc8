# Rock pigeon (Columba livia) in free longitudinal flight (flight.model: longitudinal) with flexible
# wings of mass at fixed kinematics: evaluate finds the periodic orbit of the whole bird, body
# (u, w, q, theta_b) and the wings' elastic modes together (the elastic accelerations solved with
# the body's, docs/theory.md §11.2), and reports the Floquet multipliers of that flight. It is
# problems/pigeon_free_flight.yaml with the wing of problems/pigeon_flexible_cruise_min_power.yaml:
# tests/ocp/test_free_flight_flexible.py holds it to its reference and to the rigid wing of the
# same mass.
# Sources (J. Exp. Biol. unless stated), as in problems/pigeon_free_flight.yaml:
# - mass 0.40 kg: Pennycuick 1968b, "Power requirements for horizontal flight in the pigeon
#   Columba livia", 49: 527-555;
# - body drag area C_D S_b = 4.4e-4 m^2: frontal area 0.0044 m^2 (Pennycuick, Obrecht & Fuller
#   1988, 135: 253-264) times C_D,b = 0.1 (Pennycuick 2008, Modelling the Flying Bird);
# - wing: semi-span 0.30 m from the shoulder hinge, chord 0.105 m (pigeon_cruise_min_power's);
# - wingbeat frequency 6 Hz: cruising pigeons flap at 5.5-7 Hz (Taylor et al. 2019, PLoS Biol.
#   e3000299).
# Assumptions, not measured pigeon values: those of pigeon_free_flight (pitch inertia 3e-3 kg m^2
# about the body's own centre of mass, the hinge 0.01 m behind and 0.03 m above it, the 0.02 m^2
# tail, pitch axis at 30 % chord, C_m,ac = -0.01, the airspeed 15 m/s only the start of u); the
# wing mass of pigeon_flexible_cruise_min_power (15 g a wing: density 60 kg/m^3 of the 8 mm plate,
# mass centre at mid-chord) and its structure block (4 bending and 2 torsion modes, Poisson 0.3,
# damping ratio 0.02) with Young's modulus fixed at 3e8 Pa, inside that problem's 1e7-5e8 box and
# chosen so that the peak tip deflection (2.6 cm) stays within the 10 % of the semi-span the
# flexible problems bound (at 1e8 Pa the tip would deflect 8.4 cm, outside the linear beam model).
name: pigeon_flexible_free_flight
description: "Rock pigeon (0.40 kg) in free longitudinal flight with a tail and flexible wings of 15 g (E = 3e8 Pa) at fixed kinematics: its own speed, climb and multipliers"
wing: {semi_span: 0.30, chord: 0.105, pitch_axis: 0.30, mass_axis: 0.5, thickness: 0.008, density: 60.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, poisson_ratio: 0.3, damping_ratio: 0.02,
            youngs_modulus: 3.0e8}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 15.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, cm_ac: -0.01, strips: 10}
kinematics: {type: harmonic, frequency: 6.0, flap_amplitude: 0.4, pitch_mean: 0.05,
             pitch_amplitude: 0.1, phase: 1.5707963267948966}
flight:
  model: longitudinal
  mass: 0.40
  gravity: 9.81
  pitch_inertia: 3.0e-3
  body_drag_area: 4.4e-4
  wing_root: {x: -0.01, z: 0.03}
  tail: {area: 0.02, aspect_ratio: 2.0, x: -0.2, z: 0.0, incidence: -0.05, cd0: 0.01}
power_model: net
discretization: {intervals: 40, degree: 3, scheme: radau}
