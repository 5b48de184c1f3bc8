"""ocp.ipopt.single_blas_thread: CasADi's OpenBLAS runs one thread unless the user chose
(docs/performance.md, sessions 6 and 7: the copy MUMPS calls, among CasADi's files that are
copies, not links)."""

import os
import subprocess
import sys
from pathlib import Path

import casadi as ca
import pytest

from flapocp.ocp.ipopt import CASADI_BLAS

CODE = """
import flapocp
from flapocp.ocp.ipopt import casadi_blas
flapocp.solve(flapocp.load("rigid_seed_max_thrust", {"discretization.refinement_check": False}))
# every loaded copy, the plugin's among them (session 6 set a second copy that MUMPS never used)
copies = casadi_blas()
print(len(copies), sorted({copy.openblas_get_num_threads() for copy in copies}))
"""


def _threads_after_a_solve(env_value: str | None) -> list[int]:
    env = {key: value for key, value in os.environ.items() if key not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    if env_value is not None:
        env["OPENBLAS_NUM_THREADS"] = env_value
    result = subprocess.run([sys.executable, "-c", CODE], env=env, capture_output=True, text=True, check=True)
    count, threads = result.stdout.strip().splitlines()[-1].split(" ", 1)
    assert int(count) >= 1
    return eval(threads)  # a printed list of ints


pytestmark = pytest.mark.skipif(not list(Path(ca.__file__).parent.glob(f"{CASADI_BLAS}*")) or (os.cpu_count() or 1) < 2,
                                reason="no OpenBLAS of CasADi's, or one core (one thread anyway)")


def test_one_blas_thread_by_default() -> None:
    assert _threads_after_a_solve(None) == [1]


def test_the_users_setting_wins() -> None:
    assert _threads_after_a_solve("2") == [2]
