# Garrick (NACA Report 567, 1936) validation case: small-amplitude pure heave of a rigid,
# uniform, massless, drag-free wing with unsteady thin-aerofoil (Theodorsen) strip loads.
# Every section plunges together (kinematics.type: heave), so every strip is the same 2-D
# aerofoil: one strip and a 1 m span give loads per unit span. Chord 0.2 m (b = 0.1 m),
# V = 10 m/s, f = 7.9577 Hz -> reduced frequency k = omega b / V = 0.5; h_A / b = 0.004.
# Garrick: C_T = T / (1/2 rho V^2 c) = pi k^2 (h_A/b)^2 (F^2 + G^2), efficiency (F^2 + G^2) / F
# (C(k) = F + iG). Stall angle pi/2 with lift slope 2 pi makes the stall law 2 pi sin(alpha_e).
name: garrick_heave
description: "Garrick validation: small-amplitude pure heave, rigid drag-free plate, k = 0.5 (Theodorsen loads)"
wing: {semi_span: 1.0, chord: 0.2, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.002, density: 0.0}
structure: {model: rigid}
aero: {model: theodorsen, lag_states: 2, air_density: 1.225, airspeed: 10.0,
       stall_angle: 1.5707963267948966, lift_slope: 6.283185307179586, cd0: 0.0, cd_max: 0.0,
       strips: 1}
kinematics: {type: heave, frequency: 7.957747154594767, heave_amplitude: 0.0004, pitch_mean: 0.0,
             pitch_amplitude: 0.0, phase: 1.5707963267948966}
power_model: net
discretization: {intervals: 60, degree: 4, scheme: radau}
# the loads are ~1e-5 of 1/2 rho V^2 c b (the quadrature scale): solve the orbit to round-off
solver: {ipopt: {tol: 1.0e-13}}
