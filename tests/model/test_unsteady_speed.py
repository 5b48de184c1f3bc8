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


# ------------------------------------------------------------------ aero.lag_nodes


def test_lag_nodes_at_the_strips_are_the_strip_model() -> None:
    """The node path with the strips as nodes (identity interpolation) is the strip model."""
    from flapocp.model.aero import AeroCoefficients
    from flapocp.model.theodorsen_function import rational_approximation
    from flapocp.model.unsteady import LagNodes, lagrange_matrix, unsteady_loads

    strips, approx = 4, rational_approximation(2)
    rng = np.random.default_rng(1)
    plunge_rate, pitch, pitch_rate = (ca.DM(rng.normal(size=strips)) for _ in range(3))
    lag = ca.DM(rng.normal(size=2 * strips) * 0.1)
    coeffs = AeroCoefficients(air_density=1.2, airspeed=6.0, stall_angle=0.7, lift_slope=2 * np.pi, cd0=0.02,
                              cd_max=1.0, cm_ac=0.0, quarter_chord_offset=0.0, chord=0.12)
    y = np.linspace(0.1, 0.4, strips)
    plain = unsteady_loads(plunge_rate, pitch, pitch_rate, lag, coeffs, approx, -0.5)
    nodes = LagNodes(filter_input=plain.filter_input, interpolation=lagrange_matrix(y, y), speed=plain.filter_speed)
    noded = unsteady_loads(plunge_rate, pitch, pitch_rate, lag, coeffs, approx, -0.5, nodes=nodes)
    for name in ("normal", "thrust", "moment", "alpha_effective", "lag_rate"):
        np.testing.assert_allclose(np.array(ca.evalf(getattr(noded, name))), np.array(ca.evalf(getattr(plain, name))),
                                   rtol=1e-15, atol=1e-15)


def test_lagrange_matrix_reproduces_polynomials() -> None:
    from flapocp.model.structure import gauss_points
    from flapocp.model.unsteady import lagrange_matrix

    nodes = gauss_points(5, 0.5)[0]
    points = gauss_points(10, 0.5)[0]
    matrix = lagrange_matrix(nodes, points)
    for degree in range(5):
        np.testing.assert_allclose(matrix @ nodes**degree, points**degree, rtol=1e-12, atol=1e-14)


def test_lag_nodes_states_and_caps() -> None:
    """``lag_nodes`` nodes carry the lag states; 0, or as many nodes as strips, is the strip model."""
    problem = _problem("theodorsen")
    strip_model = build_model(problem)
    for nodes in (0, 10, 12):
        model = build_model(flapocp.load(FLAGSHIP, {"aero.model": "theodorsen", "aero.lag_nodes": nodes}))
        assert model.state_names == strip_model.state_names
    model = build_model(flapocp.load(FLAGSHIP, {"aero.model": "theodorsen", "aero.lag_nodes": 5}))
    assert model.state_count == 12 + 2 * 5
    assert model.state_names[12] == "lag node 1 aero lag 1" and model.state_names[-1] == "lag node 5 aero lag 2"
    finite = build_model(flapocp.load(FLAGSHIP, {"aero.model": "finite_span", "aero.lag_nodes": 5}))
    # finite span: the lifting line's 4 induced-angle modes, whatever the strips and nodes
    assert finite.state_count == 12 + 2 * 5 + 4 and finite.state_names[-1] == "induced angle mode 7"
    # the Garrick case has one strip: nothing to interpolate
    garrick = build_model(flapocp.load("garrick_heave", {"aero.lag_nodes": 5}))
    assert garrick.state_names == ("strip 1 aero lag 1", "strip 1 aero lag 2")
    # a default lag_nodes leaves the problem's hash (and its stored references) alone
    assert "lag_nodes" not in problem.to_dict()["aero"]


def test_five_lag_nodes_change_the_orbit_metrics_by_little() -> None:
    """The flagship's periodic orbit at its guess, Theodorsen strips, 10 strips against 5 lag
    nodes: every cycle average within 1e-4 (measured: 1e-6 at the optimum, docs/performance.md)."""
    metrics = {}
    for nodes in (0, 5):
        solution = OCP(flapocp.load(FLAGSHIP, {"aero.model": "theodorsen", "aero.lag_nodes": nodes})).evaluate()
        assert solution.success
        metrics[nodes] = solution.metrics
    changes = _relative_changes(metrics[5], metrics[0])
    for name in ("mean_lift", "mean_thrust", "mean_drag", "mean_power", "efficiency", "net_thrust"):
        assert changes[name] < METRIC_TOLERANCE, changes


@pytest.mark.slow
def test_unsteady_named_problem_with_five_lag_nodes() -> None:
    """bird_scale_max_efficiency_unsteady with ``aero.lag_nodes: 5``: the optimum's metrics within
    1e-4 (relative) of the strip model's reference in results/."""
    problem = flapocp.load("bird_scale_max_efficiency_unsteady", {"aero.lag_nodes": 5})
    solution = strategy.solve(problem, workers=1, refine=False)
    assert solution.success
    changes = _relative_changes(solution.metrics, _reference_metrics("bird_scale_max_efficiency_unsteady"))
    assert max(changes.values()) < METRIC_TOLERANCE, changes
