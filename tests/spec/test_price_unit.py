"""The unit of a constraint's price d objective / d bound (flapocp/spec/metrics.py ``price_unit``)."""

from __future__ import annotations

import pytest

from flapocp.spec import price_unit


@pytest.mark.parametrize("objective, metric, unit", [
    ("efficiency", "mean_lift", "1/N"),
    ("mean_power", "mean_lift", "W/N"),
    ("efficiency", "strouhal", ""),  # both dimensionless
    ("mean_power", "mean_power", ""),
    ("mean_power", "efficiency", "W"),
    # per m/s: "1/m/s" read as 1/m per s; it is s/m
    ("cost_of_transport", "flight_speed", "s/m"),
    ("mean_power", "climb_rate", "W s/m"),
    ("efficiency", "no_such_metric", None),
])
def test_price_units(objective: str, metric: str, unit: str | None) -> None:
    assert price_unit(objective, metric) == unit


@pytest.mark.parametrize("top, bottom, unit", [("", "1/s", "1/(1/s)"), ("W", "W/(m/s)", "W/(W/(m/s))"),
                                               ("W", "N m", "W/(N m)"), ("", "m/s", "s/m")])
def test_compound_units_are_bracketed_not_misread(top: str, bottom: str, unit: str, monkeypatch: pytest.MonkeyPatch) -> None:
    import flapocp.spec.metrics as metrics

    monkeypatch.setattr(metrics, "METRIC_UNITS", {"objective": top, "bounded": bottom})
    assert metrics.price_unit("objective", "bounded") == unit
