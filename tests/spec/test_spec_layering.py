"""flapocp.spec's modules import one way: each only the modules below it (checked with ast)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

#: The modules of flapocp.spec, bottom to top; each may import only modules before it.
ORDER = ("errors", "checks", "yaml_text", "fields", "free_kinematics", "metrics", "section", "schema", "leaves", "problem", "parse", "overrides", "catalogue", "examples", "reference")
#: Read from the source tree, not imported, so that an import cycle fails a test, not collection.
PACKAGE = Path(__file__).resolve().parents[2] / "flapocp" / "spec"
MODULES = {"flapocp.spec", *(f"flapocp.spec.{m}" for m in ORDER)}


def _imports(tree: ast.Module) -> list[tuple[str, ast.stmt]]:
    """``(name, node)`` for every import in ``tree`` of ``flapocp.spec`` or one of its modules."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = {0: "", 1: "flapocp.spec", 2: "flapocp"}.get(node.level, "")
            module = ".".join(p for p in (base, node.module or "") if p)
            # ``from flapocp.spec import schema`` and ``from . import schema`` import a module
            names = [f"{module}.{a.name}" if f"{module}.{a.name}" in MODULES else module for a in node.names]
        else:
            continue
        out += [(name, node) for name in names if name in MODULES or name.startswith("flapocp.spec.")]
    return out


def test_order_lists_every_module() -> None:
    modules = {p.stem for p in PACKAGE.glob("*.py")} - {"__init__"}
    assert modules == set(ORDER), "add the new module to ORDER at its place"


@pytest.mark.parametrize("module", ORDER)
def test_imports_only_modules_below(module: str) -> None:
    tree = ast.parse((PACKAGE / f"{module}.py").read_text(encoding="utf-8"))
    below = ORDER[:ORDER.index(module)]
    for name, node in _imports(tree):
        target = name.removeprefix("flapocp.spec").lstrip(".").split(".")[0]
        assert target in below, (f"flapocp/spec/{module}.py line {node.lineno} imports {name}, "
                                 f"which is not below it in {ORDER}")


@pytest.mark.parametrize("module", (*ORDER, "__init__"))
def test_imports_at_module_level_only(module: str) -> None:
    source = (PACKAGE / f"{module}.py").read_text(encoding="utf-8")
    tree = ast.parse(source)
    top = {id(n) for n in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            assert id(node) in top, f"flapocp/spec/{module}.py line {node.lineno}: import inside a block"
    assert "TYPE_CHECKING" not in source


def test_package_does_not_import_reference() -> None:
    tree = ast.parse((PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    assert all(not name.startswith("flapocp.spec.reference") for name, _ in _imports(tree))


def test_the_checker_sees_an_upward_import() -> None:
    tree = ast.parse("from flapocp.spec.parse import parse_problem\nfrom . import catalogue\n"
                     "from flapocp.spec import schema, Problem\nimport flapocp.spec.reference\n"
                     "from .overrides import apply_value\nfrom flapocp import spec\nimport yaml\n")
    names = [name for name, _ in _imports(tree)]
    assert names == ["flapocp.spec.parse", "flapocp.spec.catalogue", "flapocp.spec.schema", "flapocp.spec",
                     "flapocp.spec.reference", "flapocp.spec.overrides", "flapocp.spec"]
