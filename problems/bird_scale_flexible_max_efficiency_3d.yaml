# The 3-D flagship: bird_scale_flexible_free_max_efficiency (flexible wing, E free, Fourier free
# kinematics: five harmonics of each root angle and the frequency, |phi| <= 0.8 rad, theta in
# [-0.6, 0.9] rad, lift >= 0.8 N per wing, net thrust >= 0, tip deflection <= 10 % of the semi-span)
# under the finite-span strips (aero.model: finite_span: the Theodorsen strips with the modal
# lifting line's induced angle, docs/finite-span.md) instead of the 2-D quasi-steady ones. Flown
# through PteraSoftware's UVLM, the 2-D strips' optimum is 100-280 % off in thrust and power, the
# finite-span one about 10 % (docs/uvlm.md); this is the problem to read answers from.
# aero.lag_nodes: 5 carries the Theodorsen lag states on 5 span nodes (docs/finite-span.md:
# -0.06 % in the flagship's efficiency against lag states on every strip, 1.7x faster).
name: bird_scale_flexible_max_efficiency_3d
description: "3-D flagship: flexible bird-scale wing (E free) under finite-span strips, free kinematics (5 Fourier harmonics, |phi| <= 0.8, theta in [-0.6, 0.9]): max efficiency, lift >= 0.8 N, net thrust >= 0"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, poisson_ratio: 0.3, damping_ratio: 0.02,
            youngs_modulus: {min: 1.0e7, max: 5.0e8, guess: 1.0e8}}
aero: {model: finite_span, lag_nodes: 5, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics:
  type: free
  representation: fourier
  harmonics: 5
  frequency: {min: 2.0, max: 8.0, guess: 4.0}
  flap:
    sin: [{min: 0.0, max: 0.8, guess: 0.6}]
    cos: [0.0]
  pitch:
    mean: {min: -0.2, max: 0.6, guess: 0.3}
    sin: [{min: -0.6, max: 0.6, guess: 0.0}]
    cos: [{min: -0.6, max: 0.6, guess: 0.1}]
  limits: {flap_angle: 0.8, pitch_angle: [-0.6, 0.9]}
power_model: net
objective: {maximize: efficiency}
constraints:
  mean_lift: {min: 0.8}
  net_thrust: {min: 0.0}
  # the linear beam model (small deflections) stays valid: |w(b, t)| <= 10 % of the semi-span
  peak_tip_deflection: {max: 0.05}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
