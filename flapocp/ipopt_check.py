"""Validate a problem file's ``solver.ipopt`` options by asking IPOPT itself.

IPOPT knows several hundred options, their types and their ranges; copying that table would go
stale with every IPOPT release. Instead each option is offered to IPOPT on a one-variable NLP
(``casadi.nlpsol`` construction parses and range-checks every option, ~2 ms), and IPOPT's own
complaint (printed on the C-level stdout) becomes the one-line reason of the spec error.
"""

from __future__ import annotations

import contextlib
import functools
import io
import re
import tempfile
from typing import Mapping

from flapocp.stdio import descriptor1_to

#: IPOPT's range line in its option documentation, e.g. ``0 < (1e-08) <= +inf``
_RANGE_RE = re.compile(r"^\s*(\S+\s*<=?\s*\([^)]*\)\s*<=?\s*\S+)\s*$", re.MULTILINE)
#: the header of a string option's list of valid settings
_VALID_RE = re.compile(r"Valid Settings:\s*(.*)", re.DOTALL)


@functools.lru_cache(maxsize=256, typed=True)
def ipopt_option_error(name: str, value: str | int | float) -> tuple[str, str] | None:
    """``(reason, allowed)`` if IPOPT rejects ``name: value``, else None.

    Cached: a solve parses its problem file several times (CLI, multi-start, the 2N check) and
    each check builds a throwaway IPOPT solver (~10 ms)."""
    import casadi as ca

    x = ca.SX.sym("x")
    options = {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", name: value}}
    text, error = _capture_stdout(lambda: ca.nlpsol("option_check", "ipopt", {"x": x, "f": x**2}, options))
    if error is None:
        if isinstance(value, float) and not value.is_integer():
            # CasADi truncates a float given to an integer option (max_iter: 1.5 -> 1); a
            # string probe tells the option's type by CasADi's "is_int()" assertion
            _, probe = _capture_stdout(
                lambda: ca.nlpsol("option_check", "ipopt", {"x": x, "f": x**2},
                                  {**options, "ipopt": {**options["ipopt"], name: "?"}})
            )
            if probe is not None and "is_int()" in str(probe):
                return f"must be an integer, got {value!r}", "an integer"
        return None
    message = str(error)
    if "No such IPOPT option" in message:
        return "not an IPOPT option", "see IPOPT's option list"
    if "type mismatch" in message:
        return f"has the wrong type for this option ({type(value).__name__})", _allowed(text) or "see IPOPT's option list"
    if name == "linear_solver":  # IPOPT's list names solvers this build cannot load
        return f"IPOPT rejects {value!r}", ", ".join(available_linear_solvers())
    return f"IPOPT rejects {value!r}", _allowed(text) or "see IPOPT's option list"


#: The ``linear_solver`` settings that need no library of their own: which of these a build has is
#: probed (a one-variable solve each). HSL's ma27 ... ma97 and Pardiso are loaded at run time from
#: a library CasADi's wheel does not have; IPOPT parses them and then refuses to start
#: (Invalid_Option), and starting ma97 without its library crashes the process (segmentation
#: fault), so they are never started here: they pass only with the option naming their library.
BUILT_IN_LINEAR_SOLVERS = ("mumps", "spral")
#: The options that give IPOPT the library of a solver it does not have built in.
LIBRARY_OPTIONS = ("hsllib", "pardisolib")


def _solves_with(options: dict) -> bool:
    """False when IPOPT with ``options`` (already parsed) refuses to start: status Invalid_Option."""
    import casadi as ca

    x = ca.SX.sym("x")
    solver = ca.nlpsol("option_check", "ipopt", {"x": x, "f": (x - 1) ** 2}, options)
    _capture_stdout(lambda: solver(x0=0))
    return solver.stats().get("return_status") != "Invalid_Option"


@functools.lru_cache(maxsize=1)
def available_linear_solvers() -> tuple[str, ...]:
    """The settings of :data:`BUILT_IN_LINEAR_SOLVERS` this IPOPT can run (probed once: ~4 ms each)."""
    options = {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes"}}
    return tuple(name for name in BUILT_IN_LINEAR_SOLVERS if ipopt_option_error("linear_solver", name) is None
                 and _solves_with({**options, "ipopt": {**options["ipopt"], "linear_solver": name}}))


def check_ipopt_options(options: Mapping[str, str | int | float]) -> tuple[str, str, str] | None:
    """The first rejected option as ``(name, reason, allowed)``, or None if IPOPT takes them all.

    A ``linear_solver`` IPOPT parses but cannot start (ma27, ma57, pardiso: not in CasADi's wheel)
    is refused unless the options also name its library (:data:`LIBRARY_OPTIONS`); before, every
    solve of it ended ``error (Invalid_Option)`` with a nonsense table."""
    for name, value in options.items():
        problem = ipopt_option_error(name, value)
        if problem is not None:
            return (name, *problem)
    solver = options.get("linear_solver")
    if solver is not None and not any(key in options for key in LIBRARY_OPTIONS):
        available = available_linear_solvers()
        if str(solver).lower() not in available:
            return ("linear_solver", f"{solver!r} is not available in this IPOPT (its library is not loaded: "
                    f"give {' or '.join(LIBRARY_OPTIONS)})", ", ".join(available))
    return None


def _allowed(text: str) -> str:
    """IPOPT's range or list of valid settings from its printed documentation, one line."""
    found = _RANGE_RE.search(text)
    if found:
        return found.group(1)
    found = _VALID_RE.search(text)
    if found:
        settings = [line.split("(")[0].strip() for line in found.group(1).splitlines()]
        return ", ".join(s for s in settings if s and not s.startswith("Default"))
    return ""


def _capture_stdout(call) -> tuple[str, Exception | None]:
    """Run ``call`` with stdout captured (CasADi prints through Python's ``sys.stdout``, C code
    through file descriptor 1); the captured text and the call's error."""
    python_level = io.StringIO()
    error = None
    with tempfile.TemporaryFile(mode="w+b") as sink:
        with descriptor1_to(sink.fileno()), contextlib.redirect_stdout(python_level):
            try:
                call()
            except RuntimeError as exc:
                error = exc
        sink.seek(0)
        return python_level.getvalue() + sink.read().decode(errors="replace"), error
