"""Problem files on disk: unreadable or non-YAML files, YAML specials, the named problems."""

from __future__ import annotations

from pathlib import Path

import pytest

from flapocp import spec
from flapocp.spec import SpecError, load_problem, problem_names, problems_dir, resolve_problem


@pytest.mark.parametrize("text, fragment", [
    ("", "empty file"),
    ("# only a comment\n", "empty file"),
    ("name: [unclosed\n", "not valid YAML"),
    ("a: b: c\n", "not valid YAML"),
    ("when: 2001-13-45\n", "not valid YAML"),  # PyYAML raises ValueError for a bad date
    ("- a\n- b\n", "top level must be a mapping"),
    ("name: a\nwing: {chord: 0.1}\nname: b\n", "duplicate key 'name' (line 3, column 1)"),
    ("name: a\nwing: {chord: 0.1, chord: 0.2}\n", "duplicate key 'chord'"),
    ("name: a\nwing: !!python/object:os.system {}\n", "not valid YAML: could not determine a constructor"),
    ("just text\n", "top level must be a mapping"),
])
def test_file_errors(tmp_path: Path, text: str, fragment: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_problem(str(path))
    assert info.value.key_path == "(file)" and fragment in info.value.message
    assert str(info.value).startswith(f"{path}: (file): ") and "\n" not in str(info.value)


def test_unreadable_files(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(SpecError, match=r": \(file\): not UTF-8 text"):
        load_problem(str(path))
    with pytest.raises(SpecError) as info:  # a path that does not exist says so
        load_problem(str(tmp_path / "missing.yaml"))
    assert (info.value.file, info.value.key_path) == (str(tmp_path / "missing.yaml"), "(file)")
    assert info.value.message == "no such file"
    assert info.value.allowed == "the path of an existing problem file, or a named problem (flapocp list)"


def test_yaml_specials(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("name: p\nwing: {chord: .nan}\n")
    with pytest.raises(SpecError, match="wing.chord: must be finite"):
        load_problem(str(path))
    path.write_text("name: p\naero: {airspeed: .inf}\n")
    with pytest.raises(SpecError, match="aero.airspeed: must be finite"):
        load_problem(str(path))
    path.write_text("name: p\nw: &w {chord: 0.1}\n")
    with pytest.raises(SpecError, match=": w: unknown key"):
        load_problem(str(path))
    path.write_text("name: p\nstructure: &s {model: rigid}\nsolver: {ipopt: {tol: 1e-6}}\n")
    assert load_problem(str(path)).solver.ipopt["tol"] == 1e-6
    path.write_text("name: p\naero: {<<: {airspeed: 5, strips: 3}, strips: 4}\n")  # merge keys
    assert (load_problem(str(path)).aero.airspeed, load_problem(str(path)).aero.strips) == (5.0, 4)
    path.write_text("name: p\nwing: {chord: yes}\n")
    with pytest.raises(SpecError, match="wing.chord: must be a number, got boolean True"):
        load_problem(str(path))


def test_named_problems(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert problems_dir().name == "problems"
    folder = tmp_path / "problems"
    folder.mkdir()
    (folder / "b_case.yaml").write_text("name: b_case\ndescription: second\n")
    (folder / "a_case.yaml").write_text("name: a_case\ndescription: first\n")
    (folder / "_hidden.yaml").write_text("name: hidden\n")
    (folder / "broken.yaml").write_text("name: [\n")
    monkeypatch.setattr(spec.catalogue, "problems_dir", lambda: folder)
    assert problem_names() == [("a_case", "first"), ("b_case", "second"), ("broken", "(invalid problem file)")]
    assert resolve_problem("a_case") == folder / "a_case.yaml"
    assert load_problem("b_case").description == "second"
    with pytest.raises(SpecError) as info:
        resolve_problem("nope")
    assert str(info.value) == ("nope: problem: no such problem file or named problem "
                               "(allowed: a_case, b_case, broken)")
    with pytest.raises(SpecError):
        resolve_problem("../problems/a_case")  # names are plain names, not paths
