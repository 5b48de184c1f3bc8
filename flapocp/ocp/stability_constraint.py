"""The NLP constraint ``spectral_radius: {max: r}`` (docs/theory.md §8).

``spectral_radius_rows`` (the NLP constraint ``spectral_radius: {max: r}``)
    The collocated variational equations of the ``m`` dominant Floquet modes of a start orbit
    (``Y_0 = Q_m``, ``Q = modal_similarity``) as extra unknowns, and one scalar row: the
    matrix-power bound ``||(P_m Phi Q_m / r)^16||_F^(1/16) / 2^(1/32) <= 1`` on the projected
    monodromy. The variational equations are not written here: they are the orbit residual's
    collocation blocks (``collocation.collocation_blocks``) of the linearised rates
    (``collocation.variational_residual``), one SX Function per interval mapped over the
    intervals (banded KKT). With ``m = nx`` a guarantee; with the default ``m = 4``
    (``DEFAULT_MODES``) a first-order estimate that ``ocp.spectral_rounds`` refreshes from each
    optimum and CVODES confirms. Choice: that function's docstring.

:func:`spectral_radius_families` declares these rows as ``ocp.derivatives`` row families
(interval blocks in the NLP's own unknowns, and the bound row with its own derivatives), so
``ocp.derivatives.assembled_derivatives`` places their Jacobian and Lagrangian Hessian like every
other row family's (CasADi's own took 13 s to generate and 0.5 s per Hessian at N = 10).

Cost (bird-scale flexible wing, nx = 12, N = 40, Radau 3, measured): m = nx gives
N (d + 1) nx^2 = 23,040 variational unknowns on top of the orbit NLP's 2,400 and 2.8 s per IPOPT
iteration, nearly all in MUMPS (each interval's 576 sensitivities couple to 144 at each interval
boundary: dense fronts of ~1,000); m = 5 (the soft wing) gives 9,600 unknowns and 0.29 s per
iteration (``problems/bird_scale_soft_stable_max_efficiency.yaml``).

Alternatives measured and rejected:

* Only the interval transition matrices ``A_k`` (``Y_{k+1} = A_k(Xc_k) Y_k``, 4x fewer unknowns)
  with ``A_k`` explicit through a symbolic solve of the ``nx d`` collocation Jacobian: the
  solve's second derivatives give an 8.7M-node SX Hessian per interval (5.8 s to build, 35 ms
  per interval per evaluation, 1.4 s per Hessian at N = 40) against 0.4M nodes, 0.33 s and
  1.1 ms for the collocated variational equations.
* ``Phi`` as an explicit expression of the orbit unknowns (no new unknowns): one row and the
  Lagrangian Hessian then couple every interval (dense, PERFORMANCE.md).
* The squarings lifted into unknowns (``s_i M_i = M_{i-1}^2``, ``||M_i|| = 1``: quadratic rows,
  cheap Hessian): IPOPT stalled (steps of 1e-4) - for a complex dominant pair ``M_i`` rotates
  by ``2^i`` times its angle, so the lifted chain is violently nonlinear although the bound
  itself is smooth. The explicit bound on the m x m projection costs nothing; on the full
  12 x 12 monodromy its dense Hessian costs 0.1 s per evaluation.
* A discrete Lyapunov inequality ``r^2 P - Phi^T P Phi = R R^T`` with Cholesky-factor slacks:
  its slack is rank-deficient exactly when the bound is active (LICQ fails) and ``P`` grows
  like ``1 / (r - rho)`` near the boundary.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from flapocp.ocp.collocation import CollocationScheme, Transcription, as_mx, variational_residual
from flapocp.ocp.derivatives import IntervalRows, SliceRows, Trailing
from flapocp.ocp.floquet import CollocationGrid, interval_sensitivities
from flapocp.ocp.function_cache import cached, content_key
from flapocp.ocp.interval_rows import decision_columns, local_parameters
from flapocp.ocp.layout import DecisionParameter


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
    #: ``(Y_N, lam) -> (jac, lam * hess)`` of the bound row (for hand-assembled derivatives)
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
    #: the variational equations (every row but the last) and the bound row's exponent (the last)
    equations: ca.MX
    exponent: ca.MX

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
    """Residuals of the collocated variational equations on one interval (scaled, SX):
    ``collocation.variational_residual`` with ``m = columns`` (default nx) propagated columns.

    ``(xc (nx d), p, T, tau0, y (nx m), z (d nx m), y_next (nx m)) -> (d + 1) nx m rows``:
    ``sum_r C[r,j] Z_kr - h T J_hat(x_kj) Z_kj`` (``Z_k0 = Y_k``) and ``Y_{k+1} - sum_r D_r Z_kr``,
    ``J_hat = S^-1 J S``, all matrices column-major ``vec``: the orbit residual's collocation
    blocks (``collocation.collocation_blocks``) of the linearised rates.
    """
    m = ode.size1_in(0) if columns is None else columns
    scale = np.asarray(state_scale, dtype=float)
    key = (content_key(ode), scheme.points.tobytes(), scheme.derivative.tobytes(), scheme.continuity.tobytes(),
           intervals, scale.tobytes(), m)
    # Q-free: the same Function in every spectral-radius round
    return cached(_interval_cache, key, lambda: variational_residual(ode, scheme, intervals, scale, m))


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


#: ``(modes, max_radius, squarings, leading) -> (gradient, Hessian)`` SX Functions of
#: :func:`matrix_power_bound` in ``B0``: they do not depend on ``Q``, which each spectral-radius
#: round (``ocp.spectral_rounds``) refreshes. Measured on pigeon_free_flight_stable_min_cost:
#: building them and an SX ``derivatives`` that inlines the 55,000-instruction Hessian took
#: 0.07-0.1 s of each round's build.
_bound_cache: dict[tuple, tuple[ca.Function, ca.Function]] = {}
#: :func:`variational_interval` and the variational family's interval Function of
#: :func:`spectral_radius_families` by content: ``Q`` changes neither (it is a constant input),
#: so a refreshed round reuses them and ``ocp.derivatives``' cached derivatives by identity
#: (pigeon_free_flight_stable_min_cost, 3 rounds: a round's ``build_nlp`` 0.21 -> 0.097 s).
_interval_cache: dict[tuple, ca.Function] = {}
_family_cache: dict[tuple, ca.Function] = {}


def _bound_derivatives_in_b(modes: int, max_radius: float, squarings: int, leading: int) -> tuple[ca.Function, ca.Function]:
    """``B0 -> gradient`` and ``B0 -> Hessian`` of :func:`matrix_power_bound` (built once per process)."""
    def build() -> tuple[ca.Function, ca.Function]:
        explicit = matrix_power_bound(modes, max_radius, squarings, leading)
        b0 = ca.SX.sym("b0", modes * modes)
        return (ca.Function("g", [b0], [ca.gradient(explicit(b0), b0)]),
                ca.Function("h", [b0], [ca.hessian(explicit(b0), b0)[0]]))

    return cached(_bound_cache, (modes, float(max_radius), squarings, leading), build)


def projected_bound(
    nx: int, modes: int, max_radius: float, similarity: np.ndarray, squarings: int = SQUARINGS, leading: int = 1
) -> tuple[ca.Function, ca.Function]:
    """The bound row of the NLP and its derivatives, as Functions of ``Y_N`` (nx x m).

    ``B0 = P_m Y_N`` (m x m, ``P_m`` the first m rows of ``Q^-1``; ``Y_N = S^-1 Phi S Q_m``), the
    row ``log ||(B0/r)^(2^s)||_F / 2^s`` (:func:`matrix_power_bound`). Returns
    ``(Y_N) -> row`` (SX) and ``(Y_N, lam) -> (d row / d Y_N (1 x nx m), lam * Hessian)`` (MX
    calls of the ``Q``-free SX derivatives in ``B0``, :func:`_bound_derivatives_in_b`): the
    Hessian is formed in the m^2 entries of ``B0`` and mapped by the constant ``I (x) P_m``.
    """
    p_m = np.linalg.inv(np.asarray(similarity, dtype=float))[:modes]
    explicit = matrix_power_bound(modes, max_radius, squarings, leading)
    grad_b, hess_b = _bound_derivatives_in_b(modes, max_radius, squarings, leading)
    kron = ca.DM(np.kron(np.eye(modes), p_m))  # vec(P_m Y) = (I (x) P_m) vec(Y)
    y_last = ca.SX.sym("y_last", nx * modes)
    value = ca.Function("spectral_radius_bound", [y_last], [explicit(ca.mtimes(kron, y_last))], ["y_last"], ["exponent"])
    y_mx, lam = ca.MX.sym("y_last", nx * modes), ca.MX.sym("lam")
    b_of_y = ca.mtimes(kron, y_mx)
    derivatives = ca.Function(
        "spectral_radius_bound_derivatives", [y_mx, lam],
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
    """``spectral_radius <= max_radius`` as smooth NLP rows (docs/theory.md §8).

    ``p_intervals`` and ``period`` are what :func:`~flapocp.ocp.collocation.transcribe` got (MX:
    one column, or one per interval: the per-interval parameter copies of ``build_nlp``).
    ``similarity`` is ``Q = modal_similarity(S^-1 Phi S)`` of the start orbit (identity if
    omitted); ``modes`` = m, how many of its leading columns are propagated (default all).
    ``ode`` is the Function ``transcription`` was transcribed from.

    Formulation
    -----------
    (1) The variational equations collocated on the transcription's grid for the m columns
    ``Q_m`` (scaled states), with the sensitivities as unknowns: per interval ``k`` the block
    ``[Z_k1 .. Z_kd, Y_{k+1}]`` (each nx x m; ``Y_0 = Q_m``),
    ``sum_r C[r,j] Z_kr - h T J_hat(x_kj) Z_kj = 0``, ``Y_{k+1} = sum_r D_r Z_kr``: the orbit
    residual's collocation blocks of the linearised rates (:func:`variational_interval`), mapped
    over the N intervals; ``Y_N = S^-1 Phi S Q_m`` with method (a)'s ``Phi`` to round-off;
    every row touches one interval (banded KKT).
    (2) The projected monodromy ``B0 = P_m Y_N`` (m x m, ``P_m`` the first m rows of ``Q^-1``)
    and one scalar row, the matrix-power bound ``r ||(B0 / r)^k||_F^(1/k) <= r``, ``k = 2^SQUARINGS
    = 16`` (:func:`projected_bound`, normalised repeated squaring).
    ``rho(B) <= ||B^k||^(1/k)``: with m = nx (``B0 = Q^-1 Phi_hat Q``) the row *guarantees*
    ``rho(Phi) <= r``, conservative by at most ``(kappa sqrt(n_dom))^(1/k)`` (2.2 % for a
    normal complex pair at k = 16 unless ``leading`` = 2 removes it, :func:`matrix_power_bound`;
    ``kappa`` the eigenvector condition number in the ``Q`` basis, near 1 near the start orbit).
    With m < nx, ``B0``'s eigenvalues are the dominant multipliers to first order in the change
    of ``Phi`` since the start orbit (``P_m (Phi_0 + E) Q_m = Lambda_m + P_m E Q_m``): exact at
    the start, not a guarantee elsewhere; ``ocp.spectral_rounds`` re-solves with ``Q`` from the
    optimum, and the CVODES check decides success. Cost, alternatives: the module docstring.
    """
    layout = transcription.layout
    n, d, nx = layout.intervals, layout.degree, layout.state_count
    if nx == 0:
        raise ValueError("spectral_radius constraint: the model has no states (nothing to bound)")
    m = nx if modes is None else int(modes)
    names = list(state_names) if state_names is not None else [f"state {i + 1}" for i in range(nx)]
    p_intervals, period = _per_interval(as_mx(p_intervals), n), _per_interval(as_mx(period), n)
    q = np.eye(nx) if similarity is None else np.asarray(similarity, dtype=float)
    xc = ca.reshape(transcription.w, layout.block, n)[nx : nx * (d + 1), :]
    size = nx * m
    unknowns = ca.MX.sym("variational", (d + 1) * size * n)
    blocks = ca.reshape(unknowns, (d + 1) * size, n)
    z, y_next = blocks[: d * size, :], blocks[d * size :, :]
    y_prev = ca.horzcat(ca.DM(q[:, :m].ravel(order="F")), y_next[:, :-1])
    interval = variational_interval(ode, transcription.scheme, n, transcription.state_scale, m)
    tau_starts = ca.DM(np.arange(n).reshape(1, -1) / n)
    equations = ca.vec(interval.map(n)(xc, p_intervals, period, tau_starts, y_prev, z, y_next))
    y_last = y_next[:, -1]
    value, derivatives = projected_bound(nx, m, max_radius, q, squarings, leading)
    exponent = value(y_last)
    count = equations.numel()
    return SpectralRadiusRows(
        unknowns=unknowns,
        lower_unknowns=np.full(unknowns.numel(), -np.inf),
        upper_unknowns=np.full(unknowns.numel(), np.inf),
        rows=ca.vertcat(equations, exponent),
        lower=np.concatenate([np.zeros(count), [-np.inf]]),
        upper=np.zeros(count + 1),
        labels=_labels(names, n, d, m, max_radius),
        bound_derivatives=derivatives,
        phi_columns=ca.reshape(y_last, nx, m),
        bound=max_radius * ca.exp(exponent),
        similarity=q,
        modes=m,
        interval=interval,
        equations=equations,
        exponent=exponent,
    )


def _per_interval(value: ca.MX, intervals: int) -> ca.MX:
    """``value`` with one column per interval (one column is repeated)."""
    return ca.repmat(value, 1, intervals) if value.size2() == 1 else value


def _labels(names: Sequence[str], intervals: int, degree: int, modes: int, max_radius: float) -> list[str]:
    """Physics names of the variational rows and the bound row, in their order."""
    pairs = [f"d {a} / d mode column {c + 1}(0)" for c in range(modes) for a in names]  # column-major vec order
    labels = []
    for k in range(intervals):
        for _ in range(degree):
            labels += [f"variational collocation defect, interval {k + 1}, {s}" for s in pairs]
        where = "monodromy" if k == intervals - 1 else f"variational continuity, interval {k + 1}"
        labels += [f"{where}, {s}" for s in pairs]
    labels.append(f"spectral_radius <= {max_radius:g}")
    return labels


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


def spectral_radius_families(
    stability: SpectralRadiusRows,
    transcription: Transcription,
    decisions: Sequence[DecisionParameter],
    offset: int,
) -> tuple[Trailing, Trailing]:
    """The rows of ``stability`` as ``ocp.derivatives`` row families of the NLP, whose unknowns
    ``v = [w; u_0..u_{N-1}; variational]`` have the variational ones from ``offset`` on.

    Returns ``((blocks, equations), bound)``: the variational equations as interval blocks in
    the NLP's own unknowns ``[Xc_k, u_k, Z_k, Y_{k+1}, Y_k]`` (per-interval constants ``[tau_k;
    Y_0 offset]``: ``Y_0 = Q_m`` is a constant, added to the zero that stands for it), and the
    bound row as :class:`~flapocp.ocp.derivatives.SliceRows` of ``Y_N`` with the derivatives
    of :func:`projected_bound` (SX Functions of ``B0`` called from MX). ``ocp.derivatives.assembled_derivatives`` places both (measured
    on the flagship at N = 10: CasADi's own derivatives of the same rows took 12.9 s to generate
    and 0.52 s per Hessian; these well under a second and about a millisecond per interval).
    """
    layout = transcription.layout
    n, d, nx, n_dec = layout.intervals, layout.degree, layout.state_count, len(decisions)
    size = nx * stability.modes
    block = (d + 1) * size  # variational rows and unknowns per interval
    z = ca.SX.sym("z", nx * d + n_dec + block + size)
    cuts = np.cumsum([0, nx * d, n_dec, d * size, size, size])
    xc, u, sens, y_next, y = (z[cuts[i] : cuts[i + 1]] for i in range(5))
    key = (content_key(stability.interval), transcription.parameters.names,
           tuple((decision.index, decision.scale) for decision in decisions), nx, d, size)

    def build() -> ca.Function:  # Q-free (Q is in the constants): one Function for every round
        p_sx, constants = ca.SX.sym("p", len(transcription.parameters)), ca.SX.sym("c", 1 + size)
        p_local, period = local_parameters(p_sx, u, decisions, transcription.parameters)
        residual = stability.interval(xc, p_local, period, constants[0], y + constants[1:], sens, y_next)
        # common subexpressions eliminated: its SX Jacobian and Hessian (ocp.derivatives) then
        # have 91,097 and 258,718 instructions per interval instead of 94,476 and 272,556 (the
        # pigeon, nx = 4, m = 4), 6 % less time per Hessian; the same values to round-off
        return ca.Function("variational_rows", [z, p_sx, constants], [residual], ["z", "p", "c"], ["r"], {"cse": True})

    function = cached(_family_cache, key, build)
    index = []
    for k in range(n):
        cols: list[int | None] = list(range(k * layout.block + nx, k * layout.block + nx * (d + 1)))
        cols += decision_columns(transcription, decisions, k)
        cols += list(range(offset + k * block, offset + (k + 1) * block))
        cols += list(range(offset + k * block - size, offset + k * block)) if k else [None] * size
        index.append(tuple(cols))
    values = np.zeros((1 + size, n))
    values[0] = np.arange(n) / n
    values[1:, 0] = stability.similarity[:, : stability.modes].ravel(order="F")
    bound = SliceRows(stability.exponent, offset + n * block - size, stability.bound_derivatives)
    return (IntervalRows(function, tuple(index), values), stability.equations), bound
