"""Difficulty measures of a world (SPEC section 11).

For a field ``W x H`` with circular obstacles ``(c_i, r_i)`` (real radii, not inflated) and
the shortest path ``P`` of the robot's centre (:mod:`fuzzynav.worlds.shortest_path`):

* ``density = sum_i pi r_i^2 / (W H)``: the area fraction (the generator's circles lie
  inside the field and do not overlap, so this is exact).
* ``narrowest_gap`` [m]: the smallest free gap that ``P`` passes through. Every pair of
  neighbouring obstacles, the four walls counting as obstacles, has a *gate*: the shortest
  segment between their surfaces (circle-circle: along the line of centres, length
  ``|c_i - c_j| - r_i - r_j``; circle-wall: perpendicular to the wall, length the
  circle's distance to it). A pair is neighbouring when its gate meets no third obstacle.
  ``P`` passes between a pair when it crosses its gate; ``narrowest_gap`` is the smallest
  gate length crossed, and ``min(W, H)`` (the walls' separation) when ``P`` crosses none.
  The robot fits through a gate when it is longer than its diameter ``2 r_robot``; the
  generator's worlds have ``narrowest_gap > 2 r_robot`` by construction.
* ``path_ratio = shortest path length / |goal - start|`` (``>= 1``).

The benchmark's reference ``L_opt`` (:func:`optimal_path`, SPEC 11 version 2) is another
path: from the start to the goal's *tolerance disc* (where an episode ends ``reached``), in
the unbounded plane (the simulator has no walls), around the obstacles inflated by the
robot radius. So no episode that arrives can be shorter (up to the sampling bound stated
in ``docs/bench.md``).

The crossing test samples ``P``'s arcs every 2 degrees; the chords stay outside the real
obstacles (they cut at most ``R (1 - cos 1 deg) < 0.1 mm`` into the inflated discs), and
gates end on the real surfaces, so the sampling cannot change which gates are crossed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.geometry import has_shapes
from fuzzynav.scenarios.model import Scenario
from fuzzynav.worlds.shortest_path import Box, ShortestPath, shortest_path_to_disc

__all__ = ["DIFFICULTY_COLUMNS", "Difficulty", "density", "gates", "narrowest_gap", "optimal_path"]

FloatArray = NDArray[np.float64]

DIFFICULTY_COLUMNS = ("density", "narrowest_gap", "shortest_ratio")
"""The bench's difficulty columns (``shortest_ratio`` = :attr:`Difficulty.path_ratio`)."""


@dataclass(frozen=True, slots=True)
class Difficulty:
    """How hard a world is (see the module docstring for the definitions).

    Attributes:
        density: obstacle area fraction [-].
        narrowest_gap: [m].
        shortest_path: length of the robot centre's shortest path [m].
        straight_line: ``|goal - start|`` [m].
    """

    density: float
    narrowest_gap: float
    shortest_path: float
    straight_line: float

    @property
    def path_ratio(self) -> float:
        """Shortest path over straight line [-]."""
        return self.shortest_path / self.straight_line


def density(radii: FloatArray, box: Box) -> float:
    """Obstacle area fraction ``sum pi r^2 / area(box)``."""
    area = (box.x_max - box.x_min) * (box.y_max - box.y_min)
    return float(math.pi * np.sum(np.square(radii)) / area)


def gates(centres: FloatArray, radii: FloatArray, box: Box) -> tuple[FloatArray, FloatArray]:
    """The gates of neighbouring obstacle pairs (walls included).

    Args:
        centres: shape ``(n, 2)`` [m]; radii: shape ``(n,)`` [m] (real, not inflated).
        box: the field; its edges are the walls.

    Returns:
        ``(segments, lengths)``: shape ``(g, 2, 2)`` (end points) and ``(g,)`` [m].
    """
    segs: list[tuple[tuple[float, float], tuple[float, float]]] = []
    n = centres.shape[0]
    pts = centres.tolist()
    rad = radii.tolist()
    for i in range(n):
        (xi, yi), ri = pts[i], rad[i]
        for j in range(i + 1, n):
            (xj, yj), rj = pts[j], rad[j]
            d = math.hypot(xj - xi, yj - yi)
            ux, uy = (xj - xi) / d, (yj - yi) / d
            segs.append(((xi + ri * ux, yi + ri * uy), (xj - rj * ux, yj - rj * uy)))
        segs.append(((xi - ri, yi), (box.x_min, yi)))
        segs.append(((xi + ri, yi), (box.x_max, yi)))
        segs.append(((xi, yi - ri), (xi, box.y_min)))
        segs.append(((xi, yi + ri), (xi, box.y_max)))
    if not segs:
        return np.zeros((0, 2, 2)), np.zeros(0)
    arr = np.array(segs, dtype=np.float64)
    # Neighbouring: the gate meets no other obstacle (its own two end on their surfaces).
    a, b = arr[:, 0], arr[:, 1]
    ab = b - a
    ac = centres[None, :, :] - a[:, None, :]
    den = np.maximum(np.einsum("ki,ki->k", ab, ab), 1e-300)
    t = np.clip(np.einsum("kni,ki->kn", ac, ab) / den[:, None], 0.0, 1.0)
    near = a[:, None, :] + t[..., None] * ab[:, None, :] - centres[None, :, :]
    dist = np.hypot(near[..., 0], near[..., 1])
    blocked = (dist < radii * (1.0 - 1e-9)).any(axis=1)
    keep = ~blocked
    lengths = np.hypot(ab[:, 0], ab[:, 1])
    return arr[keep], lengths[keep]


def _crossings(path: FloatArray, segments: FloatArray) -> NDArray[np.bool_]:
    """Whether the polyline ``path`` ``(k, 2)`` properly crosses each segment ``(g, 2, 2)``."""
    if path.shape[0] < 2 or segments.shape[0] == 0:
        return np.zeros(segments.shape[0], dtype=bool)
    p, q = path[:-1, None, :], path[1:, None, :]
    a, b = segments[None, :, 0, :], segments[None, :, 1, :]

    def orient(o: FloatArray, u: FloatArray, w: FloatArray) -> FloatArray:
        return np.asarray(
            (u[..., 0] - o[..., 0]) * (w[..., 1] - o[..., 1])
            - (u[..., 1] - o[..., 1]) * (w[..., 0] - o[..., 0])
        )

    d1, d2 = orient(a, b, p), orient(a, b, q)
    d3, d4 = orient(p, q, a), orient(p, q, b)
    cross = (d1 * d2 < 0.0) & (d3 * d4 < 0.0)
    return np.asarray(cross.any(axis=0))


def narrowest_gap(path: ShortestPath, centres: FloatArray, radii: FloatArray, box: Box) -> float:
    """The narrowest gate the path crosses [m] (module docstring); ``nan`` without a path."""
    if not path.exists:
        return math.nan
    segments, lengths = gates(centres, radii, box)
    crossed = _crossings(path.polyline(), segments)
    cap = min(box.x_max - box.x_min, box.y_max - box.y_min)
    return float(min(cap, float(lengths[crossed].min()))) if crossed.any() else cap


def optimal_path(scenario: Scenario) -> ShortestPath:
    """``L_opt``'s path: the robot centre's shortest path to the goal's tolerance disc.

    Obstacles are inflated by the robot radius; there are no walls (the simulator has
    none). Raises :class:`~fuzzynav.errors.InputValueError` when an inflated obstacle meets
    the tolerance disc (never in a generated world: obstacles keep ``clearance`` from the
    goal).
    """
    rr = float(scenario.robot.radius)
    if has_shapes(scenario):  # walls and polygons: exact; a map: the grid reference (issue 15)
        from fuzzynav.worlds.grid_path import grid_shortest_path  # noqa: PLC0415
        from fuzzynav.worlds.visibility import scenario_shapes  # noqa: PLC0415

        if scenario.grid_map is not None or rr <= 0.0:
            return grid_shortest_path(scenario)
        centres = np.array([(c.x, c.y) for c in scenario.obstacles], dtype=np.float64)
        try:
            return shortest_path_to_disc(
                (scenario.start.x, scenario.start.y),
                (scenario.goal.x, scenario.goal.y),
                float(scenario.goal.tolerance),
                centres.reshape(-1, 2),
                np.array([c.radius + rr for c in scenario.obstacles], dtype=np.float64),
                shapes=scenario_shapes(scenario),
            )
        except InputValueError:  # a shape meets the goal disc: no exact claim there
            return grid_shortest_path(scenario)
    centres = np.array([(c.x, c.y) for c in scenario.obstacles], dtype=np.float64).reshape(-1, 2)
    radii = np.array([c.radius + rr for c in scenario.obstacles], dtype=np.float64)
    return shortest_path_to_disc(
        (scenario.start.x, scenario.start.y),
        (scenario.goal.x, scenario.goal.y),
        float(scenario.goal.tolerance),
        centres,
        radii,
    )
