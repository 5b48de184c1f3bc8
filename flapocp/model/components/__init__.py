"""The wing model as components: structure, kinematics, aerodynamics and body, and their assembler.

::

    problem.structure, .wing ──> WingStructure ───── elastic states q, q_dot; mass, C q_dot + K q
    problem.kinematics ────────> *Kinematics ─────── root motion r_R(tau) (collocated: 6 states)
    problem.aero, .wing ───────> AeroModel (registry) strip loads; lag / induced-angle states
    problem.aero, .flight ─────> FixedBody ───────── inflow at the strips; receives the root loads
                                 or LongitudinalBody (flight.model: longitudinal): u, w, q, theta_b
                                     │
                      assemble(): ParameterRegistry (p), StateLayout (x), ode, outputs

Each component is built from its own sections (``from_spec``), declares its parameters and its
:class:`~flapocp.model.components.base.StateBlock` and its equations; :func:`assemble` stacks them
(docs/architecture.md, "The model's components"). Importing this package registers the built-in
aerodynamic models (one line each below, so that the import-linter sees them); a new built-in
model is its module ``<name>.py`` here and its name in :data:`flapocp.spec.AERO_MODELS`
(``aero.aero_model_class`` imports it on first use).
"""

from flapocp.model.components import finite_span, quasi_steady, theodorsen  # noqa: F401  (registration)
from flapocp.model.components.aero import (
    AERO_REGISTRY,
    AeroLoads,
    AeroModel,
    Inflow,
    aero_component,
    aero_model_class,
    register_aero_model,
    unregister_aero_model,
)
from flapocp.model.components.assembler import QUADRATURE_NAMES, Components, WingModel, assemble
from flapocp.model.components.base import ParameterRegistry, StateBlock, StripMotion
from flapocp.model.components.body import FixedBody
from flapocp.model.components.kinematics import kinematics_component
from flapocp.model.components.layout import StateLayout
from flapocp.model.components.longitudinal import LongitudinalBody
from flapocp.model.components.structure import WingStructure

__all__ = [
    "AERO_REGISTRY", "AeroLoads", "AeroModel", "Components", "FixedBody", "Inflow", "LongitudinalBody", "ParameterRegistry",
    "QUADRATURE_NAMES", "StateBlock", "StateLayout", "StripMotion", "WingModel", "WingStructure", "aero_component",
    "aero_model_class",
    "assemble", "kinematics_component", "register_aero_model", "unregister_aero_model",
]
