"""The NLP constraint ``spectral_radius: {max: r}`` (DESIGN.md §2 "Stability").

``spectral_radius_rows`` (the NLP constraint ``spectral_radius: {max: r}``)
    The collocated variational equations of the ``m`` dominant Floquet modes of a start orbit
    (``Y_0 = Q_m``, ``Q = modal_similarity``) as extra unknowns, one SX Function per interval
    mapped over the intervals (banded KKT), and one scalar row: the matrix-power bound
    ``||(P_m Phi Q_m / r)^16||_F^(1/16) / 2^(1/32) <= 1`` on the projected monodromy. With
    ``m = nx`` a guarantee; with the default ``m = 4`` (``DEFAULT_MODES``) a first-order
    estimate that ``pipeline.solve`` refreshes from each optimum and CVODES confirms. Choice,
    cost and the measured alternatives: that function's docstring. Bird-scale flexible wing,
    N = 40, Radau 3: 9,600 extra unknowns (m = 5), 48 IPOPT iterations, 14 s per constrained
    solve (``problems/bird_scale_soft_stable_max_efficiency.yaml``); ``m = nx`` is 2.8 s per
    iteration in MUMPS.

:func:`stability_derivatives` hands ``nlpsol`` the Jacobian and Lagrangian Hessian of the NLP
with these rows, assembled from per-interval SX derivatives (CasADi's own took 13 s to generate
and 0.5 s per Hessian at N = 10).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from flapocp.model.dynamics import PARAMETER_NAMES, WingModel
from flapocp.ocp.collocation import CollocationScheme, Transcription, as_mx
from flapocp.ocp.compiled import compiled
from flapocp.ocp.interval_rows import decision_columns, local_parameters
from flapocp.ocp.layout import DecisionParameter
from flapocp.ocp.floquet import CollocationGrid, interval_sensitivities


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
    #: ``(Y_N, lam) -> (jac, lam * hess)`` of the bound row (SX, for hand-assembled derivatives)
    bound_derivatives: ca.Function
    #: ``S^-1 Phi S Q_m`` (nx, m): the propagated columns after one period
    phi_columns: ca.MX
    #: the smooth bound ``r ||(P_m Phi_hat Q_m / r)^k||_F^(1/k)``, ``k = 2^SQUARINGS`` (>= the
    #: spectral radius of the projected monodromy; of the whole monodromy when m = nx)
    bound: ca.MX
    #: Q (nx, nx): real modal basis of the start orbit's scaled monodromy
    similarity: np.ndarray
    #: m: the first m columns of Q are propagated
    modes: int
    #: :func:`variational_interval` of this grid and m (reused for the derivatives)
    interval: ca.Function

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
    and one scalar row, the matrix-power bound ``r ||(B0 / r)^k||_F^(1/k) <= r``, ``k = 2^SQUARINGS
    = 16`` (:func:`projected_bound`, normalised repeated squaring).
    ``rho(B) <= ||B^k||^(1/k)``: with m = nx (``B0 = Q^-1 Phi_hat Q``) the row *guarantees*
    ``rho(Phi) <= r``, conservative by at most ``(kappa sqrt(n_dom))^(1/k)`` (2.2 % for a
    normal complex pair at k = 16 unless ``leading`` = 2 removes it, :func:`matrix_power_bound`; ``kappa`` the eigenvector condition number in the ``Q`` basis, near 1
    near the start orbit). With m < nx, ``B0``'s eigenvalues are the dominant multipliers to
    first order in the change of ``Phi`` since the start orbit (``P_m (Phi_0 + E) Q_m =
    Lambda_m + P_m E Q_m``, the first-order eigenvalue perturbation): exact at the start, not a
    guarantee elsewhere; ``pipeline.solve`` therefore re-solves with ``Q`` from the optimum
    until the collocation's spectral radius agrees, and the CVODES check decides success.

    Cost (bird-scale flexible wing, nx = 12, N = 40, Radau 3, measured): m = nx gives
    N (d + 1) nx^2 = 23,040 variational unknowns on top of the orbit NLP's 2,400 and 2.8 s per
    IPOPT iteration, nearly all in MUMPS (each interval's 576 sensitivities couple to 144 at
    each interval boundary: dense fronts of ~1,000); m = 5 (the soft wing) gives 9,600 unknowns
    and 0.29 s per iteration (48 iterations, 14 s, ``bird_scale_soft_stable_max_efficiency``).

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
        bound_derivatives=derivatives,
        phi_columns=ca.reshape(y_last, nx, m),
        bound=max_radius * ca.exp(exponent),
        similarity=q,
        modes=m,
        interval=interval,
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


def stability_derivatives(
    model: WingModel,
    transcription: Transcription,
    decisions: tuple[DecisionParameter, ...],
    stability: "SpectralRadiusRows",
    v_orbit: ca.MX,
    g_orbit: ca.MX,
    p_nlp: ca.MX,
    orbit_derivatives: dict[str, ca.Function],
    compile_code: bool = False,
) -> dict[str, ca.Function]:
    """``jac_g`` and ``hess_lag`` of the NLP with the spectral-radius rows, assembled by hand.

    The orbit part (objective, collocation, copies, metric rows) comes from ``orbit_derivatives``
    (``ocp.derivatives.assembled_derivatives`` of the NLP without these rows).
    The variational rows' Jacobian and Lagrangian Hessian come from one SX Function of one
    interval's *NLP unknowns* ``[Xc_k, u_k, Z_k, Y_{k+1}]`` (and ``Y_k``, which enters linearly)
    with dense-by-structure SX derivatives, mapped over the N intervals; their nonzeros are
    placed into the global sparse matrices by a constant permutation. The bound row's gradient
    and Hessian are an SX Function of ``Y_N``. Measured on the flagship at N = 10: CasADi's
    own derivatives of the same rows took 12.9 s to generate and 0.52 s per Hessian; these
    take well under a second and about a millisecond per interval. ``compile_code``: the
    interval Functions are compiled (``ocp.compiled``).
    """
    layout = transcription.layout
    n, d, nx = layout.intervals, layout.degree, layout.state_count
    size, n_dec = nx * stability.modes, len(decisions)
    n_orbit, n_extra = v_orbit.numel(), stability.unknowns.numel()
    n_v, rows_orbit = n_orbit + n_extra, g_orbit.numel()
    block = (d + 1) * size  # variational rows and unknowns per interval
    # --- one interval, in the NLP's own unknowns
    xc, u = ca.SX.sym("xc", nx * d), ca.SX.sym("u", n_dec)
    z, y_next, y = ca.SX.sym("z", d * size), ca.SX.sym("y_next", size), ca.SX.sym("y", size)
    p_sym, tau0, lam = ca.SX.sym("p", len(PARAMETER_NAMES)), ca.SX.sym("tau0"), ca.SX.sym("lam", block)
    p_local, period = local_parameters(p_sym, u, decisions)
    residual = stability.interval(xc, p_local, period, tau0, y, z, y_next)
    local = ca.vertcat(xc, u, z, y_next)
    jac_local = ca.jacobian(residual, ca.vertcat(local, y))
    hess_local = ca.hessian(ca.dot(lam, residual), local)[0]
    jac_fn = ca.Function("variational_jacobian", [local, y, p_sym, tau0], [jac_local])
    hess_fn = ca.Function("variational_hessian", [local, p_sym, tau0, lam], [hess_local])
    if compile_code:
        jac_fn, hess_fn = compiled(jac_fn), compiled(hess_fn)
    # global indices of each interval's local unknowns
    var_offset = n_orbit
    index = []
    for k in range(n):
        base = k * layout.block
        cols = list(range(base + nx, base + nx * (d + 1)))
        cols += decision_columns(transcription, decisions, k)
        cols += list(range(var_offset + k * block, var_offset + (k + 1) * block))
        y_cols = list(range(var_offset + (k - 1) * block + d * size, var_offset + k * block)) if k else [None] * size
        index.append(cols + y_cols)

    def scatter(sparsity: ca.Sparsity, nrow: int, rows_of) -> tuple[ca.Sparsity, list[int]]:
        """Triplets and permutation that place the N local blocks' nonzeros globally."""
        local_rows, local_cols = sparsity.get_triplet()
        rows, cols, source = [], [], []
        for k in range(n):
            for t, (i, j) in enumerate(zip(local_rows, local_cols)):
                col = index[k][j]
                row = rows_of(k, i)
                if col is None or row is None:
                    continue
                rows.append(row)
                cols.append(col)
                source.append(k * sparsity.nnz() + t)
        global_sp, mapping = ca.Sparsity.triplet(nrow, n_v, rows, cols, False)
        # mapping[nz] = the triplet stored at global nonzero nz (no duplicates: every local
        # unknown and row belongs to one interval)
        return global_sp, np.array(source, dtype=int)[np.array(mapping, dtype=int)].tolist()

    jac_sp, jac_perm = scatter(jac_local.sparsity(), n * block, lambda k, i: k * block + i)
    hess_sp, hess_perm = scatter(hess_local.sparsity(), n_v, lambda k, i: index[k][i])
    # --- the bound row: SX derivatives in Y_N (the last nx m variational unknowns), row last
    bound_fn = stability.bound_derivatives
    first_col = n_v - size
    y_cols = list(range(first_col, n_v))
    grad_sp = ca.Sparsity.triplet(1, n_v, [0] * size, y_cols)
    hb_rows, hb_cols = np.meshgrid(y_cols, y_cols, indexing="ij")
    hb_sp = ca.Sparsity.triplet(n_v, n_v, hb_rows.ravel(order="F").tolist(), hb_cols.ravel(order="F").tolist())

    # --- the MX Functions
    v = ca.MX.sym("x", n_v)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", rows_orbit + stability.rows.numel())
    blocks = ca.reshape(v[n_orbit : n_orbit + n * block], block, n)
    local_in = ca.vertcat(
        ca.reshape(v[:layout.size], layout.block, n)[nx : nx * (d + 1), :],
        ca.reshape(v[layout.size : n_orbit], n_dec, n) if n_dec else ca.MX(0, n),
        blocks,
    )
    y_in = ca.horzcat(ca.DM(stability.similarity[:, : stability.modes].ravel(order="F")), blocks[d * size :, :-1])
    tau_starts = ca.DM(np.arange(n).reshape(1, -1) / n)
    lam_var = ca.reshape(lam_g[rows_orbit : rows_orbit + n * block], block, n)
    p_all = ca.repmat(p_nlp, 1, n)
    jac_all = jac_fn.map(n)(local_in, y_in, p_all, tau_starts)
    hess_all = hess_fn.map(n)(local_in, p_all, tau_starts, lam_var)
    grad_bound = bound_fn(v[first_col:], 0)[0]
    hess_bound = bound_fn(v[first_col:], lam_g[-1])[1]
    # the orbit rows once: the orbit jac_g's own g output (substituting g_orbit again would
    # evaluate the mapped collocation residuals twice per call)
    g_orbit_v, jac_orbit = orbit_derivatives["jac_g"](v[:n_orbit], p_nlp)
    g_expr = ca.vertcat(g_orbit_v, ca.substitute(stability.rows, ca.vertcat(v_orbit, stability.unknowns), v))
    jac = ca.vertcat(
        ca.horzcat(jac_orbit, ca.MX(rows_orbit, n_extra)),
        ca.MX(jac_sp, jac_all.nz[jac_perm]),
        ca.MX(grad_sp, ca.vec(ca.densify(grad_bound))),
    )
    hess = (
        ca.diagcat(orbit_derivatives["hess_lag"](v[:n_orbit], p_nlp, lam_f, lam_g[:rows_orbit]), ca.MX(n_extra, n_extra))
        + ca.MX(hess_sp, hess_all.nz[hess_perm])
        + ca.MX(hb_sp, ca.vec(ca.densify(hess_bound)))
    )
    return {
        "jac_g": ca.Function("nlp_jac_g", [v, p_nlp], [g_expr, jac], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function(
            "nlp_hess_l", [v, p_nlp, lam_f, lam_g], [ca.triu(hess)], ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]
        ),
    }
