"""Dynamic window approach (``dwa``): Fox, Burgard & Thrun (1997), vectorised and exact.

Robot frame (x ahead, y left), from the observation only. Each control step:

1. **Dynamic window** around the current ``(v, omega)`` (odometry in the observation),
   reachable within one control period ``dt`` under the acceleration limits::

       v     in [max(0, v - a_max dt),             min(v0, v_max, v + a_max dt)]
       omega in [max(-omega_max, omega - alpha_max dt), min(omega_max, omega + alpha_max dt)]

   sampled on an ``n_v x n_omega`` grid: ``v`` by ``linspace``, ``omega`` as the window's
   centre plus its half-width times a grid of ``[-1, 1]`` that is odd to the bit
   (``g_j = -g_{n-1-j}``), so the mirrored window has the mirrored samples exactly.
2. **Clearance** ``dist(v, omega)``: the path length along the circular arc of curvature
   ``k = omega / v`` (a straight line for ``omega = 0``) until the robot's disc, grown by a
   safety ``margin``, first meets an obstacle, *exact* (arc-circle intersection, no time
   stepping), capped at ``dist_max``. With obstacle ``i`` at
   ``o = d_o,i (cos phi_o,i, sin phi_o,i)``, ``R = r_i + r_robot + margin``, the arc's
   centre ``(0, 1/k)``, ``rho = 1/|k|`` and ``D`` the distance from the arc's centre to
   ``o``, the arc meets the grown circle at the swept angles ``delta +- gamma`` (mod
   ``2 pi``), in the direction of travel, with::

       delta = atan2(|k| o_x, 1 - k o_y)                       (angle of o around the centre)
       rho - D = (2 o_y / k - |o|^2) / (rho + D)               (no cancellation for k -> 0)
       tan(gamma / 2) = sqrt((R - (rho - D)) (R + (rho - D)) / ((rho + D + R) (rho + D - R)))

   (the half-angle law of cosines in the triangle arc centre, obstacle centre, meeting
   point; no meeting when ``|rho - D| > R``). ``dist = min_i min(delta +- gamma) / |k|``.
   ``|k|`` is floored at ``1e-12``, where the same formulas give the straight line to
   rounding. ``omega = 0`` itself takes the straight line's own formula, the first
   non-negative of ``o_x -+ sqrt(R^2 - o_y^2)`` (even in ``o_y``: a floored arc would bend
   to one side). All samples and obstacles at once: ``(S, n)``.
   A standing sample (``v = 0``, the window's lowest row when it reaches 0) is given the
   ``dist`` of the arc it would start on, that of the next row's speed: turning on the spot
   never collides, and scoring it ``dist_max`` would make standing still the best choice
   next to any obstacle (measured: the robot never left the start of some random worlds).
3. **Admissible** velocities: those that can stop before the collision. The paper's
   ``v <= sqrt(2 a_max dist)`` assumes braking starts at once; here the command is held
   for one period first, so the condition is ``v dt + v^2 / (2 a_max) <= dist``.
4. **Objective** (each term in ``[0, 1]``, as the paper normalises them)::

       G = alpha heading + beta dist / dist_max + gamma v / v0
       heading = 1 - |wrap(bearing of the goal from the pose reached after heading_time
                  on the arc, minus the heading there)| / pi

   The paper's weights ``alpha = 2, beta = 0.2, gamma = 0.2`` (its 0.25 s cycle) leave the
   robot creeping towards the obstacle in ``paper/a``-``f`` with a 0.01 s window (measured:
   ``stuck`` in all six). The defaults ``alpha = 1, beta = 2, gamma = 2`` are chosen on
   worlds 0-39 of the tuning seed 1000 (SPEC 11 v2; ``benchmarks/tune_baselines.py``,
   ``docs/bench.md``): 39 of 40 reached; version 1's ``1 / 1 / 1`` had been chosen on
   worlds of seed 0, which the reported table uses. The paper smooths
   ``G`` over the window; with a window one control period wide the grid is already
   smooth, so no smoothing is applied. The command is the admissible sample of largest
   ``G``. When none is admissible the robot brakes hardest: the lowest ``v`` with the
   ``omega`` of largest ``dist``.
5. **Ties** (equal ``G``, or equal ``dist`` when braking) are broken so that the mirrored
   world gives the mirrored choice: the lowest ``v``, then the smallest ``|omega|``, then
   the turn away from the nearest obstacle (smallest ``d_o - r_o``; the first listed of
   equals). Only when that obstacle is dead ahead or behind (``phi_o = 0`` or ``-pi``), or
   there is none, does the right turn (``omega < 0``) win: the one rule that is not
   mirror-symmetric, reached only when the nearest obstacle lies exactly on the heading
   line (as in a world symmetric about it: an obstacle on the start-goal line). Such ties
   are common, not rare: at the start the goal is dead ahead, and a sample and its mirror
   image both get ``dist = dist_max`` and the same heading term. The heading error is
   wrapped as ``|err|`` so that it is the same number for ``+-err``.

Reference:
    D. Fox, W. Burgard and S. Thrun, "The dynamic window approach to collision avoidance",
    IEEE Robotics & Automation Magazine 4(1), 1997, pp. 23-33.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import NDArray

from fuzzynav.controllers.base import Observation
from fuzzynav.controllers.params import ControllerParameterError, build_params, number
from fuzzynav.robot.types import Command

if TYPE_CHECKING:
    from fuzzynav.controllers.batched_dwa import BatchDynamicWindow

__all__ = [
    "DWAEvaluation",
    "DynamicWindow",
    "DynamicWindowParams",
    "arc_clearance",
    "away_side",
    "line_clearance",
    "odd_grid",
    "pick_best",
    "window_samples",
]

FloatArray = NDArray[np.float64]

_TWO_PI = 2.0 * math.pi
# Curvatures below this [1/m] are floored to it: the arc formulas then give the straight
# line to rounding (over dist_max the arc deviates from it by dist^2 k / 2 < 1e-12 m).
_K_FLOOR = 1e-12


@dataclass(frozen=True, slots=True)
class DynamicWindowParams:
    """Limits, sampling and weights of :class:`DynamicWindow` (defaults: docs/controllers.md).

    ``n_v`` and ``n_omega`` are integers (declared as numbers, checked when the controller
    is made).
    """

    v0: float = number(0.3, "m/s", "largest speed sampled", strict_minimum=True, minimum=0.0)
    a_max: float = number(
        1.0, "m/s^2", "linear acceleration and braking limit", strict_minimum=True, minimum=0.0
    )
    alpha_max: float = number(
        20.0, "rad/s^2", "angular acceleration limit", strict_minimum=True, minimum=0.0
    )
    n_v: float = number(7, "-", "speed samples in the window", minimum=1, maximum=101)
    n_omega: float = number(21, "-", "turn-rate samples in the window", minimum=1, maximum=201)
    heading_time: float = number(1.0, "s", "prediction time of the heading term", minimum=0.0)
    dist_max: float = number(
        1.0, "m", "cap of the clearance term", strict_minimum=True, minimum=0.0
    )
    margin: float = number(
        0.05, "m", "safety margin added to every inflated obstacle in dist", minimum=0.0
    )
    alpha: float = number(1.0, "-", "weight of the heading term (paper: 2)", minimum=0.0)
    beta: float = number(2.0, "-", "weight of the clearance term (paper: 0.2)", minimum=0.0)
    gamma: float = number(2.0, "-", "weight of the velocity term (paper: 0.2)", minimum=0.0)


@dataclass(frozen=True, slots=True, eq=False)
class DWAEvaluation:
    """Every sample of one step, flattened, shape ``(S,)`` each (``S = n_v n_omega``).

    Attributes:
        v, omega: the sampled command [m/s, rad/s].
        dist: path length along the arc to the first collision [m], capped at
            ``dist_max`` (for ``v = 0``: along the arc of the next speed sample).
        clearance, heading, velocity: the normalised terms [-].
        admissible: ``v dt + v^2 / (2 a_max) <= dist``.
        score: the objective ``G`` (``-inf`` where not admissible).
        best: index of the chosen sample.
    """

    v: FloatArray
    omega: FloatArray
    dist: FloatArray
    clearance: FloatArray
    heading: FloatArray
    velocity: FloatArray
    admissible: NDArray[np.bool_]
    score: FloatArray
    best: int


def arc_clearance(  # noqa: PLR0917  # the command and the obstacles, in equation order
    v: FloatArray, omega: FloatArray, ox: FloatArray, oy: FloatArray, radius: FloatArray, cap: float
) -> FloatArray:
    """Path length along each arc until it meets an inflated circle (module docstring).

    Args:
        v, omega: commands, shape ``(S,)`` [m/s, rad/s]; ``v >= 0``.
        ox, oy: obstacle centres in the robot frame, shape ``(n,)`` [m].
        radius: inflated radii ``r_i + r_robot``, shape ``(n,)`` [m].
        cap: the largest value returned [m].

    Returns:
        Shape ``(S,)`` [m], in ``[0, cap]``.
    """
    if ox.shape[0] == 0:
        return np.full(v.shape, cap)
    moving = v > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(moving, omega / np.where(moving, v, 1.0), 0.0)
    straight = k == 0.0
    k = np.where(np.abs(k) < _K_FLOOR, np.where(k < 0.0, -_K_FLOOR, _K_FLOOR), k)[:, None]
    ak = np.abs(k)
    rho = 1.0 / ak
    dy = oy - 1.0 / k
    dist_c = np.hypot(ox, dy)
    rho_minus_d = (2.0 * oy / k - (ox * ox + oy * oy)) / (rho + dist_c)
    num = (radius - rho_minus_d) * (radius + rho_minus_d)
    den = (rho + dist_c + radius) * (rho + dist_c - radius)  # 0 only when touching
    hit = num >= 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        gamma = 2.0 * np.arctan(np.sqrt(np.where(hit, num, 0.0) / den))
    delta = np.arctan2(ak * ox, 1.0 - k * oy)
    near = np.minimum(np.mod(delta - gamma, _TWO_PI), np.mod(delta + gamma, _TWO_PI))
    length = np.where(hit, near * rho, np.inf).min(axis=1)
    if straight.any():
        length[straight] = line_clearance(ox, oy, radius).min()
    return np.where(moving, np.minimum(length, cap), cap)


def line_clearance(ox: FloatArray, oy: FloatArray, radius: FloatArray) -> FloatArray:
    """Path length along the heading (``omega = 0``) to each grown circle, ``inf`` if none.

    The first non-negative of ``o_x -+ sqrt(R^2 - o_y^2)`` (from inside a circle, the far
    crossing, as the arc formulas give): even in ``o_y``, so a mirrored obstacle gives the
    same number to the bit.
    """
    disc = radius * radius - oy * oy
    root = np.sqrt(np.maximum(disc, 0.0))
    first, second = ox - root, ox + root
    length = np.where(first >= 0.0, first, np.where(second >= 0.0, second, np.inf))
    return np.asarray(np.where(disc >= 0.0, length, np.inf), dtype=np.float64)


def odd_grid(n: int) -> FloatArray:
    """``n`` points from -1 to 1, evenly spaced, with ``g[j] == -g[n - 1 - j]`` exactly."""
    if n == 1:
        return np.zeros(1)
    g = np.linspace(-1.0, 1.0, n)
    return np.asarray(0.5 * (g - g[::-1]), dtype=np.float64)


def window_samples(w_lo: FloatArray, w_hi: FloatArray, grid: FloatArray) -> FloatArray:
    """The turn-rate samples ``centre + half-width * grid`` of windows ``(rows,)``: ``(rows, G)``.

    Mirror-exact: ``(-w_hi, -w_lo)`` gives the negated samples in reverse order (the centre
    and half-width are then exactly negated and unchanged). The ends are the window's own.
    """
    centre = (0.5 * (w_lo + w_hi))[:, None]
    half = (0.5 * (w_hi - w_lo))[:, None]
    omega = np.clip(centre + half * grid, w_lo[:, None], w_hi[:, None])
    omega = np.where(grid == -1.0, w_lo[:, None], omega)
    return np.asarray(np.where(grid == 1.0, w_hi[:, None], omega), dtype=np.float64)


def away_side(
    distance: FloatArray, radius: FloatArray, bearing: FloatArray, mask: NDArray[np.bool_]
) -> FloatArray:
    """Per row of ``(rows, n)`` obstacle arrays: the sign of a turn away from the nearest
    obstacle (smallest ``d - r``, the first of equals; ``mask`` marks real ones), ``-1`` for
    one on the left, ``+1`` on the right, ``0`` for one dead ahead or behind, or none.
    Mirror-equivariant: negated bearings give the negated sign.
    """
    if distance.shape[1] == 0:
        return np.zeros(distance.shape[0])
    surface = np.where(mask, distance - radius, np.inf)
    nearest = surface.argmin(axis=1)
    phi = np.take_along_axis(bearing, nearest[:, None], axis=1)[:, 0]
    side = -np.sign(phi)
    return np.asarray(np.where(mask.any(axis=1) & (np.abs(phi) < math.pi), side, 0.0))


def pick_best(
    score: FloatArray, v: FloatArray, omega: FloatArray, away: FloatArray
) -> NDArray[np.intp]:
    """Per row of ``(rows, S)`` arrays: the index of the largest ``score`` (NaN counts as
    the largest, as in ``argmax``), ties to the lowest ``v``, then the smallest ``|omega|``,
    then the turn to the side ``away`` (``(rows,)``: ``+1`` left, ``-1`` right, from
    :func:`away_side`), or for ``away = 0`` to the right, then the first.
    """
    key = np.where(np.isnan(score), np.inf, score)
    tied = key == key.max(axis=1, keepdims=True)
    low_v = np.where(tied, v, np.inf).min(axis=1, keepdims=True)
    tied &= v == low_v
    turn = np.abs(omega)
    low_turn = np.where(tied, turn, np.inf).min(axis=1, keepdims=True)
    tied &= turn == low_turn
    side = np.where(away == 0.0, -1.0, away)[:, None]
    preferred = tied & (omega * side > 0.0)
    return np.asarray(
        np.where(preferred.any(axis=1), preferred.argmax(axis=1), tied.argmax(axis=1))
    )


class DynamicWindow:
    """The dynamic window approach (``dwa``; see the module docstring).

    Stateless (the window comes from the observation's ``v, omega``). ``internals``:
    ``dist`` and ``score`` of the chosen sample, ``admissible`` (the count).

    Args:
        **params: any of :class:`DynamicWindowParams` (``n_v``, ``n_omega`` integers).
    """

    name: ClassVar[str] = "dwa"
    summary: ClassVar[str] = "dynamic window approach (Fox, Burgard & Thrun 1997), exact arcs"
    Params: ClassVar[type[DynamicWindowParams]] = DynamicWindowParams

    def __init__(self, **params: object) -> None:
        self.params = build_params(DynamicWindowParams, self.name, params)
        for key in ("n_v", "n_omega"):
            value = getattr(self.params, key)
            if value != int(value):
                raise ControllerParameterError(
                    f"controller 'dwa': parameter {key}: expected an integer, got {value!r}"
                )
        self._n_v, self._n_w = int(self.params.n_v), int(self.params.n_omega)
        # The grids, made once: fractions in [0, 1] of the speed window's width, and the
        # odd grid of [-1, 1] across the turn-rate window (mirror-exact samples).
        fv = np.linspace(0.0, 1.0, self._n_v) if self._n_v > 1 else np.ones(1)
        self._fv = np.repeat(fv, self._n_w)
        self._gw = np.tile(odd_grid(self._n_w), self._n_v)

    def reset(self) -> None:
        """Nothing to reset (the window comes from the observation)."""

    def batch(self) -> BatchDynamicWindow:
        """The batched twin (:func:`fuzzynav.controllers.batched.batch_controller` uses it)."""
        from fuzzynav.controllers.batched_dwa import BatchDynamicWindow  # noqa: PLC0415

        return BatchDynamicWindow(self)

    def window(self, observation: Observation) -> tuple[float, float, float, float]:
        """``(v_lo, v_hi, omega_lo, omega_hi)`` of the dynamic window."""
        p, o = self.params, observation
        v_top = min(p.v0, o.v_max)
        v_lo = min(max(0.0, o.v - p.a_max * o.dt), v_top)
        v_hi = max(min(v_top, o.v + p.a_max * o.dt), v_lo)
        w_lo = min(max(-o.omega_max, o.omega - p.alpha_max * o.dt), o.omega_max)
        w_hi = max(min(o.omega_max, o.omega + p.alpha_max * o.dt), w_lo)
        return v_lo, v_hi, w_lo, w_hi

    def evaluate(self, observation: Observation) -> DWAEvaluation:
        """Score every sample of the window (module docstring)."""
        p, o = self.params, observation
        v_lo, v_hi, w_lo, w_hi = self.window(o)
        v = v_lo + (v_hi - v_lo) * self._fv
        omega = window_samples(np.array([w_lo]), np.array([w_hi]), self._gw)[0]
        bearing, distance = o.obstacle_bearing, o.obstacle_distance
        ox, oy = distance * np.cos(bearing), distance * np.sin(bearing)
        reach = o.obstacle_radius + (o.robot_radius + p.margin)
        # A standing sample (v = 0, only the window's lowest row) is scored by the arc it
        # would start on: that of the next row's speed (rotation alone never collides).
        v_next = v_lo + (v_hi - v_lo) / (self._n_v - 1) if self._n_v > 1 else v_hi
        v_arc = np.where(v > 0.0, v, v_next)
        dist = arc_clearance(v_arc, omega, ox, oy, reach, p.dist_max)
        # Pose after heading_time on the arc (exact unicycle step from the origin).
        t = p.heading_time
        h = 0.5 * omega * t
        sinc = np.sinc(h / math.pi)  # numpy's sinc is sin(pi x) / (pi x)
        s = v * t * sinc
        x, y = s * np.cos(h), s * np.sin(h)
        gx, gy = o.d_g * math.cos(o.phi_g), o.d_g * math.sin(o.phi_g)
        err = np.arctan2(gy - y, gx - x) - omega * t
        err = np.abs(np.mod(np.abs(err) + math.pi, _TWO_PI) - math.pi)  # the same for +-err
        heading = 1.0 - err / math.pi
        velocity = v / p.v0
        admissible = v * o.dt + v * v / (2.0 * p.a_max) <= dist
        clearance = dist / p.dist_max
        score = p.alpha * heading + p.beta * clearance + p.gamma * velocity
        score = np.where(admissible, score, -np.inf)
        # None admissible: brake hardest, towards the most open arc among the slowest.
        away = away_side(
            distance[None], o.obstacle_radius[None], bearing[None], np.ones((1, len(bearing)), bool)
        )
        if admissible.any():
            best = int(pick_best(score[None], v[None], omega[None], away)[0])
        else:
            w = self._n_w
            best = int(pick_best(dist[None, :w], v[None, :w], omega[None, :w], away)[0])
        return DWAEvaluation(v, omega, dist, clearance, heading, velocity, admissible, score, best)

    def command(self, observation: Observation) -> Command:
        """The best admissible sample of the window (module docstring)."""
        ev = self.evaluate(observation)
        b = ev.best
        internals = {
            "dist": float(ev.dist[b]),
            "score": float(ev.score[b]),
            "admissible": float(np.count_nonzero(ev.admissible)),
        }
        return Command(float(ev.v[b]), float(ev.omega[b]), internals)
