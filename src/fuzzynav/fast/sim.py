"""Compiled twins of the batched simulator's per-step work (area ``sim``).

Two twins, each replacing a numpy reference in :mod:`fuzzynav.sim.batch`:

* ``sim.observe`` (:func:`fuzzynav.sim.batch.observe_arrays`, oracle perception): one
  compiled pass computes every offset, distance and goal vector; **numpy's**
  ``arctan2`` then runs once on all of them stacked (numba's ``atan2`` is libm's, which
  differs from numpy's vectorised one in the last bit; numpy's is elementwise, so stacking
  changes nothing); a second compiled pass folds the bearings, caps the widths, picks the
  threat and wraps the goal bearing.
* ``sim.advance`` (:func:`fuzzynav.sim.batch.advance_unicycles`): the commands' check
  and saturation, the exact unicycle step
  (:func:`fuzzynav.robot.kinematics.step_arrays`), the records of the command and pose,
  the best-distance ring, the clearance and the end tests
  (:meth:`fuzzynav.sim.rules.EpisodeRules.conditions`, in
  :data:`~fuzzynav.sim.rules.PRIORITY` order), all rows in one call.

Both compute with the same operations in the same order as numpy (``+ - * /``,
``hypot``, ``sin``, ``cos``, the floored ``%``, comparisons), and numba's ``sin``,
``cos`` and ``hypot`` equal numpy's on this platform, so the twins are bit-identical to the
references (``tests/fast/test_sim.py``).
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

from fuzzynav import kernels
from fuzzynav.sim.rules import COLLISION, REACHED, RUNNING, STUCK, TIMEOUT

__all__ = ["advance_unicycles", "observe_arrays", "register"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_SINC_SERIES_BELOW = 1e-3  # fuzzynav.robot.kinematics._SINC_SERIES_BELOW
_RUNNING, _COLLISION, _REACHED, _STUCK, _TIMEOUT = RUNNING, COLLISION, REACHED, STUCK, TIMEOUT


@numba.njit(cache=True)
def _wrap(a: float) -> float:
    """:func:`fuzzynav.robot.kinematics.wrap_angle` of one float (numpy's ``mod``)."""
    if -_PI <= a < _PI:
        return a
    w = (a + _PI) % _TWO_PI - _PI  # Python's float %, as numpy's mod: fmod, sign of 2 pi
    return -_PI if w >= _PI else w


@numba.njit(cache=True)
def _offsets(goal_x, goal_y, ox, oy, r_eff, x, y):  # type: ignore[no-untyped-def]  # noqa: PLR0917
    rows, m = ox.shape
    num = np.empty((rows, 2 * m + 1))
    den = np.empty((rows, 2 * m + 1))
    distance = np.empty((rows, m))
    d_g = np.empty(rows)
    for i in range(rows):
        xi, yi = x[i], y[i]
        for j in range(m):
            dx = ox[i, j] - xi
            dy = oy[i, j] - yi
            d = math.hypot(dx, dy)
            num[i, j] = dy
            den[i, j] = dx
            num[i, m + j] = r_eff[i, j]
            den[i, m + j] = d
            distance[i, j] = d
        gx = goal_x[i] - xi
        gy = goal_y[i] - yi
        num[i, 2 * m] = gy
        den[i, 2 * m] = gx
        d_g[i] = math.hypot(gx, gy)
    return num, den, distance, d_g


@numba.njit(cache=True)
def _fold(angles, theta, mask):  # type: ignore[no-untyped-def]
    rows, m = mask.shape
    bearing = np.empty((rows, m))
    width = np.empty((rows, m))
    threat = np.empty(rows, dtype=np.intp)
    phi_g = np.empty(rows)
    for i in range(rows):
        th = theta[i]
        best = -1
        top = -np.inf
        for j in range(m):
            b = angles[i, j] - th
            if b >= _PI:
                b -= _TWO_PI
            if b < -_PI:
                b += _TWO_PI
            bearing[i, j] = b
            w = angles[i, m + j] * 2.0
            w = min(w, _HALF_PI)
            width[i, j] = w
            score = math.copysign(w, _HALF_PI - abs(b)) if mask[i, j] else -np.inf
            if best < 0 or score > top:  # numpy's argmax: the first of the largest
                best, top = j, score
        threat[i] = best if best >= 0 and top >= 0.0 else -1
        phi_g[i] = _wrap(angles[i, 2 * m] - th)
    return bearing, width, threat, phi_g


def observe_arrays(  # noqa: PLR0917  # the reference's signature
    goal_x: Any,
    goal_y: Any,
    obstacle_x: Any,
    obstacle_y: Any,
    effective_radius: Any,
    mask: Any,
    x: Any,
    y: Any,
    theta: Any,
) -> tuple[Any, Any, Any, Any, Any, Any]:
    """The twin of :func:`fuzzynav.sim.batch.observe_arrays` (same arguments and results)."""
    num, den, distance, d_g = _offsets(
        goal_x, goal_y, obstacle_x, obstacle_y, effective_radius, x, y
    )
    angles = np.arctan2(num, den)  # numpy's, as the reference's (see the module docstring)
    bearing, width, threat, phi_g = _fold(angles, theta, mask)
    return bearing, distance, width, threat, d_g, phi_g


@numba.njit(cache=True)
def _advance(  # type: ignore[no-untyped-def]  # noqa: PLR0917
    x, y, theta, v, omega, dt, ids, k, goal_x, goal_y, ox, oy, radius, mask, robot_radius,
    v_max, omega_max, best, max_steps, stuck_steps, stuck_progress, tolerance, stuck_rule,
    pose, command, outcome, steps,
):  # fmt: skip
    rows, m = ox.shape
    ring = best.shape[0]
    k1 = k + 1
    x1 = np.empty(rows)
    y1 = np.empty(rows)
    t1 = np.empty(rows)
    v1 = np.empty(rows)
    w1 = np.empty(rows)
    running = np.empty(rows, dtype=np.bool_)
    for i in range(rows):  # nothing is written before every command is known finite
        if not (math.isfinite(v[i]) and math.isfinite(omega[i])):
            return x1, y1, t1, v1, w1, running, 0, i
    ended = 0
    for i in range(rows):
        e = ids[i]
        # saturation: numpy's maximum / minimum (the second operand on ties: signed zeros)
        lo = -v_max[i]
        vi = v[i] if v[i] > lo else lo
        vi = vi if vi < v_max[i] else v_max[i]
        lo = -omega_max[i]
        wi = omega[i] if omega[i] > lo else lo
        wi = wi if wi < omega_max[i] else omega_max[i]
        dti = dt[i]
        v1[i], w1[i] = vi, wi
        # step_arrays
        h = 0.5 * wi * dti
        h2 = h * h
        small = abs(h) < _SINC_SERIES_BELOW
        sinc = 1.0 - h2 / 6.0 + h2 * h2 / 120.0 if small else math.sin(h) / h
        s = vi * dti * sinc
        mid = theta[i] + h
        xn = x[i] + s * math.cos(mid)
        yn = y[i] + s * math.sin(mid)
        tn = _wrap(theta[i] + wi * dti)
        x1[i], y1[i], t1[i] = xn, yn, tn
        command[0, k, e] = vi
        command[1, k, e] = wi
        pose[0, k1, e] = xn
        pose[1, k1, e] = yn
        pose[2, k1, e] = tn
        # check_ends at k + 1
        d_g = math.hypot(goal_x[i] - xn, goal_y[i] - yn)
        slot = k1 % ring
        now = min(d_g, best[k % ring, e])  # np.minimum: no NaN here (finite poses)
        best[slot, e] = now
        then = best[(k1 - stuck_steps[e]) % ring, e]
        gap = np.inf
        for j in range(m):
            if mask[i, j]:
                g = math.hypot(ox[i, j] - xn, oy[i, j] - yn) - radius[i, j]
                gap = min(gap, g)
        clearance = gap - robot_radius[i]
        if clearance < 0.0:
            code = _COLLISION
        elif d_g < tolerance[e]:
            code = _REACHED
        elif k1 >= stuck_steps[e] and then - now < stuck_progress[e] and stuck_rule[e]:
            code = _STUCK
        elif k1 >= max_steps[e]:
            code = _TIMEOUT
        else:
            code = _RUNNING
        running[i] = code == _RUNNING
        if code != _RUNNING:
            outcome[e] = code
            steps[e] = k1
            ended += 1
    return x1, y1, t1, v1, w1, running, ended, -1


def advance_unicycles(  # noqa: PLR0917  # the reference's signature
    run: Any, k: int, ids: Any, p: Any, pose: tuple[Any, Any, Any], command: tuple[Any, Any]
) -> tuple[Any, Any, Any, Any, Any, Any]:
    """The twin of :func:`fuzzynav.sim.batch.advance_unicycles` (same arguments, results)."""
    v, omega = run.commands(*command, k, ids)
    rules = run.rules
    x, y, theta, v, omega, running, ended, bad = _advance(
        *pose, v, omega, p.dt, ids, k, p.goal_x, p.goal_y, p.obstacle_x, p.obstacle_y,
        p.obstacle_radius, p.mask, p.robot_radius, p.v_max, p.omega_max, run.best,
        rules.max_steps, rules.stuck_steps, rules.stuck_progress, rules.tolerance,
        rules.stuck_rule, run.pose, run.command, run.outcome, run.steps,
    )  # fmt: skip
    if bad >= 0:
        run.checked(*command, k, ids, p)  # raises the numpy path's NonFiniteCommandError
        raise AssertionError(f"sim.advance: row {bad}: a non-finite command passed the check")
    if ended and run.on_end is not None:
        run.on_end(int(ended))
    return x, y, theta, v, omega, running


def register() -> None:
    """Install the twins (:func:`fuzzynav.fast.install`)."""
    kernels.register("sim.observe", observe_arrays)
    kernels.register("sim.advance", advance_unicycles)
