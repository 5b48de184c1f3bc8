# The bird_scale_max_efficiency problem with unsteady strip aerodynamics (aero.model: theodorsen,
# R. T. Jones' two lag states per strip; see flapocp/model/unsteady.py). Cruise at V = 6 m/s:
# maximise propulsive efficiency over flap amplitude, pitch mean/amplitude, phase and frequency,
# carrying 0.8 N per wing (a 163 g bird's weight, half per wing) with non-negative net thrust.
name: bird_scale_max_efficiency_unsteady
description: "Rigid bird-scale wing, Theodorsen unsteady strips (Jones lag states): max efficiency, lift >= 0.8 N, net thrust >= 0"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: rigid}
aero: {model: theodorsen, lag_states: 2, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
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
  mean_lift: {min: 0.8}
  net_thrust: {min: 0.0}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
