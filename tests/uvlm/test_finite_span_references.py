"""``aero.model: finite_span`` against the stored PteraSoftware UVLM references.

``results/uvlm_reference.json`` is written by ``python -m flapocp.studies.uvlm_comparison`` (the
UVLM at its refined resolution); these tests need no PteraSoftware. finite_span's accuracy target (docs/uvlm.md §7) — lift and
power within 5 %, thrust and efficiency within 10 % at AR >= 6, k >= 0.1 — is NOT met on every
case: the tolerances below are the measured worst gaps of the moderate cases (AR >= 6, flap
amplitude <= 0.5 rad, mean pitch <= 0.1 rad) rounded up, so a change that makes the model worse
fails; docs/uvlm.md gives the whole table.
"""

from __future__ import annotations

import csv
import functools
import json
from pathlib import Path

import pytest

import flapocp

REFERENCES = Path(__file__).resolve().parents[2] / "results" / "uvlm_reference.json"
#: Largest |finite_span / UVLM - 1| per metric over the moderate cases (measured, rounded up),
#: with the default finite shed wake (aero.shed_wake: finite_span, docs/uvlm.md §7): lift 0.044
#: (AR12_pitch), power 0.051 (AR12_pitch), thrust 0.088 and efficiency 0.098 (k0.1_flap) —
#: the finite_span target but power 6 %. Measured by python -m flapocp.studies.uvlm_strips.
TOLERANCE = {"mean_lift": 0.05, "mean_power": 0.06, "mean_thrust": 0.10, "efficiency": 0.10}
#: The same with Theodorsen's 2-D shed sheet (aero.shed_wake: infinite_span, the default before):
#: lift 0.044 (AR12_pitch), power 0.083 (AR6_k0.6_pitch), thrust 0.164 (k0.1_flap), efficiency
#: 0.146 (AR6_flap) — measured with the modal, strip-converged lifting line under the
#: energy-consistent strips (issue #26).
INFINITE_SPAN_TOLERANCE = {"mean_lift": 0.05, "mean_power": 0.09, "mean_thrust": 0.17, "efficiency": 0.15}
#: A case the fast test runs (the rest run in the slow one).
FAST_CASES = ("k0.2_flap", "k0.3_pitch", "AR12_pitch")


def _cases() -> list[dict]:
    return json.loads(REFERENCES.read_text())["cases"]


def _moderate(case: dict) -> bool:
    d = case["definition"]
    return d["aspect_ratio"] >= 6 and d["flap_amplitude"] <= 0.5 and abs(d["pitch_mean"]) <= 0.1 and d["reduced_frequency"] >= 0.1


def _gaps(case: dict, model: str, options: tuple[tuple[str, str], ...] = ()) -> dict[str, float]:
    return dict(_evaluated_gaps(json.dumps(case, sort_keys=True), model, options))


@functools.lru_cache(maxsize=None)
def _evaluated_gaps(case_json: str, model: str, options: tuple[tuple[str, str], ...] = ()) -> tuple[tuple[str, float], ...]:
    """The gaps of one case, evaluated once per session (the fast cases' evaluations serve the
    slow test too)."""
    case = json.loads(case_json)
    problem = flapocp.load(case["problem"], {**case["overrides"], "aero.model": model, **dict(options)})
    metrics = flapocp.evaluate(problem).metrics
    return tuple((name, metrics[name] / case["uvlm"][name] - 1) for name in TOLERANCE)


def test_references_cover_the_issue_range() -> None:
    cases = _cases()
    definitions = [c["definition"] for c in cases]
    assert len(cases) >= 8
    assert min(d["reduced_frequency"] for d in definitions) <= 0.1 and max(d["reduced_frequency"] for d in definitions) >= 0.6
    assert min(d["aspect_ratio"] for d in definitions) <= 4 and max(d["aspect_ratio"] for d in definitions) >= 12
    assert any(d["pitch_amplitude"] == 0 for d in definitions) and any(d["pitch_amplitude"] > 0 for d in definitions)
    assert {name for name in FAST_CASES} <= {c["name"] for c in cases if _moderate(c)}


@pytest.mark.parametrize("name", FAST_CASES)
def test_finite_span_within_its_measured_gap(name: str) -> None:
    case = next(c for c in _cases() if c["name"] == name)
    for metric, gap in _gaps(case, "finite_span").items():
        assert abs(gap) <= TOLERANCE[metric], (metric, gap)


@pytest.mark.parametrize("name", FAST_CASES)
def test_infinite_shed_wake_within_its_measured_gap(name: str) -> None:
    """The 2-D shed sheet stays selectable, and no worse than it was measured."""
    case = next(c for c in _cases() if c["name"] == name)
    for metric, gap in _gaps(case, "finite_span", (("aero.shed_wake", "infinite_span"),)).items():
        assert abs(gap) <= INFINITE_SPAN_TOLERANCE[metric], (metric, gap)


def _theodorsen_gaps() -> dict[str, dict[str, float]]:
    """The 2-D strips' gaps per case, from the study's table (results/uvlm_comparison.csv)."""
    with (REFERENCES.parent / "uvlm_comparison.csv").open() as handle:
        return {row["case"]: {metric: float(row[f"th_gap_{metric} [-]"]) for metric in TOLERANCE}
                for row in csv.DictReader(handle)}


#: Where theodorsen's power is closer to the UVLM than finite_span's (measured on the regenerated
#: table, python -m flapocp.studies.uvlm_strips): finite_span under-predicts the power of the
#: large-amplitude bird case (phi_A 0.6, theta 0.3 + 0.1 rad) by 13.4 %, against theodorsen's
#: +10.7 % (docs/uvlm.md §7). The bound is that gap, rounded up. (With the 2-D shed sheet it was
#: 17.5 %, and AR12_pitch's 8.1 % against +6.3 % was a second exception; now -5.1 %.)
POWER_EXCEPTIONS = {"bird_scale_rigid": 0.14}


@pytest.mark.slow
def test_finite_span_beats_the_two_dimensional_strips() -> None:
    """Every case, every metric: finite_span is closer to the UVLM than theodorsen (the study's
    column), but for the power of POWER_EXCEPTIONS, which stays within its bound; the moderate
    cases within TOLERANCE."""
    two_d = _theodorsen_gaps()
    for case in _cases():
        finite = _gaps(case, "finite_span")
        for metric in TOLERANCE:
            if metric == "mean_power" and case["name"] in POWER_EXCEPTIONS:
                assert abs(finite[metric]) <= POWER_EXCEPTIONS[case["name"]], (case["name"], finite[metric])
            else:
                assert abs(finite[metric]) < abs(two_d[case["name"]][metric]), (case["name"], metric, finite[metric])
            if _moderate(case):
                assert abs(finite[metric]) <= TOLERANCE[metric], (case["name"], metric, finite[metric])
