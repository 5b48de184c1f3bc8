"""The assembler: one wing model from its components' blocks, as the ``ode`` and ``outputs`` Functions.

:func:`assemble` takes the four components (structure, kinematics, aerodynamics, body), stacks
their parameters into the :class:`~flapocp.model.components.base.ParameterRegistry` of ``p`` and
their state blocks into the :class:`~flapocp.model.components.layout.StateLayout` of ``x``
(structure, aero, body, kinematics), and forms the equations of motion
(:mod:`flapocp.model.dynamics` for the equations and the Functions' signatures):

- the kinematics gives the root motion (from ``tau`` or from its states), the structure the
  strips' motion through its mode shapes, the body the inflow (its free stream, and for a free
  body its own velocity along the wing normal, added to the strips' plunge rate);
- the aerodynamics the strip loads and its states' rates; their virtual work the generalised
  forces; with the aerodynamics' added mass (if any) in the mass matrix, the elastic accelerations
  and the root actuator loads;
- power, the cycle-average integrands and the outputs.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import NamedTuple, Union

import casadi as ca
import numpy as np

from flapocp.model.aero import AeroCoefficients
from flapocp.model.components.aero import AeroLoads, AeroModel, Inflow
from flapocp.model.components.base import ParameterRegistry, StripMotion
from flapocp.model.components.body import FixedBody, RootLoads, StripForces
from flapocp.model.components.kinematics import HarmonicKinematics
from flapocp.model.components.layout import StateLayout
from flapocp.model.components.longitudinal import ElasticRows, LongitudinalBody
from flapocp.model.components.structure import WingStructure
from flapocp.model.kinematics import RootMotion
from flapocp.model.structure import ShapeFunctions, StructuralMatrices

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

#: The body components: fixed (straight flight at ``aero.airspeed``) or free (longitudinal).
Body = Union[FixedBody, LongitudinalBody]


@dataclass(frozen=True)
class Components:
    """The four components of one wing model."""

    structure: WingStructure
    kinematics: HarmonicKinematics
    aero: AeroModel
    body: Body


@dataclass(frozen=True)
class WingModel:
    """CasADi Functions and numeric data of one wing configuration."""

    ode: ca.Function
    outputs: ca.Function
    layout: StateLayout
    parameters: ParameterRegistry
    components: Components

    @property
    def quadrature_names(self) -> tuple[str, ...]:
        """Names of the ``quad`` output of ``ode``: :data:`QUADRATURE_NAMES`, then the body's own
        (a free body's horizontal speed, climb rate, attitude and drag powers)."""
        return quadrature_names(self.components.body)

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states, in the order of ``x``."""
        return self.layout.names

    @property
    def state_scale(self) -> np.ndarray:
        """Nominal magnitude of each state (m, rad, m/s, rad/s) for scaling."""
        return self.layout.scale

    @property
    def state_count(self) -> int:
        """Number of differential states."""
        return self.layout.size

    @property
    def prescribed_states(self) -> int:
        """Trailing states that prescribe the root motion (collocated free kinematics): only the
        wing's own states, the first ``wing_state_count``, have Floquet multipliers."""
        return len(self.layout.prescribed)

    @property
    def control_states(self) -> tuple[int, ...]:
        """Indices of the states held constant on each interval whose continuity is free (controls)."""
        return self.layout.controls

    @property
    def wing_state_count(self) -> int:
        """States of the wing itself (elastic, aerodynamic), without the prescribed root motion."""
        return self.layout.wing_count

    @property
    def matrices(self) -> StructuralMatrices:
        """The structure's matrices."""
        return self.components.structure.matrices

    @property
    def plunge_shape(self) -> str:
        """``"flap"`` or ``"heave"``."""
        return self.components.kinematics.plunge_shape

    @property
    def kinematics(self) -> HarmonicKinematics:
        """The kinematics component (its NLP hooks)."""
        return self.components.kinematics

    @property
    def semi_span(self) -> float:
        """Semi-span (m)."""
        return self.components.structure.wing.semi_span

    @property
    def chord(self) -> float:
        """Chord (m)."""
        return self.components.structure.wing.chord

    def parameter_values(self, value) -> np.ndarray:
        """``p`` with every entry at ``value(name)``, or at a Problem's value (a variable's guess)."""
        return self.parameters.values(value if callable(value) else value.value)


def quadrature_names(body: Body) -> tuple[str, ...]:
    """Names of the ``quad`` output of ``ode``: :data:`QUADRATURE_NAMES`, then the body's own."""
    return QUADRATURE_NAMES + tuple(body.quadrature_kinds)


class _Symbols(NamedTuple):
    """The Functions' inputs and the blocks of ``x``."""

    x: ca.SX
    p: ca.SX
    par: dict
    tau: ca.SX
    q: ca.SX
    q_rate: ca.SX
    aero: ca.SX
    body: ca.SX
    kinematics: ca.SX


def assemble(components: Components, power_model: str) -> WingModel:
    """The model of ``components`` (``power_model``: which power integrand the objective reads)."""
    structure, kin, aero, body = components.structure, components.kinematics, components.aero, components.body
    registry = ParameterRegistry.stacked([(c.name, c.parameters) for c in (kin, structure, body, aero)])
    y, weights = aero.strip_points()
    shapes = structure.shapes_at(y)

    def nominal_angle(at: np.ndarray) -> np.ndarray:
        # the guess's largest quasi-steady angle of attack: |theta_0| + theta_A + atan(xi_dot_A / V)
        return kin.nominal_pitch_reach() + np.arctan(kin.nominal_plunge_rate(at) / body.airspeed)

    layout = StateLayout((structure.states(kin.value("frequency")), aero.states(y, nominal_angle), body.states(),
                          kin.states()))
    sym = _symbols(layout, registry, structure.elastic_count)
    root, kinematic_rates = kin.root_motion(sym.kinematics, sym.par, sym.tau)
    inflow = body.inflow(sym.par, sym.body, y, root)
    motion = _relative_motion(_strip_motion(structure, shapes, root, sym, y, weights), inflow)
    coeffs = aero.coefficients(sym.par, inflow)
    loads = aero.loads(motion, sym.aero, coeffs)
    added = aero.added_mass(shapes, weights)
    body_accel = None
    if added is not None and isinstance(body, LongitudinalBody):
        # the body's accelerations (u', w', q') enter the strips' added mass: a symbol until solved
        body_accel = ca.SX.sym("body_accel", 3)
        plunge_extra, pitch_extra = body.added_mass_acceleration(sym.par, sym.body, body_accel, y, root, motion.pitch)
        loads = aero.with_acceleration(loads, plunge_extra, pitch_extra, motion.pitch, coeffs)
    generalised = _generalised_forces(shapes, loads.normal, loads.moment, weights)
    if added is None:
        elastic_rates, root_loads = _rigid_air_dynamics(structure, sym, root, generalised)
    else:
        elastic_rates, root_loads, loads = _added_mass_dynamics(structure, aero, sym, root, shapes, motion, loads,
                                                                generalised, added, coeffs)
    wing_loads = _wing_loads(root_loads, loads, y, weights, root, components.kinematics.lift_projection(root))
    body_rates, wing_loads, elastic_rates = _body_dynamics(body, structure, sym, root, wing_loads, elastic_rates)
    xdot = ca.vertcat(elastic_rates, loads.state_rates, body_rates, kinematic_rates)
    if body_accel is not None:
        xdot, wing_loads = _solve_added_mass_coupling(body_accel, body_rates, xdot, wing_loads)
    ode, outputs = _functions(sym, xdot, root, wing_loads, loads, coeffs, components)
    if aero.own_power_only:
        ode = _own_power_only(ode, sym.x, sym.p, sym.tau, power_model, quadrature_names(body))
    return WingModel(ode=ode, outputs=outputs, layout=layout, parameters=registry, components=components)


def _symbols(layout: StateLayout, registry: ParameterRegistry, n_e: int) -> _Symbols:
    """``x``, ``p``, ``tau`` and the blocks of ``x`` by component."""
    p, par = registry.symbols()
    tau = ca.SX.sym("tau")
    x = ca.SX.sym("x", layout.size)
    return _Symbols(x=x, p=p, par=par, tau=tau, q=x[:n_e], q_rate=x[n_e : 2 * n_e], aero=x[layout.span("aero")],
                    body=x[layout.span("body")], kinematics=x[layout.span("kinematics")])


def _body_dynamics(body: Body, structure: WingStructure, sym: _Symbols, root: RootMotion, wing_loads: RootLoads,
                   elastic_rates: ca.SX) -> tuple[ca.SX, RootLoads, ca.SX]:
    """The body's rates under the wing's loads and, for a free body carrying wings of mass, the
    root actuator loads with what the body's motion and gravity ask of them (the wing's
    generalised frame forces, ``model.wing_inertia``); a flexible wing's elastic accelerations
    then couple with the body's (:func:`_flexible_body_dynamics`). Returns the body's rates, the
    wing's loads and the elastic rates."""
    motion = None
    if isinstance(body, LongitudinalBody):
        if structure.elastic_count and body.wing_mass is not None:
            return _flexible_body_dynamics(body, structure, sym, root, wing_loads, elastic_rates)
        mu = structure.internal_forces(sym.par, sym.q, sym.q_rate)[0]
        motion = body.wing_motion(sym.par, mu, root.position, root.velocity, root.acceleration)
    if motion is None:
        return body.equations(sym.par, sym.body, wing_loads), wing_loads, elastic_rates
    rates, frame = body.dynamics(sym.par, sym.body, wing_loads, motion)
    return rates, replace(wing_loads, actuator=wing_loads.actuator + frame[:2]), elastic_rates


def _flexible_body_dynamics(body: LongitudinalBody, structure: WingStructure, sym: _Symbols, root: RootMotion,
                            wing_loads: RootLoads, elastic_rates: ca.SX) -> tuple[ca.SX, RootLoads, ca.SX]:
    """A flexible wing of mass on a free body: the elastic accelerations (``elastic_rates``' second
    half, the fixed-body ones) gain the frame forces and couple with the body's accelerations in
    one linear solve (``LongitudinalBody.flexible_dynamics``); the root actuators take the frame
    forces and the coupled accelerations' inertia, ``Q_act + mu M_Re (q_e'' - q_e''_free) + Q_frame,R``."""
    n_e = structure.elastic_count
    mass = structure.matrices.mass
    mu = structure.internal_forces(sym.par, sym.q, sym.q_rate)[0]
    unknown = ca.SX.sym("elastic_accel", n_e)
    motion = body.wing_motion(sym.par, mu, ca.vertcat(root.position, sym.q), ca.vertcat(root.velocity, sym.q_rate),
                              ca.vertcat(root.acceleration, unknown))
    free = elastic_rates[n_e:]
    rows = ElasticRows(unknown=unknown, free=free, inverse=np.linalg.inv(mass[2:, 2:]), mu=mu)
    rates, accel, frame = body.flexible_dynamics(sym.par, sym.body, wing_loads, motion, rows)
    actuator = wing_loads.actuator + mu * ca.mtimes(mass[:2, 2:], accel - free) + frame[:2]
    return rates, replace(wing_loads, actuator=actuator), ca.vertcat(sym.q_rate, accel)


def _solve_added_mass_coupling(accel: ca.SX, body_rates: ca.SX, xdot: ca.SX,
                               wing_loads: RootLoads) -> tuple[ca.SX, RootLoads]:
    """The body's accelerations ``z = (u', w', q')`` where the strips' added mass reads them: the
    body's rates are linear in the symbol ``accel`` (the added mass' loads are linear in the
    accelerations, and everything downstream in the loads), ``R(z) = R(0) + J z``, so the coupled
    accelerations are ``z = (I - J)^-1 R(0)`` (the air's apparent mass joins the body's: one 3 x 3
    solve, explicit in the states), substituted into the rates and the wing's loads."""
    rates = body_rates[:3]
    jac = ca.jacobian(rates, accel)
    free = ca.substitute(rates, accel, ca.SX.zeros(3))
    solved = ca.solve(ca.SX.eye(3) - jac, free)
    xdot, actuator, lift, thrust, drag = ca.substitute(
        [xdot, wing_loads.actuator, wing_loads.lift, wing_loads.thrust, wing_loads.drag], [accel], [solved])
    return xdot, replace(wing_loads, actuator=actuator, lift=lift, thrust=thrust, drag=drag)


def _strip_motion(structure: WingStructure, shapes: ShapeFunctions, root: RootMotion, sym: _Symbols, y: np.ndarray,
                  weights: np.ndarray) -> StripMotion:
    """The strips' motion from the root motion and the elastic coordinates (and at any other stations)."""
    coords = ca.vertcat(root.position, sym.q)
    rates = ca.vertcat(root.velocity, sym.q_rate)

    def at(points: np.ndarray) -> tuple[ca.SX, ca.SX, ca.SX]:
        there = structure.shapes_at(points)
        return (ca.mtimes(there.plunge.T, rates), ca.mtimes(there.pitch.T, coords),
                ca.mtimes(there.pitch.T, rates))

    return StripMotion(y=y, weights=weights, plunge_rate=ca.mtimes(shapes.plunge.T, rates),
                       pitch=ca.mtimes(shapes.pitch.T, coords), pitch_rate_of=lambda: ca.mtimes(shapes.pitch.T, rates),
                       at=at)


def _relative_motion(motion: StripMotion, inflow: Inflow) -> StripMotion:
    """The strips' motion relative to the air: their plunge rate plus the body's along the wing
    normal and their pitch rate plus the body's about the wing's span axis (a free body's
    ``inflow.plunge_rate``, ``inflow.pitch_rate``, alike at every station; the fixed body adds
    nothing, the same graph), at the strips and at any other stations (``motion.at``), and the free
    stream at other stations (``inflow.speed_at``). The pitch rate is formed on demand as before:
    the quasi-steady strips never read it."""
    if inflow.plunge_rate is None:
        return motion
    body_plunge, body_pitch = inflow.plunge_rate, inflow.pitch_rate

    def at(points: np.ndarray) -> tuple[ca.SX, ca.SX, ca.SX]:
        plunge_rate, pitch, pitch_rate = motion.at(points)
        return plunge_rate + body_plunge, pitch, pitch_rate if body_pitch is None else pitch_rate + body_pitch

    pitch_rate_of = motion.pitch_rate_of if body_pitch is None else (lambda: motion.pitch_rate_of() + body_pitch)
    return replace(motion, plunge_rate=motion.plunge_rate + body_plunge, pitch_rate_of=pitch_rate_of, at=at,
                   speed_at=inflow.speed_at)


def _generalised_forces(shapes: ShapeFunctions, normal: ca.SX, moment: ca.SX, w_strip: np.ndarray) -> ca.SX:
    """Virtual work of the strip loads: ``Q = sum_s w_s (-f_n,s dxi_s/dr + M_s dtheta_s/dr)``."""
    return ca.mtimes(shapes.plunge, -normal * w_strip) + ca.mtimes(shapes.pitch, moment * w_strip)


def _rigid_air_dynamics(structure: WingStructure, sym: _Symbols, root: RootMotion,
                        generalised: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Elastic rates and root loads without added mass: ``M_ee q_ddot = Q_e - C q_dot - K q - M_eR r_R_ddot``,
    ``Q_act = M_RR r_R_ddot + M_Re q_ddot - Q_R`` (times the thickness' mass factor ``mu``)."""
    mass = structure.matrices.mass
    mu, internal = structure.internal_forces(sym.par, sym.q, sym.q_rate)
    if not structure.elastic_count:
        return ca.SX(0, 1), mu * ca.mtimes(mass[:2, :2], root.acceleration) - generalised[:2]
    mass_ee_inv = np.linalg.inv(mass[2:, 2:])
    elastic_force = generalised[2:] - internal - mu * ca.mtimes(mass[2:, :2], root.acceleration)
    q_accel = ca.mtimes(mass_ee_inv, elastic_force) / mu
    root_loads = mu * (ca.mtimes(mass[:2, :2], root.acceleration) + ca.mtimes(mass[:2, 2:], q_accel)) - generalised[:2]
    return ca.vertcat(sym.q_rate, q_accel), root_loads


def _added_mass_dynamics(structure: WingStructure, aero: AeroModel, sym: _Symbols, root: RootMotion,
                         shapes: ShapeFunctions, motion: StripMotion, loads: AeroLoads, generalised_partial: ca.SX,
                         added: np.ndarray, coeffs: AeroCoefficients) -> tuple[ca.SX, ca.SX, AeroLoads]:
    """Elastic rates, root loads and the complete strip loads with the added mass ``rho A`` in the
    structural mass, ``(M_ee + rho A_ee) q_ddot = Q_e' - C q_dot - K q - (M_eR + rho A_eR) r_R_ddot``.
    ``(mu M_ee + rho A_ee)^-1 = G diag(1 / (mu + rho lambda)) G^T`` from the eigenvalues of
    ``L^-1 A_ee L^-T`` (``M_ee = L L^T``, ``G = L^-T V``): exact for a symbolic density."""
    mass, rho = structure.matrices.mass, coeffs.air_density
    mu, internal = structure.internal_forces(sym.par, sym.q, sym.q_rate)
    if structure.elastic_count:
        chol_inv = np.linalg.inv(np.linalg.cholesky(mass[2:, 2:]))
        lam, vectors = np.linalg.eigh(chol_inv @ added[2:, 2:] @ chol_inv.T)
        g_matrix = chol_inv.T @ vectors
        force = generalised_partial[2:] - internal - ca.mtimes(mu * mass[2:, :2] + rho * added[2:, :2], root.acceleration)
        q_accel = ca.mtimes(g_matrix, ca.mtimes(g_matrix.T, force) / (mu + rho * ca.DM(lam)))
        accel, elastic_rates = ca.vertcat(root.acceleration, q_accel), ca.vertcat(sym.q_rate, q_accel)
    else:
        accel, elastic_rates = root.acceleration, ca.SX(0, 1)
    loads = aero.with_acceleration(loads, ca.mtimes(shapes.plunge.T, accel), ca.mtimes(shapes.pitch.T, accel),
                                   motion.pitch, coeffs)
    generalised = generalised_partial - rho * ca.mtimes(added, accel)
    return elastic_rates, mu * ca.mtimes(mass[:2, :], accel) - generalised[:2], loads


def _wing_loads(root_loads: ca.SX, loads: AeroLoads, y: np.ndarray, w_strip: np.ndarray, root: RootMotion,
                projection) -> RootLoads:
    """What the wing hands the body: the root actuator loads, the strips' summed vertical force
    (the normal force tilted by the flap angle: ``projection``), thrust and drag, and the strips'
    loads one by one (a free body sums them about its centre of mass; unused, they add nothing to
    the Functions' graphs)."""
    strips = StripForces(y=y, weights=w_strip, normal=loads.normal, forward=loads.thrust - loads.drag_backward,
                         moment=loads.moment, flap=root.position[0])
    return RootLoads(actuator=root_loads, lift=ca.sum1(loads.normal * w_strip) * projection,
                     thrust=ca.sum1(loads.thrust * w_strip), drag=ca.sum1(loads.drag_backward * w_strip),
                     strips=strips)


def _functions(sym: _Symbols, xdot: ca.SX, root: RootMotion, wing_loads: RootLoads, loads: AeroLoads,
               coeffs: AeroCoefficients, components: Components) -> tuple[ca.Function, ca.Function]:
    """The ``ode`` and ``outputs`` Functions.

    Input power ``P = Q_act . r_root_dot``; the quadratures are the vertical force, thrust, drag,
    power and its smoothed positive part and modulus (``POWER_SMOOTHING``), then the body's own
    (``WingModel.quadrature_names``; none for the fixed body).
    """
    structure, wing = components.structure, components.structure.wing
    root_loads, lift, thrust, drag = wing_loads.actuator, wing_loads.lift, wing_loads.thrust, wing_loads.drag
    power = ca.dot(root_loads, root.velocity)
    eps = (
        POWER_SMOOTHING * 0.5 * coeffs.air_density * components.body.reference_speed(sym.par)**3 * wing.chord
        * wing.semi_span
        + _POWER_SMOOTHING_FLOOR_W
    )
    power_abs = ca.sqrt(power**2 + eps**2)
    body_quads = components.body.quadratures(sym.par, sym.body)
    # in the order of the names (quadrature_names), not of the dict the body happened to build
    quad = ca.vertcat(lift, thrust, drag, power, 0.5 * (power + power_abs), power_abs,
                      *(body_quads[name] for name in components.body.quadrature_kinds))
    inputs, names = [sym.x, sym.p, sym.tau], ["x", "p", "tau"]
    ode = ca.Function("ode", inputs, [xdot, quad], names, ["xdot", "quad"])
    tip_deflection, tip_twist = structure.tip_motion(sym.q)
    outputs = ca.Function(
        "outputs",
        inputs,
        [root.position, root_loads, power, lift, thrust, drag, tip_deflection, tip_twist, root.velocity,
         structure.root_stress(sym.par, root_loads[0]), root.acceleration, loads.alpha],
        names,
        ["root_angles", "root_loads", "power", "lift", "thrust", "drag", "tip_deflection", "tip_twist", "root_rates",
         "root_stress", "root_accelerations", "angle_of_attack"],
    )
    return ode, outputs


def _own_power_only(ode: ca.Function, x: ca.SX, p: ca.SX, tau: ca.SX, power_model: str,
                    names: tuple[str, ...]) -> ca.Function:
    """``ode`` with the other power models' integrands zero: only this one is read (metrics,
    verification), and the smoothed max(P, 0) and |P| couple every state of the wing in the
    Lagrangian Hessian (P sums all strips), which made MUMPS' fronts dense."""
    xdot_sx, quad_sx = ode(x, p, tau)
    unused = {"power_positive", "power_absolute"} - {f"power_{power_model}"}
    quad_sx = ca.vertcat(*(ca.SX(0) if name in unused else quad_sx[i] for i, name in enumerate(names)))
    return ca.Function("ode", [x, p, tau], [xdot_sx, quad_sx], ["x", "p", "tau"], ["xdot", "quad"])
