"""Multi-start and the discretisation check (issue #8)."""

import pytest

from flapocp.studies import multistart
from flapocp.studies.multistart import latin_hypercube, solve_problem
from flapocp.spec import load_problem

#: Issue #8: the flagship's multi-start optimum at N = 40 and N = 80 agree within this.
GRID_AGREEMENT = 1e-3
#: A refinement change above this flags an under-resolved grid.
UNDER_RESOLVED = 1e-3
NO_REFINE = ["discretization.refinement_check=false"]
# From this start the rigid problem converges to the no-pitching stationary point (eta = 0.7297,
# thetaA -> 0) while the feathering optimum (psi = 3 pi / 2, thetaA = 0.6) has eta = 0.8116.
WORSE_START = ["kinematics.phase.guess=0.3", "kinematics.pitch_amplitude.guess=0.3"]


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
    real_solve = multistart.solve

    def flaky(problem, warm_start=None):
        calls["count"] += 1
        if calls["count"] == 2:
            raise RuntimeError("simulated CasADi failure")
        return real_solve(problem, warm_start=warm_start)

    monkeypatch.setattr(multistart, "solve", flaky)
    solution = solve_problem("bird_scale_max_efficiency", NO_REFINE, starts=3, workers=1)
    assert solution.success
    assert solution.starts["converged"] == 2
    assert any(status.startswith("error: simulated") for status in solution.starts["statuses"])


def test_refinement_flags_an_under_resolved_grid() -> None:
    coarse = solve_problem("bird_scale_flexible_max_efficiency", ["discretization.intervals=5"])
    assert coarse.verification["refinement_intervals"] == 10
    assert coarse.verification["refinement_change"] > UNDER_RESOLVED
    fine = solve_problem("bird_scale_flexible_max_efficiency", ["discretization.intervals=40"])
    assert fine.verification["refinement_objective_change"] < 1e-5


def test_auto_refine_doubles_until_converged() -> None:
    solution = solve_problem(
        "bird_scale_flexible_max_efficiency",
        ["discretization.intervals=5", "discretization.auto_refine=true", "discretization.refinement_tolerance=1e-3"],
    )
    assert solution.verification["refinement_change"] <= 1e-3
    assert solution.verification["refinement_intervals"] >= 40


@pytest.mark.slow
def test_flagship_multistart_is_grid_independent() -> None:
    values = []
    for intervals in (40, 80):
        solution = solve_problem("bird_scale_flexible_max_efficiency", [f"discretization.intervals={intervals}", *NO_REFINE], starts=8, workers=2)
        assert solution.success
        values.append(solution.objective["value"])
    assert abs(values[1] - values[0]) <= GRID_AGREEMENT * abs(values[0])
