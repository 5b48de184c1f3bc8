"""studies/uvlm_convergence: the Richardson fit recovers a known order and limit, refuses what is not asymptotic."""

from __future__ import annotations

import math

import pytest

from flapocp.studies.uvlm_convergence import case_rows, richardson
from flapocp.studies.uvlm_comparison import BASE, REFINED, Resolution

#: bisection to 200 halvings: the order and the limit to round-off
FIT_TOLERANCE = 1e-9
SIZES = (1 / 3, 1 / 4, 1 / 6)


@pytest.mark.parametrize("order", [0.7, 1.0, 1.7, 3.0])
def test_richardson_recovers_order_and_limit(order: float) -> None:
    values = tuple(2.0 - 3.0 * h**order for h in SIZES)
    p, limit = richardson(values, SIZES)
    assert p == pytest.approx(order, abs=FIT_TOLERANCE)
    assert limit == pytest.approx(2.0, abs=FIT_TOLERANCE)


def test_richardson_refuses_oscillation_and_non_asymptotic_values() -> None:
    assert all(math.isnan(x) for x in richardson((1.0, 0.9, 0.95), SIZES))  # differences change sign
    # the finer step changes more than the coarser one by far: an order below the fitted range
    assert all(math.isnan(x) for x in richardson((1.0, 0.999, 0.9), SIZES))
    with pytest.raises(ValueError):
        richardson((1.0, 0.9, 0.8), (0.1, 0.2, 0.3))


def test_case_rows_fit_on_the_three_finest_meshes() -> None:
    fine = Resolution(18, 9)
    sizes = {Resolution(6, 3): 1 / 3, BASE: 1 / 4, REFINED: 1 / 6, fine: 1 / 9}
    metrics = ("mean_lift", "mean_thrust", "net_thrust", "mean_power", "efficiency")
    runs = {mesh: {m: 1.0 + 0.5 * h**1.5 for m in metrics} for mesh, h in sizes.items()}
    stored = {"uvlm": runs[REFINED], "uvlm_base": runs[BASE],
              "settings": {"spanwise_panels": 12, "chordwise_panels": 6},
              "settings_base": {"spanwise_panels": 8, "chordwise_panels": 4}}
    row = {"fs_mean_lift [N]": "1.1", "fs_mean_thrust [N]": "1.1", "fs_net_thrust [N]": "1.1",
           "fs_mean_power [W]": "1.1", "fs_efficiency [-]": "1.1"}
    rows = case_rows("synthetic", {mesh: runs[mesh] for mesh in (Resolution(6, 3), fine)}, stored, row)
    assert [r["metric"] for r in rows] == list(metrics)
    for r in rows:
        assert r["fitted_on"] == "8x4 12x6 18x9"
        assert r["order"] == pytest.approx(1.5, abs=1e-6) and r["extrapolated"] == pytest.approx(1.0, abs=1e-9)
        assert r["fs_gap_extrapolated"] == pytest.approx(0.1, abs=1e-9)
        assert r["fs_gap_finest"] == pytest.approx(1.1 / (1 + 0.5 * (1 / 9) ** 1.5) - 1, abs=1e-12)


def test_an_earlier_runs_meshes_are_read_back_for_a_refit(tmp_path) -> None:
    from flapocp.studies import uvlm_convergence as study

    fine = Resolution(18, 9)
    metrics = ("mean_lift", "mean_thrust", "net_thrust", "mean_power", "efficiency")
    flown = {"AR6_flap": {Resolution(6, 3): {m: 1.5 for m in metrics}, fine: {m: 1.25 for m in metrics}}}
    stored = {"uvlm": {m: 1.3 for m in metrics}, "uvlm_base": {m: 1.4 for m in metrics},
              "settings": {"spanwise_panels": 12, "chordwise_panels": 6},
              "settings_base": {"spanwise_panels": 8, "chordwise_panels": 4}}
    row = {f"fs_{m} [{u}]": "1.2" for m, u in zip(metrics, ("N", "N", "N", "W", "-"))}
    study._write(tmp_path / "c.csv", flown, {"AR6_flap": stored}, {"AR6_flap": row})
    assert study.flown_before(tmp_path / "c.csv") == flown
    assert study.flown_before(tmp_path / "absent.csv") == {}
