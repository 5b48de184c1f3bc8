"""Floquet stability of a periodic orbit: monodromy matrix, multipliers, mode labels.

The orbit ``x(tau)``, ``tau = f t in [0, 1)``, of ``dx/dt = xdot(x, p, tau)`` is stable when the
eigenvalues (Floquet multipliers) of its monodromy matrix ``Phi = dx(1)/dx(0)`` lie inside the
unit circle; ``spectral_radius`` is their largest modulus (DESIGN.md §2 "Stability"). Two
independent computations:

``monodromy_from_collocation`` (method a, the reported value)
    The derivative of the collocation's own one-period map. On interval ``k`` the collocation
    equations ``G_k(X_k, Xc_k) = 0`` (``G_kj = sum_r C[r,j] x_kr - h T xdot(x_kj, p, tau_kj)``)
    define ``Xc_k`` implicitly; by the implicit-function theorem
    ``dXc_k/dX_k = -(dG/dXc)^{-1} dG/dX_k`` and, with the continuity map
    ``X_{k+1} = sum_r D_r x_kr``, ``A_k = D_0 I + sum_j D_j dXc_kj/dX_k``;
    ``Phi = A_{N-1} ... A_0``. This is exactly Radau IIA / Gauss collocation applied to the
    variational equations (same order, ``2d - 1`` / ``2d``), it needs no integration and no
    new unknowns, and it is the quantity the NLP constraint bounds. Only
    ``dG/dXc`` carries model information (``dG/dX_k = C[0, :] (x) I`` is constant), so one
    CasADi Function per *interval* returns the dense ``dG/dXc`` block; mapped over the ``N``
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

``spectral_radius_rows`` (the NLP constraint ``spectral_radius: {max: r}``)
    The collocated variational equations of the ``m`` dominant Floquet modes of a start orbit
    (``Y_0 = Q_m``, ``Q = modal_similarity``) as extra unknowns, one SX Function per interval
    mapped over the intervals (banded KKT), and one scalar row: the matrix-power bound
    ``||(P_m Phi Q_m / r)^16||_F^(1/16) / 2^(1/32) <= 1`` on the projected monodromy. With
    ``m = nx`` a guarantee; with the default ``m = 4`` (``DEFAULT_MODES``) a first-order
    estimate that ``pipeline.solve`` refreshes from each optimum and CVODES confirms. Choice,
    cost and the measured alternatives: that function's docstring. Bird-scale flexible wing,
    N = 40, Radau 3: 9,600 extra unknowns (m = 5), 54 IPOPT iterations, ~21 s per constrained
    solve (``problems/bird_scale_soft_stable_max_efficiency.yaml``); ``m = nx`` is 2.8 s per
    iteration in MUMPS.

``floquet_summary`` turns both into the DESIGN.md §5 ``stability`` block. Each multiplier is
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
from dataclasses import dataclass
from typing import Protocol, Sequence

import casadi as ca
import numpy as np

from flapocp.ocp.collocation import CollocationScheme, Layout, Transcription, as_mx
from flapocp.ocp.solve import stdout_to_stderr

#: CVODES tolerance of the variational-equation integration (relative and absolute).
CVODES_TOLERANCE = 1e-10

_CACHE_SIZE = 16
_interval_cache: dict[tuple, tuple[ca.Function, ca.Function]] = {}
_cvodes_cache: dict[tuple, tuple[ca.Function, ca.Function]] = {}


class CollocationGrid(Protocol):
    """What method (a) needs of a transcription (a :class:`Transcription` has it all)."""

    layout: Layout
    scheme: CollocationScheme
    state_scale: np.ndarray


def _remember(cache: dict, key: tuple, value: tuple) -> tuple:
    if len(cache) >= _CACHE_SIZE:
        cache.pop(next(iter(cache)))
    cache[key] = value
    return value


def interval_jacobian(ode: ca.Function, scheme: CollocationScheme, intervals: int) -> ca.Function:
    """``dG/dXc`` of one interval's collocation equations, mapped over ``intervals``.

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
    key = ("interval", id(ode), intervals, scheme.points.tobytes(), scheme.derivative.tobytes())
    if key in _interval_cache:
        return _interval_cache[key][1]
    nx, d = ode.size1_in(0), scheme.points.size
    h = 1.0 / intervals
    xc = ca.SX.sym("xc", nx, d)
    p = ca.SX.sym("p", ode.size1_in(1))
    period, tau0 = ca.SX.sym("T"), ca.SX.sym("tau0")
    rows = []
    for j in range(d):
        slope = sum(scheme.derivative[r + 1, j] * xc[:, r] for r in range(d))
        rows.append(slope - h * period * ode(xc[:, j], p, tau0 + h * scheme.points[j])[0])
    residual, unknowns = ca.vertcat(*rows), ca.vec(xc)
    one = ca.Function(
        "collocation_jacobian", [xc, p, period, tau0], [ca.densify(ca.jacobian(residual, unknowns))],
        ["xc", "p", "T", "tau0"], ["dG_dXc"],
    )
    function = one.map(intervals)
    return _remember(_interval_cache, key, (ode, function))[1]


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


def _cvodes_variational(ode: ca.Function, method: str) -> ca.Function:
    """CVODES integrator of ``[x_hat; vec(Phi_hat)]`` over tau in [0, 1]; parameters [p; S; T].

    ``x = S x_hat``, ``Phi = S Phi_hat S^-1``: ``dx_hat/dtau = T S^-1 xdot``,
    ``dPhi_hat/dtau = T S^-1 J S Phi_hat``.
    """
    key = ("cvodes", id(ode), method)
    if key in _cvodes_cache:
        return _cvodes_cache[key][1]
    nx, npar = ode.size1_in(0), ode.size1_in(1)
    x, tau = ca.SX.sym("x_hat", nx), ca.SX.sym("tau")
    phi = ca.SX.sym("phi_hat", nx, nx)
    p, scale, period = ca.SX.sym("p", npar), ca.SX.sym("s", nx), ca.SX.sym("T")
    xdot = ode(scale * x, p, tau)[0] / scale
    dae = {
        "x": ca.vertcat(x, ca.vec(phi)),
        "p": ca.vertcat(p, scale, period),
        "t": tau,
        "ode": period * ca.vertcat(xdot, ca.vec(ca.jacobian(xdot, x) @ phi)),
    }
    opts = {"abstol": CVODES_TOLERANCE, "reltol": CVODES_TOLERANCE, "max_num_steps": 1000000}
    if method == "adams":
        opts.update(linear_multistep_method="adams", nonlinear_solver_iteration="functional")
    with stdout_to_stderr():
        integrator = ca.integrator("variational", "cvodes", dae, 0.0, 1.0, opts)
    return _remember(_cvodes_cache, key, (ode, integrator))[1]


def monodromy_from_cvodes(
    ode: ca.Function,
    x0: np.ndarray,
    p_value: np.ndarray,
    period: float,
    state_scale: np.ndarray | None = None,
    method: str = "adams",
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

    Returns
    -------
    numpy.ndarray
        ``Phi`` (nx, nx), physical units.
    """
    nx = ode.size1_in(0)
    if nx == 0:
        return np.zeros((0, 0))
    scale = np.ones(nx) if state_scale is None else np.asarray(state_scale, dtype=float)
    start = np.concatenate([np.asarray(x0, dtype=float).ravel() / scale, np.eye(nx).ravel(order="F")])
    params = np.concatenate([np.asarray(p_value, dtype=float).ravel(), scale, [float(period)]])
    methods = [method] + (["bdf"] if method != "bdf" else [])
    for attempt, name in enumerate(methods):
        try:
            with stdout_to_stderr():
                out = _cvodes_variational(ode, name)(x0=start, p=params)
            break
        except RuntimeError:
            if attempt == len(methods) - 1:
                raise
    phi_hat = np.array(out["xf"]).ravel()[nx:].reshape(nx, nx, order="F")
    return scale[:, None] * phi_hat / scale[None, :]


def mode_label(state_name: str) -> str:
    """Mode a state belongs to: "bending mode 2 rate" -> "bending 2", "aero lag 1, strip 3" ->
    "aero lag"; any other name without its " rate" suffix."""
    base = state_name[: -len(" rate")] if state_name.endswith(" rate") else state_name
    match = re.fullmatch(r"(bending|torsion) mode (\d+)", base)
    if match:
        return f"{match.group(1)} {match.group(2)}"
    if base.startswith("aero lag"):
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
) -> dict:
    """The DESIGN.md §5 ``stability`` block.

    Parameters
    ----------
    phi_coll : numpy.ndarray
        Monodromy from the collocation (method a): spectral radius, multipliers and labels.
    phi_cvodes : numpy.ndarray or None
        Monodromy from CVODES (method b): ``spectral_radius_check`` (``None`` if not computed).
    state_names : sequence of str
        Names of the states (for the mode labels).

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
    labels = [mode_label(name) for name in state_names]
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


# ------------------------------------------------------ the spectral-radius constraint of the NLP
#: Repeated squarings of the matrix-power bound: k = 2^4 = 16. The bound ``||B^k||^(1/k)`` has
#: ripples of relative size ``log(kappa) / k`` and curvature ``~ k log(kappa)`` along the
#: rotation of a complex pair (``kappa`` the non-normality of ``B``): at k = 256 IPOPT stalled
#: on the wing (Hessian regularisation 1e10, dual infeasibility stuck at 1e-3); k = 16 with
#: ``Q`` refreshed from the last optimum (kappa -> 1) converges.
SQUARINGS = 4
#: Floquet modes propagated by default inside the NLP (the dominant ones of the start orbit,
#: complex pairs kept whole): see :func:`spectral_radius_rows` for the measured trade-off.
DEFAULT_MODES = 4


@dataclass(frozen=True)
class SpectralRadiusRows:
    """Extra unknowns and constraint rows that bound the spectral radius inside the NLP.

    ``v_new = [v; unknowns]`` (bounds ``lower_unknowns..upper_unknowns``, start from
    :meth:`initial_unknowns`), ``g_new = [g; rows]`` with ``lower <= rows <= upper`` and physics
    ``labels``; the last row is the bound, every other row an equation.
    """

    unknowns: ca.MX
    #: bounds of the unknowns (none)
    lower_unknowns: np.ndarray
    upper_unknowns: np.ndarray
    rows: ca.MX
    lower: np.ndarray
    upper: np.ndarray
    labels: list[str]
    #: number of variational unknowns (N (d + 1) nx m)
    variational_count: int
    #: ``(Y_N, lam) -> (jac, lam * hess)`` of the bound row (SX, for hand-assembled derivatives)
    bound_derivatives: ca.Function
    #: ``S^-1 Phi S Q_m`` (nx, m): the propagated columns after one period
    phi_columns: ca.MX
    #: the smooth bound ``r ||(P_m Phi_hat Q_m / r)^256||_F^(1/256)`` (>= the spectral radius of
    #: the projected monodromy; of the whole monodromy when m = nx)
    bound: ca.MX
    max_radius: float
    #: Q (nx, nx): real modal basis of the start orbit's scaled monodromy
    similarity: np.ndarray
    #: m: the first m columns of Q are propagated
    modes: int
    squarings: int = SQUARINGS

    def initial_unknowns(
        self, ode: ca.Function, grid: "CollocationGrid", w_value: np.ndarray, p_value: np.ndarray, period: float
    ) -> np.ndarray:
        """Unknowns that solve every equality row at an orbit (no solve, round-off exact)."""
        q_m = self.similarity[:, : self.modes]
        return variational_start(ode, grid, w_value, p_value, period, q_m)


def modal_similarity(phi_hat: np.ndarray) -> np.ndarray:
    """Real basis ``Q`` of ``phi_hat``'s eigenvectors, dominant multipliers first: ``[Re v, Im v]``
    per complex pair, both scaled by the *same* factor (``||v|| = 1``), real vectors of unit
    norm. Then ``Q^-1 Phi Q`` is block-diagonal with each pair's block exactly the scaled
    rotation ``[[Re mu, Im mu], [-Im mu, Re mu]]`` (normal), so the matrix-power bound of
    ``spectral_radius_rows`` is tight at that orbit. (Scaling ``Re v`` and ``Im v`` separately
    makes the block ``D^-1 R D``, non-normal: 11 % conservative on the oscillator at k = 16.)"""
    values, vectors = np.linalg.eig(phi_hat)
    order = sorted(range(values.size), key=lambda i: (-abs(values[i]), -values[i].imag))
    columns = []
    for i in order:
        value, vector = values[i], vectors[:, i] / np.linalg.norm(vectors[:, i])
        if value.imag > 0:
            columns += [vector.real, vector.imag]
        elif value.imag == 0:
            columns.append(vector.real / np.linalg.norm(vector.real))
    q = np.array(columns).T
    if q.shape != phi_hat.shape or np.linalg.cond(q) > 1e8:  # defective: no useful modal basis
        return np.eye(phi_hat.shape[0])
    return q


def dominant_modes(phi_hat: np.ndarray, count: int) -> int:
    """How many leading columns of ``modal_similarity(phi_hat)`` hold the ``count`` dominant
    multipliers with complex pairs kept whole (``count`` or ``count + 1``, at most nx)."""
    values = np.linalg.eigvals(phi_hat)
    values = values[np.argsort(-np.abs(values), kind="stable")]
    taken, i = 0, 0
    while i < values.size and taken < count:
        step = 2 if abs(values[i].imag) > 0 else 1
        taken, i = taken + step, i + step
    return min(taken, values.size)


def variational_interval(
    ode: ca.Function, scheme: CollocationScheme, intervals: int, state_scale: np.ndarray, columns: int | None = None
) -> ca.Function:
    """Residuals of the collocated variational equations on one interval (scaled, SX).

    ``(xc (nx d), p, T, tau0, y (nx m), z (d nx m), y_next (nx m)) -> (d + 1) nx m rows``:
    ``sum_r C[r,j] Z_kr - h T J_hat(x_kj) Z_kj`` (``Z_k0 = Y_k``) and
    ``Y_{k+1} - sum_r D_r Z_kr``, ``J_hat = S^-1 J S``; ``m = columns`` (default nx) propagated
    columns, all matrices column-major ``vec``. The same pattern as
    ``collocation._interval_equations``: one SX Function, mapped over the intervals.
    """
    nx, d = ode.size1_in(0), scheme.points.size
    m = nx if columns is None else columns
    h = 1.0 / intervals
    scale = ca.DM(np.asarray(state_scale, dtype=float))
    x, tau = ca.SX.sym("x_hat", nx), ca.SX.sym("tau")
    p = ca.SX.sym("p", ode.size1_in(1))
    xdot = ode(scale * x, p, tau)[0] / scale
    jacobian = ca.Function("scaled_jacobian", [x, p, tau], [ca.jacobian(xdot, x)])
    xc, period, tau0 = ca.SX.sym("xc", nx * d), ca.SX.sym("T"), ca.SX.sym("tau0")
    size = nx * m
    y, z, y_next = ca.SX.sym("y", size), ca.SX.sym("z", d * size), ca.SX.sym("y_next", size)
    nodes = [ca.reshape(y, nx, m)] + [ca.reshape(z[j * size : (j + 1) * size], nx, m) for j in range(d)]
    rows = []
    for j in range(d):
        slope = sum(scheme.derivative[r, j] * nodes[r] for r in range(d + 1))
        jac = jacobian(xc[j * nx : (j + 1) * nx], p, tau0 + h * scheme.points[j])
        rows.append(ca.vec(slope - h * period * ca.mtimes(jac, nodes[j + 1])))
    rows.append(y_next - ca.vec(sum(scheme.continuity[r] * nodes[r] for r in range(d + 1))))
    return ca.Function(
        "variational_interval", [xc, p, period, tau0, y, z, y_next], [ca.vertcat(*rows)],
        ["xc", "p", "T", "tau0", "y", "z", "y_next"], ["residual"],
    )


def matrix_power_bound(size: int, max_radius: float, squarings: int = SQUARINGS, leading: int = 1) -> ca.Function:
    """``vec(B0) -> log(||(B0 / r)^k||_F / sqrt(leading)) / k``, ``k = 2^squarings``.

    ``rho(B0) <= r ||(B0/r)^k||_F^(1/k)``: with ``leading = 1`` the output ``<= 0`` guarantees
    ``rho(B0) <= r``. ``leading`` = the number of multipliers of top modulus (2 for a complex
    pair) makes the bound exact for a normal ``B0`` (``||B^k||_F = sqrt(2) rho^k`` for a scaled
    rotation) instead of 2^(1/2k) = 2.2 % conservative at k = 16; it is then a guarantee only
    while that many multipliers share the top modulus (the CVODES check decides).
    """
    phi = ca.SX.sym("b0", size * size)
    b = ca.reshape(phi, size, size) / max_radius
    log_norm = 0
    for _ in range(squarings):
        c = ca.mtimes(b, b)
        norm = ca.norm_fro(c)
        b, log_norm = c / norm, 2 * log_norm + ca.log(norm)
    exponent = (log_norm - 0.5 * np.log(leading)) / 2**squarings
    return ca.Function("matrix_power_bound", [phi], [exponent], ["b0"], ["exponent"])


def projected_bound(
    nx: int, modes: int, max_radius: float, similarity: np.ndarray, squarings: int = SQUARINGS, leading: int = 1
) -> tuple[ca.Function, ca.Function]:
    """The bound row of the NLP and its derivatives, as SX Functions of ``Y_N`` (nx x m).

    ``B0 = P_m Y_N`` (m x m, ``P_m`` the first m rows of ``Q^-1``; ``Y_N = S^-1 Phi S Q_m``), the
    row ``log ||(B0/r)^(2^s)||_F / 2^s`` (:func:`matrix_power_bound`). Returns
    ``(Y_N) -> row`` and ``(Y_N, lam) -> (d row / d Y_N (1 x nx m), lam * Hessian)``: the
    Hessian is formed in the m^2 entries of ``B0`` and mapped by the constant ``I (x) P_m``.
    """
    p_m = np.linalg.inv(np.asarray(similarity, dtype=float))[:modes]
    explicit = matrix_power_bound(modes, max_radius, squarings, leading)
    y_last, lam = ca.SX.sym("y_last", nx * modes), ca.SX.sym("lam")
    b0 = ca.SX.sym("b0", modes * modes)
    kron = ca.DM(np.kron(np.eye(modes), p_m))  # vec(P_m Y) = (I (x) P_m) vec(Y)
    row = explicit(ca.mtimes(kron, y_last))
    grad_b = ca.Function("g", [b0], [ca.gradient(explicit(b0), b0)])
    hess_b = ca.Function("h", [b0], [ca.hessian(explicit(b0), b0)[0]])
    b_of_y = ca.mtimes(kron, y_last)
    value = ca.Function("spectral_radius_bound", [y_last], [row], ["y_last"], ["exponent"])
    derivatives = ca.Function(
        "spectral_radius_bound_derivatives", [y_last, lam],
        [ca.mtimes(grad_b(b_of_y).T, kron), lam * ca.mtimes([kron.T, hess_b(b_of_y), kron])],
        ["y_last", "lam"], ["jac", "hess"],
    )
    return value, derivatives


def spectral_radius_rows(
    ode: ca.Function,
    transcription: Transcription,
    p_intervals: ca.MX,
    period: ca.MX,
    max_radius: float,
    similarity: np.ndarray | None = None,
    state_names: Sequence[str] | None = None,
    modes: int | None = None,
    squarings: int = SQUARINGS,
    leading: int = 1,
) -> SpectralRadiusRows:
    """``spectral_radius <= max_radius`` as smooth NLP rows (DESIGN.md §2 "Stability").

    ``p_intervals`` and ``period`` are what :func:`~flapocp.ocp.collocation.transcribe` got (MX:
    one column, or one per interval: the per-interval parameter copies of ``build_nlp``).
    ``similarity`` is ``Q = modal_similarity(S^-1 Phi S)`` of the start orbit (identity if
    omitted); ``modes`` = m, how many of its leading columns are propagated (default all).

    Formulation
    -----------
    (1) The variational equations collocated on the transcription's grid for the m columns
    ``Q_m`` (scaled states), with the sensitivities as unknowns: per interval ``k`` the block
    ``[Z_k1 .. Z_kd, Y_{k+1}]`` (each nx x m; ``Y_0 = Q_m``),
    ``sum_r C[r,j] Z_kr - h T J_hat(x_kj) Z_kj = 0``, ``Y_{k+1} = sum_r D_r Z_kr``. The rows of
    one interval are an SX Function (:func:`variational_interval`) mapped over the N intervals,
    as the orbit's collocation; ``Y_N = S^-1 Phi S Q_m`` with method (a)'s ``Phi`` to round-off;
    every row touches one interval (banded KKT).
    (2) The projected monodromy ``B0 = P_m Y_N`` (m x m, ``P_m`` the first m rows of ``Q^-1``)
    and one scalar row, the matrix-power bound ``r ||(B0 / r)^256||_F^(1/256) <= r``
    (:func:`projected_bound`, normalised repeated squaring, derivatives in the m^2 entries).
    ``rho(B) <= ||B^k||^(1/k)``: with m = nx (``B0 = Q^-1 Phi_hat Q``) the row *guarantees*
    ``rho(Phi) <= r``, conservative by at most ``(kappa sqrt(n_dom))^(1/256)`` (0.14 % for a
    normal complex pair; ``kappa`` the eigenvector condition number in the ``Q`` basis, near 1
    near the start orbit). With m < nx, ``B0``'s eigenvalues are the dominant multipliers to
    first order in the change of ``Phi`` since the start orbit (``P_m (Phi_0 + E) Q_m =
    Lambda_m + P_m E Q_m``, the first-order eigenvalue perturbation): exact at the start, not a
    guarantee elsewhere; ``pipeline.solve`` therefore re-solves with ``Q`` from the optimum
    until the collocation's spectral radius agrees, and the CVODES check decides success.

    Cost (bird-scale flexible wing, nx = 12, N = 40, Radau 3, measured): m = nx gives
    N (d + 1) nx^2 = 23,040 variational unknowns on top of the orbit NLP's 2,400 and 2.8 s per
    IPOPT iteration, nearly all in MUMPS (each interval's 576 sensitivities couple to 144 at
    each interval boundary: dense fronts of ~1,000); m = 4 gives 7,680 unknowns and
    ~0.1 s per iteration (numbers in ``flapocp.ocp.problem``'s docstring).

    Alternatives measured and rejected
    ----------------------------------
    * Only the interval transition matrices ``A_k`` (``Y_{k+1} = A_k(Xc_k) Y_k``, 4x fewer
      unknowns) with ``A_k`` explicit through a symbolic solve of the ``nx d`` collocation
      Jacobian: the solve's second derivatives give an 8.7M-node SX Hessian per interval
      (5.8 s to build, 35 ms per interval per evaluation, 1.4 s per Hessian at N = 40)
      against 0.4M nodes, 0.33 s and 1.1 ms for (1).
    * ``Phi`` as an explicit expression of the orbit unknowns (no new unknowns): one row and
      the Lagrangian Hessian then couple every interval (dense, PERFORMANCE.md).
    * The squarings lifted into unknowns (``s_i M_i = M_{i-1}^2``, ``||M_i|| = 1``: quadratic
      rows, cheap Hessian): IPOPT stalled (steps of 1e-4) - for a complex dominant pair ``M_i``
      rotates by ``2^i`` times its angle, so the lifted chain is violently nonlinear although
      the bound itself is smooth. The explicit bound on the m x m projection costs nothing; on
      the full 12 x 12 monodromy its dense Hessian costs 0.1 s per evaluation.
    * A discrete Lyapunov inequality ``r^2 P - Phi^T P Phi = R R^T`` with Cholesky-factor
      slacks: its slack is rank-deficient exactly when the bound is active (LICQ fails) and
      ``P`` grows like ``1 / (r - rho)`` near the boundary.
    """
    layout, scheme = transcription.layout, transcription.scheme
    n, d, nx = layout.intervals, layout.degree, layout.state_count
    if nx == 0:
        raise ValueError("spectral_radius constraint: the model has no states (nothing to bound)")
    m = nx if modes is None else int(modes)
    names = list(state_names) if state_names is not None else [f"state {i + 1}" for i in range(nx)]
    p_intervals, period = as_mx(p_intervals), as_mx(period)
    if p_intervals.size2() == 1:
        p_intervals = ca.repmat(p_intervals, 1, n)
    if period.size2() == 1:
        period = ca.repmat(period, 1, n)
    q = np.eye(nx) if similarity is None else np.asarray(similarity, dtype=float)
    xc = ca.reshape(transcription.w, layout.block, n)[nx : nx * (d + 1), :]
    size = nx * m
    unknowns = ca.MX.sym("variational", (d + 1) * size * n)
    blocks = ca.reshape(unknowns, (d + 1) * size, n)
    z, y_next = blocks[: d * size, :], blocks[d * size :, :]
    y_prev = ca.horzcat(ca.DM(q[:, :m].ravel(order="F")), y_next[:, :-1])
    interval = variational_interval(ode, scheme, n, transcription.state_scale, m)
    tau_starts = ca.DM(np.arange(n).reshape(1, -1) / n)
    residuals = interval.map(n)(xc, p_intervals, period, tau_starts, y_prev, z, y_next)
    y_last = y_next[:, -1]
    value, derivatives = projected_bound(nx, m, max_radius, q, squarings, leading)
    exponent = value(y_last)
    pairs = [f"d {a} / d mode column {c + 1}(0)" for c in range(m) for a in names]  # column-major vec order
    labels = []
    for k in range(n):
        for j in range(d):
            labels += [f"variational collocation defect, interval {k + 1}, {s}" for s in pairs]
        where = "monodromy" if k == n - 1 else f"variational continuity, interval {k + 1}"
        labels += [f"{where}, {s}" for s in pairs]
    labels.append(f"spectral_radius <= {max_radius:g}")
    count = residuals.numel()
    return SpectralRadiusRows(
        unknowns=unknowns,
        lower_unknowns=np.full(unknowns.numel(), -np.inf),
        upper_unknowns=np.full(unknowns.numel(), np.inf),
        rows=ca.vertcat(ca.vec(residuals), exponent),
        lower=np.concatenate([np.zeros(count), [-np.inf]]),
        upper=np.zeros(count + 1),
        labels=labels,
        variational_count=unknowns.numel(),
        bound_derivatives=derivatives,
        phi_columns=ca.reshape(y_last, nx, m),
        bound=max_radius * ca.exp(exponent),
        max_radius=float(max_radius),
        similarity=q,
        modes=m,
        squarings=squarings,
    )


def variational_start(
    ode: ca.Function,
    grid: CollocationGrid,
    w_value: np.ndarray,
    p_value: np.ndarray,
    period: float,
    columns: np.ndarray | None = None,
) -> np.ndarray:
    """Values of :func:`spectral_radius_rows`' variational unknowns that solve its equations.

    ``Z_kj = S^-1 (dXc_kj/dX_k) Y_k S Q_m``, ``Y_{k+1} = S^-1 A_k ... A_0 S Q_m`` from method
    (a)'s interval sensitivities (``columns = Q_m``, default identity): exact to round-off.
    """
    sens, steps = interval_sensitivities(ode, grid, w_value, p_value, period)
    scale = np.asarray(grid.state_scale, dtype=float)
    nx = scale.size
    q_m = np.eye(nx) if columns is None else np.asarray(columns, dtype=float)

    def hat(m: np.ndarray) -> np.ndarray:
        return ((m / scale[:, None] * scale[None, :]) @ q_m).ravel(order="F")

    y, parts = np.eye(nx), []
    for k in range(steps.shape[0]):
        parts += [hat(s @ y) for s in sens[k]]
        y = steps[k] @ y
        parts.append(hat(y))
    return np.concatenate(parts)
