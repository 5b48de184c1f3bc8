"""The built-once optimal-control problem: :class:`OCP` (``flapocp.OCP``).

``OCP(problem)`` builds the wing model and the square periodic-orbit system once; the first
``solve`` builds the optimisation NLP (its scaling comes from the orbit at the guess) and IPOPT.
Every later ``solve`` / ``evaluate`` with new parameter values, variable bounds, guesses,
constraint bounds or a warm start re-uses them: those are numbers outside the CasADi graph
(``nlp.PeriodicNLP.rebound``). A change that alters the graph (wing geometry, number of modes or
strips, aerodynamic model, a new free variable or constraint, the grid) rebuilds, and ``builds``
counts every construction.

One solve (:meth:`OCP.solve`) is what ``ocp.pipeline`` did before: IPOPT from the orbit at the
guess (or from a warm start); with ``constraints.spectral_radius: {max: r}`` first without the
spectral-radius rows and, if that optimum violates the bound, rounds with them
(``spectral_rounds``); then the verification of ``ocp.verify``. Multi-start, fallbacks and the 2N
check sit on top, in ``ocp.strategy``.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from flapocp.model.dynamics import build_model
from flapocp.ocp.explicit import build_explicit_nlp, explicit_applies
from flapocp.ocp.ipopt import run_ipopt
from flapocp.ocp.nlp import PeriodicNLP, build_nlp
from flapocp.ocp.orbit import metric_scale, orbit_state_scale, solve_orbit
from flapocp.ocp.spectral_rounds import spectral_rounds
from flapocp.ocp.verify import spectral_radius_limit, verified_solution
from flapocp.results import Solution
from flapocp.spec import FREE_ALLOWED, Problem, ProblemError, override_problem

#: Keys of the problem file that are numbers outside the CasADi graph of the NLP, besides the
#: FREE_ALLOWED parameters: changing them never rebuilds.
_NUMERIC_OUTSIDE_GRAPH = ("discretization.refinement_check", "discretization.auto_refine",
                          "discretization.refinement_tolerance", "kinematics.guess_from_harmonic",
                          # free kinematics: every coefficient is an entry of p (FOURIER_PATHS)
                          "kinematics.flap", "kinematics.pitch")


def structure_signature(problem: Problem) -> str:
    """What fixes the CasADi graph of ``problem``'s NLP, as text: equal text, same graph.

    Everything but the values of the model parameters (``FREE_ALLOWED``, fixed or free), the
    bounds of metric constraints (the spectral-radius bound and trim are in the graph), the solver
    options, the refinement settings, the name and the description.
    """
    data = problem.to_dict()
    for key in ("name", "description", "solver"):
        data.pop(key, None)
    for path in (*FREE_ALLOWED, *_NUMERIC_OUTSIDE_GRAPH):
        section, name = path.split(".", 1)
        data.get(section, {}).pop(name, None)
    # the spectral-radius bound and the trim rows are built into the graph
    data["constraints"] = {m: b for m, b in data.get("constraints", {}).items() if m in ("spectral_radius", "trim")}
    return json.dumps(data, sort_keys=True, default=str)


def _warm_start_block(warm_start: Solution | Mapping[str, Any] | None) -> Mapping[str, Any] | None:
    """The ``{"v", "lam_g", "lam_x"}`` block of a Solution or of a solution.json's ``warm_start``."""
    if warm_start is None:
        return None
    if isinstance(warm_start, Solution):
        return warm_start.warm_start
    return warm_start


class OCP:
    """A problem's model, NLPs and IPOPT, built once and solved many times.

    Parameters
    ----------
    problem
        The validated problem; ``values`` and ``bounds`` of :meth:`solve` are applied to it
        afresh on every call (they do not accumulate).
    explicit
        Solve a wing without states (rigid, quasi-steady) on its explicit cycle averages
        (``ocp.explicit``, the default); False: on the collocation NLP whatever the model (tests
        and benchmarks compare the two).

    Attributes
    ----------
    builds
        How many times the model and its NLPs were constructed (1 unless a solve changed the
        graph). The spectral-radius rounds' extra NLPs are counted in ``spectral_builds``.
    """

    def __init__(self, problem: Problem, explicit: bool = True) -> None:
        self.problem = problem
        self.explicit = explicit
        self.builds = 0
        self.spectral_builds = 0
        self._build(problem)

    def _build(self, problem: Problem) -> None:
        self.builds += 1
        self._built = problem
        self._signature = structure_signature(problem)
        self.model = build_model(problem)
        self._orbit_nlp = build_nlp(problem, self.model, free=False)
        # the optimisation NLP needs the guess orbit's scales: built at the first solve
        self._nlp: PeriodicNLP | None = None

    def problem_for(self, values: Mapping[str, Any] | None = None, bounds: Mapping[str, Any] | None = None) -> Problem:
        """The base problem with ``values`` (dotted keys, as ``--set``) and constraint ``bounds``.

        Raises ``ProblemError`` (the CLI's one-line message) on a bad key or value.
        """
        overrides = dict(values or {})
        for metric, bound in (bounds or {}).items():
            overrides[f"constraints.{metric}"] = bound
        return override_problem(self.problem, overrides) if overrides else self.problem

    def reusable_for(self, problem: Problem) -> bool:
        """Whether ``problem`` runs on the built NLPs (same graph, free variables and metric
        constraints among the built ones)."""
        if structure_signature(problem) != self._signature:
            return False
        built_free, built_constraints = self._built.free_variables(), dict(self._built.constraints)
        return set(problem.free_variables()) <= set(built_free) and {
            metric for metric, _ in problem.constraints
        } <= set(built_constraints)

    def _prepare(self, problem: Problem) -> None:
        if not self.reusable_for(problem):
            self._build(problem)

    def evaluate(self, values: Mapping[str, Any] | None = None) -> Solution:
        """The periodic orbit and its metrics with every variable at its guess."""
        return self.evaluate_problem(self.problem_for(values))

    def evaluate_problem(self, problem: Problem) -> Solution:
        """:meth:`evaluate` of an explicit problem (rebuilt only if its graph differs)."""
        start = time.perf_counter()
        self._prepare(problem)
        orbit_nlp = self._orbit_nlp.rebound(problem)
        parameters = self.model.parameter_values(problem)
        orbit = solve_orbit(orbit_nlp, parameters)
        return verified_solution(orbit_nlp, orbit.outcome, parameters, orbit.outcome, time.perf_counter() - start)

    def solve(
        self,
        values: Mapping[str, Any] | None = None,
        bounds: Mapping[str, Any] | None = None,
        warm_start: Solution | Mapping[str, Any] | None = None,
    ) -> Solution:
        """One optimisation with verification (module docstring).

        ``values``: dotted keys as ``--set`` with Python values (``{"aero.airspeed": 6.5}``,
        ``{"kinematics.frequency.max": 8}``); ``bounds``: metric -> ``{min|max|equal: x}`` or
        None to drop a constraint; ``warm_start``: a previous Solution of this OCP (or a
        solution.json ``warm_start`` block), used when its size matches.
        """
        return self.solve_problem(self.problem_for(values, bounds), warm_start)

    def solve_problem(self, problem: Problem, warm_start: Solution | Mapping[str, Any] | None = None) -> Solution:
        """:meth:`solve` of an explicit problem (rebuilt only if its graph differs)."""
        if problem.objective is None:
            raise ProblemError(problem.error_file, "objective", "solve needs an objective (use evaluate otherwise)",
                               "maximize: METRIC or minimize: METRIC")
        start = time.perf_counter()
        self._prepare(problem)
        orbit_nlp = self._orbit_nlp.rebound(problem)
        parameters = self.model.parameter_values(problem)
        guess = None
        if self._nlp is None and self.explicit and explicit_applies(self.model, self._built):
            # no states (rigid wing, quasi-steady strips): the NLP on the explicit cycle averages,
            # scaled by its own metrics at the guess (ocp.explicit)
            self._nlp = build_explicit_nlp(self._built, self.model, parameters)
        if self._nlp is None:
            # the first build is scaled by the orbit at the guess (state amplitudes, metrics)
            guess = solve_orbit(orbit_nlp, parameters)
            x_colloc = orbit_nlp.transcription.states(guess.w)[1]
            self._nlp = build_nlp(
                self._built, self.model, free=True, metric_scale=metric_scale(guess.metrics(), problem),
                state_scale=orbit_state_scale(x_colloc, self.model.state_scale), stability=False,
            )
        nlp = self._nlp.rebound(problem)
        warm = _warm_start_block(warm_start)
        v0 = lam_g0 = lam_x0 = None
        if warm and len(warm.get("v", [])) == nlp.layout.size:
            v0 = np.array(warm["v"], dtype=float)
            if len(warm.get("lam_g", [])) == nlp.lbg.size:
                lam_g0, lam_x0 = np.array(warm["lam_g"], dtype=float), np.array(warm["lam_x"], dtype=float)
        elif not nlp.layout.orbit.size:
            v0 = nlp.initial_v(np.zeros(0))  # no orbit unknowns (ocp.explicit): the guesses alone
        else:
            # the orbit at the guess starts IPOPT on the dynamics
            guess = guess or solve_orbit(orbit_nlp, parameters)
            x_start, x_colloc = orbit_nlp.transcription.states(guess.w)
            quads = np.array(orbit_nlp.layout.orbit.split(guess.w)[2]) * orbit_nlp.transcription.quad_scale
            w0 = nlp.transcription.initial_w(x_start, x_colloc, quads.reshape(len(x_start), -1))
            v0 = nlp.initial_v(w0)
        outcome = run_ipopt(nlp, v0, parameters, lam_g0, lam_x0)
        limit = spectral_radius_limit(problem)
        if limit is not None:
            nlp, outcome, built = spectral_rounds(nlp, outcome, parameters, limit, self._references_of(nlp), self._built)
            self.spectral_builds += built
        optimum = nlp.full_parameters(outcome.v, parameters)
        w_optimum = nlp.layout.orbit_part(outcome.v)  # empty for the explicit averages: from zero
        check = solve_orbit(orbit_nlp, optimum, w_optimum if w_optimum.size else None)
        return verified_solution(nlp, outcome, parameters, check.outcome, time.perf_counter() - start, orbit_nlp)

    @staticmethod
    def _references_of(nlp: PeriodicNLP) -> dict[str, float]:
        """The metric references ``nlp`` was scaled with (re-used by the spectral rounds)."""
        references = {rows.metric: rows.reference for rows in nlp.bounded_rows}
        if nlp.problem.objective is not None:
            references[nlp.problem.objective.metric] = nlp.objective_reference
        return references


class OCPCache:
    """One built :class:`OCP` per graph: what a worker keeps across the solves of a study."""

    def __init__(self, explicit: bool = True) -> None:
        #: passed to every OCP (``OCP(problem, explicit)``)
        self.explicit = explicit
        self._ocps: dict[str, OCP] = {}

    def for_problem(self, problem: Problem) -> OCP:
        """An OCP whose built NLPs serve ``problem`` (built on first use)."""
        for ocp in self._ocps.values():
            if ocp.reusable_for(problem):
                return ocp
        ocp = OCP(problem, self.explicit)
        self._ocps[structure_signature(problem)] = ocp
        return ocp

    @property
    def builds(self) -> int:
        """Constructions over every OCP of the cache."""
        return sum(ocp.builds for ocp in self._ocps.values())
