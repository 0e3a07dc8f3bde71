"""Batched controllers: one call commands many robots (episodes) at once.

A batch is ``n`` rows, each one episode's current observation. Obstacles are padded to a
common count ``m`` and masked (``obstacle_mask``), so every per-obstacle field has shape
``(n, m)``. Rows carry the index of their episode (``episode``): a batched controller keeps
its per-episode state (the steering potential's turn rate, the pause law's hysteresis) in
arrays indexed by that number, so episodes may end at different times and simply stop
appearing in later batches.

The protocol (:class:`BatchController`)::

    controller.reset(n)                  # n episodes, numbered 0 .. n-1, fresh state
    command = controller.command(obs)    # obs: BatchObservation of some of them
    command.v, command.omega             # shape (rows,), already limited as the
                                         # single controller limits them

:func:`batch_controller` turns any single :class:`~fuzzynav.controllers.base.Controller`
into a batched one, choosing in this order:

1. the controller's own ``batch()`` method, if it has one (how other modules add a
   batched version without touching this file);
2. a vectorised twin (:class:`BatchFuzzy` for ``FuzzyController``, :class:`BatchSteering`
   for ``SteeringPotential`` and ``FajenWarren``, :class:`BatchPotentialField` for ``apf``'s
   ``PotentialField``; exact types only, since a subclass may change ``command``);
3. :class:`Replicated`: ``n`` independent deep copies of the controller, each fed its own
   unpadded :class:`~fuzzynav.controllers.base.Observation` (:meth:`BatchObservation.row`).
   Always correct, as fast as the single controller.

The vectorised twins compute the single controllers' equations in the same order; they
agree with them to rounding (numpy's vectorised ``exp``/``tan`` may differ from ``math`` in
the last bit), which the tests check to ``1e-9`` along whole trajectories.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.controllers.apf import PotentialField
from fuzzynav.controllers.base import Controller, Observation
from fuzzynav.controllers.fuzzy import FuzzyController
from fuzzynav.controllers.potential import FajenWarren, SteeringPotential
from fuzzynav.fuzzy.terms import Term

__all__ = [
    "BatchCommand",
    "BatchController",
    "BatchFuzzy",
    "BatchObservation",
    "BatchPotentialField",
    "BatchSteering",
    "Replicated",
    "batch_controller",
    "masked_column_subtract",
    "masked_column_sum",
    "select_threat",
    "term_degrees",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, slots=True, eq=False)
class BatchObservation:
    """What a batched controller knows at one control step: ``rows`` observations.

    Every field of :class:`~fuzzynav.controllers.base.Observation`, stacked. Shapes:
    ``(rows,)`` for the scalars, ``(rows, m)`` for the per-obstacle arrays (``m`` the
    largest obstacle count of the batch; padded entries hold 0 and are ``False`` in
    ``obstacle_mask``).

    Attributes:
        episode: the episode number of each row (an index into the controller's state).
        t, dt: time [s] and control period [s].
        d_g, phi_g: goal distance [m] and bearing [rad].
        v, omega: odometry: current speed [m/s] and turn rate [rad/s].
        obstacle_bearing, obstacle_distance, obstacle_radius, obstacle_width: as in
            :class:`~fuzzynav.controllers.base.Observation` [rad, m, m, rad].
        obstacle_mask: ``True`` where the entry is a real obstacle.
        threat: column of the most threatening obstacle, ``-1`` when none is in front.
        robot_radius, v_max, omega_max: [m, m/s, rad/s].
    """

    episode: IntArray
    t: FloatArray
    dt: FloatArray
    d_g: FloatArray
    phi_g: FloatArray
    v: FloatArray
    omega: FloatArray
    obstacle_bearing: FloatArray
    obstacle_distance: FloatArray
    obstacle_radius: FloatArray
    obstacle_width: FloatArray
    obstacle_mask: BoolArray
    threat: IntArray
    robot_radius: FloatArray
    v_max: FloatArray
    omega_max: FloatArray

    @property
    def rows(self) -> int:
        """Number of rows (episodes in this batch)."""
        return int(self.episode.shape[0])

    def _at_threat(self, values: FloatArray) -> FloatArray:
        has = self.threat >= 0
        picked = values[np.arange(self.rows), np.where(has, self.threat, 0)] if values.size else 0.0
        return np.where(has, picked, 0.0)

    @property
    def theta_o(self) -> FloatArray:
        """Angular width of each row's most threatening obstacle [rad]; 0 when none, ``(rows,)``."""
        return self._at_threat(self.obstacle_width)

    @property
    def phi_o(self) -> FloatArray:
        """Bearing of each row's most threatening obstacle [rad]; 0 when none, ``(rows,)``."""
        return self._at_threat(self.obstacle_bearing)

    def row(self, j: int) -> Observation:
        """Row ``j`` as a single :class:`~fuzzynav.controllers.base.Observation` (unpadded)."""
        mask = self.obstacle_mask[j]
        arrays = [
            np.ascontiguousarray(a[j][mask])
            for a in (
                self.obstacle_bearing,
                self.obstacle_distance,
                self.obstacle_radius,
                self.obstacle_width,
            )
        ]
        for arr in arrays:
            arr.setflags(write=False)
        return Observation(
            float(self.t[j]),
            float(self.dt[j]),
            float(self.d_g[j]),
            float(self.phi_g[j]),
            float(self.v[j]),
            float(self.omega[j]),
            arrays[0],
            arrays[1],
            arrays[2],
            arrays[3],
            int(self.threat[j]),
            float(self.robot_radius[j]),
            float(self.v_max[j]),
            float(self.omega_max[j]),
        )


@dataclass(frozen=True, slots=True, eq=False)
class BatchCommand:
    """Commands for the rows of a batch: ``v`` [m/s], ``omega`` [rad/s], shape ``(rows,)``.

    ``internals`` maps a name to an array ``(rows,)`` (NaN where a row did not report it).
    """

    v: FloatArray
    omega: FloatArray
    internals: Mapping[str, FloatArray] = field(default_factory=dict)


@runtime_checkable
class BatchController(Protocol):
    """A controller of many episodes at once (see the module docstring)."""

    name: str
    batched: bool  # True: tells batch_controller() that this is already a batch controller

    def reset(self, n: int) -> None: ...

    def command(self, observation: BatchObservation) -> BatchCommand: ...


class Replicated:
    """The generic batched controller: ``n`` deep copies of one single controller.

    Args:
        prototype: the controller to copy; it is never called itself.
    """

    batched = True

    def __init__(self, prototype: Controller) -> None:
        self.prototype = prototype
        self.name = str(getattr(prototype, "name", type(prototype).__name__))
        self._copies: list[Controller] = []

    def reset(self, n: int) -> None:
        """Make ``n`` fresh copies and ``reset()`` each."""
        self._copies = [copy.deepcopy(self.prototype) for _ in range(n)]
        for c in self._copies:
            c.reset()

    def command(self, observation: BatchObservation) -> BatchCommand:
        """Each row's command from its episode's own copy (``Command`` objects unpacked)."""
        rows = observation.rows
        v = np.empty(rows)
        omega = np.empty(rows)
        collected: list[Mapping[str, float]] = []
        for j, e in enumerate(observation.episode.tolist()):
            cmd = self._copies[e].command(observation.row(j))
            v[j] = cmd.v
            omega[j] = cmd.omega
            collected.append(cmd.internals)
        keys: dict[str, None] = {}
        for mapping in collected:
            keys.update(dict.fromkeys(mapping))
        internals = {
            k: np.array([m.get(k, math.nan) for m in collected], dtype=np.float64) for k in keys
        }
        return BatchCommand(v, omega, internals)


class BatchFuzzy:
    """The paper's fuzzy controller (:class:`~fuzzynav.controllers.fuzzy.FuzzyController`),
    vectorised: each of its two Mamdani systems is evaluated once per step for all rows.

    Same equations as the single controller: the ``front`` selection
    (:meth:`select_threat`, :func:`~fuzzynav.controllers.fuzzy.select_threat`'s twin),
    ``omega = clip(omega_g + omega_o)``, speed law ``slow`` or ``pause`` with the same
    hysteresis, kept per episode by obstacle column: the paused obstacle
    ``paused[episode]`` (``-1``: driving) and a boolean matrix ``disarmed[episode,
    obstacle]`` (oracle perception: a column is one obstacle for the whole episode).

    Args:
        controller: the configured single controller whose systems and parameters to use.
    """

    name = "fuzzy"
    batched = True

    def __init__(self, controller: FuzzyController) -> None:
        self.params = controller.params
        self.go_to_target = controller.go_to_target
        self.avoid_obstacle = controller.avoid_obstacle
        self._big = controller._big  # the twin shares the validated term
        self._theta_range = controller._theta_range
        self._pause = self.params.speed_law == "pause"
        self._paused = np.zeros(0, dtype=np.intp)
        self._disarmed = np.zeros((0, 0), dtype=bool)

    def reset(self, n: int) -> None:
        """Forget the pause law's state of ``n`` episodes."""
        self._paused = np.full(n, -1, dtype=np.intp)
        self._disarmed = np.zeros((n, 0), dtype=bool)

    def mu_big(self, theta_o: FloatArray) -> FloatArray:
        """Degree of ``theta_o`` [rad] in ``Big`` (clipped as the engine clips), same shape."""
        if self._theta_range is not None:
            theta_o = np.clip(theta_o, *self._theta_range)
        return kernels.lookup("controllers.term_degrees", term_degrees)(self._big, theta_o)

    def select_threat(self, obs: BatchObservation) -> tuple[IntArray, FloatArray, FloatArray]:
        """Per row ``(column, theta_o, phi_o)`` as the parameter ``front`` says, ``(rows,)``.

        ``column = -1`` and ``theta_o = phi_o = 0`` where there is no candidate; ties go to
        the lowest column (``argmax`` returns the first maximum).
        """
        rows, m = obs.obstacle_width.shape
        if m == 0:
            zeros = np.zeros(rows)
            return np.full(rows, -1, dtype=np.intp), zeros, zeros.copy()
        select = kernels.lookup("controllers.select_threat", select_threat)
        return select(
            obs.obstacle_bearing, obs.obstacle_width, obs.obstacle_mask, self.params.front
        )

    def command(self, observation: BatchObservation) -> BatchCommand:
        """The commands of all rows (see :class:`FuzzyController` for the equations)."""
        p = self.params
        obs = observation
        threat, theta_o, phi_o = self.select_threat(obs)
        omega_g = self.go_to_target.evaluate({"d_g": obs.d_g, "phi_g": obs.phi_g})["omega_g"]
        omega_o = self.avoid_obstacle.evaluate({"theta_o": theta_o, "phi_o": phi_o})["omega_o"]
        mu = self.mu_big(theta_o)
        if self._pause:
            stopped = self._pause_state(obs, threat, phi_o, mu)
            v = np.where(stopped, 0.0, p.v0)
            omega = np.where(stopped, omega_o, omega_g + omega_o)
        else:
            stopped = np.zeros(obs.rows, dtype=bool)
            v = p.v0 * (1.0 - mu)
            omega = omega_g + omega_o
        limit = obs.omega_max
        internals = {
            "d_g": obs.d_g,
            "phi_g": obs.phi_g,
            "theta_o": theta_o,
            "phi_o": phi_o,
            "omega_g": omega_g,
            "omega_o": omega_o,
            "mu_big": mu,
            "paused": stopped.astype(np.float64),
            "threat": threat.astype(np.float64),
        }
        v = np.minimum(np.maximum(v, 0.0), obs.v_max)
        return BatchCommand(v, np.minimum(np.maximum(omega, -limit), limit), internals)

    def _pause_state(
        self, obs: BatchObservation, threat: IntArray, phi_o: FloatArray, mu: FloatArray
    ) -> BoolArray:
        """Advance every row's pause state machine; True where the robot is stopped."""
        p = self.params
        rows, m = obs.obstacle_width.shape
        if self._disarmed.shape[1] < m:
            grown = np.zeros((self._disarmed.shape[0], m), dtype=bool)
            grown[:, : self._disarmed.shape[1]] = self._disarmed
            self._disarmed = grown
        e = obs.episode
        r = np.arange(rows)
        disarmed = self._disarmed[e, :m]
        if m:  # re-arm the obstacles whose own mu_Big fell below pause_exit
            disarmed &= obs.obstacle_mask & (self.mu_big(obs.obstacle_width) >= p.pause_exit)
        paused = self._paused[e].copy()
        if m:
            was = paused >= 0
            col = np.where(was, paused, 0)
            ahead = np.abs(obs.obstacle_bearing[r, col]) < 0.5 * math.pi
            paused = np.where(was & ahead, paused, -1)
            has = threat >= 0
            tcol = np.where(has, threat, 0)
            enter = (
                (paused < 0)
                & has
                & (np.abs(phi_o) < 0.5 * math.pi)
                & (mu >= p.pause_enter)
                & ~disarmed[r, tcol]
            )
            paused = np.where(enter, tcol, paused)
            disarmed[r[enter], tcol[enter]] = True
        self._paused[e] = paused
        self._disarmed[e, :m] = disarmed
        return paused >= 0


class BatchSteering:
    """Fajen & Warren (2003) or its angular-width form ``spf``, vectorised over rows.

    Same law and exponential integrator as
    :class:`~fuzzynav.controllers.potential.FajenWarren` and
    :class:`~fuzzynav.controllers.potential.SteeringPotential`; the state ``omega`` is an
    array over episodes. The repulsion sum runs over the obstacle columns in order (padded
    columns add exactly 0), as the single controllers sum their list.

    Args:
        controller: the configured single controller (its class picks the repulsion).
    """

    batched = True

    def __init__(self, controller: FajenWarren | SteeringPotential) -> None:
        self.params = controller.params
        self.name = controller.name
        self._repulsion: Callable[[BatchObservation], FloatArray] = (
            self._spf if isinstance(controller, SteeringPotential) else self._point
        )
        self._omega = np.zeros(0)

    def reset(self, n: int) -> None:
        """Zero the integrated turn rate of ``n`` episodes."""
        self._omega = np.zeros(n)

    def _point(self, obs: BatchObservation) -> FloatArray:
        """``sum_i k_o phi_i exp(-c3 |phi_i| - c4 d_i)`` per row [rad/s^2]."""
        p = self.params
        phi = obs.obstacle_bearing
        terms = p.k_o * phi * np.exp(-p.c3 * np.abs(phi) - p.c4 * obs.obstacle_distance)
        return kernels.lookup("controllers.masked_column_sum", masked_column_sum)(
            terms, obs.obstacle_mask
        )

    def _spf(self, obs: BatchObservation) -> FloatArray:
        """``sum_i k_o phi_i exp(-c3 max(0, |phi_i| - w_i/2) - c4 d_eq,i)`` per row."""
        p = self.params
        phi, width = obs.obstacle_bearing, obs.obstacle_width
        live = obs.obstacle_mask & (width > 0.0)
        half = 0.5 * np.where(live, width, 1.0)
        d_eq = p.r_ref * (1.0 / np.tan(half) - 1.0)
        outside = np.abs(phi) - half
        terms = p.k_o * phi * np.exp(-p.c3 * np.where(outside > 0.0, outside, 0.0) - p.c4 * d_eq)
        return kernels.lookup("controllers.masked_column_sum", masked_column_sum)(terms, live)

    def command(self, observation: BatchObservation) -> BatchCommand:
        """Integrate every row's steering dynamics over its period; drive at ``v0``."""
        p = self.params
        obs = observation
        e = obs.episode
        omega = self._omega[e]
        goal = p.k_g * obs.phi_g * (np.exp(-p.c1 * obs.d_g) + p.c2)
        forcing = goal - self._repulsion(obs)
        theta_ddot = -p.b * omega + forcing
        if p.b > 0.0:
            decay = np.exp(-p.b * obs.dt)
            new = omega * decay - forcing * np.expm1(-p.b * obs.dt) / p.b
        else:
            new = omega + forcing * obs.dt
        limit = obs.omega_max
        new = np.minimum(np.maximum(new, -limit), limit)
        self._omega[e] = new
        internals = {"phi_g": obs.phi_g, "d_g": obs.d_g, "theta_ddot": theta_ddot, "omega": new}
        return BatchCommand(np.minimum(p.v0, obs.v_max), new, internals)


class BatchPotentialField:
    """Khatib's artificial potential field (:class:`~fuzzynav.controllers.apf.PotentialField`),
    vectorised over rows; memoryless, like the single controller.

    Same force and heading law; the repulsions are subtracted obstacle by obstacle in column
    order (obstacles beyond ``rho0`` and padded columns subtract exactly 0).

    Args:
        controller: the configured single controller.
    """

    name = "apf"
    batched = True

    def __init__(self, controller: PotentialField) -> None:
        self.params = controller.params

    def reset(self, n: int) -> None:
        """Nothing to reset."""

    def command(self, observation: BatchObservation) -> BatchCommand:
        """Track the direction of each row's total force."""
        p = self.params
        obs = observation
        d_g = obs.d_g
        scale = np.where(d_g <= p.d_star, p.k_att, p.k_att * p.d_star / d_g)
        fx = scale * d_g * np.cos(obs.phi_g)
        fy = scale * d_g * np.sin(obs.phi_g)
        rho = obs.obstacle_distance - obs.obstacle_radius - obs.robot_radius[:, None]
        near = obs.obstacle_mask & (rho < p.rho0)
        rho = np.maximum(np.where(near, rho, p.rho0), p.rho_min)
        magnitude = p.k_rep * (1.0 / rho - 1.0 / p.rho0) / (rho * rho)
        phi = obs.obstacle_bearing
        subtract = kernels.lookup("controllers.masked_column_subtract", masked_column_subtract)
        rx, ry = subtract(magnitude * np.cos(phi), magnitude * np.sin(phi), near)
        fx, fy = fx + rx, fy + ry
        error = np.arctan2(fy, fx)
        limit = obs.omega_max
        omega = np.minimum(np.maximum(p.k_heading * error, -limit), limit)
        v = np.minimum(p.v0, obs.v_max) * np.maximum(0.0, np.cos(error))
        internals = {"f_x": fx, "f_y": fy, "f_rep": np.hypot(rx, ry), "heading_error": error}
        return BatchCommand(v, omega, internals)


def select_threat(
    bearing: FloatArray, width: FloatArray, mask: BoolArray, front: str
) -> tuple[IntArray, FloatArray, FloatArray]:
    """Per row of ``(rows, m >= 1)`` obstacles ``(column, theta_o, phi_o)`` for ``front``.

    The numpy body of :meth:`BatchFuzzy.select_threat` (its compiled twin:
    ``fuzzynav.fast.controllers``).
    """
    rows = bearing.shape[0]
    if front == "all":
        score = np.where(mask, width, -np.inf)
    elif front == "cone":
        score = np.where(mask & (np.abs(bearing) <= 0.5 * math.pi), width, -np.inf)
    else:  # cos
        ahead = np.abs(bearing) < 0.5 * math.pi
        score = np.where(mask, np.where(ahead, width * np.cos(bearing), 0.0), -np.inf)
    col = np.argmax(score, axis=1)
    r = np.arange(rows)
    best = score[r, col]
    has = best > 0.0 if front == "cos" else np.isfinite(best)
    theta_o = np.where(has, best, 0.0)
    phi_o = np.where(has, bearing[r, col], 0.0)
    return np.where(has, col, -1).astype(np.intp), theta_o, phi_o


def term_degrees(term: Term, x: FloatArray) -> FloatArray:
    """``term``'s degrees at ``x`` (any shape), as the term computes them on arrays.

    Compiled twin (Triangle and Trapezoid): ``fuzzynav.fast.controllers``.
    """
    return np.asarray(term(x), dtype=np.float64)


def masked_column_sum(terms: FloatArray, mask: BoolArray) -> FloatArray:
    """Row sums of ``terms`` where ``mask`` (``(rows, m)``), column by column from ``0.0``.

    The single controllers add their obstacles one by one from ``0.0``; numpy's pairwise
    ``sum`` would add them in another order (a different rounding). Compiled twin:
    ``fuzzynav.fast.controllers``.
    """
    masked = np.where(mask, terms, 0.0)
    total = np.zeros(terms.shape[0])
    for j in range(terms.shape[1]):
        total += masked[:, j]
    return total


def masked_column_subtract(
    x: FloatArray, y: FloatArray, mask: BoolArray
) -> tuple[FloatArray, FloatArray]:
    """``0.0`` minus the entries of ``x`` and of ``y`` where ``mask``, column by column.

    How :class:`BatchPotentialField` subtracts its repulsions (the single controller's
    order). Compiled twin: ``fuzzynav.fast.controllers``.
    """
    push_x = np.where(mask, x, 0.0)
    push_y = np.where(mask, y, 0.0)
    rx = np.zeros(x.shape[0])
    ry = np.zeros(x.shape[0])
    for j in range(x.shape[1]):
        rx -= push_x[:, j]
        ry -= push_y[:, j]
    return rx, ry


def batch_controller(controller: Controller | BatchController) -> BatchController:
    """The batched form of ``controller`` (see the module docstring for the choice).

    A :class:`BatchController` given here (anything whose ``reset`` takes ``n``; detected
    by a ``batched = True`` class attribute) is returned as is.
    """
    if getattr(controller, "batched", False):
        return controller  # type: ignore[return-value]
    own = getattr(controller, "batch", None)
    if callable(own):
        made: BatchController = own()
        return made
    kind: type = type(controller)
    if kind is FuzzyController:
        return BatchFuzzy(controller)  # type: ignore[arg-type]
    if kind in (SteeringPotential, FajenWarren):
        return BatchSteering(controller)  # type: ignore[arg-type]
    if kind is PotentialField:
        return BatchPotentialField(controller)  # type: ignore[arg-type]
    return Replicated(controller)  # type: ignore[arg-type]
