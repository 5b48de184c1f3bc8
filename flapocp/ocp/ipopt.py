"""One IPOPT run on a :class:`~flapocp.ocp.periodic_nlp.PeriodicNLP`.

``run_ipopt``: options (defaults, the problem file's ``solver.ipopt``, the caller's), one solve
with IPOPT's C-level output sent to stderr (so ``--json`` keeps stdout clean), its status mapped
to flapocp's ``status`` / ``success``, and the violated constraint rows at the returned point
named in physics terms. The IPOPT Function is built once per NLP and option set.
"""

from __future__ import annotations

import ctypes
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path

import casadi as ca
import numpy as np

from flapocp.ocp.metric_rows import POWER_FLOOR_LABEL
from flapocp.ocp.periodic_nlp import PeriodicNLP
from flapocp.stdio import stdout_to_stderr

#: IPOPT return status -> flapocp status
STATUS_NAMES = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "acceptable",
    "Feasible_Point_Found": "feasible",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "max_iter",
    "Maximum_CpuTime_Exceeded": "max_time",
    "Maximum_WallTime_Exceeded": "max_time",
    "Restoration_Failed": "restoration_failed",
    "Search_Direction_Becomes_Too_Small": "step_too_small",
    "Diverging_Iterates": "diverging",
    "Invalid_Number_Detected": "nan_in_evaluation",
    "Error_In_Step_Computation": "step_failed",
    "User_Requested_Stop": "stopped",
}
SUCCESS_STATUSES = ("optimal", "acceptable", "feasible")

#: Defaults under the problem file's ``solver.ipopt`` options. METIS ordering: with a parameter
#: vector shared by all intervals MUMPS' default (QAMD) left 3.8x the fill of METIS (1.55M vs
#: 0.41M doubles on the flagship, 375 vs 41 ms per iteration); with per-interval copies
#: (ocp.nlp) and the assembled derivatives (ocp.derivatives) METIS still wins: flagship
#: 2.0 s / 48 iterations vs AMD 4.2 s / 87, AMF 3.4 s / 45, PORD 3.5 s / 45, QAMD 4.2 s / 87.
#: (``alpha_for_y: min-dual-infeas`` cut the flagship to 41 iterations but on the 100 perturbed
#: instances of studies.robustness it ended one rigid instance in a local optimum at eta 0.136
#: instead of 0.814, so it is not a default.)
DEFAULT_IPOPT_OPTIONS = {
    "tol": 1e-8,
    "max_iter": 500,
    "print_level": 0,
    "sb": "yes",
    "mumps_pivot_order": 5,
}
#: IPOPT options for a warm start from a previous primal-dual solution.
WARM_START_OPTIONS = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
    "mu_init": 1e-8,
}
#: A constraint row counts as violated above this (scaled residual).
VIOLATION_THRESHOLD = 1e-6
#: The power floor (``metric_rows.add_power_floor_row``) counts as active at an optimum whose
#: floor row is below this multiple of the floor: the solve is then repeated without it.
FLOOR_RELEASE_MARGIN = 1.1


@dataclass(frozen=True)
class IpoptOutcome:
    """What one IPOPT run returned."""

    v: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    #: the constraint rows at ``v`` (scaled)
    g: np.ndarray
    return_status: str
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    objective: float
    #: of ``wall_time_s``: time in CasADi's evaluation of the NLP functions (IPOPT's callbacks)
    function_time_s: float
    #: physics names and scaled residuals of the worst violated rows, worst first
    violations: tuple[tuple[str, float], ...]
    #: the power floor (:func:`without_active_floor`): "" when it did not bind, "released" when
    #: this is the re-solve without it, "binding: ..." when that re-solve failed and this is
    #: the optimum on the floor
    power_floor: str = ""


def solver_for(nlp: PeriodicNLP, options: dict) -> ca.Function:
    """The IPOPT Function of ``nlp`` for ``options`` (built once, cached on the NLP)."""
    key = tuple(sorted(options.items()))
    if key not in nlp.solver_cache:
        prob = {"x": nlp.v, "p": nlp.p_nlp, "f": nlp.objective, "g": nlp.constraints}
        # nlp.derivatives: jac_g / hess_lag assembled from one interval's SX derivatives,
        # 3-6x cheaper than CasADi's own through the mapped intervals (ocp.derivatives)
        opts = {"print_time": False, "ipopt": dict(options), **nlp.derivatives}
        with stdout_to_stderr():
            nlp.solver_cache[key] = ca.nlpsol("flapocp", "ipopt", prob, opts)
        single_blas_thread()
    return nlp.solver_cache[key]


#: CasADi's own OpenBLAS, the one MUMPS calls (shipped as copies, not links: .so, .so.0, .so.0.3)
CASADI_BLAS = "libcasadi-tp-openblas"


def casadi_blas() -> list[ctypes.CDLL]:
    """CasADi's OpenBLAS copies this process has loaded (the IPOPT plugin's, which MUMPS calls,
    once a solver is built); empty before that, where ``/proc/self/maps`` cannot be read, or in
    a CasADi build without one.

    Only loaded files are opened: they are copies, and opening one the plugin did not link
    (``.so`` against the plugin's ``.so.0``) loads a second library whose setting MUMPS never sees.
    """
    try:
        mapped = {line.split()[-1] for line in Path("/proc/self/maps").read_text().splitlines() if "/" in line}
    except OSError:
        return []
    libraries = []
    for path in sorted(Path(ca.__file__).parent.glob(f"{CASADI_BLAS}*")):
        if str(path.resolve()) not in mapped:
            continue
        try:
            library = ctypes.CDLL(str(path))  # a loaded file: the same library, no new copy
        except OSError:
            continue
        if hasattr(library, "openblas_set_num_threads"):
            libraries.append(library)
    return libraries


def single_blas_thread() -> None:
    """One thread for CasADi's OpenBLAS unless ``OPENBLAS_NUM_THREADS`` is set.

    By default it runs one thread per core. On the 2-core machine a second thread bought no wall
    time in a single flagship solve (the same time, twice the CPU, mostly spinning in the kernel)
    and slowed every study whose workers share the cores (a 20-point front on 2 workers 19.4 ->
    16.5 s, the same iterations; the soft stable wing's spectral round ~13 s of system time
    against ~1 s). Only CasADi's copies are set: numpy's BLAS is the user's. Forked workers
    inherit the setting; other processes set it at their first IPOPT build.
    """
    if os.environ.get("OPENBLAS_NUM_THREADS"):
        return
    for library in casadi_blas():
        library.openblas_set_num_threads(1)


def ipopt_options(nlp: PeriodicNLP, overrides: dict | None = None) -> dict:
    """Default options, then the problem file's ``solver.ipopt``, then ``overrides``."""
    options = dict(DEFAULT_IPOPT_OPTIONS)
    options.update(dict(nlp.problem.solver.ipopt))
    options.update(overrides or {})
    return options


def run_ipopt(
    nlp: PeriodicNLP,
    v0: np.ndarray,
    p_value: np.ndarray,
    lam_g0: np.ndarray | None = None,
    lam_x0: np.ndarray | None = None,
    overrides: dict | None = None,
) -> IpoptOutcome:
    """Solve ``nlp`` from ``v0`` with model parameters ``p_value``."""
    options = ipopt_options(nlp, overrides)
    if lam_g0 is not None:
        # start at the given primal-dual point: no push off the bounds, a small barrier
        for key, value in WARM_START_OPTIONS.items():
            options.setdefault(key, value)
    solver = solver_for(nlp, options)
    args = dict(x0=v0, p=p_value, lbx=nlp.lbv, ubx=nlp.ubv, lbg=nlp.lbg, ubg=nlp.ubg)
    if lam_g0 is not None:
        args["lam_g0"] = lam_g0
    if lam_x0 is not None:
        args["lam_x0"] = lam_x0
    start = time.perf_counter()
    with stdout_to_stderr():
        result = solver(**args)
    wall = time.perf_counter() - start
    stats = solver.stats()
    return_status = str(stats.get("return_status", "unknown"))
    status = STATUS_NAMES.get(return_status, "error")
    v = np.array(result["x"]).ravel()
    g = np.array(result["g"]).ravel()
    return IpoptOutcome(
        v=v,
        lam_g=np.array(result["lam_g"]).ravel(),
        lam_x=np.array(result["lam_x"]).ravel(),
        g=g,
        return_status=return_status,
        status=status,
        success=status in SUCCESS_STATUSES,
        # IPOPT leaves iter_count unset when it refuses to start (Invalid_Option): garbage, not a count
        iterations=0 if return_status == "Invalid_Option" else int(stats.get("iter_count", 0)),
        wall_time_s=wall,
        objective=float(result["f"]),
        function_time_s=float(sum(value for key, value in stats.items() if key.startswith("t_wall_nlp"))),
        violations=violated_rows(nlp, g),
    )


def violated_rows(nlp: PeriodicNLP, g: np.ndarray, most: int = 5) -> tuple[tuple[str, float], ...]:
    """The ``most`` worst violated constraint rows with their (scaled) violation."""
    with np.errstate(invalid="ignore"):
        excess = np.maximum(nlp.lbg - g, g - nlp.ubg)
    excess = np.where(np.isnan(excess), np.inf, excess)
    order = np.argsort(-excess)
    rows = [(nlp.constraint_labels[i], float(excess[i])) for i in order[:most] if excess[i] > VIOLATION_THRESHOLD]
    return tuple(rows)


def without_active_floor(nlp: PeriodicNLP, outcome: IpoptOutcome, p_value: np.ndarray) -> IpoptOutcome:
    """``outcome``, or, when the power floor binds at it, the re-solve without the floor.

    The floor is a guard of the iterates, not a constraint of the problem: an optimum on it (or
    within :data:`FLOOR_RELEASE_MARGIN` of it) would be the floor's, so IPOPT starts again from
    that primal-dual point with the row free (``power_floor`` "released"; iterations and times
    count both calls). Should that re-solve fail, the optimum on the floor is kept, a feasible
    point of the problem, with ``power_floor`` saying so.
    """
    # (an outcome that is already a release, or the floor's own after a failed one, stays)
    if not outcome.success or outcome.power_floor or POWER_FLOOR_LABEL not in nlp.constraint_labels:
        return outcome
    row = nlp.constraint_labels.index(POWER_FLOOR_LABEL)
    floor = float(nlp.lbg[row])
    if not np.isfinite(floor) or outcome.g[row] > FLOOR_RELEASE_MARGIN * floor:
        return outcome
    lbg = nlp.lbg.copy()
    lbg[row] = -np.inf
    released = run_ipopt(replace(nlp, lbg=lbg), outcome.v, p_value, outcome.lam_g, outcome.lam_x)
    costs = dict(iterations=outcome.iterations + released.iterations,
                 wall_time_s=outcome.wall_time_s + released.wall_time_s,
                 function_time_s=outcome.function_time_s + released.function_time_s)
    if not released.success:
        return replace(outcome, **costs, power_floor=(f"binding: the re-solve without it ended {released.status} "
                                                      f"({released.return_status}); this is the optimum on the floor"))
    return replace(released, **costs, power_floor="released")
