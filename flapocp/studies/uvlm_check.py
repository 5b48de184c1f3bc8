"""An optimum (or a problem at its guesses) re-evaluated by PteraSoftware's UVLM.

What ``flapocp evaluate PROBLEM --aero uvlm`` and ``flapocp solve PROBLEM --verify-uvlm``
report (docs/uvlm.md): the problem with every decision variable fixed (at the optimum, or at its
guess), flown by the UVLM and by the problem's own strip model evaluated the UVLM's way —
inviscid, no stall, massless (:data:`flapocp.uvlm.INVISCID_STRIP_OVERRIDES`) — and the gap
``strip / UVLM - 1`` per metric. A flexible wing keeps its mass (its deformation depends on it):
the strip model's inviscid orbit is the one the UVLM replays on a chain of cross sections
(docs/uvlm.md §9), so both sides see the same bending and twist, and ``replay`` says how well
the chain follows it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from flapocp.api import evaluate
from flapocp.spec import Problem, override_problem
from flapocp.uvlm import METRICS, evaluate_uvlm, uvlm_gap
from flapocp.uvlm.compare import inviscid_overrides
from flapocp.uvlm.errors import require_pterasoftware

#: ``replay`` when the problem's wing is flexible.
FLEXIBLE_REPLAY = ("the strip model's inviscid orbit (bending and elastic twist) on a chain of cross sections "
                   "(docs/uvlm.md §9)")


def uvlm_replay(problem: Problem, variables: Mapping[str, float] | None = None,
                trajectory: Mapping[str, Any] | None = None) -> tuple[Problem, str]:
    """``problem`` with its decision variables fixed (to ``variables``, else their guesses), its
    collocated motion set to ``trajectory`` (solution.json's ``kinematics.trajectory``) when given,
    without constraints or objective (only the orbit is evaluated); and what ``replay`` says
    about it."""
    fixed = problem.with_values({**{k: v.guess for k, v in problem.free_variables().items()}, **(variables or {})})
    overrides: dict[str, Any] = {f"constraints.{metric}": None for metric, _ in fixed.constraints}
    if trajectory is not None:
        overrides["kinematics.trajectory"] = dict(trajectory)
    if fixed.trim:
        overrides["constraints.trim"] = None
    replay = FLEXIBLE_REPLAY if fixed.structure.model == "flexible" else "the problem's own wing"
    return override_problem(fixed, overrides), replay


def uvlm_report(
    problem: Problem,
    variables: Mapping[str, float] | None = None,
    *,
    report: Callable[[str], None] | None = None,
    trajectory: Mapping[str, Any] | None = None,
    **uvlm_settings: Any,
) -> dict[str, Any]:
    """The UVLM re-evaluation document (the ``uvlm`` block of solution.json, docs/uvlm.md).

    Keys: ``replay``, ``strip_model`` (the problem's ``aero.model``), ``uvlm`` and
    ``strip_inviscid`` (metric -> value), ``uvlm_gap`` (strip / UVLM - 1), ``last_cycle_change``
    (the UVLM's periodicity of its wake), ``settings`` and ``wall_time_s`` of the UVLM run, and for
    a flexible wing ``uvlm_replay`` (the chain's errors, air power and dissipation).

    Raises
    ------
    UvlmUnavailable
        PteraSoftware is not installed (a ProblemError: one line, exit 2 on the CLI).
    """
    require_pterasoftware()  # a missing extra is said before any work
    replay_problem, replay = uvlm_replay(problem, variables, trajectory)
    # the strip model first: a bad problem fails in seconds, not after the UVLM's minutes
    inviscid = override_problem(replay_problem, inviscid_overrides(replay_problem))
    strip = evaluate(inviscid)
    if replay_problem.structure.model == "flexible":
        result = evaluate_uvlm(inviscid, report=report, orbit=strip, **uvlm_settings)
    else:
        result = evaluate_uvlm(replay_problem, report=report, **uvlm_settings)
    document = {
        "replay": replay,
        "strip_model": problem.aero.model,
        "uvlm": result.metrics(),
        "strip_inviscid": {name: strip.metrics.get(name) for name in METRICS},
        "uvlm_gap": uvlm_gap(strip.metrics, result),
        "last_cycle_change": dict(result.last_cycle_change),
        "settings": dict(result.settings),
        "wall_time_s": result.wall_time_s,
    }
    if result.replay is not None:
        document["uvlm_replay"] = dict(result.replay)
    return document
