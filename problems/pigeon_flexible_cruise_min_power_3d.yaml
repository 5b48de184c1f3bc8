# The trimmed pigeon of pigeon_flexible_cruise_min_power (0.40 kg, 10 m/s, flexible wing with E
# free, tip deflection <= 10 % of the semi-span, minimum positive power; its sources are in that
# file) under the finite-span strips (aero.model: finite_span, docs/finite-span.md) instead of the
# 2-D quasi-steady ones: the answer to read, since the UVLM shows the 2-D strips 100-280 % off in
# thrust and power. aero.lag_nodes: 5: the Theodorsen lag states on 5 span nodes.
name: pigeon_flexible_cruise_min_power_3d
description: "3-D (finite-span strips): rock pigeon (0.40 kg, 10 m/s) in trimmed level cruise, flexible wing with Young's modulus free, tip deflection <= 10 % of the semi-span: minimum positive power"
wing: {semi_span: 0.30, chord: 0.105, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 60.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, poisson_ratio: 0.3, damping_ratio: 0.02,
            youngs_modulus: {min: 1.0e7, max: 5.0e8, guess: 1.0e8}}
aero: {model: finite_span, lag_nodes: 5, air_density: 1.225, airspeed: 10.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
flight: {mass: 0.40, gravity: 9.81, body_drag_area: 4.4e-4}
kinematics:
  type: harmonic
  frequency: {min: 3.0, max: 10.0, guess: 6.0}
  flap_amplitude: {min: 0.2, max: 1.0, guess: 0.7}
  pitch_mean: {min: -0.2, max: 0.6, guess: 0.2}
  pitch_amplitude: {min: 0.0, max: 0.8, guess: 0.3}
  phase: {min: 0.0, max: 6.28318, guess: 4.71}
power_model: positive
objective: {minimize: mean_power}
constraints: {trim: true, peak_tip_deflection: {max: 0.03}}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
