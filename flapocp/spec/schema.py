"""The sections of a problem file: frozen dataclasses that validate themselves, and the constants.

Every field carries its rule (``kind``, ``range`` or ``choices``), its SI ``unit`` (``""`` when
dimensionless) and a one-line ``doc`` in its dataclass ``metadata`` (declared with the helpers
of :mod:`flapocp.spec.fields`); one generic validator applies the rules, both for the parser
and in ``__post_init__`` (it and the sections' mixin are in :mod:`flapocp.spec.section`). So a
section built in Python (or by :func:`dataclasses.replace`) is checked exactly like one read
from a file, and a mistake raises :class:`~flapocp.spec.errors.ProblemError` with the file
``<python>``. :class:`Bounded`,
:class:`Bound` and the records of free kinematics (:mod:`flapocp.spec.free_kinematics`) are
plain records checked by the section or problem that holds them (only there are the key path
and the field's range known); the top-level :class:`~flapocp.spec.problem.Problem` is in
:mod:`flapocp.spec.problem`. :class:`Flight` (the bird) is the one optional section:
``Problem.flight`` is ``None`` when the file has no ``flight`` block; its free-flight keys
``wing_root`` and ``tail`` are nested records (:class:`WingRoot`, :class:`Tail`, kind ``record``)
checked like sections, with key paths ``flight.tail.area``.

The metric tables (:data:`METRICS` and which of them need what) are in :mod:`flapocp.spec.metrics`
and re-exported here; which numeric leaves may be decision variables is :data:`FREE_ALLOWED`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, Field, dataclass, field, fields
from math import pi
from typing import Any, ClassVar

from flapocp.spec.checks import VARIABLE_KEYS, _choice, _fmt, _key, _unknown_key
from flapocp.spec.errors import PYTHON_SOURCE, _filed, _Invalid
from flapocp.spec.fields import (
    AERO_MODELS, _registered_enum, Bounded, FrozenMap, Value, _bool, _enum, _int, _options, _real, _record,
    _required_real, _required_value, _value,
)
from flapocp.spec.metrics import (  # re-exported: the metric tables live in flapocp.spec.metrics
    FLEXIBLE_METRICS, FLIGHT_METRICS, LONGITUDINAL_KEYS, LONGITUDINAL_METRICS, METRIC_DOCS, METRIC_UNITS, METRICS,
    OBJECTIVE_METRICS, REPORTED_METRIC_UNITS, SIGN_RTOL, TRIM_METRICS, UPPER_BOUND_METRICS, efficiency_regime,
    price_unit,
)
from flapocp.spec.free_kinematics import (
    _HARMONICS_MAX, FOURIER_PATHS, AngleLimits, FourierSeries, NodeTrajectory, _check_free, _trajectory_field,
    _limits_field, _series_field,
)
# re-exported: the checked section and its validator live in flapocp.spec.section
from flapocp.spec.section import FREE_ALLOWED, _FREE_TEXT, _check_field, _Section

__all__ = [
    "METRICS", "METRIC_UNITS", "REPORTED_METRIC_UNITS", "METRIC_DOCS", "OBJECTIVE_METRICS", "UPPER_BOUND_METRICS",
    "FLEXIBLE_METRICS", "FLIGHT_METRICS", "LONGITUDINAL_METRICS", "TRIM_METRICS", "FREE_ALLOWED", "FOURIER_PATHS",
    "POWER_MODELS", "SENSES", "BOUND_KEYS", "VARIABLE_KEYS", "SIGN_RTOL", "price_unit", "efficiency_regime",
    "FrozenMap", "Bounded", "Value", "FourierSeries", "AngleLimits", "Wing", "Structure", "Aero", "Kinematics",
    "WingRoot", "Tail", "Flight", "Objective", "Bound", "Discretization", "Solver",
]

POWER_MODELS: tuple[str, ...] = ("net", "positive", "absolute")
SENSES: tuple[str, ...] = ("maximize", "minimize")
BOUND_KEYS: tuple[str, ...] = ("min", "max", "equal")


@dataclass(frozen=True)
class Wing(_Section):
    """Wing geometry and section material (fixed per model build, except the thickness)."""

    key: ClassVar[str] = "wing"

    semi_span: float = _real(0.5, "(0, 20]", 0.0, 20.0, unit="m", doc="Semi-span b, flapping hinge to tip.")
    chord: float = _real(0.12, "(0, 5]", 0.0, 5.0, unit="m", doc="Chord c.")
    pitch_axis: float = _real(0.25, "[0, 1]", 0.0, 1.0, unit="", doc=(
        "Pitch (elastic) axis, fraction of the chord from the leading edge."))
    mass_axis: float = _real(0.5, "[0, 1]", 0.0, 1.0, unit="", doc=(
        "Section mass centre, fraction of the chord from the leading edge."))
    thickness: Value = _value(0.008, "(0, 5]", 0.0, 5.0, unit="m", doc=(
        "Thickness of the solid flat-plate section (sets EI, GJ and the mass); at most wing.chord. "
        "May be a decision variable: stiffness that costs mass (EI, GJ ~ t^3, mass ~ t)."))
    density: float = _real(100.0, "[0, 1e5]", 0.0, 1e5, unit="kg/m^3", doc=(
        "Smeared density of the section material; > 0 for a flexible wing."))

    def _check(self) -> None:
        """``thickness <= chord`` (its upper bound, for a decision variable)."""
        thickest = self.thickness.max if isinstance(self.thickness, Bounded) else self.thickness
        if thickest > self.chord:
            raise _Invalid("wing.thickness", f"must be <= wing.chord ({_fmt(self.chord)}), got "
                           f"{_fmt(thickest)}", f"(0, {_fmt(self.chord)}]")


@dataclass(frozen=True)
class Structure(_Section):
    """Structural model of the wing."""

    key: ClassVar[str] = "structure"

    model: str = _enum("rigid", "rigid", "flexible", doc=(
        "Structural model: rigid, or flexible (modal bending and torsion)."))
    bending_modes: int = _int(4, 1, 8, unit="", doc="Number of bending modes (flexible model).")
    torsion_modes: int = _int(2, 0, 4, unit="", doc="Number of torsion modes (flexible model).")
    youngs_modulus: Value = _value(1.0e8, "(0, 1e12]", 0.0, 1e12, unit="Pa", doc="Young's modulus E.")
    poisson_ratio: float = _real(0.3, "[0, 0.5)", 0.0, 0.5, unit="", doc=(
        "Poisson's ratio nu (shear modulus G = E / (2 (1 + nu)))."))
    damping_ratio: float = _real(0.02, "[0, 1)", 0.0, 1.0, unit="", doc="Modal damping ratio zeta.")
    bending_stiffness_scale: float = _real(1.0, "(0, 1000]", 0.0, 1000.0, unit="", doc=(
        "Factor on the section's bending stiffness EI (a number, not a decision variable: the "
        "coupled modes' damping is computed from the numeric matrices). With "
        "torsion_stiffness_scale it varies bending and torsion stiffness separately."), hashed_default=False)
    torsion_stiffness_scale: float = _real(1.0, "(0, 1000]", 0.0, 1000.0, unit="", doc=(
        "Factor on the section's torsional stiffness GJ (a number, see bending_stiffness_scale)."),
        hashed_default=False)


#: ``aero.lag_nodes`` of ``finite_span`` at the default 0: the lag states on 5 spanwise Gauss
#: nodes, not on every strip (issue #26: the flagship's solve 4.2x -> 2.5x the quasi-steady one,
#: its optimum's efficiency -0.064 %; the strips still converge, docs/finite-span.md). Under
#: finite_span the induced angle is modal (smooth in the span), so the nodes read it exactly and
#: only the lagged part is interpolated. theodorsen keeps one set per strip, where the energy
#: identity holds to round-off.
FINITE_SPAN_LAG_NODES = 5


@dataclass(frozen=True)
class Aero(_Section):
    """Aerodynamic model and flight condition."""

    key: ClassVar[str] = "aero"

    model: str = _registered_enum("quasi_steady", AERO_MODELS, doc=(
        "Aerodynamic model: quasi_steady strips (the seed's), theodorsen (unsteady 2-D strips, lag "
        "states) or finite_span (theodorsen corrected by a lifting line: induced downwash and drag, "
        "tip loss)."))
    air_density: Value = _value(1.225, "[0, 100]", 0.0, 100.0, unit="kg/m^3", doc="Air density rho.")
    airspeed: Value = _value(6.0, "(0, 1000]", 0.0, 1000.0, unit="m/s", doc="Flight speed V (free flight: the guess of u).")
    stall_angle: Value = _value(0.7, "(0, pi/2]", 0.0, pi / 2, unit="rad", doc="Stall angle of attack alpha_s.")
    lift_slope: Value = _value(2 * pi, "(0, 20]", 0.0, 20.0, unit="1/rad", doc="Lift-curve slope.")
    cd0: Value = _value(0.02, "[0, 10]", 0.0, 10.0, unit="", doc="Zero-lift drag coefficient.")
    cd_max: Value = _value(1.0, "[0, 10]", 0.0, 10.0, unit="", doc="Drag coefficient of the fully stalled plate.")
    cm_ac: Value = _value(0.0, "[-1, 1]", -1.0, 1.0, unit="", doc="Pitching moment coefficient about the a.c.")
    strips: int = _int(10, 1, 200, unit="", doc="Number of spanwise strips (Gauss points).")
    lag_states: int = _int(2, choices=(2, 4, 6, 8), unit="", doc=(
        "Aerodynamic lag states per strip (theodorsen, finite_span; accepted for any model)."))
    lag_nodes: int = _int(0, 0, 200, unit="", doc=(
        "Spanwise Gauss nodes that carry the lag states, interpolated to the strips (theodorsen, "
        "finite_span); >= strips: one set per strip; 0 (the default): one set per strip under theodorsen, "
        "5 nodes (FINITE_SPAN_LAG_NODES) under finite_span, a cheaper NLP (docs/finite-span.md)."), hashed_default=False)
    shed_wake: str = _enum("finite_span", "infinite_span", "finite_span", hashed_default=False, doc=(
        "finite_span's shed wake: C(k, y) per strip with the sheet's span factor (default), or Theodorsen's 2-D sheet (theory §5.5)."))
    induced_wind: str = _enum("free_stream", "free_stream", "local", hashed_default=False, doc=(
        "finite_span's induced angle: subtracted as U alpha_i, or as u_t alpha_i (it turns the local wind; theory §5.5)."))
    shed_deficit: str = _enum("wing_plane", "wing_plane", "inflow", hashed_default=False, doc=(
        "theodorsen/finite_span's shed-wake deficit: normal to the wing plane, or to the local inflow (theory §5.5)."))
    induced_source: str = _enum("lift_coefficient", "lift_coefficient", "circulation", hashed_default=False, doc=(
        "finite_span's trailing wake: shed by the strips' c_l, or by their circulation c_l u_e / U (theory §5.5)."))

    def _check(self) -> None:
        """``lag_nodes`` 0 under finite_span is :data:`FINITE_SPAN_LAG_NODES` (written out: the sha256 says which)."""
        if self.model == "finite_span" and self.lag_nodes == 0:
            object.__setattr__(self, "lag_nodes", FINITE_SPAN_LAG_NODES)


@dataclass(frozen=True)
class Kinematics(_Section):
    """Root motion: harmonic (phi_A sin(wt), theta_0 + theta_A sin(wt + psi)), heave, or free (Fourier)."""

    key: ClassVar[str] = "kinematics"

    type: str = _enum("harmonic", "harmonic", "heave", "free", doc=(
        "Root motion: harmonic (flapping about the root), heave (2-D plunge; rigid wing only) or "
        "free (Fourier series of flap and pitch, see below)."))
    frequency: Value = _value(4.0, "(0, 1000]", 0.0, 1000.0, unit="Hz", doc="Flapping frequency f.")
    flap_amplitude: Value = _value(0.5, "[0, pi/2]", 0.0, pi / 2, unit="rad", doc="Flap amplitude phi_A (harmonic).")
    heave_amplitude: Value = _value(0.0, "[0, 100]", 0.0, 100.0, unit="m", doc="Heave amplitude h_A (heave).")
    pitch_mean: Value = _value(0.0, "[-pi/2, pi/2]", -pi / 2, pi / 2, unit="rad", doc=(
        "Mean feathering angle theta_0 (harmonic, heave)."))
    pitch_amplitude: Value = _value(0.0, "[0, pi/2]", 0.0, pi / 2, unit="rad", doc=(
        "Feathering amplitude theta_A (harmonic, heave)."))
    phase: Value = _value(pi / 2, "[-2pi, 2pi]", -2 * pi, 2 * pi, unit="rad", doc=(
        "Phase psi by which pitch leads flap (harmonic, heave)."))
    representation: str = _enum("fourier", "fourier", "collocated", doc=(
        "How free motion is represented (free): fourier (the series below), or collocated (flap and "
        "pitch angles and rates are states driven by accelerations held constant on each collocation "
        "interval: any periodic C1 motion)."))
    harmonics: int = _int(5, 1, _HARMONICS_MAX, unit="", doc="Number of harmonics K of the Fourier series (free).")
    flap: FourierSeries = _series_field(mean=False, doc=(
        "Flap angle phi(tau) = sum_K s_K sin(2 pi K tau) + c_K cos(2 pi K tau) (free)."))
    pitch: FourierSeries = _series_field(mean=True, doc=(
        "Pitch angle theta(tau) = mean + sum_K s_K sin(2 pi K tau) + c_K cos(2 pi K tau) (free)."))
    limits: AngleLimits = _limits_field(doc=(
        "Pointwise limits of the angles, rates and accelerations at every collocation point (free)."))
    trajectory: NodeTrajectory = _trajectory_field(doc=(
        "Collocated motion at the interval starts tau_k = k/N (collocated): lists flap_angle, "
        "flap_rate, flap_acceleration, pitch_angle, pitch_rate, pitch_acceleration of N = "
        "discretization.intervals numbers each (rad, rad/s, rad/s^2; accelerations held on interval k, "
        "summing to 0). evaluate replays it; solve starts from it. Absent: solve starts from the "
        "one-harmonic optimum (guess_from_harmonic) or a sine."))
    guess_from_harmonic: bool = _bool(True, doc=(
        "Solve the one-harmonic problem under the same limits first and start from its optimum (free)."))

    def _check(self) -> None:
        """Keys of the other types keep their defaults; ``type: free`` pads and anchors the series."""
        for name, series in _check_free(self).items():
            object.__setattr__(self, name, series)


@dataclass(frozen=True)
class WingRoot(_Section):
    """The flapping hinge (the wing's root) relative to the centre of mass, body axes (free flight)."""

    key: ClassVar[str] = "flight.wing_root"

    x: Value = _value(0.0, "[-10, 10]", -10.0, 10.0, unit="m", doc=(
        "Hinge ahead of the centre of mass (x forward); negative: the CoM is ahead of the shoulder."))
    z: Value = _value(0.0, "[-10, 10]", -10.0, 10.0, unit="m", doc="Hinge above the centre of mass (z up).")


@dataclass(frozen=True)
class Tail(_Section):
    """Horizontal tail: a flat lifting surface at (x, z) from the centre of mass (free flight)."""

    key: ClassVar[str] = "flight.tail"

    area: Value = _required_value("(0, 100]", 0.0, 100.0, unit="m^2", doc="Planform area S_t (required).")
    aspect_ratio: Value = _required_value("(0, 100]", 0.0, 100.0, unit="", doc=(
        "Aspect ratio AR_t (required): lift slope 2 pi AR / (AR + 2), induced drag C_L^2 / (pi AR)."))
    x: Value = _required_value("[-10, 10]", -10.0, 10.0, unit="m", doc=(
        "Position ahead of the centre of mass (required; negative: behind it)."))
    z: Value = _value(0.0, "[-10, 10]", -10.0, 10.0, unit="m", doc="Position above the centre of mass.")
    incidence: Value = _value(0.0, "[-pi/2, pi/2]", -pi / 2, pi / 2, unit="rad", doc=(
        "Incidence i_t to the body x axis, nose up: alpha_t = i_t + atan2(-(w + q x), u - q z)."))
    cd0: Value = _value(0.0, "[0, 10]", 0.0, 10.0, unit="", doc=(
        "Zero-lift drag coefficient: C_D = cd0 + C_L^2 / (pi AR)."))
    lift_slope: Value | None = _value(None, "(0, 20]", 0.0, 20.0, unit="1/rad", doc=(
        "Lift-curve slope a_t: C_L = a_t alpha_t; absent: 2 pi AR / (AR + 2)."))


@dataclass(frozen=True)
class Flight(_Section):
    """The bird: trimmed level flight (model trim) or free longitudinal flight (model longitudinal).

    Optional; needed by constraints.trim and the flight metrics. ``model: longitudinal`` (docs/theory.md
    §11.1) adds the body's pitch inertia, the hinge position and a tail, every number of
    them a possible decision variable.
    """

    key: ClassVar[str] = "flight"

    mass: float = _required_real("(0, 1e4]", 0.0, 1e4, unit="kg", doc=(
        "Mass m of the bird, both wings and the body (required in a flight block)."))
    gravity: float = _real(9.81, "(0, 100]", 0.0, 100.0, unit="m/s^2", doc="Gravitational acceleration g.")
    body_drag_area: float = _real(0.0, "[0, 100]", 0.0, 100.0, unit="m^2", doc=(
        "Drag area C_D S of the body: body drag 1/2 rho V^2 body_drag_area, shared by the two wings."))
    model: str = _enum("trim", "trim", "longitudinal", doc=(
        "trim: the wings balance cycle means at aero.airspeed (constraints.trim); longitudinal: the "
        "body flies (u, w, q, theta_b) and the orbit is that of the whole bird."),
        hashed_default=False)
    pitch_inertia: Value | None = _value(None, "(0, 1e4]", 0.0, 1e4, unit="kg m^2", doc=(
        "Pitch moment of inertia I_yy of the body without its wings about its own centre of mass "
        "(longitudinal; required there; massless wings: the bird's)."),
        hashed_default=False)
    wing_root: WingRoot = _record(WingRoot, optional=False, doc=(
        "The flapping hinge relative to the body's own centre of mass (without the wings), {x, z} "
        "(longitudinal)."))
    tail: Tail | None = _record(Tail, optional=True, doc=(
        "Horizontal tail {area, aspect_ratio, x, z, incidence, cd0, lift_slope} (longitudinal; absent: none)."))

    @property
    def weight(self) -> float:
        """``m g``, N: the lift both wings carry together in level flight."""
        return self.mass * self.gravity

    def body_drag(self, air_density: Any, airspeed: Any) -> Any:
        """Body drag ``1/2 rho V^2 body_drag_area``, N: the whole body's (each wing balances half).

        Generic over the argument type: floats give a float, CasADi symbols an expression (rho and
        V may be decision variables).
        """
        return 0.5 * air_density * airspeed**2 * self.body_drag_area

    def _check(self) -> None:
        """Free flight needs ``pitch_inertia``; trim leaves the free-flight keys at their defaults."""
        if self.model == "longitudinal":
            if self.pitch_inertia is None:
                raise _Invalid("flight.pitch_inertia", "required key missing with flight.model: longitudinal",
                               _field("flight", "pitch_inertia").metadata["range"].label)
            return
        for name in LONGITUDINAL_KEYS:
            if getattr(self, name) != _default(_field("flight", name)):
                raise _Invalid(f"flight.{name}", "is used only by free flight", _LONGITUDINAL_TEXT.format(name=name))


#: The allowed tail of a free-flight key written without ``flight.model: longitudinal``.
_LONGITUDINAL_TEXT = "flight.model: longitudinal, or no flight.{name}"


def _default(f: Field) -> Any:
    """The default value of a field (a fresh one for a default factory; MISSING if required)."""
    return f.default_factory() if f.default_factory is not MISSING else f.default


def _check_objective(sense: object, metric: object) -> None:
    """``sense`` in :data:`SENSES`, ``metric`` in :data:`OBJECTIVE_METRICS` (raises ``_Invalid``)."""
    if not isinstance(sense, str) or sense not in SENSES:
        raise _Invalid(f"objective.{_key(sense)}", _unknown_key(sense, SENSES), ", ".join(SENSES))
    _choice(metric, f"objective.{sense}", OBJECTIVE_METRICS)


@dataclass(frozen=True)
class Objective:
    """What the optimiser maximises or minimises; checked on construction."""

    metric: str = field(metadata={"unit": "", "doc": "One of OBJECTIVE_METRICS."})
    sense: str = field(metadata={"unit": "", "doc": "maximize or minimize."})

    def __post_init__(self) -> None:
        """Raises :class:`ProblemError` (file ``<python>``) for an unknown sense or metric."""
        with _filed(PYTHON_SOURCE):
            _check_objective(self.sense, self.metric)

    @property
    def sign(self) -> float:
        """-1 to maximise, +1 to minimise: the optimum minimises ``sign * metric``."""
        return -1.0 if self.sense == "maximize" else 1.0


@dataclass(frozen=True)
class Bound:
    """A constraint on a metric: ``min``/``max`` (either or both) or ``equal`` alone.

    Checked by the :class:`~flapocp.spec.problem.Problem` holding it (the rules depend on the metric).
    """

    min: float | None = field(default=None, metadata={
        "unit": "", "doc": "Lower bound, in the metric's unit (METRIC_UNITS); None if absent."})
    max: float | None = field(default=None, metadata={
        "unit": "", "doc": "Upper bound, in the metric's unit; None if absent."})
    equal: float | None = field(default=None, metadata={
        "unit": "", "doc": "Required value, in the metric's unit; None if absent (excludes min and max)."})


def _check_bound(path: str, metric: str, vals: Mapping[str, float]) -> Bound:
    """The :class:`Bound` ``vals`` (present keys, numbers) on ``metric`` (raises ``_Invalid``)."""
    if not vals:
        raise _Invalid(path, "needs at least one of min, max, equal", ", ".join(BOUND_KEYS))
    if "equal" in vals and len(vals) > 1:
        raise _Invalid(f"{path}.equal", "equal excludes min and max", "{equal: v} alone, or {min: a, max: b}")
    if "min" in vals and "max" in vals and vals["min"] > vals["max"]:
        raise _Invalid(f"{path}.max", f"min ({_fmt(vals['min'])}) > max ({_fmt(vals['max'])})",
                       f"max >= min ({_fmt(vals['min'])})")
    if metric in UPPER_BOUND_METRICS:
        # a maximum over the cycle (pointwise rows, flapocp/ocp/interval_rows.py) or over the
        # Floquet multipliers (flapocp/ocp/stability_constraint.py) is bounded from above only:
        # a lower bound would ask for a peak somewhere, which is neither smooth nor sensible
        if set(vals) != {"max"}:
            key = next(k for k in vals if k != "max")
            raise _Invalid(f"{path}.{key}", "only an upper bound is supported", "max: a number > 0")
        if not vals["max"] > 0:
            raise _Invalid(f"{path}.max", f"must be > 0, got {_fmt(vals['max'])}", "(0, inf)")
    return Bound(**vals)


@dataclass(frozen=True)
class Discretization(_Section):
    """Direct-collocation transcription of one period."""

    key: ClassVar[str] = "discretization"

    intervals: int = _int(40, 2, 5000, unit="", doc="Number of collocation intervals N over one period.")
    degree: int = _int(3, 1, 9, unit="", doc="Collocation polynomial degree.")
    scheme: str = _enum("radau", "radau", "legendre", doc="Collocation points: radau (Radau IIA) or legendre.")
    refinement_check: bool = _bool(True, doc=(
        "Re-solve at 2N after every solve and report verification.refinement_change."))
    auto_refine: bool = _bool(False, doc="Double N until the refinement change is below refinement_tolerance.")
    refinement_tolerance: float = _real(1e-4, "(0, 1)", 0.0, 1.0, unit="", doc=(
        "Relative change (objective and worst variable) that counts as grid-converged."))


@dataclass(frozen=True)
class Solver(_Section):
    """NLP solver settings."""

    key: ClassVar[str] = "solver"

    ipopt: Mapping[str, str | int | float] = _options(doc=(
        "IPOPT options passed through (names [a-z_0-9]+, scalar values; YAML booleans become "
        "IPOPT's yes/no; IPOPT checks each; CasADi's IPOPT has the linear solvers mumps and spral, and "
        "HSL's ma27 ... ma97 or Pardiso are refused unless hsllib or pardisolib names their library); read-only."))
    starts: int = _int(1, 1, 1000, unit="", doc="Number of multi-start solves.")
    time_limit: float = _real(0.0, "[0, 1e7]", 0.0, 1e7, unit="s", doc=(
        "Wall-clock cap of the whole solve: every IPOPT call, the fallbacks, the starts and the 2N check "
        "(0: none). A solve it stops ends with status time_limit and what it has; a 2N check it stops "
        "is skipped and says so. IPOPT stops at it (max_wall_time: the time left, at least 0.5 s) and "
        "each step checks it before it starts, but a model or NLP construction and the CVODES check of "
        "an answer run to their end, so a solve may end later by their time (docs/cli.md)."),
        hashed_default=False)
    compile: bool = _bool(False, doc=(
        "Compile the optimisation NLP's interval Jacobian and Hessian to C with the system compiler, "
        "cached on disk per model ($FLAPOCP_CACHE_DIR, else ~/.cache/flapocp); CasADi's VM if that fails."),
        hashed_default=False)
    threads: int = _int(1, 1, 64, unit="", doc=(
        "Threads for the interval maps inside the NLP's Jacobian and Lagrangian Hessian (CasADi's thread "
        "map over the collocation intervals; IPOPT, MUMPS and the objective and constraint evaluations stay "
        "on one). The same iterates and answer bit for bit; worth it where cores are free (not beside "
        "parallel workers)."), hashed_default=False)


_SECTIONS: dict[str, type] = {cls.key: cls for cls in (Wing, Structure, Aero, Kinematics, Discretization, Solver)}
#: Sections a problem may leave out altogether (``None``); no defaults of their own.
_OPTIONAL_SECTIONS: dict[str, type] = {Flight.key: Flight}
#: Every section, the optional ones last.
_ALL_SECTIONS: dict[str, type] = {**_SECTIONS, **_OPTIONAL_SECTIONS}


def _field(section: str, name: str) -> Field:
    """The dataclass field ``section.name`` of any section, optional ones included, or
    ``section.record.name`` of a nested record (``flight.tail.area``); KeyError if unknown."""
    head, _, sub = name.partition(".")
    for f in fields(_ALL_SECTIONS[section]):
        if f.name == head and not sub:
            return f
        if f.name == head and f.metadata.get("kind") == "record":
            for g in fields(f.metadata["cls"]):
                if g.name == sub:
                    return g
    raise KeyError(f"{section}.{name}")
