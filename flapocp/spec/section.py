"""The checked section: the mixin every section dataclass of :mod:`flapocp.spec.schema` derives
from, and the one generic validator that applies a field's rule (its ``kind``, ``range`` or
``choices`` in the dataclass ``metadata``), for the parser and in ``__post_init__`` alike.

Also here: :data:`FREE_ALLOWED`, the numeric leaves that may be decision variables, which the
validator names when a leaf that may not be one is given as ``{min, max, guess}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, Field, fields
from typing import Any, ClassVar

from flapocp.spec.checks import _choice, _integer, _ipopt, _mapping, _ranged, _show
from flapocp.spec.errors import PYTHON_SOURCE, _filed, _Invalid, _unfiled
from flapocp.spec.fields import Bounded, FrozenMap, _value_leaf
from flapocp.spec.free_kinematics import _FOURIER_TEXT, FOURIER_PATHS, _check_limits, _check_series, _check_trajectory

#: The numeric leaves that may be decision variables ``{min, max, guess}``.
FREE_ALLOWED: tuple[str, ...] = (
    "kinematics.frequency", "kinematics.flap_amplitude", "kinematics.heave_amplitude",
    "kinematics.pitch_mean", "kinematics.pitch_amplitude", "kinematics.phase",
    "structure.youngs_modulus", "aero.airspeed", "aero.air_density", "aero.stall_angle",
    "aero.lift_slope", "aero.cd0", "aero.cd_max", "aero.cm_ac", "wing.thickness",
    # free flight (flight.model: longitudinal): the body's inertia, the hinge and the tail
    "flight.pitch_inertia", "flight.wing_root.x", "flight.wing_root.z", "flight.tail.area",
    "flight.tail.aspect_ratio", "flight.tail.x", "flight.tail.z", "flight.tail.incidence", "flight.tail.cd0",
    "flight.tail.lift_slope", *FOURIER_PATHS,
)
#: :data:`FREE_ALLOWED` in words (the Fourier coefficients as patterns), for messages.
_FREE_TEXT = ", ".join(FREE_ALLOWED[:-len(FOURIER_PATHS)]) + ", " + _FOURIER_TEXT


def _check_field(f: Field, v: object, path: str) -> Any:
    """``v`` validated by the rule of field ``f`` and in canonical form (raises ``_Invalid``)."""
    meta = f.metadata
    kind = meta["kind"]
    if kind == "enum":
        return _choice(v, path, meta["choices"])
    if kind == "bool":
        if not isinstance(v, bool):
            raise _Invalid(path, f"must be true or false, got {_show(v)}", "true, false")
        return v
    if kind == "options":
        return FrozenMap(_ipopt(v, path))
    if kind == "series":
        return _check_series(v, path, meta["mean"])
    if kind == "limits":
        return _check_limits(v, path)
    if kind == "trajectory":
        return _check_trajectory(v, path)
    if kind == "record":
        return _check_record(v, path, meta)
    if kind == "value":
        return None if v is None and meta.get("optional") else _value_leaf(v, path, meta["range"])
    if isinstance(v, (dict, Bounded)):
        raise _Invalid(path, "cannot be a decision variable", _FREE_TEXT)
    if kind == "int":
        return _integer(v, path, meta)
    return _ranged(v, path, meta["range"])


def _required(f: Field) -> bool:
    """Whether a field has no default (a required key)."""
    return f.default is MISSING and f.default_factory is MISSING


def _check_record(v: object, path: str, meta: Mapping[str, Any]) -> Any:
    """A nested record (``flight.tail``): an instance of ``meta["cls"]``, or a mapping of its keys
    (checked in order, required keys present), or None when optional (raises ``_Invalid``)."""
    cls = meta["cls"]
    if v is None and meta["optional"]:
        return None
    if isinstance(v, cls):
        return v
    flds = {f.name: f for f in fields(cls)}
    raw = _mapping(v, path, tuple(flds))
    kwargs = {name: _check_field(flds[name], x, f"{path}.{name}") for name, x in raw.items()}
    for f in flds.values():
        if _required(f) and f.name not in kwargs:
            raise _Invalid(f"{path}.{f.name}", f"required key missing in {path}", f.metadata["range"].label)
    with _unfiled():
        return cls(**kwargs)


class _Section:
    """Mixin of the section dataclasses: every field is checked on construction."""

    #: The section's key in a problem file (first part of the key paths in errors).
    key: ClassVar[str] = ""

    def __post_init__(self) -> None:
        """Validate and canonicalise every field, then the rules between fields.

        Raises
        ------
        ProblemError
            File ``<python>``, key path ``section.field``, the YAML path's message.
        """
        with _filed(PYTHON_SOURCE):
            for f in fields(self):  # type: ignore[arg-type]
                v = _check_field(f, getattr(self, f.name), f"{self.key}.{f.name}")
                object.__setattr__(self, f.name, v)
            self._check()

    def _check(self) -> None:
        """Rules between fields of the section (raises ``_Invalid``); none by default."""
