"""End-to-end UVLM runs on coarse meshes: the steady lift slope against Helmbold's formula, the
root gap, the unsteady signs, the power's two computations, and free kinematics through Ptera's
custom motion (all well under a minute together on one core)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapocp.spec import load_problem
from flapocp.uvlm import evaluate_uvlm

pytest.importorskip("pterasoftware")

#: Helmbold's a = 2π AR / (2 + sqrt(AR² + 4)) approximates lifting-surface theory for a wing with
#: elliptic-like loading; a rectangle's slope lies a little below it (Glauert's lifting line for
#: this AR 8.33 rectangle: 4.878/rad, 1.5 % below Helmbold's 4.954), and the UVLM's mesh moves
#: it by 1-2 % (measured here: 4.859 at 8x4 panels, 4.852 at 12x6, 4.822 at 24x6, i.e. -1.9 to
#: -2.7 %). 3 % holds the sign, the magnitude and the finite-span reduction (the 2-D slope 2π
#: is 27 % higher), not the last per cent.
HELMBOLD_TOLERANCE = 0.03
#: ⟨P⟩ from root moments and from panel force · panel velocity: they differ by the time
#: discretisation of Ptera's motion velocities (measured 0.9 % at 30 steps per period, 0.4 % at
#: 50, 0.2 % at 75, 0.1 % at 100).
POWER_CHECK_TOLERANCE = 0.02
#: The coarse unsteady runs below.
COARSE = {"spanwise_panels": 6, "chordwise_panels": 3, "steps_per_cycle": 30, "cycles": 3}

STEADY = {"kinematics.flap_amplitude": 0.0, "kinematics.pitch_amplitude": 0.0, "kinematics.pitch_mean": 0.05}


def test_steady_lift_slope_against_helmbold() -> None:
    problem = load_problem("bird_scale_rigid", STEADY)
    result = evaluate_uvlm(problem, spanwise_panels=8, chordwise_panels=4)
    b, c = problem.wing.semi_span, problem.wing.chord
    aspect_ratio = 2 * b / c
    helmbold = 2 * math.pi * aspect_ratio / (2 + math.sqrt(aspect_ratio**2 + 4))
    q = 0.5 * problem.value("aero.air_density") * problem.value("aero.airspeed") ** 2
    slope = result.mean_lift / (q * b * c * 0.05)  # per wing: the half-wing's area b c
    assert slope > 0  # positive incidence lifts
    assert slope / helmbold - 1 == pytest.approx(0.0, abs=HELMBOLD_TOLERANCE)
    assert result.mean_thrust < 0  # induced drag, the only force against the flight
    assert result.mean_power == 0.0  # nothing moves
    assert result.last_cycle_change["mean_lift"] < 5e-3


def test_root_gap_does_not_change_the_loads() -> None:
    """The half-wings' roots sit 1e-6 b off the symmetry plane (Ptera cannot flap a seamless
    symmetric grid); a pitching, non-flapping wing can be meshed either way."""
    problem = load_problem("bird_scale_rigid", {"kinematics.flap_amplitude": 0.0})
    gap = evaluate_uvlm(problem, **COARSE)
    seamless = evaluate_uvlm(problem, **COARSE, seamless=True)
    for name, value in gap.metrics().items():
        assert value == pytest.approx(seamless.metrics()[name], rel=1e-3), name
    assert gap.mean_power_check == pytest.approx(seamless.mean_power_check, rel=1e-3)


def test_pure_flapping_thrusts_and_does_not_lift() -> None:
    """Flapping alone at zero pitch: up and down strokes mirror each other (no mean lift) and the
    wing makes thrust (Knoller-Betz), less than the power it takes."""
    problem = load_problem("bird_scale_rigid", {"kinematics.pitch_mean": 0.0, "kinematics.pitch_amplitude": 0.0})
    result = evaluate_uvlm(problem, **COARSE)
    lift_amplitude = np.max(np.abs(result.lift[-COARSE["steps_per_cycle"]:]))
    assert abs(result.mean_lift) < 2e-3 * lift_amplitude
    assert result.mean_thrust > 0
    assert 0 < result.efficiency < 1
    assert result.mean_power_check == pytest.approx(result.mean_power, rel=POWER_CHECK_TOLERANCE)


def test_bird_scale_unsteady_run() -> None:
    result = evaluate_uvlm(load_problem("bird_scale_rigid"), **COARSE)
    assert result.mean_lift > 0 and result.mean_thrust > 0 and result.net_thrust == result.mean_thrust
    assert result.efficiency == pytest.approx(6.0 * result.net_thrust / result.mean_power)
    assert 0 < result.efficiency < 1  # the inviscid wake takes the rest
    assert result.mean_power_check == pytest.approx(result.mean_power, rel=POWER_CHECK_TOLERANCE)
    assert max(result.last_cycle_change.values()) < 0.05
    assert result.settings["num_steps"] == 3 * 30 + 1 and result.time[-1] == pytest.approx(0.75)
    assert result.case["reduced_frequency"] == pytest.approx(math.pi * 4.0 * 0.12 / 6.0)


def test_free_kinematics_equal_to_the_harmonic_motion() -> None:
    """bird_scale_free_max_efficiency at its guesses is bird_scale_rigid's motion as a Fourier
    series: run through Ptera's custom motion functions it gives the sine motion's loads."""
    harmonic = evaluate_uvlm(load_problem("bird_scale_rigid"), **COARSE)
    free = evaluate_uvlm(load_problem("bird_scale_free_max_efficiency"), **COARSE)
    for name, value in harmonic.metrics().items():
        assert free.metrics()[name] == pytest.approx(value, rel=1e-9), name
    assert np.allclose(free.power, harmonic.power, rtol=1e-9, atol=1e-12)


def test_positive_and_absolute_power() -> None:
    """The power models average max(P, 0) and |P| of the same per-step power (unsmoothed)."""
    net = evaluate_uvlm(load_problem("bird_scale_rigid"), **COARSE)
    last = net.power[-COARSE["steps_per_cycle"] - 1:-1]
    for model, expected in (("positive", np.mean(np.maximum(last, 0))), ("absolute", np.mean(np.abs(last)))):
        result = evaluate_uvlm(load_problem("bird_scale_rigid", {"power_model": model}), **COARSE)
        assert result.mean_power == pytest.approx(expected, rel=1e-12)
        assert result.mean_power >= net.mean_power
