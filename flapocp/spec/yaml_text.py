"""YAML text → plain data, rejecting a key repeated within one mapping.

Plain PyYAML keeps the last of two equal keys; a problem file with ``chord`` written twice is
far more likely a mistake than an intent, so the loader here refuses it. Used for whole files
(:func:`_load_yaml`) and for the ``VALUE`` of a ``--set KEY=VALUE`` (:func:`_safe_load`).
"""

from __future__ import annotations

from collections.abc import Hashable

import yaml

from flapocp.spec.checks import _key, _show
from flapocp.spec.errors import ProblemError


class _Loader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that rejects a key repeated within one mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        """Construct a mapping; ``ConstructorError`` on a duplicate key (``<<`` merges allowed)."""
        seen: set[object] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # `<<` merges may be overridden by explicit keys
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, Hashable) and key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {_key(key)!r}", key_node.start_mark)
            seen.add(key) if isinstance(key, Hashable) else None
        return super().construct_mapping(node, deep=deep)


#: The tail of the errors about a file that is not a problem mapping at all.
_PROBLEM_TEXT = "a YAML mapping with at least name: NAME (docs/problem-file.md)"


def _safe_load(text: str) -> object:
    """``yaml.safe_load`` with duplicate keys rejected."""
    return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)


def _load_yaml(text: str, source: str) -> dict:
    """Parse YAML text into the top-level mapping.

    Raises
    ------
    ProblemError
        Not YAML, empty, or not a mapping (key path ``(file)``).
    """
    try:
        data = _safe_load(text)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        what = " ".join(str(e.problem or e.context or "syntax error").split())
        allowed = "each key once in a mapping" if what.startswith("duplicate key") else _PROBLEM_TEXT
        raise ProblemError(source, "(file)", f"not valid YAML: {what}{where}", allowed) from None
    except Exception as e:  # YAMLError, bad timestamps (ValueError), deep nesting, ...
        what = " ".join(str(e).split())[:200] or type(e).__name__
        raise ProblemError(source, "(file)", f"not valid YAML: {what}", _PROBLEM_TEXT) from None
    if data is None:
        raise ProblemError(source, "(file)", "empty file", _PROBLEM_TEXT)
    if not isinstance(data, dict):
        raise ProblemError(source, "(file)", f"the top level must be a mapping, got {_show(data)}", _PROBLEM_TEXT)
    return data
