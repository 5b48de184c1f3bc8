"""Problem files on disk: the named problems, name-or-path resolution and :func:`load_problem`.

A named problem ``NAME`` is ``problems_dir()/NAME.yaml`` (shipped inside the wheel, else the
source checkout's ``problems/``); any existing file path works as well. :func:`load_problem`
reads the file (duplicate keys rejected), applies overrides and validates.

Errors about a named problem name it ``problems/NAME.yaml`` (:func:`display_name`), not the
path inside site-packages or the checkout; a file given by its path keeps that path. The loaded
:class:`~flapocp.spec.problem.Problem` keeps the real path in ``source`` (so it can be loaded
again) and the name errors show in ``display_source`` (``Problem.error_file``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from flapocp.spec.checks import _NAME_RE, _did_you_mean
from flapocp.spec.errors import ProblemError
from flapocp.spec.overrides import _apply_overrides
from flapocp.spec.parse import parse_problem
from flapocp.spec.problem import Problem
from flapocp.spec.yaml_text import _load_yaml

__all__ = ["problems_dir", "problem_names", "resolve_problem", "display_name", "load_problem", "NAMED_PREFIX"]

#: How errors name the folder of the named problems: ``problems/NAME.yaml``.
NAMED_PREFIX = "problems/"


def problems_dir() -> Path:
    """The named-problem folder (inside the installed package, else the source checkout's)."""
    package = Path(__file__).resolve().parent.parent
    shipped = package / "problems"
    return shipped if shipped.is_dir() else package.parent / "problems"


def problem_names() -> list[tuple[str, str]]:
    """``(name, description)`` of every ``problems_dir()/*.yaml`` not starting with ``_``, sorted.

    The description is read without full validation; an unreadable file gets
    ``"(invalid problem file)"``.
    """
    out = []
    for path in sorted(problems_dir().glob("*.yaml")):
        if path.name.startswith("_"):
            continue
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
            desc = data.get("description") or "" if isinstance(data, dict) else ""
            desc = desc.strip() if isinstance(desc, str) else ""
        except Exception:
            desc = "(invalid problem file)"
        out.append((path.stem, desc))
    return out


def _path_like(text: str) -> bool:
    """A PROBLEM argument meant as a file: it ends in ``.yaml``/``.yml`` or names a folder."""
    return text.lower().endswith((".yaml", ".yml")) or "/" in text or os.sep in text


def _resolve(name_or_path: str) -> tuple[Path, str]:
    """The file of :func:`resolve_problem` and how errors name it (:func:`display_name`)."""
    try:
        path = Path(name_or_path)
        if path.is_file():
            return path, str(path)
    except (OSError, ValueError, TypeError):
        path = None
    if isinstance(name_or_path, str) and _NAME_RE.fullmatch(name_or_path):
        named = problems_dir() / f"{name_or_path}.yaml"
        if named.is_file():
            return named, f"{NAMED_PREFIX}{named.name}"
    names = [n for n, _ in problem_names()]
    if isinstance(name_or_path, str) and path is not None and (_path_like(name_or_path) or path.is_dir()):
        # meant as a file: say what is wrong with it, not which named problems exist
        what = "is a folder, not a problem file" if path.is_dir() else "no such file"
        stem = path.name.rsplit(".", 1)[0] if path.suffix.lower() in (".yaml", ".yml") else ""
        hint = f", did you mean the named problem {stem!r}?" if stem in names else ""
        raise ProblemError(str(path), "(file)", what + hint,
                           "the path of an existing problem file, or a named problem (flapocp list)")
    raise ProblemError(str(name_or_path), "problem", "no such problem file or named problem"
                       + _did_you_mean(name_or_path, names), ", ".join(names))


def resolve_problem(name_or_path: str) -> Path:
    """An existing file path, else the named problem ``problems_dir()/NAME.yaml``.

    Raises
    ------
    ProblemError
        Neither exists. An argument meant as a path (it ends in ``.yaml``/``.yml``, contains a
        slash or is a folder) is named as the file, key path ``(file)``, ``no such file`` (or
        ``is a folder, ...``); a bare name has the key path ``problem`` and the named problems as
        allowed, with the nearest one suggested.
    """
    return _resolve(name_or_path)[0]


def display_name(name_or_path: str) -> str:
    """How errors name the file :func:`resolve_problem` finds.

    ``problems/NAME.yaml`` for a named problem, else the path as given (``str(Path(...))``).
    Raises :class:`ProblemError` like :func:`resolve_problem`.
    """
    return _resolve(name_or_path)[1]


def load_problem(name_or_path: str, overrides: Sequence[str] | Mapping[str, Any] = ()) -> Problem:
    """Read a problem file (name or path), apply overrides, validate.

    ``overrides`` is a sequence of ``--set`` strings ``"KEY=VALUE"``
    (:func:`~flapocp.spec.overrides.apply_override`) or a mapping of dotted keys to Python
    values (:func:`~flapocp.spec.overrides.apply_value`), e.g. ``{"aero.airspeed": 7.0}``.

    The result's ``source`` is the file's path and, for a named problem, ``display_source`` is
    ``problems/NAME.yaml``.

    Raises
    ------
    ProblemError
        For any problem: missing/unreadable file, bad YAML, bad override, invalid content; the
        file is named as :func:`display_name` gives it.
    """
    path, shown = _resolve(name_or_path)
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ProblemError(shown, "(file)", "not UTF-8 text", "a UTF-8 YAML file") from None
    except OSError as e:
        raise ProblemError(shown, "(file)", f"cannot read: {e.strerror or e}", "a readable file") from None
    data = _apply_overrides(_load_yaml(text, shown), overrides, shown)
    return parse_problem(data, source, display_source="" if shown == source else shown)
