"""Free kinematics (issue #10): the optimiser chooses Fourier flap and pitch trajectories."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import flapocp
from flapocp.model.fourier import series
from flapocp.ocp.orbit import OrbitEvaluator

RIGID = "bird_scale_free_max_efficiency"
FLEXIBLE = "bird_scale_flexible_free_max_efficiency"
NO_REFINE = {"discretization.refinement_check": False}
#: One harmonic and the harmonic template describe the same motions: optima agree to this.
SAME_PATH_TOLERANCE = 1e-6
#: The free optimum may fall short of the one-harmonic one it started from by at most this.
NOT_WORSE_TOLERANCE = 1e-7
#: A feasible perturbation of a coefficient may improve the objective by at most this (relative).
OPTIMALITY_TOLERANCE = 1e-7
#: Relative perturbation of each free variable (fraction of its scale).
PERTURBATION = 1e-3
#: Between collocation points a limit may be exceeded by the interpolation error: for five
#: harmonics at N = 40, Radau 3 the curvature of phi bounds it by ~(2 pi 5)^2 A h^2 / 8 ~ 1e-3 rad.
LIMIT_INTERPOLATION = 2e-3
#: CVODES closes the flexible free optimum's orbit to this (N = 40, Radau 3; measured 7.9e-6: the
#: fifth harmonic at ~3 Hz is resolved by 40 intervals less well than the flagship's sinusoid, 1.5e-6).
PERIODICITY_TOLERANCE = 2e-5
#: Replaying the optimum's kinematics block through evaluate gives its metrics to this.
REPLAY_TOLERANCE = 1e-6


@pytest.fixture(scope="module")
def rigid_free(named_optimum) -> flapocp.Solution:
    # flapocp.solve(flapocp.load(RIGID, NO_REFINE), workers=1), shared (tests/conftest.py)
    return named_optimum(RIGID)


def test_one_harmonic_reproduces_the_harmonic_template() -> None:
    # the harmonic template with a pitch amplitude box wide enough to stay inactive, against
    # harmonics: 1 with the same boxes (sin_1 = A cos psi, cos_1 = A sin psi) and inactive limits
    template = flapocp.load("bird_scale_max_efficiency", {**NO_REFINE, "kinematics.pitch_amplitude.max": 1.2})
    harmonic = flapocp.OCP(template).solve()
    one = flapocp.load(RIGID, {
        **NO_REFINE, "kinematics.harmonics": 1, "kinematics.flap.sin.1.min": 0.1,
        "kinematics.pitch.sin.1": {"min": -1.2, "max": 1.2, "guess": 0.0},
        "kinematics.pitch.cos.1": {"min": -1.2, "max": 1.2, "guess": 0.1},
        "kinematics.limits.pitch_angle": [-1.5, 1.5],
    })
    free = flapocp.OCP(one).solve()
    assert harmonic.success and free.success
    amplitude = math.hypot(free.variables["kinematics.pitch.sin.1"], free.variables["kinematics.pitch.cos.1"])
    assert amplitude < 1.2 - 1e-3  # the disk of the template lies inside the box: both interior
    assert free.objective["value"] == pytest.approx(harmonic.objective["value"], rel=SAME_PATH_TOLERANCE)
    assert free.variables["kinematics.flap.sin.1"] == pytest.approx(harmonic.variables["kinematics.flap_amplitude"], rel=1e-4)
    assert amplitude == pytest.approx(harmonic.variables["kinematics.pitch_amplitude"], rel=1e-4)
    assert free.metrics["harmonic_content"] == 0.0


def test_the_free_optimum_is_not_worse_than_the_harmonic_ones(rigid_free: flapocp.Solution, named_ocp_optimum) -> None:
    assert rigid_free.success, rigid_free.status
    reference = rigid_free.harmonic_reference
    assert reference is not None and reference.success
    assert rigid_free.objective["value"] >= reference.objective["value"] - NOT_WORSE_TOLERANCE
    assert rigid_free.verification["gain_over_harmonic"] >= -NOT_WORSE_TOLERANCE
    template = named_ocp_optimum("bird_scale_max_efficiency")  # OCP(load(name, NO_REFINE)).solve(), shared
    assert rigid_free.objective["value"] >= template.objective["value"] - NOT_WORSE_TOLERANCE
    assert 0.0 < rigid_free.metrics["harmonic_content"] < 1.0
    assert rigid_free.metrics["peak_flap_angle"] <= 0.8 + LIMIT_INTERPOLATION


def test_limits_hold_between_collocation_points(rigid_free: flapocp.Solution) -> None:
    assert rigid_free.verification["limit_excess_between_points"] <= LIMIT_INTERPOLATION
    flap = np.array(rigid_free.trajectories["flap_angle"])
    pitch = np.array(rigid_free.trajectories["pitch_angle_root"])
    assert np.max(np.abs(flap)) <= 0.8 + 1e-7 and -0.6 - 1e-7 <= pitch.min() and pitch.max() <= 0.9 + 1e-7


def test_no_feasible_perturbation_improves_the_optimum(rigid_free: flapocp.Solution) -> None:
    problem = flapocp.load(RIGID, NO_REFINE)
    evaluator = OrbitEvaluator(problem)
    free = problem.free_variables()
    best = rigid_free.objective["value"]
    tau = np.arange(4096) / 4096
    for path, box in free.items():
        scale = max(abs(box.min), abs(box.max))
        for sign in (-1.0, 1.0):
            values = dict(rigid_free.variables)
            values[path] = min(max(values[path] + sign * PERTURBATION * scale, box.min), box.max)
            metrics, _ = evaluator(values)
            flap = series(0.0, *[np.array([values.get(f"kinematics.flap.{part}.{k}", 0.0) for k in range(1, 6)])
                                 for part in ("sin", "cos")], tau)
            pitch = series(values["kinematics.pitch.mean"],
                           *[np.array([values[f"kinematics.pitch.{part}.{k}"] for k in range(1, 6)]) for part in ("sin", "cos")], tau)
            feasible = (metrics["mean_lift"] >= 0.8 and metrics["net_thrust"] >= 0.0
                        and np.max(np.abs(flap)) <= 0.8 and pitch.min() >= -0.6 and pitch.max() <= 0.9)
            if feasible:
                assert metrics["efficiency"] <= best * (1 + OPTIMALITY_TOLERANCE), (path, sign, metrics["efficiency"], best)


def test_the_kinematics_block_replays_through_evaluate(rigid_free: flapocp.Solution) -> None:
    data = flapocp.load(RIGID).to_dict()
    data["kinematics"] = {**rigid_free.kinematics, "limits": data["kinematics"]["limits"]}
    data.pop("objective")
    from flapocp.spec import parse_problem

    replay = flapocp.evaluate(parse_problem(data, "<replay>"))
    assert replay.success
    for name in ("mean_lift", "net_thrust", "mean_power", "efficiency", "harmonic_content"):
        assert replay.metrics[name] == pytest.approx(rigid_free.metrics[name], rel=REPLAY_TOLERANCE, abs=1e-9), name


def _numbers(value: object) -> list[object]:
    """Every number inside ``value`` (nested dicts and lists)."""
    if isinstance(value, dict):
        return [x for v in value.values() for x in _numbers(v)]
    if isinstance(value, list):
        return [x for v in value for x in _numbers(v)]
    return [value] if not isinstance(value, (str, bool)) else []


def test_the_kinematics_blocks_are_plain_numbers(rigid_free: flapocp.Solution) -> None:
    # docs/metrics.md §6.4: every value a plain number, so that yaml.safe_dump writes it as the
    # problem file's kinematics (frequency and pitch.mean were numpy.float64)
    for block in (rigid_free.kinematics, rigid_free.harmonic_reference.kinematics):
        assert yaml.safe_load(yaml.safe_dump(block)) == block
        assert json.loads(json.dumps(block)) == block
        assert all(type(x) in (int, float) for x in _numbers(block)), block
    # docs/metrics.md §6.4: the block carries the problem's limits, so that a paste-back replays them
    assert rigid_free.kinematics["limits"] == flapocp.load(RIGID).to_dict()["kinematics"]["limits"]


@pytest.mark.parametrize("shift", [0.01, 0.05])
def test_a_time_shifted_guess_reaches_the_same_optimum(rigid_free: flapocp.Solution, shift: float) -> None:
    # The optimum shifted by `shift` periods as the guess of every coefficient but the anchor
    # (flap.cos k = 1, fixed at 0), the first harmonic then re-started from the one-harmonic
    # optimum as a user's solve does. Measured on the explicit-averages NLP (ocp.explicit):
    # shifts 0.01-0.05 return to this optimum (eta 0.8224557); shifts 0.1 and 0.4 end in another
    # local optimum (eta 0.82056), 0.25 and 0.5 in others (0.81886, 0.82012; on the collocation
    # NLP 0.5 returned), which is what solver.starts is for.
    guesses = {}
    for angle in ("flap", "pitch"):
        for k in range(1, 6):
            s = rigid_free.variables.get(f"kinematics.{angle}.sin.{k}", 0.0)
            c = rigid_free.variables.get(f"kinematics.{angle}.cos.{k}", 0.0)
            turn = 2 * math.pi * k * shift
            guesses[f"kinematics.{angle}.sin.{k}.guess"] = s * math.cos(turn) - c * math.sin(turn)
            guesses[f"kinematics.{angle}.cos.{k}.guess"] = s * math.sin(turn) + c * math.cos(turn)
    guesses.pop("kinematics.flap.cos.1.guess")  # the anchor: fixed at 0
    free = flapocp.load(RIGID).free_variables()
    guesses = {key: min(max(value, free[key[:-6]].min), free[key[:-6]].max) for key, value in guesses.items()}
    shifted = flapocp.solve(flapocp.load(RIGID, {**NO_REFINE, **guesses}), workers=1)
    assert shifted.success
    assert shifted.objective["value"] == pytest.approx(rigid_free.objective["value"], rel=SAME_PATH_TOLERANCE)
    assert shifted.variables["kinematics.flap.sin.1"] == pytest.approx(rigid_free.variables["kinematics.flap.sin.1"], abs=1e-4)


@pytest.mark.slow
def test_the_flexible_free_optimum_is_not_worse_than_its_harmonic_one(named_optimum, named_ocp_optimum) -> None:
    # flapocp.solve(flapocp.load(FLEXIBLE, NO_REFINE), workers=1) and the flagship's
    # OCP(load(name, NO_REFINE)).solve(), shared with tests/api and tests/studies (tests/conftest.py)
    solution = named_optimum(FLEXIBLE)
    assert solution.success, solution.status
    assert solution.objective["value"] >= solution.harmonic_reference.objective["value"] - NOT_WORSE_TOLERANCE
    flagship = named_ocp_optimum("bird_scale_flexible_max_efficiency")
    assert solution.objective["value"] >= flagship.objective["value"] - NOT_WORSE_TOLERANCE
    assert solution.verification["periodicity_defect"] < PERIODICITY_TOLERANCE
    assert solution.verification["limit_excess_between_points"] <= LIMIT_INTERPOLATION


def test_solve_from_the_cli_writes_the_kinematics_and_the_comparison(tmp_path: Path) -> None:
    out = tmp_path / "free"
    result = subprocess.run(
        [sys.executable, "-m", "flapocp", "solve", RIGID, "--out", str(out), "--json",
         "--set", "discretization.refinement_check=false"],
        capture_output=True, text=True, timeout=600,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    document = json.loads(result.stdout)
    assert document["kinematics"]["type"] == "free" and len(document["kinematics"]["flap"]["sin"]) == 5
    assert document["harmonic_reference"]["objective"]["value"] <= document["objective"]["value"] + NOT_WORSE_TOLERANCE
    assert (out / "cycle.png").stat().st_size > 0
    assert json.loads((out / "solution.json").read_text())["kinematics"] == document["kinematics"]


def test_free_keys_on_a_harmonic_problem_exit_2() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "flapocp", "evaluate", "bird_scale_rigid", "--set", "kinematics.harmonics=3"],
        capture_output=True, text=True, timeout=120,
    )
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "kinematics.harmonics" in result.stderr
