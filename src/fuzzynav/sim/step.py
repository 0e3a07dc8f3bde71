"""One control step of many episodes at once: the step-wise form of the batched loop.

:func:`fuzzynav.sim.batch.simulate_batch` runs whole episodes with a controller inside its
loop. An agent that chooses the commands itself (a reinforcement-learning policy, the
Gymnasium environments of :mod:`fuzzynav.gym`) needs the loop's body on its own:

    state = initial_state(params, x, y, theta)      # the episodes at step k = 0
    obs = params.perception.observe(...)            # oracle perception (BatchPerception)
    state, info = transition(state, command, dt, params)

:func:`transition` does, for every row, what one iteration of ``simulate_batch`` does after
the controller has answered (same equations, same order, same terminal rules):

1. refuse non-finite commands (:class:`~fuzzynav.sim.simulate.NonFiniteCommandError`);
2. saturate them to each robot's limits;
3. the exact unicycle step (:func:`fuzzynav.robot.kinematics.step_arrays`), or each
   row's robot model (:meth:`fuzzynav.robot.models.BatchRobot.step`) when a scenario
   names one (``params.robot``; ``state.phi`` holds the steering angles);
4. the terminal tests at the new poses, :meth:`fuzzynav.sim.rules.EpisodeRules.conditions`
   with :func:`fuzzynav.sim.rules.terminal_codes` (collision, reached, stuck, timeout).

Unlike ``simulate_batch`` each row has its own step counter ``k`` (rows restart at
different times), and rows that have ended stay where they are (their outcome is kept)
until :func:`reset_rows` starts them again, possibly in another world
(:func:`set_params_rows`).

State: every field of :class:`BatchState` is a new array after :func:`transition` except
``best``, the ring of best goal distances that the stuck rule reads ``W`` steps back; it is
``(ring, n)`` and updated in place (copying it every step would cost more than the step).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynav.robot.kinematics import step_arrays, wrap_angle
from fuzzynav.robot.models import BatchRobot
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim.batch import BatchPerception
from fuzzynav.sim.rules import RUNNING, EpisodeRules, check_scenario, terminal_codes
from fuzzynav.sim.simulate import NonFiniteCommandError, SimulationError

__all__ = [
    "BatchState",
    "StepInfo",
    "StepParams",
    "initial_state",
    "reset_rows",
    "set_params_rows",
    "transition",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True, slots=True, eq=False)
class StepParams:
    """The constant parameters of ``n`` episodes.

    Attributes:
        perception: goals, obstacles (padded to ``m`` columns and masked), robot radius,
            limits and ``dt`` per row (:class:`~fuzzynav.sim.batch.BatchPerception`).
        rules: step budget and terminal thresholds as arrays ``(n,)``
            (:class:`~fuzzynav.sim.rules.EpisodeRules`).
        robot: the rows' robot models, or ``None`` when every row is a unicycle.
    """

    perception: BatchPerception
    rules: EpisodeRules
    robot: BatchRobot | None = None

    @property
    def n(self) -> int:
        return int(self.perception.goal_x.shape[0])

    @property
    def columns(self) -> int:
        """``m``, the padded obstacle count."""
        return int(self.perception.mask.shape[1])

    @classmethod
    def from_scenarios(
        cls,
        scenarios: Sequence[Scenario],
        *,
        inflate: bool = True,
        stuck: bool = True,
        columns: int | None = None,
    ) -> StepParams:
        """Stack ``scenarios`` (each checked by :func:`~fuzzynav.sim.rules.check_scenario`).

        Args:
            scenarios: one per row.
            inflate: perception's ``r_eff = r_o + r_robot`` (default) or ``r_o``.
            stuck: apply the no-progress rule; without it the rule's window is set past the
                time limit, so it never holds (the rule itself is unchanged).
            columns: pad the obstacles to this many columns (default: the largest count).

        Raises:
            InputValueError: a scenario number is out of range.
            SimulationError: a scenario has more obstacles than ``columns``.
        """
        for scenario in scenarios:
            check_scenario(scenario, where="transition")
            if getattr(scenario, "dynamic", False):
                raise SimulationError(
                    f"transition: scenario {scenario.name!r}: expected static obstacles (the "
                    "step-wise API does not move obstacles yet; simulate and simulate_batch do)"
                )
        perception = BatchPerception.from_scenarios(scenarios, inflate=inflate)
        m = perception.mask.shape[1]
        if columns is not None and columns != m:
            if m > columns:
                raise SimulationError(
                    f"transition: expected at most {columns} obstacles per scenario, got {m}"
                )
            perception = _pad_columns(perception, columns)
        rules = EpisodeRules.stack([EpisodeRules.from_scenario(s) for s in scenarios])
        if not stuck:
            rules = EpisodeRules(
                rules.max_steps, rules.max_steps + 1, rules.stuck_progress, rules.tolerance
            )
        robot = BatchRobot.stack([s.robot.model_params for s in scenarios])
        return cls(perception, rules, None if robot.all_unicycle else robot)

    @property
    def ring(self) -> int:
        """Rows of the best-distance ring: the longest window the stuck rule can reach, + 1."""
        window = np.minimum(self.rules.stuck_steps, self.rules.max_steps)
        return int(window.max(initial=0)) + 1


def _pad_columns(p: BatchPerception, m: int) -> BatchPerception:
    n, have = p.mask.shape

    def pad(a: Any) -> Any:
        out = np.zeros((n, m), dtype=a.dtype)
        out[:, :have] = a
        return out

    return BatchPerception(
        p.goal_x,
        p.goal_y,
        pad(p.obstacle_x),
        pad(p.obstacle_y),
        pad(p.obstacle_radius),
        pad(p.effective_radius),
        pad(p.mask),
        p.robot_radius,
        p.v_max,
        p.omega_max,
        p.dt,
    )


def set_params_rows(params: StepParams, rows: IntArray, source: StepParams) -> None:
    """Write ``source``'s rows (in order) into ``params``'s rows ``rows``, in place.

    Raises:
        SimulationError: ``source`` has more obstacle columns or a longer stuck window
            than ``params`` holds.
    """
    if source.columns > params.columns:
        raise SimulationError(
            f"transition: expected at most {params.columns} obstacles, got {source.columns}"
        )
    if source.ring > params.ring:
        raise SimulationError(
            f"transition: expected a stuck window of at most {params.ring - 1} steps, "
            f"got {source.ring - 1}"
        )
    if (source.robot is None) != (params.robot is None):
        raise SimulationError(
            "transition: expected the same kind of robot rows (unicycles only, or models)"
        )
    if source.columns < params.columns:
        source = StepParams(
            _pad_columns(source.perception, params.columns), source.rules, source.robot
        )
    for name in BatchPerception.__slots__:
        getattr(params.perception, name)[rows] = getattr(source.perception, name)
    for name in EpisodeRules.__slots__:
        getattr(params.rules, name)[rows] = getattr(source.rules, name)
    if params.robot is not None and source.robot is not None:
        for name in BatchRobot.__slots__:
            getattr(params.robot, name)[rows] = getattr(source.robot, name)


@dataclass(frozen=True, slots=True, eq=False)
class BatchState:
    """Where ``n`` episodes are.

    Attributes:
        x, y, theta: poses [m, m, rad], shape ``(n,)``.
        v, omega: the command applied in the last step (0 at the start), the odometry the
            next observation reports [m/s, rad/s].
        k: step counter per row (``t = k dt``).
        best: ``(ring, n)``: the best (smallest) goal distance of rows ``0..k`` is at
            ``best[k % ring]`` (updated in place by :func:`transition`).
        outcome: :data:`~fuzzynav.sim.rules.RUNNING` or an outcome code per row.
        phi: the steering angles [rad] of steered robots (0 for the others), or ``None``
            when every row is a unicycle.
    """

    x: FloatArray
    y: FloatArray
    theta: FloatArray
    v: FloatArray
    omega: FloatArray
    k: IntArray
    best: FloatArray
    outcome: IntArray
    phi: FloatArray | None = None

    @property
    def pose(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        return self.x, self.y, self.theta


@dataclass(frozen=True, slots=True, eq=False)
class StepInfo:
    """By-products of a step at the new poses, shape ``(n,)``.

    Attributes:
        d_g: goal distance [m].
        clearance: robot surface to the nearest obstacle surface [m] (``inf`` without).
        ended: rows whose episode ended in this step.
    """

    d_g: FloatArray
    clearance: FloatArray
    ended: NDArray[np.bool_]


def _ends(  # noqa: PLR0917
    params: StepParams,
    k: IntArray,
    x: FloatArray,
    y: FloatArray,
    best: FloatArray,
    theta: FloatArray | None = None,
) -> tuple[IntArray, FloatArray, FloatArray]:
    """Update the ring at ``k`` and return the terminal codes, ``d_g`` and the clearance."""
    p, rules = params.perception, params.rules
    ring = best.shape[0]
    cols = np.arange(k.shape[0])
    d_g = np.hypot(p.goal_x - x, p.goal_y - y)
    slot = k % ring
    previous = best[(k - 1) % ring, cols]
    best[slot, cols] = np.where(k == 0, d_g, np.minimum(d_g, previous))
    then = best[(k - rules.stuck_steps) % ring, cols]
    clearance = p.clearance(x, y)
    if params.robot is not None and theta is not None:
        clearance = params.robot.clearance(
            (x, y, theta), clearance, p.obstacle_x, p.obstacle_y, p.obstacle_radius, p.mask
        )
    codes = terminal_codes(rules.conditions(k, clearance, d_g, then, best[slot, cols]))  # type: ignore[arg-type]
    return codes, d_g, clearance


def initial_state(
    params: StepParams, x: FloatArray, y: FloatArray, theta: FloatArray
) -> BatchState:
    """The episodes at their start poses (``k = 0``, no command yet), start rules applied."""
    n = params.n
    x = np.asarray(x, dtype=np.float64).copy()
    y = np.asarray(y, dtype=np.float64).copy()
    theta = np.asarray(wrap_angle(np.asarray(theta, dtype=np.float64)), dtype=np.float64)
    theta = np.broadcast_to(theta, (n,)).copy()
    k = np.zeros(n, dtype=np.intp)
    best = np.zeros((params.ring, n))
    outcome, _, _ = _ends(params, k, x, y, best, theta)
    phi = None if params.robot is None else np.zeros(n)
    return BatchState(x, y, theta, np.zeros(n), np.zeros(n), k, best, outcome, phi)


def reset_rows(
    state: BatchState,
    rows: IntArray,
    params: StepParams,
    start: tuple[FloatArray, FloatArray, FloatArray],
) -> BatchState:
    """``state`` with rows ``rows`` restarted at ``start = (x, y, theta)`` (each ``(r,)``).

    ``params`` must already hold the rows' (new) parameters (:func:`set_params_rows`).
    """
    x, y, theta, v, omega = (
        a.copy() for a in (state.x, state.y, state.theta, state.v, state.omega)
    )
    k, outcome = state.k.copy(), state.outcome.copy()
    x[rows], y[rows] = start[0], start[1]
    theta[rows] = wrap_angle(np.asarray(start[2], dtype=np.float64))
    v[rows] = omega[rows] = 0.0
    k[rows] = 0
    robot = None if params.robot is None else params.robot.subset(rows)
    sub = StepParams(params.perception.subset(rows), params.rules.subset(rows), robot)
    ring = np.zeros((state.best.shape[0], rows.shape[0]))
    outcome[rows], _, _ = _ends(sub, k[rows], x[rows], y[rows], ring, theta[rows])
    state.best[:, rows] = ring
    phi = None
    if state.phi is not None:
        phi = state.phi.copy()
        phi[rows] = 0.0
    return BatchState(x, y, theta, v, omega, k, state.best, outcome, phi)


def transition(
    state: BatchState, command: tuple[FloatArray, FloatArray], dt: FloatArray, params: StepParams
) -> tuple[BatchState, StepInfo]:
    """Apply ``command = (v, omega)`` (each ``(n,)``) for ``dt`` [s] to every running row.

    Rows that had already ended keep their pose, odometry, counter and outcome.

    Returns:
        The new state and the :class:`StepInfo` at the new poses.

    Raises:
        SimulationError: the commands do not have shape ``(n,)``.
        NonFiniteCommandError: a running row's command is NaN or infinite.
    """
    n = params.n
    try:
        v = np.asarray(command[0], dtype=np.float64)
        omega = np.asarray(command[1], dtype=np.float64)
    except (TypeError, ValueError):
        v = omega = np.zeros(0)
    if v.shape != (n,) or omega.shape != (n,):
        raise SimulationError(
            f"transition: expected v and omega of shape ({n},), got {v.shape} and {omega.shape}"
        )
    running = state.outcome == RUNNING
    bad = running & ~(np.isfinite(v) & np.isfinite(omega))
    if bad.any():
        j = int(np.argmax(bad))
        raise NonFiniteCommandError(
            f"transition: row {j} at step {int(state.k[j])}: expected a finite command, got "
            f"v={float(v[j])!r}, omega={float(omega[j])!r}"
        )
    p = params.perception
    v = np.where(running, np.minimum(np.maximum(v, -p.v_max), p.v_max), state.v)
    omega = np.where(running, np.minimum(np.maximum(omega, -p.omega_max), p.omega_max), state.omega)
    phi = state.phi
    if params.robot is None or phi is None:
        x1, y1, t1 = step_arrays(state.x, state.y, state.theta, v, omega, dt)
    else:
        dts = np.broadcast_to(np.asarray(dt, dtype=np.float64), (n,))
        x1, y1, t1, phi1, v1, w1 = params.robot.step(
            state.x, state.y, state.theta, phi, v, omega, dts
        )
        phi = np.where(running, phi1, phi)
        v = np.where(running, v1, v)
        omega = np.where(running, w1, omega)
    x = np.where(running, x1, state.x)
    y = np.where(running, y1, state.y)
    theta = np.where(running, t1, state.theta)
    k = state.k + running
    codes, d_g, clearance = _ends(params, k, x, y, state.best, theta)
    outcome = np.where(running, codes, state.outcome)
    ended = running & (outcome != RUNNING)
    return BatchState(x, y, theta, v, omega, k, state.best, outcome, phi), StepInfo(
        d_g, clearance, ended
    )
