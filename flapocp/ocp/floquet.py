"""Floquet stability of a periodic orbit: monodromy matrix, multipliers, mode labels.

The orbit ``x(tau)``, ``tau = f t in [0, 1)``, of ``dx/dt = xdot(x, p, tau)`` is stable when the
eigenvalues (Floquet multipliers) of its monodromy matrix ``Phi = dx(1)/dx(0)`` lie inside the
unit circle; ``spectral_radius`` is their largest modulus (docs/theory.md §7). Two
independent computations:

``monodromy_from_collocation`` (method a, the reported value)
    The derivative of the collocation's own one-period map. On interval ``k`` the collocation
    equations ``G_k(X_k, Xc_k) = 0`` (``G_kj = sum_r C[r,j] x_kr - h T xdot(x_kj, p, tau_kj)``)
    define ``Xc_k`` implicitly; by the implicit-function theorem
    ``dXc_k/dX_k = -(dG/dXc)^{-1} dG/dX_k`` and, with the continuity map
    ``X_{k+1} = sum_r D_r x_kr``, ``A_k = D_0 I + sum_j D_j dXc_kj/dX_k``;
    ``Phi = A_{N-1} ... A_0``. This is exactly Radau IIA / Gauss collocation applied to the
    variational equations (same order, ``2d - 1`` / ``2d``), it needs no integration and no
    new unknowns, and it is the quantity the NLP constraint bounds
    (``ocp.stability_constraint``). Only
    ``dG/dXc`` carries model information (``dG/dX_k = C[0, :] (x) I`` is constant), so one
    CasADi Function per *interval* returns the dense ``dG/dXc`` block, the Jacobian of the
    transcription's own residual (``collocation.interval_residual`` in physical units,
    ``collocation.collocation_jacobian``: not written again here); mapped over the ``N``
    intervals it is called once per evaluation (arguments: unscaled states, ``p``, ``T``), the
    ``N`` small solves and the product are numpy. Work is done in physical units, so
    ``Phi`` is physical whatever ``state_scale`` the transcription used. Functions are cached
    per (ode, grid), so calling this after every solve costs well under a millisecond per
    interval.

``monodromy_from_cvodes`` (method b, ``spectral_radius_check``)
    CVODES (Adams, falling back to BDF) integrates the augmented state ``[x; vec(Phi)]`` with
    ``dPhi/dtau = T J(x, tau) Phi``, ``Phi(0) = I``, from ``x0`` over one period at
    ``rtol = atol = 1e-10`` (global error ~1e-9 relative on the spectral radius). Chosen over CasADi's forward sensitivities (the Jacobian of an
    integrator Function) because the variational equations are then ordinary states under
    CVODES' own error control (no ``fsens_err_con`` subtleties), the check shares no
    derivative machinery with method (a), and nothing depends on how CasADi propagates
    sensitivities through an integrator. ``Phi`` is integrated in scaled form
    ``S^-1 Phi S`` (``S = diag(state_scale)``) so one absolute tolerance suits amplitudes and
    rates whose physical magnitudes differ by ``omega``. Cost: ``nx + nx^2`` states.

``floquet_summary`` turns both into the ``stability`` block (docs/metrics.md §3). Each multiplier is
labelled with the mode it mostly belongs to by *participation factors*
``p_i = |v_i w_i|`` (``v`` right, ``w`` left eigenvector, ``w^T v = 1``) summed over the states
of one mode (amplitude and rate: "bending 1", "torsion 2", every aerodynamic lag state
"aero lag"). Unlike raw eigenvector entries they do not depend on the units of the states.
A model with no states (rigid wing, quasi-steady air) has an empty monodromy matrix: there is
nothing to perturb, the orbit is trivially stable, and the block reports
``spectral_radius = spectral_radius_check = 0.0`` with empty lists.
"""

from __future__ import annotations

import re
from typing import Protocol, Sequence

import casadi as ca
import numpy as np

from flapocp.ocp.collocation import CollocationScheme, collocation_jacobian, interval_residual
from flapocp.ocp.function_cache import content_key, remember
from flapocp.ocp.layout import Layout
from flapocp.stdio import stdout_to_stderr

#: CVODES tolerance of the variational-equation integration (relative and absolute).
CVODES_TOLERANCE = 1e-10

# Keyed by the ode's content (``function_cache.content_key``), not its identity: every OCP builds
# its own model, so the 2N re-solve, a study's solves and a benchmark's repeats each had a new
# ``ode`` object and rebuilt the variational integrator (0.6-2 s under finite_span, issue #26).
_interval_cache: dict[tuple, ca.Function] = {}
_cvodes_cache: dict[tuple, ca.Function] = {}


class CollocationGrid(Protocol):
    """What method (a) needs of a transcription (a :class:`Transcription` has it all)."""

    layout: Layout
    scheme: CollocationScheme
    state_scale: np.ndarray


def interval_jacobian(ode: ca.Function, scheme: CollocationScheme, intervals: int) -> ca.Function:
    """``dG/dXc`` of one interval's collocation equations, mapped over ``intervals``.

    Derived from the one collocation residual (``collocation.interval_residual`` in physical
    units, ``collocation.collocation_jacobian``), not written again.

    Parameters
    ----------
    ode : casadi.Function
        ``(x, p, tau) -> (xdot, ...)`` with ``xdot`` per second.
    scheme : CollocationScheme
        Collocation coefficients (``derivative``, ``points``).
    intervals : int
        Number of uniform intervals ``N`` (step ``h = 1 / N``).

    Returns
    -------
    casadi.Function
        One interval's ``(Xc (nx, d), p, T, tau_k) -> dG/dXc (nx d, nx d)`` (physical units)
        mapped over the intervals: arguments and blocks of the intervals side by side.
    """
    key = ("interval", content_key(ode), intervals, scheme.points.tobytes(), scheme.derivative.tobytes())
    if key in _interval_cache:
        return _interval_cache[key]
    nx, d = ode.size1_in(0), scheme.points.size
    # unit scales: the residual in physical units, so Phi is physical whatever the NLP's scaling
    residual = interval_residual(ode, scheme, intervals, np.ones(nx), np.ones(ode.size1_out(1)))
    jacobian = collocation_jacobian(residual)
    xc, p = ca.SX.sym("xc", nx, d), ca.SX.sym("p", ode.size1_in(1))
    period, tau0 = ca.SX.sym("T"), ca.SX.sym("tau0")
    one = ca.Function(
        "collocation_jacobian", [xc, p, period, tau0], [jacobian(ca.vec(xc), p, period, tau0)],
        ["xc", "p", "T", "tau0"], ["dG_dXc"],
    )
    return remember(_interval_cache, key, one.map(intervals))


def monodromy_from_collocation(
    ode: ca.Function,
    grid: CollocationGrid,
    w_value: np.ndarray,
    p_value: np.ndarray,
    period: float,
) -> np.ndarray:
    """Monodromy matrix of the collocation's one-period map (module docstring, method a).

    Parameters
    ----------
    ode : casadi.Function
        ``(x, p, tau) -> (xdot, ...)``, the Function the grid was transcribed from.
    grid : Transcription
        Any object with ``layout``, ``scheme`` and ``state_scale`` (``collocation.Transcription``).
    w_value : numpy.ndarray
        Scaled collocation unknowns at the orbit (extra trailing entries, e.g. free parameters
        of an NLP's ``v``, are ignored).
    p_value : numpy.ndarray
        Full parameter vector of ``ode``.
    period : float
        Period ``T`` in seconds (``1 / p[frequency]`` for the wing).

    Returns
    -------
    numpy.ndarray
        ``Phi`` (nx, nx), physical units: ``Phi[i, j] = d x_i(T) / d x_j(0)``.
    """
    if grid.layout.state_count == 0:
        return np.zeros((0, 0))
    _, steps = interval_sensitivities(ode, grid, w_value, p_value, period)
    phi = np.eye(grid.layout.state_count)
    for step in steps:
        phi = step @ phi
    return phi


def interval_sensitivities(
    ode: ca.Function,
    grid: CollocationGrid,
    w_value: np.ndarray,
    p_value: np.ndarray,
    period: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Method (a)'s pieces, physical units: ``dXc_kj/dX_k`` (N, d, nx, nx) and the interval
    transition matrices ``A_k`` (N, nx, nx), ``Phi = A_{N-1} ... A_0``."""
    layout, scheme = grid.layout, grid.scheme
    n, d, nx = layout.intervals, layout.degree, layout.state_count
    w = np.asarray(w_value, dtype=float).ravel()[: layout.size]
    xc = np.array(layout.split(w)[1], dtype=float).reshape(n * d, nx) * grid.state_scale
    jacobians = interval_jacobian(ode, scheme, n)
    m = nx * d
    p_all = np.repeat(np.asarray(p_value, dtype=float).reshape(-1, 1), n, axis=1)
    blocks = np.array(jacobians(xc.T, p_all, np.full((1, n), float(period)), np.arange(n)[None, :] / n))
    blocks = blocks.reshape(m, n, m).transpose(1, 0, 2)
    # dG/dX_k: block j is C[0, j] I; the implicit-function theorem gives dXc_k/dX_k
    d_start = np.kron(scheme.derivative[0][:, None], np.eye(nx))
    sens = -np.linalg.solve(blocks, np.broadcast_to(d_start, (n, m, nx)))
    sens = sens.reshape(n, d, nx, nx)
    steps = scheme.continuity[0] * np.eye(nx) + np.einsum("j,kjab->kab", scheme.continuity[1:], sens)
    return sens, steps


def _cvodes_variational(ode: ca.Function, method: str, span: float = 1.0) -> ca.Function:
    """CVODES integrator of ``[x_hat; vec(Phi_hat)]`` over ``tau0 + [0, span]``; parameters
    ``[p; S; T; tau0]``.

    ``x = S x_hat``, ``Phi = S Phi_hat S^-1``: ``dx_hat/dtau = T S^-1 xdot``,
    ``dPhi_hat/dtau = T S^-1 J S Phi_hat``.
    """
    key = ("cvodes", content_key(ode), method, span, CVODES_TOLERANCE)
    if key in _cvodes_cache:
        return _cvodes_cache[key]
    nx, npar = ode.size1_in(0), ode.size1_in(1)
    x, t = ca.SX.sym("x_hat", nx), ca.SX.sym("t")
    phi = ca.SX.sym("phi_hat", nx, nx)
    p, scale, period, tau0 = ca.SX.sym("p", npar), ca.SX.sym("s", nx), ca.SX.sym("T"), ca.SX.sym("tau0")
    xdot = ode(scale * x, p, tau0 + t)[0] / scale
    dae = {
        "x": ca.vertcat(x, ca.vec(phi)),
        "p": ca.vertcat(p, scale, period, tau0),
        "t": t,
        "ode": period * ca.vertcat(xdot, ca.vec(ca.jacobian(xdot, x) @ phi)),
    }
    opts = {"abstol": CVODES_TOLERANCE, "reltol": CVODES_TOLERANCE, "max_num_steps": 1000000}
    if method == "adams":
        opts.update(linear_multistep_method="adams", nonlinear_solver_iteration="functional")
    with stdout_to_stderr():
        integrator = ca.integrator("variational", "cvodes", dae, 0.0, span, opts)
    return remember(_cvodes_cache, key, integrator)


def monodromy_from_cvodes(
    ode: ca.Function,
    x0: np.ndarray,
    p_value: np.ndarray,
    period: float,
    state_scale: np.ndarray | None = None,
    method: str = "adams",
    controls: Sequence[int] = (),
    control_values: np.ndarray | None = None,
) -> np.ndarray:
    """Monodromy matrix by CVODES integration of the variational equations (method b).

    Parameters
    ----------
    ode : casadi.Function
        ``(x, p, tau) -> (xdot, ...)`` with ``xdot`` per second.
    x0 : numpy.ndarray
        Orbit state at ``tau = 0`` (physical units).
    p_value : numpy.ndarray
        Full parameter vector of ``ode``.
    period : float
        Period ``T`` in seconds.
    state_scale : numpy.ndarray, optional
        Nominal state magnitudes ``S``; ``x / S`` and ``S^-1 Phi S`` are integrated so that one
        absolute tolerance fits every entry. Default: ones.
    method : {"adams", "bdf"}
        CVODES' multistep method. Adams (functional iteration) suits the lightly damped,
        oscillatory, non-stiff wing (2.4x faster than BDF at better accuracy); if it fails
        (a stiff model) the integration is repeated with BDF.
    controls, control_values : optional
        States held constant on each collocation interval and reset at its start (collocated free
        kinematics): their indices and their values ``(N, len(controls))``, interval by interval.
        The cycle is then integrated interval by interval, ``Phi = prod_k Phi_k R`` with ``R`` the
        reset's derivative (identity with the control rows zero).

    Returns
    -------
    numpy.ndarray
        ``Phi`` (nx, nx), physical units.
    """
    nx = ode.size1_in(0)
    if nx == 0:
        return np.zeros((0, 0))
    scale = np.ones(nx) if state_scale is None else np.asarray(state_scale, dtype=float)
    x = np.asarray(x0, dtype=float).ravel().copy()
    pieces = [None] if not controls else list(np.asarray(control_values, dtype=float))
    span = 1.0 / len(pieces)
    reset = np.eye(nx)
    reset[list(controls), list(controls)] = 0.0
    phi = np.eye(nx)
    for k, values in enumerate(pieces):
        if values is not None:
            x[list(controls)] = values
        step_x, step_phi = _variational_step(ode, x, p_value, period, scale, method, span, k * span)
        phi = step_phi @ (reset @ phi if values is not None else phi)
        x = step_x
    return phi


def _variational_step(ode: ca.Function, x0: np.ndarray, p_value: np.ndarray, period: float, scale: np.ndarray,
                      method: str, span: float, tau0: float) -> tuple[np.ndarray, np.ndarray]:
    """State and ``dx(tau0 + span) / dx(tau0)`` (physical units) of one CVODES integration."""
    nx = x0.size
    start = np.concatenate([x0 / scale, np.eye(nx).ravel(order="F")])
    params = np.concatenate([np.asarray(p_value, dtype=float).ravel(), scale, [float(period), tau0]])
    methods = [method] + (["bdf"] if method != "bdf" else [])
    for attempt, name in enumerate(methods):
        try:
            with stdout_to_stderr():
                out = _cvodes_variational(ode, name, span)(x0=start, p=params)
            break
        except RuntimeError:
            if attempt == len(methods) - 1:
                raise
    end = np.array(out["xf"]).ravel()
    phi_hat = end[nx:].reshape(nx, nx, order="F")
    return scale * end[:nx], scale[:, None] * phi_hat / scale[None, :]


def mode_label(state_name: str) -> str:
    """Mode a state belongs to: "bending mode 2 rate" -> "bending 2", "strip 3 aero lag 1" (the
    model's lag-state names) -> "aero lag"; any other name without its " rate" suffix."""
    base = state_name[: -len(" rate")] if state_name.endswith(" rate") else state_name
    match = re.fullmatch(r"(bending|torsion) mode (\d+)", base)
    if match:
        return f"{match.group(1)} {match.group(2)}"
    if "aero lag" in base:
        return "aero lag"
    return base


def floquet_multipliers(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Multipliers sorted by modulus (descending; +imag first in a pair) and participation
    factors ``|v_i w_i|`` (nx, nx): column ``k`` belongs to multiplier ``k``."""
    values, right = np.linalg.eig(phi)
    order = sorted(range(values.size), key=lambda i: (-abs(values[i]), -values[i].imag, -values[i].real))
    values, right = values[order], right[:, order]
    left = np.linalg.inv(right)  # rows: left eigenvectors with w_k^T v_k = 1
    return values, np.abs(right * left.T)


def floquet_summary(
    phi_coll: np.ndarray,
    phi_cvodes: np.ndarray | None,
    state_names: Sequence[str],
    labels: Sequence[str] | None = None,
) -> dict:
    """The ``stability`` block (docs/metrics.md §3).

    Parameters
    ----------
    phi_coll : numpy.ndarray
        Monodromy from the collocation (method a): spectral radius, multipliers and labels.
    phi_cvodes : numpy.ndarray or None
        Monodromy from CVODES (method b): ``spectral_radius_check`` (``None`` if not computed).
    state_names : sequence of str
        Names of the states.
    labels : sequence of str, optional
        The mode label of every state (``model.layout.mode_labels``: each component labels its
        own states); default :func:`mode_label` of the names.

    Returns
    -------
    dict
        ``{"spectral_radius", "spectral_radius_check", "multipliers": [[re, im], ...],
        "multiplier_modes": [label, ...]}``; 0.0 and empty lists for a model with no states.
    """
    phi_coll = np.asarray(phi_coll, dtype=float)
    if phi_coll.size == 0:
        return {"spectral_radius": 0.0, "spectral_radius_check": 0.0, "multipliers": [], "multiplier_modes": []}
    values, participation = floquet_multipliers(phi_coll)
    labels = list(labels) if labels is not None else [mode_label(name) for name in state_names]
    modes = list(dict.fromkeys(labels))
    member = np.array([[label == mode for label in labels] for mode in modes], dtype=float)
    owner = np.argmax(member @ participation, axis=0)
    check = None
    if phi_cvodes is not None:
        check = float(np.max(np.abs(np.linalg.eigvals(np.asarray(phi_cvodes, dtype=float)))))
    return {
        "spectral_radius": float(np.abs(values[0])),
        "spectral_radius_check": check,
        "multipliers": [[float(v.real), float(v.imag)] for v in values],
        "multiplier_modes": [modes[i] for i in owner],
    }
