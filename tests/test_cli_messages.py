"""Every kind of bad input, through ``flapocp.cli.main``: exit 2, one stderr line naming the file
(or flag) and the key, ending with what is allowed (docs/cli.md: ``error: FILE: key.path: what
is wrong (allowed: ...)``). One row per kind of error; none of them starts any work.

``test_every_raise_names_what_is_allowed`` holds the code to it where the table cannot reach:
every ``ProblemError``, ``_Invalid`` and ``--set`` failure raised in ``flapocp/`` passes an
``allowed`` text.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from flapocp.cli import main

REPO = Path(__file__).resolve().parents[1]
TAIL = re.compile(r" \(allowed: \S.*\)$")
RIGID = "problems/bird_scale_rigid.yaml"  # how errors name the named problem
MINIMAL = "name: t\nstructure: {model: rigid}\n"

# (id, argv ({tmp} is the test's folder), files to write {name: text or bytes}, texts the line names)
CASES: list[tuple[str, list[str], dict[str, str | bytes], tuple[str, ...]]] = [
    # ---- the file itself
    ("empty file", ["evaluate", "{tmp}/e.yaml"], {"e.yaml": ""}, ("e.yaml", "(file)", "empty file")),
    ("comments only", ["evaluate", "{tmp}/e.yaml"], {"e.yaml": "# nothing\n"}, ("e.yaml", "(file)", "empty file")),
    ("not YAML", ["evaluate", "{tmp}/b.yaml"], {"b.yaml": "name: x\nwing: [1, 2\n"}, ("b.yaml", "(file)", "not valid YAML")),
    ("top level a list", ["evaluate", "{tmp}/l.yaml"], {"l.yaml": "- 1\n- 2\n"}, ("l.yaml", "(file)", "top level")),
    ("not UTF-8", ["evaluate", "{tmp}/u.yaml"], {"u.yaml": b"name: caf\xe9\n"}, ("u.yaml", "(file)", "UTF-8")),
    ("duplicate key", ["evaluate", "{tmp}/d.yaml"], {"d.yaml": "name: t\nwing: {chord: 0.1, chord: 0.2}\n"},
     ("d.yaml", "(file)", "duplicate key 'chord'", "each key once in a mapping")),
    ("missing file", ["evaluate", "{tmp}/nosuch.yaml"], {}, ("nosuch.yaml", "(file)", "no such file")),
    ("missing file, relative", ["evaluate", "nosuch.yaml"], {}, ("nosuch.yaml", "(file)", "no such file")),
    ("missing file in a folder", ["evaluate", "{tmp}/sub/p"], {}, ("sub/p", "(file)", "no such file")),
    ("a folder", ["evaluate", "{tmp}/"], {}, ("(file)", "is a folder")),
    ("unknown named problem", ["evaluate", "nosuch_problem"], {}, ("nosuch_problem", "problem", "bird_scale_rigid")),
    ("misspelt named problem", ["modes", "bird_scale_rigi"], {}, ("bird_scale_rigi", "problem", "'bird_scale_rigid'")),
    # ---- keys
    ("name missing", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": "wing: {chord: 0.1}\n"}, ("p.yaml", "name", "required")),
    ("bad name", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": "name: a b\n"}, ("p.yaml", "name", "letters")),
    ("description two lines", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": "name: t\ndescription: \"a\\nb\"\n"},
     ("p.yaml", "description", "one line")),
    ("unknown top-level key", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "maximise: efficiency\n"},
     ("p.yaml", "maximise", "did you mean 'objective.maximize'?")),
    ("unknown section", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "geometry: {semi_spn: 0.5}\n"},
     ("p.yaml", "geometry", "did you mean 'wing.semi_span'?")),
    ("unknown key in a section", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "wing: {semi_spn: 0.5}\n"},
     ("p.yaml", "wing.semi_spn", "did you mean 'semi_span'?")),
    ("section not a mapping", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "aero: 3\n"}, ("p.yaml", "aero", "mapping")),
    # ---- values
    ("number with a unit", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "aero: {airspeed: 8 m/s}\n"},
     ("p.yaml", "aero.airspeed", "must be a number, got string '8 m/s'", "(0, 1000]")),
    ("boolean for a number", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "wing: {chord: yes}\n"},
     ("p.yaml", "wing.chord", "boolean")),
    ("not finite", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "wing: {chord: .nan}\n"},
     ("p.yaml", "wing.chord", "finite")),
    ("free flight with wings that outweigh the bird", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": "name: t\nstructure: {model: flexible}\nwing: {density: 1000}\n"
      "flight: {model: longitudinal, mass: 0.4, pitch_inertia: 0.003}\n"},
     ("p.yaml", "wing.density", "would weigh", "flight.mass")),
    ("tail of a trimmed bird", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "flight: {mass: 0.4, tail: {area: 0.02, aspect_ratio: 2, x: -0.2}}\n"},
     ("p.yaml", "flight.tail", "only by free flight", "flight.model: longitudinal")),
    ("bad tail area", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "flight: {model: longitudinal, mass: 0.4, pitch_inertia: 0.003, tail: {area: -1}}\n"},
     ("p.yaml", "flight.tail.area", "(0, 100]")),
    ("out of range", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "kinematics: {frequency: -1}\n"},
     ("p.yaml", "kinematics.frequency", "(0, 1000]")),
    ("not an integer", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "aero: {strips: 2.5}\n"},
     ("p.yaml", "aero.strips", "1..200")),
    ("integer out of range", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "aero: {strips: 500}\n"},
     ("p.yaml", "aero.strips", "1..200")),
    ("integer not a choice", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "aero: {lag_states: 3}\n"},
     ("p.yaml", "aero.lag_states", "2, 4, 6, 8")),
    ("unknown word", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "aero: {model: theodorsn}\n"},
     ("p.yaml", "aero.model", "did you mean 'theodorsen'?")),
    ("not a boolean", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "discretization: {refinement_check: maybe}\n"},
     ("p.yaml", "discretization.refinement_check", "true, false")),
    ("min > max", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "kinematics: {frequency: {min: 12, max: 3}}\n"},
     ("p.yaml", "kinematics.frequency.max", "min (12) > max (3)", "max >= min (12)")),
    ("guess outside the box", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "kinematics: {frequency: {min: 2, max: 3, guess: 5}}\n"},
     ("p.yaml", "kinematics.frequency.guess", "[2, 3]")),
    ("variable without max", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "kinematics: {frequency: {min: 2}}\n"},
     ("p.yaml", "kinematics.frequency.max", "required")),
    ("variable with another key", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "kinematics: {frequency: {min: 2, max: 3, gues: 2}}\n"},
     ("p.yaml", "kinematics.frequency.gues", "did you mean 'guess'?")),
    ("not freeable", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "wing: {chord: {min: 0.1, max: 0.2}}\n"},
     ("p.yaml", "wing.chord", "decision variable", "wing.thickness")),
    ("thickness > chord", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "wing: {chord: 0.1, thickness: 0.2}\n"},
     ("p.yaml", "wing.thickness", "(0, 0.1]")),
    ("flexible without density", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": "name: t\nstructure: {model: flexible}\nwing: {density: 0}\n"}, ("p.yaml", "wing.density", "(0, 1e5]")),
    ("ignored variable", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": "name: t\nstructure: {model: rigid, youngs_modulus: {min: 1e7, max: 1e8}}\n"},
     ("p.yaml", "structure.youngs_modulus", "structure.model: flexible")),
    ("key of another kinematics type", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "kinematics: {harmonics: 3}\n"},
     ("p.yaml", "kinematics.harmonics", "kinematics.type: free")),
    ("phase anchor", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "kinematics: {type: free, harmonics: 2, flap: {cos: [0.1]}}\n"},
     ("p.yaml", "kinematics.flap.cos.1", "0")),
    ("pitch limits reversed", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "kinematics: {type: free, limits: {pitch_angle: [0.5, 0.1]}}\n"},
     ("p.yaml", "kinematics.limits.pitch_angle", "lo < hi")),
    # ---- objective and constraints
    ("objective with two keys", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "objective: {maximize: efficiency, minimize: mean_power}\n"},
     ("p.yaml", "objective", "maximize, minimize")),
    ("misspelt sense", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "objective: {maximise: efficiency}\n"},
     ("p.yaml", "objective.maximise", "did you mean 'maximize'?")),
    ("unknown objective metric", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "objective: {maximize: effciency}\n"},
     ("p.yaml", "objective.maximize", "did you mean 'efficiency'?")),
    ("unknown constraint", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "constraints: {lift: {min: 1}}\n"},
     ("p.yaml", "constraints.lift", "mean_lift")),
    ("bound not a number", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "constraints: {mean_lift: {min: 1 N}}\n"},
     ("p.yaml", "constraints.mean_lift.min", "a number (N)")),
    ("equal with min", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "constraints: {mean_lift: {min: 1, equal: 2}}\n"},
     ("p.yaml", "constraints.mean_lift.equal", "alone")),
    ("constraint min > max", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "constraints: {mean_lift: {min: 2, max: 1}}\n"},
     ("p.yaml", "constraints.mean_lift.max", "max >= min (2)")),
    ("empty bound", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "constraints: {mean_lift: {}}\n"},
     ("p.yaml", "constraints.mean_lift", "min, max, equal")),
    ("lower bound on a peak", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "constraints: {spectral_radius: {min: 0.5}}\n"},
     ("p.yaml", "constraints.spectral_radius.min", "max: a number > 0")),
    ("tip metric of a rigid wing", ["evaluate", "{tmp}/p.yaml"],
     {"p.yaml": MINIMAL + "constraints: {peak_tip_deflection: {max: 0.1}}\n"},
     ("p.yaml", "constraints.peak_tip_deflection", "structure.model: flexible")),
    ("trim without flight", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "constraints: {trim: true}\n"},
     ("p.yaml", "constraints.trim", "flight block")),
    ("flight without mass", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "flight: {gravity: 9.81}\n"},
     ("p.yaml", "flight.mass", "(0, 1e4]")),
    ("unknown power model", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "power_model: nett\n"},
     ("p.yaml", "power_model", "did you mean 'net'?")),
    ("unknown IPOPT option", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "solver: {ipopt: {tol_x: 3}}\n"},
     ("p.yaml", "solver.ipopt.tol_x", "IPOPT")),
    ("IPOPT option a list", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "solver: {ipopt: {tol: [1]}}\n"},
     ("p.yaml", "solver.ipopt.tol", "a string, number or boolean")),
    ("IPOPT options not a mapping", ["evaluate", "{tmp}/p.yaml"], {"p.yaml": MINIMAL + "solver: {ipopt: 3}\n"},
     ("p.yaml", "solver.ipopt", "mapping")),
    # ---- --set
    ("--set without =", ["evaluate", "bird_scale_rigid", "--set", "kinematics.frequency"], {}, (RIGID, "--set", "KEY=VALUE")),
    ("--set empty key", ["evaluate", "bird_scale_rigid", "--set", "=5"], {},
     (f"{RIGID}: --set: '=5': expected KEY=VALUE (the KEY is empty)", "kinematics.frequency=5")),
    ("--set value not YAML", ["evaluate", "bird_scale_rigid", "--set", "kinematics.frequency={min: 1"], {},
     (RIGID, "kinematics.frequency", "cannot read the value")),
    ("--set unknown section", ["evaluate", "bird_scale_rigid", "--set", "geometry.semi_spn=0.3"], {},
     (RIGID, "geometry", "did you mean 'wing.semi_span'?")),
    ("--set unknown key", ["evaluate", "bird_scale_rigid", "--set", "wing.semi_spn=0.3"], {},
     (RIGID, "wing.semi_spn", "did you mean 'semi_span'?")),
    ("--set top-level typo", ["evaluate", "bird_scale_rigid", "--set", "maximise=efficiency"], {},
     (RIGID, "maximise", "did you mean 'objective.maximize'?")),
    ("--set bound of a fixed leaf", ["evaluate", "bird_scale_rigid", "--set", "kinematics.frequency.max=8"], {},
     (RIGID, "kinematics.frequency", "free it first")),
    ("--set sub-key of a bound", ["evaluate", "bird_scale_rigid", "--set", "kinematics.frequency={min: 1, max: 8}",
                                  "--set", "kinematics.frequency.max.x=8"], {},
     (RIGID, "kinematics.frequency.max.x", "kinematics.frequency.max=NUMBER")),
    ("--set sub-key of a word", ["evaluate", "bird_scale_rigid", "--set", "aero.model.x=1"], {},
     (RIGID, "aero.model.x", "aero.model=VALUE")),
    ("--set sub-key of a scalar", ["evaluate", "bird_scale_rigid", "--set", "power_model.x=1"], {},
     (RIGID, "power_model.x", "power_model=VALUE")),
    ("--set sub-key of trim", ["evaluate", "bird_scale_rigid", "--set", "constraints.trim.x=1"], {},
     (RIGID, "constraints.trim.x", "true or false")),
    ("--set sub-key of an IPOPT option", ["evaluate", "bird_scale_rigid", "--set", "solver.ipopt.tol.x=1"], {},
     (RIGID, "solver.ipopt.tol.x", "solver.ipopt.tol=VALUE")),
    ("--set fixed field freed", ["evaluate", "bird_scale_rigid", "--set", "wing.chord.max=1"], {},
     (RIGID, "wing.chord", "kinematics.frequency")),
    ("--set bad value", ["evaluate", "bird_scale_rigid", "--set", "aero.airspeed=fast"], {},
     (RIGID, "aero.airspeed", "(0, 1000]")),
    ("--set harmonic past harmonics", ["evaluate", "bird_scale_free_max_efficiency", "--set", "kinematics.flap.sin.9=0.1"], {},
     ("problems/bird_scale_free_max_efficiency.yaml", "kinematics.flap.sin.9", "1..5")),
    # ---- flags
    ("solve without objective", ["solve", "bird_scale_rigid"], {}, (RIGID, "objective", "maximize: METRIC")),
    ("solve with nothing free", ["solve", "bird_scale_rigid", "--set", "objective.maximize=efficiency"], {},
     (RIGID, "(variables): no free variables: solve has nothing to optimise", "{min, max} variable", "flapocp evaluate")),
    ("sweep of solves with nothing free", ["sweep", "bird_scale_rigid", "--set", "objective.maximize=efficiency",
                                           "--param", "kinematics.frequency", "--values", "3,4"], {},
     (RIGID, "(variables): no free variables: a sweep of solves", "{min, max} variable", "no objective")),
    ("pareto with nothing free", ["pareto", "bird_scale_rigid", "--objectives", "efficiency,net_thrust", "--points", "3"],
     {}, (RIGID, "(variables): no free variables: a front has nothing to optimise", "{min, max} variable")),
    ("--starts 0", ["solve", "bird_scale_max_efficiency", "--starts", "0"], {}, ("--starts", "0", ">= 1")),
    ("--workers 0", ["solve", "bird_scale_max_efficiency", "--workers", "0"], {}, ("--workers", "0", ">= 1")),
    ("--warm-start missing", ["solve", "bird_scale_max_efficiency", "--warm-start", "{tmp}/none.json"], {},
     ("none.json", "--warm-start", "solution.json")),
    ("--warm-start not a solution", ["solve", "bird_scale_max_efficiency", "--warm-start", "{tmp}/s.json"],
     {"s.json": "{}"}, ("s.json", "warm_start", "solution.json")),
    ("--compare on harmonic kinematics", ["solve", "bird_scale_max_efficiency", "--compare", "harmonic"], {},
     ("--compare", "harmonic", "kinematics.type: free")),
    ("--out is a file", ["evaluate", "bird_scale_rigid", "--out", "{tmp}/f"], {"f": "x"}, ("f", "--out", "a new folder")),
    ("--out holds a result", ["evaluate", "bird_scale_rigid", "--out", "{tmp}/o"], {"o/solution.json": "{}"},
     ("o", "--out", "--force")),
    ("--values A:B", ["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "1:2"], {},
     ("--values", "1:2", "A:B:N")),
    ("--values out of range", ["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "1,-1"], {},
     (RIGID, "kinematics.frequency", "(0, 1000]")),
    ("--param unknown", ["sweep", "bird_scale_rigid", "--param", "kinematics.frequncy", "--values", "1,2"], {},
     (RIGID, "kinematics.frequncy: --param: unknown key, did you mean 'frequency'?")),
    ("--resume of nothing", ["sweep", "bird_scale_rigid", "--param", "kinematics.frequency", "--values", "1,2",
                             "--resume", "{tmp}/none"], {}, ("none", "--resume", "--out folder")),
    ("--points 1", ["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,net_thrust", "--points", "1"], {},
     ("--points", "1", ">= 2")),
    ("--objectives one", ["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency"], {},
     ("--objectives", "efficiency", "mean_lift")),
    ("--objectives twice", ["pareto", "bird_scale_max_efficiency", "--objectives", "efficiency,efficiency"], {},
     ("--objectives", "efficiency,efficiency", "two different metrics")),
    ("--objectives prefix", ["pareto", "bird_scale_max_efficiency", "--objectives", "most:efficiency,net_thrust"], {},
     ("--objectives", "prefix", "max:, min:")),
    ("check unknown name", ["check", "nosuch_problem"], {}, ("nosuch_problem", "problem", "bird_scale_rigid")),
    ("--references missing", ["check", "bird_scale_rigid", "--references", "{tmp}/none"], {},
     ("none", "--references", "NAME/solution.json")),
    # ---- the command line itself
    ("no command", [], {}, ("flapocp", "command", "list,evaluate,solve")),
    ("unknown command", ["solv", "x"], {}, ("flapocp", "command", "did you mean 'solve'?", "list, evaluate")),
    ("missing PROBLEM", ["solve"], {}, ("flapocp solve", "required: PROBLEM", "(allowed: flapocp solve PROBLEM [--set KEY=VALUE]")),
    ("missing --param", ["sweep", "bird_scale_rigid", "--values", "1,2"], {}, ("flapocp sweep", "--param", "--param KEY")),
    ("unknown flag", ["solve", "bird_scale_rigid", "--stars", "2"], {}, ("flapocp solve", "--stars", "'--starts'")),
    ("bad choice", ["evaluate", "bird_scale_rigid", "--aero", "vortex"], {}, ("flapocp evaluate", "--aero", "strips, uvlm")),
    ("not an integer flag", ["solve", "bird_scale_rigid", "--starts", "two"], {}, ("flapocp solve", "--starts", "an integer")),
    ("--exaggerate 0", ["solve", "bird_scale_rigid", "--exaggerate", "0"], {}, ("flapocp solve", "--exaggerate", "> 0")),
]


@pytest.mark.parametrize("argv, files, names", [case[1:] for case in CASES], ids=[case[0] for case in CASES])
def test_bad_input_is_one_line_naming_file_key_and_what_is_allowed(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        argv: list[str], files: dict[str, str | bytes], names: tuple[str, ...]) -> None:
    monkeypatch.chdir(tmp_path)  # relative paths (and any default --out folder) land here
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(text) if isinstance(text, bytes) else path.write_text(text, encoding="utf-8")
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    try:
        code = main([arg.replace("{tmp}", str(tmp_path)) for arg in argv])
    except SystemExit as stop:  # argparse's own errors
        code = stop.code
    out, err = capsys.readouterr()
    assert code == 2, err
    assert out == "" and err.endswith("\n") and err.count("\n") == 1, err
    line = err.rstrip("\n")
    assert line.startswith("error: ") and "Traceback" not in line
    assert TAIL.search(line), f"no (allowed: ...) tail: {line}"
    for text in names:
        assert text in line, f"{text!r} not in {line}"
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before, "bad input wrote files"


def test_a_missing_path_says_so_and_a_bare_name_lists_the_named_problems(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from flapocp.spec import problem_names

    monkeypatch.chdir(tmp_path)
    named = ", ".join(name for name, _ in problem_names())
    assert main(["evaluate", "nosuch.yaml"]) == 2
    line = capsys.readouterr().err.strip()
    assert line == ("error: nosuch.yaml: (file): no such file (allowed: the path of an existing problem file, "
                    "or a named problem (flapocp list))")
    assert main(["evaluate", "dir/bird_scale_rigid.yml"]) == 2  # the stem is a named problem: say so
    assert "no such file, did you mean the named problem 'bird_scale_rigid'?" in capsys.readouterr().err
    assert main(["evaluate", "nosuch"]) == 2
    line = capsys.readouterr().err.strip()
    assert line == f"error: nosuch: problem: no such problem file or named problem (allowed: {named})"
    assert main(["evaluate", "bird_scale_rigdi"]) == 2
    line = capsys.readouterr().err.strip()
    assert line == ("error: bird_scale_rigdi: problem: no such problem file or named problem, did you mean "
                    f"'bird_scale_rigid'? (allowed: {named})")
    (tmp_path / "mine.yaml").write_text("name: mine\nstructure: {model: rigid}\n")
    assert main(["modes", "mine.yaml", "--json"]) in (0, 2)  # an existing file is read (modes of a rigid wing)
    assert "no such file" not in capsys.readouterr().err


def _raise_sites() -> list[tuple[str, int, str]]:
    """Every call of ``ProblemError(file, key, message[, allowed])`` (or a subclass's
    ``super().__init__``), ``_Invalid(path, message[, allowed])`` and ``fail(n, message[, allowed])``
    in ``flapocp/`` that passes no ``allowed``."""
    needed = {"ProblemError": 4, "_Invalid": 3, "fail": 3}
    missing = []
    for path in sorted((REPO / "flapocp").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        # super().__init__(...) of a ProblemError subclass counts as a ProblemError(...)
        subclass_inits = {id(call) for cls in ast.walk(tree) if isinstance(cls, ast.ClassDef)
                          and any(getattr(base, "id", getattr(base, "attr", "")) == "ProblemError" for base in cls.bases)
                          for call in ast.walk(cls) if isinstance(call, ast.Call)
                          and isinstance(call.func, ast.Attribute) and call.func.attr == "__init__"
                          and isinstance(call.func.value, ast.Call) and getattr(call.func.value.func, "id", "") == "super"}
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            name = node.func.id if isinstance(node.func, ast.Name) else getattr(node.func, "attr", "")
            name = "ProblemError" if id(node) in subclass_inits else name
            if name not in needed or any(isinstance(a, ast.Starred) for a in node.args):
                continue
            given = len(node.args) + sum(k.arg == "allowed" for k in node.keywords)
            if given < needed[name]:
                missing.append((str(path.relative_to(REPO)), node.lineno, ast.unparse(node)[:100]))
    return missing


def test_every_raise_names_what_is_allowed() -> None:
    assert _raise_sites() == []


def test_what_has_something_to_optimise_is_not_refused() -> None:
    from flapocp.cli.study import require_freedom
    from flapocp.spec import ProblemError, load_problem

    require_freedom(load_problem("bird_scale_rigid", ["kinematics.frequency={min: 2, max: 8, guess: 4}"]), "solve")
    # collocated free motion is decided by the solver even at a fixed frequency
    require_freedom(load_problem("bird_scale_free_collocated_max_efficiency", ["kinematics.frequency=4"]), "solve")
    with pytest.raises(ProblemError, match="no free variables: solve has nothing to optimise"):
        require_freedom(load_problem("bird_scale_rigid"), "solve")
