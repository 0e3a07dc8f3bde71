"""The dynamic window approach vectorised across episodes (:class:`BatchDynamicWindow`).

Same equations as :class:`fuzzynav.controllers.dwa.DynamicWindow` (its module docstring),
for all rows of a :class:`~fuzzynav.controllers.batched.BatchObservation` at once: the
window grids are ``(rows, S)`` arrays (``S = n_v n_omega``), and the clearance is computed
for the *near* (row, obstacle) pairs only, flattened into one ``(P, S)`` array and reduced
per row with ``np.minimum.reduceat``.

**Culling is exact.** An arc of path length ``s`` ends within ``s`` of the robot, so it
cannot meet a grown circle whose surface lies farther than ``dist_max`` (``d_o - R >
dist_max``): that obstacle's meeting length is ``> dist_max`` and is capped to
``dist_max`` anyway. Such pairs are dropped (with a margin of 1e-6 m for rounding); the
minimum over the remaining ones is the single controller's minimum over all of them
(a minimum does not depend on the order of its terms), so the clearance, the scores and
the chosen sample are the single controller's.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.controllers.batched import BatchCommand, BatchObservation
from fuzzynav.controllers.dwa import (
    _K_FLOOR,
    DynamicWindow,
    away_side,
    line_clearance,
    pick_best,
    window_samples,
)

__all__ = ["BatchDynamicWindow", "batch_arc_clearance"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_TWO_PI = 2.0 * math.pi
#: Pairs with ``d_o - R <= dist_max + _CULL_MARGIN`` are kept [m] (rounding headroom).
_CULL_MARGIN = 1e-6
#: The pre-test's curvature interval is widened by this, relative and absolute [1/m].
_INTERVAL_SLACK = 1e-7
#: Pairs with ``|c|^2 - R^2 <= _NEAR_SURFACE |c|^2`` keep every sample (at the surface).
_NEAR_SURFACE = 1e-9


def batch_arc_clearance(  # noqa: PLR0917  # the arcs, the pairs and the cap
    v: FloatArray,
    omega: FloatArray,
    pair_row: IntArray,
    ox: FloatArray,
    oy: FloatArray,
    radius: FloatArray,
    cap: float,
) -> FloatArray:
    """:func:`fuzzynav.controllers.dwa.arc_clearance` for many rows at once.

    Args:
        v, omega: each row's samples, shape ``(rows, S)``; ``v >= 0``.
        pair_row: the row of each (row, obstacle) pair, shape ``(P,)``, ascending.
        ox, oy, radius: the pairs' obstacle centres (robot frame) and grown radii ``(P,)``.
        cap: the largest value returned [m].

    Returns:
        Shape ``(rows, S)`` [m], in ``[0, cap]``: per row, the minimum over its pairs.
    """
    rows = v.shape[0]
    moving = v > 0.0
    if pair_row.shape[0] == 0:
        return np.full(v.shape, cap)
    with np.errstate(divide="ignore", invalid="ignore"):
        k_all = np.where(moving, omega / np.where(moving, v, 1.0), 0.0)
    straight = k_all == 0.0
    k_all = np.where(np.abs(k_all) < _K_FLOOR, np.where(k_all < 0.0, -_K_FLOOR, _K_FLOOR), k_all)
    s_count = v.shape[1]
    # The exact pre-test by inversion: the circle of curvature k through the robot (tangent
    # to its heading) maps under p -> p / |p|^2 to the line y = k / 2, and the grown circle
    # (centre c, radius R, h = |c|^2 - R^2 > 0) to the disc of centre c / h, radius R / h;
    # so they meet iff k lies in [2 (c_y - R) / h, 2 (c_y + R) / h]. Only those samples
    # (the interval widened for rounding; every sample when the robot is at or inside the
    # surface) get the exact formulas below, elementwise as the single controller
    # computes them: the others cannot meet this obstacle (their length is inf).
    oo = ox * ox + oy * oy
    h = oo - radius * radius
    with np.errstate(divide="ignore", invalid="ignore"):
        k_lo, k_hi = 2.0 * (oy - radius) / h, 2.0 * (oy + radius) / h
    slack = _INTERVAL_SLACK * (np.abs(k_lo) + np.abs(k_hi)) + _INTERVAL_SLACK
    every = ~(h > _NEAR_SURFACE * oo)
    k_lo = np.where(every, -np.inf, k_lo - slack)
    k_hi = np.where(every, np.inf, k_hi + slack)
    k = k_all[pair_row]  # (P, S)
    cand = np.flatnonzero((k >= k_lo[:, None]) & (k <= k_hi[:, None]))
    p_i, s_i = np.divmod(cand, s_count)
    kc = k.ravel()[cand]
    oxc, oyc, rc = ox[p_i], oy[p_i], radius[p_i]
    ak = np.abs(kc)
    rho_c = 1.0 / ak
    dist_c = np.hypot(oxc, oyc - 1.0 / kc)
    rho_minus_d = (2.0 * oyc / kc - (oxc * oxc + oyc * oyc)) / (rho_c + dist_c)
    num = (rc - rho_minus_d) * (rc + rho_minus_d)
    den = (rho_c + dist_c + rc) * (rho_c + dist_c - rc)
    hit = num >= 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        gamma = 2.0 * np.arctan(np.sqrt(np.where(hit, num, 0.0) / den))
    delta = np.arctan2(ak * oxc, 1.0 - kc * oyc)
    near = np.minimum(np.mod(delta - gamma, _TWO_PI), np.mod(delta + gamma, _TWO_PI))
    length = np.where(hit, near * rho_c, np.inf)
    per_row = np.full(rows * s_count, np.inf)
    with np.errstate(invalid="ignore"):  # NaN from inside a circle, as in the single path
        np.minimum.at(per_row, pair_row[p_i] * s_count + s_i, length)
    per_row = per_row.reshape(rows, s_count)
    if straight.any():  # omega = 0: the straight line's formula, as the single controller
        line = np.full(rows, np.inf)
        np.minimum.at(line, pair_row, line_clearance(ox, oy, radius))
        per_row = np.where(straight, line[:, None], per_row)
    return np.where(moving, np.minimum(per_row, cap), cap)


class BatchDynamicWindow:
    """:class:`~fuzzynav.controllers.dwa.DynamicWindow` for a batch (module docstring).

    Stateless, like the single controller.

    Args:
        controller: the configured single controller whose parameters and grid to use.
    """

    name = "dwa"
    batched = True

    def __init__(self, controller: DynamicWindow) -> None:
        self.params = controller.params
        self._n_v, self._n_w = controller._n_v, controller._n_w
        self._fv = controller._fv
        self._gw = controller._gw

    def reset(self, n: int) -> None:
        """Nothing to reset."""

    def command(self, observation: BatchObservation) -> BatchCommand:
        """Every row's best admissible sample (see the single controller).

        With the numba backend (:mod:`fuzzynav.kernels`), its compiled twin
        :func:`fuzzynav.fast.dwa.batch_command` computes the same numbers.
        """
        return kernels.lookup("dwa.batch_command", _numpy_command)(self, observation)


def _numpy_command(self: BatchDynamicWindow, observation: BatchObservation) -> BatchCommand:
    """:meth:`BatchDynamicWindow.command` with numpy (the reference of the twin)."""
    p, o = self.params, observation
    v_top = np.minimum(p.v0, o.v_max)
    v_lo = np.minimum(np.maximum(0.0, o.v - p.a_max * o.dt), v_top)
    v_hi = np.maximum(np.minimum(v_top, o.v + p.a_max * o.dt), v_lo)
    w_lo = np.minimum(np.maximum(-o.omega_max, o.omega - p.alpha_max * o.dt), o.omega_max)
    w_hi = np.maximum(np.minimum(o.omega_max, o.omega + p.alpha_max * o.dt), w_lo)
    v = v_lo[:, None] + (v_hi - v_lo)[:, None] * self._fv
    omega = window_samples(w_lo, w_hi, self._gw)
    reach = o.obstacle_radius + (o.robot_radius[:, None] + p.margin)
    keep = o.obstacle_mask & (o.obstacle_distance - reach <= p.dist_max + _CULL_MARGIN)
    pair_row, pair_col = np.nonzero(keep)
    bearing = o.obstacle_bearing[pair_row, pair_col]
    distance = o.obstacle_distance[pair_row, pair_col]
    ox, oy = distance * np.cos(bearing), distance * np.sin(bearing)
    v_next = v_lo + (v_hi - v_lo) / (self._n_v - 1) if self._n_v > 1 else v_hi
    v_arc = np.where(v > 0.0, v, v_next[:, None])
    dist = batch_arc_clearance(
        v_arc, omega, pair_row, ox, oy, reach[pair_row, pair_col], p.dist_max
    )
    t = p.heading_time
    # The pose after heading_time: the trigonometry depends on omega only, so it is
    # computed on the n_omega distinct turn rates of each row and broadcast over the
    # n_v speeds (the same elementwise values as on the full grid).
    rows, n_v, n_w = o.rows, self._n_v, self._n_w
    w1 = omega[:, :n_w]
    h1 = 0.5 * w1 * t
    with np.errstate(divide="ignore", invalid="ignore"):
        sinc1 = np.where(h1 == 0.0, 1.0, np.sin(h1) / h1)
    cos1, sin1 = np.cos(h1), np.sin(h1)
    s = (v * t).reshape(rows, n_v, n_w) * sinc1[:, None, :]
    x = (s * cos1[:, None, :]).reshape(rows, n_v * n_w)
    y = (s * sin1[:, None, :]).reshape(rows, n_v * n_w)
    gx = (o.d_g * np.cos(o.phi_g))[:, None]
    gy = (o.d_g * np.sin(o.phi_g))[:, None]
    err = np.arctan2(gy - y, gx - x) - omega * t
    err = np.abs(np.mod(np.abs(err) + math.pi, _TWO_PI) - math.pi)
    heading = 1.0 - err / math.pi
    velocity = v / p.v0
    admissible = v * o.dt[:, None] + v * v / (2.0 * p.a_max) <= dist
    score = p.alpha * heading + p.beta * (dist / p.dist_max) + p.gamma * velocity
    score = np.where(admissible, score, -np.inf)
    any_ok = admissible.any(axis=1)
    w = self._n_w
    away = away_side(o.obstacle_distance, o.obstacle_radius, o.obstacle_bearing, o.obstacle_mask)
    best = pick_best(score, v, omega, away)
    stuck = ~any_ok  # none admissible: brake (rows are independent: only those rows)
    if stuck.any():
        best[stuck] = pick_best(dist[stuck, :w], v[stuck, :w], omega[stuck, :w], away[stuck])
    r = np.arange(o.rows)
    internals = {
        "dist": dist[r, best],
        "score": score[r, best],
        "admissible": np.count_nonzero(admissible, axis=1).astype(np.float64),
    }
    return BatchCommand(v[r, best], omega[r, best], internals)
