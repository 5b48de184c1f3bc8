"""Smoke test of the seed-figure command (``python -m flapocp.studies.figures``, issue #6)."""

import csv
import math
from pathlib import Path

import pytest

from flapocp import analytic
from flapocp.studies import figures


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as stream:
        return list(csv.DictReader(stream))


def test_fig3_writes_png_and_csv_and_finds_the_exact_thrust_optimum(tmp_path: Path) -> None:
    assert figures.figure3(tmp_path, theta_a=(0.0, 0.2)).startswith("fig3:")
    png, table = tmp_path / "fig3.png", tmp_path / "fig3.csv"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = _rows(table)
    assert [float(row["theta_a"]) for row in rows] == [0.0, 0.2]
    zero, point = rows
    # IPOPT's thrust-optimal Sr0 = the exact p = 2 maximiser (5.708, analytic.py docstring)
    assert point["solve_status"] == "optimal"
    assert float(point["sr0_numeric"]) == pytest.approx(5.708, rel=5e-3)
    assert float(point["sr0_numeric"]) == pytest.approx(analytic.TWO_PI * float(point["st_exact"]), rel=1e-4)
    # eq. (9): zero lift at Sr0 = sqrt(6), St = 0.39, for theta_A = 0; no thrust maximum there
    assert float(zero["st_zero_lift_eq9"]) == pytest.approx(math.sqrt(6.0) / analytic.TWO_PI, rel=1e-12)
    assert float(zero["st_zero_lift_exact"]) == pytest.approx(0.390, abs=1e-3)
    assert math.isnan(float(zero["st_numeric"]))


def test_main_rejects_an_unknown_figure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert figures.main(["--out", str(tmp_path), "--only", "fig9"]) == 2
    assert "fig9" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_main_fig4_on_a_small_grid(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    small = lambda out: figures.figure4(out, strouhal=(0.1, 0.3), theta_a=(0.1,), theta0=(0.2,))  # noqa: E731
    monkeypatch.setitem(figures.BUILDERS, "fig4", small)
    assert figures.main(["--out", str(tmp_path), "--only", "fig4"]) == 0
    assert (tmp_path / "fig4.png").stat().st_size > 0
    rows = _rows(tmp_path / "fig4.csv")
    assert len(rows) == 2
    for row in rows:  # drag-free rigid wing: |P| >= P_net = V T, so 0 < eta_abs <= 1 (analytic.py)
        assert 0.9 < float(row["eta_model_absolute"]) <= 1.0 + 1e-6
