"""Moving obstacles added to a random world: ``fuzzynav bench --dynamic K`` (docs/dynamic.md).

World ``i`` of seed ``s`` keeps its static circles, start and goal; ``K`` moving obstacles
are drawn on top from ``np.random.default_rng(SeedSequence(s, spawn_key=(i, 1)))`` (a
stream of its own: the static world does not change, and the same ``(s, i, K, motion)``
gives the same obstacles). Each obstacle is of the kind ``motion`` says (``mixed``: each
one's kind drawn uniformly from the three):

* ``linear``: radius ``U[0.1, 0.25]`` m, speed ``U[0.1, 0.3]`` m/s in a uniform direction,
  placed so that it crosses a point ``P`` of the start-goal segment (``P`` uniform on its
  middle 80 %) at a time ``U[2, 20]`` s;
* ``waypoints``: radius ``U[0.1, 0.25]`` m, a loop through 2-4 points uniform in the field
  (the first is its position at ``t = 0``), speed ``U[0.1, 0.3]`` m/s;
* ``crowd``: the world gets a ``[crowd]`` (ORCA) of that many agents, radius 0.15 m, speed
  0.3 m/s, in the field, its seed drawn from the stream;
* ``social``: the same crowd driven by the social-force model (Helbing & Molnar's
  parameters); not one of ``mixed``'s kinds, so ``mixed`` draws what it always drew.

Every moving circle starts clear of the robot's start and goal (by ``r + r_robot + 0.3`` m)
and of the static circles (by 0.05 m); where it goes later is its own business.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from fuzzynav.errors import InputValueError
from fuzzynav.scenarios.model import Circle, CrowdSpec, Scenario
from fuzzynav.worlds.generator import GeneratedWorld, WorldSpec

__all__ = ["MOTIONS", "add_moving_obstacles", "moving_rng"]

MOTIONS = ("mixed", "linear", "waypoints", "crowd", "social")
_KINDS = ("linear", "waypoints", "crowd")
_TRIES = 1000


def moving_rng(seed: int, index: int) -> np.random.Generator:
    """The stream of world ``index``'s moving obstacles (a sibling of its own stream)."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index, 1)))


def _clear(scenario: Scenario, x: float, y: float, r: float) -> bool:
    rr = scenario.robot.radius
    if math.hypot(x - scenario.start.x, y - scenario.start.y) < r + rr + 0.3:
        return False
    if math.hypot(x - scenario.goal.x, y - scenario.goal.y) < r + rr + 0.3:
        return False
    return all(
        math.hypot(x - c.x, y - c.y) >= r + c.radius + 0.05
        for c in scenario.obstacles
        if not c.moving
    )


def _linear(rng: np.random.Generator, scenario: Scenario) -> Circle:
    sx, sy, gx, gy = scenario.start.x, scenario.start.y, scenario.goal.x, scenario.goal.y
    for _ in range(_TRIES):
        r = float(rng.uniform(0.1, 0.25))
        speed = float(rng.uniform(0.1, 0.3))
        heading = float(rng.uniform(-math.pi, math.pi))
        f = float(rng.uniform(0.1, 0.9))
        when = float(rng.uniform(2.0, 20.0))
        vx, vy = speed * math.cos(heading), speed * math.sin(heading)
        x = sx + f * (gx - sx) - vx * when
        y = sy + f * (gy - sy) - vy * when
        if _clear(scenario, x, y, r):
            return Circle(x, y, r, vx, vy)
    raise InputValueError("--dynamic: cannot place a moving circle clear of start and goal")


def _loop(rng: np.random.Generator, scenario: Scenario, spec: WorldSpec) -> Circle:
    box = spec.box
    for _ in range(_TRIES):
        r = float(rng.uniform(0.1, 0.25))
        n = int(rng.integers(2, 5))
        pts = rng.uniform((box.x_min + r, box.y_min + r), (box.x_max - r, box.y_max - r), (n, 2))
        speed = float(rng.uniform(0.1, 0.3))
        x, y = float(pts[0, 0]), float(pts[0, 1])
        if _clear(scenario, x, y, r):
            waypoints = tuple((float(p[0]), float(p[1])) for p in pts[1:])
            return Circle(x, y, r, waypoints=waypoints, speed=speed)
    raise InputValueError("--dynamic: cannot place a waypoint loop clear of start and goal")


def add_moving_obstacles(
    world: GeneratedWorld, spec: WorldSpec, count: int, motion: str = "mixed"
) -> GeneratedWorld:
    """``world`` with ``count`` moving obstacles of kind ``motion`` (module docstring).

    Raises:
        InputValueError: an unknown ``motion`` or a negative ``count``.
    """
    if motion not in MOTIONS:
        raise InputValueError(f"--motion: expected one of: {', '.join(MOTIONS)}, got {motion!r}")
    if count < 0:
        raise InputValueError(f"--dynamic: expected an integer >= 0, got {count}")
    if count == 0:
        return world
    rng = moving_rng(world.seed, world.index)
    scenario = world.scenario
    kinds = (
        [motion] * count
        if motion != "mixed"
        else [_KINDS[int(rng.integers(0, 3))] for _ in range(count)]
    )
    circles = list(scenario.obstacles)
    agents = 0
    model = "social" if motion == "social" else "orca"
    for kind in kinds:
        if kind == "linear":
            circles.append(_linear(rng, scenario))
        elif kind == "waypoints":
            circles.append(_loop(rng, scenario, spec))
        else:  # crowd or social
            agents += 1
    crowd = None
    if agents:
        box = spec.box
        crowd = CrowdSpec(
            model=model,
            agents=agents,
            seed=int(rng.integers(0, 2**31)),
            radius=0.15,
            speed=0.3,
            region=(box.x_min, box.y_min, box.x_max, box.y_max),
        )
    moved = replace(scenario, obstacles=tuple(circles), crowd=crowd)
    return replace(world, scenario=moved)
