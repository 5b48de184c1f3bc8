"""Cycle-averaged metrics (docs/metrics.md §2, §2.9) from the quadrature states.

All metrics are scalar expressions of the averages and the parameters, so a ratio such as
the efficiency stays a ratio of scalars and the KKT matrix stays sparse. The speed they are
measured at, the efficiency and the flight metrics depend on the body component
(:data:`BODY_METRICS`, by its type): the fixed body flies at ``aero.airspeed``; the free body
(``flight.model: longitudinal``) at its own cycle-mean horizontal speed, with its climb rate,
attitude and drag powers among the averages (``WingModel.quadrature_names``) and its
attitude's range over the collocation grid (:func:`state_ranges`).
"""

from __future__ import annotations

from typing import Any, Callable

import casadi as ca
import numpy as np

from flapocp.model.components import FixedBody, LongitudinalBody
from flapocp.model.dynamics import WingModel
from flapocp.model.unsteady import lagrange_matrix
from flapocp.spec import Flight

#: Which quadrature integrand is the mean power of each power model.
POWER_QUADRATURE = {"net": "power", "positive": "power_positive", "absolute": "power_absolute"}
#: Both wings draw power.
WINGS = 2
#: Uniform samples per collocation interval of a range metric's polynomials (:func:`state_ranges`).
RANGE_SAMPLES = 12


def _fixed_body_metrics(par: dict, avg: dict, mean_power: Any, net_thrust: Any,
                        flight: Flight | None) -> tuple[Any, dict[str, Any]]:
    """The fixed body's speed ``V_inf = aero.airspeed``, ``efficiency = V_inf (T - D) / <P>`` and,
    with a flight block, ``cost_of_transport = 2 <P> / (m g V_inf)`` and ``body_drag_power =
    1/2 rho V_inf^3 (C_D S)_body / 2`` (per wing)."""
    airspeed = par["aero.airspeed"]
    metrics = {"efficiency": airspeed * net_thrust / mean_power}
    if flight is not None:
        metrics["cost_of_transport"] = WINGS * mean_power / (flight.weight * airspeed)
        metrics["body_drag_power"] = flight.body_drag(par["aero.air_density"], airspeed) * airspeed / 2
    return airspeed, metrics


def _free_flight_metrics(par: dict, avg: dict, mean_power: Any, net_thrust: Any,
                         flight: Flight | None) -> tuple[Any, dict[str, Any]]:
    """Free flight (docs/metrics.md §2.9): the speed ``V = flight_speed = <u cos theta_b - w sin theta_b>``;
    ``efficiency = <P_drag,body + P_drag,tail> / 2 <P>`` (the power the body and tail dissipate
    over the wings' input power), ``cost_of_transport = 2 <P> / (m g V)``, ``body_drag_power =
    <1/2 rho |v|^3 (C_D S)_body> / 2`` (per wing), ``climb_rate = <dh/dt>``, ``body_pitch_mean =
    <theta_b>``."""
    speed = avg["horizontal_speed"]
    return speed, {
        "efficiency": (avg["body_drag_power"] + avg["tail_drag_power"]) / (WINGS * mean_power),
        "cost_of_transport": WINGS * mean_power / (flight.weight * speed),
        "body_drag_power": avg["body_drag_power"] / WINGS,
        "flight_speed": speed,
        "climb_rate": avg["climb_rate"],
        "body_pitch_mean": avg["body_pitch"],
    }


#: The body-dependent metrics of each body component: ``(par, averages, <P>, T - D, flight) ->
#: (the speed the Strouhal numbers are measured at, {metric: expression})``.
BODY_METRICS: dict[type, Callable[..., tuple[Any, dict[str, Any]]]] = {
    FixedBody: _fixed_body_metrics,
    LongitudinalBody: _free_flight_metrics,
}


def orbit_metrics(
    averages: ca.MX,
    p: ca.MX,
    power_model: str,
    model: WingModel,
    flap_amplitude: str | ca.MX = "kinematics.flap_amplitude",
    flight: Flight | None = None,
) -> dict[str, ca.MX]:
    """Metric expressions by name.

    ``strouhal = f A b / V`` with ``A`` the flap amplitude, the parameter named ``flap_amplitude``
    (free kinematics: the first harmonic's sine coefficient ``kinematics.flap.sin.1``; collocated:
    an expression, the first harmonic's amplitude; for heave: ``f h_A / V``);
    ``reduced_frequency = omega c / (2 V)``; ``strouhal_peak_to_peak = f A_tip / V`` with the
    peak-to-peak tip excursion ``A_tip = 2 b sin A`` (Taylor, Nudds & Thomas 2003; heave:
    ``2 h_A``). ``V`` and the efficiency and flight metrics are the body's (:data:`BODY_METRICS`):
    ``V_inf`` for the fixed body, the flight speed under free flight.
    """
    avg = {name: averages[i] for i, name in enumerate(model.quadrature_names)}
    par = model.parameters.entries(p)
    semi_span, chord = model.semi_span, model.chord
    frequency = par["kinematics.frequency"]
    net_thrust = avg["thrust"] - avg["drag"]
    mean_power = avg[POWER_QUADRATURE[power_model]]
    body = model.components.body
    speed, body_metrics = BODY_METRICS[type(body)](par, avg, mean_power, net_thrust,
                                                   body.flight if flight is None else flight)
    amplitude = par[flap_amplitude] if isinstance(flap_amplitude, str) else flap_amplitude
    strouhal, peak_to_peak = model.kinematics.strouhal(frequency, amplitude, semi_span, speed)
    efficiency = body_metrics.pop("efficiency")
    return {
        "mean_lift": avg["lift"],
        "mean_thrust": avg["thrust"],
        "mean_drag": avg["drag"],
        "net_thrust": net_thrust,
        "mean_power": mean_power,
        "efficiency": efficiency,
        "strouhal": strouhal,
        "reduced_frequency": ca.pi * frequency * chord / speed,
        "strouhal_peak_to_peak": frequency * peak_to_peak / speed,
        **body_metrics,
    }


def state_ranges(model: WingModel, transcription: Any) -> dict[str, ca.MX]:
    """On the grid of ``transcription`` (an ``ocp.collocation.Transcription``, a sibling module
    this one may not import), the body's range metrics (``ranges``: metric -> state): ``max - min`` of the state's
    collocation polynomials, sampled at :data:`RANGE_SAMPLES` uniform points of every interval
    (both ends included), in the state's own unit. The nodes alone would miss the extrema by
    1.0e-4 of the oracle's range (tail_stable, 40 Radau-3 intervals); the samples are a fixed
    linear map of the nodes."""
    layout = transcription.layout
    if not model.components.body.ranges or not layout.size:
        return {}
    nx, degree = layout.state_count, layout.degree
    blocks = ca.reshape(transcription.w, layout.block, layout.intervals)
    basis = ca.DM(lagrange_matrix(transcription.scheme.nodes, np.linspace(0.0, 1.0, RANGE_SAMPLES)))  # (samples, d + 1)
    out = {}
    for metric, state in model.components.body.ranges.items():
        index = model.layout.index(state)
        rows = [index + nx * j for j in range(degree + 1)]
        values = ca.vec(ca.mtimes(basis, blocks[rows, :])) * float(transcription.state_scale[index])
        out[metric] = ca.mmax(values) - ca.mmin(values)
    return out


def trim_rows(metrics: dict[str, ca.MX], p: ca.MX, model: WingModel, body: FixedBody) -> tuple[ca.MX, ca.MX, tuple[str, str]]:
    """``constraints: {trim: true}``: per wing mean_lift = m g / 2 and net_thrust = 1/2 rho V^2
    (C_D S)_body / 2 (the targets of ``body``, built from the problem the rows are for:
    ``FixedBody.trim_targets``), as the residuals of the two targets (N) and their labels."""
    par = model.parameters.entries(p)
    weight_share, drag_share, labels = body.trim_targets(par["aero.air_density"], par["aero.airspeed"])
    return metrics["mean_lift"] - weight_share, metrics["net_thrust"] - drag_share, labels
