"""An orbit anywhere in the cycle: the collocation polynomials, and the columns of trajectories.csv.

The NLP represents the state on interval ``k`` (``tau`` in ``[k/N, (k+1)/N)``) by the Lagrange
polynomial through its start ``X_k`` and its ``d`` collocation values ``Xc_k1..Xc_kd`` at the
scheme's nodes ``(0, tau_1..tau_d)`` (``collocation.collocation_scheme``, the NLP's own): the same basis whose
derivative the collocation equations use. :func:`interpolated_states` evaluates it at any
``tau``, so at a node it returns the node's value itself (every other basis polynomial has a
zero factor there, its own is a product of ones). The model outputs (loads, power, tip
deflection, root stress, angles of attack) are functions of the state, the parameters and
``tau``; :func:`output_columns` turns states into the columns of ``trajectories.csv`` — the
collocation grid's (``verify.trajectories``) and a sampled grid's alike. A free-flying body's
path (altitude ``h`` and distance run, :func:`path_columns`) is integrated over those rows.

:class:`OrbitSampler` is what a :class:`~flapocp.results.Solution` carries to answer
``Solution.sample(n)`` without CasADi in ``results``: plain numbers (the problem, the full
parameter vector, the collocation values), the model Function built again from the problem
when needed (it is not pickled: a Solution that crossed a process boundary rebuilds it on its
first sample). :meth:`OrbitSampler.simulate` integrates the same model with CVODES from the
orbit's initial state (``resimulation_dae``, as ``verify.resimulate`` does), the independent
check of the polynomials between the nodes.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from flapocp.model.components import ParameterRegistry
from flapocp.model.dynamics import WingModel, build_model
from flapocp.spec import Problem
from flapocp.stdio import stdout_to_stderr
from flapocp.model.unsteady import lagrange_matrix

#: Relative/absolute tolerance of :meth:`OrbitSampler.simulate` (the re-simulation's).
SIMULATION_TOLERANCE = 1e-11
#: A ``tau * N`` this close below an integer is that interval's start (the stored grid rounds
#: tau to 12 digits; the start ``X_k`` is what trajectories.csv holds there).
NODE_SNAP = 1e-9
#: A free body's path columns (m), written right after its states, and the cycle-average
#: integrands (``WingModel.quadrature_names``) whose time integral each one is.
PATH_COLUMNS: dict[str, str] = {"h": "climb_rate", "distance": "horizontal_speed"}
#: Rows of the local interpolant :func:`cumulative_integral` integrates between two rows (a cubic).
PATH_STENCIL = 4


#: ``L_r(s)`` for every node ``r`` and point ``s``, shape ``(len(s), len(nodes))`` (exact at the
#: nodes): the strips' Lagrange interpolation serves the collocation polynomials too
lagrange_basis = lagrange_matrix


def interval_positions(tau: np.ndarray, intervals: int) -> tuple[np.ndarray, np.ndarray]:
    """The interval ``k`` and local ``s`` in ``[0, 1]`` of each ``tau`` in ``[0, 1]``; ``tau = 1``
    is ``tau = 0`` of the next period (interval 0, ``s = 0``: the orbit is periodic)."""
    u = np.asarray(tau, dtype=float) * intervals
    k = np.floor(u)
    k = np.where(u - k > 1.0 - NODE_SNAP, k + 1, k)
    s = np.clip(u - k, 0.0, 1.0)
    k = k.astype(int)
    wrapped = k >= intervals
    return np.where(wrapped, 0, k), np.where(wrapped, 0.0, s)


def interpolated_states(x_start: np.ndarray, x_colloc: np.ndarray, nodes: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """The collocation polynomials' states at ``tau`` (in ``[0, 1]``), shape ``(len(tau), nx)``.

    ``x_start`` (N, nx) and ``x_colloc`` (N, d, nx) are the unscaled values at the nodes
    (``Transcription.states``); ``nodes`` the interval's start and collocation points
    (``CollocationScheme.nodes``)."""
    n, nx = x_start.shape
    k, s = interval_positions(tau, n)
    values = np.concatenate([x_start[:, None, :], x_colloc], axis=1)  # (N, d + 1, nx)
    basis = lagrange_basis(nodes, s)  # (points, d + 1)
    return np.einsum("pr,prx->px", basis, values[k]) if nx else np.zeros((k.size, 0))


def output_columns(model: WingModel, outputs: ca.Function, stall_angle: float, p_full: np.ndarray,
                   tau: np.ndarray, x_all: np.ndarray) -> dict[str, list[float]]:
    """The columns of trajectories.csv at ``tau`` from the states ``x_all`` (points, nx): the
    wing's states, the root motion, root loads, power, forces, tip motion, root stress, the angle
    of attack of the root, middle and tip strips and the stall margin. ``outputs`` is
    ``model.outputs`` mapped over ``len(tau)`` points."""
    nx = x_all.shape[1]
    count = tau.size
    out = outputs(x_all.T if nx else ca.DM(0, count), ca.repmat(ca.DM(p_full), 1, count), tau.reshape(1, -1))
    columns: dict[str, list[float]] = {"tau": tau.tolist()}
    for i, name in enumerate(model.layout.column_names[: model.wing_state_count]):  # the root motion: its own columns
        columns[name] = x_all[:, i].tolist()
    columns.update(path_columns(model, p_full, tau, x_all))
    plunge, plunge_load = model.kinematics.plunge_columns
    names = dict(zip(model.outputs.name_out(), out))
    angles, loads = np.array(names["root_angles"]), np.array(names["root_loads"])
    columns[plunge] = angles[0].tolist()
    columns["pitch_angle_root"] = angles[1].tolist()
    columns[plunge_load] = loads[0].tolist()
    columns["feathering_moment"] = loads[1].tolist()
    for key in ("power", "lift", "thrust", "drag", "tip_deflection", "tip_twist", "root_stress"):
        columns[key] = np.array(names[key]).ravel().tolist()
    alpha = np.array(names["angle_of_attack"]).reshape(-1, count)  # strips x points
    for station, strip in zip(("root", "mid", "tip"), (0, alpha.shape[0] // 2, alpha.shape[0] - 1)):
        columns[f"alpha_{station}"] = alpha[strip].tolist()
    # how far the worst strip is from the stall angle (negative: some strip is past it)
    columns["stall_margin"] = (stall_angle - np.max(np.abs(alpha), axis=0)).tolist()
    return columns


def path_columns(model: WingModel, p_full: np.ndarray, tau: np.ndarray, x_all: np.ndarray) -> dict[str, list[float]]:
    """A free body's altitude ``h`` and distance run (m) at ``tau`` from the first row: the time
    integrals of the climb rate ``u sin theta_b + w cos theta_b`` and the horizontal speed
    ``u cos theta_b - w sin theta_b`` (the model's own integrands of ``climb_rate`` and
    ``flight_speed``), ``t = tau / f``, by :func:`cumulative_integral` over the rows. None for a
    fixed body (it has no such integrands)."""
    names = model.quadrature_names
    if not all(quad in names for quad in PATH_COLUMNS.values()):
        return {}
    count = tau.size
    _, quad = model.ode.map(count)(x_all.T, ca.repmat(ca.DM(p_full), 1, count), tau.reshape(1, -1))
    quad = np.array(quad)
    period = 1.0 / float(p_full[model.parameters.index("kinematics.frequency")])
    return {column: cumulative_integral(period * tau, quad[names.index(rate)]).tolist()
            for column, rate in PATH_COLUMNS.items()}


def cumulative_integral(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``int_{t_0}^{t_i} f dt`` at every increasing ``t_i`` from samples ``values`` of ``f``: between
    two rows, the integral of the polynomial through the :data:`PATH_STENCIL` nearest rows (one-sided
    at the ends), so fourth order in the row spacing on the collocation grid's uneven rows."""
    t, values = np.asarray(t, dtype=float), np.asarray(values, dtype=float)
    size = min(PATH_STENCIL, t.size)
    out = np.zeros(t.size)
    for i in range(t.size - 1):
        first = int(np.clip(i - (size - 1) // 2, 0, t.size - size))
        step = t[i + 1] - t[i]
        if step == 0.0:  # a repeated row (sample_at may be given one twice): no time passes
            out[i + 1] = out[i]
            continue
        local = (t[first : first + size] - t[i]) / step  # the segment is [0, 1] in this variable
        # weights of the interpolant's integral over [0, 1]: V^T w = (1, 1/2, 1/3, ...)
        vandermonde = local[:, None] ** np.arange(size)[None, :]
        weights = np.linalg.solve(vandermonde.T, 1.0 / np.arange(1, size + 1))
        out[i + 1] = out[i] + step * float(weights @ values[first : first + size])
    return out


def resimulation_dae(ode: ca.Function, parameters: ParameterRegistry) -> dict[str, ca.SX]:
    """``dx/dtau = T xdot(x, p, tau0 + t)`` with the quadratures, for CVODES: parameters
    ``(p, tau0)``, local time ``t`` from the start ``tau0`` of a piece. A wing without states
    integrates a dummy zero state (CVODES needs one)."""
    nx = ode.size1_in(0)
    t, tau0 = ca.SX.sym("t"), ca.SX.sym("tau0")
    p = ca.SX.sym("p", len(parameters))
    period = 1.0 / p[parameters.index("kinematics.frequency")]
    x = ca.SX.sym("x", max(nx, 1))
    xdot, quad = ode(x[:nx] if nx else ca.SX(0, 1), p, tau0 + t)
    dxdt = period * xdot if nx else ca.SX.zeros(1)
    return {"x": x, "p": ca.vertcat(p, tau0), "t": t, "ode": dxdt, "quad": quad}


class OrbitSampler:
    """The orbit of a solution at any ``tau``: picklable numbers, the model built on demand."""

    def __init__(self, problem: Problem, p_full: np.ndarray, x_start: np.ndarray, x_colloc: np.ndarray,
                 nodes: np.ndarray, model: WingModel | None = None) -> None:
        self.problem = problem
        self.p_full = np.array(p_full, dtype=float)
        #: unscaled states at the interval starts (N, nx) and collocation points (N, d, nx)
        self.x_start = np.array(x_start, dtype=float)
        self.x_colloc = np.array(x_colloc, dtype=float)
        #: one interval's interpolation nodes on [0, 1] (``CollocationScheme.nodes``)
        self.nodes = np.array(nodes, dtype=float)
        self._model = model

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_model"] = None  # CasADi Functions stay in their process: rebuilt from the problem
        return state

    @property
    def model(self) -> WingModel:
        """The wing model of the problem (built again after unpickling)."""
        if self._model is None:
            with stdout_to_stderr():
                self._model = build_model(self.problem)
        return self._model

    def states(self, tau: np.ndarray) -> np.ndarray:
        """The collocation polynomials' states at ``tau`` (points, nx)."""
        return interpolated_states(self.x_start, self.x_colloc, self.nodes, tau)

    def __call__(self, tau: np.ndarray) -> dict[str, list[float]]:
        """The columns of trajectories.csv at ``tau`` (in ``[0, 1]``), from the polynomials."""
        tau = np.asarray(tau, dtype=float).ravel()
        model = self.model
        return output_columns(model, model.outputs.map(tau.size), self.problem.aero.stall_angle, self.p_full, tau,
                              self.states(tau))

    def simulate(self, tau: np.ndarray) -> np.ndarray:
        """The states at increasing ``tau`` in ``(0, 1]`` integrated by CVODES from the orbit's
        initial state ``X_0`` (tolerance :data:`SIMULATION_TOLERANCE`). Controls (collocated
        kinematics' accelerations) are reset to their interval's value at each interval start, as
        ``verify.resimulate`` does, so an interval start (``tau = 1`` that of the next period)
        carries the new interval's controls, as the polynomials do. Shape (points, nx)."""
        tau = np.asarray(tau, dtype=float).ravel()
        model = self.model
        nx, controls = model.ode.size1_in(0), list(model.control_states)
        if not nx:
            return np.zeros((tau.size, 0))
        dae = resimulation_dae(model.ode, model.parameters)
        opts = {"abstol": SIMULATION_TOLERANCE, "reltol": SIMULATION_TOLERANCE, "max_num_steps": 200000}
        n = self.x_start.shape[0]
        if controls:
            k, s = interval_positions(tau, n)
            end = tau >= 1.0 - NODE_SNAP / n  # the period's end: the last interval's, not the next one's start
            k, s = np.where(end, n - 1, k), np.where(end, 1.0, s)
            pieces = [(j, j / n, 1.0 / n, s[k == j] / n, np.flatnonzero(k == j)) for j in range(n)]
        else:
            pieces = [(0, 0.0, float(tau[-1]), tau, np.arange(tau.size))]
        state, rows = self.x_start[0].copy(), np.zeros((tau.size, nx))
        with stdout_to_stderr():
            for j, start, span, offsets, where in pieces:
                if controls:
                    state[controls] = self.x_start[j, controls]
                grid = sorted({*offsets[offsets > 0].tolist(), span})
                integrator = ca.integrator("sample_check", "cvodes", dae, 0.0, grid, opts)
                out = np.array(integrator(x0=state, p=np.append(self.p_full, start))["xf"])
                at = {offset: out[:, i] for i, offset in enumerate(grid)}
                for row, offset in zip(where, offsets):
                    rows[row] = state if offset <= 0 else at[offset]
                state = out[:, -1].copy()
        if controls:
            rows[np.ix_(end, controls)] = self.x_start[0, controls]  # tau = 1 starts the next period
        return rows
