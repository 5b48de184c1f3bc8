"""The 2-D plunging plate of flapocp.studies.plunge_2d (docs/uvlm.md §7.3): the lattice's linear limit
is Garrick's, and the inflow deficit closes the strips' large-stroke power gap against it."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import hankel2

from flapocp.studies.plunge_2d import AIRSPEED, CHORD, DENSITY, strip_plunge, vortex_plunge

K = 0.25


def test_lattice_small_plunge_is_garrick() -> None:
    """Measured: thrust +1.0 %, power +3.2 % of Garrick's at r 0.05 (8 panels, 200 steps per period)."""
    lattice = vortex_plunge(K, 0.05)
    c_k = hankel2(1, K) / (hankel2(1, K) + 1j * hankel2(0, K))
    quasi_steady = DENSITY * np.pi * CHORD / 2 * (0.05 * AIRSPEED) ** 2
    assert lattice["mean_thrust"] == pytest.approx(quasi_steady * abs(c_k) ** 2, rel=0.02)
    assert lattice["mean_power"] == pytest.approx(quasi_steady * AIRSPEED * c_k.real, rel=0.05)


def test_inflow_deficit_closes_the_large_stroke_power_gap() -> None:
    """r 1.26: the wing-plane deficit's power is 26 % below the lattice's, the inflow deficit's +0.7 %;
    at r 0.05 the two deficits agree (second order)."""
    lattice = vortex_plunge(K, 1.26)
    plane = strip_plunge(K, 1.26, 0.0, {})
    inflow = strip_plunge(K, 1.26, 0.0, {"aero.shed_deficit": "inflow"})
    assert plane["mean_power"] < 0.8 * lattice["mean_power"]
    assert inflow["mean_power"] == pytest.approx(lattice["mean_power"], rel=0.03)
    small = [strip_plunge(K, 0.05, 0.0, options)["mean_power"] for options in ({}, {"aero.shed_deficit": "inflow"})]
    assert small[1] == pytest.approx(small[0], rel=2e-3)
