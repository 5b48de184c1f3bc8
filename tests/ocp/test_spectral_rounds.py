"""Rounds with the spectral-radius rows (issue #14, deliverable 4): the IPOPT options of a round
and the soft stable wing's constrained optimum."""

import json
from pathlib import Path

import numpy as np
import pytest

import flapocp.ocp.spectral_rounds as spectral_rounds
from flapocp import OCP
from flapocp.ocp.spectral_rounds import FIRST_ROUND_OPTIONS, SPECTRAL_ROUND_OPTIONS, WARM_ROUND_OPTIONS, round_options
from flapocp.results import Tolerances
from flapocp.spec import load_problem, override_problem

#: The soft stable wing's first round with the rows took 26 iterations primal (mu_init 3e-4, bound
#: push 1e-4, MUMPS scaling 8), 43-44 at IPOPT's defaults, 30 primal-dual at mu_init 1e-3, 26 at
#: 2e-3 (FIRST_ROUND_OPTIONS);
#: the refreshed ones 12 each primal, 4 and 3 primal-dual: more than this means a start was lost.
ROUND_ITERATIONS = 32
#: The named problem whose round this checks, and its reference (never regenerated here).
SOFT_STABLE = "bird_scale_soft_stable_max_efficiency"
REFERENCE = Path(__file__).resolve().parents[2] / "results" / SOFT_STABLE / "solution.json"


def test_round_options_default_barrier():
    """Without a ``solver.ipopt.mu_init`` of its own a round starts at the small barrier."""
    problem = load_problem(SOFT_STABLE)
    assert "mu_init" not in dict(problem.solver.ipopt)
    assert round_options(problem) == SPECTRAL_ROUND_OPTIONS
    assert SPECTRAL_ROUND_OPTIONS["mu_init"] < 0.1  # below IPOPT's defaults, else they are no change
    assert SPECTRAL_ROUND_OPTIONS["bound_push"] < 0.01
    assert SPECTRAL_ROUND_OPTIONS["mumps_scaling"] == 8  # 77 (automatic) delays thousands of pivots


def test_round_options_problem_file_wins():
    """The problem file's own ``mu_init`` is not overridden by the round's default."""
    problem = override_problem(load_problem(SOFT_STABLE), {"solver.ipopt.mu_init": 0.05})
    assert "mu_init" not in round_options(problem)


@pytest.mark.slow
def test_soft_stable_round(monkeypatch):
    """The round runs with the round options, in few iterations, to the reference optimum."""
    seen = []
    original = spectral_rounds.run_ipopt

    def spy(nlp, v0, p_value, *args, **kwargs):
        outcome = original(nlp, v0, p_value, *args, **kwargs)
        seen.append((kwargs.get("overrides"), outcome.iterations))
        return outcome

    monkeypatch.setattr(spectral_rounds, "run_ipopt", spy)
    problem = load_problem(SOFT_STABLE)
    solution = OCP(problem).solve_problem(problem)
    assert solution.success
    # the first round (Q from the optimum without the rows) ends below the bound; the refreshed
    # rounds (Q from the last optimum) move it onto the bound (measured: 3 rounds, 26 + 4 + 3; the
    # refreshed ones start near the bound, so primal-dual with the carried multipliers)
    assert 1 < len(seen) <= spectral_rounds.SPECTRAL_ROUNDS
    assert seen[0][0] == FIRST_ROUND_OPTIONS
    assert all(overrides in (SPECTRAL_ROUND_OPTIONS, WARM_ROUND_OPTIONS) for overrides, _ in seen[1:])
    assert all(iterations <= ROUND_ITERATIONS for _, iterations in seen)
    reference = json.loads(REFERENCE.read_text())
    tolerances = Tolerances()
    assert solution.objective["value"] == pytest.approx(reference["objective"]["value"], rel=tolerances.metric_rtol)
    for path, value in reference["variables"].items():
        assert solution.variables[path] == pytest.approx(value, rel=tolerances.variable_rtol, abs=tolerances.variable_atol)
    radius = solution.stability["spectral_radius"]
    assert abs(radius - reference["stability"]["spectral_radius"]) <= tolerances.spectral_radius_atol
    # the bound holds by the independent CVODES monodromy, not only by the collocation's
    limit = dict(problem.constraints)["spectral_radius"].max
    assert solution.stability["spectral_radius_check"] <= limit * (1 + spectral_rounds.STABILITY_CHECK_RTOL)
    assert solution.stability["spectral_radius"] >= limit * (1 - spectral_rounds.REFRESH_RTOL)  # on the bound
    assert np.isfinite(solution.stability["spectral_radius_check"])
