"""The Strouhal study (issue #27, item 3): its rows, its CSV and its failure rows."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from flapocp.api import OCP, evaluate, load
from flapocp.studies import strouhal_optimum as study

#: Relative agreement of a St column with f·amplitude/V recomputed from the row's own columns.
ST_RTOL = 1e-9


def _read(path: Path) -> tuple[list[str], list[dict]]:
    with path.open(newline="", encoding="utf-8") as handle:
        reader = csv.reader(handle)
        header = next(reader)
        body = list(reader)
    # complete: every line has every column (an interrupted write would leave a short last line)
    assert all(len(line) == len(header) for line in body)
    return header, [dict(zip(header, line)) for line in body]


def test_continuation_walks_outwards_from_the_nominal_airspeed() -> None:
    order = study.continuation_order((8.0, 6.0, 12.0, 10.0, 14.0), nominal=10.0)
    assert order == [(10.0, None), (12.0, 10.0), (14.0, 12.0), (8.0, 10.0), (6.0, 8.0)]
    # a nominal speed off the grid starts at its nearest point, every point once
    order = study.continuation_order((5.0, 6.0, 7.0), nominal=9.0)
    assert order == [(7.0, None), (6.0, 7.0), (5.0, 6.0)]


def test_quick_pigeon_csv_rows_and_strouhal_columns(tmp_path: Path) -> None:
    assert study.main(["--quick", "--cases", "pigeon", "--out", str(tmp_path)]) == 0
    header, rows = _read(tmp_path / "strouhal_optimum.csv")
    assert (tmp_path / "strouhal_optimum.png").stat().st_size > 10_000
    # written through a temporary file and a rename: nothing else is left in the directory
    assert sorted(p.name for p in tmp_path.iterdir()) == ["strouhal_optimum.csv", "strouhal_optimum.png"]
    for column in ("airspeed [m/s]", "frequency [Hz]", "flap_amplitude [rad]", "semi_span [m]", "strouhal [-]",
                   "strouhal_peak_to_peak [-]", "mean_power [W]", "status", "status_cold", "status_warm"):
        assert column in header
    # every number carries its unit: only words, flags and counts go without brackets
    unitless = {"case", "problem", "aero_model", "status", "success", "start", "objective", "in_taylor_band_pp",
                "at_bound", "active_constraints", "iterations", "status_cold", "status_warm"}
    assert [name for name in header if not name.endswith("]") and name not in unitless] == []
    speeds = study.CASES[study.CASE_KEYS.index("pigeon")].quick_airspeeds
    assert [(r["aero_model"], float(r["airspeed [m/s]"])) for r in rows] == [
        (model, speed) for model in study.AERO_MODELS for speed in speeds]
    for row in rows:
        assert row["status"] and row["status_cold"]
        # the first point (the problem's own 10 m/s) is cold only; the next one is also warm-started from it
        first = float(row["airspeed [m/s]"]) == 10.0
        assert (row["status_warm"] == "") == first and (row["warm_from [m/s]"] == "") == first
        assert row["success"] == "True", row
        f, phi, b, v = (float(row[k]) for k in ("frequency [Hz]", "flap_amplitude [rad]", "semi_span [m]",
                                                 "airspeed [m/s]"))
        assert math.isclose(float(row["strouhal [-]"]), f * phi * b / v, rel_tol=ST_RTOL)
        assert math.isclose(float(row["strouhal_peak_to_peak [-]"]), f * 2 * b * math.sin(phi) / v, rel_tol=ST_RTOL)
        band = study.TAYLOR_BAND[0] <= float(row["strouhal_peak_to_peak [-]"]) <= study.TAYLOR_BAND[1]
        assert row["in_taylor_band_pp"] == str(band)
        # trimmed: the wing carries half the 0.40 kg pigeon's weight
        assert math.isclose(float(row["mean_lift [N]"]), 0.40 * 9.81 / 2, rel_tol=1e-6)


def test_a_row_is_the_orbit_at_its_own_variables() -> None:
    # the finite-span optimum at 12 m/s, replayed by evaluate with its variables fixed
    (row,) = [r for r in study.run_curve(study.Curve(study.CASES[study.CASE_KEYS.index("pigeon")], "finite_span",
                                                     (12.0,), quick=True))]
    assert row["success"]
    fixed = {path: row[f"{column} [{unit}]"] for path, column, unit in study.ROW_VARIABLES
             if row[f"{column} [{unit}]"] is not None}
    replay = evaluate(load("pigeon_cruise_min_power", {"aero.model": "finite_span", "aero.airspeed": 12.0,
                                                       "discretization.intervals": study.QUICK_INTERVALS, **fixed}))
    assert math.isclose(replay.metrics["mean_power"], row["mean_power [W]"], rel_tol=1e-5)
    assert math.isclose(replay.metrics["strouhal_peak_to_peak"], row["strouhal_peak_to_peak [-]"], rel_tol=1e-9)


class _FailsAt12(OCP):
    """An OCP whose every solve at 12 m/s raises, as a solver crash would."""

    def solve(self, values=None, bounds=None, warm_start=None):  # noqa: ANN001, ANN201
        if (values or {}).get("aero.airspeed") == 12.0:
            raise RuntimeError("solver crashed\nsecond line")
        return super().solve(values, bounds, warm_start)


def test_a_failed_point_is_a_row_with_its_status(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(study, "OCP", _FailsAt12)
    assert study.main(["--quick", "--cases", "pigeon", "--aero", "quasi_steady", "--out", str(tmp_path)]) == 0
    _, rows = _read(tmp_path / "strouhal_optimum.csv")
    assert [float(r["airspeed [m/s]"]) for r in rows] == [10.0, 12.0]
    good, failed = rows
    assert good["success"] == "True" and good["status"] == "optimal"
    assert failed["success"] == "False"
    assert failed["status"] == failed["status_cold"] == failed["status_warm"] == "error: solver crashed"
    assert failed["strouhal [-]"] == "" and failed["in_taylor_band_pp"] == ""


def test_bad_options_stop_with_a_message(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as stop:
        study.main(["--aero", "vortex_lattice"])
    assert stop.value.code == 2
    assert "allowed: quasi_steady, theodorsen, finite_span" in capsys.readouterr().err


def _curve(case: str, model: str, speeds: tuple[float, ...]) -> list[dict]:
    return study.run_curve(study.Curve(study.CASES[study.CASE_KEYS.index(case)], model, speeds))


@pytest.mark.slow
def test_finite_span_moves_the_pigeon_into_the_band_and_the_rigid_wing_above_it() -> None:
    # the study's two headline answers on the named problems' own 40-interval grids (docs/strouhal.md)
    low, high = study.TAYLOR_BAND
    pigeon = {model: _curve("pigeon", model, (9.0, 10.0, 11.0)) for model in ("quasi_steady", "finite_span")}
    for quasi, finite in zip(pigeon["quasi_steady"], pigeon["finite_span"]):
        assert quasi["success"] and finite["success"]
        # 2-D strips flap far below the birds' band; the finite-span strips inside it, at twice the St or more
        assert quasi["strouhal_peak_to_peak [-]"] < low <= finite["strouhal_peak_to_peak [-]"] <= high
        assert finite["strouhal_peak_to_peak [-]"] > 2 * quasi["strouhal_peak_to_peak [-]"]
    rigid = {model: _curve("rigid", model, (6.0, 8.0)) for model in ("theodorsen", "finite_span")}
    for theodorsen, finite in zip(rigid["theodorsen"], rigid["finite_span"]):
        assert theodorsen["success"] and finite["success"]
        # the rigid wing at fixed lift: 2-D Theodorsen strips inside the band, finite span above it
        assert low <= theodorsen["strouhal_peak_to_peak [-]"] <= high < finite["strouhal_peak_to_peak [-]"]


def test_a_failed_figure_leaves_the_old_table(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # the CSV and the PNG land together (flapocp.files.staged_folder), not the table alone
    (tmp_path / "strouhal_optimum.csv").write_text("old\n")

    def broken_plot(rows, path) -> None:
        raise RuntimeError("matplotlib failed")

    monkeypatch.setattr(study, "plot", broken_plot)
    with pytest.raises(RuntimeError, match="matplotlib failed"):
        study.main(["--quick", "--cases", "pigeon", "--aero", "quasi_steady", "--out", str(tmp_path)])
    assert (tmp_path / "strouhal_optimum.csv").read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["strouhal_optimum.csv"]
