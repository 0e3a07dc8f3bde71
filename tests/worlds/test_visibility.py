"""The exact shortest path among walls and polygons (tangent graph of the inflated cores)."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Circle, Polygon, Wall
from fuzzynav.world import World
from fuzzynav.worlds.difficulty import optimal_path
from fuzzynav.worlds.grid_path import grid_shortest_path
from fuzzynav.worlds.shortest_path import shortest_path
from fuzzynav.worlds.visibility import Shape

NONE = (np.zeros((0, 2)), np.zeros(0))


def test_round_a_wall_end_by_hand() -> None:
    """(0, 0) to (4, 0) past the wall x = 2, y in [-1, 1], R = 0.5: over its top end.

    Tangent from the start to the circle (2, 1) of radius R (length sqrt(d^2 - R^2),
    d^2 = 5), the arc over the top, the mirrored tangent down to the goal. The tangent
    point's angle round (2, 1) is phi = 2 pi + atan2(-1, -2) - acos(R / d), the arc
    R (2 phi - pi).
    """
    wall = Shape(np.array([[2.0, -1.0], [2.0, 1.0]]), False, 0.5)
    got = shortest_path((0.0, 0.0), (4.0, 0.0), *NONE, None, [wall]).length
    d = math.sqrt(5.0)
    phi = 2 * math.pi + math.atan2(-1.0, -2.0) - math.acos(0.5 / d)
    assert got == pytest.approx(2 * math.sqrt(5.0 - 0.25) + 0.5 * (2 * phi - math.pi), abs=1e-9)


def test_round_a_square_by_hand() -> None:
    """(0, 0) to (4, 0) past the square [1.5, 2.5] x [-0.5, 0.5] inflated by 0.25.

    Tangent to the corner circle (1.5, 0.5), its arc up to the top normal, along the offset
    top edge (length 1), and the mirror image down.
    """
    square = Shape(np.array([[1.5, -0.5], [2.5, -0.5], [2.5, 0.5], [1.5, 0.5]]), True, 0.25)
    got = shortest_path((0.0, 0.0), (4.0, 0.0), *NONE, None, [square]).length
    d2 = 1.5**2 + 0.5**2
    phi = 2 * math.pi + math.atan2(-0.5, -1.5) - math.acos(0.25 / math.sqrt(d2))
    want = 2 * math.sqrt(d2 - 0.0625) + 1.0 + 2 * 0.25 * (phi - math.pi / 2)
    assert got == pytest.approx(want, abs=1e-9)


def test_a_straight_line_clear_of_the_shapes_is_the_path() -> None:
    wall = Shape(np.array([[2.0, 1.0], [2.0, 3.0]]), False, 0.3)
    got = shortest_path((0.0, 0.0), (4.0, 0.0), *NONE, None, [wall])
    assert got.length == pytest.approx(4.0, abs=1e-12)


def _dense(pts: np.ndarray, step: float = 0.005) -> np.ndarray:
    out = [pts[:1]]
    for a, b in itertools.pairwise(pts):
        n = max(1, math.ceil(math.hypot(*(b - a)) / step))
        out.append(a + np.linspace(0, 1, n + 1)[1:, None] * (b - a))
    return np.concatenate(out)


def _scenes() -> list:
    base = load_scenario("paper/a")
    return [
        replace(base, obstacles=(), walls=(Wall(2.0, -1.0, 2.0, 1.0, 0.1),)),
        replace(
            base,
            obstacles=(Circle(1.0, 0.8, 0.2),),
            polygons=(Polygon(((2.0, -0.6), (3.0, -0.2), (2.6, 0.9), (2.2, 0.1))),),
        ),
        replace(
            base,
            obstacles=(Circle(3.5, -0.3, 0.15),),
            walls=(Wall(1.2, -1.5, 1.2, 0.4), Wall(2.4, 1.5, 2.4, -0.4, 0.05)),
            polygons=(Polygon(((3.0, 0.6), (3.6, 0.6), (3.3, 1.2))),),
        ),
    ]


@pytest.mark.parametrize("index", range(3))
def test_exact_is_below_the_grid_path_and_the_grid_within_its_bound(index: int) -> None:
    s = _scenes()[index]
    exact = optimal_path(s)
    grid = grid_shortest_path(s)
    h = min(0.025, s.robot.radius / 2)
    assert exact.exists
    assert grid.exists
    # The grid may cut a boundary by about a cell, and overestimates by at most 2.8 %.
    assert exact.length - 2 * h <= grid.length <= exact.length * 1.028 + 4 * h
    # The exact path is feasible: every point of it (sampled) is clear of everything.
    world = World.from_scenario(s)
    pts = _dense(exact.polyline())
    clearance = world.clearance(pts[:, 0], pts[:, 1], s.robot.radius)
    # (arcs are sampled every 2 degrees: chords dip in by R (1 - cos 1 deg) < 1e-4 m)
    assert clearance.min() >= -1e-4
    # ... and not trivially so: the straight line is blocked.
    straight = math.hypot(s.goal.x - s.start.x, s.goal.y - s.start.y) - s.goal.tolerance
    assert exact.length > straight + 0.01
