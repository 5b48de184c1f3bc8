"""The metrics of a problem: their names in order, SI units, one-line meanings, and which of them
an objective may name or a constraint needs (re-exported by :mod:`flapocp.spec.schema`).

The metrics (:data:`METRICS`) keep their order; new ones are appended. Which of them an
objective may name (:data:`OBJECTIVE_METRICS`), which take only ``{max: r}``
(:data:`UPPER_BOUND_METRICS`) and which need a flexible wing (:data:`FLEXIBLE_METRICS`), a flight
block (:data:`FLIGHT_METRICS`) or free flight (:data:`LONGITUDINAL_METRICS`) is declared here and
enforced by the problem.
"""

from __future__ import annotations

__all__ = [
    "METRICS", "METRIC_UNITS", "REPORTED_METRIC_UNITS", "METRIC_DOCS", "OBJECTIVE_METRICS", "UPPER_BOUND_METRICS", "RANGE_METRICS",
    "FLEXIBLE_METRICS", "FLIGHT_METRICS", "LONGITUDINAL_METRICS", "LONGITUDINAL_KEYS", "TRIM_METRICS",
    "SIGN_RTOL", "price_unit", "efficiency_regime",
]

METRICS: tuple[str, ...] = (
    "mean_lift", "mean_thrust", "mean_drag", "net_thrust", "mean_power",
    "efficiency", "strouhal", "reduced_frequency", "peak_root_stress", "spectral_radius",
    "strouhal_peak_to_peak", "peak_tip_deflection", "peak_tip_twist", "cost_of_transport",
    "body_drag_power", "flight_speed", "climb_rate", "body_pitch_mean", "body_pitch_range",
)
#: SI unit of every metric ("" when dimensionless).
METRIC_UNITS: dict[str, str] = {
    "mean_lift": "N", "mean_thrust": "N", "mean_drag": "N", "net_thrust": "N", "mean_power": "W",
    "efficiency": "", "strouhal": "", "reduced_frequency": "", "peak_root_stress": "Pa",
    "spectral_radius": "", "strouhal_peak_to_peak": "", "peak_tip_deflection": "m",
    "peak_tip_twist": "rad", "cost_of_transport": "", "body_drag_power": "W", "flight_speed": "m/s",
    "climb_rate": "m/s", "body_pitch_mean": "rad", "body_pitch_range": "rad",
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
    if bottom.count("/") == 1 and " " not in bottom and not bottom.startswith("1/"):
        # per m/s: a dimensionless objective is in s/m, a dimensional one in W s/m ("1/m/s" misread)
        numerator, denominator = bottom.split("/")
        return f"{denominator}/{numerator}" if not top else f"{top} {denominator}/{numerator}"
    return f"{top or '1'}/{f'({bottom})' if ' ' in bottom or '/' in bottom else bottom}"


#: net thrust or mean power counts as negative below this fraction of the forces' or power's own
#: scale (a net_thrust >= 0 bound ends about 1e-9 N below zero: still a thrusting wing)
SIGN_RTOL = 1e-6


def efficiency_regime(metrics: dict[str, float]) -> str | None:
    """What a run whose ``efficiency = V (T - D) / <P>`` is not a propulsive efficiency is instead:
    ``"a windmilling wing"`` (mean power <= 0: the air drives the wing), ``"a drag-producing
    wing"`` (net thrust < 0 at positive power); None when it is one (or a metric is missing).

    A free-flying bird (its metrics carry ``flight_speed``) has the efficiency of docs/metrics.md §2.9, the
    body's and tail's drag power over the wings' power: its wings balance the body's and tail's
    drag, so a negative body-axis net thrust of the wings is what level flight needs, not a
    drag-producing wing; only a windmilling wing is flagged there."""
    power, net, thrust, drag = (metrics.get(key) for key in ("mean_power", "net_thrust", "mean_thrust", "mean_drag"))
    if "efficiency" not in metrics or power is None or net is None:
        return None
    if power <= 0.0:
        return "a windmilling wing"
    if "flight_speed" in metrics:
        return None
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
    "efficiency": ("propulsive efficiency V (T - D) / <P>; free flight: the body's and tail's drag power over both "
                   "wings' power <P_drag,body + P_drag,tail> / 2 <P>"),
    "strouhal": "Strouhal number f phi_A b / V (heave: f h_A / V; free flight: V the flight speed)",
    "reduced_frequency": "reduced frequency omega c / (2 V) (free flight: V the flight speed)",
    "peak_root_stress": "largest root bending face stress |sigma| over the collocation points",
    "spectral_radius": "largest modulus of the Floquet multipliers of the periodic orbit",
    "strouhal_peak_to_peak": (
        "Strouhal number of the peak-to-peak tip excursion f A_tip / V (Taylor et al. 2003): "
        "A_tip = 2 b sin(phi_A) (harmonic), 2 h_A (heave), 2 b sin(s_1) with s_1 the first flap harmonic (free)"),
    "peak_tip_deflection": (
        "largest elastic tip deflection |w(b, t)| over the collocation points (flexible wing)"),
    "peak_tip_twist": "largest elastic twist at the tip |theta_e(b, t)| over the collocation points (flexible wing)",
    "cost_of_transport": (
        "cost of transport 2 <P> / (m g V): <P> the mean_power of one wing (two wings), m and g of the flight block; "
        "free flight: V the flight speed"),
    "body_drag_power": (
        "body drag power per wing 1/2 rho V^3 body_drag_area / 2 (the body's drag power shared by the two wings); "
        "free flight: <1/2 rho |v|^3 body_drag_area> / 2 at the body's own velocity"),
    "flight_speed": "free flight: cycle-averaged horizontal speed <u cos(theta_b) - w sin(theta_b)> of the body",
    "climb_rate": "free flight: cycle-averaged climb rate <dh/dt> = <u sin(theta_b) + w cos(theta_b)>",
    "body_pitch_mean": "free flight: cycle mean of the body's nose-up pitch attitude theta_b",
    "body_pitch_range": "free flight: max - min of the body pitch attitude theta_b over the cycle",
}
#: Metrics an objective may name: the cycle averages and the Strouhal numbers (the peaks and the
#: spectral radius are maxima over the cycle / the multipliers, bounded from above by constraints
#: only; the body drag power is set by the flight condition, not by the wing).
OBJECTIVE_METRICS: tuple[str, ...] = (*METRICS[:8], "strouhal_peak_to_peak", "cost_of_transport")
#: Metrics that accept only an upper bound ``{max: r}`` with ``r > 0``.
UPPER_BOUND_METRICS: tuple[str, ...] = ("peak_root_stress", "peak_tip_deflection", "peak_tip_twist",
                                        "spectral_radius")
#: Metrics that are a max - min over the cycle: evaluate reports any bound on them, a solve takes
#: ``{max: x}`` only (the rows of a band at every grid point, ``flapocp/ocp/pitch_band.py``); a
#: bound from below would be a choice of which points are the extremes, not a smooth constraint.
RANGE_METRICS: tuple[str, ...] = ("body_pitch_range",)
#: Metrics of the elastic wing: they need ``structure.model: flexible`` (and a flapping wing).
FLEXIBLE_METRICS: tuple[str, ...] = ("peak_tip_deflection", "peak_tip_twist")
#: Metrics that need a ``flight`` block (its mass, gravity or body drag area).
FLIGHT_METRICS: tuple[str, ...] = ("cost_of_transport", "body_drag_power")
#: Metrics of the freely flying body: they need ``flight.model: longitudinal`` (constraints only).
LONGITUDINAL_METRICS: tuple[str, ...] = ("flight_speed", "climb_rate", "body_pitch_mean", "body_pitch_range")
#: The keys of the flight block that only free flight (``flight.model: longitudinal``) uses.
LONGITUDINAL_KEYS: tuple[str, ...] = ("pitch_inertia", "wing_root", "tail")
#: The metrics ``constraints: {trim: true}`` fixes (so they cannot be constrained besides it).
TRIM_METRICS: tuple[str, ...] = ("mean_lift", "net_thrust")
