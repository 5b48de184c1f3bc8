"""The stiffness study's starts: a point with the tip bound is never worse than the point
without it at the same E when that optimum already meets the bound (``--quick`` reported eta
0.7036 with the bound where the unbounded optimum, 0.7343 at |w| 0.0319 m, meets it), and the
study tells each finished point as it goes."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import pytest

import flapocp.studies.stiffness as study
from flapocp.studies.stiffness import TIP_BOUND, Configuration

#: Efficiencies the bounded point may fall short of the unbounded one by (IPOPT's tolerance).
NOT_WORSE = 1e-6


def _solution(eta: float, deflection: float, success: bool = True, status: str = "optimal") -> SimpleNamespace:
    return SimpleNamespace(success=success, status=status, objective={"value": eta}, at_bound={}, solver={},
                           variables={}, metrics={"efficiency": eta, "peak_tip_deflection": deflection})


class _ChainOCP:
    """The measured --quick case in miniature: without the bound every start finds eta 0.7343 at
    |w| 0.0319 m at 5e8 Pa; with it the cold start at 5e8 Pa ends at max_iter and the chain from 1.88e8 Pa
    lands in a worse local optimum (0.7036); only a start at the unbounded optimum finds 0.7343."""

    def __init__(self, bounded: bool) -> None:
        self.bounded = bounded

    def solve(self, values: dict, warm_start=None) -> SimpleNamespace:
        youngs = values.get("structure.youngs_modulus")
        if not self.bounded:  # (at 1.88e8 Pa the unbounded optimum breaks the bound, as measured)
            return _solution(0.7428, 0.0894) if youngs is not None and youngs < 3e8 else _solution(0.7343, 0.0319)
        if warm_start is not None and warm_start.metrics["efficiency"] == 0.7343:
            return _solution(0.7343, 0.0319)
        if youngs is not None and youngs > 3e8:
            return _solution(0.7036, 0.0320) if warm_start is not None else _solution(0.7318, 0.04, False, "max_iter")
        return _solution(0.5736, TIP_BOUND)


@dataclass(frozen=True)
class _Sentinel(Configuration):
    def problem(self, youngs: float | None = None) -> bool:  # the fake OCP needs only the bound
        return self.tip_bound


def _pair(config_type: type, grid: tuple[float, ...]) -> tuple[Configuration, Configuration]:
    return config_type("absolute", "quasi_steady", False, grid), config_type("absolute", "quasi_steady", True, grid)


def _assert_bounded_not_worse(rows: list[dict]) -> None:
    """Every bounded point at an E whose unbounded optimum meets the bound is at least as good."""
    unbounded = {(r["E_free"], r["youngs_modulus"]): r for r in rows if not r["tip_bound"] and r["success"]}
    checked = 0
    for row in rows:
        if not row["tip_bound"] or row["E_free"]:
            continue
        other = unbounded.get((False, row["youngs_modulus"]))
        if other is None or other["peak_tip_deflection"] > TIP_BOUND:
            continue
        checked += 1
        assert row["success"], row
        assert row["efficiency"] >= other["efficiency"] - NOT_WORSE, (row, other)
    assert checked >= 1  # the grid has such a point: the test tested something


def test_a_bounded_point_starts_from_the_unbounded_optimum(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(study, "OCP", _ChainOCP)
    told = []
    monkeypatch.setattr(study, "report_item", told.append)
    rows = study.run_group(_pair(_Sentinel, (1.88e8, 5e8)))
    _assert_bounded_not_worse(rows)
    (stiff,) = [r for r in rows if r["tip_bound"] and r["youngs_modulus"] == 5e8 and not r["E_free"]]
    assert stiff["start"] == "unbounded"
    # one line per finished point (2 E and the E-free optimum per curve), as it finishes
    assert len(told) == len(rows) == 6 and "eta 0.7343" in told[4]["message"]


def test_groups_put_each_bounded_curve_with_its_unbounded_one() -> None:
    configs = study.configurations(quick=True)
    groups = study.groups(configs)
    assert len(groups) == len(study.POWER_MODELS)
    assert all(sorted(c.tip_bound for c in group) == [False, True] for group in groups)
    assert sorted(map(repr, (c for group in groups for c in group))) == sorted(map(repr, configs))
