"""The generated parts of ``docs/cli.md``, from the argument parser, the schema and the writers.

docs/cli.md is prose and real examples written by hand; the lists in it that the code defines
are generated here and sit between markers::

    <!-- generated: NAME (python -m flapocp.cli.reference --write) -->
    ...
    <!-- end generated: NAME -->

``python -m flapocp.cli.reference --write`` rewrites those blocks in place (atomically) and
leaves the rest alone; ``python -m flapocp.cli.reference`` prints the file as it would be. A
test compares the file with :func:`render`, and other tests hold the prose to the parser (every
flag documented in its command's section, every flag named exists, every example parses).
"""

from __future__ import annotations

import argparse
import re
import sys
import textwrap
from collections.abc import Callable, Sequence
from dataclasses import fields
from pathlib import Path

from flapocp.results import TRAJECTORY_UNITS

from flapocp.files import atomic_write_text
from flapocp.spec import FOURIER_PATHS, FREE_ALLOWED
from flapocp.spec.free_kinematics import _FOURIER_PATTERNS
from flapocp.spec.problem import _TOP_KEYS
from flapocp.spec.schema import _ALL_SECTIONS

__all__ = ["DOC_PATH", "BLOCKS", "TRAJECTORY_DOCS", "statuses", "render", "main"]

#: ``docs/cli.md`` of the source checkout.
DOC_PATH = Path(__file__).resolve().parents[2] / "docs" / "cli.md"
_START = "<!-- generated: {name} (python -m flapocp.cli.reference --write) -->"
_END = "<!-- end generated: {name} -->"
_BLOCK_RE = re.compile(r"<!-- generated: (?P<name>[a-z-]+) \(python -m flapocp\.cli\.reference --write\) -->\n"
                       r"(?P<body>.*?)<!-- end generated: (?P=name) -->", re.DOTALL)
_WIDTH = 100


def _code(text: str) -> str:
    return f"`{text}`"


def _wrap(text: str) -> str:
    return "\n".join(textwrap.wrap(text, _WIDTH, break_long_words=False, break_on_hyphens=False))


# ---------------------------------------------------------------- the command line

def _synopsis() -> str:
    """Every command's usage, from the parser, wrapped with its continuation lines indented."""
    from flapocp.cli.parser import _parser, _subcommands, _usage_tokens

    lines = ["```", "flapocp --version"]
    for name, sub in _subcommands(_parser()).items():
        tokens = _usage_tokens(sub)
        head = " ".join(tokens[:2])  # "flapocp NAME"
        indent = " " * (len(head) + 1)
        line = head
        for token in tokens[2:]:
            if len(line) + 1 + len(token) > _WIDTH:
                lines.append(line)
                line = indent + token
            else:
                line += " " + token
        lines.append(line)
    return "\n".join([*lines, "```"])


# ---------------------------------------------------------------- the problem file's keys

def _top_level_keys() -> str:
    return _wrap("Top-level keys: " + ", ".join(map(_code, _TOP_KEYS)) + ".")


def _section_keys() -> str:
    """Every section's keys, the ones ``--set section.KEY=...`` takes."""
    rows = ["| section | keys |", "|---|---|"]
    for section, cls in _ALL_SECTIONS.items():
        rows.append(f"| `{section}` | " + ", ".join(_code(f.name) for f in fields(cls)) + " |")
    return "\n".join(rows)


def _freeable() -> str:
    scalars = FREE_ALLOWED[:-len(FOURIER_PATHS)]
    return _wrap("Fields that may be freed as `{min, max, guess}` (`flapocp.spec.FREE_ALLOWED`): "
                 + ", ".join(map(_code, scalars)) + " (the `flight.*` ones with `flight.model: longitudinal`, not "
                 "yet available); with `kinematics.type: free` also the Fourier "
                 "coefficients " + ", ".join(map(_code, _FOURIER_PATTERNS)) + " (K = 1..`kinematics.harmonics`). "
                 "Any other field is a number: freeing it is exit 2, naming these.")


# ---------------------------------------------------------------- statuses and files

def statuses() -> dict[str, tuple[str, str]]:
    """Every ``status`` a command reports: exit code and meaning."""
    from flapocp.cli.study import INTERRUPTED
    from flapocp.ocp.ipopt import STATUS_NAMES, SUCCESS_STATUSES
    from flapocp.ocp.starts import TIME_LIMIT

    ipopt = {status: ", ".join(f"`{k}`" for k, v in STATUS_NAMES.items() if v == status) for status in STATUS_NAMES.values()}
    meaning = {
        "optimal": "IPOPT converged to a local optimum",
        "acceptable": "IPOPT stopped at its acceptable tolerances",
        "feasible": "a feasible point (IPOPT's square-problem result)",
        "infeasible": "IPOPT found the constraints locally infeasible",
        "max_iter": "IPOPT reached `max_iter`",
        "max_time": "IPOPT reached `max_wall_time` or `max_cpu_time` (one call; `solver.time_limit` caps the whole solve)",
        "restoration_failed": "IPOPT's feasibility restoration failed",
        "step_too_small": "IPOPT's search direction became too small",
        "diverging": "the iterates diverged",
        "nan_in_evaluation": "a NaN or infinity in a function or derivative",
        "step_failed": "the step computation failed (linear solver)",
        "stopped": "IPOPT was asked to stop by its intermediate callback",
    }
    out = {status: ("0" if status in SUCCESS_STATUSES else "1", f"{meaning[status]} ({ipopt[status]})")
           for status in STATUS_NAMES.values()}
    out["converged"] = ("0", "`evaluate`: the periodic orbit at the guess converged (nothing was optimised); the "
                             "problem's constraints that the guess breaks follow as `violated: at the guess: …` lines")
    out["stability_check_failed"] = ("1", "the optimum's spectral radius, recomputed by CVODES, breaks "
                                          "`constraints.spectral_radius`")
    out[TIME_LIMIT] = ("1", "`solver.time_limit` ran out: the last iterate's orbit is reported, with what the "
                            "deadline skipped")
    out["error"] = ("1", "any other IPOPT return status (e.g. `Invalid_Option`, `Internal_Error`); the table names "
                         "IPOPT's own beside it")
    out[INTERRUPTED] = ("130", "Ctrl-C: a sweep's or front's points not finished, or a multi-start's best "
                               "finished start (`--out DIR/solution.json`)")
    return out


#: What each named column of trajectories.csv holds (the keys of :data:`flapocp.results.TRAJECTORY_UNITS`),
#: in the order the file has them.
TRAJECTORY_DOCS: dict[str, str] = {
    "tau": "τ = f t, 0 … 1",
    "u": "free flight (`flight.model: longitudinal`): the centre of mass's forward velocity in body axes",
    "w": "free flight: the centre of mass's upward velocity in body axes",
    "q": "free flight: the body's nose-up pitch rate",
    "theta_b": "free flight: the body's nose-up pitch attitude θ_b",
    "h": "free flight: altitude of the centre of mass above the first row's, ∫ (u sin θ_b + w cos θ_b) dt "
         "(at τ = 1: climb_rate / f)",
    "distance": "free flight: horizontal distance the centre of mass has flown since the first row, "
                "∫ (u cos θ_b − w sin θ_b) dt (at τ = 1: flight_speed / f)",
    "flap_angle": "root flap angle φ (positive tip down)",
    "heave": "heave displacement h (kinematics.type: heave, in place of flap_angle)",
    "pitch_angle_root": "root feathering angle θ_root (positive nose up)",
    "flap_moment": "root flapping moment the actuator delivers, M_φ",
    "heave_force": "heave force F_h (heave, in place of flap_moment)",
    "feathering_moment": "root feathering moment M_θ",
    "power": "root input power P = M_φ φ̇ + M_θ θ̇_root (unsmoothed)",
    "lift": "vertical force of the wing (the integrand of mean_lift)",
    "thrust": "forward force Σ l sin γ (the integrand of mean_thrust)",
    "drag": "profile drag Σ d cos γ (the integrand of mean_drag)",
    "tip_deflection": "elastic tip deflection w(b), positive down (0 for a rigid wing)",
    "tip_twist": "elastic tip twist ϑ(b), positive nose up (0 for a rigid wing)",
    "root_stress": "root bending face stress σ (its largest \\|σ\\| is peak_root_stress)",
    "alpha_root": "angle of attack of the strip nearest the root",
    "alpha_mid": "angle of attack of the middle strip",
    "alpha_tip": "angle of attack of the strip nearest the tip",
    "stall_margin": "aero.stall_angle − the largest \\|α\\| of all strips (negative: some strip is stalled)",
}


def _trajectories() -> str:
    """The columns of trajectories.csv, in the order they are written, with their units."""
    from flapocp.results import TIME_COLUMN

    def unit(name: str) -> str:
        return TRAJECTORY_UNITS[name] or "-"

    rows = ["| header | unit | content |", "|---|---|---|",
            f"| `tau [-]` | - | {TRAJECTORY_DOCS['tau']} |",
            f"| `{TIME_COLUMN}` | s | physical time t = τ / f, f the optimal (or fixed) flapping frequency |",
            "| one per state, e.g. `bending_1 [m]`, `torsion_2 [rad]`, `bending_1_rate [m/s]`, "
            "`strip_1_aero_lag_1 [rad]` | m, rad, m/s, rad/s | the wing's states: modal amplitudes (each the tip "
            "value of its unit-tip mode), their rates, the aerodynamic lag states (none for a rigid quasi-steady "
            "wing) |"]
    for name in TRAJECTORY_DOCS:  # in the order of the file, heave's columns beside those they replace
        if name != "tau":
            rows.append(f"| `{name} [{unit(name)}]` | {unit(name)} | {TRAJECTORY_DOCS[name]} |")
    return "\n".join(rows)


def _status_table() -> str:
    rows = ["| status | exit | meaning |", "|---|---|---|"]
    rows += [f"| `{status}` | {code} | {text} |" for status, (code, text) in statuses().items()]
    return "\n".join(rows)


#: The generated blocks of docs/cli.md by name.
BLOCKS: dict[str, Callable[[], str]] = {
    "synopsis": _synopsis,
    "top-level-keys": _top_level_keys,
    "section-keys": _section_keys,
    "freeable": _freeable,
    "statuses": _status_table,
    "trajectories": _trajectories,
}


def render(text: str) -> str:
    """``text`` (docs/cli.md) with every generated block rewritten.

    Raises
    ------
    ValueError
        A block names no generator, or a generator has no block in ``text``.
    """
    found: list[str] = []

    def replace(match: re.Match[str]) -> str:
        name = match["name"]
        if name not in BLOCKS:
            raise ValueError(f"docs/cli.md: unknown generated block {name!r} (known: {', '.join(BLOCKS)})")
        found.append(name)
        return f"{_START.format(name=name)}\n{BLOCKS[name]()}\n{_END.format(name=name)}"

    out = _BLOCK_RE.sub(replace, text)
    missing = [name for name in BLOCKS if name not in found]
    if missing:
        raise ValueError(f"docs/cli.md has no generated block {', '.join(missing)}")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Print docs/cli.md with its blocks regenerated, or rewrite it with ``--write [PATH]``."""
    parser = argparse.ArgumentParser(prog="python -m flapocp.cli.reference", description=__doc__.splitlines()[0])
    parser.add_argument("--write", nargs="?", const="", metavar="PATH",
                        help=f"rewrite the generated blocks of PATH (default {DOC_PATH})")
    args = parser.parse_args(argv)
    path = Path(args.write) if args.write else DOC_PATH  # DOC_PATH read now: a test points it elsewhere
    if not path.is_file():  # an installed wheel has no docs/: the page lives in the source checkout
        parser.error(f"{path}: no such file (allowed: docs/cli.md of a source checkout, or --write PATH)")
    text = render(path.read_text(encoding="utf-8"))
    if args.write is None:
        sys.stdout.write(text)
    else:
        atomic_write_text(path, text)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
