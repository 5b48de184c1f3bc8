"""Markdown reference of the problem file, generated from the schema's field metadata.

``python -m flapocp.spec.reference`` prints it; ``python -m flapocp.spec.reference --write``
writes ``docs/problem-file.md`` (atomically). A test compares the file with
:func:`problem_file_reference`, so the reference cannot drift from the validator.
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
from collections.abc import Sequence
from dataclasses import MISSING, Field, fields
from pathlib import Path

from flapocp.files import atomic_write_text
from flapocp.spec.checks import VARIABLE_KEYS
from flapocp.spec.examples import COLLOCATED_EXAMPLE, EXAMPLE, FLIGHT_EXAMPLE, FREE_EXAMPLE, LONGITUDINAL_EXAMPLE
from flapocp.spec.free_kinematics import _FOURIER_PATTERNS, FOURIER_PATHS, AngleLimits, FourierSeries
from flapocp.spec.metrics import RANGE_METRICS
from flapocp.spec.problem import _TOP_KEYS, TRIM_KEY, Problem
from flapocp.spec.schema import (
    _SECTIONS, BOUND_KEYS, FLEXIBLE_METRICS, FLIGHT_METRICS, FREE_ALLOWED, LONGITUDINAL_KEYS, LONGITUDINAL_METRICS,
    METRIC_DOCS, METRIC_UNITS, METRICS, OBJECTIVE_METRICS, SENSES, TRIM_METRICS, UPPER_BOUND_METRICS, Flight, Tail,
    WingRoot,
)

__all__ = ["problem_file_reference", "DOC_PATH", "EXAMPLE", "FREE_EXAMPLE", "FLIGHT_EXAMPLE", "LONGITUDINAL_EXAMPLE",
           "main"]

#: Where ``--write`` puts the reference: ``docs/problem-file.md`` of the source checkout.
DOC_PATH = Path(__file__).resolve().parents[2] / "docs" / "problem-file.md"

_TYPES = {
    "float": "number", "value": "number or `{min, max, guess}`", "int": "integer", "enum": "choice",
    "bool": "boolean", "options": "mapping", "name": "string", "text": "string",
    "section": "mapping", "objective": "mapping", "constraints": "mapping", "series": "mapping",
    "limits": "mapping", "trajectory": "mapping of lists", "coefficients": "list of numbers or `{min, max, guess}`",
    "interval": "list `[lo, hi]`", "optional": "number or `null`", "flight": "mapping", "record": "mapping",
}


def _num(x: float) -> str:
    """A number as written in the reference: ``pi/2``, ``2pi``, ``1e8``, ``0.25``."""
    if x != 0 and math.isfinite(x):
        for den in (1, 2, 4):
            k = x / math.pi * den
            if abs(k - round(k)) < 1e-12 and 0 < abs(round(k)) <= 8:
                k = round(k)
                sign, k = ("-" if k < 0 else ""), abs(k)
                num = "pi" if k == 1 else f"{k}pi"
                return f"{sign}{num}" if den == 1 else f"{sign}{num}/{den}"
    if float(x).is_integer() and abs(x) < 1e6:
        return str(int(x))
    digits = next(p for p in range(1, 18) if float(f"{x:.{p}g}") == x)
    text = f"{x:.{digits}g}"
    return text.replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def _wrap(text: str, bullet: bool = False) -> list[str]:
    """A paragraph (or a ``- `` bullet) wrapped at 96 columns, never inside inline code."""
    parts = text.split("`")
    glued = "`".join(p.replace(" ", "\0") if i % 2 else p for i, p in enumerate(parts))
    lines = textwrap.wrap(glued, 96, initial_indent="- " if bullet else "",
                          subsequent_indent="  " if bullet else "", break_long_words=False,
                          break_on_hyphens=False)
    return [line.replace("\0", " ") for line in lines]


def _code(text: str) -> str:
    """Inline code."""
    return f"`{text}`"


def _cell(text: str) -> str:
    """A table cell (pipes escaped)."""
    return text.replace("|", "\\|")


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def _allowed(f: Field) -> str:
    """The allowed values of a field, from its rule."""
    meta = f.metadata
    kind = meta["kind"]
    if kind in ("float", "value", "optional"):
        return _code(meta["range"].label)
    if kind == "coefficients":
        return f"each in {_code(meta['range'].label)}; at most `harmonics` entries"
    if kind == "interval":
        return f"`lo < hi`, both in {_code(meta['range'].label)}"
    if kind == "int":
        return ", ".join(map(str, meta["choices"])) if meta["choices"] else f"{meta['lo']}..{meta['hi']}"
    if kind == "enum":
        return ", ".join(map(_code, meta["choices"]))
    if kind == "bool":
        return "`true`, `false`"
    if kind == "options":
        return "IPOPT option names `[a-z_0-9]+`; string, number or boolean values"
    return {"name": "`[A-Za-z0-9_-]+`", "text": "one line", "section": f"see [`{f.name}`](#{f.name})",
            "objective": "see [`objective`](#objective)", "series": "see [`flap`, `pitch`](#flap-and-pitch)",
            "limits": "see [`limits`](#limits)", "trajectory": "see [`trajectory`](#trajectory)", "constraints": "see [`constraints`](#constraints)",
            "flight": "see [`flight`](#flight)", "record": f"see [`{f.name}`](#{f.name})"}[kind]


def _default(f: Field) -> str:
    """The default of a field as written in a file."""
    kind = f.metadata["kind"]
    if f.default is MISSING and f.default_factory is MISSING:
        return "required"
    if kind in ("section", "limits") or (kind == "record" and f.default_factory is not MISSING):
        return "all defaults"
    if kind == "trajectory":
        return "absent"
    if kind == "series":
        return "all padded"
    if kind == "coefficients":
        return "`[]` (all padded)"
    if kind == "options" or kind == "constraints":
        return "`{}`"
    v = f.default
    if v is None:
        return "absent"
    if isinstance(v, bool):
        return _code("true" if v else "false")
    if isinstance(v, str):
        return _code(v) if v else '`""`'
    if isinstance(v, tuple):
        return _code("[" + ", ".join(map(_num, v)) + "]")
    return _code(_num(v))


def _unit(unit: str) -> str:
    """A unit cell ("-" when dimensionless)."""
    return unit or "-"


def _key_table(cls: type) -> list[str]:
    """The key table of a section or record dataclass."""
    rows = [[_code(f.name), _TYPES[f.metadata["kind"]], _unit(f.metadata["unit"]), _allowed(f),
             _default(f), f.metadata["doc"]] for f in fields(cls)]
    return _table(["key", "type", "unit", "allowed", "default", "description"], rows)


def _section_lines(key: str, cls: type) -> list[str]:
    """The heading, summary and key table of one section."""
    doc = (cls.__doc__ or "").strip().splitlines()[0]
    return ["", f"## `{key}`", "", doc, "", *_key_table(cls)]


def _free_lines() -> list[str]:
    """The subsections of ``kinematics.type: free``: the series, the rules, the limits, an example."""
    pattern = ", ".join(map(_code, _FOURIER_PATTERNS))
    rules = [
        "Entry K of a `sin` or `cos` list (1-based) is harmonic K; each entry is a number (fixed) or "
        "a decision variable `{min, max, guess}`, in rad.",
        "Padding: a list shorter than `harmonics` is padded with free coefficients `{min: -L, max: "
        "L, guess: 0}`, `L` the angle limit: `limits.flap_angle` for `flap`, `max(|lo|, |hi|)` of "
        "`limits.pitch_angle` for `pitch`. An omitted list is all padding; a list longer than "
        "`harmonics` is an error.",
        "Phase anchor: `flap.cos` entry 1 is always 0 (a fixed 0, or omitted; a nonzero number or a "
        "variable is an error) and `flap.sin` entry 1 is `>= 0` (a number `>= 0` or a variable with "
        "`min >= 0`; padded: `{min: 0, max: L, guess: L/2}`). Together they fix the time origin.",
        f"Decision-variable paths: {pattern}, with K the harmonic number (1..`harmonics`), e.g. "
        "`kinematics.flap.sin.2` (`flapocp.spec.FOURIER_PATHS` lists them for K = 1..20). The "
        "same paths name the results' variables and work in `--set`: `kinematics.flap.sin.2=0.1` "
        "fixes it, `kinematics.flap.sin.2.max=0.3` moves a bound, `kinematics.flap.sin=[0.5, 0]` sets "
        "the list; a K past the written list (K <= `harmonics`) first pads the list up to K. "
        "`Problem.value` reads 0 for a harmonic the problem does not have.",
        "`representation`, `harmonics`, `flap`, `pitch`, `limits` and `guess_from_harmonic` are "
        "for `type: free` only; with `type: free`, `flap_amplitude`, `heave_amplitude`, "
        "`pitch_mean`, `pitch_amplitude` and `phase` must not be written. `--set "
        "kinematics.type=free` drops those harmonic keys (and switching back drops the free ones).",
        "`representation: collocated` makes the motion free at every collocation point (below); "
        "`type: free` works with a rigid and a flexible wing, both power models and every "
        "aerodynamic model.",
        "`guess_from_harmonic: true` solves the one-harmonic problem under the same limits first "
        "and starts from its optimum.",
    ]
    formula = ["phi(tau)   =        sum_K s_K sin(2 pi K tau) + c_K cos(2 pi K tau),   K = 1..harmonics",
               "theta(tau) = mean + sum_K s_K sin(2 pi K tau) + c_K cos(2 pi K tau)"]
    return [
        "", "### Free-form kinematics (`type: free`)", "",
        *_wrap("With `tau = f t` the phase of the cycle (`f` = `frequency`), the root angles are "
               "Fourier series whose coefficients the optimiser may choose:"),
        "", "```text", *formula, "```", "",
        *(line for text in rules for line in _wrap(text, bullet=True)),
        "", "### `flap` and `pitch`", "",
        *_wrap("The Fourier coefficients of one root angle, in rad: `kinematics.flap` has the keys "
               "`sin` and `cos`, `kinematics.pitch` also `mean`."),
        "", *_key_table(FourierSeries),
        "", "### `limits`", "",
        *_wrap((AngleLimits.__doc__ or "").strip().splitlines()[0]),
        "", *_key_table(AngleLimits),
        "", "```yaml", *FREE_EXAMPLE.rstrip("\n").splitlines(), "```",
        *_collocated_lines(),
    ]


def _collocated_lines() -> list[str]:
    """The ``representation: collocated`` subsection and its ``trajectory``."""
    rules = [
        "The flap and pitch angles are states of the model, `phi'' = a_phi` and `theta'' = a_theta` "
        "(`'` = d/dtau), with each acceleration held constant on one collocation interval: "
        "2 x `discretization.intervals` controls the optimiser chooses besides the scalar decision "
        "variables. The angles are piecewise quadratic and C1: any periodic motion, to the grid's "
        "resolution.",
        "Phase anchor: `phi(0) = 0` and `dphi/dt(0) >= 0`.",
        "`flap` and `harmonics` are not used (writing them is an error), nor `pitch` but for "
        "`pitch.mean`, a number: the mean of the start motion (0, the default: the middle of "
        "`limits.pitch_angle`); `limits` works as "
        "for Fourier kinematics, including `flap_acceleration` and `pitch_acceleration`. Rates are "
        "linear and accelerations constant on an interval, so their limits hold between the "
        "collocation points exactly; an angle can pass its limit between points by at most "
        "`|a| (dt/2)^2 / 2` (`verification.limit_excess_between_points` reports the exact excess).",
        "Needs `discretization.scheme: radau` with `degree >= 2` (exact piecewise quadratics, a point "
        "at each interval's end).",
        "`trajectory` (optional): lists `flap_angle`, `flap_rate`, `flap_acceleration`, "
        "`pitch_angle`, `pitch_rate`, `pitch_acceleration` (rad, rad/s, rad/s^2) at the interval "
        "starts `tau_k = k / N`, `N = discretization.intervals` entries each; accelerations sum to "
        "0 (periodic rates); optional `frequency` (Hz), the frequency the rates and accelerations "
        "are written at (default: the problem's): flown at another frequency the motion keeps its "
        "shape in `tau`. `evaluate` flies it (it is fixed by the angles at `tau = 0` and the "
        "accelerations; the other entries start the solver); `solve` starts from it. "
        "`solution.json`'s `kinematics` block holds the optimum in this form, so pasting it back "
        "replays it. `--set kinematics.trajectory={...}` replaces the whole mapping, "
        "`--set kinematics.trajectory.pitch_acceleration=[...]` one list (the others kept).",
        "Without a trajectory, `solve` starts from the one-harmonic optimum under the same limits "
        "(`guess_from_harmonic: true`, the Fourier representation with every coefficient free), or "
        "from `phi = L/2 sin(2 pi tau)`, `theta` at the middle of its interval leading by a quarter "
        "cycle (`guess_from_harmonic: false`).",
        "Not available with it: `constraints.spectral_radius` (the multipliers are reported: the "
        "wing's own, without the prescribed root motion).",
    ]
    return [
        "", "### Collocated motion (`representation: collocated`)", "",
        *(line for text in rules for line in _wrap(text, bullet=True)),
        "", "### `trajectory`", "",
        *_wrap("The collocated motion at the interval starts, six lists of `N` numbers (a mapping; "
               "absent by default). Example with N = 4 (a problem needs `discretization.intervals: 4`):"),
        "", "```yaml", *COLLOCATED_EXAMPLE.rstrip("\n").splitlines(), "```",
    ]


def _flight_lines() -> list[str]:
    """The ``flight`` section and trimmed level flight (``constraints: {trim: true}``)."""
    formula = ["mean_lift  = m g / 2                          (per wing: half the weight)",
               "net_thrust = 1/2 rho V^2 body_drag_area / 2   (per wing: half the body drag)"]
    rules = [
        "`trim: true` asks for trimmed level flight of a bird with two wings (the model is one of "
        "them): per wing, the solver adds the equality rows above, with `m`, `g` and "
        "`body_drag_area` of the flight block, `rho` = `aero.air_density` and `V` = "
        "`aero.airspeed`. `rho` and `V` may be decision variables: the rows are built with them, "
        "not with their guesses.",
        "`trim: false` is the same as leaving `trim` out (`Problem.trim` is `False`).",
        "`trim: true` needs a flight block, and excludes a constraint on "
        + " or ".join(map(_code, TRIM_METRICS)) + " (trim sets both).",
        "`--set constraints.trim=true` (or `load_problem(name, {\"constraints.trim\": True})`, "
        "`override_problem`) asks for it, `--set constraints.trim=null` removes it; `--set "
        "flight.mass=0.4` creates the flight block if the file has none, `--set flight=null` "
        "removes it.",
    ]
    return [
        "", "## `flight`", "",
        *_wrap((Flight.__doc__ or "").strip().splitlines()[0] + " Absent (or `null`): "
               "`Problem.flight` is `None`; when given, `mass` is required. `mass`, `gravity` and "
               "`body_drag_area` are plain numbers, never decision variables; every number of the "
               "free-flight keys (" + ", ".join(map(_code, LONGITUDINAL_KEYS)) + ") may be one."),
        "", *_key_table(Flight),
        "", "### Trimmed level flight (`constraints: {trim: true}`)", "",
        "```text", *formula, "```", "",
        *(line for text in rules for line in _wrap(text, bullet=True)),
        "", "```yaml", *FLIGHT_EXAMPLE.rstrip("\n").splitlines(), "```",
        *_longitudinal_lines(),
    ]


def _longitudinal_lines() -> list[str]:
    """Free flight (``flight.model: longitudinal``): its keys, its records and its example."""
    rules = [
        "**What it flies today**: every structure, rigid or flexible, massless (`wing.density: 0`, rigid "
        "only) or of mass (the whole bird's momentum; a flexible wing's elastic accelerations solved "
        "with the body's, docs/theory.md §11.2), with every aero model (`quasi_steady`, and "
        "`theodorsen` and `finite_span`, each strip in its own stream, their added mass solved with "
        "the body's accelerations, docs/theory.md §11.1) and `harmonic` or `free` kinematics. Wings "
        "that would outweigh the bird and `kinematics.type: heave` stop with one line at their key "
        "(exit code 2). A solve bounds `constraints.body_pitch_range` by `{max: x}` only (the range "
        "of theta_b at every grid point at most x, the rows of a band about an unknown mid; "
        "`verification.pitch_excess_between_points` says by how much the finer-sampled range passes "
        "x between the points); `{min}` and `{equal}` on it stop a solve with one line (evaluate "
        "reports them). "
        "`flapocp evaluate` finds the orbit of the whole bird (problems/pigeon_free_flight.yaml).",
        "Free kinematics (tests/ocp/test_free_flight_free_kinematics.py): one Fourier harmonic equal to "
        "a harmonic motion flies its orbit (metrics to 1e-12), a collocated trajectory sampled from it "
        "converges at second order in N. `--set kinematics.type=free` drops `pitch_mean`, so "
        "`pitch.mean` is then a fixed 0: give it the harmonic box (`--set 'kinematics.pitch.mean={min: "
        "-0.2, max: 0.8}'`) for a superset of the harmonic motions. Bound the rates and accelerations "
        "(`kinematics.limits`): `frequency` bounds the first harmonic only, and without limits the "
        "optimum moves the stroke into the higher harmonics, toward motions the grid does not resolve "
        "(pigeon_free_flight_min_cost: 388 iterations and a failed 2N check; with a free pitch mean, or "
        "collocated, max_iter); with `limits: {flap_rate: 12, pitch_rate: 3, flap_acceleration: 1500, "
        "pitch_acceleration: 400}` (above the harmonic optimum's peaks) it solves in 78 iterations with the "
        "pitch-mean box (CoT 0.0667 against the harmonic 0.0757; collocated 0.0658 in 116).",
        "The body flies in the longitudinal plane (docs/theory.md §11.1): states `u, w, q, "
        "theta_b` (CoM velocity in body axes, x forward and z up, nose-up pitch rate and attitude), "
        "every wing strip seeing the body's motion at its own point, a horizontal tail, body drag "
        "and gravity; the periodic orbit is that of the whole bird, so trim is exact and the "
        "Floquet multipliers are those of its flight. `aero.airspeed` is only the guess of `u`.",
        "`pitch_inertia` is required; `wing_root` defaults to the hinge at the CoM; without `tail` "
        "the bird has none. " + ", ".join(map(_code, LONGITUDINAL_KEYS)) + " are for `model: "
        "longitudinal` only (writing one with `model: trim` is an error), and `constraints.trim` "
        "is for `model: trim` only.",
        "Level cruise at a speed: `constraints: {climb_rate: {equal: 0}, flight_speed: {equal: V}}`; "
        + ", ".join(map(_code, LONGITUDINAL_METRICS)) + " need `model: longitudinal` (constraints "
        "only, not objectives).",
        "`--set flight.tail.area=0.02` sets one key of a record (creating it), `--set "
        "flight.tail.area.max=0.03` one bound, `--set flight.tail=null` removes the tail.",
    ]
    return [
        "", "### Free flight (`model: longitudinal`)", "",
        *(line for text in rules for line in _wrap(text, bullet=True)),
        "", "### `wing_root`", "", *_wrap((WingRoot.__doc__ or "").strip().splitlines()[0]), "", *_key_table(WingRoot),
        "", "### `tail`", "", *_wrap((Tail.__doc__ or "").strip().splitlines()[0] + " Lift normal to and drag "
                                     "along its local relative wind, at the dynamic pressure of its local "
                                     "speed; no wing downwash."),
        "", *_key_table(Tail),
        "", "```yaml", *LONGITUDINAL_EXAMPLE.rstrip("\n").splitlines(), "```",
    ]


def _needs(metric: str) -> str:
    """What a metric needs of the problem, for the metric tables."""
    if metric in FLEXIBLE_METRICS:
        return "`structure.model: flexible`, a flapping wing"
    if metric == "peak_root_stress":
        return "a flapping wing (`harmonic` or `free`)"
    if metric in LONGITUDINAL_METRICS:
        return "`flight.model: longitudinal`"
    return "a `flight` block" if metric in FLIGHT_METRICS else "-"


def problem_file_reference() -> str:
    """The Markdown reference of the problem file (``docs/problem-file.md``).

    Returns
    -------
    str
        Every section and key with its type, unit, allowed values, default and meaning, the
        objective and constraint forms, and a short complete example.
    """
    top = [f for f in fields(Problem) if f.name in _TOP_KEYS]
    variable = "{" + ", ".join(VARIABLE_KEYS) + "}"
    bullets = [
        "Every mistake is one line `FILE: key.path: what is wrong (allowed: ...)` "
        "(`flapocp.spec.ProblemError`); the same rules apply to a `Problem` or section built in "
        "Python (file `<python>`). FILE is the path given, or `problems/NAME.yaml` for a named "
        "problem (`Problem.error_file`; `Problem.source` keeps the real path).",
        "`bool` is never a number; integers are accepted for numbers, integral numbers for "
        "integers; NaN and infinities are rejected. A string that reads as a decimal number "
        "(`\"1e8\"`) is accepted where a number is expected (YAML 1.1 reads `1e8` as a string).",
        f"A key of type `number or {variable}` may be a decision variable `{variable}`: both "
        "bounds in the key's range, `min <= max`, `guess` in `[min, max]` (default: the "
        "midpoint). Those keys are " + ", ".join(map(_code, FREE_ALLOWED[:-len(FOURIER_PATHS)]))
        + " and the Fourier coefficients of free kinematics (see "
        "[Free-form kinematics](#free-form-kinematics-type-free)).",
        "A section, `objective` or `constraints` given as `null` means absent (defaults; for the "
        "optional `flight` block: no flight block).",
        "A key repeated within one mapping is an error.",
        "`--set KEY=VALUE` on the command line overrides one key (VALUE read as YAML), e.g. "
        "`--set kinematics.frequency=5` (fixes it), `--set kinematics.frequency.max=8`, "
        "`--set constraints.net_thrust=null` (removes it); `flapocp.spec.override_problem` and "
        "`load_problem(name, {...})` take the same dotted keys with Python values.",
    ]
    lines = [
        "# Problem file reference",
        "",
        "<!-- Generated by `python -m flapocp.spec.reference --write` from the field metadata in",
        "     flapocp/spec/schema.py, free_kinematics.py and problem.py; edit those, not this file. -->",
        "",
        *_wrap("A problem file is a YAML mapping; `flapocp.spec.load_problem` reads it into a "
               "frozen, validated `flapocp.spec.Problem`. Units are SI (`-`: dimensionless)."),
        "",
        *(line for text in bullets for line in _wrap(text, bullet=True)),
        "",
        "## Top-level keys",
        "",
        *_table(["key", "type", "unit", "allowed", "default", "description"],
                [[_code(f.name), _TYPES[f.metadata["kind"]], _unit(f.metadata["unit"]), _allowed(f),
                  _default(f), f.metadata["doc"]] for f in top]),
    ]
    for key, cls in _SECTIONS.items():
        lines += _section_lines(key, cls)
        lines += _free_lines() + _flight_lines() if key == "kinematics" else []
    senses = " or ".join(f"`{{{s}: METRIC}}`" for s in SENSES)
    upper = ", ".join(map(_code, UPPER_BOUND_METRICS[:-1])) + f" and {_code(UPPER_BOUND_METRICS[-1])}"
    lines += [
        "", "## `objective`", "",
        *_wrap(f"Exactly one key, {senses}; absent for evaluate-only problems. METRIC is one of:"),
        "",
        *_table(["metric", "unit", "meaning", "needs"],
                [[_code(m), _unit(METRIC_UNITS[m]), METRIC_DOCS[m], _needs(m)] for m in OBJECTIVE_METRICS]),
        "", "## `constraints`", "",
        *_wrap("A mapping `{METRIC: BOUND}`, kept in file order, and optionally `trim: true` "
               "(trimmed level flight, see [`flight`](#flight)). BOUND has at least one of "
               + ", ".join(map(_code, BOUND_KEYS)) + ": `{min: a}`, `{max: b}`, `{min: a, max: b}` "
               f"(`a <= b`) or `{{equal: v}}` alone, in the metric's unit. {upper} accept only "
               "`{max: r}` with `r > 0` and are not objectives; `peak_root_stress` needs a wing "
               "flapping about its root, `kinematics.type: harmonic` or `free`."),
        "",
        *_table(["metric", "unit", "bounds", "meaning", "needs"],
                [[_code(m), _unit(METRIC_UNITS[m]),
                  "`{max}` only" if m in UPPER_BOUND_METRICS else "`{max}` in a solve" if m in RANGE_METRICS
                  else "`{min, max}` or `{equal}`",
                  METRIC_DOCS[m], _needs(m)] for m in METRICS]),
        "", *_table(["key", "type", "default", "description"],
                    [[_code(TRIM_KEY), "boolean", "`false`", "Trimmed level flight (per wing "
                      "mean_lift = m g / 2, net_thrust = 1/2 rho V^2 body_drag_area / 2); needs "
                      "`flight`, excludes " + " and ".join(map(_code, TRIM_METRICS)) + "."]]),
        "", "## Rules across sections", "",
        "- `wing.thickness <= wing.chord`.",
        *_wrap("`structure.model: flexible` needs `wing.density > 0` and `kinematics.type: "
               "harmonic` or `free` (`heave` is the 2-D rigid validation case).", bullet=True),
        *_wrap(" and ".join(map(_code, FLEXIBLE_METRICS)) + " need `structure.model: flexible` "
               "(and so a flapping wing).", bullet=True),
        *_wrap(" and ".join(map(_code, FLIGHT_METRICS)) + " (as constraints, and "
               "`cost_of_transport` as the objective) and `constraints: {trim: true}` need a "
               "`flight` block.", bullet=True),
        *_wrap(" and ".join(map(_code, LONGITUDINAL_METRICS)) + " need `flight.model: longitudinal`, "
               "which needs `flight.pitch_inertia`; the keys " + ", ".join(map(_code, LONGITUDINAL_KEYS))
               + " need it too.", bullet=True),
        "", "## Example", "", "```yaml", *EXAMPLE.rstrip("\n").splitlines(), "```",
    ]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Print the reference, or write it with ``--write [PATH]`` (default :data:`DOC_PATH`)."""
    parser = argparse.ArgumentParser(prog="python -m flapocp.spec.reference", description=__doc__.splitlines()[0])
    parser.add_argument("--write", nargs="?", const=str(DOC_PATH), metavar="PATH",
                        help=f"write the reference to PATH (default {DOC_PATH})")
    args = parser.parse_args(argv)
    text = problem_file_reference()
    if args.write is None:
        sys.stdout.write(text)
    else:
        atomic_write_text(Path(args.write), text)
        print(f"wrote {args.write}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
