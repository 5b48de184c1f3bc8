"""Free kinematics (``kinematics.type: free``) under free flight (``flight.model: longitudinal``,
issue #28 deliverable 1: every kinematics type flies the free bird).

Exact equivalences on ``pigeon_free_flight`` and ``pigeon_flexible_free_flight`` (the named
problems' harmonic motion, flap
``phi_A sin(2 pi tau)``, pitch ``theta_0 + theta_A sin(2 pi tau + psi)``):

- the Fourier series of one harmonic with ``flap.sin.1 = phi_A``, ``pitch.sin.1 = theta_A cos psi``,
  ``pitch.cos.1 = theta_A sin psi`` is the same motion, so evaluate gives the same orbit and
  metrics (to round-off) under every aero model, rigid massless and flexible wings of mass;
- the collocated trajectory sampled from that motion (piecewise-constant accelerations) converges
  to it at second order in the intervals;
- ``pigeon_free_flight_min_cost`` with free Fourier or collocated kinematics, posed by rate limits
  above the harmonic optimum's peaks, reaches a level cruise cheaper than the harmonic one,
  verified by CVODES. (Without limits the free problem moves the stroke into harmonics the grid
  does not resolve: 388 iterations and a failed 2N check, docs/problem-file.md; with the stability
  bound of pigeon_free_flight_stable_min_cost the posed Fourier cruise was measured at CoT 0.06755,
  radius 0.99894 <= 0.999, 44 s: not kept in the suite for its time.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flapocp
from flapocp.model.piecewise import sampled_trajectory
from flapocp.ocp import strategy
from flapocp.spec import Problem, load_problem

EVALUATED = "pigeon_free_flight"
#: The same bird with flexible wings of mass (the whole bird's momentum).
FLEXIBLE = "pigeon_flexible_free_flight"
LEVEL = "pigeon_free_flight_min_cost"
#: pigeon_free_flight's harmonic motion (problems/pigeon_free_flight.yaml).
FREQUENCY, FLAP_AMPLITUDE, PITCH_MEAN, PITCH_AMPLITUDE, PHASE = 6.0, 0.4, 0.05, 0.1, math.pi / 2
#: The same motion written two ways gives the same orbit and metrics to this (relative; measured
#: 4e-13 quasi-steady, 6e-14 Theodorsen, 2e-13 finite-span, 8e-14 flexible wings of mass: the two
#: graphs differ only in how sin(wt + psi) is formed).
SAME_MOTION_RTOL = 1e-8
#: Metrics whose value can cross zero are compared against this floor instead (their unit).
ZERO_FLOOR = 1e-9
#: Collocated: the relative metric gap at N = 20 is below this (measured 1.7e-2 at most, mean power).
COARSE_GAP = 3e-2
#: Second order: each halving of h divides the gap by ~4 (measured 3.99-4.01); at least this.
HALVING_RATIO = 3.5
#: Metrics of the convergence study (the free bird's own trim and power).
CONVERGED_METRICS = ("flight_speed", "climb_rate", "mean_power", "mean_lift", "body_pitch_mean", "cost_of_transport")
#: Level cruise: IPOPT's constraint tolerance leaves climb rate and speed this close (as in
#: tests/ocp/test_free_flight_solve.py).
CLIMB_ATOL = 1e-6  # m/s
SPEED_RTOL = 1e-6
#: A solution's kinematics block replayed through evaluate gives its metrics to this (the orbit
#: solved anew from the trajectory, IPOPT's tolerance; tests/ocp/test_free_kinematics.py's).
REPLAY_RTOL = 1e-6
#: CVODES closes the free optimum's orbit to this (tests/ocp/test_free_kinematics.py's bound).
PERIODICITY_TOLERANCE = 2e-5


def _fourier_of_the_harmonic_motion(problem: Problem) -> dict:
    """One harmonic equal to ``problem``'s harmonic motion: sin(wt + psi) = cos psi sin wt + sin psi cos wt."""
    value = problem.value
    amplitude, phase = value("kinematics.pitch_amplitude"), value("kinematics.phase")
    return {"kinematics.type": "free", "kinematics.harmonics": 1,
            "kinematics.flap.sin": [value("kinematics.flap_amplitude")], "kinematics.flap.cos": [0.0],
            "kinematics.pitch.mean": value("kinematics.pitch_mean"),
            "kinematics.pitch.sin": [amplitude * math.cos(phase)], "kinematics.pitch.cos": [amplitude * math.sin(phase)]}


def _relative_gap(a: float, b: float) -> float:
    return abs(a - b) / max(abs(b), ZERO_FLOOR)


@pytest.mark.parametrize("name, aero", [(EVALUATED, "quasi_steady"), (EVALUATED, "theodorsen"), (EVALUATED, "finite_span"),
                                        (FLEXIBLE, "quasi_steady")])
def test_one_harmonic_flies_the_orbit_of_the_harmonic_motion(name: str, aero: str) -> None:
    problem = flapocp.load(name, {"aero.model": aero})
    harmonic = flapocp.evaluate(problem)
    fourier = flapocp.evaluate(flapocp.load(name, {"aero.model": aero, **_fourier_of_the_harmonic_motion(problem)}))
    assert harmonic.status == fourier.status == "converged"
    # every metric of the harmonic evaluate, none missing; free kinematics adds its own three
    assert set(harmonic.metrics) <= set(fourier.metrics)
    assert set(fourier.metrics) - set(harmonic.metrics) == {"peak_flap_angle", "pitch_range", "harmonic_content"}
    for name, value in harmonic.metrics.items():
        assert _relative_gap(fourier.metrics[name], value) <= SAME_MOTION_RTOL, name
    assert fourier.metrics["peak_flap_angle"] == pytest.approx(problem.value("kinematics.flap_amplitude"), rel=1e-6)
    assert fourier.metrics["harmonic_content"] == pytest.approx(0.0, abs=1e-12)
    # the orbit itself: every state and output column at every point of the grid
    for column, values in harmonic.trajectories.items():
        reference = np.asarray(values)
        scale = max(float(np.max(np.abs(reference))), ZERO_FLOOR)
        assert np.max(np.abs(np.asarray(fourier.trajectories[column]) - reference)) <= SAME_MOTION_RTOL * scale, column
    # the whole bird's Floquet multipliers
    assert fourier.stability["spectral_radius"] == pytest.approx(harmonic.stability["spectral_radius"], rel=SAME_MOTION_RTOL)
    np.testing.assert_allclose(np.asarray(fourier.stability["multipliers"]), np.asarray(harmonic.stability["multipliers"]),
                               rtol=0, atol=SAME_MOTION_RTOL)


def _collocated_of_the_harmonic_motion(intervals: int) -> dict:
    """The harmonic motion sampled into a collocated trajectory of ``intervals`` nodes (its lists,
    as a problem file writes them)."""
    nodes = sampled_trajectory(intervals, FREQUENCY, lambda tau: FLAP_AMPLITUDE * np.sin(2 * np.pi * tau),
                               lambda tau: PITCH_MEAN + PITCH_AMPLITUDE * np.sin(2 * np.pi * tau + PHASE))
    lists = {name: [float(v) for v in getattr(nodes, name)] for name in
             ("flap_angle", "flap_rate", "flap_acceleration", "pitch_angle", "pitch_rate", "pitch_acceleration")}
    return {"kinematics.type": "free", "kinematics.representation": "collocated", "kinematics.trajectory": lists}


def test_a_sampled_collocated_motion_converges_to_the_harmonic_one_at_second_order() -> None:
    """N = 20, 40, 80 (measured relative gaps, e.g. mean power 1.7e-2, 4.3e-3, 1.1e-3; flight speed
    5.9e-3, 1.5e-3, 3.7e-4; spectral radius 3.2e-4, 7.9e-5, 2.0e-5): the piecewise-quadratic motion
    is second order in h, and so is every metric of the flying bird."""
    gaps = []
    for intervals in (20, 40, 80):
        grid = {"discretization.intervals": intervals}
        harmonic = flapocp.evaluate(flapocp.load(EVALUATED, grid))
        collocated = flapocp.evaluate(flapocp.load(EVALUATED, {**grid, **_collocated_of_the_harmonic_motion(intervals)}))
        assert collocated.status == "converged"
        assert set(harmonic.metrics) <= set(collocated.metrics)
        gaps.append([_relative_gap(collocated.metrics[m], harmonic.metrics[m]) for m in CONVERGED_METRICS]
                    + [_relative_gap(collocated.stability["spectral_radius"], harmonic.stability["spectral_radius"])])
    coarse, middle, fine = (np.array(g) for g in gaps)
    assert np.all(coarse < COARSE_GAP)
    assert np.all(middle * HALVING_RATIO < coarse) and np.all(fine * HALVING_RATIO < middle)


#: Rate and acceleration limits that keep the free cruise posed (docs/problem-file.md, free flight):
#: above the harmonic optimum's own peaks (flap 9.2 rad/s and 580 rad/s^2, pitch 1.1 rad/s and
#: 70 rad/s^2 at f = 10 Hz), so that optimum stays feasible.
POSED_LIMITS = {"kinematics.limits.flap_rate": 12.0, "kinematics.limits.pitch_rate": 3.0,
                "kinematics.limits.flap_acceleration": 1500.0, "kinematics.limits.pitch_acceleration": 400.0}


def _peak_rates(variables: dict) -> dict[str, float]:
    """The harmonic motion's peak rates and accelerations (rad/s, rad/s^2)."""
    omega = 2 * np.pi * variables["kinematics.frequency"]
    flap, pitch = variables["kinematics.flap_amplitude"], variables["kinematics.pitch_amplitude"]
    return {"flap_rate": omega * flap, "pitch_rate": omega * pitch,
            "flap_acceleration": omega**2 * flap, "pitch_acceleration": omega**2 * pitch}


@pytest.mark.parametrize("representation", ["fourier", "collocated"])
def test_a_posed_free_cruise_beats_the_harmonic_one(representation: str) -> None:
    """With the harmonic pitch-mean box and rate limits the harmonic optimum is one of the free
    motions, and the free optimum is cheaper (measured: CoT 0.06675 fourier in 78 iterations, 0.06582
    collocated in 116, against 0.07566; without the limits 500 iterations, max_iter). Both are
    grid-converged to ~3e-3 in the objective (2N check; quadrature defects 1.8e-3 and 3.1e-3)."""
    harmonic = strategy.solve(load_problem(LEVEL), workers=1, refine=False)
    for key, peak in _peak_rates(harmonic.variables).items():
        assert peak < POSED_LIMITS[f"kinematics.limits.{key}"], key
    box = load_problem(LEVEL).kinematics.pitch_mean
    free = strategy.solve(load_problem(LEVEL, {
        "kinematics.type": "free", "kinematics.representation": representation, **POSED_LIMITS,
        **({"kinematics.pitch.mean": {"min": box.min, "max": box.max, "guess": box.guess}} if representation == "fourier" else {}),
    }), workers=1, refine=False)
    assert harmonic.success and free.success and free.status == "optimal"
    assert free.objective["value"] < harmonic.objective["value"]
    assert abs(free.metrics["climb_rate"]) <= CLIMB_ATOL
    assert free.metrics["flight_speed"] == pytest.approx(10.0, rel=SPEED_RTOL)
    assert free.metrics_verified and free.verification["periodicity_defect"] <= PERIODICITY_TOLERANCE
    if representation == "collocated":
        # its kinematics block replays through evaluate: the orbit solve starts flying the
        # trajectory (from the prescribed motion at zero it found a bird diving backwards)
        replay = flapocp.evaluate(load_problem(LEVEL, {
            "kinematics.type": "free", "kinematics.representation": "collocated", **POSED_LIMITS, **free.variables,
            "kinematics.trajectory": free.kinematics["trajectory"], "objective": None, "constraints": None}))
        assert replay.metrics["flight_speed"] == pytest.approx(10.0, rel=SPEED_RTOL)
        assert replay.metrics["cost_of_transport"] == pytest.approx(free.metrics["cost_of_transport"], rel=REPLAY_RTOL)
