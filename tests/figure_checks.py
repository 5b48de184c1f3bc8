"""What a readable figure keeps: every text it draws inside the figure, one unit per axis label."""

import re

from matplotlib.figure import Figure
from matplotlib.text import Text


def texts_outside(figure: Figure) -> list[tuple[str, tuple[float, ...]]]:
    """Every drawn, non-empty text artist whose box leaves the figure (pixels), as (text,
    extents). Tick labels of ticks outside their axis' view interval are not drawn and not
    counted."""
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    hidden = set()
    for ax in figure.axes:
        for axis in [getattr(ax, name) for name in ("xaxis", "yaxis", "zaxis") if hasattr(ax, name)]:
            low, high = sorted(axis.get_view_interval())
            pad = 1e-9 * max(abs(low), abs(high), 1e-300)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not low - pad <= tick.get_loc() <= high + pad:
                    hidden.update({id(tick.label1), id(tick.label2)})
    inside = figure.bbox.padded(0.5)
    outside = []
    for text in figure.findobj(Text):
        if id(text) in hidden or not text.get_visible() or not text.get_text().strip():
            continue
        box = text.get_window_extent(renderer)
        if box.x0 < inside.x0 or box.y0 < inside.y0 or box.x1 > inside.x1 or box.y1 > inside.y1:
            outside.append((text.get_text(), tuple(round(v, 1) for v in box.extents)))
    return outside


def units_of(label: str) -> list[str]:
    """The ``[unit]`` groups of an axis label."""
    return re.findall(r"\[([^\]]*)\]", label)
