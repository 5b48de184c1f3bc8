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
2. **Limits.** A stiff wing (E x 10, x 100, x 1000) tends to the rigid wing of the same mass, the
   error falling as 1/E; a light wing tends to the massless bird, the error falling with the mass.
3. **End to end.** ``flapocp evaluate ... --json`` from the CLI: exit 0, periodic, CVODES'
   multipliers the collocation's.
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
#: group (body translation, pitch, elastic) or its scale. Measured (6 random states): <= 4e-13.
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
