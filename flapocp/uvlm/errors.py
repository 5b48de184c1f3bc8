"""The UVLM's one error of its own, :class:`UvlmUnavailable`, and the lazy PteraSoftware import.

PteraSoftware is an optional dependency (``pip install '.[uvlm]'``): it pulls in numba,
VTK, PyVista and MuJoCo (about 1.3 GB), which flapocp's optimiser never needs. So it is imported
only when a UVLM run starts, through :func:`require_pterasoftware`.
"""

from __future__ import annotations

from types import ModuleType

from flapocp.optional import import_optional
from flapocp.spec import ProblemError

__all__ = ["UvlmUnavailable", "require_pterasoftware", "INSTALL_HINT"]

#: What :class:`UvlmUnavailable` says is wrong.
INSTALL_HINT = "the UVLM needs PteraSoftware: pip install '.[uvlm]'"
#: Its ``(allowed: ...)`` tail, as every bad-input message has one.
WITHOUT_UVLM = "the strips alone (no --aero uvlm, no --verify-uvlm), or PteraSoftware installed"


class UvlmUnavailable(ProblemError):
    """PteraSoftware is not installed.

    A :class:`~flapocp.spec.ProblemError`, so that whatever reports bad input as one line
    (the CLI prints ``error: ...`` and exits 2) reports this as well; ``str()`` is
    :data:`INSTALL_HINT` and the ``(allowed: ...)`` tail, with no file or key path.
    """

    def __init__(self) -> None:
        super().__init__("flapocp.uvlm", "pterasoftware", INSTALL_HINT, WITHOUT_UVLM)

    def __str__(self) -> str:
        return f"{INSTALL_HINT} (allowed: {WITHOUT_UVLM})"


def require_pterasoftware() -> ModuleType:
    """The ``pterasoftware`` module.

    Raises
    ------
    UvlmUnavailable
        It cannot be imported.
    """
    return import_optional("pterasoftware", UvlmUnavailable())
