"""The unsteady models' ``ode`` keeps the Lagrangian Hessian sparse across strips (issue on speed,
item 3: "a fast unsteady wing") and the cheaper formulation gives the same numbers.

With ``power_model: net`` the smoothed ``max(P, 0)`` and ``|P|`` integrands (of the power models
not asked for) are zero: ``P`` sums every strip's loads, so ``sqrt(P^2 + eps^2)`` coupled every
lag (and induced-angle) state of the wing with every other in the Lagrangian Hessian, and MUMPS'
fronts became dense (docs/performance.md, "A fast unsteady wing"). Nothing reads those averages
(metrics and verification read lift, thrust, drag and the power model's power), so the change is
exact: the tests check the read integrands, the Hessian pattern and the named unsteady problems
against their references in results/.
"""

from __future__ import annotations

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import QUADRATURE_NAMES, build_model
from flapocp.ocp import strategy
from flapocp.ocp.optimal_control import OCP

REFERENCES = Path(__file__).resolve().parents[2] / "results"
#: the issue's bound on metric changes of a cheaper formulation (relative)
METRIC_TOLERANCE = 1.0e-4
FLAGSHIP = "bird_scale_flexible_max_efficiency"


def _problem(model: str, power_model: str = "net", name: str = FLAGSHIP):
    return flapocp.load(name, {"aero.model": model, "power_model": power_model})


def _symbols(model):
    x = ca.SX.sym("x", model.state_count)
    p = ca.SX.sym("p", model.ode.size1_in(1))
    tau = ca.SX.sym("tau")
    return x, p, tau


def _strip_of_state(name: str) -> int | None:
    return int(name.split()[1]) if name.startswith("strip ") else None


@pytest.mark.parametrize("aero_model", ["theodorsen", "finite_span"])
def test_hessian_does_not_couple_strips(aero_model: str) -> None:
    """No second derivative between the aerodynamic states of two different strips."""
    model = build_model(_problem(aero_model))
    x, p, tau = _symbols(model)
    xdot, quad = model.ode(x, p, tau)
    lam = ca.SX.sym("lam", xdot.numel())
    nu = ca.SX.sym("nu", quad.numel())
    hessian = ca.hessian(ca.dot(lam, xdot) + ca.dot(nu, quad), x)[0]
    rows, cols = hessian.sparsity().get_triplet()
    strips = [_strip_of_state(name) for name in model.state_names]
    crossing = [(i, j) for i, j in zip(rows, cols) if strips[i] and strips[j] and strips[i] != strips[j]]
    assert not crossing


@pytest.mark.parametrize("aero_model", ["theodorsen", "finite_span"])
def test_read_integrands_do_not_depend_on_the_power_model(aero_model: str) -> None:
    """``xdot``, lift, thrust, drag and power are the same for every power model, and each power
    model's own integrand is its smoothing of the same ``P``."""
    models = {power: build_model(_problem(aero_model, power)) for power in ("net", "positive", "absolute")}
    rng = np.random.default_rng(3)
    problem = _problem(aero_model)
    p_value = models["net"].parameter_values(problem)
    scale = models["net"].state_scale
    index = {name: i for i, name in enumerate(QUADRATURE_NAMES)}
    for _ in range(5):
        x_value = scale * rng.uniform(-1.0, 1.0, scale.size)
        tau = rng.uniform()
        values = {power: [np.array(v).ravel() for v in m.ode(x_value, p_value, tau)] for power, m in models.items()}
        net_xdot, net_quad = values["net"]
        for power in ("positive", "absolute"):
            np.testing.assert_allclose(values[power][0], net_xdot, rtol=1e-14, atol=1e-12)
            np.testing.assert_allclose(values[power][1][:4], net_quad[:4], rtol=1e-14, atol=1e-12)
        power_value = net_quad[index["power"]]
        positive = values["positive"][1][index["power_positive"]]
        absolute = values["absolute"][1][index["power_absolute"]]
        assert absolute >= abs(power_value)
        assert positive == pytest.approx(0.5 * (power_value + absolute), rel=1e-12)
        # the unread integrands are zero
        assert net_quad[index["power_positive"]] == 0.0 and net_quad[index["power_absolute"]] == 0.0


def _relative_changes(metrics: dict[str, float], reference: dict[str, float]) -> dict[str, float]:
    changes = {}
    for name, value in reference.items():
        if value is None or name not in metrics:
            continue
        floor = 1e-9 if abs(value) < 1e-9 else abs(value)
        changes[name] = abs(metrics[name] - value) / floor
    return changes


def _reference_metrics(name: str) -> dict[str, float]:
    return json.loads((REFERENCES / name / "solution.json").read_text())["metrics"]


def test_garrick_heave_matches_its_reference() -> None:
    """The Garrick case (the evaluate path, one strip) is unchanged to 1e-4 of each metric."""
    solution = OCP(flapocp.load("garrick_heave")).evaluate()
    reference = _reference_metrics("garrick_heave")
    changes = _relative_changes(solution.metrics, reference)
    # mean_lift is 4e-18 N (round-off of a zero); compare it on the force scale instead
    changes.pop("mean_lift")
    assert abs(solution.metrics["mean_lift"]) < 1e-12
    assert max(changes.values()) < METRIC_TOLERANCE, changes


@pytest.mark.slow
def test_unsteady_named_problem_matches_its_reference() -> None:
    """bird_scale_max_efficiency_unsteady (rigid, Theodorsen strips) re-solved as ``flapocp
    check`` does: every metric within 1e-4 (relative) of results/."""
    solution = strategy.solve(flapocp.load("bird_scale_max_efficiency_unsteady"), workers=1, refine=False)
    assert solution.success
    changes = _relative_changes(solution.metrics, _reference_metrics("bird_scale_max_efficiency_unsteady"))
    assert max(changes.values()) < METRIC_TOLERANCE, changes

