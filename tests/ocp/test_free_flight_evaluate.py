"""``flapocp.evaluate`` of a free-flying bird (flight.model: longitudinal) against the oracle.

Each case of the independent oracle (tests/flight_oracle.py ``CASES``, stored in
results/flight_oracle_reference.json: scipy solve_ivp + Newton on x(T) - x(0), multipliers by
central differences) is evaluated by flapocp as a problem: the periodic orbit of the whole bird
by collocation (40 Radau-3 intervals, the default grid) from the level-flight guess
``u = aero.airspeed``; two of them carry rigid wings of mass (15 g each, the wings' inertia on
the body and the body's motion in the actuators, docs/theory.md §11.2). Its flight speed, climb rate, mean power, cost of transport, body pitch mean
and range, its orbit at tau = 0 and every Floquet multiplier must be the oracle's (the issue asks
1e-4). The named problem ``pigeon_free_flight`` is the tail_stable case: the CLI's
``evaluate --json`` gives its metrics with exit code 0. ``solve`` of a free-flying problem with a
free variable works (an optimisation on the same orbit system).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import flight_oracle as fo
import flapocp
from flapocp.spec import load_problem, parse_problem

#: The issue's tolerance on the cycle metrics (relative) and on every multiplier (absolute).
METRIC_RTOL = 1e-4
MULTIPLIER_TOL = 1e-4
#: Absolute floors of metrics near zero, in their units (m/s, rad): the tailless bird's mean
#: attitude is -2.0e-3 rad, where 1e-4 relative is 2e-7 rad (measured error 6.8e-8 rad, 3.4e-5 of it).
ABSOLUTE_FLOOR = {"climb_rate": 1e-4, "body_pitch_mean": 1e-6, "body_pitch_range": 1e-6}
#: The collocation's orbit at tau = 0 against the oracle's, relative to the speed (u, w) or one
#: (q, theta_b) as the oracle's own scale (measured <= 1e-7 on the three cases).
ORBIT_TOL = 1e-5
#: What the CVODES re-simulation must confirm: periodicity defect and quadrature defect.
DEFECT_TOL = 1e-6
#: h and distance at the cycle's end against climb_rate / f and flight_speed / f, relative to the
#: distance flown: the rows' cubic against the collocation's own quadrature (measured <= 1.6e-7 of
#: the altitude gained by the tailless bird, 4e-9 of its distance).
PATH_RTOL = 1e-6
METRICS = ("flight_speed", "climb_rate", "mean_power", "cost_of_transport", "body_pitch_mean", "body_pitch_range")
REFERENCE = json.loads(fo.REFERENCE.read_text(encoding="utf-8"))["cases"]


def _evaluate(name: str) -> flapocp.Solution:
    """flapocp's evaluate of the oracle case ``name``."""
    return flapocp.evaluate(parse_problem({"name": name, **fo.CASES[name][0]}, f"{name}.yaml"))


def _sorted(values: np.ndarray) -> np.ndarray:
    """Multipliers by decreasing modulus, then decreasing imaginary part (the oracle's order)."""
    return values[np.lexsort((-values.imag.round(8), -np.abs(values).round(8)))]


@pytest.fixture(scope="module", params=list(fo.CASES))
def case(request: pytest.FixtureRequest) -> tuple[str, flapocp.Solution]:
    """Each oracle case and flapocp's evaluate of it (once per module)."""
    return request.param, _evaluate(request.param)


def test_metrics_are_the_oracles(case: tuple[str, flapocp.Solution]) -> None:
    name, solution = case
    assert solution.success and solution.status == "converged"
    for metric in METRICS:
        theirs = REFERENCE[name]["metrics"][metric]
        tolerance = max(METRIC_RTOL * abs(theirs), ABSOLUTE_FLOOR.get(metric, 0.0))
        assert solution.metrics[metric] == pytest.approx(theirs, abs=tolerance), metric
    assert solution.verification["periodicity_defect"] < DEFECT_TOL
    assert solution.verification["quadrature_defect"] < DEFECT_TOL


def test_orbit_at_tau_zero_is_the_oracles(case: tuple[str, flapocp.Solution]) -> None:
    name, solution = case
    x0 = REFERENCE[name]["x0"]
    columns = solution.trajectories
    assert columns["tau"][0] == 0.0
    speed = np.hypot(x0["u"], x0["w"])
    for column, scale in (("u", speed), ("w", speed), ("q", 1.0), ("theta_b", 1.0)):
        assert columns[column][0] == pytest.approx(x0[column], abs=ORBIT_TOL * scale), column


def test_path_columns_end_at_climb_rate_and_flight_speed_times_the_period(case: tuple[str, flapocp.Solution],
                                                                         tmp_path) -> None:
    """trajectories.csv's h and distance start at 0 and end at climb_rate T and flight_speed T."""
    from flapocp.results import write_solution

    name, solution = case
    period = 1.0 / fo.CASES[name][0]["kinematics"]["frequency"]
    columns, metrics = solution.trajectories, solution.metrics
    scale = PATH_RTOL * metrics["flight_speed"] * period
    assert columns["h"][0] == columns["distance"][0] == 0.0
    assert columns["h"][-1] == pytest.approx(metrics["climb_rate"] * period, abs=scale)
    assert columns["distance"][-1] == pytest.approx(metrics["flight_speed"] * period, abs=scale)
    assert np.all(np.diff(columns["distance"]) > 0.0)  # flying forward all the time
    write_solution(solution, tmp_path, frequency=1.0 / period)
    header = (tmp_path / "trajectories.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    at = header.index("theta_b [rad]")
    assert header[at + 1 : at + 3] == ["h [m]", "distance [m]"]


def test_multipliers_are_the_oracles(case: tuple[str, flapocp.Solution]) -> None:
    """Every multiplier, from the collocation's monodromy and CVODES', within 1e-4 of the oracle's."""
    name, solution = case
    theirs = _sorted(np.array([complex(*m) for m in REFERENCE[name]["multipliers"]]))
    ours = _sorted(np.array([complex(*m) for m in solution.stability["multipliers"]]))
    assert ours.size == theirs.size == 4
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=MULTIPLIER_TOL)
    for key in ("spectral_radius", "spectral_radius_check"):
        assert solution.stability[key] == pytest.approx(REFERENCE[name]["spectral_radius"], abs=MULTIPLIER_TOL)
    assert (solution.stability["spectral_radius"] < 1.0) == REFERENCE[name]["stable"]


def test_free_flight_metrics_are_defined_as_documented(case: tuple[str, flapocp.Solution]) -> None:
    """cost_of_transport = 2 <P> / (m g flight_speed); the Strouhal number at the flight speed."""
    name, solution = case
    problem = fo.CASES[name][0]
    m = solution.metrics
    weight = problem["flight"]["mass"] * problem["flight"]["gravity"]
    assert m["cost_of_transport"] == pytest.approx(2 * m["mean_power"] / (weight * m["flight_speed"]), rel=1e-12)
    kin, semi_span = problem["kinematics"], problem["wing"]["semi_span"]
    assert m["strouhal"] == pytest.approx(kin["frequency"] * kin["flap_amplitude"] * semi_span / m["flight_speed"],
                                          rel=1e-12)
    assert 0.0 < m["efficiency"] < 1.0 and m["body_drag_power"] > 0.0


#: Wings of 1e-6 kg/m^3 (2.5e-10 kg) against massless ones: the metrics' relative change (the 15 g
#: wings move them by up to 17 %; measured 1e-9 kg/m^3: agreement to 9 digits).
VANISHING_MASS_RTOL = 1e-8


def test_a_vanishing_wing_mass_recovers_the_massless_bird() -> None:
    """The coupled (whole-bird momentum) equations at a wing mass -> 0 are the massless bird's."""
    problem = fo.CASES["tail_stable"][0]
    massless = _evaluate("tail_stable")
    light = flapocp.evaluate(parse_problem({"name": "light", **problem, "wing": {**problem["wing"], "density": 1e-6}},
                                           "light.yaml"))
    assert light.success
    for metric in METRICS:
        assert light.metrics[metric] == pytest.approx(massless.metrics[metric], rel=VANISHING_MASS_RTOL), metric
    assert light.stability["spectral_radius"] == pytest.approx(massless.stability["spectral_radius"], abs=1e-9)


def test_the_named_problem_is_the_tail_stable_case() -> None:
    """problems/pigeon_free_flight.yaml flies the oracle's tail_stable bird."""
    named = load_problem("pigeon_free_flight")
    case = parse_problem({"name": "pigeon_free_flight", **fo.CASES["tail_stable"][0]}, "p.yaml")
    for path in ("flight.pitch_inertia", "flight.wing_root.x", "flight.wing_root.z", "flight.tail.area",
                 "flight.tail.incidence", "kinematics.frequency", "kinematics.phase", "aero.cm_ac", "wing.pitch_axis"):
        assert named.value(path) == case.value(path), path


def test_cli_evaluate_json(capsys: pytest.CaptureFixture) -> None:
    """``flapocp evaluate pigeon_free_flight --json``: exit 0, one JSON document, the oracle's metrics."""
    from cli_runner import run_main

    code, out, _ = run_main(["evaluate", "pigeon_free_flight", "--json"], capsys)
    assert code == 0
    document = json.loads(out)
    assert document["status"] == "converged" and "objective" not in document
    reference = REFERENCE["tail_stable"]
    for metric in METRICS:
        theirs = reference["metrics"][metric]
        assert document["metrics"][metric] == pytest.approx(theirs, abs=max(METRIC_RTOL * abs(theirs),
                                                                            ABSOLUTE_FLOOR.get(metric, 0.0)))
    assert document["stability"]["spectral_radius"] == pytest.approx(reference["spectral_radius"], abs=MULTIPLIER_TOL)


def test_solve_with_a_free_variable_works() -> None:
    """solve of a free-flying bird with a free variable: an optimisation on the same orbit system,
    verified (CVODES, the evaluate path at the optimum) like any other."""
    problem = load_problem("pigeon_free_flight", ["objective={minimize: mean_power}",
                                                  "kinematics.frequency={min: 5.5, max: 6.5, guess: 6.0}"])
    solution = flapocp.solve(problem)
    assert solution.success, solution.status
    assert solution.variables["kinematics.frequency"] == pytest.approx(5.5, rel=1e-6)  # less flapping, less power
    assert solution.verification["evaluate_mismatch"] < 1e-6
    assert solution.verification["periodicity_defect"] < DEFECT_TOL


def test_a_new_airspeed_guess_rebuilds_a_free_flight() -> None:
    """Under free flight aero.airspeed is the guess (and scale) of u, a number of the build: a new
    value through ``values`` builds again, so it gives the orbit a fresh load of the same file gives
    (a fixed body takes it as an entry of p and keeps its build)."""
    from flapocp.ocp.optimal_control import structure_signature
    free = load_problem("pigeon_free_flight")
    faster = flapocp.load("pigeon_free_flight", {"aero.airspeed": 16.0})
    assert structure_signature(free) != structure_signature(faster)
    fixed = load_problem("pigeon_cruise_min_power")
    assert structure_signature(fixed) == structure_signature(flapocp.load("pigeon_cruise_min_power", {"aero.airspeed": 12.0}))


def test_a_bird_flying_backwards_is_warned_about() -> None:
    # a coexisting orbit (the tailless bird with its hinge behind the CoM, docs/flight_stability.md)
    # can fly backwards: its numbers come from strips written for forward flight
    from flapocp.ocp.verify import model_range_warnings

    problem = flapocp.load("pigeon_free_flight")
    assert not any("backwards" in line for line in model_range_warnings(problem, {"flight_speed": 9.8}, {}))
    (line,) = [line for line in model_range_warnings(problem, {"flight_speed": -1.5}, {}) if "backwards" in line]
    assert "-1.5 m/s" in line
