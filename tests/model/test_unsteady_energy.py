"""Energy of the unsteady strips in inviscid flow: <P> - V <T> is the energy left in the wake, so
the efficiency of an inviscid, stall-free, massless wing cannot exceed 1 (Garrick 1936 for the
linear theory; docs/theory.md section 5.3, eqs. (5.10)-(5.14) for the nonlinear strips).

The nonlinear strips used to create energy at large, fast pitching (inviscid eta 1.1767 at
theta_A = 1.0 rad, 6 Hz; found by the collocated free-kinematics optimum under aero.model:
theodorsen, strips eta 1.376 inviscid vs the UVLM's 0.507): the lift was tilted by -b theta_dot / U
in the wing-plane frame and the added mass tilted with the chord. The chord-frame loads of
docs/theory.md section 5.3 leave <P> - V <T> = rho <sigma u_t Gamma_e (W - W_e)> >= 0 for every
periodic motion; tests/model/test_energy_property.py checks it over random motions.
"""

from __future__ import annotations

import json
from pathlib import Path

import flapocp
from flapocp.spec import override_problem
from flapocp.studies.uvlm_check import INVISCID_STRIP_OVERRIDES

NAME = "bird_scale_max_efficiency_unsteady"
REFERENCE = Path(__file__).resolve().parents[2] / "results" / NAME / "solution.json"
#: Inviscid efficiency may not exceed 1 by more than round-off.
ENERGY_SLACK = 1e-9


def _inviscid_efficiency(pitch_amplitude: float) -> float:
    variables = json.loads(REFERENCE.read_text())["variables"]
    problem = flapocp.load(NAME).with_values(variables)
    problem = override_problem(problem, {**INVISCID_STRIP_OVERRIDES, "kinematics.pitch_amplitude": pitch_amplitude,
                                         "kinematics.frequency": 6.0})
    return flapocp.evaluate(problem).metrics["efficiency"]


def test_moderate_pitching_leaves_energy_in_the_wake() -> None:
    # measured: 0.7640 at theta_A = 0.6 rad, 0.7776 at 0.8 rad (6 Hz)
    assert _inviscid_efficiency(0.6) < 1.0 - ENERGY_SLACK


def test_large_pitching_leaves_energy_in_the_wake() -> None:
    # measured: 0.6741 at theta_A = 1.0 rad, 6 Hz (1.1767 before the chord-frame loads)
    assert _inviscid_efficiency(1.0) <= 1.0 + ENERGY_SLACK
