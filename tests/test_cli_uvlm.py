"""`evaluate --aero uvlm` and `solve --verify-uvlm` without the optional PteraSoftware: one
line naming the extra, exit 2, before any solve (the UVLM itself is tested in tests/uvlm)."""

from __future__ import annotations

import sys

import pytest

from flapocp.cli import main
from flapocp.uvlm import INSTALL_HINT
from flapocp.uvlm.errors import WITHOUT_UVLM


@pytest.fixture()
def no_pterasoftware(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pterasoftware", None)  # import raises ImportError


@pytest.mark.parametrize("argv", [
    ["evaluate", "bird_scale_rigid", "--aero", "uvlm"],
    ["solve", "bird_scale_max_efficiency", "--verify-uvlm"],
])
def test_missing_extra_is_one_line_and_exit_2(argv: list[str], no_pterasoftware: None,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.err == f"error: {INSTALL_HINT} (allowed: {WITHOUT_UVLM})\n"
    assert captured.out == ""


def test_aero_choice_is_checked(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["evaluate", "bird_scale_rigid", "--aero", "vortex"])
    assert info.value.code == 2
    assert "invalid choice: 'vortex'" in capsys.readouterr().err


def _uvlm_block(replay: dict | None) -> dict:
    block = {"settings": {"pterasoftware_version": "5.1", "spanwise_panels": 12, "chordwise_panels": 6,
                          "steps_per_cycle": 40, "cycles": 3},
             "wall_time_s": 55.0, "replay": "the strip model's inviscid orbit", "strip_model": "quasi_steady",
             "uvlm": {"mean_lift": 0.8}, "strip_inviscid": {"mean_lift": 0.81}, "uvlm_gap": {"mean_lift": 0.012},
             "last_cycle_change": {"mean_lift": 1e-4}}
    if replay is not None:
        block["uvlm_replay"] = replay
    return block


def test_the_uvlm_table_says_whether_the_wing_keeps_its_mass(capsys: pytest.CaptureFixture[str]) -> None:
    from flapocp.cli.output import _print_uvlm

    _print_uvlm(_uvlm_block(None))
    assert "no stall, massless)" in capsys.readouterr().out
    _print_uvlm(_uvlm_block({"cross_sections": 13, "tip_error": 1.5e-15, "span_plunge_error": 0.0067,
                             "span_pitch_error": 0.0047}))
    out = capsys.readouterr().out
    assert "the wing keeps its mass)" in out and "massless" not in out
    assert "chain: 13 cross sections; tip 1.50e-15, straight panels 0.67% (w), 0.47% (theta)" in out
