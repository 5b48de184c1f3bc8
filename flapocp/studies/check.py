"""Regression check (``flapocp check``): re-solve named problems and compare with ``results/``.

A problem with an objective is solved; one without is evaluated. The reference is
``results/<name>/solution.json`` (written by ``flapocp check --update``, deliberately), compared
with :func:`flapocp.results.compare_solutions` under :class:`flapocp.results.Tolerances`.
The references are a source checkout's ``results/``, found beside its ``problems/`` (where the
named problems come from), whatever the working directory (:func:`default_references`); they do
not ship in the wheel (``--update`` rewrites them, which an installed package must not do).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from flapocp.api import OCP
from flapocp.ocp import strategy
from flapocp.results import Comparison, Solution, Tolerances, compare_solutions, read_solution
from flapocp.files import atomic_write_text
from flapocp.spec import Problem, ProblemError, load_problem, override_problem, problem_names, problems_dir

#: The folder of the references, beside the named problems' ``problems/``.
REFERENCES_FOLDER = "results"


@dataclass(frozen=True)
class CheckRow:
    """One line of the check table."""

    problem: str
    status: str
    comparison: Comparison | None
    #: why there is no comparison (no reference yet), or "" when compared
    note: str = ""
    #: the problem file changed since the reference was written
    spec_changed: bool = False

    @property
    def passed(self) -> bool:
        """Compared and within tolerance."""
        return self.comparison is not None and self.comparison.passed


def default_references() -> Path | None:
    """``results/`` beside the named problems' folder (``problems/`` of the source checkout the
    package runs from), None when there is none (an installed wheel ships ``problems/`` only)."""
    folder = problems_dir().resolve().parent / REFERENCES_FOLDER
    return folder if folder.is_dir() else None


def reference_path(references: Path, name: str) -> Path:
    """Where the reference of problem ``name`` lives."""
    return Path(references) / name / "solution.json"


def run_problem(name: str) -> Solution:
    """Solve ``name`` as ``flapocp solve`` does but without the 2N check (the references freeze
    one grid's optimum), or evaluate it when it has no objective."""
    problem = load_problem(name)
    if problem.objective is None:
        return OCP(problem).evaluate()
    return strategy.solve(problem, workers=1, refine=False)


def at_reference_variables(problem: Problem, reference: dict[str, Any]) -> dict[str, Any] | None:
    """The new code's evaluation of ``problem`` with every decision variable fixed at the
    reference's value (a collocated free motion replayed from the reference's ``kinematics``
    block), as a solution document; None when the reference has no variables."""
    variables = reference.get("variables") or {}
    if not variables or reference.get("objective") is None:
        return None
    overrides: dict[str, Any] = dict(variables)
    kinematics = reference.get("kinematics") or {}
    if kinematics.get("representation") == "collocated":
        overrides["kinematics"] = kinematics  # the grid trajectory is not in ``variables``
    try:
        fixed = override_problem(problem, overrides)
    except ProblemError as error:  # e.g. a variable the new problem no longer has
        return {"success": False, "status": f"not replayable: {error}"}
    return OCP(fixed).evaluate().to_json()


def compare_with_reference(problem: Problem, solution: Solution, reference: dict[str, Any],
                           tolerances: Tolerances = Tolerances()) -> Comparison:
    """``solution`` of ``problem`` against its ``reference`` document, the variables judged by
    the Lagrangian loss of the reference's variables under the new code (:class:`Tolerances`)."""
    document = solution.to_json()
    at_reference = at_reference_variables(problem, reference) if document.get("objective") else None
    return compare_solutions(reference, document, tolerances, at_reference=at_reference)


def check(names: list[str] | None, references: Path, update: bool = False, tolerances: Tolerances = Tolerances()) -> list[CheckRow]:
    """Re-run ``names`` (default: every named problem) and compare or, with ``update``, rewrite."""
    rows = []
    for name in names or [n for n, _ in problem_names()]:
        solution = run_problem(name)
        document = solution.to_json()
        path = reference_path(references, name)
        if update:
            atomic_write_text(path, json.dumps(document, indent=2) + "\n")
            rows.append(CheckRow(name, solution.status, compare_solutions(document, document, tolerances), note="reference written"))
            continue
        if not path.exists():
            rows.append(CheckRow(name, solution.status, None, note=f"no reference at {path}"))
            continue
        reference = read_solution(path)
        problem = load_problem(name)
        # the named problem's own document (a solution solved with overrides carries their hash)
        changed = reference.get("meta", {}).get("spec_sha256") != problem.sha256()
        comparison = compare_with_reference(problem, solution, reference, tolerances)
        rows.append(CheckRow(name, solution.status, comparison, spec_changed=changed))
    return rows
