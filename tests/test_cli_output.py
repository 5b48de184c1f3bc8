"""What a user sees must be true: --version, --json everywhere a result is printed, quiet broken
pipes, units on every printed and written number, --out that never overwrites by accident."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from flapocp.cli import _json_value, _print_solution, unit_headers
from flapocp.version import __version__
from cli_runner import run_main



def test_version_prints_the_package_version(capsys: pytest.CaptureFixture) -> None:
    code, out, err = run_main(["--version"], capsys)
    assert code == 0 and out == f"flapocp {__version__}\n" and err == ""
    assert re.fullmatch(r"flapocp \d+\.\d+\.\d+\n", out)


def test_list_json_is_names_and_descriptions(capsys: pytest.CaptureFixture) -> None:
    code, out, err = run_main(["list", "--json"], capsys)
    assert code == 0 and err == ""
    listing = json.loads(out)
    assert isinstance(listing, list) and all(set(item) == {"name", "description"} for item in listing)
    names = [item["name"] for item in listing]
    assert "bird_scale_rigid" in names and names == sorted(names)
    code, table, _ = run_main(["list"], capsys)
    assert [line.split()[0] for line in table.splitlines()] == names


@pytest.mark.parametrize("args", [["list"], ["list", "--json"], ["modes", "bird_scale_flexible", "--json"], ["--help"]])
def test_a_closed_stdout_ends_quietly(args: list[str]) -> None:
    """``flapocp list | head -1``: the reader is gone before anything is written. Without the
    handling, Python prints 'Exception ignored ... BrokenPipeError' and exits 120."""
    process = subprocess.Popen([sys.executable, "-m", "flapocp", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader exits at once (the child is still importing)
    err = process.stderr.read().decode()
    process.stderr.close()
    code = process.wait(timeout=120)
    assert err == "" and code in (0, 1), (code, err)
    if args != ["--help"]:  # argparse's help exits 0 from inside argparse (tiny output)
        assert code == 1


def test_table_prints_the_spectral_radius_with_6_digits_and_units(capsys: pytest.CaptureFixture) -> None:
    doc = {
        "problem": "p", "status": "optimal", "success": True,
        "solver": {"return_status": "Solve_Succeeded", "iterations": 3, "wall_time_s": 0.5},
        "objective": {"sense": "maximize", "metric": "mean_lift", "value": 0.8},
        "variables": {"kinematics.frequency": 4.5, "structure.youngs_modulus": 1e8, "kinematics.flap.sin.1": 0.3},
        "metrics": {"mean_lift": 0.8, "mean_power": 10.0, "efficiency": 0.5, "peak_root_stress": None},
        "stability": {"spectral_radius": 0.14938720962120805, "spectral_radius_check": 0.14938720958900867},
        "verification": {"periodicity_defect": 4.06e-08, "refinement_intervals": 80},
    }
    _print_solution(doc)
    out = capsys.readouterr().out
    assert "stability spectral radius 0.149387 (check 0.149387)\n" in out
    assert "0.14938720962120805" not in out
    assert "objective maximize mean_lift = 0.8 N\n" in out
    assert re.search(r"kinematics\.frequency\s+4\.5 Hz\n", out)
    assert re.search(r"structure\.youngs_modulus\s+1e\+08 Pa\n", out)
    assert re.search(r"kinematics\.flap\.sin\.1\s+0\.3 rad\n", out)
    assert re.search(r"mean_lift\s+0\.8 N\n", out) and re.search(r"mean_power\s+10 W\n", out)
    assert re.search(r"efficiency\s+0\.5 -\n", out)
    assert re.search(r"peak_root_stress\s+nan Pa\n", out)  # a failed check keeps its unit
    assert re.search(r"periodicity_defect\s+4\.06e-08 -\n", out)
    assert re.search(r"refinement_intervals\s+80\n", out)


def test_table_prints_nan_for_a_missing_spectral_radius(capsys: pytest.CaptureFixture) -> None:
    doc = {"problem": "p", "status": "error", "success": False,
           "solver": {"return_status": "x", "iterations": 0, "wall_time_s": 0.0},
           "metrics": {}, "stability": {"spectral_radius": None, "spectral_radius_check": None}, "verification": {}}
    _print_solution(doc)
    assert "stability spectral radius nan (check nan)\n" in capsys.readouterr().out


def test_unit_headers_name_the_metrics_units() -> None:
    columns = {"index": [0], "value": [2.0], "status": ["optimal"], "mean_lift": [1.0], "efficiency": [0.5],
               "peak_root_stress": [1e6], "spectral_radius": [0.1], "spectral_radius_check": [0.1],
               "variables.kinematics.frequency": [4.0], "price.mean_lift >= 0.8 N": [0.1], "periodicity_defect": [0.0],
               "iterations": [3], "wall_time_s": [0.1]}
    renamed = unit_headers(columns, {"value": "Hz"})
    assert list(renamed) == [
        "index", "value [Hz]", "status", "mean_lift [N]", "efficiency [-]", "peak_root_stress [Pa]",
        "spectral_radius [-]", "spectral_radius_check [-]", "variables.kinematics.frequency [Hz]",
        "price.mean_lift >= 0.8 N", "periodicity_defect [-]", "iterations", "wall_time_s",
    ]
    assert list(renamed.values()) == list(columns.values())


@pytest.mark.parametrize("key, unit", [
    ("flight.tail.area", "m^2"), ("flight.tail.incidence", "rad"), ("flight.tail.lift_slope", "1/rad"),
    ("flight.tail.aspect_ratio", ""), ("flight.wing_root.x", "m"), ("flight.wing_root.z", "m"),
    ("flight.pitch_inertia", "kg m^2"), ("flight.mass", "kg"), ("kinematics.frequency", "Hz"),
    ("kinematics.flap.sin.1", "rad"), ("constraints.mean_lift.min", "N"),
    ("flight.tail", None), ("flight.tail.nosuch", None), ("nosuch.key", None),  # no number's key: no unit
])
def test_nested_flight_keys_have_their_fields_units(key: str, unit: str | None) -> None:
    from flapocp.cli.output import _key_unit

    assert _key_unit(key) == unit


def test_the_table_and_csv_headers_give_nested_variables_units(capsys: pytest.CaptureFixture) -> None:
    _print_solution({"problem": "p", "status": "optimal", "success": True, "metrics": {},
                     "solver": {"return_status": "Solve_Succeeded", "iterations": 3, "wall_time_s": 0.5},
                     "objective": {"sense": "minimize", "metric": "cost_of_transport", "value": 1.0},
                     "stability": {"spectral_radius": 0.5, "spectral_radius_check": 0.5}, "verification": {},
                     "variables": {"flight.tail.area": 0.002, "flight.tail.incidence": 0.31, "flight.wing_root.x": 0.01}})
    out = capsys.readouterr().out
    assert re.search(r"flight\.tail\.area\s+0\.002 m\^2\n", out)
    assert re.search(r"flight\.tail\.incidence\s+0\.31 rad\n", out)
    assert re.search(r"flight\.wing_root\.x\s+0\.01 m\n", out)
    assert list(unit_headers({"variables.flight.tail.area": [0.002], "variables.flight.wing_root.z": [0.0]})) == [
        "variables.flight.tail.area [m^2]", "variables.flight.wing_root.z [m]"]


def test_plots_read_headers_with_units_and_label_axes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from flapocp import plots

    figures = []
    monkeypatch.setattr(plots, "save_figure", lambda figure, path: figures.append(figure))
    columns = unit_headers({
        "index": [0, 1], "value": [2.0, 4.0], "status": ["optimal"] * 2, "success": [True, True],
        "mean_lift": [1.0, 2.0], "mean_thrust": [1.0, 2.0], "mean_drag": [0.1, 0.2], "net_thrust": [0.9, 1.8],
        "mean_power": [3.0, 4.0], "efficiency": [0.4, 0.5], "spectral_radius": [0.0, 0.1],
        "dominated": [False, False], "knee": [False, False],
    }, {"value": "Hz"})
    plots.plot_sweep(columns, "kinematics.frequency", "t", tmp_path / "s.png", xlabel="kinematics.frequency [Hz]")
    plots.plot_front(columns, "efficiency", "net_thrust", "t", tmp_path / "f.png")
    sweep_axes, front_axes = figures[0].axes, figures[1].axes
    assert sweep_axes[2].get_xlabel() == "kinematics.frequency [Hz]"
    assert [ax.get_ylabel() for ax in sweep_axes] == ["force [N]", "mean_power [W]", "efficiency [-]", "spectral_radius [-]"]
    assert list(sweep_axes[1].lines[0].get_ydata()) == [3.0, 4.0]  # read from "mean_power [W]"
    assert (front_axes[0].get_xlabel(), front_axes[0].get_ylabel()) == ("efficiency [-]", "net_thrust [N]")


def test_evaluate_out_writes_the_files_of_solve(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "evaluated"
    code, stdout, _ = run_main(["evaluate", "bird_scale_rigid", "--out", str(out)], capsys)
    assert code == 0
    assert stdout.endswith(f"written  {out}/solution.json, trajectories.csv, cycle.png, cycle.gif\n")
    assert sorted(path.name for path in out.iterdir()) == ["cycle.gif", "cycle.png", "solution.json", "trajectories.csv"]
    doc = json.loads((out / "solution.json").read_text())
    assert doc["problem"] == "bird_scale_rigid" and doc["success"] and "objective" not in doc
    assert (out / "trajectories.csv").read_text().startswith("tau [-],t [s],")
    assert (out / "cycle.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "args, existing",
    [
        (["evaluate", "bird_scale_rigid"], "solution.json"),
        (["solve", "bird_scale_max_efficiency"], "solution.json"),
        (["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "2,4"], "sweep.csv"),
        (["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,net_thrust", "--points", "2"], "front.csv"),
    ],
)
def test_out_that_holds_a_result_is_refused_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch, args: list[str], existing: str,
) -> None:
    import flapocp.api
    import flapocp.studies.pareto
    import flapocp.studies.sweep

    def no_work(*_: object, **__: object) -> None:
        raise AssertionError("work started before --out was checked")

    for module, name in ((flapocp.api, "evaluate"), (flapocp.api, "solve"), (flapocp.studies.sweep, "sweep"),
                         (flapocp.studies.pareto, "front")):
        monkeypatch.setattr(module, name, no_work)
    (tmp_path / existing).write_text("old\n")
    code, out, err = run_main([*args, "--out", str(tmp_path)], capsys)
    assert code == 2 and out == ""
    assert err == f"error: {tmp_path}: --out: already holds {existing} (allowed: a new folder, or --force)\n"
    assert (tmp_path / existing).read_text() == "old\n"
    assert sorted(path.name for path in tmp_path.iterdir()) == [existing]


def test_force_overwrites_a_result(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    (tmp_path / "solution.json").write_text("old\n")
    code, _, err = run_main(["evaluate", "bird_scale_rigid", "--out", str(tmp_path), "--force"], capsys)
    assert code == 0, err
    assert json.loads((tmp_path / "solution.json").read_text())["problem"] == "bird_scale_rigid"
    assert not [path for path in tmp_path.iterdir() if path.name.startswith(".")]  # no staging folder left


def test_out_that_is_a_file_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    code, _, err = run_main(["evaluate", "bird_scale_rigid", "--out", str(target), "--force"], capsys)
    assert code == 2 and err == f"error: {target}: --out: is a file, not a folder (allowed: a new folder)\n"


def test_out_that_cannot_be_written_is_refused_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch,
) -> None:
    import tempfile

    import flapocp.api

    monkeypatch.setattr(flapocp.api, "evaluate", lambda problem: pytest.fail("work started"))
    real = tempfile.TemporaryFile

    def refusing(*args, dir=None, **kwargs):  # the --out check's probe file in tmp_path is refused
        if dir is not None and Path(dir) == tmp_path:
            raise PermissionError(13, "Permission denied")
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "TemporaryFile", refusing)
    out = tmp_path / "new" / "deeper"
    code, _, err = run_main(["evaluate", "bird_scale_rigid", "--out", str(out)], capsys)
    assert code == 2
    assert err == f"error: {out}: --out: cannot write in {tmp_path} (permission denied) (allowed: a writable folder)\n"


def test_a_failed_write_leaves_no_result(tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch) -> None:
    """The files of one result reach --out together: a plot that fails leaves no solution.json."""
    from flapocp import plots

    def broken_plot(*_: object, **__: object) -> None:
        raise RuntimeError("plot failed")

    monkeypatch.setattr(plots, "plot_cycle", broken_plot)
    out = tmp_path / "new"
    code, _, err = run_main(["evaluate", "bird_scale_rigid", "--out", str(out)], capsys)
    assert code == 3 and err.startswith("internal error: RuntimeError at ") and "plot failed" in err
    assert not out.exists()


def test_sweep_json_is_one_document_with_rows_and_paths(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "sweep"
    code, stdout, err = run_main(["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "2:8:4",
                                  "--workers", "1", "--out", str(out), "--json"], capsys)
    assert code == 0
    doc = json.loads(stdout)  # the whole of stdout is one JSON document
    assert set(doc) == {"problem", "param", "rows", "written"}
    assert doc["param"] == "kinematics.frequency" and doc["written"] == [str(out / "sweep.csv"), str(out / "sweep.png")]
    assert [row["value"] for row in doc["rows"]] == [2.0, 4.0, 6.0, 8.0]
    assert all(row["status"] == "converged" and row["success"] is True for row in doc["rows"])
    assert doc["rows"][1]["mean_lift"] == pytest.approx(1.14428722758, rel=1e-6)
    assert err.count("\n") == 4 and "[4/4] kinematics.frequency=8: converged" in err  # progress on stderr
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["index", "value [Hz]"]
    assert {"mean_lift [N]", "mean_power [W]", "efficiency [-]", "peak_root_stress [Pa]", "spectral_radius [-]"} <= set(header)
    assert "mean_lift" not in header
    assert len(doc["rows"][0]) == len(header)  # the same columns, plain names


def test_sweep_table_mode_prints_the_written_line(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "sweep"
    code, stdout, _ = run_main(["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "2,4",
                                "--workers", "1", "--out", str(out)], capsys)
    assert code == 0 and stdout == f"written  {out}/sweep.csv, sweep.png  (2/2 points succeeded)\n"


def test_pareto_json_is_one_document_with_rows_and_paths(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "front"
    code, stdout, err = run_main(["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,net_thrust",
                                  "--points", "3", "--workers", "1", "--out", str(out), "--json"], capsys)
    assert code == 0, err
    doc = json.loads(stdout)
    assert set(doc) == {"problem", "objectives", "rows", "written"}
    assert doc["objectives"] == ["maximize:efficiency", "maximize:net_thrust"]
    assert doc["written"] == [str(out / "front.csv"), str(out / "front.png"), str(out / "points")]
    assert len(doc["rows"]) == 3 and list(doc["rows"][0])[:10] == [
        "index", "eps", "status", "success", "efficiency", "net_thrust", "price", "dominated", "knee", "retry"]
    assert "[3/3] net_thrust bound" in err
    header = (out / "front.csv").read_text().splitlines()[0].split(",")
    assert header[:6] == ["index", "eps [N]", "status", "success", "efficiency [-]", "net_thrust [N]"]


def test_solve_announces_itself_on_stderr(capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch) -> None:
    import flapocp.api

    calls = []

    def interrupted_solve(*args: object, **kwargs: object) -> None:  # the start line comes before any work
        calls.append(args)
        kwargs["checked"]()  # flapocp.solve calls back once its arguments are checked
        raise KeyboardInterrupt

    monkeypatch.setattr(flapocp.api, "solve", interrupted_solve)
    code, out, err = run_main(["solve", "bird_scale_max_efficiency", "--json", "--workers", "1"], capsys)
    assert calls and out == ""
    assert err == ("solving bird_scale_max_efficiency: maximize efficiency over 5 free variables, "
                   "2 metric constraints, 40 intervals of degree 3\ninterrupted\n")
    assert code == 130
    code, _, err = run_main(["solve", "bird_scale_max_efficiency", "--starts", "3", "--workers", "2"], capsys)
    assert err.splitlines()[0].endswith(", 3 starts on 2 workers")


def test_json_rows_are_plain_json() -> None:
    import numpy as np

    assert [_json_value(v) for v in ("", None, float("nan"), np.float64(1.5), np.int64(3), np.bool_(True), "ok")] == [
        None, None, None, 1.5, 3, True, "ok"]


def test_grid_note_tells_an_unconverged_objective_from_a_flat_optimum() -> None:
    from flapocp.cli.output import grid_note

    base = {"refinement_tolerance": 1e-4, "refinement_intervals": 80}
    assert grid_note({**base, "refinement_objective_change": 1e-6, "refinement_variable_change": 5e-5}) is None
    flat = grid_note({**base, "refinement_objective_change": 7.8e-6, "refinement_variable_change": 8.7e-4})
    assert flat is not None and flat.startswith("note: ") and "flat optimum" in flat and "0.00087" in flat
    moved = grid_note({**base, "refinement_objective_change": 3e-3, "refinement_variable_change": 8.7e-4})
    assert moved is not None and moved.startswith("warning: not grid-converged") and "0.003" in moved
    # a failed 2N solve (NaN entries are None in JSON) or no check at all: nothing to say
    capped = grid_note({**base, "refinement_objective_change": 3e-3, "refinement_variable_change": 1e-3,
                        "refinement_status": "auto_refine stopped at its cap, N = 640 checked against 1280"})
    assert capped is not None and capped.endswith("auto_refine stopped at its cap, N = 640 checked against 1280")
    assert grid_note({**base, "refinement_objective_change": None, "refinement_variable_change": None}) is None
    assert grid_note({**base, "refinement_objective_change": float("nan"), "refinement_variable_change": 1.0}) is None
    assert grid_note({}) is None


@pytest.mark.parametrize("bound, box, shifted", [
    (6.28318, [0.0, 6.28318], "{min: -3.14159, max: 3.14159}"),
    (0.0, [0.0, 6.28318], "{min: -3.14159, max: 3.14159}"),  # |price * 0| was 0: judged by the box's width
    (-3.14159, [-3.14159, 3.14159], "{min: 0, max: 6.28318}"),
    (3.14159, [0.0, 3.14159], None),  # a phase held in [0, pi] on purpose: a real limit, not a wrap
])
def test_a_phase_on_its_bound_is_the_box_wrapping(bound: float, box: list[float], shifted: str | None,
                                                  capsys: pytest.CaptureFixture) -> None:
    from flapocp.cli.output import _print_bounds

    doc = {"success": True, "objective": {"value": 1.5},
           "at_bound": {"kinematics.phase": {"bound": "max", "bound_value": bound, "range": box, "value": bound,
                                             "price": -0.005},
                        "kinematics.frequency": {"bound": "max", "bound_value": 10.0, "range": [3.0, 10.0],
                                                 "value": 10.0, "price": -0.1}}}
    _print_bounds(doc)
    lines = capsys.readouterr().out.splitlines()
    wrap = [line for line in lines if line.startswith("warning: kinematics.phase stops on its bound")]
    plain = [line for line in lines if line.startswith("warning: the optimum is set by the bound of")]
    if shifted is None:
        assert not wrap and plain == ["warning: the optimum is set by the bound of kinematics.phase, kinematics.frequency, "
                                      "not by the physics alone: moving it moves the answer"]
    else:
        assert len(wrap) == 1 and shifted in wrap[0]
        assert plain and "kinematics.phase" not in plain[0] and "kinematics.frequency" in plain[0]


def test_a_bound_at_zero_is_judged_by_the_box_s_width(capsys: pytest.CaptureFixture) -> None:
    from flapocp.cli.output import _print_bounds

    # pitch_amplitude on its lower bound 0 with a real price: |price * 0| said nothing before
    entry = {"bound": "min", "bound_value": 0.0, "range": [0.0, 0.8], "value": 0.0, "price": -0.05}
    _print_bounds({"success": True, "objective": {"value": 1.5}, "at_bound": {"kinematics.pitch_amplitude": entry}})
    assert "warning: the optimum is set by the bound of kinematics.pitch_amplitude" in capsys.readouterr().out
