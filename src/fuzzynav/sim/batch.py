"""The batched simulation loop: many episodes stepped together as arrays (SPEC 2, 3).

:func:`simulate_batch` runs ``n`` scenarios with one controller at once. Each control step
does, for the ``rows`` episodes still running, exactly what :func:`fuzzynav.sim.simulate`
does for one (the same order, equations and terminal rules; see its module docstring):

1. oracle perception of all rows (:class:`BatchPerception`): obstacles padded to the batch's
   largest count ``m`` and masked, arrays of shape ``(rows, m)``; or, with a sensor
   ``perception``, :class:`fuzzynav.sensors.batched.BatchSensorPerception` (scans of all
   rows, each episode's random numbers from its own generator ``rngs[i]``);
2. one call of the batched controller (:func:`fuzzynav.controllers.batched.batch_controller`);
3. non-finite commands are refused; commands are saturated to each robot's limits;
4. the exact unicycle step (:func:`fuzzynav.robot.kinematics.step_arrays`), or each row's
   robot model (:meth:`fuzzynav.robot.models.BatchRobot.step`) when a scenario names one;
5. terminal checks at the new poses: :meth:`fuzzynav.sim.rules.EpisodeRules.conditions`
   (the same definition as the single loop's) in the order ``collision``, ``reached``,
   ``stuck``, ``timeout``.

Episodes end independently: an episode that ends leaves the batch (its arrays are
compacted away), the others go on. The step counter ``k`` is common, so ``t_k = k dt`` per
episode (each scenario keeps its own ``dt``, limits and rules).

The result is one :class:`~fuzzynav.sim.trajectory.Trajectory` per scenario, equal to the
single run's to rounding (numpy's vectorised ``atan2``, ``hypot`` and ``exp`` may differ
from ``math``'s in the last bit; the tests bound the difference along whole trajectories
by ``1e-9``). ``compute_us`` is the batch controller's time per step divided evenly among
the rows of that step.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.controllers.base import Controller
from fuzzynav.controllers.batched import BatchController, BatchObservation, batch_controller
from fuzzynav.errors import InputValueError
from fuzzynav.geometry import has_shapes
from fuzzynav.motion import MotionPlan
from fuzzynav.robot.kinematics import step_arrays, wrap_angle
from fuzzynav.robot.models import BatchRobot
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim.moving import frozen_scenarios, plan_of
from fuzzynav.sim.rules import (
    RUNNING,
    EpisodeRules,
    check_scenario,
    terminal_codes,
)
from fuzzynav.sim.simulate import (
    INTERNAL_PREFIX,
    NonFiniteCommandError,
    PerceptionSource,
    SimulationError,
)
from fuzzynav.sim.trajectory import BASE_COLUMNS, COMPUTE_COLUMN, OUTCOMES, Trajectory

# EpisodeRules and terminal_codes live in fuzzynav.sim.rules (re-exported here).
__all__ = [
    "BatchPerception",
    "EpisodeRules",
    "advance_unicycles",
    "observe_arrays",
    "simulate_batch",
    "terminal_codes",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi


def _pad(rows: Sequence[Sequence[float]], m: int) -> FloatArray:
    out = np.zeros((len(rows), m))
    for i, values in enumerate(rows):
        out[i, : len(values)] = values
    return out


@dataclass(frozen=True, slots=True, eq=False)
class BatchPerception:
    """Oracle perception of ``n`` scenarios (SPEC 3), obstacle arrays padded to ``m``.

    Attributes:
        goal_x, goal_y: [m], shape ``(n,)``.
        obstacle_x, obstacle_y, obstacle_radius, effective_radius: [m], shape ``(n, m)``;
            padded entries are 0.
        mask: ``(n, m)``, True for real obstacles.
        robot_radius, v_max, omega_max, dt: shape ``(n,)``.
    """

    goal_x: FloatArray
    goal_y: FloatArray
    obstacle_x: FloatArray
    obstacle_y: FloatArray
    obstacle_radius: FloatArray
    effective_radius: FloatArray
    mask: BoolArray
    robot_radius: FloatArray
    v_max: FloatArray
    omega_max: FloatArray
    dt: FloatArray

    @classmethod
    def from_scenarios(
        cls, scenarios: Sequence[Scenario], *, inflate: bool | None = None
    ) -> BatchPerception:
        """Stack the scenarios' goals, obstacles and robots (``r_eff = r + r_robot`` if inflate)."""
        m = max((len(s.obstacles) for s in scenarios), default=0)
        radius = _pad([[c.radius for c in s.obstacles] for s in scenarios], m)
        mask = _pad([[1.0] * len(s.obstacles) for s in scenarios], m) > 0.0
        r_robot = np.array([float(s.robot.radius) for s in scenarios])
        inflated = np.array(
            [bool(getattr(s, "inflate", True)) if inflate is None else inflate for s in scenarios],
            dtype=bool,
        )
        r_eff = np.where(mask & inflated[:, None], radius + r_robot[:, None], radius)
        return cls(
            goal_x=np.array([float(s.goal.x) for s in scenarios]),
            goal_y=np.array([float(s.goal.y) for s in scenarios]),
            obstacle_x=_pad([[c.x for c in s.obstacles] for s in scenarios], m),
            obstacle_y=_pad([[c.y for c in s.obstacles] for s in scenarios], m),
            obstacle_radius=radius,
            effective_radius=r_eff,
            mask=mask,
            robot_radius=r_robot,
            v_max=np.array([float(s.robot.v_max) for s in scenarios]),
            omega_max=np.array([float(s.robot.omega_max) for s in scenarios]),
            dt=np.array([float(s.dt) for s in scenarios]),
        )

    def subset(self, keep: IntArray | BoolArray) -> BatchPerception:
        """The perception of the rows ``keep`` (an index or boolean array)."""
        return BatchPerception(*(getattr(self, f)[keep] for f in self.__slots__))

    def clearance(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """``min_i (|p - c_i| - r_i) - r_robot`` per row [m] (``inf`` without obstacles)."""
        gap = np.hypot(self.obstacle_x - x[:, None], self.obstacle_y - y[:, None])
        gap -= self.obstacle_radius
        gap = np.where(self.mask, gap, np.inf)
        nearest = gap.min(axis=1) if gap.shape[1] else np.full(x.shape[0], np.inf)
        return np.asarray(nearest - self.robot_radius, dtype=np.float64)

    def observe(
        self,
        episode: IntArray,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        t: FloatArray,
        v: FloatArray,
        omega: FloatArray,
    ) -> BatchObservation:
        """The observations of all rows at poses ``(x, y, theta)`` (each ``(rows,)``).

        Same equations as :class:`fuzzynav.perception.OraclePerception` (one fold by
        ``2 pi`` wraps the bearings; the threat is the widest obstacle with
        ``|phi_o| <= pi/2``, the first on ties, ``-1`` if none).
        """
        x, y, theta = pose
        observe = kernels.lookup("sim.observe", observe_arrays)
        bearing, distance, width, threat, d_g, phi_g = observe(
            self.goal_x,
            self.goal_y,
            self.obstacle_x,
            self.obstacle_y,
            self.effective_radius,
            self.mask,
            x,
            y,
            theta,
        )
        return BatchObservation(
            episode=episode,
            t=t,
            dt=self.dt,
            d_g=d_g,
            phi_g=phi_g,
            v=v,
            omega=omega,
            obstacle_bearing=bearing,
            obstacle_distance=distance,
            obstacle_radius=self.obstacle_radius,
            obstacle_width=width,
            obstacle_mask=self.mask,
            threat=threat,
            robot_radius=self.robot_radius,
            v_max=self.v_max,
            omega_max=self.omega_max,
        )


def observe_arrays(  # noqa: PLR0917  # the perception's arrays, in their order
    goal_x: FloatArray,
    goal_y: FloatArray,
    obstacle_x: FloatArray,
    obstacle_y: FloatArray,
    effective_radius: FloatArray,
    mask: BoolArray,
    x: FloatArray,
    y: FloatArray,
    theta: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, IntArray, FloatArray, FloatArray]:
    """Oracle perception's geometry of all rows (:meth:`BatchPerception.observe`).

    The numpy reference of the compiled twin ``sim.observe`` (:mod:`fuzzynav.fast.sim`).

    Returns:
        ``(bearing, distance, width, threat, d_g, phi_g)``: the obstacles' ``(rows, m)``
        arrays, then the threat index, goal distance and goal bearing per row.
    """
    gx = goal_x - x
    gy = goal_y - y
    dx = obstacle_x - x[:, None]
    dy = obstacle_y - y[:, None]
    bearing = np.arctan2(dy, dx)
    bearing -= theta[:, None]
    np.subtract(bearing, _TWO_PI, out=bearing, where=bearing >= _PI)
    np.add(bearing, _TWO_PI, out=bearing, where=bearing < -_PI)
    distance = np.hypot(dx, dy)
    width = np.arctan2(effective_radius, distance)
    width *= 2.0
    np.minimum(width, _HALF_PI, out=width)
    rows, m = width.shape
    if m:
        score = np.where(mask, np.copysign(width, _HALF_PI - np.abs(bearing)), -np.inf)
        best = score.argmax(axis=1)
        threat = np.where(score[np.arange(rows), best] >= 0.0, best, -1)
    else:
        threat = np.full(rows, -1, dtype=np.intp)
    d_g = np.hypot(gx, gy)
    phi_g = np.asarray(wrap_angle(np.arctan2(gy, gx) - theta), dtype=np.float64)
    return bearing, distance, width, threat, d_g, phi_g


def simulate_batch(
    scenarios: Sequence[Scenario],
    controller: Controller | BatchController,
    *,
    rng: np.random.Generator | None = None,
    record_internals: bool = False,
    inflate: bool | None = None,
    progress: Callable[[int], None] | None = None,
    perception: PerceptionSource | None = None,
    rngs: Sequence[np.random.Generator] | None = None,
    observed: Callable[[int, IntArray, BatchObservation], None] | None = None,
) -> list[Trajectory]:
    """Run ``controller`` in every scenario at once (see the module docstring).

    Args:
        scenarios: the episodes (any mix of obstacle counts, ``dt``, limits).
        controller: a single controller (turned into its batched form by
            :func:`~fuzzynav.controllers.batched.batch_controller`) or a batched one;
            ``reset(len(scenarios))`` is called first.
        rng: unused by oracle perception; with a sensor ``perception`` it is refused
            (one generator cannot give each episode the stream ``simulate`` would): pass
            ``rngs``.
        record_internals: record the controller's internals as columns (as ``simulate``
            does by default; off here to save memory in large batches).
        inflate: perception uses ``r_eff = r_o + r_robot`` (``True``) or ``r_o``
            (``False``); ``None`` (default): each scenario's own ``inflate``.
        progress: called with ``k`` whenever ``k > 0`` episodes have just ended.
        perception: ``None`` or oracle (the default), or a sensor perception
            (``fuzzynav.sensors.make_perception("lidar", faults=...)``), batched by
            :class:`fuzzynav.sensors.batched.BatchSensorPerception`.
        rngs: one generator per scenario for a sensor perception: episode ``i`` draws
            from ``rngs[i]`` exactly what ``simulate(scenarios[i], rng=rngs[i], ...)``
            draws, so its trajectory does not depend on the batch. ``None``: a fresh
            ``np.random.default_rng(0)`` per episode (``simulate``'s default).
        observed: called as ``observed(k, ids, obs)`` with every step's observation of the
            running episodes ``ids`` (row ``j`` is episode ``ids[j]``), before the
            controller sees it; it must not change ``obs`` (``fuzzynav.ros`` records the
            scans of a sensor run with it).

    Returns:
        One trajectory per scenario, in order, each as :func:`~fuzzynav.sim.simulate` would
        record it.

    Raises:
        InputValueError: a scenario number is out of range, or ``rng`` is not a Generator.
        NonFiniteCommandError: the controller returned a non-finite command.
        SimulationError: the controller returned commands of the wrong shape.
    """
    for scenario in scenarios:
        check_scenario(scenario, where="simulate_batch")
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise InputValueError(
            "simulate_batch: rng: expected a numpy.random.Generator or None, "
            f"got {type(rng).__name__}"
        )
    n = len(scenarios)
    if rngs is not None and len(rngs) != n:
        raise InputValueError(
            f"simulate_batch: rngs: expected one generator per scenario ({n}), got {len(rngs)}"
        )
    if n == 0:
        return []
    shaped = [has_shapes(s) for s in scenarios]
    if any(shaped) and not all(shaped):  # a world without shapes has no scan in its oracle
        from fuzzynav.sim.batch_shapes import split_batch  # noqa: PLC0415

        return split_batch(
            simulate_batch,
            scenarios,
            controller,
            shaped,
            rngs,
            observed,
            rng=rng,
            record_internals=record_internals,
            inflate=inflate,
            progress=progress,
            perception=perception,
        )
    plan = plan_of(scenarios)  # None when nothing moves (docs/dynamic.md)
    if plan is not None:
        scenarios = frozen_scenarios(scenarios, plan)
    observer = _observer(scenarios, perception, rng, rngs, inflate)
    batch = batch_controller(controller)
    name = str(getattr(controller, "name", type(controller).__name__))
    run = _Run(
        scenarios,
        batch,
        name,
        record_internals=record_internals,
        progress=progress,
    )
    run.plan = plan
    run.observed = observed
    rows_perception = BatchPerception.from_scenarios(scenarios, inflate=inflate)
    if any(shaped):  # walls, polygons, maps: their batched twins (fuzzynav.sim.batch_shapes)
        from fuzzynav.sim.batch_shapes import with_shapes  # noqa: PLC0415

        rows_perception, observer = with_shapes(rows_perception, observer, scenarios, inflate)
    run.loop(rows_perception, batch, observer)
    return run.trajectories()


Observer = Callable[..., BatchObservation]


def _observer(
    scenarios: Sequence[Scenario],
    perception: PerceptionSource | None,
    rng: np.random.Generator | None,
    rngs: Sequence[np.random.Generator] | None,
    inflate: bool | None,
) -> Observer | None:
    """``None`` for oracle perception, else the batched sensor perception's ``observe``."""
    from fuzzynav.sensors.scan_perception import SensorPerception  # noqa: PLC0415

    if perception is None or getattr(perception, "name", None) == "oracle":
        return None
    if not isinstance(perception, SensorPerception):
        raise InputValueError(
            "simulate_batch: perception: expected oracle or a sensor perception "
            f"(fuzzynav.sensors.make_perception), got {type(perception).__name__}"
        )
    if rng is not None:
        raise InputValueError(
            "simulate_batch: rng: expected rngs (one generator per episode) with a sensor "
            "perception, got one generator for the whole batch"
        )
    from fuzzynav.sensors.batched import BatchSensorPerception  # noqa: PLC0415

    streams = rngs if rngs is not None else [np.random.default_rng(0) for _ in scenarios]
    for i, g in enumerate(streams):
        if not isinstance(g, np.random.Generator):
            raise InputValueError(
                f"simulate_batch: rngs[{i}]: expected a numpy.random.Generator, "
                f"got {type(g).__name__}"
            )
    return BatchSensorPerception(perception, scenarios, streams, inflate).observe


def advance_unicycles(  # noqa: PLR0917  # the loop's state, in its order
    run: _Run,
    k: int,
    ids: IntArray,
    p: BatchPerception,
    pose: tuple[FloatArray, FloatArray, FloatArray],
    command: tuple[object, object],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, BoolArray]:
    """Step the unicycle rows ``ids`` from ``k`` to ``k + 1``; record and test the ends.

    The numpy reference of the compiled twin ``sim.advance`` (:mod:`fuzzynav.fast.sim`):
    the controller's ``command`` checked and saturated (``run.checked``), the step
    (:func:`~fuzzynav.robot.kinematics.step_arrays`), the command at row ``k`` and the new
    pose at row ``k + 1`` of ``run``'s records, then ``run``'s end tests at ``k + 1``
    (obstacles of ``p``, where they are at ``k + 1``).

    Returns:
        The new ``(x, y, theta)``, the saturated ``(v, omega)`` and which rows still run.

    Raises:
        NonFiniteCommandError, SimulationError: as ``run.checked``.
    """
    v, omega = run.checked(*command, k, ids, p)
    x, y, theta = step_arrays(*pose, v, omega, p.dt)
    run.command[:, k, ids] = v, omega
    run.pose[:, k + 1, ids] = x, y, theta
    return x, y, theta, v, omega, run.check_ends(k + 1, ids, p, x, y) == RUNNING


class _Run:
    """The state of one batched run: records of shape ``(max rows, n)`` plus active rows."""

    def __init__(
        self,
        scenarios: Sequence[Scenario],
        batch: BatchController,
        name: str,
        *,
        record_internals: bool,
        progress: Callable[[int], None] | None,
    ) -> None:
        self.scenarios = scenarios
        self.on_end = progress
        self.observed: Callable[[int, IntArray, BatchObservation], None] | None = None
        self.name = name
        self.record_internals = record_internals
        n = len(scenarios)
        self.rules = EpisodeRules.stack([EpisodeRules.from_scenario(s) for s in scenarios])
        self._rules_of: IntArray | None = None  # the rows of _rules, the rules' subset
        self._rules = self.rules
        rows_max = int(self.rules.max_steps.max()) + 1
        self.ring = int(self.rules.stuck_steps.max()) + 1  # best_{k-W} is in a ring of W+1
        self.best = np.zeros((self.ring, n))
        self.pose = np.zeros((3, rows_max, n))
        self.command = np.zeros((2, rows_max, n))
        self.compute = np.zeros((rows_max, n))
        self.internals: dict[str, FloatArray] = {}
        self.steps = np.zeros(n, dtype=np.intp)
        self.outcome = np.full(n, RUNNING, dtype=np.intp)
        # Robot models other than the unicycle (None when every row is a unicycle, so the
        # unicycle's loop is the one it always was).
        robot = BatchRobot.stack([s.robot.model_params for s in scenarios])
        self.robot = None if robot.all_unicycle else robot
        self.steer = np.zeros((rows_max, n)) if self.robot is not None else None
        self.plan: MotionPlan | None = None

    def _at(
        self,
        k: int,
        ids: IntArray,
        p: BatchPerception,
        observer: Observer | None,
        v_last: FloatArray | None = None,
    ) -> BatchPerception:
        """``p`` (and a sensor ``observer``) with the obstacles where they are at ``t_k``.

        A reactive crowd sees the robot at ``t_{k-1}`` setting off at its command ``v``
        there: ``v_last`` when that command is not yet recorded (the fused step records it
        after the obstacles have moved).
        """
        if self.plan is None:
            return p
        seen = None
        if self.plan.reactive and k:  # the robot at t_{k-1}, setting off at its command v
            x, y, theta = self.pose[:, k - 1, ids]
            v = self.command[0, k - 1, ids] if v_last is None else v_last
            seen = np.stack((x, y, v * np.cos(theta), v * np.sin(theta)), axis=1)
        cx, cy = self.plan.positions(k * p.dt, ids, seen)
        move = getattr(getattr(observer, "__self__", None), "move_circles", None)
        if move is not None:
            move(ids, cx, cy)
        return replace(p, obstacle_x=cx, obstacle_y=cy)

    def _clearance(
        self, ids: IntArray, p: BatchPerception, pose: tuple[FloatArray, FloatArray, FloatArray]
    ) -> FloatArray:
        """The footprint's clearance per row: the disc's, the Ackermann car's rectangle's."""
        clearance = p.clearance(pose[0], pose[1])
        if self.robot is None:
            return clearance
        return self.robot.subset(ids).clearance(
            pose, clearance, p.obstacle_x, p.obstacle_y, p.obstacle_radius, p.mask
        )

    def check_ends(  # noqa: PLR0917
        self,
        k: int,
        ids: IntArray,
        p: BatchPerception,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray | None = None,
    ) -> IntArray:
        d_g = np.hypot(p.goal_x - x, p.goal_y - y)
        slot = k % self.ring
        if k == 0:
            self.best[slot, ids] = d_g
        else:
            self.best[slot, ids] = np.minimum(d_g, self.best[(k - 1) % self.ring, ids])
        if ids is not self._rules_of:  # the rows change only when episodes end
            self._rules_of, self._rules = ids, self.rules.subset(ids)
        rules = self._rules
        then = self.best[(k - rules.stuck_steps) % self.ring, ids]
        clearance = p.clearance(x, y) if theta is None else self._clearance(ids, p, (x, y, theta))
        codes = terminal_codes(rules.conditions(k, clearance, d_g, then, self.best[slot, ids]))
        ended = codes != RUNNING
        self.outcome[ids[ended]] = codes[ended]
        self.steps[ids[ended]] = k
        if self.on_end is not None and ended.any():
            self.on_end(int(ended.sum()))
        return codes

    def loop(
        self, p: BatchPerception, batch: BatchController, observer: Observer | None = None
    ) -> None:
        """Step every episode until it ends (``batch.reset(n)`` first)."""
        n = len(self.scenarios)
        ids = np.arange(n)
        x = np.array([float(s.start.x) for s in self.scenarios])
        y = np.array([float(s.start.y) for s in self.scenarios])
        theta = np.array([wrap_angle(float(s.start.theta)) for s in self.scenarios])
        v_prev = np.zeros(n)
        omega_prev = np.zeros(n)
        self.pose[:, 0, :] = x, y, theta
        k = 0
        robot, phi = self.robot, np.zeros(n)
        p = self._at(0, ids, p, observer)
        running = self.check_ends(0, ids, p, x, y, theta) == RUNNING
        batch.reset(n)
        clock = time.perf_counter
        while True:
            if not running.all():
                ids, x, y, theta = ids[running], x[running], y[running], theta[running]
                v_prev, omega_prev, p = v_prev[running], omega_prev[running], p.subset(running)
                if robot is not None:
                    robot, phi = robot.subset(running), phi[running]
            if ids.shape[0] == 0:
                break
            if observer is None:
                obs = p.observe(ids, (x, y, theta), k * p.dt, v_prev, omega_prev)
            else:
                obs = observer(p, ids, (x, y, theta), k * p.dt, v_prev, omega_prev)
            if self.observed is not None:
                self.observed(k, ids, obs)
            tic = clock()
            cmd = batch.command(obs)
            elapsed = clock() - tic
            if robot is None:
                # Saturation, the step, its records and the end tests at k + 1 in one call
                # (compiled with --kernels numba); obstacles first move to where they are
                # at k + 1.
                v_last = None
                if self.plan is not None and self.plan.reactive:  # the command it sets off at
                    v_cmd = np.asarray(cmd.v, dtype=np.float64)
                    if v_cmd.shape == ids.shape:  # else the step below says what is wrong
                        v_last = np.minimum(np.maximum(v_cmd, -p.v_max), p.v_max)
                p = self._at(k + 1, ids, p, observer, v_last)
                advance = kernels.lookup("sim.advance", advance_unicycles)
                x, y, theta, v_prev, omega_prev, running = advance(
                    self, k, ids, p, (x, y, theta), (cmd.v, cmd.omega)
                )
            else:
                v, omega = self.checked(cmd.v, cmd.omega, k, ids, p)
                x, y, theta, phi, v, omega = robot.step(x, y, theta, phi, v, omega, p.dt)
                self.command[:, k, ids] = v, omega
                v_prev, omega_prev = v, omega
                self.pose[:, k + 1, ids] = x, y, theta
                p = self._at(k + 1, ids, p, observer)
                assert self.steer is not None
                self.steer[k + 1, ids] = phi
                running = self.check_ends(k + 1, ids, p, x, y, theta) == RUNNING
            self.compute[k, ids] = elapsed * 1e6 / ids.shape[0]
            if self.record_internals:
                self._record_internals(k, ids, cmd.internals)
            k += 1

    def checked(
        self, v: object, omega: object, k: int, ids: IntArray, p: BatchPerception
    ) -> tuple[FloatArray, FloatArray]:
        """The controller's commands as arrays, refused when not finite, saturated."""
        va, wa = self.commands(v, omega, k, ids)
        bad = ~(np.isfinite(va) & np.isfinite(wa))
        if bad.any():
            j = int(np.argmax(bad))
            scenario = self.scenarios[int(ids[j])].name
            raise NonFiniteCommandError(
                f"simulate_batch: controller {self.name!r} in scenario {scenario!r} at step "
                f"{k} (t={k * float(p.dt[j]):g} s): expected a finite command, got "
                f"v={float(va[j])!r}, omega={float(wa[j])!r}"
            )
        va = np.minimum(np.maximum(va, -p.v_max), p.v_max)
        wa = np.minimum(np.maximum(wa, -p.omega_max), p.omega_max)
        return va, wa

    def commands(
        self, v: object, omega: object, k: int, ids: IntArray
    ) -> tuple[FloatArray, FloatArray]:
        """``v`` and ``omega`` as float arrays of shape ``(rows,)`` (else SimulationError)."""
        rows = ids.shape[0]
        try:
            va = np.asarray(v, dtype=np.float64)
            wa = np.asarray(omega, dtype=np.float64)
        except (TypeError, ValueError):
            va = wa = np.zeros(0)
        if va.shape != (rows,) or wa.shape != (rows,):
            raise SimulationError(
                f"simulate_batch: controller {self.name!r} at step {k}: expected v and "
                f"omega of shape ({rows},), got {np.shape(va)} and {np.shape(wa)}"
            )
        return va, wa

    def _record_internals(self, k: int, ids: IntArray, internals: object) -> None:
        for key, values in dict(internals).items():  # type: ignore[call-overload]
            column = self.internals.get(key)
            if column is None:
                column = np.full(self.compute.shape, np.nan)
                self.internals[key] = column
            try:
                column[k, ids] = np.asarray(values, dtype=np.float64)
            except (TypeError, ValueError):
                raise SimulationError(
                    f"simulate_batch: controller {self.name!r}: internals[{key!r}]: expected "
                    f"numbers of shape ({ids.shape[0]},)"
                ) from None

    def trajectories(self) -> list[Trajectory]:
        """One :class:`Trajectory` per scenario, laid out as ``simulate`` lays it out."""
        reserved = {*BASE_COLUMNS, COMPUTE_COLUMN, "steer"}
        out = []
        for e, scenario in enumerate(self.scenarios):
            steps = int(self.steps[e])
            rows = steps + 1
            last = steps - 1 if steps else None

            def held(
                column: FloatArray, e: int = e, steps: int = steps, rows: int = rows
            ) -> FloatArray:
                values = column[:rows, e].copy()
                values[steps] = column[steps - 1, e] if steps else 0.0
                return values

            compute = self.compute[:rows, e].copy()
            compute[steps] = 0.0
            data: dict[str, object] = {
                "t": np.arange(rows, dtype=np.float64) * float(scenario.dt),
                "x": self.pose[0, :rows, e],
                "y": self.pose[1, :rows, e],
                "theta": self.pose[2, :rows, e],
                "v": held(self.command[0]),
                "omega": held(self.command[1]),
                COMPUTE_COLUMN: compute,
            }
            model = scenario.robot.model_params
            if model.steered and self.steer is not None:
                data["steer"] = self.steer[:rows, e]
            if last is not None:
                for key, column in self.internals.items():
                    name = INTERNAL_PREFIX + key if key in reserved else str(key)
                    data[name] = held(column)
            outcome = OUTCOMES[int(self.outcome[e])]
            out.append(Trajectory(outcome, scenario.name, self.name, data, model.model))  # type: ignore[arg-type]
        return out
