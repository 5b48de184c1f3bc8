"""Issue 17 (d, f): the figures show what there is: no elastic panel for a rigid wing, the
decision variables beside a front; trajectories.csv carries the physical time. Issue 24 (5):
cycle.png readable: no label outside the figure, one unit per axis, the headline numbers in the
title; solve/evaluate --samples N writes trajectories.csv on a uniform grid."""

import csv
import re
from pathlib import Path

import pytest

import flapocp
from flapocp import plots
from flapocp.cli import main
from flapocp.results import TIME_COLUMN, trajectory_unit, with_time, with_unit
from figure_checks import overlapping_texts, texts_outside, units_of

CYCLE = {"tau": [0.0, 0.5], "flap_angle": [0.0, 0.1], "pitch_angle_root": [0.1, 0.2], "lift": [1.0, 0.5],
         "thrust": [0.2, 0.3], "drag": [0.1, 0.1], "power": [3.0, 4.0]}


@pytest.fixture
def figures(monkeypatch: pytest.MonkeyPatch) -> list:
    saved: list = []
    monkeypatch.setattr(plots, "save_figure", lambda figure, path: saved.append(figure))
    return saved


def test_a_rigid_wing_has_no_elastic_panel(figures: list, tmp_path: Path) -> None:
    rigid = {**CYCLE, "tip_deflection": [0.0, 0.0], "tip_twist": [0.0, 0.0]}
    plots.plot_cycle(rigid, "rigid", tmp_path / "c.png", elastic=False)
    plots.plot_cycle(rigid, "rigid, inferred", tmp_path / "c.png")
    flexible = {**CYCLE, "tip_deflection": [0.0, 0.02], "tip_twist": [0.0, 0.01]}
    plots.plot_cycle(flexible, "flexible", tmp_path / "c.png", elastic=True)
    titles = [[ax.get_title() for ax in figure.axes if ax.get_title()] for figure in figures]  # twin axes have none
    assert titles[0] == titles[1] == ["root motion", "forces (one wing)", "root input power"]
    assert titles[2] == ["root motion", "elastic tip motion", "forces (one wing)", "root input power"]


def test_the_front_figure_shows_the_variables_along_the_front(figures: list, tmp_path: Path) -> None:
    columns = {"index": [0, 1, 2], "success": [True, True, False], "dominated": [False] * 3, "knee": [False, True, False],
               "efficiency [-]": [0.81, 0.79, 0.7], "net_thrust [N]": [1.4, 3.2, 6.6],
               "variables.kinematics.frequency [Hz]": [6.0, 7.5, 8.0], "variables.structure.youngs_modulus [Pa]": [5e8, 4e8, 3e8]}
    plots.plot_front(columns, "efficiency", "net_thrust", "t", tmp_path / "f.png",
                     bounds={"kinematics.frequency": (2.0, 8.0), "structure.youngs_modulus": (1e7, 5e8)})
    axes = {ax.get_title(): ax for ax in figures[0].axes}
    assert {"t", "kinematics.frequency", "structure.youngs_modulus"} <= set(axes)
    frequency = axes["kinematics.frequency"]
    assert frequency.get_xlabel() == "net_thrust [N]" and frequency.get_ylabel() == "frequency [Hz]"
    values = list(frequency.lines[0].get_ydata())
    assert values[:2] == [6.0, 7.5] and values[2] != values[2]  # the failed point is left out (NaN)


def test_many_variables_share_one_panel_in_their_boxes(figures: list, tmp_path: Path) -> None:
    names = [f"kinematics.flap.sin.{k}" for k in range(1, 9)]
    columns = {"value": [1.0, 2.0], "success": [True, True],
               **{f"variables.{name} [rad]": [0.0, 0.4] for name in names}}
    plots.plot_sweep(columns, "aero.airspeed", "t", tmp_path / "s.png", bounds={name: (-0.8, 0.8) for name in names})
    (shared,) = [ax for ax in figures[0].axes if ax.get_title() == "decision variables in their boxes"]
    assert len(shared.lines) == len(names) and list(shared.lines[0].get_ydata()) == pytest.approx([0.5, 0.75])


def test_time_column_is_tau_over_the_frequency() -> None:
    columns = with_time({"tau": [0.0, 0.5], "lift": [1.0, 2.0]}, 4.0)
    assert list(columns) == ["tau", TIME_COLUMN, "lift"] and columns[TIME_COLUMN] == [0.0, 0.125]
    assert with_time({"tau": [0.0]}, None) == {"tau": [0.0]}


def test_trajectories_csv_has_the_physical_time(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["evaluate", "bird_scale_rigid", "--out", str(tmp_path)]) == 0  # f = 4 Hz
    capsys.readouterr()
    with open(tmp_path / "trajectories.csv") as stream:
        rows = list(csv.reader(stream))
    assert rows[0][:2] == ["tau [-]", "t [s]"]
    # every header carries its unit, and the new columns are there
    assert all(re.fullmatch(r".+ \[[^\]]+\]", name) for name in rows[0]), rows[0]
    assert {"root_stress [Pa]", "alpha_root [rad]", "alpha_mid [rad]", "alpha_tip [rad]", "stall_margin [rad]"} <= set(rows[0])
    assert all(float(row[1]) == pytest.approx(float(row[0]) / 4.0, rel=1e-10, abs=1e-15) for row in rows[1:])
    assert float(rows[-1][1]) > 0.2  # most of a 0.25 s cycle


HEAVE = {**{k: v for k, v in CYCLE.items() if k != "flap_angle"}, "heave": [0.0, 0.01]}
FLEXIBLE = {**CYCLE, "tip_deflection": [0.0, 0.02], "tip_twist": [0.0, 0.01]}
TITLE = "bird_scale_flexible_stress_limited_max_efficiency\n" + plots.cycle_headline(
    {"efficiency": 0.81234, "mean_lift": 0.5321, "mean_thrust": 0.10123, "mean_power": 1.2345}, "optimal")


def test_the_headline_has_the_numbers_with_their_units() -> None:
    assert TITLE.splitlines()[1] == ("efficiency 0.8123 · mean lift 0.5321 N · mean thrust 0.1012 N · "
                                     "mean power 1.234 W · optimal")
    assert plots.cycle_headline({"efficiency": float("nan"), "mean_lift": 1.0}, "infeasible") == "mean lift 1 N · infeasible"


@pytest.mark.parametrize("columns, elastic", [(CYCLE, False), (FLEXIBLE, True), (HEAVE, False)],
                         ids=["rigid", "flexible", "heave"])
def test_cycle_png_labels_stay_inside_with_one_unit_per_axis(figures: list, tmp_path: Path, columns: dict,
                                                            elastic: bool) -> None:
    reference = {**columns, "thrust": [0.1, 0.2], "power": [2.0, 3.0]}
    plots.plot_cycle(columns, TITLE, tmp_path / "c.png", reference=reference, reference_label="best one-harmonic (0.8)",
                     elastic=elastic)
    (figure,) = figures
    assert texts_outside(figure) == []
    assert figure.get_suptitle() == TITLE
    for ax in figure.axes:
        assert len(units_of(ax.get_ylabel())) == 1, ax.get_ylabel()  # one unit per axis, and one there is
    assert {ax.get_xlabel() for ax in figure.axes if ax.get_xlabel()} == {"τ = f t [-]"}
    assert overlapping_texts(figure, gap=4) == []


def test_cycle_png_names_the_tip_twist_apart_from_the_root_pitch_and_gives_the_signs(figures: list,
                                                                                     tmp_path: Path) -> None:
    """A new user's review: θ named both the root pitch and the tip twist, and w's sign was not said.
    The names are docs/metrics.md's (θ_root; w(b) positive down, ϑ(b) positive nose up)."""
    plots.plot_cycle(FLEXIBLE, "flexible", tmp_path / "c.png", elastic=True)
    plots.plot_cycle(HEAVE, "heave", tmp_path / "c.png", elastic=False)
    flexible, heave = figures
    labels = {ax.get_ylabel() for ax in flexible.axes}
    assert {"tip deflection w(b), + down [m]", "elastic tip twist ϑ(b), + nose up [rad]"} <= labels
    lines = {line.get_label() for ax in flexible.axes for line in ax.get_lines()}
    assert {"root pitch θ_root", "tip deflection w(b)", "elastic tip twist ϑ(b)"} <= lines
    assert "root pitch θ_root [rad]" in {ax.get_ylabel() for ax in heave.axes}


def test_sweep_title_clears_the_panel_titles(figures: list, tmp_path: Path) -> None:
    """A new user's review: sweep.png's title overlapped "forces (one wing)" and "input power"."""
    columns = {"value [Hz]": [2.0, 3.0, 4.0], "success": [True] * 3, "mean_lift [N]": [0.8] * 3,
               "mean_thrust [N]": [0.5, 0.9, 1.4], "mean_drag [N]": [0.1] * 3, "net_thrust [N]": [0.4, 0.8, 1.2],
               "mean_power [W]": [3.3, 6.0, 9.1], "efficiency [-]": [0.77, 0.8, 0.81], "spectral_radius [-]": [0.0] * 3,
               **{f"variables.kinematics.{name} [rad]": [0.1, 0.2, 0.3]
                  for name in ("flap_amplitude", "pitch_mean", "pitch_amplitude", "phase")}}
    title = "bird_scale_max_efficiency: sweep of kinematics.frequency"
    plots.plot_sweep(columns, "kinematics.frequency", title, tmp_path / "s.png", xlabel="kinematics.frequency [Hz]")
    (figure,) = figures
    assert figure.get_suptitle() == title
    # 4 pixels apart or more (tight_layout left 2: the letters touched)
    assert texts_outside(figure) == [] and overlapping_texts(figure, gap=4) == []


def test_samples_write_trajectories_on_a_uniform_grid(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    from flapocp import animation

    drawn: list = []  # the figures' columns and titles (not drawn here: test_cycle_png_... draws them)
    monkeypatch.setattr(plots, "plot_cycle", lambda columns, title, *a, **k: drawn.append((columns, title)))
    monkeypatch.setattr(animation, "write_cycle_gif", lambda columns, wing, path, title, *a, **k: drawn.append((columns, title)))
    assert main(["evaluate", "bird_scale_flexible", "--out", str(tmp_path), "--samples", "401"]) == 0
    capsys.readouterr()
    with open(tmp_path / "trajectories.csv") as stream:
        rows = list(csv.reader(stream))
    grid = flapocp.evaluate(flapocp.load("bird_scale_flexible")).trajectories  # the collocation grid's columns
    names = [name for name in grid if name != "tau"]
    assert rows[0] == ["tau [-]", "t [s]", *(with_unit(name, trajectory_unit(name)) for name in names)]
    assert len(rows) == 1 + 401
    tau = [float(row[0]) for row in rows[1:]]
    assert tau == pytest.approx([i / 400 for i in range(401)], abs=1e-12)
    # tau = k/40 is a sample and an interval start: the collocation grid's row
    for row in rows[1::10]:
        at = grid["tau"].index(round(float(row[0]), 12))
        assert [float(v) for v in row[2:]] == pytest.approx([grid[name][at] for name in names], rel=1e-9, abs=1e-12)
    # the figures are drawn from the same samples, under the headline
    assert [len(columns["tau"]) for columns, _ in drawn] == [401, 401]
    name, headline = drawn[0][1].splitlines()
    assert name == "bird_scale_flexible" and re.fullmatch(
        r"efficiency \S+ · mean lift \S+ N · mean thrust \S+ N · mean power \S+ W · converged", headline), headline


@pytest.mark.parametrize("value", ["1", "0", "-4", "2.5", "ten", ""])
@pytest.mark.parametrize("command", ["solve", "evaluate"])
def test_a_bad_sample_count_is_one_line_and_exit_2(command: str, value: str, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as exit_:
        main([command, "bird_scale_rigid", "--out", str(tmp_path / "x"), "--samples", value])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err == f"error: flapocp {command}: argument --samples: must be an integer >= 2, got {value!r} (allowed: an integer >= 2)\n"
    assert not (tmp_path / "x").exists()


def test_samples_need_out(capsys: pytest.CaptureFixture) -> None:
    assert main(["evaluate", "bird_scale_rigid", "--samples", "100"]) == 2
    assert capsys.readouterr().err == ("error: flapocp evaluate: argument --samples: needs --out DIR (it sets the grid "
                                       "of DIR/trajectories.csv) (allowed: --samples N with --out DIR)\n")
    assert main(["evaluate", "bird_scale_rigid", "--aero", "uvlm", "--out", "unused", "--samples", "100"]) == 2
    assert capsys.readouterr().err == ("error: flapocp evaluate: argument --samples: not with --aero uvlm (which writes "
                                       "uvlm.json only) (allowed: --samples N with --aero strips)\n")


def test_solve_samples_write_the_optimum_on_a_uniform_grid(tmp_path: Path, capsys: pytest.CaptureFixture,
                                                          monkeypatch: pytest.MonkeyPatch, named_optimum) -> None:
    import flapocp.api

    optimum = named_optimum("bird_scale_max_efficiency")  # the session's solve: the CLI writes it
    monkeypatch.setattr(flapocp.api, "solve", lambda *a, **k: optimum)
    assert main(["solve", "bird_scale_max_efficiency", "--out", str(tmp_path), "--samples", "64"]) == 0
    capsys.readouterr()
    with open(tmp_path / "trajectories.csv") as stream:
        rows = list(csv.reader(stream))
    assert len(rows) == 1 + 64 and [float(row[0]) for row in rows[1:]] == pytest.approx([i / 63 for i in range(64)])
    assert float(rows[-1][1]) == pytest.approx(1 / optimum.variables["kinematics.frequency"])  # t [s] of tau = 1
    sampled = optimum.sample(64)
    assert [float(row[rows[0].index("lift [N]")]) for row in rows[1:]] == pytest.approx(sampled["lift"], rel=1e-11)
