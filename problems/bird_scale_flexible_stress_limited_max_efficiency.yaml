# The 2-D flagship bird_scale_flexible_max_efficiency.yaml (strip model) with the root bending stress
# capped: sigma = 6 M_phi / (c t^2) <= 1.2 MPa at every collocation point (flapocp/ocp/interval_rows.py),
# 84 % of the flagship optimum's 1.435 MPa. Measured with `flapocp solve <name> --json` (N = 40, Radau 3):
# the cap binds, the wing flaps slower (f 3.096 -> 2.722 Hz, pitch amplitude 0.425 -> 0.369 rad),
# eta falls 0.7992 -> 0.7953 and the tip-deflection bound (active at the flagship optimum) is then
# inactive (peak 0.042 m); E stays at its 5e8 upper bound. 55 IPOPT iterations.
name: bird_scale_flexible_stress_limited_max_efficiency
description: "The 2-D flagship with the root bending stress capped at 1.2 MPa (84 % of its unconstrained optimum's 1.435 MPa)"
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
  peak_root_stress: {max: 1.2e6}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
