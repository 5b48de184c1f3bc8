"""Periodic orbits at fixed parameters: the square collocation system solved by IPOPT.

An orbit at the guess starts every optimisation (its amplitudes scale the states, its metrics
scale objective and constraints); at the optimum it is the independent evaluate-path check.
:class:`OrbitEvaluator` serves the figure studies and black-box baselines: one built square
system, re-solved at many parameter values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapocp.model.dynamics import QUADRATURE_NAMES, build_model
from flapocp.ocp.ipopt import IpoptOutcome, run_ipopt
from flapocp.ocp.layout import quadrature_scale
from flapocp.ocp.nlp import build_nlp
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.ocp.prescribed import fill_motion_states
from flapocp.spec import Problem

#: The orbit system is square: its step is fixed by the constraint Jacobian alone, so a
#: quasi-Newton Hessian costs nothing in iterations and saves building the exact one (~1 s).
ORBIT_IPOPT_OPTIONS = {"hessian_approximation": "limited-memory"}
#: Metrics that carry a physical scale for objective/constraint scaling: force or power.
_FORCE_METRICS = ("mean_lift", "mean_thrust", "mean_drag", "net_thrust")


@dataclass
class Orbit:
    """A periodic orbit at fixed parameters: the square system's solution."""

    nlp: PeriodicNLP
    #: the model parameter vector of the orbit
    parameters: np.ndarray
    outcome: IpoptOutcome

    @property
    def w(self) -> np.ndarray:
        """Scaled collocation unknowns."""
        return self.nlp.layout.orbit_part(self.outcome.v)

    def metrics(self) -> dict[str, float]:
        """The orbit's metrics."""
        return self.nlp.metrics(self.outcome.v, self.parameters)


def start_w(orbit_nlp: PeriodicNLP) -> np.ndarray:
    """The orbit solve's default start: every state at its component's guess (``StateLayout.guess``:
    zero for the wing, level flight at the airspeed guess for a free body) at every node, the
    motion states of collocated kinematics flying their trajectory, the averages zero."""
    transcription, model = orbit_nlp.transcription, orbit_nlp.model
    layout = transcription.layout
    guess = model.layout.guess
    if not layout.size or not (np.any(guess) or model.prescribed_states):
        return np.zeros(orbit_nlp.layout.size)  # the wing's rest: zero (a zero state scale stays harmless)
    x_start = np.tile(guess, (layout.intervals, 1))
    x_colloc = np.tile(guess, (layout.intervals, layout.degree, 1))
    fill_motion_states(model, orbit_nlp.problem, np.arange(layout.intervals) / layout.intervals, x_start)
    fill_motion_states(model, orbit_nlp.problem, transcription.collocation_times(), x_colloc)
    w = transcription.initial_w(x_start, x_colloc, np.zeros((layout.intervals, layout.quad_count)))
    return np.concatenate([w, np.zeros(orbit_nlp.layout.size - w.size)])


def solve_orbit(orbit_nlp: PeriodicNLP, parameters: np.ndarray, w0: np.ndarray | None = None) -> Orbit:
    """Periodic orbit of the square system at ``parameters`` (from :func:`start_w` or ``w0``)."""
    start = start_w(orbit_nlp) if w0 is None else np.asarray(w0, dtype=float)
    outcome = run_ipopt(orbit_nlp, start, parameters, overrides=ORBIT_IPOPT_OPTIONS)
    return Orbit(nlp=orbit_nlp, parameters=parameters, outcome=outcome)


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
            p[self.model.parameters.index(path)] = value
        return p

    def __call__(self, values: dict[str, float], w0: np.ndarray | None = None) -> tuple[dict[str, float], Orbit]:
        """Metrics and orbit at ``values``; raises RuntimeError if the orbit does not converge."""
        orbit = solve_orbit(self.nlp, self.parameters(values), w0)
        if not orbit.outcome.success:
            raise RuntimeError(f"periodic orbit did not converge: {orbit.outcome.return_status}")
        return orbit.metrics(), orbit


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
