"""The stiffness study (issue #13): the grid over E and the E-free optimum agree."""

from dataclasses import dataclass

import numpy as np
import pytest

from flapocp.spec import Problem, override_problem
from flapocp.studies.stiffness import YOUNGS_GRID, Configuration, solve_configuration

#: Ratio of neighbouring grid moduli: the E-free optimum lies within one step of the best grid point.
GRID_STEP = YOUNGS_GRID[1] / YOUNGS_GRID[0]
#: How IPOPT ends when it finds no feasible point.
NO_FEASIBLE_POINT = ("infeasible", "max_iter", "restoration_failed")
#: The E-free optimum is at least as good as every grid point (it may choose any of them).
NOT_WORSE = 1e-7
#: Intervals of the test's solves. Where the optimum lies against a grid step of x1.63 in E does
#: not depend on the time grid: on 20 intervals E* = 3.419e8 Pa, on the flagship's 40 3.429e8
#: (results/stiffness.csv), every point's efficiency within 6e-4 of its value there, the same
#: points infeasible (0.07 and 0.115 GPa); 15 s of solves instead of 55 s.
INTERVALS = 20


@dataclass(frozen=True)
class CoarseConfiguration(Configuration):
    """A configuration of the study solved on ``INTERVALS`` intervals."""

    def problem(self, youngs: float | None = None) -> Problem:
        return override_problem(super().problem(youngs), {"discretization.intervals": INTERVALS})


@pytest.mark.slow
def test_positive_power_best_grid_point_agrees_with_the_free_modulus() -> None:
    # the stiff half of the grid (0.07-0.5 GPa; the soft end is infeasible under the bound)
    rows, _ = solve_configuration(CoarseConfiguration("positive", "quasi_steady", True, YOUNGS_GRID[4:]))
    grid = [row for row in rows if not row["E_free"]]
    (free,) = [row for row in rows if row["E_free"]]
    # below ~0.15 GPa no kinematics carries 0.8 N within the 0.05 m tip bound (measured: IPOPT
    # reports infeasible at 0.01-0.115 GPa here, max_iter at 0.07 GPa in a fresh CI venv): failures
    # may only be IPOPT finding no feasible point, and only at the soft end
    solved = [row for row in grid if row["success"]]
    assert free["success"] and len(solved) >= 3
    softest_solved = min(row["youngs_modulus"] for row in solved)
    for row in grid:
        if not row["success"]:
            assert row["status"] in NO_FEASIBLE_POINT and row["youngs_modulus"] < softest_solved
    best = max(solved, key=lambda row: row["efficiency"])
    assert free["efficiency"] >= best["efficiency"] - NOT_WORSE
    assert abs(np.log(free["youngs_modulus"] / best["youngs_modulus"])) <= np.log(GRID_STEP) * (1 + 1e-9)
    # the deflection bound holds along the whole curve
    assert max(row["peak_tip_deflection"] for row in solved) <= 0.05 + 1e-7
