"""One UVLM run of a flapocp problem: :func:`evaluate_uvlm` -> :class:`UvlmResult`.

PteraSoftware's unsteady ring-vortex lattice solver (prescribed wake, shed at the trailing edge
and convected with the free stream) flies the symmetric wing of :mod:`flapocp.uvlm.geometry`
for ``cycles`` periods from rest, ``steps_per_cycle`` steps each. The loads of every step are
read from the panels, and the cycle averages are taken over the last full period (every step
of the period once: the rectangle rule, which is exact for periodic band-limited signals).
Per wing = half the symmetric airplane's totals (for the power: the starboard half's own, equal
by symmetry).

Power is the aerodynamic power the root actuators deliver, ``P = −ω · M_P`` with M_P the
panel moments about the point where the flapping and pitch axes cross and
``ω = −φ̇ x̂_G + θ̇ ŷ'`` the half-wing's angular velocity in Ptera's axes (``ŷ'`` the flapped
span direction). ``mean_power_check`` recomputes ``⟨P⟩`` independently, as
``−Σ F_panel · v_panel`` with ``v_panel`` the central difference of the collocation points
that Ptera itself moved (so the angle mapping and the rates are checked against Ptera's
geometry, not against themselves).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from importlib import metadata
from typing import Any

import numpy as np

from flapocp.spec import Problem, ProblemError
from flapocp.uvlm.errors import require_pterasoftware
from flapocp.uvlm.geometry import (
    FLAT_PLATE_AIRFOIL, WingGeometry, build_airplane, build_movement, operating_point, wing_geometry,
)
from flapocp.uvlm.flexible import REPLAY_TOLERANCE, FlexibleReplay, flexible_power, flexible_replay, tip_error
from flapocp.uvlm.kinematics import RootKinematics, ptera_motions, root_kinematics

__all__ = ["UvlmResult", "evaluate_uvlm", "default_steps_per_cycle", "METRICS", "MIN_STEPS_PER_CYCLE"]

#: The cycle averages a run reports (flapocp's metric names, per wing).
METRICS: tuple[str, ...] = ("mean_lift", "mean_thrust", "net_thrust", "mean_power", "efficiency")
#: Fewest time steps per period the default allows (Ptera's own default clamps at 30 too).
MIN_STEPS_PER_CYCLE = 30
#: Wake length kept by default, in chords: it bounds the cost of slow (low-k) runs. Measured on
#: bird_scale_rigid (8x4 panels, 3 periods): against the whole wake, 20 chords change the mean
#: lift by -0.13 % and thrust and power by -0.04 % (10 chords: -0.9 %), less than the panel
#: refinement does.
DEFAULT_WAKE_CHORDS = 20.0
#: Floor of the relative cycle-to-cycle change, as a fraction of each metric's scale (q∞ S for
#: forces, q∞ S V∞ for power, 1 for efficiency): a metric near zero would otherwise report a
#: huge relative change of a negligible absolute one.
CHANGE_FLOOR = 1.0e-3


@dataclass(frozen=True)
class UvlmResult:
    """Cycle averages of one UVLM run, per wing (N, W, -), with the run's settings.

    Attributes
    ----------
    mean_lift : float
        Vertical force, positive up (N).
    mean_thrust : float
        Forward force (N).
    net_thrust : float
        ``mean_thrust``: the inviscid UVLM has no profile drag.
    mean_power : float
        Aerodynamic root power per ``power_model``: ``⟨P⟩`` (net), ``⟨max(P, 0)⟩`` (positive) or
        ``⟨|P|⟩`` (absolute), unsmoothed (W).
    efficiency : float
        ``V∞ · net_thrust / mean_power``.
    power_model : str
        The problem's power model.
    mean_power_net : float
        ``⟨P⟩`` whatever the power model (W).
    mean_power_check : float
        ``⟨P⟩`` from panel forces and Ptera's panel motion (W); agrees with ``mean_power_net``
        to the time-discretisation error.
    last_cycle_change : dict
        ``|last − previous| / max(|last|, floor)`` per metric between the last two periods.
    settings : dict
        Panels, steps, cycles, time step, wake model, section, root gap, Ptera version.
    case : dict
        The flight and wing: airspeed, density, frequency, reduced frequency, aspect ratio, ...
    wall_time_s : float
        Time of the Ptera run (s).
    time, lift, thrust, power : numpy.ndarray
        Per step: time (s) and per-wing lift, thrust (N) and root power (W).
    replay : dict or None
        A flexible wing's replay (docs/uvlm.md §9): ``cross_sections``, ``tip_error`` (Ptera's
        tip against the orbit's, relative to the tip's plunge range), ``span_plunge_error`` and
        ``span_pitch_error`` (the chain's straight panels against the orbit's w and θ, relative
        to the tip's plunge and pitch ranges), ``mean_power_air`` (W) and
        ``structural_dissipation`` (W, ⟨q̇ᵀ C q̇⟩; ``mean_power_net`` is their sum).
    replay_tip_error : float or None
        ``replay["tip_error"]``.
    """

    mean_lift: float
    mean_thrust: float
    net_thrust: float
    mean_power: float
    efficiency: float
    power_model: str
    mean_power_net: float
    mean_power_check: float
    last_cycle_change: dict[str, float]
    settings: dict[str, Any]
    case: dict[str, float]
    wall_time_s: float
    time: np.ndarray = field(repr=False)
    lift: np.ndarray = field(repr=False)
    thrust: np.ndarray = field(repr=False)
    power: np.ndarray = field(repr=False)
    #: a flexible wing's replay (cross sections, errors, air power, dissipation), else None
    replay: dict[str, Any] | None = None
    #: a flexible wing's ``replay["tip_error"]``, else None
    replay_tip_error: float | None = None

    def metrics(self) -> dict[str, float]:
        """The :data:`METRICS` as a mapping."""
        return {name: getattr(self, name) for name in METRICS}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: every scalar field and the settings (no per-step arrays)."""
        out = asdict(self)
        for name in ("time", "lift", "thrust", "power"):
            out.pop(name)
        return out


def default_steps_per_cycle(geometry: WingGeometry, airspeed: float, frequency: float, chordwise_panels: int) -> int:
    """Steps per period whose wake rings are as long as the bound panels (``V∞ Δt = c / n_c``),
    the usual UVLM choice, at least :data:`MIN_STEPS_PER_CYCLE`."""
    steps = math.ceil(airspeed / frequency * chordwise_panels / geometry.chord)
    return max(MIN_STEPS_PER_CYCLE, steps)


def _averages(lift: np.ndarray, thrust: np.ndarray, power: np.ndarray, window: range, airspeed: float,
              power_model: str) -> dict[str, float]:
    """Cycle averages over the steps ``window`` (one period)."""
    steps = list(window)
    p = power[steps]
    powered = {"net": p, "positive": np.maximum(p, 0.0), "absolute": np.abs(p)}[power_model]
    out = {"mean_lift": float(np.mean(lift[steps])), "mean_thrust": float(np.mean(thrust[steps]))}
    out["net_thrust"] = out["mean_thrust"]
    out["mean_power"] = float(np.mean(powered))
    out["efficiency"] = airspeed * out["net_thrust"] / out["mean_power"] if out["mean_power"] != 0 else math.nan
    out["mean_power_net"] = float(np.mean(p))
    return out


def _change(last: dict[str, float], previous: dict[str, float], force_scale: float,
            power_scale: float) -> dict[str, float]:
    """Relative change of each metric between two periods (floored, :data:`CHANGE_FLOOR`)."""
    scales = {"mean_lift": force_scale, "mean_thrust": force_scale, "net_thrust": force_scale,
              "mean_power": power_scale, "efficiency": 1.0}
    return {name: abs(last[name] - previous[name]) / max(abs(last[name]), CHANGE_FLOOR * scales[name])
            for name in METRICS}


def _step_loads(airplane: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Total force of the airplane, and force and moment (about the origin) of its first wing."""
    def wing_sum(wing: Any, name: str) -> np.ndarray:
        return np.sum([getattr(p, name) for p in np.ravel(wing.panels)], axis=0)

    total = np.sum([wing_sum(w, "forces_GP1") for w in airplane.wings], axis=0)
    return total, wing_sum(airplane.wings[0], "forces_GP1"), wing_sum(airplane.wings[0], "moments_GP1_CgP1")


def _span_axis(flap: float) -> np.ndarray:
    """The starboard half's span direction in Ptera's axes at flap angle φ: ``(0, cos φ, −sin φ)``
    (Ptera's ``a_x = −φ`` rotates ŷ to ``(0, cos a_x, sin a_x)``)."""
    return np.array([0.0, math.cos(flap), -math.sin(flap)])


def _root_power(force: np.ndarray, moment: np.ndarray, flap: float, flap_rate: float, pitch_rate: float,
                geometry: WingGeometry) -> float:
    """``−ω · M_P`` of the starboard half at one step (W).

    Ptera's flap angle is ``a_x = −φ`` about x̂_G and its pitch angle ``a_y = θ`` about the
    flapped span axis ``ŷ' = (0, cos a_x, sin a_x)`` (intrinsic x-y' rotation); both axes pass
    through ``r_P`` = (pitch axis, root gap, 0), a point that does not move.
    """
    omega = -flap_rate * np.array([1.0, 0.0, 0.0]) + pitch_rate * _span_axis(flap)
    r_p = np.array([geometry.pitch_axis_offset, geometry.root_gap, 0.0])
    moment_p = moment - np.cross(r_p, force)
    return float(-omega @ moment_p)


def _check_power(problem_steps: tuple[Any, ...], window: range, delta_time: float) -> float:
    """``⟨−Σ F · v⟩`` over ``window``, all panels of both halves, per wing; ``v`` the central
    difference of Ptera's collocation points between the neighbouring steps."""
    def points(step: int) -> np.ndarray:
        return np.array([p.Cpp_GP1_CgP1 for w in problem_steps[step].airplanes[0].wings for p in np.ravel(w.panels)])

    total = 0.0
    for k in window:
        forces = np.array([p.forces_GP1 for w in problem_steps[k].airplanes[0].wings for p in np.ravel(w.panels)])
        velocity = (points(k + 1) - points(k - 1)) / (2 * delta_time)
        total += -float(np.sum(forces * velocity)) / 2
    return total / len(window)


def _flight(problem: Problem) -> tuple[float, float]:
    """``(ρ, V∞)`` of the problem (Ptera needs ρ > 0)."""
    density, airspeed = problem.value("aero.air_density"), problem.value("aero.airspeed")
    if density <= 0:
        raise ProblemError(problem.error_file, "aero.air_density", "the UVLM needs air (> 0)", "(0, 100]")
    return density, airspeed


def _loads(solved: list[Any], kinematics: RootKinematics, geometry: WingGeometry, delta_time: float,
           seamless: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per step: per-wing lift and thrust (N), and the rigid wing's root power ``−ω · M_P`` (W)."""
    num_steps = len(solved)
    t = np.arange(num_steps) * delta_time
    flap_angle, _ = kinematics.angles(t)
    flap_rate, pitch_rate = kinematics.rates(t)
    lift, thrust, power = np.zeros(num_steps), np.zeros(num_steps), np.zeros(num_steps)
    for k, step_problem in enumerate(solved):
        total, force, moment = _step_loads(step_problem.airplanes[0])
        # Ptera x is aft, so thrust (forward) is −F_x; z is up in both.
        lift[k], thrust[k] = total[2] / 2, -total[0] / 2
        if seamless:  # one grid for both halves; it does not flap, so only pitch does work
            moment, force = moment / 2, force / 2
        power[k] = _root_power(force, moment, flap_angle[k], flap_rate[k], pitch_rate[k], geometry)
    return lift, thrust, power


def _check_arguments(geometry: WingGeometry, kinematics: RootKinematics, cycles: int, seamless: bool) -> None:
    """Refuse fewer than two cycles, and a seamless mesh of a flapping or flexible wing."""
    if cycles < 2:
        raise ProblemError("evaluate_uvlm", "cycles", f"{cycles}: needs two periods to measure the change", ">= 2")
    if seamless and (geometry.flexible or np.any(kinematics.flap_sin) or np.any(kinematics.flap_cos)):
        raise ProblemError("evaluate_uvlm", "seamless", "a flapping or flexible wing cannot be one symmetric grid",
                           "seamless=False")


def _replay_report(replay: FlexibleReplay, tip: float, dissipation: np.ndarray, air: np.ndarray,
                   last: range, requested_panels: int) -> dict[str, Any]:
    """The ``replay`` block of a flexible run (docs/uvlm.md §9)."""
    return {
        "cross_sections": replay.panels + 1, "spanwise_panels_requested": requested_panels,
        "tip_error": tip, "span_plunge_error": replay.span_error["plunge"],
        "span_pitch_error": replay.span_error["pitch"], "tolerance": REPLAY_TOLERANCE,
        "orbit_fit_residual": replay.fit_residual,
        "tip_plunge_range_m": replay.chain.tip_plunge_range(), "tip_pitch_range_rad": replay.chain.tip_pitch_range(),
        "mean_power_air": float(np.mean(air[list(last)])),
        "structural_dissipation": float(np.mean(dissipation[list(last)])),
    }


def evaluate_uvlm(
    problem: Problem,
    *,
    spanwise_panels: int = 12,
    chordwise_panels: int = 6,
    steps_per_cycle: int | None = None,
    cycles: int = 3,
    wake_chords: float | None = DEFAULT_WAKE_CHORDS,
    seamless: bool = False,
    report: Callable[[str], None] | None = None,
    orbit: Any = None,
) -> UvlmResult:
    """Fly ``problem``'s wing through its kinematics with PteraSoftware's UVLM.

    Every decision variable is at its guess (as ``flapocp evaluate``). Uses ``wing``,
    ``aero.airspeed``, ``aero.air_density``, the kinematics and ``power_model``; the strip
    settings (stall, drag, strips, lift slope) do not apply to the UVLM. A flexible wing replays
    an orbit of flapocp's (its bending and elastic twist) on a chain of cross sections
    (:mod:`flapocp.uvlm.flexible`); its lift and thrust are the UVLM's, and its power is the UVLM's
    aerodynamic power plus the structure's own on that orbit.

    Parameters
    ----------
    problem : Problem
        ``kinematics.type`` harmonic or free; rigid or flexible wing.
    spanwise_panels, chordwise_panels : int
        Panels per half-wing (a flexible wing: at least ``spanwise_panels`` spanwise, more when
        the chain needs them).
    steps_per_cycle : int, optional
        Time steps per period; default :func:`default_steps_per_cycle`.
    cycles : int
        Periods flown from rest (>= 2: the last is averaged, the one before gives
        ``last_cycle_change``).
    wake_chords : float or None
        Wake kept behind the trailing edge, in chords (older rings are dropped); ``None`` keeps
        the whole wake. It bounds the cost of slow (low-k) runs, whose periods are long.
    seamless : bool
        Mesh both halves as one grid with the root on the symmetry plane (only for a rigid wing
        that does not flap; see :mod:`flapocp.uvlm.geometry`).
    report : callable, optional
        Told one line when the run starts.
    orbit : Solution or ElasticOrbit, optional
        A flexible wing's orbit (``flapocp.evaluate`` of the same problem, or its fit); required
        for a flexible wing (flapocp.uvlm may not import flapocp.api), ignored for a rigid one.

    Returns
    -------
    UvlmResult

    Raises
    ------
    UvlmUnavailable
        PteraSoftware is not installed.
    ProblemError
        Heave kinematics, no air, fewer than 2 cycles, ``seamless`` with flapping or a flexible
        wing, or a flexible wing without ``orbit``, or whose orbit did not converge or cannot be
        replayed.
    """
    ps = require_pterasoftware()
    geometry = wing_geometry(problem)
    kinematics: RootKinematics = root_kinematics(problem)
    density, airspeed = _flight(problem)
    _check_arguments(geometry, kinematics, cycles, seamless)
    replay = flexible_replay(problem, geometry, kinematics, orbit, spanwise_panels) if geometry.flexible else None
    requested_panels, spanwise_panels = spanwise_panels, replay.panels if replay else spanwise_panels
    chain = replay.chain.motions() if replay else None
    steps = steps_per_cycle or default_steps_per_cycle(geometry, airspeed, kinematics.frequency, chordwise_panels)
    delta_time = kinematics.period / steps
    num_steps = cycles * steps + 1
    flap, pitch = ptera_motions(kinematics)
    if report is not None:
        report(f"uvlm: {spanwise_panels}x{chordwise_panels} panels per half-wing, {steps} steps per cycle, "
               f"{cycles} cycles" + (f", {spanwise_panels + 1} cross sections" if replay else ""))

    airplane = build_airplane(geometry, flap, pitch, spanwise_panels=spanwise_panels,
                              chordwise_panels=chordwise_panels, seamless=seamless, chain=chain)
    wake_rows = None if wake_chords is None else math.ceil(wake_chords * geometry.chord / (airspeed * delta_time))
    movement = build_movement(airplane, geometry, flap, pitch, operating_point(density, airspeed),
                              delta_time=delta_time, num_steps=num_steps, max_wake_rows=wake_rows,
                              chain=chain, period=kinematics.period)
    unsteady = ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(unsteady)
    start = time.perf_counter()
    solver.run(prescribed_wake=True, calculate_streamlines=False, show_progress=False)
    wall_time = time.perf_counter() - start

    solved = list(unsteady.steady_problems)
    lift, thrust, power = _loads(solved, kinematics, geometry, delta_time, seamless)
    last = range((cycles - 1) * steps, cycles * steps)
    previous = range((cycles - 2) * steps, (cycles - 1) * steps)
    power_check = _check_power(unsteady.steady_problems, last, delta_time)
    replay_block = None
    if replay is not None:
        power, air, dissipation = flexible_power(problem, replay, solved, steps, delta_time)
        power_check += float(np.mean(dissipation[list(last)]))
        hinge = np.array([geometry.pitch_axis_offset, geometry.root_gap, 0.0])
        replay_block = _replay_report(replay, tip_error(replay, solved, last, delta_time, hinge), dissipation, air,
                                      last, requested_panels)
    averages = _averages(lift, thrust, power, last, airspeed, problem.power_model)
    earlier = _averages(lift, thrust, power, previous, airspeed, problem.power_model)
    force_scale = 0.5 * density * airspeed**2 * geometry.semi_span * geometry.chord
    settings = {
        "spanwise_panels": spanwise_panels, "chordwise_panels": chordwise_panels, "steps_per_cycle": steps,
        "cycles": cycles, "delta_time_s": delta_time, "num_steps": num_steps, "wake": "prescribed",
        "wake_chords": wake_chords, "wake_rows": wake_rows,
        "airfoil": FLAT_PLATE_AIRFOIL, "root_gap_m": 0.0 if seamless else geometry.root_gap,
        "seamless": seamless, "pterasoftware_version": metadata.version("pterasoftware"),
    }
    if replay is not None:
        settings["cross_sections"] = spanwise_panels + 1
    case = {
        "airspeed": airspeed, "air_density": density, "frequency": kinematics.frequency,
        "reduced_frequency": math.pi * kinematics.frequency * geometry.chord / airspeed,
        "aspect_ratio": geometry.aspect_ratio, "semi_span": geometry.semi_span, "chord": geometry.chord,
        "pitch_axis": geometry.pitch_axis,
    }
    return UvlmResult(
        **{name: averages[name] for name in METRICS}, power_model=problem.power_model,
        mean_power_net=averages["mean_power_net"], mean_power_check=power_check,
        last_cycle_change=_change(averages, earlier, force_scale, force_scale * airspeed),
        settings=settings, case=case, wall_time_s=wall_time, time=np.arange(num_steps) * delta_time, lift=lift,
        thrust=thrust, power=power, replay=replay_block,
        replay_tip_error=None if replay_block is None else replay_block["tip_error"])
