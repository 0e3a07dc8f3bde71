"""The static world: obstacles as arrays, signed distances and collisions (SPEC section 2).

Geometry is kept per obstacle kind: each kind has one signed-distance function
(``_circle_signed_distance`` today; walls and polygons later) and :meth:`World.signed_distance`
concatenates their results in a fixed order (all circles first, in the scenario's order).
The signed distance from a point to an obstacle is the distance to its surface, negative
inside.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.geometry import Shapes
from fuzzynav.scenarios.model import Circle, Scenario

__all__ = ["World"]

FloatArray = NDArray[np.float64]

# Up to this many obstacles a plain-float loop beats numpy's per-call overhead.
_SCALAR_PATH_MAX = 16


def _readonly(values: Iterable[float], what: str) -> FloatArray:
    arr = np.array(list(values), dtype=np.float64)
    if not np.isfinite(arr).all():
        raise InputValueError(f"World: expected finite {what}, got {arr.tolist()!r}")
    arr.setflags(write=False)
    return arr


def _circle_signed_distance(
    px: FloatArray, py: FloatArray, cx: FloatArray, cy: FloatArray, r: FloatArray
) -> FloatArray:
    """Signed distance from points to circles: ``|p - c| - r`` [m].

    Args:
        px, py: point coordinates, shape ``S`` (any).
        cx, cy, r: circle centres and radii, shape ``(n,)``.

    Returns:
        Shape ``S + (n,)``.
    """
    return np.hypot(px[..., None] - cx, py[..., None] - cy) - r


@dataclass(frozen=True, slots=True, eq=False)
class World:
    """Obstacles as read-only arrays.

    Attributes:
        circle_x, circle_y: circle centres [m], shape ``(n,)``.
        circle_radius: radii [m], shape ``(n,)``, each ``> 0``.
        shapes: walls, polygons and a map (:class:`fuzzynav.geometry.Shapes`), or ``None``;
            their signed distances follow the circles' (walls, polygons, map).
    """

    circle_x: FloatArray
    circle_y: FloatArray
    circle_radius: FloatArray
    _circles: tuple[tuple[float, float, float], ...] = field(init=False, repr=False)
    shapes: Shapes | None = None

    def __post_init__(self) -> None:
        # The same circles as plain floats, for the scalar fast path.
        circles = zip(
            np.asarray(self.circle_x, dtype=np.float64).tolist(),
            np.asarray(self.circle_y, dtype=np.float64).tolist(),
            np.asarray(self.circle_radius, dtype=np.float64).tolist(),
            strict=True,
        )
        object.__setattr__(self, "_circles", tuple(circles))

    @classmethod
    def from_circles(cls, circles: Iterable[Circle]) -> World:
        """Build a world from :class:`~fuzzynav.scenarios.model.Circle` values.

        Raises:
            InputValueError: a coordinate is not finite or a radius is not ``> 0``.
        """
        circles = tuple(circles)
        radius = _readonly((c.radius for c in circles), "circle radii")
        if (radius <= 0.0).any():
            raise InputValueError(f"World: expected circle radii > 0, got {radius.tolist()!r}")
        return cls(
            _readonly((c.x for c in circles), "circle x"),
            _readonly((c.y for c in circles), "circle y"),
            radius,
        )

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> World:
        """The world of a scenario (its obstacles)."""
        world = cls.from_circles(scenario.obstacles)
        shapes = Shapes.from_scenario(scenario)
        if shapes is None:
            return world
        return cls(world.circle_x, world.circle_y, world.circle_radius, shapes)

    @property
    def n_obstacles(self) -> int:
        """Number of obstacles of all kinds."""
        extra = self.shapes.n_entries if self.shapes is not None else 0
        return int(self.circle_x.shape[0]) + extra

    def signed_distance(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """Signed distance from points to every obstacle's surface [m] (negative inside).

        Args:
            x, y: point coordinates [m], scalars or arrays of one shape ``S``.

        Returns:
            Shape ``S + (n_obstacles,)``; obstacles ordered circles first, as given.
        """
        px = np.asarray(x, dtype=np.float64)
        py = np.asarray(y, dtype=np.float64)
        d = _circle_signed_distance(px, py, self.circle_x, self.circle_y, self.circle_radius)
        if self.shapes is not None:
            d = np.concatenate((d, self.shapes.signed_distance(px, py)), axis=-1)
        return d

    def clearance(self, x: ArrayLike, y: ArrayLike, robot_radius: float) -> FloatArray:
        """Gap between the robot's disc and the nearest obstacle surface [m].

        ``min_i signed_distance_i - robot_radius``; negative when overlapping, ``inf`` in
        a world without obstacles.

        Args:
            x, y: robot centre [m], scalars or arrays of shape ``S``.
            robot_radius: [m].

        Returns:
            Shape ``S`` (a 0-d array for scalar input).
        """
        d = self.signed_distance(x, y)
        if d.shape[-1] == 0:
            return np.full(d.shape[:-1], np.inf)
        return np.asarray(d.min(axis=-1) - robot_radius, dtype=np.float64)

    def point_clearance(self, x: float, y: float, robot_radius: float) -> float:
        """:meth:`clearance` for one robot position given as floats (the simulator's hot path).

        Returns:
            ``min_i signed_distance_i - robot_radius`` [m]; ``inf`` without obstacles.
        """
        if self.shapes is not None:
            gap = self._circle_point_clearance(x, y, robot_radius)
            return min(gap, self.shapes.min_signed_distance(x, y) - robot_radius)
        return self._circle_point_clearance(x, y, robot_radius)

    def _circle_point_clearance(self, x: float, y: float, robot_radius: float) -> float:
        n = self.circle_x.shape[0]
        if n == 0:
            return math.inf
        if n <= _SCALAR_PATH_MAX:
            hypot = math.hypot
            gap = math.inf
            for cx, cy, r in self._circles:
                gap = min(gap, hypot(cx - x, cy - y) - r)
            return gap - robot_radius
        dist = np.hypot(self.circle_x - x, self.circle_y - y)
        dist -= self.circle_radius
        return float(dist.min()) - robot_radius

    def collides(self, x: ArrayLike, y: ArrayLike, robot_radius: float) -> NDArray[np.bool_]:
        """Whether the robot's disc overlaps any obstacle: ``d_o < r_o + r_robot``.

        Touching (zero gap) is not a collision.

        Returns:
            Booleans of shape ``S`` (a 0-d array for scalar input).
        """
        d = self.signed_distance(x, y)
        return np.asarray((d < robot_radius).any(axis=-1))
