"""Self-checks of the free-flight oracle (tests/flight_oracle.py) before flapocp is held to it.

(a) no flapping: the oracle's Newton on x(T) - x(0) lands on the closed-form glide (wind-axis
force and moment balance, solved separately); (b) the linearised glide: phugoid and short period
against the textbook approximations, and exp(lambda T) against the monodromy's multipliers;
(c) a huge pitch inertia freezes the pitch; (d) the flapping orbits of ``results/
flight_oracle_reference.json``, one stable and two unstable (no tail: a real multiplier > 1, as
multiflap finds), and with wings of mass one stable and one unstable (slow); (e) energy: the wings'
actuator power equals the power of the aerodynamic loads on the body plus the strips' drag power,
at any state; (f) wings of mass: over a cycle of the orbit the whole bird's momentum balances (the
external forces' earth-frame mean is the weight: the wing-body forces are internal), and a
vanishing wing mass gives the massless equations.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from scipy.linalg import expm

import flight_oracle as fo

#: The oracle's Newton equilibrium against the closed-form glide (m/s, rad).
GLIDE_TOL = 1e-8
#: exp(lambda T) of the Jacobian's eigenvalues against the monodromy's multipliers.
MULTIPLIER_TOL = 1e-6
#: Phugoid period against Lanchester's pi sqrt(2) U / g (relative: a qualitative approximation).
PHUGOID_RTOL = 0.25
#: The stored reference against a recomputation (relative; the oracle itself repeats to ~1e-9).
REFERENCE_RTOL = 1e-7
#: Energy identity, relative to the power's scale.
ENERGY_RTOL = 1e-12
#: Period over which the glide's monodromy is taken (s): not a flapping period (no flapping).
GLIDE_PERIOD = 0.5


def bird(name: str, **changes: object) -> fo.Bird:
    """The bird of reference case ``name`` with ``changes`` (Bird fields)."""
    return dataclasses.replace(fo.Bird.from_problem(fo.CASES[name][0]), **changes)


#: Gliders: the stable case as it is, and with its hinge at the CoM, loads at the quarter chord.
GLIDERS = {"tail_stable": {}, "hinge_at_com": {"root_x": 0.0, "root_z": 0.0, "pitch_axis": 0.25, "cm_ac": 0.0}}


def gliding(name: str) -> fo.Bird:
    """Glider ``name`` (of :data:`GLIDERS`): the stable case without flapping or feathering motion."""
    return bird("tail_stable", flap_amplitude=0.0, pitch_amplitude=0.0, **GLIDERS[name])


def glide_state(b: fo.Bird) -> np.ndarray:
    """``(u, w, q, theta_b)`` of the closed-form glide."""
    g = fo.glide(b)
    return np.array([g["u"], g["w"], 0.0, g["theta_b"]])


# ------------------------------------------------------------------ (a) glide

@pytest.mark.parametrize("name", GLIDERS)
def test_newton_equilibrium_is_the_closed_form_glide(name: str) -> None:
    b = gliding(name)
    closed = glide_state(b)
    newton = fo.periodic_orbit(b, closed * np.array([1.05, 0.9, 0.0, 1.1]) + [0, 0, 0.01, 0], period=GLIDE_PERIOD)
    assert np.max(np.abs(newton - closed)) < GLIDE_TOL
    assert np.max(np.abs(fo.rhs(0.0, closed, b))) < 1e-10
    g = fo.glide(b)
    assert 0.0 < g["descent_angle"] < 0.2 and 0.0 < g["alpha"] < b.stall_angle


# ------------------------------------------------------------------ (b) linearised glide

def glide_modes(b: fo.Bird) -> tuple[np.ndarray, complex, complex]:
    """The Jacobian at the glide, the phugoid and the short-period eigenvalue (upper half plane)."""
    J = fo.jacobian(b, glide_state(b))
    upper = sorted((v for v in np.linalg.eigvals(J) if v.imag > 0), key=abs)
    assert len(upper) == 2, "a gliding bird with a tail has two oscillatory modes"
    return J, upper[0], upper[1]


@pytest.mark.parametrize("name", GLIDERS)
def test_phugoid_and_short_period(name: str) -> None:
    b = gliding(name)
    _, phugoid, short = glide_modes(b)
    speed = fo.glide(b)["speed"]
    lanchester = math.pi * math.sqrt(2) * speed / b.gravity
    assert 2 * math.pi / phugoid.imag == pytest.approx(lanchester, rel=PHUGOID_RTOL)
    assert phugoid.real < 0 and short.real < 0  # both modes of the glide are damped
    assert short.real < 10 * phugoid.real  # the short period is far more damped
    assert short.imag > 5 * phugoid.imag  # and far faster


@pytest.mark.parametrize("name", GLIDERS)
def test_exp_lambda_t_is_the_monodromy(name: str) -> None:
    b = gliding(name)
    x = glide_state(b)
    J, _, _ = glide_modes(b)
    expected = fo.multipliers(expm(J * GLIDE_PERIOD))
    found = fo.multipliers(fo.monodromy(b, x, period=GLIDE_PERIOD))
    assert np.max(np.abs(found - expected)) < MULTIPLIER_TOL
    assert np.max(np.abs(fo.monodromy(b, x, period=GLIDE_PERIOD) - expm(J * GLIDE_PERIOD))) < MULTIPLIER_TOL


# ------------------------------------------------------------------ (c) huge pitch inertia

def test_huge_pitch_inertia_freezes_the_pitch() -> None:
    name = "tail_stable"
    x0 = np.array(fo.CASES[name][1])
    x0[2] = 0.0
    swings = []
    for inertia in (3e3, 3e4):
        b = bird(name, pitch_inertia=inertia)
        sol = fo.solve_ivp(fo.rhs, (0.0, 2 * b.period), x0, method="DOP853", rtol=fo.RTOL, atol=fo.ATOL, args=(b,), dense_output=True)
        q = sol.sol(np.linspace(0.0, 2 * b.period, 201))[2]
        swings.append(np.max(np.abs(q)))
    assert swings[0] < 1e-4  # rad/s, against ~1 rad/s of the real bird
    assert swings[0] / swings[1] == pytest.approx(10.0, rel=1e-3)  # q ~ M t / I, to first order in 1/I


# ------------------------------------------------------------------ (d) flapping orbits

@pytest.fixture(scope="module")
def orbits() -> dict[str, dict]:
    """Every massless reference case recomputed (those with wing mass: :func:`test_wing_mass_orbits`)."""
    return {name: fo.orbit_report(fo.Bird.from_problem(p), np.array(g)) for name, (p, g) in fo.CASES.items()
            if name not in fo.WING_MASS_CASES}


def test_stable_and_unstable_orbits(orbits: dict[str, dict]) -> None:
    assert orbits["tail_stable"]["stable"] and orbits["tail_stable"]["spectral_radius"] < 0.99
    assert not orbits["small_tail_unstable"]["stable"]
    tailless = np.array(orbits["tailless_unstable"]["multipliers"])
    assert tailless[0, 1] == 0.0 and tailless[0, 0] > 1.5  # no tail: a real multiplier > 1 (Ducci et al.)
    for report in orbits.values():
        assert report["metrics"]["flight_speed"] > 10.0 and report["metrics"]["mean_power"] > 0.0


def test_reference_json_is_current(orbits: dict[str, dict]) -> None:
    _assert_current(orbits)
    assert set(json.loads(fo.REFERENCE.read_text(encoding="utf-8"))["cases"]) == set(fo.CASES)


def _assert_current(orbits: dict[str, dict]) -> None:
    """The stored reference holds ``orbits`` (recomputed) to :data:`REFERENCE_RTOL`."""
    stored = json.loads(fo.REFERENCE.read_text(encoding="utf-8"))["cases"]
    for name, report in orbits.items():
        assert stored[name]["problem"] == json.loads(json.dumps(fo.CASES[name][0]))
        for key in ("x0", "metrics"):
            for k, v in report[key].items():
                assert stored[name][key][k] == pytest.approx(v, rel=REFERENCE_RTOL, abs=1e-9), (name, k)
        np.testing.assert_allclose(stored[name]["multipliers"], report["multipliers"], atol=1e-8)


@pytest.mark.slow
def test_wing_mass_orbits() -> None:
    """The orbits with 15 g wings (25-30 s each): stored as computed, one stable, one not."""
    orbits = {name: fo.orbit_report(fo.Bird.from_problem(fo.CASES[name][0]), np.array(fo.CASES[name][1]))
              for name in fo.WING_MASS_CASES}
    _assert_current(orbits)
    assert orbits["tail_stable_wing_mass"]["stable"] and not orbits["small_tail_unstable_wing_mass"]["stable"]


# ------------------------------------------------------------------ (f) wings of mass

#: Earth-frame mean external force against the weight over the stored orbit (relative to m g).
MOMENTUM_RTOL = 1e-7


@pytest.mark.parametrize("name", ["tail_stable_wing_mass", "small_tail_unstable_wing_mass"])
def test_the_whole_birds_momentum_balances_over_a_cycle(name: str) -> None:
    """From the stored orbit: the state returns after a period, and the cycle mean of the external
    forces (aerodynamics, tail, body drag) in earth axes is the weight, (0, m g)."""
    b = fo.Bird.from_problem(fo.CASES[name][0])
    stored = json.loads(fo.REFERENCE.read_text(encoding="utf-8"))["cases"][name]
    x0 = np.array([stored["x0"][k] for k in fo.STATE_NAMES])

    def augmented(t: float, z: np.ndarray) -> np.ndarray:
        X, Z, _ = fo.external_loads(b, z[:4], t)
        c, s = math.cos(z[3]), math.sin(z[3])
        return np.concatenate([fo.rhs(t, z[:4], b), [X * c - Z * s, X * s + Z * c]])  # body -> earth axes

    sol = fo.solve_ivp(augmented, (0.0, b.period), np.concatenate([x0, [0.0, 0.0]]), method="DOP853",
                       rtol=fo.RTOL, atol=fo.ATOL)
    assert np.max(np.abs(sol.y[:4, -1] - x0) / fo.state_scale(x0)) < 1e-8
    horizontal, vertical = sol.y[4:, -1] / b.period
    weight = b.mass * b.gravity
    assert abs(horizontal) < MOMENTUM_RTOL * weight and vertical == pytest.approx(weight, rel=MOMENTUM_RTOL)


def test_a_vanishing_wing_mass_gives_the_massless_equations() -> None:
    massless = bird("tail_stable")
    x, t = np.array([15.0, 0.4, -0.8, 0.06]), 0.031
    slopes = []
    for density in (1e-4, 2e-4):  # kg/m^3: a few micrograms a wing
        heavy = dataclasses.replace(massless, wing_density=density)
        change = np.append(fo.rhs(t, x, heavy) - fo.rhs(t, x, massless), fo.power(heavy, x, t) - fo.power(massless, x, t))
        slopes.append(change / density)
    np.testing.assert_allclose(slopes[0], slopes[1], rtol=1e-3, atol=1e-9)  # linear in the mass: no jump at 0
    assert np.max(np.abs(slopes[0])) > 1e-3  # and not nothing


# ------------------------------------------------------------------ (e) energy

@pytest.mark.parametrize("seed", range(4))
def test_actuator_power_is_the_work_on_body_and_air(seed: int) -> None:
    """With the loads at the quarter chord (no section moment): 2 P = X u + Z w + M q + 2 sum d V."""
    rng = np.random.default_rng(seed)
    b = bird("tail_stable", pitch_axis=0.25, cm_ac=0.0, tail=None, root_x=0.03 * rng.standard_normal())
    x = np.array([15.0, 0.0, 0.0, 0.0]) + rng.standard_normal(4) * [2.0, 1.0, 2.0, 0.2]
    t = rng.uniform(0.0, b.period)
    X, Z, M, P = fo.wing_loads(b, x, t)
    drag_free = dataclasses.replace(b, cd0=0.0, cd_max=0.0)
    Xd, Zd, Md, Pd = fo.wing_loads(drag_free, x, t)
    scale = abs(P) + abs(X * x[0]) + abs(Z * x[1])
    assert 2 * Pd == pytest.approx(Xd * x[0] + Zd * x[1] + Md * x[2], abs=ENERGY_RTOL * scale)
    assert 2 * P - (X * x[0] + Z * x[1] + M * x[2]) == pytest.approx(2 * _strip_drag_power(b, x, t), abs=ENERGY_RTOL * scale)


def _strip_drag_power(b: fo.Bird, x: np.ndarray, t: float) -> float:
    """``sum w d V`` of one wing: the power its strips' drag dissipates."""
    u, w, q, _ = x
    phi, phi_dot, theta, _ = fo.root_motion(b, t)
    stream = u - q * (b.root_z - b.y * math.sin(phi))
    plunge = b.y * phi_dot - (w + q * b.root_x) * math.cos(phi)
    alpha = theta + np.arctan2(plunge, stream)
    speed_sq = stream**2 + plunge**2
    drag = 0.5 * b.air_density * speed_sq * b.chord * (b.cd0 + b.cd_max * np.sin(alpha) ** 2)
    return float(np.dot(b.weights, drag * np.sqrt(speed_sq)))


def test_tail_does_work_only_through_its_drag() -> None:
    b = bird("tail_stable")
    x = np.array([14.0, -0.7, 1.3, 0.1])
    X, Z, M = fo.tail_loads(b, x)
    tail = b.tail
    U, W = x[0] - x[2] * tail.z, x[1] + x[2] * tail.x
    cl = tail.slope * (tail.incidence + math.atan2(-W, U))
    drag = 0.5 * b.air_density * (U * U + W * W) * tail.area * (tail.cd0 + cl**2 / (math.pi * tail.aspect_ratio))
    assert X * x[0] + Z * x[1] + M * x[2] == pytest.approx(-drag * math.hypot(U, W), rel=1e-12)


# ------------------------------------------------------------------ the cases as flapocp reads them

@pytest.mark.parametrize("name", list(fo.CASES))
def test_cases_are_problems_flapocp_reads_alike(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each case is a valid problem once free flight exists, with the numbers the oracle flies."""
    from flapocp.spec import parse_problem
    from flapocp.spec import problem as problem_module
    monkeypatch.setattr(problem_module, "LONGITUDINAL_AVAILABLE", True)
    p = parse_problem({"name": name, **fo.CASES[name][0]}, f"{name}.yaml")
    b = bird(name)
    assert (p.flight.model, p.structure.model, p.aero.model) == ("longitudinal", "rigid", "quasi_steady")
    assert p.wing.density == b.wing_density and b.section[0] == pytest.approx(p.wing.density * 0.105 * p.value("wing.thickness"))
    assert b.pitch_inertia == p.value("flight.pitch_inertia") and b.root_x == p.value("flight.wing_root.x")
    assert b.root_z == p.value("flight.wing_root.z") and b.strips == p.aero.strips
    assert b.phase == p.value("kinematics.phase") and b.cm_ac == p.value("aero.cm_ac")
    if b.tail is not None:
        assert b.tail.area == p.value("flight.tail.area") and b.tail.incidence == p.value("flight.tail.incidence")
        assert p.flight.tail.lift_slope is None and b.tail.slope == pytest.approx(2 * math.pi * 2 / 4)
