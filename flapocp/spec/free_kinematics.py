"""Free-form periodic kinematics (``kinematics.type: free``): Fourier series and angle limits.

With ``tau = f t`` the phase of the cycle and ``K = kinematics.harmonics``::

    phi(tau)   =        sum_k s_k sin(2 pi k tau) + c_k cos(2 pi k tau),   k = 1..K
    theta(tau) = mean + sum_k s_k sin(2 pi k tau) + c_k cos(2 pi k tau)

:class:`FourierSeries` holds the coefficients of one angle and :class:`AngleLimits` the
pointwise limits; both are plain records checked by the
:class:`~flapocp.spec.schema.Kinematics` section holding them (:func:`_check_free`), which pads
every list to ``K`` entries. A coefficient is named ``kinematics.flap.sin.K`` with ``K`` the
harmonic number (1-based), see :data:`FOURIER_PATHS`.
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields, replace
from math import inf, pi
from typing import Any

from flapocp.spec.checks import _fmt, _mapping, _number, _Range, _ranged, _show, _unknown_key
from flapocp.spec.errors import _Invalid
from flapocp.spec.fields import Bounded, Value, _plain_variable, _value_leaf

__all__ = ["FOURIER_PATHS", "FourierSeries", "AngleLimits", "NodeTrajectory", "TRAJECTORY_KEYS"]

#: The most harmonics a Fourier series may have (``kinematics.harmonics``).
_HARMONICS_MAX = 20
#: Range of every Fourier coefficient and of ``pitch.mean``, rad.
_COEFFICIENT = _Range("[-pi/2, pi/2]", -pi / 2, pi / 2)
_RATE = _Range("(0, inf)", 0.0, inf)
_PITCH_ANGLE = _Range("[-pi/2, pi/2]", -pi / 2, pi / 2)
_INTERVAL_TEXT = "[lo, hi] with -pi/2 <= lo < hi <= pi/2"

#: Decision-variable paths of the Fourier coefficients, ``K`` the harmonic number.
FOURIER_PATHS: tuple[str, ...] = (
    *(f"kinematics.flap.sin.{k}" for k in range(1, _HARMONICS_MAX + 1)),
    *(f"kinematics.flap.cos.{k}" for k in range(1, _HARMONICS_MAX + 1)),
    "kinematics.pitch.mean",
    *(f"kinematics.pitch.sin.{k}" for k in range(1, _HARMONICS_MAX + 1)),
    *(f"kinematics.pitch.cos.{k}" for k in range(1, _HARMONICS_MAX + 1)),
)
#: ``path -> (series, part, K)`` of every :data:`FOURIER_PATHS` entry (``K = 0`` for ``mean``).
_FOURIER_INDEX: dict[str, tuple[str, str, int]] = {
    p: (p.split(".")[1], p.split(".")[2], int(p.split(".")[3]) if p.count(".") == 3 else 0)
    for p in FOURIER_PATHS}
#: :data:`FOURIER_PATHS` as patterns, ``K`` the harmonic number, and in words for messages.
_FOURIER_PATTERNS: tuple[str, ...] = ("kinematics.flap.sin.K", "kinematics.flap.cos.K", "kinematics.pitch.mean",
                                      "kinematics.pitch.sin.K", "kinematics.pitch.cos.K")
_FOURIER_TEXT = ", ".join(_FOURIER_PATTERNS) + " (K = 1..kinematics.harmonics)"
#: The keys of each series mapping.
_PARTS: dict[str, tuple[str, ...]] = {"flap": ("sin", "cos"), "pitch": ("mean", "sin", "cos")}
#: Kinematics keys used only by ``type: free``, and only by ``type: harmonic`` or ``heave``.
_FREE_ONLY: tuple[str, ...] = ("representation", "harmonics", "flap", "pitch", "limits", "guess_from_harmonic",
                               "trajectory")
_HARMONIC_ONLY: tuple[str, ...] = ("flap_amplitude", "heave_amplitude", "pitch_mean", "pitch_amplitude", "phase")
#: Representations the solver implements.
_IMPLEMENTED: tuple[str, ...] = ("fourier", "collocated")
#: The lists of a collocated trajectory, in order: angle (rad), rate (rad/s), acceleration (rad/s^2).
TRAJECTORY_KEYS: tuple[str, ...] = ("flap_angle", "flap_rate", "flap_acceleration",
                                    "pitch_angle", "pitch_rate", "pitch_acceleration")
#: A collocated trajectory's accelerations must sum to zero (periodic rates) to this fraction of
#: the sum of their magnitudes: a solution.json written with 17 digits passes by far.
TRAJECTORY_PERIODICITY = 1e-9


@dataclass(frozen=True)
class FourierSeries:
    """Fourier coefficients of one root angle (``kinematics.flap`` or ``kinematics.pitch``), rad.

    Entry ``K - 1`` of ``sin``/``cos`` multiplies ``sin(2 pi K tau)``/``cos(2 pi K tau)``. A
    plain record: the :class:`~flapocp.spec.schema.Kinematics` holding it checks it and pads
    both lists to ``kinematics.harmonics`` entries.
    """

    mean: Value = field(default=0.0, metadata={
        "kind": "value", "range": _COEFFICIENT, "unit": "rad", "doc": (
            "Mean theta_0 of the pitch angle, a number or {min, max, guess} (pitch only: the "
            "flap angle has no mean).")})
    sin: tuple[Value, ...] = field(default=(), metadata={
        "kind": "coefficients", "range": _COEFFICIENT, "unit": "rad", "doc": (
            "Coefficients s_K of sin(2 pi K tau), K = 1..harmonics: each a number (fixed) or "
            "{min, max, guess}; missing entries are padded.")})
    cos: tuple[Value, ...] = field(default=(), metadata={
        "kind": "coefficients", "range": _COEFFICIENT, "unit": "rad", "doc": (
            "Coefficients c_K of cos(2 pi K tau), as sin; flap.cos.1 is the phase anchor and "
            "always 0.")})


@dataclass(frozen=True)
class AngleLimits:
    """Pointwise limits of the free root motion, enforced at every collocation point.

    A plain record checked by the :class:`~flapocp.spec.schema.Kinematics` holding it.
    """

    flap_angle: float = field(default=pi / 2, metadata={
        "kind": "float", "range": _Range("(0, pi/2]", 0.0, pi / 2), "unit": "rad",
        "doc": "Flap-angle limit: |phi| <= flap_angle."})
    pitch_angle: tuple[float, float] = field(default=(-pi / 2, pi / 2), metadata={
        "kind": "interval", "range": _PITCH_ANGLE, "unit": "rad",
        "doc": "Pitch-angle interval [lo, hi], lo < hi: lo <= theta <= hi."})
    flap_rate: float | None = field(default=None, metadata={
        "kind": "optional", "range": _RATE, "unit": "rad/s",
        "doc": "Flap-rate limit |dphi/dt| <= flap_rate; absent (null): no limit."})
    pitch_rate: float | None = field(default=None, metadata={
        "kind": "optional", "range": _RATE, "unit": "rad/s",
        "doc": "Pitch-rate limit |dtheta/dt| <= pitch_rate; absent (null): no limit."})
    flap_acceleration: float | None = field(default=None, metadata={
        "kind": "optional", "range": _RATE, "unit": "rad/s^2",
        "doc": "Flap-acceleration limit |d2phi/dt2| <= flap_acceleration; absent (null): no limit."})
    pitch_acceleration: float | None = field(default=None, metadata={
        "kind": "optional", "range": _RATE, "unit": "rad/s^2",
        "doc": "Pitch-acceleration limit |d2theta/dt2| <= pitch_acceleration; absent (null): no limit."})


@dataclass(frozen=True)
class NodeTrajectory:
    """Collocated root motion at the interval starts ``tau_k = k / N`` (``N`` =
    ``discretization.intervals``): angle, rate and the acceleration held on interval ``k``.

    With piecewise-constant accelerations the angles are piecewise quadratic and C1:
    ``flap_angle[0]``, ``pitch_angle[0]`` and the accelerations fix the motion (the rates and
    the later angles follow, by periodicity; the listed ones start the solver). ``frequency``
    (Hz) is the frequency the rates and accelerations were written at (None: the problem's): the
    motion's shape in ``tau`` is kept when it is flown at another frequency. Empty lists: no
    trajectory given.
    """

    flap_angle: tuple[float, ...] = ()
    flap_rate: tuple[float, ...] = ()
    flap_acceleration: tuple[float, ...] = ()
    pitch_angle: tuple[float, ...] = ()
    pitch_rate: tuple[float, ...] = ()
    pitch_acceleration: tuple[float, ...] = ()
    frequency: float | None = None

    @property
    def given(self) -> bool:
        """Whether the lists hold a trajectory."""
        return bool(self.flap_angle)

    @property
    def nodes(self) -> int:
        """Number of nodes (intervals) of the trajectory, 0 when none is given."""
        return len(self.flap_angle)

    def as_dict(self) -> dict[str, Any]:
        """The plain form a problem file (and solution.json's ``kinematics`` block) writes."""
        out: dict[str, Any] = {key: list(getattr(self, key)) for key in TRAJECTORY_KEYS}
        if self.frequency is not None:
            out["frequency"] = self.frequency
        return out


def _series_field(*, mean: bool, doc: str) -> Any:
    """A :class:`FourierSeries` field of :class:`~flapocp.spec.schema.Kinematics`."""
    return field(default_factory=FourierSeries, metadata={"kind": "series", "mean": mean, "unit": "rad", "doc": doc})


def _trajectory_field(*, doc: str) -> Any:
    """The :class:`NodeTrajectory` field of :class:`~flapocp.spec.schema.Kinematics` (a key added
    after problems were stored: left out of the plain form and the hash while empty)."""
    return field(default_factory=NodeTrajectory, metadata={"kind": "trajectory", "unit": "", "doc": doc,
                                                           "hashed_default": False})


def _limits_field(*, doc: str) -> Any:
    """The :class:`AngleLimits` field of :class:`~flapocp.spec.schema.Kinematics`."""
    return field(default_factory=AngleLimits, metadata={"kind": "limits", "unit": "", "doc": doc})


# ---------------------------------------------------------------- checks of the records

def _coefficients(v: object, path: str) -> tuple[Value, ...]:
    """A list of numbers or variables in the coefficient range, as a tuple (``None`` → ``()``)."""
    if v is None:
        return ()
    if not isinstance(v, (list, tuple)):
        raise _Invalid(path, f"must be a list of numbers or {{min, max, guess}} variables, got {_show(v)}",
                       f"a list of numbers or {{min, max, guess}} in {_COEFFICIENT.label}")
    return tuple(_value_leaf(x, f"{path}.{k}", _COEFFICIENT) for k, x in enumerate(v, 1))


def _check_series(v: object, path: str, with_mean: bool) -> FourierSeries:
    """A :class:`FourierSeries` (or its mapping) with every entry checked; not yet padded."""
    keys = ("mean", "sin", "cos") if with_mean else ("sin", "cos")
    if isinstance(v, FourierSeries):
        if not with_mean and (isinstance(v.mean, (bool, Bounded)) or v.mean != 0):
            raise _Invalid(f"{path}.mean", _unknown_key("mean", keys), ", ".join(keys))
        raw: dict = {k: getattr(v, k) for k in keys}
    else:
        raw = _mapping(v, path, keys)
    out = {k: _value_leaf(x, f"{path}.{k}", _COEFFICIENT) if k == "mean" else _coefficients(x, f"{path}.{k}")
           for k, x in raw.items()}
    return FourierSeries(**out)


def _interval(v: object, path: str) -> tuple[float, float]:
    """A list ``[lo, hi]`` inside the pitch-angle range with ``lo < hi``."""
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise _Invalid(path, f"must be a list [lo, hi] of two numbers, got {_show(v)}", _INTERVAL_TEXT)
    lo, hi = (_ranged(x, path, _PITCH_ANGLE) for x in v)
    if not lo < hi:
        raise _Invalid(path, f"lo ({_fmt(lo)}) must be < hi ({_fmt(hi)})", _INTERVAL_TEXT)
    return lo, hi


def _check_limits(v: object, path: str) -> AngleLimits:
    """An :class:`AngleLimits` (or its mapping, ``None`` → defaults) with every entry checked."""
    flds = {f.name: f for f in fields(AngleLimits)}
    raw: dict = ({k: getattr(v, k) for k in flds} if isinstance(v, AngleLimits)
                 else _mapping(v, path, tuple(flds)))
    out: dict[str, Any] = {}
    for k, x in raw.items():
        kind, rng = flds[k].metadata["kind"], flds[k].metadata["range"]
        if kind == "interval":
            out[k] = _interval(x, f"{path}.{k}")
        else:
            out[k] = None if kind == "optional" and x is None else _ranged(x, f"{path}.{k}", rng)
    return AngleLimits(**out)


def _check_trajectory(v: object, path: str) -> NodeTrajectory:
    """A :class:`NodeTrajectory` (or its mapping; ``None`` or ``{}`` → none) with every list checked:
    all six present, of one length >= 2, finite, angles in [-pi/2, pi/2], accelerations summing
    to zero (periodic rates)."""
    if v is None or (isinstance(v, dict) and not v):
        return NodeTrajectory()
    keys = (*TRAJECTORY_KEYS, "frequency")
    raw: dict = ({k: getattr(v, k) for k in keys} if isinstance(v, NodeTrajectory) else _mapping(v, path, keys))
    if isinstance(v, NodeTrajectory) and not v.given and not any(raw[k] for k in TRAJECTORY_KEYS):
        return v
    frequency = raw.pop("frequency", None)
    if frequency is not None:
        frequency = _ranged(frequency, f"{path}.frequency", _Range("(0, 1000]", 0.0, 1000.0))
    missing = [k for k in TRAJECTORY_KEYS if k not in raw]
    if missing:
        raise _Invalid(f"{path}.{missing[0]}", "is missing: a trajectory lists all six quantities",
                       ", ".join(TRAJECTORY_KEYS))
    out: dict[str, tuple[float, ...]] = {}
    for key in TRAJECTORY_KEYS:
        entries = raw[key]
        if not isinstance(entries, (list, tuple)) or len(entries) < 2:
            raise _Invalid(f"{path}.{key}", f"must be a list of at least 2 numbers, got {_show(entries)}",
                           "a list of numbers, one per interval")
        rng = _PITCH_ANGLE if key.endswith("_angle") else _Range("(-inf, inf)", -inf, inf)
        # an angle a rounding error past +-pi/2 (an active default limit) is snapped onto it
        out[key] = tuple(_ranged(rng.snap(_number(x, f"{path}.{key}.{k}", f"a number in {rng.label}")),
                                 f"{path}.{key}.{k}", rng)
                         for k, x in enumerate(entries))
    lengths = {len(x) for x in out.values()}
    if len(lengths) > 1:
        raise _Invalid(path, f"its lists have different lengths ({', '.join(str(len(out[k])) for k in TRAJECTORY_KEYS)})",
                       "one entry per interval in every list")
    for key in ("flap_acceleration", "pitch_acceleration"):
        total, size = sum(out[key]), sum(abs(x) for x in out[key])
        if abs(total) > TRAJECTORY_PERIODICITY * max(size, 1e-300) and size > 0:
            raise _Invalid(f"{path}.{key}", f"must sum to 0 over the cycle (the rate returns to its start), "
                           f"sums to {total:.3g}", "accelerations with a zero sum")
    return NodeTrajectory(**out, frequency=frequency)


# ---------------------------------------------------------------- rules of kinematics.type: free

def _bound(series: str, limits: AngleLimits) -> float:
    """The angle limit that bounds the padded coefficients of ``series``."""
    return limits.flap_angle if series == "flap" else max(abs(x) for x in limits.pitch_angle)


def _padding(series: str, part: str, k: int, limits: AngleLimits) -> Value:
    """The entry ``K = k`` of ``series.part`` when the file leaves it out.

    ``{min: -L, max: L, guess: 0}`` with ``L`` the angle limit, except the time origin of the
    flap angle: ``flap.cos.1 = 0`` and ``flap.sin.1 = {min: 0, max: L, guess: L/2}``.
    """
    bound = _bound(series, limits)
    if series == "flap" and k == 1:
        return 0.0 if part == "cos" else Bounded(0.0, bound, bound / 2)
    return Bounded(-bound, bound, 0.0)


def _check_anchor(sin1: Value, cos1: Value) -> None:
    """``flap.cos.1`` is a fixed 0 and ``flap.sin.1 >= 0``: together they fix the time origin."""
    if isinstance(cos1, Bounded):
        raise _Invalid("kinematics.flap.cos.1", "must be the fixed number 0 (the phase anchor), not a "
                       "{min, max, guess} variable", "0")
    if cos1 != 0:
        raise _Invalid("kinematics.flap.cos.1", f"must be 0 (the phase anchor), got {_fmt(cos1)}", "0")
    why = "(with flap.cos.1 = 0 it fixes the time origin)"
    if isinstance(sin1, Bounded) and sin1.min < 0:
        raise _Invalid("kinematics.flap.sin.1.min", f"must be >= 0 {why}, got {_fmt(sin1.min)}", "[0, pi/2]")
    if not isinstance(sin1, Bounded) and sin1 < 0:
        raise _Invalid("kinematics.flap.sin.1", f"must be >= 0 {why}, got {_fmt(sin1)}", "[0, pi/2]")


def _complete(s: FourierSeries, series: str, harmonics: int, limits: AngleLimits) -> FourierSeries:
    """``s`` with both lists padded to ``harmonics`` entries (too long: error); flap anchored."""
    out = {}
    for part in ("sin", "cos"):
        entries = getattr(s, part)
        if len(entries) > harmonics:
            raise _Invalid(f"kinematics.{series}.{part}", f"has {len(entries)} entries, more than "
                           f"kinematics.harmonics ({harmonics})", f"at most {harmonics} entries")
        out[part] = entries + tuple(_padding(series, part, k, limits) for k in range(len(entries) + 1, harmonics + 1))
    if series == "flap":
        _check_anchor(out["sin"][0], out["cos"][0])
    return replace(s, **out)


def _unused(kind: str, name: str) -> _Invalid:
    """The error of a kinematics key that ``type: kind`` does not use."""
    if kind == "free":
        return _Invalid(f"kinematics.{name}", "not used by kinematics.type: free", "flap, pitch")
    return _Invalid(f"kinematics.{name}", f"not used by kinematics.type: {kind}", "kinematics.type: free")


def _check_written(raw: dict, kind: str) -> None:
    """The keys written in a file's kinematics mapping are used by its ``type`` (parse path)."""
    for key in raw:
        if key in (_HARMONIC_ONLY if kind == "free" else _FREE_ONLY):
            raise _unused(kind, key)


def _check_free(kin: Any) -> dict[str, FourierSeries]:
    """The rules of a :class:`~flapocp.spec.schema.Kinematics` about ``type: free``.

    Keys the type does not use must keep their defaults; with ``type: free`` the
    representation must be implemented, accelerations need ``collocated``, and both series
    are padded and anchored. Returns the padded series (``{}`` for the other types).
    """
    for f in fields(kin):
        if f.name in (_HARMONIC_ONLY if kin.type == "free" else _FREE_ONLY):
            default = f.default if f.default is not MISSING else f.default_factory()  # type: ignore[misc]
            if getattr(kin, f.name) != default:
                raise _unused(kin.type, f.name)
    if kin.type != "free":
        return {}
    if kin.representation not in _IMPLEMENTED:
        raise _Invalid("kinematics.representation", f"{kin.representation} is not implemented yet",
                       ", ".join(_IMPLEMENTED))
    if kin.representation == "collocated":
        # the collocated motion is the trajectory: the Fourier keys would be ignored, except the
        # pitch mean as a number, the centre of the guess motion (pitch.mean is optional: a guess)
        if kin.flap != FourierSeries():
            raise _Invalid("kinematics.flap", "not used by representation: collocated (its motion is "
                           "free at every collocation point)", "kinematics.trajectory, kinematics.limits")
        if kin.pitch.sin or kin.pitch.cos:
            raise _Invalid("kinematics.pitch", "not used by representation: collocated but for pitch.mean, "
                           "a number: the guess's mean", "kinematics.pitch.mean, kinematics.trajectory")
        if isinstance(kin.pitch.mean, Bounded):
            raise _Invalid("kinematics.pitch.mean", "is a guess with representation: collocated, a number, not "
                           "a {min, max, guess} variable (the motion itself is free)", "a number in [-pi/2, pi/2]")
        if kin.harmonics != 5:
            raise _Invalid("kinematics.harmonics", "not used by representation: collocated",
                           "representation: fourier")
        return {}
    if kin.trajectory.given:
        raise _Invalid("kinematics.trajectory", "only with representation: collocated, not fourier",
                       "representation: collocated")
    return {s: _complete(getattr(kin, s), s, kin.harmonics, kin.limits) for s in ("flap", "pitch")}


# ---------------------------------------------------------------- paths, plain data

def _entry(kin: Any, path: str) -> Value:
    """The coefficient ``path`` (a :data:`FOURIER_PATHS` entry) of a kinematics section.

    ``0.0`` for a harmonic beyond the lists (``K > harmonics``, or a type other than free).
    """
    series, part, k = _FOURIER_INDEX[path]
    s = getattr(kin, series)
    if part == "mean":
        return s.mean
    entries = getattr(s, part)
    return entries[k - 1] if k <= len(entries) else 0.0


def _entry_range(path: str) -> _Range:
    """The closed interval a value of ``path`` may take (for snapping rounding errors onto it)."""
    if path == "kinematics.flap.cos.1":
        return _Range("[0, 0]", 0.0, 0.0)
    return _Range("[0, pi/2]", 0.0, pi / 2) if path == "kinematics.flap.sin.1" else _COEFFICIENT


def _with_entries(kin: Any, values: dict[str, float]) -> dict[str, FourierSeries]:
    """The series of ``kin`` with coefficients fixed to numbers (``Problem.with_values``).

    A rounding error past a closed end of the entry's range is snapped onto it. A harmonic
    beyond the lists accepts only 0 (a no-op).
    """
    new = {"flap": kin.flap, "pitch": kin.pitch}
    for path, x in values.items():
        series, part, k = _FOURIER_INDEX[path]
        s = new[series]
        entries = list(getattr(s, part)) if part != "mean" else []
        if (part == "mean" and kin.type != "free") or (part != "mean" and k > len(entries)):
            if x == 0:
                continue
            why = (f"not used by kinematics.type: {kin.type}" if kin.type != "free"
                   else f"harmonic {k} is beyond kinematics.harmonics ({kin.harmonics})")
            raise _Invalid(path, f"{why}; only 0 is accepted, got {_fmt(x)}", "0")
        x = _value_leaf(_entry_range(path).snap(x), path, _COEFFICIENT)
        if part == "mean":
            new[series] = replace(s, mean=x)
        else:
            entries[k - 1] = x
            new[series] = replace(s, **{part: tuple(entries)})
    return new


def _plain(v: Value) -> float | dict[str, float]:
    """A coefficient as a file writes it."""
    return _plain_variable(v) if isinstance(v, Bounded) else v


def _series_dict(s: FourierSeries, series: str, limits: AngleLimits) -> dict[str, Any]:
    """Plain form of a padded series: each list without its trailing padding entries.

    So the plain form pads back to the same lists, and changing ``harmonics`` or the limits
    in it re-pads as in a file.
    """
    out: dict[str, Any] = {"mean": _plain(s.mean)} if series == "pitch" else {}
    for part in ("sin", "cos"):
        entries = list(getattr(s, part))
        while entries and entries[-1] == _padding(series, part, len(entries), limits):
            entries.pop()
        out[part] = [_plain(x) for x in entries]
    return out


def _limits_dict(limits: AngleLimits) -> dict[str, Any]:
    """Plain form of the limits (absent optional limits left out)."""
    out: dict[str, Any] = {"flap_angle": limits.flap_angle, "pitch_angle": list(limits.pitch_angle)}
    for f in fields(AngleLimits)[2:]:
        if (x := getattr(limits, f.name)) is not None:
            out[f.name] = x
    return out
