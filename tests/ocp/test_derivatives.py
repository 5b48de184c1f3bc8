"""The hand-assembled NLP derivatives (flapocp.ocp.derivatives) equal CasADi's own AD.

At a random point with random multipliers, for every kind of NLP the pipeline builds: the
free flexible flagship (per-interval parameter copies, metric rows), the rigid wing (no
states, quadratures only), the unsteady model (aero-lag states), the square orbit system of
``evaluate``, Legendre collocation, the pointwise root-stress rows and the spectral-radius rows.
"""

import casadi as ca
import numpy as np
import pytest

from flapocp.model.dynamics import build_model
from flapocp.ocp.nlp import build_nlp
from flapocp.spec import load_problem

#: relative to the largest entry: round-off of two evaluation orders of the same expressions
DERIVATIVE_TOLERANCE = 1e-9

CASES = [
    ("bird_scale_flexible_max_efficiency", ["discretization.intervals=4"], True),
    ("bird_scale_flexible_max_efficiency", ["discretization.intervals=3", "discretization.scheme=legendre"], True),
    ("bird_scale_flexible", ["discretization.intervals=3"], False),
    ("bird_scale_max_efficiency", ["discretization.intervals=5"], True),
    ("bird_scale_max_efficiency_unsteady", ["discretization.intervals=3"], True),
    ("bird_scale_flexible_max_efficiency", ["discretization.intervals=3", "constraints.peak_root_stress.max=2e6"], True),
    # the spectral-radius rows: trailing families after the metric rows (variational blocks, bound)
    ("bird_scale_flexible_stable_max_efficiency", ["discretization.intervals=3"], True),
]
#: build_nlp's spectral-radius options by problem: 4 of the 12 modes keep CasADi's own reference
#: Hessian of the variational rows to seconds (all 12: 80 s)
BUILD_OPTIONS = {"bird_scale_flexible_stable_max_efficiency": {"modes": 4, "leading": 2}}


def _largest(matrix: ca.DM) -> float:
    return float(ca.mmax(ca.fabs(matrix))) if matrix.nnz() else 0.0


@pytest.mark.parametrize("name, overrides, free", CASES)
def test_assembled_derivatives_match_casadi(name: str, overrides: list[str], free: bool) -> None:
    problem = load_problem(name, overrides)
    model = build_model(problem)
    nlp = build_nlp(problem, model, free=free, **BUILD_OPTIONS.get(name, {}))
    assert set(nlp.derivatives) == {"jac_g", "hess_lag"}
    rng = np.random.default_rng(1)
    v = 0.3 * rng.normal(size=nlp.v.numel())
    v[nlp.layout.decision_offset :] = rng.uniform(0.3, 0.9, size=nlp.v.numel() - nlp.layout.decision_offset)
    p = model.parameter_values(problem)
    lam = rng.normal(size=nlp.constraints.numel())
    g, jac = nlp.derivatives["jac_g"](v, p)
    hess = nlp.derivatives["hess_lag"](v, p, 0.7, lam)
    lam_f, lam_g = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.constraints.numel())
    reference = ca.Function("reference", [nlp.v, nlp.p_nlp, lam_f, lam_g], [
        nlp.constraints,
        ca.jacobian(nlp.constraints, nlp.v),
        ca.triu(ca.hessian(lam_f * nlp.objective + ca.dot(lam_g, nlp.constraints), nlp.v)[0]),
    ])
    g_ref, jac_ref, hess_ref = reference(v, p, 0.7, lam)
    assert _largest(g - g_ref) == 0.0
    assert jac.shape == jac_ref.shape and hess.shape == hess_ref.shape
    assert _largest(jac - jac_ref) <= DERIVATIVE_TOLERANCE * _largest(jac_ref)
    assert _largest(hess - hess_ref) <= DERIVATIVE_TOLERANCE * max(_largest(hess_ref), 1.0)
    # the assembled pattern has no structural entry that CasADi's lacks beyond round-off zeros
    assert jac.sparsity().nnz() <= jac_ref.sparsity().nnz() + jac.size1()


# ------------------------------------------------------------------ solver.threads

#: (problem, overrides, NLP builder): the collocation NLP with its spectral-radius rows, and an
#: explicit-averages NLP (a rigid quasi-steady wing: ocp.explicit)
THREAD_CASES = [
    ("bird_scale_flexible_stable_max_efficiency", ["discretization.intervals=6"], "collocation"),
    ("bird_scale_max_efficiency", ["discretization.intervals=7"], "explicit"),  # 7 intervals on 3 threads
]


def _called_classes(function: ca.Function) -> set[str]:
    """The classes of the Functions an MX Function calls, through nested MX Functions (CasADi wraps
    a ThreadMap whose intervals do not divide among the threads in one)."""
    called = [function.instruction_MX(k).which_function()
              for k in range(function.n_instructions()) if function.instruction_MX(k).is_call()]
    return {f.class_name() for f in called}.union(*(_called_classes(f) for f in called if f.class_name() == "MXFunction"))


@pytest.mark.parametrize("name, overrides, builder", THREAD_CASES)
def test_threads_give_the_serial_derivatives_bit_for_bit(name: str, overrides: list[str], builder: str) -> None:
    """``solver.threads: 3`` maps the interval functions on threads (CasADi's ThreadMap) and the
    NLP's constraints, Jacobian and Hessian equal the serial ones exactly."""
    from flapocp.ocp.explicit import build_explicit_nlp

    values = []
    for threads in (1, 3):
        problem = load_problem(name, [*overrides, f"solver.threads={threads}"])
        model = build_model(problem)
        nlp = build_nlp(problem, model, **BUILD_OPTIONS.get(name, {})) if builder == "collocation" \
            else build_explicit_nlp(problem, model)
        rng = np.random.default_rng(2)
        v = rng.uniform(0.3, 0.9, size=nlp.v.numel())
        lam = rng.normal(size=nlp.constraints.numel())
        p = model.parameter_values(problem)
        values.append([*nlp.derivatives["jac_g"](v, p), nlp.derivatives["hess_lag"](v, p, 0.7, lam)])
        for function in nlp.derivatives.values():
            assert ("ThreadMap" in _called_classes(function)) == (threads > 1)
    for serial, threaded in zip(*values):
        assert serial.sparsity() == threaded.sparsity()
        assert np.array_equal(np.array(serial.nonzeros()), np.array(threaded.nonzeros()))
