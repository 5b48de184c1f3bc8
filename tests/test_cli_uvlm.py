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
