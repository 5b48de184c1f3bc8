"""docs/cli.md is held to the code: its generated blocks are current, every flag argparse knows is
documented in its command's section, every flag it names exists, every example command parses,
and every error example prints exactly the line shown (docs/problem-file.md has its own test)."""

from __future__ import annotations

import argparse
import re
import shlex
import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import pytest

from flapocp.cli import main
from flapocp.cli.main import EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR, EXIT_INTERRUPTED, EXIT_OK, EXIT_SOLVER_FAILED
from flapocp.cli.parser import _parser, _subcommands
from flapocp.cli.reference import BLOCKS, TRAJECTORY_DOCS, render, statuses
from flapocp.cli.reference import main as reference_main
from flapocp.results import TRAJECTORY_UNITS
from flapocp.spec import FOURIER_PATHS, FREE_ALLOWED
from flapocp.spec.problem import _TOP_KEYS
from flapocp.spec.schema import _ALL_SECTIONS

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "cli.md"
STALE = "docs/cli.md is stale: run `python -m flapocp.cli.reference --write`"
#: flags docs/cli.md names that are not flapocp's: another program's, and a misspelt one in an example
FOREIGN_FLAGS = {"--cpus", "--stars"}  # docker run --cpus; "--stars: did you mean '--starts'?"


def text() -> str:
    return DOC.read_text(encoding="utf-8")


def block(name: str) -> str:
    found = re.search(rf"<!-- generated: {name} .*?-->\n(.*?)<!-- end generated: {name} -->", text(), re.DOTALL)
    assert found, f"docs/cli.md has no generated block {name}"
    return found.group(1)


def sections() -> dict[str, str]:
    """The text of each ``## `flapocp CMD …``` section, by command."""
    parts = re.split(r"^## ", text(), flags=re.MULTILINE)
    out: dict[str, str] = {}
    for part in parts:
        found = re.match(r"`flapocp (\w+)", part)
        if found:
            out[found.group(1)] = out.get(found.group(1), "") + part
    return out


def flags_of(parser: argparse.ArgumentParser) -> list[str]:
    return [s for action in parser._actions for s in action.option_strings if s.startswith("--") and s != "--help"]


def test_generated_blocks_are_current() -> None:
    assert text() == render(text()), STALE


def test_generated_lists_are_the_schemas() -> None:
    """The lists the issue found stale: freeable fields, top-level keys, aero's keys."""
    freeable = " ".join(block("freeable").split())
    for path in FREE_ALLOWED[:-len(FOURIER_PATHS)]:
        assert f"`{path}`" in freeable, path
    assert "`wing.thickness`" in freeable
    top = block("top-level-keys")
    assert re.findall(r"`(\w+)`", top) == list(_TOP_KEYS) and "`flight`" in top
    rows = {row.split("|")[1].strip(" `"): re.findall(r"`(\w+)`", row.split("|")[2])
            for row in block("section-keys").splitlines()[2:]}
    assert rows == {section: [f.name for f in fields(cls)] for section, cls in _ALL_SECTIONS.items()}
    assert "lag_nodes" in rows["aero"] and "time_limit" in rows["solver"]


def test_trajectories_and_statuses_cover_the_code() -> None:
    from flapocp.ocp.ipopt import STATUS_NAMES

    assert set(TRAJECTORY_DOCS) == set(TRAJECTORY_UNITS)
    table = block("trajectories")
    for name, unit in TRAJECTORY_UNITS.items():
        assert f"`{name} [{unit or '-'}]`" in table, name
    assert "`t [s]`" in table
    documented = statuses()
    # "error": run_ipopt's name for any return status outside STATUS_NAMES
    assert set(STATUS_NAMES.values()) | {"converged", "time_limit", "interrupted", "stability_check_failed", "error"} == set(documented)
    for status in documented:
        assert f"| `{status}` |" in block("statuses")


def test_every_command_and_flag_is_documented_in_its_section() -> None:
    commands = _subcommands(_parser())
    found = sections()
    assert set(commands) <= set(found), f"commands without a section: {set(commands) - set(found)}"
    for name, sub in commands.items():
        for flag in flags_of(sub):
            assert re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", found[name]), (
                f"flapocp {name} {flag} is not documented in docs/cli.md's `flapocp {name}` section")
    assert "flapocp --version" in text()


def test_every_flag_named_exists() -> None:
    parser = _parser()
    known = set(flags_of(parser)) | {"--help"} | {f for sub in _subcommands(parser).values() for f in flags_of(sub)}
    # flags of python -m flapocp.cli.reference / flapocp.spec.reference
    known |= {"--write"}
    named = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text()))
    assert named - known - FOREIGN_FLAGS == set()


def commands() -> list[tuple[int, str]]:
    """Every flapocp command line of the code blocks (``$ flapocp …`` and bare ``flapocp …``), cut
    before the shell's own part (``;``, ``|``, redirections, comments, annotations)."""
    out: list[tuple[int, str]] = []
    blocks = re.findall(r"^```\w*\n(.*?)^```", text(), re.MULTILINE | re.DOTALL)
    lines = text().splitlines()
    for body in blocks:
        body_lines = body.splitlines()
        prompted = any(line.startswith("$ ") for line in body_lines)  # else a block of bare commands
        start = next(i for i in range(len(lines)) if lines[i:i + len(body_lines)] == body_lines)
        for offset, line in enumerate(body_lines):
            command = line.removeprefix("$ ") if prompted else line
            if (prompted and not line.startswith("$ flapocp ")) or not command.startswith("flapocp "):
                continue
            out.append((start + offset + 1, re.split(r"\s*;|\s(?:\||2>|>|&&)|\s{2,}\(|\s+#", command)[0]))
    return sorted(set(out))


def test_every_example_command_parses() -> None:
    checked = 0
    usage_errors = {number for number, _, expected in error_examples() if expected.startswith("error: flapocp ")}
    for number, command in commands():
        if number in usage_errors:  # shows what a bad command line prints (tested below)
            continue
        words = shlex.split(command)[1:]
        if any(word.startswith("[") for word in words) or words == ["--version"]:  # the synopsis
            continue
        try:
            args, extra = _parser().parse_known_args(words)
        except SystemExit:
            pytest.fail(f"docs/cli.md:{number}: {command!r} does not parse")
        assert not extra, f"docs/cli.md:{number}: {command!r}: unknown {extra}"
        checked += 1
    assert checked > 30


def error_examples() -> list[tuple[int, str, str]]:
    """``$ flapocp …`` lines of docs/cli.md followed by an ``error:`` line."""
    lines = text().splitlines()
    examples = []
    for number, command in commands():
        following = lines[number] if number < len(lines) else ""
        if lines[number - 1].startswith("$ ") and following.startswith("error: "):
            examples.append((number, command, following))
    return examples


@pytest.mark.parametrize("number, command, expected", error_examples(), ids=lambda x: str(x)[:60])
def test_error_examples_print_what_they_show(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str], number: int, command: str,
                                             expected: str) -> None:
    if "does not fit" in expected:
        pytest.skip("needs the solution.json of a real solve")
    monkeypatch.chdir(tmp_path)
    held = re.search(r"already holds (\S+) ", expected)
    if held:  # "DIR holds a result already"
        (tmp_path / "DIR").mkdir()
        (tmp_path / "DIR" / held.group(1)).write_text("{}")
    if "EMPTY.yaml" in command:
        (tmp_path / "EMPTY.yaml").write_text("")
    try:
        code = main(shlex.split(command)[1:])
    except SystemExit as stop:
        code = stop.code
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT and err.count("\n") == 1, err
    pattern = re.escape(expected).replace("USAGE", ".+")
    assert re.fullmatch(pattern, err.rstrip("\n")), f"docs/cli.md:{number + 1} shows\n{expected}\nthe code prints\n{err}"


def test_error_examples_exist() -> None:
    assert len(error_examples()) >= 15


def test_exit_codes_and_what_main_reports_are_documented() -> None:
    doc = text()
    for code in (EXIT_OK, EXIT_SOLVER_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR, EXIT_INTERRUPTED):
        assert re.search(rf"^\| {code} \| ", doc, re.MULTILINE), f"exit code {code} has no row"
    assert (EXIT_OK, EXIT_SOLVER_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR, EXIT_INTERRUPTED) == (0, 1, 2, 3, 130)
    for phrase in ("status    converged", "`time_limit`", "`interrupted`", "warning: the tip deflects",
                   "  active: mean_lift >= 0.8 N; d efficiency / d mean_lift.min", "violated: at the guess",
                   "`--resume DIR`", "solver.time_limit", "did you mean"):
        assert phrase in doc, phrase
    for command in ("sweep", "pareto"):
        assert "--resume" in sections()[command]
    assert "| `time_limit` | number | s |" in (REPO / "docs" / "problem-file.md").read_text(encoding="utf-8")


def test_pareto_objectives_are_the_objective_metrics() -> None:
    from flapocp.spec import OBJECTIVE_METRICS
    from flapocp.studies.pareto import DEFAULT_SENSE

    row = next(line for line in sections()["pareto"].splitlines() if line.startswith("| `--objectives M1,M2` |"))
    listed, _, sense = row.partition("The sense is maximise except for")
    assert re.findall(r"`(\w+)`", listed.split("|")[2]) == list(OBJECTIVE_METRICS)
    assert set(re.findall(r"`(\w+)`", sense.split("(minimise)")[0])) == set(DEFAULT_SENSE)


def test_render_refuses_unknown_and_missing_blocks() -> None:
    with pytest.raises(ValueError, match="no generated block"):
        render("no markers")
    bogus = "<!-- generated: bogus (python -m flapocp.cli.reference --write) -->\nx\n<!-- end generated: bogus -->"
    with pytest.raises(ValueError, match="unknown generated block 'bogus'"):
        render(bogus)


def test_write(tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    import flapocp.cli.reference

    target = tmp_path / "cli.md"
    # the default page is docs/cli.md beside the package: in a source checkout only (CI installs a wheel)
    monkeypatch.setattr(flapocp.cli.reference, "DOC_PATH", target)
    stale = text()
    for name in BLOCKS:  # empty every block: --write fills them again
        stale = re.sub(rf"(<!-- generated: {name} .*?-->\n).*?(<!-- end generated: {name} -->)", r"\1\2", stale,
                       flags=re.DOTALL)
    target.write_text(stale, encoding="utf-8")
    assert reference_main(["--write"]) == 0
    assert target.read_text(encoding="utf-8") == render(text())
    assert reference_main([]) == 0
    assert capsys.readouterr().out.endswith(render(text()))


def test_module_runs() -> None:
    result = subprocess.run([sys.executable, "-m", "flapocp.cli.reference"], capture_output=True, text=True,
                            timeout=120, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert result.stdout == render(text())
