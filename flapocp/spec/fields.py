"""How a schema field is declared, and the plain records a field may hold.

A field's ``metadata`` carries its rule (``kind`` and ``range``, ``lo``/``hi`` or ``choices``),
its SI ``unit`` (``""`` when dimensionless) and a one-line ``doc``; the helpers below build
such fields. :class:`Bounded` (a ``{min, max, guess}`` decision variable, alias :data:`Value`
with a fixed number) and :class:`FrozenMap` are plain records: the section holding one checks
it, since only there are the key path and the range known (:func:`_value_leaf`).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeAlias

from flapocp.spec.checks import _bounded, _Range, _ranged

__all__ = ["AERO_MODELS", "Choices", "FrozenMap", "Bounded", "Value"]


def _real(default: float, label: str, lo: float, hi: float, *, unit: str, doc: str, hashed_default: bool = True) -> Any:
    """A fixed float field (never a decision variable) in the interval ``label``.

    ``hashed_default=False``: a key added after problems were stored; at its default it is left
    out of ``Problem.to_dict`` so that their ``sha256`` (and stored references) stay valid.
    """
    return field(default=default, metadata={
        "kind": "float", "range": _Range(label, lo, hi), "unit": unit, "doc": doc, "hashed_default": hashed_default})


def _required_real(label: str, lo: float, hi: float, *, unit: str, doc: str) -> Any:
    """A fixed float field without a default (a required key of its section)."""
    return field(metadata={"kind": "float", "range": _Range(label, lo, hi), "unit": unit, "doc": doc})


def _value(default: float | None, label: str, lo: float, hi: float, *, unit: str, doc: str,
           hashed_default: bool = True) -> Any:
    """A :data:`Value` field: a number or a ``{min, max, guess}`` decision variable.

    ``default=None``: an optional key, absent (``None``) unless written; ``hashed_default``: as
    :func:`_real`.
    """
    return field(default=default, metadata={
        "kind": "value", "range": _Range(label, lo, hi), "unit": unit, "doc": doc, "optional": default is None,
        "hashed_default": hashed_default})


def _required_value(label: str, lo: float, hi: float, *, unit: str, doc: str) -> Any:
    """A :data:`Value` field without a default (a required key of its record)."""
    return field(metadata={"kind": "value", "range": _Range(label, lo, hi), "unit": unit, "doc": doc})


def _record(cls: type, *, optional: bool, doc: str) -> Any:
    """A nested mapping checked as the section dataclass ``cls`` (``flight.tail``): absent
    (``None``) by default when ``optional``, else all of ``cls``'s defaults. Left out of
    ``Problem.to_dict`` at its default."""
    default = {"default": None} if optional else {"default_factory": cls}
    return field(**default, metadata={"kind": "record", "cls": cls, "optional": optional, "unit": "", "doc": doc,
                                      "hashed_default": False})


def _int(default: int, lo: int = 0, hi: int = 0, choices: tuple[int, ...] = (), *,
         unit: str, doc: str, hashed_default: bool = True) -> Any:
    """An integer field, either in ``lo..hi`` or one of ``choices`` (``hashed_default``: as
    :func:`_real`)."""
    return field(default=default, metadata={
        "kind": "int", "lo": lo, "hi": hi, "choices": choices, "unit": unit, "doc": doc,
        "hashed_default": hashed_default})


def _bool(default: bool, *, unit: str = "", doc: str, hashed_default: bool = True) -> Any:
    """A true/false field (``hashed_default``: as :func:`_real`)."""
    return field(default=default, metadata={
        "kind": "bool", "unit": unit, "doc": doc, "hashed_default": hashed_default})


def _enum(default: str, *choices: str, unit: str = "", doc: str, hashed_default: bool = True) -> Any:
    """A string field taking one of ``choices`` (``hashed_default``: as :func:`_real`)."""
    return field(default=default, metadata={"kind": "enum", "choices": choices, "unit": unit, "doc": doc,
                                            "hashed_default": hashed_default})


class Choices(Sequence[str]):
    """The strings a field may take, open to registration: model/ adds the name of each aerodynamic
    model it registers (``flapocp.model.components.aero.register_aero_model``), so a new model is
    valid in a problem file without an edit of the schema."""

    __slots__ = ("_names",)

    def __init__(self, *names: str) -> None:
        self._names = list(names)

    def __getitem__(self, index):  # type: ignore[override]
        return self._names[index]

    def __len__(self) -> int:
        return len(self._names)

    def add(self, name: str) -> None:
        """Accept ``name`` from now on (idempotent)."""
        if name not in self._names:
            self._names.append(name)

    def discard(self, name: str) -> None:
        """Stop accepting ``name`` (a test's temporary model)."""
        if name in self._names:
            self._names.remove(name)


#: ``aero.model``: the built-in aerodynamic models, each the module ``flapocp.model.components.<name>``
#: (a new built-in adds its name here: the one registration line); ``register_aero_model`` adds any other.
AERO_MODELS = Choices("quasi_steady", "theodorsen", "finite_span")


def _registered_enum(default: str, choices: Choices, *, unit: str = "", doc: str) -> Any:
    """A string field taking one of the (registered) ``choices``."""
    return field(default=default, metadata={"kind": "enum", "choices": choices, "unit": unit, "doc": doc,
                                            "hashed_default": True})


def _options(*, unit: str = "", doc: str) -> Any:
    """A mapping of IPOPT options (a read-only :class:`FrozenMap`)."""
    return field(default_factory=FrozenMap, metadata={"kind": "options", "unit": unit, "doc": doc})


class FrozenMap(Mapping[str, Any]):
    """Read-only, hashable, picklable mapping (used for :attr:`Solver.ipopt`)."""

    __slots__ = ("_d",)

    def __init__(self, items: Mapping[str, Any] | Sequence[tuple[str, Any]] = ()) -> None:
        self._d = dict(items)

    def __getitem__(self, key: str) -> Any:
        return self._d[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._d)

    def __len__(self) -> int:
        return len(self._d)

    def __hash__(self) -> int:
        return hash(frozenset(self._d.items()))

    def __reduce__(self) -> tuple[type, tuple[dict[str, Any]]]:
        return (FrozenMap, (self._d,))

    def __repr__(self) -> str:
        return f"FrozenMap({self._d!r})"


@dataclass(frozen=True)
class Bounded:
    """A decision variable, written ``{min, max, guess}`` in a problem file.

    Checked (``min <= max``, ``guess`` in the box, both ends in the field's range) by the
    section holding it.
    """

    min: float = field(metadata={"unit": "", "doc": "Lower bound, in the field's unit."})
    max: float = field(metadata={"unit": "", "doc": "Upper bound, in the field's unit (min <= max)."})
    guess: float = field(metadata={"unit": "", "doc": (
        "Initial guess in [min, max], in the field's unit; the midpoint when the file omits it.")})


#: A numeric leaf that may be a decision variable: a fixed number or a :class:`Bounded`.
Value: TypeAlias = float | Bounded


def _plain_variable(v: Bounded) -> dict[str, float]:
    """A :class:`Bounded` as the mapping a file writes."""
    return {"min": v.min, "max": v.max, "guess": v.guess}


def _value_leaf(v: object, path: str, rng: _Range) -> Value:
    """A number in ``rng`` or a ``{min, max, guess}`` variable inside it (raises ``_Invalid``).

    A :class:`Bounded` is checked like the mapping it stands for; the result is canonical
    (floats; a variable as a :class:`Bounded`).
    """
    if isinstance(v, Bounded):
        v = _plain_variable(v)
    if isinstance(v, dict):
        return Bounded(*_bounded(v, path, rng))
    return _ranged(v, path, rng)
