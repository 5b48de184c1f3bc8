"""Energy of the unsteady strips in inviscid flow: <P> - V <T> is the energy left in the wake, so
the efficiency of an inviscid, stall-free, massless wing cannot exceed 1 (Garrick 1936 for the
linear theory; docs/theory.md section 5.3, eqs. (5.10)-(5.14) for the nonlinear strips).

The nonlinear strips used to create energy at large, fast pitching (inviscid eta 1.1767 at
theta_A = 1.0 rad, 6 Hz; found by the collocated free-kinematics optimum under aero.model:
theodorsen, strips eta 1.376 inviscid vs the UVLM's 0.507): the lift was tilted by -b theta_dot / U
in the wing-plane frame and the added mass tilted with the chord. The chord-frame loads of
docs/theory.md section 5.3 leave <P> - V <T> = rho <sigma kappa Gamma_e (W - W_e)> >= 0 for every
periodic motion with |theta| < pi/2; tests/model/test_energy_property.py checks it over random
motions.
"""

from __future__ import annotations

import flapocp
from flapocp.uvlm import INVISCID_STRIP_OVERRIDES

NAME = "bird_scale_max_efficiency_unsteady"
#: The motion: the problem's optimum before the chord-frame loads (results/ at d93cea2), pinned
#: here so that regenerating the reference does not move the test.
MOTION = {"kinematics.flap_amplitude": 0.7999994584872444, "kinematics.pitch_mean": 0.10458496634478001,
          "kinematics.phase": 4.191826947001322, "kinematics.frequency": 6.0}
#: Inviscid efficiency may not exceed 1 by more than round-off.
ENERGY_SLACK = 1e-9


def _inviscid_efficiency(pitch_amplitude: float) -> float:
    problem = flapocp.load(NAME, {**INVISCID_STRIP_OVERRIDES, "kinematics.pitch_amplitude": pitch_amplitude})
    return flapocp.evaluate(problem.with_values(MOTION)).metrics["efficiency"]


def test_moderate_pitching_leaves_energy_in_the_wake() -> None:
    # measured: 0.7872 at theta_A = 0.6 rad, 0.7850 at 0.8 rad (6 Hz; 0.7851 and 0.9352 before)
    assert _inviscid_efficiency(0.6) < 1.0 - ENERGY_SLACK


def test_large_pitching_leaves_energy_in_the_wake() -> None:
    # measured: 0.5805 at theta_A = 1.0 rad, 6 Hz (1.1767 before the chord-frame loads)
    assert _inviscid_efficiency(1.0) <= 1.0 + ENERGY_SLACK
