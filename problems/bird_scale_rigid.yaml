# Bird-scale reference wing, rigid (the seed's Fig. 5/6 set-up): V = 6 m/s, alpha_s = 0.7 rad.
# Uniform rectangular wing, semi-span 0.5 m, chord 0.12 m; flat-plate section 8 mm thick of
# smeared density 100 kg/m^3 -> 0.096 kg/m, 48 g per wing. Pitch axis at the quarter chord,
# section mass centre at mid-chord. Frequencies 2-8 Hz at phi_A = 0.6 rad cover St 0.1-0.4.
name: bird_scale_rigid
description: "Bird-scale rigid wing at V = 6 m/s, alpha_s = 0.7, f = 4 Hz, St = 0.2"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: rigid}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics: {type: harmonic, frequency: 4.0, flap_amplitude: 0.6, pitch_mean: 0.3,
             pitch_amplitude: 0.1, phase: 1.5707963267948966}
power_model: net
discretization: {intervals: 40, degree: 3, scheme: radau}
