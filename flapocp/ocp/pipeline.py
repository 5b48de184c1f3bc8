"""From a problem spec to a verified :class:`~flapocp.results.Solution`: evaluate and solve.

``evaluate``: every decision variable at its guess; the periodic orbit is the root of the
square collocation system (IPOPT with no objective), then re-simulated by CVODES.

``solve``: the orbit at the guess starts IPOPT on the dynamics; its metrics give the
reference magnitudes that scale objective and constraints. After the solve the optimum is
verified: the evaluate path at the optimal variables (the same square system, warm-started)
must give the same metrics, and CVODES must close the orbit.

With ``constraints.spectral_radius: {max: r}`` the NLP is first solved *without* the
spectral-radius rows: if that optimum's spectral radius is <= r the constraint is inactive and
the point is a local optimum of the constrained problem too (the flagship: radius 0.019, no
extra cost). Otherwise the rows (``stability_constraint.spectral_radius_rows``) are added with ``Q`` and
the dominant modes of that optimum, warm-started there, and re-solved with ``Q`` refreshed up
to ``SPECTRAL_ROUNDS`` times while the collocation's radius exceeds r. Finally CVODES (method
b) must confirm ``spectral_radius_check <= r (1 + STABILITY_CHECK_RTOL)``; if it does not,
``status = "stability_check_failed"``, ``success = false`` and a violation names the bound.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version

import casadi as ca
import numpy as np

from flapocp import __version__
from flapocp.model.dynamics import PARAMETER_NAMES, QUADRATURE_NAMES, WingModel, build_model
from flapocp.ocp.metrics import POWER_QUADRATURE
from flapocp.ocp.problem import PeriodicNLP, build_nlp, quadrature_scale
from flapocp.ocp.solve import IpoptOutcome, resimulate, run_ipopt
from flapocp.ocp.stability import floquet_summary, monodromy_from_collocation, monodromy_from_cvodes
from flapocp.ocp.stability_constraint import DEFAULT_MODES, dominant_modes, modal_similarity
from flapocp.results import Solution, error_summary
from flapocp.spec import Problem

#: Metrics that carry a physical scale for objective/constraint scaling: force or power.
_FORCE_METRICS = ("mean_lift", "mean_thrust", "mean_drag", "net_thrust")


#: The orbit system is square: its step is fixed by the constraint Jacobian alone, so a
#: quasi-Newton Hessian costs nothing in iterations and saves building the exact one (~1 s).
ORBIT_IPOPT_OPTIONS = {"hessian_approximation": "limited-memory"}

#: Relative slack allowed between the CVODES spectral radius (method b) and a
#: ``spectral_radius: {max: r}`` bound before the solve is reported as failed
#: (``status = "stability_check_failed"``). Methods (a) and (b) differ by the collocation's
#: discretisation error (~2e-5 relative at N = 40, Radau 3 on the wing); the NLP's bound is
#: conservative by ~0.1 %, which normally absorbs it.
STABILITY_CHECK_RTOL = 1e-6
#: Floquet modes propagated inside the NLP for a spectral-radius constraint (the start orbit's
#: dominant ones, complex pairs whole; ``stability_constraint.spectral_radius_rows``), and how many solves
#: with ``Q`` refreshed from the last optimum at most.
SPECTRAL_MODES = DEFAULT_MODES
SPECTRAL_ROUNDS = 4


@dataclass
class Orbit:
    """A periodic orbit at fixed parameters: the square system's solution."""

    nlp: PeriodicNLP
    p_full: np.ndarray
    outcome: IpoptOutcome

    @property
    def w(self) -> np.ndarray:
        """Scaled collocation unknowns."""
        return self.outcome.v[: self.nlp.transcription.layout.size]


def solve_orbit(orbit_nlp: PeriodicNLP, p_full: np.ndarray, w0: np.ndarray | None = None) -> Orbit:
    """Periodic orbit of the square system at parameters ``p_full`` (from zero or ``w0``)."""
    size = orbit_nlp.transcription.layout.size
    start = np.zeros(size) if w0 is None else np.asarray(w0, dtype=float)
    outcome = run_ipopt(orbit_nlp, start, p_full, overrides=ORBIT_IPOPT_OPTIONS)
    return Orbit(nlp=orbit_nlp, p_full=p_full, outcome=outcome)


class OrbitEvaluator:
    """Periodic orbits and metrics of one problem at many parameter values, built once.

    Used by the figure studies, the SLSQP baseline of benchmarks/ and tests that re-evaluate a
    solution with perturbed variables.
    """

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.model = build_model(problem)
        self.nlp = build_nlp(problem, self.model, free=False)
        self.base = self.model.parameter_values(problem)

    def parameters(self, values: dict[str, float]) -> np.ndarray:
        """The model parameter vector with ``values`` (dotted path -> number) substituted."""
        p = self.base.copy()
        for path, value in values.items():
            p[PARAMETER_NAMES.index(path)] = value
        return p

    def __call__(self, values: dict[str, float], w0: np.ndarray | None = None) -> tuple[dict[str, float], Orbit]:
        """Metrics and orbit at ``values``; raises RuntimeError if the orbit does not converge."""
        p = self.parameters(values)
        orbit = solve_orbit(self.nlp, p, w0)
        if not orbit.outcome.success:
            raise RuntimeError(f"periodic orbit did not converge: {orbit.outcome.return_status}")
        return self.nlp.metrics(orbit.outcome.v, p), orbit


def orbit_state_scale(x_colloc: np.ndarray, nominal: np.ndarray) -> np.ndarray:
    """Each state's largest magnitude on an orbit, floored at 1 % of the nominal scale."""
    if not x_colloc.size:
        return nominal
    peak = np.max(np.abs(x_colloc.reshape(-1, x_colloc.shape[-1])), axis=0)
    return np.maximum(peak, 0.01 * nominal)


def metric_scale(metrics: dict[str, float], problem: Problem) -> dict[str, float]:
    """Reference magnitudes: the guess's value, floored by the physical scale."""
    scales = quadrature_scale(problem)
    force, power = float(scales[0]), float(scales[QUADRATURE_NAMES.index("power")])
    out = {}
    for name, value in metrics.items():
        floor = force if name in _FORCE_METRICS else power if name == "mean_power" else 0.1
        out[name] = max(abs(value), floor) if np.isfinite(value) else floor
    return out


def evaluate(problem: Problem) -> Solution:
    """The periodic orbit and its metrics with every variable at its guess."""
    start = time.perf_counter()
    model = build_model(problem)
    orbit_nlp = build_nlp(problem, model, free=False)
    p_full = model.parameter_values(problem)
    orbit = solve_orbit(orbit_nlp, p_full)
    return _solution(problem, orbit_nlp, orbit.outcome, p_full, orbit.outcome, time.perf_counter() - start)


def solve(problem: Problem, warm_start: dict | None = None) -> Solution:
    """Optimise ``problem``; ``warm_start`` is a previous solution.json's ``warm_start`` block."""
    start = time.perf_counter()
    model = build_model(problem)
    orbit_nlp = build_nlp(problem, model, free=False)
    p_full = model.parameter_values(problem)
    guess_orbit = solve_orbit(orbit_nlp, p_full)
    guess_metrics = orbit_nlp.metrics(guess_orbit.outcome.v, p_full)
    x_start, x_colloc = orbit_nlp.transcription.states(guess_orbit.w)
    scale = orbit_state_scale(x_colloc, model.state_scale)
    limit = spectral_radius_limit(problem)
    references = metric_scale(guess_metrics, problem)
    # without the spectral-radius rows first: if that optimum satisfies the bound it is a local
    # optimum of the constrained problem too (the constraint is inactive there)
    nlp = build_nlp(problem, model, free=True, metric_scale=references, state_scale=scale, stability=False)
    quads = np.array(orbit_nlp.transcription.layout.split(guess_orbit.w)[2]) * orbit_nlp.transcription.quad_scale
    w0 = nlp.transcription.initial_w(x_start, x_colloc, quads.reshape(len(x_start), -1))
    v0, lam_g0, lam_x0 = nlp.initial_v(w0), None, None
    if warm_start and len(warm_start.get("v", [])) == nlp.v.numel():
        v0 = np.array(warm_start["v"], dtype=float)
        if len(warm_start.get("lam_g", [])) == nlp.constraints.numel():
            lam_g0 = np.array(warm_start["lam_g"], dtype=float)
            lam_x0 = np.array(warm_start["lam_x"], dtype=float)
    outcome = run_ipopt(nlp, v0, p_full, lam_g0, lam_x0)
    rounds = 0
    while limit is not None and outcome.success and rounds < SPECTRAL_ROUNDS:
        # the collocation's spectral radius at the last optimum; above the bound: (re)solve with
        # the spectral-radius rows, Q and the propagated modes from that optimum (m < nx modes
        # bound the multipliers to first order in the change of Phi since the start: repeat)
        p_opt = nlp.full_parameters(outcome.v, p_full)
        w_opt = outcome.v[: nlp.transcription.layout.size]
        period = 1.0 / p_opt[PARAMETER_NAMES.index("kinematics.frequency")]
        phi = monodromy_from_collocation(model.ode, nlp.transcription, w_opt, p_opt, period)
        radius = float(np.max(np.abs(np.linalg.eigvals(phi)), initial=0.0))
        if radius <= limit * (1 + STABILITY_CHECK_RTOL):
            # (a stale Q leaves the true radius up to ~1 % below an active bound: measured 0.9738
            # for r = 0.98 on bird_scale_soft_stable_max_efficiency. A further round with Q from
            # that optimum stalled in IPOPT (500 iterations), so none is attempted.)
            break
        phi_hat = phi / scale[:, None] * scale[None, :]
        nlp = build_nlp(
            problem, model, free=True, metric_scale=references, state_scale=scale,
            similarity=modal_similarity(phi_hat), modes=dominant_modes(phi_hat, SPECTRAL_MODES),
            leading=dominant_modes(phi_hat, 1),
        )
        variational = nlp.stability_rows.initial_unknowns(model.ode, nlp.transcription, w_opt, p_opt, period)
        outcome = run_ipopt(nlp, np.concatenate([outcome.v[: nlp.variational_offset], variational]), p_full)
        rounds += 1
    p_opt = nlp.full_parameters(outcome.v, p_full)
    check = solve_orbit(orbit_nlp, p_opt, outcome.v[: nlp.transcription.layout.size])
    return _solution(problem, nlp, outcome, p_full, check.outcome, time.perf_counter() - start, orbit_nlp)


def spectral_radius_limit(problem: Problem) -> float | None:
    """``r`` of the problem's ``spectral_radius: {max: r}`` constraint, or None."""
    for metric, bound in problem.constraints:
        if metric == "spectral_radius":
            return bound.max
    return None


def _solution(
    problem: Problem,
    nlp: PeriodicNLP,
    outcome: IpoptOutcome,
    p_value: np.ndarray,
    check: IpoptOutcome,
    elapsed_s: float,
    orbit_nlp: PeriodicNLP | None = None,
) -> Solution:
    """Assemble the Solution with its verification."""
    verify_start = time.perf_counter()
    p_full = nlp.full_parameters(outcome.v, p_value)
    metrics = nlp.metrics(outcome.v, p_value)
    transcription = nlp.transcription
    w = outcome.v[: transcription.layout.size]
    x_start, x_colloc = transcription.states(w)
    amplitude = float(np.max(np.abs(x_colloc))) if x_colloc.size else 0.0
    sim = resimulate(nlp, x_start[0] if x_start.size else np.zeros(0), p_full, amplitude)
    verification = {"periodicity_defect": sim.periodicity_defect}
    averages = transcription.cycle_averages(w)
    # the averages that enter the metrics: lift, thrust, drag and this power model's power
    used = [0, 1, 2, QUADRATURE_NAMES.index(POWER_QUADRATURE[problem.power_model])]
    floor = 1e-6 * quadrature_scale(problem)[used]
    relative = np.abs(sim.averages[used] - averages[used]) / np.maximum(np.abs(averages[used]), floor)
    verification["quadrature_defect"] = float(np.max(relative))
    period = 1.0 / p_full[PARAMETER_NAMES.index("kinematics.frequency")]
    stability = _stability(nlp, w, x_start, p_full, period)
    status, success = outcome.status, outcome.success
    violations = [f"{label} (violated by {amount:.3g})" for label, amount in outcome.violations]
    rows, limit = nlp.stability_rows, spectral_radius_limit(problem)
    if limit is not None and orbit_nlp is not None:
        bound = None
        if rows is not None:
            bound = float(ca.Function("bound", [nlp.v, nlp.p_nlp], [rows.bound])(outcome.v, p_value))
            verification["spectral_radius_bound"] = bound
        checked = stability["spectral_radius_check"]
        verification["spectral_radius_check_margin"] = float(limit - checked)
        if checked > limit * (1 + STABILITY_CHECK_RTOL):
            in_nlp = f", NLP bound {bound:.6g}" if bound is not None else ""
            violations.append(
                f"spectral_radius <= {limit:g}: CVODES check {checked:.6g} (collocation "
                f"{stability['spectral_radius']:.6g}{in_nlp})"
            )
            if success:
                status, success = "stability_check_failed", False
    variables = nlp.unscale_decisions(outcome.v)
    objective = None
    if orbit_nlp is not None:
        check_metrics = orbit_nlp.metrics(check.v, p_full)
        verification["evaluate_mismatch"] = max(
            abs(check_metrics[name] - metrics[name]) / max(abs(metrics[name]), 1e-12) for name in metrics
        )
        if problem.objective is not None:
            metric = problem.objective.metric
            objective = {"metric": metric, "sense": problem.objective.sense, "value": metrics[metric]}
    columns = trajectories(nlp.model, nlp, w, p_full)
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
        solver={
            "return_status": outcome.return_status,
            "iterations": outcome.iterations,
            "wall_time_s": elapsed_s + verification_s,
            "ipopt_time_s": outcome.wall_time_s,
            # of ipopt_time_s, CasADi's evaluation of the NLP functions; the rest is IPOPT itself
            "function_evaluation_s": outcome.function_time_s,
            # everything before the IPOPT call: model, guess orbit, NLP and solver construction
            "construction_s": max(elapsed_s - outcome.wall_time_s, 0.0),
            "verification_s": verification_s,
        },
        meta=_meta(problem),
        trajectories=columns,
        violations=violations,
        constraint_prices=nlp.constraint_prices(outcome.lam_g) if outcome.lam_g.size else {},
        warm_start={"v": outcome.v.tolist(), "lam_g": outcome.lam_g.tolist(), "lam_x": outcome.lam_x.tolist()},
    )


def _stability(nlp: PeriodicNLP, w: np.ndarray, x_start: np.ndarray, p_full: np.ndarray, period: float) -> dict:
    """The Floquet block; on a point where the model fails (NaN, diverging CVODES) the reason."""
    try:
        phi_collocation = monodromy_from_collocation(nlp.model.ode, nlp.transcription, w, p_full, period)
        phi_cvodes = monodromy_from_cvodes(
            nlp.model.ode, x_start[0] if x_start.size else np.zeros(0), p_full, period, nlp.transcription.state_scale
        )
        return floquet_summary(phi_collocation, phi_cvodes, nlp.model.state_names)
    except (RuntimeError, np.linalg.LinAlgError, ValueError) as error:
        return {"spectral_radius": float("nan"), "spectral_radius_check": float("nan"), "multipliers": [],
                "error": error_summary(error)}


def _meta(problem: Problem) -> dict[str, str]:
    try:
        package_version = version("flapocp")
    except PackageNotFoundError:
        package_version = __version__
    return {"flapocp_version": package_version, "casadi_version": ca.__version__, "spec_sha256": problem.sha256()}


def trajectories(model: WingModel, nlp: PeriodicNLP, w: np.ndarray, p_full: np.ndarray) -> dict[str, list[float]]:
    """Columns over one cycle at the interval starts and collocation points."""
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
    out = model.outputs.map(tau.size)(x_all.T if nx else ca.DM(0, tau.size), ca.repmat(ca.DM(p_full), 1, tau.size), tau.reshape(1, -1))
    columns: dict[str, list[float]] = {"tau": tau.tolist()}
    for i, name in enumerate(model.state_names):
        columns[name.replace(" mode ", "_").replace(" ", "_")] = x_all[:, i].tolist()
    plunge = "heave" if model.plunge_shape == "heave" else "flap_angle"
    names = dict(zip(model.outputs.name_out(), out))
    angles, loads = np.array(names["root_angles"]), np.array(names["root_loads"])
    columns[plunge] = angles[0].tolist()
    columns["pitch_angle_root"] = angles[1].tolist()
    columns["heave_force" if plunge == "heave" else "flap_moment"] = loads[0].tolist()
    columns["feathering_moment"] = loads[1].tolist()
    for key in ("power", "lift", "thrust", "drag", "tip_deflection", "tip_twist"):
        columns[key] = np.array(names[key]).ravel().tolist()
    return columns
