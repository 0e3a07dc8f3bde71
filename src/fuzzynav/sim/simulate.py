"""The simulation loop: the one place where state is carried forward (SPEC sections 2, 3).

Each control step ``k`` (time ``t_k = k dt``):

1. perceive: the observation of the pose at ``t_k`` (oracle perception,
   :mod:`fuzzynav.perception`, unless a ``perception`` such as a sonar or lidar is given,
   :mod:`fuzzynav.sensors`), with the previous applied command as odometry (``v = omega =
   0`` at the start);
2. ``command = controller.command(observation)`` (timed with ``time.perf_counter``);
3. a non-finite ``v`` or ``omega`` raises :class:`NonFiniteCommandError` (never motion);
4. saturate to the robot's limits (same rule as :func:`fuzzynav.robot.kinematics.clamp`);
5. exact unicycle step over ``dt`` (:func:`fuzzynav.robot.kinematics.step`), or the
   step of the scenario's robot model (:func:`fuzzynav.robot.models.model_step`: the
   diff-drive's wheel limits, the tricycle's steering; ``docs/robots.md``);
6. terminal checks at the new pose (:class:`fuzzynav.sim.rules.EpisodeRules`, shared
   with the batched loop), in this order (the first that holds is the outcome):

   - ``collision``: the robot's disc overlaps an obstacle (``d_o < r_o + r_robot``; the
     Ackermann car's rectangle, :mod:`fuzzynav.robot.footprint`);
   - ``reached``: ``d_g < goal.tolerance``;
   - ``stuck``: ``k >= W`` and ``best_{k-W} - best_k < stuck_progress``, where ``best_k``
     is the smallest ``d_g`` over rows ``0..k`` and ``W = round(stuck_window / dt)``;
   - ``timeout``: ``k >= ceil(time_limit / dt)`` (i.e. ``t_k >= time_limit``).

The same checks run on the start pose, so an episode can end with a single row. Exactly
one outcome is set. Randomness: the oracle perception and the paper's controllers are
deterministic; sensor perception draws its noise, drop-outs and faults from ``rng``; when
``None`` a ``np.random.default_rng(0)`` is used, so every run is reproducible by default.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from typing import Protocol

import numpy as np

from fuzzynav.controllers.base import Controller
from fuzzynav.errors import FuzzynavError, InputValueError
from fuzzynav.perception import OraclePerception
from fuzzynav.robot.footprint import rectangle_clearance
from fuzzynav.robot.kinematics import step_xyt, wrap_angle
from fuzzynav.robot.models import model_step
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sensors.scan_perception import Perceiver
from fuzzynav.sim.moving import frozen_scenarios, move_perceiver, move_world, plan_of
from fuzzynav.sim.rules import RUNNING, EpisodeRules, check_scenario, first_outcome
from fuzzynav.sim.trajectory import BASE_COLUMNS, COMPUTE_COLUMN, OUTCOMES, Trajectory
from fuzzynav.world import World

__all__ = ["NonFiniteCommandError", "PerceptionSource", "SimulationError", "simulate"]

#: Steps between two calls of ``simulate(progress=...)``.
PROGRESS_EVERY = 10

# Internals whose key clashes with a trajectory column are recorded under this prefix.
INTERNAL_PREFIX = "internal_"


class PerceptionSource(Protocol):
    """What ``simulate(perception=...)`` takes (:class:`fuzzynav.sensors.Perception`).

    A read-only ``name``, so frozen dataclasses and properties fit (for example
    :func:`fuzzynav.sensors.make_perception`'s results).
    """

    @property
    def name(self) -> str: ...

    def bind(
        self, scenario: Scenario, *, rng: np.random.Generator, inflate: bool = True
    ) -> Perceiver: ...


class SimulationError(FuzzynavError, ValueError):
    """The simulation cannot go on (bad scenario numbers or a misbehaving controller)."""


class NonFiniteCommandError(SimulationError):
    """A controller returned a NaN or infinite ``v`` or ``omega``."""


def simulate(
    scenario: Scenario,
    controller: Controller,
    *,
    rng: np.random.Generator | None = None,
    record_internals: bool = True,
    inflate: bool | None = None,
    perception: PerceptionSource | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Trajectory:
    """Run one episode of ``controller`` in ``scenario`` (see the module docstring).

    Args:
        scenario: the world, the robot, start, goal, ``dt``, time limit, stuck rule.
        controller: anything with ``name``, ``reset()`` and ``command(observation)``;
            ``reset()`` is called first.
        rng: random generator for stochastic perception (unused by oracle perception);
            ``None`` means ``np.random.default_rng(0)``.
        record_internals: record each command's ``internals`` as extra columns (NaN where a
            key is absent at a step; a key equal to a column name is stored as
            ``"internal_" + key``).
        inflate: perception uses ``r_eff = r_o + r_robot`` (``True``) or ``r_o``
            (``False``); ``None`` (default): the scenario's ``inflate`` (``[perception]``).
        perception: how observations are made (``fuzzynav.sensors.make_perception("lidar",
            faults=...)``); ``None`` means oracle perception. It is bound to this episode
            (``perception.bind(scenario, rng=rng, inflate=inflate)``).
        progress: called as ``progress(k, max_steps)`` every :data:`PROGRESS_EVERY` steps
            (``max_steps``: the timeout's step count, an upper bound of the episode's).

    Returns:
        The :class:`~fuzzynav.sim.trajectory.Trajectory` (rows ``0..K``; the last row
        repeats the last command, with ``compute_us = 0``).

    Raises:
        InputValueError: a scenario number is out of range, or ``rng`` is not a Generator.
        NonFiniteCommandError: the controller returned a non-finite command.
        SimulationError: the controller returned something that is not a command.
    """
    check_scenario(scenario)
    if inflate is None:
        inflate = bool(getattr(scenario, "inflate", True))
    if rng is None:
        rng = np.random.default_rng(0)
    elif not isinstance(rng, np.random.Generator):
        raise InputValueError(
            f"simulate: rng: expected a numpy.random.Generator or None, got {type(rng).__name__}"
        )
    name = str(getattr(controller, "name", type(controller).__name__))
    plan = plan_of([scenario])  # None for a static scenario (docs/dynamic.md)
    if plan is not None:
        scenario = frozen_scenarios([scenario], plan)[0]
    perceiver: Perceiver
    if perception is None:
        perceiver = OraclePerception.from_scenario(scenario, inflate=inflate)
    else:
        perceiver = perception.bind(scenario, rng=rng, inflate=inflate)
    world = World.from_scenario(scenario)
    dt = float(scenario.dt)
    v_max = float(scenario.robot.v_max)
    w_max = float(scenario.robot.omega_max)
    gx, gy = float(scenario.goal.x), float(scenario.goal.y)
    rules = EpisodeRules.from_scenario(scenario)
    window = rules.stuck_steps
    model = scenario.robot.model_params
    other_model = model.model != "unicycle"
    clearance = _footprint_clearance(scenario, world)
    track = None
    if plan is not None and not plan.reactive:  # every centre at every t_k = k dt, at once
        steps = np.arange(int(rules.max_steps) + 1)
        times = np.asarray(steps * dt, dtype=np.float64)
        track = plan.positions(times, np.zeros(steps.shape[0], dtype=np.intp))

    x, y = float(scenario.start.x), float(scenario.start.y)
    theta = wrap_angle(float(scenario.start.theta))
    xs, ys, thetas = [x], [y], [theta]
    phi = 0.0  # the steering angle of the steered models (straight ahead at the start)
    phis = [phi]
    vs: list[float] = []
    omegas: list[float] = []
    compute: list[float] = []
    internals: list[Mapping[str, float]] = []
    best: list[float] = []

    def outcome_at(k: int) -> str | None:
        d_g = math.hypot(gx - x, gy - y)
        best.append(min(d_g, best[-1]) if best else d_g)
        code = first_outcome(
            rules.conditions(k, clearance(x, y, theta), d_g, best[max(k - window, 0)], best[k])
        )
        return None if code == RUNNING else OUTCOMES[code]

    controller.reset()
    outcome = outcome_at(0)
    k = 0
    v_prev = omega_prev = 0.0
    clock = time.perf_counter
    while outcome is None:
        obs = perceiver.observe_xyt(x, y, theta, k * dt, v_prev, omega_prev)
        tic = clock()
        cmd = controller.command(obs)
        elapsed = clock() - tic
        try:
            v, omega = float(cmd.v), float(cmd.omega)
        except (AttributeError, TypeError, ValueError):
            raise SimulationError(
                f"simulate: controller {name!r} at step {k} (t={k * dt:g} s): expected a "
                f"Command(v, omega), got {cmd!r}"
            ) from None
        if not (math.isfinite(v) and math.isfinite(omega)):
            raise NonFiniteCommandError(
                f"simulate: controller {name!r} at step {k} (t={k * dt:g} s): expected a "
                f"finite command, got v={v!r}, omega={omega!r}"
            )
        v = min(max(v, -v_max), v_max)
        omega = min(max(omega, -w_max), w_max)
        if other_model:
            x, y, theta, phi, v, omega = model_step(model, x, y, theta, phi, v, omega, dt)
            phis.append(phi)
        else:
            x, y, theta = step_xyt(x, y, theta, v, omega, dt)
        vs.append(v)
        omegas.append(omega)
        compute.append(elapsed * 1e6)
        if record_internals:
            internals.append(dict(cmd.internals))  # a copy: controllers may reuse one dict
        xs.append(x)
        ys.append(y)
        thetas.append(theta)
        v_prev, omega_prev = v, omega
        k += 1
        if plan is not None:  # the obstacles at t_k, for the checks and the next observation
            if track is not None:
                cx, cy = track[0][k], track[1][k]
            else:  # a reactive crowd sees the robot at t_{k-1}, setting off at v
                seen = [xs[-2], ys[-2], v * math.cos(thetas[-2]), v * math.sin(thetas[-2])]
                at = plan.positions(np.array([k * dt]), np.zeros(1, np.intp), np.array([seen]))
                cx, cy = at[0][0], at[1][0]
            world = move_world(world, cx, cy)
            perceiver = move_perceiver(perceiver, cx, cy)
            clearance = _footprint_clearance(scenario, world)
        outcome = outcome_at(k)
        if progress is not None and k % PROGRESS_EVERY == 0:
            progress(k, int(rules.max_steps))

    # The terminal row holds the last command (zero-order hold); 0 when there was none.
    vs.append(vs[-1] if vs else 0.0)
    omegas.append(omegas[-1] if omegas else 0.0)
    compute.append(0.0)
    rows = len(xs)
    data: dict[str, object] = {
        "t": np.arange(rows, dtype=np.float64) * dt,
        "x": xs,
        "y": ys,
        "theta": thetas,
        "v": vs,
        "omega": omegas,
        COMPUTE_COLUMN: compute,
    }
    if model.steered:
        data[STEER_COLUMN] = phis
    if internals:
        internals.append(internals[-1])
        data.update(_internal_columns(internals, name))
    return Trajectory(outcome, scenario.name, name, data, model.model)  # type: ignore[arg-type]


#: The steering angle [rad] of the tricycle and the Ackermann car, a trajectory column.
STEER_COLUMN = "steer"


def _footprint_clearance(
    scenario: Scenario, world: World
) -> Callable[[float, float, float], float]:
    """``clearance(x, y, theta)``: the robot's footprint to the nearest obstacle [m]."""
    robot = scenario.robot
    r_robot = float(robot.radius)
    if robot.model != "ackermann":
        return lambda x, y, _theta: world.point_clearance(x, y, r_robot)
    # The world's circles (where they are now, when they move), in the scenario's order.
    circles = tuple(
        zip(
            world.circle_x.tolist(),
            world.circle_y.tolist(),
            world.circle_radius.tolist(),
            strict=True,
        )
    )
    offset, length, width = 0.5 * robot.wheel_base, robot.length, robot.width
    return lambda x, y, theta: rectangle_clearance(x, y, theta, offset, length, width, circles)


def _internal_columns(
    internals: list[Mapping[str, float]], controller: str
) -> dict[str, np.ndarray]:
    """Columns from per-row internals mappings, keys in order of first appearance."""
    keys: dict[str, None] = {}
    for mapping in internals:
        for key in mapping:
            keys.setdefault(key, None)
    reserved = {*BASE_COLUMNS, COMPUTE_COLUMN, STEER_COLUMN}
    out: dict[str, np.ndarray] = {}
    nan = math.nan
    for key in keys:
        try:
            col = np.array([m.get(key, nan) for m in internals], dtype=np.float64)
        except (TypeError, ValueError):
            raise SimulationError(
                f"simulate: controller {controller!r}: internals[{key!r}]: expected numbers"
            ) from None
        column = INTERNAL_PREFIX + key if key in reserved else str(key)
        out[column] = col
    return out
