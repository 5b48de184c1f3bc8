"""Command line (docs/cli.md): ``main`` parses arguments, calls the library and prints.

``flapocp.cli.main`` runs the commands; ``parser`` is their argument parser; ``interrupt`` handles Ctrl-C; ``output`` writes ``--out``
folders and prints tables. Nothing below this package prints.
"""

from flapocp.cli.interrupt import _CtrlC
from flapocp.cli.main import main
from flapocp.cli.output import _json_value, _print_solution, unit_headers

__all__ = ["main", "_CtrlC", "_json_value", "_print_solution", "unit_headers"]
