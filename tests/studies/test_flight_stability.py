"""The flight-stability study (``python -m flapocp.studies.flight_stability``) on a 3-point subset.

The tailless pigeon (``flight.tail: null``, hinge at the CoM) flies forward with a real Floquet
multiplier > 1 (multiflap's finding; 3.17 by the independent oracle, tests/flight_oracle.py's
tailless_unstable case), the pigeon with its tail is stable (0.985, the oracle's tail_stable), the
CSV carries the documented columns, and the continuation plan starts at the named problem.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from flapocp.studies import flight_stability as study

#: The oracle's spectral radii (results/flight_oracle_reference.json) and how close the study's
#: must be (the evaluate test holds flapocp to them at 1e-4).
TAILLESS_RADIUS, TAIL_STABLE_RADIUS = 3.16633958, 0.98455916
RADIUS_TOL = 1e-4
COLUMNS = ("wing_root_x [m]", "tail_area [m^2]", "tail", "status", "return_status", "success", "start",
           "spectral_radius [-]", "spectral_radius_check [-]", "dominant_re [-]", "dominant_im [-]", "dominant_real",
           "largest_real_multiplier [-]", "real_above_one", "stable", "multipliers", "flight_speed [m/s]",
           "climb_rate [m/s]", "body_pitch_mean [rad]", "body_pitch_range [rad]", "mean_power [W]",
           "cost_of_transport [-]", "efficiency [-]", "strouhal [-]", "flight_path_angle [rad]", "steep",
           "periodicity_defect [-]", "u_min [m/s]", "forward_flight", "warnings", "attempts", "point_time [s]")


def test_plan_starts_at_the_named_problem_and_walks_to_neighbours() -> None:
    steps = study.plan((-0.02, -0.01, 0.0), (0.0, 0.02), seed=(-0.01, 0.02))
    assert steps[0] == study.Step((-0.01, 0.02), ())  # from the guess
    assert [s.point for s in steps[:3]] == [(-0.01, 0.02), (0.0, 0.02), (-0.02, 0.02)]
    assert steps[3] == study.Step((-0.01, 0.0), ((-0.01, 0.02),))  # the next row, from the same x
    assert steps[4] == study.Step((0.0, 0.0), ((-0.01, 0.0), (0.0, 0.02)))
    assert sorted(s.point for s in steps) == sorted((x, a) for x in (-0.02, -0.01, 0.0) for a in (0.0, 0.02))


def test_multiplier_summary_tells_real_from_complex() -> None:
    pair = study.multiplier_summary(np.array([0.99 + 0.1j, 0.99 - 0.1j, 1.2 + 0.0j, 0.5 + 0.0j]))
    assert pair["dominant_real"] and pair["real_above_one"] and pair["dominant_re [-]"] == 1.2
    spiral = study.multiplier_summary(np.array([0.3 + 1.0j, 0.3 - 1.0j, 0.9 + 0.0j, 0.1 + 0.0j]))
    assert not spiral["dominant_real"] and not spiral["real_above_one"] and spiral["dominant_im [-]"] == 1.0


def test_the_tailed_pigeon_is_stable() -> None:
    rows = study.run((-0.01, 0.0), (0.02,))
    pigeon = next(r for r in rows if r["wing_root_x [m]"] == -0.01)
    assert pigeon["success"] and pigeon["start"] == "guess" and pigeon["forward_flight"] and not pigeon["steep"]
    assert pigeon["stable"] and pigeon["spectral_radius [-]"] == pytest.approx(TAIL_STABLE_RADIUS, abs=RADIUS_TOL)
    assert not pigeon["dominant_real"] and not pigeon["real_above_one"]
    neighbour = next(r for r in rows if r["wing_root_x [m]"] == 0.0)
    assert neighbour["success"] and neighbour["start"] == "x=-0.010,S=0.0200"  # continued from the pigeon


def test_the_tailless_bird_has_a_real_multiplier_above_one(tmp_path) -> None:
    """Through the command line: the CSV (every documented column) and the figure are written."""
    assert study.main(["--out", str(tmp_path), "--wing-root-x", "0", "--tail-area", "0"]) == 0
    with open(tmp_path / "flight_stability.csv", encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == COLUMNS and len(rows) == 1
    row = rows[0]
    assert row["success"] == "True" and row["tail"] == "False" and row["forward_flight"] == "True"
    assert row["dominant_real"] == "True" and row["real_above_one"] == "True" and row["stable"] == "False"
    assert float(row["spectral_radius [-]"]) == pytest.approx(TAILLESS_RADIUS, abs=RADIUS_TOL)
    assert float(row["largest_real_multiplier [-]"]) == pytest.approx(TAILLESS_RADIUS, abs=RADIUS_TOL)
    assert (tmp_path / "flight_stability.png").stat().st_size > 0


def test_bad_grid_is_refused(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as exit_info:
        study.main(["--tail-area", "-0.01"])
    assert exit_info.value.code == 2
    assert "--tail-area: -0.01: each in [0, 0.2]" in capsys.readouterr().err


def _row(x: float, area: float, forward: bool, speed: float) -> dict:
    """A converged point's row as the console sees it (the numbers of the quick grid's S 0, x -0.01 m)."""
    return {"wing_root_x [m]": x, "tail_area [m^2]": area, "status": "optimal", "success": True,
            "spectral_radius [-]": 6.98227, "dominant_real": True, "dominant_re [-]": 6.98227,
            "dominant_im [-]": 0.0, "flight_speed [m/s]": speed, "climb_rate [m/s]": -6.73,
            "forward_flight": forward, "start": "x=-0.010,S=0.0200"}


def test_an_orbit_not_in_forward_flight_is_flagged() -> None:
    """--quick reached rho 6.98 at S 0, x -0.01 m where the full grid has 3.44: both orbits are not
    forward flight, and which one a run finds depends on its grid; the console says so."""
    odd, cruise = _row(-0.01, 0.0, False, 15.1), _row(0.0, 0.0, True, 27.0)
    assert "not forward flight" in study.describe(odd) and "not forward flight" not in study.describe(cruise)
    assert study.branch_note([cruise], full_grid=False) is None
    quick = study.branch_note([odd, cruise], full_grid=False)
    assert quick is not None and "(S 0, x -0.01)" in quick and "another branch than in the full study" in quick
    full = study.branch_note([odd, cruise], full_grid=True)
    assert full is not None and "full study" not in full
