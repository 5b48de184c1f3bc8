"""Collocated free kinematics (``representation: collocated``): the root angles are states driven by
accelerations held on each collocation interval.

References, not earlier outputs: the Fourier representation of the same limits (the collocated
motion approximates any truncated series to O(h^2) and has more freedom, so it should not be
worse by more than that), the Fourier evaluation of a sinusoid the collocated grid approximates to
O(h^2), CVODES re-simulation, closed-form extremes of the piecewise-quadratic angles.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp
from flapocp.cli.main import main as cli_main
from flapocp.model.piecewise import collocated_metrics, limit_excess, resampled, sample, sampled_trajectory
from flapocp.ocp.optimal_control import OCP
from flapocp.ocp.prescribed import with_trajectory
from flapocp.results import read_solution
from flapocp.spec import TRAJECTORY_KEYS, NodeTrajectory

COLLOCATED = "bird_scale_free_collocated_max_efficiency"
#: Fourier (5 harmonics) may not beat the collocated optimum by more than IPOPT's tolerance.
NOT_WORSE = 1e-6
#: Measured: collocated 0.821962 vs Fourier-5 0.821210 at the same limits (+9e-4 relative).
SAME_OBJECTIVE_RTOL = 2e-3
#: Re-simulation and evaluate-path checks of a verified collocated optimum.
VERIFIED = 1e-9
QUADRATURE = 1e-5
#: Replaying solution.json's trajectory through evaluate reproduces the metrics to this.
REPLAY_RTOL = 1e-6
#: A guess shifted by up to a tenth of a cycle reaches the same optimum (measured 3e-15).
SHIFT_RTOL = 1e-8
NO_REFINE = {"discretization.refinement_check": False}
LIMITS = {"kinematics.limits.flap_rate": 40.0, "kinematics.limits.pitch_rate": 40.0,
          "kinematics.limits.flap_acceleration": 3000.0, "kinematics.limits.pitch_acceleration": 3000.0}
COLLOCATED_KEYS = {"kinematics.representation": "collocated", "kinematics.flap": None, "kinematics.pitch": None}


@pytest.fixture(scope="module")
def collocated() -> flapocp.Solution:
    return flapocp.solve(flapocp.load(COLLOCATED, NO_REFINE), workers=1)


def test_collocated_optimum_is_verified(collocated: flapocp.Solution) -> None:
    v = collocated.verification
    assert collocated.success
    assert v["periodicity_defect"] < VERIFIED and v["evaluate_mismatch"] < VERIFIED
    assert v["quadrature_defect"] < QUADRATURE
    assert v["gain_over_harmonic"] >= -NOT_WORSE
    # the harmonic optimum it started from is a one-harmonic Fourier solution under the same limits
    assert collocated.harmonic_reference.success
    assert collocated.harmonic_reference.kinematics["harmonics"] == 1
    assert 0.0 < collocated.metrics["harmonic_content"] < 1.0
    # the rigid wing has no multipliers: the six root-motion states are not the wing's
    assert collocated.stability["multipliers"] == []


def test_limits_hold_between_the_points(collocated: flapocp.Solution) -> None:
    """Rates are linear and accelerations constant on an interval: their limits, enforced at the
    collocation points, hold everywhere; an angle may overshoot between points by at most
    ``|a| (dt / 2)^2 / 2`` (the quadratic's vertex half a step from a point)."""
    block = collocated.kinematics
    trajectory, frequency = NodeTrajectory(**block["trajectory"]), block["frequency"]
    limits = {"flap_rate": (-40.0, 40.0), "pitch_rate": (-40.0, 40.0),
              "flap_acceleration": (-3000.0, 3000.0), "pitch_acceleration": (-3000.0, 3000.0)}
    assert limit_excess(trajectory, frequency, limits) <= 1e-6
    step = 1.0 / (trajectory.nodes * frequency)
    overshoot = 3000.0 * (step / 2) ** 2 / 2
    angles = {"flap_angle": (-0.8, 0.8), "pitch_angle": (-0.6, 0.9)}
    assert limit_excess(trajectory, frequency, angles) <= overshoot
    assert collocated.verification["limit_excess_between_points"] <= overshoot


def test_not_worse_than_fourier_at_the_same_limits(collocated: flapocp.Solution) -> None:
    fourier = flapocp.solve(flapocp.load("bird_scale_free_max_efficiency", {**NO_REFINE, **LIMITS}), workers=1)
    assert fourier.success
    value, reference = collocated.objective["value"], fourier.objective["value"]
    assert value >= reference - NOT_WORSE
    assert abs(value - reference) <= SAME_OBJECTIVE_RTOL * abs(reference)


def test_evaluate_replays_the_solution(collocated: flapocp.Solution, tmp_path) -> None:
    """solution.json's kinematics block, pasted back as the problem's kinematics, is the optimum."""
    collocated_problem = flapocp.load(COLLOCATED, NO_REFINE)
    document = collocated.to_json()
    block = document["kinematics"]
    assert set(block["trajectory"]) == {*TRAJECTORY_KEYS, "frequency"} and block["representation"] == "collocated"
    assert block["trajectory"]["frequency"] == block["frequency"]
    replay = flapocp.load(collocated_problem.source, {**NO_REFINE, "kinematics": block})
    evaluated = flapocp.evaluate(replay)
    for name, value in collocated.metrics.items():
        assert evaluated.metrics[name] == pytest.approx(value, rel=REPLAY_RTOL, abs=1e-9), name


def test_phase_anchor_a_shifted_guess_reaches_the_same_optimum() -> None:
    problem = flapocp.load(COLLOCATED, {**NO_REFINE, "kinematics.guess_from_harmonic": False})
    ocp = OCP(problem)
    values = []
    for shift in (0.0, 0.05, 0.1):
        guess = sampled_trajectory(40, 4.0, lambda t, s=shift: 0.4 * np.sin(2 * np.pi * (t + s)),
                                   lambda t, s=shift: 0.15 + 0.375 * np.cos(2 * np.pi * (t + s)))
        solution = ocp.solve_problem(with_trajectory(problem, guess))
        assert solution.success
        # the anchor: phi(0) = 0 and dphi/dt(0) >= 0 whatever the guess
        assert solution.kinematics["trajectory"]["flap_angle"][0] == pytest.approx(0.0, abs=1e-9)
        assert solution.kinematics["trajectory"]["flap_rate"][0] >= -1e-9
        values.append(solution.objective["value"])
    assert ocp.builds == 1
    assert max(values) - min(values) <= SHIFT_RTOL * abs(values[0])


@pytest.mark.slow
def test_a_sampled_sinusoid_converges_to_the_fourier_one() -> None:
    """The flexible wing flying a sine: collocated at N = 40 and 80 against the Fourier series of
    that sine; the piecewise-quadratic motion is second order, so the gap falls ~4x per halving
    (measured: efficiency 1.4e-3 -> 3.5e-4, spectral radius 3.2e-3 -> 8.1e-4, relative; 8.7e-5 and
    2.0e-4 at N = 160)."""
    fixed = {**NO_REFINE, "kinematics.frequency": 4.0, "structure.youngs_modulus": 3e8}
    fourier = flapocp.evaluate(flapocp.load("bird_scale_flexible_free_max_efficiency", {
        **fixed, "kinematics.harmonics": 1, "kinematics.flap.sin": [0.5], "kinematics.flap.cos": [0.0],
        "kinematics.pitch.mean": 0.2, "kinematics.pitch.sin": [0.0], "kinematics.pitch.cos": [0.3]}))
    gaps = []
    for intervals in (40, 80):
        problem = flapocp.load("bird_scale_flexible_free_max_efficiency",
                               {**fixed, **COLLOCATED_KEYS, "discretization.intervals": intervals})
        sine = sampled_trajectory(intervals, 4.0, lambda t: 0.5 * np.sin(2 * np.pi * t),
                                  lambda t: 0.2 + 0.3 * np.cos(2 * np.pi * t))
        solution = flapocp.evaluate(with_trajectory(problem, sine))
        stability = solution.stability
        # the wing's own 12 multipliers, confirmed by CVODES integrating interval by interval
        assert len(stability["multipliers"]) == len(fourier.stability["multipliers"]) == 12
        assert stability["spectral_radius_check"] == pytest.approx(stability["spectral_radius"], rel=1e-4)
        gaps.append([abs(solution.metrics["efficiency"] / fourier.metrics["efficiency"] - 1),
                     abs(stability["spectral_radius"] / fourier.stability["spectral_radius"] - 1)])
    coarse, fine = gaps
    assert coarse[0] < 5e-3 and coarse[1] < 5e-3
    assert fine[0] < coarse[0] / 3 and fine[1] < coarse[1] / 3


def test_piecewise_numbers_against_closed_forms() -> None:
    """A sampled sine: peak, range and harmonic content of the exact piecewise-quadratic motion;
    an exact vertex between nodes; resampling to 2N keeps the motion."""
    trajectory = sampled_trajectory(40, 5.0, lambda t: 0.6 * np.sin(2 * np.pi * t),
                                    lambda t: 0.1 + 0.4 * np.cos(2 * np.pi * t))
    metrics = collocated_metrics(trajectory, 5.0)
    # interval-mean accelerations fly the sine's amplitude short by (pi / N)^2 / 3 of it
    assert metrics["peak_flap_angle"] == pytest.approx(0.6 * (1 - (np.pi / 40) ** 2 / 3), rel=1e-5)
    assert metrics["pitch_range"] == pytest.approx(0.8, rel=5e-3)
    assert metrics["harmonic_content"] < 1e-4
    assert sum(trajectory.flap_acceleration) == pytest.approx(0.0, abs=1e-9)
    # one interval's vertex: phi = 0.1 + 2 s - 100 s^2 / 2 peaks at s = 0.02 s with 0.12
    two = NodeTrajectory(flap_angle=(0.1, 0.1), flap_rate=(2.0, -2.0), flap_acceleration=(-100.0, 100.0),
                         pitch_angle=(0.0, 0.0), pitch_rate=(0.0, 0.0), pitch_acceleration=(0.0, 0.0))
    assert limit_excess(two, 12.5, {"flap_angle": (-1.0, 0.11)}) == pytest.approx(0.01, abs=1e-12)
    fine = resampled(trajectory, 5.0, 80)
    tau = np.linspace(0, 1, 997, endpoint=False)
    for key, values in sample(trajectory, 5.0, tau).items():
        np.testing.assert_allclose(sample(fine, 5.0, tau)[key], values, atol=1e-9, err_msg=key)


def test_cli_solve_writes_the_trajectory(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    code = cli_main(["solve", COLLOCATED, "--set", "discretization.refinement_check=false", "--out", str(out)])
    assert code == 0
    document = read_solution(out / "solution.json")
    assert len(document["kinematics"]["trajectory"]["pitch_acceleration"]) == 40
    assert document["harmonic_reference"]["objective"]["value"] < document["objective"]["value"]
    assert (out / "cycle.png").stat().st_size > 0
    header = (out / "trajectories.csv").read_text().splitlines()[0]
    assert "kinematic" not in header  # the root-motion states are the flap/pitch columns
    capsys.readouterr()
    assert cli_main(["solve", "bird_scale_max_efficiency", "--compare", "harmonic"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--compare" in err and "kinematics.type: free" in err


def test_the_uvlm_flies_the_collocated_motion_as_a_series(collocated: flapocp.Solution) -> None:
    """The UVLM's root motion of a collocated optimum (48 harmonics of the exact motion) follows
    the piecewise-quadratic angles to 2e-4 rad (measured 1.1e-4 / 1.7e-4); without a trajectory
    the UVLM refuses the problem in one line."""
    from flapocp.uvlm.kinematics import root_kinematics

    block = collocated.kinematics
    frequency, trajectory = block["frequency"], NodeTrajectory(**block["trajectory"])
    problem = with_trajectory(flapocp.load(COLLOCATED, {"kinematics.frequency": frequency}), trajectory)
    kinematics = root_kinematics(problem)
    t = np.linspace(0.0, 1.0 / frequency, 401)
    flap, pitch = kinematics.angles(t)
    exact = sample(trajectory, frequency, frequency * t)
    assert np.max(np.abs(flap - exact["flap_angle"])) < 2e-4
    assert np.max(np.abs(pitch - exact["pitch_angle"])) < 2e-4
    with pytest.raises(flapocp.ProblemError, match="kinematics.trajectory: the UVLM flies a given collocated motion"):
        root_kinematics(flapocp.load(COLLOCATED))


def test_a_trajectory_keeps_its_shape_at_another_frequency() -> None:
    """A trajectory's rates and accelerations are written at its own frequency: flown at another
    one (a multi-start guess, --set kinematics.frequency) its shape in tau stays, so the angles do."""
    problem = flapocp.load(COLLOCATED, NO_REFINE)
    sine = sampled_trajectory(40, 5.0, lambda t: 0.5 * np.sin(2 * np.pi * t), lambda t: 0.2 + 0.3 * np.cos(2 * np.pi * t))
    peaks = []
    for frequency in (5.0, 2.5):
        flown = flapocp.evaluate(with_trajectory(problem.with_values({"kinematics.frequency": frequency}), sine))
        peaks.append(flown.metrics["peak_flap_angle"])
        assert flown.verification["limit_excess_between_points"] < 0
    assert peaks[1] == pytest.approx(peaks[0], rel=1e-9)


@pytest.mark.parametrize("overrides, key", [
    ({"discretization.degree": 1}, "discretization.degree"),
    ({"discretization.scheme": "legendre"}, "discretization.scheme"),
])
def test_collocated_needs_radau_of_degree_two(overrides: dict, key: str) -> None:
    with pytest.raises(flapocp.ProblemError, match=f"{key}: kinematics.representation: collocated needs Radau"):
        flapocp.load(COLLOCATED, overrides)


def test_an_angle_a_hair_past_pi_over_2_is_snapped() -> None:
    nodes = 40
    angles = [np.pi / 2 * (1 + 1e-9)] + [0.0] * (nodes - 1)
    trajectory = {"flap_angle": [0.0] * nodes, "flap_rate": [0.0] * nodes, "flap_acceleration": [0.0] * nodes,
                  "pitch_angle": angles, "pitch_rate": [0.0] * nodes, "pitch_acceleration": [0.0] * nodes}
    problem = flapocp.load(COLLOCATED, {"kinematics.trajectory": trajectory})
    assert problem.kinematics.trajectory.pitch_angle[0] == np.pi / 2


def test_a_front_carries_the_trajectory_between_points() -> None:
    """Pareto points start from their neighbour's (or the nearer anchor's) trajectory, not only its
    frequency: before, the net-thrust end of a 4-point front ended infeasible twice."""
    from flapocp.spec import Objective
    from flapocp.studies.pareto import front

    rows = front(flapocp.load(COLLOCATED, NO_REFINE), Objective("efficiency", "maximize"),
                 Objective("net_thrust", "maximize"), 4)
    assert [row["status"] for row in rows] == ["optimal"] * 4
