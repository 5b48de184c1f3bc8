"""kinematics.type: free in problem files: Fourier series, padding, phase anchor, limits, paths, errors."""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path

import pytest
import yaml

from flapocp.cli import main as cli_main
from spec_helpers import HALF_PI, free, full, leaves, pad

from flapocp.spec import (
    FOURIER_PATHS, FREE_ALLOWED, AngleLimits, Bounded, FourierSeries, Kinematics, Problem,
    ProblemError, Structure, load_problem, parse_problem, problem_names,
)

REPO = Path(__file__).resolve().parents[2]









@pytest.fixture(scope="module")
def full_problem() -> Problem:
    return parse_problem(full(), "full.yaml")


# ------------------------------------------------------------------ valid files

def test_full_free_problem_parses(full_problem: Problem) -> None:
    k = full_problem.kinematics
    assert (k.type, k.representation, k.harmonics, k.guess_from_harmonic) == ("free", "fourier", 5, False)
    assert k.frequency == Bounded(2.0, 8.0, 4.0)
    assert k.flap == FourierSeries(0.0, (Bounded(0.0, 0.8, 0.5), 0.0, 0.0, 0.0, 0.0),
                                   (0.0, Bounded(-0.3, 0.3, 0.0), 0.0, 0.0, 0.0))
    assert k.pitch.mean == Bounded(-0.2, 0.6, 0.3)
    assert k.pitch.sin == (0.1, Bounded(-0.5, 0.5, 0.2), pad(0.9), pad(0.9), pad(0.9))
    assert k.pitch.cos == (pad(0.9),) * 5  # max(|-0.6|, |0.9|)
    assert k.limits == AngleLimits(0.8, (-0.6, 0.9), 60.0, 50.0, None, None)
    assert type(k.limits.pitch_angle) is tuple and type(k.pitch.sin) is tuple
    hash(full_problem)
    assert pickle.loads(pickle.dumps(full_problem)) == full_problem


def test_free_works_with_a_flexible_wing_and_root_stress() -> None:
    p = parse_problem({**free(), "structure": {"model": "flexible"},
                       "constraints": {"peak_root_stress": {"max": 1e6}}}, "f.yaml")
    assert p.structure.model == "flexible" and p.kinematics.type == "free"


def test_padding_and_anchor_defaults() -> None:
    k = parse_problem(free(), "f.yaml").kinematics  # nothing written: the defaults
    assert k.harmonics == 5 and k.representation == "fourier" and k.guess_from_harmonic is True
    assert k.limits == AngleLimits() and k.limits.pitch_angle == (-HALF_PI, HALF_PI)
    assert k.flap.sin == (Bounded(0.0, HALF_PI, HALF_PI / 2),) + (pad(HALF_PI),) * 4
    assert k.flap.cos == (0.0,) + (pad(HALF_PI),) * 4
    assert k.flap.mean == 0.0 and k.pitch.mean == 0.0
    assert k.pitch.sin == k.pitch.cos == (pad(HALF_PI),) * 5
    # the padding follows harmonics and the angle limits
    k = parse_problem(free(harmonics=2, flap={"sin": [0.3]}, limits={"flap_angle": 0.5, "pitch_angle": [-0.2, 0.4]}),
                      "f.yaml").kinematics
    assert k.flap.sin == (0.3, pad(0.5)) and k.flap.cos == (0.0, pad(0.5))
    assert k.pitch.sin == k.pitch.cos == (pad(0.4), pad(0.4))
    assert parse_problem(free(harmonics=1), "f.yaml").kinematics.flap.sin == (Bounded(0.0, HALF_PI, HALF_PI / 2),)
    # a fixed first flap coefficient of 0 and a variable with min = 0 are fine
    assert parse_problem(free(flap={"sin": [0.0], "cos": [0]}), "f.yaml").kinematics.flap.sin[0] == 0.0
    assert parse_problem(free(flap={"sin": [{"min": 0, "max": 1}]}), "f.yaml").kinematics.flap.sin[0] == Bounded(0, 1, 0.5)


def test_free_variables_order_and_values(full_problem: Problem) -> None:
    free_vars = full_problem.free_variables()
    expected = ["kinematics.frequency", "kinematics.flap.sin.1", "kinematics.flap.cos.2", "kinematics.pitch.mean",
                "kinematics.pitch.sin.2", "kinematics.pitch.sin.3", "kinematics.pitch.sin.4", "kinematics.pitch.sin.5",
                *(f"kinematics.pitch.cos.{k}" for k in range(1, 6))]
    assert list(free_vars) == expected
    assert set(free_vars) <= set(FREE_ALLOWED)
    assert free_vars["kinematics.flap.sin.1"] == Bounded(0.0, 0.8, 0.5)
    assert free_vars["kinematics.pitch.cos.3"] == pad(0.9)
    # after the kinematics scalar fields, before nothing else; the sections keep their order
    p = parse_problem({**full(), "structure": {"model": "flexible", "youngs_modulus": {"min": 1e7, "max": 1e9}},
                       "aero": {"airspeed": {"min": 5, "max": 7}}}, "f.yaml")
    assert list(p.free_variables())[:4] == ["structure.youngs_modulus", "aero.airspeed", "kinematics.frequency",
                                            "kinematics.flap.sin.1"]
    order = {path: i for i, path in enumerate(FOURIER_PATHS)}
    fourier = [path for path in p.free_variables() if path in order]
    assert fourier == sorted(fourier, key=order.__getitem__)
    # all defaults: every coefficient but the anchor flap.cos.1 is free
    assert len(parse_problem(free(), "f.yaml").free_variables()) == 4 * 5 - 1


def test_value(full_problem: Problem) -> None:
    p = full_problem
    assert p.value("kinematics.flap.sin.1") == 0.5 and p.value("kinematics.flap.sin.2") == 0.0
    assert p.value("kinematics.flap.cos.1") == 0.0 and p.value("kinematics.pitch.mean") == 0.3
    assert p.value("kinematics.pitch.sin.1") == 0.1 and p.value("kinematics.pitch.sin.2") == 0.2
    assert p.value("kinematics.harmonics") == 5.0
    for k in range(6, 21):  # beyond harmonics
        assert p.value(f"kinematics.flap.sin.{k}") == 0.0 and p.value(f"kinematics.pitch.cos.{k}") == 0.0
    for bad in ("kinematics.flap.sin.0", "kinematics.flap.sin.21", "kinematics.flap.mean", "kinematics.flap",
                "kinematics.limits", "kinematics.flap.sin"):
        with pytest.raises(KeyError):
            p.value(bad)


@pytest.mark.parametrize("name", [n for n, _ in problem_names()])
def test_every_fourier_path_is_a_leaf_of_every_named_problem(name: str) -> None:
    p = load_problem(name)
    values = {path: p.value(path) for path in FOURIER_PATHS}
    assert all(type(v) is float for v in values.values())
    if p.kinematics.type != "free":
        assert set(values.values()) == {0.0}
        assert not set(p.free_variables()) & set(FOURIER_PATHS)
    assert p.with_values({path: p.value(path) for path in leaves(p)}).free_variables() == {}


def test_fourier_paths() -> None:
    assert len(FOURIER_PATHS) == 4 * 20 + 1 == len(set(FOURIER_PATHS))
    assert FOURIER_PATHS[:2] == ("kinematics.flap.sin.1", "kinematics.flap.sin.2")
    assert FOURIER_PATHS[19:21] == ("kinematics.flap.sin.20", "kinematics.flap.cos.1")
    assert FOURIER_PATHS[39:42] == ("kinematics.flap.cos.20", "kinematics.pitch.mean", "kinematics.pitch.sin.1")
    assert FOURIER_PATHS[61:] == tuple(f"kinematics.pitch.cos.{k}" for k in range(1, 21))
    harmonics = range(1, 21)
    assert FOURIER_PATHS == (*(f"kinematics.flap.sin.{k}" for k in harmonics), *(f"kinematics.flap.cos.{k}" for k in harmonics),
                             "kinematics.pitch.mean", *(f"kinematics.pitch.sin.{k}" for k in harmonics),
                             *(f"kinematics.pitch.cos.{k}" for k in harmonics))
    assert FREE_ALLOWED[-len(FOURIER_PATHS):] == FOURIER_PATHS
    assert FREE_ALLOWED[:3] == ("kinematics.frequency", "kinematics.flap_amplitude", "kinematics.heave_amplitude")


# ------------------------------------------------------------------ round trip, sha256

def _stored_sha(name: str) -> str | None:
    path = REPO / "results" / name / "solution.json"
    return json.loads(path.read_text())["meta"]["spec_sha256"] if path.is_file() else None


@pytest.mark.parametrize("name", [n for n, _ in problem_names()])
def test_round_trip_and_stored_sha256(name: str, tmp_path: Path) -> None:
    p = load_problem(name)
    d = p.to_dict()
    q = parse_problem(d, "again")
    assert q == p and q.sha256() == p.sha256()
    dumped = tmp_path / "p.yaml"
    dumped.write_text(yaml.safe_dump(d, sort_keys=False))  # constraints keep their file order
    assert load_problem(str(dumped)) == p
    if p.kinematics.type != "free":  # the keys of free kinematics never appear: sha256 as before
        assert set(d["kinematics"]) == {"type", "frequency", "flap_amplitude", "heave_amplitude", "pitch_mean",
                                        "pitch_amplitude", "phase"}
    stored = _stored_sha(name)
    if stored is not None:
        assert p.sha256() == stored, "results/*/solution.json store this problem's sha256: it must not change"


def test_round_trip_free(full_problem: Problem) -> None:
    d = full_problem.to_dict()
    assert set(d["kinematics"]) == {"type", "frequency", "representation", "harmonics", "flap", "pitch", "limits",
                                    "guess_from_harmonic"}
    # the lists without their trailing padding; the limits without absent entries
    assert d["kinematics"]["flap"] == {"sin": [{"min": 0.0, "max": 0.8, "guess": 0.5}, 0.0, 0.0, 0.0, 0.0],
                                       "cos": [0.0, {"min": -0.3, "max": 0.3, "guess": 0.0}, 0.0, 0.0, 0.0]}
    assert d["kinematics"]["pitch"] == {"mean": {"min": -0.2, "max": 0.6, "guess": 0.3},
                                        "sin": [0.1, {"min": -0.5, "max": 0.5, "guess": 0.2}], "cos": []}
    assert d["kinematics"]["limits"] == {"flap_angle": 0.8, "pitch_angle": [-0.6, 0.9], "flap_rate": 60.0,
                                         "pitch_rate": 50.0}
    assert parse_problem(d, "x") == full_problem and parse_problem(d, "x").sha256() == full_problem.sha256()
    assert full_problem.with_values({"kinematics.flap.sin.3": 0.1}).sha256() != full_problem.sha256()
    assert parse_problem(free(), "f").to_dict()["kinematics"]["flap"] == {"sin": [], "cos": []}


def test_python_construction_equals_the_parsed_problem(full_problem: Problem) -> None:
    built = Problem(
        name="free_full", structure=Structure(model="rigid"),
        kinematics=Kinematics(
            type="free", frequency=Bounded(2, 8, 4), harmonics=5, guess_from_harmonic=False,
            flap=FourierSeries(sin=[Bounded(0, 0.8, 0.5), 0, 0, 0, 0], cos=(0, {"min": -0.3, "max": 0.3, "guess": 0}, 0, 0, 0)),
            pitch=FourierSeries(mean=Bounded(-0.2, 0.6, 0.3), sin=(0.1, Bounded(-0.5, 0.5, 0.2))),
            limits=AngleLimits(flap_angle=0.8, pitch_angle=[-0.6, 0.9], flap_rate=60, pitch_rate=50)),
        objective=full_problem.objective, constraints=full_problem.constraints)
    assert built == full_problem and built.sha256() == full_problem.sha256() and hash(built) == hash(full_problem)
    # the defaults of the other type's keys are accepted in Python
    assert Kinematics(type="free", flap_amplitude=0.5, phase=math.pi / 2).type == "free"
    assert Kinematics(type="harmonic", harmonics=5, flap=FourierSeries()) == Kinematics()


# ------------------------------------------------------------------ errors

K = "kinematics"


def mutate(change) -> dict:
    data = full()
    change(data[K])
    return data


def setter(*path: object, value: object):
    def change(node: dict) -> None:
        for key in path[:-1]:
            node = node[key]  # type: ignore[index]
        node[path[-1]] = value  # type: ignore[index]
    return change


def _trajectory(nodes: int) -> dict:
    """A valid collocated trajectory of ``nodes`` nodes (the motion at rest)."""
    return {key: [0.0] * nodes for key in ("flap_angle", "flap_rate", "flap_acceleration", "pitch_angle",
                                           "pitch_rate", "pitch_acceleration")}


def _collocated(**kinematics: object) -> dict:
    """A collocated free problem (40 intervals by default) with ``kinematics`` keys added."""
    return {"name": "c", "kinematics": {"type": "free", "representation": "collocated", **kinematics}}


FREE_ERRORS = [
    # (data, key_path, message, allowed)
    (mutate(setter("harmonics", value=0)), "kinematics.harmonics", "must be an integer in 1..20, got int 0", "1..20"),
    (mutate(setter("harmonics", value=21)), "kinematics.harmonics", "must be an integer in 1..20, got int 21", "1..20"),
    (mutate(setter("harmonics", value=2.5)), "kinematics.harmonics", "must be an integer, got float 2.5", "1..20"),
    (mutate(setter("flap", "sin", value=[0.1] * 6)), "kinematics.flap.sin",
     "has 6 entries, more than kinematics.harmonics (5)", "at most 5 entries"),
    (mutate(setter("harmonics", value=1)), "kinematics.flap.sin",
     "has 5 entries, more than kinematics.harmonics (1)", "at most 1 entries"),
    (mutate(setter("pitch", "cos", value=[0.0] * 7)), "kinematics.pitch.cos",
     "has 7 entries, more than kinematics.harmonics (5)", "at most 5 entries"),
    (mutate(setter("flap", "cos", 0, value=0.1)), "kinematics.flap.cos.1", "must be 0 (the phase anchor), got 0.1", "0"),
    (mutate(setter("flap", "cos", 0, value={"min": 0, "max": 0})), "kinematics.flap.cos.1",
     "must be the fixed number 0 (the phase anchor), not a {min, max, guess} variable", "0"),
    (mutate(setter("flap", "sin", 0, value={"min": -0.1, "max": 0.5})), "kinematics.flap.sin.1.min",
     "must be >= 0 (with flap.cos.1 = 0 it fixes the time origin), got -0.1", "[0, pi/2]"),
    (mutate(setter("flap", "sin", 0, value=-0.2)), "kinematics.flap.sin.1",
     "must be >= 0 (with flap.cos.1 = 0 it fixes the time origin), got -0.2", "[0, pi/2]"),
    (mutate(setter("flap", "sin", 2, value=2.0)), "kinematics.flap.sin.3", "must be in [-pi/2, pi/2], got 2",
     "[-pi/2, pi/2]"),
    (mutate(setter("pitch", "sin", 1, value={"min": 0.5, "max": 0.1})), "kinematics.pitch.sin.2.max",
     "min (0.5) > max (0.1)", "max >= min (0.5), in [-pi/2, pi/2]"),
    (mutate(setter("pitch", "mean", value=2.0)), "kinematics.pitch.mean", "must be in [-pi/2, pi/2], got 2",
     "[-pi/2, pi/2]"),
    (mutate(setter("flap", "sin", value=0.5)), "kinematics.flap.sin",
     "must be a list of numbers or {min, max, guess} variables, got float 0.5",
     "a list of numbers or {min, max, guess} in [-pi/2, pi/2]"),
    (mutate(setter("flap", "mean", value=0.1)), "kinematics.flap.mean", "unknown key", "sin, cos"),
    (mutate(setter("pitch", "tan", value=[])), "kinematics.pitch.tan", "unknown key", "mean, sin, cos"),
    (mutate(setter("limits", "pitch_angle", value=[0.9, -0.6])), "kinematics.limits.pitch_angle",
     "lo (0.9) must be < hi (-0.6)", "[lo, hi] with -pi/2 <= lo < hi <= pi/2"),
    (mutate(setter("limits", "pitch_angle", value=[0.3, 0.3])), "kinematics.limits.pitch_angle",
     "lo (0.3) must be < hi (0.3)", "[lo, hi] with -pi/2 <= lo < hi <= pi/2"),
    (mutate(setter("limits", "pitch_angle", value=0.5)), "kinematics.limits.pitch_angle",
     "must be a list [lo, hi] of two numbers, got float 0.5", "[lo, hi] with -pi/2 <= lo < hi <= pi/2"),
    (mutate(setter("limits", "pitch_angle", value=[-2, 0.5])), "kinematics.limits.pitch_angle",
     "must be in [-pi/2, pi/2], got -2", "[-pi/2, pi/2]"),
    (mutate(setter("limits", "flap_angle", value=0)), "kinematics.limits.flap_angle", "must be in (0, pi/2], got 0",
     "(0, pi/2]"),
    (mutate(setter("limits", "flap_angle", value=1.6)), "kinematics.limits.flap_angle",
     "must be in (0, pi/2], got 1.6", "(0, pi/2]"),
    (mutate(setter("limits", "flap_rate", value=-1)), "kinematics.limits.flap_rate", "must be in (0, inf), got -1",
     "(0, inf)"),
    (mutate(setter("limits", "flap_acceleration", value=-3000.0)), "kinematics.limits.flap_acceleration",
     "must be in (0, inf), got -3000", "(0, inf)"),
    (mutate(setter("trajectory", value=_trajectory(2))), "kinematics.trajectory",
     "only with representation: collocated, not fourier", "representation: collocated"),
    (_collocated(pitch={"sin": [0.3]}), "kinematics.pitch",
     "not used by representation: collocated but for pitch.mean, a number: the guess's mean",
     "kinematics.pitch.mean, kinematics.trajectory"),
    (_collocated(pitch={"mean": {"min": 0.0, "max": 0.5}}), "kinematics.pitch.mean",
     "is a guess with representation: collocated, a number, not a {min, max, guess} variable (the motion itself is "
     "free)", "a number in [-pi/2, pi/2]"),
    (_collocated(flap={"sin": [0.3]}), "kinematics.flap",
     "not used by representation: collocated (its motion is free at every collocation point)",
     "kinematics.trajectory, kinematics.limits"),
    (_collocated(harmonics=3), "kinematics.harmonics", "not used by representation: collocated",
     "representation: fourier"),
    (_collocated(trajectory=_trajectory(3)), "kinematics.trajectory", "has 3 nodes, discretization.intervals is 40",
     "40 entries per list (one per interval)"),
    (_collocated(trajectory={**_trajectory(40), "pitch_rate": [0.0] * 39}), "kinematics.trajectory",
     "its lists have different lengths (40, 40, 40, 40, 39, 40)", "one entry per interval in every list"),
    (_collocated(trajectory={**_trajectory(40), "flap_acceleration": [1.0] + [0.0] * 39}),
     "kinematics.trajectory.flap_acceleration", "must sum to 0 over the cycle (the rate returns to its start), sums "
     "to 1", "accelerations with a zero sum"),
    (_collocated(trajectory={k: v for k, v in _trajectory(40).items() if k != "pitch_rate"}),
     "kinematics.trajectory.pitch_rate", "is missing: a trajectory lists all six quantities",
     "flap_angle, flap_rate, flap_acceleration, pitch_angle, pitch_rate, pitch_acceleration"),
    (_collocated(trajectory={**_trajectory(40), "pitch_angle": [2.0] * 40}), "kinematics.trajectory.pitch_angle.0",
     "must be in [-pi/2, pi/2], got 2", "[-pi/2, pi/2]"),
    ({**_collocated(), "constraints": {"spectral_radius": {"max": 1.0}}}, "constraints.spectral_radius",
     "is not available with kinematics.representation: collocated (the multipliers are reported, not constrained)",
     "kinematics.representation: fourier"),
    (mutate(setter("limits", "yaw_angle", value=1)), "kinematics.limits.yaw_angle",
     "unknown key, did you mean 'flap_angle'?",
     "flap_angle, pitch_angle, flap_rate, pitch_rate, flap_acceleration, pitch_acceleration"),
    (mutate(setter("representation", value="spline")), "kinematics.representation", "unknown value 'spline'",
     "fourier, collocated"),
    (mutate(setter("guess_from_harmonic", value="yes")), "kinematics.guess_from_harmonic",
     "must be true or false, got string 'yes'", "true, false"),
    (mutate(setter("harmonics", value={"min": 1, "max": 5})), "kinematics.harmonics", "cannot be a decision variable",
     "kinematics.frequency, kinematics.flap_amplitude, kinematics.heave_amplitude, kinematics.pitch_mean, "
     "kinematics.pitch_amplitude, kinematics.phase, structure.youngs_modulus, aero.airspeed, aero.air_density, "
     "aero.stall_angle, aero.lift_slope, aero.cd0, aero.cd_max, aero.cm_ac, wing.thickness, flight.pitch_inertia, "
     "flight.wing_root.x, flight.wing_root.z, flight.tail.area, flight.tail.aspect_ratio, flight.tail.x, "
     "flight.tail.z, flight.tail.incidence, flight.tail.cd0, flight.tail.lift_slope, kinematics.flap.sin.K, "
     "kinematics.flap.cos.K, kinematics.pitch.mean, kinematics.pitch.sin.K, kinematics.pitch.cos.K "
     "(K = 1..kinematics.harmonics)"),
    *[(mutate(setter(key, value=value)), f"kinematics.{key}", "not used by kinematics.type: free", "flap, pitch")
      for key, value in [("flap_amplitude", 0.5), ("heave_amplitude", 0.0), ("pitch_mean", 0.2),
                         ("pitch_amplitude", 0.1), ("phase", 1.5)]],
    *[({"name": "h", "kinematics": {"type": kind, key: value}}, f"kinematics.{key}", f"not used by kinematics.type: {kind}",
       "kinematics.type: free")
      for kind in ("harmonic", "heave")
      for key, value in [("representation", "fourier"), ("harmonics", 5), ("flap", {"sin": [0.1]}),
                         ("pitch", {}), ("limits", {"flap_angle": 0.8}), ("guess_from_harmonic", True)]],
    (mutate(setter("type", value="harmonic")), "kinematics.representation", "not used by kinematics.type: harmonic",
     "kinematics.type: free"),
]


@pytest.mark.parametrize("data, key_path, message, allowed", FREE_ERRORS)
def test_errors(data: dict, key_path: str, message: str, allowed: str) -> None:
    with pytest.raises(ProblemError) as info:
        parse_problem(data, "prob.yaml")
    e = info.value
    assert (e.file, e.key_path, e.message, e.allowed) == ("prob.yaml", key_path, message, allowed)
    assert str(e) == f"prob.yaml: {key_path}: {message}" + (f" (allowed: {allowed})" if allowed else "")
    assert "\n" not in str(e)


@pytest.mark.parametrize("build, data", [
    (lambda: Kinematics(type="free", harmonics=0), free(harmonics=0)),
    (lambda: Kinematics(type="free", flap=FourierSeries(sin=(0.1,) * 6)), free(flap={"sin": [0.1] * 6})),
    (lambda: Kinematics(type="free", flap=FourierSeries(cos=(0.2,))), free(flap={"cos": [0.2]})),
    (lambda: Kinematics(type="free", flap=FourierSeries(cos=(Bounded(-1, 1, 0),))),
     free(flap={"cos": [{"min": -1, "max": 1}]})),
    (lambda: Kinematics(type="free", flap=FourierSeries(sin=(Bounded(-1, 1, 0),))),
     free(flap={"sin": [{"min": -1, "max": 1}]})),
    (lambda: Kinematics(type="free", flap=FourierSeries(mean=0.1)), free(flap={"mean": 0.1})),
    (lambda: Kinematics(type="free", pitch=FourierSeries(sin="0.1")), free(pitch={"sin": "0.1"})),
    (lambda: Kinematics(type="free", limits=AngleLimits(pitch_angle=(0.9, -0.6))),
     free(limits={"pitch_angle": [0.9, -0.6]})),
    (lambda: Kinematics(type="free", limits=AngleLimits(flap_acceleration=-3000.0)),
     free(limits={"flap_acceleration": -3000.0})),
    (lambda: Kinematics(type="free", representation="collocated", harmonics=3),
     free(representation="collocated", harmonics=3)),
    (lambda: Kinematics(type="free", phase=1.0), free(phase=1.0)),
    (lambda: Kinematics(type="harmonic", harmonics=3), {"kinematics": {"harmonics": 3}}),
    (lambda: Kinematics(type="heave", limits=AngleLimits(flap_angle=0.5)),
     {"kinematics": {"type": "heave", "limits": {"flap_angle": 0.5}}}),
    (lambda: Kinematics(guess_from_harmonic=False), {"kinematics": {"guess_from_harmonic": False}}),
])
def test_python_errors_equal_the_yaml_ones(build, data: dict) -> None:
    with pytest.raises(ProblemError) as built:
        build()
    with pytest.raises(ProblemError) as parsed:
        parse_problem({**data, "name": "p"}, "<python>")
    assert str(built.value) == str(parsed.value) and str(built.value).startswith("<python>: kinematics.")


@pytest.mark.parametrize("overrides, key_path", [
    (["kinematics.harmonics=0"], "kinematics.harmonics"),
    (["kinematics.harmonics=21"], "kinematics.harmonics"),
    (["kinematics.flap.cos=[0.3]"], "kinematics.flap.cos.1"),
    (["kinematics.representation=collocated"], "kinematics.flap"),
    (["kinematics.limits.pitch_angle=[0.5, -0.5]"], "kinematics.limits.pitch_angle"),
    (["kinematics.phase=1.0"], "kinematics.phase"),
    (["kinematics.flap.sin.9=0.1"], "kinematics.flap.sin.9"),
])
def test_cli_exit_2_one_line(overrides: list[str], key_path: str, capsys: pytest.CaptureFixture[str]) -> None:
    args = [a for o in overrides for a in ("--set", o)]
    assert cli_main(["evaluate", "bird_scale_free_max_efficiency", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"bird_scale_free_max_efficiency.yaml: {key_path}: " in err


def test_the_collocated_example_of_the_reference_is_valid_and_consistent() -> None:
    """docs/problem-file.md's collocated example parses, and its nodes follow from the accelerations
    (each angle and rate at tau_{k+1} is the interval's quadratic at its end)."""
    import yaml

    from flapocp.spec.reference import COLLOCATED_EXAMPLE

    data = yaml.safe_load(COLLOCATED_EXAMPLE)
    problem = parse_problem({**data, "name": "c", "discretization": {"intervals": 4}}, "c.yaml")
    t = problem.kinematics.trajectory
    step = 1.0 / (t.nodes * 5.0)
    for angle in ("flap", "pitch"):
        value, rate, acceleration = (getattr(t, f"{angle}_{part}") for part in ("angle", "rate", "acceleration"))
        for k in range(t.nodes):
            nxt = (k + 1) % t.nodes
            assert value[k] + rate[k] * step + 0.5 * acceleration[k] * step**2 == pytest.approx(value[nxt], abs=1e-12)
            assert rate[k] + acceleration[k] * step == pytest.approx(rate[nxt], abs=1e-12)


def test_collocated_takes_a_pitch_mean_as_the_guess() -> None:
    """With collocated kinematics ``pitch.mean`` is optional, a guess: it centres the
    start motion, is kept by the plain form, and is not a decision variable."""
    from flapocp.ocp.prescribed import default_trajectory

    problem = parse_problem(_collocated(pitch={"mean": 0.3}), "c.yaml")
    assert problem.to_dict()["kinematics"]["pitch"] == {"mean": 0.3}
    assert set(problem.free_variables()) <= {"kinematics.frequency"}
    pitch = default_trajectory(problem).pitch_angle
    # the node mean of the flown cosine (pinned at its peak at tau = 0): 0.3016 at N = 40
    assert sum(pitch) / len(pitch) == pytest.approx(0.3, abs=5e-3)


def test_set_replaces_one_list_of_a_collocated_trajectory() -> None:
    """``--set kinematics.trajectory.LIST=[...]`` changes that list and keeps the other five; an
    unknown list or a sub-key is one line naming the key."""
    from flapocp.spec import override_problem

    rest = _trajectory(40)
    problem = parse_problem(_collocated(trajectory=rest), "c.yaml")
    swing = [0.5 * (-1) ** k for k in range(40)]
    changed = override_problem(problem, [f"kinematics.trajectory.pitch_acceleration={swing}"])
    assert list(changed.kinematics.trajectory.pitch_acceleration) == swing
    assert changed.kinematics.trajectory.flap_angle == problem.kinematics.trajectory.flap_angle
    for key, message in (("kinematics.trajectory.pitch_jerk=[0]", "unknown key"),
                         ("kinematics.trajectory.flap_angle.1=0", "is a whole list, it has no sub-keys")):
        with pytest.raises(ProblemError, match=message):
            override_problem(problem, [key])
