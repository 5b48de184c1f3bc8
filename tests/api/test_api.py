"""The public Python API (flapocp.load / evaluate / solve / OCP / ProblemError)."""

import json

import pytest

import flapocp
from flapocp.cli import main
from flapocp.spec import problem_names

#: Issue #9: an OCP re-solved with new numbers equals a fresh solve to this (relative objective).
REUSE_TOLERANCE = 1e-7
#: ... and its variables to this (relative to the variable's bound scale): IPOPT's tol = 1e-8 on
#: the objective leaves the flagship's flat amplitude/frequency direction resolved only to
#: ~sqrt(tol) (measured: 1.1e-5 of the flap amplitude's scale between two scalings of one problem).
REUSE_VARIABLE_TOLERANCE = 1e-4
#: The API and the CLI run the same code: objectives agree to this (relative).
API_CLI_TOLERANCE = 1e-9
AIRSPEEDS = (5.0, 5.5, 6.5, 7.0, 7.5)
LIFT_BOUNDS = (0.6, 0.7, 0.9, 1.0, 1.1)


def _agree(a: flapocp.Solution, b: flapocp.Solution, problem: flapocp.Problem) -> None:
    assert a.success and b.success, (a.status, b.status)
    assert a.objective["value"] == pytest.approx(b.objective["value"], rel=REUSE_TOLERANCE)
    free = problem.free_variables()
    assert set(a.variables) == set(b.variables) == set(free)
    for path, box in free.items():
        scale = max(abs(box.min), abs(box.max))
        assert abs(a.variables[path] - b.variables[path]) <= REUSE_VARIABLE_TOLERANCE * scale, path


def test_load_with_python_overrides_equals_set_strings() -> None:
    a = flapocp.load("bird_scale_max_efficiency", overrides={"aero.airspeed": 7.0, "kinematics.frequency.max": 7.5})
    b = flapocp.load("bird_scale_max_efficiency", overrides=["aero.airspeed=7.0", "kinematics.frequency.max=7.5"])
    assert a == b and a.value("aero.airspeed") == 7.0


def test_a_bad_override_raises_the_cli_one_line_error() -> None:
    with pytest.raises(flapocp.ProblemError) as error:
        flapocp.load("bird_scale_max_efficiency", overrides={"aero.airspeed": -1.0})
    message = str(error.value)
    assert "\n" not in message and "aero.airspeed" in message and "(0, 1000]" in message


@pytest.mark.parametrize("argument, value, why", [
    ("starts", 0, "must be >= 1"), ("starts", 1.5, "must be an integer, not float"),
    ("starts", "3", "must be an integer, not str"), ("starts", True, "must be an integer, not bool"),
    ("workers", 0, "must be >= 1"), ("workers", 1.5, "must be an integer, not float"),
    ("workers", "2", "must be an integer, not str"), ("workers", False, "must be an integer, not bool"),
])
def test_bad_starts_and_workers_raise_the_one_line_error(argument: str, value: object, why: str) -> None:
    # were numpy's AxisError (starts=1.5) and TypeError ("3", "2", 1.5 workers) from inside the solve
    problem = flapocp.load("bird_scale_max_efficiency")
    with pytest.raises(flapocp.ProblemError) as error:
        flapocp.solve(problem, **{argument: value}, checked=lambda: pytest.fail("solved"))
    assert str(error.value) == f"--{argument}: {value if value == 0 and type(value) is int else repr(value)}: {why} " \
        "(allowed: an integer >= 1)"


def test_a_bad_problem_built_in_python_raises_the_one_line_error() -> None:
    problem = flapocp.load("bird_scale_rigid")
    with pytest.raises(flapocp.ProblemError) as error:
        type(problem.kinematics)(frequency=-3.0)
    assert str(error.value).endswith("kinematics.frequency: must be in (0, 1000], got -3 (allowed: (0, 1000])")


@pytest.mark.parametrize("key,values", [("aero.airspeed", AIRSPEEDS), ("constraints.mean_lift.min", LIFT_BOUNDS)])
def test_one_built_ocp_equals_fresh_solves_and_never_rebuilds(key: str, values: tuple) -> None:
    base = flapocp.load("bird_scale_max_efficiency")
    ocp = flapocp.OCP(base)
    for value in values:
        if key.startswith("constraints."):
            reused = ocp.solve(bounds={"mean_lift": {"min": value}})
        else:
            reused = ocp.solve(values={key: value})
        fresh_problem = flapocp.load("bird_scale_max_efficiency", overrides={key: value})
        fresh = flapocp.OCP(fresh_problem).solve()
        _agree(reused, fresh, fresh_problem)
        assert reused.constraint_prices.keys() == fresh.constraint_prices.keys() == {"mean_lift.min", "net_thrust.min"}
        assert fresh.constraint_prices["mean_lift.min"]["bound"] == (value if key.startswith("constraints.") else 0.8)
        for label, entry in fresh.constraint_prices.items():
            assert reused.constraint_prices[label]["price"] == pytest.approx(entry["price"], rel=1e-5, abs=1e-9), label
    assert ocp.builds == 1


@pytest.mark.slow
def test_the_flagship_ocp_reused_over_airspeeds_and_lift_bounds() -> None:
    # Reuse against fresh solves is a property of the built NLP, not of the grid: both sides on
    # 20 intervals instead of the file's 40 (measured worst gaps: 3.1e-8 of the objective and
    # 1.7e-5 of a variable's scale; 8.1e-8 and 7.5e-5 on 40 intervals)
    grid = {"discretization.intervals": 20}
    base = flapocp.load("bird_scale_flexible_max_efficiency", grid)
    ocp = flapocp.OCP(base)
    for airspeed, lift in zip(AIRSPEEDS, LIFT_BOUNDS):
        reused = ocp.solve(values={"aero.airspeed": airspeed}, bounds={"mean_lift": {"min": lift}})
        fresh_problem = flapocp.load(base.source, overrides={**grid, "aero.airspeed": airspeed,
                                                             "constraints.mean_lift.min": lift})
        _agree(reused, flapocp.OCP(fresh_problem).solve(), fresh_problem)
    assert ocp.builds == 1


def test_fixing_a_variable_and_dropping_a_constraint_reuse_the_build() -> None:
    base = flapocp.load("bird_scale_max_efficiency")
    ocp = flapocp.OCP(base)
    fixed = ocp.solve(values={"kinematics.frequency": 4.0}, bounds={"net_thrust": None})
    fresh_problem = flapocp.load("bird_scale_max_efficiency", overrides={"kinematics.frequency": 4.0, "constraints.net_thrust": None})
    _agree(fixed, flapocp.OCP(fresh_problem).solve(), fresh_problem)
    assert "kinematics.frequency" not in fixed.variables
    assert list(fixed.constraint_prices) == ["mean_lift.min"]  # the dropped one has no price
    assert ocp.builds == 1
    # a change of the graph (the number of strips) rebuilds, and says so
    ocp.solve(values={"aero.strips": 6})
    assert ocp.builds == 2


def test_a_warm_start_from_a_neighbour_saves_iterations() -> None:
    ocp = flapocp.OCP(flapocp.load("bird_scale_max_efficiency"))
    first = ocp.solve()
    cold = ocp.solve(values={"aero.airspeed": 6.2})
    warm = ocp.solve(values={"aero.airspeed": 6.2}, warm_start=first)
    assert warm.success and warm.objective["value"] == pytest.approx(cold.objective["value"], rel=1e-6)
    assert warm.solver["iterations"] < cold.solver["iterations"]


def test_evaluate_equals_the_cli(capsys: pytest.CaptureFixture) -> None:
    solution = flapocp.evaluate(flapocp.load("bird_scale_flexible"))
    assert main(["evaluate", "bird_scale_flexible", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    for name, value in solution.metrics.items():
        assert document["metrics"][name] == pytest.approx(value, rel=API_CLI_TOLERANCE)


#: Left out of the API/CLI equivalence, for the suite's time (the CLI's solve is the same code on
#: every problem; each has its own test): the soft-spar stability demonstration (tests/test_stability.py),
#: the stable free-flying pigeon (tests/ocp/test_free_flight_solve.py; 78 s here), the 3-D
#: flagship (tests/test_cli.py solves it through README's command; 75 s here) and the 3-D pigeon
#: (tests/studies/test_check.py solves it against its reference; 18 s here).
API_CLI_SKIPPED = ("bird_scale_soft_stable_max_efficiency", "pigeon_free_flight_stable_min_cost",
                   "bird_scale_flexible_max_efficiency_3d", "pigeon_flexible_cruise_min_power_3d")


@pytest.mark.slow
@pytest.mark.parametrize("name", [name for name, _ in problem_names() if name not in API_CLI_SKIPPED])
def test_the_api_and_the_cli_give_the_same_solution(name: str, capsys: pytest.CaptureFixture, named_optimum) -> None:
    # the 2N check is the same code on both sides (tests/ocp/test_strategy.py covers it): off here
    problem = flapocp.load(name, {"discretization.refinement_check": False})
    if problem.objective is None:
        pytest.skip("evaluate-only problem (test_evaluate_equals_the_cli)")
    # flapocp.solve(problem, workers=1), solved once per session (tests/conftest.py: other tests
    # use the same optimum)
    solution = named_optimum(name)
    code = main(["solve", name, "--json", "--workers", "1", "--set", "discretization.refinement_check=false"])
    document = json.loads(capsys.readouterr().out)
    assert code == (0 if solution.success else 1)
    assert document["objective"]["value"] == pytest.approx(solution.objective["value"], rel=API_CLI_TOLERANCE)
    assert document["variables"] == pytest.approx(solution.variables, rel=API_CLI_TOLERANCE)
