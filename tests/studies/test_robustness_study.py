"""The robustness study's summary (``python -m flapocp.studies.robustness``) names only the
problems it sampled: ``--count 2`` drew instances of two problems and printed "0/0 solved" for
the other three. The solves are replaced by rows: the summary is what is tested."""

from __future__ import annotations

import pytest

from flapocp.studies import robustness as study


def test_the_summary_names_only_sampled_problems(monkeypatch: pytest.MonkeyPatch, tmp_path,
                                                 capsys: pytest.CaptureFixture) -> None:
    sampled = study.PROBLEMS[:2]
    rows = [{"index": i, "problem": name, "status": "optimal", "success": i == 0, "objective": 1.0,
             "wall_time_s": 0.1, "overrides": ""} for i, name in enumerate(sampled)]
    monkeypatch.setattr(study, "run", lambda count, seed, workers: rows)
    assert study.main(["--count", "2", "--workers", "1", "--out", str(tmp_path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "0/0" not in "\n".join(lines)
    assert [line.split()[0] for line in lines[:-1]] == list(sampled)
    assert lines[-1] == "all 1/2 solved"
    assert (tmp_path / "robustness.csv").is_file()
