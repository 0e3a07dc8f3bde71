"""A seeded crowd: agents shuttling between two points, avoiding each other (ORCA or social force).

Each agent ``k`` of a ``[crowd]`` (:class:`~fuzzynav.scenarios.model.CrowdSpec`) gets a
start ``A_k`` and a turn-back point ``B_k`` drawn uniformly in the crowd's region from
``np.random.default_rng(seed)`` (rejection sampling, in agent order: ``A_k`` at least
``2 r + 0.05`` m from the other agents' starts, both points at least ``r + r_o + 0.05`` m from
every static circle, and ``A_k`` at least ``r + r_robot + 0.3`` m from the robot's start
and goal; ``|B_k - A_k| >= 1`` m). It walks to ``B_k``, then back to ``A_k``, and so on.

Every ``crowd.dt`` the preferred velocity points at the current target with the crowd's
``speed`` (less when the target is nearer than one period away) and ORCA
(:mod:`fuzzynav.motion.orca`) turns it into the new velocity; the static circles of the
scenario are non-cooperative neighbours (the agents take all of the avoidance). With
``model = "social"`` one semi-implicit Euler step of the social-force model
(:mod:`fuzzynav.motion.social`) does it instead, the static circles being boundaries. By
default the robot is not a neighbour: the crowd does not react to it (so one rollout serves
the whole episode, and every controller meets the same crowd); ``reactive = true`` makes it
one (:class:`CrowdState`'s robot column, stepped by :class:`fuzzynav.motion.plan.MotionPlan`
as the episode goes). Between two updates an agent moves at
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
from fuzzynav.motion.social import SocialParams, social_step
from fuzzynav.scenarios.model import Circle, CrowdSpec, Scenario

__all__ = [
    "CrowdRollout",
    "CrowdState",
    "place_agents",
    "preferred_velocity",
    "rollout",
    "social_params",
]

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
    if todo and len(_MEMO) + len(todo) > _MEMO_SIZE:
        _MEMO.clear()
    for model in sorted({scenarios[i].crowd.model for i in todo}):  # type: ignore[union-attr]
        group = [i for i in todo if scenarios[i].crowd.model == model]  # type: ignore[union-attr]
        fresh = _rollout([scenarios[i] for i in group])
        for q, i in enumerate(group):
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


def social_params(specs: Sequence[CrowdSpec | None]) -> SocialParams:
    """The social-force parameters of each episode ``(E,)`` (defaults where no crowd)."""
    base = CrowdSpec()
    got = [c if c is not None else base for c in specs]

    def col(name: str) -> FloatArray:
        return np.array([float(getattr(c, name)) for c in got], dtype=np.float64)

    return SocialParams(
        tau=col("relaxation_time"),
        repulsion=col("repulsion"),
        repulsion_range=col("repulsion_range"),
        step_time=col("step_time"),
        wall_repulsion=col("wall_repulsion"),
        wall_range=col("wall_range"),
        cos_view=np.cos(np.deg2rad(col("view_angle"))),
        out_of_view=col("out_of_view"),
        max_speed_factor=col("max_speed_factor"),
    )


class CrowdState:
    """The live state of the crowds of ``E`` episodes, advanced one update at a time.

    Columns ``0 .. K-1`` are the agents; ORCA also gets the static circles as columns
    ``K ..`` (non-cooperative neighbours), the social-force model gets them as boundaries.
    A reactive crowd gets the robot as one more column (its last column): an agent that
    does not move by itself, whose position and velocity the loop sets (:meth:`step`'s
    ``robot``). :func:`rollout` is this state stepped to the time limit with no robot.
    """

    def __init__(self, scenarios: Sequence[Scenario], robot: bool = False) -> None:
        e = len(scenarios)
        specs = [s.crowd for s in scenarios]
        models = {c.model for c in specs if c is not None and c.agents}
        if len(models) > 1:
            raise InputValueError(f"crowd: one model per batch, got {sorted(models)}")
        self.model = models.pop() if models else "orca"
        k = max((c.agents for c in specs if c is not None), default=0)
        statics = [tuple(c for c in s.obstacles if not c.moving) for s in scenarios]
        n_static = max((len(st) for st in statics), default=0)
        orca = self.model == "orca"
        a = k + (n_static if orca else 0) + (1 if robot else 0)
        self.k = k
        self.robot_col = a - 1 if robot else -1
        self.pos = np.zeros((e, a, 2))
        self.vel = np.zeros((e, a, 2))
        self.target = np.zeros((e, a, 2))
        self.home = np.zeros((e, a, 2))
        self.radius = np.zeros((e, a))
        self.speed = np.zeros((e, a))
        self.active = np.zeros((e, a), dtype=bool)
        self.mover = np.zeros((e, a), dtype=bool)
        self.dt = np.ones(e)
        self.tau = np.ones(e)
        self.reach = np.ones(e)
        self.neighbors = np.ones(e, dtype=np.intp)
        self.cx = np.zeros((e, 0 if orca else n_static))
        self.cy = np.zeros_like(self.cx)
        self.cr = np.zeros_like(self.cx)
        self.cmask = np.zeros(self.cx.shape, dtype=bool)
        for i, (s, c) in enumerate(zip(scenarios, specs, strict=True)):
            for j, circle in enumerate(statics[i]):
                if orca:
                    self.pos[i, k + j] = circle.x, circle.y
                    self.radius[i, k + j] = circle.radius
                    self.active[i, k + j] = True
                else:
                    self.cx[i, j], self.cy[i, j], self.cr[i, j] = circle.x, circle.y, circle.radius
                    self.cmask[i, j] = True
            if robot:
                self.pos[i, -1] = s.start.x, s.start.y
                self.radius[i, -1] = s.robot.radius
                self.speed[i, -1] = s.robot.v_max
                self.active[i, -1] = True
            if c is None or c.agents == 0:
                continue
            where = (s.start.x, s.start.y, s.goal.x, s.goal.y, s.robot.radius)
            try:
                starts, turns = place_agents(c, statics[i], where)
            except InputValueError as exc:
                raise InputValueError(f"{s.source or s.name}: {exc}") from None
            n = c.agents
            self.pos[i, :n], self.home[i, :n], self.target[i, :n] = starts, starts, turns
            self.radius[i, :n] = c.radius
            self.speed[i, :n] = c.speed
            self.active[i, :n] = self.mover[i, :n] = True
            self.dt[i], self.tau[i], self.reach[i] = c.dt, c.time_horizon, c.neighbor_dist
            self.neighbors[i] = c.max_neighbors
        self.social = social_params(specs)

    def step(self, rows: NDArray[np.intp] | None = None, robot: FloatArray | None = None) -> None:
        """One update of the episodes ``rows`` (default all), every agent at once.

        Args:
            rows: the episodes to advance.
            robot: ``(r, 4)``: the robot's ``x, y, vx, vy`` in each row (reactive crowds).
        """
        if rows is None:
            rows = np.arange(self.pos.shape[0])
        pos, vel, target, home = (arr[rows] for arr in (self.pos, self.vel, self.target, self.home))
        mover = self.mover[rows]
        if robot is not None and self.robot_col >= 0:
            pos[:, -1], vel[:, -1] = robot[:, :2], robot[:, 2:]
        # Pushed by its neighbours, a social-force agent may hover a few centimetres off
        # its target for good: it turns back within its own radius of it.
        arrived = ARRIVED if self.model == "orca" else np.maximum(self.radius[rows], ARRIVED)
        near = np.hypot(*(target - pos).transpose(2, 0, 1)) < arrived
        swap = near & mover
        if swap.any():
            back = target[swap].copy()
            target[swap] = home[swap]
            home[swap] = back
        dt = self.dt[rows]
        speed = self.speed[rows]
        pref = preferred_velocity(pos, target, speed, dt[:, None])
        pref[~mover] = 0.0
        if self.model == "orca":
            cooperative = mover
            vel = orca_velocities(
                pos,
                vel,
                pref,
                self.radius[rows],
                np.where(mover, speed, 0.0),
                self.active[rows],
                cooperative,
                dt,
                self.tau[rows],
                self.reach[rows],
                self.neighbors[rows],
            )
            if robot is not None and self.robot_col >= 0:
                vel[:, -1] = robot[:, 2:]
            pos = pos + vel * dt[:, None, None]
            if robot is not None and self.robot_col >= 0:
                pos[:, -1] = robot[:, :2]
        else:
            gap = target - pos
            ux, uy, _ = _unit(gap[..., 0], gap[..., 1])
            heading = np.stack((ux, uy), axis=-1)
            if self.robot_col >= 0:  # the robot heads where it goes
                rx, ry, _ = _unit(vel[:, -1, 0], vel[:, -1, 1])
                heading[:, -1, 0], heading[:, -1, 1] = rx, ry
            statics = (self.cx[rows], self.cy[rows], self.cr[rows], self.cmask[rows])
            params = SocialParams(*(getattr(self.social, f)[rows] for f in _FIELDS))
            pos, vel = social_step(
                pos,
                vel,
                pref,
                heading,
                self.active[rows],
                mover,
                self.radius[rows],
                speed,
                statics,
                params,
                dt,
            )
        self.pos[rows], self.vel[rows] = pos, vel
        self.target[rows], self.home[rows] = target, home


_FIELDS = tuple(SocialParams.__dataclass_fields__)


def _unit(x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    n = np.hypot(x, y)
    safe = np.where(n > 0.0, n, 1.0)
    return np.where(n > 0.0, x / safe, 0.0), np.where(n > 0.0, y / safe, 0.0), n


def _rollout(scenarios: Sequence[Scenario]) -> CrowdRollout:
    """:func:`rollout` without the memo."""
    state = CrowdState(scenarios)
    steps = max(
        (
            math.ceil(s.time_limit / s.crowd.dt) + 1
            for s in scenarios
            if s.crowd is not None and s.crowd.agents
        ),
        default=0,
    )
    k = state.k
    e = len(scenarios)
    samples = np.zeros((e, steps + 1, k, 2))
    samples[:, 0] = state.pos[:, :k]
    for step in range(steps):
        state.step()
        samples[:, step + 1] = state.pos[:, :k]
    return CrowdRollout(samples, state.dt, state.radius[:, :k], state.mover[:, :k])
