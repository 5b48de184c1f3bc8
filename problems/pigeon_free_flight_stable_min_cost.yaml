# Rock pigeon (Columba livia) in free longitudinal flight, level cruise at 10 m/s: the most
# economical *stable* flight. problems/pigeon_free_flight_min_cost.yaml with one constraint more,
# spectral_radius <= 0.999 (every Floquet multiplier of body and wings inside 0.999: a disturbance
# decays at least 0.1 % per wingbeat, by 1/e in 100 beats = 10 s at 10 Hz). Without it the optimum
# is unstable (spectral radius 1.014, a growing phugoid-like pair at the tail's lower bound
# 0.002 m^2); with it the bound binds and the optimiser buys stability with a larger tail (and a
# new tail incidence and wing pitch), at a price in cost of transport (docs/theory.md §11.3).
# The frequency stays on its upper bound 10 Hz, flat as in pigeon_free_flight_min_cost.
# Sources and assumptions: those of problems/pigeon_free_flight_min_cost.yaml (J. Exp. Biol.):
# mass 0.40 kg (Pennycuick 1968b, 49: 527-555); 10 m/s (Pennycuick 1968b; Tobalske & Dial 1996,
# 199: 263-280); body drag area 4.4e-4 m^2 (Pennycuick, Obrecht & Fuller 1988, 135: 253-264, with
# C_D,b = 0.1 of Pennycuick 2008); wing 0.30 m x 0.105 m; frequency box 3-10 Hz (Taylor et al.
# 2019, PLoS Biol. e3000299); the oracle's pitch inertia, hinge and tail geometry (assumptions).
name: pigeon_free_flight_stable_min_cost
description: "Rock pigeon (0.40 kg) in free flight, level cruise at 10 m/s: minimum cost of transport of a stable bird"
wing: {semi_span: 0.30, chord: 0.105, pitch_axis: 0.30, density: 0.0}
structure: {model: rigid}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 10.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, cm_ac: -0.01, strips: 10}
kinematics:
  type: harmonic
  frequency: {min: 3.0, max: 10.0, guess: 6.0}
  flap_amplitude: {min: 0.05, max: 1.0, guess: 0.4}
  pitch_mean: {min: -0.2, max: 0.8, guess: 0.1}
  pitch_amplitude: {min: 0.0, max: 0.8, guess: 0.1}
  phase: {min: -3.14159, max: 3.14159, guess: 1.5707963267948966}
flight:
  model: longitudinal
  mass: 0.40
  gravity: 9.81
  pitch_inertia: 3.0e-3
  body_drag_area: 4.4e-4
  wing_root: {x: -0.01, z: 0.03}
  tail: {area: {min: 0.002, max: 0.03, guess: 0.01}, aspect_ratio: 2.0, x: -0.2, z: 0.0,
         incidence: {min: -0.6, max: 0.6, guess: -0.05}, cd0: 0.01}
power_model: positive
objective: {minimize: cost_of_transport}
constraints: {climb_rate: {equal: 0.0}, flight_speed: {equal: 10.0}, spectral_radius: {max: 0.999}}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
