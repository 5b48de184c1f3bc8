"""An independent UVLM re-evaluation of a flapocp problem through PteraSoftware.

``evaluate_uvlm(problem)`` flies the problem's rectangular wing through its kinematics (a flexible
one on the orbit given as ``orbit=``, replayed on a chain of cross sections) with PteraSoftware's unsteady ring-vortex lattice method and returns the cycle averages per
wing (:class:`UvlmResult`); ``uvlm_gap(strip_metrics, result)`` is a strip model's relative gap
to it. docs/uvlm.md describes the conventions and the comparison. numpy only here:
PteraSoftware (``pip install '.[uvlm]'``) is imported when a run starts, and its absence
raises :class:`UvlmUnavailable`.

Modules: ``errors`` (the lazy import), ``kinematics`` (root angles, Ptera's angle motions),
``geometry`` (the Ptera airplane and movement), ``run`` (:func:`evaluate_uvlm`), ``compare``
(:data:`INVISCID_STRIP_OVERRIDES`, :func:`uvlm_gap`); a flexible wing's ``elastic`` (the orbit's
Fourier fit, the structure's power), ``chain`` (the cross sections' motions), ``flexible`` (the
chain's refinement, power and errors) and ``power`` (the panels' air power).
"""

from __future__ import annotations

from flapocp.uvlm.compare import INVISCID_STRIP_OVERRIDES, uvlm_gap
from flapocp.uvlm.errors import INSTALL_HINT, UvlmUnavailable
from flapocp.uvlm.run import METRICS, UvlmResult, default_steps_per_cycle, evaluate_uvlm

__all__ = ["evaluate_uvlm", "uvlm_gap", "UvlmResult", "UvlmUnavailable", "INVISCID_STRIP_OVERRIDES",
           "METRICS", "INSTALL_HINT", "default_steps_per_cycle"]
