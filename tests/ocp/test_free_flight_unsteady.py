"""Free flight under the unsteady strips (``aero.model: theodorsen``, ``finite_span``; docs/theory.md §11.1).

Under ``flight.model: longitudinal`` every strip's lag filter, 3/4-chord wash, added mass and loads
take that strip's own stream ``U_s = u - q z_s`` (a state expression), the lifting line's wake
convects at the span-mean stream, and the body's accelerations ``(u', w', q')`` enter the strips'
added mass (solved with the body's equations, one 3 x 3 system). Checked here:

1. **Plumbing.** With the body frozen at level flight ``(V, 0, 0, 0)`` the free model's aerodynamic
   state rates are the fixed body's at airspeed V to round-off (rigid and flexible wings, both
   models); so are the strip loads, root loads and power of a massless rigid wing once the body's
   accelerations are taken out of its added mass (they are the only difference). With them, the
   coupled accelerations are the fixed point of the body's equations (the 3 x 3 solve is exact),
   and with the wings held level they are those of the closed-form apparent mass of the strips
   joining the body's.
2. **Limits.** A heavy bird of the same weight (mass x, gravity / x, pitch inertia x) flies a
   steady orbit: its wing's mean thrust, power and lift tend as 1/mass to those of the same wing
   with the body frozen at the orbit's mean stream. Low frequency: theodorsen free flight tends to
   quasi_steady free flight (speed, climb, power).
3. **End to end.** ``flapocp evaluate pigeon_free_flight --set aero.model=... --json``: exit 0,
   periodic, CVODES' spectral radius the collocation's.
4. **Energy.** Inviscid strips: the power the wings leave in the air, ``2 <P> - m g <h'>`` less the
   body's and the tail's drag power, is theodorsen's lag deficit (eq. 5.12) summed over the strips
   along the orbit, whose sign-definite part is positive; under finite_span it is positive.
"""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

import flapocp
from flapocp.model.components import assembler, longitudinal
from flapocp.model.dynamics import build_model
from flapocp.model.flight import BODY_STATE_COLUMNS, BODY_STATE_NAMES
from flapocp.spec import load_problem

MODELS = ("theodorsen", "finite_span")
#: The flexible wing of mass of tests/ocp/test_free_flight_flexible.py (15 g a wing).
FLEXIBLE = ["structure.model=flexible", "structure.bending_modes=4", "structure.torsion_modes=2",
            "structure.poisson_ratio=0.3", "structure.damping_ratio=0.02", "structure.youngs_modulus=1e8",
            "wing.density=60", "wing.thickness=0.008"]
#: Airspeed of the frozen body (m/s) and random wing states per comparison.
SPEED = 15.0
STATES = 5
#: Free against fixed body at the frozen level flight, relative to each output's largest entry
#: (measured: 0.0, bit for bit, on the rates, loads and power).
PLUMBING_RTOL = 1e-12


def _problem(model: str, *extra: str) -> flapocp.Problem:
    return load_problem("pigeon_free_flight", [f"aero.model={model}", f"aero.airspeed={SPEED}", *extra])


def _fixed(model: str, *extra: str) -> flapocp.Problem:
    return _problem(model, "flight=null", *extra)


def _states(free, fixed, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, float]:
    """A random wing state of the fixed model, the free model's state with the same wing and the body
    at ``(V, 0, 0, 0)``, and a random phase."""
    x_fixed = fixed.state_scale * rng.uniform(-1, 1, fixed.state_count)
    by_name = dict(zip(fixed.state_names, x_fixed))
    body = {"body u": SPEED, "body w": 0.0, "body pitch rate": 0.0, "body pitch": 0.0}
    x_free = np.array([by_name[n] if n in by_name else body[n] for n in free.state_names])
    return x_free, x_fixed, float(rng.uniform())


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def _wing_rates(model, xdot: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    index = {n: i for i, n in enumerate(model.state_names)}
    return np.array([xdot[index[n]] for n in names])


def _compare(free_problem, fixed_problem, aero_only: bool) -> float:
    """Worst relative difference of the wing's state rates (``aero_only``: the aerodynamic states'),
    loads and power between the free model at the frozen body and the fixed model."""
    free, fixed = build_model(free_problem), build_model(fixed_problem)
    p_free, p_fixed = free.parameter_values(free_problem), fixed.parameter_values(fixed_problem)
    names = tuple(n for n in fixed.state_names if not aero_only or "aero lag" in n or "induced" in n)
    worst = 0.0
    rng = np.random.default_rng(28)
    for _ in range(STATES):
        x_free, x_fixed, tau = _states(free, fixed, rng)
        rates = [_wing_rates(m, np.array(m.ode(x, p, tau)[0]).ravel(), names)
                 for m, x, p in ((free, x_free, p_free), (fixed, x_fixed, p_fixed))]
        worst = max(worst, _relative(*rates))
        if aero_only:
            continue
        out_free, out_fixed = free.outputs(x_free, p_free, tau), fixed.outputs(x_fixed, p_fixed, tau)
        for key in (1, 2, 3, 4, 5, 11):  # root loads, power, lift, thrust, drag, angle of attack
            worst = max(worst, _relative(np.array(out_free[key]).ravel(), np.array(out_fixed[key]).ravel()))
    return worst


@pytest.mark.parametrize("model", MODELS)
def test_a_frozen_body_is_the_fixed_body(model: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """At ``(V, 0, 0, 0)`` the free model's wing is the fixed body's at V: a massless rigid wing
    entirely once the body's accelerations are out of its added mass."""
    monkeypatch.setattr(longitudinal.LongitudinalBody, "added_mass_acceleration",
                        lambda self, par, x, accel, y, root, pitch: (ca.SX.zeros(len(y)), ca.SX.zeros(len(y))))
    assert _compare(_problem(model), _fixed(model), aero_only=False) < PLUMBING_RTOL


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("structure", ["rigid", "flexible"])
def test_the_aerodynamic_states_see_the_fixed_bodys_air(model: str, structure: str) -> None:
    """With the coupling in, the aerodynamic states' rates at the frozen body are still the fixed
    body's (they read no acceleration), rigid and flexible wings of mass alike."""
    extra = FLEXIBLE if structure == "flexible" else ["wing.density=60", "wing.thickness=0.008"]
    assert _compare(_problem(model, *extra), _fixed(model, *extra), aero_only=True) < PLUMBING_RTOL


#: The coupled accelerations fed back as numbers into the uncoupled equations return themselves
#: (measured <= 1e-18 relative, rigid and flexible, both models).
FIXED_POINT_RTOL = 1e-12


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("structure", ["rigid", "flexible"])
def test_the_coupled_accelerations_are_the_fixed_point(model: str, structure: str,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """The body's ``(u', w', q')`` from the 3 x 3 solve, put into the strips' added mass as given
    numbers, give the same body rates (and elastic accelerations) back."""
    extra = FLEXIBLE if structure == "flexible" else []
    problem = _problem(model, *extra)
    coupled = build_model(problem)
    p = coupled.parameter_values(problem)
    rng = np.random.default_rng(5)
    x = coupled.state_scale * rng.uniform(-1, 1, coupled.state_count)
    body = coupled.layout.span("body")
    x[body.start] = SPEED + x[body.start] * 0.1
    xdot = np.array(coupled.ode(x, p, 0.3)[0]).ravel()
    given = ca.DM(xdot[body.start:body.start + 3])
    original = longitudinal.LongitudinalBody.added_mass_acceleration
    monkeypatch.setattr(longitudinal.LongitudinalBody, "added_mass_acceleration",
                        lambda self, par, xb, accel, y, root, pitch: original(self, par, xb, given, y, root, pitch))
    again = np.array(build_model(problem).ode(x, p, 0.3)[0]).ravel()
    assert _relative(again, xdot) < FIXED_POINT_RTOL


#: The body's heave and pitch accelerations with the wings held level against the closed form of the
#: strips' apparent mass joining the body's (relative; measured 1.3e-16 theodorsen, 3.6e-16
#: finite_span; the coupling moves them by 3.7 % and 4.4 % there).
APPARENT_MASS_RTOL = 1e-12


@pytest.mark.parametrize("model", MODELS)
def test_the_air_adds_the_strips_apparent_mass_to_the_body(model: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Wings held level (no flap, no pitch) on a hinge above the centre of mass: the strips' added
    mass makes the body's ``(w', q')`` those of the mass matrix ``[[m + m_A, m_A b a], [m_A b a,
    I + m_A b^2 (1/8 + a^2)]]`` (``m_A = 2 pi rho b^2 semi-span``, Theodorsen's ``a``) under the
    loads without it: the sign and size of the coupling, independently of the assembler's solve."""
    problem = _problem(model, "kinematics.flap_amplitude=0", "kinematics.pitch_amplitude=0",
                       "kinematics.pitch_mean=0", "flight.wing_root.x=0")
    coupled = build_model(problem)
    p = coupled.parameter_values(problem)
    body = coupled.layout.span("body")
    rng = np.random.default_rng(7)
    x = coupled.state_scale * rng.uniform(-1, 1, coupled.state_count)
    x[body.start] = SPEED
    with_air = np.array(coupled.ode(x, p, 0.2)[0]).ravel()[body.start:body.start + 3]
    original = longitudinal.LongitudinalBody.added_mass_acceleration  # its velocity terms stay
    monkeypatch.setattr(longitudinal.LongitudinalBody, "added_mass_acceleration",
                        lambda self, par, xb, accel, y, root, pitch: original(self, par, xb, ca.DM.zeros(3), y, root,
                                                                              pitch))
    without = np.array(build_model(problem).ode(x, p, 0.2)[0]).ravel()[body.start:body.start + 3]
    wing, flight = problem.wing, problem.flight
    b, a = wing.chord / 2, 2 * wing.pitch_axis - 1
    m_air = 2 * np.pi * problem.value("aero.air_density") * b**2 * wing.semi_span
    inertia = problem.value("flight.pitch_inertia")
    matrix = np.array([[flight.mass + m_air, m_air * b * a], [m_air * b * a, inertia + m_air * b**2 * (0.125 + a**2)]])
    expected = np.linalg.solve(matrix, [flight.mass * without[1], inertia * without[2]])
    assert with_air[0] == pytest.approx(without[0], rel=APPARENT_MASS_RTOL)
    assert _relative(with_air[1:], expected) < APPARENT_MASS_RTOL


# ------------------------------------------------------------------ 2. limits

#: The pigeon's weight (N), kept as the mass grows (gravity = weight / mass).
WEIGHT = 0.4 * 9.81
#: Masses of the heavy birds (kg); the pitch inertia grows with them (3e-3 kg m^2 at 0.4 kg).
HEAVY_MASSES = (4.0, 40.0, 400.0)
#: The wing's means against the frozen body's at the orbit's mean stream, at 400 kg (relative), and
#: the least fall per decade of mass. Measured: thrust 1.06e-2, 1.05e-3, 1.05e-4; power 6.1e-3,
#: 6.2e-4, 6.2e-5; lift 7.4e-4, 7.8e-5, 7.9e-6 (9.5-10.1x per decade: 1/mass).
HEAVY_RTOL = 3e-4
HEAVY_FALL = 8.0
#: CVODES tolerances and periods of the frozen body's wing orbit (its lag states settle in ~1 period).
FROZEN_PERIODS = 12


def _frozen_body_means(problem: flapocp.Problem, u: float, w: float,
                       monkeypatch: pytest.MonkeyPatch) -> dict[str, float]:
    """The wing's cycle means (lift, thrust, drag, power) with the body frozen at ``(u, w, 0, 0)``
    (no acceleration in its added mass), its wing states integrated by CVODES until periodic."""
    original = longitudinal.LongitudinalBody.added_mass_acceleration
    with monkeypatch.context() as patch:
        patch.setattr(longitudinal.LongitudinalBody, "added_mass_acceleration",
                      lambda self, par, xb, accel, y, root, pitch: original(self, par, xb, ca.DM.zeros(3), y, root,
                                                                            pitch))
        model = build_model(problem)
    body = model.layout.span("body")
    wing = [i for i in range(model.state_count) if not body.start <= i < body.stop]
    x_wing, tau = ca.SX.sym("x_wing", len(wing)), ca.SX.sym("tau")
    full = [ca.SX(0)] * model.state_count
    for k, i in enumerate(wing):
        full[i] = x_wing[k]
    full[body.start], full[body.start + 1] = ca.SX(u), ca.SX(w)
    xdot, quad = model.ode(ca.vertcat(*full), model.parameter_values(problem), tau)
    frequency = problem.value("kinematics.frequency")
    dae = {"x": ca.vertcat(x_wing, ca.SX.sym("means", 4)), "t": tau,
           "ode": ca.vertcat(ca.vertcat(*[xdot[i] for i in wing]) / frequency, quad[:4])}
    step = ca.integrator("frozen", "cvodes", dae, 0.0, 1.0, {"abstol": 1e-12, "reltol": 1e-11})
    x = np.zeros(len(wing) + 4)
    for _ in range(FROZEN_PERIODS):
        x = np.array(step(x0=np.concatenate([x[:len(wing)], np.zeros(4)]))["xf"]).ravel()
    return dict(zip(("lift", "thrust", "drag", "power"), x[len(wing):]))


def test_a_heavy_bird_flies_its_wing_through_a_steady_stream(monkeypatch: pytest.MonkeyPatch) -> None:
    """Mass and pitch inertia x 10, 100, 1000 at the pigeon's weight (theodorsen): the body's motion
    over a wingbeat vanishes as 1/mass, and the wing's mean thrust, power and lift tend to the
    frozen body's at the orbit's mean ``(u, w)`` (with ``w = 0`` the fixed body, test 1) as 1/mass."""
    errors = []
    for mass in HEAVY_MASSES:
        problem = _problem("theodorsen", f"flight.gravity={WEIGHT / mass}", f"flight.mass={mass}",
                           f"flight.pitch_inertia={mass * 0.0075}")
        solution = flapocp.evaluate(problem)
        assert solution.success
        orbit = solution.sample(201)
        frozen = _frozen_body_means(problem, float(np.mean(orbit["u"][:-1])), float(np.mean(orbit["w"][:-1])),
                                    monkeypatch)
        errors.append([abs(solution.metrics[f"mean_{k}"] / frozen[k] - 1) for k in ("thrust", "power", "lift")])
    errors = np.array(errors)
    assert np.all(errors[-1] < HEAVY_RTOL), errors
    assert np.all(errors[:-1] / errors[1:] > HEAVY_FALL), errors


#: Wingbeat frequencies (Hz) of the low-frequency limit (reduced frequency 0.12 and 0.010).
FREQUENCIES = (6.0, 0.5)
#: theodorsen against quasi_steady free flight at the lower frequency (relative), and the least
#: fall of the difference between the two. Measured at 6 / 2 / 1 / 0.5 Hz: flight speed 6.0e-2 /
#: 1.0e-2 / 5.1e-3 / 2.7e-3, climb rate 0.62 / 0.11 / 1.5e-2 / 2.6e-3, power 0.15 / 8.4e-2 / 2.7e-2 /
#: 4.8e-4. Slower wingbeats approach the phugoid (period ~4.5 s at 14 m/s): at 0.25 Hz the body
#: pitches through 1.28 rad and its own pitch rate, whose 3/4-chord wash and added mass the
#: quasi-steady strips lack (§4: no pitch-rate term), parts them again (5.6e-3, 5.0e-3, 1.0e-2).
LOW_FREQUENCY_RTOL = 1.5e-2
LOW_FREQUENCY_FALL = 10.0


def test_low_frequency_free_flight_is_quasi_steady() -> None:
    """As the wingbeat slows, theodorsen's free flight tends to the quasi-steady strips' one."""
    differences = []
    for frequency in FREQUENCIES:
        metrics = {m: flapocp.evaluate(load_problem("pigeon_free_flight", [f"aero.model={m}",
                                                                           f"kinematics.frequency={frequency}"])).metrics
                   for m in ("quasi_steady", "theodorsen")}
        differences.append([abs(metrics["theodorsen"][k] / metrics["quasi_steady"][k] - 1)
                            for k in ("flight_speed", "climb_rate", "mean_power")])
    differences = np.array(differences)
    assert np.all(differences[-1] < LOW_FREQUENCY_RTOL), differences
    assert np.all(differences[0] / differences[-1] > LOW_FREQUENCY_FALL), differences


# ------------------------------------------------------------------ 3. end to end

#: CVODES' re-simulation: periodicity defect, and its spectral radius against the collocation's.
DEFECT_TOL = 1e-6
SPECTRAL_TOL = 1e-8


@pytest.mark.parametrize("model", MODELS)
def test_cli_evaluate_json(model: str, capsys: pytest.CaptureFixture) -> None:
    """``flapocp evaluate pigeon_free_flight --set aero.model=... --json``: exit 0, periodic, verified."""
    from cli_runner import run_main

    code, out, _ = run_main(["evaluate", "pigeon_free_flight", "--set", f"aero.model={model}", "--json"], capsys)
    assert code == 0
    document = json.loads(out)
    assert document["status"] == "converged" and document["metrics_verified"]
    assert document["verification"]["periodicity_defect"] < DEFECT_TOL
    stability = document["stability"]
    assert abs(stability["spectral_radius"] - stability["spectral_radius_check"]) < SPECTRAL_TOL
    assert document["metrics"]["flight_speed"] > 0


#: A solve of the theodorsen bird: minimum power with the frequency free in [5.5, 6.5] Hz. Measured:
#: optimal in 6 iterations at the 5.5 Hz bound, 5.729 W a wing (7.001 at 6 Hz), 15.42 m/s, climbing
#: 0.155 m/s; finite_span the same way 3.989 W at 5.5 Hz (4 iterations).
SOLVE_FREQUENCY_MIN = 5.5


def test_solve_with_a_free_frequency() -> None:
    """The NLP differentiates the coupled added-mass solve like any other graph: optimal, verified."""
    problem = load_problem("pigeon_free_flight", ["aero.model=theodorsen", "objective={minimize: mean_power}",
                                                  f"kinematics.frequency={{min: {SOLVE_FREQUENCY_MIN}, max: 6.5, "
                                                  "guess: 6.0}"])
    solution = flapocp.solve(problem)
    assert solution.success and solution.metrics_verified
    assert solution.variables["kinematics.frequency"] == pytest.approx(SOLVE_FREQUENCY_MIN, abs=1e-4)


# ------------------------------------------------------------------ 4. energy

#: Inviscid strips: no stall, no profile drag, no moment at the aerodynamic centre.
INVISCID = ["aero.stall_angle=1.5707963267948966", "aero.cd0=0", "aero.cd_max=0", "aero.cm_ac=0"]
#: Samples of the orbit for the strips' energy audit (the collocation polynomials, sampled).
AUDIT_SAMPLES = 2001
#: The air's share from the body's balance against the strips' lag deficit (5.12), relative.
#: Measured 1.0e-7 (before the added mass took the rate of the angle to the stream: 12.9 %).
AUDIT_RTOL = 1e-6


def _lag_audit(problem: flapocp.Problem, solution: flapocp.Solution) -> tuple[float, float]:
    """Along the orbit: ``2 sum_s w_s rho <sigma kappa Gamma_e (W - W_e)>`` (eq. 5.12, inviscid:
    ``Gamma_e = a0 b U_s z_e``, ``W - W_e = U_s (z - z_e)``) and its part ``2 sum_s w_s rho a0 b
    <sigma kappa U_s^2 [sum A e^2 - (sum A e)^2]>`` (eq. 5.14, ``>= 0``), from the model's own strip
    quantities (filter input ``z``, filter speed, stream) and the orbit's lag states."""
    captured = {}
    original = assembler._functions

    def spy(sym, xdot, root, wing_loads, loads, coeffs, components):
        captured.update(sym=sym, loads=loads, coeffs=coeffs, aero=components.aero)
        return original(sym, xdot, root, wing_loads, loads, coeffs, components)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(assembler, "_functions", spy)
        model = build_model(problem)
    sym, detail, aero = captured["sym"], captured["loads"].detail, captured["aero"]
    gains, stream = np.array(aero.approx.gains), captured["coeffs"].airspeed
    lag = ca.reshape(sym.aero[:aero.lag_count()], aero.approx.states, -1).T  # strips x lag states
    z = detail.filter_input
    lagged = (1 - gains.sum()) * z + ca.mtimes(lag, ca.DM(gains))
    deficits = ca.repmat(z, 1, gains.size) - lag  # e_i
    spread = ca.mtimes(deficits**2, ca.DM(gains)) - ca.mtimes(deficits, ca.DM(gains))**2
    factor = 2 * problem.value("aero.air_density") * problem.value("aero.lift_slope") * problem.wing.chord / 2
    weights = ca.DM(aero.strip_points()[1])
    weighted = factor * detail.filter_speed * stream**2
    audit = ca.Function("audit", [sym.x, sym.p, sym.tau], [ca.dot(weights, weighted * lagged * (z - lagged)),
                                                            ca.dot(weights, weighted * spread)])
    orbit = solution.sample(AUDIT_SAMPLES)
    columns = dict(zip(BODY_STATE_NAMES, BODY_STATE_COLUMNS))
    states = np.array([orbit[columns.get(n, n.replace(" ", "_"))] for n in model.state_names])
    p = model.parameter_values(problem)
    values = np.array([[float(v) for v in audit(states[:, k], p, orbit["tau"][k])] for k in range(AUDIT_SAMPLES - 1)])
    return tuple(values.mean(axis=0))


def _air_share(aero_model: str) -> tuple:
    """The inviscid pigeon's orbit under ``aero_model``: (problem, solution, the wings' power 2<P>,
    what they leave in the air: 2<P> minus the climb's m g <h'> and the body's and tail's drag power)."""
    problem = load_problem("pigeon_free_flight", [f"aero.model={aero_model}", *INVISCID])
    solution = flapocp.evaluate(problem)
    assert solution.success
    metrics = solution.metrics
    wings = 2 * metrics["mean_power"]
    air = wings - problem.flight.mass * problem.flight.gravity * metrics["climb_rate"] - metrics["efficiency"] * wings
    return problem, solution, wings, air


def test_inviscid_wings_leave_the_lag_deficit_in_the_air() -> None:
    """Over the periodic orbit the body's energy is periodic, so the wings' power ``2 <P>`` is the
    climb ``m g <h'>``, the body's and the tail's drag power (the metric efficiency's numerator) and
    what the wings leave in the air; for inviscid theodorsen strips that is eq. (5.12) strip by strip,
    whose sign-definite part (5.14) is positive (the free body's ``U_s U_s'`` remainder is the rest)."""
    problem, solution, wings, air = _air_share("theodorsen")
    deficit, definite = _lag_audit(problem, solution)
    assert deficit == pytest.approx(air, rel=AUDIT_RTOL)
    assert definite > 0


#: The air's share of the wings' power under finite_span, at least (the induced loss joins it).
WAKE_SHARE_MIN = 0.1


def test_inviscid_finite_span_wings_leave_energy_in_the_air() -> None:
    """Under finite_span the induced part is not sign-definite (§5.4); on the pigeon's orbit the air's
    share is positive (measured 0.76 of the wings' power)."""
    _, _, wings, air = _air_share("finite_span")
    assert air / wings > WAKE_SHARE_MIN
