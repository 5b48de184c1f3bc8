"""Wing dynamics as CasADi Functions: the boundary between the model and the transcription.

``build_model(problem)`` returns a :class:`WingModel` holding

- ``ode(x, p, tau) -> (xdot, quad)``: state derivative (per second) and the integrands of the
  cycle averages (lift, thrust, drag, power and its smoothed positive part and modulus);
- ``outputs(x, p, tau) -> (root_angles, root_loads, power, lift, thrust, drag, tip_deflection,
  tip_twist, root_rates, root_stress, root_accelerations, angle_of_attack)``: what a user plots
  over a cycle (rates per second, stress in Pa; the angle of attack of every strip, root to tip,
  the one the stall law sees).

``p`` is the full parameter vector (``PARAMETER_NAMES``): every scalar that may be a decision
variable, so the same Functions serve evaluation, optimisation and sweeps.

Equations (module ``structure`` for the coordinates): with root motion ``r_R(t)`` prescribed
and elastic coordinates ``q``,
``M_ee q_ddot + C q_dot + K q = Q_e - M_eR r_R_ddot`` and the root actuator loads
``Q_act = M_RR r_R_ddot + M_Re q_ddot - Q_R`` (the elastic forces act on elastic coordinates
only, so they reach the root through the inertia coupling and the aerodynamic loads). The input
power is ``P = Q_act . r_R_dot`` (DESIGN.md §2). Generalised aerodynamic forces follow from
virtual work: ``Q = sum_s w_s (-f_n,s d xi_s/dr + M_s d theta_s/dr)`` (``f_n`` is positive up,
``xi`` positive down).

``aero.model: theodorsen`` (:mod:`flapocp.model.unsteady`, ``_build_unsteady_model``) appends
``aero.lag_states`` lag states per strip to ``x`` after the elastic ones and adds the strips'
added mass ``rho A`` to the mass matrix; virtual work, root loads, power and quadratures stay.
``aero.model: finite_span`` is the same model with the strips' angles corrected by the induced
downwash of a lifting line (:mod:`flapocp.model.lifting_line`): its induced angle in a few
spanwise (Glauert) modes whatever the strip count, one state per mode (``"induced angle mode n"``,
after the lag states).

Free kinematics with ``representation: collocated`` (:func:`flapocp.model.kinematics.collocated_root_motion`)
appends the root motion itself as the last six states, ``(phi, phi', a_phi, theta, theta', a_theta)``
in derivatives per unit ``tau``; ``a`` has zero rate inside an interval and its continuity is free
(the transcription's job), so it is the acceleration held on each interval: a control.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from flapocp.model.aero import AeroCoefficients, StripLoads, quasi_steady_loads
from flapocp.model.kinematics import (
    COLLOCATED_STATE_NAMES,
    RootMotion,
    collocated_root_motion,
    is_collocated,
    prescribed_root_motion,
    with_collocated_states,
)
from flapocp.model.lifting_line import LiftingLine, lifting_line
from flapocp.model.section import section_properties, thickness_scales
from flapocp.model.unsteady import (
    LagNodes,
    added_mass_matrix,
    filter_speed,
    lag_state_names,
    lag_state_scale,
    lagrange_matrix,
    pitch_axis_position,
    rational_approximation,
    speed_sign,
    three_quarter_chord_inflow,
    unsteady_loads,
    with_added_mass,
)
from flapocp.model.structure import (
    ShapeFunctions,
    StructuralMatrices,
    gauss_points,
    shape_functions,
    structural_matrices,
)
from flapocp.spec import FOURIER_PATHS, Problem, Wing

#: Every scalar that may be an NLP decision variable or parameter, in the order of ``p``.
PARAMETER_NAMES: tuple[str, ...] = (
    "kinematics.frequency",
    "kinematics.flap_amplitude",
    "kinematics.heave_amplitude",
    "kinematics.pitch_mean",
    "kinematics.pitch_amplitude",
    "kinematics.phase",
    "structure.youngs_modulus",
    "aero.airspeed",
    "aero.air_density",
    "aero.stall_angle",
    "aero.lift_slope",
    "aero.cd0",
    "aero.cd_max",
    "aero.cm_ac",
    # the section's thickness: stiffness that costs mass (model/section.thickness_scales)
    "wing.thickness",
    # free kinematics (Fourier): kinematics.flap.sin.K, ... (zero and unused otherwise)
    *FOURIER_PATHS,
)

#: Aerodynamic models with lag states per strip (the 2-D strips and their finite-span correction).
UNSTEADY_MODELS: tuple[str, ...] = ("theodorsen", "finite_span")

#: Names of the quadrature integrands; their integral over tau in [0, 1] is the cycle average.
QUADRATURE_NAMES: tuple[str, ...] = (
    "lift",
    "thrust",
    "drag",
    "power",
    "power_positive",
    "power_absolute",
)

#: Smoothing of |P| and max(P, 0) in the NLP: sqrt(P^2 + eps^2) with eps this fraction of the
#: dynamic-pressure power 1/2 rho V^3 c b (plus an absolute floor for rho = 0). Measured on the
#: flagship (bird_scale_flexible_max_efficiency, --set power_model=...), optimum efficiency and
#: IPOPT iterations for eps = 1e-6 / 1e-5 / 1e-4 / 1e-3:
#:   positive: 0.73733515 / 0.73733513 / 0.73733485 / 0.73732827  (29 / 26 / 31 / 26 iterations)
#:   absolute: max_iter / max_iter / 0.73584638 (82) / 0.73583183 (33)
#: A sharper kink stalls IPOPT on |P|; 1e-3 moves the optimum by < 2e-5 relative.
POWER_SMOOTHING = 1.0e-3
_POWER_SMOOTHING_FLOOR_W = 1.0e-9


@dataclass(frozen=True)
class WingModel:
    """CasADi Functions and numeric data of one wing configuration."""

    ode: ca.Function
    outputs: ca.Function
    state_names: tuple[str, ...]
    #: nominal magnitude of each state (m, rad, m/s, rad/s) for scaling
    state_scale: np.ndarray
    matrices: StructuralMatrices
    #: "flap" or "heave"
    plunge_shape: str
    semi_span: float
    chord: float
    #: trailing states that prescribe the root motion (collocated free kinematics): the wing's own
    #: states are the first ``state_count - prescribed_states``, and only they have Floquet multipliers
    prescribed_states: int = 0
    #: indices of the states held constant on each interval whose continuity is free (controls)
    control_states: tuple[int, ...] = ()

    @property
    def state_count(self) -> int:
        """Number of differential states."""
        return len(self.state_names)

    @property
    def wing_state_count(self) -> int:
        """States of the wing itself (elastic, aerodynamic), without the prescribed root motion."""
        return self.state_count - self.prescribed_states

    def parameter_values(self, problem: Problem) -> np.ndarray:
        """``p`` with every leaf of ``problem`` at its value (a guess for a variable)."""
        return np.array([problem.value(name) for name in PARAMETER_NAMES], dtype=float)


def parameter_symbols() -> tuple[ca.SX, dict[str, ca.SX]]:
    """The symbolic parameter vector and its entries by dotted name."""
    p = ca.SX.sym("p", len(PARAMETER_NAMES))
    return p, {name: p[i] for i, name in enumerate(PARAMETER_NAMES)}


def elastic_state_names(bending_modes: int, torsion_modes: int) -> tuple[str, ...]:
    """Physics names of the elastic states: amplitudes then rates."""
    modes = [f"bending mode {i + 1}" for i in range(bending_modes)]
    modes += [f"torsion mode {j + 1}" for j in range(torsion_modes)]
    return tuple(modes) + tuple(f"{mode} rate" for mode in modes)


@dataclass(frozen=True)
class _WingSetup:
    """What both aerodynamic models share: structure, strips, symbols, root motion, section motion."""

    wing: Wing
    plunge_shape: str
    mats: StructuralMatrices
    y_strip: np.ndarray
    w_strip: np.ndarray
    shapes: ShapeFunctions
    p: ca.SX
    par: dict
    tau: ca.SX
    #: states: elastic amplitudes, elastic rates, then ``extra_states`` more
    x: ca.SX
    q: ca.SX
    q_rate: ca.SX
    root: RootMotion
    rates: ca.SX
    #: xi_dot and theta at every strip
    plunge_rate: ca.SX
    pitch: ca.SX
    coeffs: AeroCoefficients
    #: rates (per second) of the prescribed root-motion states (empty unless collocated)
    kinematic_rates: ca.SX


def _wing_setup(problem: Problem, extra_states: int) -> _WingSetup:
    """Structure, strips, symbols and the section motion of ``problem``'s wing."""
    wing, structure, aero, kin = problem.wing, problem.structure, problem.aero, problem.kinematics
    plunge_shape = "heave" if kin.type == "heave" else "flap"
    section = section_properties(wing, structure)
    mats = structural_matrices(
        section,
        wing.semi_span,
        structure.bending_modes,
        structure.torsion_modes,
        structure.damping_ratio,
        plunge_shape=plunge_shape,
        flexible=structure.model == "flexible",
    )
    n_e = mats.elastic_count
    y_strip, w_strip = gauss_points(aero.strips, wing.semi_span)
    shapes = shape_functions(y_strip, wing.semi_span, mats.bending_modes, mats.torsion_modes, plunge_shape)
    p, par = parameter_symbols()
    tau = ca.SX.sym("tau")
    n_kin = len(COLLOCATED_STATE_NAMES) if is_collocated(kin) else 0
    x = ca.SX.sym("x", 2 * n_e + extra_states + n_kin)
    q, q_rate = x[:n_e], x[n_e : 2 * n_e]
    if n_kin:
        root, kinematic_rates = collocated_root_motion(x[x.numel() - n_kin :], par["kinematics.frequency"])
    else:
        root, kinematic_rates = prescribed_root_motion(kin, par, tau, plunge_shape), ca.SX(0, 1)
    coords = ca.vertcat(root.position, q)
    rates = ca.vertcat(root.velocity, q_rate)
    coeffs = AeroCoefficients(
        air_density=par["aero.air_density"],
        airspeed=par["aero.airspeed"],
        stall_angle=par["aero.stall_angle"],
        lift_slope=par["aero.lift_slope"],
        cd0=par["aero.cd0"],
        cd_max=par["aero.cd_max"],
        cm_ac=par["aero.cm_ac"],
        quarter_chord_offset=(wing.pitch_axis - 0.25) * wing.chord,
        chord=wing.chord,
    )
    return _WingSetup(
        wing=wing,
        plunge_shape=plunge_shape,
        mats=mats,
        y_strip=y_strip,
        w_strip=w_strip,
        shapes=shapes,
        p=p,
        par=par,
        tau=tau,
        x=x,
        q=q,
        q_rate=q_rate,
        root=root,
        rates=rates,
        plunge_rate=ca.mtimes(shapes.plunge.T, rates),
        pitch=ca.mtimes(shapes.pitch.T, coords),
        coeffs=coeffs,
        kinematic_rates=kinematic_rates,
    )


def _internal_forces(setup: _WingSetup) -> tuple[ca.SX, ca.SX]:
    """``(mu, C q_dot + K q)``: the mass factor of the thickness and the elastic and damping
    forces on the elastic coordinates.

    ``K = E (kappa_b K_b + kappa_t K_t)`` (bending and torsion blocks of ``K_hat``, scaled by the
    thickness, :func:`~flapocp.model.section.thickness_scales`), ``C = sqrt(E kappa_b mu) C_hat``:
    classical damping of ``mu M`` and ``kappa K`` is ``sqrt(kappa mu)`` times that of ``M`` and
    ``K`` (the mode shapes do not change), exact for a fixed thickness and, for a free one, to
    the extent that GJ / EI stays fixed (Roark's ``t / c`` term).
    """
    mats, par, q, q_rate = setup.mats, setup.par, setup.q, setup.q_rate
    youngs = par["structure.youngs_modulus"]
    mu, kappa_b, kappa_t = thickness_scales(par["wing.thickness"], setup.wing)
    if not mats.elastic_count:
        return mu, ca.SX(0, 1)
    nb = mats.bending_modes
    stiffness = mats.stiffness_per_e
    elastic = youngs * (kappa_b * ca.mtimes(stiffness[:, :nb], q[:nb]) + kappa_t * ca.mtimes(stiffness[:, nb:], q[nb:]))
    damping = ca.sqrt(youngs * kappa_b * mu) * ca.mtimes(mats.damping_per_sqrt_e, q_rate)
    return mu, elastic + damping


def _generalised_forces(shapes: ShapeFunctions, normal: ca.SX, moment: ca.SX, w_strip: np.ndarray) -> ca.SX:
    """Virtual work of the strip loads: ``Q = sum_s w_s (-f_n,s dxi_s/dr + M_s dtheta_s/dr)``."""
    return ca.mtimes(shapes.plunge, -normal * w_strip) + ca.mtimes(shapes.pitch, moment * w_strip)


def build_model(problem: Problem) -> WingModel:
    """Build the CasADi dynamics of ``problem``'s wing (module docstring)."""
    if problem.aero.model in UNSTEADY_MODELS:
        return _build_unsteady_model(problem)
    setup = _wing_setup(problem, extra_states=0)
    wing, mats, shapes, w_strip, par = setup.wing, setup.mats, setup.shapes, setup.w_strip, setup.par
    x, p, tau, q, q_rate, root, coeffs = setup.x, setup.p, setup.tau, setup.q, setup.q_rate, setup.root, setup.coeffs
    plunge_shape, n_e = setup.plunge_shape, mats.elastic_count
    plunge_rate, pitch = setup.plunge_rate, setup.pitch
    loads = quasi_steady_loads(plunge_rate, pitch, coeffs)
    generalised = _generalised_forces(shapes, loads.normal, loads.moment, w_strip)

    mass = mats.mass
    mu, internal = _internal_forces(setup)
    if n_e:
        mass_ee_inv = np.linalg.inv(mass[2:, 2:])
        elastic_force = generalised[2:] - internal - mu * ca.mtimes(mass[2:, :2], root.acceleration)
        q_accel = ca.mtimes(mass_ee_inv, elastic_force) / mu
        xdot = ca.vertcat(q_rate, q_accel)
        root_loads = (
            mu * (ca.mtimes(mass[:2, :2], root.acceleration) + ca.mtimes(mass[:2, 2:], q_accel))
            - generalised[:2]
        )
    else:
        xdot = ca.SX(0, 1)
        root_loads = mu * ca.mtimes(mass[:2, :2], root.acceleration) - generalised[:2]
    states = with_collocated_states(problem.kinematics, setup.kinematic_rates, xdot, elastic_state_names(mats.bending_modes, mats.torsion_modes),
                              _state_scale(mats, problem))
    xdot = states.pop("xdot")
    ode, outputs = _functions(x, p, tau, xdot, root, root_loads, loads, w_strip, coeffs, wing, mats, q, plunge_shape, par,
                             loads.alpha)
    return WingModel(
        ode=ode,
        outputs=outputs,
        matrices=mats,
        plunge_shape=plunge_shape,
        semi_span=wing.semi_span,
        chord=wing.chord,
        **states,
    )


def _functions(
    x: ca.SX,
    p: ca.SX,
    tau: ca.SX,
    xdot: ca.SX,
    root: RootMotion,
    root_loads: ca.SX,
    loads: StripLoads,
    w_strip: np.ndarray,
    coeffs: AeroCoefficients,
    wing: Wing,
    mats: StructuralMatrices,
    q: ca.SX,
    plunge_shape: str,
    par: dict,
    alpha: ca.SX,
) -> tuple[ca.Function, ca.Function]:
    """The ``ode`` and ``outputs`` Functions from the loads of either aerodynamic model.

    Input power ``P = Q_act . r_root_dot``; the quadratures are the vertical force (the normal
    force tilted by the flap angle), thrust, drag, power and its smoothed positive part and
    modulus (``POWER_SMOOTHING``). ``alpha``: the strips' angle of attack that the stall law sees
    (the effective, lagged one of the unsteady strips).
    """
    power = ca.dot(root_loads, root.velocity)
    projection = ca.cos(root.position[0]) if plunge_shape == "flap" else 1.0
    lift = ca.sum1(loads.normal * w_strip) * projection
    thrust = ca.sum1(loads.thrust * w_strip)
    drag = ca.sum1(loads.drag_backward * w_strip)
    eps = (
        POWER_SMOOTHING * 0.5 * coeffs.air_density * coeffs.airspeed**3 * wing.chord * wing.semi_span
        + _POWER_SMOOTHING_FLOOR_W
    )
    power_abs = ca.sqrt(power**2 + eps**2)
    quad = ca.vertcat(lift, thrust, drag, power, 0.5 * (power + power_abs), power_abs)
    ode = ca.Function("ode", [x, p, tau], [xdot, quad], ["x", "p", "tau"], ["xdot", "quad"])
    n_e = mats.elastic_count
    tip = np.array([wing.semi_span])
    tip_shapes = shape_functions(tip, wing.semi_span, mats.bending_modes, mats.torsion_modes, plunge_shape)
    tip_deflection = ca.mtimes(tip_shapes.plunge[2:].T, q) if n_e else ca.SX(1, 1)
    tip_twist = ca.mtimes(tip_shapes.pitch[2:].T, q) if n_e else ca.SX(1, 1)
    # face bending stress of the root section, 6 M_phi / (c t^2) (flat plate, README "Section model")
    root_stress = 6.0 * root_loads[0] / (wing.chord * par["wing.thickness"] ** 2)
    outputs = ca.Function(
        "outputs",
        [x, p, tau],
        [root.position, root_loads, power, lift, thrust, drag, tip_deflection, tip_twist, root.velocity, root_stress,
         root.acceleration, alpha],
        ["x", "p", "tau"],
        ["root_angles", "root_loads", "power", "lift", "thrust", "drag", "tip_deflection", "tip_twist", "root_rates",
         "root_stress", "root_accelerations", "angle_of_attack"],
    )
    return ode, outputs


def _state_scale(mats: StructuralMatrices, problem: Problem) -> np.ndarray:
    """Nominal state magnitudes: a percent of span (bending), 0.05 rad (torsion), times omega."""
    omega = 2 * np.pi * problem.value("kinematics.frequency")
    amplitude = np.concatenate(
        [np.full(mats.bending_modes, 0.01 * problem.wing.semi_span), np.full(mats.torsion_modes, 0.05)]
    )
    return np.concatenate([amplitude, omega * amplitude])


def _build_unsteady_model(problem: Problem) -> WingModel:
    """``aero.model: theodorsen`` or ``finite_span``: the same structure with the unsteady strip
    loads of :mod:`flapocp.model.unsteady` (for ``finite_span`` with the lifting-line induced
    angle of :mod:`flapocp.model.lifting_line`).

    States ``x = (q, q_dot, lag, induced)``: ``aero.lag_states`` lag states per strip (or per
    Gauss node with ``0 < aero.lag_nodes < aero.strips``, :func:`_lag_nodes`), then the lifting
    line's induced-angle modes. The added-mass part of the loads joins the structural mass
    (:func:`_elastic_acceleration`); the root loads and the power use the complete loads, as in
    the quasi-steady model; only the power model's own power integrand is formed
    (:func:`_own_power_only`).
    """
    aero = problem.aero
    approx = rational_approximation(aero.lag_states)
    lag_nodes = aero.lag_nodes if 0 < aero.lag_nodes < aero.strips else aero.strips
    n_lag = approx.states * lag_nodes
    finite_span = aero.model == "finite_span"
    lifting = lifting_line(*gauss_points(aero.strips, problem.wing.semi_span), problem.wing.chord) if finite_span else None
    n_induced = lifting.modes if finite_span else 0
    setup = _wing_setup(problem, extra_states=n_lag + n_induced)
    wing, mats, shapes, w_strip, par = setup.wing, setup.mats, setup.shapes, setup.w_strip, setup.par
    x, p, tau, q, root, coeffs = setup.x, setup.p, setup.tau, setup.q, setup.root, setup.coeffs
    n_e, y_strip = mats.elastic_count, setup.y_strip
    lag = x[2 * n_e : 2 * n_e + n_lag]
    induced = x[2 * n_e + n_lag : 2 * n_e + n_lag + n_induced] if finite_span else None
    pitch_rate = ca.mtimes(shapes.pitch.T, setup.rates)
    rho = coeffs.air_density
    a = pitch_axis_position(wing.pitch_axis)
    nodes, y_nodes = _lag_nodes(setup, lag_nodes, a, lifting, induced) if lag_nodes != aero.strips else (None, None)
    partial = unsteady_loads(setup.plunge_rate, setup.pitch, pitch_rate, lag, coeffs, approx, a, lifting, induced, nodes)
    generalised_partial = _generalised_forces(shapes, partial.normal, partial.moment, w_strip)
    added = added_mass_matrix(shapes.plunge, shapes.pitch, w_strip, wing.chord, a)
    mu, accel, q_accel = _elastic_acceleration(setup, generalised_partial, added)
    xdot = ca.vertcat(*([setup.q_rate, q_accel] if n_e else []), partial.lag_rate, partial.induced_rate)
    loads = with_added_mass(partial, ca.mtimes(shapes.plunge.T, accel), ca.mtimes(shapes.pitch.T, accel), setup.pitch,
                            rho, wing.chord, a)
    generalised = generalised_partial - rho * ca.mtimes(added, accel)
    root_loads = mu * ca.mtimes(mats.mass[:2, :], accel) - generalised[:2]
    lag_scale = lag_state_scale(problem, y_strip if nodes is None else y_nodes, approx.states)
    scale = [_state_scale(mats, problem), lag_scale]
    names = elastic_state_names(mats.bending_modes, mats.torsion_modes)
    names += lag_state_names(lag_nodes, approx.states, nodes is not None)
    if finite_span:
        # the modes of a wing whose strips all carry their largest angle at the 2-D slope
        scale.append(lifting.state_scale(lag_state_scale(problem, y_strip, 1), 2 * np.pi))
        names += lifting.state_names()
    states = with_collocated_states(problem.kinematics, setup.kinematic_rates, xdot, names, np.concatenate(scale))
    xdot = states.pop("xdot")
    ode, outputs = _functions(x, p, tau, xdot, root, root_loads, loads, w_strip, coeffs, wing, mats, q, setup.plunge_shape,
                              par, partial.alpha_effective)
    ode = _own_power_only(ode, x, p, tau, problem.power_model)
    return WingModel(
        ode=ode,
        outputs=outputs,
        matrices=mats,
        plunge_shape=setup.plunge_shape,
        semi_span=wing.semi_span,
        chord=wing.chord,
        **states,
    )


def _lag_nodes(setup: _WingSetup, count: int, a: float, lifting: LiftingLine | None,
               induced: ca.SX | None) -> tuple[LagNodes, np.ndarray]:
    """The lag filter's input and speed at ``count`` Gauss nodes of the span, interpolated to the
    strips (``aero.lag_nodes``), and the nodes' spanwise positions."""
    wing, mats, coeffs = setup.wing, setup.mats, setup.coeffs
    y_nodes = gauss_points(count, wing.semi_span)[0]
    at_nodes = shape_functions(y_nodes, wing.semi_span, mats.bending_modes, mats.torsion_modes, setup.plunge_shape)
    node_pitch = ca.mtimes(at_nodes.pitch.T, ca.vertcat(setup.root.position, setup.q))
    node_pitch_rate = ca.mtimes(at_nodes.pitch.T, setup.rates)
    node_wash, _ = three_quarter_chord_inflow(ca.mtimes(at_nodes.plunge.T, setup.rates), node_pitch, node_pitch_rate,
                                              coeffs.airspeed, wing.chord, a)
    node_input = node_wash / coeffs.airspeed
    if lifting is not None:
        node_input = node_input - ca.mtimes(ca.DM(lifting.induced_angle_at(y_nodes)), induced)
    speed = filter_speed(node_pitch, node_pitch_rate, coeffs.airspeed, coeffs.quarter_chord_offset)
    speed = speed_sign(speed, coeffs.airspeed) * speed
    return LagNodes(filter_input=node_input, interpolation=lagrange_matrix(y_nodes, setup.y_strip), speed=speed), y_nodes


def _elastic_acceleration(setup: _WingSetup, generalised_partial: ca.SX, added: np.ndarray) -> tuple[ca.SX, ca.SX, ca.SX]:
    """``(mu, accel, q_ddot)``: the generalised accelerations with the added mass ``rho A`` in the
    structural mass, ``(M_ee + rho A_ee) q_ddot = Q_e' - C q_dot - K q - (M_eR + rho A_eR) r_R_ddot``.
    ``(mu M_ee + rho A_ee)^-1 = G diag(1 / (mu + rho lambda)) G^T`` from the eigenvalues of
    ``L^-1 A_ee L^-T`` (``M_ee = L L^T``, ``G = L^-T V``): exact for a symbolic density."""
    mass, rho, root = setup.mats.mass, setup.coeffs.air_density, setup.root
    mu, internal = _internal_forces(setup)
    if not setup.mats.elastic_count:
        return mu, root.acceleration, ca.SX(0, 1)
    chol_inv = np.linalg.inv(np.linalg.cholesky(mass[2:, 2:]))
    lam, vectors = np.linalg.eigh(chol_inv @ added[2:, 2:] @ chol_inv.T)
    g_matrix = chol_inv.T @ vectors
    force = generalised_partial[2:] - internal - ca.mtimes(mu * mass[2:, :2] + rho * added[2:, :2], root.acceleration)
    q_accel = ca.mtimes(g_matrix, ca.mtimes(g_matrix.T, force) / (mu + rho * ca.DM(lam)))
    return mu, ca.vertcat(root.acceleration, q_accel), q_accel


def _own_power_only(ode: ca.Function, x: ca.SX, p: ca.SX, tau: ca.SX, power_model: str) -> ca.Function:
    """``ode`` with the other power models' integrands zero: only this one is read (metrics,
    verification), and the smoothed max(P, 0) and |P| couple every state of the wing in the
    Lagrangian Hessian (P sums all strips), which made MUMPS' fronts dense."""
    xdot_sx, quad_sx = ode(x, p, tau)
    unused = {"power_positive", "power_absolute"} - {f"power_{power_model}"}
    quad_sx = ca.vertcat(*(ca.SX(0) if name in unused else quad_sx[i] for i, name in enumerate(QUADRATURE_NAMES)))
    return ca.Function("ode", [x, p, tau], [xdot_sx, quad_sx], ["x", "p", "tau"], ["xdot", "quad"])
