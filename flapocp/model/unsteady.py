"""Unsteady thin-aerofoil strip aerodynamics, ``aero.model: theodorsen`` (docs/theory.md §5).

Every strip is a 2-D flat plate of semi-chord ``b = c / 2`` pitching about the pitch (elastic)
axis at ``x = a b`` from mid-chord, ``a = 2 * wing.pitch_axis - 1`` (Theodorsen's ``a``), and
plunging with ``xi`` (positive down, measured at the pitch axis); ``theta`` positive nose up;
``U = V_inf`` lies in the wing plane. Functions work elementwise on CasADi expressions.

Linear theory (Theodorsen 1935, Garrick 1936, NACA Reports 496 and 567), per unit span:

- 3/4-chord downwash ``Q = U theta + xi_dot + b (1/2 - a) theta_dot``;
- circulatory lift ``L_c = 2 pi rho U b C(k) Q`` at the quarter chord;
- non-circulatory (added-mass) normal force and moment about the pitch axis
  ``N_nc = pi rho b^2 (xi_ddot + U theta_dot - b a theta_ddot)``,
  ``M_nc = pi rho b^2 (b a xi_ddot - U b (1/2 - a) theta_dot - b^2 (1/8 + a^2) theta_ddot)``;
- moment ``M = M_nc + b (a + 1/2) L_c``;
- leading-edge suction ``S = 2 pi rho b (C(k) Q - b theta_dot / 2)^2`` and the forward force
  of the pressure distribution ``T = S - (L_c + N_nc) theta`` (Garrick: suction minus the
  backward tilt of the normal force).

Time domain. ``C(k)`` is realised by a rational approximation in ``s = i k`` (reduced time
``t U / b``), ``C(k) ~ 1 - sum_i A_i s / (s + beta_i)`` with ``sum_i A_i = 1/2`` (so
``C(inf) = 1/2`` exactly and ``C(0) = 1``), as lag states ``x_i`` per strip:
``x_i_dot = beta_i (kappa / b) (z - x_i)``, ``z_e = (1 - sum A_i) z + sum A_i x_i`` — a low-pass
filter of the 3/4-chord upwash over U, ``z = W / U`` (linear: ``Q / U``, the quasi-steady angle),
whose frequency response is exactly the rational function. With two states these are R. T.
Jones' constants; 4, 6 and 8 states are flapocp's fits (:mod:`flapocp.model.theodorsen_function`:
the fit and its error). With ``aero.lag_nodes`` the lag states sit at fewer spanwise nodes
than strips and the strips interpolate them (:class:`LagNodes`).

Nonlinear strip model (bird-scale flapping, large plunge velocities and pitch angles; docs/theory.md
section 5.3, eqs. (5.1)-(5.14)), chosen so that it is the seed's quasi-steady model at low
frequency, exactly linear Theodorsen/Garrick at small amplitude (every change is of higher order
in the amplitude), and leaves ``<P> - U <T> >= 0`` for every periodic motion of an inviscid strip
with ``|theta| < pi/2``:

- the air's velocity relative to the 3/4-chord point, in the chord frame (exact for the plate's
  rigid motion): upwash ``W = U sin theta + xi_dot cos theta + b (1/2 - a) theta_dot`` and
  chordwise speed ``u_t = U cos theta - xi_dot sin theta``; ``alpha_qs = atan2(W, u_t)``;
- the lag filter acts on ``z = W / U`` in the reduced time of ``sigma kappa >= 0``,
  ``kappa = U / cos theta - x_e theta_dot tan theta`` (:func:`filter_speed`; linear: ``U``),
  ``sigma`` its smoothed sign (:func:`speed_sign`, 1 short of extreme pitch rates); effective
  upwash ``W_e = U z_e``;
- effective angle ``alpha_e = atan2(W_e, u_t)`` (the stall law and the drag law see it), the
  circulation ``Gamma_e = b u_e c_l(alpha_e)``, ``u_e = |(u_t, W_e)|``,
  ``c_l = (a0 / 2 pi) 4 alpha_s sin(pi alpha_e / (2 alpha_s))`` (inviscid ``alpha_s = pi/2``:
  ``Gamma_e = a0 b W_e``);
- Kutta-Joukowski with the 3/4-chord wind less the lag deficit ``(W - W_e) / cos theta`` normal to
  the wing plane: normal force ``N_c = rho sigma Gamma_e (u_t + (W - W_e) tan theta)`` at the quarter
  chord and leading-edge suction ``S = rho sigma Gamma_e (W_e - b theta_dot) + pi/2 rho b^3
  theta_dot^2`` (linear: Garrick's ``2 pi rho b (C Q - b theta_dot / 2)^2``; quasi-steady:
  ``l cos alpha`` and ``l sin alpha``, the seed's lift normal to the local wind);
- added mass: Theodorsen's form normal to the wing plane (so a constant matrix,
  :func:`added_mass_matrix`, that joins the structural mass — accelerations stay explicit), its
  free-stream terms with ``U cos theta`` and ``u_t``: ``N_nc = pi rho b^2 (xi_ddot - b a theta_ddot
  + U cos theta theta_dot)``, ``M_nc = pi rho b^2 (b a xi_ddot - b^2 (1/8 + a^2) theta_ddot
  - b theta_dot (u_t / 2 - a U cos theta))``, tilted back with the chord in the forward force;
- profile drag ``d = 1/2 rho V^2 c (cd0 + cd_max sin^2 alpha_e)`` along the wing-plane local wind
  ``gamma = atan2(w, U)``, ``w = xi_dot + b (1/2 - a) theta_dot``, ``V^2 = U^2 + w^2`` (as the
  quasi-steady model); ``mean_drag = <d cos gamma>``;
- forward force ``f_x = S cos theta - (N_c + N_nc) sin theta`` (linear: Garrick's ``S - N theta``),
  normal force ``f_n = N_c cos theta + S sin theta + N_nc + d sin gamma``, moment about the pitch
  axis ``M = x_e (N_c + d sin(theta + gamma)) + 1/2 rho V^2 c^2 C_mac + M_nc``, ``x_e = b (a + 1/2)``.

Energy (docs/theory.md §5.3): per strip, for every periodic motion, ``<P> - U <T> = rho <sigma
kappa Gamma_e (W - W_e)>`` plus the drag loss; inviscid, with the filter in the reduced time of
``sigma kappa``: ``rho a0 b U^2 <sigma kappa (sum A_i e_i^2 - (sum A_i e_i)^2)> >= 0``, ``e_i = z - x_i``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapocp.model.aero import AeroCoefficients, drag_coefficient, sinusoidal_lift_coefficient
from flapocp.model.lifting_line import LiftingLine
from flapocp.model.inflow_deficit import inflow_filter_speed, tilted_normal_force
from flapocp.model.theodorsen_function import RationalApproximation


def pitch_axis_position(pitch_axis: float) -> float:
    """Theodorsen's ``a``: pitch axis aft of mid-chord in semi-chords, ``2 x / c - 1``."""
    return 2.0 * pitch_axis - 1.0


def added_mass_matrix(plunge: np.ndarray, pitch: np.ndarray, weights: np.ndarray, chord: float, a: float) -> np.ndarray:
    """Apparent mass over the generalised coordinates, per unit air density (m^3-based units).

    From ``N_nc`` and ``M_nc`` (module docstring) by virtual work: the acceleration part of the
    generalised aerodynamic force is ``-rho A r_ddot`` with
    ``A = pi b^2 sum_s w_s [P P^T - b a (P T^T + T P^T) + b^2 (1/8 + a^2) T T^T]``, ``P = dxi/dr`` and
    ``T = dtheta/dr`` at strip ``s`` (``plunge``, ``pitch``: shape (n_r, n_strips)).
    Symmetric, positive semi-definite (``det`` of the 2x2 section block ``b^2 / 8 > 0``).
    """
    b = 0.5 * chord
    pw, tw = plunge * weights, pitch * weights
    matrix = pw @ plunge.T - b * a * (pw @ pitch.T + tw @ plunge.T) + b**2 * (0.125 + a**2) * (tw @ pitch.T)
    return np.pi * b**2 * matrix


@dataclass(frozen=True)
class UnsteadyLoads:
    """Loads per unit span at each strip (N/m, N m/m) and the lag-state derivatives."""

    #: force normal to the wing plane, positive up
    normal: ca.SX
    #: forward force of the pressure distribution (suction minus tilt of the normal force)
    thrust: ca.SX
    #: backward component of the profile drag, d cos(gamma)
    drag_backward: ca.SX
    #: pitching moment about the pitch axis, positive nose up
    moment: ca.SX
    #: quasi-steady 3/4-chord angle and effective (lagged) angle, rad
    alpha_quasi_steady: ca.SX
    alpha_effective: ca.SX
    #: d/dt of the lag states, (n_strips, n_lag) flattened strip by strip, rad/s
    lag_rate: ca.SX
    #: d/dt of the lifting line's induced-angle mode amplitudes (finite span; empty for 2-D strips), rad/s
    induced_rate: ca.SX
    #: the lag filter's input (the normal wash over U, ``W / U``) and its speed ``sigma kappa`` (m/s)
    filter_input: ca.SX | None = None
    filter_speed: ca.SX | None = None


def lag_filter(filter_input: ca.SX, lag: ca.SX, speed: ca.SX, semi_chord: float, approx: RationalApproximation,
               gains: np.ndarray | None = None):
    """Effective value and lag-state rates for one strip (``lag``: its n states).

    ``x_i_dot = beta_i (u_t / b) (z - x_i)``, ``z_e = (1 - sum A) z + sum A_i x_i`` with ``z`` the
    filter input and ``u_t`` the speed whose reduced time the filter runs in; ``gains``: this
    strip's own ``A_i`` on ``approx``'s poles (``aero.shed_wake: finite_span``), else ``approx``'s.
    """
    gains = np.array(approx.gains) if gains is None else np.asarray(gains, dtype=float)
    poles = np.array(approx.poles)
    lagged = (1.0 - float(gains.sum())) * filter_input + ca.dot(ca.DM(gains), lag)
    rate = ca.DM(poles) * (speed / semi_chord) * (filter_input - lag)
    return lagged, rate


@dataclass(frozen=True)
class LagNodes:
    """Lag states at spanwise nodes other than the strips (``aero.lag_nodes``).

    The filter is linear, so lagging the filter input at ``M`` nodes and interpolating the lag
    states to the strips (``interpolation``, Lagrange through the nodes) is exact whenever the
    filter input and its speed are polynomials of degree ``< M`` in ``y`` (a uniform speed and
    an input of degree ``< M``); otherwise its error is the interpolation error of the input.
    """

    #: the filter input at the nodes (the normal wash over U), shape (M, 1)
    filter_input: ca.SX
    #: lag state at strip s = sum_m interpolation[s, m] * lag state at node m
    interpolation: np.ndarray
    #: the filter speed ``sigma kappa`` at the nodes (m/s), shape (M, 1)
    speed: ca.SX


def three_quarter_chord_inflow(
    plunge_rate: ca.SX, pitch: ca.SX, pitch_rate: ca.SX, airspeed: ca.SX, chord: float, a: float
) -> tuple[ca.SX, ca.SX]:
    """``(W, u_t)``: the air's velocity relative to the 3/4-chord point of the plate, in the chord
    frame (exact for the rigid motion of the section): the upwash normal to the chord
    ``W = U sin theta + xi_dot cos theta + b (1/2 - a) theta_dot`` and the chordwise speed (from
    the leading edge aft) ``u_t = U cos theta - xi_dot sin theta``; the quasi-steady angle is
    ``alpha_qs = atan2(W, u_t)`` (linear: ``W = Q``, ``alpha_qs = Q / U``)."""
    sin_t, cos_t = ca.sin(pitch), ca.cos(pitch)
    wash = airspeed * sin_t + plunge_rate * cos_t + 0.5 * chord * (0.5 - a) * pitch_rate
    return wash, airspeed * cos_t - plunge_rate * sin_t


def lagrange_matrix(nodes: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``L[s, m]``: the Lagrange basis polynomial of ``nodes[m]`` at ``points[s]``."""
    nodes, points = np.asarray(nodes, float), np.asarray(points, float)
    matrix = np.ones((points.size, nodes.size))
    for m in range(nodes.size):
        for k in range(nodes.size):
            if k != m:
                matrix[:, m] *= (points - nodes[k]) / (nodes[m] - nodes[k])
    return matrix


def _lagged_angles(
    alpha_qs: ca.SX, lag: ca.SX, coeffs: AeroCoefficients, approx: RationalApproximation, induced: ca.SX | None,
    nodes: LagNodes | None = None, speed: ca.SX | None = None, strip_gains: np.ndarray | None = None,
) -> tuple[ca.SX, ca.SX]:
    """Effective (lagged) filter outputs and lag-state rates of all strips.

    ``alpha_qs`` is the filter input per strip (the normal wash over U, ``W / U``: the linear
    3/4-chord angle), ``speed`` the filter speed ``sigma kappa`` per strip (default U). 2-D strips: every
    strip filters its own input (:func:`lag_filter`). Finite span (``induced``: the strips' induced
    angles, read from the lifting line's mode states): the filter input is ``alpha_qs - alpha_i``
    (the modes relax to the lifting line's steady amplitudes of ``c_l(alpha_e)``,
    :meth:`~flapocp.model.lifting_line.LiftingLine.induced_angle_rate`). ``strip_gains`` (strips,
    n): every strip's own gains on ``approx``'s poles (:mod:`flapocp.model.shed_wake`).
    """
    n_strips = alpha_qs.numel()
    n_lag = approx.states
    b = 0.5 * coeffs.chord
    speed = ca.repmat(coeffs.airspeed, n_strips, 1) if speed is None else speed
    filter_input = alpha_qs if induced is None else alpha_qs - induced
    if nodes is not None:
        gains, poles = np.array(approx.gains), np.array(approx.poles)
        n_nodes = nodes.interpolation.shape[1]
        lag_nodes = ca.reshape(lag, n_lag, n_nodes)  # column m: node m's states
        rate = ca.DM(poles) * (ca.repmat(nodes.speed.T, n_lag, 1) / b) * (ca.repmat(nodes.filter_input.T, n_lag, 1) - lag_nodes)
        if strip_gains is not None:
            # strip s: sum_i A_i(y_s) sum_m L_sm x_im (the nodes' states interpolated, then weighted)
            states = ca.mtimes(ca.DM(nodes.interpolation), lag_nodes.T)
            lagged = ca.sum2(ca.DM(strip_gains) * states)
            return ca.DM(1.0 - strip_gains.sum(axis=1)) * filter_input + lagged, ca.vec(rate)
        lagged = ca.mtimes(ca.mtimes(ca.DM(gains).T, lag_nodes), ca.DM(nodes.interpolation.T)).T
        return (1.0 - float(gains.sum())) * filter_input + lagged, ca.vec(rate)
    alpha_e_list, rate_list = [], []
    for s in range(n_strips):
        gains_s = None if strip_gains is None else strip_gains[s]
        alpha_e_s, rate_s = lag_filter(filter_input[s], lag[s * n_lag : (s + 1) * n_lag], speed[s], b, approx, gains_s)
        alpha_e_list.append(alpha_e_s)
        rate_list.append(rate_s)
    return ca.vertcat(*alpha_e_list), ca.vertcat(*rate_list)


#: Half-width of the smoothed sign of the filter speed, as a fraction of U (:func:`speed_sign`).
SIGN_WIDTH = 0.05


def speed_sign(speed: ca.SX, airspeed: ca.SX) -> ca.SX:
    """``sigma``: the sign of the filter speed ``kappa``, smoothed (C^1) on ``|kappa| < eps``,
    ``eps = SIGN_WIDTH * U``: ``sigma = 1`` for ``kappa >= eps`` (every motion short of pitch rates
    ``x_e theta_dot sin(theta) > 0.95 U``: the model is unchanged there), ``-1`` for ``kappa <= -eps``,
    ``sigma = r (3 - r^2) / 2`` with ``r = kappa / eps`` between; ``sigma kappa >= 0`` everywhere."""
    ratio = speed / (SIGN_WIDTH * airspeed)
    return ca.if_else(ratio >= 1, 1, ca.if_else(ratio <= -1, -1, 0.5 * ratio * (3 - ratio**2)))


def filter_speed(pitch: ca.SX, pitch_rate: ca.SX, airspeed: ca.SX, quarter_chord_offset: float) -> ca.SX:
    """``kappa = U / cos(theta) - x_e theta_dot tan(theta)``: the speed whose reduced time the lag
    filter runs in (linear: ``U``), the speed that multiplies the lag deficit in the power
    (docs/theory.md eq. 5.10); ``x_e = b (a + 1/2)``. Defined for ``|theta| < pi/2``."""
    return airspeed / ca.cos(pitch) - quarter_chord_offset * pitch_rate * ca.tan(pitch)


def _circulatory_loads(
    wash: ca.SX, chordwise: ca.SX, wash_e: ca.SX, sign: ca.SX, pitch: ca.SX, pitch_rate: ca.SX, coeffs: AeroCoefficients
):
    """Chord-frame circulatory loads of the effective inflow, and ``Gamma_e``: the effective angle
    ``alpha_e = atan2(W_e, u_t)``, the circulation ``Gamma_e = b u_e c_l(alpha_e)``
    (``u_e = |(u_t, W_e)|``); Kutta-Joukowski with the effective wind, the 3/4-chord wind less the
    lag deficit ``(W - W_e) / cos(theta)`` normal to the wing plane: the normal force
    ``N_c = rho sigma Gamma_e (u_t + (W - W_e) tan theta)`` at the quarter chord and the leading-edge
    suction ``S = rho sigma Gamma_e (W_e - b theta_dot) + pi/2 rho b^3 theta_dot^2`` (inviscid,
    ``c_l = 2 pi sin alpha``, ``sigma = 1``: ``S = 2 pi rho b (W_e - b theta_dot / 2)^2 >= 0``)."""
    b = 0.5 * coeffs.chord
    rho = coeffs.air_density
    alpha_e = ca.atan2(wash_e, chordwise)
    circulation = b * ca.sqrt(chordwise**2 + wash_e**2) * sinusoidal_lift_coefficient(alpha_e, coeffs)
    normal_c = rho * sign * circulation * (chordwise + (wash - wash_e) * ca.tan(pitch))
    suction = rho * sign * circulation * (wash_e - b * pitch_rate) + 0.5 * ca.pi * rho * b**3 * pitch_rate**2
    return alpha_e, normal_c, suction, circulation


def unsteady_loads(
    plunge_rate: ca.SX,
    pitch: ca.SX,
    pitch_rate: ca.SX,
    lag: ca.SX,
    coeffs: AeroCoefficients,
    approx: RationalApproximation,
    a: float,
    lifting: LiftingLine | None = None,
    induced: ca.SX | None = None,
    nodes: LagNodes | None = None,
    strip_gains: np.ndarray | None = None, local_wind: bool = False,
    wake_speed: ca.SX | None = None, circulation_source: bool = False, inflow_deficit: bool = False,
) -> UnsteadyLoads:
    """Strip loads of the nonlinear Theodorsen model without the added mass' acceleration part (:func:`with_added_mass`).

    ``plunge_rate``, ``pitch``, ``pitch_rate``: columns over the strips; ``lag``: the lag states strip by strip.
    ``lifting``, ``induced`` (the lifting line's mode amplitudes): finite span, the induced angle subtracted from
    the filter input (the lost suction is the induced drag). Options (docs/theory.md §5.5): ``strip_gains``
    (``aero.shed_wake: finite_span``); ``local_wind`` (``aero.induced_wind: local``: the input loses
    ``u_t alpha_i / U``); ``circulation_source`` (``aero.induced_source: circulation``: the lifting line driven
    by ``Gamma_e / (b U) = c_l u_e / U``); ``inflow_deficit`` (``aero.shed_deficit: inflow``: the shed deficit
    normal to the inflow, :mod:`flapocp.model.inflow_deficit`). ``coeffs.airspeed`` may be a column over the
    strips (a free body); ``wake_speed`` is then the lifting line's one convection speed (default ``coeffs.airspeed``).
    """
    b = 0.5 * coeffs.chord
    rho, u = coeffs.air_density, coeffs.airspeed
    wash, chordwise = three_quarter_chord_inflow(plunge_rate, pitch, pitch_rate, u, coeffs.chord, a)
    kappa = (inflow_filter_speed(wash, chordwise, pitch_rate, u, b) if inflow_deficit
             else filter_speed(pitch, pitch_rate, u, coeffs.quarter_chord_offset))
    sign = speed_sign(kappa, u)
    # finite span: ``induced`` holds the lifting line's mode amplitudes; the strips read alpha_i
    induced_angle = None if lifting is None else lifting.induced_angle(induced)
    if local_wind and induced_angle is not None:
        induced_angle = induced_angle * chordwise / u
    # the filter runs in the reduced time of sigma kappa >= 0
    lagged, lag_rate = _lagged_angles(wash / u, lag, coeffs, approx, induced_angle, nodes, sign * kappa, strip_gains)
    alpha_e, normal_c, suction, gamma_e = _circulatory_loads(wash, chordwise, u * lagged, sign, pitch, pitch_rate, coeffs)
    if inflow_deficit:  # the shed part of the deficit normal to the inflow
        normal_c = tilted_normal_force(normal_c, rho * sign * gamma_e, wash, induced_angle, u * lagged, chordwise, pitch, u)
    cl = sinusoidal_lift_coefficient(alpha_e, coeffs)
    # the modes relax towards N P c_l of the same c_l (circulation_source: of Gamma_e / (b U) = c_l u_e / U)
    induced_rate = ca.SX(0, 1) if lifting is None else lifting.induced_angle_rate(
        induced, gamma_e / (b * u) if circulation_source else cl,
        u if wake_speed is None else wake_speed)
    # profile drag along the wing-plane local wind (U, w34), as the quasi-steady model
    w34 = plunge_rate + b * (0.5 - a) * pitch_rate
    speed_sq = u**2 + w34**2
    dynamic = 0.5 * rho * speed_sq * coeffs.chord
    drag = dynamic * drag_coefficient(alpha_e, coeffs)
    speed = ca.sqrt(speed_sq)
    cos_g, sin_g = u / speed, w34 / speed
    sin_t, cos_t = ca.sin(pitch), ca.cos(pitch)
    # velocity part of the added-mass loads (the apparent-camber terms), U -> U cos(theta)
    mass = ca.pi * rho * b**2
    normal_nc = mass * u * cos_t * pitch_rate
    moment_nc = -mass * b * pitch_rate * (0.5 * chordwise - a * u * cos_t)
    normal = normal_c * cos_t + suction * sin_t + normal_nc + drag * sin_g
    thrust = suction * cos_t - (normal_c + normal_nc) * sin_t
    chord_normal = normal_c + drag * ca.sin(pitch + ca.atan2(w34, u))
    moment = coeffs.quarter_chord_offset * chord_normal + dynamic * coeffs.chord * coeffs.cm_ac + moment_nc
    return UnsteadyLoads(
        normal=normal,
        thrust=thrust,
        drag_backward=drag * cos_g,
        moment=moment,
        alpha_quasi_steady=ca.atan2(wash, chordwise),
        alpha_effective=alpha_e,
        lag_rate=lag_rate,
        induced_rate=induced_rate,
        filter_input=wash / u,
        filter_speed=sign * kappa,
    )


def added_mass_loads(plunge_accel: ca.SX, pitch_accel: ca.SX, air_density: ca.SX, chord: float, a: float):
    """Acceleration part of ``(N_nc, M_nc)`` per strip: ``pi rho b^2 (xi_ddot - b a theta_ddot)``
    and ``pi rho b^2 (b a xi_ddot - b^2 (1/8 + a^2) theta_ddot)``."""
    b = 0.5 * chord
    factor = ca.pi * air_density * b**2
    normal = factor * (plunge_accel - b * a * pitch_accel)
    moment = factor * (b * a * plunge_accel - b**2 * (0.125 + a**2) * pitch_accel)
    return normal, moment


def with_added_mass(
    loads: UnsteadyLoads, plunge_accel: ca.SX, pitch_accel: ca.SX, pitch: ca.SX, air_density: ca.SX, chord: float, a: float
) -> UnsteadyLoads:
    """``loads`` plus the acceleration part of the added-mass loads (normal to the wing plane,
    tilted back with the chord in the forward force)."""
    normal, moment = added_mass_loads(plunge_accel, pitch_accel, air_density, chord, a)
    return UnsteadyLoads(
        normal=loads.normal + normal,
        thrust=loads.thrust - normal * ca.sin(pitch),
        drag_backward=loads.drag_backward,
        moment=loads.moment + moment,
        alpha_quasi_steady=loads.alpha_quasi_steady,
        alpha_effective=loads.alpha_effective,
        lag_rate=loads.lag_rate,
        induced_rate=loads.induced_rate,
        filter_input=loads.filter_input,
        filter_speed=loads.filter_speed,
    )


def lag_state_names(strips: int, lag_states: int, nodes: bool = False) -> tuple[str, ...]:
    """Physics names of the aerodynamic lag states, strip by strip (``theodorsen``, ``finite_span``),
    or node by node with ``nodes`` (``aero.lag_nodes``: ``"lag node m aero lag i"``)."""
    where = "lag node" if nodes else "strip"
    return tuple(f"{where} {s + 1} aero lag {i + 1}" for s in range(strips) for i in range(lag_states))
