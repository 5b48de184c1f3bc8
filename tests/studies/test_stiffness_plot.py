"""stiffness.png tells the tip bound's curves from the unbounded ones and shows the failed
points: the legend's 2-point handles made dashed and solid alike, and a point without an
optimum (infeasible under the bound) was simply missing."""

from __future__ import annotations

import pytest

import flapocp.studies.stiffness as study

#: A legend handle this long (in font sizes) shows at least one gap of the dashed style.
DASH_HANDLE = 3.0


def _row(bound: bool, youngs: float, eta: float | None) -> dict:
    return {"aero_model": "quasi_steady", "power_model": "absolute", "tip_bound": bound, "E_free": False,
            "youngs_modulus": youngs, "success": eta is not None, "efficiency": eta}


def test_failed_points_are_marked_and_dashes_show(monkeypatch: pytest.MonkeyPatch, tmp_path) -> None:
    kept = []
    monkeypatch.setattr(study, "save_figure", lambda figure, path: kept.append(figure))
    rows = [_row(False, 1e8, 0.74), _row(False, 5e8, 0.73), _row(True, 1e8, None), _row(True, 5e8, 0.73)]
    study.plot(rows, tmp_path / "stiffness.png")
    (ax,) = kept[0].axes
    legend = ax.get_legend()
    assert legend.handlelength >= DASH_HANDLE
    texts = [text.get_text() for text in legend.get_texts()]
    assert any(text.startswith("no optimum at this E") for text in texts)
    marks = [line for line in ax.get_lines() if line.get_marker() == "x" and len(line.get_xdata())]
    assert [list(line.get_xdata()) for line in marks] == [[1e8]]  # the failed bounded point, only
    # its mark (at a height in axes fractions) lies inside the axes, below every curve
    low, high = ax.get_ylim()
    lowest = (min(row["efficiency"] for row in rows if row["success"]) - low) / (high - low)
    assert all(0.0 < height < lowest for height in marks[0].get_ydata())
