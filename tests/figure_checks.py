"""What a readable figure keeps: every text it draws inside the figure and clear of the others, one
unit per axis label."""

import re

from matplotlib.figure import Figure
from matplotlib.text import Text


def _hidden(figure: Figure) -> set[int]:
    """The ids of the tick labels of ticks outside their axis' view interval (not drawn)."""
    hidden = set()
    for ax in figure.axes:
        for axis in [getattr(ax, name) for name in ("xaxis", "yaxis", "zaxis") if hasattr(ax, name)]:
            low, high = sorted(axis.get_view_interval())
            pad = 1e-9 * max(abs(low), abs(high), 1e-300)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not low - pad <= tick.get_loc() <= high + pad:
                    hidden.update({id(tick.label1), id(tick.label2)})
    return hidden


def drawn_texts(figure: Figure) -> list[Text]:
    """Every drawn, non-empty text artist of ``figure`` (after drawing it), each once."""
    figure.canvas.draw()
    hidden, texts = _hidden(figure), {}
    for text in figure.findobj(Text):
        if id(text) not in hidden and text.get_visible() and text.get_text().strip():
            texts[id(text)] = text
    return list(texts.values())


def texts_outside(figure: Figure) -> list[tuple[str, tuple[float, ...]]]:
    """Every drawn, non-empty text artist whose box leaves the figure (pixels), as (text,
    extents). Tick labels of ticks outside their axis' view interval are not drawn and not
    counted."""
    renderer = figure.canvas.get_renderer()
    inside = figure.bbox.padded(0.5)
    outside = []
    for text in drawn_texts(figure):
        box = text.get_window_extent(renderer)
        if box.x0 < inside.x0 or box.y0 < inside.y0 or box.x1 > inside.x1 or box.y1 > inside.y1:
            outside.append((text.get_text(), tuple(round(v, 1) for v in box.extents)))
    return outside


def overlapping_texts(figure: Figure, leave_out: tuple[Text, ...] = (), gap: float = 0.0) -> list[tuple[str, str]]:
    """Pairs of drawn texts (:func:`drawn_texts`) whose boxes overlap or come closer than ``gap``
    pixels, as their strings; ``leave_out``: texts not checked (a slanted label's upright box is
    larger than its ink)."""
    texts = [text for text in drawn_texts(figure) if not any(text is other for other in leave_out)]
    renderer = figure.canvas.get_renderer()
    boxes = [text.get_window_extent(renderer).padded(gap / 2) for text in texts]
    return [(texts[i].get_text(), texts[j].get_text()) for i in range(len(texts)) for j in range(i + 1, len(texts))
            if boxes[i].overlaps(boxes[j])]


def units_of(label: str) -> list[str]:
    """The ``[unit]`` groups of an axis label."""
    return re.findall(r"\[([^\]]*)\]", label)
