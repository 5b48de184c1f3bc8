"""Problem files: YAML → frozen, fully validated dataclasses.

A problem file (``DESIGN.md`` §4) is read with :func:`yaml.safe_load`, ``--set`` overrides
are applied (:func:`apply_override`) and the result is validated into a :class:`Problem`
(:func:`parse_problem`). Every mistake (unknown key, wrong type, value outside its physical
range, ``min > max``, inconsistent sections) raises one :class:`SpecError` whose text is a
single line ``FILE: key.path: what is wrong (allowed: ...)``; no other exception escapes.

The per-field rules (kind, range, choices) live in the ``metadata`` of the dataclass fields
below, which drives one generic validator. Conventions:

* ``bool`` is never a number; integers are accepted for float fields, integral floats for
  integer fields; NaN and infinities are rejected.
* A string that reads as a decimal number (``"1e8"``, ``"1.0e8"``) is accepted in numeric
  fields. PyYAML follows YAML 1.1 and loads ``1e8`` and ``1.0e8`` as strings, so without this
  rule the natural way of writing a Young's modulus would fail.
* Only the fields typed :data:`Value` (listed in :data:`FREE_ALLOWED`) may be written as a
  decision variable ``{min, max, guess}``; ``guess`` defaults to the midpoint.
* A section, ``objective`` or ``constraints`` given as ``null`` means "absent" (defaults).
* A key repeated within one YAML mapping is an error (plain PyYAML keeps the last one).
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import numbers
import re
from collections.abc import Hashable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from math import pi
from pathlib import Path
from typing import Any, TypeAlias

import yaml

__all__ = [
    "SpecError", "Bounded", "Value", "Wing", "Structure", "Aero", "Kinematics", "Objective",
    "Bound", "Discretization", "Solver", "Problem", "METRICS", "OBJECTIVE_METRICS", "FREE_ALLOWED", "problems_dir",
    "problem_names", "resolve_problem", "load_problem", "parse_problem", "apply_override",
]

METRICS: tuple[str, ...] = (
    "mean_lift", "mean_thrust", "mean_drag", "net_thrust", "mean_power",
    "efficiency", "strouhal", "reduced_frequency", "peak_root_stress", "spectral_radius",
)
#: Metrics an objective may name: the cycle averages (peak root stress and spectral radius are
#: maxima over the cycle / the multipliers, bounded from above by constraints only).
OBJECTIVE_METRICS: tuple[str, ...] = METRICS[:-2]
#: Metrics that accept only an upper bound ``{max: r}`` with ``r > 0``.
UPPER_BOUND_METRICS: tuple[str, ...] = ("peak_root_stress", "spectral_radius")
FREE_ALLOWED: tuple[str, ...] = (
    "kinematics.frequency", "kinematics.flap_amplitude", "kinematics.heave_amplitude",
    "kinematics.pitch_mean", "kinematics.pitch_amplitude", "kinematics.phase",
    "structure.youngs_modulus", "aero.airspeed", "aero.air_density", "aero.stall_angle",
    "aero.lift_slope", "aero.cd0", "aero.cd_max", "aero.cm_ac",
)
POWER_MODELS: tuple[str, ...] = ("net", "positive", "absolute")
SENSES: tuple[str, ...] = ("maximize", "minimize")
BOUND_KEYS: tuple[str, ...] = ("min", "max", "equal")
VARIABLE_KEYS: tuple[str, ...] = ("min", "max", "guess")

_NAME_RE = re.compile(r"[A-Za-z0-9_-]+")
_OPTION_RE = re.compile(r"[a-z_0-9]+")
_NUMBER_RE = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_INT_RE = re.compile(r"[-+]?\d+")
_UNREADABLE = object()  # apply_override: VALUE is not YAML


class SpecError(Exception):
    """One-line validation error in a problem file.

    ``str(e) == f"{file}: {key_path}: {message} (allowed: {allowed})"``; the
    ``" (allowed: ...)"`` part is omitted when ``allowed`` is empty. File-level problems
    (unreadable, empty, not YAML, not a mapping) use ``key_path == "(file)"``.
    """

    def __init__(self, file: str, key_path: str, message: str, allowed: str = "") -> None:
        super().__init__(file, key_path, message, allowed)
        self.file, self.key_path, self.message, self.allowed = file, key_path, message, allowed

    def __str__(self) -> str:
        tail = f" (allowed: {self.allowed})" if self.allowed else ""
        return f"{self.file}: {self.key_path}: {self.message}{tail}"


class _Invalid(Exception):
    """Internal: a validation failure before the file name is attached."""

    def __init__(self, path: str, message: str, allowed: str = "") -> None:
        super().__init__(path, message, allowed)
        self.path, self.message, self.allowed = path, message, allowed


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


def _real(default: float, label: str, lo: float, hi: float) -> Any:
    """A fixed float field (never a decision variable)."""
    return field(default=default, metadata={"kind": "float", "range": _Range(label, lo, hi)})


def _value(default: float, label: str, lo: float, hi: float) -> Any:
    """A :data:`Value` field: a number or a ``{min, max, guess}`` decision variable."""
    return field(default=default, metadata={"kind": "value", "range": _Range(label, lo, hi)})


def _int(default: int, lo: int = 0, hi: int = 0, choices: tuple[int, ...] = ()) -> Any:
    """An integer field, either in ``lo..hi`` or one of ``choices``."""
    return field(default=default, metadata={"kind": "int", "lo": lo, "hi": hi, "choices": choices})


def _bool(default: bool) -> Any:
    """A true/false field."""
    return field(default=default, metadata={"kind": "bool"})


def _enum(default: str, *choices: str) -> Any:
    """A string field taking one of ``choices``."""
    return field(default=default, metadata={"kind": "enum", "choices": choices})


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
    """A decision variable, written ``{min, max, guess}`` in a problem file."""

    #: Lower bound, in the unit of the field.
    min: float
    #: Upper bound, in the unit of the field (``min <= max``).
    max: float
    #: Initial guess in ``[min, max]``; the midpoint when the file omits it.
    guess: float


#: A numeric leaf that may be a decision variable: a fixed number or a :class:`Bounded`.
Value: TypeAlias = float | Bounded


@dataclass(frozen=True)
class Wing:
    """Wing geometry and section material (fixed per model build)."""

    #: Semi-span b, flapping hinge to tip, m. Default 0.5, in (0, 20].
    semi_span: float = _real(0.5, "(0, 20]", 0.0, 20.0)
    #: Chord c, m. Default 0.12, in (0, 5].
    chord: float = _real(0.12, "(0, 5]", 0.0, 5.0)
    #: Pitch (elastic) axis, fraction of chord from the leading edge. Default 0.25, in [0, 1].
    pitch_axis: float = _real(0.25, "[0, 1]", 0.0, 1.0)
    #: Section mass centre, fraction of chord from the leading edge. Default 0.5, in [0, 1].
    mass_axis: float = _real(0.5, "[0, 1]", 0.0, 1.0)
    #: Thickness of the solid flat-plate section (sets EI, GJ, mass), m. Default 0.008, in (0, chord].
    thickness: float = _real(0.008, "(0, 5]", 0.0, 5.0)
    #: Smeared density of the section material, kg/m^3. Default 100, in [0, 1e5]; > 0 if flexible.
    density: float = _real(100.0, "[0, 1e5]", 0.0, 1e5)


@dataclass(frozen=True)
class Structure:
    """Structural model of the wing."""

    #: ``"rigid"`` or ``"flexible"`` (modal bending/torsion). Default ``"rigid"``.
    model: str = _enum("rigid", "rigid", "flexible")
    #: Number of bending modes (flexible model), integer 1..8. Default 4.
    bending_modes: int = _int(4, 1, 8)
    #: Number of torsion modes (flexible model), integer 0..4. Default 2.
    torsion_modes: int = _int(2, 0, 4)
    #: Young's modulus E, Pa. Default 1e8, in (0, 1e12]. May be a decision variable.
    youngs_modulus: Value = _value(1.0e8, "(0, 1e12]", 0.0, 1e12)
    #: Poisson's ratio (shear modulus G = E / (2 (1 + nu))). Default 0.3, in [0, 0.5).
    poisson_ratio: float = _real(0.3, "[0, 0.5)", 0.0, 0.5)
    #: Modal damping ratio zeta. Default 0.02, in [0, 1).
    damping_ratio: float = _real(0.02, "[0, 1)", 0.0, 1.0)


@dataclass(frozen=True)
class Aero:
    """Aerodynamic model and flight condition."""

    #: ``"quasi_steady"`` (the seed's) or ``"theodorsen"``. Default ``"quasi_steady"``.
    model: str = _enum("quasi_steady", "quasi_steady", "theodorsen")
    #: Air density rho, kg/m^3. Default 1.225, in [0, 100].
    air_density: Value = _value(1.225, "[0, 100]", 0.0, 100.0)
    #: Flight speed V, m/s. Default 6, in (0, 1000].
    airspeed: Value = _value(6.0, "(0, 1000]", 0.0, 1000.0)
    #: Stall angle of attack alpha_s, rad. Default 0.7, in (0, pi/2].
    stall_angle: Value = _value(0.7, "(0, pi/2]", 0.0, pi / 2)
    #: Lift-curve slope, 1/rad. Default 2 pi, in (0, 20].
    lift_slope: Value = _value(2 * pi, "(0, 20]", 0.0, 20.0)
    #: Zero-lift drag coefficient. Default 0.02, in [0, 10].
    cd0: Value = _value(0.02, "[0, 10]", 0.0, 10.0)
    #: Drag coefficient of the fully stalled plate. Default 1, in [0, 10].
    cd_max: Value = _value(1.0, "[0, 10]", 0.0, 10.0)
    #: Pitching-moment coefficient about the aerodynamic centre. Default 0, in [-1, 1].
    cm_ac: Value = _value(0.0, "[-1, 1]", -1.0, 1.0)
    #: Number of spanwise strips (Gauss points), integer 1..200. Default 10.
    strips: int = _int(10, 1, 200)
    #: Aerodynamic lag states per strip (theodorsen; accepted for any model), 2, 4, 6 or 8. Default 2.
    lag_states: int = _int(2, choices=(2, 4, 6, 8))


@dataclass(frozen=True)
class Kinematics:
    """Prescribed root motion: phi = phi_A sin(wt), theta = theta_0 + theta_A sin(wt + psi)."""

    #: ``"harmonic"`` (flapping about the root) or ``"heave"`` (2-D plunge). Default ``"harmonic"``.
    type: str = _enum("harmonic", "harmonic", "heave")
    #: Flapping frequency f, Hz. Default 4, in (0, 1000].
    frequency: Value = _value(4.0, "(0, 1000]", 0.0, 1000.0)
    #: Flap amplitude phi_A (harmonic), rad. Default 0.5, in [0, pi/2].
    flap_amplitude: Value = _value(0.5, "[0, pi/2]", 0.0, pi / 2)
    #: Heave amplitude h_A (heave), m. Default 0, in [0, 100].
    heave_amplitude: Value = _value(0.0, "[0, 100]", 0.0, 100.0)
    #: Mean feathering angle theta_0, rad. Default 0, in [-pi/2, pi/2].
    pitch_mean: Value = _value(0.0, "[-pi/2, pi/2]", -pi / 2, pi / 2)
    #: Feathering amplitude theta_A, rad. Default 0, in [0, pi/2].
    pitch_amplitude: Value = _value(0.0, "[0, pi/2]", 0.0, pi / 2)
    #: Phase psi by which pitch leads flap, rad. Default pi/2, in [-2pi, 2pi].
    phase: Value = _value(pi / 2, "[-2pi, 2pi]", -2 * pi, 2 * pi)


@dataclass(frozen=True)
class Objective:
    """What the optimiser maximises or minimises."""

    #: One of :data:`METRICS`.
    metric: str
    #: ``"maximize"`` or ``"minimize"``.
    sense: str

    @property
    def sign(self) -> float:
        """-1 to maximise, +1 to minimise: the optimum minimises ``sign * metric``."""
        return -1.0 if self.sense == "maximize" else 1.0


@dataclass(frozen=True)
class Bound:
    """A constraint on a metric: ``min``/``max`` (either or both) or ``equal`` alone."""

    #: Lower bound, in the metric's unit; None if absent.
    min: float | None = None
    #: Upper bound, in the metric's unit; None if absent.
    max: float | None = None
    #: Required value, in the metric's unit; None if absent (excludes min and max).
    equal: float | None = None


@dataclass(frozen=True)
class Discretization:
    """Direct-collocation transcription of one period."""

    #: Number of collocation intervals, integer 2..5000. Default 40.
    intervals: int = _int(40, 2, 5000)
    #: Collocation polynomial degree, integer 1..9. Default 3.
    degree: int = _int(3, 1, 9)
    #: Collocation points, ``"radau"`` (Radau IIA) or ``"legendre"``. Default ``"radau"``.
    scheme: str = _enum("radau", "radau", "legendre")
    #: Re-solve at 2N after every solve and report ``verification.refinement_change``. Default true.
    refinement_check: bool = _bool(True)
    #: Double N until the refinement change is below ``refinement_tolerance``. Default false.
    auto_refine: bool = _bool(False)
    #: Relative change (objective and worst variable) that counts as grid-converged, (0, 1). Default 1e-4.
    refinement_tolerance: float = _real(1e-4, "(0, 1)", 0.0, 1.0)


@dataclass(frozen=True)
class Solver:
    """NLP solver settings."""

    #: IPOPT options passed through (names ``[a-z_0-9]+``, scalar values; YAML booleans become
    #: IPOPT's "yes"/"no"); read-only. Default {}.
    ipopt: Mapping[str, str | int | float] = field(
        default_factory=FrozenMap, metadata={"kind": "options"})
    #: Number of multi-start solves, integer 1..1000. Default 1.
    starts: int = _int(1, 1, 1000)


_SECTIONS: dict[str, type] = {
    "wing": Wing, "structure": Structure, "aero": Aero, "kinematics": Kinematics,
    "discretization": Discretization, "solver": Solver,
}
_TOP_KEYS: tuple[str, ...] = (
    "name", "description", "wing", "structure", "aero", "kinematics", "power_model",
    "objective", "constraints", "discretization", "solver",
)


@dataclass(frozen=True)
class Problem:
    """A validated problem file."""

    #: Problem name (required), ``[A-Za-z0-9_-]+``.
    name: str
    #: One-line description shown by ``flapocp list``. Default "".
    description: str = ""
    #: Wing geometry and material. Default :class:`Wing` ().
    wing: Wing = field(default_factory=Wing)
    #: Structural model. Default :class:`Structure` ().
    structure: Structure = field(default_factory=Structure)
    #: Aerodynamic model and flight condition. Default :class:`Aero` ().
    aero: Aero = field(default_factory=Aero)
    #: Root kinematics. Default :class:`Kinematics` ().
    kinematics: Kinematics = field(default_factory=Kinematics)
    #: Power accounting: ``"net"``, ``"positive"`` (negative power not recovered) or
    #: ``"absolute"``. Default "net".
    power_model: str = "net"
    #: Objective; None for evaluate-only problems. Default None.
    objective: Objective | None = None
    #: ``(metric, Bound)`` pairs in file order. Default ().
    constraints: tuple[tuple[str, Bound], ...] = ()
    #: Collocation settings. Default :class:`Discretization` ().
    discretization: Discretization = field(default_factory=Discretization)
    #: Solver settings. Default :class:`Solver` ().
    solver: Solver = field(default_factory=Solver)
    #: Path of the problem file (for messages); not part of equality, hash or :meth:`sha256`.
    source: str = field(default="", compare=False)

    def free_variables(self) -> dict[str, Bounded]:
        """Decision variables, dotted path → :class:`Bounded`.

        Ordered by section (wing, structure, aero, kinematics, discretization, solver) and
        then by field order within the section, e.g. ``structure.youngs_modulus`` comes
        before ``aero.airspeed``, which comes before ``kinematics.frequency``.
        """
        return {f"{s}.{f.name}": v for s in _SECTIONS for f in fields(_SECTIONS[s])
                if isinstance(v := getattr(getattr(self, s), f.name), Bounded)}

    def value(self, path: str) -> float:
        """Numeric value of the leaf ``path``: the number, or the guess of a :class:`Bounded`.

        Raises ``KeyError`` if ``path`` is not a numeric leaf (e.g. ``"aero.model"``).
        """
        section, name = _numeric_leaf(path)
        v = getattr(getattr(self, section), name)
        return v.guess if isinstance(v, Bounded) else float(v)

    def with_values(self, values: Mapping[str, float]) -> Problem:
        """A copy with numeric leaves fixed to numbers (e.g. decision variables at an optimum).

        The result is re-validated; a value that misses a closed end of its field's range by
        a rounding error (1e-6 relative, as IPOPT's bound relaxation may produce) is moved
        onto it. Unknown or non-numeric path → ``KeyError``; invalid value → :class:`SpecError`.
        """
        data = self.to_dict()
        for path, v in values.items():
            section, name = _numeric_leaf(path)
            try:
                x = float(v)
            except (TypeError, ValueError, OverflowError):
                raise SpecError(self.source, path, f"must be a number, got {_show(v)}") from None
            rng = _field(section, name).metadata.get("range")
            data[section][name] = rng.snap(x) if rng is not None else x
        return parse_problem(data, self.source)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (a :class:`Bounded` as ``{min, max, guess}``); parses back to ``self``."""
        out: dict[str, Any] = {"name": self.name, "description": self.description}
        for s in ("wing", "structure", "aero", "kinematics"):
            out[s] = _section_dict(getattr(self, s))
        out["power_model"] = self.power_model
        if self.objective is not None:
            out["objective"] = {self.objective.sense: self.objective.metric}
        out["constraints"] = {m: {k: getattr(b, k) for k in BOUND_KEYS if getattr(b, k) is not None}
                              for m, b in self.constraints}
        for s in ("discretization", "solver"):
            out[s] = _section_dict(getattr(self, s))
        return out

    def sha256(self) -> str:
        """SHA-256 of the canonical JSON of :meth:`to_dict` (sorted keys; ``source`` excluded)."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _section_dict(obj: Any) -> dict[str, Any]:
    """Plain-data form of one section dataclass."""
    out: dict[str, Any] = {}
    for f in fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, Bounded):
            v = {"min": v.min, "max": v.max, "guess": v.guess}
        elif isinstance(v, Mapping):
            v = dict(v)
        out[f.name] = v
    return out


def _field(section: str, name: str) -> Any:
    """The dataclass field ``section.name`` (KeyError if unknown)."""
    for f in fields(_SECTIONS[section]):
        if f.name == name:
            return f
    raise KeyError(f"{section}.{name}")


def _numeric_leaf(path: str) -> tuple[str, str]:
    """Split ``"section.field"`` naming a numeric field; KeyError otherwise."""
    section, _, name = str(path).partition(".")
    if section not in _SECTIONS:
        raise KeyError(path)
    try:
        kind = _field(section, name).metadata["kind"]
    except KeyError:
        raise KeyError(path) from None
    if kind not in ("float", "value", "int"):
        raise KeyError(path)
    return section, name


# ---------------------------------------------------------------- validation helpers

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


def _fmt(x: float) -> str:
    """A number for messages: ``3`` rather than ``3.0``."""
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def _number(v: object, path: str) -> float:
    """A finite real number (numeric strings accepted, bool rejected)."""
    if isinstance(v, str) and _NUMBER_RE.fullmatch(v.strip()):
        v = float(v)
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise _Invalid(path, f"must be a number, got {_show(v)}")
    try:
        x = float(v)
    except (OverflowError, ValueError, TypeError):
        raise _Invalid(path, "must be finite") from None
    if not math.isfinite(x):
        raise _Invalid(path, "must be finite")
    return x


def _ranged(v: object, path: str, rng: _Range) -> float:
    """A finite number inside ``rng``."""
    x = _number(v, path)
    if x not in rng:
        raise _Invalid(path, f"must be in {rng.label}, got {_fmt(x)}", rng.label)
    return x


def _integer(v: object, path: str, meta: Mapping[str, Any]) -> int:
    """An integer in ``lo..hi`` or in ``choices`` (integral floats accepted)."""
    if isinstance(v, str) and _NUMBER_RE.fullmatch(v.strip()):
        v = float(v)
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise _Invalid(path, f"must be an integer, got {_show(v)}")
    if not isinstance(v, numbers.Integral):
        x = float(v)
        if not (math.isfinite(x) and x.is_integer()):
            raise _Invalid(path, f"must be an integer, got {_show(v)}")
        v = x
    n = int(v)
    if meta["choices"]:
        allowed = ", ".join(map(str, meta["choices"]))
        if n not in meta["choices"]:
            raise _Invalid(path, f"must be one of {allowed}, got {_show(n)}", allowed)
    elif not meta["lo"] <= n <= meta["hi"]:
        allowed = f"{meta['lo']}..{meta['hi']}"
        raise _Invalid(path, f"must be an integer in {allowed}, got {_show(n)}", allowed)
    return n


def _choice(v: object, path: str, choices: Sequence[str]) -> str:
    """One of the strings ``choices``."""
    if not isinstance(v, str) or v not in choices:
        raise _Invalid(path, f"unknown value {_show(v).split(' ', 1)[-1]}", ", ".join(choices))
    return v


def _mapping(v: object, path: str, allowed: Sequence[str], what: str = "a mapping") -> dict:
    """``v`` as a dict whose keys are all in ``allowed`` (``None`` → ``{}``)."""
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise _Invalid(path, f"must be {what}, got {_show(v)}", ", ".join(allowed))
    for k in v:
        if not isinstance(k, str) or k not in allowed:
            raise _Invalid(f"{path}.{_key(k)}" if path else _key(k), "unknown key", ", ".join(allowed))
    return v


def _bounded(v: dict, path: str, rng: _Range) -> Bounded:
    """A ``{min, max, guess}`` decision variable inside ``rng``."""
    _mapping(v, path, VARIABLE_KEYS)
    for k in ("min", "max"):
        if k not in v:
            raise _Invalid(f"{path}.{k}", "required key missing in a {min, max, guess} variable")
    lo, hi = _ranged(v["min"], f"{path}.min", rng), _ranged(v["max"], f"{path}.max", rng)
    if lo > hi:
        raise _Invalid(f"{path}.max", f"min ({_fmt(lo)}) > max ({_fmt(hi)})")
    guess = _ranged(v["guess"], f"{path}.guess", rng) if "guess" in v else 0.5 * (lo + hi)
    if not lo <= guess <= hi:
        box = f"[{_fmt(lo)}, {_fmt(hi)}]"
        raise _Invalid(f"{path}.guess", f"guess ({_fmt(guess)}) is outside {box}", box)
    return Bounded(lo, hi, guess)


def _ipopt(v: object, path: str) -> FrozenMap:
    """IPOPT options: names ``[a-z_0-9]+``, values finite scalars (numeric strings → numbers)."""
    if v is None:
        return FrozenMap()
    if not isinstance(v, dict):
        raise _Invalid(path, f"must be a mapping of IPOPT option names to values, got {_show(v)}")
    out: dict[str, str | int | float] = {}
    for k, x in v.items():
        kp = f"{path}.{_key(k)}"
        if not isinstance(k, str) or not _OPTION_RE.fullmatch(k):
            raise _Invalid(kp, "IPOPT option names are lower case", "[a-z_0-9]+")
        if isinstance(x, str) and _NUMBER_RE.fullmatch(x.strip()):
            try:
                x = int(x) if _INT_RE.fullmatch(x.strip()) else float(x)
            except ValueError:
                raise _Invalid(kp, "must be finite") from None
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
            raise _Invalid(kp, f"must be a string, number or boolean, got {_show(x)}")
        out[k] = x
    from flapocp.ipopt_check import check_ipopt_options

    rejected = check_ipopt_options(out)
    if rejected is not None:
        name, reason, allowed = rejected
        raise _Invalid(f"{path}.{name}", reason, allowed)
    return FrozenMap(out)


def _section(cls: type, raw: object, path: str) -> Any:
    """Validate one section mapping into its dataclass, driven by the field metadata."""
    flds = {f.name: f for f in fields(cls)}
    raw = _mapping(raw, path, tuple(flds))
    kwargs: dict[str, Any] = {}
    for name, v in raw.items():
        meta, kp = flds[name].metadata, f"{path}.{name}"
        kind = meta["kind"]
        if kind == "enum":
            kwargs[name] = _choice(v, kp, meta["choices"])
        elif kind == "bool":
            if not isinstance(v, bool):
                raise _Invalid(kp, f"must be true or false, got {_show(v)}", "true, false")
            kwargs[name] = v
        elif kind == "options":
            kwargs[name] = _ipopt(v, kp)
        elif isinstance(v, dict):
            if kind != "value":
                raise _Invalid(kp, "cannot be a decision variable", ", ".join(FREE_ALLOWED))
            kwargs[name] = _bounded(v, kp, meta["range"])
        elif kind == "int":
            kwargs[name] = _integer(v, kp, meta)
        else:
            kwargs[name] = _ranged(v, kp, meta["range"])
    return cls(**kwargs)


def _objective(v: object) -> Objective | None:
    """``{maximize|minimize: METRIC}`` or None."""
    if v is None:
        return None
    v = _mapping(v, "objective", SENSES, "a mapping {maximize: METRIC} or {minimize: METRIC}")
    if len(v) != 1:
        raise _Invalid("objective", "must have exactly one key, maximize or minimize", ", ".join(SENSES))
    sense, metric = next(iter(v.items()))
    return Objective(metric=_choice(metric, f"objective.{sense}", OBJECTIVE_METRICS), sense=sense)


def _constraints(v: object) -> tuple[tuple[str, Bound], ...]:
    """``{METRIC: {min|max|equal: number}}`` → ``((metric, Bound), ...)``."""
    out = []
    for metric, raw in _mapping(v, "constraints", METRICS).items():
        path = f"constraints.{metric}"
        b = _mapping(raw, path, BOUND_KEYS, "a mapping with keys among min, max, equal")
        if not b:
            raise _Invalid(path, "needs at least one of min, max, equal", ", ".join(BOUND_KEYS))
        vals = {k: _number(x, f"{path}.{k}") for k, x in b.items()}
        if "equal" in vals and len(vals) > 1:
            raise _Invalid(f"{path}.equal", "equal excludes min and max")
        if "min" in vals and "max" in vals and vals["min"] > vals["max"]:
            raise _Invalid(f"{path}.max", f"min ({_fmt(vals['min'])}) > max ({_fmt(vals['max'])})")
        if metric in UPPER_BOUND_METRICS:
            # a maximum over the cycle (pointwise rows, flapocp/ocp/interval_rows.py) or over the
            # Floquet multipliers (flapocp/ocp/stability_constraint.py) is bounded from above only:
            # a lower bound would ask for a peak somewhere, which is neither smooth nor sensible
            if set(vals) != {"max"}:
                key = next(k for k in vals if k != "max")
                raise _Invalid(f"{path}.{key}", "only an upper bound is supported", "max: a number > 0")
            if not vals["max"] > 0:
                raise _Invalid(f"{path}.max", f"must be > 0, got {_fmt(vals['max'])}", "(0, inf)")
        out.append((metric, Bound(**vals)))
    return tuple(out)


def _parse(data: object) -> Problem:
    """Validate a loaded problem mapping (raises :class:`_Invalid`)."""
    if not isinstance(data, dict):
        raise _Invalid("(file)", f"the top level must be a mapping, got {_show(data)}")
    _mapping(data, "", _TOP_KEYS)  # unknown top-level keys
    if "name" not in data:
        raise _Invalid("name", "required key missing")
    name = data["name"]
    if not isinstance(name, str) or not _NAME_RE.fullmatch(name):
        raise _Invalid("name", f"must be a name of letters, digits, '_' and '-', got {_show(name)}",
                       "[A-Za-z0-9_-]+")
    description = data.get("description")
    description = "" if description is None else description
    if not isinstance(description, str):
        raise _Invalid("description", f"must be a string, got {_show(description)}")
    if "\n" in description.strip():
        raise _Invalid("description", "must be one line")
    sec = {s: _section(cls, data.get(s), s) for s, cls in _SECTIONS.items()}
    wing, structure = sec["wing"], sec["structure"]
    if wing.thickness > wing.chord:
        raise _Invalid("wing.thickness", f"must be <= wing.chord ({_fmt(wing.chord)}), got "
                       f"{_fmt(wing.thickness)}", f"(0, {_fmt(wing.chord)}]")
    if structure.model == "flexible" and wing.density <= 0:
        raise _Invalid("wing.density", "must be > 0 for a flexible wing", "(0, 1e5]")
    if structure.model == "flexible" and sec["kinematics"].type == "heave":
        raise _Invalid("kinematics.type", "'heave' is the 2-D rigid validation case and needs "
                       "structure.model: rigid", "harmonic")
    constraints = _constraints(data.get("constraints"))
    if sec["kinematics"].type == "heave" and "peak_root_stress" in dict(constraints):
        raise _Invalid("constraints.peak_root_stress", "needs a wing flapping about its root "
                       "(the 2-D heave case has no root bending moment)", "kinematics.type: harmonic")
    return Problem(
        name=name, description=description.strip(),
        power_model=_choice(data.get("power_model", "net"), "power_model", POWER_MODELS),
        objective=_objective(data.get("objective")),
        constraints=constraints, **sec)


# ---------------------------------------------------------------- public functions

def parse_problem(data: object, source: str) -> Problem:
    """Validate an already-loaded problem mapping; ``source`` names the file in errors.

    Raises
    ------
    SpecError
        On the first problem found (the most specific key path).
    """
    try:
        return replace(_parse(data), source=source)
    except _Invalid as e:
        raise SpecError(source, e.path, e.message, e.allowed) from None


def problems_dir() -> Path:
    """The named-problem folder (inside the installed package, else the source checkout's)."""
    here = Path(__file__).resolve().parent
    shipped = here / "problems"
    return shipped if shipped.is_dir() else here.parent / "problems"


def problem_names() -> list[tuple[str, str]]:
    """``(name, description)`` of every ``problems_dir()/*.yaml`` not starting with ``_``, sorted.

    The description is read without full validation; an unreadable file gets
    ``"(invalid problem file)"``.
    """
    out = []
    for path in sorted(problems_dir().glob("*.yaml")):
        if path.name.startswith("_"):
            continue
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
            desc = data.get("description") or "" if isinstance(data, dict) else ""
            desc = desc.strip() if isinstance(desc, str) else ""
        except Exception:
            desc = "(invalid problem file)"
        out.append((path.stem, desc))
    return out


def resolve_problem(name_or_path: str) -> Path:
    """An existing file path, else the named problem ``problems_dir()/NAME.yaml``.

    Raises
    ------
    SpecError
        Neither exists (key path ``problem``; allowed: the named problems).
    """
    try:
        path = Path(name_or_path)
        if path.is_file():
            return path
    except (OSError, ValueError, TypeError):
        pass
    if isinstance(name_or_path, str) and _NAME_RE.fullmatch(name_or_path):
        named = problems_dir() / f"{name_or_path}.yaml"
        if named.is_file():
            return named
    raise SpecError(str(name_or_path), "problem", "no such problem file or named problem",
                    ", ".join(n for n, _ in problem_names()))


class _Loader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that rejects a key repeated within one mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set[object] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # `<<` merges may be overridden by explicit keys
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, Hashable) and key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {_key(key)!r}", key_node.start_mark)
            seen.add(key) if isinstance(key, Hashable) else None
        return super().construct_mapping(node, deep=deep)


def _safe_load(text: str) -> object:
    """``yaml.safe_load`` with duplicate keys rejected."""
    return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)


def _load_yaml(text: str, source: str) -> dict:
    """Parse YAML text into the top-level mapping (SpecError key path ``(file)``)."""
    try:
        data = _safe_load(text)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        what = " ".join(str(e.problem or e.context or "syntax error").split())
        raise SpecError(source, "(file)", f"not valid YAML: {what}{where}") from None
    except Exception as e:  # YAMLError, bad timestamps (ValueError), deep nesting, ...
        what = " ".join(str(e).split())[:200] or type(e).__name__
        raise SpecError(source, "(file)", f"not valid YAML: {what}") from None
    if data is None:
        raise SpecError(source, "(file)", "empty file")
    if not isinstance(data, dict):
        raise SpecError(source, "(file)", f"the top level must be a mapping, got {_show(data)}")
    return data


def load_problem(name_or_path: str, overrides: Sequence[str] = ()) -> Problem:
    """Read a problem file (name or path), apply ``--set`` overrides, validate.

    Raises
    ------
    SpecError
        For any problem: missing/unreadable file, bad YAML, bad override, invalid content.
    """
    path = resolve_problem(name_or_path)
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise SpecError(source, "(file)", "not UTF-8 text") from None
    except OSError as e:
        raise SpecError(source, "(file)", f"cannot read: {e.strerror or e}") from None
    data = _load_yaml(text, source)
    for assignment in overrides:
        data = apply_override(data, assignment, source)
    return parse_problem(data, source)


def apply_override(data: dict, assignment: str, source: str) -> dict:
    """Apply one ``--set KEY=VALUE`` to a loaded problem mapping; returns a new dict.

    VALUE is read as YAML (``5``, ``radau``, ``{min: 1, max: 8, guess: 4}``). Forms:

    * ``section.field=V`` sets a leaf; a ``{min, max, guess}`` leaf set to a number is fixed.
    * ``section.field.min=V`` (``max``, ``guess``) changes one bound of a decision variable;
      an existing guess is moved into the new ``[min, max]``.
    * ``objective.maximize=M`` replaces the objective; ``objective=null`` removes it.
    * ``constraints.M.min=V``: setting ``equal`` drops ``min``/``max`` and vice versa;
      ``constraints.M=null`` removes the constraint.
    * ``solver.ipopt.OPTION=V``; ``name=...`` and ``description=...`` take the raw text if
      it does not read as a YAML string.

    Missing sections are created. Only the key path is checked here; the value is
    validated by :func:`parse_problem`.
    """
    if not isinstance(assignment, str) or "=" not in assignment:
        raise SpecError(source, "--set", f"expected KEY=VALUE, got {_show(assignment)}")
    key, _, text = assignment.partition("=")
    parts = [p.strip() for p in key.split(".")]
    if not all(parts):
        raise SpecError(source, "--set", f"empty key in {key.strip()!r}", ", ".join(_TOP_KEYS))
    path = ".".join(map(_key, parts))
    try:
        value = _safe_load(text)
    except Exception:
        value = _UNREADABLE
    if parts[0] in ("name", "description") and not isinstance(value, str):
        value = text.strip()
    if value is _UNREADABLE:
        raise SpecError(source, path, f"--set: cannot read the value {text.strip()!r} as YAML")
    if not isinstance(data, dict):
        raise SpecError(source, "(file)", f"the top level must be a mapping, got {_show(data)}")
    out = copy.deepcopy(data)

    def fail(n: int, message: str, allowed: Sequence[str] = ()) -> SpecError:
        return SpecError(source, ".".join(map(_key, parts[:n])), f"--set: {message}", ", ".join(allowed))

    def child(parent: dict, n: int) -> dict:
        """The mapping at ``parts[n - 1]`` inside ``parent`` (created if missing)."""
        node = parent.get(parts[n - 1])
        if node is None:
            node = parent[parts[n - 1]] = {}
        if not isinstance(node, dict):
            raise fail(n, f"the file has {_show(node)} here, not a mapping")
        return node

    top = parts[0]
    if top not in _TOP_KEYS:
        raise fail(1, "unknown key", _TOP_KEYS)
    if len(parts) == 1:
        out[top] = value
        return out
    if top in _SECTIONS:
        names = [f.name for f in fields(_SECTIONS[top])]
        if parts[1] not in names:
            raise fail(2, "unknown key", names)
        sec = child(out, 1)
        kind = _field(top, parts[1]).metadata["kind"]
        if len(parts) == 2:
            sec[parts[1]] = value
        elif kind == "options" and len(parts) == 3:
            child(sec, 2)[parts[2]] = value
        elif kind in ("float", "int"):
            raise fail(2, "cannot be a decision variable", FREE_ALLOWED)
        elif kind in ("enum", "bool"):
            raise fail(3, f"{path.rsplit('.', 1)[0]} is a single value, it has no sub-keys")
        elif kind == "value" and parts[2] not in VARIABLE_KEYS:
            raise fail(3, "unknown key", VARIABLE_KEYS)
        elif len(parts) > 3:
            raise fail(4, "unknown key")
        elif not isinstance(sec.get(parts[1]), dict):
            raise fail(2, "is fixed (a number), not a {min, max, guess} variable; set it with "
                       f"{'.'.join(parts[:2])}={{min: ..., max: ..., guess: ...}}")
        else:
            var = sec[parts[1]]
            var[parts[2]] = value
            try:  # keep an existing guess inside bounds moved by --set
                lo, hi, guess = (_number(var[k], "") for k in VARIABLE_KEYS)
                if parts[2] != "guess" and lo <= hi:
                    var["guess"] = min(max(guess, lo), hi)
            except (_Invalid, KeyError):
                pass
        return out
    if top == "objective" and len(parts) == 2:
        if parts[1] not in SENSES:
            raise fail(2, "unknown key", SENSES)
        out["objective"] = {parts[1]: value}
        return out
    if top == "constraints" and len(parts) in (2, 3):
        if parts[1] not in METRICS:
            raise fail(2, "unknown key", METRICS)
        cons = child(out, 1)
        if len(parts) == 2:
            if value is None:
                cons.pop(parts[1], None)
            else:
                cons[parts[1]] = value
            return out
        if parts[2] not in BOUND_KEYS:
            raise fail(3, "unknown key", BOUND_KEYS)
        bound = child(cons, 2)
        for k in (("min", "max") if parts[2] == "equal" else ("equal",)):
            bound.pop(k, None)
        bound[parts[2]] = value
        return out
    raise fail(2, f"{top} has no key {parts[1]!r}")
