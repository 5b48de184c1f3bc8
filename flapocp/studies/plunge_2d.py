"""A plunging flat plate in 2-D: flapocp's strips against a prescribed-wake vortex lattice (docs/uvlm.md §7.3).

    python -m flapocp.studies.plunge_2d [--out results]

The UVLM gap of ``finite_span`` on ``bird_scale_rigid`` grows with the stroke speed
``r = omega h0 / U`` and not with the aspect ratio (docs/uvlm.md §7.3): it is sectional. This study
isolates the section: a rigid plate of chord c plunging ``h = h0 sin(omega t)`` at a fixed pitch,
in 2-D, by

* a lumped-vortex lattice (Katz & Plotkin, *Low-Speed Aerodynamics*, §13.8): ``panels`` bound
  vortices at the panels' quarter points, no penetration at their three-quarter points, one wake
  vortex shed per step (Kelvin) a quarter of the way from the trailing edge to where the previous
  trailing edge now lies, the wake convected with the free stream (prescribed, as PteraSoftware's);
  the loads as Ptera's: Kutta-Joukowski on every bound vortex with its local velocity (free stream,
  plate motion, wake and the other bound vortices) plus ``rho dG/dt`` normal to each panel
  (``G`` the ring strengths, the bound vortices' cumulative sum). Power is ``-F_z h_dot``;
* flapocp's ``theodorsen`` strips (``garrick_heave``, one strip, inviscid; Jones' 2 lag states),
  as they are and with ``aero.shed_deficit: inflow`` (docs/theory.md §5.5).

Writes ``plunge_2d.csv`` (units in the header): per mean pitch and ``r``, the lattice's lift,
thrust and power per unit span, each strip variant's, and the gaps ``strip / lattice - 1``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from flapocp.api import evaluate
from flapocp.results import csv_text, with_unit
from flapocp.files import atomic_write_text
from flapocp.spec import load_problem
from flapocp.studies import unwritable_out

#: Airspeed (m/s), chord (m) and density (kg/m^3) of ``garrick_heave``.
AIRSPEED, CHORD, DENSITY = 10.0, 0.2, 1.225
#: Reduced frequency k = omega c / (2 U) of the study (the bird-scale wing's 0.25).
REDUCED_FREQUENCY = 0.25
#: Stroke speeds r = omega h0 / U and mean pitches (rad) of the rows.
STROKE_SPEEDS: tuple[float, ...] = (0.05, 0.63, 0.94, 1.26)
PITCHES: tuple[float, ...] = (0.0, 0.3)
#: Strip variants: name -> overrides of garrick_heave.
STRIP_VARIANTS: dict[str, dict[str, Any]] = {"wing_plane": {}, "inflow": {"aero.shed_deficit": "inflow"}}
#: The lattice's core radius (m), a regularisation far below the panel length.
CORE = 1.0e-4


def _induced(points: np.ndarray, sources: np.ndarray) -> np.ndarray:
    """Velocity at ``points`` (n, 2) per unit counter-clockwise strength at ``sources`` (m, 2): (n, m, 2)."""
    d = points[:, None, :] - sources[None, :, :]
    r2 = (d**2).sum(-1) + CORE**2
    return np.stack([-d[..., 1], d[..., 0]], -1) / (2 * np.pi * r2[..., None])


def vortex_plunge(reduced_frequency: float, stroke_speed: float, pitch: float = 0.0, panels: int = 8,
                  steps: int = 200, periods: int = 4, shed_fraction: float = 0.25) -> dict[str, float]:
    """Lift, thrust (N/m) and power (W/m) of the plunging plate by the lumped-vortex lattice, averaged
    over the last of ``periods`` periods of ``steps`` steps (module docstring)."""
    u, c = AIRSPEED, CHORD
    omega = 2 * reduced_frequency * u / c
    dt, h0 = 2 * np.pi / omega / steps, stroke_speed * u / omega
    tangent, normal = np.array([math.cos(pitch), -math.sin(pitch)]), np.array([math.sin(pitch), math.cos(pitch)])
    length = c / panels
    s = np.arange(panels) * length
    bound0, colloc0, edge0 = np.outer(s + 0.25 * length, tangent), np.outer(s + 0.75 * length, tangent), c * tangent
    wake_x, wake_g = np.zeros((0, 2)), np.zeros(0)
    bound_total, rings_before, edge_before = 0.0, np.zeros(panels), None
    stream, drift = np.array([u, 0.0]), np.array([u * dt, 0.0])
    history = []
    for i in range(steps * periods + 1):
        t = i * dt
        offset = np.array([0.0, h0 * math.sin(omega * t)])
        body = np.array([0.0, h0 * omega * math.cos(omega * t)])
        bound, colloc, edge = bound0 + offset, colloc0 + offset, edge0 + offset
        shed = edge + (drift / 4 if edge_before is None else shed_fraction * (edge_before + drift - edge))
        system = np.zeros((panels + 1, panels + 1))
        system[:panels, :panels] = _induced(colloc, bound) @ normal
        system[:panels, panels] = _induced(colloc, shed[None, :])[:, 0, :] @ normal
        system[panels, :] = 1.0
        wake_wash = (_induced(colloc, wake_x) * wake_g[None, :, None]).sum(1) if wake_g.size else np.zeros((panels, 2))
        rhs = np.concatenate([-((stream - body + wake_wash) @ normal), [bound_total]])
        solution = np.linalg.solve(system, rhs)
        gamma = solution[:panels]
        wake_x, wake_g = np.vstack([wake_x, shed[None, :]]), np.concatenate([wake_g, solution[panels:]])
        mutual = _induced(bound, bound) * gamma[None, :, None]
        mutual[np.arange(panels), np.arange(panels)] = 0.0
        local = stream - body + (_induced(bound, wake_x) * wake_g[None, :, None]).sum(1) + mutual.sum(1)
        rings = np.cumsum(gamma)
        unsteady = -(DENSITY * (rings - rings_before) / dt * length if i else np.zeros(panels))
        force = (DENSITY * gamma[:, None] * np.stack([local[:, 1], -local[:, 0]], -1)
                 + unsteady[:, None] * normal[None, :]).sum(0)
        history.append((force[0], force[1], body[1]))
        rings_before, bound_total, edge_before = rings, float(gamma.sum()), edge
        wake_x = wake_x + drift
    last = np.array(history[-steps:])
    return {"mean_lift": float(last[:, 1].mean()), "mean_thrust": float(-last[:, 0].mean()),
            "mean_power": float(-(last[:, 1] * last[:, 2]).mean())}


def strip_plunge(reduced_frequency: float, stroke_speed: float, pitch: float, overrides: dict[str, Any]) -> dict[str, float]:
    """The same motion by flapocp's theodorsen strips (``garrick_heave``, semi-span 1 m: per unit span)."""
    frequency = reduced_frequency * AIRSPEED / (math.pi * CHORD)
    heave = max(stroke_speed, 1e-6) * AIRSPEED / (2 * math.pi * frequency)
    problem = load_problem("garrick_heave", {"kinematics.frequency": frequency, "kinematics.heave_amplitude": heave,
                                             "kinematics.pitch_mean": pitch, **overrides})
    metrics = evaluate(problem).metrics
    return {name: metrics[name] for name in ("mean_lift", "mean_thrust", "mean_power")}


def rows() -> list[dict[str, Any]]:
    """One row per mean pitch and stroke speed."""
    out = []
    for pitch in PITCHES:
        for r in STROKE_SPEEDS:
            start = time.perf_counter()
            lattice = vortex_plunge(REDUCED_FREQUENCY, r, pitch)
            scale = max(abs(lattice["mean_lift"]), abs(lattice["mean_thrust"]), abs(lattice["mean_power"]) / AIRSPEED)
            row: dict[str, Any] = {with_unit("reduced_frequency", ""): REDUCED_FREQUENCY,
                                   with_unit("stroke_speed", ""): r, with_unit("pitch_mean", "rad"): pitch}
            units = {"mean_lift": "N/m", "mean_thrust": "N/m", "mean_power": "W/m"}
            for name, unit in units.items():
                row[with_unit(f"lattice_{name}", unit)] = lattice[name]
            for variant, overrides in STRIP_VARIANTS.items():
                strip = strip_plunge(REDUCED_FREQUENCY, r, pitch, overrides)
                for name, unit in units.items():
                    row[with_unit(f"{variant}_{name}", unit)] = strip[name]
                for name in units:  # no gap of a mean below 1 % of the largest force (by symmetry, or steady)
                    ref = lattice[name] / (AIRSPEED if name == "mean_power" else 1.0)
                    row[with_unit(f"{variant}_gap_{name}", "")] = (strip[name] / lattice[name] - 1
                                                                   if abs(ref) > 0.01 * scale else math.nan)
            print(f"pitch {pitch} r {r}: " + "  ".join(
                f"{v} " + " ".join(f"{100 * row[with_unit(f'{v}_gap_{n}', '')]:+.1f}" for n in units) for v in STRIP_VARIANTS)
                + f" ({time.perf_counter() - start:.1f} s)", file=sys.stderr)
            out.append(row)
    return out


def main(argv: list[str] | None = None) -> int:
    """Run the rows, write ``plunge_2d.csv``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                        help="write plunge_2d.csv in this folder (default: results)")
    args = parser.parse_args(argv)
    if (reason := unwritable_out(args.out)) is not None:
        parser.error(str(reason))
    table = rows()
    atomic_write_text(args.out / "plunge_2d.csv", csv_text({name: [row[name] for row in table] for name in table[0]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
