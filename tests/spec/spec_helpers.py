"""Helpers shared by the spec tests: the full free-kinematics file and one-line error capture."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from flapocp.spec import FREE_ALLOWED, Bounded, Problem, ProblemError, parse_problem

HALF_PI = math.pi / 2
#: A complete free problem: every key of kinematics.type: free written.
FULL_FILE = Path(__file__).parent / "data" / "free_full.yaml"
FULL = FULL_FILE.read_text(encoding="utf-8")


def full() -> dict:
    """The full free problem as a fresh mapping."""
    return yaml.safe_load(FULL)


def free(**kinematics: object) -> dict:
    """A minimal free problem mapping with the given kinematics keys."""
    return {"name": "f", "kinematics": {"type": "free", **kinematics}}


def pad(limit: float) -> Bounded:
    """The padding entry of a list of an angle limited to ``limit``."""
    return Bounded(-limit, limit, 0.0)


def parse_error(data: dict, file: str = "p.yaml") -> ProblemError:
    """The ProblemError of parsing ``data`` as ``file`` (asserted one line)."""
    with pytest.raises(ProblemError) as info:
        parse_problem(data, file)
    assert "\n" not in str(info.value)
    return info.value


def leaves(p: Problem) -> list[str]:
    """The :data:`~flapocp.spec.FREE_ALLOWED` paths ``p`` has (the free-flight ones need a flight
    block, the tail's a tail)."""
    out = []
    for path in FREE_ALLOWED:
        try:
            p.value(path)
        except KeyError:
            continue
        out.append(path)
    return out


def python_message(build: Callable[[], object]) -> str:
    """The one-line message of the ProblemError raised by ``build()``."""
    with pytest.raises(ProblemError) as info:
        build()
    return str(info.value)
