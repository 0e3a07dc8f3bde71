"""The Ackermann car's rectangular footprint: exact clearance to circular obstacles.

The body is the ``length`` x ``width`` rectangle centred ``offset`` ahead of the pose (the
middle of the rear axle) along the heading; for the Ackermann car ``offset = wheel_base /
2`` (centred midway between the axles). A circle of centre ``c`` and radius ``r`` is at
clearance ``sd(c) - r``, where ``sd`` is the rectangle's exact signed distance (in the body
frame ``q = (|u| - length/2, |w| - width/2)``: ``sd = |max(q, 0)| + min(max(q_x, q_y), 0)``,
negative inside). Collision is ``clearance < 0``, as for the disc (touching is not one).
Every other model's footprint is the disc of the robot radius (:class:`fuzzynav.world.World`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["rectangle_clearance", "rectangle_clearance_arrays", "rectangle_corners"]

FloatArray = NDArray[np.float64]


def rectangle_clearance(  # noqa: PLR0917  # pose, body, circles
    x: float,
    y: float,
    theta: float,
    offset: float,
    length: float,
    width: float,
    circles: tuple[tuple[float, float, float], ...],
) -> float:
    """Smallest gap [m] between the rectangle at pose ``(x, y, theta)`` and the circles.

    ``circles`` are ``(cx, cy, r)``; ``inf`` when there are none.
    """
    c, s = math.cos(theta), math.sin(theta)
    bx, by = x + offset * c, y + offset * s
    hl, hw = 0.5 * length, 0.5 * width
    gap = math.inf
    for cx, cy, r in circles:
        dx, dy = cx - bx, cy - by
        qx = abs(dx * c + dy * s) - hl
        qy = abs(-dx * s + dy * c) - hw
        outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
        gap = min(gap, outside + min(max(qx, qy), 0.0) - r)
    return gap


def rectangle_clearance_arrays(  # noqa: PLR0917
    x: FloatArray,
    y: FloatArray,
    theta: FloatArray,
    offset: FloatArray,
    length: FloatArray,
    width: FloatArray,
    circle_x: FloatArray,
    circle_y: FloatArray,
    circle_radius: FloatArray,
    mask: NDArray[np.bool_],
) -> FloatArray:
    """Row-wise :func:`rectangle_clearance`; circles ``(rows, m)`` with a ``mask``."""
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    bx = x[:, None] + offset[:, None] * c
    by = y[:, None] + offset[:, None] * s
    dx, dy = circle_x - bx, circle_y - by
    qx = np.abs(dx * c + dy * s) - 0.5 * length[:, None]
    qy = np.abs(-dx * s + dy * c) - 0.5 * width[:, None]
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    gap = outside + np.minimum(np.maximum(qx, qy), 0.0) - circle_radius
    gap = np.where(mask, gap, np.inf)
    if gap.shape[1] == 0:
        return np.full(x.shape[0], np.inf)
    return np.asarray(gap.min(axis=1), dtype=np.float64)


def rectangle_corners(  # noqa: PLR0917  # pose and body
    x: float, y: float, theta: float, offset: float, length: float, width: float
) -> ArrayLike:
    """The rectangle's four corners ``(4, 2)`` counter-clockwise (for drawing)."""
    c, s = math.cos(theta), math.sin(theta)
    bx, by = x + offset * c, y + offset * s
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=np.float64)
    local *= [0.5 * length, 0.5 * width]
    return np.column_stack(
        (bx + local[:, 0] * c - local[:, 1] * s, by + local[:, 0] * s + local[:, 1] * c)
    )
