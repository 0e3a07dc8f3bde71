"""Slow, obvious moving-obstacle paths: walk the loop segment by segment."""

from __future__ import annotations

import math
from collections.abc import Sequence


def loop_position(
    start: tuple[float, float], waypoints: Sequence[tuple[float, float]], speed: float, t: float
) -> tuple[float, float]:
    """The centre after travelling ``speed * t`` metres round ``start -> waypoints -> start``."""
    ring = [start, *waypoints, start]
    lengths = [math.dist(ring[i], ring[i + 1]) for i in range(len(ring) - 1)]
    left = (speed * t) % sum(lengths)
    for i, length in enumerate(lengths):
        if left <= length:
            f = left / length
            (ax, ay), (bx, by) = ring[i], ring[i + 1]
            return ax + f * (bx - ax), ay + f * (by - ay)
        left -= length
    return start
