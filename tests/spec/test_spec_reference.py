"""Every schema field is documented, and docs/problem-file.md is the generated reference."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import pytest
import yaml

from flapocp.spec import (
    FOURIER_PATHS, FREE_ALLOWED, METRIC_DOCS, METRIC_UNITS, METRICS, Aero, AngleLimits, Bound, Bounded,
    Discretization, Flight, FourierSeries, Kinematics, Objective, Problem, Solver, Structure, Wing,
    parse_problem,
)
from flapocp.spec.schema import Tail, WingRoot
from flapocp.spec.reference import EXAMPLE, FLIGHT_EXAMPLE, FREE_EXAMPLE, main, problem_file_reference

REPO = Path(__file__).resolve().parents[2]
DOCUMENTED = (Wing, Structure, Aero, Kinematics, Flight, Discretization, Solver, Problem, Objective, Bound,
              Bounded, FourierSeries, AngleLimits, WingRoot, Tail)
SECTION_KINDS = {"float", "value", "int", "bool", "enum", "options", "series", "limits", "trajectory", "record"}
RECORD_KINDS = {"float", "value", "coefficients", "interval", "optional"}


@pytest.mark.parametrize("cls", DOCUMENTED, ids=lambda c: c.__name__)
def test_every_field_has_doc_and_unit(cls: type) -> None:
    for f in fields(cls):
        doc, unit = f.metadata.get("doc"), f.metadata.get("unit")
        assert isinstance(doc, str) and doc.strip(), f"{cls.__name__}.{f.name} has no doc metadata"
        assert isinstance(unit, str), f"{cls.__name__}.{f.name} has no unit metadata"


def test_section_fields_have_rules() -> None:
    value_fields = set()
    for cls in (Wing, Structure, Aero, Kinematics, Flight, Discretization, Solver):
        for f in fields(cls):
            assert f.metadata["kind"] in SECTION_KINDS, f"{cls.key}.{f.name}"
            if f.metadata["kind"] == "value":
                value_fields.add(f"{cls.key}.{f.name}")
            if f.metadata["kind"] == "record":  # flight.wing_root, flight.tail: every number may be free
                record = f.metadata["cls"]
                assert record.key == f"{cls.key}.{f.name}"
                for g in fields(record):
                    assert g.metadata["kind"] == "value" and "range" in g.metadata, f"{record.key}.{g.name}"
                    value_fields.add(f"{record.key}.{g.name}")
    for cls in (FourierSeries, AngleLimits):
        for f in fields(cls):
            assert f.metadata["kind"] in RECORD_KINDS and "range" in f.metadata, f"{cls.__name__}.{f.name}"
    # the scalar variables, then the Fourier coefficients of free kinematics
    assert FREE_ALLOWED[len(value_fields):] == FOURIER_PATHS
    assert set(FREE_ALLOWED[:len(value_fields)]) == value_fields


def test_units() -> None:
    assert set(METRIC_UNITS) == set(METRICS) == set(METRIC_DOCS)
    assert {m: METRIC_UNITS[m] for m in METRICS[10:]} == {
        "strouhal_peak_to_peak": "", "peak_tip_deflection": "m", "peak_tip_twist": "rad",
        "cost_of_transport": "", "body_drag_power": "W", "flight_speed": "m/s", "climb_rate": "m/s",
        "body_pitch_mean": "rad", "body_pitch_range": "rad"}
    assert {f.name: f.metadata["unit"] for f in fields(Flight)} == {
        "mass": "kg", "gravity": "m/s^2", "body_drag_area": "m^2", "model": "", "pitch_inertia": "kg m^2",
        "wing_root": "", "tail": ""}
    assert {f.name: f.metadata["unit"] for f in fields(WingRoot)} == {"x": "m", "z": "m"}
    assert {f.name: f.metadata["unit"] for f in fields(Tail)} == {
        "area": "m^2", "aspect_ratio": "", "x": "m", "z": "m", "incidence": "rad", "cd0": "", "lift_slope": "1/rad"}
    assert METRIC_UNITS["mean_lift"] == "N" and METRIC_UNITS["mean_power"] == "W"
    assert METRIC_UNITS["peak_root_stress"] == "Pa" and METRIC_UNITS["efficiency"] == ""
    units = {f.name: f.metadata["unit"] for f in fields(Kinematics)}
    assert units["frequency"] == "Hz" and units["phase"] == "rad" and units["heave_amplitude"] == "m"
    assert units["flap"] == units["pitch"] == "rad" and units["harmonics"] == ""
    assert {f.name: f.metadata["unit"] for f in fields(FourierSeries)} == {"mean": "rad", "sin": "rad", "cos": "rad"}
    limits = {f.name: f.metadata["unit"] for f in fields(AngleLimits)}
    assert limits == {"flap_angle": "rad", "pitch_angle": "rad", "flap_rate": "rad/s", "pitch_rate": "rad/s",
                      "flap_acceleration": "rad/s^2", "pitch_acceleration": "rad/s^2"}
    assert {f.name: f.metadata["unit"] for f in fields(Structure)}["youngs_modulus"] == "Pa"


def test_docs_file_is_the_generated_reference() -> None:
    path = REPO / "docs" / "problem-file.md"
    # (DOC_PATH, where --write puts it, is this file in a source checkout; not in an installed wheel)
    stale = "docs/problem-file.md is missing or stale: run `python -m flapocp.spec.reference --write`"
    assert path.is_file(), stale
    assert path.read_text(encoding="utf-8") == problem_file_reference(), stale


def test_reference_covers_every_key() -> None:
    text = problem_file_reference()
    for cls in (Wing, Structure, Aero, Kinematics, Flight, Discretization, Solver):
        assert f"## `{cls.key}`" in text
        for f in fields(cls):
            assert f"| `{f.name}` |" in text and f.metadata["doc"] in text
    for cls in (FourierSeries, AngleLimits, WingRoot, Tail):
        for f in fields(cls):
            assert f"| `{f.name}` |" in text and f.metadata["doc"].replace("|", "\\|") in text, f.name
    for m in METRICS:
        assert f"| `{m}` |" in text
    assert "### Free-form kinematics (`type: free`)" in text
    words = " ".join(text.split())
    for rule in ("`kinematics.flap.sin.K`, `kinematics.flap.cos.K`, `kinematics.pitch.mean`, "
                 "`kinematics.pitch.sin.K`, `kinematics.pitch.cos.K`, with K the harmonic number",
                 "Phase anchor: `flap.cos` entry 1 is always 0", "Padding: a list shorter than `harmonics`",
                 "`representation: collocated` makes the motion free at every collocation point", "`guess_from_harmonic: true` solves"):
        assert rule in words, rule
    assert "| `harmonics` | integer | - | 1..20 | `5` |" in text
    assert "| `pitch_angle` | list `[lo, hi]` | rad | `lo < hi`, both in `[-pi/2, pi/2]` | `[-pi/2, pi/2]` |" in text
    assert "| `youngs_modulus` | number or `{min, max, guess}` | Pa | `(0, 1e12]` | `1e8` |" in text
    assert "| `phase` | number or `{min, max, guess}` | rad | `[-2pi, 2pi]` | `pi/2` |" in text
    assert "| `peak_root_stress` | Pa | `{max}` only |" in text
    # flight, trim and the metrics added with them, with their formulas and units
    assert "| `mass` | number | kg | `(0, 1e4]` | required |" in text
    assert "| `gravity` | number | m/s^2 | `(0, 100]` | `9.81` |" in text
    assert "| `body_drag_area` | number | m^2 | `[0, 100]` | `0` |" in text
    assert "| `flight` | mapping | - | see [`flight`](#flight) | absent |" in text
    assert "| `trim` |" not in text.split("## `wing`")[0], "trim is a key of constraints, not a top-level key"
    assert "### Trimmed level flight (`constraints: {trim: true}`)" in text
    assert "mean_lift  = m g / 2" in text and "net_thrust = 1/2 rho V^2 body_drag_area / 2" in text
    assert "| `trim` | boolean | `false` |" in text
    for m, head in [("peak_tip_deflection", "| m | `{max}` only |"), ("peak_tip_twist", "| rad | `{max}` only |"),
                    ("cost_of_transport", "| - | `{min, max}` or `{equal}` |"),
                    ("body_drag_power", "| W | `{min, max}` or `{equal}` |"),
                    ("strouhal_peak_to_peak", "| - | `{min, max}` or `{equal}` |")]:
        assert f"| `{m}` {head}" in text, m
    for formula in ("f A_tip / V", "2 b sin(phi_A)", "|w(b, t)|", "2 <P> / (m g V)", "1/2 rho V^3 body_drag_area / 2"):
        assert formula.replace("|", "\\|") in text, formula


def test_example_is_a_valid_problem() -> None:
    assert f"```yaml\n{EXAMPLE}```" in problem_file_reference()
    p = parse_problem(yaml.safe_load(EXAMPLE), "example.yaml")
    assert set(p.free_variables()) == {"kinematics.frequency", "kinematics.pitch_mean", "kinematics.pitch_amplitude"}


def test_free_example_is_valid() -> None:
    assert f"```yaml\n{FREE_EXAMPLE}```" in problem_file_reference()
    p = parse_problem(yaml.safe_load(FREE_EXAMPLE), "free.yaml")
    assert p.kinematics.type == "free" and p.kinematics.limits.flap_rate == 60.0
    assert "kinematics.flap.sin.4" in p.free_variables() and "kinematics.flap.cos.1" not in p.free_variables()


def test_flight_example_is_valid() -> None:
    assert f"```yaml\n{FLIGHT_EXAMPLE}```" in problem_file_reference()
    p = parse_problem(yaml.safe_load(FLIGHT_EXAMPLE), "flight.yaml")
    assert p.trim and p.flight == Flight(mass=0.35, gravity=9.81, body_drag_area=0.002)
    assert p.objective == Objective("cost_of_transport", "minimize")


def test_write(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "sub" / "ref.md"
    assert main(["--write", str(target)]) == 0
    assert target.read_text(encoding="utf-8") == problem_file_reference()
    assert main([]) == 0
    assert capsys.readouterr().out.endswith(problem_file_reference())


def test_module_runs() -> None:
    result = subprocess.run([sys.executable, "-W", "error", "-m", "flapocp.spec.reference"],
                            capture_output=True, text=True, timeout=120, cwd=REPO)
    assert result.returncode == 0 and result.stderr == ""
    assert result.stdout == problem_file_reference()
