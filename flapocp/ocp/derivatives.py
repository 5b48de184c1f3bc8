"""Sparse NLP derivatives assembled from one interval's SX derivatives.

CasADi differentiates ``interval.map(N)`` inside an MX graph by seeding the whole map: the
Jacobian needs as many directional sweeps over all N intervals as the colouring of the global
banded pattern has colours (~100 on the flagship), so it cost 18 ms and the Lagrangian Hessian
19 ms per call at N = 40 - two thirds of IPOPT's time. Differentiating the interval's SX
Function once, symbolically, and mapping its Jacobian and Hessian (each a few times one
interval's cost) gives the same matrices at a fraction of the cost; a constant 0/1 matrix
places (and, where two local unknowns are one global unknown, sums) their nonzeros into the
global sparse matrices. Rows outside the interval blocks (parameter-copy chain, metric rows,
the objective) are few and touch few unknowns: they keep CasADi's MX derivatives.

The result is a pair of Functions for ``nlpsol``'s ``jac_g`` and ``hess_lag`` options; a test
compares both with CasADi's own derivatives of the same NLP. With ``compile_code``
(``solver.compile``) the interval Jacobian and Hessian are compiled C from the disk cache of
``ocp.compiled`` instead of CasADi's virtual machine: the same matrices up to round-off. With
``threads`` > 1 (``solver.threads``) their maps over the intervals run on that many threads
(CasADi's thread map: each thread a contiguous share of the intervals, the same matrices bit for bit).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from flapocp.ocp.compiled import compiled
from flapocp.ocp.function_cache import cached, content_key


@dataclass(frozen=True)
class IntervalRows:
    """``N`` row blocks ``r_k = F(v[index[k]], p, c_k)``: the first rows of an NLP's g, in k order.

    ``index[k][j]`` is the position in ``v`` of the interval's local unknown ``j``, or ``None``
    for an input that is a constant zero (for example ``Z_{-1}``).
    """

    #: SX Function ``(z, p, c) -> r``: local unknowns, NLP parameters, per-interval constants
    function: ca.Function
    index: tuple[tuple[int | None, ...], ...]
    #: per-interval constants, one column per interval
    constants: np.ndarray

    @property
    def intervals(self) -> int:
        """Number of blocks."""
        return len(self.index)

    @property
    def rows_per_interval(self) -> int:
        """Rows of one block."""
        return self.function.size1_out(0)


def interval_inputs(blocks: IntervalRows, v: ca.MX) -> ca.MX:
    """The local unknowns of every interval as columns (``None`` entries are zeros)."""
    padded = ca.vertcat(v, ca.MX.zeros(1))
    zero = v.numel()
    flat = [zero if i is None else i for cols in blocks.index for i in cols]
    local = blocks.function.size1_in(0)
    return ca.reshape(padded[flat], local, blocks.intervals)


def placement(
    local: ca.Sparsity, blocks: IntervalRows, shape: tuple[int, int], row_of, col_of
) -> tuple[ca.Sparsity, ca.DM]:
    """Global sparsity and the 0/1 matrix from the mapped local nonzeros to its nonzeros.

    ``row_of(k, i)`` / ``col_of(k, j)`` give the global row / column of interval k's local
    row i / column j as integer arrays over all local nonzeros (-1: a constant, dropped).
    """
    local_rows, local_cols = (np.array(a, dtype=int) for a in local.get_triplet())
    nnz, n = local.nnz(), blocks.intervals
    rows = np.concatenate([row_of(k, local_rows) for k in range(n)]) if nnz else np.zeros(0, int)
    cols = np.concatenate([col_of(k, local_cols) for k in range(n)]) if nnz else np.zeros(0, int)
    source = np.arange(n * nnz)
    keep = (rows >= 0) & (cols >= 0)
    rows, cols, source = rows[keep], cols[keep], source[keep]
    pattern, mapping = ca.Sparsity.triplet(shape[0], shape[1], rows.tolist(), cols.tolist(), True)
    # mapping[t]: the global nonzero of triplet t (duplicates share one and are summed)
    target = np.array(mapping, dtype=int).ravel()
    gather = ca.DM(ca.Sparsity.triplet(pattern.nnz(), n * nnz, target.tolist(), source.tolist()), 1.0)
    return pattern, gather


def place(values: ca.MX, pattern: ca.Sparsity, gather: ca.DM) -> ca.MX:
    """The MX matrix of ``pattern`` whose nonzeros are ``gather @ nonzeros(values)``."""
    if pattern.nnz() == 0:
        return ca.MX(pattern)
    # vec: the nonzeros of a one-row block come as a row
    return ca.MX(pattern, ca.mtimes(gather, ca.vec(values.nz[:])))


def family_derivatives(
    blocks: IntervalRows, n_v: int, compile_code: bool = False
) -> tuple[ca.Function, ca.Function, tuple, tuple]:
    """One family's interval Jacobian and Hessian Functions and their global placements.

    With ``compile_code`` both Functions are compiled libraries (``ocp.compiled.compiled``;
    the VM Functions if that is not possible).
    """
    jac_fn, hess_fn = interval_derivatives(blocks.function, compile_code)
    rows_per = blocks.rows_per_interval
    count = blocks.intervals * rows_per
    index = np.array([[-1 if i is None else i for i in cols] for cols in blocks.index], dtype=int)
    jac_placement = placement(
        jac_fn.sparsity_out(0), blocks, (count, n_v), lambda k, i: k * rows_per + i, lambda k, j: index[k][j]
    )
    hess_placement = placement(
        hess_fn.sparsity_out(0), blocks, (n_v, n_v), lambda k, i: index[k][i], lambda k, j: index[k][j]
    )
    return jac_fn, hess_fn, jac_placement, hess_placement


#: Interval Jacobian and Hessian Functions (VM) already built in this process, by the interval
#: Function's content (``function_cache``): each spectral-radius round (``ocp.spectral_rounds``)
#: rebuilds its NLP for a new ``Q``, which only changes the families' constants, not their
#: Functions. Measured on pigeon_free_flight_stable_min_cost: 0.45 of each round's 0.53 s build
#: went into these symbolic derivatives (0.23 s the SX Hessians, 0.17 s their Functions).
#: (``compile_code`` keeps its own per-process cache of loaded libraries, ``ocp.compiled``.)
_derivative_cache: dict[str, tuple[ca.Function, ca.Function]] = {}


def interval_derivatives(function: ca.Function, compile_code: bool = False) -> tuple[ca.Function, ca.Function]:
    """``(z, p, c) -> d r / d z`` and ``(z, p, c, lam) -> Hessian of lam . r`` of an interval
    Function ``(z, p, c) -> r`` (SX; compiled with ``compile_code``), built once per process."""
    def build() -> tuple[ca.Function, ca.Function]:
        z = ca.SX.sym("z", function.size1_in(0))
        p_sx = ca.SX.sym("p", function.size1_in(1))
        c = ca.SX.sym("c", function.size1_in(2))
        lam = ca.SX.sym("lam", function.size1_out(0))
        residual = function(z, p_sx, c)
        return (ca.Function("interval_jacobian", [z, p_sx, c], [ca.jacobian(residual, z)]),
                ca.Function("interval_hessian", [z, p_sx, c, lam], [ca.hessian(ca.dot(lam, residual), z)[0]]))

    jac_fn, hess_fn = cached(_derivative_cache, content_key(function), build)
    return (compiled(jac_fn), compiled(hess_fn)) if compile_code else (jac_fn, hess_fn)


@dataclass(frozen=True)
class SliceRows:
    """Rows of ``g`` that read one contiguous slice ``v[start : start + width]`` only and bring
    their own SX derivatives: ``function(v_slice, lam) -> (jac (rows x width), lam-weighted
    Hessian (width x width))``, both placed as dense blocks (the spectral-radius bound on
    ``Y_N``, ``ocp.stability_constraint``)."""

    rows: ca.MX
    start: int
    function: ca.Function

    @property
    def width(self) -> int:
        """Length of the slice."""
        return self.function.size1_in(0)


#: A trailing row family of :func:`assembled_derivatives`: interval blocks and their rows, or
#: rows of one slice of ``v``.
Trailing = tuple[IntervalRows, ca.MX] | SliceRows


def assembled_derivatives(
    families: Sequence[tuple[IntervalRows, ca.MX]],
    v: ca.MX,
    p: ca.MX,
    g_other: ca.MX,
    objective: ca.MX,
    compile_code: bool = False,
    trailing: Sequence[Trailing] = (),
    threads: int = 1,
) -> dict[str, ca.Function]:
    """``jac_g`` and ``hess_lag`` Functions for ``nlpsol`` of ``g = [g_1; ...; g_F; g_other;
    trailing]``.

    Each family ``(blocks, g_f)`` is a set of interval blocks and their rows (the mapped
    ``blocks.function``; their derivatives come from that function); ``g_other`` are the
    remaining rows, which with the objective keep CasADi's MX derivatives. They must be
    separate expressions: MX reverse mode through a row selection of ``g`` would still sweep
    the whole map (16 ms per Hessian on the flagship). ``trailing`` are families after
    ``g_other`` (the spectral-radius rows, whose unknowns come last in ``v``): interval
    families, or :class:`SliceRows`. The Hessian sums the families in ``g``'s order.
    ``compile_code``: the interval derivatives are compiled (:func:`family_derivatives`);
    ``threads``: their maps run on that many threads (:func:`mapped`).
    """
    n_v = v.numel()
    segments: list[Trailing | None] = [*families, None, *trailing]  # None: g_other
    counts = [g_other.numel() if seg is None else _rows_of(seg).numel() for seg in segments]
    for seg, count in zip(segments, counts):
        if isinstance(seg, tuple) and seg[0].intervals * seg[0].rows_per_interval != count:
            raise ValueError(f"a family has {count} rows, its interval blocks {seg[0].intervals * seg[0].rows_per_interval}")
    x = ca.MX.sym("x", n_v)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", sum(counts))
    values = ca.substitute([g_other if seg is None else _rows_of(seg) for seg in segments] + [objective], [v], [x])
    jac_parts, hess, first = [], ca.MX(n_v, n_v), 0
    for seg, count, g_seg in zip(segments, counts, values):
        lam = lam_g[first : first + count]
        if seg is None:
            jac, hess_seg = ca.jacobian(g_seg, x), ca.hessian(lam_f * values[-1] + ca.dot(lam, g_seg), x)[0]
        elif isinstance(seg, SliceRows):
            jac, hess_seg = _slice_derivatives(seg, x, lam)
        else:
            jac, hess_seg = placed_derivatives(seg[0], mapped_inputs(seg[0], x, p), lam, n_v, compile_code, threads)
        jac_parts.append(jac)
        hess = hess + hess_seg
        first += count
    return {
        "jac_g": ca.Function("nlp_jac_g", [x, p], [ca.vertcat(*values[:-1]), ca.vertcat(*jac_parts)],
                             ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function(
            "nlp_hess_l", [x, p, lam_f, lam_g], [ca.triu(hess)], ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]
        ),
    }


def _rows_of(segment: Trailing) -> ca.MX:
    """The rows (MX) of a family or slice rows."""
    return segment.rows if isinstance(segment, SliceRows) else segment[1]


def mapped_inputs(blocks: IntervalRows, x: ca.MX, p: ca.MX) -> tuple[ca.MX, ca.MX, ca.DM]:
    """A family's mapped inputs at ``x``: local unknowns per interval, ``p`` repeated, its constants."""
    return interval_inputs(blocks, x), ca.repmat(p, 1, blocks.intervals), ca.DM(blocks.constants)


def mapped(function: ca.Function, count: int, threads: int = 1) -> ca.Function:
    """``function`` mapped over ``count`` columns, serially or on ``threads`` threads."""
    return function.map(count) if threads <= 1 else function.map(count, "thread", min(threads, count))


def placed_derivatives(
    blocks: IntervalRows, inputs: tuple[ca.MX, ca.MX, ca.DM], lam: ca.MX, n_v: int, compile_code: bool = False,
    threads: int = 1,
) -> tuple[ca.MX, ca.MX]:
    """A family's Jacobian rows and ``lam``-weighted Hessian in the NLP's unknowns, from its
    :func:`mapped_inputs` (interval derivatives: :func:`family_derivatives`; maps: :func:`mapped`)."""
    jac_fn, hess_fn, (jac_pattern, jac_gather), (hess_pattern, hess_gather) = family_derivatives(
        blocks, n_v, compile_code
    )
    jac = place(mapped(jac_fn, blocks.intervals, threads)(*inputs), jac_pattern, jac_gather)
    lam_blocks = ca.reshape(lam, blocks.rows_per_interval, blocks.intervals)
    return jac, place(mapped(hess_fn, blocks.intervals, threads)(*inputs, lam_blocks), hess_pattern, hess_gather)


def _slice_derivatives(rows: SliceRows, x: ca.MX, lam: ca.MX) -> tuple[ca.MX, ca.MX]:
    """Slice rows' Jacobian rows and ``lam``-weighted Hessian at ``x``, as dense blocks."""
    n_v, count, width = x.numel(), rows.rows.numel(), rows.width
    cols = np.arange(rows.start, rows.start + width)
    x_slice = x[rows.start : rows.start + width]
    # column-major triplets: the order of vec(densify(...)) of the dense blocks
    jac_sp = ca.Sparsity.triplet(count, n_v, np.tile(np.arange(count), width).tolist(), np.repeat(cols, count).tolist())
    hess_rows, hess_cols = np.meshgrid(cols, cols, indexing="ij")
    hess_sp = ca.Sparsity.triplet(
        n_v, n_v, hess_rows.ravel(order="F").tolist(), hess_cols.ravel(order="F").tolist()
    )
    # two calls: the Jacobian at no multiplier (jac_g), the Hessian at lam (hess_lag)
    jac = rows.function(x_slice, ca.MX.zeros(count))[0]
    hess = rows.function(x_slice, lam)[1]
    return ca.MX(jac_sp, ca.vec(ca.densify(jac))), ca.MX(hess_sp, ca.vec(ca.densify(hess)))


def local_index(
    block: int,
    intervals: int,
    layout_block: int,
    state_count: int,
    degree: int,
    quad_count: int,
    parameter_columns: Sequence[int | None],
) -> tuple[int | None, ...]:
    """Global positions of interval ``block``'s local unknowns ``[X_k, Xc_k, X_{k+1}, Z_{k-1},
    Z_k, parameters]`` in a collocation ``w`` followed by per-interval parameter copies."""
    nx, nq = state_count, quad_count
    base = block * layout_block
    nxt = ((block + 1) % intervals) * layout_block
    prev = (block - 1) * layout_block if block else None
    cols: list[int | None] = list(range(base, base + nx * (degree + 1)))  # X_k and Xc_k
    cols += list(range(nxt, nxt + nx))
    z_off = nx * (degree + 1)
    cols += [None] * nq if prev is None else list(range(prev + z_off, prev + z_off + nq))
    cols += list(range(base + z_off, base + z_off + nq))
    cols += list(parameter_columns)
    return tuple(cols)
