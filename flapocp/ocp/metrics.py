"""Cycle-averaged metrics (DESIGN.md §2 "Power and efficiency") from the quadrature states.

All metrics are scalar expressions of the averages and the parameters, so a ratio such as
the efficiency stays a ratio of scalars and the KKT matrix stays sparse.
"""

from __future__ import annotations

import casadi as ca

from flapocp.model.dynamics import PARAMETER_NAMES, QUADRATURE_NAMES

#: Which quadrature integrand is the mean power of each power model.
POWER_QUADRATURE = {"net": "power", "positive": "power_positive", "absolute": "power_absolute"}


def orbit_metrics(
    averages: ca.MX,
    p: ca.MX,
    power_model: str,
    semi_span: float,
    chord: float,
    plunge_shape: str,
) -> dict[str, ca.MX]:
    """Metric expressions by name.

    ``efficiency = V_inf (T - D) / <P>``; ``strouhal = f A b / V_inf`` with ``A`` the flap
    amplitude (for heave: ``f h_A / V_inf``); ``reduced_frequency = omega c / (2 V_inf)``.
    """
    avg = {name: averages[i] for i, name in enumerate(QUADRATURE_NAMES)}
    par = {name: p[i] for i, name in enumerate(PARAMETER_NAMES)}
    airspeed = par["aero.airspeed"]
    frequency = par["kinematics.frequency"]
    net_thrust = avg["thrust"] - avg["drag"]
    mean_power = avg[POWER_QUADRATURE[power_model]]
    if plunge_shape == "heave":
        strouhal = frequency * par["kinematics.heave_amplitude"] / airspeed
    else:
        strouhal = frequency * par["kinematics.flap_amplitude"] * semi_span / airspeed
    return {
        "mean_lift": avg["lift"],
        "mean_thrust": avg["thrust"],
        "mean_drag": avg["drag"],
        "net_thrust": net_thrust,
        "mean_power": mean_power,
        "efficiency": airspeed * net_thrust / mean_power,
        "strouhal": strouhal,
        "reduced_frequency": ca.pi * frequency * chord / airspeed,
    }
