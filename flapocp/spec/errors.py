"""The one exception of problem files, :class:`ProblemError`, and the internal failure type.

Validators below the parser raise :class:`_Invalid` (a key path and a message, no file);
:func:`_filed` turns it into a :class:`ProblemError` naming the file (``<python>`` for objects
built in Python) and :func:`_unfiled` turns a :class:`ProblemError` back into one, so that a
caller that knows the real file name can report it.
"""

from __future__ import annotations

import contextlib
import numbers
from collections.abc import Iterator

__all__ = ["ProblemError", "SpecError", "PYTHON_SOURCE", "check_count"]

#: The file name in errors about objects built in Python rather than read from a file.
PYTHON_SOURCE = "<python>"


class ProblemError(Exception):
    """One-line validation error in a problem file (or a problem built in Python).

    ``str(e) == f"{file}: {key_path}: {message} (allowed: {allowed})"``; the
    ``" (allowed: ...)"`` part is omitted when ``allowed`` is empty. File-level problems
    (unreadable, empty, not YAML, not a mapping) use ``key_path == "(file)"``.
    """

    def __init__(self, file: str, key_path: str, message: str, allowed: str = "") -> None:
        super().__init__(file, key_path, message, allowed)
        self.file, self.key_path, self.message, self.allowed = file, key_path, message, allowed

    def __str__(self) -> str:
        tail = f" (allowed: {self.allowed})" if self.allowed else ""
        return f"{self.file}: {self.key_path}: {self.message}{tail}"


def check_count(flag: str, value: object, minimum: int = 1) -> int:
    """``value`` when it is an integer >= ``minimum`` (a count argument such as ``starts``,
    ``workers`` or ``points``), else the CLI's one-line :class:`ProblemError` naming ``flag``."""
    # the type decides (numbers.Integral takes numpy's integers; bool is one but not a count), so
    # that 1.5, "2" and True are refused rather than failing deep inside the solve
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ProblemError(flag, repr(value), f"must be an integer, not {type(value).__name__}",
                           f"an integer >= {minimum}")
    if value < minimum:
        raise ProblemError(flag, str(value), f"must be >= {minimum}", f"an integer >= {minimum}")
    return int(value)


#: Backwards-compatible name of :class:`ProblemError`.
SpecError = ProblemError


class _Invalid(Exception):
    """Internal: a validation failure before the file name is attached."""

    def __init__(self, path: str, message: str, allowed: str = "") -> None:
        super().__init__(path, message, allowed)
        self.path, self.message, self.allowed = path, message, allowed


@contextlib.contextmanager
def _filed(file: str) -> Iterator[None]:
    """Re-raise an :class:`_Invalid` of the block as a :class:`ProblemError` of ``file``.

    An empty ``file`` is reported as :data:`PYTHON_SOURCE`.
    """
    try:
        yield
    except _Invalid as e:
        raise ProblemError(file or PYTHON_SOURCE, e.path, e.message, e.allowed) from None


@contextlib.contextmanager
def _unfiled() -> Iterator[None]:
    """Re-raise a :class:`ProblemError` of the block as an :class:`_Invalid` (file dropped)."""
    try:
        yield
    except ProblemError as e:
        raise _Invalid(e.key_path, e.message, e.allowed) from None
