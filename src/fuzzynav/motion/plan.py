"""Every obstacle centre of ``n`` episodes at their current times (what the loops ask).

Columns: a scenario's ``[[obstacles]]`` in their order, then its crowd's agents; padded to
the batch's widest (padding stays at 0 and is masked by the loops' own masks). Static
columns return their centre unchanged (exactly), constant-velocity columns
``x + vx t`` (exactly as written), waypoint columns :mod:`fuzzynav.motion.paths`' closed
form, crowd columns the exact interpolation of the ORCA rollout
(:mod:`fuzzynav.motion.crowd`). The single loop uses the same code with ``n = 1``, so
batched equals single.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from fuzzynav.motion.crowd import CrowdRollout, CrowdState, rollout
from fuzzynav.scenarios.model import Circle, Scenario

__all__ = ["MotionPlan", "clearance_along", "snapshot"]

FloatArray = NDArray[np.float64]


class MotionPlan:
    """Obstacle centres of ``n`` scenarios as functions of time (module docstring).

    Attributes:
        x0, y0, vx, vy: ``(n, m)`` centres at ``t = 0`` [m] and velocities [m/s].
        radius: ``(n, m)`` [m].
        counts: ``(n,)`` real columns per scenario.
    """

    def __init__(self, scenarios: Sequence[Scenario]) -> None:
        n = len(scenarios)
        crowd = [s.crowd.agents if s.crowd is not None else 0 for s in scenarios]
        counts = [len(s.obstacles) + c for s, c in zip(scenarios, crowd, strict=True)]
        m = max(counts, default=0)
        self.counts = np.array(counts, dtype=np.intp)
        self.x0 = np.zeros((n, m))
        self.y0 = np.zeros((n, m))
        self.vx = np.zeros((n, m))
        self.vy = np.zeros((n, m))
        self.radius = np.zeros((n, m))
        loops: list[tuple[int, int, Circle]] = []
        for i, s in enumerate(scenarios):
            for j, c in enumerate(s.obstacles):
                self.x0[i, j], self.y0[i, j], self.radius[i, j] = c.x, c.y, c.radius
                self.vx[i, j], self.vy[i, j] = c.vx, c.vy
                if c.waypoints:
                    loops.append((i, j, c))
        self._linear = bool(np.any(self.vx) or np.any(self.vy))
        self._loops = _Loops(loops)
        self._crowd: CrowdRollout | _Live | None = None
        self._crowd_cols: list[tuple[int, int, int]] = []
        #: Whether a crowd avoids the robot: the loops then pass the robot's state to
        #: :meth:`positions` (``robot``), and the crowd is stepped as the episode goes.
        self.reactive = any(
            s.crowd is not None and s.crowd.reactive and s.crowd.agents for s in scenarios
        )
        if any(crowd):
            self._crowd = _Live(scenarios) if self.reactive else rollout(scenarios)
            for i, s in enumerate(scenarios):
                first = len(s.obstacles)
                self._crowd_cols.append((i, first, crowd[i]))
                self.radius[i, first : first + crowd[i]] = self._crowd.radius[i, : crowd[i]]
            start = (
                self._crowd.positions(np.zeros(n), None, None)
                if isinstance(self._crowd, _Live)
                else self._crowd.positions(np.zeros(n))
            )
            for i, first, k in self._crowd_cols:
                self.x0[i, first : first + k] = start[i, :k, 0]
                self.y0[i, first : first + k] = start[i, :k, 1]

    @classmethod
    def from_scenarios(cls, scenarios: Sequence[Scenario]) -> MotionPlan:
        return cls(scenarios)

    def positions(
        self,
        t: FloatArray,
        rows: NDArray[np.intp] | None = None,
        robot: FloatArray | None = None,
    ) -> tuple[FloatArray, FloatArray]:
        """Centres ``(r, m)`` [m] of the episodes ``rows`` (default all) at times ``t`` ``(r,)``.

        A reactive crowd (:attr:`reactive`) is advanced to ``t`` (so ``rows`` must not
        repeat and ``t`` must not go back); ``robot`` ``(r, 4)`` is the robot's ``x, y, vx,
        vy`` that its updates before ``t`` see (the loops pass the pose of the latest control
        instant and the velocity it set off with; ``None``: standing at its start).
        """
        if rows is None:
            rows = np.arange(self.x0.shape[0])
        t = np.asarray(t, dtype=np.float64)
        x = self.x0[rows]
        y = self.y0[rows]
        if self._linear:
            x = x + self.vx[rows] * t[:, None]
            y = y + self.vy[rows] * t[:, None]
        if self._loops.size:
            self._loops.write(x, y, rows, t)
        if self._crowd is not None:
            at = (
                self._crowd.positions(t, rows, robot)
                if isinstance(self._crowd, _Live)
                else self._crowd.positions(t, rows)
            )
            for e in np.unique(rows).tolist():
                _, first, k = self._crowd_cols[e]
                if k:
                    sel = rows == e
                    x[sel, first : first + k] = at[sel, :k, 0]
                    y[sel, first : first + k] = at[sel, :k, 1]
        return x, y


class _Live:
    """A reactive crowd stepped as the episodes go (docs/dynamic.md).

    Update ``i`` of episode ``e`` happens at ``i dt_e`` and moves the agents at constant
    velocity to their positions at ``(i + 1) dt_e``; an update sees the robot as the loops
    last passed it. Episodes whose crowd is not reactive get the robot's column switched
    off (so they are the robot-blind crowd, stepped the same way).
    """

    def __init__(self, scenarios: Sequence[Scenario]) -> None:
        self.state = CrowdState(scenarios, robot=True)
        for i, s in enumerate(scenarios):
            self.state.active[i, -1] = bool(s.crowd is not None and s.crowd.reactive)
        k = self.state.k
        self.k = k
        self.radius = self.state.radius[:, :k]
        self.prev = self.state.pos[:, :k].copy()
        self.done = np.zeros(len(scenarios), dtype=np.intp)
        start = np.array([(s.start.x, s.start.y) for s in scenarios], dtype=np.float64)
        self.start = start.reshape(len(scenarios), 2)

    def positions(
        self, t: FloatArray, rows: NDArray[np.intp] | None, robot: FloatArray | None
    ) -> FloatArray:
        st = self.state
        if rows is None:
            rows = np.arange(st.pos.shape[0])
        if robot is None:
            robot = np.concatenate((self.start[rows], np.zeros((rows.shape[0], 2))), axis=1)
        dt = st.dt[rows]
        while True:
            need = self.done[rows] * dt < t
            if not need.any():
                break
            sel = rows[need]
            self.prev[sel] = st.pos[sel, : self.k]
            st.step(sel, robot[need])
            self.done[sel] += 1
        n = self.done[rows]
        f = np.clip((t - (n - 1) * dt) / dt, 0.0, 1.0)
        a = self.prev[rows]
        b = st.pos[rows, : self.k]
        return np.asarray(a + f[:, None, None] * (b - a), dtype=np.float64)


class _Loops:
    """The waypoint columns of a plan, padded to the longest loop, evaluated together."""

    def __init__(self, loops: Sequence[tuple[int, int, Circle]]) -> None:
        self.size = len(loops)
        self.episode = np.array([i for i, _, _ in loops], dtype=np.intp)
        self.column = np.array([j for _, j, _ in loops], dtype=np.intp)
        width = max((len(c.waypoints) + 2 for _, _, c in loops), default=2)
        self.px = np.zeros((self.size, width))
        self.py = np.zeros((self.size, width))
        self.cum = np.full((self.size, width), np.inf)
        self.speed = np.zeros(self.size)
        for q, (_, _, c) in enumerate(loops):
            pts = np.array([(c.x, c.y), *c.waypoints, (c.x, c.y)], dtype=np.float64)
            seg = np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1]))
            n = pts.shape[0]
            self.px[q, :n], self.py[q, :n] = pts[:, 0], pts[:, 1]
            self.cum[q, :n] = np.concatenate(([0.0], np.cumsum(seg)))
            self.px[q, n:], self.py[q, n:] = pts[-1, 0], pts[-1, 1]
            self.speed[q] = c.speed
        last = np.array([len(c.waypoints) + 1 for _, _, c in loops], dtype=np.intp)
        self.perimeter = self.cum[np.arange(self.size), last] if self.size else np.zeros(0)
        self.last = last

    def write(self, x: FloatArray, y: FloatArray, rows: NDArray[np.intp], t: FloatArray) -> None:
        """Overwrite the loop columns of ``x, y`` (rows ``rows``, times ``t``) in place.

        ``rows`` may repeat an episode (one episode at many times).
        """
        r, sel = np.nonzero(rows[:, None] == self.episode[None, :])
        if not sel.size:
            return
        s = np.fmod(self.speed[sel] * t[r], self.perimeter[sel])
        s = np.where(s < 0.0, s + self.perimeter[sel], s)
        cum = self.cum[sel]
        i = (cum <= s[:, None]).sum(axis=1) - 1
        i = np.clip(i, 0, self.last[sel] - 1)
        q = np.arange(sel.shape[0])
        a_x, a_y = self.px[sel, i], self.py[sel, i]
        b_x, b_y = self.px[sel, i + 1], self.py[sel, i + 1]
        f = (s - cum[q, i]) / (cum[q, i + 1] - cum[q, i])
        x[r, self.column[sel]] = a_x + f * (b_x - a_x)  # one (row, column) per pair
        y[r, self.column[sel]] = a_y + f * (b_y - a_y)


def snapshot(scenario: Scenario, plan: MotionPlan | None = None, t: float = 0.0) -> Scenario:
    """``scenario`` with every obstacle (its circles and crowd agents) frozen at time ``t``.

    The result is static (``crowd = None``, no velocities), so everything built from a
    static scenario (a world, a perception) works on it.
    """
    plan = plan if plan is not None else MotionPlan([scenario])
    x, y = plan.positions(np.array([t]))
    k = int(plan.counts[0])
    circles = tuple(
        Circle(float(x[0, j]), float(y[0, j]), float(plan.radius[0, j])) for j in range(k)
    )
    return replace(scenario, obstacles=circles, crowd=None)


def clearance_along(  # noqa: PLR0917
    scenario: Scenario,
    t: FloatArray,
    x: FloatArray,
    y: FloatArray,
    theta: FloatArray | None = None,
    v: FloatArray | None = None,
) -> FloatArray:
    """The moving obstacles' part of the clearance of the robot at ``(x, y)`` at times ``t``.

    ``min_j |p - c_j(t)| - r_j - r_robot`` over the moving circles and crowd agents of
    ``scenario`` (``inf`` when there are none), each ``(T,)``. A reactive crowd is replayed
    along the trajectory (``t`` its control instants, ``theta`` and the commands ``v``
    needed; without them the robot is taken as standing still where it is).
    """
    plan = MotionPlan([scenario])
    t = np.asarray(t, dtype=np.float64)
    if plan.reactive:
        one = np.zeros(1, dtype=np.intp)
        heading = np.zeros_like(t) if theta is None else np.asarray(theta, dtype=np.float64)
        speed = np.zeros_like(t) if v is None else np.asarray(v, dtype=np.float64)
        parts = [plan.positions(t[:1], one)]
        for k in range(1, t.shape[0]):
            j = k - 1
            state = np.array(
                [[x[j], y[j], speed[j] * np.cos(heading[j]), speed[j] * np.sin(heading[j])]]
            )
            parts.append(plan.positions(t[k : k + 1], one, state))
        cx = np.concatenate([c[0] for c in parts])
        cy = np.concatenate([c[1] for c in parts])
    else:
        cx, cy = plan.positions(t, np.zeros(t.shape[0], dtype=np.intp))
    k = int(plan.counts[0])
    moving = np.array(
        [c.moving for c in scenario.obstacles] + [True] * (k - len(scenario.obstacles)),
        dtype=bool,
    )
    if not moving.any():
        return np.full(t.shape[0], np.inf)
    cols = np.flatnonzero(moving)
    gap = np.hypot(cx[:, cols] - x[:, None], cy[:, cols] - y[:, None]) - plan.radius[0, cols]
    return np.asarray(gap.min(axis=1) - float(scenario.robot.radius), dtype=np.float64)
