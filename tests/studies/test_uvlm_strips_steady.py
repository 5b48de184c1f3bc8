"""The steady references of ``uvlm_strips --steady`` (docs/uvlm.md §7.4).

Prandtl's lifting line (Glauert's series) against textbook values; Weissinger's 3/4-chord line
against its limits and against PteraSoftware's steady ring lattice (no vortex cores) on a fine
spanwise mesh, an independent lifting-surface solution.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flapocp.studies.uvlm_strips as study
from flapocp.studies.uvlm_strips import glauert_lifting_line, steady_lattice

#: Weissinger's lift and drag against the steady lattice at 96 x 6 panels per half-wing, pitch
#: 0.1 rad. Measured: lift -0.9 / -0.7 / -0.5 %, drag -2.1 / -1.8 / -1.5 % at AR 6 / 8.33 / 12
#: (the lattice's lift still falls with spanwise panels: -0.5 to -0.7 % from 48 to 96).
LATTICE_LIFT_TOLERANCE, LATTICE_DRAG_TOLERANCE = 0.015, 0.03
#: Glauert's textbook numbers for a rectangle at AR 6, a0 = 2 pi: lift slope 4.53 (to 1 %) and
#: delta 0.048 (to 0.003).
TEXTBOOK_SLOPE_RTOL, TEXTBOOK_DELTA_ATOL = 0.01, 0.003
#: Series converged: 16 against 80 terms (Prandtl), 32 (Weissinger).
SERIES_RTOL, WEISSINGER_SERIES_RTOL = 1e-5, 1e-8
#: Large AR: the rectangle's tip loss falls as ln(AR) / AR (measured -2.4e-3 at AR 2000, 80 terms);
#: Weissinger's line is Prandtl's there (measured -2.6e-4).
LARGE_AR_RTOL, LARGE_AR_WEISSINGER_RTOL = 3e-3, 1e-3


def test_prandtl_reference() -> None:
    """Rectangular AR 6, a0 = 2 pi: slope 4.53 (Glauert's tau ~ 0.17) and delta 0.048; AR -> inf: 2 pi."""
    lift, drag = glauert_lifting_line(6.0, 0.1)
    assert lift / 0.1 == pytest.approx(4.53, rel=TEXTBOOK_SLOPE_RTOL)
    assert drag * math.pi * 6.0 / lift**2 - 1 == pytest.approx(0.048, abs=TEXTBOOK_DELTA_ATOL)
    assert glauert_lifting_line(6.0, 0.1, terms=80) == pytest.approx((lift, drag), rel=SERIES_RTOL)
    assert glauert_lifting_line(2000.0, 0.1, terms=80)[0] == pytest.approx(2 * math.pi * 0.1, rel=LARGE_AR_RTOL)


def test_weissinger_limits() -> None:
    """Below Prandtl at finite AR (the lifting surface's lower slope), Prandtl's at large AR (the
    half-chord offset is then nothing against the span: measured -2.6e-4 at AR 2000), converged in
    its terms."""
    for aspect_ratio in (6.0, 12.0):
        prandtl, weissinger = glauert_lifting_line(aspect_ratio, 0.1), glauert_lifting_line(aspect_ratio, 0.1, True)
        assert weissinger[0] < prandtl[0] and weissinger[1] < prandtl[1]
    assert glauert_lifting_line(2000.0, 0.1, True)[0] == pytest.approx(glauert_lifting_line(2000.0, 0.1)[0],
                                                                        rel=LARGE_AR_WEISSINGER_RTOL)
    assert glauert_lifting_line(6.0, 0.1, True, terms=32) == pytest.approx(glauert_lifting_line(6.0, 0.1, True),
                                                                           rel=WEISSINGER_SERIES_RTOL)


@pytest.mark.parametrize("aspect_ratio", study.STEADY_ASPECT_RATIOS)
def test_weissinger_against_the_steady_lattice(aspect_ratio: float) -> None:
    pytest.importorskip("pterasoftware")
    lift, drag = steady_lattice(aspect_ratio, 96, 6)
    problem = study.case_problem(study.steady_case(aspect_ratio))
    force = 0.5 * problem.value("aero.air_density") * problem.value("aero.airspeed") ** 2 * \
        problem.wing.semi_span * problem.wing.chord
    lift_w, drag_w = (force * v for v in glauert_lifting_line(aspect_ratio, math.sin(study.STEADY_PITCH), True))
    assert lift_w == pytest.approx(lift, rel=LATTICE_LIFT_TOLERANCE)
    assert drag_w == pytest.approx(drag, rel=LATTICE_DRAG_TOLERANCE)
    # and Prandtl's drag is 13-20 % above the lattice's: the lifting line's, not a strip's, excess
    assert force * glauert_lifting_line(aspect_ratio, math.sin(study.STEADY_PITCH))[1] > 1.1 * drag
