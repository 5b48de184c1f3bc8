# A variant of bird_scale_flexible_stable_max_efficiency.yaml in which the stability constraint
# binds: the spar restricted to E = 10-12 MPa (a membrane-like wing; the flagship's optimum is the
# stiffest wing, spectral radius 0.019) and the phase to [0, pi]. Measured (N = 40, Radau 3):
# without the bound (--set constraints.spectral_radius=null) the optimum is E = 10.0 MPa,
# f = 8.0 Hz, eta 0.5934 with spectral radius 1.261 (torsion 1 pair: unstable, CVODES agrees);
# with it E = 10.57 MPa, f = 8.0 Hz, eta 0.5813 and spectral radius 0.98000 (CVODES 0.98000); the
# constrained re-solve (9,600 variational unknowns) takes 26 IPOPT iterations with the round's own
# options (ocp/spectral_rounds.py; 43 at IPOPT's defaults, docs/performance.md session 7), ending
# at 0.97855, and two rounds with Q refreshed from the last optimum (12 iterations each) move it
# onto the bound.
# refinement_check is off: the N = 80 re-solve of the constrained NLP does not converge yet
# (IPOPT's Hessian regularisation grows to 1e8 after ~12 iterations, 2 s per iteration). With the
# phase free in [0, 2 pi) the optimum without the bound is another one (f = 2 Hz, E = 12 MPa, eta
# 0.612, unstable) and the constrained round from it converges (39 iterations, 16 s) to a poorer
# local optimum, eta 0.3277 at f = 2.06 Hz (before: max_iter, then the stiff-wing fallback's
# 0.5813 after ~11 min): a known robustness gap. --starts 4 --workers 2 finds eta 0.58124
# (E = 10.54 MPa, f = 8.0 Hz, phase 2.164) in 100 s, among four distinct optima.
name: bird_scale_soft_stable_max_efficiency
description: "Soft-spar bird-scale wing (E 10-12 MPa, first torsion mode near flutter): max efficiency, lift >= 0.8 N, net thrust >= 0, spectral radius <= 0.98"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, poisson_ratio: 0.3, damping_ratio: 0.02,
            youngs_modulus: {min: 1.0e7, max: 1.2e7, guess: 1.2e7}}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics:
  type: harmonic
  frequency: {min: 2.0, max: 8.0, guess: 4.0}
  flap_amplitude: {min: 0.1, max: 0.8, guess: 0.6}
  pitch_mean: {min: -0.2, max: 0.6, guess: 0.3}
  pitch_amplitude: {min: 0.0, max: 0.6, guess: 0.1}
  phase: {min: 0.0, max: 3.14159, guess: 1.5708}
power_model: net
objective: {maximize: efficiency}
constraints:
  mean_lift: {min: 0.8}
  net_thrust: {min: 0.0}
  spectral_radius: {max: 0.98}
discretization: {intervals: 40, degree: 3, scheme: radau, refinement_check: false}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
