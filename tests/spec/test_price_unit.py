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
