"""kinematics.type: free: overrides (--set, Python values), with_values, and robustness."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from spec_helpers import FULL_FILE, HALF_PI, free, full, leaves, pad

from flapocp.spec import (
    FREE_ALLOWED, AngleLimits, Bounded, FourierSeries, Kinematics, Problem, ProblemError, apply_override,
    apply_value, load_problem, override_problem, parse_problem,
)









@pytest.fixture(scope="module")
def full_problem() -> Problem:
    return parse_problem(full(), "full.yaml")


@pytest.fixture(scope="module")
def full_file() -> Path:
    return FULL_FILE


# ------------------------------------------------------------------ overrides

@pytest.mark.parametrize("assignment, check", [
    ("kinematics.flap.sin.2=0.1", lambda k: k.flap.sin[1] == 0.1),
    ("kinematics.pitch.sin.2.max=0.3", lambda k: k.pitch.sin[1] == Bounded(-0.5, 0.3, 0.2)),
    ("kinematics.pitch.sin.2.min=0.25", lambda k: k.pitch.sin[1] == Bounded(0.25, 0.5, 0.25)),
    ("kinematics.pitch.sin.2.guess=0.4", lambda k: k.pitch.sin[1] == Bounded(-0.5, 0.5, 0.4)),
    ("kinematics.flap.sin.2={min: -0.2, max: 0.2, guess: 0}", lambda k: k.flap.sin[1] == Bounded(-0.2, 0.2, 0.0)),
    ("kinematics.flap.sin.1.max=0.3", lambda k: k.flap.sin[0] == Bounded(0.0, 0.3, 0.3)),
    ("kinematics.pitch.mean=0.2", lambda k: k.pitch.mean == 0.2),
    ("kinematics.pitch.mean.max=0.4", lambda k: k.pitch.mean == Bounded(-0.2, 0.4, 0.3)),
    # a harmonic past the written list pads the list up to it, as the parser would
    ("kinematics.pitch.sin.4=0.05", lambda k: k.pitch.sin == (0.1, Bounded(-0.5, 0.5, 0.2), pad(0.9), 0.05, pad(0.9))),
    ("kinematics.pitch.cos.3.max=0.5", lambda k: k.pitch.cos == (pad(0.9), pad(0.9), Bounded(-0.9, 0.5, 0.0),
                                                                  pad(0.9), pad(0.9))),
    ("kinematics.limits.flap_angle=0.7", lambda k: k.limits.flap_angle == 0.7),
    ("kinematics.limits.pitch_angle=[-0.5, 0.8]",
     lambda k: k.limits.pitch_angle == (-0.5, 0.8) and k.pitch.cos == (pad(0.8),) * 5),
    ("kinematics.limits.flap_rate=null", lambda k: k.limits.flap_rate is None),
    ("kinematics.limits={flap_angle: 0.6}", lambda k: k.limits == AngleLimits(flap_angle=0.6)),
    ("kinematics.harmonics=7", lambda k: len(k.flap.sin) == 7 and k.flap.sin[5:] == (pad(0.8),) * 2),
    ("kinematics.flap.sin=[0.5, 0.0]", lambda k: k.flap.sin == (0.5, 0.0, pad(0.8), pad(0.8), pad(0.8))),
    ("kinematics.flap={sin: [0.4]}", lambda k: k.flap.sin[0] == 0.4 and k.flap.cos == (0.0,) + (pad(0.8),) * 4),
    ("kinematics.guess_from_harmonic=true", lambda k: k.guess_from_harmonic is True),
    ("kinematics.type=free", lambda k: k.type == "free"),
])
def test_set_on_free_paths(full_file: Path, assignment: str, check) -> None:
    p = load_problem(str(full_file), [assignment])
    assert check(p.kinematics)
    key, _, text = assignment.partition("=")
    assert load_problem(str(full_file), {key: yaml.safe_load(text)}) == p  # the Python-value form
    assert override_problem(load_problem(str(full_file)), [assignment]) == p  # on a Problem (to_dict)


def test_overrides_on_a_problem_re_pad() -> None:
    p = load_problem("bird_scale_free_max_efficiency")
    assert len(p.kinematics.flap.sin) == 5
    q = override_problem(p, {"kinematics.harmonics": 3})  # the padded entries are not "written"
    assert q.kinematics.flap.sin == p.kinematics.flap.sin[:3] and q.kinematics.pitch.cos == p.kinematics.pitch.cos[:3]
    r = override_problem(p, {"kinematics.limits.flap_angle": 0.7})
    assert r.kinematics.flap.sin[0] == p.kinematics.flap.sin[0] and r.kinematics.flap.sin[1:] == (pad(0.7),) * 4
    assert override_problem(p, {"kinematics.flap.sin.2": Bounded(-0.1, 0.1, 0.0)}).kinematics.flap.sin[1] == pad(0.1)
    s = override_problem(p, {"kinematics.flap": FourierSeries(sin=(0.3,)), "kinematics.limits": AngleLimits(0.5)})
    assert s.kinematics.flap.sin == (0.3,) + (pad(0.5),) * 4 and s.kinematics.limits == AngleLimits(0.5)
    assert override_problem(p, {"kinematics.pitch.sin": (0.1, Bounded(-0.2, 0.2, 0.0))}).kinematics.pitch.sin[:2] == (
        0.1, pad(0.2))


def test_switching_the_type_drops_the_other_keys() -> None:
    flagship = load_problem("bird_scale_flexible_max_efficiency")
    p = override_problem(flagship, ["kinematics.type=free"])
    assert p.kinematics.type == "free" and p.kinematics.frequency == flagship.kinematics.frequency
    assert p.kinematics.flap_amplitude == Kinematics().flap_amplitude  # the default again
    assert "kinematics.flap_amplitude" not in p.free_variables() and "kinematics.flap.sin.1" in p.free_variables()
    back = override_problem(p, ["kinematics.type=harmonic"])
    assert back.kinematics.type == "harmonic" and back.kinematics.flap == FourierSeries()
    # free keys written before the switch are kept
    q = override_problem(flagship, {"kinematics.harmonics": 2, "kinematics.type": "free"})
    assert q.kinematics.harmonics == 2 and len(q.kinematics.pitch.sin) == 2
    # a harmonic key written after the switch is an error
    with pytest.raises(ProblemError, match=r": kinematics.phase: not used by kinematics.type: free"):
        override_problem(flagship, {"kinematics.type": "free", "kinematics.phase": 1.0})
    with pytest.raises(ProblemError, match=r": kinematics.harmonics: not used by kinematics.type: harmonic"):
        load_problem("bird_scale_rigid", ["kinematics.harmonics=3"])


@pytest.mark.parametrize("assignment, key_path, message", [
    ("kinematics.flap.sin.6=0.1", "kinematics.flap.sin.6", "--set: harmonic 6 is beyond kinematics.harmonics (5)"),
    ("kinematics.flap.sin.0=0.1", "kinematics.flap.sin.0", "--set: unknown key"),
    ("kinematics.flap.sin.x=0.1", "kinematics.flap.sin.x", "--set: unknown key"),
    ("kinematics.flap.mean=0.1", "kinematics.flap.mean", "--set: unknown key"),
    ("kinematics.flap.tan.1=0.1", "kinematics.flap.tan", "--set: unknown key"),
    ("kinematics.flap.sin.2.top=0.1", "kinematics.flap.sin.2.top", "--set: unknown key"),
    ("kinematics.flap.sin.1.max.x=0.1", "kinematics.flap.sin.1.max.x",
     "--set: kinematics.flap.sin.1.max is a single number, it has no sub-keys"),
    ("kinematics.flap.sin.2.max=0.1", "kinematics.flap.sin.2",
     "--set: is fixed (a number), not a {min, max, guess} variable"),
    ("kinematics.pitch.sin.1.max=0.1", "kinematics.pitch.sin.1", "--set: is fixed (a number)"),
    ("kinematics.limits.flap_angle.max=0.1", "kinematics.limits.flap_angle.max",
     "--set: kinematics.limits.flap_angle is a single value, it has no sub-keys"),
    ("kinematics.limits.yaw=0.1", "kinematics.limits.yaw", "--set: unknown key"),
    ("kinematics.harmonics.max=3", "kinematics.harmonics", "--set: cannot be a decision variable"),
    ("kinematics.representation.x=1", "kinematics.representation.x", "--set: kinematics.representation is a single"),
    ("kinematics.flap.sin.2=2.0", "kinematics.flap.sin.2", "must be in [-pi/2, pi/2], got 2"),
    ("kinematics.flap.cos.1=0.1", "kinematics.flap.cos.1", "must be 0 (the phase anchor), got 0.1"),
    ("kinematics.flap_amplitude=0.3", "kinematics.flap_amplitude", "not used by kinematics.type: free"),
])
def test_set_errors_on_free_paths(full_file: Path, assignment: str, key_path: str, message: str) -> None:
    with pytest.raises(ProblemError) as info:
        load_problem(str(full_file), [assignment])
    e = info.value
    assert (e.file, e.key_path) == (str(full_file), key_path) and e.message.startswith(message)
    assert "\n" not in str(e)
    key, _, text = assignment.partition("=")
    with pytest.raises(ProblemError) as mapped:  # the Python-value form: the same error
        parse_problem(apply_value(full(), key, yaml.safe_load(text), str(full_file)), str(full_file))
    assert str(mapped.value) == str(e)


def test_padding_an_index_needs_valid_harmonics_and_limits() -> None:
    with pytest.raises(ProblemError, match=r"^f.yaml: kinematics.harmonics: must be an integer in 1..20"):
        apply_override(free(harmonics=30), "kinematics.flap.sin.2=0.1", "f.yaml")
    with pytest.raises(ProblemError, match=r"^f.yaml: kinematics.limits.flap_angle: must be in"):
        apply_override(free(limits={"flap_angle": 3}), "kinematics.flap.sin.2=0.1", "f.yaml")
    with pytest.raises(ProblemError, match=r"^f.yaml: kinematics.flap.sin: --set: the file has float 0.5 here"):
        apply_override(free(flap={"sin": 0.5}), "kinematics.flap.sin.2=0.1", "f.yaml")
    out = apply_override(free(limits={"flap_angle": 0.5}), "kinematics.flap.sin.3=0.1", "f.yaml")
    assert out["kinematics"]["flap"] == {"sin": [{"min": 0.0, "max": 0.5, "guess": 0.25},
                                                 {"min": -0.5, "max": 0.5, "guess": 0.0}, 0.1]}


# ------------------------------------------------------------------ with_values

def test_with_values_on_fourier_paths(full_problem: Problem) -> None:
    p = full_problem
    q = p.with_values({"kinematics.flap.sin.1": 0.45, "kinematics.pitch.mean": 0.25, "kinematics.pitch.cos.5": -0.1,
                       "kinematics.flap.sin.9": 0.0})
    assert q.kinematics.flap.sin[0] == 0.45 and q.kinematics.pitch.mean == 0.25 and q.kinematics.pitch.cos[4] == -0.1
    assert "kinematics.flap.sin.1" not in q.free_variables() and "kinematics.pitch.cos.4" in q.free_variables()
    fixed = p.with_values({path: b.guess for path, b in p.free_variables().items()})
    assert fixed.free_variables() == {} and parse_problem(fixed.to_dict(), "x") == fixed
    # rounding errors past the anchor's bounds are snapped onto them
    assert p.with_values({"kinematics.flap.sin.1": -1e-10}).kinematics.flap.sin[0] == 0.0
    assert p.with_values({"kinematics.flap.cos.1": 1e-12}).kinematics.flap.cos[0] == 0.0
    assert p.with_values({"kinematics.pitch.sin.3": -HALF_PI - 1e-9}).kinematics.pitch.sin[2] == -HALF_PI
    for values, key_path in [({"kinematics.flap.sin.9": 0.1}, "kinematics.flap.sin.9"),
                             ({"kinematics.flap.cos.1": 0.2}, "kinematics.flap.cos.1"),
                             ({"kinematics.flap.sin.1": -0.2}, "kinematics.flap.sin.1"),
                             ({"kinematics.pitch.sin.2": 2.0}, "kinematics.pitch.sin.2"),
                             ({"kinematics.pitch.sin.2": "x"}, "kinematics.pitch.sin.2")]:
        with pytest.raises(ProblemError) as info:
            p.with_values(values)
        assert (info.value.file, info.value.key_path) == ("full.yaml", key_path)
    harmonic = Problem(name="h")
    assert harmonic.with_values({"kinematics.pitch.mean": 0.0, "kinematics.flap.sin.1": 0.0}) == harmonic
    with pytest.raises(ProblemError, match=r"^<python>: kinematics.pitch.mean: not used by kinematics.type: harmonic"):
        harmonic.with_values({"kinematics.pitch.mean": 0.3})
    with pytest.raises(KeyError):
        p.with_values({"kinematics.flap.sin.21": 0.0})


# ------------------------------------------------------------------ robustness (hypothesis)

def _paths(d: dict, prefix: tuple = ()) -> list[tuple]:
    out = []
    for k, v in d.items():
        out.append(prefix + (k,))
        if isinstance(v, dict):
            out.extend(_paths(v, prefix + (k,)))
        elif isinstance(v, list):
            out.extend(prefix + (k, i) for i in range(len(v)))
    return out


PATHS = _paths(full())
scalars = st.one_of(st.none(), st.booleans(), st.integers(-30, 30), st.floats(-3, 3), st.floats(),
                    st.sampled_from(["free", "harmonic", "heave", "fourier", "collocated", "0.5", "x"]))
junk = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=7),
    st.dictionaries(st.sampled_from(["min", "max", "guess", "sin", "cos", "mean", "flap_angle", "pitch_angle",
                                     "flap_rate", "x"]), inner, max_size=4)), max_leaves=20)


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(PATHS), junk)
def test_mutated_free_problem_only_raises_problem_error(path: tuple, value: object) -> None:
    data = copy.deepcopy(full())
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    try:
        p = parse_problem(data, "m.yaml")
    except ProblemError as e:
        assert "\n" not in str(e)
    else:
        assert parse_problem(p.to_dict(), "again") == p
        assert p.with_values({q: p.value(q) for q in leaves(p)}).free_variables() == {}


@settings(max_examples=300, deadline=None)
@given(st.sampled_from([".".join(["kinematics", *map(str, p[1:])]) for p in PATHS if p[0] == "kinematics"]
                       + ["kinematics.flap.sin.5", "kinematics.pitch.cos.3.max", "kinematics.type"]),
       st.sampled_from(["0.1", "-0.1", "{min: -0.1, max: 0.1}", "[0.1, 0.2]", "null", "free", "3", "x", "{min: 1"]))
def test_random_overrides_on_free_paths(key: str, text: str) -> None:
    try:
        p = parse_problem(apply_override(full(), f"{key}={text}", "o.yaml"), "o.yaml")
    except ProblemError as e:
        assert "\n" not in str(e)
    else:
        assert parse_problem(p.to_dict(), "again") == p
