"""model/flight: the free-flying body's equations against the independent oracle (tests/flight_oracle.py).

At random body states, the CasADi expressions of flapocp.model.flight give the oracle's tail loads,
body drag, strip inflow and, with the oracle's own wing loads as the applied force, its state
derivative; plus two closed forms (a point's velocity in a pure pitch rate; level flight at zero
attitude needs Z = m g).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import flight_oracle as fo
from flapocp.model.flight import (
    BodyState,
    TailNumbers,
    body_drag,
    path_rates,
    point_velocity,
    rigid_body_rates,
    strip_inflow,
    tail_loads,
)

#: CasADi and numpy evaluate the same formulas: agreement to round-off.
ROUND_OFF = 1e-12
SEED = 28


def _bird() -> fo.Bird:
    return fo.Bird.from_problem(fo.CASES["tail_stable"][0])


def _states(count: int = 20) -> np.ndarray:
    rng = np.random.default_rng(SEED)
    return np.column_stack([rng.uniform(5, 20, count), rng.uniform(-3, 3, count), rng.uniform(-4, 4, count),
                            rng.uniform(-0.6, 0.6, count)])


def _numbers(*expressions: ca.SX, x: ca.SX, value: np.ndarray) -> list[float]:
    return [float(v) for v in ca.Function("f", [x], list(expressions))(value)]


def _tail(bird: fo.Bird) -> TailNumbers:
    t = bird.tail
    return TailNumbers(t.area, t.aspect_ratio, t.x, t.z, t.incidence, t.cd0, t.lift_slope)


def test_tail_and_body_drag_match_the_oracle() -> None:
    bird, x = _bird(), ca.SX.sym("x", 4)
    body = BodyState.of(x)
    expressions = (*tail_loads(body, _tail(bird), bird.air_density), *body_drag(body, bird.air_density,
                                                                                bird.body_drag_area))
    for state in _states():
        ours = _numbers(*expressions, x=x, value=state)
        oracle = (*fo.tail_loads(bird, state),
                  *fo.surface_force(bird.air_density, bird.body_drag_area, 0.0, 1.0, state[0], state[1]))
        assert ours == pytest.approx(list(oracle), rel=ROUND_OFF, abs=ROUND_OFF)


def test_strip_inflow_matches_the_oracle() -> None:
    bird, x = _bird(), ca.SX.sym("x", 4)
    flap = 0.3
    stream, body_plunge = strip_inflow(BodyState.of(x), ca.DM(bird.y), flap, bird.root_x, bird.root_z)
    function = ca.Function("f", [x], [stream, body_plunge])
    for state in _states(5):
        u, w, q, _ = state
        ours_stream, ours_plunge = (np.asarray(v).ravel() for v in function(state))
        z_strip = bird.root_z - bird.y * math.sin(flap)
        assert ours_stream == pytest.approx(u - q * z_strip, rel=ROUND_OFF)
        # the body's velocity along the wing normal is the same at every strip
        assert ours_plunge == pytest.approx([-(w + q * bird.root_x) * math.cos(flap)], rel=ROUND_OFF)


def test_state_derivative_matches_the_oracle_with_its_wing_loads() -> None:
    bird, x = _bird(), ca.SX.sym("x", 4)
    force = ca.SX.sym("force", 3)
    body = BodyState.of(x)
    tail_x, tail_z, tail_m = tail_loads(body, _tail(bird), bird.air_density)
    drag_x, drag_z = body_drag(body, bird.air_density, bird.body_drag_area)
    rates = rigid_body_rates(body, force[0] + tail_x + drag_x, force[1] + tail_z + drag_z, force[2] + tail_m,
                             bird.mass, bird.gravity, bird.pitch_inertia)
    function = ca.Function("f", [x, force], [rates])
    for i, state in enumerate(_states(8)):
        t = i * bird.period / 8
        wing_x, wing_z, wing_m, _ = fo.wing_loads(bird, state, t)
        ours = np.asarray(function(state, [wing_x, wing_z, wing_m])).ravel()
        assert ours == pytest.approx(fo.rhs(t, state, bird), rel=ROUND_OFF, abs=ROUND_OFF)


def test_closed_forms() -> None:
    # a pure nose-up pitch rate: a point ahead moves up, a point above moves back
    body = BodyState(0.0, 0.0, 2.0, 0.0)
    assert point_velocity(body, 0.5, 0.0) == (0.0, 1.0)
    assert point_velocity(body, 0.0, 0.5) == (-1.0, 0.0)
    # level flight at zero attitude: Z = m g and X = 0 hold the body steady; climbing at 30 deg
    steady = rigid_body_rates(BodyState(10.0, 0.0, 0.0, 0.0), 0.0, 0.4 * 9.81, 0.0, 0.4, 9.81, 1e-3)
    assert [float(v) for v in ca.evalf(steady).full().ravel()] == pytest.approx([0, 0, 0, 0], abs=ROUND_OFF)
    climb, horizontal = path_rates(BodyState(10.0, 0.0, 0.0, math.pi / 6))
    assert float(climb) == pytest.approx(5.0) and float(horizontal) == pytest.approx(10 * math.sqrt(3) / 2)
