"""Studies built on single solves: regression checks, sweeps, Pareto fronts, executors.

:func:`unwritable_out` is the common ``--out`` check of the studies' command lines and of
``flapocp``'s own: a folder they could not write in is refused (one line, exit 2) before anything
is solved.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from flapocp.spec import ProblemError


def unwritable_out(out: Path, instead_of_a_file: str = "a writable folder") -> ProblemError | None:
    """Why the folder ``out`` (made when missing) cannot take a command's files, or None when it
    can: ``out`` is a file (allowed: ``instead_of_a_file``), lies under a file, or its nearest
    existing folder refuses a nameless temporary file (so it holds for root as well, whom
    permission bits do not stop; nothing is left behind). The studies' and ``flapocp``'s own
    ``--out`` check."""
    if out.exists() and not out.is_dir():
        return ProblemError(str(out), "--out", "is a file, not a folder", instead_of_a_file)
    existing = next(folder for folder in (out.absolute(), *out.absolute().parents) if folder.exists())
    if not existing.is_dir():
        return ProblemError(str(out), "--out", f"{existing} is a file, not a folder", "a writable folder")
    try:
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as error:
        return ProblemError(str(out), "--out", f"cannot write in {existing} ({error.strerror.lower()})",
                            "a writable folder")
    return None
