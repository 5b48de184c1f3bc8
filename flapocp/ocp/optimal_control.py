"""The built-once optimal-control problem: :class:`OCP` (``flapocp.OCP``).

``OCP(problem)`` builds the wing model and the square periodic-orbit system once; the first
``solve`` builds the optimisation NLP (its scaling comes from the orbit at the guess) and IPOPT.
Every later ``solve`` / ``evaluate`` with new parameter values, variable bounds, guesses,
constraint bounds or a warm start re-uses them: those are numbers outside the CasADi graph
(``periodic_nlp.PeriodicNLP.rebound``). A change that alters the graph (wing geometry, number of modes or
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
from dataclasses import dataclass
from typing import Any

import numpy as np

from flapocp.model.dynamics import build_model
from flapocp.ocp.explicit import build_explicit_nlp, explicit_applies
from flapocp.ocp.ipopt import IpoptOutcome, run_ipopt, without_active_floor
from flapocp.ocp.layout import VectorLayout
from flapocp.ocp.metric_rows import needs_power_floor
from flapocp.ocp.nlp import build_nlp
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.ocp.orbit import metric_scale, orbit_state_scale, solve_orbit
from flapocp.ocp.prescribed import trajectory_from_w, with_trajectory
from flapocp.ocp.spectral_rounds import spectral_rounds
from flapocp.ocp.solution_blocks import unverified_solution
from flapocp.ocp.verify import spectral_radius_limit, unmet_constraints, verified_solution
from flapocp.results import Solution
from flapocp.spec import FREE_ALLOWED, Problem, ProblemError, override_problem
from flapocp.spec.metrics import RANGE_METRICS

#: Keys of the problem file that are numbers outside the CasADi graph of the NLP, besides the
#: FREE_ALLOWED parameters: changing them never rebuilds.
_NUMERIC_OUTSIDE_GRAPH = ("discretization.refinement_check", "discretization.auto_refine",
                          "discretization.refinement_tolerance", "kinematics.guess_from_harmonic",
                          # free kinematics: every coefficient is an entry of p (FOURIER_PATHS); a
                          # collocated trajectory is bounds of the orbit system and a start
                          "kinematics.flap", "kinematics.pitch", "kinematics.trajectory")


def structure_signature(problem: Problem) -> str:
    """What fixes the CasADi graph of ``problem``'s NLP, as text: equal text, same graph.

    Everything but the values of the model parameters (``FREE_ALLOWED``, fixed or free), the
    bounds of metric constraints (the spectral-radius bound, trim and whether the power floor is
    there are in the graph), the solver options but ``solver.compile`` and ``solver.threads``, the refinement settings,
    the name and the description.
    """
    data = problem.to_dict()
    for key in ("name", "description", "solver"):
        data.pop(key, None)
    # a free body flies at its own speed: aero.airspeed is then its state's guess and scale, numbers
    # of the build, not an entry of p (the fixed body's)
    free_flight = problem.flight is not None and problem.flight.model == "longitudinal"
    for path in (*FREE_ALLOWED, *_NUMERIC_OUTSIDE_GRAPH):
        if free_flight and path == "aero.airspeed":
            continue
        section, name = path.split(".", 1)
        if "." in name:
            _mark_record_leaf(data.get(section, {}), name)
        else:
            data.get(section, {}).pop(name, None)
    # the spectral-radius bound and the trim rows are built into the graph, and so are the
    # power floor (ocp.metric_rows), compiled derivatives (solver.compile) and threads
    data["constraints"] = {m: b for m, b in data.get("constraints", {}).items() if m in ("spectral_radius", "trim")}
    # a range constraint adds its band's unknown and rows (ocp.pitch_band); its bound is a number
    data["constraints"].update({m: "<band>" for m, _ in problem.constraints if m in RANGE_METRICS})
    data["power_floor"] = needs_power_floor(problem)
    data["compiled"] = problem.solver.compile
    data["threads"] = problem.solver.threads
    return json.dumps(data, sort_keys=True, default=str)


def _check_solvable_constraints(problem: Problem) -> None:
    """Refuse a solve that bounds a range metric (:data:`RANGE_METRICS`) from below (one line, at its
    key): ``{max: x}`` is the smooth rows of a band (``ocp.pitch_band``), but a max - min held up by
    ``{min}`` or ``{equal}`` is a choice of which points are the extremes, no smooth constraint."""
    for metric, bound in problem.constraints:
        if metric in RANGE_METRICS and (bound.min is not None or bound.equal is not None):
            side = "equal" if bound.equal is not None else "min"
            raise ProblemError(problem.error_file, f"constraints.{metric}", f"a solve bounds this max - min over "
                               f"the cycle from above only, not by {{{side}: ...}} (not a smooth constraint)",
                               "{max: x}")
        if metric in RANGE_METRICS and not bound.max > 0:
            raise ProblemError(problem.error_file, f"constraints.{metric}.max", f"must be > 0, got {bound.max:g}",
                               "(0, inf)")


def _mark_record_leaf(section: dict, name: str) -> None:
    """Replace the leaf ``name`` (``"tail.area"``) of a record inside ``section`` by a marker, in
    place: its value is an entry of ``p``, but whether it is there (a tail, a given lift slope) is
    part of the graph, so the key stays."""
    record, leaf = name.rsplit(".", 1)
    for part in record.split("."):
        section = section.get(part)
        if not isinstance(section, dict):
            return
    if leaf in section:
        section[leaf] = "<parameter>"


def _warm_start_block(warm_start: Solution | Mapping[str, Any] | None) -> Mapping[str, Any] | None:
    """The ``{"v", "lam_g", "lam_x", "layout"}`` block of a Solution or of a solution.json's
    ``warm_start``."""
    if warm_start is None:
        return None
    if isinstance(warm_start, Solution):
        return warm_start.warm_start
    return warm_start


def warm_start_layout(nlp: PeriodicNLP, references: Mapping[str, float]) -> dict[str, Any]:
    """What a warm start's ``v`` means (the ``layout`` of a solution.json's ``warm_start``): the
    grid, the state and quadrature counts, the decisions in order, the scales that turn ``v``
    into physical values, the spectral-radius unknowns appended last, and the metric
    ``references`` the NLP was built with (an NLP built with them and these state scales is the
    same scaled NLP, so ``v`` and the multipliers carry over as they are)."""
    layout = nlp.layout
    return {
        "intervals": layout.orbit.intervals, "degree": layout.orbit.degree,
        "states": layout.orbit.state_count, "quadratures": layout.orbit.quad_count,
        "decisions": [d.path for d in nlp.decisions], "variational": layout.variational_count,
        "state_scale": np.asarray(nlp.transcription.state_scale, dtype=float).tolist(),
        "quad_scale": np.asarray(nlp.transcription.quad_scale, dtype=float).tolist(),
        "decision_scale": [d.scale for d in nlp.decisions],
        "references": {name: float(value) for name, value in references.items()},
        # the rows of g before the spectral-radius rows: which multipliers another NLP can take
        "rows": int(nlp.lbg.size - (nlp.stability_rows.lower.size if nlp.stability_rows is not None else 0)),
    }


def _warm_scales(warm: Mapping[str, Any] | None, states: int) -> tuple[dict[str, float], np.ndarray] | None:
    """The metric references and state scales a warm start's NLP was built with, when it
    records them for a model of ``states`` states; else None."""
    described = (warm or {}).get("layout")
    if not isinstance(described, Mapping) or not isinstance(described.get("references"), Mapping):
        return None
    state_scale = np.asarray(described.get("state_scale", []), dtype=float)
    if state_scale.size != states:
        return None
    return {str(k): float(v) for k, v in described["references"].items()}, state_scale


def _entry_scales(layout: VectorLayout, described: Mapping[str, Any]) -> np.ndarray:
    """Per entry of ``v`` without its variational part: the physical value of one unit (a band mid's
    is the fixed ``layout.ANGLE_SCALE`` of every NLP: 1 here, only the ratios count)."""
    orbit = layout.orbit
    block = np.concatenate([np.tile(np.asarray(described["state_scale"], dtype=float), orbit.degree + 1),
                            np.asarray(described["quad_scale"], dtype=float)])
    return np.concatenate([np.tile(block, orbit.intervals),
                           np.tile(np.asarray(described["decision_scale"], dtype=float), layout.copies),
                           np.ones(layout.band_count)])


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
        self._metric_scale: dict[str, float] = {}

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
        solution = verified_solution(orbit_nlp, orbit.outcome, parameters, orbit.outcome, time.perf_counter() - start)
        # nothing was optimised: the orbit converged, and the problem's constraints may not hold
        if solution.status == "optimal":
            solution.status = "converged"
        solution.violations = [f"at the guess: {line}" for line in unmet_constraints(problem, solution.metrics)]
        return solution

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
        return self.verify(self.optimize(problem, warm_start))

    def optimize(self, problem: Problem, warm_start: Solution | Mapping[str, Any] | None = None) -> Optimum:
        """IPOPT's optimum of ``problem`` (and its spectral rounds), not yet verified: what
        :meth:`solve_problem` hands to :meth:`verify`. A multi-start verifies only the optima it
        reports as answers (``ocp.strategy``)."""
        if problem.objective is None:
            raise ProblemError(problem.error_file, "objective", "solve needs an objective (use evaluate otherwise)",
                               "maximize: METRIC or minimize: METRIC")
        _check_solvable_constraints(problem)
        start = time.perf_counter()
        self._prepare(problem)
        orbit_nlp = self._orbit_nlp.rebound(problem)
        parameters = self.model.parameter_values(problem)
        warm = _warm_start_block(warm_start)
        guess = self._ensure_nlp(problem, orbit_nlp, parameters, warm)
        nlp = self._nlp.rebound(problem)
        v0, lam_g0, lam_x0 = _warm_vectors(nlp, warm)
        if v0 is None and not nlp.layout.orbit.size:
            v0 = nlp.initial_v(np.zeros(0))  # no orbit unknowns (ocp.explicit): the guesses alone
        if v0 is None:
            # the orbit at the guess starts IPOPT on the dynamics
            guess = guess or solve_orbit(orbit_nlp, parameters)
            v0 = nlp.initial_v(_rescaled(orbit_nlp, nlp, guess.w))
        outcome = without_active_floor(nlp, run_ipopt(nlp, v0, parameters, lam_g0, lam_x0), parameters)
        limit = spectral_radius_limit(problem)
        if limit is not None:
            # (the power floor's reference too: it is no bounded metric)
            references = {**self._metric_scale, **self._references_of(nlp)}
            nlp, outcome, built = spectral_rounds(nlp, outcome, parameters, limit, references, self._built)
            self.spectral_builds += built
            # a round's NLP has the power floor again: it may not decide the answer either
            outcome = without_active_floor(nlp, outcome, parameters)
        return Optimum(problem, nlp, orbit_nlp, outcome, parameters, time.perf_counter() - start)

    def verify(self, found: Optimum) -> Solution:
        """The Solution of :meth:`optimize`'s optimum with its verification (``ocp.verify``): the
        evaluate path's orbit at the optimal variables, CVODES, Floquet."""
        start = time.perf_counter()
        problem, nlp, orbit_nlp, outcome, parameters = (found.problem, found.nlp, found.orbit_nlp, found.outcome,
                                                        found.parameters)
        optimum = nlp.full_parameters(outcome.v, parameters)
        w_optimum = nlp.layout.orbit_part(outcome.v)  # empty for the explicit averages: from zero
        if self.model.prescribed_states and np.all(np.isfinite(w_optimum)):
            # collocated kinematics: the evaluate path flies the optimal trajectory
            # (the trajectory carries the optimum's frequency: its accelerations are fixed per unit tau)
            frequency = float(optimum[self.model.parameters.index("kinematics.frequency")])
            orbit_nlp = orbit_nlp.rebound(with_trajectory(problem, trajectory_from_w(self.model, nlp.transcription,
                                                                                     w_optimum, frequency)))
        check = solve_orbit(orbit_nlp, optimum, _rescaled(nlp, orbit_nlp, w_optimum) if w_optimum.size else None)
        elapsed = found.elapsed_s + time.perf_counter() - start
        solution = verified_solution(nlp, outcome, parameters, check.outcome, elapsed, orbit_nlp)
        solution.warm_start["layout"] = warm_start_layout(nlp, self._metric_scale)
        return solution

    def _ensure_nlp(self, problem: Problem, orbit_nlp: PeriodicNLP, parameters: np.ndarray,
                    warm: Mapping[str, Any] | None) -> Any:
        """Build the optimisation NLP at the first solve; the guess orbit when one was solved for
        its scaling (the solve starts from it), else None."""
        guess = None
        if self._nlp is None and self.explicit and explicit_applies(self.model, self._built):
            # no states (rigid wing, quasi-steady strips): the NLP on the explicit cycle averages,
            # scaled like the warm start's NLP, else by its own metrics at the guess (ocp.explicit)
            scales = _warm_scales(warm, 0)
            self._nlp = build_explicit_nlp(self._built, self.model, parameters, references=scales[0] if scales else None)
            self._metric_scale = dict(self._nlp.references)
        if self._nlp is None:
            # the first build is scaled like the warm start's NLP (then v and the multipliers carry
            # over as they are), else by the orbit at the guess (state amplitudes, metrics)
            scales = _warm_scales(warm, self.model.state_scale.size)
            if scales is None:
                guess = solve_orbit(orbit_nlp, parameters)
                x_colloc = orbit_nlp.transcription.states(guess.w)[1]
                scales = metric_scale(guess.metrics(), problem), orbit_state_scale(x_colloc, self.model.state_scale)
            self._nlp = build_nlp(self._built, self.model, free=True, metric_scale=scales[0], state_scale=scales[1],
                                  stability=False)
            self._metric_scale = dict(scales[0])
        return guess

    def warm_start_mismatch(self, problem: Problem, warm_start: Solution | Mapping[str, Any]) -> str | None:
        """Why ``warm_start`` cannot start ``problem`` on this OCP (None when it can), before any
        solve (the optimisation NLP is built here if it was not): no primal values, other
        decision variables, another grid or model (states), or a ``v`` of another length. A
        block without ``layout`` (an older solution.json) is checked by its length only."""
        warm = _warm_start_block(warm_start) or {}
        v = warm.get("v")
        if not isinstance(v, (list, tuple, np.ndarray)) or not len(v):
            return "has no primal values (warm_start.v)"
        self._prepare(problem)
        self._ensure_nlp(problem, self._orbit_nlp.rebound(problem), self.model.parameter_values(problem), warm)
        nlp = self._nlp.rebound(problem)
        orbit, decisions = nlp.layout.orbit, [d.path for d in nlp.decisions]
        described = warm.get("layout")
        if isinstance(described, Mapping):
            if list(described.get("decisions", [])) != decisions:
                return (f"its decision variables ({', '.join(described.get('decisions', [])) or 'none'}) are not "
                        f"this problem's ({', '.join(decisions) or 'none'})")
            grid = (described.get("intervals"), described.get("degree"))
            if orbit.size and grid != (orbit.intervals, orbit.degree):  # (no orbit unknowns: v = u on any grid)
                return (f"it was solved on {grid[0]} intervals of degree {grid[1]}, this problem has "
                        f"{orbit.intervals} of degree {orbit.degree} (discretization.intervals, .degree)")
            if (described.get("states"), described.get("quadratures")) != (orbit.state_count, orbit.quad_count):
                return (f"its model has {described.get('states')} states and {described.get('quadratures')} "
                        f"averages, this problem's {orbit.state_count} and {orbit.quad_count} (another structure, "
                        "number of modes or aerodynamic model)")
        extra = len(v) - nlp.layout.size
        spectral = isinstance(described, Mapping) and extra == described.get("variational") and extra > 0
        if extra and not spectral:
            return (f"its v has {len(v)} entries, this problem's NLP {nlp.layout.size} (another grid, model or set "
                    "of decision variables)")
        return None

    @staticmethod
    def _references_of(nlp: PeriodicNLP) -> dict[str, float]:
        """The metric references ``nlp`` was scaled with (re-used by the spectral rounds)."""
        references = {rows.metric: rows.reference for rows in nlp.bounded_rows}
        if nlp.problem.objective is not None:
            references[nlp.problem.objective.metric] = nlp.objective_reference
        return references


@dataclass(frozen=True)
class Optimum:
    """An optimum of :meth:`OCP.optimize` before its verification."""

    problem: Problem
    nlp: PeriodicNLP
    #: the square orbit system of ``problem`` (the evaluate path the verification re-solves)
    orbit_nlp: PeriodicNLP
    outcome: IpoptOutcome
    parameters: np.ndarray
    #: wall time of the optimisation (construction and IPOPT)
    elapsed_s: float

    def unverified(self) -> Solution:
        """The optimum as a Solution without its verification (:func:`ocp.solution_blocks.unverified_solution`)."""
        return unverified_solution(self.nlp, self.outcome, self.parameters, self.elapsed_s)


def _rescaled(source: PeriodicNLP, target: PeriodicNLP, w: np.ndarray) -> np.ndarray:
    """``source``'s collocation unknowns ``w`` in ``target``'s scaling (the two NLPs scale the
    states and averages differently: handed over unscaled, the finite-span check orbit at the
    optimum ran 500 iterations instead of none)."""
    starts, colloc = source.transcription.states(w)
    quads = np.array(source.layout.orbit.split(w)[2]) * source.transcription.quad_scale
    return target.transcription.initial_w(starts, colloc, quads.reshape(len(starts), -1))


def _warm_vectors(
    nlp: PeriodicNLP, warm: Mapping[str, Any] | None,
) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray | None]:
    """``(v0, lam_g0, lam_x0)`` of a warm start for ``nlp`` (Nones: start cold).

    The spectral-radius unknowns, appended last (``layout.variational``), are dropped: the NLP
    starts without their rows (``spectral_rounds``). When the block's scales differ from
    ``nlp``'s (another guess or bounds built the scaled NLP) ``v`` is rescaled to the same
    physical point and the multipliers, in other units, are not used. A ``v`` that fits
    neither way is not used (a neighbour of another graph in a sweep).
    """
    if not warm or not len(warm.get("v", [])):
        return None, None, None
    v = np.array(warm["v"], dtype=float)
    described = warm.get("layout") if isinstance(warm.get("layout"), Mapping) else None
    size, duals, stripped = nlp.layout.size, True, False
    if described is not None and described.get("variational") and len(v) == size + described["variational"]:
        v, stripped = v[:size], True
    if len(v) != size:
        return None, None, None
    if described is not None and "state_scale" in described:
        mine = warm_start_layout(nlp, {})
        if any(len(described[key]) != len(mine[key]) for key in ("state_scale", "quad_scale", "decision_scale")):
            return None, None, None
        old, new = _entry_scales(nlp.layout, described), _entry_scales(nlp.layout, mine)
        if not np.array_equal(old, new):
            v, duals = v * old / new, False
    lam_g, lam_x = warm.get("lam_g", []), warm.get("lam_x", [])
    if described is not None and "rows" in described:
        # the same rows before the spectral ones (another graph, e.g. without an eps row, does not fit)
        rows_fit = described["rows"] == nlp.lbg.size and len(lam_g) >= nlp.lbg.size
    else:  # a block of an older solution.json
        rows_fit = len(lam_g) > nlp.lbg.size if stripped else len(lam_g) == nlp.lbg.size
    if duals and rows_fit and len(lam_x) == len(warm["v"]):
        # the spectral-radius rows come last in g as their unknowns do in v
        return v, np.array(lam_g[:nlp.lbg.size], dtype=float), np.array(lam_x[:size], dtype=float)
    return v, None, None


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
