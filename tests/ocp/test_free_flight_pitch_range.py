"""``constraints.body_pitch_range: {max: x}`` in a solve of a free-flying bird (issue #28).

The bound is a band (``ocp.pitch_band``): one unknown, the band's mid ``m``, and at every grid
point ``|2 (theta_b(t_i) - m)| <= x``, i.e. the range of the body attitude at the grid points is
at most ``x``. On ``pigeon_free_flight_min_cost`` (level cruise at 10 m/s, minimum cost of
transport) a bound at 70 % of the free optimum's range binds, costs transport and is priced; a
bound above it changes nothing; ``{min}`` and ``{equal}`` (a max - min held up: not smooth) are
refused with exit code 2. The band works under Gauss-Legendre too, whose interval starts are
grid points of their own, and under the spectral-radius rounds, which rebuild the NLP (slow).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import flapocp
from flapocp import OCP
from flapocp.model.dynamics import build_model
from flapocp.ocp.nlp import build_nlp
from flapocp.ocp.pitch_band import AT_POINTS_KEY, EXCESS_KEY
from flapocp.spec import load_problem

LEVEL = "pigeon_free_flight_min_cost"
STABLE = "pigeon_free_flight_stable_min_cost"
#: The bound, as a fraction of the free optimum's range (measured: 3.363e-3 rad free).
TIGHTEN = 0.7
#: The range at the grid points against the bound, relative (IPOPT's tol 1e-8 on rows scaled
#: by 0.1 rad; measured 1.7e-7).
BINDS_RTOL = 1e-6
#: The bound's price d(cost of transport)/d(bound) must be at least this far from zero
#: (measured -3.12 1/rad: loosening the band lowers the cost).
PRICE_FLOOR = 1e-3  # 1/rad
#: What CVODES must confirm: the periodicity defect, and the largest relative defect of the
#: averages (measured 6e-11 and 4.0e-5 with the bound, 6.8e-6 without).
PERIODICITY_TOL = 1e-6
QUADRATURE_TOL = 1e-4
#: Between the grid points the polynomials may pass the band by their interpolation error: the
#: reported (finer sampled) range above the bound, relative to it (measured 8.6e-4).
BETWEEN_POINTS_RTOL = 5e-3
#: An inactive bound leaves the optimum where it was: both solved at tol 1e-10, where the two
#: objectives agree to 4e-14 (at the file's tol 1e-8 the free optimum itself sits 8e-7 off).
UNCHANGED_RTOL = 1e-7
TIGHT_TOL = 1e-10


#: The assembled derivatives against CasADi's own, relative to the largest entry (as
#: tests/ocp/test_derivatives.py).
DERIVATIVE_TOLERANCE = 1e-9


def _largest(matrix: ca.DM) -> float:
    return float(ca.mmax(ca.fabs(matrix))) if matrix.nnz() else 0.0


def _solve(overrides: dict) -> flapocp.Solution:
    """One OCP solve (no multi-start, no 2N check) with its verification."""
    return OCP(load_problem(LEVEL, overrides)).solve()


@pytest.fixture(scope="module")
def free() -> flapocp.Solution:
    """The level-cruise optimum without a pitch-range bound."""
    solution = _solve({})
    assert solution.status == "optimal"
    return solution


def test_a_tight_bound_binds_and_costs_transport(free: flapocp.Solution) -> None:
    bound = TIGHTEN * free.metrics["body_pitch_range"]
    solution = _solve({"constraints.body_pitch_range": {"max": bound}})
    assert solution.status == "optimal" and solution.success
    # the rows bound the range at the grid points: it sits on the bound
    assert solution.verification[AT_POINTS_KEY] == pytest.approx(bound, rel=BINDS_RTOL)
    # between them the polynomials pass it by their interpolation error, which the solution states
    excess = solution.verification[EXCESS_KEY]
    assert excess == pytest.approx(solution.metrics["body_pitch_range"] - bound, abs=1e-15)
    assert 0.0 <= excess <= BETWEEN_POINTS_RTOL * bound
    # it costs transport, and its price says which way
    assert solution.objective["value"] > free.objective["value"] * (1 + 1e-3)
    price = solution.constraint_prices["body_pitch_range.max"]
    assert price["active"] and price["bound"] == bound and price["price"] < -PRICE_FLOOR
    # still level cruise at 10 m/s, confirmed by CVODES and the evaluate path
    assert abs(solution.metrics["climb_rate"]) < 1e-6
    assert solution.metrics["flight_speed"] == pytest.approx(10.0, rel=1e-6)
    assert solution.verification["periodicity_defect"] < PERIODICITY_TOL
    assert solution.verification["quadrature_defect"] < QUADRATURE_TOL
    assert solution.verification["evaluate_mismatch"] < 1e-6


def test_a_loose_bound_leaves_the_optimum_unchanged(free: flapocp.Solution) -> None:
    loose = 1.5 * free.metrics["body_pitch_range"]
    tight_free = _solve({"solver.ipopt.tol": TIGHT_TOL})
    bounded = _solve({"solver.ipopt.tol": TIGHT_TOL, "constraints.body_pitch_range": {"max": loose}})
    assert bounded.status == "optimal" and tight_free.status == "optimal"
    assert bounded.objective["value"] == pytest.approx(tight_free.objective["value"], rel=UNCHANGED_RTOL)
    assert bounded.verification[EXCESS_KEY] < 0  # the whole cycle is inside the band
    assert not bounded.constraint_prices["body_pitch_range.max"]["active"]
    assert AT_POINTS_KEY not in tight_free.verification  # no band without the bound


def test_legendre_bounds_the_interval_starts_too(free: flapocp.Solution) -> None:
    """Gauss-Legendre: the starts are grid points, not collocation points; the band has N (d + 1) rows."""
    bound = TIGHTEN * free.metrics["body_pitch_range"]
    ocp = OCP(load_problem(LEVEL, {"discretization.scheme": "legendre",
                                   "constraints.body_pitch_range": {"max": bound}}))
    solution = ocp.solve()
    assert solution.status == "optimal"
    assert solution.verification[AT_POINTS_KEY] == pytest.approx(bound, rel=BINDS_RTOL)
    nlp = ocp._nlp
    rows = next(r for r in nlp.bounded_rows if r.metric == "body_pitch_range")
    grid = nlp.layout.orbit
    assert rows.count == grid.intervals * (grid.degree + 1)
    assert nlp.layout.band_count == 1 and nlp.layout.size == nlp.v.numel()
    # the starts' rows: the band holds there as well
    x_start, _ = nlp.transcription.states(nlp.layout.orbit_part(solution.warm_start["v"]))
    theta = x_start[:, nlp.model.layout.index("body pitch")]
    assert np.ptp(theta) <= bound * (1 + BINDS_RTOL)


def test_rebound_moves_the_band_without_a_rebuild(free: flapocp.Solution) -> None:
    """The bound is a number outside the graph: a new value re-uses the built NLP."""
    r0 = free.metrics["body_pitch_range"]
    ocp = OCP(load_problem(LEVEL, {"constraints.body_pitch_range": {"max": 2 * r0}}))
    ocp.solve()
    solution = ocp.solve(bounds={"body_pitch_range": {"max": TIGHTEN * r0}})
    assert ocp.builds == 1
    assert solution.verification[AT_POINTS_KEY] == pytest.approx(TIGHTEN * r0, rel=BINDS_RTOL)


def test_the_price_is_the_slope_of_the_optimum(free: flapocp.Solution) -> None:
    """d cost_of_transport / d x from the band rows' multipliers against a central difference of
    two optima at x (1 -+ 1 %) (measured: prices -3.201 and -3.117 1/rad, their difference quotient
    -3.148)."""
    bound = TIGHTEN * free.metrics["body_pitch_range"]
    ocp = OCP(load_problem(LEVEL, {"solver.ipopt.tol": TIGHT_TOL, "constraints.body_pitch_range": {"max": bound}}))
    low, high = (ocp.solve(bounds={"body_pitch_range": {"max": bound * (1 + step)}}) for step in (-0.01, 0.01))
    slope = (high.objective["value"] - low.objective["value"]) / (0.02 * bound)
    prices = [s.constraint_prices["body_pitch_range.max"]["price"] for s in (low, high)]
    assert slope == pytest.approx(0.5 * sum(prices), rel=0.02)


@pytest.mark.parametrize("name, scheme", [(LEVEL, "radau"), (LEVEL, "legendre"), (STABLE, "radau")])
def test_the_band_rows_are_placed_as_casadi_differentiates_them(name: str, scheme: str) -> None:
    """The band's family (ocp.derivatives) gives CasADi's Jacobian and Hessian; with the
    spectral-radius rows its unknown sits before theirs."""
    problem = load_problem(name, {"discretization.intervals": 3, "discretization.scheme": scheme,
                                  "constraints.body_pitch_range": {"max": 0.01}})
    model = build_model(problem)
    nlp = build_nlp(problem, model, free=True)
    assert nlp.band is not None and nlp.band.column == nlp.layout.band_offset
    assert nlp.layout.size == nlp.v.numel() and nlp.lbv.size == nlp.v.numel()
    rng = np.random.default_rng(3)
    v = 0.3 * rng.normal(size=nlp.v.numel())
    v[nlp.layout.decision_offset : nlp.layout.band_offset] = rng.uniform(0.3, 0.9, nlp.layout.band_offset
                                                                        - nlp.layout.decision_offset)
    p, lam = model.parameter_values(problem), rng.normal(size=nlp.constraints.numel())
    g, jac = nlp.derivatives["jac_g"](v, p)
    hess = nlp.derivatives["hess_lag"](v, p, 0.7, lam)
    lam_f, lam_g = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.constraints.numel())
    g_ref, jac_ref, hess_ref = ca.Function("reference", [nlp.v, nlp.p_nlp, lam_f, lam_g], [
        nlp.constraints, ca.jacobian(nlp.constraints, nlp.v),
        ca.triu(ca.hessian(lam_f * nlp.objective + ca.dot(lam_g, nlp.constraints), nlp.v)[0])])(v, p, 0.7, lam)
    assert _largest(g - g_ref) == 0.0
    assert _largest(jac - jac_ref) <= DERIVATIVE_TOLERANCE * _largest(jac_ref)
    assert _largest(hess - hess_ref) <= DERIVATIVE_TOLERANCE * max(_largest(hess_ref), 1.0)
    # the band's column: one entry per band row, nothing in the Hessian
    rows = next(r for r in nlp.bounded_rows if r.metric == "body_pitch_range")
    column = np.array(ca.densify(jac[:, nlp.band.column])).ravel()
    assert np.count_nonzero(column) == rows.count
    assert np.all(column[rows.start : rows.start + rows.count] != 0)
    assert _largest(ca.densify(hess[:, nlp.band.column])) == 0.0
    if name == STABLE:
        assert nlp.stability_rows is not None and nlp.layout.band_offset < nlp.layout.variational_offset


@pytest.mark.parametrize("bound, side", [("{min: 0.001}", "min"), ("{equal: 0.002}", "equal"),
                                         ("{min: 0.001, max: 0.003}", "min")])
def test_a_bound_from_below_is_refused(bound: str, side: str, capsys: pytest.CaptureFixture) -> None:
    from cli_runner import run_main

    code, out, err = run_main(["solve", LEVEL, "--set", f"constraints.body_pitch_range={bound}"], capsys)
    assert code == 2 and out == ""
    assert err.splitlines()[-1] == (
        f"error: problems/{LEVEL}.yaml: constraints.body_pitch_range: a solve bounds this max - min over the cycle "
        f"from above only, not by {{{side}: ...}} (not a smooth constraint) (allowed: {{max: x}})")


def test_a_band_of_no_width_is_refused(capsys: pytest.CaptureFixture) -> None:
    from cli_runner import run_main

    code, out, err = run_main(["solve", LEVEL, "--set", "constraints.body_pitch_range={max: -0.002}"], capsys)
    assert code == 2 and out == ""
    assert err.splitlines()[-1] == (f"error: problems/{LEVEL}.yaml: constraints.body_pitch_range.max: must be > 0, "
                                    "got -0.002 (allowed: (0, inf))")


def test_an_objective_on_the_range_is_refused(capsys: pytest.CaptureFixture) -> None:
    """body_pitch_range is no objective (not among OBJECTIVE_METRICS): one line, exit code 2."""
    from cli_runner import run_main

    code, out, err = run_main(["solve", LEVEL, "--set", "objective={minimize: body_pitch_range}"], capsys)
    assert code == 2 and out == ""
    assert err.splitlines()[-1].startswith(f"error: problems/{LEVEL}.yaml: objective")
    assert "body_pitch_range" in err.splitlines()[-1]


@pytest.mark.slow
def test_the_band_carries_over_into_the_spectral_rounds() -> None:
    """With spectral_radius <= 0.999 the rounds rebuild the NLP: the band's unknown and rows stay."""
    free_stable = OCP(load_problem(STABLE)).solve()
    bound = TIGHTEN * free_stable.metrics["body_pitch_range"]
    ocp = OCP(load_problem(STABLE, {"constraints.body_pitch_range": {"max": bound}}))
    found = ocp.optimize(ocp.problem)
    assert found.nlp.stability_rows is not None and found.nlp.band is not None
    assert found.nlp.layout.band_offset < found.nlp.layout.variational_offset
    solution = ocp.verify(found)
    assert solution.status == "optimal"
    assert solution.verification[AT_POINTS_KEY] <= bound * (1 + BINDS_RTOL)
    assert solution.stability["spectral_radius"] <= 0.999 * (1 + 1e-4)
