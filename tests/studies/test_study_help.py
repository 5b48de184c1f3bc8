"""Every option of every ``python -m flapocp.studies.NAME`` says what it does in ``--help``
(plunge_2d's ``--out`` said nothing). The parsers are caught as they parse: no study runs."""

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


@pytest.mark.parametrize("name", STUDIES)
def test_every_study_option_has_help(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", _catch)
    monkeypatch.setattr(argparse.ArgumentParser, "parse_known_args", _catch)
    with pytest.raises(_Parsed) as caught:
        importlib.import_module(f"flapocp.studies.{name}").main([])
    silent = [action.option_strings or [action.dest] for action in caught.value.parser._actions
              if not (action.help or "").strip()]
    assert silent == [], f"{name}: options without help: {silent}"


def test_the_studies_are_found() -> None:
    assert {"plunge_2d", "robustness", "uvlm_strips"} <= set(STUDIES)
