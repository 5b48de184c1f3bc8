"""The flexible wing's part of a UVLM run: its orbit, its chain of sections, its power, its errors.

:func:`flexible_replay` takes the orbit (a Solution of ``flapocp.evaluate`` of the problem, or an
:class:`~flapocp.uvlm.elastic.ElasticOrbit`), fits it
(:func:`~flapocp.uvlm.elastic.elastic_orbit`) and chooses the chain: one cross section per
spanwise panel boundary (cosine spacing), at least ``spanwise_panels`` panels, and more until
the straight panels follow the orbit's w and θ to :data:`REPLAY_TOLERANCE` of the tip's plunge
and pitch ranges (:meth:`~flapocp.uvlm.chain.ChainReplay.span_error`).

After the run, :func:`flexible_power` gives the root power per step,
``P = P_air + P_struct``: the panels' aerodynamic power (:func:`flapocp.uvlm.power.panel_power`)
plus what the wing's own mass, spring and damping take (:func:`~flapocp.uvlm.elastic.structural_power`,
flapocp's structural matrices on the replayed motion). Over a period this is
``⟨P_air⟩ + ⟨q̇ᵀ C q̇⟩``, the counterpart of flapocp's root power ⟨M φ̇ + M_θ θ̇_root⟩ on the same
orbit. :func:`tip_error` measures the replayed tip against the orbit's in Ptera's own mesh.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from flapocp.spec import Problem, ProblemError
from flapocp.uvlm.chain import ChainReplay, cosine_stations
from flapocp.uvlm.elastic import ElasticOrbit, elastic_orbit, structural_power
from flapocp.uvlm.geometry import WingGeometry
from flapocp.uvlm.kinematics import RootKinematics
from flapocp.uvlm.power import panel_power

__all__ = ["FlexibleReplay", "flexible_replay", "flexible_power", "tip_error", "REPLAY_TOLERANCE",
           "MAX_CHAIN_PANELS"]

#: The chain's straight panels follow the orbit's w and θ to this fraction of the tip's plunge
#: and pitch ranges (the issue's 1 %).
REPLAY_TOLERANCE = 0.01
#: Most spanwise panels (= chain segments) the refinement may reach.
MAX_CHAIN_PANELS = 64


@dataclass(frozen=True)
class FlexibleReplay:
    """The chosen chain and what it costs in accuracy.

    Attributes
    ----------
    chain : ChainReplay
        The section motions.
    panels : int
        Spanwise panels = chain segments (cross sections − 1).
    span_error : dict
        ``plunge`` and ``pitch``: the chain's resolution error relative to the tip's ranges.
    fit_residual : float
        The orbit fit's largest relative misfit at the orbit's grid points.
    """

    chain: ChainReplay
    panels: int
    span_error: dict[str, float]
    fit_residual: float


def _orbit(problem: Problem, kinematics: RootKinematics, orbit: Any) -> ElasticOrbit:
    """The modal orbit: given, or fitted from a given Solution (``flapocp.evaluate`` of ``problem``)."""
    if isinstance(orbit, ElasticOrbit):
        return orbit
    if orbit is None:
        raise ProblemError("evaluate_uvlm", "orbit", "a flexible wing needs the orbit to replay",
                           "orbit=flapocp.evaluate(problem) (or an ElasticOrbit)")
    solution = orbit
    if not solution.success or not solution.metrics_verified:
        raise ProblemError(problem.error_file, "structure.model", f"flexible: flapocp found no periodic orbit to "
                           f"replay ({solution.status})", "a problem whose evaluate converges")
    return elastic_orbit(problem, solution.trajectories, kinematics.frequency)


def flexible_replay(problem: Problem, geometry: WingGeometry, kinematics: RootKinematics, orbit: Any,
                    spanwise_panels: int) -> FlexibleReplay:
    """The orbit of ``problem`` on the coarsest chain of at least ``spanwise_panels`` panels that
    meets :data:`REPLAY_TOLERANCE`.

    Raises
    ------
    ProblemError
        No orbit given, no periodic orbit, or :data:`MAX_CHAIN_PANELS` panels do not meet the tolerance.
    """
    elastic = _orbit(problem, kinematics, orbit)
    panels = spanwise_panels
    while True:
        chain = ChainReplay(kinematics, elastic, cosine_stations(geometry.semi_span - geometry.root_gap, panels),
                            geometry.pitch_axis_offset, geometry.chord)
        error = chain.span_error()
        if max(error.values()) <= REPLAY_TOLERANCE:
            return FlexibleReplay(chain, panels, error, elastic.fit_residual)
        if panels >= MAX_CHAIN_PANELS:
            raise ProblemError("evaluate_uvlm", "spanwise_panels", f"{MAX_CHAIN_PANELS} panels replay the orbit "
                               f"only to {max(error.values()):.3g} of the tip's range", f"<= {REPLAY_TOLERANCE}")
        panels = min(MAX_CHAIN_PANELS, panels + max(2, panels // 4))


def _windows(num_steps: int, steps: int) -> list[range]:
    """Windows of one period covering every step (the last one ends at the final step)."""
    starts = list(range(0, num_steps - steps + 1, steps))
    if starts[-1] + steps < num_steps:
        starts.append(num_steps - steps)
    return [range(start, start + steps) for start in starts]


def flexible_power(problem: Problem, replay: FlexibleReplay, solved: list[Any], steps: int,
                   delta_time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per step: root power ``P_air + P_struct``, ``P_air`` and the dissipation ``q̇ᵀ C q̇`` (W, per wing)."""
    num_steps = len(solved)
    air = np.zeros(num_steps)
    for window in _windows(num_steps, steps):
        air[window.start:window.stop] = panel_power(solved[window.start:window.stop], delta_time)
    chain = replay.chain
    tau = np.arange(num_steps) * delta_time * chain.kinematics.frequency
    structural, dissipation = structural_power(problem, chain.kinematics, chain.orbit, tau)
    return air + structural, air, dissipation


def tip_error(replay: FlexibleReplay, solved: list[Any], window: range, delta_time: float,
              hinge: np.ndarray) -> float:
    """Largest distance over ``window`` between the tip's leading and trailing edge in Ptera's
    mesh and the orbit's, relative to the tip's plunge range."""
    chain = replay.chain
    tau = np.array(list(window)) * delta_time * chain.kinematics.frequency
    lead, trail = chain.geometry_points(tau, hinge)
    gap = 0.0
    for n, k in enumerate(window):
        panels = solved[k].airplanes[0].wings[0].panels
        gap = max(gap, float(np.linalg.norm(panels[0, -1].Frpp_GP1_CgP1 - lead[-1, n])),
                  float(np.linalg.norm(panels[-1, -1].Brpp_GP1_CgP1 - trail[-1, n])))
    return gap / chain.tip_plunge_range()
