"""The metrics added with the flight block (their constraint and objective rules), the sha256 of the
named problems (unchanged by the new keys) and how errors name a named problem (problems/NAME.yaml)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from flapocp import spec
from spec_helpers import python_message

from flapocp.spec import (
    FLEXIBLE_METRICS, FLIGHT_METRICS, METRIC_UNITS, METRICS, OBJECTIVE_METRICS, TRIM_METRICS,
    UPPER_BOUND_METRICS, Bound, Flight, Kinematics, Objective, Problem, ProblemError, Structure,
    display_name, load_problem, override_problem, parse_problem, problem_names, problems_dir,
    resolve_problem,
)

REPO = Path(__file__).resolve().parents[2]
#: The metrics before the flight block, in their order (results and CSV columns rely on it).
OLD_METRICS = ("mean_lift", "mean_thrust", "mean_drag", "net_thrust", "mean_power", "efficiency", "strouhal",
               "reduced_frequency", "peak_root_stress", "spectral_radius")
NEW_METRICS = ("strouhal_peak_to_peak", "peak_tip_deflection", "peak_tip_twist", "cost_of_transport",
               "body_drag_power")
#: The metrics of free flight (flight.model: longitudinal), appended after them.
FREE_FLIGHT_METRICS = ("flight_speed", "climb_rate", "body_pitch_mean", "body_pitch_range")
FLEXIBLE = {"structure": {"model": "flexible"}, "wing": {"density": 300}}
FLIGHT = {"flight": {"mass": 0.35}}


def error(data: dict) -> ProblemError:
    """The ProblemError of parsing ``{"name": "p", **data}`` as ``p.yaml``."""
    with pytest.raises(ProblemError) as info:
        parse_problem({"name": "p", **data}, "p.yaml")
    assert "\n" not in str(info.value)
    return info.value




# ------------------------------------------------------------------ the names

def test_metric_names() -> None:
    assert METRICS == (*OLD_METRICS, *NEW_METRICS, *FREE_FLIGHT_METRICS)
    assert spec.LONGITUDINAL_METRICS == FREE_FLIGHT_METRICS and not set(FREE_FLIGHT_METRICS) & set(OBJECTIVE_METRICS)
    assert [METRIC_UNITS[m] for m in FREE_FLIGHT_METRICS] == ["m/s", "m/s", "rad", "rad"]
    assert set(OBJECTIVE_METRICS) <= set(METRICS)
    assert OBJECTIVE_METRICS == (*OLD_METRICS[:8], "strouhal_peak_to_peak", "cost_of_transport")
    assert UPPER_BOUND_METRICS == ("peak_root_stress", "peak_tip_deflection", "peak_tip_twist", "spectral_radius")
    assert FLEXIBLE_METRICS == ("peak_tip_deflection", "peak_tip_twist")
    assert FLIGHT_METRICS == ("cost_of_transport", "body_drag_power") and TRIM_METRICS == ("mean_lift", "net_thrust")
    assert not set(UPPER_BOUND_METRICS) & set(OBJECTIVE_METRICS) and "body_drag_power" not in OBJECTIVE_METRICS
    assert [METRIC_UNITS[m] for m in NEW_METRICS] == ["", "m", "rad", "", "W"]


# ------------------------------------------------------------------ objectives

@pytest.mark.parametrize("sense, metric, data", [
    ("maximize", "strouhal_peak_to_peak", {}), ("minimize", "strouhal_peak_to_peak", {"kinematics": {"type": "heave"}}),
    ("minimize", "cost_of_transport", FLIGHT), ("maximize", "cost_of_transport", FLIGHT),
])
def test_new_objectives(sense: str, metric: str, data: dict) -> None:
    p = parse_problem({"name": "p", "objective": {sense: metric}, **data}, "p.yaml")
    assert p.objective == Objective(metric, sense) and p.to_dict()["objective"] == {sense: metric}


@pytest.mark.parametrize("metric", ["peak_tip_deflection", "peak_tip_twist", "body_drag_power"])
def test_not_objectives(metric: str) -> None:
    e = error({"objective": {"maximize": metric}, **FLEXIBLE, **FLIGHT})
    assert (e.key_path, e.message) == ("objective.maximize", f"unknown value '{metric}'")
    assert e.allowed == ", ".join(OBJECTIVE_METRICS)
    assert python_message(lambda: Objective(metric, "maximize")) == str(e).replace("p.yaml", "<python>", 1)


def test_cost_of_transport_objective_needs_flight() -> None:
    e = error({"objective": {"minimize": "cost_of_transport"}})
    assert str(e) == ("p.yaml: objective.minimize: cost_of_transport needs the flight block (the bird's mass "
                      "and gravity) (allowed: a flight block {mass, gravity, body_drag_area})")
    built = python_message(lambda: Problem(name="p", objective=Objective("cost_of_transport", "minimize")))
    assert built == str(e).replace("p.yaml", "<python>", 1)


# ------------------------------------------------------------------ constraints

@pytest.mark.parametrize("metric, bound, data", [
    ("strouhal_peak_to_peak", {"min": 0.2, "max": 0.4}, {}),
    ("strouhal_peak_to_peak", {"equal": 0.3}, {"kinematics": {"type": "heave"}}),
    ("peak_tip_deflection", {"max": 0.05}, FLEXIBLE),
    ("peak_tip_twist", {"max": 0.1}, {**FLEXIBLE, "kinematics": {"type": "free"}}),
    ("cost_of_transport", {"max": 2.0}, FLIGHT),
    ("body_drag_power", {"min": 0.0, "max": 1.0}, FLIGHT),
    ("body_drag_power", {"equal": 0.5}, FLIGHT),
])
def test_new_constraints(metric: str, bound: dict, data: dict) -> None:
    p = parse_problem({"name": "p", "constraints": {metric: bound}, **data}, "p.yaml")
    assert p.constraints == ((metric, Bound(**bound)),)
    assert parse_problem(p.to_dict(), "again.yaml") == p


@pytest.mark.parametrize("metric", FLEXIBLE_METRICS)
@pytest.mark.parametrize("bound, key_path, message, allowed", [
    ({"min": 0.01}, "min", "only an upper bound is supported", "max: a number > 0"),
    ({"equal": 0.01}, "equal", "only an upper bound is supported", "max: a number > 0"),
    ({"min": 0.0, "max": 0.1}, "min", "only an upper bound is supported", "max: a number > 0"),
    ({"max": 0}, "max", "must be > 0, got 0", "(0, inf)"),
    ({"max": -0.1}, "max", "must be > 0, got -0.1", "(0, inf)"),
])
def test_tip_metrics_take_an_upper_bound_only(metric: str, bound: dict, key_path: str, message: str,
                                              allowed: str) -> None:
    e = error({"constraints": {metric: bound}, **FLEXIBLE})
    assert (e.key_path, e.message, e.allowed) == (f"constraints.{metric}.{key_path}", message, allowed)


@pytest.mark.parametrize("metric", FLEXIBLE_METRICS)
@pytest.mark.parametrize("data", [{}, {"structure": {"model": "rigid"}}, {"kinematics": {"type": "heave"}},
                                  {"kinematics": {"type": "free"}}])
def test_tip_metrics_need_a_flexible_wing(metric: str, data: dict) -> None:
    e = error({"constraints": {metric: {"max": 0.05}}, **data})
    assert str(e) == (f"p.yaml: constraints.{metric}: needs an elastic wing (a rigid wing has no elastic tip "
                      "deflection or twist) (allowed: structure.model: flexible)")
    built = python_message(lambda: Problem(name="p", kinematics=Kinematics(type=data.get("kinematics", {}).get(
        "type", "harmonic")), constraints=((metric, Bound(max=0.05)),)))
    assert built == str(e).replace("p.yaml", "<python>", 1)


def test_tip_metrics_need_a_flapping_wing() -> None:
    # a flexible heaving wing is refused by the model rule first; the tip rule agrees
    e = error({"constraints": {"peak_tip_deflection": {"max": 0.05}}, **FLEXIBLE, "kinematics": {"type": "heave"}})
    assert (e.key_path, e.allowed) == ("kinematics.type", "harmonic, free")
    with pytest.raises(spec.errors._Invalid) as info:
        spec.problem._check_needs(Structure(model="flexible"), Kinematics(type="heave"), None,
                                  (("peak_tip_twist", Bound(max=0.1)),))
    assert (info.value.path, info.value.allowed) == ("constraints.peak_tip_twist", "kinematics.type: harmonic or free")


@pytest.mark.parametrize("metric", FLIGHT_METRICS)
def test_flight_metrics_need_a_flight_block(metric: str) -> None:
    e = error({"constraints": {metric: {"max": 1.0}}})
    assert str(e) == (f"p.yaml: constraints.{metric}: needs the flight block (the bird's mass, gravity and body "
                      "drag area) (allowed: a flight block {mass, gravity, body_drag_area})")
    built = python_message(lambda: Problem(name="p", constraints=((metric, Bound(max=1.0)),)))
    assert built == str(e).replace("p.yaml", "<python>", 1)
    assert Problem(name="p", flight=Flight(mass=1.0), constraints=((metric, Bound(max=1.0)),)).constraints


def test_new_constraints_by_override() -> None:
    p = load_problem("bird_scale_flexible_max_efficiency", {"constraints.peak_tip_deflection.max": 0.05,
                                                            "constraints.peak_tip_twist": {"max": 0.1}})
    assert dict(p.constraints)["peak_tip_deflection"] == Bound(max=0.05)
    with pytest.raises(ProblemError) as info:
        load_problem("bird_scale_rigid", ["constraints.peak_tip_twist.max=0.1"])
    assert info.value.key_path == "constraints.peak_tip_twist" and info.value.allowed == "structure.model: flexible"
    with pytest.raises(ProblemError, match="constraints.body_drag_power: needs the flight block"):
        override_problem(p, {"constraints.body_drag_power.max": 1.0})
    q = override_problem(p, {"flight.mass": 0.4, "constraints.body_drag_power.max": 1.0})
    assert dict(q.constraints)["body_drag_power"] == Bound(max=1.0)


# ------------------------------------------------------------------ the named problems

#: sha256 of the named problems (= results/*/solution.json meta.spec_sha256); the three flagship
#: variants changed deliberately when they gained the tip-deflection bound (issue #13); the
#: stress-limited one again when its description's stale numbers were corrected (text only).
SHA256 = {
    "bird_scale_flexible": "5fef5f9c8702e0e7f48735e9e38a1f653c13d246f86ff80b5f9406330619743e",
    "bird_scale_flexible_max_efficiency": "9aeefa784e03625c6face245f257f52939eb9752119653d91b1789e44f56548c",
    "bird_scale_flexible_stable_max_efficiency": "2748d9d51cab68b979ed9828dff1bfda5ffadf30761d98e89b1f4dec41800a76",
    "bird_scale_flexible_stress_limited_max_efficiency":
        "9c19716e5733628dac1a11fca387bf8e153c8f9540ba53cd633c9972417169d9",
    "bird_scale_max_efficiency": "2b26a09be400767c9ec263cde46d4d27ff1ba73bccd1eeaf528aa2a4b4bda7da",
    "bird_scale_max_efficiency_unsteady": "5823539a3ff6e79f28de07c0dacf644a27d9bd3154a32f3e784eb7899fa9ae09",
    "bird_scale_min_power_cruise": "ee9ba29e6392ea3d471cde75342cfbb9d7d69a20e22a3b141a3acca3afc3d3e3",
    "bird_scale_rigid": "1eee9611e2a0a17c5d3aa9a97c8f02a119289c0cef411ea9321e1f1e5a1e2d74",
    "bird_scale_soft_stable_max_efficiency": "3279d1feaeb5cbc5461fe7125184e8bc60912ed7fe6dcda6361fc5ae5e04eaca",
    "garrick_heave": "256d2490c13519a39a3994785ab01075df8bafe9768b3e96833e8350e12eaf3a",
    "rigid_seed_max_thrust": "c1ce97203502861a2ea7dfeb74375d801180f985ad5f8102e110028d80f70814",
    "rigid_seed_p2": "0ad7f64aaa16d402173b5bc5e637662f2c7a47f21a68d671aaa0d1cbbe3e864e",
}


@pytest.mark.parametrize("name", sorted(SHA256))
def test_named_problem_sha256_unchanged(name: str) -> None:
    p = load_problem(name)
    assert p.sha256() == SHA256[name], "the flight block and trim must not change the sha256 of old problems"
    stored = REPO / "results" / name / "solution.json"
    if stored.is_file():
        assert json.loads(stored.read_text())["meta"]["spec_sha256"] == SHA256[name]


@pytest.mark.parametrize("name", [n for n, _ in problem_names()])
def test_named_problems_write_no_new_keys(name: str) -> None:
    p = load_problem(name)
    d = p.to_dict()
    if p.flight is None:
        assert "flight" not in d
    if not p.trim:
        assert "trim" not in d["constraints"]


def test_named_problem_errors_name_problems_yaml() -> None:
    name = "bird_scale_rigid"
    with pytest.raises(ProblemError) as info:
        load_problem(name, {"aero.airspeed": -1.0})
    assert str(info.value).startswith(f"problems/{name}.yaml: aero.airspeed: must be in (0, 1000]")
    assert info.value.file == display_name(name) == f"problems/{name}.yaml"
    with pytest.raises(ProblemError, match=rf"^problems/{name}.yaml: kinematics.freq: --set: unknown key"):
        load_problem(name, ["kinematics.freq=1"])
    p = load_problem(name)
    # the real path stays in source, so the problem can be loaded again; errors show the display name
    assert Path(p.source).is_file() and Path(p.source).resolve() == (problems_dir() / f"{name}.yaml").resolve()
    assert p.source == str(resolve_problem(name)) and p.display_source == p.error_file == f"problems/{name}.yaml"
    assert load_problem(p.source) == p
    for build in (lambda: p.with_values({"aero.airspeed": -1.0}), lambda: override_problem(p, {"aero.model": "x"}),
                  lambda: Problem(**{**{k: getattr(p, k) for k in ("name", "source", "display_source")},
                                     "power_model": "gross"})):
        assert python_message(build).startswith(f"problems/{name}.yaml: ")
    assert override_problem(p, {"aero.airspeed": 7.0}).display_source == p.display_source


def test_a_user_file_keeps_its_path(tmp_path: Path) -> None:
    named = load_problem("bird_scale_rigid")
    path = tmp_path / "mine.yaml"
    path.write_text(Path(named.source).read_text(encoding="utf-8"))
    p = load_problem(str(path))
    assert (p.source, p.display_source, p.error_file) == (str(path), "", str(path))
    assert display_name(str(path)) == str(path)
    with pytest.raises(ProblemError, match=rf"^{path}: aero.airspeed: must be in"):
        load_problem(str(path), ["aero.airspeed=-1"])
    # the packaged file given by its path is a user file too
    q = load_problem(named.source)
    assert (q.display_source, q.error_file) == ("", named.source)
    assert Problem(name="p").error_file == "<python>" and parse_problem({"name": "p"}, "x.yaml").error_file == "x.yaml"


def test_named_file_errors_name_problems_yaml(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = tmp_path / "site-packages" / "flapocp" / "problems"
    folder.mkdir(parents=True)
    (folder / "bad_chord.yaml").write_text("name: bad_chord\nwing: {chord: -1}\n")
    (folder / "not_yaml.yaml").write_text("name: [\n")
    (folder / "latin1.yaml").write_bytes(b"name: caf\xe9\n")
    monkeypatch.setattr(spec.catalogue, "problems_dir", lambda: folder)
    for name, expected in [("bad_chord", "problems/bad_chord.yaml: wing.chord: must be in (0, 5], got -1"),
                           ("not_yaml", "problems/not_yaml.yaml: (file): not valid YAML"),
                           ("latin1", "problems/latin1.yaml: (file): not UTF-8 text")]:
        with pytest.raises(ProblemError) as info:
            load_problem(name)
        assert str(info.value).startswith(expected) and "site-packages" not in str(info.value)
    with pytest.raises(ProblemError, match="^nope: problem: no such problem file or named problem"):
        display_name("nope")
