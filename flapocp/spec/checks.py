"""Value-level validators of problem files: numbers, ranges, integers, choices, mappings,
``{min, max, guess}`` variables and IPOPT options.

Each validator takes a raw value and its key path and returns the value in canonical form, or
raises :class:`~flapocp.spec.errors._Invalid`. Nothing here knows the schema's dataclasses.

* ``bool`` is never a number; integers are accepted for float fields, integral floats for
  integer fields; NaN and infinities are rejected.
* A string that reads as a decimal number (``"1e8"``, ``"1.0e8"``) is accepted in numeric
  fields: PyYAML follows YAML 1.1 and loads ``1e8`` and ``1.0e8`` as strings.
"""

from __future__ import annotations

import difflib
import math
import numbers
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from flapocp.ipopt_check import check_ipopt_options
from flapocp.spec.errors import _Invalid

#: The keys of a decision variable ``{min, max, guess}``.
VARIABLE_KEYS: tuple[str, ...] = ("min", "max", "guess")

_NAME_RE = re.compile(r"[A-Za-z0-9_-]+")
_OPTION_RE = re.compile(r"[a-z_0-9]+")
_NUMBER_RE = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_INT_RE = re.compile(r"[-+]?\d+")


@dataclass(frozen=True)
class _Range:
    """Real interval; ``label`` such as ``"(0, pi/2]"`` also gives open/closed ends."""

    label: str
    lo: float
    hi: float

    def __contains__(self, x: float) -> bool:
        lo_ok = x > self.lo if self.label[0] == "(" else x >= self.lo
        hi_ok = x < self.hi if self.label[-1] == ")" else x <= self.hi
        return lo_ok and hi_ok

    def snap(self, x: float) -> float:
        """Move ``x`` onto a closed end it misses by a rounding error (1e-6 relative)."""
        for end, closed in ((self.lo, self.label[0] == "["), (self.hi, self.label[-1] == "]")):
            if closed and abs(x - end) <= 1e-6 * max(1.0, abs(end)):
                return end if x not in self else x
        return x


def _show(v: object) -> str:
    """Short one-line description of a value for messages, e.g. ``string 'abc'``."""
    kinds = {str: "string", bool: "boolean", dict: "mapping", list: "list", type(None): "null"}
    kind = kinds.get(type(v), type(v).__name__)
    if v is None:
        return kind
    try:
        text = repr(v)
    except Exception:  # e.g. an int too long to print
        text = "..."
    return f"{kind} {text[:40] + '...' if len(text) > 43 else text}"


def _key(k: object) -> str:
    """A mapping key as it appears in a key path."""
    text = k if isinstance(k, str) else _show(k).split(" ", 1)[-1]
    text = text if text.isprintable() else repr(text)
    return text[:40] + "..." if len(text) > 43 else text


def _did_you_mean(word: object, candidates: Sequence[str]) -> str:
    """``", did you mean 'semi_span'?"`` for the candidate nearest ``word`` (difflib's ratio >= 0.6),
    else ``""``."""
    if not isinstance(word, str):
        return ""
    close = difflib.get_close_matches(word, [c for c in candidates if isinstance(c, str)], n=1)
    return f", did you mean {close[0]!r}?" if close else ""


def _unknown_key(key: object, allowed: Sequence[str]) -> str:
    """The message of an unknown key: ``unknown key`` and the nearest valid key at that level."""
    return "unknown key" + _did_you_mean(key, allowed)


def _fmt(x: float) -> str:
    """A number for messages: ``3`` rather than ``3.0``."""
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def _number(v: object, path: str, allowed: str = "a finite number") -> float:
    """A finite real number (numeric strings accepted, bool rejected); ``allowed`` is the tail of
    the errors (the field's range, where the caller knows it)."""
    if isinstance(v, str) and _NUMBER_RE.fullmatch(v.strip()):
        v = float(v)
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise _Invalid(path, f"must be a number, got {_show(v)}", allowed)
    try:
        x = float(v)
    except (OverflowError, ValueError, TypeError):
        raise _Invalid(path, "must be finite", allowed) from None
    if not math.isfinite(x):
        raise _Invalid(path, "must be finite", allowed)
    return x


def _ranged(v: object, path: str, rng: _Range) -> float:
    """A finite number inside ``rng``."""
    x = _number(v, path, f"a number in {rng.label}")
    if x not in rng:
        raise _Invalid(path, f"must be in {rng.label}, got {_fmt(x)}", rng.label)
    return x


def _integer(v: object, path: str, meta: Mapping[str, Any]) -> int:
    """An integer in ``meta["lo"]..meta["hi"]`` or in ``meta["choices"]`` (integral floats accepted)."""
    allowed = ", ".join(map(str, meta["choices"])) if meta["choices"] else f"{meta['lo']}..{meta['hi']}"
    if isinstance(v, str) and _NUMBER_RE.fullmatch(v.strip()):
        v = float(v)
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise _Invalid(path, f"must be an integer, got {_show(v)}", allowed)
    if not isinstance(v, numbers.Integral):
        x = float(v)
        if not (math.isfinite(x) and x.is_integer()):
            raise _Invalid(path, f"must be an integer, got {_show(v)}", allowed)
        v = x
    n = int(v)
    if meta["choices"]:
        if n not in meta["choices"]:
            raise _Invalid(path, f"must be one of {allowed}, got {_show(n)}", allowed)
    elif not meta["lo"] <= n <= meta["hi"]:
        raise _Invalid(path, f"must be an integer in {allowed}, got {_show(n)}", allowed)
    return n


def _choice(v: object, path: str, choices: Sequence[str]) -> str:
    """One of the strings ``choices``."""
    if not isinstance(v, str) or v not in choices:
        raise _Invalid(path, f"unknown value {_show(v).split(' ', 1)[-1]}{_did_you_mean(v, choices)}",
                       ", ".join(choices))
    return v


def _mapping(v: object, path: str, allowed: Sequence[str], what: str = "a mapping") -> dict:
    """``v`` as a dict whose keys are all in ``allowed`` (``None`` → ``{}``)."""
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise _Invalid(path, f"must be {what}, got {_show(v)}", ", ".join(allowed))
    for k in v:
        if not isinstance(k, str) or k not in allowed:
            raise _Invalid(f"{path}.{_key(k)}" if path else _key(k), _unknown_key(k, allowed), ", ".join(allowed))
    return v


def _bounded(v: dict, path: str, rng: _Range) -> tuple[float, float, float]:
    """A ``{min, max, guess}`` decision variable inside ``rng`` as ``(min, max, guess)``.

    ``guess`` defaults to the midpoint.
    """
    _mapping(v, path, VARIABLE_KEYS)
    for k in ("min", "max"):
        if k not in v:
            raise _Invalid(f"{path}.{k}", "required key missing in a {min, max, guess} variable",
                           f"{{min: a, max: b, guess: g}} with a <= g <= b in {rng.label} (guess optional)")
    lo, hi = _ranged(v["min"], f"{path}.min", rng), _ranged(v["max"], f"{path}.max", rng)
    if lo > hi:
        raise _Invalid(f"{path}.max", f"min ({_fmt(lo)}) > max ({_fmt(hi)})", f"max >= min ({_fmt(lo)}), in {rng.label}")
    guess = _ranged(v["guess"], f"{path}.guess", rng) if "guess" in v else 0.5 * (lo + hi)
    if not lo <= guess <= hi:
        box = f"[{_fmt(lo)}, {_fmt(hi)}]"
        raise _Invalid(f"{path}.guess", f"guess ({_fmt(guess)}) is outside {box}", box)
    return lo, hi, guess


def _ipopt(v: object, path: str) -> dict[str, str | int | float]:
    """IPOPT options: names ``[a-z_0-9]+``, values finite scalars (numeric strings → numbers).

    YAML booleans become IPOPT's ``"yes"``/``"no"``; IPOPT itself then checks every option
    (:func:`flapocp.ipopt_check.check_ipopt_options`).
    """
    if v is None:
        return {}
    if not isinstance(v, Mapping):
        raise _Invalid(path, f"must be a mapping of IPOPT option names to values, got {_show(v)}",
                       "a mapping {OPTION: VALUE}, e.g. {tol: 1.0e-8, max_iter: 500}")
    out: dict[str, str | int | float] = {}
    for k, x in v.items():
        kp = f"{path}.{_key(k)}"
        if not isinstance(k, str) or not _OPTION_RE.fullmatch(k):
            raise _Invalid(kp, "IPOPT option names are lower case", "[a-z_0-9]+")
        if isinstance(x, str) and _NUMBER_RE.fullmatch(x.strip()):
            try:
                x = int(x) if _INT_RE.fullmatch(x.strip()) else float(x)
            except ValueError:
                raise _Invalid(kp, "must be finite", "a finite number") from None
        if isinstance(x, numbers.Integral) and not isinstance(x, bool):
            x = int(x)
            if abs(x) >= 2**31:
                raise _Invalid(kp, "integer out of range for IPOPT", "|n| < 2**31")
        elif isinstance(x, numbers.Real) and not isinstance(x, bool):
            x = _number(x, kp)
        elif isinstance(x, bool):
            # YAML reads IPOPT's yes/no values as booleans; IPOPT has no boolean options
            x = "yes" if x else "no"
        elif not isinstance(x, str):
            raise _Invalid(kp, f"must be a string, number or boolean, got {_show(x)}", "a string, number or boolean")
        out[k] = x
    rejected = check_ipopt_options(out)
    if rejected is not None:
        name, reason, allowed = rejected
        raise _Invalid(f"{path}.{name}", reason, allowed)
    return out
