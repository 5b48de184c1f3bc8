"""A failed solve prints its whole table with the violated constraints, and the exit code says
what happened: 0 optimal, 1 the solver did not succeed, 2 bad input, 3 an internal error (one
line, no traceback), 130 interrupted."""

from __future__ import annotations

import importlib
import json

import pytest

from flapocp.cli import _print_solution, main
from flapocp.ocp.ipopt import STATUS_NAMES, SUCCESS_STATUSES
from cli_runner import run_main

#: every failing status a solve can end with: IPOPT's, and the independent stability check's
FAILING_STATUSES = sorted({name for name in STATUS_NAMES.values() if name not in SUCCESS_STATUSES}
                          | {"stability_check_failed", "error", "time_limit", "interrupted"})
#: a rigid quasi-steady problem: each failing solve below takes about a second
RIGID = "bird_scale_max_efficiency"
NO_REFINEMENT = ["--set", "discretization.refinement_check=false", "--set", "solver.starts=1"]



def _assert_whole_table(out: str) -> None:
    """Every section of the table printed, down to the violated lines."""
    for section in ("problem ", "status ", "metrics", "verification", "violated:"):
        assert section in out, (section, out)
    assert "Traceback" not in out


@pytest.fixture(scope="module")
def infeasible_document() -> dict:
    """The JSON of a real infeasible solve (lift 50 N from a 0.35 m wing)."""
    from flapocp.api import load, solve

    problem = load(RIGID, overrides=["constraints.mean_lift.min=50", "discretization.refinement_check=false"])
    document = solve(problem, starts=1, workers=1).to_json()
    assert document["status"] == "infeasible" and document["violations"]
    return document


@pytest.mark.parametrize("status", FAILING_STATUSES)
def test_the_table_of_every_failing_status_prints_whole(status: str, infeasible_document: dict,
                                                       capsys: pytest.CaptureFixture) -> None:
    document = json.loads(json.dumps(infeasible_document))
    document["status"], document["success"] = status, False
    _print_solution(document)
    out = capsys.readouterr().out
    _assert_whole_table(out)
    assert f"status    {status}" in out


@pytest.mark.parametrize("overrides, status", [
    (["--set", "constraints.mean_lift.min=50"], "infeasible"),
    (["--set", "solver.ipopt.max_iter=1"], "max_iter"),
    (["--set", "solver.ipopt.max_wall_time=1e-6"], "max_time"),
])
def test_a_failing_cli_solve_prints_its_table_and_exits_1(overrides: list[str], status: str,
                                                         capsys: pytest.CaptureFixture) -> None:
    code, out, err = run_main(["solve", RIGID, *NO_REFINEMENT, *overrides], capsys)
    assert code == 1, err
    assert f"status    {status}" in out
    for section in ("problem ", "metrics", "verification"):
        assert section in out
    assert "Traceback" not in out + err and "internal error" not in err


def test_an_internal_error_is_one_line_and_exit_3(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture) -> None:
    cli = importlib.import_module("flapocp.cli.main")  # the module (flapocp.cli.main is also the function)

    def broken(*args: object, **kwargs: object) -> int:
        raise ValueError("Unknown format code 'g' for object of type 'str'")

    monkeypatch.setattr(cli, "_modes", broken)
    monkeypatch.delenv(cli.TRACEBACK_VARIABLE, raising=False)
    code, out, err = run_main(["modes", "bird_scale_flexible"], capsys)
    assert code == cli.EXIT_INTERNAL_ERROR == 3
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("internal error: ValueError at test_cli_failures.py:")
    assert "a bug in flapocp" in lines[0] and "report" in lines[0] and cli.TRACEBACK_VARIABLE in lines[0]
    monkeypatch.setenv(cli.TRACEBACK_VARIABLE, "1")
    code, _, err = run_main(["modes", "bird_scale_flexible"], capsys)
    assert code == 3 and "Traceback" in err and err.strip().splitlines()[-1].startswith("internal error:")
