"""studies/uvlm_strips: the rigid rows' strip columns refreshed against the stored UVLM, nothing else touched."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest

from flapocp.studies import uvlm_strips

RESULTS = Path(__file__).resolve().parents[2] / "results"
CASE = "k0.2_flap"
#: the gap cell is strip / UVLM - 1 of the row's own cells, to their 12 printed digits
GAP_TOLERANCE = 1e-9


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def test_refresh_rewrites_only_the_strip_columns_of_the_wanted_case(tmp_path: Path) -> None:
    for name in ("uvlm_comparison.csv", "uvlm_reference.json"):
        shutil.copy(RESULTS / name, tmp_path / name)
    before = _rows(tmp_path / "uvlm_comparison.csv")
    assert uvlm_strips.main(["--out", str(tmp_path), "--cases", CASE]) == 0
    after = _rows(tmp_path / "uvlm_comparison.csv")
    assert [row["case"] for row in after] == [row["case"] for row in before]
    strip_prefixes = tuple(f"{prefix}_" for prefix in uvlm_strips.PREFIX.values())
    for old, new in zip(before, after):
        for key, value in old.items():
            strip_column = key.startswith(strip_prefixes) and "_uvlm_" not in key and "_replay_" not in key \
                and "_peak_" not in key
            if old["case"] != CASE or not strip_column:
                assert new[key] == value, (old["case"], key)
    row = next(r for r in after if r["case"] == CASE)
    for prefix in uvlm_strips.PREFIX.values():
        for metric, unit in (("mean_lift", "N"), ("mean_power", "W"), ("mean_thrust", "N")):
            strip, uvlm = float(row[f"{prefix}_{metric} [{unit}]"]), float(row[f"uvlm_{metric} [{unit}]"])
            assert float(row[f"{prefix}_gap_{metric} [-]"]) == pytest.approx(strip / uvlm - 1, abs=GAP_TOLERANCE)
    assert (tmp_path / "uvlm_comparison.png").stat().st_size > 0


def test_unknown_case_is_a_usage_error(tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as exit_info:
        uvlm_strips.main(["--out", str(tmp_path), "--cases", "no_such_case"])
    assert exit_info.value.code == 2


@pytest.mark.parametrize("study, argv", [(uvlm_strips, []), (uvlm_strips, ["--set", "aero.strips=8"]),
                                         ("uvlm_convergence", ["--refit"]),
                                         ("uvlm_convergence", ["--cases", "AR6_flap", "--core-scale", "0.5"])])
def test_an_out_folder_without_the_stored_runs_is_one_line_and_exit_2(
        study, argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Before anything is flown or written: the folder and the two files it lacks, no traceback."""
    from flapocp.studies import uvlm_convergence

    main = uvlm_convergence.main if study == "uvlm_convergence" else study.main
    with pytest.raises(SystemExit) as exit_info:
        main(["--out", str(tmp_path / "empty"), *argv])
    assert exit_info.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert "uvlm_reference.json or uvlm_comparison.csv" in last and "Traceback" not in last
    assert not (tmp_path / "empty").exists()
