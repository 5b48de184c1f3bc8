"""What every component of the wing model declares: a block of states and its parameters.

A component (structure, kinematics, aerodynamics, body) is built from its own sections of the
problem (``from_spec``) and declares

- a :class:`StateBlock`: the names of its states, their nominal magnitudes (the NLP's scaling),
  their Floquet mode labels, which of them are controls, whether they prescribe the root motion;
- its parameters: dotted names (``"aero.air_density"``) that become entries of the model's
  parameter vector ``p`` (:class:`ParameterRegistry`);
- its equations, as methods building CasADi SX expressions from symbols the assembler hands it
  (:mod:`flapocp.model.components.assembler` stacks the blocks and forms ``ode`` and ``outputs``).

:class:`StripMotion` is what the structure tells the aerodynamics about the strips, and what
the body's inflow is measured against.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import casadi as ca
import numpy as np

from flapocp.spec import Bounded


def section_value(section: Any, name: str) -> float:
    """The number of the leaf ``name`` of a spec section: the value, or a variable's guess."""
    v = section
    for part in name.split("."):
        v = getattr(v, part)
    return v.guess if isinstance(v, Bounded) else float(v)


@dataclass(frozen=True)
class StateBlock:
    """The states one component contributes to ``x``, in order.

    ``modes`` labels every state with the Floquet mode it belongs to (``"bending 2"`` for a
    bending amplitude and its rate, ``"aero lag"`` for every lag state): the stability summary
    groups multipliers by these labels. ``controls`` are positions inside the block of states held
    constant on each collocation interval whose continuity is free; ``prescribed`` states carry
    the root motion (collocated kinematics) and have no Floquet multipliers of the wing.
    """

    owner: str
    names: tuple[str, ...] = ()
    scale: np.ndarray = field(default_factory=lambda: np.zeros(0))
    modes: tuple[str, ...] = ()
    controls: tuple[int, ...] = ()
    prescribed: bool = False
    #: the orbit solve's start value of every state (None: zero, the wing's rest)
    guess: np.ndarray | None = None
    #: trajectories.csv's column of every state (empty: the name with ``_`` for spaces)
    columns: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not (len(self.names) == len(self.modes) == np.size(self.scale)):
            raise ValueError(f"state block {self.owner!r}: names, modes and scales differ in length")
        if (self.guess is not None and np.size(self.guess) != len(self.names)) or (
                self.columns and len(self.columns) != len(self.names)):
            raise ValueError(f"state block {self.owner!r}: guesses or columns differ in length from the names")

    @property
    def start(self) -> np.ndarray:
        """The start value of every state (:attr:`guess`, zero without one)."""
        return np.zeros(self.size) if self.guess is None else np.asarray(self.guess, dtype=float)

    @property
    def column_names(self) -> tuple[str, ...]:
        """trajectories.csv's column of every state (:attr:`columns`, else the names with ``_``)."""
        return self.columns or tuple(n.replace(" mode ", "_").replace(" ", "_") for n in self.names)

    @property
    def size(self) -> int:
        """Number of states in the block."""
        return len(self.names)


def rate_mode_labels(names: tuple[str, ...], label: Callable[[str], str]) -> tuple[str, ...]:
    """Mode labels of ``names`` where a ``"... rate"`` state shares its amplitude's label."""
    return tuple(label(n[: -len(" rate")] if n.endswith(" rate") else n) for n in names)


@dataclass(frozen=True)
class ParameterRegistry:
    """The ordered names of ``p``: every scalar a component reads that may be a decision variable.

    The same Functions serve evaluation, optimisation and sweeps: a variable of the problem is an
    entry of ``p`` that the NLP replaces by a decision.
    """

    names: tuple[str, ...]
    #: which component contributed each name (same length as ``names``)
    owners: tuple[str, ...] = ()

    @classmethod
    def stacked(cls, blocks: list[tuple[str, tuple[str, ...]]]) -> ParameterRegistry:
        """The registry of ``[(owner, names), ...]`` in that order (a name may appear once)."""
        names = tuple(n for _, block in blocks for n in block)
        if len(set(names)) != len(names):
            raise ValueError(f"a parameter is declared twice: {names}")
        return cls(names=names, owners=tuple(owner for owner, block in blocks for _ in block))

    def __len__(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        """Position of the parameter ``name`` in ``p``."""
        return self.names.index(name)

    def of(self, owner: str) -> tuple[str, ...]:
        """The parameters that component ``owner`` contributed."""
        return tuple(n for n, o in zip(self.names, self.owners) if o == owner)

    def symbols(self) -> tuple[ca.SX, dict[str, ca.SX]]:
        """The symbolic parameter vector ``p`` and its entries by name."""
        p = ca.SX.sym("p", len(self.names))
        return p, {name: p[i] for i, name in enumerate(self.names)}

    def entries(self, p: Any) -> dict[str, Any]:
        """The entries of a vector (numeric, SX or MX) ``p`` by name."""
        return {name: p[i] for i, name in enumerate(self.names)}

    def values(self, value: Callable[[str], float]) -> np.ndarray:
        """``p`` with every entry ``value(name)`` (e.g. ``Problem.value``: the guess of a variable)."""
        return np.array([value(name) for name in self.names], dtype=float)


@dataclass(frozen=True)
class StripMotion:
    """The motion of the aerodynamic strips (columns over the strips, root to tip).

    ``plunge_rate`` ``xi_dot`` (m/s, positive down), ``pitch`` ``theta`` and ``pitch_rate``
    (rad, rad/s); ``at`` evaluates the same three at other spanwise points (numpy array ``y``), for
    models whose states sit at their own nodes (``aero.lag_nodes``).
    """

    y: np.ndarray
    weights: np.ndarray
    plunge_rate: ca.SX
    pitch: ca.SX
    #: ``pitch_rate`` is formed on demand: the quasi-steady strips never read it
    pitch_rate_of: Callable[[], ca.SX]
    at: Callable[[np.ndarray], tuple[ca.SX, ca.SX, ca.SX]]
    #: the free stream at other spanwise points (a free body's, :class:`~flapocp.model.components.aero.Inflow`;
    #: ``None``: one speed along the span, ``coeffs.airspeed``)
    speed_at: Callable[[np.ndarray], ca.SX] | None = None

    @property
    def pitch_rate(self) -> ca.SX:
        """``theta_dot`` at the strips (rad/s)."""
        return self.pitch_rate_of()
