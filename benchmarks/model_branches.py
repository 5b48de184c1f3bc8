"""Count the branches on the model's configuration in flapocp/ocp and flapocp/model (issue #25).

A *branch* is an ``if`` statement, conditional expression, comprehension filter or ``match``
whose test reads the configuration: an attribute ``type``, a section's ``model``, ``representation``,
``plunge_shape``, ``prescribed_states``, ``power_model``, a call of ``is_collocated``, a local
flag that stands for one (``finite_span``, ``n_kin``, ``collocated``), or a
comparison with one of the configuration's names ("heave", "flap", "free", "collocated",
"quasi_steady", "theodorsen", "finite_span", "rigid", "flexible"). Run
``python benchmarks/model_branches.py``: one line per file with a branch, then the totals.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "flapocp"
ATTRIBUTES = {"type", "representation", "plunge_shape", "prescribed_states", "power_model"}
#: ``.model`` counts only as a section's model (``problem.aero.model``, ``structure.model``), not
#: as an object's model attribute (``nlp.model``)
SECTIONS = {"aero", "structure", "flight"}
CALLS = {"is_collocated"}
#: local flags that stand for a configuration test (dynamics.py's ``finite_span``, ``n_kin``; not
#: ``free``, which in ocp/ names the optimisation switch or the free variables)
FLAGS = {"finite_span", "n_kin", "collocated"}
NAMES = {"heave", "flap", "free", "collocated", "quasi_steady", "theodorsen", "finite_span", "rigid", "flexible"}


def _reads_configuration(test: ast.AST) -> bool:
    """Whether an ``if`` test reads the model's configuration (module docstring)."""
    for node in ast.walk(test):
        if isinstance(node, ast.Attribute) and node.attr in ATTRIBUTES:
            return True
        if isinstance(node, ast.Attribute) and node.attr == "model" and (
                getattr(node.value, "attr", None) in SECTIONS or getattr(node.value, "id", None) in SECTIONS):
            return True
        if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", None)) in CALLS:
            return True
        if isinstance(node, ast.Name) and node.id in FLAGS:
            return True
        if isinstance(node, ast.Constant) and node.value in NAMES:
            return True
    return False


def branches(path: Path) -> int:
    """Configuration branches in one file."""
    count = 0
    for node in ast.walk(ast.parse(path.read_text())):
        tests = []
        if isinstance(node, (ast.If, ast.IfExp, ast.While)):
            tests = [node.test]
        elif isinstance(node, ast.comprehension):
            tests = node.ifs
        elif isinstance(node, ast.Match):
            tests = [node.subject]
        count += sum(_reads_configuration(t) for t in tests)
    return count


if __name__ == "__main__":
    totals = {}
    for sub in sys.argv[1:] or ("ocp", "model"):
        total = 0
        for path in sorted((PACKAGE / sub).rglob("*.py")):
            n = branches(path)
            if n:
                print(f"{path.relative_to(PACKAGE)} {n}")
            total += n
        totals[sub] = total
    print("totals:", ", ".join(f"{k}/ {v}" for k, v in totals.items()))
