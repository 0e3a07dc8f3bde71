"""Slow, obvious twins of :mod:`fuzzynav.geometry`: plain loops, no shared code.

* Signed distance: walls and polygons by the distance to a fine sampling of their boundary
  (``spacing`` apart, so within ``spacing / 2`` of the exact value) and a winding-number
  inside test; a map by brute force over every cell: outside, the distance to the nearest
  occupied square; inside, minus the distance to the nearest free square (a ring of free
  squares surrounds the map).
* Ray casting: ray marching (sphere tracing) on that unsigned distance: step by the
  distance to the nearest surface until it is below ``eps``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

Point = tuple[float, float]


def _seg_dist(p: Point, a: Point, b: Point) -> float:
    ex, ey = b[0] - a[0], b[1] - a[1]
    L2 = ex * ex + ey * ey
    s = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / L2))
    return math.hypot(p[0] - a[0] - s * ex, p[1] - a[1] - s * ey)


def sampled_distance(p: Point, a: Point, b: Point, spacing: float) -> float:
    """Distance from ``p`` to points spaced at most ``spacing`` along the segment ``ab``."""
    n = max(1, math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / spacing))
    best = math.inf
    for k in range(n + 1):
        q = (a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n)
        best = min(best, math.hypot(p[0] - q[0], p[1] - q[1]))
    return best


def winding(p: Point, points: Sequence[Point]) -> float:
    """Sum of the angles the edges subtend at ``p`` / 2 pi (+-1 inside, 0 outside)."""
    total = 0.0
    n = len(points)
    for i in range(n):
        a = (points[i][0] - p[0], points[i][1] - p[1])
        b = (points[(i + 1) % n][0] - p[0], points[(i + 1) % n][1] - p[1])
        total += math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
    return total / (2 * math.pi)


def wall_sd(p: Point, a: Point, b: Point, thickness: float, spacing: float) -> float:
    return sampled_distance(p, a, b, spacing) - thickness / 2


def polygon_sd(p: Point, points: Sequence[Point], spacing: float) -> float:
    n = len(points)
    d = min(sampled_distance(p, points[i], points[(i + 1) % n], spacing) for i in range(n))
    return -d if abs(winding(p, points)) > 0.5 else d


def _box_dist(p: Point, x0: float, y0: float, x1: float, y1: float) -> float:
    dx = max(x0 - p[0], 0.0, p[0] - x1)
    dy = max(y0 - p[1], 0.0, p[1] - y1)
    return math.hypot(dx, dy)


def grid_sd(p: Point, occupied: Sequence[Sequence[bool]], res: float, origin: Point) -> float:
    """``occupied[j][i]``: row ``j`` from the bottom; cells beyond the map are free."""
    rows, cols = len(occupied), len(occupied[0])

    def occ(j: int, i: int) -> bool:
        return 0 <= j < rows and 0 <= i < cols and occupied[j][i]

    i = math.floor((p[0] - origin[0]) / res)
    j = math.floor((p[1] - origin[1]) / res)
    inside = occ(j, i)
    best = math.inf
    for jj in range(-1, rows + 1):
        for ii in range(-1, cols + 1):
            if occ(jj, ii) != inside:
                x0, y0 = origin[0] + ii * res, origin[1] + jj * res
                best = min(best, _box_dist(p, x0, y0, x0 + res, y0 + res))
    return -best if inside else best


def grid_unsigned(p: Point, occupied: Sequence[Sequence[bool]], res: float, origin: Point) -> float:
    """Distance to the union of occupied squares (0 inside)."""
    best = math.inf
    for j, row in enumerate(occupied):
        for i, cell in enumerate(row):
            if cell:
                x0, y0 = origin[0] + i * res, origin[1] + j * res
                best = min(best, _box_dist(p, x0, y0, x0 + res, y0 + res))
    return best


def march(
    distance: Callable[[Point], float],
    origin: Point,
    direction: Point,
    max_range: float,
    eps: float = 1e-9,
) -> float:
    """Sphere tracing: the first ``t`` where ``distance(origin + t u) < eps`` (inf if none)."""
    t = 0.0
    for _ in range(100_000):
        p = (origin[0] + t * direction[0], origin[1] + t * direction[1])
        d = distance(p)
        if d < eps:
            return t
        t += d
        if t > max_range:
            return math.inf
    return math.inf


def seg_unsigned(p: Point, a: Point, b: Point, half: float) -> float:
    return max(_seg_dist(p, a, b) - half, 0.0)
