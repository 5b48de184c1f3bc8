"""A study-only sensitivity knob on the UVLM's vortex cores: :func:`vortex_cores`.

PteraSoftware's unsteady ring solver regularises every line vortex with a core of squared
radius ``r_c0² + 4 λ (ν + a |Γ|) t``: ``r_c0`` is 3 % of the wing's standard mean chord for bound
and wake rings alike, and a wake ring's core grows with its age ``t`` (Lamb–Oseen with Squire's
parameter ``a``; bound rings have no age). The solver passes the radii (``r_c0s``) and the ages
(``ages``) to two induced-velocity functions of ``pterasoftware._aerodynamics_functions``, which it
looks up on that module at every call. :func:`vortex_cores` wraps those two functions for the
duration of a ``with`` block: it multiplies the ``r_c0s`` they receive by ``scale`` and, with
``growth=False``, passes no ages (so every core keeps its initial radius). It copies nothing of
Ptera's: the numerics stay Ptera's own, only two arguments change on the way in.

This is a study instrument (docs/uvlm.md §7.6), not a setting of the reference: the stored
UVLM runs are Ptera's cores as they are; ``scale=1``, ``growth=True`` still goes through the
wrappers (``r_c0s · 1.0`` is exact), so such a run reproduces the stored one bit-for-bit and
checks that the wrapping itself changes nothing. The patch is process-wide while the
block runs (every Ptera ring solver sees it, but the steady ones pass zero core radii, so there it
changes nothing); it is undone on exit, also on an exception, and blocks do not nest (a wrapper
marks itself: no module-level flag).
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Callable, Iterator
from typing import Any

from flapocp.spec import ProblemError
from flapocp.uvlm.errors import require_pterasoftware

__all__ = ["vortex_cores", "check_core_scale", "CORE_SCALE_RANGE", "PATCHED_FUNCTIONS"]

#: The induced-velocity functions of ``pterasoftware._aerodynamics_functions`` that take the ring
#: vortices' core radii and ages (the unsteady ring solver calls no others).
PATCHED_FUNCTIONS: tuple[str, ...] = ("expanded_velocities_from_ring_vortices",
                                      "collapsed_velocities_from_ring_vortices")
#: Allowed ``scale``: ``(low, high]``. Zero would leave the bound rings' collinear legs singular.
CORE_SCALE_RANGE = (0.0, 10.0)

#: The attribute a wrapper carries, so that a nested block sees the patch in place.
_MARK = "__flapocp_vortex_cores__"


def check_core_scale(scale: float) -> float:
    """``scale`` as a float, or a :class:`~flapocp.spec.ProblemError` outside :data:`CORE_SCALE_RANGE`."""
    low, high = CORE_SCALE_RANGE
    try:
        value = float(scale)
    except (TypeError, ValueError):
        value = math.nan
    if not (math.isfinite(value) and low < value <= high):
        raise ProblemError("flapocp.uvlm.cores", "core_scale", f"{scale!r}: not a core-radius factor",
                           f"({low:g}, {high:g}]")
    return value


def _wrapped(original: Callable[..., Any], scale: float, growth: bool) -> Callable[..., Any]:
    """``original`` with its ``r_c0s`` scaled and, without growth, its ``ages`` dropped."""
    @functools.wraps(original)
    def call(*args: Any, **kwargs: Any) -> Any:
        if args:
            raise TypeError(f"{original.__name__}: the core patch expects keyword arguments (Ptera's own calls)")
        kwargs["r_c0s"] = kwargs["r_c0s"] * scale
        if not growth:
            kwargs["ages"] = None
        return original(**kwargs)
    setattr(call, _MARK, True)
    return call


@contextlib.contextmanager
def vortex_cores(scale: float = 1.0, growth: bool = True) -> Iterator[None]:
    """Fly Ptera's ring solvers inside the block with core radii ``scale · r_c0`` (and no age
    growth if ``growth`` is False).

    Parameters
    ----------
    scale : float
        Factor on every ring vortex's initial core radius, in :data:`CORE_SCALE_RANGE`.
    growth : bool
        False: the wake cores do not grow with age (viscous and Squire terms both off).

    Raises
    ------
    ProblemError
        ``scale`` outside :data:`CORE_SCALE_RANGE`.
    RuntimeError
        A block is already active.
    UvlmUnavailable
        PteraSoftware is not installed.
    """
    scale = check_core_scale(scale)
    require_pterasoftware()
    from pterasoftware import _aerodynamics_functions as functions

    originals = {name: getattr(functions, name) for name in PATCHED_FUNCTIONS}
    if any(getattr(original, _MARK, False) for original in originals.values()):
        raise RuntimeError("vortex_cores blocks do not nest")
    try:
        for name, original in originals.items():
            setattr(functions, name, _wrapped(original, scale, growth))
        yield
    finally:
        for name, original in originals.items():
            setattr(functions, name, original)
