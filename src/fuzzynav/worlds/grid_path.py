"""A grid shortest path for worlds with walls, polygons or a map (issue 15; docs/worlds.md).

The exact visibility graph of :mod:`fuzzynav.worlds.shortest_path` knows discs only. For
worlds with other obstacles the reference is a grid path: the plane around the start, the
goal and every obstacle (a margin of 0.5 m) is cut into square cells of side ``h``
(default ``min(0.025, r_robot / 2)`` m); a cell is free when its centre has clearance
``>= 0`` (:meth:`fuzzynav.world.World.clearance`: every obstacle inflated by the robot
radius); Dijkstra runs over moves to the 16 neighbours ``(+-1, 0)``, ``(0, +-1)``,
``(+-1, +-1)``, ``(+-1, +-2)``, ``(+-2, +-1)`` (a knight's move also needs the two cells it
crosses free), from the start's cell to any cell whose centre lies within the goal's
tolerance. The length is that of the polyline start, cell centres, last centre (the start
and the goal's disc are joined to their cells' centres).

Error: 16 move directions lie at most 13.3 degrees from any direction, so a straight
stretch is overestimated by at most ``1 / cos(13.3 deg) - 1 = 2.8 %`` and a path hugging a
boundary may cut it by up to a cell; the tests compare it with the exact disc path. Cost:
pure-Python Dijkstra, about a second for 30,000 cells.
"""

from __future__ import annotations

import heapq
import itertools
import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from fuzzynav.scenarios.model import GridMap, Scenario
from fuzzynav.world import World
from fuzzynav.worlds.shape_bounds import scene_box
from fuzzynav.worlds.shortest_path import Segment, ShortestPath

__all__ = ["free_cells", "grid_shortest_path", "map_clear"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_MOVES = (
    (1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1),
    (1, 2), (2, 1), (-1, 2), (-2, 1), (1, -2), (2, -1), (-1, -2), (-2, -1),
)  # fmt: skip


def map_clear(grid: GridMap, px: FloatArray, py: FloatArray, rr: float) -> BoolArray:
    """Whether each point is at least ``rr`` from every occupied cell of ``grid``.

    The same decision as ``Shapes.signed_distance(...) >= rr`` for the map's entry (the
    distance to the occupied cells' boundary), but local: only the cells within
    ``ceil(rr / res)`` of the point's cell can be nearer than ``rr``, so the exact distance
    to each of those squares is taken, instead of to every boundary run.
    """
    occ = np.asarray(grid.occupied, dtype=bool)
    res = float(grid.resolution)
    rows, cols = occ.shape
    fx = (px - grid.origin_x) / res
    fy = (py - grid.origin_y) / res
    ci = np.floor(fx).astype(np.intp)
    cj = np.floor(fy).astype(np.intp)
    k = math.ceil(rr / res)
    ok = np.ones(px.shape, dtype=bool)
    for dj in range(-k, k + 1):
        for di in range(-k, k + 1):
            i, j = ci + di, cj + dj
            inside = (i >= 0) & (i < cols) & (j >= 0) & (j < rows)
            hit = inside & occ[np.where(inside, j, 0), np.where(inside, i, 0)]
            # Distance from the point to the square [i, i + 1] x [j, j + 1] (cell units).
            gx = np.maximum(np.maximum(i - fx, fx - (i + 1)), 0.0)
            gy = np.maximum(np.maximum(j - fy, fy - (j + 1)), 0.0)
            ok &= ~(hit & (np.hypot(gx, gy) * res < rr))
    return ok


def free_cells(scenario: Scenario, xs: FloatArray, ys: FloatArray, rr: float) -> BoolArray:
    """``free[j, i]``: the point ``(xs[i], ys[j])`` has clearance ``>= 0`` for radius ``rr``.

    Circles, walls and polygons through :meth:`fuzzynav.world.World.clearance`; a map
    through :func:`map_clear` (the same decision, without the distance to every run).
    """
    grid = scenario.grid_map
    world = World.from_scenario(replace(scenario, grid_map=None))
    free = np.zeros((ys.shape[0], xs.shape[0]), dtype=bool)
    for j, y in enumerate(ys.tolist()):
        free[j] = world.clearance(xs, np.full(xs.shape[0], y), rr) >= 0.0
    if grid is not None:
        gx, gy = np.meshgrid(xs, ys)
        free &= map_clear(grid, gx, gy, rr)
    return free


def grid_shortest_path(scenario: Scenario, resolution: float | None = None) -> ShortestPath:
    """The robot centre's grid shortest path to the goal's tolerance disc (module docstring).

    Returns:
        A :class:`ShortestPath` of straight segments; ``length = inf`` when unreachable.
    """
    rr = float(scenario.robot.radius)
    h = float(resolution) if resolution is not None else min(0.025, rr / 2 if rr > 0 else 0.025)
    x0, x1, y0, y1 = scene_box(scenario, margin=0.5)
    cols = max(1, math.ceil((x1 - x0) / h))
    rows = max(1, math.ceil((y1 - y0) / h))
    xs = np.asarray(x0 + (np.arange(cols) + 0.5) * h, dtype=np.float64)
    ys = np.asarray(y0 + (np.arange(rows) + 0.5) * h, dtype=np.float64)
    free = free_cells(scenario, xs, ys, rr)
    sx, sy = float(scenario.start.x), float(scenario.start.y)
    gx, gy, tol = float(scenario.goal.x), float(scenario.goal.y), float(scenario.goal.tolerance)
    start = (min(int((sy - y0) / h), rows - 1), min(int((sx - x0) / h), cols - 1))
    if not free[start]:
        return ShortestPath(math.inf, ())
    dist = {start: math.hypot(xs[start[1]] - sx, y0 + (start[0] + 0.5) * h - sy)}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    heap = [(dist[start], start)]
    done: set[tuple[int, int]] = set()
    end = None
    while heap:
        d, node = heapq.heappop(heap)
        if node in done:
            continue
        done.add(node)
        j, i = node
        cx, cy = x0 + (i + 0.5) * h, y0 + (j + 0.5) * h
        if math.hypot(cx - gx, cy - gy) <= tol:
            end = node
            break
        for di, dj in _MOVES:
            jj, ii = j + dj, i + di
            if not (0 <= jj < rows and 0 <= ii < cols) or not free[jj, ii]:
                continue
            if abs(di) + abs(dj) == 3:  # a knight's move crosses two cells
                if abs(dj) == 2:
                    sj = dj // 2
                    crossed = free[j + sj, i] and free[j + sj, ii]
                else:
                    si = di // 2
                    crossed = free[j, i + si] and free[jj, i + si]
                if not crossed:
                    continue
            elif abs(di) + abs(dj) == 2 and not (free[j, ii] and free[jj, i]):
                continue  # no corner cutting
            nd = d + h * math.hypot(di, dj)
            if nd < dist.get((jj, ii), math.inf):
                dist[(jj, ii)] = nd
                parent[(jj, ii)] = node
                heapq.heappush(heap, (nd, (jj, ii)))
    if end is None:
        return ShortestPath(math.inf, ())
    cells = [end]
    while cells[-1] in parent:
        cells.append(parent[cells[-1]])
    cells.reverse()
    points = [(sx, sy)] + [(x0 + (i + 0.5) * h, y0 + (j + 0.5) * h) for j, i in cells]
    pieces = tuple(Segment(a[0], a[1], b[0], b[1]) for a, b in itertools.pairwise(points) if a != b)
    return ShortestPath(float(sum(p.length for p in pieces)), pieces)
