"""flapocp.uvlm without PteraSoftware: the angle mapping to Ptera's motions, the gap arithmetic,
the refusals, the missing-package error, and that the package imports neither CasADi nor Ptera."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from flapocp.spec import ProblemError, load_problem
from flapocp.uvlm import INSTALL_HINT, UvlmResult, UvlmUnavailable, evaluate_uvlm, uvlm_gap
from flapocp.uvlm.kinematics import AngleMotion, ptera_motions, root_kinematics


def _ptera_angle(motion: AngleMotion, t: np.ndarray) -> np.ndarray:
    """What Ptera's oscillation makes of ``motion`` (deg), written out as its _oscillation does."""
    if motion.amplitude_deg == 0:
        return np.full_like(t, motion.base_deg)
    x = 2 * np.pi * t / motion.period + np.radians(motion.phase_deg)
    shape = np.sin(x) if motion.spacing == "sine" else np.array([motion.spacing(float(v)) for v in x])
    return motion.base_deg + motion.amplitude_deg * shape


@pytest.mark.parametrize("phase", [math.pi / 2, 0.0, -2.5, 4.0])
def test_harmonic_motion_is_minus_flap_and_plus_pitch(phase: float) -> None:
    problem = load_problem("bird_scale_rigid", {"kinematics.phase": phase})
    kinematics = root_kinematics(problem)
    flap, pitch = ptera_motions(kinematics)
    t = np.linspace(0, 2 * kinematics.period, 97)
    phi, theta = kinematics.angles(t)
    # flapocp: phi = 0.6 sin(wt), theta = 0.3 + 0.1 sin(wt + psi), straight from the problem file
    omega = 2 * np.pi * 4.0
    assert np.allclose(phi, 0.6 * np.sin(omega * t), atol=1e-12)
    assert np.allclose(theta, 0.3 + 0.1 * np.sin(omega * t + phase), atol=1e-12)
    assert np.allclose(_ptera_angle(flap, t), -np.degrees(phi), atol=1e-9)
    assert np.allclose(_ptera_angle(pitch, t), np.degrees(theta), atol=1e-9)
    assert -180 < flap.phase_deg <= 180 and -180 < pitch.phase_deg <= 180


def test_free_motion_through_custom_shapes() -> None:
    """A non-sinusoidal Fourier motion: Ptera's custom shape reproduces it and meets Ptera's rules."""
    problem = load_problem("bird_scale_free_max_efficiency", {
        "kinematics.flap.sin.2": 0.1, "kinematics.flap.cos.3": -0.05, "kinematics.pitch.sin.2": 0.04})
    kinematics = root_kinematics(problem)
    flap, pitch = ptera_motions(kinematics)
    t = np.linspace(0, kinematics.period, 61)
    phi, theta = kinematics.angles(t)
    assert np.allclose(_ptera_angle(flap, t), -np.degrees(phi), atol=1e-9)
    assert np.allclose(_ptera_angle(pitch, t), np.degrees(theta), atol=1e-9)
    for motion in (flap, pitch):
        grid = np.array([motion.spacing(x) for x in np.linspace(0, 2 * np.pi, 2049)])
        assert abs(grid[0]) < 1e-12 and abs(grid[-1]) < 1e-12
        assert (grid.max() - grid.min()) / 2 == pytest.approx(1.0, abs=1e-6)


def test_rates_are_derivatives_of_the_angles() -> None:
    kinematics = root_kinematics(load_problem("bird_scale_free_max_efficiency", {"kinematics.flap.sin.2": 0.1}))
    t, h = np.linspace(0, 0.25, 11), 1e-6
    (phi_p, th_p), (phi_m, th_m) = kinematics.angles(t + h), kinematics.angles(t - h)
    phi_dot, theta_dot = kinematics.rates(t)
    assert np.allclose((phi_p - phi_m) / (2 * h), phi_dot, rtol=1e-6, atol=1e-6)
    assert np.allclose((th_p - th_m) / (2 * h), theta_dot, rtol=1e-6, atol=1e-6)


def test_unavailable_without_pterasoftware(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pterasoftware", None)  # makes `import pterasoftware` fail
    with pytest.raises(UvlmUnavailable) as caught:
        evaluate_uvlm(load_problem("bird_scale_rigid"))
    assert INSTALL_HINT == "the UVLM needs PteraSoftware: pip install '.[uvlm]'"
    assert str(caught.value) == f"{INSTALL_HINT} (allowed: the strips alone (no --aero uvlm, no --verify-uvlm), or " \
                                "PteraSoftware installed)"
    assert "\n" not in str(caught.value)
    assert isinstance(caught.value, ProblemError)


@pytest.mark.parametrize(("overrides", "key"), [
    ({"kinematics.type": "heave", "kinematics.heave_amplitude": 0.05}, "kinematics.type"),
    ({"aero.air_density": 0.0}, "aero.air_density"),
])
def test_refused_problems(overrides: dict, key: str) -> None:
    pytest.importorskip("pterasoftware")
    with pytest.raises(ProblemError, match=key.replace(".", r"\.")):
        evaluate_uvlm(load_problem("bird_scale_rigid", overrides))


def test_gap_arithmetic() -> None:
    metrics = {"mean_lift": 2.0, "mean_thrust": 0.5, "net_thrust": 0.5, "mean_power": 4.0, "efficiency": 0.75}
    uvlm = UvlmResult(1.6, 0.5, 0.5, 5.0, 0.6, "net", 5.0, 5.0, {}, {}, {}, 0.0,
                      np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1))
    gap = uvlm_gap(metrics, uvlm)
    assert gap["mean_lift"] == pytest.approx(0.25)
    assert gap["mean_thrust"] == pytest.approx(0.0)
    assert gap["mean_power"] == pytest.approx(-0.2)
    assert gap["efficiency"] == pytest.approx(0.25)
    assert math.isnan(uvlm_gap({}, uvlm)["mean_lift"])


def test_package_imports_neither_casadi_nor_pterasoftware() -> None:
    code = "import sys, flapocp.uvlm; print('casadi' in sys.modules, 'pterasoftware' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]
