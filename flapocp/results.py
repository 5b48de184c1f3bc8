"""Results: the :class:`Solution` record and its JSON/CSV forms.

``Solution.to_json()`` is the document of docs/metrics.md §6 (``solve --json`` / ``solution.json``;
``evaluate`` omits ``objective`` and ``variables``). Files are written whole
(:mod:`flapocp.files`). No CasADi here.
"""

from __future__ import annotations

import csv
import io
import json
import math
import operator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, Sequence

import yaml

from flapocp.files import atomic_write_text


class OrbitSampler(Protocol):
    """The orbit of a solution at any ``tau`` in [0, 1]: the columns of trajectories.csv from the
    collocation polynomials (``flapocp.ocp.sampling.OrbitSampler``; results has no CasADi and
    only calls it)."""

    def __call__(self, tau: Sequence[float]) -> dict[str, list[float]]: ...


#: ``Solution.sample(n)``: at least the period's two ends.
MIN_SAMPLES = 2


def sample_count_error(n: object) -> str | None:
    """Why ``n`` is not a sample count (an integer >= :data:`MIN_SAMPLES`), None when it is."""
    try:
        count = None if isinstance(n, bool) else operator.index(n)  # type: ignore[arg-type]
    except TypeError:
        count = None
    if count is None or count < MIN_SAMPLES:
        return f"must be an integer >= {MIN_SAMPLES}, got {n!r}"
    return None


@dataclass
class Solution:
    """Everything one evaluate or solve produced."""

    problem: str
    #: flapocp status ("optimal", "infeasible", ...), see ``ocp.solve.STATUS_NAMES``
    status: str
    success: bool
    metrics: dict[str, float]
    #: decision variables at the solution (empty for evaluate)
    variables: dict[str, float]
    #: {"metric", "sense", "value"} or None (evaluate)
    objective: dict[str, Any] | None
    stability: dict[str, Any]
    verification: dict[str, float]
    #: {"return_status", "iterations", "wall_time_s"}
    solver: dict[str, Any]
    meta: dict[str, str]
    #: column name -> values over one cycle (tau, states, root angles, loads, power, ...)
    trajectories: dict[str, list[float]] = field(default_factory=dict)
    #: physics names of violated constraints when the solve failed
    violations: list[str] = field(default_factory=list)
    #: primal and dual values for ``--warm-start`` (written to solution.json only)
    warm_start: dict[str, Any] = field(default_factory=dict)
    #: multi-start summary (``ocp.strategy``), None for a single start
    starts: dict[str, Any] | None = None
    #: d(objective)/d(bound) of each metric constraint, from the multipliers, by constraint and
    #: side (``mean_lift.min``): {"metric", "side", "bound", "price", "unit", "active"}
    constraint_prices: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: free kinematics: the optimum in the problem file's form (replayable by ``evaluate``)
    kinematics: dict[str, Any] | None = None
    #: free kinematics: the one-harmonic optimum the solve started from (objective, metrics,
    #: variables, trajectories), for comparison
    harmonic_reference: "Solution | None" = None
    #: decision variables on a bound: {path: {"bound", "bound_value", "range", "value", "price"}}
    #: (``range`` the variable's box [min, max]; ``ocp.solution_blocks.bound_report``)
    at_bound: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: False when the metrics are the NLP's unconverged numbers (a failed solve whose orbit did
    #: not converge either); True when they belong to a verified periodic orbit
    metrics_verified: bool = True
    #: the UVLM re-evaluation of the optimum (``solve --verify-uvlm``, docs/uvlm.md), or None
    uvlm: dict[str, Any] | None = None
    #: where the orbit leaves the model's range (a tip deflection beyond the linear beam's, strips
    #: past stall over much of the cycle), one line each
    warnings: list[str] = field(default_factory=list)
    #: the orbit between the collocation points (:meth:`sample`); None when the solution has no
    #: verified orbit to sample (an unverified start of a multi-start)
    sampler: OrbitSampler | None = field(default=None, repr=False, compare=False)

    def sample(self, n: int) -> dict[str, list[float]]:
        """The orbit on ``n`` uniformly spaced ``tau = 0, 1/(n-1), ..., 1`` (both ends of the
        period, like :attr:`trajectories`): the same columns, evaluated from the collocation
        polynomials (Lagrange interpolation of each interval's collocation values, the NLP's own
        basis) and the model outputs at the interpolated states. ``n`` must be an integer >= 2
        (ValueError)."""
        why = sample_count_error(n)
        if why is not None:
            raise ValueError(f"n {why}")
        count = operator.index(n)
        return self.sample_at([i / (count - 1) for i in range(count)])

    def sample_at(self, tau: float | Sequence[float]) -> dict[str, list[float]]:
        """The orbit at any ``tau`` in [0, 1] (:meth:`sample`); at the collocation grid's own
        ``tau`` it reproduces :attr:`trajectories` to round-off.

        ``tau`` is a sequence of numbers or one number; one number gives the same columns with
        one value each (``sample_at(0.5)["lift"][0]``). ValueError without an orbit, for a tau
        outside [0, 1] and for what is not a number.
        """
        if self.sampler is None:
            raise ValueError(f"{self.problem}: this solution has no orbit to sample (status {self.status}, "
                             "not verified)")
        # a string iterates into characters and float() reads it: "1" would be a sample and "01"
        # two; a string (or bytes) is not a number however it is spelt, whole or in the sequence
        text = (str, bytes, bytearray)
        try:
            points = [tau] if isinstance(tau, text) else list(tau)  # type: ignore[arg-type]
        except TypeError:  # one number: one row, so that every call returns the same kind of columns
            points = [tau]
        try:
            if any(isinstance(t, text) for t in points):
                raise TypeError
            values = [float(t) for t in points]
        except (TypeError, ValueError):
            raise ValueError(f"tau must be a number in [0, 1] or a sequence of them, got {tau!r}") from None
        if any(not (0.0 <= t <= 1.0) for t in values):
            raise ValueError("tau must lie in [0, 1] (one period)")
        return self.sampler(values)

    def to_json(self, include_warm_start: bool = False) -> dict[str, Any]:
        """The solution document (docs/metrics.md §6)."""
        doc: dict[str, Any] = {"problem": self.problem, "status": self.status, "success": self.success}
        if self.objective is not None:
            doc["objective"] = self.objective
            doc["variables"] = self.variables
        doc["metrics"] = self.metrics
        doc["metrics_verified"] = self.metrics_verified
        if self.at_bound:
            doc["at_bound"] = self.at_bound
        doc["stability"] = self.stability
        doc["verification"] = self.verification
        doc["solver"] = self.solver
        if self.constraint_prices:
            doc["constraint_prices"] = self.constraint_prices
        if self.starts is not None:
            doc["starts"] = self.starts
        if self.violations:
            doc["violations"] = self.violations
        if self.warnings:
            doc["warnings"] = self.warnings
        if self.kinematics is not None:
            doc["kinematics"] = self.kinematics
        if self.harmonic_reference is not None:
            reference = self.harmonic_reference
            doc["harmonic_reference"] = {
                "status": reference.status, "objective": reference.objective, "variables": reference.variables,
                "metrics": reference.metrics}
        if self.uvlm is not None:
            doc["uvlm"] = self.uvlm
        doc["meta"] = self.meta
        if include_warm_start and self.warm_start:
            doc["warm_start"] = self.warm_start
        return _finite(doc)


def _finite(value: Any) -> Any:
    """JSON-safe copy: NaN and infinities become None (JSON has no such numbers)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def error_summary(error: BaseException) -> str:
    """The first line of an error's message (its class name when the message is empty), for a
    one-line status such as a failed point's ``"error: ..."``."""
    text = str(error)
    return text.splitlines()[0] if text.strip() else error.__class__.__name__


def with_unit(name: str, unit: str | None) -> str:
    """A header or axis label with its unit: ``name [unit]``, ``name [-]`` when dimensionless
    (``unit == ""``), ``name`` alone when it has none (``unit is None``)."""
    return name if unit is None else f"{name} [{unit or '-'}]"


def csv_text(columns: dict[str, list[float]]) -> str:
    """Columns of equal length as CSV text with a header row."""
    names = list(columns)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    for row in zip(*(columns[name] for name in names)):
        writer.writerow([f"{value:.12g}" if isinstance(value, float) else value for value in row])
    return buffer.getvalue()


#: The physical-time column of trajectories.csv, written right after ``tau``.
TIME_COLUMN = "t [s]"
#: Units of the trajectories' named columns ("" dimensionless); the state columns follow
#: :func:`trajectory_unit`'s rules.
TRAJECTORY_UNITS: dict[str, str] = {
    "tau": "", "flap_angle": "rad", "pitch_angle_root": "rad", "heave": "m", "flap_moment": "N m",
    "feathering_moment": "N m", "heave_force": "N", "power": "W", "lift": "N", "thrust": "N", "drag": "N",
    "tip_deflection": "m", "tip_twist": "rad", "root_stress": "Pa", "alpha_root": "rad", "alpha_mid": "rad",
    "alpha_tip": "rad", "stall_margin": "rad",
    # a free body's states (flight.model: longitudinal)
    "u": "m/s", "w": "m/s", "q": "rad/s", "theta_b": "rad", "h": "m", "distance": "m",
}


def trajectory_unit(name: str) -> str | None:
    """The SI unit of a trajectories column: the named ones (:data:`TRAJECTORY_UNITS`); modal
    amplitudes are their mode's tip deflection (``bending_k``, m) or tip twist (``torsion_k``,
    rad), ``_rate`` per second; the aerodynamic lag and induced-angle states (finite span: its
    modes, ``induced_angle_n``) are angles (rad);
    None for a column this does not know."""
    if name in TRAJECTORY_UNITS:
        return TRAJECTORY_UNITS[name]
    base, rate = (name[: -len("_rate")], True) if name.endswith("_rate") else (name, False)
    if base.startswith("bending_"):
        unit = "m"
    elif base.startswith("torsion_") or "_aero_lag_" in base or base.startswith("induced_angle_"):
        unit = "rad"
    else:
        return None
    return f"{unit}/s" if rate else unit


def trajectory_headers(columns: dict[str, list[float]]) -> dict[str, list[float]]:
    """``columns`` with every header carrying its unit (``power [W]``, ``tau [-]``); the time
    column already has its own."""
    return {name if name == TIME_COLUMN else with_unit(name, trajectory_unit(name)): values
            for name, values in columns.items()}


def write_solution(solution: Solution, out_dir: Path, frequency: float | None = None,
                   columns: dict[str, list[float]] | None = None) -> list[Path]:
    """``solution.json`` and ``trajectories.csv`` in ``out_dir``; returns the paths.

    With the flapping ``frequency`` (Hz), trajectories.csv has the physical time
    ``t [s] = tau / f`` beside ``tau``. ``columns`` (e.g. ``solution.sample(n)``) replace the
    collocation grid's ``solution.trajectories`` in trajectories.csv.
    """
    out_dir = Path(out_dir)
    json_path = out_dir / "solution.json"
    atomic_write_text(json_path, json.dumps(solution.to_json(include_warm_start=True), indent=2) + "\n")
    paths = [json_path]
    columns = solution.trajectories if columns is None else columns
    if columns:
        csv_path = out_dir / "trajectories.csv"
        atomic_write_text(csv_path, csv_text(trajectory_headers(with_time(columns, frequency))))
        paths.append(csv_path)
    return paths


def with_time(columns: dict[str, list[float]], frequency: float | None) -> dict[str, list[float]]:
    """``columns`` with :data:`TIME_COLUMN` (``tau / frequency``) right after ``tau``; unchanged
    without a positive frequency or a ``tau`` column."""
    if not frequency or frequency <= 0 or "tau" not in columns:
        return columns
    out: dict[str, list[float]] = {}
    for name, values in columns.items():
        out[name] = values
        if name == "tau":
            out[TIME_COLUMN] = [float(tau) / frequency for tau in values]
    return out


def problem_yaml_text(data: dict[str, Any], comment: str = "") -> str:
    """A problem mapping (``Problem.to_dict()``) as a problem file, ``comment`` on top."""
    head = "".join(f"# {line}\n" for line in comment.splitlines())
    return head + yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


def read_solution(path: Path) -> dict[str, Any]:
    """A solution.json as a dict."""
    with open(path, encoding="utf-8") as stream:
        return json.load(stream)


@dataclass(frozen=True)
class Tolerances:
    """Named tolerances of a regression comparison (relative unless named absolute).

    A solve is compared in what the problem determines (docs/regression.md). The new code
    evaluated at the reference's decision variables must give the reference's metrics (the
    model did not change) and be no better and no worse than the new optimum, to first order
    in the metric constraints: the Lagrangian loss
    ``|J(v_ref) - J* - sum_c price_c (m_c(v_ref) - m_c*)| / |J*|`` is at most
    ``variable_loss_rtol`` (the optimiser finds the same optimum). The loss is second order in
    the variables' difference, weighted by the reduced Hessian: sharp where the optimum is sharp,
    loose along a flat direction. The new optimum's objective and the metrics of its active
    constraints keep ``metric_rtol``. Without that evaluation (two documents only) every metric
    keeps ``metric_rtol`` and each variable ``variable_rtol``.
    """

    #: objective and every metric, relative
    metric_rtol: float = 1e-5
    #: floor under which a metric is compared absolutely (N, W or dimensionless)
    metric_atol: float = 1e-9
    #: a metric of the new optimum that neither the objective nor an active constraint pins (it
    #: moves with the optimum's flat directions), relative, when the variables are judged by
    #: their Lagrangian loss; at the reference's variables every metric keeps ``metric_rtol``
    metric_backstop_rtol: float = 1e-3
    #: decision variables by value when no evaluation at the reference's variables is given,
    #: relative ...
    variable_rtol: float = 1e-4
    #: ... or absolute (angles near zero, rad)
    variable_atol: float = 1e-6
    #: the Lagrangian loss of the reference's variables under the new code, relative to |J*|
    variable_loss_rtol: float = 1e-6
    #: however flat the optimum, no variable may move by more than this fraction of its value ...
    variable_backstop_rtol: float = 0.05
    #: ... or this much in its own unit near zero (rad for angles)
    variable_backstop_atol: float = 0.01
    #: spectral radius, absolute
    spectral_radius_atol: float = 1e-6


@dataclass(frozen=True)
class Comparison:
    """Outcome of comparing a new solution document with its reference."""

    problem: str
    passed: bool
    #: the worst relative difference over every compared number
    worst_relative: float
    #: the quantity where it occurred
    worst_key: str
    #: human-readable reasons for a failure
    failures: tuple[str, ...]
    reference_objective: float | None
    new_objective: float | None


def _relative(reference: float, new: float, atol: float) -> float:
    return abs(new - reference) / max(abs(reference), atol)


def lagrangian_loss(new: dict[str, Any], at_reference: dict[str, Any]) -> float:
    """``|J(v_ref) - J* - sum_c price_c (m_c(v_ref) - m_c*)| / |J*|``: how much better or worse
    the reference's variables (``at_reference``, evaluated by the new code) are than the new
    optimum ``new``, with the first-order effect of the metric constraints (their prices, d J* /
    d bound) taken out; second order in the variables' difference (:class:`Tolerances`)."""
    metric = new["objective"]["metric"]
    optimum, metrics, moved = float(new["objective"]["value"]), new["metrics"], at_reference["metrics"]
    loss = float(moved[metric]) - optimum
    for entry in (new.get("constraint_prices") or {}).values():
        name = entry.get("metric")
        if name in metrics and name in moved and metrics[name] is not None and moved[name] is not None:
            loss -= float(entry["price"]) * (float(moved[name]) - float(metrics[name]))
    return abs(loss) / max(abs(optimum), 1e-12)


def compare_solutions(reference: dict[str, Any], new: dict[str, Any], tolerances: Tolerances = Tolerances(),
                      at_reference: dict[str, Any] | None = None) -> Comparison:
    """Compare two solution documents (docs/metrics.md §6) with named tolerances.

    ``at_reference``: the new code's evaluation at the reference's decision variables; with it
    the variables are compared by :func:`lagrangian_loss` (and a loose backstop per variable),
    without it each to ``variable_rtol``.
    """
    failures: list[str] = []
    worst, worst_key = 0.0, ""

    def check(key: str, ref: Any, value: Any, rtol: float, atol: float) -> None:
        nonlocal worst, worst_key
        if ref is None or value is None:
            if ref != value:
                failures.append(f"{key}: reference {ref}, new {value}")
            return
        relative = _relative(float(ref), float(value), atol)
        if relative > worst:
            worst, worst_key = relative, key
        if abs(float(value) - float(ref)) > max(rtol * abs(float(ref)), atol):
            failures.append(f"{key}: reference {float(ref):.9g}, new {float(value):.9g}")

    if reference.get("status") != new.get("status"):
        failures.append(f"status: reference {reference.get('status')}, new {new.get('status')}")
    ref_objective = (reference.get("objective") or {}).get("value")
    new_objective = (new.get("objective") or {}).get("value")
    if "objective" in reference or "objective" in new:
        check("objective", ref_objective, new_objective, tolerances.metric_rtol, tolerances.metric_atol)
    variables = reference.get("variables", {})
    judged = at_reference is not None and bool(variables) and new.get("objective") is not None
    # what the optimum determines: its objective and the metrics its active constraints pin
    pinned = {entry.get("metric") for entry in (new.get("constraint_prices") or {}).values() if entry.get("active")}
    for key, ref in reference.get("metrics", {}).items():
        rtol = tolerances.metric_rtol if not judged or key in pinned else tolerances.metric_backstop_rtol
        check(f"metrics.{key}", ref, new.get("metrics", {}).get(key), rtol, tolerances.metric_atol)
    if judged and at_reference.get("success"):
        # the same variables, the same model: every metric as the reference had it
        for key, ref in reference.get("metrics", {}).items():
            check(f"at the reference's variables: metrics.{key}", ref, at_reference.get("metrics", {}).get(key),
                  tolerances.metric_rtol, tolerances.metric_atol)
    if not judged:
        for key, ref in variables.items():
            check(f"variables.{key}", ref, new.get("variables", {}).get(key), tolerances.variable_rtol, tolerances.variable_atol)
    elif not at_reference.get("success"):
        failures.append(f"variables: the reference's variables give no periodic orbit under the new code "
                        f"({at_reference.get('status')})")
    else:
        loss = lagrangian_loss(new, at_reference)
        if loss > worst:
            worst, worst_key = loss, "variables (Lagrangian loss)"
        if loss > tolerances.variable_loss_rtol:
            failures.append(f"variables: the reference's variables are {loss:.3g} of the objective away from the new "
                            f"optimum (Lagrangian loss; allowed {tolerances.variable_loss_rtol:g})")
        for key, ref in variables.items():
            value = new.get("variables", {}).get(key)
            if value is None or ref is None:
                if value != ref:
                    failures.append(f"variables.{key}: reference {ref}, new {value}")
            elif abs(float(value) - float(ref)) > max(tolerances.variable_backstop_rtol * abs(float(ref)),
                                                      tolerances.variable_backstop_atol):
                failures.append(f"variables.{key}: reference {float(ref):.9g}, new {float(value):.9g} "
                                f"(beyond the backstop {tolerances.variable_backstop_rtol:g})")
    ref_radius = reference.get("stability", {}).get("spectral_radius")
    if ref_radius is not None:
        new_radius = new.get("stability", {}).get("spectral_radius")
        check("stability.spectral_radius", ref_radius, new_radius, 0.0, tolerances.spectral_radius_atol)
    return Comparison(
        problem=str(new.get("problem", reference.get("problem", ""))),
        passed=not failures,
        worst_relative=worst,
        worst_key=worst_key,
        failures=tuple(failures),
        reference_objective=ref_objective,
        new_objective=new_objective,
    )
