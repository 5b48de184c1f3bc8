"""The wing over one cycle as a 3-D surface, written as ``cycle.gif`` (no CasADi).

Axes as docs/metrics.md §1: x forward (flight direction), y spanwise root to tip, z up. The
surface is built from the columns of ``trajectories.csv`` (``Solution.trajectories``) alone:
root flap ``flap_angle`` (or ``heave``), root pitch ``pitch_angle_root`` and, for a flexible
wing, the modal amplitudes ``bending_i``/``torsion_j`` (or only ``tip_deflection``/``tip_twist``).

A free-flying bird (``flight.model: longitudinal``: a ``theta_b`` column) is drawn in axes
that stay level with the centre of mass (CoM) at the origin: its body (:class:`BodyShape`, a
line from nose to tail, and the tail plate) and the wing hinged at the shoulder
``flight.wing_root`` both pitched by the body attitude ``theta_b(t)``, nose up positive. The
path the CoM flies is left out (trajectories.csv's ``h`` and ``distance``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)
import numpy as np  # noqa: E402
from matplotlib.animation import PillowWriter  # noqa: E402
from matplotlib.ticker import FixedLocator, MaxNLocator  # noqa: E402

from flapocp.model.structure import bending_shapes, torsion_shapes  # noqa: E402
from flapocp.files import atomic_path  # noqa: E402
from flapocp.spec import Problem, Wing  # noqa: E402

Columns = dict[str, list[float]]
#: Frames per cycle, and the figure: small enough that a write takes about a second.
FRAMES, FIGSIZE, DPI = 30, (5.0, 4.0), 80
#: The drawn body's reach ahead of the CoM, and behind it without a tail, in semi-spans (a
#: drawing's proportion: the model's body is a point mass with a pitch inertia).
NOSE_SPANS, TAILLESS_SPANS = 0.3, 0.4


@dataclass(frozen=True)
class BodyShape:
    """A free-flying body as drawn, in body axes from the CoM (x forward, z up), m: the shoulder
    hinge, the nose and the tail end (negative: behind), and the tail plate's span and chord (0: none)."""

    shoulder_x: float
    shoulder_z: float
    nose: float
    tail_end: float
    tail_span: float = 0.0
    tail_chord: float = 0.0
    tail_z: float = 0.0

    @classmethod
    def default(cls, wing: Wing) -> BodyShape:
        """A tailless body with the shoulder at the CoM (columns with ``theta_b`` but no shape given)."""
        return cls(0.0, 0.0, NOSE_SPANS * wing.semi_span, -TAILLESS_SPANS * wing.semi_span)

    def outline(self) -> np.ndarray:
        """Points ``(3, n)`` in body axes: nose, CoM, tail end (the fuselage line), then the tail
        plate's corners on the drawn wing's side (none without a tail)."""
        points = [(self.nose, 0.0, 0.0), (0.0, 0.0, 0.0), (self.tail_end, 0.0, self.tail_z)]
        if self.tail_span > 0:
            front, back, half = self.tail_end + self.tail_chord, self.tail_end, self.tail_span / 2
            points += [(front, 0.0, self.tail_z), (front, half, self.tail_z), (back, half, self.tail_z),
                       (back, 0.0, self.tail_z)]
        return np.array(points, dtype=float).T


def body_shape(problem: Problem, variables: Mapping[str, float] | None = None) -> BodyShape | None:
    """The drawn body of a free-flying ``problem`` (None for any other): the shoulder at
    ``flight.wing_root``, the nose :data:`NOSE_SPANS` semi-spans ahead, the tail plate (span
    ``sqrt(S AR)``, chord ``sqrt(S / AR)``) with its quarter chord at ``flight.tail.x``, else a tail end
    :data:`TAILLESS_SPANS` behind. ``variables``: a solution's values of free numbers."""
    flight = problem.flight
    if flight is None or flight.model != "longitudinal":
        return None
    variables = variables or {}

    def value(path: str) -> float:
        return float(variables.get(path, problem.value(path)))

    span = problem.wing.semi_span
    shoulder = (value("flight.wing_root.x"), value("flight.wing_root.z"))
    if flight.tail is None:
        return BodyShape(*shoulder, NOSE_SPANS * span, -TAILLESS_SPANS * span)
    area, aspect = value("flight.tail.area"), value("flight.tail.aspect_ratio")
    chord = math.sqrt(area / aspect)
    return BodyShape(*shoulder, NOSE_SPANS * span, value("flight.tail.x") - 0.75 * chord, math.sqrt(area * aspect),
                     chord, value("flight.tail.z"))


def pitched(points: np.ndarray, theta_b: float) -> np.ndarray:
    """Body-axis points ``(3, ...)`` (x forward, y, z up) in level axes, the body pitched nose up by
    ``theta_b`` (rad): ``x cos - z sin``, ``y``, ``x sin + z cos``."""
    c, s = math.cos(theta_b), math.sin(theta_b)
    return np.stack([points[0] * c - points[2] * s, points[1], points[0] * s + points[2] * c])


def _modal(columns: Columns, prefix: str) -> list[str]:
    """``prefix_1``, ``prefix_2``, ... as far as the columns go (the state columns)."""
    names = []
    while f"{prefix}_{len(names) + 1}" in columns:
        names.append(f"{prefix}_{len(names) + 1}")
    return names


def elastic_field(columns: Columns, y: np.ndarray, span: float) -> tuple[np.ndarray, np.ndarray]:
    """Elastic deflection ``w(y, t)`` (m, positive down) and twist ``ϑ(y, t)`` (rad, nose up).

    With the modal amplitude columns (the states ``bending_i``, ``torsion_j``, each the tip
    value of a unit-tip mode) this is exact at every row: ``w = Σ_i W_i(y) q_i(t)``,
    ``ϑ = Σ_j T_j(y) p_j(t)`` with the model's own modes (``flapocp.model.structure``). Without
    them ``tip_deflection``/``tip_twist`` are spread along the first mode: exact at the tip only.

    Parameters
    ----------
    columns : the trajectories (``tau`` and the columns above; missing ones count as zero)
    y : span stations, m
    span : the semi-span b, m

    Returns
    -------
    w, twist : arrays of shape ``(rows, len(y))``
    """
    rows = len(columns["tau"])
    fields = []
    for prefix, tip, shapes in (("bending", "tip_deflection", lambda n: bending_shapes(y, span, n)[0]),
                                ("torsion", "tip_twist", lambda n: torsion_shapes(y, span, n)[0])):
        names = _modal(columns, prefix)
        if names:
            amplitudes = np.array([columns[name] for name in names], dtype=float)
        elif tip in columns:
            amplitudes = np.array([columns[tip]], dtype=float)
        else:
            fields.append(np.zeros((rows, y.size)))
            continue
        fields.append(amplitudes.T @ shapes(amplitudes.shape[0]))
    return fields[0], fields[1]


def has_elastic(columns: Columns) -> bool:
    """Whether the wing bends or twists: a tip or modal column that is not zero throughout."""
    names = ["tip_deflection", "tip_twist", *_modal(columns, "bending"), *_modal(columns, "torsion")]
    return any(value != 0 for name in names for value in columns.get(name, ()))


def wing_surface(
    plunge: float, pitch: float, w: np.ndarray, twist: np.ndarray, y: np.ndarray, wing: Wing,
    chordwise: int = 5, heave: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The wing surface at one instant.

    Each section is pitched by ``pitch + twist(y)`` (nose up) about the pitch axis at
    ``wing.pitch_axis`` of the chord, moved by ``w(y)`` along the wing plane's normal (down; no
    spanwise shortening, as in the linear model), and the plane is rotated by the flap angle
    about x at the root (tip down): a finite rotation, where the model linearises it (ξ = yφ + w).

    Parameters
    ----------
    plunge : flap angle φ (rad), or with ``heave`` a heave h (m, down: no rotation)
    pitch : root pitch θ_root, rad
    w, twist : elastic deflection (m) and twist (rad) at ``y``
    y : span stations, m
    wing : semi-span, chord and pitch axis
    chordwise : stations from the leading to the trailing edge

    Returns
    -------
    X, Y, Z : arrays ``(chordwise, len(y))``, m; row 0 the leading edge, the last the trailing edge
    """
    offset = (wing.pitch_axis - np.linspace(0.0, 1.0, chordwise))[:, None] * wing.chord  # ahead of the axis
    angle = pitch + twist[None, :]
    forward = offset * np.cos(angle)
    normal = offset * np.sin(angle) - w[None, :]  # up, in the wing plane's frame
    span = np.broadcast_to(y[None, :], forward.shape)
    if heave:
        return forward, span.copy(), normal - plunge
    c, s = math.cos(plunge), math.sin(plunge)
    return forward, span * c + normal * s, -span * s + normal * c


def cycle_surfaces(
    columns: Columns, wing: Wing, exaggerate: float = 1.0, elastic: bool | None = None, frames: int = FRAMES,
    spanwise: int = 11, chordwise: int = 5, body: BodyShape | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The surface (:func:`wing_surface`) at ``frames`` evenly spaced τ in [0, 1).

    Parameters
    ----------
    columns, wing : as :func:`elastic_field` and :func:`wing_surface`; between rows every column
        is interpolated linearly in τ
    exaggerate : factor on the elastic part (w and ϑ) only
    elastic : False (a rigid wing) drops the elastic part; None keeps it unless zero throughout
    frames, spanwise, chordwise : instants and stations
    body : with a ``theta_b`` column (free flight), the surface is hinged at its shoulder and
        pitched with the body (:func:`pitched`; :meth:`BodyShape.default` when None)

    Returns
    -------
    tau : ``(frames,)``; surfaces : ``(frames, 3, chordwise, spanwise)``, X, Y, Z in m
    """
    y = np.linspace(0.0, wing.semi_span, spanwise)
    tau = np.linspace(0.0, 1.0, frames, endpoint=False)
    source = np.asarray(columns["tau"], dtype=float)
    heave = "heave" in columns
    plunge = np.interp(tau, source, columns["heave" if heave else "flap_angle"])
    pitch = np.interp(tau, source, columns["pitch_angle_root"])
    w, twist = elastic_field(columns, y, wing.semi_span)
    if elastic is None:
        elastic = has_elastic(columns)
    scale = exaggerate if elastic else 0.0
    w = scale * np.array([np.interp(tau, source, w[:, k]) for k in range(y.size)]).T
    twist = scale * np.array([np.interp(tau, source, twist[:, k]) for k in range(y.size)]).T
    surfaces = np.array([wing_surface(plunge[i], pitch[i], w[i], twist[i], y, wing, chordwise, heave)
                         for i in range(frames)])
    attitude = body_attitude(columns, tau)
    if attitude is not None:
        body = BodyShape.default(wing) if body is None else body
        shoulder = np.array([body.shoulder_x, 0.0, body.shoulder_z])[:, None, None]
        surfaces = np.array([pitched(surfaces[i] + shoulder, attitude[i]) for i in range(frames)])
    return tau, surfaces


def body_attitude(columns: Columns, tau: np.ndarray) -> np.ndarray | None:
    """The body's pitch ``theta_b`` (rad) at ``tau``, interpolated linearly; None without a free body."""
    if "theta_b" not in columns:
        return None
    return np.interp(tau, np.asarray(columns["tau"], dtype=float), np.asarray(columns["theta_b"], dtype=float))


def body_outlines(columns: Columns, tau: np.ndarray, body: BodyShape) -> np.ndarray:
    """``body``'s outline (:meth:`BodyShape.outline`) pitched by ``theta_b`` at each ``tau``:
    ``(frames, 3, points)``, m, in level axes."""
    attitude = body_attitude(columns, tau)
    return np.array([pitched(body.outline(), theta) for theta in attitude])


def write_cycle_gif(
    columns: Columns, wing: Wing, path: Path, title: str = "", exaggerate: float = 1.0,
    elastic: bool | None = None, frames: int = FRAMES, body: BodyShape | None = None,
) -> None:
    """Draw :func:`cycle_surfaces` in matplotlib's 3-D axes (true proportions, leading edge red)
    and write the looping GIF, one cycle in 2 s, with PillowWriter, atomically.

    Parameters
    ----------
    columns, wing, exaggerate, elastic, frames : as :func:`cycle_surfaces`; ``exaggerate`` must
        be finite and > 0 (ValueError), and the title says when it is not 1
    path : the GIF to write
    title : figure title, e.g. ``NAME`` over ``plots.cycle_headline`` (two lines)
    body : a free-flying bird's body (:func:`body_shape`): with a ``theta_b`` column it is drawn
        pitching, the wing at its shoulder
    """
    if not (math.isfinite(exaggerate) and exaggerate > 0):
        raise ValueError(f"exaggerate must be a finite number > 0, got {exaggerate}")
    elastic = has_elastic(columns) if elastic is None else elastic
    tau, surfaces = cycle_surfaces(columns, wing, exaggerate, elastic, frames, body=body)
    attitude = body_attitude(columns, tau)
    outlines = None
    if attitude is not None:
        outlines = body_outlines(columns, tau, BodyShape.default(wing) if body is None else body)
    if exaggerate != 1 and elastic:
        title = f"{title}{', ' if title else ''}elastic part x{exaggerate:g}"
    figure, ax, clock = cycle_figure(surfaces, wing, title, outlines)
    try:
        drawn: list = []
        writer = PillowWriter(fps=max(1, round(len(tau) / 2)))
        with atomic_path(path, suffix=".gif") as temp, writer.saving(figure, str(temp), DPI):
            for i, surface in enumerate(surfaces):  # the writer alone: each frame drawn once
                for artist in drawn:
                    artist.remove()
                drawn[:] = draw_frame(ax, clock, surface, tau[i], None if outlines is None else outlines[i],
                                      None if attitude is None else attitude[i])
                writer.grab_frame()
    finally:
        plt.close(figure)


def cycle_figure(surfaces: np.ndarray, wing: Wing, title: str,
                 outlines: np.ndarray | None = None) -> tuple["plt.Figure", Any, Any]:
    """The GIF's figure: 3-D axes in true proportions around every frame's surface (and body
    ``outlines``, :func:`body_outlines`), each axis labelled with its unit (m), the title (may hold
    a second line: the headline numbers) and the clock text. Returns ``(figure, axes, clock)``;
    every label lies inside the figure."""
    low, high = surfaces.min(axis=(0, 2, 3)), surfaces.max(axis=(0, 2, 3))
    if outlines is not None:
        low, high = np.minimum(low, outlines.min(axis=(0, 2))), np.maximum(high, outlines.max(axis=(0, 2)))
    # no side shorter than 40 % of the semi-span: the chord alone makes a box too thin to read
    middle, extent = (low + high) / 2, np.maximum(high - low, 0.4 * wing.semi_span)
    figure = plt.figure(figsize=FIGSIZE, dpi=DPI)
    # the 3-D box below the title, narrowed so that the axis labels stay in the frame
    ax = figure.add_axes((0.02, 0.04, 0.9, 0.78), projection="3d")
    for set_limits, centre, size in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), middle, extent):
        set_limits(centre - size / 2, centre + size / 2)
    for axis, label, ticks in zip((ax.xaxis, ax.yaxis, ax.zaxis), ("x, forward", "y, span", "z, up"), (*TICKS, 3)):
        axis.set_major_locator(MaxNLocator(ticks))  # the chord is short: two ticks keep its labels apart
        axis.set_label_text(f"{label} [m]", fontsize=7)
        axis.labelpad = 0
    ax.tick_params(labelsize=6, pad=0)
    # the z labels start right of the axis: centred, a minus sign sat on the tick mark (-0.4 read 0.4)
    for label in ax.get_zticklabels():
        label.set_horizontalalignment("left")
    ax.view_init(elev=25, azim=-35)  # from ahead, above and the root side
    figure.suptitle(wrapped(figure, title, 7), fontsize=7, y=0.985, va="top")
    clock = figure.text(0.02, 0.83, "", fontsize=7)
    _fit(figure, ax, tuple(extent), surfaces[0], None if outlines is None else outlines[0])
    return figure, ax, clock


#: The widest a title line may be, as a fraction of the figure's width (the rest: margins).
TITLE_WIDTH = 0.92


def wrapped(figure: "plt.Figure", title: str, fontsize: float) -> str:
    """``title`` with each line broken after a `` · `` or ``,`` separator where it would be wider
    than :data:`TITLE_WIDTH` of ``figure`` at ``fontsize`` (a headline with ``elastic part xK`` ran
    to the frame's edges); a piece without a separator is never broken."""
    probe = figure.text(0, 0, "", fontsize=fontsize)
    renderer = figure.canvas.get_renderer()
    limit = TITLE_WIDTH * figure.bbox.width

    def width(text: str) -> float:
        probe.set_text(text)
        return probe.get_window_extent(renderer).width

    def greedy(pieces: list[str], most: float) -> list[str]:
        lines, current = [], ""
        for piece in pieces:
            candidate = f"{current} {piece}" if current else piece
            if current and width(candidate) > most:
                lines.append(current)
                current = piece
            else:
                current = candidate
        return [*lines, current]

    out: list[str] = []
    try:
        for line in title.split("\n"):
            pieces = re.split(r"(?<=[·,]) ", line)
            lines = greedy(pieces, limit)
            # as many lines, of even widths: no last word alone on its line
            most = width(line) / len(lines)
            while most < limit and len(even := greedy(pieces, most)) > len(lines):
                most *= 1.05
            out += even if most < limit and len(lines) > 1 else lines
    finally:
        probe.remove()
    return "\n".join(out)


#: The 3-D box's zoom, tried in turn until the axis labels lie inside the figure; the z label's
#: pad (points), raised in turn until it clears the z tick labels.
ZOOMS = (1.0, 0.9, 0.8, 0.7, 0.6, 0.5)
LABELPADS = (0, 4, 8, 12, 16, 20, 24)
#: Tick counts (MaxNLocator) of x and y before :func:`_thin`.
TICKS = (2, 3)


def tick_label_boxes(axis: Any, renderer: Any) -> list:
    """The window boxes of ``axis``' drawn major tick labels (those inside its view interval)."""
    low, high = sorted(axis.get_view_interval())
    return [tick.label1.get_window_extent(renderer) for tick in axis.get_major_ticks()
            if low <= tick.get_loc() <= high and tick.label1.get_text()]


def _crowded(ax: Any, renderer: Any) -> bool:
    """Whether the z label lies on, or within 2 pixels of, a z tick label."""
    label = ax.zaxis.label.get_window_extent(renderer).padded(2)
    return any(label.overlaps(box) for box in tick_label_boxes(ax.zaxis, renderer))


def _thin(figure: "plt.Figure", axis: Any, renderer: Any) -> None:
    """Fewer ticks on ``axis`` while its tick labels overlap (a foreshortened side): two, then
    the one nearest 0."""
    for fewer in (2, 1):
        boxes = tick_label_boxes(axis, renderer)
        if not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:]):
            return
        if fewer == 2:
            axis.set_major_locator(MaxNLocator(2))
        else:
            low, high = sorted(axis.get_view_interval())
            axis.set_major_locator(FixedLocator([min((loc for loc in axis.get_majorticklocs() if low <= loc <= high),
                                                     key=abs)]))
        figure.canvas.draw()


def _fit(figure: "plt.Figure", ax: Any, extent: tuple, surface: np.ndarray, outline: np.ndarray | None) -> None:
    """The largest :data:`ZOOMS` whose drawn axes (tick and axis labels, with a frame's
    surface and body outline) lie inside the figure: mplot3d places its labels itself, outside the
    box. At each zoom the z label's pad is the first of :data:`LABELPADS` that keeps it off the z
    tick labels, and x and y get fewer ticks where their labels would overlap (:func:`_thin`)."""
    clock = figure.text(0, 0, "")
    drawn = [clock, *draw_frame(ax, clock, surface, 0.0, outline, None if outline is None else 0.0)]
    inside = figure.bbox.padded(0.5)

    def fits() -> bool:
        figure.canvas.draw()
        box = ax.get_tightbbox(figure.canvas.get_renderer())
        return inside.x0 <= box.x0 and inside.y0 <= box.y0 and box.x1 <= inside.x1 and box.y1 <= inside.y1

    try:
        for zoom in ZOOMS:
            ax.set_box_aspect(extent, zoom=zoom)
            ax.zaxis.labelpad = LABELPADS[0]
            for axis, ticks in zip((ax.xaxis, ax.yaxis), TICKS):
                axis.set_major_locator(MaxNLocator(ticks))
            if not fits():  # one drawing for each zoom too large
                continue
            renderer = figure.canvas.get_renderer()
            for pad in LABELPADS[1:]:
                if not _crowded(ax, renderer):
                    break
                ax.zaxis.labelpad = pad
                figure.canvas.draw()
            for axis in (ax.xaxis, ax.yaxis):
                _thin(figure, axis, renderer)
            if fits():
                return
    finally:
        for artist in drawn:
            artist.remove()


def draw_frame(ax: Any, clock: Any, surface: np.ndarray, tau: float, outline: np.ndarray | None = None,
               theta_b: float | None = None) -> list:
    """One frame: the surface ``(X, Y, Z)``, its leading edge in red, the body ``outline`` (its
    fuselage line from nose to tail end in black, then the tail plate) and the clock (with the
    body pitch ``theta_b``, rad, shown in degrees); returns the artists to remove before the next frame."""
    X, Y, Z = surface
    pitch = "" if theta_b is None else f"   θ_b = {math.degrees(theta_b):+.1f}°"
    clock.set_text(f"τ = {tau:.3f}{pitch}   (red: leading edge)")
    drawn = [ax.plot_surface(X, Y, Z, color="C0", alpha=0.85, edgecolor="k", linewidth=0.3),
             *ax.plot(X[0], Y[0], Z[0], color="C3", lw=1.5)]
    if outline is not None:
        drawn += ax.plot(*outline[:, :3], color="k", lw=2.5)  # nose, CoM, tail end
        drawn += ax.plot(*outline[:, 1:2], "ko", ms=3)  # the CoM
        if outline.shape[1] > 3:
            drawn += ax.plot(*outline[:, 3:], color="C7", lw=1.2)  # the tail plate
    return drawn
