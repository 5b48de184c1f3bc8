"""How flapocp's strip models are held against the UVLM: the inviscid strip settings and the gap.

The UVLM is inviscid and has no stall, so a strip model is compared with it evaluated the same
way (docs/uvlm.md §5): no profile drag (``cd0 = cd_max = 0``) and the stall law moved out of
reach (``stall_angle = π/2``, where the sinusoidal law is ``a₀ sin α``), at the same wing,
flight and kinematics. ``wing.density = 0`` leaves the strip model's root power aerodynamic
only, like the UVLM's: the inertial power of the wing's mass averages to zero for
``power_model: net`` but not for ``positive`` or ``absolute``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from flapocp.uvlm.run import METRICS, UvlmResult

__all__ = ["INVISCID_STRIP_OVERRIDES", "uvlm_gap"]

#: Overrides (dotted keys, as ``flapocp.load(name, overrides)``) that make a strip model
#: comparable with the UVLM.
INVISCID_STRIP_OVERRIDES: dict[str, Any] = {
    "aero.cd0": 0.0,
    "aero.cd_max": 0.0,
    "aero.stall_angle": math.pi / 2,
    "wing.density": 0.0,
}


def uvlm_gap(strip_metrics: Mapping[str, float], uvlm: UvlmResult) -> dict[str, float]:
    """``strip / UVLM − 1`` for each of the UVLM's metrics (mean_lift, mean_thrust, net_thrust,
    mean_power, efficiency).

    Parameters
    ----------
    strip_metrics : mapping
        A strip model's metrics (``Solution.metrics`` of ``flapocp.evaluate``), with the same
        wing, flight, kinematics and power model, evaluated with
        :data:`INVISCID_STRIP_OVERRIDES`.
    uvlm : UvlmResult
        The UVLM's run.

    Returns
    -------
    dict
        Metric -> relative gap; NaN where the UVLM's value is 0 or the strip model lacks it.
    """
    reference = uvlm.metrics()
    out = {}
    for name in METRICS:
        strip, ref = strip_metrics.get(name), reference[name]
        ok = strip is not None and ref != 0 and math.isfinite(ref)
        out[name] = float(strip) / ref - 1.0 if ok else math.nan
    return out
