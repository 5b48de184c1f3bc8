"""Where an orbit leaves the model's range (flapocp/ocp/verify.py ``model_range_warnings``): the
tip deflection's advice names what the problem already bounds."""

from __future__ import annotations

import pytest

from flapocp.ocp.verify import model_range_warnings
from flapocp.spec import load_problem

#: a tip 0.3 m down on a 0.5 m semi-span: 60 %, past the linear beam's 15 %
DEFLECTED = {"peak_tip_deflection": 0.3}


@pytest.mark.parametrize("bound, advice", [
    (None, "bound it with constraints.peak_tip_deflection"),
    (0.5, "its bound constraints.peak_tip_deflection (0.5 m) allows it; lower the bound"),
    (0.05, "constraints.peak_tip_deflection (0.05 m) bounds it when solved"),
    (0.3 * (1 - 1e-9), "its bound constraints.peak_tip_deflection (0.3 m) allows it; lower the bound"),  # met to IPOPT's tol
])
def test_tip_advice_follows_the_problem_s_bound(bound: float | None, advice: str) -> None:
    overrides = {} if bound is None else {"constraints.peak_tip_deflection": {"max": bound}}
    problem = load_problem("bird_scale_flexible", overrides)
    lines = model_range_warnings(problem, DEFLECTED, {})
    tip = [line for line in lines if line.startswith("the tip deflects 0.3 m = 60% of the semi-span")]
    assert len(tip) == 1 and tip[0].endswith(advice)


def test_a_tip_inside_the_range_says_nothing() -> None:
    assert model_range_warnings(load_problem("bird_scale_flexible"), {"peak_tip_deflection": 0.05}, {}) == []
