"""The component-assembled model (issue #25): same Functions as before, and a new aero model in a test.

``tests/model/data/components_reference.npz`` holds ``ode`` and ``outputs`` of the pre-refactor
``build_model`` (main at f888918, recorded by ``record_components_reference.py``) at random
``(x, p, tau)`` for eleven configurations; the assembled model must reproduce them. Its ``p``
is recorded in the old ``PARAMETER_NAMES`` order, mapped here by name.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapocp
from flapocp.model.dynamics import build_model
from tests.model.record_components_reference import CASES, PATH, POINTS

#: relative tolerance of the reassembled Functions against the recorded values (the same SX
#: operations in the same order: equal to round-off)
REASSEMBLY_RTOL = 1e-12
#: absolute floor of that comparison, for entries that are zero up to round-off
REASSEMBLY_ATOL = 1e-12

#: ``PARAMETER_NAMES`` before the refactor, the order of the recorded ``p``
_OLD_ORDER = (
    "kinematics.frequency", "kinematics.flap_amplitude", "kinematics.heave_amplitude", "kinematics.pitch_mean",
    "kinematics.pitch_amplitude", "kinematics.phase", "structure.youngs_modulus", "aero.airspeed", "aero.air_density",
    "aero.stall_angle", "aero.lift_slope", "aero.cd0", "aero.cd_max", "aero.cm_ac", "wing.thickness",
)


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    """The recorded values."""
    with np.load(PATH) as data:
        return dict(data)


def _old_names() -> tuple[str, ...]:
    from flapocp.spec import FOURIER_PATHS

    return _OLD_ORDER + tuple(FOURIER_PATHS)


@pytest.mark.parametrize("case, name, overrides", CASES, ids=[c[0] for c in CASES])
def test_assembled_model_reproduces_build_model(reference, case, name, overrides):
    """Every output of ``ode`` and ``outputs`` at every recorded point, and the state layout."""
    model = build_model(flapocp.load(name, overrides))
    assert model.state_names == tuple(reference[f"{case}/state_names"])
    np.testing.assert_array_equal(model.state_scale, reference[f"{case}/state_scale"])
    assert model.prescribed_states == int(reference[f"{case}/prescribed_states"])
    assert model.control_states == tuple(reference[f"{case}/control_states"])
    old = _old_names()
    assert sorted(model.parameters.names) == sorted(old)
    order = [old.index(n) for n in model.parameters.names]
    for k in range(POINTS):
        key = f"{case}/{k}"
        x, p, tau = reference[f"{key}/x"], reference[f"{key}/p"][order], float(reference[f"{key}/tau"])
        for fn in (model.ode, model.outputs):
            values = fn(x=x, p=p, tau=tau)
            assert set(values) == {k.split("/")[-1] for k in reference if k.startswith(f"{key}/{fn.name()}/")}
            for out, value in values.items():
                np.testing.assert_allclose(np.asarray(value, float).ravel(), reference[f"{key}/{fn.name()}/{out}"],
                                           rtol=REASSEMBLY_RTOL, atol=REASSEMBLY_ATOL, err_msg=f"{case} {out}")


@pytest.mark.parametrize("case, name, overrides", CASES, ids=[c[0] for c in CASES])
def test_layout_answers_by_name(case, name, overrides):
    """The layout's mode labels are those parsed from the names before; the prescribed states are
    the kinematics' block, last; every component's span holds its own states."""
    from flapocp.ocp.floquet import mode_label

    model = build_model(flapocp.load(name, overrides))
    layout = model.layout
    wing = layout.wing_count
    assert layout.mode_labels == tuple(mode_label(n) for n in model.state_names[:wing])
    assert layout.prescribed == tuple(range(wing, layout.size))
    assert layout.prescribed == tuple(range(layout.size)[layout.span("kinematics")]) or not layout.prescribed
    for block in layout.blocks:
        assert model.state_names[layout.span(block.owner)] == block.names
    for i in layout.controls:
        assert "(control)" in model.state_names[i]
