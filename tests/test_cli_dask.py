"""``--dask ADDRESS`` without the optional dask extra, or with no scheduler at the address: one
``error:`` line ending in ``(allowed: ...)``, exit 2, for every command that takes the flag, and
(without the extra) before any work: no ``solving`` line, no point run."""

from __future__ import annotations

import socket
import sys
from pathlib import Path

import pytest

from flapocp.executors import DASK_HINT, WITHOUT_DASK
from cli_runner import run_main

COMMANDS = [
    ["solve", "bird_scale_max_efficiency", "--starts", "2"],
    ["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "4,5"],
    ["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,net_thrust", "--points", "3"],
]


@pytest.mark.parametrize("argv", COMMANDS, ids=lambda argv: argv[0])
def test_missing_dask_extra_is_one_line_exit_2_before_any_work(argv: list[str], monkeypatch: pytest.MonkeyPatch,
                                                               tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import raises ImportError
    monkeypatch.setitem(sys.modules, "distributed", None)
    out = ["--out", str(tmp_path / "out")] if argv[0] != "solve" else []
    code, stdout, stderr = run_main([*argv, *out, "--dask", "localhost:8786"], capsys)
    assert code == 2
    assert stderr == f"error: {DASK_HINT} (allowed: {WITHOUT_DASK})\n"
    assert "'.[dask]'" in stderr and "flapocp[" not in stderr  # flapocp is installed from a checkout
    assert stdout == ""
    assert not (tmp_path / "out").exists()


def _free_port() -> int:
    """A local port with (almost surely) nothing listening on it."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_no_scheduler_at_the_address_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dask = pytest.importorskip("dask")
    pytest.importorskip("dask.distributed")
    address = f"tcp://127.0.0.1:{_free_port()}"
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):  # not dask's 30 s
        code, stdout, stderr = run_main([*COMMANDS[1], "--out", str(tmp_path / "out"), "--dask", address], capsys)
    assert code == 2
    last = stderr.strip().splitlines()[-1]
    assert last.startswith(f"error: --dask: {address}: cannot connect to a dask scheduler")
    assert last.endswith("(allowed: the address of a running dask.distributed scheduler, e.g. tcp://HOST:8786)")
    assert "internal error" not in stderr


@pytest.mark.parametrize("address", ["foo://x:1", "localhost:abc"])
def test_a_malformed_address_is_one_line_exit_2(address: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # dask's address parser raises ValueError: the user's address, not 'internal error', exit 3
    pytest.importorskip("dask.distributed")
    code, _, stderr = run_main([*COMMANDS[1], "--out", str(tmp_path / "out"), "--dask", address], capsys)
    assert code == 2 and "internal error" not in stderr
    assert stderr.strip().splitlines()[-1].startswith(f"error: --dask: {address}: not a dask scheduler address (")
    assert not (tmp_path / "out").exists()


def test_the_library_raises_the_same_error_without_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    from flapocp.executors import DaskInputError, run_chunks

    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(DaskInputError) as info:
        list(run_chunks(len, [[1], [2]], workers=2, dask_address="localhost:8786"))
    assert str(info.value) == f"{DASK_HINT} (allowed: {WITHOUT_DASK})"
