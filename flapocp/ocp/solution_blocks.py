"""The blocks of a :class:`~flapocp.results.Solution` read from an IPOPT outcome: the solver block,
the constraint prices and the bound report (from IPOPT's multipliers), the violated rows, the warm
start, the run's metadata, and the unverified solution a multi-start keeps of its other starts.

The independent checks that make a solution verified are :mod:`flapocp.ocp.verify`'s.
"""

from __future__ import annotations

from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import casadi as ca
import numpy as np

from flapocp.model.dynamics import QUADRATURE_NAMES
from flapocp.ocp.ipopt import IpoptOutcome
from flapocp.ocp.layout import quadrature_scale
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.results import Solution
from flapocp.spec import Problem
from flapocp.version import __version__

#: A decision variable within this fraction of its range from an end is reported ``at_bound``.
AT_BOUND = 1e-4
#: Relative floor of the evaluate-path mismatch in each metric's own scale (``metric_floors``);
#: dimensionless metrics use it as an absolute floor.
MISMATCH_FLOOR = 1e-6
#: A metric constraint is active (listed with its price in the solve table) when its metric is
#: within this fraction of its bound, or of the metric's physical scale for a bound near zero.
ACTIVE_RTOL = 1e-5


def _constraint_prices(nlp: PeriodicNLP, outcome: IpoptOutcome, metrics: dict[str, float]) -> dict[str, dict[str, Any]]:
    """:meth:`PeriodicNLP.constraint_prices`, each marked ``active`` when its metric sits on its
    bound: within :data:`ACTIVE_RTOL` of the bound, or, for a force or a power, of its physical
    scale (:func:`metric_scales`) when that is larger. IPOPT meets a row to about its tolerance in
    that scale, so a bound of 0 (``net_thrust: {min: 0}``) met to 1e-8 N is on its bound; the
    scale does not depend on the guess, so neither does ``active``."""
    if not outcome.lam_g.size:
        return {}
    prices, scales = nlp.constraint_prices(outcome.lam_g), metric_scales(nlp.problem)
    for entry in prices.values():
        value, bound = metrics.get(entry["metric"]), entry["bound"]
        scale = scales.get(entry["metric"], MISMATCH_FLOOR)
        entry["active"] = bound is None or (value is not None and abs(value - bound) <= ACTIVE_RTOL * max(abs(bound), scale))
    return prices


def unverified_solution(nlp: PeriodicNLP, outcome: IpoptOutcome, p_value: np.ndarray, elapsed_s: float) -> Solution:
    """IPOPT's optimum with the NLP's own metrics and no independent check (``metrics_verified``
    False, no trajectories): what a multi-start keeps of the starts it does not answer with."""
    problem = nlp.problem
    metrics = nlp.metrics(outcome.v, p_value)
    return Solution(
        problem=problem.name, status=outcome.status, success=outcome.success, metrics=metrics,
        variables=nlp.unscale_decisions(outcome.v), objective=_objective(problem, metrics), stability={},
        verification={}, solver=_solver_block(outcome, elapsed_s, 0.0), meta=_meta(problem),
        violations=_violation_lines(outcome), warm_start=_warm_start(outcome), metrics_verified=False,
    )


def _objective(problem: Problem, metrics: dict[str, float]) -> dict[str, Any] | None:
    """The ``objective`` block: the objective metric's value in ``metrics`` (None without one)."""
    if problem.objective is None:
        return None
    metric = problem.objective.metric
    return {"metric": metric, "sense": problem.objective.sense, "value": metrics[metric]}


def _solver_block(outcome: IpoptOutcome, elapsed_s: float, verification_s: float) -> dict[str, Any]:
    """The ``solver`` block of a solve that took ``elapsed_s`` to its verification and
    ``verification_s`` in it."""
    return {
        "return_status": outcome.return_status,
        "iterations": outcome.iterations,
        "wall_time_s": elapsed_s + verification_s,
        "ipopt_time_s": outcome.wall_time_s,
        # of ipopt_time_s, CasADi's evaluation of the NLP functions; the rest is IPOPT itself
        "function_evaluation_s": outcome.function_time_s,
        # everything before the IPOPT call: model, guess orbit, NLP and solver construction
        "construction_s": max(elapsed_s - outcome.wall_time_s, 0.0),
        "verification_s": verification_s,
        # the power floor bound IPOPT's optimum (ocp.ipopt.without_active_floor)
        **({"power_floor": outcome.power_floor} if outcome.power_floor else {}),
    }


def _warm_start(outcome: IpoptOutcome) -> dict[str, list[float]]:
    """IPOPT's primal and dual vectors, for a later warm start."""
    return {"v": outcome.v.tolist(), "lam_g": outcome.lam_g.tolist(), "lam_x": outcome.lam_x.tolist()}


def _violation_lines(outcome: IpoptOutcome) -> list[str]:
    """The violated rows IPOPT returned, as report lines (and a power floor that decided the
    optimum: ``ocp.ipopt.without_active_floor``)."""
    # the rows' residuals are scaled (a metric row is metric / reference): said, so that
    # "mean_lift >= 50 N (violated by 35.1, scaled)" is not read as 35.1 N
    lines = [f"{label} (violated by {amount:.3g}, scaled)" for label, amount in outcome.violations]
    if outcome.power_floor.startswith("binding"):
        lines.append(f"power floor {outcome.power_floor}")
    return lines


def metric_scales(problem: Problem) -> dict[str, float]:
    """The physical scale of each force and power metric: the dynamic-pressure force
    1/2 rho V^2 c b (forces) and that times V (powers)."""
    scales = quadrature_scale(problem)
    force, power = float(scales[0]), float(scales[QUADRATURE_NAMES.index("power")])
    return {**{name: force for name in ("mean_lift", "mean_thrust", "mean_drag", "net_thrust")},
            "mean_power": power, "body_drag_power": power}


def metric_floors(problem: Problem) -> dict[str, float]:
    """Absolute floors of the relative checks, in each metric's own scale: 1e-6 of
    :func:`metric_scales`, so that a metric that is zero at the optimum (net_thrust = 0 in
    trimmed cruise) cannot raise a false alarm."""
    return {name: MISMATCH_FLOOR * scale for name, scale in metric_scales(problem).items()}


def bound_report(nlp: PeriodicNLP, outcome: IpoptOutcome) -> dict[str, dict[str, float | str]]:
    """Decision variables within ``AT_BOUND`` of their range's end, with the bound's price.

    ``price`` is d(objective metric)/d(bound value) from IPOPT's bound multipliers summed over the
    per-interval copies (IPOPT minimises ``f = s M / r_f`` over ``u = p / scale``; moving the
    bound of p by dp moves f by ``-lambda dp / scale``): a large price says the bound, not the
    physics, sets the optimum.
    """
    values = nlp.unscale_decisions(outcome.v)
    layout, lam = nlp.layout, np.asarray(outcome.lam_x, dtype=float).ravel()
    report: dict[str, dict[str, float | str]] = {}
    for i, d in enumerate(nlp.decisions):
        span = d.upper - d.lower
        if d.path not in values or span <= 0 or lam.size < layout.variational_offset:
            continue
        value = values[d.path]
        side = "max" if value >= d.upper - AT_BOUND * span else "min" if value <= d.lower + AT_BOUND * span else None
        if side is None:
            continue
        total = sum(lam[layout.decision_offset + copy * layout.decision_count + i] for copy in range(layout.copies))
        report[d.path] = {
            "bound": side,
            "bound_value": d.upper if side == "max" else d.lower,
            "range": [d.lower, d.upper],
            "value": value,
            "price": float(-nlp.objective_sign * total * nlp.objective_reference / d.scale),
        }
    return report


@lru_cache(maxsize=1)
def installed_version() -> str:
    """flapocp's installed version (the package metadata; the source's without one). Read once:
    the metadata lookup costs more than a rigid wing's whole verification otherwise."""
    try:
        return version("flapocp")
    except PackageNotFoundError:
        return __version__


def _meta(problem: Problem) -> dict[str, str]:
    return {"flapocp_version": installed_version(), "casadi_version": ca.__version__, "spec_sha256": problem.sha256()}
