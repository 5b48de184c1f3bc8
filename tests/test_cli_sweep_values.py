"""Issue 17 (a, e, f): categorical sweeps over enum keys, per-point progress with elapsed time and
an ETA, one price and one bound column per constraint, the sweep figure's decision variables."""

import json
import re
from pathlib import Path

import pytest

from flapocp.studies.sweep import is_numeric, parse_values, sweep
from cli_runner import run_main

PROGRESS = re.compile(r"^\[(\d+)/(\d+)\] (.+): (\S+) \(\d+\.\d\d s; elapsed (\d+ s|\d+ min \d\d s), ETA (\d+ s|\d+ min \d\d s)\)$")



def test_values_are_numbers_or_the_keys_words() -> None:
    assert parse_values("quasi_steady, theodorsen") == ["quasi_steady", "theodorsen"]
    assert parse_values("true,false") == [True, False]
    assert parse_values("1,2.5,1e8") == [1.0, 2.5, 1e8]
    assert parse_values("2:8:4") == [2.0, 4.0, 6.0, 8.0]
    assert is_numeric([1.0, 2.0]) and not is_numeric(["net", "positive"]) and not is_numeric([True])
    for bad in ("a:b:3", "1:2", ",", "1,nan"):
        with pytest.raises(ValueError):
            parse_values(bad)


@pytest.mark.parametrize("param, values, allowed", [
    ("aero.model", "quasi_steady,theodorsn", "quasi_steady, theodorsen"),
    ("power_model", "net,gross", "net, positive, absolute"),
    ("discretization.scheme", "radau,gauss", "radau, legendre"),
])
def test_a_bad_word_is_one_line_naming_the_key_and_its_values(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                              param: str, values: str, allowed: str) -> None:
    out = tmp_path / "sweep"
    code, stdout, err = run_main(["sweep", "bird_scale_rigid", "--param", param, "--values", values,
                                  "--out", str(out)], capsys)
    assert code == 2 and stdout == "" and not out.exists()
    (line,) = err.splitlines()
    assert line.startswith("error: ") and f"{param}: " in line and f"(allowed: {allowed}" in line


def test_a_word_for_a_numeric_key_is_exit_2(capsys: pytest.CaptureFixture) -> None:
    code, _, err = run_main(["sweep", "bird_scale_rigid", "--param", "aero.airspeed", "--values", "6,fast"], capsys)
    assert code == 2 and "aero.airspeed: must be a number" in err and len(err.splitlines()) == 1


def test_sweep_over_the_aerodynamic_model(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "sweep"
    code, stdout, err = run_main(["sweep", "bird_scale_rigid", "--param", "aero.model",
                                  "--values", "quasi_steady,theodorsen", "--workers", "1", "--out", str(out), "--json"],
                                 capsys)
    assert code == 0, err
    rows = json.loads(stdout)["rows"]
    assert [row["value"] for row in rows] == ["quasi_steady", "theodorsen"]
    assert all(row["status"] == "converged" for row in rows)  # evaluated (no objective): nothing optimised
    assert rows[0]["mean_thrust"] != pytest.approx(rows[1]["mean_thrust"], rel=1e-3)  # the models differ
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    assert header[1] == "value"  # words have no unit
    lines = err.splitlines()
    assert [PROGRESS.match(line).group(3) for line in lines] == ["aero.model=quasi_steady", "aero.model=theodorsen"]
    assert (out / "sweep.png").stat().st_size > 10_000


def test_sweep_of_a_solve_over_the_power_model_has_a_price_per_constraint(tmp_path: Path,
                                                                         capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "sweep"
    code, stdout, err = run_main(["sweep", "bird_scale_max_efficiency", "--param", "constraints.mean_lift.min",
                                  "--values", "0.8,0.9", "--workers", "1", "--out", str(out)], capsys)
    assert code == 0, err
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    prices = [name for name in header if name.startswith("price.")]
    # one column per constraint, named by it, not by its bound's value (0.8 and 0.9 gave two)
    assert prices == ["price.mean_lift [1/N]", "price.net_thrust [1/N]"]
    assert {"constraints.mean_lift.min [N]", "constraints.net_thrust.min [N]"} <= set(header)
    rows = [line.split(",") for line in (out / "sweep.csv").read_text().splitlines()[1:]]
    bound = header.index("constraints.mean_lift.min [N]")
    assert [float(row[bound]) for row in rows] == [0.8, 0.9]
    price = header.index("price.mean_lift [1/N]")
    assert all(float(row[price]) < 0 for row in rows)  # more lift costs efficiency


def test_each_point_is_reported_as_it_finishes_from_the_workers() -> None:
    """With 2 workers and 4 points each worker runs 2: every point comes back on its own
    (one row per call), not a chunk of 2 at the end of each worker."""
    from flapocp.spec import load_problem

    calls: list[list[dict]] = []
    rows = sweep(load_problem("bird_scale_rigid"), "kinematics.frequency", [2.0, 3.0, 4.0, 5.0], workers=2,
                 on_rows=calls.append)
    assert [len(call) for call in calls] == [1, 1, 1, 1]
    assert sorted(call[0]["index"] for call in calls) == [0, 1, 2, 3]
    assert all(row["success"] for row in rows)


def test_progress_lines_carry_elapsed_time_and_an_eta(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, _, err = run_main(["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "2:8:4",
                             "--workers", "2", "--out", str(tmp_path / "s")], capsys)
    assert code == 0
    matches = [PROGRESS.match(line) for line in err.splitlines()]
    assert all(matches) and [m.group(1) for m in matches] == ["1", "2", "3", "4"]
    assert matches[-1].group(6) == "0 s"


def test_sweep_figure_draws_the_decision_variables(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from flapocp import plots

    figures = []
    monkeypatch.setattr(plots, "save_figure", lambda figure, path: figures.append(figure))
    columns = {"index": [0, 1], "value": ["net", "positive"], "success": [True, True],
               "mean_lift [N]": [0.8, 0.8], "mean_power [W]": [10.0, 5.0], "efficiency [-]": [0.8, 0.7],
               "variables.kinematics.frequency [Hz]": [8.0, 2.2], "variables.kinematics.phase [rad]": [4.7, 5.1]}
    plots.plot_sweep(columns, "power_model", "t", tmp_path / "s.png",
                     bounds={"kinematics.frequency": (2.0, 8.0), "kinematics.phase": (0.0, 6.28)})
    axes = figures[0].axes
    titles = [ax.get_title() for ax in axes]
    assert "kinematics.frequency" in titles and "kinematics.phase" in titles
    frequency = axes[titles.index("kinematics.frequency")]
    assert list(frequency.lines[0].get_ydata()) == [8.0, 2.2] and frequency.get_ylabel() == "frequency [Hz]"
    assert [tick.get_text() for tick in frequency.get_xticklabels()] == ["net", "positive"]
