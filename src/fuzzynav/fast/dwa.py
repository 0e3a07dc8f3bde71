"""Compiled twin of the batched dynamic window (area ``dwa``): one step in two kernels.

:meth:`fuzzynav.controllers.batched_dwa.BatchDynamicWindow.command` computes with numpy;
:func:`batch_command` computes the same numbers with two numba kernels and three numpy
calls between them, bit for bit (``tests/fast/test_dwa.py``):

1. :func:`_prepare`: the window and its samples, the culled (row, obstacle) pairs, the
   exact pre-test of every (pair, sample), and for the surviving ones every term of the
   arc formulas up to the arguments of ``atan`` and ``atan2``; the pose after
   ``heading_time`` and the arguments of the heading's ``atan2``.
2. numpy: ``atan`` and the two ``atan2`` (numba's differ from numpy's in the last bit on
   this machine; ``sin``, ``cos``, ``hypot`` and ``sqrt`` are the same,
   and ``np.mod`` is :func:`fuzzynav.fast._npmath.mod`).
3. :func:`_choose`: the meeting lengths and their per-row minimum (NaN propagates, as in
   ``np.minimum.at``), the straight line, the cap, the objective, admissibility and the
   tie rules of :func:`fuzzynav.controllers.dwa.pick_best` and ``away_side``.

Every expression keeps the numpy path's operations in its order; only the elementwise
loops are fused. Minima are exact whatever the order of their terms.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np

from fuzzynav import kernels
from fuzzynav.controllers.batched import BatchCommand, BatchObservation
from fuzzynav.controllers.batched_dwa import _CULL_MARGIN, _INTERVAL_SLACK, _NEAR_SURFACE
from fuzzynav.controllers.dwa import _K_FLOOR
from fuzzynav.fast._npmath import maximum as _maximum
from fuzzynav.fast._npmath import minimum as _minimum
from fuzzynav.fast._npmath import mod as _mod

if TYPE_CHECKING:
    from fuzzynav.controllers.batched_dwa import BatchDynamicWindow

__all__ = ["batch_command", "register"]

_TWO_PI = 2.0 * math.pi
_PI = math.pi


@numba.njit(cache=True, error_model="numpy")
def _prepare(  # noqa: PLR0917  # pragma: no cover - compiled
    par: np.ndarray,
    fv: np.ndarray,
    gw: np.ndarray,
    n_v: int,
    n_w: int,
    ov: np.ndarray,
    ow: np.ndarray,
    dt: np.ndarray,
    v_max: np.ndarray,
    omega_max: np.ndarray,
    d_g: np.ndarray,
    phi_g: np.ndarray,
    robot_radius: np.ndarray,
    bearing: np.ndarray,
    distance: np.ndarray,
    radius: np.ndarray,
    mask: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """Step 1 (module docstring). ``par``: v0, a_max, alpha_max, margin, dist_max, t."""
    v0, a_max, alpha_max, margin, dist_max, t = par[0], par[1], par[2], par[3], par[4], par[5]
    rows, m = distance.shape
    s_count = fv.shape[0]
    v = np.empty((rows, s_count))
    omega = np.empty((rows, s_count))
    k_all = np.empty((rows, s_count))
    straight = np.zeros((rows, s_count), dtype=np.bool_)
    moving = np.zeros((rows, s_count), dtype=np.bool_)
    dy = np.empty((rows, s_count))
    dx = np.empty((rows, s_count))
    sin1, cos1, sinc1 = np.empty(n_w), np.empty(n_w), np.empty(n_w)
    for r in range(rows):
        v_top = _minimum(v0, v_max[r])
        v_lo = _minimum(_maximum(0.0, ov[r] - a_max * dt[r]), v_top)
        v_hi = _maximum(_minimum(v_top, ov[r] + a_max * dt[r]), v_lo)
        w_lo = _minimum(_maximum(-omega_max[r], ow[r] - alpha_max * dt[r]), omega_max[r])
        w_hi = _maximum(_minimum(omega_max[r], ow[r] + alpha_max * dt[r]), w_lo)
        v_next = v_lo + (v_hi - v_lo) / (n_v - 1) if n_v > 1 else v_hi
        centre = 0.5 * (w_lo + w_hi)
        half = 0.5 * (w_hi - w_lo)
        gx = d_g[r] * math.cos(phi_g[r])
        gy = d_g[r] * math.sin(phi_g[r])
        for s in range(s_count):
            vs = v_lo + (v_hi - v_lo) * fv[s]
            g = gw[s]
            ws = _minimum(_maximum(centre + half * g, w_lo), w_hi)
            if g == -1.0:
                ws = w_lo
            if g == 1.0:
                ws = w_hi
            v[r, s] = vs
            omega[r, s] = ws
            v_arc = vs if vs > 0.0 else v_next
            mv = v_arc > 0.0
            k = ws / v_arc if mv else 0.0
            moving[r, s] = mv
            straight[r, s] = k == 0.0
            if abs(k) < _K_FLOOR:
                k = -_K_FLOOR if k < 0.0 else _K_FLOOR
            k_all[r, s] = k
        for s in range(n_w):  # the pose after t: its trigonometry depends on omega only
            h1 = 0.5 * omega[r, s] * t
            sin1[s] = math.sin(h1)
            sinc1[s] = 1.0 if h1 == 0.0 else sin1[s] / h1
            cos1[s] = math.cos(h1)
        for i in range(s_count // n_w):
            for j in range(n_w):
                s = i * n_w + j
                arc = (v[r, s] * t) * sinc1[j]
                dx[r, s] = gx - arc * cos1[j]
                dy[r, s] = gy - arc * sin1[j]
    # The pairs within reach, rows ascending (np.nonzero's order).
    reach_cap = dist_max + _CULL_MARGIN
    n_pairs = 0
    for r in range(rows):
        for j in range(m):
            reach = radius[r, j] + (robot_radius[r] + margin)
            if mask[r, j] and distance[r, j] - reach <= reach_cap:
                n_pairs += 1
    pair_row = np.empty(n_pairs, dtype=np.int64)
    ox = np.empty(n_pairs)
    oy = np.empty(n_pairs)
    rad = np.empty(n_pairs)
    k_lo = np.empty(n_pairs)
    k_hi = np.empty(n_pairs)
    line = np.full(rows, np.inf)
    p = 0
    for r in range(rows):
        for j in range(m):
            reach = radius[r, j] + (robot_radius[r] + margin)
            if mask[r, j] and distance[r, j] - reach <= reach_cap:
                pair_row[p] = r
                x = distance[r, j] * math.cos(bearing[r, j])
                y = distance[r, j] * math.sin(bearing[r, j])
                ox[p], oy[p], rad[p] = x, y, reach
                oo = x * x + y * y
                h = oo - reach * reach
                lo = 2.0 * (y - reach) / h
                hi = 2.0 * (y + reach) / h
                slack = _INTERVAL_SLACK * (abs(lo) + abs(hi)) + _INTERVAL_SLACK
                if not h > _NEAR_SURFACE * oo:
                    k_lo[p], k_hi[p] = -np.inf, np.inf
                else:
                    k_lo[p], k_hi[p] = lo - slack, hi + slack
                disc = reach * reach - y * y  # line_clearance
                root = math.sqrt(_maximum(disc, 0.0))
                first, second = x - root, x + root
                length = first if first >= 0.0 else (second if second >= 0.0 else np.inf)
                if not disc >= 0.0:
                    length = np.inf
                line[r] = _minimum(line[r], length)
                p += 1
    n_cand = 0
    for p in range(n_pairs):
        r = pair_row[p]
        for s in range(s_count):
            k = k_all[r, s]
            if k >= k_lo[p] and k <= k_hi[p]:
                n_cand += 1
    cell = np.empty(n_cand, dtype=np.int64)
    rho = np.empty(n_cand)
    hit = np.empty(n_cand, dtype=np.bool_)
    tan_arg = np.empty(n_cand)
    ya = np.empty(n_cand)
    xa = np.empty(n_cand)
    c = 0
    for p in range(n_pairs):
        r = pair_row[p]
        oxc, oyc, rc = ox[p], oy[p], rad[p]
        for s in range(s_count):
            kc = k_all[r, s]
            if not (kc >= k_lo[p] and kc <= k_hi[p]):
                continue
            cell[c] = r * s_count + s
            ak = abs(kc)
            rho_c = 1.0 / ak
            dist_c = math.hypot(oxc, oyc - 1.0 / kc)
            rho_minus_d = (2.0 * oyc / kc - (oxc * oxc + oyc * oyc)) / (rho_c + dist_c)
            num = (rc - rho_minus_d) * (rc + rho_minus_d)
            den = (rho_c + dist_c + rc) * (rho_c + dist_c - rc)
            ok = num >= 0.0
            hit[c] = ok
            rho[c] = rho_c
            tan_arg[c] = math.sqrt((num if ok else 0.0) / den)
            ya[c] = ak * oxc
            xa[c] = 1.0 - kc * oyc
            c += 1
    return v, omega, moving, straight, line, cell, rho, hit, tan_arg, ya, xa, dy, dx


@numba.njit(cache=True, error_model="numpy")
def _pick_best(  # noqa: PLR0917  # pragma: no cover - compiled
    score: np.ndarray, v: np.ndarray, omega: np.ndarray, away: float, r: int, width: int
) -> int:
    """:func:`fuzzynav.controllers.dwa.pick_best` for row ``r``, samples ``0 .. width-1``."""
    top = -np.inf
    for s in range(width):
        key = np.inf if math.isnan(score[r, s]) else score[r, s]
        top = _maximum(top, key)
    low_v = np.inf
    for s in range(width):
        key = np.inf if math.isnan(score[r, s]) else score[r, s]
        if key == top:
            low_v = _minimum(low_v, v[r, s])
    low_turn = np.inf
    for s in range(width):
        key = np.inf if math.isnan(score[r, s]) else score[r, s]
        if key == top and v[r, s] == low_v:
            low_turn = _minimum(low_turn, abs(omega[r, s]))
    side = -1.0 if away == 0.0 else away
    first = -1
    for s in range(width):
        key = np.inf if math.isnan(score[r, s]) else score[r, s]
        if key == top and v[r, s] == low_v and abs(omega[r, s]) == low_turn:
            if omega[r, s] * side > 0.0:
                return s
            if first < 0:
                first = s
    return max(first, 0)


@numba.njit(cache=True, error_model="numpy")
def _choose(  # noqa: PLR0917  # pragma: no cover - compiled
    par: np.ndarray,
    n_w: int,
    dt: np.ndarray,
    v: np.ndarray,
    omega: np.ndarray,
    moving: np.ndarray,
    straight: np.ndarray,
    line: np.ndarray,
    cell: np.ndarray,
    rho: np.ndarray,
    hit: np.ndarray,
    gamma: np.ndarray,
    delta: np.ndarray,
    bearing_to_goal: np.ndarray,
    bearing: np.ndarray,
    distance: np.ndarray,
    radius: np.ndarray,
    mask: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """Step 3 (module docstring). ``par``: v0, a_max, dist_max, t, alpha, beta, gamma."""
    v0, a_max, dist_max, t = par[0], par[1], par[2], par[3]
    w_heading, w_clear, w_speed = par[4], par[5], par[6]
    rows, s_count = v.shape
    m = distance.shape[1]
    per_row = np.full(rows * s_count, np.inf)
    for c in range(cell.shape[0]):
        near = _minimum(_mod(delta[c] - gamma[c], _TWO_PI), _mod(delta[c] + gamma[c], _TWO_PI))
        length = near * rho[c] if hit[c] else np.inf
        per_row[cell[c]] = _minimum(per_row[cell[c]], length)
    dist = np.empty((rows, s_count))
    score = np.empty((rows, s_count))
    best = np.empty(rows, dtype=np.int64)
    count = np.zeros(rows)
    for r in range(rows):
        any_ok = False
        for s in range(s_count):
            d = line[r] if straight[r, s] else per_row[r * s_count + s]
            d = _minimum(d, dist_max) if moving[r, s] else dist_max
            dist[r, s] = d
            err = bearing_to_goal[r, s] - omega[r, s] * t
            err = abs(_mod(abs(err) + _PI, _TWO_PI) - _PI)
            heading = 1.0 - err / _PI
            vs = v[r, s]
            velocity = vs / v0
            ok = vs * dt[r] + vs * vs / (2.0 * a_max) <= d
            value = w_heading * heading + w_clear * (d / dist_max) + w_speed * velocity
            score[r, s] = value if ok else -np.inf
            if ok:
                any_ok = True
                count[r] += 1.0
        away = 0.0  # away_side: the nearest surface, the first of equals
        if m:
            nearest, surface, real = 0, np.inf, False
            for j in range(m):
                here = distance[r, j] - radius[r, j] if mask[r, j] else np.inf
                if here < surface:
                    nearest, surface = j, here
                real = real or mask[r, j]
            phi = bearing[r, nearest]
            if real and abs(phi) < _PI:
                away = -np.sign(phi)
        if any_ok:
            best[r] = _pick_best(score, v, omega, away, r, s_count)
        else:
            best[r] = _pick_best(dist, v, omega, away, r, n_w)
    return best, dist, score, count


def batch_command(controller: BatchDynamicWindow, observation: BatchObservation) -> BatchCommand:
    """The compiled twin of ``BatchDynamicWindow.command`` (module docstring)."""
    p, o = controller.params, observation
    prepared = _prepare(
        np.array([p.v0, p.a_max, p.alpha_max, p.margin, p.dist_max, p.heading_time]),
        controller._fv,
        controller._gw,
        controller._n_v,
        controller._n_w,
        o.v,
        o.omega,
        o.dt,
        o.v_max,
        o.omega_max,
        o.d_g,
        o.phi_g,
        o.robot_radius,
        o.obstacle_bearing,
        o.obstacle_distance,
        o.obstacle_radius,
        o.obstacle_mask,
    )
    v, omega, moving, straight, line, cell, rho, hit, tan_arg, ya, xa, dy, dx = prepared
    gamma = 2.0 * np.arctan(tan_arg)
    delta = np.arctan2(ya, xa)
    to_goal = np.arctan2(dy, dx)
    best, dist, score, count = _choose(
        np.array([p.v0, p.a_max, p.dist_max, p.heading_time, p.alpha, p.beta, p.gamma]),
        controller._n_w,
        o.dt,
        v,
        omega,
        moving,
        straight,
        line,
        cell,
        rho,
        hit,
        gamma,
        delta,
        to_goal,
        o.obstacle_bearing,
        o.obstacle_distance,
        o.obstacle_radius,
        o.obstacle_mask,
    )
    r = np.arange(o.rows)
    internals = {"dist": dist[r, best], "score": score[r, best], "admissible": count}
    return BatchCommand(v[r, best], omega[r, best], internals)


def register() -> None:
    """Install the twin of ``BatchDynamicWindow.command``."""
    kernels.register("dwa.batch_command", batch_command)
