# Bird-scale reference wing, flexible (the seed's Fig. 6 set-up): V = 6 m/s, alpha_s = 0.7 rad.
# Uniform rectangular wing, semi-span 0.5 m, chord 0.12 m; flat-plate section 8 mm thick of
# smeared density 100 kg/m^3 (0.096 kg/m). At E = 0.1 GPa, nu = 0.3:
#   EI = 0.512 N m^2, GJ = 0.755 N m^2 (`flapocp modes bird_scale_flexible`), first bending
#   5.17 Hz and first torsion 30.6 Hz uncoupled; the mass centre 0.03 m aft of the quarter-chord
#   elastic axis couples them: 5.14, 30.5, 42.1, 85.7, 130, 178 Hz. 4 bending + 2 torsion modes,
#   2 % modal damping. Degree 5 keeps the re-simulated orbit's periodicity defect below 1e-6.
name: bird_scale_flexible
description: "Bird-scale flexible wing, E = 0.1 GPa (first bending ~5 Hz), f = 4 Hz, St = 0.2"
wing: {semi_span: 0.5, chord: 0.12, pitch_axis: 0.25, mass_axis: 0.5, thickness: 0.008, density: 100.0}
structure: {model: flexible, bending_modes: 4, torsion_modes: 2, youngs_modulus: 1.0e8,
            poisson_ratio: 0.3, damping_ratio: 0.02}
aero: {model: quasi_steady, air_density: 1.225, airspeed: 6.0, stall_angle: 0.7,
       lift_slope: 6.283185307179586, cd0: 0.02, cd_max: 1.0, strips: 10}
kinematics: {type: harmonic, frequency: 4.0, flap_amplitude: 0.6, pitch_mean: 0.3,
             pitch_amplitude: 0.1, phase: 1.5707963267948966}
power_model: net
discretization: {intervals: 40, degree: 5, scheme: radau}
