"""Studies built on single solves: regression checks, sweeps, Pareto fronts, executors.

:func:`unwritable_out` is the studies' common ``--out`` check: their command lines refuse a
folder they could not write in (one line, exit 2) before anything is solved.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from flapocp.spec import ProblemError


def unwritable_out(out: Path) -> str | None:
    """The one-line reason why the folder ``out`` (made when missing) cannot take a study's
    files, or None when it can. Tries a nameless temporary file in the nearest existing folder
    (so it holds for root as well, whom permission bits do not stop); nothing is left behind."""
    if out.exists() and not out.is_dir():
        return str(ProblemError(str(out), "--out", "is a file, not a folder", "a writable folder"))
    existing = next(folder for folder in (out.absolute(), *out.absolute().parents) if folder.exists())
    if not existing.is_dir():
        return str(ProblemError(str(out), "--out", f"{existing} is a file, not a folder", "a writable folder"))
    try:
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as error:
        return str(ProblemError(str(out), "--out", f"cannot write in {existing} ({error.strerror})",
                                "a writable folder"))
    return None
