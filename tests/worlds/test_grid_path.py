"""The grid shortest path (worlds with walls, polygons, maps) against the exact disc path."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Circle, Wall
from fuzzynav.world import World
from fuzzynav.worlds.difficulty import optimal_path
from fuzzynav.worlds.grid_path import grid_shortest_path


@pytest.mark.parametrize("name", ["paper/a", "paper/c", "paper/e"])
def test_grid_path_is_within_its_bound_of_the_exact_disc_path(name: str) -> None:
    s = load_scenario(name)
    exact = optimal_path(s).length
    grid = grid_shortest_path(s)
    h = min(0.025, s.robot.radius / 2)
    # Overestimate by at most 2.8 % (16 directions) plus the joins at both ends; a path
    # hugging a disc may cut it by about a cell.
    assert exact - 2 * h <= grid.length <= exact * 1.028 + 4 * h


def test_a_wall_makes_the_path_go_round_and_every_vertex_is_clear() -> None:
    base = load_scenario("paper/a")
    s = replace(base, obstacles=(), walls=(Wall(2.0, -1.0, 2.0, 1.0),))
    path = grid_shortest_path(s)
    # Round the wall's end (2, 1) inflated by r: at least start -> (2, 1 + r) -> goal disc.
    r = s.robot.radius
    lower = 2 * math.hypot(2.0, 1.0 + r) - s.goal.tolerance
    assert path.length >= lower - 0.05
    assert path.length <= lower * 1.03 + 0.1
    world = World.from_scenario(s)
    pts = path.polyline()
    assert (world.clearance(pts[1:, 0], pts[1:, 1], r) >= 0).all()
    exact = optimal_path(s).length  # the exact path among walls and polygons (visibility)
    assert exact <= path.length <= exact * 1.028 + 4 * min(0.025, r / 2)


def test_a_closed_room_has_no_path() -> None:
    base = load_scenario("paper/a")
    walls = (
        Wall(3.0, -0.5, 5.0, -0.5),
        Wall(5.0, -0.5, 5.0, 0.5),
        Wall(5.0, 0.5, 3.0, 0.5),
        Wall(3.0, 0.5, 3.0, -0.5),
    )
    s = replace(base, obstacles=(Circle(1.0, 1.0, 0.1),), walls=walls)
    assert not grid_shortest_path(s).exists


def test_the_room_example_has_a_path() -> None:
    s = load_scenario("worlds/room")
    path = grid_shortest_path(s)
    straight = math.hypot(s.goal.x - s.start.x, s.goal.y - s.start.y) - s.goal.tolerance
    assert straight < path.length < 1.5 * straight
