"""Independent test oracle of longitudinal free flight (docs/theory.md §11.1, issue 28).

The rigid, massless, quasi-steady bird, written again in plain numpy/scipy (nothing of flapocp is
imported) so that flapocp's ``flight.model: longitudinal`` can be held to it:

- body states ``x = (u, w, q, theta_b)``: CoM velocity in body axes (x forward, z up), nose-up
  pitch rate and attitude;
  ``m (u' - q w) = X - m g sin(theta_b)``, ``m (w' + q u) = Z - m g cos(theta_b)``, ``I q' = M``,
  ``theta_b' = q``;
- two rigid wings hinged at ``wing_root = (x_r, z_r)``, harmonic flap ``phi = phi_A sin(w t)``
  (tip down positive) and feathering ``theta = theta_0 + theta_A sin(w t + psi)`` (flapocp's
  ``harmonic_root_motion``); ``aero.strips`` Gauss-Legendre strips on ``[0, b]`` (flapocp's
  ``gauss_points``), each seeing the body's motion at its own point: ``z_s = z_r - y sin(phi)``,
  free stream ``U_s = u - q z_s``, plunge rate ``xi' = y phi' - (w + q x_r) cos(phi)``;
- the seed's strip loads (sinusoidal stall law, ``C_d = cd0 + cd_max sin^2 alpha``, moment about
  the pitch axis ``1/2 rho V^2 c^2 (x_e C_n + C_mac)``); on the body ``f_x = l sin g - d cos g``,
  ``f_z = (l cos g + d sin g) cos(phi)`` at ``(x_r, z_s)``, plus the section moments times
  ``cos(phi)``;
- a flat horizontal tail (``C_L = a_t alpha_t``, ``C_D = cd0 + C_L^2 / (pi AR)``), body drag at
  the CoM, gravity;
- power per wing: the root actuators' ``phi' sum w f_n y - theta' sum w M_s`` (flapocp's
  ``Q_act . r_root_dot`` of a massless rigid wing);
- a rigid wing with mass (``wing.density > 0``, a flat plate of ``wing.thickness``): body axes at
  the body's own CoM, each mass element at ``r_x = x_r - x_c``, ``r_z = z_r - y sin(phi) -
  x_c theta cos(phi)`` (``x_c`` aft of the pitch axis), its absolute acceleration ``a_O + q' J r
  - q^2 r + 2 q J r' + r''`` (``J r = (-r_z, r_x)``, derivatives by hand below) summed over span
  points and the section's chordwise moments into the whole bird's linear and angular momentum
  (a 3x3 system, ``numpy.linalg.solve``); the actuators add the wing's own inertia (the section
  model's ``M_RR r''``) and the frame's: ``int (a_Oz + q' r_x - q^2 r_z - g_z) dr_z/dr_k dm``.

The periodic orbit is found by Newton on ``x(T) - x(0)`` (``scipy.optimize.root``, each flow a
``solve_ivp`` at ``RTOL``), the monodromy matrix by central differences of the flow and the
Floquet multipliers as its eigenvalues. Cases are problem-file-like mappings (``CASES``);
``python tests/flight_oracle.py --write`` regenerates ``results/flight_oracle_reference.json``.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, root

from flight_oracle_glide import glide  # noqa: F401  (fo.glide: the closed-form glide of a Bird)

#: Relative and absolute tolerance of every integration.
RTOL, ATOL = 1e-10, 1e-12
#: Newton's tolerance on the periodicity defect |x(T) - x(0)|.
NEWTON_TOL = 1e-11
#: Central-difference step of the monodromy matrix, relative to each state's scale.
MONODROMY_STEP = 1e-5
#: Central-difference step of the ODE Jacobian, relative to each state's scale.
JACOBIAN_STEP = 1e-6
#: Points sampled per cycle to bracket the extrema of the body pitch.
PITCH_SAMPLES = 400
REFERENCE = Path(__file__).resolve().parents[1] / "results" / "flight_oracle_reference.json"
STATE_NAMES = ("u", "w", "q", "theta_b")


@dataclass(frozen=True)
class Tail:
    """Horizontal tail: a flat lifting surface at ``(x, z)`` from the CoM."""

    area: float
    aspect_ratio: float
    x: float
    z: float = 0.0
    incidence: float = 0.0
    cd0: float = 0.0
    lift_slope: float | None = None

    @property
    def slope(self) -> float:
        """``a_t``: the given lift slope, else ``2 pi AR / (AR + 2)``."""
        ar = self.aspect_ratio
        return self.lift_slope if self.lift_slope is not None else 2 * math.pi * ar / (ar + 2)


@dataclass(frozen=True)
class Bird:
    """Every number of the oracle's bird (SI units, radians)."""

    semi_span: float
    chord: float
    pitch_axis: float
    air_density: float
    airspeed: float
    stall_angle: float
    lift_slope: float
    cd0: float
    cd_max: float
    cm_ac: float
    strips: int
    frequency: float
    flap_amplitude: float
    pitch_mean: float
    pitch_amplitude: float
    phase: float
    mass: float
    gravity: float
    pitch_inertia: float
    body_drag_area: float
    root_x: float
    root_z: float
    tail: Tail | None = None
    #: the wing plate's density (kg/m^3; 0: massless), thickness (m) and mass centre (fraction of chord)
    wing_density: float = 0.0
    thickness: float = 0.008
    mass_axis: float = 0.5
    y: np.ndarray = field(init=False, repr=False, compare=False)
    weights: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        nodes, weights = np.polynomial.legendre.leggauss(self.strips)
        object.__setattr__(self, "y", 0.5 * self.semi_span * (nodes + 1.0))
        object.__setattr__(self, "weights", 0.5 * self.semi_span * weights)

    @property
    def period(self) -> float:
        """``T = 1 / f``, s."""
        return 1.0 / self.frequency

    @classmethod
    def from_problem(cls, data: dict) -> Bird:
        """The bird of a problem-file-like mapping (``wing``, ``aero``, ``kinematics``, ``flight``)."""
        wing, aero, kin, flight = data["wing"], data["aero"], data["kinematics"], data["flight"]
        tail = Tail(**flight["tail"]) if flight.get("tail") else None
        return cls(
            semi_span=wing["semi_span"], chord=wing["chord"], pitch_axis=wing["pitch_axis"],
            air_density=aero["air_density"], airspeed=aero["airspeed"], stall_angle=aero["stall_angle"],
            lift_slope=aero["lift_slope"], cd0=aero["cd0"], cd_max=aero["cd_max"], cm_ac=aero["cm_ac"],
            strips=aero["strips"], frequency=kin["frequency"], flap_amplitude=kin["flap_amplitude"],
            pitch_mean=kin["pitch_mean"], pitch_amplitude=kin["pitch_amplitude"], phase=kin["phase"],
            mass=flight["mass"], gravity=flight["gravity"], pitch_inertia=flight["pitch_inertia"],
            body_drag_area=flight["body_drag_area"], root_x=flight["wing_root"]["x"],
            root_z=flight["wing_root"]["z"], tail=tail, wing_density=wing.get("density", 0.0),
            thickness=wing.get("thickness", 0.008), mass_axis=wing.get("mass_axis", 0.5))

    @property
    def section(self) -> tuple[float, float, float]:
        """``(m, m x_ec, I_p)`` per length of the plate: mass, its moment aft of the pitch axis and
        the polar inertia about it (``I_p = m (c^2 + t^2) / 12 + m x_ec^2``)."""
        m = self.wing_density * self.chord * self.thickness
        x_ec = (self.mass_axis - self.pitch_axis) * self.chord
        return m, m * x_ec, m * (self.chord**2 + self.thickness**2) / 12 + m * x_ec**2


# ------------------------------------------------------------------ loads

def root_motion(bird: Bird, t: float) -> tuple[float, float, float, float]:
    """``(phi, phi', theta, theta')`` of the harmonic root motion at time ``t``."""
    omega = 2 * math.pi * bird.frequency
    wt = omega * t
    phi, phi_dot = bird.flap_amplitude * math.sin(wt), bird.flap_amplitude * omega * math.cos(wt)
    theta = bird.pitch_mean + bird.pitch_amplitude * math.sin(wt + bird.phase)
    return phi, phi_dot, theta, bird.pitch_amplitude * omega * math.cos(wt + bird.phase)


def root_accelerations(bird: Bird, t: float) -> tuple[float, float]:
    """``(phi'', theta'')`` of the harmonic root motion at time ``t``."""
    omega = 2 * math.pi * bird.frequency
    wt = omega * t
    return (-bird.flap_amplitude * omega**2 * math.sin(wt),
            -bird.pitch_amplitude * omega**2 * math.sin(wt + bird.phase))


def section_loads(bird: Bird, stream: np.ndarray, plunge: np.ndarray, theta: float) -> tuple[np.ndarray, ...]:
    """Per-span ``(f_x, f_n, moment)`` of strips with free stream ``U_s`` and plunge rate ``xi'``.

    ``gamma = atan2(xi', U_s)``, ``alpha = theta + gamma``; ``f_x`` forward, ``f_n`` normal to the
    wing plane (up), ``moment`` nose up about the pitch axis.
    """
    gamma = np.arctan2(plunge, stream)
    alpha = theta + gamma
    alpha_s = bird.stall_angle
    cl = bird.lift_slope / (2 * math.pi) * 4 * alpha_s * np.sin(math.pi * alpha / (2 * alpha_s))
    cd = bird.cd0 + bird.cd_max * np.sin(alpha) ** 2
    dynamic = 0.5 * bird.air_density * (stream**2 + plunge**2) * bird.chord
    lift, drag = dynamic * cl, dynamic * cd
    f_x = lift * np.sin(gamma) - drag * np.cos(gamma)
    f_n = lift * np.cos(gamma) + drag * np.sin(gamma)
    offset = (bird.pitch_axis - 0.25) * bird.chord
    c_n = cl * np.cos(alpha) + cd * np.sin(alpha)
    moment = dynamic * bird.chord * (offset / bird.chord * c_n + bird.cm_ac)
    return f_x, f_n, moment


def wing_loads(bird: Bird, x: np.ndarray, t: float) -> tuple[float, float, float, float]:
    """``(X, Z, M, P)``: both wings' body-axis force and moment about the CoM, and one wing's power."""
    u, w, q, _ = x
    phi, phi_dot, theta, theta_dot = root_motion(bird, t)
    y, wts = bird.y, bird.weights
    z_s = bird.root_z - y * math.sin(phi)
    stream = u - q * z_s
    plunge = y * phi_dot - (w + q * bird.root_x) * math.cos(phi)
    f_x, f_n, moment = section_loads(bird, stream, plunge, theta)
    f_z = f_n * math.cos(phi)
    X, Z = np.dot(wts, f_x), np.dot(wts, f_z)
    M = np.dot(wts, bird.root_x * f_z - z_s * f_x + moment * math.cos(phi))
    power = phi_dot * np.dot(wts, f_n * y) - theta_dot * np.dot(wts, moment)
    return 2 * X, 2 * Z, 2 * M, power


def surface_force(rho: float, area: float, cl: float, cd: float, U: float, W: float) -> tuple[float, float]:
    """Body-axis ``(X, Z)`` of lift ``cl`` normal to and drag ``cd`` along the relative wind of a
    point moving at ``(U, W)`` through still air."""
    speed = math.hypot(U, W)
    half = 0.5 * rho * area * speed
    return half * (-cl * W - cd * U), half * (cl * U - cd * W)


def tail_loads(bird: Bird, x: np.ndarray) -> tuple[float, float, float]:
    """``(X, Z, M)`` of the horizontal tail (zeros without one)."""
    tail = bird.tail
    if tail is None:
        return 0.0, 0.0, 0.0
    u, w, q, _ = x
    U, W = u - q * tail.z, w + q * tail.x
    cl = tail.slope * (tail.incidence + math.atan2(-W, U))
    cd = tail.cd0 + cl**2 / (math.pi * tail.aspect_ratio)
    X, Z = surface_force(bird.air_density, tail.area, cl, cd, U, W)
    return X, Z, tail.x * Z - tail.z * X


def external_loads(bird: Bird, x: np.ndarray, t: float) -> tuple[float, float, float]:
    """``(X, Z, M)`` of the wings' aerodynamics, tail and body drag on the bird, about the body's CoM."""
    u, w = x[0], x[1]
    Xw, Zw, Mw, _ = wing_loads(bird, x, t)
    Xt, Zt, Mt = tail_loads(bird, x)
    Xb, Zb = surface_force(bird.air_density, bird.body_drag_area, 0.0, 1.0, u, w)
    return Xw + Xt + Xb, Zw + Zt + Zb, Mw + Mt


#: Span points of the wing's mass integrals (Gauss: exact for the quadratic-in-y integrands).
MASS_POINTS = 6


def _chord(bird: Bird, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray) -> float:
    """Both wings' ``int int (p0 + p1 x_c + p2 x_c^2) dm`` for span samples ``p_k(y)`` at :data:`MASS_POINTS`."""
    nodes, weights = np.polynomial.legendre.leggauss(MASS_POINTS)
    weights = 0.5 * bird.semi_span * weights
    m, m_x, i_p = bird.section
    return 2 * float(np.dot(weights, m * p0 + m_x * p1 + i_p * p2))


def _mass_y(bird: Bird) -> np.ndarray:
    nodes, _ = np.polynomial.legendre.leggauss(MASS_POINTS)
    return 0.5 * bird.semi_span * (nodes + 1.0)


def _vertical(bird: Bird, t: float) -> tuple[np.ndarray, ...]:
    """``r_z = A + B x_c`` of the wing's mass elements and its rates: ``(A, B, A', B', A'', B'')``
    at the span points (``B`` alike along the span, as arrays)."""
    y = _mass_y(bird)
    phi, dphi, theta, dtheta = root_motion(bird, t)
    ddphi, ddtheta = root_accelerations(bird, t)
    s, c = math.sin(phi), math.cos(phi)
    one = np.ones_like(y)
    A, B = bird.root_z - y * s, -theta * c * one
    dA, dB = -y * c * dphi, (-dtheta * c + theta * s * dphi) * one
    ddA = y * s * dphi**2 - y * c * ddphi
    ddB = (-ddtheta * c + 2 * dtheta * s * dphi + theta * c * dphi**2 + theta * s * ddphi) * one
    return A, B, dA, dB, ddA, ddB


def rhs(t: float, x: np.ndarray, bird: Bird) -> np.ndarray:
    """``dx/dt`` of the body states ``(u, w, q, theta_b)``."""
    return _accelerations(bird, x, t)[0]


def _accelerations(bird: Bird, x: np.ndarray, t: float) -> tuple[np.ndarray, float, float]:
    """The body's rates, and the acceleration of its CoM along z and ``q'`` (wing mass: the
    whole bird's momentum, module docstring)."""
    u, w, q, theta_b = x
    X, Z, M = external_loads(bird, x, t)
    m, g = bird.mass, bird.gravity
    gx, gz = -g * math.sin(theta_b), -g * math.cos(theta_b)
    if bird.wing_density == 0:
        ax, az, q_dot = X / m + gx, Z / m + gz, M / bird.pitch_inertia
        return np.array([ax + q * w, az - q * u, q_dot, q]), az, q_dot
    A, B, dA, dB, ddA, ddB = _vertical(bird, t)
    zero = np.zeros_like(A)
    rx0 = bird.root_x + zero  # r_x = rx0 - x_c
    Sx, Sz = _chord(bird, rx0, -1.0 + zero, zero), _chord(bird, A, B, zero)
    dSz, ddSz = _chord(bird, dA, dB, zero), _chord(bird, ddA, ddB, zero)
    # int (r_x^2 + r_z^2) dm, its rate int 2 r_z r_z' dm, and H' = int r_x r_z'' dm (r_x fixed)
    Iw = _chord(bird, rx0**2 + A**2, -2 * rx0 + 2 * A * B, 1.0 + B**2)
    dIw = _chord(bird, 2 * A * dA, 2 * (A * dB + B * dA), 2 * B * dB)
    dH = _chord(bird, rx0 * ddA, rx0 * ddB - ddA, -ddB)
    matrix = np.array([[m, 0.0, -Sz], [0.0, m, Sx], [-Sz, Sx, bird.pitch_inertia + Iw]])
    vector = np.array([X + m * gx + q**2 * Sx + 2 * q * dSz,
                       Z + m * gz + q**2 * Sz - ddSz,
                       M + Sx * gz - Sz * gx - q * dIw - dH])
    ax, az, q_dot = np.linalg.solve(matrix, vector)
    return np.array([ax + q * w, az - q * u, q_dot, q]), az, q_dot


def power(bird: Bird, x: np.ndarray, t: float) -> float:
    """One wing's actuator power ``M_phi phi' + M_theta theta'``: against the aerodynamic loads and,
    with mass, the wing's own inertia and the body frame's (module docstring)."""
    aero = wing_loads(bird, x, t)[3]
    if bird.wing_density == 0:
        return aero
    _, az, q_dot = _accelerations(bird, x, t)
    q, theta_b = x[2], x[3]
    phi, dphi, theta, dtheta = root_motion(bird, t)
    ddphi, ddtheta = root_accelerations(bird, t)
    y = _mass_y(bird)
    A, B = _vertical(bird, t)[:2]
    s, c = math.sin(phi), math.cos(phi)
    # a_z - g_z of the frame at an element: e0 + e1 x_c; dr_z/dphi = -y c + x_c theta s; dr_z/dtheta = -x_c c
    e0 = az + bird.gravity * math.cos(theta_b) + q_dot * bird.root_x - q**2 * A
    e1 = -q_dot - q**2 * B
    zero = np.zeros_like(y)
    frame_phi = _chord(bird, e0 * (-y * c), e0 * theta * s + e1 * (-y * c), e1 * theta * s) / 2
    frame_theta = _chord(bird, zero, -e0 * c, -e1 * c) / 2
    # the section model's own inertia of one wing: M_RR = int [[y^2 m, y m x_ec], [y m x_ec, I_p]] dy
    own_phi = _chord(bird, y**2 * ddphi, y * ddtheta, zero) / 2
    own_theta = _chord(bird, zero, y * ddphi, zero + ddtheta) / 2
    return aero + (own_phi + frame_phi) * dphi + (own_theta + frame_theta) * dtheta


# ------------------------------------------------------------------ orbit and multipliers

def flow(bird: Bird, x0: np.ndarray, duration: float, t0: float = 0.0) -> np.ndarray:
    """The state at ``t0 + duration`` from ``x0`` at ``t0`` (tolerances :data:`RTOL`, :data:`ATOL`)."""
    sol = solve_ivp(rhs, (t0, t0 + duration), np.asarray(x0, float), method="DOP853", rtol=RTOL, atol=ATOL,
                    args=(bird,))
    if not sol.success:
        raise RuntimeError(f"integration failed: {sol.message}")
    return sol.y[:, -1]


def state_scale(x: np.ndarray) -> np.ndarray:
    """Scale of each state for finite differences: speeds by the speed, angles and rates by one."""
    speed = max(1.0, float(np.hypot(x[0], x[1])))
    return np.array([speed, speed, 1.0, 1.0])


def periodic_orbit(bird: Bird, guess: np.ndarray, period: float | None = None) -> np.ndarray:
    """``x(0)`` of the orbit with ``x(T) = x(0)`` (``T`` the flapping period unless given).

    Raises
    ------
    RuntimeError
        When Newton does not reach :data:`NEWTON_TOL`.
    """
    T = bird.period if period is None else period
    sol = root(lambda x0: flow(bird, x0, T) - x0, np.asarray(guess, float), method="hybr",
               options={"xtol": 1e-13})
    defect = np.max(np.abs(flow(bird, sol.x, T) - sol.x))
    if defect > NEWTON_TOL * max(1.0, np.max(np.abs(sol.x))):
        raise RuntimeError(f"no periodic orbit: defect {defect:.3g} ({sol.message})")
    return sol.x


def monodromy(bird: Bird, x0: np.ndarray, period: float | None = None, step: float = MONODROMY_STEP) -> np.ndarray:
    """``d x(T) / d x(0)`` by central differences of :func:`flow`."""
    T = bird.period if period is None else period
    steps = step * state_scale(x0)
    columns = []
    for i, h in enumerate(steps):
        e = np.zeros(4)
        e[i] = h
        columns.append((flow(bird, x0 + e, T) - flow(bird, x0 - e, T)) / (2 * h))
    return np.column_stack(columns)


def jacobian(bird: Bird, x: np.ndarray, t: float = 0.0, step: float = JACOBIAN_STEP) -> np.ndarray:
    """``d rhs / d x`` at ``(t, x)`` by central differences."""
    steps = step * state_scale(x)
    columns = []
    for i, h in enumerate(steps):
        e = np.zeros(4)
        e[i] = h
        columns.append((rhs(t, x + e, bird) - rhs(t, x - e, bird)) / (2 * h))
    return np.column_stack(columns)


def multipliers(matrix: np.ndarray) -> np.ndarray:
    """Eigenvalues sorted by decreasing modulus, then by decreasing imaginary part."""
    values = np.linalg.eigvals(matrix)
    return values[np.lexsort((-values.imag.round(12), -np.abs(values).round(12)))]


# ------------------------------------------------------------------ cycle metrics

def _augmented(t: float, z: np.ndarray, bird: Bird) -> np.ndarray:
    """Body states plus the integrands of horizontal speed, climb rate, power and pitch."""
    x = z[:4]
    u, w, _, theta_b = x
    c, s = math.cos(theta_b), math.sin(theta_b)
    return np.concatenate([rhs(t, x, bird), [u * c - w * s, u * s + w * c, power(bird, x, t), theta_b]])


def cycle_metrics(bird: Bird, x0: np.ndarray) -> dict[str, float]:
    """Flight speed, climb rate, mean power (one wing), cost of transport, body pitch mean and range."""
    T = bird.period
    sol = solve_ivp(_augmented, (0.0, T), np.concatenate([x0, np.zeros(4)]), method="DOP853", rtol=RTOL,
                    atol=ATOL, args=(bird,), dense_output=True)
    speed, climb, power, pitch = sol.y[4:, -1] / T
    low, high = _pitch_extrema(sol.sol, T)
    return {"flight_speed": speed, "climb_rate": climb, "mean_power": power,
            "cost_of_transport": 2 * power / (bird.mass * bird.gravity * speed),
            "body_pitch_mean": pitch, "body_pitch_range": high - low}


def _pitch_extrema(dense, T: float) -> tuple[float, float]:
    """Smallest and largest ``theta_b`` over the cycle: at the zeros of ``q`` (dense output)."""
    ts = np.linspace(0.0, T, PITCH_SAMPLES + 1)
    q = dense(ts)[2]
    values = [dense(0.0)[3]]
    for a, b, qa, qb in zip(ts[:-1], ts[1:], q[:-1], q[1:]):
        if qa == 0.0 or qa * qb < 0.0:
            values.append(dense(brentq(lambda t: dense(t)[2], a, b, xtol=1e-14))[3])
    return min(values), max(values)


def orbit_report(bird: Bird, guess: np.ndarray) -> dict:
    """The periodic orbit from ``guess``, its metrics and Floquet multipliers."""
    x0 = periodic_orbit(bird, guess)
    values = multipliers(monodromy(bird, x0))
    radius = float(np.max(np.abs(values)))
    return {"x0": dict(zip(STATE_NAMES, map(float, x0))), "metrics": cycle_metrics(bird, x0),
            "multipliers": [[float(v.real), float(v.imag)] for v in values],
            "spectral_radius": radius, "stable": radius < 1.0}


# ------------------------------------------------------------------ reference cases

#: The pigeon-like bird of every case (rigid, massless wing: wing.density 0), problem-file keys.
_PIGEON = {
    "wing": {"semi_span": 0.30, "chord": 0.105, "pitch_axis": 0.30, "density": 0.0},
    "structure": {"model": "rigid"},
    "aero": {"model": "quasi_steady", "air_density": 1.225, "airspeed": 15.0, "stall_angle": 0.7,
             "lift_slope": 2 * math.pi, "cd0": 0.02, "cd_max": 1.0, "cm_ac": -0.01, "strips": 10},
    "kinematics": {"type": "harmonic", "frequency": 6.0, "flap_amplitude": 0.4, "pitch_mean": 0.05,
                   "pitch_amplitude": 0.1, "phase": math.pi / 2},
    "power_model": "net",
}
_TAIL = {"area": 0.02, "aspect_ratio": 2.0, "x": -0.2, "z": 0.0, "incidence": -0.05, "cd0": 0.01}


def _case(wing_root_x: float, tail: dict | None, wing_density: float = 0.0) -> dict:
    """The pigeon with its hinge at ``(wing_root_x, 0.03)`` from the CoM, ``tail`` and wings of
    ``wing_density`` (kg/m^3 of the 8 mm plate: 60 gives 15 g a wing, the pigeon problems')."""
    flight = {"model": "longitudinal", "mass": 0.4, "gravity": 9.81, "pitch_inertia": 3e-3,
              "body_drag_area": 4.4e-4, "wing_root": {"x": wing_root_x, "z": 0.03}}
    if tail is not None:
        flight["tail"] = tail
    wing = {**_PIGEON["wing"], "density": wing_density, "thickness": 0.008} if wing_density else _PIGEON["wing"]
    return {**_PIGEON, "wing": wing, "flight": flight}


#: name -> (problem-like mapping, Newton's guess of (u, w, q, theta_b)).
CASES: dict[str, tuple[dict, list[float]]] = {
    "tail_stable": (_case(-0.01, _TAIL), [16.5, 0.0, -0.8, 0.1]),
    "small_tail_unstable": (_case(0.0, {**_TAIL, "area": 0.004}), [16.5, 0.17, -0.57, 0.13]),
    "tailless_unstable": (_case(0.0, None), [27.0, 2.0, 0.4, -0.03]),
    "tail_stable_wing_mass": (_case(-0.01, _TAIL, 60.0), [15.7, 0.69, -2.8, 0.059]),
    "small_tail_unstable_wing_mass": (_case(0.0, {**_TAIL, "area": 0.004}, 60.0), [14.76, 0.098, -0.95, 0.126]),
}
#: The cases whose wings have mass (their oracle orbits take 25-30 s each: slow tests).
WING_MASS_CASES = tuple(name for name, (problem, _) in CASES.items() if problem["wing"]["density"] > 0)


def reference() -> dict:
    """Every case's problem mapping, orbit, metrics and multipliers (the JSON of ``--write``)."""
    out = {"about": ("flapocp free-flight oracle (tests/flight_oracle.py): rigid quasi-steady bird, massless "
                     "wings unless wing.density > 0 (then x0 is the body's own CoM's); "
                     "x0 at t = 0 (flap angle 0, downstroke starting); mean_power per wing, net; "
                     "multipliers as [re, im], by decreasing modulus"),
           "rtol": RTOL, "cases": {}}
    for name, (problem, guess) in CASES.items():
        out["cases"][name] = {"problem": problem, **orbit_report(Bird.from_problem(problem), np.array(guess))}
    return out


def main(argv: list[str] | None = None) -> int:
    """Print the reference orbits; ``--write`` stores them in ``results/flight_oracle_reference.json``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"write {REFERENCE.name}")
    args = parser.parse_args(argv)
    text = json.dumps(reference(), indent=2, default=float) + "\n"
    if args.write:
        REFERENCE.write_text(text, encoding="utf-8")
        print(f"wrote {REFERENCE}")
    else:
        print(text, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
