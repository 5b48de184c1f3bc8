"""Derivatives of the explicit-averages NLP (``ocp.explicit``) from one interval's SX derivatives.

That NLP's unknowns are the scaled decisions ``u`` alone. Its objective and cycle-average rows
are small functions ``outer(A, u, p)`` of the cycle averages ``A(u) = sum_k S_k(u)``, the sum of
every interval's share ``S_k`` (an ``IntervalRows`` family mapped over the grid); its first rows
are pointwise interval families (peaks, angle limits), every interval reading the same ``u``.

CasADi's own MX derivatives of this graph seed the whole map: measured on
bird_scale_max_efficiency, its Lagrangian Hessian cost 12.8 ms a call. The chain rule with one
interval's symbolic SX derivatives gives the same matrices at 4.5 ms (the gradient of the
objective stays CasADi's: its reverse mode through the map, 1.0 ms, beat the chain rule's 1.6 ms):

- ``dA/du = sum_k dS_k/du`` (``ocp.derivatives.placement`` sums the intervals' Jacobians);
- the Jacobian of the outer rows ``d outer_g/d(A, u) [dA/du; I]``;
- ``hess L = sum_k hess(mu . S_k) + [dA/du; I]^T hess_(A,u) L_outer [dA/du; I]
  + sum_k hess(lam_k . r_k)``, with ``L_outer = lam_f f + lam_o . g_outer``,
  ``mu = dL_outer/dA`` and ``r_k`` the pointwise blocks (``ocp.derivatives.family_derivatives``).

A test compares every one of them with CasADi's own derivatives of the same NLP.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import casadi as ca
import numpy as np

from flapocp.ocp.derivatives import (
    IntervalRows, family_derivatives, mapped, mapped_inputs, place, placed_derivatives, placement,
)


def explicit_derivatives(
    families: Sequence[IntervalRows],
    shares: IntervalRows,
    outer: ca.Function,
    v: ca.MX,
    p: ca.MX,
    threads: int = 1,
) -> dict[str, ca.Function]:
    """``jac_g`` and ``hess_lag`` Functions for ``nlpsol`` of the NLP
    ``min outer_f(A(v), v, p)`` s.t. ``g = [families; outer_g(A(v), v, p)]``.

    ``shares`` is the family whose rows summed over the intervals are ``A``; ``outer`` maps
    ``(z = [A; v], p)`` to ``(f, g_outer)`` and must be an SX Function (its derivatives are
    taken symbolically once); ``threads``: the interval maps' threads (``ocp.derivatives.mapped``).
    """
    n_v, n_a = v.numel(), shares.rows_per_interval
    n_family_rows = [blocks.intervals * blocks.rows_per_interval for blocks in families]
    n_outer = outer.size1_out(1)
    x = ca.MX.sym("x", n_v)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", sum(n_family_rows) + n_outer)

    # the outer functions of (A, v): value, first and second derivatives, taken once in SX
    z = ca.SX.sym("z", n_a + n_v)
    p_sx = ca.SX.sym("p", p.numel())
    f_sx, g_sx = outer(z, p_sx)
    lf_sx, lo_sx = ca.SX.sym("lam_f"), ca.SX.sym("lam_o", n_outer)
    lagrangian = lf_sx * f_sx + ca.dot(lo_sx, g_sx)
    # the averages the outer functions read (lift, thrust, drag and one power: the other powers'
    # derivatives would cost 13 % of the Hessian for nothing) and, with v, the chain's unknowns
    used = sorted(set(ca.jacobian(ca.vertcat(f_sx, g_sx), z[:n_a]).sparsity().get_col()))
    keep = used + list(range(n_a, n_a + n_v))
    outer_first = ca.Function("outer_first", [z, p_sx], [g_sx, ca.jacobian(g_sx, z)[:, keep]])
    outer_second = ca.Function("outer_second", [z, p_sx, lf_sx, lo_sx],
                               [ca.gradient(lagrangian, z)[used], ca.hessian(lagrangian, z)[0][keep, keep]])

    # the averages, and the Jacobian of the used ones: each interval's share, summed into the same rows
    share_in, share_p, share_c = mapped_inputs(shares, x, p)
    averages = ca.sum2(mapped(shares.function, shares.intervals, threads)(share_in, share_p, share_c))
    z_value = ca.vertcat(averages, x)
    g_outer, jac_outer_g = outer_first(z_value, p)
    chain, share_hessian = ca.MX.eye(n_v), None  # d(A_used, v)/dv
    if used:
        zl, pl, cl = (ca.SX.sym(name, shares.function.size1_in(i)) for i, name in enumerate(("z", "p", "c")))
        used_shares = replace(shares, function=ca.Function(
            "average_share_used", [zl, pl, cl], [shares.function(zl, pl, cl)[used]], ["z", "p", "tau0"], ["r"]))
        share_jac, share_hess, _, share_hessian = family_derivatives(used_shares, n_v)
        index = np.array([[-1 if i is None else i for i in cols] for cols in shares.index], dtype=int)
        jac_pattern, jac_gather = placement(
            share_jac.sparsity_out(0), used_shares, (len(used), n_v), lambda k, i: i, lambda k, j: index[k][j],
        )
        d_averages = place(mapped(share_jac, shares.intervals, threads)(share_in, share_p, share_c), jac_pattern, jac_gather)
        chain = ca.vertcat(ca.densify(d_averages), chain)

    # the pointwise families: stacked Jacobians, Hessians summed into u's block
    jac_parts, hess = [], ca.MX(n_v, n_v)
    g_parts, first = [], 0
    for blocks, count in zip(families, n_family_rows):
        inputs = mapped_inputs(blocks, x, p)
        g_parts.append(ca.vec(mapped(blocks.function, blocks.intervals, threads)(*inputs)))
        jac, hess_family = placed_derivatives(blocks, inputs, lam_g[first : first + count], n_v, threads=threads)
        jac_parts.append(jac)
        hess = hess + hess_family
        first += count
    mu, hess_outer = outer_second(z_value, p, lam_f, lam_g[first:])
    if share_hessian is not None:
        # every interval's share weighted by the same mu = dL_outer/dA
        mu_blocks = ca.repmat(mu, 1, shares.intervals)
        hess = hess + place(mapped(share_hess, shares.intervals, threads)(share_in, share_p, share_c, mu_blocks),
                            *share_hessian)
    hess = hess + ca.mtimes([chain.T, hess_outer, chain])
    g = ca.vertcat(*g_parts, g_outer)
    return {
        "jac_g": ca.Function("nlp_jac_g", [x, p], [g, ca.vertcat(*jac_parts, ca.mtimes(jac_outer_g, chain))],
                             ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [ca.triu(hess)],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }
