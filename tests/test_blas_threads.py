"""flapocp/__init__.py: CasADi's OpenBLAS runs one thread unless the user chose (docs/performance.md)."""

import os
import subprocess
import sys


def _threads_after_import(env_value: str | None) -> str:
    env = {key: value for key, value in os.environ.items() if key != "OPENBLAS_NUM_THREADS"}
    if env_value is not None:
        env["OPENBLAS_NUM_THREADS"] = env_value
    code = "import os, flapocp; print(os.environ['OPENBLAS_NUM_THREADS'])"
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          check=True).stdout.strip()


def test_one_blas_thread_by_default() -> None:
    assert _threads_after_import(None) == "1"


def test_the_users_setting_wins() -> None:
    assert _threads_after_import("2") == "2"
