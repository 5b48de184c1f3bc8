"""Ctrl-C during a sweep keeps what finished: the finished rows are written whole (sweep.csv and
sweep.png), the command exits 130 with the line `interrupted`."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from flapocp.cli import main
import flapocp.studies.sweep as sweep_module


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
    assert [float(row["value [Hz]"]) for row in rows] == [3.0, 3.5]
    assert (out / "sweep.png").is_file()
