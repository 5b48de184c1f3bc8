# bird_scale_free_max_efficiency (rigid wing, quasi-steady strips, V = 6 m/s, lift >= 0.8 N per wing,
# net thrust >= 0, |phi| <= 0.8 rad, theta in [-0.6, 0.9] rad) with the fully general motion: the
# flap and pitch angles are states driven by accelerations held constant on each of the 40
# collocation intervals (80 controls besides the frequency), so any periodic C1 motion is allowed.
# Rate and acceleration limits at every collocation point keep it flyable: without them the pitch
# flips in ~2 intervals at stroke reversal (~5e4 rad/s^2) and the optimum depends on the grid.
# The solve starts from the one-harmonic optimum under the same limits (guess_from_harmonic);
# phi(0) = 0, dphi/dt(0) >= 0 fixes the time origin.
name: bird_scale_free_collocated_max_efficiency
description: "Rigid bird-scale wing, collocated free kinematics (rates <= 40 rad/s, accelerations <= 3000 rad/s^2): max efficiency, lift >= 0.8 N, net thrust >= 0"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: rigid}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics:
  type: free
  representation: collocated
  frequency: {min: 2.0, max: 8.0, guess: 4.0}
  limits:
    flap_angle: 0.8                 # rad
    pitch_angle: [-0.6, 0.9]        # rad
    flap_rate: 40.0                 # rad/s
    pitch_rate: 40.0                # rad/s
    flap_acceleration: 3000.0       # rad/s^2
    pitch_acceleration: 3000.0      # rad/s^2
power_model: net
objective: {maximize: efficiency}
constraints:
  mean_lift: {min: 0.8}
  net_thrust: {min: 0.0}
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}}
