"""Overrides of a loaded problem: ``--set KEY=VALUE`` text, dotted keys with Python values.

:func:`apply_value` is the one implementation of the key-path rules (which keys exist, what a
``{min, max, guess}`` or ``constraints`` sub-key does); :func:`apply_override` reads the
``--set`` text and calls it; :func:`override_problem` applies a mapping of dotted keys to a
:class:`~flapocp.spec.problem.Problem` and re-validates. Only the key path is checked when a
value is applied; the value itself is validated by :func:`~flapocp.spec.parse.parse_problem`.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import fields
from typing import Any

from flapocp.spec.checks import VARIABLE_KEYS, _integer, _key, _number, _show, _unknown_key
from flapocp.spec.errors import ProblemError, _filed, _Invalid
from flapocp.spec.fields import _plain_variable
from flapocp.spec.free_kinematics import (
    _FREE_ONLY, _HARMONIC_ONLY, _PARTS, AngleLimits, FourierSeries, NodeTrajectory, _check_limits, _padding,
    _plain as _plain_entry,
)
from flapocp.spec.parse import parse_problem
from flapocp.spec.problem import _TOP_KEYS, CONSTRAINT_KEYS, TRIM_KEY, Problem, _unknown_top_key
from flapocp.spec.schema import _ALL_SECTIONS, _FREE_TEXT, BOUND_KEYS, SENSES, Bound, Bounded, _field
from flapocp.spec.yaml_text import _safe_load

__all__ = ["apply_override", "apply_value", "override_problem", "SET_ORIGIN", "MAPPING_ORIGIN"]

#: How errors of ``--set KEY=VALUE`` overrides name their origin (``x.yaml: k: --set: ...``).
SET_ORIGIN = "--set"
#: How errors of a ``{dotted key: value}`` mapping of overrides name their origin.
MAPPING_ORIGIN = "override"
_UNREADABLE = object()  # apply_override: VALUE is not YAML
_INDEX_RE = re.compile(r"[0-9]+")
#: ``fail(n, message, allowed)``: the error at the first ``n`` parts of the key being applied.
_Fail = Callable[..., ProblemError]


def _split(key: str, source: str, origin: str, argument: str | None = None) -> list[str]:
    """The stripped parts of a dotted key (ProblemError on an empty part); ``argument``, the
    whole ``--set`` argument the key came from, is named first in the error."""
    parts = [p.strip() for p in key.split(".")]
    if not all(parts):
        named = "" if argument is None else f"{argument!r}: "
        raise ProblemError(source, origin, f"{named}empty key in {key.strip()!r}", ", ".join(_TOP_KEYS))
    return parts


def _whole(parts: Sequence[str], n: int) -> tuple[str]:
    """The allowed tail of a key that cannot go deeper: set the first ``n`` parts whole."""
    return (f"{'.'.join(parts[:n])}=VALUE (the whole value)",)


def _plain(value: object) -> object:
    """``value`` as plain data, copied: a :class:`Bounded`, :class:`Bound`, :class:`FourierSeries`
    or :class:`AngleLimits` as a mapping, a tuple as a list."""
    if isinstance(value, Bounded):
        return _plain_variable(value)
    if isinstance(value, Bound):
        return {k: getattr(value, k) for k in BOUND_KEYS if getattr(value, k) is not None}
    if isinstance(value, FourierSeries):
        mean = {} if value.mean == 0 and not isinstance(value.mean, Bounded) else {"mean": _plain(value.mean)}
        return {**mean, "sin": _plain(value.sin), "cos": _plain(value.cos)}
    if isinstance(value, AngleLimits):
        return {f.name: _plain(x) for f in fields(value) if (x := getattr(value, f.name)) is not None}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    return copy.deepcopy(value)


def _set_leaf(node: dict | list, key: str | int, parts: list[str], n: int, value: object, fail: _Fail) -> None:
    """Set the :data:`~flapocp.spec.fields.Value` leaf ``node[key]`` named by ``parts[:n]``, or
    with ``parts[n:] == [sub]`` its ``{min, max, guess}`` key ``sub``."""
    rest = parts[n:]
    if not rest:
        node[key] = value  # type: ignore[index]
        return
    if rest[0] not in VARIABLE_KEYS:
        raise fail(n + 1, _unknown_key(rest[0], VARIABLE_KEYS), VARIABLE_KEYS)
    if len(rest) > 1:
        entry = ".".join(parts[:n + 1])
        raise fail(n + 2, f"{entry} is a single number, it has no sub-keys", (f"{entry}=NUMBER",))
    var = node.get(key) if isinstance(node, dict) else node[key]  # type: ignore[index]
    if not isinstance(var, dict):
        raise fail(n, "is fixed (a number), not a {min, max, guess} variable",
                   (f"free it first: {'.'.join(parts[:n])}={{min: ..., max: ..., guess: ...}}",))
    var[rest[0]] = value
    try:  # keep an existing guess inside bounds moved by the override
        lo, hi, guess = (_number(var[k], "") for k in VARIABLE_KEYS)
        if rest[0] != "guess" and lo <= hi:
            var["guess"] = min(max(guess, lo), hi)
    except (_Invalid, KeyError):
        pass


def _free_context(sec: dict, source: str) -> tuple[int, AngleLimits]:
    """``kinematics.harmonics`` and ``kinematics.limits`` of a loaded kinematics mapping, checked."""
    f = _field("kinematics", "harmonics")
    with _filed(source):
        harmonics = _integer(sec["harmonics"], "kinematics.harmonics", f.metadata) if "harmonics" in sec else f.default
        return harmonics, _check_limits(sec.get("limits"), "kinematics.limits")


def _set_series(sec: dict, parts: list[str], value: object, source: str, fail: _Fail) -> None:
    """``kinematics.flap.sin.K[.min|.max|.guess]`` and the like (``parts[1]`` is flap or pitch).

    A harmonic ``K`` past the written list (``K <= harmonics``) first pads the list up to ``K``
    with the entries a file leaving them out gets.
    """
    series, part = parts[1], parts[2]
    if part not in _PARTS[series]:
        raise fail(3, _unknown_key(part, _PARTS[series]), _PARTS[series])
    node = sec.get(series)
    if node is None:
        node = sec[series] = {}
    if not isinstance(node, dict):
        raise fail(2, f"the file has {_show(node)} here, not a mapping", _whole(parts, 2))
    if part == "mean" or len(parts) == 3:
        _set_leaf(node, part, parts, 3, value, fail)
        return
    harmonics, limits = _free_context(sec, source)
    k = int(parts[3]) if _INDEX_RE.fullmatch(parts[3]) else 0
    if k > harmonics:
        raise fail(4, f"harmonic {k} is beyond kinematics.harmonics ({harmonics})", (f"1..{harmonics}",))
    if k < 1:
        raise fail(4, "unknown key", (f"1..{harmonics} (the harmonic number)",))
    entries = node.get(part)
    if entries is None or isinstance(entries, tuple):
        entries = node[part] = list(entries or ())
    if not isinstance(entries, list):
        raise fail(3, f"the file has {_show(entries)} here, not a list", _whole(parts, 3))
    entries += [_plain_entry(_padding(series, part, j, limits)) for j in range(len(entries) + 1, k + 1)]
    _set_leaf(entries, k - 1, parts, 4, value, fail)


def _set_type(sec: dict, value: object) -> None:
    """``kinematics.type``: switching to or from free drops the keys the new type does not use."""
    choices = _field("kinematics", "type").metadata["choices"]
    old = sec.get("type", _field("kinematics", "type").default)
    if isinstance(value, str) and value in choices and (value == "free") != (old == "free"):
        for key in (_HARMONIC_ONLY if value == "free" else _FREE_ONLY):
            sec.pop(key, None)
    sec["type"] = value


def apply_override(data: dict, assignment: str, source: str) -> dict:
    """Apply one ``--set KEY=VALUE`` to a loaded problem mapping; returns a new dict.

    VALUE is read as YAML (``5``, ``radau``, ``{min: 1, max: 8, guess: 4}``); ``name=...`` and
    ``description=...`` take the raw text if it does not read as a YAML string. The key forms
    are those of :func:`apply_value`.

    Raises
    ------
    ProblemError
        Not ``KEY=VALUE``, VALUE not YAML, or a bad key path (see :func:`apply_value`).
    """
    if not isinstance(assignment, str) or "=" not in assignment:
        raise ProblemError(source, SET_ORIGIN, f"expected KEY=VALUE, got {_show(assignment)}",
                           "KEY=VALUE, e.g. kinematics.frequency=5")
    key, _, text = assignment.partition("=")
    if not key.strip():  # '=3': the argument is what is wrong, not an (empty) key of the file
        raise ProblemError(source, SET_ORIGIN, f"{assignment!r}: expected KEY=VALUE (the KEY is empty)",
                           "KEY=VALUE, e.g. kinematics.frequency=5")
    parts = _split(key, source, SET_ORIGIN, assignment)
    try:
        value = _safe_load(text)
    except Exception:
        value = _UNREADABLE
    if parts[0] in ("name", "description") and not isinstance(value, str):
        value = text.strip()
    if value is _UNREADABLE:
        path = ".".join(map(_key, parts))
        raise ProblemError(source, path, f"{SET_ORIGIN}: cannot read the value {text.strip()!r} as YAML",
                           "a YAML value, e.g. 5, radau, {min: 2, max: 8} (quoted for the shell)")
    return apply_value(data, key, value, source)


def apply_value(data: dict, key: str, value: Any, source: str, *, origin: str = SET_ORIGIN) -> dict:
    """Set the dotted ``key`` of a loaded problem mapping to a plain value; returns a new dict.

    ``value`` is what YAML would load (a number, string, None, a ``{min, max, guess}`` or
    ``{min, max, equal}`` dict; a :class:`Bounded` or :class:`Bound` is taken as its dict). Forms:

    * ``section.field`` sets a leaf; a ``{min, max, guess}`` leaf set to a number is fixed.
    * ``section.field.min`` (``max``, ``guess``) changes one bound of a decision variable;
      an existing guess is moved into the new ``[min, max]``.
    * ``kinematics.flap.sin.K`` (``flap.cos.K``, ``pitch.sin.K``, ``pitch.cos.K``, ``K`` the
      harmonic number, 1-based) and ``kinematics.pitch.mean`` are such leaves too; a ``K`` past
      the written list (``K <= harmonics``) first pads the list up to ``K`` as the parser would.
      ``kinematics.flap.sin`` sets the whole list, ``kinematics.limits.flap_angle`` one limit,
      ``kinematics.trajectory.flap_angle`` one list of a collocated trajectory (the others kept).
    * ``kinematics.type``: switching to or from ``free`` drops the keys the new type does not
      use (``flap_amplitude`` ... ``phase``, or ``representation`` ... ``guess_from_harmonic``).
    * ``objective.maximize`` replaces the objective; ``objective`` = None removes it.
    * ``constraints.M.min``: setting ``equal`` drops ``min``/``max`` and vice versa;
      ``constraints.M`` = None removes the constraint. ``constraints.trim`` = True asks for
      trimmed level flight; False or None removes it.
    * ``flight.mass`` (``gravity``, ``body_drag_area``) creates the flight block if missing;
      ``flight`` = None removes it. ``flight.tail.area`` (``[.min|.max|.guess]``) sets one leaf of a
      nested record (creating the record), ``flight.tail`` = None removes the tail.
    * ``solver.ipopt.OPTION``.

    Missing sections are created. Only the key path is checked here; the value is validated by
    :func:`~flapocp.spec.parse.parse_problem`. ``origin`` prefixes the messages of key errors.

    Raises
    ------
    ProblemError
        A bad key path (unknown key, sub-key of a fixed value, ...), naming that key path.
    """
    if not isinstance(key, str):
        raise ProblemError(source, origin, f"expected a dotted key, got {_show(key)}", ", ".join(_TOP_KEYS))
    parts = _split(key, source, origin)
    if not isinstance(data, dict):
        raise ProblemError(source, "(file)", f"the top level must be a mapping, got {_show(data)}",
                           "a mapping of the keys " + ", ".join(_TOP_KEYS))
    out = copy.deepcopy(data)
    value = _plain(value)

    def fail(n: int, message: str, allowed: Sequence[str] = ()) -> ProblemError:
        return ProblemError(source, ".".join(map(_key, parts[:n])), f"{origin}: {message}", ", ".join(allowed))

    def child(parent: dict, n: int) -> dict:
        """The mapping at ``parts[n - 1]`` inside ``parent`` (created if missing)."""
        node = parent.get(parts[n - 1])
        if node is None:
            node = parent[parts[n - 1]] = {}
        if not isinstance(node, dict):
            raise fail(n, f"the file has {_show(node)} here, not a mapping", _whole(parts, n))
        return node

    top = parts[0]
    if top not in _TOP_KEYS:
        raise fail(1, _unknown_top_key(top, parts[1:]), _TOP_KEYS)
    if len(parts) == 1:
        out[top] = value
        return out
    if top in _ALL_SECTIONS:
        names = [f.name for f in fields(_ALL_SECTIONS[top])]
        if parts[1] not in names:
            raise fail(2, _unknown_key(parts[1], names), names)
        sec = child(out, 1)
        kind = _field(top, parts[1]).metadata["kind"]
        if len(parts) == 2 and (top, parts[1]) == ("kinematics", "type"):
            _set_type(sec, value)
        elif len(parts) == 2:
            sec[parts[1]] = value
        elif kind == "options" and len(parts) == 3:
            child(sec, 2)[parts[2]] = value
        elif kind == "series":
            _set_series(sec, parts, value, source, fail)
        elif kind in ("limits", "trajectory"):
            # one limit, or one list (or the frequency) of a collocated trajectory: the rest stays
            names = [f.name for f in fields(AngleLimits if kind == "limits" else NodeTrajectory)]
            if parts[2] not in names:
                raise fail(3, _unknown_key(parts[2], names), names)
            if len(parts) > 3:
                what = "a single value" if kind == "limits" or parts[2] == "frequency" else "a whole list"
                raise fail(4, f"{'.'.join(parts[:3])} is {what}, it has no sub-keys", _whole(parts, 3))
            child(sec, 2)[parts[2]] = value
        elif kind == "record":  # flight.tail.area[.min|.max|.guess]: one leaf of a nested record
            names = [f.name for f in fields(_field(top, parts[1]).metadata["cls"])]
            if parts[2] not in names:
                raise fail(3, _unknown_key(parts[2], names), names)
            _set_leaf(child(sec, 2), parts[2], parts, 3, value, fail)
        elif kind in ("float", "int"):
            raise fail(2, "cannot be a decision variable", (_FREE_TEXT,))
        elif kind in ("enum", "bool"):
            raise fail(3, f"{'.'.join(parts[:2])} is a single value, it has no sub-keys", _whole(parts, 2))
        elif kind == "value":
            _set_leaf(sec, parts[1], parts, 2, value, fail)
        else:  # an IPOPT option's value has no sub-keys
            raise fail(4, f"{'.'.join(parts[:3])} is a single value, it has no sub-keys", _whole(parts, 3))
        return out
    if top == "objective" and len(parts) == 2:
        if parts[1] not in SENSES:
            raise fail(2, _unknown_key(parts[1], SENSES), SENSES)
        out["objective"] = {parts[1]: value}
        return out
    if top == "constraints" and len(parts) in (2, 3):
        if parts[1] not in CONSTRAINT_KEYS:
            raise fail(2, _unknown_key(parts[1], CONSTRAINT_KEYS), CONSTRAINT_KEYS)
        if parts[1] == TRIM_KEY and len(parts) == 3:
            raise fail(3, f"constraints.{TRIM_KEY} is a single value, it has no sub-keys",
                       (f"constraints.{TRIM_KEY}=true or false",))
        cons = child(out, 1)
        if len(parts) == 2:
            if value is None:
                cons.pop(parts[1], None)
            else:
                cons[parts[1]] = value
            return out
        if parts[2] not in BOUND_KEYS:
            raise fail(3, _unknown_key(parts[2], BOUND_KEYS), BOUND_KEYS)
        bound = child(cons, 2)
        for k in (("min", "max") if parts[2] == "equal" else ("equal",)):
            bound.pop(k, None)
        bound[parts[2]] = value
        return out
    forms = {"objective": ("objective.maximize=METRIC", "objective.minimize=METRIC", "objective=null"),
             "constraints": ("constraints.METRIC.min=NUMBER", "constraints.METRIC.max=NUMBER",
                             "constraints.METRIC.equal=NUMBER", "constraints.METRIC=null")}
    raise fail(2, f"{top} has no key {parts[1]!r}", forms.get(top, (f"{top}=VALUE",)))


def _apply_overrides(data: dict, overrides: Mapping[str, Any] | Sequence[str], source: str,
                     origin: str = MAPPING_ORIGIN) -> dict:
    """Apply a mapping of dotted key → value (:func:`apply_value`, key errors prefixed ``origin``)
    or ``KEY=VALUE`` strings."""
    if isinstance(overrides, Mapping):
        for key, value in overrides.items():
            data = apply_value(data, key, value, source, origin=origin)
    else:
        for assignment in overrides:
            data = apply_override(data, assignment, source)
    return data


def override_problem(problem: Problem, values: Mapping[str, Any] | Sequence[str], *,
                     origin: str = MAPPING_ORIGIN) -> Problem:
    """``problem`` with dotted keys set to Python values, re-validated.

    ``values`` maps keys as in :func:`apply_value` to plain values, e.g.
    ``{"aero.airspeed": 7.0, "kinematics.frequency.max": 8, "constraints.net_thrust": None}``
    (a sequence of ``"KEY=VALUE"`` strings is applied as ``--set`` overrides). The result keeps
    ``problem.source`` and ``problem.display_source``. ``origin`` names where the keys come from
    in the errors about them (``--param`` for a sweep's key).

    Raises
    ------
    ProblemError
        A bad key or value, naming its key path and ``problem.error_file``.
    """
    source = problem.error_file
    data = _apply_overrides(problem.to_dict(), values, source, origin)
    return parse_problem(data, problem.source, display_source=problem.display_source)
