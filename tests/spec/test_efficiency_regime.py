"""When ``efficiency = V (T - D) / <P>`` is not a propulsive efficiency (issue #26): a windmilling
wing (mean power <= 0) or a drag-producing one (net thrust < 0); the table and the warnings say so."""

from __future__ import annotations

import json

import pytest

from flapocp.cli import main
from flapocp.spec import efficiency_regime
from flapocp.spec.schema import SIGN_RTOL


def _metrics(power: float, net: float, thrust: float = 1.0) -> dict[str, float]:
    return {"mean_power": power, "net_thrust": net, "mean_thrust": thrust, "mean_drag": thrust - net,
            "efficiency": 6.0 * net / power if power else float("nan")}


@pytest.mark.parametrize(("power", "net", "regime"), [
    (10.0, 1.4, None),
    (10.0, -0.1, "a drag-producing wing"),
    (-0.2, -0.07, "a windmilling wing"),
    (0.0, 0.5, "a windmilling wing"),
    (10.0, -0.5 * SIGN_RTOL, None),  # a net_thrust >= 0 bound ends a round-off below zero
])
def test_the_regime_of_a_run(power: float, net: float, regime: str | None) -> None:
    assert efficiency_regime(_metrics(power, net)) == regime


def test_no_regime_without_efficiency() -> None:
    metrics = _metrics(-1.0, -1.0)
    del metrics["efficiency"]
    assert efficiency_regime(metrics) is None


def test_a_windmilling_wing_is_not_printed_as_efficient(capsys: pytest.CaptureFixture[str]) -> None:
    # pitch feathered beyond the flap's induced angle: the air drives the wing (measured: mean power
    # -0.168 W, net thrust -0.0695 N, so V (T - D) / <P> = +2.48)
    argv = ["evaluate", "bird_scale_rigid", "--set", "kinematics.pitch_amplitude=0.2", "--set",
            "kinematics.flap_amplitude=0.05", "--set", "kinematics.pitch_mean=0", "--set", "kinematics.phase=4.7124"]
    assert main(argv) == 0
    table = capsys.readouterr().out
    line = next(line for line in table.splitlines() if line.strip().startswith("efficiency"))
    assert "not a propulsive efficiency: a windmilling wing" in line
    assert "warning: mean power" in table
    assert main([*argv, "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["metrics"]["mean_power"] < 0 and document["metrics"]["efficiency"] > 1
    assert any("a windmilling wing" in warning for warning in document["warnings"])


def test_a_flying_bird_is_not_a_drag_producing_wing() -> None:
    # free flight (flight_speed among the metrics): the wings' body-axis net thrust is negative in
    # level flight (they balance the body's and tail's drag), and its efficiency is the drag power's
    # share of the wings' power, so only a windmilling wing is flagged
    bird = {**_metrics(1.5, -0.53), "flight_speed": 10.0}
    assert efficiency_regime(bird) is None
    assert efficiency_regime({**_metrics(-0.2, -0.53), "flight_speed": 10.0}) == "a windmilling wing"
