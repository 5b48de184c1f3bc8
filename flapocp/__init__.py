"""flapocp: optimal periodic flapping of a flexible bird-scale wing.

The wing's dynamics are written symbolically in CasADi (``flapocp.model``), one flapping
cycle is transcribed by direct collocation (``flapocp.ocp``) and solved with IPOPT.

The Python API (docs/python-api.md)::

    import flapocp
    problem = flapocp.load("bird_scale_flexible_max_efficiency", overrides={"aero.airspeed": 7.0})
    solution = flapocp.solve(problem)          # what `flapocp solve` does
    ocp = flapocp.OCP(problem)                 # built once ...
    a = ocp.solve()
    b = ocp.solve(values={"aero.airspeed": 6.5}, warm_start=a)   # ... solved again, no rebuild
"""

from __future__ import annotations

import importlib
from typing import Any

from flapocp.version import __version__

__all__ = ["load", "evaluate", "solve", "OCP", "Problem", "ProblemError", "Solution", "__version__"]


def __getattr__(name: str) -> Any:
    """The API names, imported on first use: ``flapocp list`` and ``--version`` (and anything
    that imports only ``flapocp.spec``) then do not load CasADi and the solver stack."""
    if name in __all__:
        return getattr(importlib.import_module("flapocp.api"), name)
    raise AttributeError(f"module 'flapocp' has no attribute {name!r}")
