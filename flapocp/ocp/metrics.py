"""Cycle-averaged metrics (DESIGN.md §2 "Power and efficiency") from the quadrature states.

All metrics are scalar expressions of the averages and the parameters, so a ratio such as
the efficiency stays a ratio of scalars and the KKT matrix stays sparse.
"""

from __future__ import annotations

import casadi as ca

from flapocp.model.components import FixedBody
from flapocp.model.dynamics import QUADRATURE_NAMES, WingModel
from flapocp.spec import Flight

#: Which quadrature integrand is the mean power of each power model.
POWER_QUADRATURE = {"net": "power", "positive": "power_positive", "absolute": "power_absolute"}


def orbit_metrics(
    averages: ca.MX,
    p: ca.MX,
    power_model: str,
    model: WingModel,
    flap_amplitude: str | ca.MX = "kinematics.flap_amplitude",
    flight: Flight | None = None,
) -> dict[str, ca.MX]:
    """Metric expressions by name.

    ``efficiency = V_inf (T - D) / <P>``; ``strouhal = f A b / V_inf`` with ``A`` the flap
    amplitude, the parameter named ``flap_amplitude`` (free kinematics: the first harmonic's
    sine coefficient ``kinematics.flap.sin.1``; collocated: an expression, the first harmonic's
    amplitude; for heave: ``f h_A / V_inf``);
    ``reduced_frequency = omega c / (2 V_inf)``; ``strouhal_peak_to_peak = f A_tip / V_inf`` with
    the peak-to-peak tip excursion ``A_tip = 2 b sin A`` (Taylor, Nudds & Thomas 2003; heave:
    ``2 h_A``). With a ``flight`` block: ``cost_of_transport = 2 <P> / (m g V_inf)`` (both wings)
    and ``body_drag_power = 1/2 rho V_inf^3 (C_D S)_body / 2`` (per wing, W).
    """
    avg = {name: averages[i] for i, name in enumerate(QUADRATURE_NAMES)}
    par = model.parameters.entries(p)
    semi_span, chord = model.semi_span, model.chord
    airspeed = par["aero.airspeed"]
    frequency = par["kinematics.frequency"]
    net_thrust = avg["thrust"] - avg["drag"]
    mean_power = avg[POWER_QUADRATURE[power_model]]
    amplitude = par[flap_amplitude] if isinstance(flap_amplitude, str) else flap_amplitude
    strouhal, peak_to_peak = model.kinematics.strouhal(frequency, amplitude, semi_span, airspeed)
    extra = {}
    if flight is not None:
        density = par["aero.air_density"]
        extra = {
            "cost_of_transport": 2 * mean_power / (flight.weight * airspeed),
            "body_drag_power": flight.body_drag(density, airspeed) * airspeed / 2,
        }
    return {
        "mean_lift": avg["lift"],
        "mean_thrust": avg["thrust"],
        "mean_drag": avg["drag"],
        "net_thrust": net_thrust,
        "mean_power": mean_power,
        "efficiency": airspeed * net_thrust / mean_power,
        "strouhal": strouhal,
        "reduced_frequency": ca.pi * frequency * chord / airspeed,
        "strouhal_peak_to_peak": frequency * peak_to_peak / airspeed,
        **extra,
    }


def trim_rows(metrics: dict[str, ca.MX], p: ca.MX, model: WingModel, body: FixedBody) -> tuple[ca.MX, ca.MX, tuple[str, str]]:
    """``constraints: {trim: true}``: per wing mean_lift = m g / 2 and net_thrust = 1/2 rho V^2
    (C_D S)_body / 2 (the targets of ``body``, built from the problem the rows are for:
    ``FixedBody.trim_targets``), as the residuals of the two targets (N) and their labels."""
    par = model.parameters.entries(p)
    weight_share, drag_share, labels = body.trim_targets(par["aero.air_density"], par["aero.airspeed"])
    return metrics["mean_lift"] - weight_share, metrics["net_thrust"] - drag_share, labels
