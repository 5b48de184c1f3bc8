"""Energy of the unsteady strips in inviscid flow: <P> - V <T> is the energy left in the wake, so
the efficiency of an inviscid, stall-free, massless wing cannot exceed 1 (Garrick 1936 for the
linear theory; docs/theory.md section 5).

The nonlinear strip model (local dynamic pressure, lift normal to the lagged inflow, rotational
suction) keeps this at small amplitude but not at large, fast pitching: a known defect, recorded
here as a strict xfail so that a fix shows up as an XPASS. Found by the collocated free-kinematics
optimum under aero.model: theodorsen (strips eta 1.376 inviscid vs the UVLM's 0.507).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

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
    # measured: 0.7851 at theta_A = 0.6 rad, 0.9352 at 0.8 rad (6 Hz)
    assert _inviscid_efficiency(0.6) < 1.0 - ENERGY_SLACK


@pytest.mark.xfail(strict=True, reason="the nonlinear Theodorsen strips create energy at large pitch amplitude "
                                       "(measured inviscid eta 1.1767 at theta_A = 1.0 rad, 6 Hz)")
def test_large_pitching_leaves_energy_in_the_wake() -> None:
    assert _inviscid_efficiency(1.0) <= 1.0 + ENERGY_SLACK
