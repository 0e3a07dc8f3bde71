"""A moving circle's centre at time ``t``, in closed form (docs/dynamic.md).

Constant velocity: ``c(t) = (x + vx t, y + vy t)``.

Waypoint loop: the closed polygon ``P_0 = (x, y), P_1 .. P_n = waypoints, P_0`` walked at
constant ``speed`` from ``P_0`` at ``t = 0``. With segment lengths ``l_i = |P_{i+1} - P_i|``,
cumulative lengths ``s_0 = 0, s_{i+1} = s_i + l_i`` and perimeter ``T = s_{n+1}``, the arc
length reached is ``s = (speed t) mod T`` and, on the segment ``i`` with
``s_i <= s < s_{i+1}``::

    c(t) = P_i + (s - s_i) (P_{i+1} - P_i) / l_i

The period is ``T / speed``; the path is continuous and ``speed``-Lipschitz.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["Loop", "loop_position", "waypoint_loop"]

FloatArray = NDArray[np.float64]


class Loop:
    """A waypoint loop prepared for evaluation.

    Attributes:
        vertices: ``(n + 2, 2)``: ``P_0 .. P_n, P_0`` [m].
        cumulative: ``(n + 2,)``: ``s_0 .. s_{n+1}`` [m] (the last is the perimeter).
        speed: [m/s].
    """

    __slots__ = ("cumulative", "speed", "vertices")

    def __init__(self, vertices: FloatArray, cumulative: FloatArray, speed: float) -> None:
        self.vertices = vertices
        self.cumulative = cumulative
        self.speed = speed

    @property
    def perimeter(self) -> float:
        return float(self.cumulative[-1])

    @property
    def period(self) -> float:
        """``T / speed`` [s]."""
        return self.perimeter / self.speed


def waypoint_loop(
    start: tuple[float, float], waypoints: Sequence[tuple[float, float]], speed: float
) -> Loop:
    """The loop ``start -> waypoints... -> start`` at ``speed`` (see the module docstring)."""
    pts = np.array([start, *waypoints, start], dtype=np.float64)
    lengths = np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1]))
    cumulative = np.concatenate(([0.0], np.cumsum(lengths)))
    return Loop(pts, cumulative, float(speed))


def loop_position(loop: Loop, t: float) -> tuple[float, float]:
    """The centre at time ``t`` [s] on ``loop`` (module docstring), as floats."""
    s = math.fmod(loop.speed * t, loop.perimeter)
    if s < 0.0:
        s += loop.perimeter
    cum = loop.cumulative
    i = int(np.searchsorted(cum, s, side="right")) - 1
    i = min(max(i, 0), cum.shape[0] - 2)
    p, q = loop.vertices[i], loop.vertices[i + 1]
    length = cum[i + 1] - cum[i]
    f = (s - cum[i]) / length
    return float(p[0] + f * (q[0] - p[0])), float(p[1] + f * (q[1] - p[1]))
