"""The oracle's closed-form glide (tests/flight_oracle.py ``glide``): the non-flapping bird's
steady glide from the wind-axis force and moment balance, written apart from the flow equations
(it reads a ``flight_oracle.Bird``'s fields only)."""

from __future__ import annotations

import math

from scipy.optimize import brentq


def glide(bird: Bird) -> dict[str, float]:
    """Steady glide of the non-flapping bird from the force and moment balance in wind axes.

    The body angle of attack ``a`` zeroes the pitching moment (``brentq``); the descent angle is
    ``atan(D / L)``, the speed ``V^2 = 2 m g / (rho sqrt(CL_S^2 + CD_S^2))`` and the attitude
    ``theta_b = a - descent``; ``u = V cos a``, ``w = -V sin a``.
    """
    alpha = brentq(lambda a: _glide_coefficients(bird, a)[2], -0.3, 0.5, xtol=1e-15)
    lift, drag, _ = _glide_coefficients(bird, alpha)
    descent = math.atan2(drag, lift)
    speed = math.sqrt(2 * bird.mass * bird.gravity / (bird.air_density * math.hypot(lift, drag)))
    return {"alpha": alpha, "descent_angle": descent, "speed": speed, "u": speed * math.cos(alpha),
            "w": -speed * math.sin(alpha), "theta_b": alpha - descent}


def _glide_coefficients(bird: Bird, a: float) -> tuple[float, float, float]:
    """``(CL S, CD S, CM S l)`` of the gliding bird at body angle of attack ``a``, wind axes
    (force and moment over ``1/2 rho V^2``)."""
    area = 2 * bird.semi_span * bird.chord
    alpha_w, alpha_s = bird.pitch_mean + a, bird.stall_angle
    cl_w = bird.lift_slope / (2 * math.pi) * 4 * alpha_s * math.sin(math.pi * alpha_w / (2 * alpha_s))
    cd_w = bird.cd0 + bird.cd_max * math.sin(alpha_w) ** 2
    c_n = cl_w * math.cos(alpha_w) + cd_w * math.sin(alpha_w)
    offset = (bird.pitch_axis - 0.25) * bird.chord
    moment = area * bird.chord * (offset / bird.chord * c_n + bird.cm_ac)
    parts = [(area * cl_w, area * cd_w, bird.root_x, bird.root_z)]
    if bird.tail is not None:
        t = bird.tail
        cl_t = t.slope * (t.incidence + a)
        parts.append((t.area * cl_t, t.area * (t.cd0 + cl_t**2 / (math.pi * t.aspect_ratio)), t.x, t.z))
    lift = sum(p[0] for p in parts)
    drag = sum(p[1] for p in parts) + bird.body_drag_area
    for cl, cd, px, pz in parts:  # lift along (sin a, cos a), drag along (-cos a, sin a)
        fx, fz = cl * math.sin(a) - cd * math.cos(a), cl * math.cos(a) + cd * math.sin(a)
        moment += px * fz - pz * fx
    return lift, drag, moment
