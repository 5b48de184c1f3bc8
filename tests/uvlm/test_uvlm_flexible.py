"""The flexible wing's replay (docs/uvlm.md §9) without a UVLM solve: the orbit's fit and structural
power against flapocp's own trajectories, and Ptera's meshed cross sections against the orbit's
w(y, t) and θ(y, t) at every step of a period (both halves)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapocp.api import evaluate
from flapocp.spec import ProblemError, load_problem
from flapocp.uvlm import evaluate_uvlm
from flapocp.uvlm.chain import ChainReplay, cosine_stations
from flapocp.uvlm.elastic import elastic_orbit, structural_power
from flapocp.uvlm.flexible import REPLAY_TOLERANCE, flexible_replay
from flapocp.uvlm.geometry import build_airplane, build_movement, operating_point, wing_geometry
from flapocp.uvlm.kinematics import ptera_motions, root_kinematics

#: The Fourier fit reproduces the orbit's grid values (relative to each amplitude's range); measured
#: 4e-11 without air (a smooth orbit), 1.4e-3 with the quasi-steady strips' stall kinks.
FIT_TOLERANCE = 2e-3
#: Ptera's mesh nodes against the orbit's section positions (m): both are exact, so rounding only.
NODE_TOLERANCE = 1e-12
#: P_struct = ṙᵀ(M r̈ + C ṙ + K r) against flapocp's root power without air (relative to its range);
#: measured 1.6e-11.
STRUCTURAL_POWER_TOLERANCE = 1e-8
STEPS = 16
PANELS = 6


@pytest.fixture(scope="module")
def flexible() -> tuple:
    problem = load_problem("bird_scale_flexible", {"structure.youngs_modulus": 2.0e8})
    return problem, evaluate(problem)


def test_fit_follows_the_orbit(flexible: tuple) -> None:
    problem, solution = flexible
    kinematics = root_kinematics(problem)
    orbit = elastic_orbit(problem, solution.trajectories, kinematics.frequency)
    tau = np.asarray(solution.trajectories["tau"])
    assert orbit.fit_residual < FIT_TOLERANCE
    w, _ = orbit.deflection_twist(np.array([problem.wing.semi_span]), tau)
    tip = np.asarray(solution.trajectories["tip_deflection"])
    assert np.max(np.abs(w[0] - tip)) < FIT_TOLERANCE * np.ptp(tip)
    rate = orbit.modal(tau, 1)[0]
    flapocp_rate = np.asarray(solution.trajectories["bending_1_rate"])
    assert np.max(np.abs(rate - flapocp_rate)) < FIT_TOLERANCE * np.ptp(flapocp_rate)
    # the trajectories' root angles are the ones the replay flies
    phi, theta = kinematics.angles(tau / kinematics.frequency)
    assert np.allclose(phi, solution.trajectories["flap_angle"], atol=1e-12)
    assert np.allclose(theta, solution.trajectories["pitch_angle_root"], atol=1e-12)


def test_structural_power_is_flapocps_root_power_without_air() -> None:
    problem = load_problem("bird_scale_flexible", {"aero.air_density": 0.0})
    solution = evaluate(problem)
    kinematics = root_kinematics(problem)
    orbit = elastic_orbit(problem, solution.trajectories, kinematics.frequency)
    tau = np.asarray(solution.trajectories["tau"])
    power, dissipation = structural_power(problem, kinematics, orbit, tau)
    reference = np.asarray(solution.trajectories["power"])
    assert np.max(np.abs(power - reference)) < STRUCTURAL_POWER_TOLERANCE * np.ptp(reference)
    fine = np.arange(512) / 512
    assert np.mean(structural_power(problem, kinematics, orbit, fine)[1]) == pytest.approx(
        solution.metrics["mean_power"], rel=1e-6)
    assert np.all(dissipation >= 0)


def _replay(problem, solution, panels: int = PANELS) -> tuple:
    geometry, kinematics = wing_geometry(problem), root_kinematics(problem)
    orbit = elastic_orbit(problem, solution.trajectories, kinematics.frequency)
    chain = ChainReplay(kinematics, orbit, cosine_stations(geometry.semi_span - geometry.root_gap, panels),
                        geometry.pitch_axis_offset, geometry.chord)
    return geometry, kinematics, chain


def _nearest_gap(points: np.ndarray, corners: np.ndarray) -> float:
    """Largest distance from each of ``points`` to the nearest of ``corners``."""
    return float(np.max(np.min(np.linalg.norm(points[:, None, :] - corners[None, :, :], axis=2), axis=1)))


def test_ptera_sections_are_the_orbits_sections(flexible: tuple) -> None:
    problem, solution = flexible
    geometry, kinematics, chain = _replay(problem, solution)
    motions = chain.motions()
    flap, pitch = ptera_motions(kinematics)
    airplane = build_airplane(geometry, flap, pitch, spanwise_panels=PANELS, chordwise_panels=2, chain=motions)
    movement = build_movement(airplane, geometry, flap, pitch, operating_point(1.225, 6.0),
                              delta_time=kinematics.period / STEPS, num_steps=STEPS + 1, chain=motions,
                              period=kinematics.period)
    tau = np.arange(STEPS + 1) / STEPS
    hinge = np.array([geometry.pitch_axis_offset, geometry.root_gap, 0.0])
    lead, trail = chain.geometry_points(tau, hinge)
    mirror = np.array([1.0, -1.0, 1.0])
    for step, plane in enumerate(movement.airplanes[0]):
        starboard, port = plane.wings
        panels = starboard.panels
        le = np.array([panels[0, j].Flpp_G_Cg for j in range(PANELS)] + [panels[0, -1].Frpp_G_Cg])
        te = np.array([panels[-1, j].Blpp_G_Cg for j in range(PANELS)] + [panels[-1, -1].Brpp_G_Cg])
        assert np.max(np.abs(le - lead[:, step])) < NODE_TOLERANCE
        assert np.max(np.abs(te - trail[:, step])) < NODE_TOLERANCE
        corners = np.array([getattr(p, n) for p in np.ravel(port.panels)
                            for n in ("Frpp_G_Cg", "Flpp_G_Cg", "Blpp_G_Cg", "Brpp_G_Cg")])
        assert _nearest_gap(np.vstack([lead[:, step], trail[:, step]]) * mirror, corners) < NODE_TOLERANCE


def test_sections_follow_w_and_theta(flexible: tuple) -> None:
    """The orbit's points themselves: the tip's pitch-axis point is (0, b, −w) in the flapped frame
    turned by −φ, and its chord is pitched by θ_root + ϑ(b), both from flapocp's trajectories."""
    problem, solution = flexible
    geometry, kinematics, chain = _replay(problem, solution)
    tau = np.asarray(solution.trajectories["tau"])
    lead, trail = chain.geometry_points(tau, np.array([geometry.pitch_axis_offset, geometry.root_gap, 0.0]))
    x_p, c = geometry.pitch_axis_offset, geometry.chord
    axis = lead[-1] + x_p / c * (trail[-1] - lead[-1])
    phi = np.asarray(solution.trajectories["flap_angle"])
    w = np.asarray(solution.trajectories["tip_deflection"])
    # (0, s, -w) turned about x by a_x = -φ, about the hinge
    span = geometry.semi_span - geometry.root_gap
    expected_y = geometry.root_gap + span * np.cos(phi) - w * np.sin(phi)
    expected_z = -span * np.sin(phi) - w * np.cos(phi)
    tolerance = FIT_TOLERANCE * np.ptp(w)
    assert np.max(np.abs(axis[:, 1] - expected_y)) < tolerance
    assert np.max(np.abs(axis[:, 2] - expected_z)) < tolerance
    chord = trail[-1] - lead[-1]
    # the flapped wing's normal is ẑ_F = (0, sin φ, cos φ); a chord pitched nose up by θ points
    # down it by c sin θ
    sin_theta = -(chord[:, 1] * np.sin(phi) + chord[:, 2] * np.cos(phi)) / c
    theta_tip = np.asarray(solution.trajectories["pitch_angle_root"]) + np.asarray(solution.trajectories["tip_twist"])
    assert np.max(np.abs(np.arcsin(sin_theta) - theta_tip)) < FIT_TOLERANCE * np.ptp(theta_tip)


def test_chain_meets_the_replay_tolerance(flexible: tuple) -> None:
    problem, solution = flexible
    geometry, kinematics = wing_geometry(problem), root_kinematics(problem)
    coarse = _replay(problem, solution, panels=2)[2].span_error()
    assert max(coarse.values()) > REPLAY_TOLERANCE  # two panels cannot follow the bent wing
    replay = flexible_replay(problem, geometry, kinematics, solution, 2)
    assert replay.panels > 2
    assert max(replay.span_error.values()) <= REPLAY_TOLERANCE
    finer = _replay(problem, solution, panels=2 * replay.panels)[2].span_error()
    assert max(finer.values()) < max(replay.span_error.values())  # the error falls with the chain


def test_seamless_flexible_wing_is_refused() -> None:
    pytest.importorskip("pterasoftware")
    with pytest.raises(ProblemError, match="seamless"):
        evaluate_uvlm(load_problem("bird_scale_flexible"), seamless=True)


def test_flexible_wing_needs_its_orbit() -> None:
    """flapocp.uvlm does not evaluate the problem itself (it lies below flapocp.api)."""
    pytest.importorskip("pterasoftware")
    with pytest.raises(ProblemError, match="orbit"):
        evaluate_uvlm(load_problem("bird_scale_flexible"))


def test_cosine_stations_are_pteras() -> None:
    ps = pytest.importorskip("pterasoftware")
    assert np.allclose(cosine_stations(0.5, 12), 0.5 * ps._functions.cosspace(0.0, 1.0, 13), atol=1e-15)
    assert cosine_stations(0.5, 12)[-1] == pytest.approx(0.5, abs=1e-15) and math.isclose(cosine_stations(1.0, 3)[0], 0)


#: panel_power against −ω · M_P on a rigid motion (relative to the power's range): both exact for
#: the motion's harmonics below half the steps per period, so rounding and aliasing only.
PANEL_POWER_TOLERANCE = 1e-9


def test_panel_power_is_the_root_power_of_a_rigid_wing() -> None:
    """Synthetic loads (no solve) on Ptera's moving rigid wing: the panel sum with the corners'
    spectral velocities and fitted rotation rates equals the root-moment power of run.py."""
    ps = pytest.importorskip("pterasoftware")
    from flapocp.uvlm.power import panel_power
    from flapocp.uvlm.run import _root_power

    problem = load_problem("bird_scale_rigid", {"kinematics.phase": 1.0})
    geometry, kinematics = wing_geometry(problem), root_kinematics(problem)
    flap, pitch = ptera_motions(kinematics)
    steps = 24
    airplane = build_airplane(geometry, flap, pitch, spanwise_panels=4, chordwise_panels=2)
    movement = build_movement(airplane, geometry, flap, pitch, operating_point(1.225, 6.0),
                              delta_time=kinematics.period / steps, num_steps=steps)
    solved = ps.problems.UnsteadyProblem(movement=movement, only_final_results=False).steady_problems
    rng = np.random.default_rng(0)
    t = np.arange(steps) * kinematics.period / steps
    phi, _ = kinematics.angles(t)
    phi_rate, theta_rate = kinematics.rates(t)
    expected = np.zeros(steps)
    for k, step in enumerate(solved):
        wing = step.airplanes[0].wings[0]
        force_sum, moment_sum = np.zeros(3), np.zeros(3)
        for panel in np.ravel(wing.panels):
            panel.forces_GP1 = rng.normal(size=3)
            # a force at a corner plus a couple: the moment about the CG that Ptera would report
            panel.moments_GP1_CgP1 = np.cross(panel.Flpp_GP1_CgP1, panel.forces_GP1) + rng.normal(size=3) * 0.01
            force_sum += panel.forces_GP1
            moment_sum += panel.moments_GP1_CgP1
        expected[k] = _root_power(force_sum, moment_sum, phi[k], phi_rate[k], theta_rate[k], geometry)
    power = panel_power(list(solved), kinematics.period / steps)
    assert np.max(np.abs(power - expected)) < PANEL_POWER_TOLERANCE * np.ptp(expected)


#: The slow run's own consistency: ⟨P⟩ from the panel sum with the structure's power, and from the
#: collocation points' central differences with the dissipation (measured 0.6 % apart at 8x4
#: panels and 50 steps on bird_scale_flexible at E = 0.2 GPa; 2 % at this coarse mesh and 30 steps).
FLEXIBLE_POWER_CHECK_TOLERANCE = 0.03


@pytest.mark.slow
def test_flexible_uvlm_run(flexible: tuple) -> None:
    """One coarse UVLM run of the bent and twisting wing (2 s here, on one core)."""
    pytest.importorskip("pterasoftware")
    problem, solution = flexible
    result = evaluate_uvlm(problem, orbit=solution, spanwise_panels=6, chordwise_panels=3, steps_per_cycle=30,
                           cycles=2)
    replay = result.replay
    assert result.replay_tip_error == replay["tip_error"] < 1e-9
    assert max(replay["span_plunge_error"], replay["span_pitch_error"]) <= REPLAY_TOLERANCE
    assert result.settings["cross_sections"] == replay["cross_sections"] >= 7
    # ⟨dE/dt⟩ of the structure vanishes over the period up to the rectangle rule's (tiny) error
    assert result.mean_power_net == pytest.approx(replay["mean_power_air"] + replay["structural_dissipation"],
                                                  rel=1e-6)
    assert replay["structural_dissipation"] > 0
    assert result.mean_power == pytest.approx(result.mean_power_check, rel=FLEXIBLE_POWER_CHECK_TOLERANCE)
    assert result.mean_lift > 0 and result.mean_thrust > 0 and 0 < result.efficiency < 1


#: A flexible wing far stiffer than its loads (E = 1 TPa: tip deflection 4e-5 m) flown on the chain
#: against the rigid wing's two-section mesh: measured 1.7e-6 on the lift and 1.3e-4 on thrust and
#: power at 8x4 panels and 50 steps (the power from the panel sum against the root moment).
STIFF_LIMIT_TOLERANCE = 1e-3


@pytest.mark.slow
def test_stiff_flexible_wing_flies_as_the_rigid_one() -> None:
    """The whole flexible path (fit, chain, custom shapes, panel power) in the limit where it must
    give the rigid replay's numbers: same root motion, cosine stations on both, no deformation."""
    pytest.importorskip("pterasoftware")
    from flapocp.uvlm import INVISCID_STRIP_OVERRIDES
    from flapocp.uvlm.compare import INVISCID_FLEXIBLE_OVERRIDES

    settings = dict(spanwise_panels=4, chordwise_panels=2, steps_per_cycle=30, cycles=2)
    rigid = evaluate_uvlm(load_problem("bird_scale_rigid", INVISCID_STRIP_OVERRIDES), **settings)
    stiff = load_problem("bird_scale_flexible", {**INVISCID_FLEXIBLE_OVERRIDES, "structure.youngs_modulus": 1e12})
    flexible = evaluate_uvlm(stiff, orbit=evaluate(stiff), **settings)
    assert flexible.settings["cross_sections"] == 5  # no refinement: nothing to follow
    for name, value in rigid.metrics().items():
        assert flexible.metrics()[name] == pytest.approx(value, rel=STIFF_LIMIT_TOLERANCE), name
