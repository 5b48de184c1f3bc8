# A user's problem for the Pareto tests (issue 17): a pigeon-sized flexible wing, everything but
# the span, chord, airspeed and lift copied from problems/bird_scale_flexible_max_efficiency.yaml.
# Its thrust-maximal end of an efficiency/net-thrust front is hard: the solve from the file's guess
# stopped at max_iter before the front machinery continued from the neighbour.
name: pigeon_like_flexible
description: "Pigeon-like flexible wing (b = 0.33 m, c = 0.11 m, V = 10 m/s): max efficiency over kinematics and Young's modulus, lift >= 0.981 N per wing, net thrust >= 0"
wing: {semi_span: 0.33, chord: 0.11, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, poisson_ratio: 0.3, damping_ratio: 0.02,
            youngs_modulus: {min: 1.0e7, max: 5.0e8, guess: 1.0e8}}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 10.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics:
  type: harmonic
  frequency: {min: 2.0, max: 8.0, guess: 4.0}
  flap_amplitude: {min: 0.1, max: 0.8, guess: 0.6}
  pitch_mean: {min: -0.2, max: 0.6, guess: 0.3}
  pitch_amplitude: {min: 0.0, max: 0.6, guess: 0.1}
  phase: {min: 0.0, max: 6.28318, guess: 1.5708}
power_model: net
objective: {maximize: efficiency}
constraints:
  mean_lift: {min: 0.981}
  net_thrust: {min: 0.0}
  peak_tip_deflection: {max: 0.05}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
