"""``sweep --resume DIR`` and ``pareto --resume DIR``: read back the rows a study wrote (its CSV,
units stripped from the headers), keep the points that succeeded and say which to run again."""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path
from typing import Any, Sequence

from flapocp.spec import ProblemError

#: ``name [unit]`` -> ``name``
_UNIT = re.compile(r"^(.*?) \[[^\]]*\]$")
#: columns that hold whole numbers
_INTEGER_COLUMNS = ("index", "iterations", "refinement_intervals")
#: two values of a resumed study are the same point when they agree to this (relative)
SAME_VALUE_RTOL = 1e-9


def _cell(text: str) -> Any:
    """A CSV cell as the value it was written from: a bool, a number, None (empty) or the text."""
    if text == "":
        return None
    if text in ("True", "False"):
        return text == "True"
    try:
        return float(text)
    except ValueError:
        return text


def read_rows(path: Path) -> list[dict[str, Any]]:
    """The rows of a study CSV (``sweep.csv``, ``front.csv``), headers without their units."""
    try:
        with open(path, newline="", encoding="utf-8") as stream:
            table = list(csv.reader(stream))
    except OSError as error:
        raise ProblemError(str(path.parent), "--resume", f"cannot read {path.name} ({error.strerror or error})",
                           "the --out folder of an earlier run") from None
    if not table:
        raise ProblemError(str(path.parent), "--resume", f"{path.name} is empty", "the --out folder of an earlier run")
    names = [(_UNIT.match(name) or re.match(r"(.*)", name)).group(1) for name in table[0]]
    rows = []
    for line in table[1:]:
        row = {name: _cell(text) for name, text in zip(names, line)}
        for name in _INTEGER_COLUMNS:
            if isinstance(row.get(name), float):
                row[name] = int(row[name])
        rows.append(row)
    return rows


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=SAME_VALUE_RTOL, abs_tol=1e-300)
    return str(a) == str(b)


def resumable(folder: Path, csv_name: str, column: str, values: Sequence[Any] | None) -> tuple[dict[int, dict], list[int]]:
    """The succeeded rows of ``folder/csv_name`` by index, and the indices to run again (failed,
    interrupted or missing). ``values``: what the new run asks for, which the CSV's ``column``
    must match point by point (None: take the CSV's own, as a front does)."""
    rows = read_rows(folder / csv_name)
    written = [row.get(column) for row in sorted(rows, key=lambda row: row.get("index", 0))]
    if values is not None and (len(written) != len(values) or not all(map(_same, written, values))):
        raise ProblemError(str(folder), "--resume", f"{csv_name} holds another study ({len(written)} points of "
                           f"{column} {_show(written)}, asked for {len(values)}: {_show(values)})",
                           "the --param and --values of the run that wrote it")
    kept = {int(row["index"]): row for row in rows if row.get("success") is True}
    again = [index for index in range(len(written)) if index not in kept]
    return kept, again


def _show(values: Sequence[Any]) -> str:
    shown = [f"{value:.6g}" if isinstance(value, float) else str(value) for value in values[:4]]
    return ", ".join(shown) + (", ..." if len(values) > 4 else "")
