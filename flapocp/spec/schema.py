"""The sections of a problem file: frozen dataclasses that validate themselves, and the constants.

Every field carries its rule (``kind``, ``range`` or ``choices``), its SI ``unit`` (``""`` when
dimensionless) and a one-line ``doc`` in its dataclass ``metadata`` (declared with the helpers
of :mod:`flapocp.spec.fields`); one generic validator (:func:`_check_field`) applies the rules,
both for the parser and in ``__post_init__``. So a section built in Python (or by
:func:`dataclasses.replace`) is checked exactly like one read from a file, and a mistake raises
:class:`~flapocp.spec.errors.ProblemError` with the file ``<python>``. :class:`Bounded`,
:class:`Bound` and the records of free kinematics (:mod:`flapocp.spec.free_kinematics`) are
plain records checked by the section or problem that holds them (only there are the key path
and the field's range known); the top-level :class:`~flapocp.spec.problem.Problem` is in
:mod:`flapocp.spec.problem`. :class:`Flight` (the bird in trimmed level flight) is the one
optional section: ``Problem.flight`` is ``None`` when the file has no ``flight`` block.

The metrics (:data:`METRICS`) keep their order; new ones are appended. Which of them an
objective may name (:data:`OBJECTIVE_METRICS`), which take only ``{max: r}``
(:data:`UPPER_BOUND_METRICS`) and which need a flexible wing (:data:`FLEXIBLE_METRICS`) or a
flight block (:data:`FLIGHT_METRICS`) is declared here and enforced by the problem.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import Field, dataclass, field, fields
from math import pi
from typing import Any, ClassVar

from flapocp.spec.checks import VARIABLE_KEYS, _choice, _fmt, _integer, _ipopt, _key, _ranged, _show, _unknown_key
from flapocp.spec.errors import PYTHON_SOURCE, _filed, _Invalid
from flapocp.spec.fields import (
    Bounded, FrozenMap, Value, _bool, _enum, _int, _options, _real, _required_real, _value, _value_leaf,
)
from flapocp.spec.free_kinematics import (
    _FOURIER_TEXT, _HARMONICS_MAX, FOURIER_PATHS, AngleLimits, FourierSeries, NodeTrajectory, _check_free,
    _check_limits, _check_trajectory, _trajectory_field,
    _check_series, _limits_field, _series_field,
)

__all__ = [
    "METRICS", "METRIC_UNITS", "REPORTED_METRIC_UNITS", "METRIC_DOCS", "OBJECTIVE_METRICS", "UPPER_BOUND_METRICS",
    "FLEXIBLE_METRICS", "FLIGHT_METRICS", "TRIM_METRICS", "FREE_ALLOWED", "FOURIER_PATHS", "POWER_MODELS",
    "SENSES", "BOUND_KEYS", "VARIABLE_KEYS",
    "FrozenMap", "Bounded", "Value", "FourierSeries", "AngleLimits", "Wing", "Structure", "Aero",
    "Kinematics", "Flight", "Objective", "Bound", "Discretization", "Solver",
]

METRICS: tuple[str, ...] = (
    "mean_lift", "mean_thrust", "mean_drag", "net_thrust", "mean_power",
    "efficiency", "strouhal", "reduced_frequency", "peak_root_stress", "spectral_radius",
    "strouhal_peak_to_peak", "peak_tip_deflection", "peak_tip_twist", "cost_of_transport",
    "body_drag_power",
)
#: SI unit of every metric ("" when dimensionless).
METRIC_UNITS: dict[str, str] = {
    "mean_lift": "N", "mean_thrust": "N", "mean_drag": "N", "net_thrust": "N", "mean_power": "W",
    "efficiency": "", "strouhal": "", "reduced_frequency": "", "peak_root_stress": "Pa",
    "spectral_radius": "", "strouhal_peak_to_peak": "", "peak_tip_deflection": "m",
    "peak_tip_twist": "rad", "cost_of_transport": "", "body_drag_power": "W",
}


def price_unit(objective: str | None, metric: str) -> str | None:
    """The unit of d objective / d bound of ``metric``: ``1/N`` for efficiency per newton,
    ``W/N``, ``""`` when both share a unit; None when either metric is unknown."""
    if objective not in METRIC_UNITS or metric not in METRIC_UNITS:
        return None
    top, bottom = METRIC_UNITS[objective], METRIC_UNITS[metric]
    if top == bottom:
        return ""
    if not bottom:
        return top
    return f"{top or '1'}/{f'({bottom})' if ' ' in bottom else bottom}"


#: net thrust or mean power counts as negative below this fraction of the forces' or power's own
#: scale (a net_thrust >= 0 bound ends about 1e-9 N below zero: still a thrusting wing)
SIGN_RTOL = 1e-6


def efficiency_regime(metrics: dict[str, float]) -> str | None:
    """What a run whose ``efficiency = V (T - D) / <P>`` is not a propulsive efficiency is instead:
    ``"a windmilling wing"`` (mean power <= 0: the air drives the wing), ``"a drag-producing
    wing"`` (net thrust < 0 at positive power); None when it is one (or a metric is missing)."""
    power, net, thrust, drag = (metrics.get(key) for key in ("mean_power", "net_thrust", "mean_thrust", "mean_drag"))
    if "efficiency" not in metrics or power is None or net is None:
        return None
    if power <= 0.0:
        return "a windmilling wing"
    forces = abs(thrust or 0.0) + abs(drag or 0.0)
    return "a drag-producing wing" if net < -SIGN_RTOL * forces else None


#: Units of every reported metric: :data:`METRIC_UNITS` and those of free kinematics (reported
#: only, never objectives or constraints: kinematics.limits bounds them).
REPORTED_METRIC_UNITS: dict[str, str] = {**METRIC_UNITS, "peak_flap_angle": "rad", "pitch_range": "rad",
                                         "harmonic_content": ""}
#: One-line meaning of every metric.
METRIC_DOCS: dict[str, str] = {
    "mean_lift": "cycle-averaged lift L",
    "mean_thrust": "cycle-averaged thrust T",
    "mean_drag": "cycle-averaged drag D",
    "net_thrust": "T - D",
    "mean_power": "cycle-averaged aerodynamic power <P> (per power_model)",
    "efficiency": "propulsive efficiency V (T - D) / <P>",
    "strouhal": "Strouhal number f phi_A b / V (heave: f h_A / V)",
    "reduced_frequency": "reduced frequency omega c / (2 V)",
    "peak_root_stress": "largest root bending face stress |sigma| over the collocation points",
    "spectral_radius": "largest modulus of the Floquet multipliers of the periodic orbit",
    "strouhal_peak_to_peak": (
        "Strouhal number of the peak-to-peak tip excursion f A_tip / V (Taylor et al. 2003): "
        "A_tip = 2 b sin(phi_A) (harmonic), 2 h_A (heave), 2 b sin(s_1) with s_1 the first flap harmonic (free)"),
    "peak_tip_deflection": (
        "largest elastic tip deflection |w(b, t)| over the collocation points (flexible wing)"),
    "peak_tip_twist": "largest elastic twist at the tip |theta_e(b, t)| over the collocation points (flexible wing)",
    "cost_of_transport": (
        "cost of transport 2 <P> / (m g V): <P> the mean_power of one wing (two wings), m and g of the flight block"),
    "body_drag_power": (
        "body drag power per wing 1/2 rho V^3 body_drag_area / 2 (the body's drag power shared by the two wings)"),
}
#: Metrics an objective may name: the cycle averages and the Strouhal numbers (the peaks and the
#: spectral radius are maxima over the cycle / the multipliers, bounded from above by constraints
#: only; the body drag power is set by the flight condition, not by the wing).
OBJECTIVE_METRICS: tuple[str, ...] = (*METRICS[:8], "strouhal_peak_to_peak", "cost_of_transport")
#: Metrics that accept only an upper bound ``{max: r}`` with ``r > 0``.
UPPER_BOUND_METRICS: tuple[str, ...] = ("peak_root_stress", "peak_tip_deflection", "peak_tip_twist",
                                        "spectral_radius")
#: Metrics of the elastic wing: they need ``structure.model: flexible`` (and a flapping wing).
FLEXIBLE_METRICS: tuple[str, ...] = ("peak_tip_deflection", "peak_tip_twist")
#: Metrics that need a ``flight`` block (its mass, gravity or body drag area).
FLIGHT_METRICS: tuple[str, ...] = ("cost_of_transport", "body_drag_power")
#: The metrics ``constraints: {trim: true}`` fixes (so they cannot be constrained besides it).
TRIM_METRICS: tuple[str, ...] = ("mean_lift", "net_thrust")
FREE_ALLOWED: tuple[str, ...] = (
    "kinematics.frequency", "kinematics.flap_amplitude", "kinematics.heave_amplitude",
    "kinematics.pitch_mean", "kinematics.pitch_amplitude", "kinematics.phase",
    "structure.youngs_modulus", "aero.airspeed", "aero.air_density", "aero.stall_angle",
    "aero.lift_slope", "aero.cd0", "aero.cd_max", "aero.cm_ac", "wing.thickness", *FOURIER_PATHS,
)
#: :data:`FREE_ALLOWED` in words (the Fourier coefficients as patterns), for messages.
_FREE_TEXT = ", ".join(FREE_ALLOWED[:-len(FOURIER_PATHS)]) + ", " + _FOURIER_TEXT
POWER_MODELS: tuple[str, ...] = ("net", "positive", "absolute")
SENSES: tuple[str, ...] = ("maximize", "minimize")
BOUND_KEYS: tuple[str, ...] = ("min", "max", "equal")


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
    if kind == "value":
        return _value_leaf(v, path, meta["range"])
    if isinstance(v, (dict, Bounded)):
        raise _Invalid(path, "cannot be a decision variable", _FREE_TEXT)
    if kind == "int":
        return _integer(v, path, meta)
    return _ranged(v, path, meta["range"])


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


@dataclass(frozen=True)
class Aero(_Section):
    """Aerodynamic model and flight condition."""

    key: ClassVar[str] = "aero"

    model: str = _enum("quasi_steady", "quasi_steady", "theodorsen", "finite_span", doc=(
        "Aerodynamic model: quasi_steady strips (the seed's), theodorsen (unsteady 2-D strips, lag "
        "states) or finite_span (theodorsen corrected by a lifting line: induced downwash and drag, "
        "tip loss)."))
    air_density: Value = _value(1.225, "[0, 100]", 0.0, 100.0, unit="kg/m^3", doc="Air density rho.")
    airspeed: Value = _value(6.0, "(0, 1000]", 0.0, 1000.0, unit="m/s", doc="Flight speed V.")
    stall_angle: Value = _value(0.7, "(0, pi/2]", 0.0, pi / 2, unit="rad", doc="Stall angle of attack alpha_s.")
    lift_slope: Value = _value(2 * pi, "(0, 20]", 0.0, 20.0, unit="1/rad", doc="Lift-curve slope.")
    cd0: Value = _value(0.02, "[0, 10]", 0.0, 10.0, unit="", doc="Zero-lift drag coefficient.")
    cd_max: Value = _value(1.0, "[0, 10]", 0.0, 10.0, unit="", doc="Drag coefficient of the fully stalled plate.")
    cm_ac: Value = _value(0.0, "[-1, 1]", -1.0, 1.0, unit="", doc=(
        "Pitching-moment coefficient about the aerodynamic centre."))
    strips: int = _int(10, 1, 200, unit="", doc="Number of spanwise strips (Gauss points).")
    lag_states: int = _int(2, choices=(2, 4, 6, 8), unit="", doc=(
        "Aerodynamic lag states per strip (theodorsen, finite_span; accepted for any model)."))
    lag_nodes: int = _int(0, 0, 200, unit="", doc=(
        "Spanwise Gauss nodes that carry the lag states, interpolated to the strips (theodorsen, "
        "finite_span); 0 or >= strips: one set per strip. Fewer states, a cheaper NLP: 5 nodes moved "
        "the flagship's theodorsen optimum by < 1e-6 (finite_span: 4e-3, see docs/performance.md)."),
        hashed_default=False)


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
class Flight(_Section):
    """The bird in trimmed level flight (optional; needed by constraints.trim and the flight metrics)."""

    key: ClassVar[str] = "flight"

    mass: float = _required_real("(0, 1e4]", 0.0, 1e4, unit="kg", doc=(
        "Mass m of the bird, both wings and the body (required in a flight block)."))
    gravity: float = _real(9.81, "(0, 100]", 0.0, 100.0, unit="m/s^2", doc="Gravitational acceleration g.")
    body_drag_area: float = _real(0.0, "[0, 100]", 0.0, 100.0, unit="m^2", doc=(
        "Drag area C_D S of the body: body drag 1/2 rho V^2 body_drag_area, shared by the two wings."))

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
        "IPOPT's yes/no; IPOPT checks each); read-only."))
    starts: int = _int(1, 1, 1000, unit="", doc="Number of multi-start solves.")
    time_limit: float = _real(0.0, "[0, 1e7]", 0.0, 1e7, unit="s", doc=(
        "Wall-clock cap of the whole solve: every IPOPT call, the fallbacks, the starts and the 2N check "
        "(0: none). A solve it stops ends with status time_limit and what it has; a 2N check it stops "
        "is skipped and says so."), hashed_default=False)
    compile: bool = _bool(False, doc=(
        "Compile the optimisation NLP's interval Jacobian and Hessian to C with the system compiler, "
        "cached on disk per model ($FLAPOCP_CACHE_DIR, else ~/.cache/flapocp); CasADi's VM if that fails."),
        hashed_default=False)


_SECTIONS: dict[str, type] = {cls.key: cls for cls in (Wing, Structure, Aero, Kinematics, Discretization, Solver)}
#: Sections a problem may leave out altogether (``None``); no defaults of their own.
_OPTIONAL_SECTIONS: dict[str, type] = {Flight.key: Flight}
#: Every section, the optional ones last.
_ALL_SECTIONS: dict[str, type] = {**_SECTIONS, **_OPTIONAL_SECTIONS}


def _field(section: str, name: str) -> Field:
    """The dataclass field ``section.name`` of any section, optional ones included (KeyError if unknown)."""
    for f in fields(_ALL_SECTIONS[section]):
        if f.name == name:
            return f
    raise KeyError(f"{section}.{name}")
