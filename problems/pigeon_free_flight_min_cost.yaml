# Rock pigeon (Columba livia) in free longitudinal flight (flight.model: longitudinal), level
# cruise at 10 m/s: the most economical flight. The orbit is that of the whole bird (body u, w, q,
# theta_b and wings), so climb_rate = 0 and flight_speed = 10 m/s are exact periodic trim, not a
# balance of cycle means. Rigid, massless wings (the oracle's bird; wings of mass fly too:
# problems/pigeon_flexible_free_flight.yaml), quasi-steady strips; the bird of problems/pigeon_free_flight.yaml (the independent oracle's
# tail_stable case) with its kinematics, tail incidence and tail area free.
# What sets the optimum (measured, docs/theory.md §11.3):
# - the tail area sits on its lower bound 0.002 m^2: in level flight the tail only trims and
#   costs drag, and this problem does not ask the bird to be stable; its optimum is not (spectral
#   radius 1.014, a growing phugoid-like pair). problems/pigeon_free_flight_stable_min_cost.yaml
#   is this problem with the stability bound, and pays for it with a larger tail;
# - the frequency sits on its upper bound 10 Hz, at a price of 1e-4 of cost of transport per Hz
#   (0.15 % of the optimum): quasi-steady strips barely see the frequency at a fixed Strouhal
#   number (docs/theory.md §11), so the optimum is flat along it;
# - every other variable is inside its box; body_pitch_mean (about -0.25 rad) tilts the stroke
#   plane, which is perpendicular to the body axis in this model.
# Sources (J. Exp. Biol. unless stated), as in problems/pigeon_cruise_min_power.yaml:
# - mass 0.40 kg: Pennycuick 1968b, "Power requirements for horizontal flight in the pigeon
#   Columba livia", 49: 527-555;
# - speed 10 m/s: near the minimum-power speed 8-9 m/s (Pennycuick 1968b), inside the 6-20 m/s
#   wind-tunnel range of Tobalske & Dial 1996, 199: 263-280;
# - body drag area C_D S_b = 4.4e-4 m^2: frontal area 0.0044 m^2 (Pennycuick, Obrecht & Fuller
#   1988, 135: 253-264) times C_D,b = 0.1 (Pennycuick 2008, Modelling the Flying Bird);
# - wing: semi-span 0.30 m from the shoulder hinge, chord 0.105 m (pigeon_cruise_min_power's);
# - frequency box 3-10 Hz, bracketing the 5.5-7 Hz of cruising pigeons (Taylor et al. 2019, PLoS
#   Biol. e3000299), the box of pigeon_cruise_min_power;
# - power_model positive: muscles do not recover negative work.
# Assumptions of the oracle, not measured pigeon values: pitch inertia 3e-3 kg m^2 about the
# centre of mass; the shoulder hinge 0.01 m behind and 0.03 m above the centre of mass; a flat
# tail of aspect ratio 2, 0.2 m behind the centre of mass; C_m,ac = -0.01, pitch axis at 30 %
# chord. The tail-area box 0.002-0.03 m^2 spans a furled to a spread tail (an assumption).
name: pigeon_free_flight_min_cost
description: "Rock pigeon (0.40 kg) in free flight, level cruise at 10 m/s: minimum cost of transport (kinematics, tail)"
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
constraints: {climb_rate: {equal: 0.0}, flight_speed: {equal: 10.0}}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
