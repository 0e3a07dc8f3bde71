"""The box around a scenario's start, goal and obstacles of every kind (issue 15).

:func:`shape_extent` is the one definition of how far walls, polygons and a map reach;
:func:`fuzzynav.viz.shapes.shape_bounds` (a figure's limits) and :func:`scene_box` (the
grid of :mod:`fuzzynav.worlds.grid_path`) both use it. A wall of thickness ``t`` is the
set of points within ``t / 2`` of its segment (:class:`fuzzynav.scenarios.model.Wall`), so
its box is the segment's widened by ``t / 2`` on every side.
"""

from __future__ import annotations

import numpy as np

from fuzzynav.scenarios.model import Scenario

__all__ = ["scene_box", "shape_extent"]


def shape_extent(scenario: Scenario) -> tuple[list[float], list[float]]:
    """x and y coordinates bounding the walls, polygons and the map (empty without any)."""
    xs: list[float] = []
    ys: list[float] = []
    for w in scenario.walls:
        h = 0.5 * w.thickness
        xs += [min(w.x0, w.x1) - h, max(w.x0, w.x1) + h]
        ys += [min(w.y0, w.y1) - h, max(w.y0, w.y1) + h]
    for poly in scenario.polygons:
        xs += [p[0] for p in poly.points]
        ys += [p[1] for p in poly.points]
    grid = scenario.grid_map
    if grid is not None:
        rows, cols = np.asarray(grid.occupied).shape
        xs += [grid.origin_x, grid.origin_x + cols * grid.resolution]
        ys += [grid.origin_y, grid.origin_y + rows * grid.resolution]
    return xs, ys


def scene_box(scenario: Scenario, *, margin: float = 0.0) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` [m] holding start, goal, circles, walls, polygons, map."""
    xs = [scenario.start.x, scenario.goal.x]
    ys = [scenario.start.y, scenario.goal.y]
    for c in scenario.obstacles:
        xs += [c.x - c.radius, c.x + c.radius]
        ys += [c.y - c.radius, c.y + c.radius]
    shape_xs, shape_ys = shape_extent(scenario)
    xs += shape_xs
    ys += shape_ys
    return min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin
