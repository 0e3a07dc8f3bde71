"""Plot one episode: the path over the obstacles drawn to scale.

Everything is drawn in the world frame (SPEC section 1: x right, y up, metres) on an
explicit :class:`~matplotlib.figure.Figure` with an Agg canvas: no pyplot, no global
figure registry, no backend switch. matplotlib is imported inside the functions (hence the
``noqa: PLC0415``), so importing this module costs nothing and the core never loads it.

What a figure shows:

- each obstacle as a filled disc of its true radius ``r``, and dashed around it the
  configuration-space outline of radius ``r + robot_radius`` (the robot's *centre* must stay
  outside it; touching it is a collision, SPEC section 2);
- the path of the robot's centre, the start (marker and an arrow along ``theta_0``), the goal
  with its tolerance circle, and the last pose marked with the episode's outcome;
- the robot's footprint (disc of the robot radius with a tick along its heading) at a few
  evenly spaced instants.

Each artist carries a ``gid`` (``obstacle``, ``obstacle-inflated``, ``goal``,
``goal-tolerance``, ``path``, ``start``, ``start-heading``, ``end``, ``footprints``,
``headings``), kept as the element id in SVG output and used by the tests to find it.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim.trajectory import Trajectory
from fuzzynav.viz.shapes import draw_shapes, shape_bounds

if TYPE_CHECKING:  # pragma: no cover - typing only; matplotlib is imported lazily
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

__all__ = ["default_title", "plot_trajectory", "save_figure"]

FloatArray = NDArray[np.float64]

#: Figure width [inch] when the function creates the figure; the height follows the scene.
_FIG_WIDTH = 8.0
#: Margin around the scene's bounding box, as a fraction of its larger side.
_MARGIN = 0.06
#: Start-heading arrow length, as a fraction of the scene's larger side.
_ARROW_FRACTION = 0.07

_OBSTACLE_FACE = "0.62"
_OBSTACLE_EDGE = "0.25"
_PATH_COLOR = "C0"
_START_COLOR = "C2"
_GOAL_COLOR = "C3"
_DASHED = (0, (4, 3))  # the inflated outline: 4 pt dash, 3 pt gap
#: Up to this many obstacles each is its own patch (gid ``obstacle``); beyond, collections.
_SEPARATE_PATCHES = 200
_OUTCOME_MARKERS = {"reached": "o", "collision": "X", "timeout": "s", "stuck": "D"}

# Styles shared by the drawn artists and their legend proxies (matplotlib keyword arguments).
_PATH: dict[str, Any] = {"color": _PATH_COLOR, "lw": 1.6}
_START: dict[str, Any] = {"marker": "o", "ms": 7, "color": _START_COLOR, "ls": "none"}
_GOAL: dict[str, Any] = {"marker": "*", "ms": 13, "color": _GOAL_COLOR, "ls": "none"}
_END: dict[str, Any] = {"ms": 7, "mfc": "white", "mec": "k", "mew": 1.2, "ls": "none"}
_OBSTACLE: dict[str, Any] = {"fc": _OBSTACLE_FACE, "ec": _OBSTACLE_EDGE, "lw": 0.8}
_INFLATED: dict[str, Any] = {"fill": False, "ec": _OBSTACLE_EDGE, "lw": 0.7, "ls": _DASHED}
_TOLERANCE: dict[str, Any] = {"fc": _GOAL_COLOR, "alpha": 0.12, "ec": _GOAL_COLOR, "lw": 0.8}
_FOOTPRINT: dict[str, Any] = {"fc": "white", "ec": _PATH_COLOR, "lw": 1.0, "alpha": 0.9}


def default_title(scenario: Scenario, controller: str) -> str:
    """A title such as ``"paper/c: fuzzy, r = 0.3 m"`` (one obstacle) or ``"…, 3 obstacles"``.

    Args:
        scenario: the episode's scenario.
        controller: the controller's registered name.
    """
    obstacles = scenario.obstacles
    if len(obstacles) == 1:
        detail = f"r = {obstacles[0].radius:g} m"
    else:
        detail = f"{len(obstacles)} obstacles"
    return f"{scenario.name}: {controller}, {detail}"


def plot_trajectory(
    trajectory: Trajectory,
    scenario: Scenario,
    *,
    ax: Axes | None = None,
    title: str | None = None,
    footprints: int = 6,
    legend: bool = True,
) -> Figure:
    """Draw one episode over its scenario and return the figure.

    Args:
        trajectory: the simulated episode; columns ``x``, ``y`` [m] and ``theta`` [rad],
            each of shape ``(n,)`` with ``n >= 1``, and its ``outcome``.
        scenario: the scenario it was run in (obstacles, robot radius, start, goal).
        ax: draw into these axes (their figure is returned); ``None`` creates a new
            figure sized to the scene.
        title: the axes' title, e.g. ``"A(c): fuzzy, r = 0.3 m"``; ``None`` for none.
        footprints: number of footprints drawn at evenly spaced rows, first and last
            included (0 for none).
        legend: draw the legend (below the axes in a new figure, inside ``ax`` otherwise);
            ``False`` for panels of a grid that share one legend.

    Returns:
        The :class:`~matplotlib.figure.Figure` drawn on (the root figure of ``ax``).

    Raises:
        InputValueError: ``footprints`` is negative, or the trajectory is empty or has
            columns of different lengths or non-finite positions.
    """
    if isinstance(footprints, bool) or not isinstance(footprints, int) or footprints < 0:
        raise InputValueError(
            f"plot_trajectory: footprints: expected an integer >= 0, got {footprints!r}"
        )
    x, y, theta = (_column(trajectory, name) for name in ("x", "y", "theta"))
    if not (x.shape == y.shape == theta.shape) or x.size == 0:
        raise InputValueError(
            "plot_trajectory: expected columns x, y, theta of one length >= 1, got "
            f"lengths {x.size}, {y.size}, {theta.size}"
        )
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise InputValueError("plot_trajectory: expected finite x and y, got NaN or inf")

    created = ax is None
    bounds = _scene_bounds(x, y, scenario)
    if ax is None:
        fig = _new_figure(bounds)
        ax = fig.add_subplot()
    else:
        fig = ax.figure.figure  # the root Figure, also when ax lives in a SubFigure
    span = _span(bounds)
    _draw_obstacles_and_goal(ax, scenario)
    ax.plot(x, y, **_PATH, zorder=4, solid_capstyle="round", gid="path")
    _draw_footprints(ax, np.column_stack([x, y, theta]), scenario.robot.radius, footprints)
    if getattr(scenario, "dynamic", False):  # moving obstacles: tracks, discs at the instants
        from fuzzynav.viz.moving import draw_moving  # noqa: PLC0415

        draw_moving(ax, scenario, np.asarray(trajectory.t), footprints)
    _draw_start(ax, scenario, _ARROW_FRACTION * span)
    end_marker = _OUTCOME_MARKERS.get(trajectory.outcome, "s")
    ax.plot([x[-1]], [y[-1]], marker=end_marker, **_END, zorder=7, gid="end")
    handles = _legend_handles(scenario, trajectory.outcome, end_marker, footprints > 0)

    xmin, xmax, ymin, ymax = bounds
    margin = _MARGIN * span
    ax.set_xlim(xmin - margin, xmax + margin)
    ax.set_ylim(ymin - margin, ymax + margin)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_axisbelow(True)
    if legend and created:  # below the axes, outside the scene; constrained layout makes room
        fig.legend(
            handles=handles, loc="outside lower center", ncols=4, fontsize="small", frameon=False
        )
    elif legend:  # the caller's layout: keep the legend inside the caller's axes
        ax.legend(handles=handles, loc="best", fontsize="x-small", framealpha=0.8)
    if title:
        ax.set_title(title)
    return fig


def save_figure(fig: Figure, path: str | os.PathLike[str], *, dpi: int = 150) -> None:
    """Write ``fig`` to ``path``; the format follows the suffix (``.png``, ``.pdf``, ``.svg``).

    Args:
        fig: a figure returned by a fuzzynav plotting function.
        path: the file to write (its directory must exist).
        dpi: resolution of raster formats [dots per inch].
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.savefig(os.fspath(path), dpi=dpi)


def _column(trajectory: Trajectory, name: str) -> FloatArray:
    """Column ``name`` of ``trajectory`` as a float array, shape ``(n,)``."""
    return np.asarray(trajectory[name], dtype=np.float64).reshape(-1)


def _new_figure(bounds: tuple[float, float, float, float]) -> Figure:
    """A figure with an Agg canvas whose height follows the scene's aspect ratio."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415
    from matplotlib.figure import Figure  # noqa: PLC0415

    xmin, xmax, ymin, ymax = bounds
    margin = 2 * _MARGIN * _span(bounds)
    aspect = (ymax - ymin + margin) / (xmax - xmin + margin)
    # axes about 0.8 in narrower than the figure (y label); + title, x label and legend
    height = min(max((_FIG_WIDTH - 0.8) * aspect + 1.5, 3.0), 9.0)
    fig = Figure(figsize=(_FIG_WIDTH, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _scene_bounds(
    x: FloatArray, y: FloatArray, scenario: Scenario
) -> tuple[float, float, float, float]:
    """``(xmin, xmax, ymin, ymax)`` [m] of the path, start, goal and inflated obstacles."""
    radius = scenario.robot.radius
    xs = [float(x.min()) - radius, float(x.max()) + radius, scenario.start.x]
    ys = [float(y.min()) - radius, float(y.max()) + radius, scenario.start.y]
    goal = scenario.goal
    xs += [goal.x - goal.tolerance, goal.x + goal.tolerance]
    ys += [goal.y - goal.tolerance, goal.y + goal.tolerance]
    for obstacle in scenario.obstacles:
        reach = obstacle.radius + radius
        xs += [obstacle.x - reach, obstacle.x + reach]
        ys += [obstacle.y - reach, obstacle.y + reach]
    shape_xs, shape_ys = shape_bounds(scenario)
    xs += shape_xs
    ys += shape_ys
    return min(xs), max(xs), min(ys), max(ys)


def _span(bounds: tuple[float, float, float, float]) -> float:
    xmin, xmax, ymin, ymax = bounds
    return max(xmax - xmin, ymax - ymin, 1e-3)


def _draw_obstacles_and_goal(ax: Axes, scenario: Scenario) -> None:
    """Obstacle discs to scale, their outlines at ``r + robot_radius``, goal and tolerance."""
    from matplotlib.patches import Circle  # noqa: PLC0415

    obstacles = scenario.obstacles
    if len(obstacles) > _SEPARATE_PATCHES:
        _draw_many_obstacles(ax, scenario)
    for o in obstacles if len(obstacles) <= _SEPARATE_PATCHES else ():
        if getattr(o, "moving", False):  # drawn where it goes by viz.moving
            continue
        ax.add_patch(Circle((o.x, o.y), o.radius, **_OBSTACLE, zorder=2, gid="obstacle"))
        outline = o.radius + scenario.robot.radius
        ax.add_patch(Circle((o.x, o.y), outline, **_INFLATED, zorder=2, gid="obstacle-inflated"))
    draw_shapes(ax, scenario)
    goal = scenario.goal
    tolerance = Circle((goal.x, goal.y), goal.tolerance, **_TOLERANCE, ls=(0, (2, 2)), zorder=1)
    tolerance.set_gid("goal-tolerance")
    ax.add_patch(tolerance)
    ax.plot([goal.x], [goal.y], **_GOAL, zorder=8, gid="goal")


def _draw_many_obstacles(ax: Axes, scenario: Scenario) -> None:
    """Obstacles as two collections (gids ``obstacles``, ``obstacles-inflated``).

    One artist per disc costs about 10 ms each to add and draw (10,000 obstacles: minutes);
    a collection draws them all at once, in the same styles.
    """
    from matplotlib.collections import EllipseCollection  # noqa: PLC0415

    centres = np.array([(o.x, o.y) for o in scenario.obstacles], dtype=np.float64)
    radii = np.array([o.radius for o in scenario.obstacles], dtype=np.float64)
    common: dict[str, Any] = {
        "angles": 0.0,
        "units": "xy",  # widths and heights in data units: discs to scale
        "offsets": centres,
        "offset_transform": ax.transData,
        "zorder": 2,
    }
    diameters = 2.0 * radii
    discs = EllipseCollection(
        diameters,
        diameters,
        facecolors=_OBSTACLE["fc"],
        edgecolors=_OBSTACLE["ec"],
        linewidths=_OBSTACLE["lw"],
        gid="obstacles",
        **common,
    )
    inflated = diameters + 2.0 * scenario.robot.radius
    outlines = EllipseCollection(
        inflated,
        inflated,
        facecolors="none",
        edgecolors=_INFLATED["ec"],
        linewidths=_INFLATED["lw"],
        linestyles=[_INFLATED["ls"]],
        gid="obstacles-inflated",
        **common,
    )
    ax.add_collection(discs, autolim=False)  # the limits are set from the scene's bounds
    ax.add_collection(outlines, autolim=False)


def _draw_start(ax: Axes, scenario: Scenario, arrow: float) -> None:
    """The start position and an arrow of length ``arrow`` [m] along ``theta_0``."""
    start = scenario.start
    ax.annotate(
        "",
        xy=(start.x + arrow * math.cos(start.theta), start.y + arrow * math.sin(start.theta)),
        xytext=(start.x, start.y),
        arrowprops={"arrowstyle": "-|>", "color": _START_COLOR, "lw": 1.4, "shrinkA": 0},
        zorder=6,
        gid="start-heading",
    )
    ax.plot([start.x], [start.y], **_START, zorder=6, gid="start")


def _legend_handles(
    scenario: Scenario, outcome: str, end_marker: str, footprints: bool
) -> list[Line2D]:
    """Proxy artists for the legend (markers read better than patch rectangles)."""
    from matplotlib.lines import Line2D  # noqa: PLC0415

    goal = f"goal (± {scenario.goal.tolerance:g} m)"
    handles = [
        Line2D([], [], **_PATH, label="path"),
        Line2D([], [], **_START, label="start"),
        Line2D([], [], **{**_GOAL, "ms": 12}, label=goal),
        Line2D([], [], marker=end_marker, **_END, label=f"end: {outcome}"),
    ]
    if scenario.obstacles:
        obstacle: dict[str, Any] = {"mfc": _OBSTACLE_FACE, "mec": _OBSTACLE_EDGE}
        inflated = f"obstacle + robot radius ({scenario.robot.radius:g} m)"
        handles += [
            Line2D([], [], marker="o", ms=10, ls="none", **obstacle, label="obstacle"),
            Line2D([], [], color=_OBSTACLE_EDGE, lw=0.7, ls=_DASHED, label=inflated),
        ]
    if footprints:
        footprint: dict[str, Any] = {"mfc": "none", "mec": _PATH_COLOR}
        handles.append(
            Line2D([], [], marker="o", ms=8, ls="none", **footprint, label="robot footprint")
        )
    return handles


def _draw_footprints(ax: Axes, poses: FloatArray, radius: float, count: int) -> None:
    """Robot discs with a heading tick (centre to rim along ``theta``) at ``count`` rows.

    Args:
        ax: the axes.
        poses: ``(x, y, theta)`` per row, shape ``(n, 3)``.
        radius: robot radius [m].
        count: number of footprints, spread evenly over the rows (first and last included).
    """
    if count == 0:
        return
    from matplotlib.collections import LineCollection, PatchCollection  # noqa: PLC0415
    from matplotlib.patches import Circle  # noqa: PLC0415

    x, y, theta = poses.T
    rows = np.unique(np.linspace(0, x.size - 1, count).round().astype(int))
    discs = [Circle((x[i], y[i]), radius) for i in rows]
    ax.add_collection(PatchCollection(discs, **_FOOTPRINT, zorder=5, gid="footprints"))
    ticks = np.stack(
        [
            np.column_stack([x[rows], y[rows]]),
            np.column_stack(
                [x[rows] + radius * np.cos(theta[rows]), y[rows] + radius * np.sin(theta[rows])]
            ),
        ],
        axis=1,
    )  # shape (k, 2 points, 2 coordinates)
    ax.add_collection(
        LineCollection(list(ticks), colors=_PATH_COLOR, lw=1.0, zorder=5, gid="headings")
    )
