# The seed's §III analytic case: rigid wing, quasi-steady, stall angle pi/4 (p = 2), drag-free,
# massless (so the input power is purely aerodynamic), twist leading flap by 90 degrees.
# St = f phi_A b / V = 4 * 0.3 * 0.5 / 6 = 0.1  (Sr0 = 2 pi St = 0.63).
name: rigid_seed_p2
description: "Seed §III: rigid, quasi-steady, alpha_s = 45 deg, drag-free, theta0 = thetaA = 0.1"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.25, thickness: 0.008, density: 0.0}
structure: {model: rigid}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7853981633974483,
       lift_slope: 6.283185307179586, cd0: 0.0, cd_max: 0.0, strips: 16}
kinematics: {type: harmonic, frequency: 4.0, flap_amplitude: 0.3, pitch_mean: 0.1,
             pitch_amplitude: 0.1, phase: 1.5707963267948966}
power_model: net
discretization: {intervals: 40, degree: 3, scheme: radau}
