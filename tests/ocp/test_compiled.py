"""The disk cache of compiled interval Functions (flapocp.ocp.compiled, ``solver.compile``).

A compiled Function equals its VM Function; the cache key tells models apart and a second
build (a new process: the in-process memo cleared) re-uses the library without compiling; a
broken compiler falls back to the VM with one message; a solve with ``solver.compile`` reaches
the same optimum as without.
"""

import shutil
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from flapocp.api import solve
from flapocp.model.dynamics import build_model
from flapocp.ocp import compiled as cache
from flapocp.ocp.derivatives import family_derivatives
from flapocp.ocp.interval_rows import orbit_interval_rows
from flapocp.ocp.layout import decision_parameters
from flapocp.ocp.nlp import build_nlp
from flapocp.spec import load_problem

#: relative to the largest entry: C and the VM evaluate the same operations (round-off only)
EVALUATION_TOLERANCE = 1e-12
#: relative: the same NLP with derivatives that differ by round-off, solved to tol 1e-8
OBJECTIVE_TOLERANCE = 1e-9

#: the flexible flagship cut down so that its interval derivatives compile in a few seconds
SMALL = ("bird_scale_flexible_max_efficiency", {
    "discretization.intervals": 4, "discretization.refinement_check": False,
    "structure.bending_modes": 1, "structure.torsion_modes": 1, "aero.strips": 3,
})


@pytest.fixture
def cache_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty cache directory, and no library loaded or message said by earlier tests."""
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(cache, "_loaded", {})
    return tmp_path / "cache"


@pytest.fixture
def compiler_calls(monkeypatch: pytest.MonkeyPatch) -> list[list[str]]:
    """Every compiler command run (the real compiler still runs)."""
    calls: list[list[str]] = []
    run = cache.run_compiler

    def counting(command: list[str]) -> None:
        calls.append(command)
        run(command)

    monkeypatch.setattr(cache, "run_compiler", counting)
    return calls


def _small_function() -> ca.Function:
    """A few nonlinear operations: compiles in a fraction of a second."""
    x, p = ca.SX.sym("x", 3), ca.SX.sym("p", 2)
    y = ca.vertcat(ca.sin(x[0] * p[0]) + x[1] ** 2, ca.exp(-x[2]) * p[1], ca.atan2(x[0], 1 + x[1] ** 2))
    return ca.Function("small", [x, p], [y, ca.jacobian(y, x)])


def _interval_derivatives(name: str, overrides: dict) -> tuple[ca.Function, ca.Function, ca.Function]:
    """The orbit residual, interval Jacobian and interval Hessian of a problem's collocation NLP."""
    problem = load_problem(name, overrides)
    nlp = build_nlp(problem, build_model(problem))
    blocks = orbit_interval_rows(nlp.transcription, decision_parameters(problem, nlp.model.parameters))
    jac, hess, _, _ = family_derivatives(blocks, nlp.v.numel())
    return blocks.function, jac, hess


def _largest(matrix: ca.DM) -> float:
    return float(ca.mmax(ca.fabs(matrix))) if matrix.nnz() else 0.0


def test_compiled_interval_derivatives_equal_the_vm(cache_dir: Path) -> None:
    rng = np.random.default_rng(3)
    for fn in _interval_derivatives(*SMALL):
        library = cache.compiled(fn)
        assert library is not fn
        for _ in range(3):
            args = [rng.uniform(-1.0, 1.0, fn.size_in(i)) for i in range(fn.n_in())]
            for vm, c in zip(fn.call(args), library.call(args)):
                assert vm.sparsity() == c.sparsity()
                assert _largest(vm - c) <= EVALUATION_TOLERANCE * max(_largest(vm), 1.0)
    # only finished libraries in the cache: the build's temporary files are gone
    assert all(path.suffix == ".so" for path in cache_dir.iterdir())


def test_cache_key_tells_models_apart() -> None:
    compiler = "/usr/bin/cc"
    base = load_problem("bird_scale_flexible_max_efficiency")
    key = cache.cache_key(build_model(base).ode, compiler)
    assert cache.cache_key(build_model(load_problem("bird_scale_flexible_max_efficiency")).ode, compiler) == key
    for overrides in ({"structure.bending_modes": 3}, {"aero.strips": 8}, {"aero.model": "theodorsen"}):
        other = build_model(load_problem("bird_scale_flexible_max_efficiency", overrides)).ode
        assert cache.cache_key(other, compiler) != key, overrides
    # and the build: flags and compiler are part of the key
    ode = build_model(base).ode
    assert cache.cache_key(ode, compiler, ("-O2", "-fPIC", "-shared")) != key
    assert cache.cache_key(ode, "/usr/bin/gcc") != key


def test_second_build_reuses_the_library(cache_dir: Path, compiler_calls: list) -> None:
    if cache.find_compiler() is None:
        pytest.skip("no C compiler")
    fn = _small_function()
    first = cache.compiled(fn)
    assert first is not fn and len(compiler_calls) == 1
    assert cache.compiled(fn) is first  # this process: loaded once
    libraries = list(cache_dir.iterdir())
    cache._loaded.clear()  # as a new process would start
    again = cache.compiled(_small_function())
    assert again is not fn and len(compiler_calls) == 1 and list(cache_dir.iterdir()) == libraries
    args = [np.array([0.3, -0.2, 0.5]), np.array([1.5, 0.7])]
    for vm, c in zip(fn.call(args), again.call(args)):
        assert _largest(vm - c) <= EVALUATION_TOLERANCE * max(_largest(vm), 1.0)
    # another Function: its own entry
    x = ca.SX.sym("x", 3)
    cache.compiled(ca.Function("small", [x, ca.SX.sym("p", 2)], [ca.cos(x), x]))
    assert len(compiler_calls) == 2 and len(list(cache_dir.iterdir())) == 2


@pytest.mark.parametrize("broken", [shutil.which("false") or "/bin/false", "/nonexistent/cc"])
def test_broken_compiler_falls_back_to_the_vm(
    broken: str, cache_dir: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture
) -> None:
    monkeypatch.setattr(cache, "find_compiler", lambda: broken)
    fn = _small_function()
    with pytest.warns(cache.CompileFallbackWarning, match="solver.compile: compiling small failed.*virtual machine"):
        assert cache.compiled(fn) is fn
    assert not cache_dir.exists() or not any(cache_dir.iterdir())


def test_no_compiler_falls_back_to_the_vm(cache_dir: Path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(cache.shutil, "which", lambda name: None)
    fn = _small_function()
    with pytest.warns(cache.CompileFallbackWarning, match="no C compiler"):
        assert cache.compiled(fn) is fn


def test_compiled_solve_reaches_the_same_optimum(cache_dir: Path, monkeypatch, capsys) -> None:
    name, overrides = SMALL
    reference = solve(load_problem(name, overrides), workers=1)
    with_compile = {**overrides, "solver.compile": True}
    compiled_solve = solve(load_problem(name, with_compile), workers=1)
    assert any(cache_dir.iterdir())
    expected = reference.objective["value"]
    assert compiled_solve.objective["value"] == pytest.approx(expected, rel=OBJECTIVE_TOLERANCE)
    # a broken compiler: the VM derivatives, the same solve, and a message
    monkeypatch.setattr(cache, "_loaded", {})
    monkeypatch.setattr(cache, "find_compiler", lambda: "/nonexistent/cc")
    with pytest.warns(cache.CompileFallbackWarning, match="solver.compile"):
        fallback = solve(load_problem(name, with_compile), workers=1)
    assert fallback.objective["value"] == pytest.approx(expected, rel=OBJECTIVE_TOLERANCE)
    assert fallback.solver["iterations"] == reference.solver["iterations"]


@pytest.mark.slow
def test_compiled_nlp_derivatives_equal_the_vm_ones(cache_dir: Path) -> None:
    """The whole jac_g / hess_lag with ``solver.compile``, spectral-radius rows included."""
    overrides = SMALL[1]
    rng = np.random.default_rng(5)
    values = {}
    for compile_code in (False, True):
        problem = load_problem("bird_scale_flexible_stable_max_efficiency",
                               {**overrides, "discretization.intervals": 3, "solver.compile": compile_code})
        model = build_model(problem)
        nlp = build_nlp(problem, model)
        assert nlp.stability_rows is not None
        if not values:
            v = 0.1 * rng.normal(size=nlp.v.numel())
            v[nlp.layout.decision_offset : nlp.layout.variational_offset] = 0.5
            lam = rng.normal(size=nlp.constraints.numel())
        p = model.parameter_values(problem)
        values[compile_code] = [*nlp.derivatives["jac_g"](v, p), nlp.derivatives["hess_lag"](v, p, 0.7, lam)]
    assert sum(1 for path in cache_dir.iterdir()) >= 4  # interval and variational Jacobian and Hessian
    for vm, c in zip(values[False], values[True]):
        assert _largest(vm - c) <= EVALUATION_TOLERANCE * max(_largest(vm), 1.0)
