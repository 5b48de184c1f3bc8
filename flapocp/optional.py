"""Optional dependencies (the extras: dask, pterasoftware), imported when a run needs them.

No flapocp imports: every layer may ask for an extra and say in its own error what is missing.
"""

from __future__ import annotations

import importlib
from types import ModuleType


def import_optional(name: str, missing: Exception) -> ModuleType:
    """The module ``name``, or ``missing`` raised (from None: the ImportError's traceback says
    nothing the one-line error does not) when it cannot be imported."""
    try:
        return importlib.import_module(name)
    except ImportError:
        raise missing from None
