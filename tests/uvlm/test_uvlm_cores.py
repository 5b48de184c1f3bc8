"""The study-only vortex-core knob (flapocp.uvlm.cores, docs/uvlm.md §7.6): at factor 1 it is
Ptera's own UVLM bit for bit, at another factor or without age growth it changes the run, it
undoes itself, and it refuses bad factors (the study's CLI with exit 2). A few seconds on one
core (4x2 panels, 30 steps, 2 cycles)."""

from __future__ import annotations

import math

import pytest

from flapocp.spec import ProblemError, load_problem
from flapocp.studies import uvlm_convergence
from flapocp.uvlm import evaluate_uvlm
from flapocp.uvlm.cores import PATCHED_FUNCTIONS, vortex_cores

pytest.importorskip("pterasoftware")

#: Factor 1 goes through the wrappers with ``r_c0s * 1.0``, which is exact: the same floats.
REPRODUCTION_TOLERANCE = 0.0
#: Smallest relative lift change the knob must make on the tiny run (measured: −0.83 % at factor
#: 0.5, +1.35 % without growth).
MIN_CORE_EFFECT = 2.0e-3
TINY = {"spanwise_panels": 4, "chordwise_panels": 2, "steps_per_cycle": 30, "cycles": 2}


@pytest.fixture(scope="module")
def plain() -> dict[str, float]:
    return evaluate_uvlm(load_problem("bird_scale_rigid"), **TINY).metrics()


def _cored(scale: float, growth: bool) -> dict[str, float]:
    with vortex_cores(scale, growth):
        return evaluate_uvlm(load_problem("bird_scale_rigid"), **TINY).metrics()


def test_factor_one_is_ptera(plain: dict[str, float]) -> None:
    for name, value in _cored(1.0, True).items():
        assert abs(value - plain[name]) <= REPRODUCTION_TOLERANCE * abs(plain[name]), name


@pytest.mark.parametrize("scale, growth", [(0.5, True), (1.0, False)])
def test_cores_change_the_run(plain: dict[str, float], scale: float, growth: bool) -> None:
    cored = _cored(scale, growth)
    assert abs(cored["mean_lift"] / plain["mean_lift"] - 1) >= MIN_CORE_EFFECT
    assert all(math.isfinite(value) for value in cored.values())


def test_patch_is_undone() -> None:
    from pterasoftware import _aerodynamics_functions as functions

    before = {name: getattr(functions, name) for name in PATCHED_FUNCTIONS}
    with pytest.raises(KeyError):
        with vortex_cores(0.5):
            assert all(getattr(functions, name) is not before[name] for name in PATCHED_FUNCTIONS)
            with pytest.raises(RuntimeError):
                with vortex_cores(0.5):
                    pass
            raise KeyError("leave the block by an exception")
    assert all(getattr(functions, name) is before[name] for name in PATCHED_FUNCTIONS)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, 11.0])
def test_bad_factors_refused(bad: float) -> None:
    with pytest.raises(ProblemError):
        with vortex_cores(bad):
            pass


@pytest.mark.parametrize("argv", [["--core-scale", "0"], ["--core-scale", "x"], ["--refit", "--no-core-growth"]])
def test_study_refuses_bad_core_options(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        uvlm_convergence.main(argv)
    assert stop.value.code == 2
    assert ": error: " in capsys.readouterr().err.strip().splitlines()[-1]
