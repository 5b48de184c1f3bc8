"""What the command line writes and prints: ``--out`` folders (refused when they hold a result,
unless ``--force``; files staged and moved in whole), units in CSV headers and tables, the
solution table.
"""

from __future__ import annotations

import contextlib
import math
from pathlib import Path
from typing import Any, Iterator, Sequence

from flapocp.cli.interrupt import _CtrlC
from flapocp.results import with_unit
from flapocp.files import staged_folder
from flapocp.spec import METRIC_UNITS, REPORTED_METRIC_UNITS, ProblemError, efficiency_regime
from flapocp.spec.schema import _field
from flapocp.studies import unwritable_out


def _check_out(out: Path, files: Sequence[str], force: bool) -> None:
    """Refuse (exit 2, before any work) an ``--out`` folder that cannot be written
    (``flapocp.studies.unwritable_out``) or already holds a result."""
    if (error := unwritable_out(out, instead_of_a_file="a new folder")) is not None:
        raise error
    if force:
        return
    for name in files:
        if (out / name).exists():
            raise ProblemError(str(out), "--out", f"already holds {name}", "a new folder, or --force")


@contextlib.contextmanager
def _staged(out: Path, files: Sequence[str], ctrl_c: "_CtrlC") -> Iterator[Path]:
    """``flapocp.files.staged_folder`` for ``files`` in ``out``, the moves and the clean-up shielded
    from Ctrl-C: interrupted at any time during the command, nothing reaches ``out``."""
    from flapocp.executors import shielded

    ctrl_c.check()
    with staged_folder(out, files, guard=shielded, before_moving=ctrl_c.check) as stage:
        yield stage


def _study_document(problem: Any, columns: dict[str, list], out: Path, files: Sequence[str], **head: Any) -> dict[str, Any]:
    """``--json`` of sweep and pareto: the rows as objects (the CSV's columns, plain names, NaN
    and empty cells as null) and the written paths."""
    names = list(columns)
    count = len(columns[names[0]]) if names else 0
    rows = [{name: _json_value(columns[name][i]) for name in names} for i in range(count)]
    return {"problem": problem.name, **head, "rows": rows, "written": [str(out / name) for name in files]}


def _json_value(value: Any) -> Any:
    """A CSV cell as JSON: empty and NaN/inf are None, NumPy scalars plain Python numbers."""
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if value is None or (isinstance(value, str) and value == ""):
        return None
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _key_unit(path: str) -> str | None:
    """The SI unit of a problem-file key path ("" dimensionless, None unknown):
    ``kinematics.frequency`` Hz, ``kinematics.flap.sin.1`` rad, ``constraints.mean_lift.min`` N,
    ``flight.mass`` kg, ``flight.tail.area`` m^2; the spec's own field table (``spec.schema._field``)
    says, one level into a nested record (``flight.tail``, ``flight.wing_root``)."""
    parts = path.split(".")
    if len(parts) >= 2 and parts[0] == "constraints":
        return METRIC_UNITS.get(parts[1])
    if len(parts) < 2:
        return None
    try:
        field = _field(parts[0], parts[1])
        if field.metadata.get("kind") == "record":  # its own unit is no number's: its field's is
            field = _field(parts[0], ".".join(parts[1:3])) if len(parts) == 3 else None
    except KeyError:
        return None
    unit = None if field is None else field.metadata.get("unit")
    return unit if isinstance(unit, str) else None


def _column_unit(name: str) -> str | None:
    """The unit of a sweep/front column: metrics (METRIC_UNITS), the spectral radius check and
    the decision variables; None for columns without one (status, counts, prices, ...)."""
    if name in REPORTED_METRIC_UNITS:
        return REPORTED_METRIC_UNITS[name]
    if name == "spectral_radius_check":
        return METRIC_UNITS["spectral_radius"]
    if name in _VERIFICATION_KEYS:
        return _VERIFICATION_UNITS.get(name, "")
    if name.startswith("variables."):
        return _key_unit(name[len("variables."):])
    if name.startswith("constraints."):
        return _key_unit(name)
    return None


def unit_headers(columns: dict[str, list], extra: dict[str, str | None] | None = None) -> dict[str, list]:
    """``columns`` with a unit appended to every metric and variable header, ``[-]`` when
    dimensionless: ``mean_lift [N]``, ``efficiency [-]``; ``extra`` gives other columns' units."""
    extra = extra or {}
    return {with_unit(name, extra[name] if name in extra else _column_unit(name)): values
            for name, values in columns.items()}


#: The verification entries (docs/metrics.md §4): relative figures, dimensionless ...
_VERIFICATION_KEYS = ("periodicity_defect", "quadrature_defect", "evaluate_mismatch", "spectral_radius_check_margin",
                      "spectral_radius_bound", "refinement_change", "refinement_objective_change",
                      "refinement_variable_change", "refinement_tolerance")
#: ... except in these units (the refinement's interval count has none; "-" is dimensionless).
_VERIFICATION_UNITS = {"spectral_radius_check_margin": METRIC_UNITS["spectral_radius"],
                       "spectral_radius_bound": METRIC_UNITS["spectral_radius"], "refinement_intervals": None,
                       # a body_pitch_range bound's band (ocp.pitch_band)
                       "pitch_range_at_points": "rad", "pitch_excess_between_points": "rad"}


def _number(value: Any, spec: str) -> str:
    """A table cell: ``nan`` for a failed check (None in JSON), a word as it is (right-aligned
    to the number's width), else ``value`` formatted."""
    width = spec.split(".")[0]
    if value is None:
        return f"{'nan':>{width}}"
    if isinstance(value, str):
        return f" {value}" if not width else f"{value:>{width}}"
    return format(value, spec)


def grid_note(verification: dict[str, Any]) -> str | None:
    """A line when the 2N check moved the answer by more than ``refinement_tolerance``: a
    warning when the objective moved, a note when only variables did (a flat optimum: the
    objective is grid-converged, some variables are not); None otherwise."""
    tolerance = verification.get("refinement_tolerance")
    objective, variables = verification.get("refinement_objective_change"), verification.get("refinement_variable_change")
    numbers = (tolerance, objective, variables)
    if any(x is None or not math.isfinite(x) for x in numbers) or max(objective, variables) <= tolerance:
        return None  # no check, or a failed 2N solve (NaN: refinement_status says why)
    moved = (f"the 2N check ({verification.get('refinement_intervals')} intervals) moved the objective by {objective:.3g} "
             f"of its value and the variables by {variables:.3g} of their scales max(|min|, |max|) "
             f"(refinement_tolerance {tolerance:g})")
    capped = str(verification.get("refinement_status", ""))
    fix = capped if capped.startswith("auto_refine") else "discretization.auto_refine: true doubles N until both are within it"
    if objective > tolerance:
        return f"warning: not grid-converged: {moved}; {fix}"
    return f"note: {moved}: the objective is grid-converged, the variables of this flat optimum are not; {fix}"


#: Decision variables that are angles modulo 2 pi: a bound of theirs is where the box wraps.
PERIODIC_VARIABLES = frozenset({"kinematics.phase"})

#: A bound "sets the optimum" when the objective's elasticity to it, |price * bound| / |objective|,
#: exceeds this (a 1 % move of the bound then moves the objective by more than 1e-6 relative).
BOUND_ELASTICITY = 1e-4


def _print_bounds(doc: dict[str, Any]) -> None:
    """Variables on a bound, with the bound's price, and a warning when one sets the optimum."""
    at_bound = doc.get("at_bound", {})
    for key, entry in at_bound.items():
        unit = _key_unit(key) or ""
        print(f"  at bound: {key} = {_number(entry['bound_value'], '.6g')} {unit} ({entry['bound']}); "
              f"d objective / d bound = {_number(entry['price'], '.3g')}".replace("  (", " ("))
    if not doc.get("success", True):
        return
    objective = abs((doc.get("objective") or {}).get("value") or 0.0) or 1.0
    setting = [key for key, entry in at_bound.items() if _sets_the_optimum(key, entry, objective)]
    for key in [key for key in setting if _wraps(key, at_bound[key])]:
        setting.remove(key)
        bound = at_bound[key]["bound_value"]
        shifted = "{min: 0, max: 6.28318}" if abs(abs(bound) - math.pi) < 0.01 else "{min: -3.14159, max: 3.14159}"
        print(f"warning: {key} stops on its bound {_number(bound, '.6g')} rad, but it is periodic: the box's end, not "
              f"the physics, sets the optimum; shift its box so that the wrap-around lies elsewhere (e.g. {shifted})")
    if setting:
        print(f"warning: the optimum is set by the bound of {', '.join(setting)}, not by the physics alone: "
              "moving it moves the answer")


def _span(entry: dict[str, Any]) -> float | None:
    """The width of a variable's box (``at_bound``'s ``range``; None in an older solution.json)."""
    box = entry.get("range")
    return float(box[1] - box[0]) if box else None


def _sets_the_optimum(key: str, entry: dict[str, Any], objective: float) -> bool:
    """The objective's elasticity to the bound, |price * scale| / |objective| > BOUND_ELASTICITY,
    the scale being the bound's value, or the box's width for a bound at 0 and for an angle
    modulo 2 pi (whose value says nothing of how far it may move)."""
    price, scale = entry.get("price"), abs(entry["bound_value"])
    if price is None:
        return False
    if (key in PERIODIC_VARIABLES or scale == 0.0) and _span(entry):
        scale = _span(entry)
    return abs(price * scale) > BOUND_ELASTICITY * objective


def _wraps(key: str, entry: dict[str, Any]) -> bool:
    """A periodic variable whose box spans a whole turn: its bound is where the box wraps (a
    narrower box, such as a phase held in [0, pi] on purpose, is a real limit)."""
    span = _span(entry)
    return key in PERIODIC_VARIABLES and span is not None and span >= 2 * math.pi * (1 - 1e-4)


#: how a constraint's side reads in the table
_SIDE_SIGNS = {"min": ">=", "max": "<=", "equal": "="}


def _print_active_constraints(doc: dict[str, Any]) -> None:
    """The metric constraints on their bound, each with its price d objective / d bound and unit."""
    metric = (doc.get("objective") or {}).get("metric", "objective")
    for key, entry in doc.get("constraint_prices", {}).items():
        if not entry.get("active"):
            continue
        unit = METRIC_UNITS.get(entry["metric"]) or ""
        if entry.get("bound") is None:
            what = f"{key} (trim target)"
        else:
            what = f"{entry['metric']} {_SIDE_SIGNS[entry['side']]} {_number(entry['bound'], '.6g')} {unit}".rstrip()
        print(f"  active: {what}; d {metric} / d {key} = {_number(entry['price'], '.4g')} {entry.get('unit') or '-'}")


def _print_solution(doc: dict[str, Any]) -> None:
    """The table of ``evaluate`` and ``solve``: every number with its unit ("-" dimensionless)."""
    solver = doc["solver"]
    print(f"problem   {doc['problem']}")
    print(f"status    {doc['status']}  ({solver['return_status']}, {solver['iterations']} iterations, {solver['wall_time_s']:.2f} s)")
    if "objective" in doc:
        objective = doc["objective"]
        unit = METRIC_UNITS.get(objective["metric"])
        print(f"objective {objective['sense']} {objective['metric']} = {_number(objective['value'], '.6g')}"
              + (f" {unit}" if unit else ""))
        if "harmonic_reference" in doc and doc["harmonic_reference"]["objective"]:
            reference = doc["harmonic_reference"]
            print(f"          (best one-harmonic kinematics: {_number(reference['objective']['value'], '.6g')}, {reference['status']})")
        print("variables")
        for key, value in doc["variables"].items():
            unit = _key_unit(key)  # None: not a problem-file key with a known unit
            print(f"  {key:<28}{_number(value, '14.6g')} {'-' if unit == '' else unit or ''}".rstrip())
        _print_active_constraints(doc)
        _print_bounds(doc)
    print("metrics" if doc.get("metrics_verified", True) else
          "metrics   UNVERIFIED: the NLP's last iterate (the periodic orbit there did not converge)")
    regime = efficiency_regime(doc["metrics"])
    for key, value in doc["metrics"].items():
        note = f"  (not a propulsive efficiency: {regime})" if key == "efficiency" and regime else ""
        print(f"  {key:<28}{_number(value, '14.6g')} {REPORTED_METRIC_UNITS.get(key) or '-'}{note}")
    if doc["stability"]:
        stability = doc["stability"]
        radius, check = stability.get("spectral_radius"), stability.get("spectral_radius_check")
        print(f"stability spectral radius {_number(radius, '.6g')} (check {_number(check, '.6g')})")
    print("verification")
    for key, value in doc["verification"].items():  # a failed check is NaN, None in JSON
        if isinstance(value, str):  # a note such as metrics_source: words, not a number
            print(f"  {key:<28}{value}")
            continue
        unit = _VERIFICATION_UNITS.get(key, "")
        print(f"  {key:<28}{_number(value, '14.3g')} {'' if unit is None else unit or '-'}".rstrip())
    if (note := grid_note(doc["verification"])) is not None:
        print(note)
    if "starts" in doc:
        starts = doc["starts"]
        print(f"starts    {starts['converged']}/{starts['count']} converged, {len(starts['distinct_optima'])} distinct optima, spread {_number(starts['spread'], '.4g')}")
        for optimum in starts["distinct_optima"]:
            print(f"  objective {optimum['objective']:.8g} reached by {optimum['starts']} start(s)")
    for line in doc.get("violations", []):
        print(f"  violated: {line}")
    for line in doc.get("warnings", []):
        print(f"warning: {line}")
    if "uvlm" in doc:
        _print_uvlm(doc["uvlm"])


def _print_uvlm(doc: dict[str, Any]) -> None:
    """The UVLM re-evaluation (docs/uvlm.md): UVLM, inviscid strips and their gap per metric."""
    settings = doc["settings"]
    print(f"uvlm      PteraSoftware {settings.get('pterasoftware_version', '')}: {settings['spanwise_panels']}x"
          f"{settings['chordwise_panels']} panels per half-wing, {settings['steps_per_cycle']} steps per cycle, "
          f"{settings['cycles']} cycles, {doc['wall_time_s']:.1f} s")
    replay = doc.get("uvlm_replay")
    mass = "the wing keeps its mass" if replay is not None else "massless"  # a flexible wing bends with its mass
    print(f"  replay: {doc['replay']}; strips: {doc['strip_model']}, inviscid (cd0 = cd_max = 0, no stall, {mass})")
    if replay is not None:
        print(f"  chain: {replay['cross_sections']} cross sections; tip {_number(replay['tip_error'], '.2e')}, "
              f"straight panels {_number(replay['span_plunge_error'], '.2%')} (w), {_number(replay['span_pitch_error'], '.2%')} "
              "(theta) of the tip's ranges")
    print(f"  {'metric':<16}{'UVLM':>14}{'strips':>14}{'gap':>10}{'last-cycle change':>20}")
    for key, value in doc["uvlm"].items():
        unit = METRIC_UNITS.get(key) or "-"
        change = doc["last_cycle_change"].get(key)
        print(f"  {key:<16}{_number(value, '14.6g')}{_number(doc['strip_inviscid'].get(key), '14.6g')}"
              f"{_number(doc['uvlm_gap'].get(key), '10.3f')}{_number(change, '20.2e')} {unit}")
