"""Ctrl-C during a sweep keeps what finished: the finished rows are written whole (sweep.csv and
sweep.png), the command exits 130 with the line `interrupted`."""

from __future__ import annotations

import csv
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flapocp.cli import main
import flapocp.studies.sweep as sweep_module

# real SIGINTs: delivered even under a harness that started pytest with SIGINT ignored
pytestmark = pytest.mark.usefixtures("sigint_delivered")


def test_interrupted_sweep_writes_the_finished_rows(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    real_sweep = sweep_module.sweep

    def two_points_then_ctrl_c(problem, key, values, workers, dask, report):
        rows = real_sweep(problem, key, values[:2], 1, None, report)  # the first two finish and are reported
        assert len(rows) == 2
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep_module, "sweep", two_points_then_ctrl_c)
    out = tmp_path / "sweep"
    code = main(["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "3:5:5",
                 "--workers", "1", "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 130
    assert captured.err.splitlines()[-1] == "interrupted"
    assert "interrupted after 2 of 5 points" in captured.err
    assert "written" not in captured.out
    with (out / "sweep.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [float(row["value [Hz]"]) for row in rows] == [3.0, 3.5, 4.0, 4.5, 5.0]
    assert [row["status"] for row in rows] == ["converged"] * 2 + ["interrupted"] * 3
    assert (out / "sweep.png").is_file()
    # --resume runs the three that did not finish, and only those
    monkeypatch.setattr(sweep_module, "sweep", real_sweep)
    code = main(["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "3:5:5",
                 "--workers", "1", "--resume", str(out)])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "resuming" in captured.err and "2 of 5 points kept, 3 to run" in captured.err
    assert captured.err.count("[3/3]") == 1 and "[4/" not in captured.err
    with (out / "sweep.csv").open() as handle:
        resumed = list(csv.DictReader(handle))
    assert [row["status"] for row in resumed] == ["converged"] * 5
    assert resumed[:2] == rows[:2]  # the kept rows as they were
    # another sweep's values are refused, naming what the folder holds
    code = main(["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "3:5:4",
                 "--resume", str(out)])
    assert code == 2 and "holds another study" in capsys.readouterr().err


def test_a_real_ctrl_c_in_a_serial_sweep_keeps_the_finished_points(tmp_path: Path) -> None:
    """SIGINT as a terminal sends it, during CasADi's C code: it surfaced as a SystemError that
    lost every finished point (issue #24)."""
    out = tmp_path / "sweep"
    process = subprocess.Popen(
        [sys.executable, "-m", "flapocp", "sweep", "bird_scale_flexible_max_efficiency", "--param", "aero.airspeed",
         "--values", "5:8:12", "--workers", "1", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = []
    for line in process.stderr:  # wait for two finished points, then press Ctrl-C
        lines.append(line)
        if line.startswith("[2/12]"):
            time.sleep(0.3)  # inside the third point's solve
            process.send_signal(signal.SIGINT)
            break
    err = "".join(lines) + process.stderr.read()
    assert process.wait(timeout=120) == 130, err
    assert err.splitlines()[-1] == "interrupted" and "Traceback" not in err and "internal error" not in err
    assert (out / "sweep.csv").is_file(), err
    with (out / "sweep.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 12 and [row["status"] for row in rows[:2]] == ["optimal", "optimal"]
    assert rows[-1]["status"] == "interrupted"
