"""Figures from result data (no CasADi): one flapping cycle, sweeps, Pareto fronts, flight stability.

Matplotlib runs with the non-interactive Agg backend; every figure is saved atomically.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)

from flapocp.results import with_unit  # noqa: E402

from flapocp.files import atomic_path
from flapocp.spec import METRIC_UNITS, REPORTED_METRIC_UNITS  # noqa: E402


def save_figure(figure: "plt.Figure", path: Path) -> None:
    """Save through a temporary file and a rename (``flapocp.files.atomic_path``), then close the figure."""
    try:
        # the temporary name keeps the real suffix: matplotlib picks the format from it
        with atomic_path(path, suffix=Path(path).suffix) as temp:
            figure.savefig(temp, dpi=120)
    finally:
        plt.close(figure)


#: The cycle figures' headline: metric and the name it goes by, in this order.
HEADLINE_METRICS = (("efficiency", "efficiency"), ("mean_lift", "mean lift"), ("mean_thrust", "mean thrust"),
                    ("mean_power", "mean power"))


def cycle_headline(metrics: Mapping[str, Any], status: str) -> str:
    """The line under a cycle figure's name: ``efficiency 0.8123 · mean lift 0.5321 N · mean
    thrust 0.1012 N · mean power 1.234 W · optimal`` (a metric the solution lacks is left out)."""
    parts = []
    for name, label in HEADLINE_METRICS:
        value = metrics.get(name)
        if isinstance(value, (int, float)) and value == value:
            unit = METRIC_UNITS.get(name, "")
            parts.append(f"{label} {value:.4g}{' ' + unit if unit else ''}")
    return " · ".join([*parts, status])


def _second_axis(ax: "plt.Axes", color: str) -> "plt.Axes":
    """A twin y-axis on the right for a quantity of another unit (one unit per axis), its ticks
    and label in the colour of its line."""
    twin = ax.twinx()
    twin.tick_params(axis="y", colors=color)
    twin.yaxis.label.set_color(color)
    return twin


def _legend(ax: "plt.Axes", *others: "plt.Axes") -> None:
    """One legend for ``ax`` and its twin axes."""
    lines = [line for axis in (ax, *others) for line in axis.get_lines() if not line.get_label().startswith("_")]
    ax.legend(lines, [line.get_label() for line in lines], fontsize=8)


#: cycle.png's names of the root pitch and the elastic tip motion, as docs/metrics.md writes them
#: (trajectories.csv's ``pitch_angle_root``, ``tip_deflection``, ``tip_twist``): the tip twist
#: ϑ(b) is not the root pitch θ_root.
ROOT_PITCH, TIP_DEFLECTION, TIP_TWIST = "root pitch θ_root", "tip deflection w(b)", "elastic tip twist ϑ(b)"


def plot_cycle(
    columns: dict[str, list[float]], title: str, path: Path, reference: dict[str, list[float]] | None = None,
    reference_label: str = "", elastic: bool | None = None,
) -> None:
    """Root angles, tip deflection and twist, lift, thrust and power over one cycle.

    ``reference`` (columns of another solution, e.g. the best harmonic kinematics) is drawn
    dashed beside the root motion, forces and power. ``elastic`` says whether the wing bends
    and twists (a flexible wing); a rigid wing's figure has no elastic panel. None: a wing
    whose tip deflection and twist are zero throughout is taken as rigid. Every axis carries
    one unit; a quantity of another unit (a heave's pitch, the tip twist beside the tip
    deflection) gets a twin axis on the right, in its line's colour. ``title`` may hold a second
    line (:func:`cycle_headline`); the layout is matplotlib's constrained layout, so that no
    label leaves the figure.
    """
    tau = columns["tau"]
    if elastic is None:
        elastic = any(value != 0 for name in ("tip_deflection", "tip_twist") for value in columns.get(name, ()))
    if elastic:
        figure, grid = plt.subplots(2, 2, figsize=(10, 7), sharex=True, layout="constrained")
        motion, tip, forces, power = grid.flat
        bottom = list(grid[1])
    else:
        figure, grid = plt.subplots(1, 3, figsize=(14, 4.6), sharex=True, layout="constrained")
        motion, forces, power = grid.flat
        tip, bottom = None, list(grid)
    plunge = "heave" if "heave" in columns else "flap_angle"
    twins: dict[Any, Any] = {}
    if plunge == "heave":
        motion.plot(tau, columns["heave"], label="heave h", color="C0")
        pitch_axis = twins[motion] = _second_axis(motion, "C1")
        motion.set_ylabel("heave h [m]")
        pitch_axis.set_ylabel(f"{ROOT_PITCH} [rad]")
    else:
        motion.plot(tau, columns["flap_angle"], label="flap angle φ", color="C0")
        pitch_axis = motion
        motion.set_ylabel("angle [rad]")
    pitch_axis.plot(tau, columns["pitch_angle_root"], label=ROOT_PITCH, color="C1")
    if reference:
        symbol = "h" if plunge == "heave" else "φ"
        motion.plot(reference["tau"], reference[plunge], "--", color="C0", label=f"{symbol}, {reference_label}")
        pitch_axis.plot(reference["tau"], reference["pitch_angle_root"], "--", color="C1",
                        label=f"θ_root, {reference_label}")
        forces.plot(reference["tau"], reference["thrust"], "--", color="C1", label=f"thrust, {reference_label}")
        power.plot(reference["tau"], reference["power"], "--", color="C0", label=f"power, {reference_label}")
    motion.set_title("root motion")
    if tip is not None:
        tip.plot(tau, columns["tip_deflection"], label=TIP_DEFLECTION, color="C0")
        twist = twins[tip] = _second_axis(tip, "C1")
        twist.plot(tau, columns["tip_twist"], label=TIP_TWIST, color="C1")
        tip.set_title("elastic tip motion")
        tip.set_ylabel(f"{TIP_DEFLECTION}, + down [m]")
        twist.set_ylabel(f"{TIP_TWIST}, + nose up [rad]")
    forces.plot(tau, columns["lift"], label="lift")
    forces.plot(tau, columns["thrust"], label="thrust")
    forces.plot(tau, columns["drag"], label="drag")
    forces.set_title("forces (one wing)")
    forces.set_ylabel("force [N]")
    power.plot(tau, columns["power"], label="input power")
    power.set_title("root input power")
    power.set_ylabel("power [W]")
    for ax in (motion, tip, forces, power):
        if ax is not None:
            ax.grid(True, alpha=0.3)
            _legend(ax, *([twins[ax]] if ax in twins else []))
    for ax in bottom:
        ax.set_xlabel("τ = f t [-]")
    figure.suptitle(title)
    save_figure(figure, path)


def _numbers(values: list) -> list[float]:
    return [float("nan") if value in ("", None) else float(value) for value in values]


def _plain(header: str) -> str:
    """A column header without its unit: ``"mean_lift [N]"`` -> ``"mean_lift"``."""
    return header.split(" [", 1)[0] if header.endswith("]") else header


def _column(columns: dict[str, list], name: str, default: list | None = None) -> list:
    """The column ``name``, whether its header carries a unit (``sweep.csv``) or not."""
    if name in columns:
        return columns[name]
    for header, values in columns.items():
        if _plain(header) == name:
            return values
    if default is None:
        raise KeyError(name)
    return default


def metric_label(name: str) -> str:
    """An axis or legend label with the metric's unit: ``mean_lift [N]``, ``efficiency [-]``."""
    return with_unit(name, REPORTED_METRIC_UNITS.get(name))


def _unit(header: str) -> str | None:
    """The unit in a header ``"name [unit]"`` (``""`` for ``[-]``), None without one."""
    if not header.endswith("]") or " [" not in header:
        return None
    unit = header.rsplit(" [", 1)[1][:-1]
    return "" if unit == "-" else unit


#: Decision variables drawn one panel each up to this many; more share one panel, each as its
#: position in its box (0 = min, 1 = max).
VARIABLE_PANELS = 6
VARIABLE_PREFIX = "variables."


def _variables(columns: dict[str, list]) -> list[tuple[str, str | None, list]]:
    """``(path, unit, values)`` of every ``variables.PATH`` column, in column order."""
    return [(_plain(header)[len(VARIABLE_PREFIX):], _unit(header), values)
            for header, values in columns.items() if header.startswith(VARIABLE_PREFIX)]


def _variable_cells(count: int) -> int:
    """Panels the decision variables take: one each, or one shared (more than VARIABLE_PANELS)."""
    return 0 if count == 0 else count if count <= VARIABLE_PANELS else 1


def _draw_variables(
    axes: list, x: list[float], variables: list[tuple[str, str | None, list]], ok: list[bool],
    bounds: Mapping[str, tuple[float, float]] | None, xlabel: str, style: Mapping[str, Any] | None = None,
) -> None:
    """The decision variables against ``x`` (failed points left out), into ``axes``; ``style``
    (matplotlib keywords) defaults to a line with dots."""
    style = dict(style or {"marker": "."})

    def values_of(raw: list) -> list[float]:
        return [v if good else float("nan") for v, good in zip(_numbers(raw), ok)]

    if len(axes) == len(variables):
        for ax, (path, unit, raw) in zip(axes, variables):
            ax.plot(x, values_of(raw), color="C2", **style)
            if bounds and path in bounds:
                for level in bounds[path]:
                    ax.axhline(level, color="grey", lw=0.8, ls=":")
            ax.set_title(path, fontsize=9)
            ax.set_ylabel(with_unit(path.rsplit(".", 1)[-1], unit))
    else:
        ax = axes[0]
        for path, _, raw in variables:
            low, high = (bounds or {}).get(path, (float("nan"), float("nan")))
            span = high - low if high > low else float("nan")
            ax.plot(x, [(v - low) / span for v in values_of(raw)], label=path, **{"lw": 0.8, **style})
        ax.set_title("decision variables in their boxes")
        ax.set_ylabel("(value - min) / (max - min) [-]")
        ax.legend(fontsize=6, ncol=3)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.set_xlabel(xlabel)


def _positions(values: list) -> tuple[list[float], list[str] | None]:
    """x positions of swept values: the numbers, or 0, 1, ... with the words as tick labels."""
    try:
        return _numbers(values), None
    except (TypeError, ValueError):
        return [float(i) for i in range(len(values))], [str(v) for v in values]


def plot_sweep(
    columns: dict[str, list], parameter: str, title: str, path: Path, xlabel: str | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
) -> None:
    """Forces, power, efficiency and spectral radius along a sweep, and the optimal decision
    variables (failed points left out).

    ``columns`` are the sweep's columns, with or without units in the headers; ``xlabel``
    (default ``parameter``) labels the swept key, with its unit. Values that are words
    (``aero.model``) are evenly spaced categories. ``bounds`` (path -> (min, max)) draws each
    variable's box.
    """
    x, ticks = _positions(_column(columns, "value"))
    ok = [bool(flag) and flag != "False" for flag in _column(columns, "success", [True] * len(x))]
    variables = _variables(columns)
    cells = _variable_cells(len(variables))
    rows = 2 + (cells + 1) // 2
    # constrained layout keeps the title above the first row's panel titles (tight_layout let them overlap)
    figure, grid = plt.subplots(rows, 2, figsize=(10, 3.5 * rows), sharex=True, squeeze=False, layout="constrained")
    # words are categories: points without lines between them
    style: dict[str, Any] = {"marker": "o", "ls": "none"} if ticks else {"marker": "."}

    def series(name: str) -> list[float]:
        values = _numbers(_column(columns, name, [None] * len(x)))
        return [v if good else float("nan") for v, good in zip(values, ok)]

    for name in ("mean_lift", "mean_thrust", "mean_drag", "net_thrust"):
        grid[0, 0].plot(x, series(name), **style, label=name)
    grid[0, 0].set_title("forces (one wing)")
    grid[0, 0].set_ylabel(f"force [{METRIC_UNITS['mean_lift']}]")
    grid[0, 1].plot(x, series("mean_power"), **style, label="mean_power")
    grid[0, 1].set_title("input power")
    grid[0, 1].set_ylabel(metric_label("mean_power"))
    grid[1, 0].plot(x, series("efficiency"), **style, label="efficiency")
    grid[1, 0].set_title("propulsive efficiency")
    grid[1, 0].set_ylabel(metric_label("efficiency"))
    grid[1, 1].plot(x, series("spectral_radius"), **style, label="spectral radius")
    grid[1, 1].axhline(1.0, color="k", lw=0.8, ls="--", label="stability limit")
    grid[1, 1].set_title("Floquet spectral radius")
    grid[1, 1].set_ylabel(metric_label("spectral_radius"))
    for ax in grid[:2].flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    cell_axes = list(grid[2:].flat)
    for ax in cell_axes[cells:]:
        ax.remove()
    _draw_variables(cell_axes[:cells], x, variables, ok, bounds, xlabel or parameter, style)
    shown = [ax for ax in grid.flat if ax.figure is not None and ax in figure.axes]
    for column in range(2):
        lowest = [ax for ax in grid[:, column] if ax in shown][-1]
        for ax in grid[:, column]:
            if ax in shown:
                ax.set_xlabel(xlabel or parameter if ax is lowest else "")
        lowest.xaxis.set_tick_params(labelbottom=True)
    if ticks:
        for ax in figure.axes:
            ax.set_xticks(x)
            ax.set_xticklabels(ticks)
    figure.suptitle(title)
    save_figure(figure, path)


def plot_front(
    columns: dict[str, list], first: str, second: str, title: str, path: Path,
    bounds: Mapping[str, tuple[float, float]] | None = None,
) -> None:
    """The front M2 against M1 (optimal points, dominated and failed ones, the knee) and,
    beside it, every decision variable along the front against M2.

    ``columns`` are the front's columns, with or without units in the headers; the axes are
    labelled with the metrics' units. ``bounds`` (path -> (min, max)) draws each variable's box.
    """
    m1, m2 = _numbers(_column(columns, first)), _numbers(_column(columns, second))
    success = [flag is True or flag == "True" for flag in _column(columns, "success")]
    dominated = [flag is True or flag == "True" for flag in _column(columns, "dominated")]
    knee = [flag is True or flag == "True" for flag in _column(columns, "knee")]
    variables = _variables(columns)
    cells = _variable_cells(len(variables))
    side = (cells + 1) // 2
    figure = plt.figure(figsize=(7 + 3.6 * side, 6))
    shape = (2, 2 + side)
    ax = plt.subplot2grid(shape, (0, 0), rowspan=2, colspan=2, fig=figure)
    good = [(a, b) for a, b, s, d in zip(m1, m2, success, dominated) if s and not d]
    if good:
        ax.plot(*zip(*good), "o-", label="Pareto-optimal points")
    worse = [(a, b) for a, b, s, d in zip(m1, m2, success, dominated) if s and d]
    if worse:
        ax.plot(*zip(*worse), "x", color="grey", label="dominated")
    failed = [(a, b) for a, b, s in zip(m1, m2, success) if not s and a == a and b == b]
    if failed:
        ax.plot(*zip(*failed), "s", mfc="none", color="red", label="solver failed")
    for a, b, k in zip(m1, m2, knee):
        if k:
            ax.plot([a], [b], "*", ms=16, color="orange", label="knee")
    ax.set_xlabel(metric_label(first))
    ax.set_ylabel(metric_label(second))
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(title)
    if cells == 1 and len(variables) > 1:
        variable_axes = [plt.subplot2grid(shape, (0, 2), rowspan=2, fig=figure)]
    else:
        variable_axes = [plt.subplot2grid(shape, (i % 2, 2 + i // 2), fig=figure) for i in range(cells)]
    _draw_variables(variable_axes, m2, variables, success, bounds, metric_label(second))
    figure.tight_layout()
    save_figure(figure, path)


def _flags(values: list) -> list[bool]:
    """CSV booleans (``True``/``"True"``) as bools; empty cells false."""
    return [value is True or value == "True" for value in values]


#: The flight-stability figure's top spectral radius on its cruise panel (larger ones are written).
FLIGHT_STABILITY_TOP = 1.1


def _regime(forward: bool, steep: bool) -> str:
    """The marker of an orbit's regime: cruise (circle), a dive or climb steeper than the study's
    limit (triangle), not forward flight (square)."""
    return "s" if not forward else ("v" if steep else "o")


def plot_flight_stability(columns: dict[str, list], path: Path) -> None:
    """The flying bird's Floquet spectral radius against hinge position for the cruise orbits, one
    curve per tail area (filled: the dominant multiplier is real; hollow: a complex pair), and the
    map of every grid point: stable, unstable by a complex pair, unstable with a real multiplier
    > 1 or failed, each with its spectral radius (circle: cruise, triangle: steep, square: not
    forward flight). ``columns``: ``flapocp.studies.flight_stability``'s CSV columns."""
    x = _numbers(_column(columns, "wing_root_x"))
    area = _numbers(_column(columns, "tail_area"))
    radius = _numbers(_column(columns, "spectral_radius"))
    ok, real = _flags(_column(columns, "success")), _flags(_column(columns, "dominant_real"))
    above = _flags(_column(columns, "real_above_one"))
    forward, steep = _flags(_column(columns, "forward_flight")), _flags(_column(columns, "steep"))
    figure, (left, right) = plt.subplots(1, 2, figsize=(16, 6.5))
    areas = sorted(set(area))
    colours = plt.cm.viridis([i / max(len(areas) - 1, 1) for i in range(len(areas))])
    top, clipped = FLIGHT_STABILITY_TOP, 0
    for colour, s in zip(colours, areas):
        cruise = sorted((a, b, r_) for a, b, r_, f, st, g, t in zip(x, radius, real, forward, steep, ok, area)
                        if g and t == s and f and not st)
        left.plot([m[0] for m in cruise], [min(m[1], top) for m in cruise], "-", color=colour,
                  label="no tail" if s == 0.0 else f"tail {s:g} m^2")
        for xs, rs, is_real in cruise:
            left.plot([xs], [min(rs, top)], "o" if rs <= top else "^", color=colour, mfc=colour if is_real else "white",
                      ms=6 if rs <= top else 9)
            if rs > top:  # staggered: clipped points may sit side by side
                left.annotate(f"{rs:.3g}", (xs, top), textcoords="offset points", xytext=(0, -14 - 11 * (clipped % 2)),
                              ha="center", fontsize=7)
                clipped += 1
    left.axhline(1.0, color="k", ls="--", lw=0.8)
    left.set_ylim(top=top * 1.01)
    left.set_xlabel(with_unit("flight.wing_root.x (hinge ahead of the CoM)", "m"))
    left.set_ylabel(with_unit("Floquet spectral radius", ""))
    left.set_title("cruise orbits only (forward flight, path within 20 deg of level); filled: dominant multiplier\n"
                   f"real, hollow: complex pair; triangle: beyond {top:g}, value written", fontsize=9)
    left.grid(True, alpha=0.3)
    left.legend(fontsize=8)
    kinds = (("stable", "tab:green"), ("unstable, complex pair", "tab:orange"),
             ("unstable, real multiplier > 1", "tab:red"))
    for index, (label, colour) in enumerate(kinds):
        picked = [(a, b, _regime(f, st)) for a, b, r_, g, up, f, st in zip(x, area, radius, ok, above, forward, steep)
                  if g and [r_ < 1.0, r_ >= 1.0 and not up, r_ >= 1.0 and up][index]]
        for marker in ("o", "v", "s"):
            cells = [(a, b) for a, b, m in picked if m == marker]
            if cells:
                right.scatter(*zip(*cells), marker=marker, s=110, color=colour, zorder=2,
                              label=label if marker == "o" else None)
    lost = [(a, b) for a, b, g in zip(x, area, ok) if not g]
    if lost:
        right.scatter(*zip(*lost), marker="x", s=110, color="k", label="orbit did not converge", zorder=2)
    for marker, label in (("v", "triangle: steeper than 20 deg"), ("s", "square: not forward flight")):
        right.scatter([], [], marker=marker, s=60, color="grey", label=label)
    for a, b, r_, g in zip(x, area, radius, ok):
        if g:  # labels of the half-centimetre columns below their points: the columns are close
            below = abs(a * 100 - round(a * 100)) > 1e-6
            right.annotate(f"{r_:.4g}", (a, b), textcoords="offset points", xytext=(0, -13 if below else 8),
                           ha="center", fontsize=5.5)
    right.set_xlabel(with_unit("flight.wing_root.x (hinge ahead of the CoM)", "m"))
    right.set_ylabel(with_unit("flight.tail.area (0: no tail)", "m^2"))
    right.set_title("the grid: spectral radius at each point", fontsize=9)
    right.grid(True, alpha=0.3)
    right.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figure.suptitle("pigeon_free_flight at fixed kinematics: flight stability against hinge position and tail area")
    figure.tight_layout()
    save_figure(figure, path)
