"""The aerodynamics interface: strip loads from the strips' motion and the aero states.

Every aerodynamic model is one class derived from :class:`AeroModel`, built from the ``aero`` and
``wing`` sections only, and registered under its ``aero.model`` name (:func:`register_aero_model`;
the name then is valid in a problem file too). A built-in model is the module
``flapocp.model.components.<name>`` with its name in :data:`flapocp.spec.AERO_MODELS` (so that a
problem file naming it parses before CasADi is loaded, as ``flapocp`` on the command line does);
:func:`aero_model_class` imports the module on first use. The assembler asks it for

- its strips (:meth:`AeroModel.strip_points`) and its block of states (:meth:`AeroModel.states`:
  none for the quasi-steady strips; lag states, induced-angle modes for the unsteady ones);
- the loads per unit span at every strip (:meth:`AeroModel.loads`) from the strips'
  :class:`~flapocp.model.components.base.StripMotion`, its states and the inflow the body gives
  (:class:`Inflow`), with the rates of its states;
- its added mass (:meth:`AeroModel.added_mass`, ``None`` where it has none) and the acceleration
  part of the loads once the assembler knows the accelerations (:meth:`AeroModel.with_acceleration`).

A new aerodynamic model is its own module with one such class and one registration: see
``tests/model/test_components.py``, which flies a flat plate defined in the test.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable, ClassVar

import casadi as ca
import numpy as np

from flapocp.model.aero import AeroCoefficients
from flapocp.model.components.base import StateBlock, StripMotion
from flapocp.model.structure import ShapeFunctions, gauss_points
from flapocp.spec import AERO_MODELS, Aero, Wing

#: The section constants of every strip model (the airspeed is the body's, ``body.FixedBody``).
AERO_PARAMETERS: tuple[str, ...] = (
    "aero.air_density",
    "aero.stall_angle",
    "aero.lift_slope",
    "aero.cd0",
    "aero.cd_max",
    "aero.cm_ac",
)


@dataclass(frozen=True)
class Inflow:
    """What the body tells the strips about the air: the free-stream speed at the strips (m/s),
    in the wing plane along the flight direction (a scalar for the fixed body; a column over the
    strips for a body whose pitch rate makes it vary along the span), and the body's own velocity
    along the wing normal (m/s, positive down as the strips' plunge rate, alike at every strip;
    ``None``: the body adds none), which the assembler adds to every strip's plunge rate."""

    speed: ca.SX
    plunge_rate: ca.SX | None = None
    #: the free stream at other spanwise stations (numpy ``y`` -> column; a free body, whose stream
    #: varies along the span; ``None``: ``speed`` everywhere), for models with their own nodes
    speed_at: Callable[[np.ndarray], ca.SX] | None = None
    #: the body's rotation about the wing's span axis, nose up (rad/s, ``q cos(phi)``, alike along
    #: the span; ``None``: none), which the assembler adds to every strip's pitch rate
    pitch_rate: ca.SX | None = None


@dataclass(frozen=True)
class AeroLoads:
    """Loads per unit span at every strip (N/m, N m/m) and the rates of the model's states."""

    #: force normal to the wing plane, positive up
    normal: ca.SX
    #: forward force
    thrust: ca.SX
    #: backward component of the profile drag
    drag_backward: ca.SX
    #: pitching moment about the pitch axis, positive nose up
    moment: ca.SX
    #: the angle of attack the stall law sees (rad), an output of the model
    alpha: ca.SX
    #: d/dt of the model's block of states, in the block's order
    state_rates: ca.SX
    #: the model's own record of the loads (what :meth:`AeroModel.with_acceleration` adds to)
    detail: object = None


class AeroModel:
    """One aerodynamic model (derive, set ``name``, implement :meth:`loads`, register)."""

    #: the ``aero.model`` value that selects this model
    name: ClassVar[str] = ""
    #: how a fallback's label names it ("continuation from <label>")
    label: ClassVar[str] = ""
    #: simpler models whose optimum may start a failed solve of this one, in the order tried
    continuation_from: ClassVar[tuple[str, ...]] = ()
    #: a simpler model whose optimum starts every single solve of this one (None: from the guess)
    started_from: ClassVar[str | None] = None
    parameters: ClassVar[tuple[str, ...]] = AERO_PARAMETERS
    #: zero the other power models' integrands in ``ode`` (models with states: the smoothed
    #: max(P, 0) and |P| would couple every state in the Lagrangian Hessian, dense MUMPS fronts)
    own_power_only: ClassVar[bool] = False
    #: whether :meth:`loads` takes a free stream that differs strip by strip and a body plunge
    #: added to the strips' (a free-flying body, ``flight.model: longitudinal``: ``coeffs.airspeed``
    #: is then a column over the strips and ``motion.speed_at`` the stream at other stations); a
    #: model whose formulation assumes one airspeed along the span says no and is refused there
    strip_inflow: ClassVar[bool] = False

    def __init__(self, aero: Aero, wing: Wing) -> None:
        self.spec, self.wing = aero, wing

    @classmethod
    def from_spec(cls, aero: Aero, wing: Wing) -> AeroModel:
        """The model of the ``aero`` section on ``wing``."""
        return cls(aero, wing)

    def strip_points(self) -> tuple[np.ndarray, np.ndarray]:
        """Spanwise Gauss points and weights of ``aero.strips`` strips, root to tip."""
        return gauss_points(self.spec.strips, self.wing.semi_span)

    def coefficients(self, par: dict, inflow: Inflow) -> AeroCoefficients:
        """The section constants in the parameter symbols ``par``, at the body's inflow."""
        wing = self.wing
        return AeroCoefficients(
            air_density=par["aero.air_density"],
            airspeed=inflow.speed,
            stall_angle=par["aero.stall_angle"],
            lift_slope=par["aero.lift_slope"],
            cd0=par["aero.cd0"],
            cd_max=par["aero.cd_max"],
            cm_ac=par["aero.cm_ac"],
            quarter_chord_offset=(wing.pitch_axis - 0.25) * wing.chord,
            chord=wing.chord,
        )

    def states(self, y: np.ndarray, nominal_angle: Callable[[np.ndarray], np.ndarray]) -> StateBlock:
        """The model's states at strips ``y`` (``nominal_angle(y)``: each station's largest angle of
        attack at the guess, rad, for the scales). Default: none."""
        return StateBlock(owner="aero")

    def loads(self, motion: StripMotion, states: ca.SX, coeffs: AeroCoefficients) -> AeroLoads:
        """Loads without their acceleration part, and the state rates."""
        raise NotImplementedError

    def added_mass(self, shapes: ShapeFunctions, weights: np.ndarray) -> np.ndarray | None:
        """Apparent mass over the generalised coordinates per unit air density, or ``None``."""
        return None

    def with_acceleration(self, loads: AeroLoads, plunge_accel: ca.SX, pitch_accel: ca.SX, pitch: ca.SX,
                          coeffs: AeroCoefficients) -> AeroLoads:
        """``loads`` plus the part proportional to the strips' accelerations (none by default)."""
        return loads


#: ``aero.model`` name -> its class (filled by :func:`register_aero_model`).
AERO_REGISTRY: dict[str, type[AeroModel]] = {}


def register_aero_model(cls: type[AeroModel]) -> type[AeroModel]:
    """Register ``cls`` under ``cls.name`` (a class decorator); the name becomes a valid ``aero.model``."""
    AERO_REGISTRY[cls.name] = cls
    AERO_MODELS.add(cls.name)
    return cls


def unregister_aero_model(name: str) -> None:
    """Forget the model ``name`` (a test's temporary model)."""
    AERO_REGISTRY.pop(name, None)
    AERO_MODELS.discard(name)


def aero_model_class(name: str) -> type[AeroModel]:
    """The class registered as ``name``; a built-in one not imported yet is the module
    ``flapocp.model.components.<name>``, imported here (its import registers it)."""
    if name not in AERO_REGISTRY:
        try:
            importlib.import_module(f"{__package__}.{name}")
        except ModuleNotFoundError:
            pass
    try:
        return AERO_REGISTRY[name]
    except KeyError:
        raise ValueError(f"no aerodynamic model registered as {name!r}: {sorted(AERO_REGISTRY)}") from None


def aero_component(aero: Aero, wing: Wing) -> AeroModel:
    """The registered model of the ``aero`` section."""
    return aero_model_class(aero.model).from_spec(aero, wing)
