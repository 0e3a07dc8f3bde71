"""The box around a scenario's start, goal and obstacles of every kind (issue 15)."""

from __future__ import annotations

import numpy as np

from fuzzynav.scenarios.model import Scenario

__all__ = ["scene_box"]


def scene_box(scenario: Scenario, *, margin: float = 0.0) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` [m] holding start, goal, circles, walls, polygons, map."""
    xs = [scenario.start.x, scenario.goal.x]
    ys = [scenario.start.y, scenario.goal.y]
    for c in scenario.obstacles:
        xs += [c.x - c.radius, c.x + c.radius]
        ys += [c.y - c.radius, c.y + c.radius]
    for w in scenario.walls:
        xs += [w.x0 - w.thickness, w.x1 + w.thickness, w.x0 + w.thickness, w.x1 - w.thickness]
        ys += [w.y0 - w.thickness, w.y1 + w.thickness, w.y0 + w.thickness, w.y1 - w.thickness]
    for poly in scenario.polygons:
        xs += [p[0] for p in poly.points]
        ys += [p[1] for p in poly.points]
    grid = scenario.grid_map
    if grid is not None:
        rows, cols = np.asarray(grid.occupied).shape
        xs += [grid.origin_x, grid.origin_x + cols * grid.resolution]
        ys += [grid.origin_y, grid.origin_y + rows * grid.resolution]
    return min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin
