"""BARN's five difficulty measures, for a world of any kind (issue 15; docs/worlds.md).

Perille et al. (2020), "Benchmarking Metric Ground Navigation" (the BARN data set), rate a
world by five measures averaged along its shortest path; BARN computes them on an
occupancy grid, cell by cell. Here they are computed in the plane, the same way for every
world family (circles, walls, polygons, maps), on points ``p_k`` sampled every
:data:`STEP` along the shortest path ``P`` of the robot's centre, with exact ray casts
against every obstacle (circles in closed form, :meth:`fuzzynav.geometry.Shapes.cast` for
the rest) and rays capped at :data:`RANGE`:

* ``closest_obstacle`` [m]: the mean over ``p_k`` of the distance from ``p_k`` to the
  nearest obstacle surface (the robot's centre, obstacles not inflated).
* ``visibility`` [m]: the mean over ``p_k`` of the mean length of :data:`RAYS` rays from
  ``p_k`` (every 22.5 degrees), each capped at :data:`RANGE` (BARN: 8 rays to the map's
  edge).
* ``dispersion``: the mean over ``p_k`` of the number of changes between "hits within
  :data:`DISPERSION_RADIUS`" and "does not" going once round the :data:`RAYS` rays
  (BARN's 16 directions within 3 cells).
* ``characteristic_dimension`` [m]: the mean over ``p_k`` of the shortest free chord
  through ``p_k`` along the four axes 0, 45, 90 and 135 degrees (the two opposite rays
  added; BARN's four axes).
* ``tortuosity``: the path's length over the distance between its ends (BARN's arc-chord
  ratio).

:func:`chord_gap` is the families' ``narrowest_gap`` (circle worlds keep their gates,
:mod:`fuzzynav.worlds.difficulty`): the shortest chord through any ``p_k`` along
:data:`RAYS` / 2 axes, a passage's width as the path crosses it (overestimated by at most
``1 / cos(11.25 deg) - 1 = 2 %``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynav.world import World
from fuzzynav.worlds.shortest_path import ShortestPath

__all__ = [
    "DISPERSION_RADIUS",
    "MEASURE_COLUMNS",
    "RANGE",
    "RAYS",
    "STEP",
    "Measures",
    "chord_gap",
    "measure_world",
    "path_samples",
    "ray_lengths",
]

FloatArray = NDArray[np.float64]

STEP = 0.05
"""[m] spacing of the samples along the path."""
RAYS = 16
"""Rays cast from each sample (every ``2 pi / RAYS``)."""
RANGE = 4.0
"""[m] a ray's length is capped here (the lidar's range; circle worlds have no walls)."""
DISPERSION_RADIUS = 0.5
"""[m] dispersion's radius (about BARN's 3 cells in the robot's diameters)."""

MEASURE_COLUMNS = (
    "closest_obstacle",
    "visibility",
    "dispersion",
    "characteristic_dimension",
    "tortuosity",
)
"""The index's columns of :class:`Measures`, in order."""


@dataclass(frozen=True, slots=True)
class Measures:
    """BARN's five measures of a world (module docstring); ``nan`` without a path."""

    closest_obstacle: float
    visibility: float
    dispersion: float
    characteristic_dimension: float
    tortuosity: float

    def as_dict(self) -> dict[str, float]:
        """``{column: value}`` in :data:`MEASURE_COLUMNS` order."""
        return {name: float(getattr(self, name)) for name in MEASURE_COLUMNS}


def path_samples(path: ShortestPath, step: float = STEP) -> FloatArray:
    """Points every ``<= step`` along ``path`` (both ends included), shape ``(k, 2)``."""
    poly = path.polyline()
    if poly.shape[0] < 2:
        return poly
    out = [poly[:1]]
    for a, b in itertools.pairwise(poly):
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / step))
        t = (np.arange(1, n + 1) / n)[:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def _directions(rays: int = RAYS) -> FloatArray:
    angles = 2.0 * math.pi * np.arange(rays) / rays
    return np.column_stack((np.cos(angles), np.sin(angles)))


def ray_lengths(world: World, x: float, y: float, directions: FloatArray) -> FloatArray:
    """Distance along each unit direction from ``(x, y)`` to the first surface, capped at RANGE."""
    best = np.full(directions.shape[0], RANGE)
    if world.circle_x.shape[0]:
        cx = world.circle_x - x
        cy = world.circle_y - y
        r = world.circle_radius
        proj = directions[:, 0:1] * cx + directions[:, 1:2] * cy
        h = cx * cx + cy * cy - r * r
        with np.errstate(invalid="ignore", divide="ignore"):
            t = h / (proj + np.sqrt(proj * proj - h))
        t = np.where((h <= 0.0), 0.0, np.where(t >= 0.0, t, np.inf))
        best = np.minimum(best, t.min(axis=1))
    if world.shapes is not None:
        best = np.minimum(best, world.shapes.cast(x, y, directions, RANGE))
    return np.asarray(best, dtype=np.float64)


def _changes(hits: NDArray[np.bool_]) -> int:
    return int(np.count_nonzero(hits != np.roll(hits, 1)))


def measure_world(world: World, path: ShortestPath) -> Measures:
    """BARN's five measures of ``world`` along ``path`` (module docstring)."""
    if not path.exists or not path.pieces:
        nan = math.nan
        return Measures(nan, nan, nan, nan, nan)
    pts = path_samples(path)
    dirs = _directions()
    half = RAYS // 2
    axes = np.arange(4) * (RAYS // 8)  # 0, 45, 90 and 135 degrees
    closest, vis, disp, char = [], [], [], []
    d = world.signed_distance(pts[:, 0], pts[:, 1])
    nearest = d.min(axis=1) if d.shape[1] else np.full(pts.shape[0], RANGE)
    for (x, y), near in zip(pts.tolist(), nearest.tolist(), strict=True):
        rays = ray_lengths(world, x, y, dirs)
        closest.append(min(near, RANGE))
        vis.append(float(rays.mean()))
        disp.append(_changes(rays <= DISPERSION_RADIUS))
        chords = rays[:half] + rays[half:]
        char.append(float(chords[axes].min()))
    chord = math.hypot(*(pts[-1] - pts[0]))
    return Measures(
        closest_obstacle=float(np.mean(closest)),
        visibility=float(np.mean(vis)),
        dispersion=float(np.mean(disp)),
        characteristic_dimension=float(np.mean(char)),
        tortuosity=path.length / chord if chord > 0.0 else 1.0,
    )


def chord_gap(world: World, path: ShortestPath, cap: float) -> float:
    """The shortest chord through a path sample along RAYS / 2 axes [m], at most ``cap``."""
    if not path.exists or not path.pieces:
        return math.nan
    dirs = _directions()
    half = RAYS // 2
    best = cap
    for x, y in path_samples(path).tolist():
        rays = ray_lengths(world, x, y, dirs)
        best = min(best, float((rays[:half] + rays[half:]).min()))
    return best
