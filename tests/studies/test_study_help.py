"""Every option of every ``python -m flapocp.studies.NAME`` says what it does in ``--help``
(plunge_2d's ``--out`` said nothing), names its default, and no help text points at an internal
issue number instead of saying what the study is. The parsers are caught as they parse: no study
runs."""

from __future__ import annotations

import argparse
import importlib
import pkgutil

import pytest

import flapocp.studies

#: The study modules with a command line (``main``).
STUDIES = [info.name for info in pkgutil.iter_modules(flapocp.studies.__path__)
           if hasattr(importlib.import_module(f"flapocp.studies.{info.name}"), "main")]


class _Parsed(Exception):
    """Raised in place of parsing: the parser is caught, the study does not run."""

    def __init__(self, parser: argparse.ArgumentParser) -> None:
        super().__init__()
        self.parser = parser


def _catch(self: argparse.ArgumentParser, *_: object, **__: object) -> None:
    raise _Parsed(self)


def _parser(name: str, monkeypatch: pytest.MonkeyPatch) -> argparse.ArgumentParser:
    """The parser of study ``name``, caught as it parses."""
    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", _catch)
    monkeypatch.setattr(argparse.ArgumentParser, "parse_known_args", _catch)
    with pytest.raises(_Parsed) as caught:
        importlib.import_module(f"flapocp.studies.{name}").main([])
    return caught.value.parser


def _options(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    """The parser's options but ``--help``."""
    return [action for action in parser._actions if not isinstance(action, argparse._HelpAction)]


@pytest.mark.parametrize("name", STUDIES)
def test_every_study_option_has_help(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    parser = _parser(name, monkeypatch)
    silent = [action.option_strings or [action.dest] for action in parser._actions
              if not (action.help or "").strip()]
    assert silent == [], f"{name}: options without help: {silent}"


@pytest.mark.parametrize("name", STUDIES)
def test_no_help_text_names_an_issue_number(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    parser = _parser(name, monkeypatch)
    texts = [parser.description or "", parser.epilog or ""] + [action.help or "" for action in parser._actions]
    assert [text for text in texts if "issue #" in text.lower()] == [], name


@pytest.mark.parametrize("name", STUDIES)
def test_every_option_shows_its_default(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """``(default: ...)`` in the help, or the formatter that appends it; a flag's default is off."""
    parser = _parser(name, monkeypatch)
    if parser.formatter_class is argparse.ArgumentDefaultsHelpFormatter:
        return
    hidden = [action.option_strings or [action.dest] for action in _options(parser)
              if action.nargs != 0 and "default" not in (action.help or "").lower()]
    assert hidden == [], f"{name}: options whose help does not show the default: {hidden}"


def test_the_studies_are_found() -> None:
    assert {"plunge_2d", "robustness", "uvlm_strips"} <= set(STUDIES)
