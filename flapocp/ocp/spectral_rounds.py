"""Solve rounds of a ``spectral_radius: {max: r}`` constraint (docs/theory.md §8).

The NLP is first solved *without* the spectral-radius rows: if that optimum's spectral radius is
<= r the constraint is inactive and the point is a local optimum of the constrained problem too
(the flagship: radius 0.019, no extra cost). Otherwise the rows
(``stability_constraint.spectral_radius_rows``) are added with ``Q`` and the dominant modes of that
optimum, started there (with that optimum's multipliers, the new rows' zero, at the barrier of
``FIRST_ROUND_OPTIONS``), and re-solved with ``Q`` refreshed up to ``SPECTRAL_ROUNDS`` times
while the collocation's radius exceeds r, or while the rows' bound is active but the radius ends
more than ``REFRESH_RTOL`` below r (the stale ``Q``'s estimate, not the physics, then set the
answer; a refresh that fails is discarded). A refreshed round starts from the last optimum,
primal only (``SPECTRAL_ROUND_OPTIONS``), or primal-dual (``WARM_ROUND_OPTIONS``, the variational
rows' multipliers carried to the new ``Q``) when that optimum's radius is within ``WARM_GAP`` of r.
``ocp.verify`` then asks CVODES to confirm the bound.
"""

from __future__ import annotations

import numpy as np

from flapocp.ocp.floquet import monodromy_from_collocation
from flapocp.ocp.ipopt import IpoptOutcome, run_ipopt
from flapocp.ocp.nlp import build_nlp
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.ocp.stability_constraint import DEFAULT_MODES, dominant_modes, modal_similarity
from flapocp.ocp.verify import STABILITY_CHECK_RTOL
from flapocp.spec import Problem

#: Floquet modes propagated inside the NLP for a spectral-radius constraint (the start orbit's
#: dominant ones, complex pairs whole; ``stability_constraint.spectral_radius_rows``), and how many
#: solves with ``Q`` refreshed from the last optimum at most.
SPECTRAL_MODES = DEFAULT_MODES
SPECTRAL_ROUNDS = 4
#: IPOPT options of a round with the rows, under the problem file's ``solver.ipopt`` (which wins).
#: The round starts (primal only) from the optimum without the rows, where Young's modulus and the
#: frequency sit on bounds: IPOPT's default barrier (0.1) and bound push (0.01 of the range) send
#: it far off first. A smaller barrier alone cuts iterations but not time: its KKT matrices are
#: worse scaled and some factorizations delay ~14,000 pivots (3e9 instead of 6e8 flops); MUMPS'
#: rigorous row/column scaling (``mumps_scaling`` 8) removes those. Measured on
#: bird_scale_soft_stable_max_efficiency (one BLAS thread; MUMPS' own flop counts; the same
#: optimum to 3e-7 in each): defaults 43 iterations, 67 factorizations, 41 GFlop; mu_init 1e-3
#: 27 / 45 / 31; mu_init 3e-4 with push 1e-4 22 / 45 / 41; the same with mumps_scaling 8 26 / 32
#: / 17 (kept); mumps_scaling 8 alone 46 / 66 / 38; mu_init 1e-3 with mumps_pivtol 1e-8 76 /
#: 831 / 627; mu_init 1e-4 with push 1e-6 200 iterations.
SPECTRAL_ROUND_OPTIONS = {"mu_init": 3e-4, "bound_push": 1e-4, "bound_frac": 1e-4, "mumps_scaling": 8}
#: The first round's (the rows added to the optimum without them): started primal-dual, the
#: optimum's multipliers and zero for the new rows (``run_ipopt``'s warm-start pushes of 1e-9),
#: at this barrier. Measured, iterations of that round on pigeon_free_flight_stable_min_cost at
#: r = 0.999 / 0.998 / 1.0 and bird_scale_soft_stable_max_efficiency: primal at
#: SPECTRAL_ROUND_OPTIONS 57 / 56 / 38 / 26; primal-dual at mu_init 1e-3 43 / 39 / 35 / 30,
#: 3e-4 38 / 40 / 44 / 32, 1e-4 25 / 32 / 20 / 21 - but at r = 0.998 to another local optimum
#: of the round (scaled objective 0.29246 instead of 0.28551; the answer 8e-5 worse after the
#: rounds); every other cell the primal round's optimum (the answers to 2e-13). On the pigeon at
#: r = 0.999 also: primal at mu_init 1e-4 80, primal-dual at 3e-5 33, at 1e-6 48. Larger barriers
#: (the same four cells, primal-dual): 1.5e-3 40 / - / - / -, 2e-3 26 / 32 / 22 / 26 (kept; 23 at
#: 0.999 with the variational derivatives' round-off of ``stability_constraint``'s cse), 5e-3
#: 38 / 29 / 26 / -, each to the 1e-3 round's optimum (final answers to 2e-14); 3e-3 (27 / 26 /
#: 23) and 4e-3 (29 at 0.999) end one barrier step earlier (mu 3e-9 instead of IPOPT's floor
#: tol / 11), at a point ~1e-8 off, which the later rounds carry to the answer (1e-9 to 1e-8).
#: Three more cells, the pigeon at r = 0.995 / 0.99 and the soft wing at 0.975: 2e-3 75 / 41 / 30,
#: 1e-3 53 / 67 / 34 (the same answers to 3e-12): the path is sensitive (the variational
#: derivatives' round-off alone moved 26 to 23), 2e-3 wins 6 of the 7 cells, 249 iterations to 301.
FIRST_ROUND_OPTIONS = {"mu_init": 2e-3, "mumps_scaling": 8}
#: A refreshed round whose start (the last optimum) has a radius within this fraction of r
#: (either side) starts primal-dual at ``run_ipopt``'s warm-start barrier (1e-8), the variational
#: rows' multipliers carried to the new ``Q`` (:func:`carried_multipliers`); farther, the optimum
#: moves too much for its multipliers, and the round starts primal at SPECTRAL_ROUND_OPTIONS. Measured
#: (iterations; primal / primal-dual): pigeon_free_flight_stable_min_cost from radius 0.99434
#: (gap 5.7e-3) 18 / 25 (21-34 at mu_init 3e-4 to 1e-6), from 0.99854 (gap 4.6e-4) 11 / 5;
#: bird_scale_soft_stable_max_efficiency (r = 0.98) from 0.97855 (gap 1.5e-3) 12 / 4, from
#: 0.98003 12 / 3. The multipliers as they are, not carried (Q's columns change by an O(1) R:
#: the eigenvectors' phases), took 146 iterations instead of 25.
WARM_GAP = 2e-3
WARM_ROUND_OPTIONS = {"mumps_scaling": 8}
#: An active bound row whose optimum's radius is more than this fraction below r is re-solved with
#: ``Q`` from that optimum. The first round's ``Q`` comes from the optimum without the rows, and the
#: rows' radius is a first-order estimate about it: measured on the pigeon whose tail area is free
#: (problems/pigeon_free_flight_stable_min_cost.yaml, r = 0.999) the rounds ended at 0.99434,
#: 0.99854, 0.99898 (cost of transport 0.0808 after the first, 0.0765 after the third); on
#: bird_scale_soft_stable_max_efficiency (r = 0.98) at 0.97855 and 0.98003 (12 iterations each
#: primal, 4 and 3 primal-dual: ``WARM_GAP``).
REFRESH_RTOL = 1e-4
#: |multiplier| of the bound row above which it counts as active (IPOPT's scaled row)
ACTIVE_MULTIPLIER = 1e-8


def round_options(problem: Problem, options: dict | None = None) -> dict:
    """``options`` (default :data:`SPECTRAL_ROUND_OPTIONS`) less those the problem file sets itself."""
    own = dict(problem.solver.ipopt)
    chosen = SPECTRAL_ROUND_OPTIONS if options is None else options
    return {key: value for key, value in chosen.items() if key not in own}


def spectral_rounds(
    nlp: PeriodicNLP,
    outcome: IpoptOutcome,
    parameters: np.ndarray,
    limit: float,
    references: dict[str, float],
    built: Problem,
) -> tuple[PeriodicNLP, IpoptOutcome, int]:
    """The last NLP, its outcome and how many NLPs were built, from an optimum without the rows.

    ``built`` is the problem ``nlp`` was built for (``nlp.problem`` may be a rebound of it): the
    NLPs with the rows are built for it too and rebound, so that ``v`` keeps its layout.
    """
    model, problem = nlp.model, nlp.problem
    scale = nlp.transcription.state_scale
    rounds = 0
    while outcome.success and rounds < SPECTRAL_ROUNDS:
        # the collocation's spectral radius at the last optimum; above the bound: (re)solve with
        # the spectral-radius rows, Q and the propagated modes from that optimum (m < nx modes
        # bound the multipliers to first order in the change of Phi since the start: repeat)
        p_opt = nlp.full_parameters(outcome.v, parameters)
        w_opt = nlp.layout.orbit_part(outcome.v)
        period = 1.0 / p_opt[model.parameters.index("kinematics.frequency")]
        phi = monodromy_from_collocation(model.ode, nlp.transcription, w_opt, p_opt, period)
        radius = float(np.max(np.abs(np.linalg.eigvals(phi)), initial=0.0))
        if radius <= limit * (1 + STABILITY_CHECK_RTOL) and not _below_active_bound(nlp, outcome, radius, limit):
            break
        phi_hat = phi / scale[:, None] * scale[None, :]
        previous = nlp
        nlp = build_nlp(
            built, model, free=True, metric_scale=references, state_scale=scale,
            similarity=modal_similarity(phi_hat), modes=dominant_modes(phi_hat, SPECTRAL_MODES),
            leading=dominant_modes(phi_hat, 1),
        ).rebound(problem)
        variational = nlp.stability_rows.initial_unknowns(model.ode, nlp.transcription, w_opt, p_opt, period)
        start = np.concatenate([previous.layout.without_variational(outcome.v), variational])
        found = _round(previous, nlp, outcome, start, parameters, 1 - radius / limit)
        rounds += 1
        if not found.success and previous.stability_rows is not None and radius <= limit * (1 + STABILITY_CHECK_RTOL):
            # a refresh that fails: the last round's optimum meets the bound, keep it
            return previous, outcome, rounds
        outcome = found
    return nlp, outcome, rounds


def _below_active_bound(nlp: PeriodicNLP, outcome: IpoptOutcome, radius: float, limit: float) -> bool:
    """Whether ``nlp`` has the rows, their bound is active at ``outcome`` and the collocation's
    radius sits more than :data:`REFRESH_RTOL` below ``limit`` (the bound row is the last row)."""
    if nlp.stability_rows is None or not outcome.lam_g.size:
        return False
    return abs(float(outcome.lam_g[-1])) > ACTIVE_MULTIPLIER and radius < limit * (1 - REFRESH_RTOL)


def _round(
    previous: PeriodicNLP, nlp: PeriodicNLP, outcome: IpoptOutcome, start: np.ndarray, parameters: np.ndarray,
    gap: float,
) -> IpoptOutcome:
    """IPOPT on the round's ``nlp`` from ``start``: primal-dual from ``previous``'s ``outcome``
    (the first round; a refreshed one within :data:`WARM_GAP`) or primal only."""
    problem, rows = nlp.problem, nlp.stability_rows
    new_rows, new_unknowns = nlp.constraints.numel() - outcome.lam_g.size, nlp.v.numel() - outcome.lam_x.size
    lam_x = np.concatenate([outcome.lam_x, np.zeros(max(new_unknowns, 0))])
    if previous.stability_rows is None and (new_rows, new_unknowns) == (rows.rows.numel(), rows.unknowns.numel()):
        lam_g = np.concatenate([outcome.lam_g, np.zeros(new_rows)])
        return run_ipopt(nlp, start, parameters, lam_g, lam_x, overrides=round_options(problem, FIRST_ROUND_OPTIONS))
    if previous.stability_rows is not None and abs(gap) <= WARM_GAP and (new_rows, new_unknowns) == (0, 0) \
            and rows.modes == previous.stability_rows.modes:
        lam_g = carried_multipliers(previous, nlp, outcome.lam_g)
        return run_ipopt(nlp, start, parameters, lam_g, lam_x, overrides=round_options(problem, WARM_ROUND_OPTIONS))
    return run_ipopt(nlp, start, parameters, overrides=round_options(problem))


def carried_multipliers(previous: PeriodicNLP, nlp: PeriodicNLP, lam_g: np.ndarray) -> np.ndarray:
    """``previous``'s multipliers with its variational rows' carried to ``nlp``'s basis.

    The variational rows are linear in the propagated columns: with ``Q_m' = Q_m R`` (``R = P_m
    Q_m'``, exact for m = nx) the new unknowns are the old ones times ``R`` and the Lagrangian's
    ``tr(Lambda^T r(Y))`` is unchanged with ``Lambda' = Lambda R^-T``, block by block (each an
    nx x m column-major matrix). The other rows (and the bound row, last) keep theirs.
    """
    old, new = previous.stability_rows, nlp.stability_rows
    nx, m = old.similarity.shape[0], old.modes
    r = np.linalg.inv(old.similarity)[:m] @ new.similarity[:, :m]
    count = old.equations.numel()
    first = lam_g.size - 1 - count
    blocks = lam_g[first : first + count].reshape(-1, m, nx)  # [block, column, state]
    carried = lam_g.copy()
    carried[first : first + count] = np.einsum("bci,cd->bdi", blocks, np.linalg.inv(r).T).reshape(-1)
    return carried
