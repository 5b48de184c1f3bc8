"""The example problem files of the reference (docs/problem-file.md); tests check that each is valid."""

from __future__ import annotations

__all__ = ["EXAMPLE", "FREE_EXAMPLE", "COLLOCATED_EXAMPLE", "FLIGHT_EXAMPLE", "LONGITUDINAL_EXAMPLE"]

#: A short complete problem file (a test checks that it is valid).
EXAMPLE = """\
name: example_max_efficiency
description: rigid wing, max efficiency over frequency and pitch, lift >= 0.8 N
wing: {semi_span: 0.5, chord: 0.12, thickness: 0.008, density: 100}    # m, m, m, kg/m^3
structure: {model: rigid}
aero: {model: quasi_steady, airspeed: 6.0, air_density: 1.225}          # m/s, kg/m^3
kinematics:
  type: harmonic
  frequency: {min: 2, max: 8, guess: 4}                                 # Hz, a decision variable
  flap_amplitude: 0.6                                                   # rad, fixed
  pitch_mean: {min: -0.2, max: 0.6}                                     # rad, guess = midpoint
  pitch_amplitude: {min: 0, max: 0.6, guess: 0.1}                       # rad
  phase: 1.5708                                                         # rad
power_model: net
objective: {maximize: efficiency}
constraints:
  mean_lift: {min: 0.8}                                                 # N
  net_thrust: {min: 0.0}                                                # N
discretization: {intervals: 40, degree: 3, scheme: radau}
solver: {ipopt: {tol: 1.0e-8, max_iter: 500}, starts: 1}
"""

#: The kinematics of a free-form problem (a test checks that it is valid).
FREE_EXAMPLE = """\
name: example_free
structure: {model: rigid}
kinematics:
  type: free
  frequency: {min: 2.0, max: 8.0, guess: 4.0}                           # Hz
  representation: fourier
  harmonics: 5                                                          # K
  flap:                                                                 # rad
    sin: [{min: 0.0, max: 0.8, guess: 0.5}, 0.0, 0.0]                   # s_4, s_5 padded (free)
    cos: [0.0, {min: -0.3, max: 0.3, guess: 0.0}]                       # c_1 = 0: the phase anchor
  pitch:                                                                # rad
    mean: {min: -0.2, max: 0.6, guess: 0.3}
    sin: [{min: -0.6, max: 0.6, guess: 0.0}]                            # s_2 .. s_5 padded
  limits:
    flap_angle: 0.8                                                     # |phi| <= 0.8 rad
    pitch_angle: [-0.6, 0.9]                                            # theta in [-0.6, 0.9] rad
    flap_rate: 60.0                                                     # |dphi/dt| <= 60 rad/s
  guess_from_harmonic: true
objective: {maximize: efficiency}
constraints: {mean_lift: {min: 0.8}, net_thrust: {min: 0.0}}
"""

#: A collocated trajectory of four intervals (a test checks that it is valid).
COLLOCATED_EXAMPLE = """\
kinematics:
  type: free
  representation: collocated
  frequency: 5.0                                                        # Hz
  limits: {flap_angle: 0.8, pitch_angle: [-0.6, 0.9], pitch_acceleration: 3000.0}
  trajectory:
    flap_angle: [0.0, 0.5, 0.0, -0.5]                                   # rad
    flap_rate: [20.0, 0.0, -20.0, 0.0]                                  # rad/s
    flap_acceleration: [-400.0, -400.0, 400.0, 400.0]                   # rad/s^2, on interval k
    pitch_angle: [0.4, 0.0, -0.4, 0.0]
    pitch_rate: [0.0, -16.0, 0.0, 16.0]
    pitch_acceleration: [-320.0, 320.0, 320.0, -320.0]
"""

#: A bird in trimmed level flight, minimising the cost of transport (a test checks that it is valid).
FLIGHT_EXAMPLE = """\
name: example_trimmed_cruise
wing: {semi_span: 0.5, chord: 0.12, thickness: 0.008, density: 300}     # m, m, m, kg/m^3
structure: {model: flexible}
aero: {airspeed: {min: 5, max: 12, guess: 8}}                           # m/s, a decision variable
kinematics:
  frequency: {min: 2, max: 8, guess: 4}                                 # Hz
  flap_amplitude: {min: 0.2, max: 0.8}                                  # rad
  pitch_mean: {min: -0.2, max: 0.6}                                     # rad
  pitch_amplitude: {min: 0, max: 0.6}                                   # rad
flight: {mass: 0.35, gravity: 9.81, body_drag_area: 0.002}              # kg, m/s^2, m^2
objective: {minimize: cost_of_transport}
constraints:
  trim: true                          # per wing: mean_lift = m g / 2, net_thrust = half the body drag
  peak_tip_deflection: {max: 0.05}                                      # m
  strouhal_peak_to_peak: {min: 0.2, max: 0.4}
"""

#: The flight block of a freely flying pigeon (not yet available; a test checks that the block is valid).
LONGITUDINAL_EXAMPLE = """\
flight:
  model: longitudinal
  mass: 0.40                                                            # kg
  gravity: 9.81                                                         # m/s^2
  body_drag_area: 4.4e-4                                                # m^2
  pitch_inertia: 3.0e-3                                                 # kg m^2
  wing_root: {x: {min: -0.03, max: 0.03, guess: -0.01}, z: 0.03}        # m: the CoM, a decision variable
  tail: {area: {min: 0.005, max: 0.03, guess: 0.02}, aspect_ratio: 2.0, x: -0.2, incidence: -0.05, cd0: 0.01}
constraints:
  climb_rate: {equal: 0.0}                                              # m/s: level
  flight_speed: {equal: 10.0}                                           # m/s
  spectral_radius: {max: 0.99}                                          # stable flight
"""
