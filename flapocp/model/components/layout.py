"""``StateLayout``: where each component's states sit in ``x``, answered by name.

The assembler stacks the blocks structure, aerodynamics, body, kinematics in that order, so the
prescribed root-motion states (collocated kinematics) come last and the wing's own states (those
with Floquet multipliers) are a leading range; this class is the one place that knows it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapocp.model.components.base import StateBlock


@dataclass(frozen=True)
class StateLayout:
    """The stacked state blocks of one model."""

    blocks: tuple[StateBlock, ...]

    def __post_init__(self) -> None:
        prescribed = [b.prescribed for b in self.blocks if b.names]
        if prescribed != sorted(prescribed):
            raise ValueError("prescribed state blocks must come after the wing's own")
        # offsets once: every answer below is a lookup (the layout is asked per NLP row family)
        starts = np.cumsum([0] + [len(b.names) for b in self.blocks])
        object.__setattr__(self, "_starts", tuple(int(s) for s in starts))

    @property
    def names(self) -> tuple[str, ...]:
        """Every state's name, in the order of ``x``."""
        return tuple(n for b in self.blocks for n in b.names)

    @property
    def size(self) -> int:
        """Number of states."""
        return self._starts[-1]

    @property
    def scale(self) -> np.ndarray:
        """Nominal magnitude of every state (the NLP's scaling)."""
        return np.concatenate([np.asarray(b.scale, dtype=float) for b in self.blocks] or [np.zeros(0)])

    @property
    def guess(self) -> np.ndarray:
        """The orbit solve's start value of every state (zero unless a block gives one)."""
        return np.concatenate([b.start for b in self.blocks] or [np.zeros(0)])

    @property
    def column_names(self) -> tuple[str, ...]:
        """trajectories.csv's column of every state, in the order of ``x``."""
        return tuple(c for b in self.blocks for c in b.column_names)

    def span(self, owner: str) -> slice:
        """The range of ``x`` that component ``owner`` contributed (empty if it has no states)."""
        for b, start, end in zip(self.blocks, self._starts, self._starts[1:]):
            if b.owner == owner:
                return slice(start, end)
        return slice(self.size, self.size)

    def index(self, name: str) -> int:
        """Position in ``x`` of the state ``name``."""
        return self.names.index(name)

    @property
    def prescribed(self) -> tuple[int, ...]:
        """Indices of the states that prescribe the root motion (collocated kinematics)."""
        return tuple(i for b, start, end in zip(self.blocks, self._starts, self._starts[1:]) if b.prescribed
                     for i in range(start, end))

    @property
    def wing_count(self) -> int:
        """States of the wing itself (elastic, aerodynamic, body): a leading range of ``x``."""
        return self.size - len(self.prescribed)

    @property
    def controls(self) -> tuple[int, ...]:
        """Indices of the states held on each interval whose continuity is free (controls)."""
        return tuple(start + i for b, start in zip(self.blocks, self._starts) for i in b.controls)

    @property
    def mode_labels(self) -> tuple[str, ...]:
        """The Floquet mode label of every wing state (``"bending 2"``, ``"aero lag"``, ...)."""
        return tuple(m for b in self.blocks if not b.prescribed for m in b.modes)
