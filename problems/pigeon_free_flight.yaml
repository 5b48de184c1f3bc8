# Rock pigeon (Columba livia) in free longitudinal flight (flight.model: longitudinal) at fixed
# kinematics: evaluate finds the periodic orbit of the whole bird, body (u, w, q, theta_b) and
# wings together, so the bird settles at its own speed, climb rate and attitude, and reports the
# Floquet multipliers of that flight. Rigid, massless wings (the oracle's bird; wings of mass,
# rigid or flexible, fly too: problems/pigeon_flexible_free_flight.yaml), quasi-steady strips. It is the tail_stable case of the independent oracle
# (tests/flight_oracle.py, results/flight_oracle_reference.json): tests/ocp/test_free_flight_evaluate.py
# holds flapocp to it.
# Sources (J. Exp. Biol. unless stated), as in problems/pigeon_cruise_min_power.yaml:
# - mass 0.40 kg: Pennycuick 1968b, "Power requirements for horizontal flight in the pigeon
#   Columba livia", 49: 527-555;
# - body drag area C_D S_b = 4.4e-4 m^2: frontal area 0.0044 m^2 (Pennycuick, Obrecht & Fuller
#   1988, 135: 253-264) times C_D,b = 0.1 (Pennycuick 2008, Modelling the Flying Bird);
# - wing: semi-span 0.30 m from the shoulder hinge, chord 0.105 m (pigeon_cruise_min_power's);
# - wingbeat frequency 6 Hz: cruising pigeons flap at 5.5-7 Hz (Taylor et al. 2019, PLoS Biol.
#   e3000299).
# Assumptions of the oracle, not measured pigeon values: pitch inertia 3e-3 kg m^2 about the
# centre of mass; the shoulder hinge 0.01 m behind and 0.03 m above the centre of mass; a flat tail
# of 0.02 m^2, aspect ratio 2, 0.2 m behind the centre of mass at -0.05 rad incidence; the
# section's pitch axis at 30 % chord and C_m,ac = -0.01; the airspeed 15 m/s is only the start of
# the orbit's forward speed u (the bird finds its own).
name: pigeon_free_flight
description: "Rock pigeon (0.40 kg) in free longitudinal flight with a tail at fixed kinematics: its own speed, climb and multipliers"
wing: {semi_span: 0.30, chord: 0.105, pitch_axis: 0.30, density: 0.0}
structure: {model: rigid}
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
