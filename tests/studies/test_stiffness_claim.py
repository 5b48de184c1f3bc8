"""The seed's bending-versus-twisting claim (flapocp.studies.stiffness_claim)."""

from __future__ import annotations

import pytest

from flapocp.studies.stiffness_claim import STIFFER, configurations, solve_one

#: E* with GJ made 10x stiffer against E* as is (measured 3.43e8 and 3.43e8 Pa, positive power,
#: quasi-steady, tip bound): torsion does not set the optimum.
TORSION_SHIFT_TOLERANCE = 0.02
#: EI* with EI made 10x stiffer against EI* as is (measured 1.74 and 1.76 N m^2): bending does.
BENDING_STIFFNESS_TOLERANCE = 0.03


def test_every_configuration_is_solved_three_ways() -> None:
    configs = configurations(("quasi_steady",))
    assert len(configs) == 2 * 2 * len(STIFFER)  # power models x tip bound x stiffer
    assert {c[3] for c in configs} == {label for label, _, _ in STIFFER}


@pytest.mark.slow
def test_optimal_elasticity_follows_the_bending_stiffness() -> None:
    rows = {label: solve_one(("positive", "quasi_steady", True, label, bending, torsion))
            for label, bending, torsion in STIFFER}
    assert all(row["success"] for row in rows.values())
    base, torsion, bending = rows["as is"], rows["torsion x10"], rows["bending x10"]
    assert torsion["youngs_modulus [Pa]"] == pytest.approx(base["youngs_modulus [Pa]"], rel=TORSION_SHIFT_TOLERANCE)
    assert bending["bending_stiffness [N m^2]"] == pytest.approx(base["bending_stiffness [N m^2]"],
                                                               rel=BENDING_STIFFNESS_TOLERANCE)
    assert bending["youngs_modulus [Pa]"] < 0.2 * base["youngs_modulus [Pa]"]
