# The seed's §III thrust question: rigid wing, quasi-steady, alpha_s = pi/4 (p = 2), drag-free,
# massless; theta0 = 0.1 and thetaA = 0.2 fixed, twist leading by 90 deg; the flapping frequency
# (hence the Strouhal number St = f phi_A b / V, Sr0 = 2 pi St) is free. The seed's eq. (13)
# predicts Sr0_T ~ 32 / (27 thetaA) = 5.93 and eq. (14) Sr0_T = 9 / (8 thetaA) = 5.63.
name: rigid_seed_max_thrust
description: "Seed §III: thrust-optimal Strouhal number of a rigid drag-free wing, alpha_s = 45 deg, thetaA = 0.2"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.25, thickness: 0.008, density: 0.0}
structure: {model: rigid}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7853981633974483,
       lift_slope: 6.283185307179586, cd0: 0.0, cd_max: 0.0, strips: 16}
kinematics:
  type: harmonic
  frequency: {min: 1.0, max: 80.0, guess: 20.0}
  flap_amplitude: 0.3
  pitch_mean: 0.1
  pitch_amplitude: 0.2
  phase: 1.5707963267948966
power_model: net
objective: {maximize: mean_thrust}
discretization: {intervals: 40, degree: 3, scheme: radau}
