"""Loaded problem mapping → :class:`~flapocp.spec.problem.Problem`, errors naming the file.

The parser walks the mapping in the file's own key order and reports the first mistake at its
most specific key path: unknown keys, then each section's fields (the optional ``flight`` block
last), then the kinematics keys its ``type`` does not use, then the rules within and across
sections, then the constraints (with ``trim``) and what they need, the power model and the
objective. Values are checked by the same rules the dataclasses apply on construction
(:func:`~flapocp.spec.section._check_field`), and the rules across sections are the functions
:class:`~flapocp.spec.problem.Problem` calls, in the same order.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

from flapocp.spec.checks import _choice, _key, _mapping, _number, _show
from flapocp.spec.errors import _filed, _Invalid, _unfiled
from flapocp.spec.free_kinematics import _check_written
from flapocp.spec.problem import (
    _TOP_KEYS, CONSTRAINT_KEYS, TRIM_KEY, Problem, _bound_text, _unknown_top_key, _check_description, _check_models, _check_name,
    _check_flight_model, _check_needs, _check_objective_needs, _check_trim, _check_trim_value,
)
from flapocp.spec.schema import (
    _LONGITUDINAL_TEXT, _SECTIONS, BOUND_KEYS, LONGITUDINAL_KEYS, OBJECTIVE_METRICS, POWER_MODELS, SENSES, Bound,
    Flight, Objective, _check_bound, _check_field, _field,
)

__all__ = ["parse_problem"]

#: The tail of the errors about a file whose top level is not a problem mapping.
_TOP_TEXT = "a mapping of the keys " + ", ".join(_TOP_KEYS) + " (name required)"


def _section(cls: type, raw: object, path: str) -> dict[str, Any]:
    """The fields of one section mapping, validated in file order, as keyword arguments of ``cls``."""
    flds = {f.name: f for f in fields(cls)}
    raw = _mapping(raw, path, tuple(flds))
    return {name: _check_field(flds[name], v, f"{path}.{name}") for name, v in raw.items()}


def _flight(raw: object) -> Flight | None:
    """The optional ``flight`` block (``None`` when absent or null); ``mass`` is required in it, and
    the free-flight keys are written only with ``model: longitudinal`` (even at their defaults)."""
    if raw is None:
        return None
    kwargs = _section(Flight, raw, "flight")
    if "mass" not in kwargs:
        mass = _field("flight", "mass").metadata["range"].label
        raise _Invalid("flight.mass", "required key missing in a flight block", mass)
    if kwargs.get("model", _field("flight", "model").default) != "longitudinal":
        for name in (k for k in kwargs if k in LONGITUDINAL_KEYS):
            raise _Invalid(f"flight.{name}", "is used only by free flight", _LONGITUDINAL_TEXT.format(name=name))
    with _unfiled():
        return Flight(**kwargs)


def _objective(v: object) -> Objective | None:
    """``{maximize|minimize: METRIC}`` or None."""
    if v is None:
        return None
    v = _mapping(v, "objective", SENSES, "a mapping {maximize: METRIC} or {minimize: METRIC}")
    if len(v) != 1:
        raise _Invalid("objective", "must have exactly one key, maximize or minimize", ", ".join(SENSES))
    sense, metric = next(iter(v.items()))
    return Objective(metric=_choice(metric, f"objective.{sense}", OBJECTIVE_METRICS), sense=sense)


def _constraints(v: object) -> tuple[tuple[tuple[str, Bound], ...], bool]:
    """``{METRIC: {min|max|equal: number}, trim: bool}`` → ``(((metric, Bound), ...), trim)``."""
    out, trim = [], False
    for metric, raw in _mapping(v, "constraints", CONSTRAINT_KEYS).items():
        if metric == TRIM_KEY:
            trim = _check_trim_value(raw)
            continue
        path = f"constraints.{metric}"
        b = _mapping(raw, path, BOUND_KEYS, "a mapping with keys among min, max, equal")
        vals = {k: _number(x, f"{path}.{k}", _bound_text(metric)) for k, x in b.items()}
        out.append((metric, _check_bound(path, metric, vals)))
    return tuple(out), trim


def _parse(data: object, source: str = "", display_source: str = "") -> Problem:
    """Validate a loaded problem mapping (raises ``_Invalid``); ``source`` and ``display_source`` are
    stored in the result."""
    if not isinstance(data, dict):
        raise _Invalid("(file)", f"the top level must be a mapping, got {_show(data)}", _TOP_TEXT)
    for key, value in data.items():  # unknown top-level keys, with the nearest key (a level down too)
        if not isinstance(key, str) or key not in _TOP_KEYS:
            inner = list(value) if isinstance(value, dict) else []
            raise _Invalid(_key(key), _unknown_top_key(key, inner), ", ".join(_TOP_KEYS))
    if "name" not in data:
        raise _Invalid("name", "required key missing", "name: a name of letters, digits, '_' and '-'")
    name = _check_name(data["name"])
    description = _check_description(data.get("description"))
    kwargs = {s: _section(cls, data.get(s), s) for s, cls in _SECTIONS.items()}
    flight = _flight(data.get("flight"))
    _check_flight_model(flight)
    # keys of the other kinematics types: an error when written, even with their default value
    kind = kwargs["kinematics"].get("type", _field("kinematics", "type").default)
    _check_written(data.get("kinematics") or {}, kind)
    with _unfiled():  # rules between the fields of a section (wing.thickness <= wing.chord)
        sec = {s: cls(**kwargs[s]) for s, cls in _SECTIONS.items()}
    _check_models(sec["wing"], sec["structure"], sec["kinematics"])
    constraints, trim = _constraints(data.get("constraints"))
    _check_needs(sec["structure"], sec["kinematics"], flight, constraints)
    _check_trim(flight, trim, constraints)
    power_model = _choice(data.get("power_model", "net"), "power_model", POWER_MODELS)
    objective = _objective(data.get("objective"))
    _check_objective_needs(flight, objective)
    with _unfiled():
        return Problem(name=name, description=description, power_model=power_model, objective=objective,
                       constraints=constraints, trim=trim, flight=flight, source=source,
                       display_source=display_source, **sec)


def parse_problem(data: object, source: str, *, display_source: str = "") -> Problem:
    """Validate an already-loaded problem mapping; ``source`` names the file in errors.

    ``display_source``, if given, names the file in errors instead (``problems/NAME.yaml`` for a
    named problem) and is kept in :attr:`Problem.display_source`; ``source`` is kept in
    :attr:`Problem.source` either way.

    Raises
    ------
    ProblemError
        On the first problem found (the most specific key path).
    """
    with _filed(display_source or source):
        return _parse(data, source, display_source)
