"""``solver.time_limit`` caps the whole solve: IPOPT, the fallbacks and the 2N check (issue #24)."""

from __future__ import annotations

import time

import pytest

import flapocp
from flapocp.ocp.starts import MIN_IPOPT_S, TIME_LIMIT, Deadline

FLAGSHIP = "bird_scale_flexible_max_efficiency"
#: the flagship's construction and verification come on top of the capped IPOPT time (s)
OVERHEAD_S = 15.0


def test_a_solve_stopped_by_the_limit_says_so_and_runs_no_fallback() -> None:
    limit = 1.0
    problem = flapocp.load(FLAGSHIP, {"solver.time_limit": limit})
    start = time.perf_counter()
    solution = flapocp.solve(problem, workers=1)
    elapsed = time.perf_counter() - start
    assert solution.status == TIME_LIMIT and not solution.success
    assert solution.solver["return_status"] == "Maximum_WallTime_Exceeded"
    assert "fallback" not in solution.solver or solution.solver["fallback"].startswith("stopped by solver.time_limit")
    assert "refinement_change" not in solution.verification
    assert elapsed < limit + MIN_IPOPT_S + OVERHEAD_S
    assert solution.metrics and solution.trajectories  # what it has: the orbit at its last iterate


def test_the_2n_check_is_skipped_when_the_time_is_up(monkeypatch: pytest.MonkeyPatch) -> None:
    problem = flapocp.load("bird_scale_max_efficiency", {"solver.time_limit": 1000.0})
    # past the deadline whenever asked: the first solve still runs (its IPOPT gets at least
    # MIN_IPOPT_S), and is optimal; nothing after it does
    monkeypatch.setattr(Deadline, "passed", property(lambda self: True))
    solution = flapocp.solve(problem, workers=1)
    assert solution.status == "optimal"
    assert "refinement_change" not in solution.verification
    assert solution.verification["refinement_skipped"].startswith("solver.time_limit")


def test_a_negative_limit_is_bad_input() -> None:
    with pytest.raises(flapocp.ProblemError, match=r"solver.time_limit: .*\(allowed: \[0, 1e7\]\)"):
        flapocp.load(FLAGSHIP, {"solver.time_limit": -1})
