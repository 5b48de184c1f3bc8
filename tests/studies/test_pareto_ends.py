"""Issue 17 (c, d): Pareto fronts reach both ends on user problems, a failed point is retried
and never loses the rest, and every point's solution is written and replays."""

import json
from pathlib import Path

import pytest

import flapocp.studies.pareto as pareto
from flapocp.ocp.optimal_control import OCPCache, _warm_vectors
from flapocp.spec import load_problem, override_problem
from cli_runner import run_main

PIGEON = Path(__file__).with_name("pigeon_like_flexible.yaml")



def _failing(monkeypatch: pytest.MonkeyPatch, index: int, attempts: int) -> list[int]:
    """Make the first ``attempts`` solves of point ``index`` stop after one IPOPT iteration."""
    real, calls = pareto.solve_point, []

    def solve_point(problem, key, value, i, ocps, start=None, overrides=None, warm=None):  # noqa: ANN001, ANN202
        if i == index:
            calls.append("warm" if warm is not None else "cold")
            if len(calls) <= attempts:  # a real attempt (warm-started too), cut to one iteration
                overrides = {**(overrides or {}), "solver.ipopt.max_iter": 1}
        return real(problem, key, value, i, ocps, start, overrides, warm)

    monkeypatch.setattr(pareto, "solve_point", solve_point)
    return calls


def test_a_failed_warm_start_is_re_run_cold(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = _failing(monkeypatch, 2, attempts=1)
    first, second = pareto.parse_objectives("efficiency,net_thrust")
    rows = pareto.front(load_problem("bird_scale_max_efficiency"), first, second, 4, workers=1)
    assert calls == ["warm", "cold"] and all(row["success"] for row in rows)
    assert rows[2]["retry"] == "warm start from the neighbour: max_iter; cold from its variables: optimal"
    assert rows[2]["iterations"] == rows[2]["_solution"].solver["iterations"] + 1  # both attempts counted
    assert [row["retry"] for row in rows[:2] + rows[3:]] == ["", "", ""]


def test_a_failed_point_is_repaired_from_the_other_end(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = _failing(monkeypatch, 2, attempts=2)
    first, second = pareto.parse_objectives("efficiency,net_thrust")
    rows = pareto.front(load_problem("bird_scale_max_efficiency"), first, second, 4, workers=1)
    assert calls == ["warm", "cold", "cold"] and all(row["success"] for row in rows)
    assert rows[2]["retry"] == ("warm start from the neighbour: max_iter; cold from its variables: max_iter; "
                                "restart from the other end: optimal")
    assert [row["retry"] for row in rows[:2] + rows[3:]] == ["", "", ""]
    assert rows[2]["net_thrust"] >= rows[2]["eps"] - 1e-7


def test_a_point_that_stays_failed_keeps_the_rest(monkeypatch: pytest.MonkeyPatch) -> None:
    _failing(monkeypatch, 1, attempts=4)
    first, second = pareto.parse_objectives("efficiency,net_thrust")
    rows = pareto.front(load_problem("bird_scale_max_efficiency"), first, second, 4, workers=1)
    assert [row["success"] for row in rows] == [True, False, True, True]
    assert rows[1]["status"] == "max_iter" and rows[1]["retry"] == (
        "warm start from the neighbour: max_iter; cold from its variables: max_iter; restart from the other end: "
        "max_iter; 4x iterations from the neighbour: max_iter")
    assert not rows[1]["dominated"] and not rows[1]["knee"]


@pytest.mark.slow
def test_a_pigeon_sized_flexible_front_reaches_both_ends(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """The old code ended the thrust-maximal end at max_iter (6 points: 5/6 optimal, 3 points:
    2/3): the neighbour's warm start cannot reach the single feasible net thrust there."""
    out = tmp_path / "front"
    code, stdout, err = run_main(["pareto", str(PIGEON), "--objectives", "efficiency,net_thrust", "--points", "3",
                                  "--workers", "1", "--out", str(out), "--json"], capsys)
    assert code == 0, err
    rows = json.loads(stdout)["rows"]
    assert [row["status"] for row in rows] == ["optimal"] * 3
    assert all(row["net_thrust"] >= row["eps"] - 1e-7 for row in rows)
    efficiency = [row["efficiency"] for row in rows]
    assert efficiency[0] > efficiency[1] > efficiency[2]
    # every point written, and replayable
    for index in range(3):
        assert {p.name for p in (out / "points" / f"{index:02d}").iterdir()} == {
            "solution.json", "trajectories.csv", "problem.yaml"}
    point = out / "points" / "01"
    code, replay, _ = run_main(["evaluate", str(point / "problem.yaml"), "--json"], capsys)
    assert code == 0
    for name in ("efficiency", "net_thrust", "mean_lift"):
        assert json.loads(replay)["metrics"][name] == pytest.approx(rows[1][name], rel=1e-6), name
    code, again, _ = run_main(["solve", str(point / "problem.yaml"), "--warm-start", str(point / "solution.json"),
                               "--set", "discretization.refinement_check=false", "--json"], capsys)
    again = json.loads(again)
    assert code == 0 and again["solver"]["iterations"] <= 2
    assert again["objective"]["value"] == pytest.approx(rows[1]["efficiency"], rel=1e-8)


def test_both_ends_start_from_their_anchors(monkeypatch: pytest.MonkeyPatch) -> None:
    """A front's end points are warm-started from the anchors' optima (the first's primal-dual
    solution, the second's variables), and with two workers the second runs from its anchor in."""
    real, warm_of = pareto.solve_point, {}

    def solve_point(problem, key, value, i, ocps, start=None, overrides=None, warm=None):  # noqa: ANN001, ANN202
        warm_of.setdefault(i, warm)
        return real(problem, key, value, i, ocps, start, overrides, warm)

    monkeypatch.setattr(pareto, "solve_point", solve_point)
    first, second = pareto.parse_objectives("efficiency,net_thrust")
    rows = pareto.front(load_problem("bird_scale_max_efficiency"), first, second, 4, workers=1)
    assert all(row["success"] for row in rows) and [row["retry"] for row in rows] == [""] * 4
    assert "lam_g" in warm_of[0] and "v" in warm_of[3] and "lam_g" not in warm_of[3]
    anchors = [row["_solution"] for row in (rows[0], rows[-1])]
    chunks = pareto.front_chunks(load_problem("bird_scale_max_efficiency"), "constraints.net_thrust.min",
                                 [0.0, 0.1, 0.2, 0.3, 0.4], [()] * 5, anchors, workers=2)
    assert [chunk.indices for chunk in chunks] == [(0, 1, 2), (4, 3)]
    assert chunks[1].values == (0.4, 0.3)


@pytest.mark.parametrize("build_for_eps", [True, False])
def test_the_first_anchor_fits_the_end_point_in_any_worker(build_for_eps: bool) -> None:
    """A worker solves the first anchor on a fresh cache: built for the eps problem, its
    multipliers start the front's first point; built for the anchor's own problem (no eps row,
    found by review with --workers 2) they do not fit."""
    eps = load_problem("bird_scale_max_efficiency", {"constraints.net_thrust": {"min": 0.0}})
    anchor_problem = override_problem(eps, {"constraints.net_thrust": None})
    chunk = pareto.AnchorChunk(anchor_problem, 1, eps if build_for_eps else None)
    (anchor,) = pareto.solve_anchor(chunk, OCPCache(), report=lambda message: None)
    front_ocp = OCPCache().for_problem(eps)
    assert front_ocp.warm_start_mismatch(eps, anchor.warm_start) is None  # builds its NLP
    v, lam_g, _ = _warm_vectors(front_ocp._nlp.rebound(eps), anchor.warm_start)
    assert v is not None and (lam_g is not None) == build_for_eps
