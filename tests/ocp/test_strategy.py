"""Multi-start, fallbacks and the discretisation check (issue #8), through ``flapocp.solve``."""

import math

import pytest

import flapocp
from flapocp.ocp import strategy
from flapocp.ocp.optimal_control import OCP, OCPCache
from flapocp.ocp.starts import latin_hypercube, start_guesses, with_guesses
from flapocp.spec import load_problem


def solve_problem(name: str, overrides=(), starts=None, workers=1) -> flapocp.Solution:
    """What ``flapocp solve NAME --set ...`` does."""
    return flapocp.solve(flapocp.load(name, list(overrides)), starts=starts, workers=workers)

#: Issue #8: the flagship's multi-start optimum at N = 40 and N = 80 agree within this.
GRID_AGREEMENT = 1e-3
#: A refinement change above this flags an under-resolved grid.
UNDER_RESOLVED = 1e-3
NO_REFINE = ["discretization.refinement_check=false"]
#: A start re-solved alone (its own NLP scaling) reaches the multi-start's optimum within this.
SAME_OPTIMUM = 1e-7
# From this start the rigid problem converges to the no-pitching stationary point (eta = 0.7297,
# thetaA -> 0) while the feathering optimum (psi = 3 pi / 2, thetaA = 0.6) has eta = 0.8116.
# (Measured on the explicit-averages NLP, ocp.explicit; from phase 0.3 it now finds 0.8116.)
WORSE_START = ["kinematics.phase.guess=0.0", "kinematics.pitch_amplitude.guess=0.3"]


def test_latin_hypercube_fills_every_stratum() -> None:
    free = load_problem("bird_scale_flexible_max_efficiency").free_variables()
    points = latin_hypercube(free, 8)
    assert len(points) == 8
    for path, box in free.items():
        strata = sorted(int(8 * (point[path] - box.min) / (box.max - box.min)) for point in points)
        assert strata == list(range(8))
    assert latin_hypercube(free, 8) == points  # fixed seed


def test_more_starts_find_the_better_optimum() -> None:
    single = solve_problem("bird_scale_max_efficiency", [*NO_REFINE, *WORSE_START])
    assert single.objective["value"] == pytest.approx(0.7297, abs=1e-3)
    multi = solve_problem("bird_scale_max_efficiency", [*NO_REFINE, *WORSE_START], starts=6, workers=2)
    assert multi.objective["value"] == pytest.approx(0.8116, abs=1e-3)
    block = multi.starts
    assert block["count"] == 6 and block["converged"] >= 5
    assert len(block["distinct_optima"]) >= 2 and block["agree"] is False
    assert block["distinct_optima"][0]["objective"] == pytest.approx(multi.objective["value"])
    assert block["best_start"] != 0  # the problem's own guess found the worse one


def test_a_failing_start_does_not_fail_the_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = {"count": 0}
    real_optimize = OCP.optimize

    def flaky(self, problem, warm_start=None):
        calls["count"] += 1
        if calls["count"] == 2:
            raise RuntimeError("simulated CasADi failure")
        return real_optimize(self, problem, warm_start=warm_start)

    monkeypatch.setattr(OCP, "optimize", flaky)
    solution = solve_problem("bird_scale_max_efficiency", NO_REFINE, starts=3, workers=1)
    assert solution.success
    assert solution.starts["converged"] == 2
    assert any(status.startswith("error: simulated") for status in solution.starts["statuses"])


def test_a_multi_start_verifies_its_answer() -> None:
    """Each worker verifies its best start only; the answer is a verified optimum (CVODES, the
    evaluate path), equal to the single solve of the start it came from."""
    solution = solve_problem("bird_scale_max_efficiency", NO_REFINE, starts=4, workers=1)
    assert solution.success and solution.metrics_verified
    assert {"periodicity_defect", "evaluate_mismatch"} <= set(solution.verification)
    assert solution.trajectories and solution.solver["verification_s"] > 0
    problem = load_problem("bird_scale_max_efficiency", NO_REFINE)
    start = start_guesses(problem, 4)[solution.starts["best_start"]]
    single = flapocp.solve(with_guesses(problem, start), workers=1)
    assert solution.objective["value"] == pytest.approx(single.objective["value"], rel=SAME_OPTIMUM)
    assert solution.verification["evaluate_mismatch"] == pytest.approx(single.verification["evaluate_mismatch"],
                                                                       abs=SAME_OPTIMUM)


def test_refinement_flags_an_under_resolved_grid() -> None:
    coarse = solve_problem("bird_scale_flexible_max_efficiency", ["discretization.intervals=5"])
    assert coarse.verification["refinement_intervals"] == 10
    assert coarse.verification["refinement_change"] > UNDER_RESOLVED
    fine = solve_problem("bird_scale_flexible_max_efficiency", ["discretization.intervals=40"])
    assert fine.verification["refinement_objective_change"] < 1e-5


def test_a_failed_refinement_says_why(monkeypatch: pytest.MonkeyPatch) -> None:
    assert "refinement_status" not in solve_problem("bird_scale_max_efficiency").verification
    # the 2N solve stopped after one iteration: the changes are NaN and the status names the failure
    refined = strategy._refined
    monkeypatch.setattr(strategy, "_refined", lambda problem, solution, intervals, ocps: refined(
        strategy.override_problem(problem, {"solver.ipopt.max_iter": 1}), solution, intervals, ocps))
    solution = solve_problem("bird_scale_max_efficiency")
    assert solution.success and math.isnan(solution.verification["refinement_change"])
    assert solution.verification["refinement_status"] == "the 2N solve ended max_iter (Maximum_Iterations_Exceeded)"


def test_auto_refine_doubles_until_converged() -> None:
    solution = solve_problem(
        "bird_scale_flexible_max_efficiency",
        ["discretization.intervals=5", "discretization.auto_refine=true", "discretization.refinement_tolerance=1e-3"],
    )
    assert solution.verification["refinement_change"] <= 1e-3
    assert solution.verification["refinement_intervals"] >= 40


#: Starts of the grid-independence test: the guess and 3 space-filling ones (8 took 58 s of the suite;
#: the CLI's multi-start on workers is tests/test_cli_output.py's too).
MULTISTART_STARTS = 4


@pytest.mark.slow
def test_flagship_multistart_is_grid_independent() -> None:
    values = []
    for intervals in (40, 80):
        solution = solve_problem("bird_scale_flexible_max_efficiency", [f"discretization.intervals={intervals}", *NO_REFINE],
                                 starts=MULTISTART_STARTS, workers=2)
        assert solution.success
        values.append(solution.objective["value"])
    assert abs(values[1] - values[0]) <= GRID_AGREEMENT * abs(values[0])


# A perturbed instance (flapocp.studies.robustness, seed 7, index 86) on which IPOPT reports local
# infeasibility from the problem's own guess on the collocation NLP, although the problem is
# feasible. The explicit-averages NLP of this stateless wing (the default, ocp.explicit) solves it
# from the guess (as every rigid instance of seed 7), so the fallbacks are exercised on the
# collocation NLP (OCP / OCPCache with explicit=False).
HARD_INSTANCE = [
    "wing.semi_span=0.425638", "wing.chord=0.134456", "aero.airspeed=7.01377",
    "kinematics.frequency={min: 1.7135, max: 6.44244, guess: 4}",
    "kinematics.flap_amplitude={min: 0.0905453, max: 0.68302, guess: 0.6}",
    "kinematics.pitch_mean={min: -0.17509, max: 0.619998, guess: 0.3}",
    "kinematics.pitch_amplitude={min: 0, max: 0.583015, guess: 0.1}",
    *NO_REFINE,
]


def test_a_failed_solve_is_rescued_and_the_path_recorded() -> None:
    first = OCP(load_problem("bird_scale_max_efficiency", HARD_INSTANCE), explicit=False).solve()
    assert not first.success
    assert OCP(load_problem("bird_scale_max_efficiency", HARD_INSTANCE)).solve().success
    messages: list[str] = []
    rescued = strategy.solve(flapocp.load("bird_scale_max_efficiency", HARD_INSTANCE), workers=1,
                             ocps=OCPCache(explicit=False), report=messages.append)
    assert rescued.success
    assert rescued.solver["fallback"] == "continuation from the unconstrained problem"
    # every attempt is announced as it starts and recorded
    assert [m for m in messages if m.startswith("fallback: ")][-1] == "fallback: continuation from the unconstrained problem"
    assert rescued.solver["fallback_attempts"][-1] == {"fallback": "continuation from the unconstrained problem",
                                                        "easier_problem": "optimal", "status": "optimal"}
    assert rescued.solver["first_attempt_status"] == first.status
    assert rescued.metrics["mean_lift"] >= 0.8 - 1e-7


def test_an_infeasible_problem_stays_infeasible() -> None:
    solution = solve_problem("bird_scale_max_efficiency", ["constraints.mean_lift.min=1000", *NO_REFINE])
    assert not solution.success and solution.status == "infeasible"
    assert solution.solver["fallback"].startswith("none succeeded")


#: Perturbed instances the robustness test solves (the study, python -m flapocp.studies.robustness,
#: runs 100: results/robustness.csv); 40 keep the suite under 10 minutes on 2 cores (60 took 69 s of
#: it) and allow the same one failure as 60 did (ceil(0.97 n) = n - 1 for both).
ROBUSTNESS_INSTANCES = 40
#: Share of them that must solve.
ROBUSTNESS_RATE = 0.97


@pytest.mark.slow
def test_perturbed_instances_solve_at_least_97_percent() -> None:
    from flapocp.studies.robustness import run

    rows = run(count=ROBUSTNESS_INSTANCES, seed=7, workers=2)
    solved = sum(row["success"] for row in rows)
    assert solved >= math.ceil(ROBUSTNESS_RATE * ROBUSTNESS_INSTANCES), [
        (row["problem"], row["status"]) for row in rows if not row["success"]]
