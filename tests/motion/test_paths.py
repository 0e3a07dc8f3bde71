"""Closed-form paths of moving circles: exact, periodic, continuous, equal to a slow twin."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from fuzzynav.motion import MotionPlan, loop_position, waypoint_loop
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, Scenario
from tests.reference import slow_motion
from tests.strategies import lattice_points, waypoint_loops

times = st.floats(0.0, 200.0, allow_nan=False)


def _scenario(*circles: Circle) -> Scenario:
    return Scenario(name="t", start=Pose(-9.0, -9.0, 0.0), goal=Goal(9.0, 9.0), obstacles=circles)


@given(lattice_points, lattice_points, st.lists(times, min_size=1, max_size=5))
def test_constant_velocity_is_exact(start: tuple, velocity: tuple, ts: list[float]) -> None:
    circle = Circle(start[0], start[1], 0.2, velocity[0], velocity[1])
    plan = MotionPlan([_scenario(circle)])
    t = np.array(ts)
    x, y = plan.positions(t, np.zeros(t.shape[0], dtype=np.intp))
    assert np.array_equal(x[:, 0], start[0] + velocity[0] * t)
    assert np.array_equal(y[:, 0], start[1] + velocity[1] * t)


@given(waypoint_loops(), times)
def test_loop_matches_the_slow_walk(loop: tuple, t: float) -> None:
    start, points, speed = loop
    plan = MotionPlan(
        [_scenario(Circle(start[0], start[1], 0.1, waypoints=tuple(points), speed=speed))]
    )
    x, y = plan.positions(np.array([t]))
    want = slow_motion.loop_position(start, points, speed, t)
    assert math.dist((x[0, 0], y[0, 0]), want) < 1e-9
    assert math.dist(loop_position(waypoint_loop(start, points, speed), t), want) < 1e-9


@given(waypoint_loops(), times)
def test_loop_is_periodic(loop: tuple, t: float) -> None:
    start, points, speed = loop
    path = waypoint_loop(start, points, speed)
    a = loop_position(path, t)
    b = loop_position(path, t + path.period)
    assert math.dist(a, b) < 1e-9 * (1.0 + speed * t)
    assert math.dist(loop_position(path, 0.0), start) == 0.0


@given(waypoint_loops(), times, st.floats(0.0, 0.5))
def test_loop_is_continuous_at_its_speed(loop: tuple, t: float, h: float) -> None:
    """``|c(t + h) - c(t)| <= speed h``: no jump, even across a vertex or a period."""
    start, points, speed = loop
    path = waypoint_loop(start, points, speed)
    gap = math.dist(loop_position(path, t), loop_position(path, t + h))
    assert gap <= speed * h + 1e-9 * (1.0 + speed * t)


def test_static_columns_stay_where_they_are() -> None:
    circles = (Circle(1.0, 2.0, 0.3), Circle(0.5, 0.0, 0.2, 0.1, 0.0), Circle(3.0, 1.0, 0.2))
    plan = MotionPlan([_scenario(*circles)])
    x, y = plan.positions(np.array([12.5]))
    assert (x[0, 0], y[0, 0], x[0, 2], y[0, 2]) == (1.0, 2.0, 3.0, 1.0)
    assert (x[0, 1], y[0, 1]) == (0.5 + 0.1 * 12.5, 0.0)


def test_batched_rows_equal_single_plans() -> None:
    a = _scenario(Circle(0.0, 0.0, 0.1, waypoints=((1.0, 0.0), (1.0, 1.0)), speed=0.3))
    b = _scenario(
        Circle(2.0, 0.0, 0.1, 0.2, -0.1), Circle(0.0, 1.0, 0.1, waypoints=((0.0, 2.0),), speed=1.0)
    )
    both = MotionPlan([a, b])
    t = np.array([3.7, 8.1])
    x, y = both.positions(t)
    for row, s in enumerate((a, b)):
        xs, ys = MotionPlan([s]).positions(t[row : row + 1])
        k = len(s.obstacles)
        assert np.array_equal(x[row, :k], xs[0, :k])
        assert np.array_equal(y[row, :k], ys[0, :k])
