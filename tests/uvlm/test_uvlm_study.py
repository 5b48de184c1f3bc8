"""The UVLM comparison study: its reference file matches its case list, and the study writes its
three files (one case, tiny meshes, so that it runs in seconds)."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import asdict
from pathlib import Path

import pytest

from flapocp.spec import load_problem
from flapocp.studies import uvlm_comparison as study

REFERENCE = Path(__file__).resolve().parents[2] / "results" / "uvlm_reference.json"


def test_reference_file_matches_the_cases() -> None:
    """Each reference case is one of CASES and its overrides rebuild the case's wing and motion."""
    document = json.loads(REFERENCE.read_text(encoding="utf-8"))
    by_name = {case.name: case for case in study.CASES}
    assert [c["name"] for c in document["cases"]] == list(by_name)
    for entry in document["cases"]:
        case = by_name[entry["name"]]
        definition = asdict(case)
        assert entry["definition"].pop("name") == definition.pop("name")
        assert entry["definition"] == pytest.approx(definition)
        problem = load_problem(entry["problem"], {**entry["overrides"], "aero.model": "finite_span"})
        aspect_ratio = 2 * problem.wing.semi_span / problem.wing.chord
        k = math.pi * problem.value("kinematics.frequency") * problem.wing.chord / problem.value("aero.airspeed")
        assert aspect_ratio == pytest.approx(case.aspect_ratio) and k == pytest.approx(case.reduced_frequency)
        assert problem.value("aero.cd0") == 0 and problem.value("aero.stall_angle") == pytest.approx(math.pi / 2)
        assert set(entry["uvlm"]) == {"mean_lift", "mean_thrust", "net_thrust", "mean_power", "efficiency"}
        assert entry["settings"]["spanwise_panels"] == study.REFINED.spanwise_panels


def test_study_writes_its_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("pterasoftware")
    monkeypatch.setattr(study, "BASE", study.Resolution(4, 2))
    monkeypatch.setattr(study, "REFINED", study.Resolution(6, 3))
    assert study.main(["--out", str(tmp_path), "--cases", "AR6_k0.6_pitch"]) == 0
    rows = list(csv.DictReader((tmp_path / "uvlm_comparison.csv").open(encoding="utf-8")))
    assert len(rows) == 1 and rows[0]["case"] == "AR6_k0.6_pitch"
    assert "uvlm_mean_power [W]" in rows[0] and "fs_gap_efficiency [-]" in rows[0]
    assert float(rows[0]["uvlm_mean_thrust [N]"]) > 0
    document = json.loads((tmp_path / "uvlm_reference.json").read_text(encoding="utf-8"))
    case = next(c for c in study.CASES if c.name == "AR6_k0.6_pitch")
    assert document["cases"][0]["settings"]["cycles"] == study.cycles(case) == 6  # k = 0.6: 25 chords
    assert (tmp_path / "uvlm_comparison.png").stat().st_size > 0


def test_flexible_rows_replace_only_their_own() -> None:
    """A flexible run's rows replace the old rows of the same cases; the others stay, unchanged,
    and the header gains the new columns after the old ones."""
    old = [{"case": "bird_scale_rigid", "uvlm_mean_lift [N]": "1.76"},
           {"case": "flex_E0.2GPa", "uvlm_mean_lift [N]": "9"}]
    new = [{"case": "flex_E0.2GPa", "uvlm_mean_lift [N]": 1.825, "youngs_modulus [Pa]": 2e8}]
    header, rows = study.merge_rows(old, new)
    assert header == ["case", "uvlm_mean_lift [N]", "youngs_modulus [Pa]"]
    assert rows == [old[0], {"case": "flex_E0.2GPa", "uvlm_mean_lift [N]": "1.825", "youngs_modulus [Pa]": "200000000"}]


def test_flexible_case_problems_keep_the_mass() -> None:
    """The fixed-E cases are bird_scale_flexible at their E, inviscid, with the wing's mass kept."""
    for name in ("flex_E0.05GPa", "flex_E0.2GPa"):
        problem = study.flexible_problem(name, "finite_span")
        assert problem.structure.model == "flexible" and problem.aero.model == "finite_span"
        assert problem.value("structure.youngs_modulus") == study.FLEXIBLE_CASES[name]
        assert problem.value("aero.cd0") == 0 and problem.value("aero.stall_angle") == pytest.approx(math.pi / 2)
        assert problem.wing.density > 0
