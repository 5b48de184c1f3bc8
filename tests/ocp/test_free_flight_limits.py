"""Limits of flapocp's free flight (flight.model: longitudinal), each against a closed form or an
independent linearisation, never against flapocp's own earlier output (issue #28, deliverable 5).

(a) Without flapping (``flap_amplitude`` and ``pitch_amplitude`` 0; the frequency only sets the
    period T of the orbit) the bird glides: flapocp's orbit is the steady glide of the closed-form
    force and moment balance ``L = W cos(gamma)``, ``D = W sin(gamma)``, ``M = 0``, solved here in
    wind axes for ``(V, alpha, gamma)``. flapocp's ``flight_speed`` is the horizontal speed
    ``V cos(gamma)``, its ``climb_rate`` ``-V sin(gamma)`` and its attitude ``alpha - gamma``.
(b) The glide's four multipliers are ``exp(lambda T)`` of the eigenvalues of the linearised
    longitudinal equations: the Jacobian of the oracle's right-hand side (tests/flight_oracle.py,
    numpy/scipy only) at this closed-form glide, by central differences. The short period is the
    pair of larger ``|Re lambda|``, the phugoid the other.
(c) A huge pitch inertia I decouples the pitch (the flapping pigeon, ``pigeon_free_flight``): with
    q frozen at 0 and the attitude fixed, the bird is a point mass whose periodic (u, w) orbit at
    attitude theta has a cycle-mean pitching moment ``Mbar(theta)``. As I grows, (i) the two
    translational multipliers tend to the point mass's (at the attitude ``theta_inf`` where
    ``Mbar = 0``), (ii) the pitch pair tends to 1 as the pendulum of that mean moment,
    ``exp(+-i omega T)`` with ``omega = sqrt(-Mbar'(theta_inf) / I)``, and (iii) the mean attitude
    tends to ``theta_inf``. Both errors fall like 1/I: checked at I = 1e3 and 1e4 kg m^2 (the
    spec's bound), the pigeon's being 3e-3. The point mass is the oracle's right-hand side with
    ``q = 0``, flown by solve_ivp and Newton here.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import root

import flight_oracle as fo
import flapocp
from flapocp.spec import parse_problem

#: (a) flapocp's glide against the closed form: speeds relative, attitude in rad (measured: 3e-10
#: relative and 4e-10 rad on both gliders).
GLIDE_RTOL = 1e-7
ATTITUDE_TOL = 1e-7
#: (a) the closed form's solve: step tolerance and largest residual (of the weight) accepted.
GLIDE_XTOL = 1e-13
GLIDE_RESIDUAL_TOL = 1e-12
#: (a) a glide does not pitch: flapocp's body_pitch_range (rad) and pitch rate (rad/s).
STILL_TOL = 1e-9
#: (b) every multiplier against exp(lambda T) (measured: <= 1e-8).
GLIDE_MULTIPLIER_TOL = 1e-6
#: (c) pitch inertias of the decoupling (kg m^2): 3.3e5 and 3.3e6 times the pigeon's.
HUGE_INERTIAS = (1e3, 1e4)
#: (c) at the largest inertia: translational multipliers against the point mass's (absolute,
#: measured 1.9e-4), the pitch pair's angle against omega T (relative, measured 5.1e-3), the mean
#: attitude against theta_inf (rad, measured 1e-8).
POINT_MASS_TOL = 5e-4
PENDULUM_RTOL = 1e-2
ATTITUDE_LIMIT_TOL = 1e-6
#: (c) both errors fall at least this much from 1e3 to 1e4 kg m^2 (1/I: 10; measured 8.4-8.8).
DECADE_GAIN = 5.0
#: The oracle's Newton tolerance on the point mass's periodicity (m/s) and its finite-difference steps.
NEWTON_XTOL = 1e-13
SPEED_STEP = 1e-4  # m/s, for its 2x2 monodromy
ATTITUDE_STEP = 1e-4  # rad, for Mbar'(theta)

#: Gliders: the pigeon without flapping, and with its hinge at the CoM and loads at the quarter
#: chord (the oracle's own self-test gliders, tests/test_flight_oracle.py).
GLIDERS = {"pigeon": {}, "hinge_at_com": {"wing_root": {"x": 0.0, "z": 0.0}, "pitch_axis": 0.25, "cm_ac": 0.0}}


def glider(name: str) -> dict:
    """The problem mapping of glider ``name``: the oracle's tail_stable pigeon without flapping."""
    data = copy.deepcopy(fo.CASES["tail_stable"][0])
    data["kinematics"].update(flap_amplitude=0.0, pitch_amplitude=0.0)
    changes = GLIDERS[name]
    if "wing_root" in changes:
        data["flight"]["wing_root"] = dict(changes["wing_root"])
    for key in ("pitch_axis",):
        if key in changes:
            data["wing"][key] = changes[key]
    if "cm_ac" in changes:
        data["aero"]["cm_ac"] = changes["cm_ac"]
    return {"name": f"glider_{name}", **data}


# ------------------------------------------------------------------ the closed-form glide

def _wing_coefficients(data: dict, alpha_w: float) -> tuple[float, float, float]:
    """Section ``(C_l, C_d, C_n)`` of the quasi-steady strip (docs/theory.md §4) at incidence ``alpha_w``."""
    aero = data["aero"]
    alpha_s = aero["stall_angle"]
    cl = aero["lift_slope"] / (2 * math.pi) * 4 * alpha_s * math.sin(math.pi * alpha_w / (2 * alpha_s))
    cd = aero["cd0"] + aero["cd_max"] * math.sin(alpha_w) ** 2
    return cl, cd, cl * math.cos(alpha_w) + cd * math.sin(alpha_w)


def glide_residual(data: dict, unknowns: np.ndarray) -> np.ndarray:
    """``(L - W cos gamma, D - W sin gamma, M)`` over the weight (M over weight times chord) of the
    bird gliding at airspeed ``V``, body angle of attack ``alpha`` and descent angle ``gamma``.

    The relative wind comes from ``(cos alpha, -sin alpha)`` ahead-below in body axes; lift is
    normal to it, drag along it, each applied at its surface's point (wing at the hinge, tail at its
    position, body drag at the CoM), plus the wing sections' moment about their pitch axis.
    """
    speed, alpha, descent = unknowns
    wing, aero, flight = data["wing"], data["aero"], data["flight"]
    dynamic = 0.5 * aero["air_density"] * speed**2
    span_total = 2 * wing["semi_span"]  # both wings
    cl, cd, cn = _wing_coefficients(data, data["kinematics"]["pitch_mean"] + alpha)
    chord = wing["chord"]
    offset = (wing["pitch_axis"] - 0.25) * chord
    surfaces = [(dynamic * span_total * chord * cl, dynamic * span_total * chord * cd,
                 flight["wing_root"]["x"], flight["wing_root"]["z"])]
    moment = dynamic * span_total * chord * (offset * cn + chord * aero["cm_ac"])
    tail = flight.get("tail")
    if tail:
        slope = 2 * math.pi * tail["aspect_ratio"] / (tail["aspect_ratio"] + 2)
        cl_t = slope * (tail["incidence"] + alpha)
        cd_t = tail["cd0"] + cl_t**2 / (math.pi * tail["aspect_ratio"])
        surfaces.append((dynamic * tail["area"] * cl_t, dynamic * tail["area"] * cd_t, tail["x"], tail["z"]))
    surfaces.append((0.0, dynamic * flight["body_drag_area"], 0.0, 0.0))
    lift = sum(s[0] for s in surfaces)
    drag = sum(s[1] for s in surfaces)
    for l_s, d_s, x_s, z_s in surfaces:
        f_x = l_s * math.sin(alpha) - d_s * math.cos(alpha)
        f_z = l_s * math.cos(alpha) + d_s * math.sin(alpha)
        moment += x_s * f_z - z_s * f_x
    weight = flight["mass"] * flight["gravity"]
    return np.array([lift - weight * math.cos(descent), drag - weight * math.sin(descent), moment / chord]) / weight


def closed_form_glide(data: dict) -> dict[str, float]:
    """``V, alpha, gamma`` of the steady glide and the orbit's numbers they give (u, w, theta_b,
    flight speed, climb rate), from a guess of a shallow glide at the airspeed guess."""
    guess = np.array([data["aero"]["airspeed"], 0.05, 0.05])
    sol = root(lambda z: glide_residual(data, z), guess, method="hybr", options={"xtol": GLIDE_XTOL})
    assert np.max(np.abs(glide_residual(data, sol.x))) < GLIDE_RESIDUAL_TOL, sol.message
    speed, alpha, descent = sol.x
    return {"speed": speed, "alpha": alpha, "descent": descent, "u": speed * math.cos(alpha),
            "w": -speed * math.sin(alpha), "theta_b": alpha - descent,
            "flight_speed": speed * math.cos(descent), "climb_rate": -speed * math.sin(descent)}


@pytest.fixture(scope="module", params=list(GLIDERS))
def glide_case(request: pytest.FixtureRequest) -> tuple[dict, dict, flapocp.Solution]:
    """Each glider's mapping, its closed-form glide and flapocp's evaluate of it (once per module)."""
    data = glider(request.param)
    solution = flapocp.evaluate(parse_problem(data, f"{data['name']}.yaml"))
    return data, closed_form_glide(data), solution


def test_no_flapping_orbit_is_the_closed_form_glide(glide_case: tuple[dict, dict, flapocp.Solution]) -> None:
    data, glide, solution = glide_case
    assert solution.success and solution.status == "converged"
    assert 0.0 < glide["descent"] < 0.2 and 0.0 < glide["alpha"] < data["aero"]["stall_angle"]  # a real glide
    m = solution.metrics
    assert m["flight_speed"] == pytest.approx(glide["flight_speed"], rel=GLIDE_RTOL)
    assert m["climb_rate"] == pytest.approx(glide["climb_rate"], rel=GLIDE_RTOL)
    assert m["body_pitch_mean"] == pytest.approx(glide["theta_b"], abs=ATTITUDE_TOL)
    assert m["body_pitch_range"] < STILL_TOL and m["mean_power"] == 0.0
    trajectories = solution.trajectories
    assert np.max(np.abs(trajectories["q"])) < STILL_TOL
    for column in ("u", "w"):  # the orbit is the equilibrium at every sample
        assert np.max(np.abs(np.asarray(trajectories[column]) - glide[column])) < GLIDE_RTOL * glide["speed"], column


# ------------------------------------------------------------------ the linearised glide

def _by_modulus(values: np.ndarray) -> np.ndarray:
    """Sorted by decreasing modulus, then decreasing imaginary part."""
    return values[np.lexsort((-values.imag.round(9), -np.abs(values).round(9)))]


def test_glide_multipliers_are_exp_lambda_t(glide_case: tuple[dict, dict, flapocp.Solution]) -> None:
    """Phugoid and short period: flapocp's multipliers (collocation and CVODES) are exp(lambda T)."""
    data, glide, solution = glide_case
    bird = fo.Bird.from_problem(data)
    state = np.array([glide["u"], glide["w"], 0.0, glide["theta_b"]])
    assert np.max(np.abs(fo.rhs(0.0, state, bird))) < 1e-9  # the closed form is the oracle's equilibrium
    eigenvalues = np.linalg.eigvals(fo.jacobian(bird, state))
    upper = sorted((v for v in eigenvalues if v.imag > 0), key=lambda v: v.real)
    assert len(upper) == 2, eigenvalues  # two oscillatory modes
    short, phugoid = upper  # the short period is the more damped
    assert short.real < 10 * phugoid.real < 0
    period = 1.0 / data["kinematics"]["frequency"]
    expected = _by_modulus(np.exp(np.array([phugoid, phugoid.conjugate(), short, short.conjugate()]) * period))
    found = _by_modulus(np.array([complex(*m) for m in solution.stability["multipliers"]]))
    np.testing.assert_allclose(found, expected, rtol=0, atol=GLIDE_MULTIPLIER_TOL)
    radius = float(np.max(np.abs(expected)))
    assert solution.stability["spectral_radius"] == pytest.approx(radius, abs=GLIDE_MULTIPLIER_TOL)
    assert solution.stability["spectral_radius_check"] == pytest.approx(radius, abs=GLIDE_MULTIPLIER_TOL)


# ------------------------------------------------------------------ huge pitch inertia

def _point_mass_rates(t: float, z: np.ndarray, bird: fo.Bird, attitude: float) -> np.ndarray:
    """``(u', w', M)`` of the bird with q = 0 and theta_b = ``attitude`` (the oracle's rhs)."""
    rates = fo.rhs(t, np.array([z[0], z[1], 0.0, attitude]), bird)
    return np.array([rates[0], rates[1], rates[2] * bird.pitch_inertia])


def _point_mass_flow(bird: fo.Bird, start: np.ndarray, attitude: float) -> np.ndarray:
    """``(u(T), w(T), integral of M)`` from ``(u, w)(0) = start``."""
    sol = solve_ivp(_point_mass_rates, (0.0, bird.period), np.array([start[0], start[1], 0.0]), method="DOP853",
                    rtol=fo.RTOL, atol=fo.ATOL, args=(bird, attitude))
    assert sol.success, sol.message
    return sol.y[:, -1]


def _point_mass_orbit(bird: fo.Bird, attitude: float, guess: np.ndarray) -> np.ndarray:
    """``(u, w)(0)`` of the point mass's periodic orbit at ``attitude``."""
    sol = root(lambda z: _point_mass_flow(bird, z, attitude)[:2] - z, guess, method="hybr",
               options={"xtol": NEWTON_XTOL})
    assert sol.success, sol.message
    return sol.x


def _mean_moment(bird: fo.Bird, attitude: float, guess: np.ndarray) -> float:
    """``Mbar(theta)``: the cycle-mean pitching moment (N m) of the point mass's orbit at ``attitude``."""
    return _point_mass_flow(bird, _point_mass_orbit(bird, attitude, guess), attitude)[2] / bird.period


@pytest.fixture(scope="module")
def point_mass() -> dict:
    """The fixed-pitch pigeon: attitude theta_inf of zero mean moment, its two multipliers and Mbar'."""
    bird = fo.Bird.from_problem(fo.CASES["tail_stable"][0])

    def balance(z: np.ndarray) -> np.ndarray:
        end = _point_mass_flow(bird, z[:2], z[2])
        return np.array([end[0] - z[0], end[1] - z[1], end[2] / bird.period])

    guess = np.array([bird.airspeed, 0.0, 0.1])
    sol = root(balance, guess, method="hybr", options={"xtol": NEWTON_XTOL})
    assert sol.success, sol.message
    start, attitude = sol.x[:2], float(sol.x[2])
    columns = []
    for i in range(2):
        step = np.zeros(2)
        step[i] = SPEED_STEP
        plus, minus = (_point_mass_flow(bird, start + s, attitude)[:2] for s in (step, -step))
        columns.append((plus - minus) / (2 * SPEED_STEP))
    stiffness = (_mean_moment(bird, attitude + ATTITUDE_STEP, start)
                 - _mean_moment(bird, attitude - ATTITUDE_STEP, start)) / (2 * ATTITUDE_STEP)
    return {"attitude": attitude, "multipliers": np.sort(np.linalg.eigvals(np.column_stack(columns)).real),
            "stiffness": stiffness, "period": bird.period}


def _decoupling_errors(solution: flapocp.Solution, point_mass: dict, inertia: float) -> tuple[float, float]:
    """(translational multipliers' error against the point mass's, pitch pair's angle error relative
    to omega T) of flapocp's orbit at pitch inertia ``inertia``."""
    values = np.array([complex(*m) for m in solution.stability["multipliers"]])
    order = np.argsort(np.abs(values - 1.0))
    pitch, rest = values[order[:2]], values[order[2:]]  # the pair nearest 1 and the others
    assert pitch[0] == pytest.approx(pitch[1].conjugate(), abs=1e-12) and abs(pitch[0].imag) > 0
    assert np.all(rest.imag == 0.0)  # both translational multipliers are real
    rest = np.sort(rest.real)
    omega_t = point_mass["period"] * math.sqrt(-point_mass["stiffness"] / inertia)
    angle = abs(np.angle(pitch[0]))
    return float(np.max(np.abs(rest - point_mass["multipliers"]))), abs(angle - omega_t) / omega_t


def test_huge_pitch_inertia_decouples_the_pitch(point_mass: dict) -> None:
    """The pitch pair is the pendulum of the point mass's mean moment; the rest is the point mass."""
    assert point_mass["stiffness"] < 0.0  # the fixed-pitch bird is statically stable: nose up, moment down
    ocp = flapocp.OCP(flapocp.load("pigeon_free_flight"))
    errors = []
    for inertia in HUGE_INERTIAS:
        solution = ocp.evaluate(values={"flight.pitch_inertia": inertia})
        assert solution.success, solution.status
        errors.append(_decoupling_errors(solution, point_mass, inertia))
        assert solution.metrics["body_pitch_mean"] == pytest.approx(point_mass["attitude"], abs=ATTITUDE_LIMIT_TOL)
    (mass_coarse, pendulum_coarse), (mass_fine, pendulum_fine) = errors
    assert mass_fine < POINT_MASS_TOL and pendulum_fine < PENDULUM_RTOL
    assert mass_coarse / mass_fine > DECADE_GAIN and pendulum_coarse / pendulum_fine > DECADE_GAIN
