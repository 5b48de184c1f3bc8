"""Solves that several test modules make identically, made once per session.

``named_optimum(name)`` is ``flapocp.solve(flapocp.load(name, {"discretization.refinement_check":
False}), workers=1)`` — what ``flapocp solve NAME --set discretization.refinement_check=false
--workers 1`` computes, and (the same ``strategy.solve`` call, the 2N check off) what
``flapocp check`` re-solves a named problem with (``studies.check.run_problem``,
tests/studies/test_check.py). Each call returns a deep copy, so no test sees another's changes.

A test that made ``OCP(problem).solve()`` on the named problem uses it only when the shared solve
was that single OCP solve (:func:`single_ocp_solve`): no fallback rescued it and the kinematics
are not free (whose solve starts from the one-harmonic optimum).
"""

from __future__ import annotations

import copy
import os
import signal
from collections.abc import Callable

# One BLAS thread per test process: pytest-xdist already runs one worker per core, so OpenBLAS's
# own threads (numpy, scipy's integrators) would only oversubscribe them (the suite on 2 cores:
# 546 s with this, about 600 s without). Set before numpy loads; the xdist workers inherit it.
# tests/test_blas_threads.py runs its subprocesses without it, on purpose.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest  # noqa: E402

import flapocp  # noqa: E402

NO_REFINE = {"discretization.refinement_check": False}


@pytest.fixture(scope="session")
def named_optimum() -> Callable[[str], flapocp.Solution]:
    cache: dict[str, flapocp.Solution] = {}

    def solved(name: str) -> flapocp.Solution:
        if name not in cache:
            cache[name] = flapocp.solve(flapocp.load(name, NO_REFINE), workers=1)
        return copy.deepcopy(cache[name])

    return solved


def single_ocp_solve(solution: flapocp.Solution) -> flapocp.Solution:
    """``solution`` (of :func:`named_optimum`), checked to be what ``OCP(problem).solve()`` gives:
    one solve from the problem's guess, no fallback."""
    assert "fallback" not in solution.solver, solution.solver.get("fallback")
    assert solution.starts is None and solution.harmonic_reference is None
    return solution


@pytest.fixture(scope="session")
def named_ocp_optimum(named_optimum: Callable[[str], flapocp.Solution]) -> Callable[[str], flapocp.Solution]:
    """``OCP(flapocp.load(name)).solve()`` of a named problem (the refinement flag does not enter
    an OCP solve), shared with :func:`named_optimum`."""
    return lambda name: single_ocp_solve(named_optimum(name))


@pytest.fixture
def sigint_delivered() -> object:
    """SIGINT handled as a terminal's Ctrl-C is, even when pytest was started with it ignored (a
    background job, nohup): the interrupt tests send real SIGINTs to this process and to children,
    which inherit an ignored SIGINT."""
    previous = signal.getsignal(signal.SIGINT)
    if previous == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)
