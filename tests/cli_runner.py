"""``run_main``: the CLI run in this process as a user types it, with its exit code and both streams."""

from __future__ import annotations

import pytest

from flapocp.cli import main


def run_main(argv: list[str], capsys: pytest.CaptureFixture) -> tuple[int, str, str]:
    """``flapocp ARGV``: (exit code, stdout, stderr); an argparse exit counts as its code."""
    try:
        code = main(argv)
    except SystemExit as exit_:
        code = int(exit_.code or 0)
    out, err = capsys.readouterr()
    return code, out, err
