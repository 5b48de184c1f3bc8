"""Numeric leaves of a problem by dotted path, and sections as plain data.

``section.field`` names a field of a section, ``section.record.field`` one of a nested record
(``flight.tail.area``, ``flight.wing_root.x``); :class:`~flapocp.spec.problem.Problem`'s
``value``, ``with_values``, ``free_variables`` and ``to_dict`` read and write them through these
helpers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, fields, replace
from typing import Any

from flapocp.spec.fields import _plain_variable
from flapocp.spec.schema import _ALL_SECTIONS, Bounded, _field, _Section

__all__: list[str] = []


def _section_dict(obj: Any, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    """Plain-data form of one section dataclass (fields ``skip`` left out)."""
    out: dict[str, Any] = {}
    for f in fields(obj):
        if f.name in skip:
            continue
        v = getattr(obj, f.name)
        default = f.default_factory() if f.default_factory is not MISSING else f.default
        if not f.metadata.get("hashed_default", True) and v == default:
            continue
        if v is None and f.metadata.get("optional"):
            continue
        if isinstance(v, Bounded):
            v = _plain_variable(v)
        elif isinstance(v, _Section):
            v = _section_dict(v)
        elif isinstance(v, Mapping):
            v = dict(v)
        out[f.name] = v
    return out


def _numeric_leaf(path: str) -> tuple[str, str]:
    """Split ``"section.field"`` (or ``"section.record.field"``) naming a numeric field; KeyError otherwise."""
    section, _, name = str(path).partition(".")
    if section not in _ALL_SECTIONS:
        raise KeyError(path)
    try:
        kind = _field(section, name).metadata["kind"]
    except KeyError:
        raise KeyError(path) from None
    if kind not in ("float", "value", "int"):
        raise KeyError(path)
    return section, name


def _dotted(obj: Any, name: str) -> Any:
    """``obj.a.b`` for ``name == "a.b"`` (None when a record on the way is absent)."""
    for part in name.split("."):
        if obj is None:
            return None
        obj = getattr(obj, part)
    return obj


def _record_variables(section: str, obj: Any) -> dict[str, Bounded]:
    """The decision variables of a section with nested records, ``flight.tail.area`` style, in field order."""
    out: dict[str, Bounded] = {}
    for f in fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, Bounded):
            out[f"{section}.{f.name}"] = v
        elif isinstance(v, _Section):
            out |= _record_variables(f"{section}.{f.name}", v)
    return out


def _with_records(section: Any, changes: Mapping[str, Any]) -> dict[str, Any]:
    """``changes`` of a section with ``record.field`` keys gathered into new records (``replace``)."""
    out: dict[str, Any] = {k: v for k, v in changes.items() if "." not in k}
    nested: dict[str, dict[str, Any]] = {}
    for key, v in changes.items():
        if "." in key:
            record, name = key.split(".", 1)
            nested.setdefault(record, {})[name] = v
    for record, values in nested.items():
        out[record] = replace(getattr(section, record), **values)
    return out
