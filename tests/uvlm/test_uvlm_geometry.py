"""Sign conventions read back from the panels PteraSoftware moves (docs/uvlm.md §3).

flapocp: flap angle φ positive tip down, pitch θ positive nose up, x forward. Ptera's geometry
axes: x aft, y starboard, z up. The movement is built as evaluate_uvlm builds it and the wing of
each time step is read back from Ptera's mesh (no solve)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapocp.spec import load_problem
from flapocp.uvlm.geometry import build_airplane, build_movement, operating_point, wing_geometry
from flapocp.uvlm.kinematics import ptera_motions, root_kinematics
from flapocp.uvlm.run import _span_axis

pytest.importorskip("pterasoftware")

STEPS = 16  # per period: step 4 is a quarter period (peak of sin), step 12 three quarters


def _airplanes(overrides: dict) -> tuple[list, object, object]:
    """Ptera's airplane at every step of one period, with the problem's kinematics and geometry."""
    problem = load_problem("bird_scale_rigid", overrides)
    geometry, kinematics = wing_geometry(problem), root_kinematics(problem)
    flap, pitch = ptera_motions(kinematics)
    airplane = build_airplane(geometry, flap, pitch, spanwise_panels=4, chordwise_panels=2)
    movement = build_movement(airplane, geometry, flap, pitch, operating_point(1.225, 6.0),
                              delta_time=kinematics.period / STEPS, num_steps=STEPS + 1)
    return movement.airplanes[0], geometry, kinematics


def _corners(wing) -> np.ndarray:
    """Every panel corner of a wing, in Ptera's geometry axes (m)."""
    return np.array([getattr(p, name) for p in np.ravel(wing.panels)
                     for name in ("Frpp_G_Cg", "Flpp_G_Cg", "Blpp_G_Cg", "Brpp_G_Cg")])


def test_flap_positive_is_tip_down_on_both_halves() -> None:
    airplanes, geometry, kinematics = _airplanes({"kinematics.pitch_amplitude": 0.0, "kinematics.pitch_mean": 0.0})
    phi, _ = kinematics.angles(np.array([4, 12]) * kinematics.period / STEPS)
    assert phi[0] == pytest.approx(0.6) and phi[1] == pytest.approx(-0.6)
    for step, sign in ((4, -1.0), (12, 1.0)):  # φ > 0: tip below the root; φ < 0: above
        for wing in airplanes[step].wings:
            corners = _corners(wing)
            tip = corners[np.argmax(np.abs(corners[:, 1]))]
            # the hinge is the root, geometry.root_gap off the symmetry plane
            arm = geometry.semi_span - geometry.root_gap
            assert abs(tip[1]) == pytest.approx(geometry.root_gap + arm * math.cos(0.6), rel=1e-12)
            assert tip[2] == pytest.approx(sign * arm * math.sin(0.6), rel=1e-12)
    starboard, mirror = airplanes[4].wings
    assert np.min(_corners(starboard)[:, 1]) > 0 > np.max(_corners(mirror)[:, 1])


def test_pitch_positive_is_nose_up_about_the_pitch_axis() -> None:
    airplanes, geometry, kinematics = _airplanes({"kinematics.flap_amplitude": 0.0, "kinematics.pitch_mean": 0.0,
                                                  "kinematics.pitch_amplitude": 0.2, "kinematics.phase": 0.0})
    _, theta = kinematics.angles(np.array([4]) * kinematics.period / STEPS)
    assert theta[0] == pytest.approx(0.2)
    corners = _corners(airplanes[4].wings[0])
    leading, trailing = corners[np.argmin(corners[:, 0])], corners[np.argmax(corners[:, 0])]
    assert leading[2] > 0 > trailing[2]  # leading edge up, trailing edge down
    # the pitch axis (a quarter chord aft of the leading edge, as bird_scale_rigid has it) stays put
    x_p = geometry.pitch_axis_offset
    assert leading[2] == pytest.approx(x_p * math.sin(0.2), rel=1e-9)
    assert trailing[2] == pytest.approx(-(geometry.chord - x_p) * math.sin(0.2), rel=1e-9)


def test_span_axis_of_the_power_is_pteras() -> None:
    """_root_power rotates about the span axis Ptera's wing axes have at each step."""
    airplanes, _, kinematics = _airplanes({})
    t = np.arange(STEPS + 1) * kinematics.period / STEPS
    phi, _ = kinematics.angles(t)
    for step in range(STEPS + 1):
        assert np.allclose(airplanes[step].wings[0].WnY_G, _span_axis(phi[step]), atol=1e-12)
