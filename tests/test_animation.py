"""Issue 17 (9): cycle.gif, the wing surface over one cycle: its geometry (signs of flap and
pitch, the elastic part and its exaggeration), the written GIF, and --exaggerate on the CLI.
Issue 24 (5): its labels inside the frame, one unit per axis, the headline in the title."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from figure_checks import overlapping_texts, texts_outside, units_of

from flapocp import animation, plots
from flapocp.cli import main
from flapocp.model.structure import bending_shapes, torsion_shapes
from flapocp.spec import Wing

WING = Wing(semi_span=0.5, chord=0.12, pitch_axis=0.25)
Y = np.linspace(0.0, WING.semi_span, 11)
ZERO = np.zeros_like(Y)
TAU = [0.0, 0.25, 0.5, 0.75, 1.0]
# a flexible wing's columns: two bending and one torsion modal amplitudes (unit tip value)
FLEXIBLE = {"tau": TAU, "flap_angle": [0.0, 0.4, 0.0, -0.4, 0.0], "pitch_angle_root": [0.2, 0.0, -0.2, 0.0, 0.2],
            "bending_1": [0.0, 0.03, 0.0, -0.03, 0.0], "bending_2": [0.0, -0.005, 0.0, 0.005, 0.0],
            "torsion_1": [0.05, 0.0, -0.05, 0.0, 0.05],
            "tip_deflection": [0.0, 0.025, 0.0, -0.025, 0.0], "tip_twist": [0.05, 0.0, -0.05, 0.0, 0.05]}


def test_positive_flap_puts_the_tip_below_the_root() -> None:
    X, Ys, Z = animation.wing_surface(0.3, 0.0, ZERO, ZERO, Y, WING)
    assert np.all(Z[:, -1] < Z[:, 0] - 0.1)  # tip 0.5 sin 0.3 = 0.15 m down, every chord station
    assert Ys[0, -1] == pytest.approx(0.5 * np.cos(0.3)) and np.all(X[0] > X[-1])  # LE ahead (+x)
    _, _, up = animation.wing_surface(-0.3, 0.0, ZERO, ZERO, Y, WING)
    assert np.all(up[:, -1] > up[:, 0])


def test_positive_pitch_puts_the_leading_edge_above_the_trailing_edge() -> None:
    X, _, Z = animation.wing_surface(0.0, 0.2, ZERO, ZERO, Y, WING)
    assert np.all(Z[0] > Z[-1]) and np.all(Z[0] > 0) and np.all(Z[-1] < 0)  # about the quarter chord
    assert Z[0, 0] == pytest.approx(0.25 * 0.12 * np.sin(0.2)) and Z[-1, 0] == pytest.approx(-0.75 * 0.12 * np.sin(0.2))
    assert X[0, 0] - X[-1, 0] == pytest.approx(0.12 * np.cos(0.2))
    _, _, both = animation.wing_surface(0.3, 0.2, ZERO, ZERO, Y, WING)  # flapped and pitched together
    assert np.all(both[0] > both[-1]) and np.all(both[:, -1] < both[:, 0])


def test_elastic_deflection_is_down_and_twist_nose_up() -> None:
    w, twist = 0.05 * (Y / Y[-1]) ** 2, 0.1 * Y / Y[-1]
    _, _, rigid = animation.wing_surface(0.0, 0.0, ZERO, ZERO, Y, WING)
    _, _, bent = animation.wing_surface(0.0, 0.0, w, ZERO, Y, WING)
    assert bent[:, -1] == pytest.approx(rigid[:, -1] - 0.05)
    _, _, twisted = animation.wing_surface(0.0, 0.0, ZERO, twist, Y, WING)
    assert twisted[0, -1] > twisted[-1, -1] and twisted[0, 0] == twisted[-1, 0] == 0.0  # root untwisted
    _, _, heaved = animation.wing_surface(0.02, 0.0, ZERO, ZERO, Y, WING, heave=True)  # heave h down
    assert heaved == pytest.approx(rigid - 0.02)


def test_the_modal_columns_give_the_exact_elastic_field() -> None:
    w, twist = animation.elastic_field(FLEXIBLE, Y, WING.semi_span)
    W, T = bending_shapes(Y, WING.semi_span, 2)[0], torsion_shapes(Y, WING.semi_span, 1)[0]
    assert w == pytest.approx(np.outer(FLEXIBLE["bending_1"], W[0]) + np.outer(FLEXIBLE["bending_2"], W[1]))
    assert twist == pytest.approx(np.outer(FLEXIBLE["torsion_1"], T[0]))
    assert w[:, -1] == pytest.approx(FLEXIBLE["tip_deflection"]) and w[:, 0] == pytest.approx(0.0)
    tips_only = {key: FLEXIBLE[key] for key in ("tau", "tip_deflection", "tip_twist")}
    w_tip, twist_tip = animation.elastic_field(tips_only, Y, WING.semi_span)  # the first mode, scaled
    assert w_tip == pytest.approx(np.outer(FLEXIBLE["tip_deflection"], W[0]))
    assert twist_tip[:, -1] == pytest.approx(FLEXIBLE["tip_twist"])


def test_exaggeration_scales_only_the_elastic_part() -> None:
    rigid = animation.cycle_surfaces(FLEXIBLE, WING, elastic=False, frames=8)[1]
    assert animation.cycle_surfaces(FLEXIBLE, WING, 5.0, elastic=False, frames=8)[1] == pytest.approx(rigid)
    bending = {key: value for key, value in FLEXIBLE.items() if not key.startswith(("torsion", "tip_twist"))}
    one = animation.cycle_surfaces(bending, WING, 1.0, frames=8)[1]
    three = animation.cycle_surfaces(bending, WING, 3.0, frames=8)[1]
    assert np.abs(one - rigid).max() > 1e-3
    assert three - rigid == pytest.approx(3.0 * (one - rigid), abs=1e-12)  # w enters linearly
    assert three[:, :, :, 0] == pytest.approx(rigid[:, :, :, 0])  # the root moves rigidly
    twisted = {key: value for key, value in FLEXIBLE.items() if not key.startswith(("bending", "tip_deflection"))}
    tau, surfaces = animation.cycle_surfaces({**twisted, "flap_angle": [0.0] * 5}, WING, 3.0, frames=4)
    X, _, Z = surfaces[0]  # tau = 0: root pitch 0.2, tip twist 0.05, times 3
    assert tau[0] == 0.0 and np.arctan2(Z[0] - Z[-1], X[0] - X[-1])[[0, -1]] == pytest.approx([0.2, 0.2 + 3 * 0.05])


def test_the_gif_is_written_with_one_frame_per_instant(tmp_path: Path) -> None:
    path = tmp_path / "cycle.gif"
    animation.write_cycle_gif(FLEXIBLE, WING, path, "flexible", exaggerate=2.0, frames=12)
    with Image.open(path) as image:
        assert image.format == "GIF" and image.n_frames == 12 and image.size == (400, 320)
    assert [p.name for p in tmp_path.iterdir()] == ["cycle.gif"]  # written atomically, no temporary left
    rigid = {key: FLEXIBLE[key] for key in ("tau", "flap_angle", "pitch_angle_root")}
    animation.write_cycle_gif(rigid, WING, path, "rigid")
    with Image.open(path) as image:
        assert image.n_frames == animation.FRAMES
    with pytest.raises(ValueError, match="exaggerate"):
        animation.write_cycle_gif(rigid, WING, path, exaggerate=0.0)


def test_evaluate_out_writes_the_gif(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "evaluated"
    assert main(["evaluate", "bird_scale_rigid", "--out", str(out), "--exaggerate", "2"]) == 0
    assert capsys.readouterr().out.endswith(f"written  {out}/solution.json, trajectories.csv, cycle.png, cycle.gif\n")
    with Image.open(out / "cycle.gif") as image:
        assert image.n_frames == animation.FRAMES


@pytest.mark.parametrize("args", [["evaluate", "bird_scale_rigid"], ["solve", "bird_scale_max_efficiency"]])
def test_out_holding_only_a_gif_is_refused_before_any_work(
    args: list[str], tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch,
) -> None:
    import flapocp.api

    def no_work(*_: object, **__: object) -> None:
        raise AssertionError("work started before --out was checked")

    monkeypatch.setattr(flapocp.api, "evaluate", no_work)
    monkeypatch.setattr(flapocp.api, "solve", no_work)
    (tmp_path / "cycle.gif").write_text("old\n")
    assert main([*args, "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err == f"error: {tmp_path}: --out: already holds cycle.gif (allowed: a new folder, or --force)\n"
    assert (tmp_path / "cycle.gif").read_text() == "old\n"


@pytest.mark.parametrize("command", ["evaluate", "solve"])
@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "big"])
def test_exaggerate_must_be_positive(command: str, value: str, capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as exit_:
        main([command, "bird_scale_max_efficiency", "--exaggerate", value])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"error: flapocp {command}: argument --exaggerate: must be")


def test_the_animation_does_not_load_casadi() -> None:
    code = "import sys, flapocp.animation; assert 'casadi' not in sys.modules"
    assert subprocess.run([sys.executable, "-c", code], timeout=120).returncode == 0


HEADLINE = "bird_scale_flexible_stress_limited_max_efficiency\n" + plots.cycle_headline(
    {"efficiency": 0.35191, "mean_lift": 0.45581, "mean_thrust": 2.2271, "mean_power": 24.661}, "optimal")


@pytest.mark.parametrize("flap", [0.0, 0.4, 1.0], ids=["flat", "flapping", "large flap"])
def test_gif_labels_stay_inside_the_frame(flap: float) -> None:
    columns = {**FLEXIBLE, "flap_angle": [flap * v / 0.4 for v in FLEXIBLE["flap_angle"]]}
    tau, surfaces = animation.cycle_surfaces(columns, WING)
    figure, ax, clock = animation.cycle_figure(surfaces, WING, HEADLINE)
    try:
        for i in (0, len(tau) // 3):
            drawn = animation.draw_frame(ax, clock, surfaces[i], tau[i])
            assert texts_outside(figure) == []
            for artist in drawn:
                artist.remove()
        assert [units_of(axis.get_label_text()) for axis in (ax.xaxis, ax.yaxis, ax.zaxis)] == [["m"]] * 3
        assert figure.get_suptitle().replace("\n", " ") == HEADLINE.replace("\n", " ")  # wrapped, not cut
    finally:
        animation.plt.close(figure)


#: bird_scale_flexible's cycle, roughly: flap amplitude 0.6 rad, the tip bending 0.45 m (a tall, thin box)
SOFT = {**FLEXIBLE, "flap_angle": [1.5 * v for v in FLEXIBLE["flap_angle"]],
        "bending_1": [15 * v for v in FLEXIBLE["bending_1"]],
        "tip_deflection": [18 * v for v in FLEXIBLE["tip_deflection"]]}


def _gif_figure(title: str, exaggerate: float = 1.0, columns: dict = SOFT) -> tuple:
    tau, surfaces = animation.cycle_surfaces(columns, WING, exaggerate)
    figure, ax, clock = animation.cycle_figure(surfaces, WING, title)
    animation.draw_frame(ax, clock, surfaces[0], tau[0])
    return figure, ax


@pytest.mark.parametrize("columns", [FLEXIBLE, SOFT], ids=["stiff", "soft"])
@pytest.mark.parametrize("exaggerate", [1.0, 3.0])
def test_gif_texts_do_not_overlap(exaggerate: float, columns: dict) -> None:
    """A new user's review: the z label sat on the z tick labels, the two x tick labels on each other."""
    figure, ax = _gif_figure(HEADLINE, exaggerate, columns)
    try:  # x and y labels are slanted: their upright boxes cover more than their letters
        assert overlapping_texts(figure, (ax.xaxis.label, ax.yaxis.label)) == []
    finally:
        animation.plt.close(figure)


def test_gif_minus_signs_clear_the_z_tick_marks() -> None:
    """A new user's review: a centred -0.4 had its minus sign on the tick mark and read 0.4."""
    figure, ax = _gif_figure(HEADLINE)
    try:
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        low, high = ax.get_zlim()
        ticks = [tick for tick in ax.zaxis.get_major_ticks() if low <= tick.get_loc() <= high]
        assert any(tick.label1.get_text().startswith("\N{MINUS SIGN}") for tick in ticks)
        for tick in ticks:  # the labels on the right of the z axis, 2 pixels or more beyond its tick's end
            mark = tick.tick1line.get_window_extent(renderer)
            assert tick.label1.get_window_extent(renderer).x0 >= mark.x1 + 2, tick.label1.get_text()
    finally:
        animation.plt.close(figure)


def test_a_long_title_is_wrapped_clear_of_the_frame_edges(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A new user's review: with --exaggerate 3 the title ran to the frame's edges."""
    titles: list = []  # the title as drawn, its box and the frame's width (pixels)
    figure_of = animation.cycle_figure

    def spy(*args: object, **kwargs: object) -> tuple:
        figure, ax, clock = figure_of(*args, **kwargs)
        figure.canvas.draw()
        box = figure._suptitle.get_window_extent(figure.canvas.get_renderer())
        titles.append((figure.get_suptitle(), box, figure.bbox.width))
        return figure, ax, clock

    monkeypatch.setattr(animation, "cycle_figure", spy)
    animation.write_cycle_gif(FLEXIBLE, WING, tmp_path / "cycle.gif", HEADLINE, exaggerate=3.0, frames=2)
    ((text, box, width),) = titles
    assert text.replace("\n", " ") == HEADLINE.replace("\n", " ") + ", elastic part x3"
    lines = text.splitlines()
    assert len(lines) == 3 and lines[1].endswith(" ·")  # broken after a separator, into even lines
    assert abs(len(lines[1]) - len(lines[2])) < 0.5 * len(lines[1])
    assert box.x0 >= 0.03 * width and box.x1 <= 0.97 * width


# ------------------------------------------------------------------ free flight: the body pitching (issue 28)

#: A free-flying bird's columns: the rigid wing flapping and the body pitching nose up to 0.2 rad.
FREE = {"tau": TAU, "flap_angle": [0.0, 0.4, 0.0, -0.4, 0.0], "pitch_angle_root": [0.0] * 5,
        "theta_b": [0.0, 0.2, 0.0, -0.1, 0.0]}
BODY = animation.BodyShape(shoulder_x=-0.02, shoulder_z=0.03, nose=0.1, tail_end=-0.25, tail_span=0.2,
                           tail_chord=0.1)


def test_the_wing_is_hinged_at_the_shoulder_and_pitched_with_the_body() -> None:
    tau, surfaces = animation.cycle_surfaces(FREE, WING, frames=4, body=BODY)  # tau 0, 0.25, 0.5, 0.75
    level = animation.cycle_surfaces({k: FREE[k] for k in ("tau", "flap_angle", "pitch_angle_root")}, WING, frames=4)[1]
    X, _, Z = surfaces[0]  # theta_b = 0: the wing moved to the shoulder only
    assert X == pytest.approx(level[0][0] - 0.02) and Z == pytest.approx(level[0][2] + 0.03)
    X, Ys, Z = surfaces[1]  # theta_b = 0.2: every point turned nose up about the CoM
    x, z = level[1][0] - 0.02, level[1][2] + 0.03
    assert X == pytest.approx(x * np.cos(0.2) - z * np.sin(0.2)) and Z == pytest.approx(x * np.sin(0.2) + z * np.cos(0.2))
    assert Ys == pytest.approx(level[1][1])
    root_le, root_te = surfaces[1][:, 0, 0], surfaces[1][:, -1, 0]  # nose up: the leading edge above the trailing edge
    assert root_le[2] > root_te[2] and np.arctan2(root_le[2] - root_te[2], root_le[0] - root_te[0]) == pytest.approx(0.2)


def test_the_body_outline_pitches_nose_up() -> None:
    tau = np.array([0.0, 0.25, 0.75])
    outlines = animation.body_outlines(FREE, tau, BODY)
    nose, com, tail = outlines[1][:, 0], outlines[1][:, 1], outlines[1][:, 2]
    assert com == pytest.approx([0.0, 0.0, 0.0])
    assert nose == pytest.approx([0.1 * np.cos(0.2), 0.0, 0.1 * np.sin(0.2)]) and tail[2] < 0.0  # nose up, tail down
    assert outlines[2][2, 0] < 0.0 < outlines[2][2, 2]  # theta_b = -0.1: nose down, tail up
    assert outlines[0][2] == pytest.approx(0.0)  # level: all on z = 0


def test_the_shape_of_a_free_flying_problem() -> None:
    from flapocp.spec import load_problem

    problem = load_problem("pigeon_free_flight")
    body = animation.body_shape(problem)
    assert (body.shoulder_x, body.shoulder_z) == (problem.value("flight.wing_root.x"), problem.value("flight.wing_root.z"))
    area, aspect = problem.value("flight.tail.area"), problem.value("flight.tail.aspect_ratio")
    assert body.tail_span * body.tail_chord == pytest.approx(area) and body.tail_span / body.tail_chord == pytest.approx(aspect)
    assert body.tail_end + 0.75 * body.tail_chord == pytest.approx(problem.value("flight.tail.x"))  # quarter chord, from the trailing edge
    assert animation.body_shape(problem, {"flight.wing_root.x": 0.05}).shoulder_x == 0.05  # a solution's free value
    assert animation.body_shape(load_problem("bird_scale_rigid")) is None


def test_the_free_flight_gif_draws_the_body(tmp_path: Path) -> None:
    path = tmp_path / "cycle.gif"
    animation.write_cycle_gif(FREE, WING, path, "free flight", frames=6, body=BODY)
    with Image.open(path) as image:
        assert image.n_frames == 6 and image.size == (400, 320)
        image.seek(1)  # theta_b = 0.2 at tau = 1/6 (interpolated): a black body line is drawn
        pixels = np.asarray(image.convert("RGB"), dtype=int)
    assert np.sum(np.all(pixels < 40, axis=-1)) > 50
    tau, surfaces = animation.cycle_surfaces(FREE, WING, body=BODY)
    figure, ax, clock = animation.cycle_figure(surfaces, WING, HEADLINE, animation.body_outlines(FREE, tau, BODY))
    try:
        drawn = animation.draw_frame(ax, clock, surfaces[0], tau[0], animation.body_outlines(FREE, tau, BODY)[0], 0.1)
        assert texts_outside(figure) == [] and "θ_b = +5.7°" in clock.get_text()
        assert len(drawn) == 5  # surface, leading edge, body line, CoM, tail plate
    finally:
        animation.plt.close(figure)
