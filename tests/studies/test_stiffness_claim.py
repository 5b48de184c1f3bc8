"""The seed's bending-versus-twisting claim (flapocp.studies.stiffness_claim)."""

from __future__ import annotations

import pytest

import flapocp.studies.stiffness_claim as stiffness_claim
from flapocp.studies.stiffness_claim import STIFFER, configurations, solve_one

#: E* with GJ made 10x stiffer against E* as is (measured 3.43e8 and 3.43e8 Pa, positive power,
#: quasi-steady, tip bound): torsion does not set the optimum (results/stiffness_claim.csv).
TORSION_SHIFT_TOLERANCE = 0.02
#: EI* with EI made 10x stiffer against EI* as is (measured 1.74 and 1.76 N m^2): bending does.
BENDING_STIFFNESS_TOLERANCE = 0.03
#: Intervals of the test's solves: the optima do not depend on the time grid at these tolerances
#: (on 20 intervals E* = 3.420e8 and 3.415e7 Pa, EI* = 1.751 and 1.749 N m^2: within 0.5 % of the
#: flagship's 40 intervals, results/stiffness_claim.csv); 9 s of solves instead of 54 s.
INTERVALS = 20


def test_every_configuration_is_solved_three_ways() -> None:
    configs = configurations(("quasi_steady",))
    assert len(configs) == 2 * 2 * len(STIFFER)  # power models x tip bound x stiffer
    assert {c[3] for c in configs} == {label for label, _, _ in STIFFER}


@pytest.mark.slow
def test_optimal_elasticity_follows_the_bending_stiffness(monkeypatch: pytest.MonkeyPatch) -> None:
    """GJ x10 against EI x10 (two solves; 'as is' is in results/stiffness_claim.csv): the optimal
    bending stiffness EI* is the same, while E* differs by the factor 10."""
    load_problem = stiffness_claim.load_problem
    monkeypatch.setattr(stiffness_claim, "load_problem",
                        lambda name, overrides: load_problem(name, {**overrides, "discretization.intervals": INTERVALS}))
    rows = {label: solve_one(("positive", "quasi_steady", True, label, bending, torsion))
            for label, bending, torsion in STIFFER if label != "as is"}
    assert all(row["success"] for row in rows.values())
    torsion, bending = rows["torsion x10"], rows["bending x10"]
    assert bending["bending_stiffness [N m^2]"] == pytest.approx(torsion["bending_stiffness [N m^2]"],
                                                               rel=BENDING_STIFFNESS_TOLERANCE)
    ratio = torsion["youngs_modulus [Pa]"] / bending["youngs_modulus [Pa]"]
    assert ratio == pytest.approx(10.0, rel=BENDING_STIFFNESS_TOLERANCE + TORSION_SHIFT_TOLERANCE)


def test_a_run_of_one_aero_model_keeps_the_other_models_rows(tmp_path) -> None:
    from flapocp.results import csv_text
    from flapocp.studies.sweep import rows_to_columns

    path = tmp_path / "stiffness_claim.csv"
    old = [{"aero_model": "quasi_steady", "stiffer": "as is", "efficiency [-]": 0.75},
           {"aero_model": "finite_span", "stiffer": "as is", "efficiency [-]": 0.1}]
    path.write_text(csv_text(rows_to_columns(old)))
    new = [{"aero_model": "finite_span", "stiffer": "as is", "efficiency [-]": 0.42}]
    merged = stiffness_claim.merged_rows(path, new)
    assert [(row["aero_model"], float(row["efficiency [-]"])) for row in merged] == [("quasi_steady", 0.75),
                                                                                     ("finite_span", 0.42)]
    assert stiffness_claim.merged_rows(tmp_path / "absent.csv", new) == new
