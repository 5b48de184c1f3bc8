"""Verification of a solved orbit, and the :class:`~flapocp.results.Solution` it becomes.

Every reported orbit is checked by methods independent of the NLP that produced it:

- ``resimulate``: CVODES integrates one period from ``x(0)`` at tight tolerances; the
  periodicity defect and its cycle averages are compared with the collocation's;
- the evaluate path (the square orbit system at the optimal variables) must give the same
  metrics (``evaluate_mismatch``);
- the Floquet multipliers from the collocation's monodromy and from CVODES' variational
  equations (``floquet``); with ``spectral_radius: {max: r}`` CVODES must confirm the bound.
"""

from __future__ import annotations

import time
from contextvars import ContextVar
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from flapocp.model.dynamics import QUADRATURE_NAMES
from flapocp.model.fourier import free_kinematics_metrics, kinematics_document, limit_excess, plain_numbers
from flapocp.model.piecewise import collocated_metrics
from flapocp.model.piecewise import limit_excess as piecewise_limit_excess
from flapocp.ocp.floquet import floquet_summary, monodromy_from_collocation, monodromy_from_cvodes
from flapocp.ocp.ipopt import IpoptOutcome
from flapocp.ocp.layout import quadrature_scale
from flapocp.ocp.metrics import POWER_QUADRATURE
from flapocp.ocp.metric_rows import angle_limits, constraint_label
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.ocp.pitch_band import band_verification
from flapocp.ocp.prescribed import trajectory_from_w
from flapocp.ocp.sampling import OrbitSampler, output_columns, resimulation_dae
from flapocp.ocp.solution_blocks import (
    MISMATCH_FLOOR, _constraint_prices, _meta, _objective, _solver_block, _violation_lines, _warm_start, bound_report,
    metric_floors,
)
from flapocp.results import Solution, error_summary
from flapocp.spec import METRIC_UNITS, Problem, efficiency_regime
from flapocp.stdio import stdout_to_stderr

#: A tip deflection beyond this fraction of the semi-span is outside the linear beam model.
LINEAR_BEAM_RANGE = 0.15
#: Some strip past the stall angle over more than this share of the cycle: outside the strips' range.
STALL_SHARE = 0.25
#: Relative/absolute tolerance of the CVODES re-simulation.
RESIMULATION_TOLERANCE = 1e-11
#: Relative slack allowed between the CVODES spectral radius (method b) and a
#: ``spectral_radius: {max: r}`` bound before the solve is reported as failed
#: (``status = "stability_check_failed"``). Methods (a) and (b) differ by the collocation's
#: discretisation error (~2e-5 relative at N = 40, Radau 3 on the wing); the NLP's bound is
#: conservative by ~0.1 %, which normally absorbs it.
STABILITY_CHECK_RTOL = 1e-6


#: Whether the Floquet check integrates CVODES' variational equations (method b): False inside
#: :func:`flapocp.studies.pareto.run_front_chunk` for a front's interior points (issue #26: 1.4 of
#: their 1.6 s of verification under finite_span), unless a spectral-radius bound needs it;
#: ``spectral_radius_check`` is then None and ``verification.floquet_check`` says why.
CVODES_FLOQUET = ContextVar("cvodes_floquet", default=True)


def spectral_radius_limit(problem: Problem) -> float | None:
    """``r`` of the problem's ``spectral_radius: {max: r}`` constraint, or None."""
    for metric, bound in problem.constraints:
        if metric == "spectral_radius":
            return bound.max
    return None


@dataclass(frozen=True)
class Resimulation:
    """Independent CVODES re-simulation of an orbit over one period."""

    #: max_i |x_i(1) - x_i(0)| / max_i max_tau |x_i|  (0 when the model has no states)
    periodicity_defect: float
    #: cycle averages of the quadrature integrands from CVODES
    averages: np.ndarray


def resimulate(nlp: PeriodicNLP, x0: np.ndarray, p_full: np.ndarray, amplitude: float,
               control_values: np.ndarray | None = None) -> Resimulation:
    """Integrate ``dx/dtau = T xdot`` over tau in [0, 1] from ``x0`` with CVODES.

    ``amplitude`` normalises the defect (the largest state magnitude on the orbit). A model with
    controls (collocated free kinematics) is integrated interval by interval, its controls reset to
    ``control_values[k]`` at the start of interval ``k``; they are left out of the defect.
    """
    ode, controls = nlp.model.ode, list(nlp.model.control_states)
    nx = ode.size1_in(0)
    pieces = [None] if not controls else list(np.asarray(control_values, dtype=float))
    span = 1.0 / len(pieces)
    tol = RESIMULATION_TOLERANCE
    opts = {"abstol": tol, "reltol": tol, "max_num_steps": 200000, "quad_err_con": True}
    start = np.asarray(x0, dtype=float).copy() if nx else np.zeros(1)
    state, averages = start.copy(), np.zeros(ode.size1_out(1))
    try:
        with stdout_to_stderr():
            # the integrator depends only on the NLP's model and the span: built once per NLP; CVODES
            # needs a state, a rigid quasi-steady wing has none: it integrates a dummy zero state
            integrator = nlp.cached(("resimulate", len(pieces)), lambda: ca.integrator(
                "resimulate", "cvodes", resimulation_dae(ode, nlp.model.parameters), 0.0, span, opts))
            for k, values in enumerate(pieces):
                if values is not None:
                    state[controls] = values
                out = integrator(x0=state, p=np.append(p_full, k * span))
                state = np.array(out["xf"]).ravel()
                averages += np.array(out["qf"]).ravel()
    except RuntimeError:
        # CVODES fails on NaN or on a diverging orbit: the check failed, report it as NaN
        return Resimulation(periodicity_defect=float("nan"), averages=np.full(ode.size1_out(1), np.nan))
    defect = 0.0
    if nx:
        kept = np.setdiff1d(np.arange(nx), controls)
        defect = float(np.max(np.abs(state[kept] - start[kept])) / max(amplitude, 1e-300))
    return Resimulation(periodicity_defect=defect, averages=averages)


def verified_solution(
    nlp: PeriodicNLP,
    outcome: IpoptOutcome,
    p_value: np.ndarray,
    check: IpoptOutcome,
    elapsed_s: float,
    orbit_nlp: PeriodicNLP | None = None,
) -> Solution:
    """The Solution of ``nlp.problem`` at IPOPT's ``outcome``, with its verification.

    ``check`` is the evaluate path's orbit at the optimal variables (for an optimisation,
    ``orbit_nlp`` its square system; None for ``evaluate`` itself, where ``check`` is the orbit).
    """
    problem = nlp.problem
    if orbit_nlp is not None and not outcome.success:
        return _failed_solution(nlp, outcome, p_value, check, elapsed_s, orbit_nlp)
    verify_start = time.perf_counter()
    p_full = nlp.full_parameters(outcome.v, p_value)
    metrics = nlp.metrics(outcome.v, p_value)
    w = nlp.layout.orbit_part(outcome.v)
    x_start, x_colloc = nlp.transcription.states(w)
    verification = _resimulation_defects(nlp, outcome, p_value, p_full, x_start, x_colloc)
    at_points = band_verification(nlp.band, problem, nlp.transcription, w, metrics, verification)  # its rows' value
    period = 1.0 / p_full[nlp.model.parameters.index("kinematics.frequency")]
    stability = _stability(nlp, w, x_start, p_full, period)
    if stability.get("spectral_radius_check", 0.0) is None:
        verification["floquet_check"] = "collocation multipliers only: CVODES' variational equations skipped (a front point)"
    status, success = outcome.status, outcome.success
    violations = _violation_lines(outcome)
    if spectral_radius_limit(problem) is not None and orbit_nlp is not None \
            and _spectral_radius_broken(nlp, outcome, p_value, stability, verification, violations) and success:
        status, success = "stability_check_failed", False
    variables = nlp.unscale_decisions(outcome.v)
    objective = None
    if orbit_nlp is not None:
        check_metrics, floors = orbit_nlp.metrics(check.v, p_full), metric_floors(problem)
        verification["evaluate_mismatch"] = max(
            abs(check_metrics[name] - metrics[name]) / max(abs(metrics[name]), floors.get(name, MISMATCH_FLOOR))
            for name in metrics
        )
        objective = _objective(problem, metrics)
    kinematics = None
    if nlp.model.kinematics.free:
        # how non-sinusoidal the motion is, and the limits between the collocation points
        kinematics = _free_kinematics(nlp, w, p_full, metrics, verification)
        # so that a paste-back replays them; plain numbers, as the rest of the block
        kinematics["limits"] = plain_numbers(problem.to_dict()["kinematics"]["limits"])
    columns = trajectories(nlp, w, p_full)
    warnings = model_range_warnings(problem, metrics, columns)
    verification_s = time.perf_counter() - verify_start
    return Solution(
        problem=problem.name,
        status=status,
        success=success,
        metrics=metrics,
        variables=variables,
        objective=objective,
        stability=stability,
        verification=verification,
        solver=_solver_block(outcome, elapsed_s, verification_s),
        meta=_meta(problem),
        trajectories=columns,
        sampler=orbit_sampler(nlp, w, p_full),
        violations=violations,
        constraint_prices=_constraint_prices(nlp, outcome, at_points),
        warm_start=_warm_start(outcome),
        kinematics=kinematics,
        at_bound=bound_report(nlp, outcome),
        warnings=warnings,
    )


def _resimulation_defects(nlp: PeriodicNLP, outcome: IpoptOutcome, p_value: np.ndarray, p_full: np.ndarray,
                          x_start: np.ndarray, x_colloc: np.ndarray) -> dict[str, float]:
    """The CVODES re-simulation's ``periodicity_defect`` and ``quadrature_defect`` (the largest
    relative defect of the averages that enter the metrics) of the orbit ``x_start, x_colloc``."""
    # the defect's scale: the largest state but the controls (collocated kinematics' accelerations
    # per unit tau are large numbers that would hide the wing's own defect)
    kept = np.setdiff1d(np.arange(x_colloc.shape[-1]), nlp.model.control_states) if x_colloc.size else []
    amplitude = float(np.max(np.abs(x_colloc[..., kept]))) if x_colloc.size else 0.0
    controls = x_start[:, list(nlp.model.control_states)] if nlp.model.control_states else None
    sim = resimulate(nlp, x_start[0] if x_start.size else np.zeros(0), p_full, amplitude, controls)
    averages = nlp.cycle_averages(outcome.v, p_value)
    # the averages that enter the metrics: lift, thrust, drag, this power model's power and the body's own
    names = nlp.model.quadrature_names
    used = [0, 1, 2, QUADRATURE_NAMES.index(POWER_QUADRATURE[nlp.problem.power_model]),
            *range(len(QUADRATURE_NAMES), len(names))]
    floor = 1e-6 * quadrature_scale(nlp.problem, nlp.model)[used]
    relative = np.abs(sim.averages[used] - averages[used]) / np.maximum(np.abs(averages[used]), floor)
    return {"periodicity_defect": sim.periodicity_defect, "quadrature_defect": float(np.max(relative))}


def _spectral_radius_broken(nlp: PeriodicNLP, outcome: IpoptOutcome, p_value: np.ndarray, stability: dict,
                            verification: dict[str, float], violations: list[str]) -> bool:
    """Whether CVODES' spectral radius breaks ``spectral_radius: {max: r}`` (then a violation
    line says so); the NLP's bound and the check's margin go into ``verification``."""
    rows, limit, bound = nlp.stability_rows, spectral_radius_limit(nlp.problem), None
    if rows is not None:
        bound = float(ca.Function("bound", [nlp.v, nlp.p_nlp], [rows.bound])(outcome.v, p_value))
        verification["spectral_radius_bound"] = bound
    checked = stability["spectral_radius_check"]
    verification["spectral_radius_check_margin"] = float(limit - checked)
    if checked <= limit * (1 + STABILITY_CHECK_RTOL):
        return False
    in_nlp = f", NLP bound {bound:.6g}" if bound is not None else ""
    violations.append(f"spectral_radius <= {limit:g}: CVODES check {checked:.6g} (collocation "
                      f"{stability['spectral_radius']:.6g}{in_nlp})")
    return True


def _free_kinematics(nlp: PeriodicNLP, w: np.ndarray, p_full: np.ndarray, metrics: dict[str, float],
                     verification: dict[str, float]) -> dict:
    """Free kinematics: its metrics and limit check into ``metrics`` and ``verification``, and the
    motion in the problem file's form (returned; ``flapocp evaluate`` replays it)."""
    problem, model = nlp.problem, nlp.model
    limits = angle_limits(problem)
    if model.prescribed_states:
        frequency = float(p_full[model.parameters.index("kinematics.frequency")])
        trajectory = trajectory_from_w(model, nlp.transcription, w, frequency)
        metrics.update(collocated_metrics(trajectory, frequency))
        # exact between the points: the angles are piecewise quadratic
        verification["limit_excess_between_points"] = piecewise_limit_excess(trajectory, frequency, limits)
        return {"type": "free", "representation": "collocated", "frequency": frequency,
                "trajectory": trajectory.as_dict()}
    value = dict(zip(model.parameters.names, p_full)).__getitem__
    metrics.update(free_kinematics_metrics(value, problem.kinematics.harmonics))
    verification["limit_excess_between_points"] = limit_excess(value, problem.kinematics.harmonics, limits)
    return kinematics_document(value, problem.kinematics.harmonics)


def _failed_solution(
    nlp: PeriodicNLP, outcome: IpoptOutcome, p_value: np.ndarray, check: IpoptOutcome, elapsed_s: float,
    orbit_nlp: PeriodicNLP,
) -> Solution:
    """A failed solve, reported at IPOPT's last variables but with the metrics, trajectories and
    Floquet multipliers of the periodic orbit there (the evaluate path, re-simulated by CVODES),
    not the NLP's unconverged quadrature states; when that orbit does not converge either, the
    NLP's numbers are returned marked ``metrics_verified = False``."""
    problem = nlp.problem
    p_full = nlp.full_parameters(outcome.v, p_value)
    if check.success:
        orbit = verified_solution(orbit_nlp, check, p_full, check, 0.0)
        metrics, verified = orbit.metrics, True
        orbit.verification["metrics_source"] = "the periodic orbit at the returned variables (evaluate path)"
    else:
        orbit = verified_solution(nlp, replace(outcome, success=True), p_value, outcome, 0.0)
        metrics, verified = orbit.metrics, False
        orbit.verification["metrics_source"] = "unverified: the NLP's last iterate (the orbit there did not converge)"
    violations = unmet_constraints(problem, metrics) + _violation_lines(outcome)
    return replace(
        orbit, status=outcome.status, success=False, variables=nlp.unscale_decisions(outcome.v),
        objective=_objective(problem, metrics), violations=violations, metrics_verified=verified,
        # the verification: the orbit at the returned variables and its CVODES and Floquet checks
        solver=_solver_block(outcome, elapsed_s, orbit.solver["wall_time_s"]),
        warm_start=_warm_start(outcome), at_bound=bound_report(nlp, outcome), constraint_prices={},
    )


#: A tip deflection within this fraction above its bound meets it (IPOPT's constraint tolerance).
BOUND_MET_RTOL = 1e-6


def model_range_warnings(problem: Problem, metrics: dict[str, float], columns: dict[str, list[float]]) -> list[str]:
    """Where an orbit leaves the range of the model: a tip deflection beyond
    :data:`LINEAR_BEAM_RANGE` of the semi-span (the beam is linear, the strips see a flat
    wing), or some strip past the stall angle over more than :data:`STALL_SHARE` of the cycle;
    where a free-flying bird flies backwards; and where its efficiency is not a propulsive one (a
    windmilling or drag-producing wing)."""
    lines = []
    deflection, semi_span = metrics.get("peak_tip_deflection"), problem.wing.semi_span
    if deflection is not None and abs(deflection) > LINEAR_BEAM_RANGE * semi_span:
        bound = getattr(dict(problem.constraints).get("peak_tip_deflection"), "max", None)
        if bound is None:
            advice = "bound it with constraints.peak_tip_deflection"
        elif abs(deflection) <= bound * (1 + BOUND_MET_RTOL):  # a solve meets it to IPOPT's tolerance
            advice = f"its bound constraints.peak_tip_deflection ({bound:g} m) allows it; lower the bound"
        else:  # an evaluate at a guess that breaks the bound (a solve meets it)
            advice = f"constraints.peak_tip_deflection ({bound:g} m) bounds it when solved"
        lines.append(f"the tip deflects {abs(deflection):.3g} m = {abs(deflection) / semi_span:.0%} of the semi-span: "
                     f"beyond the linear beam model's range ({LINEAR_BEAM_RANGE:.0%}); {advice}")
    speed = metrics.get("flight_speed")
    if speed is not None and speed <= 0.0:  # a coexisting orbit (theory §11.1): the strips assume forward flight
        lines.append(f"the bird flies backwards (flight_speed {speed:.4g} m/s): the strips are written for air meeting "
                     "the leading edge; another orbit may exist from another guess (docs/theory.md §11.1)")
    regime = efficiency_regime(metrics)
    if regime is not None:
        lines.append(f"mean power {metrics['mean_power']:.4g} W, net thrust {metrics['net_thrust']:.4g} N: {regime}, "
                     f"so efficiency {metrics['efficiency']:.4g} is not a propulsive efficiency")
    margin, tau = columns.get("stall_margin"), columns.get("tau")
    if margin and tau and len(tau) > 1:
        spans = np.diff(np.asarray(tau))  # the grid is not uniform: weigh each point by its span
        stalled = float(np.sum(spans[np.asarray(margin[:-1]) < 0.0]))
        if stalled > STALL_SHARE:
            peak = problem.aero.stall_angle - min(margin)
            lines.append(f"some strip is past the stall angle ({problem.aero.stall_angle:g} rad) over {stalled:.0%} of "
                         f"the cycle (peak |alpha| {peak:.3g} rad): the strips are outside their attached-flow range")
    return lines


def unmet_constraints(problem: Problem, metrics: dict[str, float]) -> list[str]:
    """The problem's metric constraints that ``metrics`` do not meet, as the user wrote them."""
    lines = []
    for metric, bound in problem.constraints:
        if metric not in metrics:
            continue
        value, unit = metrics[metric], METRIC_UNITS.get(metric, "")
        lower = bound.equal if bound.equal is not None else bound.min
        upper = bound.equal if bound.equal is not None else bound.max
        tolerance = 1e-6 * max(1.0, abs(value))
        if (lower is not None and value < lower - tolerance) or (upper is not None and value > upper + tolerance):
            lines.append(f"{constraint_label(metric, bound)} not met: {metric} = {value:.6g} {unit}".rstrip())
    return lines


def _stability(nlp: PeriodicNLP, w: np.ndarray, x_start: np.ndarray, p_full: np.ndarray, period: float) -> dict:
    """The Floquet block; on a point where the model fails (NaN, diverging CVODES) the reason.

    Only the wing's own states have multipliers: a prescribed root motion (collocated kinematics,
    the last states) does not depend on them, so the monodromy is block triangular and its wing
    block carries the wing's multipliers."""
    model = nlp.model
    controls = list(model.control_states)
    try:
        phi_collocation = monodromy_from_collocation(model.ode, nlp.transcription, w, p_full, period)
        phi_cvodes = monodromy_from_cvodes(
            model.ode, x_start[0] if x_start.size else np.zeros(0), p_full, period, nlp.transcription.state_scale,
            controls=controls, control_values=x_start[:, controls] if controls else None,
        ) if CVODES_FLOQUET.get() or spectral_radius_limit(nlp.problem) is not None else None
        wing = model.wing_state_count
        return floquet_summary(phi_collocation[:wing, :wing], None if phi_cvodes is None else phi_cvodes[:wing, :wing],
                               model.state_names[:wing], model.layout.mode_labels)
    except (RuntimeError, np.linalg.LinAlgError, ValueError) as error:
        return {"spectral_radius": float("nan"), "spectral_radius_check": float("nan"), "multipliers": [],
                "error": error_summary(error)}


def trajectories(nlp: PeriodicNLP, w: np.ndarray, p_full: np.ndarray) -> dict[str, list[float]]:
    """Columns over one cycle at the interval starts and collocation points."""
    model = nlp.model
    transcription = nlp.transcription
    x_start, x_colloc = transcription.states(w)
    n, d = transcription.layout.intervals, transcription.layout.degree
    nx = transcription.layout.state_count
    taus = [np.arange(n) / n, transcription.collocation_times().ravel()]
    states = [x_start.reshape(n, nx), x_colloc.reshape(n * d, nx)]
    tau = np.concatenate(taus)
    x_all = np.concatenate(states, axis=0)
    keep = tau < 1.0 - 1e-12
    # Radau's last point of interval k is the start of interval k+1: keep one copy
    tau, unique_index = np.unique(np.round(tau[keep], 12), return_index=True)
    x_all = x_all[keep][unique_index]
    tau = np.append(tau, 1.0)
    x_all = np.vstack([x_all, x_all[:1]])
    outputs = nlp.cached(("outputs", tau.size), lambda: model.outputs.map(tau.size))
    return output_columns(model, outputs, nlp.problem.aero.stall_angle, p_full, tau, x_all)


def orbit_sampler(nlp: PeriodicNLP, w: np.ndarray, p_full: np.ndarray) -> OrbitSampler:
    """What ``Solution.sample`` evaluates: the orbit's collocation values and parameters
    (``ocp.sampling``)."""
    x_start, x_colloc = nlp.transcription.states(w)
    return OrbitSampler(nlp.problem, p_full, x_start, x_colloc, nlp.transcription.scheme.nodes, nlp.model)
