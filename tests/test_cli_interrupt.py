"""Ctrl-C: exit code 130, the one line ``interrupted`` on stderr, no traceback, nothing half-written; what finished is kept."""

import csv
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flapocp import cli
from flapocp.executors import shielded
from cli_runner import run_main

# real SIGINTs: delivered even under a harness that started pytest with SIGINT ignored
pytestmark = pytest.mark.usefixtures("sigint_delivered")

SWEEP = ["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "2:8:4", "--workers", "1"]



def test_interrupted_sweep_is_130_and_keeps_the_finished_point(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    import flapocp.studies.sweep

    def interrupted(problem, key, values, workers, dask, on_rows, *rest):  # noqa: ANN001
        on_rows([{"index": 0, "value": values[0], "status": "optimal", "success": True, "wall_time_s": 0.1}])
        raise KeyboardInterrupt

    monkeypatch.setattr(flapocp.studies.sweep, "sweep", interrupted)
    out = tmp_path / "sweep"
    code, stdout, err = run_main([*SWEEP, "--out", str(out)], capsys)
    assert code == 130 and stdout == ""
    assert re.fullmatch(r"\[1/4\] kinematics\.frequency=2: optimal \(0\.10 s; elapsed 0 s, ETA 0 s\)\n"
                        r"interrupted after 1 of 4 points: .*sweep\.csv holds them \(the others have status interrupted; --resume .* runs them\)\ninterrupted\n", err), err
    # the finished point is kept, written whole (tests/test_cli_sweep_interrupt.py checks the rows)
    assert (out / "sweep.csv").read_text().count("\n") == 5  # the header, the finished row, three interrupted


def test_a_swallowed_ctrl_c_keeps_only_what_succeeded(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    """CasADi turns a KeyboardInterrupt inside IPOPT into a failed solve; the layers above go
    on. The command must still end with 130, and keep no point that failed after the Ctrl-C
    (the failure may be the interrupt's): only converged points, the others interrupted."""
    import flapocp.studies.sweep

    real_sweep = flapocp.studies.sweep.sweep

    def swallowing(*args, **kwargs):  # noqa: ANN002, ANN003
        try:
            os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C, caught like CasADi does
            time.sleep(0.01)
        except KeyboardInterrupt:
            pass
        return real_sweep(*args, **kwargs)

    monkeypatch.setattr(flapocp.studies.sweep, "sweep", swallowing)
    out = tmp_path / "sweep"
    code, stdout, err = run_main([*SWEEP, "--out", str(out), "--json"], capsys)
    assert code == 130 and stdout == "" and err.endswith("interrupted\n") and "Traceback" not in err
    if out.exists():  # a point can succeed before a re-delivered Ctrl-C lands
        with (out / "sweep.csv").open() as handle:
            statuses = {row["status"] for row in csv.DictReader(handle)}
        assert statuses <= {"converged", "interrupted"} and "interrupted" in statuses


def test_interrupted_pareto_and_evaluate_are_130(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    import flapocp.api
    import flapocp.studies.pareto

    def interrupted(*_: object, **__: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(flapocp.studies.pareto, "front", interrupted)
    monkeypatch.setattr(flapocp.api, "evaluate", interrupted)
    for args in (["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,net_thrust", "--points", "3"],
                 ["evaluate", "bird_scale_rigid"]):
        code, stdout, err = run_main([*args, "--out", str(tmp_path / "x")], capsys)
        assert (code, stdout, err) == (130, "", "interrupted\n")
        assert not (tmp_path / "x").exists()


@pytest.fixture
def no_redelivery(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli._CtrlC, "RETRY_S", 3600.0)


@pytest.mark.usefixtures("no_redelivery")
def test_ctrl_c_raises_mutes_stderr_and_restores_both(capfd: pytest.CaptureFixture) -> None:
    ctrl_c = cli._CtrlC()
    stderr = sys.stderr
    with ctrl_c:
        assert signal.getsignal(signal.SIGINT) == ctrl_c._handler
        with pytest.raises(KeyboardInterrupt):
            ctrl_c._handler(signal.SIGINT, sys._getframe())
        sys.stderr.write("python noise\n")
        os.write(2, b"C noise\n")  # a solver stopping, from C
        with pytest.raises(KeyboardInterrupt):
            ctrl_c.check()
    assert sys.stderr is stderr and signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert "noise" not in capfd.readouterr().err
    os.write(2, b"heard\n")
    assert capfd.readouterr().err == "heard\n"


@pytest.mark.usefixtures("no_redelivery")
def test_ctrl_c_does_not_break_a_shielded_block() -> None:
    ctrl_c = cli._CtrlC()
    with ctrl_c:
        with shielded():
            ctrl_c._handler(signal.SIGINT, sys._getframe())  # clean-up finishes
        with pytest.raises(KeyboardInterrupt):
            ctrl_c._handler(signal.SIGINT, sys._getframe())


def test_a_swallowed_ctrl_c_is_redelivered() -> None:
    """The first delivery is caught (as CasADi does inside IPOPT); the next lands in Python code."""
    ctrl_c = cli._CtrlC()
    with ctrl_c:
        try:
            ctrl_c._handler(signal.SIGINT, sys._getframe())
        except KeyboardInterrupt:
            pass
        with pytest.raises(KeyboardInterrupt):
            deadline = time.monotonic() + 5
            while time.monotonic() < deadline:
                time.sleep(0.001)


def _interrupt_after_start(tmp_path: Path, *args: str) -> tuple[int, str, float]:
    """Run ``flapocp solve ... --out DIR``, press Ctrl-C (SIGINT to the process group, as a
    terminal does) half a second after its start line, and return code, stderr, seconds to exit."""
    process = subprocess.Popen(
        [sys.executable, "-m", "flapocp", "solve", *args, "--out", str(tmp_path / "out")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )
    first = process.stderr.readline()
    assert first.startswith("solving "), first
    time.sleep(0.5)
    os.killpg(process.pid, signal.SIGINT)
    pressed = time.monotonic()
    out, err = process.communicate(timeout=120)
    assert out == ""
    return process.returncode, first + err, time.monotonic() - pressed


def test_ctrl_c_stops_a_real_solve(tmp_path: Path) -> None:
    """In-process IPOPT: before, CasADi swallowed the Ctrl-C and the command wrote its result."""
    code, err, seconds = _interrupt_after_start(tmp_path, "bird_scale_flexible_max_efficiency")
    assert code == 130, err
    assert err.splitlines()[-1] == "interrupted" and "Traceback" not in err, err
    assert not (tmp_path / "out").exists()
    assert seconds < 30


def test_ctrl_c_stops_worker_processes(tmp_path: Path) -> None:
    code, err, seconds = _interrupt_after_start(tmp_path, "bird_scale_flexible_max_efficiency", "--starts", "4",
                                                "--workers", "2")
    assert code == 130 and err.splitlines()[-1] == "interrupted" and "Traceback" not in err, err
    assert not (tmp_path / "out").exists()
    assert seconds < 10  # the workers are terminated, not waited for


def test_an_ignored_sigint_stays_ignored() -> None:
    """A background job of a script starts with SIGINT ignored; flapocp must not undo that."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with cli._CtrlC():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)



def test_interrupted_multi_start_keeps_its_best_finished_start(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    """Ctrl-C after two of four starts: --out holds the better of the two, status interrupted,
    with every start's status (issue #24)."""
    import flapocp.api
    from flapocp.spec import load_problem

    problem = load_problem("bird_scale_max_efficiency")
    real = [flapocp.api.solve(problem, starts=1) for _ in range(2)]
    real[1].objective = {**real[1].objective, "value": real[1].objective["value"] + 0.01}  # the better one

    def two_starts_then_ctrl_c(*_: object, on_start, **__: object) -> None:  # noqa: ANN001
        for index, solution in enumerate(real):
            on_start({"index": index, "status": solution.status, "solution": solution})
        raise KeyboardInterrupt

    monkeypatch.setattr(flapocp.api, "solve", two_starts_then_ctrl_c)
    out = tmp_path / "solve"
    code, stdout, err = run_main(["solve", "bird_scale_max_efficiency", "--starts", "4", "--out", str(out)], capsys)
    assert code == 130 and stdout == "" and err.endswith("interrupted\n"), err
    assert "interrupted after 2 of 4 starts" in err
    document = json.loads((out / "solution.json").read_text())
    assert document["status"] == "interrupted" and document["success"] is False
    assert document["starts"]["statuses"] == ["optimal", "optimal", "interrupted", "interrupted"]
    assert document["starts"]["best_start"] == 1
    assert document["objective"]["value"] == pytest.approx(real[1].objective["value"])
