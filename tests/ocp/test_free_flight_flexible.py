"""A flexible wing of mass on a free-flying body (flight.model: longitudinal, docs/theory.md §11.2).

The wing's elastic accelerations couple with the body's: flapocp solves them together (the
elastic rows gain the body frame's forces, the body's momentum the elastic ``S_z''``, ``P''``).
Checked here:

1. **Lagrange's equations, written independently.** The whole bird's Lagrangian by direct
   quadrature over mass elements (Gauss points along the span, two chordwise point masses per
   section matching the plate's m, m x_ec and I_p; the elements in the longitudinal plane at
   ``r_x = x_r - x_c``, ``r_z = z_r - y sin(phi) - d cos(phi)``, ``d = w(y) + x_c theta(y)``; the
   body's earth-frame position and attitude, the elastic coordinates shared by the symmetric pair,
   the root motion prescribed), its equations by CasADi's AD of that expression, the structure's
   own relative kinetic energy (the section model's) in place of the elements' relative one. In
   vacuum (``air_density = 0``: only gravity, stiffness and damping) flapocp's ``(u', w', q',
   q_e'')`` and root actuator loads must be the Lagrangian's; in air (no tail, no body drag) the
   generalised force the Lagrangian needs on the body's translation must be the wings' lift and
   thrust (flapocp's own outputs): the whole bird's linear momentum balances.
2. **Limits.** A stiff wing (E = 1e9, 1e10) tends to the rigid wing of the same mass, the error
   falling as 1/E; a light wing (6, 0.6, 0.06 kg/m^3) changes the body linearly in its mass.
3. **End to end.** ``flapocp evaluate ... --json`` from the CLI: exit 0, periodic, CVODES'
   multipliers the collocation's; ``solve`` with a free frequency; the named problem
   ``pigeon_flexible_free_flight`` built as its header says (its reference: tests/studies/test_check.py).
"""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import build_model
from flapocp.model.structure import gauss_points, shape_functions
from flapocp.spec import load_problem

#: The flexible pigeon wing of problems/pigeon_flexible_cruise_min_power.yaml (E fixed at its guess),
#: 15 g a wing (60 kg/m^3 of the 8 mm plate), on the bird of problems/pigeon_free_flight.yaml.
FLEXIBLE = ["structure.model=flexible", "structure.bending_modes=4", "structure.torsion_modes=2",
            "structure.poisson_ratio=0.3", "structure.damping_ratio=0.02", "structure.youngs_modulus=1e8",
            "wing.density=60", "wing.thickness=0.008"]
#: Gauss points along the span of the test's own quadrature (the mode shapes are smooth: 96 points
#: integrate them to rounding, as the structure's own matrices).
SPAN_POINTS = 96
#: flapocp's accelerations against Lagrange's, relative to the largest of the Lagrangian's in each
#: group (body translation, pitch, elastic), and the root loads to the largest. Measured (6 random
#: states): 7.8e-15, 2.6e-14, 4.5e-15, root loads 7.9e-15; in air the translation force 2.6e-14.
#: The elastic rows without the frame forces (the fixed-body equations) miss by 5.9e-2, 9.4e-2 to
#: 0.58 and 1.1e-3 to 2.4e-2 (measured on the first three states): the check sees the coupling.
LAGRANGE_RTOL = 1e-6
#: Random states: u, w, q, theta_b about level flight; elastic amplitudes and rates.
STATES = 6


def _problem(*extra: str) -> flapocp.Problem:
    return load_problem("pigeon_free_flight", FLEXIBLE + list(extra))


# ------------------------------------------------------------------ 1. Lagrange's equations

def _lagrangian(problem: flapocp.Problem) -> tuple[ca.Function, int]:
    """``(H, f)`` of the whole bird's Lagrange equations ``H Q'' = f`` over ``Q = (X, Z, theta_b, q_e,
    phi, theta_root)`` (earth-frame position of the body's O, x forward, z up), with no external
    force but gravity; and the elastic count. Written from the geometry alone (module docstring)."""
    wing, structure, flight = problem.wing, problem.structure, problem.flight
    nb, nt = structure.bending_modes, structure.torsion_modes
    n_e, b, c, t = nb + nt, wing.semi_span, wing.chord, float(wing.thickness)
    m = wing.density * c * t  # kg/m, the plate
    x_ec = (wing.mass_axis - wing.pitch_axis) * c
    i_p = m * (c**2 + t**2) / 12 + m * x_ec**2
    spread = np.sqrt(i_p / m - x_ec**2)  # two point masses m/2 at x_ec +- spread: m, m x_ec, I_p
    y, w = gauss_points(SPAN_POINTS, b)
    shapes = shape_functions(y, b, nb, nt, "flap")
    bend, twist = shapes.plunge[2:2 + nb], shapes.pitch[2 + nb:]
    big_q, big_qd = ca.SX.sym("Q", 5 + n_e), ca.SX.sym("Qd", 5 + n_e)
    x_o, z_o, theta_b, q_e, phi, theta_r = (big_q[0], big_q[1], big_q[2], big_q[3:3 + n_e], big_q[3 + n_e],
                                            big_q[4 + n_e])
    deflection = ca.mtimes(ca.DM(bend).T, q_e[:nb])  # w(y), down
    pitch = theta_r + ca.mtimes(ca.DM(twist).T, q_e[nb:])  # theta(y)
    plunge = ca.DM(y) * phi + deflection  # the section model's xi
    root_x, root_z = flight.wing_root.x, flight.wing_root.z
    kinetic, gravity_height = 0, 0
    cos_b, sin_b = ca.cos(theta_b), ca.sin(theta_b)
    for x_c in (x_ec - spread, x_ec + spread):
        dm = 0.5 * m * ca.DM(w)
        r_x = root_x - x_c
        r_z = root_z - ca.DM(y) * ca.sin(phi) - (deflection + x_c * pitch) * ca.cos(phi)
        earth_x, earth_z = x_o + cos_b * r_x - sin_b * r_z, z_o + sin_b * r_x + cos_b * r_z
        vx, vz = ca.jtimes(earth_x, big_q, big_qd), ca.jtimes(earth_z, big_q, big_qd)
        relative = ca.jtimes(r_z, big_q, big_qd)  # the element's own longitudinal motion in body axes
        section = ca.jtimes(plunge + x_c * pitch, big_q, big_qd)  # the section model's
        kinetic += ca.dot(dm, vx**2 + vz**2 - relative**2 + section**2)  # a half of both wings
        gravity_height += ca.dot(dm, earth_z)
    body_mass = flight.mass - 2 * m * b
    stiffness = _matrices(problem)[0]
    lagrangian = (0.5 * body_mass * (big_qd[0]**2 + big_qd[1]**2) + 0.5 * flight.pitch_inertia * big_qd[2]**2
                  + kinetic - flight.gravity * (body_mass * z_o + 2 * gravity_height)
                  - ca.bilin(ca.DM(stiffness), q_e, q_e))
    momentum = ca.gradient(lagrangian, big_qd)
    mass_matrix = ca.jacobian(momentum, big_qd)
    rest = ca.jtimes(momentum, big_q, big_qd) - ca.gradient(lagrangian, big_q)
    return ca.Function("lagrange", [big_q, big_qd], [mass_matrix, -rest]), n_e


def _matrices(problem: flapocp.Problem) -> tuple[np.ndarray, np.ndarray]:
    """One wing's stiffness and damping at the problem's E (reference thickness): the elastic forces fed in."""
    from flapocp.model.dynamics import components_of

    mats = components_of(problem).structure.matrices
    youngs = float(problem.structure.youngs_modulus)
    return youngs * mats.stiffness_per_e, np.sqrt(youngs) * mats.damping_per_sqrt_e


def _random_state(rng: np.random.Generator, n_e: int) -> tuple[np.ndarray, float]:
    amplitude = np.r_[np.full(4, 0.01), np.full(n_e - 4, 0.03)]
    q_e = amplitude * rng.standard_normal(n_e)
    body = np.array([15.0, 0.0, 0.0, 0.0]) + rng.standard_normal(4) * [2.0, 1.0, 2.0, 0.2]
    return np.concatenate([q_e, 2 * np.pi * 6.0 * q_e[::-1] * rng.standard_normal(n_e), body]), rng.uniform()


def _model_and_lagrange(problem: flapocp.Problem, x: np.ndarray, tau: float, density: float) -> dict:
    """flapocp's ``(u', w', q', q_e'')`` and root loads at ``(x, tau)`` (air density ``density``), and
    the Lagrangian's generalised forces on ``(X, Z, theta_b, q_e, phi, theta_root)`` that give them."""
    model = build_model(problem)
    p = model.parameter_values(problem)
    p[model.parameters.index("aero.air_density")] = density
    xdot = np.array(model.ode(x, p, tau)[0]).ravel()
    out = model.outputs(x=x, p=p, tau=tau)
    lagrange, n_e = _lagrangian(problem)
    u, w, q, theta = x[2 * n_e:2 * n_e + 4]
    rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    root, root_rate, root_accel = (np.array(out[k]).ravel() for k in ("root_angles", "root_rates",
                                                                      "root_accelerations"))
    big_q = np.concatenate([[0.0, 0.0, theta], x[:n_e], root])
    big_qd = np.concatenate([rotation @ [u, w], [q], x[n_e:2 * n_e], root_rate])
    # flapocp's accelerations in the Lagrangian's coordinates: (X'', Z'') = R (u' - q w, w' + q u)
    accel_xz = rotation @ (xdot[2 * n_e:2 * n_e + 2] + q * np.array([-w, u]))
    big_qdd = np.concatenate([accel_xz, [xdot[2 * n_e + 2]], xdot[n_e:2 * n_e], root_accel])
    mass_matrix, rhs = (np.array(v) for v in lagrange(big_q, big_qd))
    damping = _matrices(problem)[1]
    forces = mass_matrix @ big_qdd - rhs.ravel()  # what the motion needs, beyond inertia and gravity
    forces[3:3 + n_e] += 2 * damping @ x[n_e:2 * n_e]  # both wings' damping, fed in
    unknown = slice(0, 3 + n_e)
    free = np.linalg.solve(mass_matrix[unknown, unknown], rhs.ravel()[unknown] - 2 * np.r_[0, 0, 0, damping @ x[
        n_e:2 * n_e]] - mass_matrix[unknown, 3 + n_e:] @ root_accel)
    return {"xdot": xdot, "n_e": n_e, "forces": forces, "lagrange_accel": free, "model_accel": big_qdd[unknown],
            "rotation": rotation, "actuator": np.array(out["root_loads"]).ravel(),
            "lift": float(out["lift"]), "thrust": float(out["thrust"]), "drag": float(out["drag"])}


@pytest.mark.parametrize("seed", range(STATES))
def test_vacuum_accelerations_are_lagranges(seed: int) -> None:
    """In vacuum flapocp's body and elastic accelerations solve the independent Lagrangian's
    equations, and its root actuator loads are the Lagrangian's generalised forces on the root."""
    problem = _problem()
    rng = np.random.default_rng(seed)
    x, tau = _random_state(rng, 6)
    got = _model_and_lagrange(problem, x, tau, 0.0)
    n_e, ours, theirs = got["n_e"], got["model_accel"], got["lagrange_accel"]
    for group in (slice(0, 2), slice(2, 3), slice(3, 3 + n_e)):
        scale = np.max(np.abs(theirs[group]))
        np.testing.assert_allclose(ours[group], theirs[group], rtol=0, atol=LAGRANGE_RTOL * scale)
    actuator = got["forces"][3 + n_e:] / 2  # one wing's
    np.testing.assert_allclose(got["actuator"], actuator, rtol=0, atol=LAGRANGE_RTOL * np.max(np.abs(actuator)))


@pytest.mark.parametrize("seed", range(3))
def test_in_air_the_whole_birds_momentum_balances(seed: int) -> None:
    """With air (no tail, no body drag): the force the Lagrangian needs on the body's translation,
    in body axes, is both wings' strip force, 2 (thrust - drag, lift) of flapocp's outputs."""
    problem = _problem("flight.tail=null", "flight.body_drag_area=0")
    x, tau = _random_state(np.random.default_rng(100 + seed), 6)
    got = _model_and_lagrange(problem, x, tau, 1.225)
    body_axes = got["rotation"].T @ got["forces"][:2]
    strips = 2 * np.array([got["thrust"] - got["drag"], got["lift"]])
    np.testing.assert_allclose(body_axes, strips, rtol=0, atol=LAGRANGE_RTOL * np.max(np.abs(strips)))
    assert np.max(np.abs(strips)) > 0.1  # the strips do load the bird (N)


#: Over one period of flapocp's orbit (re-integrated by CVODES from its state at tau = 0) the
#: earth-frame mean of the external forces (both wings' strips, the tail, the body drag) against
#: the weight (0, m g), relative to m g. Measured: 8.5e-9 and 1.6e-8 (pigeon_flexible_free_flight,
#: E = 3e8), 1.8e-8 and 1.6e-8 at E = 1e8 (the rigid wing of 15 g: 5.6e-9, 1.1e-8). The body's
#: momentum without the elastic accelerations (S_z'', P'' of the root motion only) misses by
#: 2.1e-4 and 1.1e-4.
MOMENTUM_RTOL = 1e-6


def test_the_whole_birds_momentum_balances_over_the_orbit() -> None:
    """The whole bird's linear momentum returns after a period, so the cycle mean of the external
    forces in earth axes is the weight: the wing-body forces (frame and elastic) are internal."""
    from flapocp.model.flight import BodyState, TailNumbers, body_drag, tail_loads

    problem = load_problem("pigeon_flexible_free_flight")
    solution = flapocp.evaluate(problem)
    model = build_model(problem)
    p = model.parameter_values(problem)
    x0 = np.array([solution.trajectories[column][0] for column in model.layout.column_names])
    x, t = ca.SX.sym("x", model.state_count), ca.SX.sym("t")
    frequency, rho = problem.value("kinematics.frequency"), problem.value("aero.air_density")
    out = model.outputs(x=x, p=p, tau=t * frequency)
    body = BodyState.of(x[model.layout.span("body")])
    tail = TailNumbers(**{k: problem.value(f"flight.tail.{k}") for k in ("area", "aspect_ratio", "x", "z",
                                                                        "incidence", "cd0")})
    tail_x, tail_z, _ = tail_loads(body, tail, rho)
    drag_x, drag_z = body_drag(body, rho, problem.flight.body_drag_area)
    force_x = 2 * (out["thrust"] - out["drag"]) + tail_x + drag_x
    force_z = 2 * out["lift"] + tail_z + drag_z
    cos, sin = ca.cos(body.theta), ca.sin(body.theta)
    dae = {"x": x, "t": t, "ode": model.ode(x, p, t * frequency)[0],
           "quad": ca.vertcat(force_x * cos - force_z * sin, force_x * sin + force_z * cos)}
    cycle = ca.integrator("momentum", "cvodes", dae, 0.0, 1.0 / frequency, {"abstol": 1e-12, "reltol": 1e-11})(x0=x0)
    assert np.max(np.abs(np.array(cycle["xf"]).ravel() - x0) / model.state_scale) < 1e-4  # the orbit (measured 7.1e-6)
    mean = np.array(cycle["qf"]).ravel() * frequency
    weight = problem.flight.mass * problem.flight.gravity
    np.testing.assert_allclose(mean, [0.0, weight], rtol=0, atol=MOMENTUM_RTOL * weight)


# ------------------------------------------------------------------ 2. limits

#: The body's metrics compared in the limits.
BODY_METRICS = ("flight_speed", "climb_rate", "mean_power", "body_pitch_mean")
#: A stiff wing against the rigid wing of the same mass (15 g), relative error of each metric and
#: absolute error of the body's (``flight``) multipliers, measured on 40 Radau-3 intervals:
#:   E = 1e9:  speed 2.6e-4, climb 8.6e-2, power 3.7e-2, pitch mean 6.1e-2, multipliers 3.8e-4
#:   E = 1e10: speed 1.6e-5, climb 8.6e-3, power 3.7e-3, pitch mean 6.1e-3, multipliers 3.6e-5
#:   E = 1e11: speed 1.4e-6, climb 8.6e-4, power 3.7e-4, pitch mean 6.1e-4, multipliers 3.5e-6 (21 s: not run)
#: The elastic deflection is quasi-static, ~1/E (peak tip deflection 7.6, 0.75, 0.075 mm): the
#: error falls tenfold per decade of E.
STIFF_MODULI = (1e9, 1e10)
#: The least fall of every error from one E to the next (measured 10.0-16.6) and the largest
#: relative error at the stiffer E (measured 8.6e-3, the climb rate).
STIFF_FALL = 5.0
STIFF_RTOL = 2e-2
#: A light wing (E = 1e9) of density 6, 0.6, 0.06 kg/m^3 (1.5 g, 0.15 g, 15 mg a wing): the body's
#: metrics change with the mass, linearly. Measured flight speed 16.394047, 16.472612, 16.480565
#: (changes 7.9e-2, 8.0e-3). The relative changes fall per decade of density by 9.9 (speed), 10.2
#: (climb), 9.9 (power), 5.5 (pitch mean, the least sensitive: 3.3e-4 then 6.0e-5) and 9.9 (the
#: body's multipliers): linear in the mass. The limit,
#: a massless flexible wing, is not the massless rigid bird (16.499428): its quasi-static
#: deflection (8.2 mm at E = 1e9) stays as the mass vanishes.
LIGHT_DENSITIES = (6.0, 0.6, 0.06)
LIGHT_FALL = 4.0


def _flight_multipliers(solution: flapocp.Solution) -> np.ndarray:
    pairs = zip(solution.stability["multipliers"], solution.stability["multiplier_modes"])
    return np.sort_complex(np.array([complex(*m) for m, mode in pairs if mode == "flight"]))


def _body_errors(solution: flapocp.Solution, reference: flapocp.Solution) -> np.ndarray:
    """Relative errors of :data:`BODY_METRICS`, then the multipliers' largest absolute error."""
    assert solution.success and reference.success
    metrics = [abs(solution.metrics[k] / reference.metrics[k] - 1) for k in BODY_METRICS]
    return np.array(metrics + [np.max(np.abs(_flight_multipliers(solution) - _flight_multipliers(reference)))])


def test_a_stiff_wing_tends_to_the_rigid_wing_of_the_same_mass() -> None:
    rigid = flapocp.evaluate(load_problem("pigeon_free_flight", ["wing.density=60", "wing.thickness=0.008"]))
    errors = [_body_errors(flapocp.evaluate(_problem(f"structure.youngs_modulus={e:g}")), rigid) for e in STIFF_MODULI]
    assert np.all(errors[0] > STIFF_FALL * errors[1]), errors
    assert np.all(errors[1][:-1] < STIFF_RTOL), errors
    assert errors[1][-1] < STIFF_RTOL * np.max(np.abs(_flight_multipliers(rigid)))


@pytest.mark.slow  # 16 s: the 15 mg wing's elastic modes are fast (CVODES' verification takes its time)
def test_a_light_wing_changes_the_body_linearly_in_its_mass() -> None:
    solutions = [flapocp.evaluate(_problem("structure.youngs_modulus=1e9", f"wing.density={d:g}"))
                 for d in LIGHT_DENSITIES]
    first, second = _body_errors(solutions[0], solutions[1]), _body_errors(solutions[1], solutions[2])
    assert np.all(first > LIGHT_FALL * second), (first, second)
    assert np.all(first > 0)


# ------------------------------------------------------------------ 3. end to end

#: CVODES' re-simulation of the orbit (periodicity, measured 5.6e-7 at E = 1e8 with 8.4 cm tip
#: deflection) and its spectral radius against the collocation's (measured 1.8e-9).
DEFECT_TOL = 1e-6
SPECTRAL_CHECK_TOL = 1e-6


def test_cli_evaluate_json(capsys: pytest.CaptureFixture) -> None:
    """``flapocp evaluate pigeon_free_flight --set structure.model=flexible ... --json``: exit 0,
    the orbit converged and verified, the elastic modes among the multipliers."""
    from cli_runner import run_main

    sets = [arg for s in FLEXIBLE for arg in ("--set", s)]
    code, out, _ = run_main(["evaluate", "pigeon_free_flight", *sets, "--json"], capsys)
    assert code == 0
    document = json.loads(out)
    assert document["status"] == "converged"
    assert document["verification"]["periodicity_defect"] < DEFECT_TOL
    assert document["verification"]["quadrature_defect"] < DEFECT_TOL
    stability = document["stability"]
    assert stability["spectral_radius_check"] == pytest.approx(stability["spectral_radius"], abs=SPECTRAL_CHECK_TOL)
    assert len(stability["multipliers"]) == 4 + 2 * 6
    assert {"flight", "bending 1", "torsion 1"} <= set(stability["multiplier_modes"])
    assert document["metrics"]["flight_speed"] > 0 and document["metrics"]["peak_tip_deflection"] > 0


def test_solve_with_a_free_variable_works() -> None:
    """solve of the flexible bird with its frequency free (the coupled solve in the NLP's
    derivatives): optimal at the lower bound (less flapping, less power: 7.106 W at 5.5 Hz against
    8.996 W at 6 Hz, measured), verified like any other."""
    problem = _problem("objective={minimize: mean_power}", "kinematics.frequency={min: 5.5, max: 6.5, guess: 6.0}")
    solution = flapocp.solve(problem)
    assert solution.success, solution.status
    assert solution.variables["kinematics.frequency"] == pytest.approx(5.5, rel=1e-5)
    assert solution.verification["evaluate_mismatch"] < 1e-6
    assert solution.verification["periodicity_defect"] < DEFECT_TOL


@pytest.mark.slow  # 8 s
def test_solve_with_a_free_thickness_works() -> None:
    """The thickness free (stiffness ~ t^3 against mass ~ t: the mass factor ``mu`` a symbol of the
    coupled solve): minimum power at the 10 mm bound (measured 7.030 W, tip 1.3 cm; 7.714 W at 8 mm)."""
    problem = load_problem("pigeon_flexible_free_flight", ["objective={minimize: mean_power}",
                                                           "wing.thickness={min: 0.006, max: 0.010, guess: 0.008}"])
    solution = flapocp.solve(problem)
    assert solution.success, solution.status
    assert solution.variables["wing.thickness"] == pytest.approx(0.010, rel=1e-5)
    assert solution.verification["evaluate_mismatch"] < 1e-6
    assert solution.verification["periodicity_defect"] < DEFECT_TOL


# ------------------------------------------------------------------ the named problem

def test_the_named_problem_is_pigeon_free_flight_with_the_flexible_wing() -> None:
    """problems/pigeon_flexible_free_flight.yaml: the bird of pigeon_free_flight, the structure block
    and wing mass of pigeon_flexible_cruise_min_power (E fixed at 3e8 Pa)."""
    named = load_problem("pigeon_flexible_free_flight")
    bird, wing = load_problem("pigeon_free_flight"), load_problem("pigeon_flexible_cruise_min_power")
    for path in ("flight.pitch_inertia", "flight.wing_root.x", "flight.wing_root.z", "flight.tail.area",
                 "flight.tail.incidence", "kinematics.frequency", "kinematics.flap_amplitude", "kinematics.phase",
                 "aero.cm_ac", "aero.airspeed", "wing.pitch_axis", "wing.semi_span", "wing.chord"):
        assert named.value(path) == bird.value(path), path
    for path in ("wing.density", "wing.thickness", "wing.mass_axis", "structure.poisson_ratio",
                 "structure.damping_ratio"):
        assert named.value(path) == wing.value(path), path
    assert named.structure.bending_modes == wing.structure.bending_modes == 4
    assert named.structure.torsion_modes == wing.structure.torsion_modes == 2
    assert named.value("structure.youngs_modulus") == 3e8
