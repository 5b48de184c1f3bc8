"""The explicit-averages NLP of a wing without states (``flapocp.ocp.explicit``, issue #14 item 5).

A rigid wing under quasi-steady strips is solved on its cycle averages as explicit quadratures of
the decisions; these tests hold it to the collocation NLP it replaces: the same metrics at the
same variables, the same optimum of every rigid quasi-steady named problem (and of
bird_scale_rigid made an optimisation), exact derivatives, one construction per OCP, the
Solution's verification, and no change for wings with states.
"""

import casadi as ca
import numpy as np
import pytest

import flapocp
import flapocp.ocp.optimal_control as optimal_control
import flapocp.ocp.verify as verify
from flapocp import OCP
from flapocp.model.dynamics import build_model
from flapocp.ocp.explicit import build_explicit_nlp, explicit_applies
from flapocp.spec import load_problem, problem_names

#: The two transcriptions' optima agree to this on every metric (relative; absolute below
#: AGREEMENT_FLOOR) and every variable (relative to its scale) when IPOPT converges to
#: AGREEMENT_IPOPT_TOL. (At the default tol 1e-8 the collocation NLP stops up to 6e-4 short
#: along flat directions - the frequency of bird_scale_min_power_cruise - while the explicit
#: one is within 1.5e-5 of the tol-1e-12 optimum.)
EXPLICIT_AGREEMENT = 1e-6
AGREEMENT_IPOPT_TOL = 1e-11
AGREEMENT_FLOOR = 1e-9
#: At the same variables both transcriptions evaluate the same quadrature: round-off.
SAME_POINT_AGREEMENT = 1e-12
#: Assembled derivatives vs CasADi's own AD of the same NLP, relative to the largest entry.
DERIVATIVE_TOLERANCE = 1e-9
#: A re-solve on the built OCP equals a fresh solve (as tests/api: REUSE_TOLERANCE).
REUSE_TOLERANCE = 1e-7


def _rigid_quasi_steady() -> list[str]:
    """Named problems whose wing has no states (``grep -l "model: rigid" problems/*.yaml``,
    quasi-steady aerodynamics; collocated free kinematics makes the root motion states, free flight
    the body's)."""
    names = []
    for name, _ in problem_names():
        problem = load_problem(name)
        collocated = problem.kinematics.type == "free" and problem.kinematics.representation == "collocated"
        flying = problem.flight is not None and problem.flight.model == "longitudinal"
        if problem.structure.model == "rigid" and problem.aero.model == "quasi_steady" and not (collocated or flying):
            names.append(name)
    return names


RIGID = _rigid_quasi_steady()
WITH_OBJECTIVE = [name for name in RIGID if load_problem(name).objective is not None]
#: bird_scale_rigid as an optimisation: max net thrust over pitch mean and phase, lift >= 0.5 N
BIRD_SCALE_RIGID_OPTIMISED = {
    "objective.maximize": "net_thrust",
    "kinematics.pitch_mean": {"min": -0.2, "max": 0.6, "guess": 0.3},
    "kinematics.phase": {"min": 0.0, "max": 6.28318, "guess": 1.5708},
    "constraints.mean_lift": {"min": 0.5},
}


def _relative(a: float, b: float, floor: float = AGREEMENT_FLOOR) -> float:
    return abs(a - b) / max(abs(a), floor)


def _assert_same_optimum(problem: flapocp.Problem) -> tuple[flapocp.Solution, flapocp.Solution]:
    collocation, explicit = OCP(problem, explicit=False).solve(), OCP(problem).solve()
    assert collocation.status == explicit.status == "optimal"
    for name, value in collocation.metrics.items():
        assert _relative(value, explicit.metrics[name]) <= EXPLICIT_AGREEMENT, name
    for path, box in problem.free_variables().items():
        scale = max(abs(box.min), abs(box.max))
        assert abs(collocation.variables[path] - explicit.variables[path]) <= EXPLICIT_AGREEMENT * scale, path
    return collocation, explicit


def test_the_named_rigid_quasi_steady_problems() -> None:
    assert set(RIGID) == {
        "bird_scale_free_max_efficiency", "bird_scale_max_efficiency", "bird_scale_min_power_cruise",
        "bird_scale_rigid", "pigeon_cruise_min_power", "rigid_seed_max_thrust", "rigid_seed_p2",
    }
    for name in RIGID:
        assert build_model(load_problem(name)).state_count == 0


@pytest.mark.parametrize("name", [n for n in WITH_OBJECTIVE if n != "bird_scale_free_max_efficiency"])
def test_same_optimum_as_collocation(name: str) -> None:
    _assert_same_optimum(load_problem(name, {"solver.ipopt.tol": AGREEMENT_IPOPT_TOL}))


@pytest.mark.slow
def test_same_optimum_as_collocation_free_kinematics() -> None:
    # the one-harmonic start of flapocp.solve is left out: both start from the file's guess
    _assert_same_optimum(load_problem("bird_scale_free_max_efficiency", {"solver.ipopt.tol": AGREEMENT_IPOPT_TOL}))


def test_same_optimum_as_collocation_bird_scale_rigid() -> None:
    problem = load_problem("bird_scale_rigid", {**BIRD_SCALE_RIGID_OPTIMISED, "solver.ipopt.tol": AGREEMENT_IPOPT_TOL})
    collocation, explicit = _assert_same_optimum(problem)
    # the prices of the lift bound agree as well
    assert explicit.constraint_prices and explicit.constraint_prices.keys() == collocation.constraint_prices.keys()
    for label, entry in collocation.constraint_prices.items():
        assert _relative(entry["price"], explicit.constraint_prices[label]["price"], 1e-6) <= 1e-5, label


@pytest.mark.parametrize("name", RIGID)
def test_same_metrics_at_the_same_variables(name: str) -> None:
    # every metric of the explicit NLP at the problem's fixed point / guess against the
    # collocation's periodic orbit there (flapocp evaluate)
    problem = load_problem(name)
    if not problem.free_variables():  # give the NLP one decision, fixed at the file's value
        value = problem.value("kinematics.frequency")
        problem = load_problem(name, {"kinematics.frequency": {"min": value, "max": 2 * value, "guess": value},
                                      "objective.maximize": "efficiency"})
    elif problem.objective is None:
        problem = load_problem(name, {"objective.maximize": "efficiency"})
    model = build_model(problem)
    nlp = build_explicit_nlp(problem, model)
    parameters = model.parameter_values(problem)
    explicit = nlp.metrics(nlp.initial_v(np.zeros(0)), parameters)
    evaluated = OCP(problem).evaluate().metrics
    assert set(explicit) <= set(evaluated)
    for metric, value in explicit.items():
        assert _relative(evaluated[metric], value, 1e-12) <= SAME_POINT_AGREEMENT, metric


DERIVATIVE_CASES = [
    ("bird_scale_max_efficiency", {}),
    ("bird_scale_max_efficiency", {"discretization.scheme": "legendre", "constraints.peak_root_stress": {"max": 3e6}}),
    ("pigeon_cruise_min_power", {}),  # trim rows, positive power
    ("rigid_seed_max_thrust", {}),  # one decision, no constraint
    ("bird_scale_free_max_efficiency", {"discretization.intervals": 8}),  # angle-limit rows, 21 decisions
    # an objective of the decisions alone (no average in the outer functions), a pointwise family
    ("bird_scale_max_efficiency", {"objective.maximize": "strouhal", "constraints.mean_lift": None,
                                   "constraints.net_thrust": None, "constraints.peak_root_stress": {"max": 3e6}}),
]


@pytest.mark.parametrize("name, overrides", DERIVATIVE_CASES)
def test_derivatives_match_casadi(name: str, overrides: dict) -> None:
    problem = load_problem(name, {"discretization.intervals": 6, **overrides})
    model = build_model(problem)
    nlp = build_explicit_nlp(problem, model)
    assert set(nlp.derivatives) == {"jac_g", "hess_lag"}
    rng = np.random.default_rng(2)
    v = rng.uniform(0.3, 0.9, size=nlp.v.numel())
    p = model.parameter_values(problem)
    lam = rng.normal(size=nlp.constraints.numel())
    lam_f, lam_g = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.constraints.numel())
    reference = ca.Function("reference", [nlp.v, nlp.p_nlp, lam_f, lam_g], [
        nlp.constraints, ca.jacobian(nlp.constraints, nlp.v),
        ca.triu(ca.hessian(lam_f * nlp.objective + ca.dot(lam_g, nlp.constraints), nlp.v)[0]),
    ])
    g_ref, jac_ref, hess_ref = (ca.DM(m) for m in reference(v, p, 0.7, lam))
    g, jac = nlp.derivatives["jac_g"](v, p)
    hess = ca.DM(nlp.derivatives["hess_lag"](v, p, 0.7, lam))

    def largest(matrix: ca.DM) -> float:
        return float(ca.mmax(ca.fabs(ca.DM(matrix)))) if ca.DM(matrix).nnz() else 0.0

    assert largest(g - g_ref) <= 1e-14 * max(largest(g_ref), 1.0)
    assert jac.shape == jac_ref.shape and hess.shape == hess_ref.shape
    assert largest(jac - jac_ref) <= DERIVATIVE_TOLERANCE * max(largest(jac_ref), 1.0)
    assert largest(hess - hess_ref) <= DERIVATIVE_TOLERANCE * max(largest(hess_ref), 1.0)


def test_only_the_decisions_and_the_needed_rows() -> None:
    problem = load_problem("bird_scale_free_max_efficiency")
    nlp = build_explicit_nlp(problem, build_model(problem))
    assert nlp.v.numel() == len(problem.free_variables()) == nlp.layout.decision_count
    assert nlp.layout.orbit.size == 0 and nlp.layout.copies == 1
    n, d = problem.discretization.intervals, problem.discretization.degree
    # two angle limits at every collocation point, then lift and net thrust
    assert nlp.constraints.numel() == 2 * n * d + 2
    assert nlp.constraint_labels[-2:] == ["mean_lift >= 0.8 N", "net_thrust >= 0 N"]


def test_constructs_once(monkeypatch: pytest.MonkeyPatch) -> None:
    counts = {"explicit": 0, "collocation": 0}
    real_explicit, real_collocation = optimal_control.build_explicit_nlp, optimal_control.build_nlp

    def counted_explicit(*args, **kwargs):
        counts["explicit"] += 1
        return real_explicit(*args, **kwargs)

    def counted_collocation(problem, model, free=True, **kwargs):
        counts["collocation"] += free  # the square orbit system (free=False) is the evaluate path
        return real_collocation(problem, model, free, **kwargs)

    real_integrator = verify.ca.integrator

    def counted_integrator(*args, **kwargs):
        counts["integrator"] = counts.get("integrator", 0) + 1
        return real_integrator(*args, **kwargs)

    monkeypatch.setattr(optimal_control, "build_explicit_nlp", counted_explicit)
    monkeypatch.setattr(optimal_control, "build_nlp", counted_collocation)
    monkeypatch.setattr(verify.ca, "integrator", counted_integrator)
    ocp = OCP(load_problem("bird_scale_max_efficiency"))
    first = ocp.solve()
    again = ocp.solve(values={"aero.airspeed": 6.5}, bounds={"mean_lift": {"min": 0.7}}, warm_start=first)
    fixed = ocp.solve(values={"kinematics.frequency": 5.0})
    assert first.success and again.success and fixed.success
    # the verification's CVODES integrator too is built once for all three solves
    assert ocp.builds == 1 and counts == {"explicit": 1, "collocation": 0, "integrator": 1}
    assert again.solver["iterations"] < first.solver["iterations"]
    assert "kinematics.frequency" not in fixed.variables
    fresh = OCP(load_problem("bird_scale_max_efficiency", {"aero.airspeed": 6.5, "constraints.mean_lift.min": 0.7})).solve()
    assert _relative(fresh.objective["value"], again.objective["value"]) <= REUSE_TOLERANCE


def test_solve_verifies_and_refines_as_before() -> None:
    solution = flapocp.solve(flapocp.load("bird_scale_max_efficiency"), workers=1)
    verification = solution.verification
    assert solution.success and verification["periodicity_defect"] == 0.0
    # CVODES' adaptive quadrature against the grid's: the grid's quadrature error
    assert verification["quadrature_defect"] < 1e-6
    # the collocation's square orbit system at the optimum (the evaluate path): round-off
    assert verification["evaluate_mismatch"] < SAME_POINT_AGREEMENT
    assert verification["refinement_intervals"] == 80 and verification["refinement_change"] < 1e-3
    assert solution.trajectories["tau"][0] == 0.0 and len(solution.trajectories["power"]) == 40 * 3 + 1
    assert solution.stability["multipliers"] == [] and "kinematics.phase" in solution.variables
    assert len(solution.warm_start["v"]) == len(solution.variables)


def test_an_infeasible_solve_is_reported_at_the_orbit_there() -> None:
    solution = OCP(load_problem("bird_scale_max_efficiency")).solve(bounds={"mean_lift": {"min": 100.0}})
    assert not solution.success and solution.status == "infeasible"
    assert solution.metrics_verified
    assert solution.violations[0].startswith("mean_lift >= 100 N not met")


@pytest.mark.parametrize("name", ["bird_scale_flexible_max_efficiency", "bird_scale_max_efficiency_unsteady",
                                  "garrick_heave"])
def test_wings_with_states_keep_the_collocation(name: str) -> None:
    problem = load_problem(name)
    model = build_model(problem)
    assert model.state_count > 0 and not explicit_applies(model, problem)
    with pytest.raises(ValueError):
        build_explicit_nlp(problem, model)
