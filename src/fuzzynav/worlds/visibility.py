"""Walls and polygons for the exact shortest path (:mod:`fuzzynav.worlds.shortest_path`).

An obstacle here is a *core* (a closed polygon, filled, or an open polyline such as a
wall's segment) inflated by ``R`` (the robot radius, plus half the thickness for a wall):
the set of points closer than ``R`` to the core. Its boundary is made of straight pieces
(the core's edges offset by ``R``) and arcs of radius ``R`` round the core's vertices. A
shortest path bends only on those arcs (a straight offset edge is the common outer tangent
of its two end circles), so the tangent graph of the vertex discs of radius ``R``, with
every segment and arc checked against the cores (distance ``>= R``) and the arcs cut where
their circles cross an offset edge, is exact (:func:`fuzzynav.worlds.shortest_path.shortest_path`'s
``shapes``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynav.scenarios.model import Scenario

__all__ = ["Shape", "scenario_shapes"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Shape:
    """A core ``points`` ``(n, 2)`` (a filled polygon when ``closed``) inflated by ``R``."""

    points: FloatArray
    closed: bool
    inflate: float

    def edges(self) -> list[tuple[float, float, float, float]]:
        p = self.points.tolist()
        pairs = list(itertools.pairwise(p))
        if self.closed:
            pairs.append((p[-1], p[0]))
        return [(a[0], a[1], b[0], b[1]) for a, b in pairs]

    def inside(self, x: float, y: float) -> bool:
        """Whether ``(x, y)`` lies in the filled core (closed shapes only; even-odd rule)."""
        if not self.closed:
            return False
        hit = False
        for ax, ay, bx, by in self.edges():
            if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
                hit = not hit
        return hit

    def distance(self, x: float, y: float) -> float:
        """Distance from ``(x, y)`` to the core (0 inside)."""
        if self.inside(x, y):
            return 0.0
        return min(_point_segment(x, y, *e) for e in self.edges())

    def segment_distance(self, x0: float, y0: float, x1: float, y1: float) -> float:
        """Distance from the segment ``(x0, y0) -> (x1, y1)`` to the core (0 if it meets it)."""
        if self.inside(x0, y0) or self.inside(x1, y1):
            return 0.0
        best = math.inf
        for e in self.edges():
            if _cross(x0, y0, x1, y1, *e):
                return 0.0
            best = min(
                best,
                _point_segment(x0, y0, *e),
                _point_segment(x1, y1, *e),
                _point_segment(e[0], e[1], x0, y0, x1, y1),
                _point_segment(e[2], e[3], x0, y0, x1, y1),
            )
        return best

    def barriers(self, cx: float, cy: float, rad: float) -> list[float]:
        """Angles where the circle ``(cx, cy, rad)`` crosses an edge offset by ``R`` (each side)."""
        out: list[float] = []
        r = self.inflate
        for ax, ay, bx, by in self.edges():
            length = math.hypot(bx - ax, by - ay)
            if length == 0.0:
                continue
            nx, ny = -(by - ay) / length * r, (bx - ax) / length * r
            for s in (1.0, -1.0):
                out += _circle_segment(
                    cx, cy, rad, ax + s * nx, ay + s * ny, bx + s * nx, by + s * ny
                )
        return out


def _point_segment(  # noqa: PLR0917
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> float:
    dx, dy = bx - ax, by - ay
    den = dx * dx + dy * dy
    t = 0.0 if den == 0.0 else min(max(((px - ax) * dx + (py - ay) * dy) / den, 0.0), 1.0)
    return math.hypot(ax + t * dx - px, ay + t * dy - py)


def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:  # noqa: PLR0917
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def _cross(  # noqa: PLR0917
    ax: float, ay: float, bx: float, by: float, cx: float, cy: float, dx: float, dy: float
) -> bool:
    """Whether the segments ``ab`` and ``cd`` properly cross (touching is not crossing)."""
    d1 = _orient(cx, cy, dx, dy, ax, ay)
    d2 = _orient(cx, cy, dx, dy, bx, by)
    d3 = _orient(ax, ay, bx, by, cx, cy)
    d4 = _orient(ax, ay, bx, by, dx, dy)
    return d1 * d2 < 0.0 and d3 * d4 < 0.0


def _circle_segment(  # noqa: PLR0917
    cx: float, cy: float, rad: float, ax: float, ay: float, bx: float, by: float
) -> list[float]:
    """Angles (around the centre) where the circle meets the segment ``ab``."""
    dx, dy = bx - ax, by - ay
    fx, fy = ax - cx, ay - cy
    a = dx * dx + dy * dy
    b = 2.0 * (fx * dx + fy * dy)
    c = fx * fx + fy * fy - rad * rad
    disc = b * b - 4.0 * a * c
    if a == 0.0 or disc < 0.0:
        return []
    root = math.sqrt(disc)
    if root <= 1e-9 * math.sqrt(a) * rad:  # touching, not crossing: nothing changes there
        return []
    out = []
    for t in ((-b - root) / (2.0 * a), (-b + root) / (2.0 * a)):
        if 0.0 <= t <= 1.0:
            out.append(math.atan2(fy + t * dy, fx + t * dx))
    return out


def scenario_shapes(scenario: Scenario) -> list[Shape]:
    """The scenario's walls and polygons inflated by the robot radius."""
    rr = float(scenario.robot.radius)
    shapes: list[Shape] = []
    for w in scenario.walls:
        pts = np.array([[w.x0, w.y0], [w.x1, w.y1]], dtype=np.float64)
        shapes.append(Shape(pts, False, float(w.thickness) / 2.0 + rr))
    for p in scenario.polygons:
        shapes.append(Shape(np.array(p.points, dtype=np.float64), True, rr))
    return shapes


def vertex_discs(shapes: Sequence[Shape]) -> tuple[FloatArray, FloatArray]:
    """Every core vertex as a disc of its shape's ``R``: centres ``(n, 2)``, radii ``(n,)``."""
    centres = [pt for s in shapes for pt in s.points.tolist()]
    radii = [s.inflate for s in shapes for _ in range(s.points.shape[0])]
    return np.array(centres, dtype=np.float64).reshape(-1, 2), np.array(radii, dtype=np.float64)
