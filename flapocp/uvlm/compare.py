"""How flapocp's strip models are held against the UVLM: the inviscid strip settings and the gap.

The UVLM is inviscid and has no stall, so a strip model is compared with it evaluated the same
way (docs/uvlm.md §5): no profile drag (``cd0 = cd_max = 0``) and the stall law moved out of
reach (``stall_angle = π/2``, where the sinusoidal law is ``a₀ sin α``), at the same wing,
flight and kinematics. ``wing.density = 0`` leaves the strip model's root power aerodynamic
only, like the UVLM's: the inertial power of the wing's mass averages to zero for
``power_model: net`` but not for ``positive`` or ``absolute``. A flexible wing keeps its mass
(:func:`inviscid_overrides`): its bending and twist depend on it, and the UVLM replays that
orbit with the structure's own power added (docs/uvlm.md §9).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from flapocp.uvlm.run import METRICS, UvlmResult

from flapocp.spec import Problem

__all__ = ["INVISCID_STRIP_OVERRIDES", "INVISCID_FLEXIBLE_OVERRIDES", "inviscid_overrides", "uvlm_gap"]

#: Overrides (dotted keys, as ``flapocp.load(name, overrides)``) that make a strip model
#: comparable with the UVLM.
INVISCID_STRIP_OVERRIDES: dict[str, Any] = {
    "aero.cd0": 0.0,
    "aero.cd_max": 0.0,
    "aero.stall_angle": math.pi / 2,
    "wing.density": 0.0,
}
#: The same for a flexible wing, which keeps its mass (a flexible wing needs one, and its orbit
#: depends on it).
INVISCID_FLEXIBLE_OVERRIDES: dict[str, Any] = {k: v for k, v in INVISCID_STRIP_OVERRIDES.items() if k != "wing.density"}


def inviscid_overrides(problem: Problem) -> dict[str, Any]:
    """:data:`INVISCID_FLEXIBLE_OVERRIDES` for a flexible wing, else :data:`INVISCID_STRIP_OVERRIDES`."""
    flexible = problem.structure.model == "flexible"
    return dict(INVISCID_FLEXIBLE_OVERRIDES if flexible else INVISCID_STRIP_OVERRIDES)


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
