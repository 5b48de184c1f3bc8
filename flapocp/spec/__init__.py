"""Problem files: YAML → frozen, fully validated dataclasses.

A problem file (``docs/problem-file.md``) is read with a duplicate-key-rejecting
``yaml.safe_load``, overrides are applied (``--set KEY=VALUE`` strings, :func:`apply_override`,
or dotted keys with Python values, :func:`apply_value`) and the result is validated into a
:class:`Problem` (:func:`parse_problem`). Every mistake (unknown key, wrong type, value outside
its physical range, ``min > max``, inconsistent sections) raises one :class:`ProblemError`
(alias :data:`SpecError`) whose text is a single line ``FILE: key.path: what is wrong
(allowed: ...)``; no other exception escapes. The dataclasses check themselves on construction,
so a problem built in Python (or changed with :func:`dataclasses.replace`) obeys the same rules,
with the file ``<python>``.

Modules, each importing only those before it:

* ``errors``: :class:`ProblemError` (alias :data:`SpecError`);
* ``checks``: value-level validators (numbers, ranges, choices, IPOPT options);
* ``yaml_text``: the YAML loader that rejects duplicate keys;
* ``fields``: how a field is declared (rule, unit, doc) and the records :class:`Bounded`,
  :class:`FrozenMap`;
* ``free_kinematics``: ``kinematics.type: free``: :class:`FourierSeries`, :class:`AngleLimits`,
  :data:`FOURIER_PATHS` and their rules (padding, phase anchor);
* ``schema``: the section dataclasses (the optional :class:`Flight` among them) and the constants;
* ``problem``: :class:`Problem` and the rules across sections (``constraints.trim``, what each
  metric needs);
* ``parse``: loaded mapping → :class:`Problem` (:func:`parse_problem`);
* ``overrides``: ``--set`` strings and dotted keys (:func:`apply_override`, :func:`apply_value`,
  :func:`override_problem`);
* ``catalogue``: named problems and :func:`load_problem` (errors name a named problem
  ``problems/NAME.yaml``, :func:`display_name`);
* ``reference``: the Markdown reference generated from the schema (not imported here, so that
  ``python -m flapocp.spec.reference`` runs cleanly).
"""

from __future__ import annotations

from flapocp.spec.errors import PYTHON_SOURCE, ProblemError, SpecError, check_count
from flapocp.spec.checks import VARIABLE_KEYS
from flapocp.spec.fields import AERO_MODELS, Bounded, FrozenMap, Value
from flapocp.spec.free_kinematics import FOURIER_PATHS, TRAJECTORY_KEYS, AngleLimits, FourierSeries, NodeTrajectory
from flapocp.spec.schema import (
    BOUND_KEYS, FLEXIBLE_METRICS, FLIGHT_METRICS, LONGITUDINAL_METRICS, FREE_ALLOWED, METRIC_DOCS, METRIC_UNITS, METRICS, REPORTED_METRIC_UNITS, efficiency_regime, price_unit,
    OBJECTIVE_METRICS, POWER_MODELS, SENSES, TRIM_METRICS, UPPER_BOUND_METRICS, Aero, Bound,
    Discretization, Flight, Kinematics, Objective, Solver, Structure, Tail, Wing, WingRoot,
)
from flapocp.spec.problem import CONSTRAINT_KEYS, TRIM_KEY, Problem
from flapocp.spec.parse import parse_problem
from flapocp.spec.overrides import apply_override, apply_value, override_problem
from flapocp.spec.catalogue import display_name, load_problem, problem_names, problems_dir, resolve_problem

# The top-level keys, as ``flapocp.spec._TOP_KEYS`` (tests list them in an expected message).
from flapocp.spec.problem import _TOP_KEYS  # noqa: F401

__all__ = [
    "ProblemError", "SpecError", "Bounded", "Value", "Wing", "Structure", "Aero", "Kinematics",
    "Flight", "Objective", "Bound", "Discretization", "Solver", "Problem", "FrozenMap", "METRICS",
    "METRIC_UNITS", "REPORTED_METRIC_UNITS", "price_unit", "efficiency_regime", "METRIC_DOCS", "OBJECTIVE_METRICS", "UPPER_BOUND_METRICS", "FLEXIBLE_METRICS",
    "FLIGHT_METRICS", "LONGITUDINAL_METRICS", "WingRoot", "Tail", "TRIM_METRICS", "TRIM_KEY", "CONSTRAINT_KEYS", "FREE_ALLOWED",
    "FOURIER_PATHS", "FourierSeries", "AngleLimits", "TRAJECTORY_KEYS", "NodeTrajectory",
    "POWER_MODELS", "SENSES", "BOUND_KEYS", "VARIABLE_KEYS", "PYTHON_SOURCE", "problems_dir",
    "problem_names", "resolve_problem", "display_name", "load_problem", "parse_problem",
    "apply_override", "apply_value", "override_problem", "check_count",
]
