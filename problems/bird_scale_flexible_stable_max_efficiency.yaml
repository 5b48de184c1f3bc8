# The flagship bird_scale_flexible_max_efficiency.yaml plus a dynamic-stability constraint: the
# Floquet multipliers of the periodic orbit inside the circle of radius 0.98 (docs/theory.md §8), by
# the smooth matrix-power bound on the collocated variational equations (flapocp/ocp/stability_constraint.py).
# Measured: at the flagship optimum (E = 5e8 Pa at its upper bound, f = 3.096 Hz, eta 0.7992) the
# spectral radius is 0.012 (CVODES agrees to 1e-6): air damps the wing strongly, so the bound is
# inactive, the optimum is the flagship's and the solve costs what the flagship's does (the NLP
# is solved without the stability rows first; they are added only if that optimum violates the
# bound). Only a much softer spar loses stability in this set-up (results/stability_map.csv:
# E = 10 MPa is unstable for St 0.05-0.31, E = 20 MPa is stable everywhere);
# bird_scale_soft_stable_max_efficiency.yaml restricts E to 10-12 MPa, where the bound binds.
name: bird_scale_flexible_stable_max_efficiency
description: "Flexible bird-scale wing: the flagship (max efficiency, lift >= 0.8 N, net thrust >= 0) plus spectral radius <= 0.98"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, poisson_ratio: 0.3, damping_ratio: 0.02,
            youngs_modulus: {min: 1.0e7, max: 5.0e8, guess: 1.0e8}}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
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
  # the linear beam model (small deflections) stays valid: |w(b, t)| <= 10 % of the semi-span
  peak_tip_deflection: {max: 0.05}
  spectral_radius: {max: 0.98}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
