"""The whole problem: :class:`Problem`, the top-level keys and the rules across sections.

A :class:`Problem` checks on construction (and so on :func:`dataclasses.replace`) its name,
description, power model, objective and constraints, and the rules that tie sections together
(a flexible wing needs a density and a wing flapping about its root, harmonic or free;
``peak_root_stress`` needs a root, the tip metrics a flexible wing, the flight metrics and
``constraints.trim`` a ``flight`` block; trim excludes constraints on the metrics it fixes).
Besides the section fields, the Fourier coefficients of free kinematics
(:data:`~flapocp.spec.free_kinematics.FOURIER_PATHS`) are numeric leaves of
:meth:`Problem.value`, :meth:`Problem.with_values` and :meth:`Problem.free_variables`.
Its errors name :attr:`Problem.error_file`: :attr:`Problem.display_source` (``problems/NAME.yaml``
for a named problem), else :attr:`Problem.source`, else ``<python>``. The sections check
themselves (:mod:`flapocp.spec.schema`).
"""

from __future__ import annotations

import difflib
import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any

from flapocp.spec.checks import _NAME_RE, _choice, _key, _number, _show, _unknown_key
from flapocp.spec.errors import PYTHON_SOURCE, ProblemError, _filed, _Invalid, _unfiled
from flapocp.spec.leaves import _dotted, _numeric_leaf, _record_variables, _section_dict, _with_records
from flapocp.spec.free_kinematics import (
    _FOURIER_INDEX, _FREE_ONLY, _HARMONIC_ONLY, FOURIER_PATHS, _entry, _limits_dict, _series_dict,
    _with_entries,
)
from flapocp.spec.schema import (
    _ALL_SECTIONS, _SECTIONS, BOUND_KEYS, FLEXIBLE_METRICS, FLIGHT_METRICS, LONGITUDINAL_METRICS, METRIC_UNITS,
    METRICS, POWER_MODELS, SENSES, TRIM_METRICS, Aero, Bound, Bounded, Discretization, Flight, Kinematics,
    Objective, Solver, Structure, Wing, _check_bound, _check_field, _check_objective, _field,
)

__all__ = ["Problem", "TRIM_KEY", "CONSTRAINT_KEYS"]

#: The key of ``constraints: {trim: true}`` (trimmed level flight; :attr:`Problem.trim`).
TRIM_KEY = "trim"
#: The keys of the ``constraints`` mapping: the metrics, then :data:`TRIM_KEY`.
CONSTRAINT_KEYS: tuple[str, ...] = (*METRICS, TRIM_KEY)
#: The metrics measured at the wing root or tip: they need a wing flapping about its root.
_FLAPPING_METRICS: tuple[str, ...] = ("peak_root_stress", *FLEXIBLE_METRICS)
_FLIGHT_TEXT = "a flight block {mass, gravity, body_drag_area}"
#: Whether ``flight.model: longitudinal`` may be flown: True since the body model (docs/theory.md §11.1)
#: "Free flight" exists (issue 28; what it does not take yet, ``model.dynamics`` refuses at its key);
#: its keys are checked either way.
LONGITUDINAL_AVAILABLE = True
_PAIRS_TEXT = "(metric, Bound) pairs, or a mapping {metric: Bound}"


def _bound_text(metric: str) -> str:
    """What a constraint's bound on ``metric`` takes, for the tail of its errors."""
    unit = METRIC_UNITS.get(metric, "")
    return f"a number ({unit})" if unit else "a number (dimensionless)"


def _top(kind: str, doc: str, unit: str = "", **rule: Any) -> dict[str, Any]:
    """The metadata of a top-level :class:`Problem` field."""
    return {"kind": kind, "unit": unit, "doc": doc, **rule}


# ---------------------------------------------------------------- rules across sections

def _check_name(v: object) -> str:
    """A problem name ``[A-Za-z0-9_-]+``."""
    if not isinstance(v, str) or not _NAME_RE.fullmatch(v):
        raise _Invalid("name", f"must be a name of letters, digits, '_' and '-', got {_show(v)}",
                       "[A-Za-z0-9_-]+")
    return v


def _check_description(v: object) -> str:
    """A one-line description, stripped (``None`` → ``""``)."""
    v = "" if v is None else v
    if not isinstance(v, str):
        raise _Invalid("description", f"must be a string, got {_show(v)}", "one line of text")
    if "\n" in v.strip():
        raise _Invalid("description", "must be one line", "one line of text")
    return v.strip()


def _check_models(wing: Wing, structure: Structure, kinematics: Kinematics) -> None:
    """A flexible wing needs ``density > 0`` and a wing flapping about its root (not heave)."""
    if structure.model == "flexible" and wing.density <= 0:
        raise _Invalid("wing.density", "must be > 0 for a flexible wing", "(0, 1e5]")
    if structure.model == "flexible" and kinematics.type == "heave":
        raise _Invalid("kinematics.type", "'heave' is the 2-D rigid validation case and needs "
                       "structure.model: rigid", "harmonic, free")
    _check_used(structure, kinematics)


#: Decision variables the model would ignore: (path, when it is ignored, what uses it).
_IGNORED_WHEN = (
    ("structure.youngs_modulus", lambda s, k: s.model == "rigid",
     "a rigid wing has no stiffness, so a free Young's modulus changes nothing", "structure.model: flexible, or a number"),
    ("kinematics.flap_amplitude", lambda s, k: k.type == "heave",
     "the 2-D heave case has no flap angle", "kinematics.type: harmonic, or a number"),
    ("kinematics.heave_amplitude", lambda s, k: k.type != "heave",
     "only the 2-D heave case plunges", "kinematics.type: heave, or a number"),
)


def _check_used(structure: Structure, kinematics: Kinematics) -> None:
    """A decision variable must change the model: one it ignores would be reported as optimised."""
    sections = {"structure": structure, "kinematics": kinematics}
    for path, ignored, why, allowed in _IGNORED_WHEN:
        section, name = path.split(".")
        if isinstance(getattr(sections[section], name), Bounded) and ignored(structure, kinematics):
            raise _Invalid(path, f"is a decision variable the model ignores: {why}", allowed)


def _check_needs(structure: Structure, kinematics: Kinematics, flight: Flight | None,
                 constraints: Sequence[tuple[str, Bound]]) -> None:
    """What a constrained metric needs, in constraint order.

    The tip metrics (:data:`~flapocp.spec.schema.FLEXIBLE_METRICS`) a flexible wing;
    ``peak_root_stress`` and the tip metrics a wing flapping about its root; the flight metrics
    (:data:`~flapocp.spec.schema.FLIGHT_METRICS`) a ``flight`` block.
    """
    for metric, _ in constraints:
        path = f"constraints.{metric}"
        if metric in FLEXIBLE_METRICS and structure.model != "flexible":
            raise _Invalid(path, "needs an elastic wing (a rigid wing has no elastic tip deflection "
                           "or twist)", "structure.model: flexible")
        if metric in _FLAPPING_METRICS and kinematics.type == "heave":
            raise _Invalid(path, "needs a wing flapping about its root (the 2-D heave case has no "
                           "root or tip)", "kinematics.type: harmonic or free")
        if metric in FLIGHT_METRICS and flight is None:
            raise _Invalid(path, "needs the flight block (the bird's mass, gravity and body drag area)",
                           _FLIGHT_TEXT)
        if metric in LONGITUDINAL_METRICS and (flight is None or flight.model != "longitudinal"):
            raise _Invalid(path, "needs free flight (the body's own motion)", "flight.model: longitudinal")


def _check_flight_model(flight: Flight | None) -> None:
    """``flight.model: longitudinal`` is refused while :data:`LONGITUDINAL_AVAILABLE` is False: no
    problem is flown with a body model that is not there."""
    if flight is not None and flight.model == "longitudinal" and not LONGITUDINAL_AVAILABLE:
        raise _Invalid("flight.model", "longitudinal (free flight) is not yet available: the body model "
                       "of DESIGN.md §2 is not built", "trim")


def _check_collocated(kinematics: Kinematics, grid: Discretization, constraints: Sequence[tuple[str, Bound]]) -> None:
    """A collocated trajectory has one node per interval; Radau of degree >= 2 (it integrates the
    piecewise-quadratic angles exactly and has a point at each interval's end, so the rate limits
    hold everywhere); its prescribed angle states have no Floquet meaning, so the spectral-radius
    constraint is not available with it."""
    if kinematics.type != "free" or kinematics.representation != "collocated":
        return
    if grid.scheme != "radau" or grid.degree < 2:
        key = "discretization.scheme" if grid.scheme != "radau" else "discretization.degree"
        raise _Invalid(key, f"kinematics.representation: collocated needs Radau collocation of degree >= 2, got "
                       f"{grid.scheme} of degree {grid.degree}", "scheme: radau, degree >= 2")
    intervals = grid.intervals
    nodes = kinematics.trajectory.nodes
    if nodes and nodes != intervals:
        raise _Invalid("kinematics.trajectory", f"has {nodes} nodes, discretization.intervals is {intervals}",
                       f"{intervals} entries per list (one per interval)")
    for metric, _ in constraints:
        if metric == "spectral_radius":
            raise _Invalid("constraints.spectral_radius", "is not available with kinematics.representation: "
                           "collocated (the multipliers are reported, not constrained)",
                           "kinematics.representation: fourier")


def _check_trim_value(v: object) -> bool:
    """``constraints.trim`` is a boolean."""
    if not isinstance(v, bool):
        raise _Invalid(f"constraints.{TRIM_KEY}", f"must be true or false, got {_show(v)}", "true, false")
    return v


def _check_trim(flight: Flight | None, trim: bool, constraints: Sequence[tuple[str, Bound]]) -> None:
    """``trim: true`` needs a flight block and excludes constraints on the metrics it fixes."""
    if not trim:
        return
    if flight is None:
        raise _Invalid(f"constraints.{TRIM_KEY}", "trimmed level flight needs the flight block (the "
                       "mass sets the lift, the body drag area the thrust)", _FLIGHT_TEXT)
    if flight.model == "longitudinal":
        raise _Invalid(f"constraints.{TRIM_KEY}", "balances cycle means (flight.model: trim); free flight is "
                       "trimmed by its own orbit", "constraints {climb_rate: {equal: 0}, flight_speed: {equal: V}}")
    for metric, _ in constraints:
        if metric in TRIM_METRICS:
            raise _Invalid(f"constraints.{metric}", f"conflicts with constraints.{TRIM_KEY} (trim sets "
                           f"{' and '.join(TRIM_METRICS)})", f"constraints.{TRIM_KEY} or "
                           f"constraints.{metric}, not both")


def _check_free_flight_speed(flight: Flight | None, aero: Aero) -> None:
    """Under free flight ``aero.airspeed`` is only where the orbit's forward speed starts: the bird
    finds its own speed, so a free ``aero.airspeed`` would be a variable nothing depends on."""
    if flight is not None and flight.model == "longitudinal" and isinstance(aero.airspeed, Bounded):
        raise _Invalid("aero.airspeed", "is the guess of the forward speed u under flight.model: longitudinal "
                       "(the bird finds its own speed), not a decision variable",
                       "a number (m/s); set the speed with constraints.flight_speed")


def _check_objective_needs(flight: Flight | None, objective: Objective | None) -> None:
    """An objective on a flight metric needs a flight block."""
    if objective is not None and objective.metric in FLIGHT_METRICS and flight is None:
        raise _Invalid(f"objective.{objective.sense}", f"{objective.metric} needs the flight block "
                       "(the bird's mass and gravity)", _FLIGHT_TEXT)


def _check_constraints(constraints: object) -> tuple[tuple[str, Bound], ...]:
    """``(metric, Bound)`` pairs (or a mapping metric → Bound) checked, as a tuple."""
    items = constraints.items() if isinstance(constraints, Mapping) else constraints
    if isinstance(items, (str, bytes)) or not hasattr(items, "__iter__"):
        raise _Invalid("constraints", f"must be (metric, Bound) pairs, got {_show(constraints)}", _PAIRS_TEXT)
    out: list[tuple[str, Bound]] = []
    for item in items:  # type: ignore[union-attr]
        if not isinstance(item, (tuple, list)) or len(item) != 2:
            raise _Invalid("constraints", f"must be (metric, Bound) pairs, got {_show(item)}", _PAIRS_TEXT)
        metric, bound = item
        if metric == TRIM_KEY:
            raise _Invalid(f"constraints.{TRIM_KEY}", "is Problem.trim in Python, not a (metric, Bound) "
                           "pair", "Problem(..., trim=True)")
        if not isinstance(metric, str) or metric not in METRICS:
            raise _Invalid(f"constraints.{_key(metric)}", _unknown_key(metric, CONSTRAINT_KEYS), ", ".join(CONSTRAINT_KEYS))
        path = f"constraints.{metric}"
        if metric in dict(out):
            raise _Invalid(path, "constrained twice", "one Bound per metric (min and max in one Bound)")
        if not isinstance(bound, Bound):
            raise _Invalid(path, f"must be a Bound, got {_show(bound)}", ", ".join(BOUND_KEYS))
        vals = {k: _number(x, f"{path}.{k}", _bound_text(metric)) for k in BOUND_KEYS
                if (x := getattr(bound, k)) is not None}
        out.append((metric, _check_bound(path, metric, vals)))
    return tuple(out)


@dataclass(frozen=True)
class Problem:
    """A validated problem: checked on construction (and by :func:`dataclasses.replace`)."""

    name: str = field(metadata=_top("name", "Problem name (required), letters, digits, '_' and '-'."))
    description: str = field(default="", metadata=_top("text", "One-line description shown by flapocp list."))
    wing: Wing = field(default_factory=Wing, metadata=_top("section", "Wing geometry and material."))
    structure: Structure = field(default_factory=Structure, metadata=_top("section", "Structural model."))
    aero: Aero = field(default_factory=Aero, metadata=_top("section", "Aerodynamic model and flight condition."))
    kinematics: Kinematics = field(default_factory=Kinematics, metadata=_top("section", "Root kinematics."))
    flight: Flight | None = field(default=None, metadata=_top(
        "flight", "The bird in trimmed level flight (mass, gravity, body drag); absent: None."))
    power_model: str = field(default="net", metadata=_top(
        "enum", "Power accounting: net, positive (negative power not recovered) or absolute.",
        choices=POWER_MODELS))
    objective: Objective | None = field(default=None, metadata=_top(
        "objective", "What the optimiser maximises or minimises; absent for evaluate-only problems."))
    constraints: tuple[tuple[str, Bound], ...] = field(default=(), metadata=_top(
        "constraints", "Bounds on metrics, {METRIC: BOUND}, in file order (in Python: (metric, Bound) pairs)."))
    trim: bool = field(default=False, metadata=_top(
        "trim", "Trimmed level flight, written constraints: {trim: true} (needs flight).", file_key=False))
    discretization: Discretization = field(default_factory=Discretization, metadata=_top(
        "section", "Collocation settings."))
    solver: Solver = field(default_factory=Solver, metadata=_top("section", "Solver settings."))
    source: str = field(default="", compare=False, metadata=_top(
        "source", "Path of the problem file (re-loadable); not part of equality, hash or sha256.",
        file_key=False))
    display_source: str = field(default="", compare=False, metadata=_top(
        "source", "How errors name the file: problems/NAME.yaml for a named problem, \"\" for source.",
        file_key=False))

    def __post_init__(self) -> None:
        """Check the top-level fields and the rules across sections.

        Raises
        ------
        ProblemError
            File :attr:`error_file`, the YAML path's key path and message.
        """
        with _filed(self.error_file):
            _check_name(self.name)
            object.__setattr__(self, "description", _check_description(self.description))
            for s, cls in _SECTIONS.items():
                if not isinstance(v := getattr(self, s), cls):
                    raise _Invalid(s, f"must be a {cls.__name__}, got {_show(v)}", f"a flapocp.spec.{cls.__name__}")
            if self.flight is not None and not isinstance(self.flight, Flight):
                raise _Invalid("flight", f"must be a Flight or None, got {_show(self.flight)}",
                               "a flapocp.spec.Flight, or None")
            _check_flight_model(self.flight)
            _check_free_flight_speed(self.flight, self.aero)
            _check_models(self.wing, self.structure, self.kinematics)
            object.__setattr__(self, "constraints", _check_constraints(self.constraints))
            _check_trim_value(self.trim)
            _check_needs(self.structure, self.kinematics, self.flight, self.constraints)
            _check_collocated(self.kinematics, self.discretization, self.constraints)
            _check_trim(self.flight, self.trim, self.constraints)
            _choice(self.power_model, "power_model", POWER_MODELS)
            if self.objective is not None:
                if not isinstance(self.objective, Objective):
                    raise _Invalid("objective", f"must be an Objective or None, got {_show(self.objective)}",
                                   "a flapocp.spec.Objective, or None")
                _check_objective(self.objective.sense, self.objective.metric)
            _check_objective_needs(self.flight, self.objective)

    @property
    def error_file(self) -> str:
        """The file name errors about this problem show.

        :attr:`display_source` (``problems/NAME.yaml`` for a named problem read by
        :func:`~flapocp.spec.catalogue.load_problem`), else :attr:`source`, else ``<python>``.
        """
        return self.display_source or self.source or PYTHON_SOURCE

    def has_decisions(self) -> bool:
        """Something to optimise: a free variable, or a collocated root motion (its trajectory is
        the decision even with every scalar fixed)."""
        kin = self.kinematics
        return bool(self.free_variables()) or (kin.type == "free" and kin.representation == "collocated")

    def free_variables(self) -> dict[str, Bounded]:
        """Decision variables, dotted path → :class:`Bounded`.

        Ordered by section (wing, structure, aero, kinematics, discretization, solver) and
        then by field order within the section, e.g. ``structure.youngs_modulus`` comes
        before ``aero.airspeed``, which comes before ``kinematics.frequency``. The free Fourier
        coefficients (``type: free``) follow the kinematics section's scalar fields, in
        :data:`~flapocp.spec.free_kinematics.FOURIER_PATHS` order; the flight block's (free flight:
        ``flight.pitch_inertia``, ``flight.wing_root.x``, ..., ``flight.tail.lift_slope``) come last.
        """
        out: dict[str, Bounded] = {}
        for s, cls in _SECTIONS.items():
            section = getattr(self, s)
            out |= {f"{s}.{f.name}": v for f in fields(cls) if isinstance(v := getattr(section, f.name), Bounded)}
            if s == "kinematics":
                out |= {p: v for p in FOURIER_PATHS if isinstance(v := _entry(section, p), Bounded)}
        return out | (_record_variables("flight", self.flight) if self.flight is not None else {})

    def value(self, path: str) -> float:
        """Numeric value of the leaf ``path``: the number, or the guess of a :class:`Bounded`.

        Every :data:`~flapocp.spec.free_kinematics.FOURIER_PATHS` entry is a leaf of every
        problem: ``0.0`` for a harmonic beyond ``kinematics.harmonics`` or a kinematics type
        other than free. ``flight.mass`` and the like are leaves of a problem with a flight block.
        Raises ``KeyError`` if ``path`` is not a numeric leaf (e.g. ``"aero.model"``, or
        ``"flight.mass"`` without a flight block, ``"flight.tail.area"`` without a tail, an
        optional leaf such as ``"flight.pitch_inertia"`` left out).
        """
        if path in _FOURIER_INDEX:
            v = _entry(self.kinematics, path)
        else:
            section, name = self._leaf(path)
            v = _dotted(getattr(self, section), name)
            if v is None:
                raise KeyError(path)
        return v.guess if isinstance(v, Bounded) else float(v)

    def _leaf(self, path: str) -> tuple[str, str]:
        """:func:`_numeric_leaf` of a section (and record) this problem has (KeyError otherwise)."""
        section, name = _numeric_leaf(path)
        if getattr(self, section) is None or ("." in name and _dotted(getattr(self, section), name.split(".")[0]) is None):
            raise KeyError(path)
        return section, name

    def with_values(self, values: Mapping[str, float]) -> Problem:
        """A copy with numeric leaves fixed to numbers (e.g. decision variables at an optimum).

        A leaf of a nested record is named ``section.record.field`` (``flight.tail.area``).

        The result is re-validated; a value that misses a closed end of its field's range by
        a rounding error (1e-6 relative, as IPOPT's bound relaxation may produce) is moved
        onto it. A Fourier coefficient that :meth:`value` reads as ``0.0`` because the problem
        has no such harmonic accepts only 0. Unknown or non-numeric path → ``KeyError``;
        invalid value → :class:`ProblemError` naming :attr:`error_file`.
        """
        changes: dict[str, dict[str, Any]] = {}
        fourier: dict[str, float] = {}
        for path, v in values.items():
            section, name = ("", "") if path in _FOURIER_INDEX else self._leaf(path)
            try:
                x = float(v)
            except (TypeError, ValueError, OverflowError):
                rng = _field(section, name).metadata.get("range") if section else None
                raise ProblemError(self.error_file, path, f"must be a number, got {_show(v)}",
                                   f"a number in {rng.label}" if rng is not None else "a finite number") from None
            if not section:
                fourier[path] = x
                continue
            rng = _field(section, name).metadata.get("range")
            changes.setdefault(section, {})[name] = rng.snap(x) if rng is not None else x
        with _filed(self.error_file):
            for s, cls in _ALL_SECTIONS.items():  # every field first, then the rules between fields
                for f in fields(cls):
                    if f.name in changes.get(s, ()):
                        _check_field(f, changes[s][f.name], f"{s}.{f.name}")
            if fourier:
                changes.setdefault("kinematics", {}).update(_with_entries(self.kinematics, fourier))
            with _unfiled():
                sections = {s: replace(getattr(self, s), **_with_records(getattr(self, s), changes[s]))
                            for s in _ALL_SECTIONS if s in changes}
        return replace(self, **sections)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (a :class:`Bounded` as ``{min, max, guess}``); parses back to ``self``.

        The kinematics mapping has the keys its ``type`` uses: for harmonic and heave the
        scalar fields (as before free kinematics existed, so :meth:`sha256` is unchanged); for
        free ``type``, ``frequency`` and the free keys, each coefficient list without its
        trailing padding entries. ``flight`` and ``constraints.trim`` appear only when set (a
        flight block; ``trim: true``), so problems without them keep their :meth:`sha256`.
        """
        out: dict[str, Any] = {"name": self.name, "description": self.description}
        for s in ("wing", "structure", "aero"):
            out[s] = _section_dict(getattr(self, s))
        out["kinematics"] = _kinematics_dict(self.kinematics)
        if self.flight is not None:
            out["flight"] = _section_dict(self.flight)
        out["power_model"] = self.power_model
        if self.objective is not None:
            out["objective"] = {self.objective.sense: self.objective.metric}
        out["constraints"] = {TRIM_KEY: True} if self.trim else {}
        out["constraints"] |= {m: {k: getattr(b, k) for k in BOUND_KEYS if getattr(b, k) is not None}
                               for m, b in self.constraints}
        for s in ("discretization", "solver"):
            out[s] = _section_dict(getattr(self, s))
        return out

    def sha256(self) -> str:
        """SHA-256 of the canonical JSON of :meth:`to_dict` (sorted keys; ``source`` excluded)."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


#: The keys of a problem file, in :class:`Problem` field order (``trim`` is a key of ``constraints``).
_TOP_KEYS: tuple[str, ...] = tuple(f.name for f in fields(Problem) if f.metadata.get("file_key", True))


def _nested_keys() -> dict[str, str]:
    """Every key one level below the top, by its own name: ``semi_span`` → ``wing.semi_span``,
    ``maximize`` → ``objective.maximize`` (a name two sections share, such as ``model``, left out)."""
    paths = [f"{s}.{f.name}" for s, cls in _ALL_SECTIONS.items() for f in fields(cls)]
    paths += [f"objective.{s}" for s in SENSES] + [f"constraints.{m}" for m in CONSTRAINT_KEYS]
    names = [p.split(".", 1)[1] for p in paths]
    return {name: path for name, path in zip(names, paths) if names.count(name) == 1}


_NESTED_KEYS = _nested_keys()


def _unknown_top_key(key: object, inner: Sequence[object] = ()) -> str:
    """The message of an unknown top-level key: the nearest top-level key, else the nearest key a
    level down for it or for the keys written under it (``maximise`` → ``objective.maximize``,
    ``geometry.semi_spn`` → ``wing.semi_span``)."""
    words = [w for w in (key, *inner) if isinstance(w, str)]
    if isinstance(key, str) and difflib.get_close_matches(key, _TOP_KEYS, n=1):
        return _unknown_key(key, _TOP_KEYS)
    for word in words:
        near = difflib.get_close_matches(word, list(_NESTED_KEYS), n=1)
        if near:
            return f"unknown key, did you mean {_NESTED_KEYS[near[0]]!r}?"
    return "unknown key"


def _kinematics_dict(kin: Kinematics) -> dict[str, Any]:
    """Plain-data form of the kinematics section: the keys its type uses."""
    if kin.type != "free":
        return _section_dict(kin, _FREE_ONLY)
    out = _section_dict(kin, ("flap", "pitch", "limits", "trajectory", *_HARMONIC_ONLY))
    if kin.representation == "collocated":
        out.pop("harmonics", None)
        if kin.pitch.mean != 0.0:
            out["pitch"] = {"mean": kin.pitch.mean}  # the guess's pitch mean
    else:
        out["flap"] = _series_dict(kin.flap, "flap", kin.limits)
        out["pitch"] = _series_dict(kin.pitch, "pitch", kin.limits)
    out["limits"] = _limits_dict(kin.limits)
    if kin.trajectory.given:
        out["trajectory"] = kin.trajectory.as_dict()
    return out
