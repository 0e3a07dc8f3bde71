"""A seeded crowd: agents shuttling between two points, avoiding each other with ORCA.

Each agent ``k`` of a ``[crowd]`` (:class:`~fuzzynav.scenarios.model.CrowdSpec`) gets a
start ``A_k`` and a turn-back point ``B_k`` drawn uniformly in the crowd's region from
``np.random.default_rng(seed)`` (rejection sampling, in agent order: ``A_k`` at least
``2 r + 0.05`` m from the other agents' starts, both points at least ``r + r_o + 0.05`` m from
every static circle, and ``A_k`` at least ``r + r_robot + 0.3`` m from the robot's start
and goal; ``|B_k - A_k| >= 1`` m). It walks to ``B_k``, then back to ``A_k``, and so on.

Every ``crowd.dt`` the preferred velocity points at the current target with the crowd's
``speed`` (less when the target is nearer than one period away) and ORCA
(:mod:`fuzzynav.motion.orca`) turns it into the new velocity; the static circles of the
scenario are non-cooperative neighbours (the agents take all of the avoidance). The robot
is not a neighbour: the crowd does not react to it (so one rollout serves the whole
episode, and every controller meets the same crowd). Between two updates an agent moves at
constant velocity, so its position at any time is the linear interpolation of the samples
(exact, not an approximation).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.motion.orca import orca_velocities
from fuzzynav.scenarios.model import Circle, CrowdSpec, Scenario

__all__ = ["CrowdRollout", "place_agents", "preferred_velocity", "rollout"]

FloatArray = NDArray[np.float64]

#: Draws per agent before placement gives up.
_ATTEMPTS = 2000
#: An agent has reached its target when nearer than this [m].
ARRIVED = 0.02


def place_agents(
    spec: CrowdSpec, statics: Sequence[Circle], robot: tuple[float, float, float, float, float]
) -> tuple[FloatArray, FloatArray]:
    """Starts and turn-back points ``(K, 2)`` each (module docstring).

    Args:
        spec: the crowd.
        statics: the scenario's circles (their centres at ``t = 0``).
        robot: ``(start x, start y, goal x, goal y, robot radius)``.

    Raises:
        InputValueError: an agent cannot be placed (the region is too crowded).
    """
    rng = np.random.default_rng(spec.seed)
    x0, y0, x1, y1 = spec.region
    r = spec.radius
    sx, sy, gx, gy, r_robot = robot
    starts: list[tuple[float, float]] = []
    turns: list[tuple[float, float]] = []

    def free(px: float, py: float) -> bool:
        return all(math.hypot(px - c.x, py - c.y) >= r + c.radius + 0.05 for c in statics)

    for k in range(spec.agents):
        for _ in range(_ATTEMPTS):
            ax, ay, bx, by = rng.uniform((x0, y0, x0, y0), (x1, y1, x1, y1))
            if (
                free(ax, ay)
                and free(bx, by)
                and math.hypot(bx - ax, by - ay) >= 1.0
                and math.hypot(ax - sx, ay - sy) >= r + r_robot + 0.3
                and math.hypot(ax - gx, ay - gy) >= r + r_robot + 0.3
                and all(math.hypot(ax - px, ay - py) >= 2.0 * r + 0.05 for px, py in starts)
            ):
                starts.append((float(ax), float(ay)))
                turns.append((float(bx), float(by)))
                break
        else:
            raise InputValueError(
                f"[crowd]: cannot place agent {k} of {spec.agents} in region {spec.region} "
                f"({_ATTEMPTS} draws): expected a larger region or fewer agents"
            )
    shape = (spec.agents, 2)
    return np.array(starts, dtype=np.float64).reshape(shape), np.array(
        turns, dtype=np.float64
    ).reshape(shape)


def preferred_velocity(
    position: FloatArray, target: FloatArray, speed: FloatArray, dt: FloatArray
) -> FloatArray:
    """Towards ``target`` at ``speed``, or at ``distance / dt`` when nearer (``(..., 2)``)."""
    gap = target - position
    dist = np.hypot(gap[..., 0], gap[..., 1])
    pace = np.minimum(speed, dist / dt)
    scale = np.divide(pace, dist, out=np.zeros_like(dist), where=dist > 0.0)
    return gap * scale[..., None]


class CrowdRollout:
    """The crowd of ``E`` episodes, sampled at their crowd periods.

    Attributes:
        samples: ``(E, S + 1, K, 2)`` agent centres at ``t = s dt_e`` [m] (padded agents 0).
        dt: ``(E,)`` [s].
        radius: ``(E, K)`` [m]; mask: ``(E, K)`` real agents.
    """

    __slots__ = ("dt", "mask", "radius", "samples")

    def __init__(
        self, samples: FloatArray, dt: FloatArray, radius: FloatArray, mask: NDArray[np.bool_]
    ) -> None:
        self.samples = samples
        self.dt = dt
        self.radius = radius
        self.mask = mask

    def positions(self, t: FloatArray, rows: NDArray[np.intp] | None = None) -> FloatArray:
        """Agent centres ``(r, K, 2)`` of episodes ``rows`` (default all) at times ``t`` ``(r,)``.

        Held at the last sample after it.
        """
        if rows is None:
            rows = np.arange(self.samples.shape[0])
        last = self.samples.shape[1] - 1
        u = t / self.dt[rows]
        k = np.minimum(np.floor(u), last - 1 if last else 0).astype(np.intp)
        k = np.maximum(k, 0)
        f = np.clip(u - k, 0.0, 1.0) if last else np.zeros_like(u)
        a = self.samples[rows, k]
        b = self.samples[rows, np.minimum(k + 1, last)]
        return np.asarray(a + f[:, None, None] * (b - a), dtype=np.float64)


#: Rollouts already made, by what determines them (a pure memo: a crowd depends only on
#: its spec, the static circles, the robot's start, goal and radius, and the time limit).
_MEMO: dict[tuple[object, ...], tuple[FloatArray, FloatArray]] = {}
_MEMO_SIZE = 4096


def _key(s: Scenario) -> tuple[object, ...]:
    statics = tuple((c.x, c.y, c.radius) for c in s.obstacles if not c.moving)
    robot = (s.start.x, s.start.y, s.goal.x, s.goal.y, s.robot.radius)
    return (s.crowd, statics, robot, s.time_limit)


def rollout(scenarios: Sequence[Scenario]) -> CrowdRollout:
    """Roll the crowds of ``scenarios`` out to their time limits, all episodes at once.

    A scenario without a crowd gets no agents (its row is all padding). Rollouts are
    remembered (by crowd, static circles, robot and time limit), and only the new ones
    are computed, together.
    """
    keys = [_key(s) if s.crowd is not None and s.crowd.agents else None for s in scenarios]
    todo = [i for i, key in enumerate(keys) if key is not None and key not in _MEMO]
    if todo:
        fresh = _rollout([scenarios[i] for i in todo])
        if len(_MEMO) + len(todo) > _MEMO_SIZE:
            _MEMO.clear()
        for q, i in enumerate(todo):
            n = scenarios[i].crowd.agents  # type: ignore[union-attr]
            steps = math.ceil(scenarios[i].time_limit / fresh.dt[q]) + 2
            _MEMO[keys[i]] = (  # type: ignore[index]
                fresh.samples[q, :steps, :n].copy(),
                fresh.radius[q, :n].copy(),
            )
    e = len(scenarios)
    k = max((s.crowd.agents for s in scenarios if s.crowd is not None), default=0)
    found = [_MEMO[key] if key is not None else None for key in keys]
    steps = max((f[0].shape[0] for f in found if f is not None), default=1)
    samples = np.zeros((e, steps, k, 2))
    radius = np.zeros((e, k))
    mask = np.zeros((e, k), dtype=bool)
    dt = np.ones(e)
    for i, f in enumerate(found):
        if f is None:
            continue
        got, r = f
        n = got.shape[1]
        samples[i, : got.shape[0], :n] = got
        samples[i, got.shape[0] :, :n] = got[-1]
        radius[i, :n], mask[i, :n] = r, True
        dt[i] = scenarios[i].crowd.dt  # type: ignore[union-attr]
    return CrowdRollout(samples, dt, radius, mask)


def _rollout(scenarios: Sequence[Scenario]) -> CrowdRollout:
    """:func:`rollout` without the memo."""
    e = len(scenarios)
    specs = [s.crowd for s in scenarios]
    k = max((c.agents for c in specs if c is not None), default=0)
    statics = [tuple(c for c in s.obstacles if not c.moving) for s in scenarios]
    n_static = max((len(st) for st in statics), default=0)
    a = k + n_static
    pos = np.zeros((e, a, 2))
    target = np.zeros((e, a, 2))
    home = np.zeros((e, a, 2))
    radius = np.zeros((e, a))
    speed = np.zeros((e, a))
    active = np.zeros((e, a), dtype=bool)
    mover = np.zeros((e, a), dtype=bool)
    dt = np.ones(e)
    tau = np.ones(e)
    reach = np.ones(e)
    neighbors = np.ones(e, dtype=np.intp)
    steps = 0
    for i, (s, c) in enumerate(zip(scenarios, specs, strict=True)):
        for j, circle in enumerate(statics[i]):
            pos[i, k + j] = circle.x, circle.y
            radius[i, k + j] = circle.radius
            active[i, k + j] = True
        if c is None or c.agents == 0:
            continue
        robot = (s.start.x, s.start.y, s.goal.x, s.goal.y, s.robot.radius)
        try:
            starts, turns = place_agents(c, statics[i], robot)
        except InputValueError as exc:
            raise InputValueError(f"{s.source or s.name}: {exc}") from None
        n = c.agents
        pos[i, :n], home[i, :n], target[i, :n] = starts, starts, turns
        radius[i, :n] = c.radius
        speed[i, :n] = c.speed
        active[i, :n] = mover[i, :n] = True
        dt[i], tau[i], reach[i] = c.dt, c.time_horizon, c.neighbor_dist
        neighbors[i] = c.max_neighbors
        steps = max(steps, math.ceil(s.time_limit / c.dt) + 1)
    samples = np.zeros((e, steps + 1, k, 2))
    samples[:, 0] = pos[:, :k]
    vel = np.zeros((e, a, 2))
    cooperative = mover.copy()
    for step in range(steps):
        near = np.hypot(*(target - pos).transpose(2, 0, 1)) < ARRIVED
        swap = near & mover
        if swap.any():
            back = target[swap].copy()
            target[swap] = home[swap]
            home[swap] = back
        pref = preferred_velocity(pos, target, speed, dt[:, None])
        pref[~mover] = 0.0
        vel = orca_velocities(
            pos, vel, pref, radius, speed, active, cooperative, dt, tau, reach, neighbors
        )
        pos = pos + vel * dt[:, None, None]
        samples[:, step + 1] = pos[:, :k]
    return CrowdRollout(samples, dt, radius[:, :k], mover[:, :k])
