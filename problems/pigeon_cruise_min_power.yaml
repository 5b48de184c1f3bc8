# Rock pigeon (Columba livia) in trimmed level cruise: minimum mean positive power of one wing
# (muscles do not recover negative work) with the wings carrying the weight and balancing the
# body's drag (constraints.trim), rigid wing, quasi-steady strips.
# Sources (J. Exp. Biol. unless stated):
# - mass 0.40 kg: Pennycuick 1968b, "Power requirements for horizontal flight in the pigeon
#   Columba livia", 49: 527-555 (its 400 g pigeon);
# - speed 10 m/s: near the minimum-power speed 8-9 m/s (Pennycuick 1968b) and inside the 6-20 m/s
#   wind-tunnel range of Tobalske & Dial 1996, "Flight kinematics of black-billed magpies and
#   pigeons over a wide range of speeds", 199: 263-280;
# - body drag area C_D S_b = 4.4e-4 m^2: frontal area S_b = 0.00813 m^0.666 = 0.0044 m^2
#   (Pennycuick, Obrecht & Fuller 1988, "Empirical estimates of body drag of large waterfowl and
#   raptors", 135: 253-264) times C_D,b = 0.1 (Pennycuick 2008, Modelling the Flying Bird; 0.08 in
#   Pennycuick et al. 1996, 199: 2757-2765). The older C_D,b = 0.4 would give 1.8e-3 m^2.
# - wing: span about 0.66 m tip to tip; semi-span 0.30 m from the shoulder hinge (half the span
#   less half a body width of ~0.06 m) and chord 0.105 m (wing area 0.063 m^2 without the body):
#   published areas of 0.06-0.07 m^2 could not be checked against a primary source here. Wing
#   mass 15 g per wing (density 60 kg/m^3 of the 8 mm plate; ~4 % of body mass, an assumption).
# - wingbeat frequency of cruising pigeons 5.5-7 Hz (Taylor et al. 2019, PLoS Biol. e3000299;
#   Tyson, PhD thesis, Bangor University): the frequency range below brackets it.
name: pigeon_cruise_min_power
description: "Rock pigeon (0.40 kg, 10 m/s) in trimmed level cruise, rigid wing: minimum positive power"
wing: {semi_span: 0.30, chord: 0.105, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 60.0}
structure: {model: rigid}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 10.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
flight: {mass: 0.40, gravity: 9.81, body_drag_area: 4.4e-4}
kinematics:
  type: harmonic
  frequency: {min: 3.0, max: 10.0, guess: 6.0}
  flap_amplitude: {min: 0.2, max: 1.0, guess: 0.7}
  pitch_mean: {min: -0.2, max: 0.6, guess: 0.2}
  pitch_amplitude: {min: 0.0, max: 0.8, guess: 0.3}
  # the phase is periodic: the box [-pi, pi] puts its wrap-around far from the optimum (psi = 0.24
  # rad); the box [0, 2 pi] with a guess of 4.71 ended on its end 2 pi, a local optimum of the box
  phase: {min: -3.14159, max: 3.14159, guess: 1.5707963267948966}
power_model: positive
objective: {minimize: mean_power}
constraints: {trim: true}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
