"""``aero.model: finite_span`` converges with the strip count (issue #26, deliverable 1).

What ``flapocp evaluate NAME --set aero.model=finite_span --set aero.strips=S`` computes, on the
rigid and the flexible bird-scale wings: every metric within 0.5 % from 20 to 40 strips, and the
orbit found at 40 strips (the discrete-vortex version of the model ended at max_iter from 16
strips on). The whole table, 4 to 40 strips, with times: docs/finite-span.md.
"""

from __future__ import annotations

import pytest

import flapocp

#: The issue's target: relative change of every metric from 20 to 40 strips. Measured (modal
#: lifting line, 4 modes): at most 3.0e-12 on the rigid wing and 7.0e-10 on the flexible one
#: (docs/finite-span.md): the convergence is exponential, the strips' Gauss rule integrating a
#: smooth loading on modes that do not depend on the strips (10 strips: 2e-5 and 2.8e-4).
STRIP_CONVERGENCE_TOLERANCE = 5.0e-3


#: The flexible wing at the flagship optimum's modulus: its tip deflects 13 % of the semi-span,
#: inside the linear beam's range. At the file's own 0.05 GPa guess (tip 104 % of the semi-span)
#: the orbit converges too, but since the energy-consistent strips in 91 and 134 IPOPT iterations
#: at 20 and 40 strips (64 s and 212 s; 10 and 12 iterations here): docs/finite-span.md.
OVERRIDES = {"bird_scale_rigid": {}, "bird_scale_flexible": {"structure.youngs_modulus": 5.0e8}}


def _evaluated(name: str, strips: int) -> flapocp.Solution:
    overrides = {"aero.model": "finite_span", "aero.strips": strips, **OVERRIDES[name]}
    return flapocp.evaluate(flapocp.load(name, overrides))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["bird_scale_rigid", "bird_scale_flexible"])
def test_metrics_converge_from_20_to_40_strips(name: str) -> None:
    coarse, fine = _evaluated(name, 20), _evaluated(name, 40)
    for solution in (coarse, fine):
        assert solution.status == "converged", solution.status  # not max_iter
    assert fine.metrics.keys() == coarse.metrics.keys()
    for metric, value in fine.metrics.items():
        assert value == pytest.approx(coarse.metrics[metric], rel=STRIP_CONVERGENCE_TOLERANCE), metric
