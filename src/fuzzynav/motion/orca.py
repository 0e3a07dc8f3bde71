"""Optimal reciprocal collision avoidance, vectorised across agents and episodes.

One update of :func:`orca_velocities` is, for every movable agent, what RVO2's
``Agent::computeNewVelocity`` does (van den Berg, Guy, Lin & Manocha 2011, "Reciprocal
n-body collision avoidance"): for each neighbour ``j`` (the ``max_neighbors`` nearest
within ``neighbor_dist``, nearest first) the half-plane of velocities ``ORCA_ij`` is built
from the truncated velocity obstacle of horizon ``tau`` (the time step ``dt`` once the two
discs overlap), ``u`` being the smallest change of the relative velocity that leaves it::

    ORCA_ij = { v : (v - (v_i + a u)) . n >= 0 },    a = 1/2 (reciprocal) or 1

(``a = 1`` against a non-cooperative neighbour: a static circle, which does not move for
anyone). The new velocity is the point of the intersection of all half-planes and the disc
``|v| <= max_speed`` nearest to the preferred velocity (an incremental 2-D linear program,
``linear_program_2``); when the intersection is empty the least-violating velocity (the
3-D program ``linear_program_3``) is taken. Rows are processed together: each line index
is one numpy step over every row that it concerns.

Shapes: ``E`` episodes, ``A`` agents (padded, with a mask), ``L`` lines per agent.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["linear_program_2", "linear_program_3", "orca_lines", "orca_velocities"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

#: RVO2's ``RVO_EPSILON``: lines closer to parallel than this are treated as parallel.
EPSILON = 1e-5


def _det(ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray) -> FloatArray:
    return ax * by - ay * bx


def _lp1(  # noqa: PLR0917  # the line arrays travel together
    px: FloatArray,
    py: FloatArray,
    dx: FloatArray,
    dy: FloatArray,
    mask: BoolArray,
    i: int,
    radius: FloatArray,
    opt: FloatArray,
    direction: bool,
) -> tuple[BoolArray, FloatArray]:
    """The best point on line ``i`` within the disc and lines ``0..i-1`` (rows ``(R,)``)."""
    p_x, p_y, d_x, d_y = px[:, i], py[:, i], dx[:, i], dy[:, i]
    dot = p_x * d_x + p_y * d_y
    disc = dot * dot + radius * radius - (p_x * p_x + p_y * p_y)
    ok = disc >= 0.0
    root = np.sqrt(np.maximum(disc, 0.0))
    t_left = -dot - root
    t_right = -dot + root
    for j in range(i):
        m = mask[:, j]
        den = _det(d_x, d_y, dx[:, j], dy[:, j])
        num = _det(dx[:, j], dy[:, j], p_x - px[:, j], p_y - py[:, j])
        parallel = np.abs(den) <= EPSILON
        ok &= ~(m & parallel & (num < 0.0))
        cut = m & ~parallel
        t = np.divide(num, den, out=np.zeros_like(num), where=cut)
        t_right = np.where(cut & (den >= 0.0), np.minimum(t_right, t), t_right)
        t_left = np.where(cut & (den < 0.0), np.maximum(t_left, t), t_left)
        ok &= ~(t_left > t_right)
    if direction:
        t = np.where(opt[:, 0] * d_x + opt[:, 1] * d_y > 0.0, t_right, t_left)
    else:
        t = d_x * (opt[:, 0] - p_x) + d_y * (opt[:, 1] - p_y)
        t = np.where(t < t_left, t_left, np.where(t > t_right, t_right, t))
    return ok, np.stack((p_x + t * d_x, p_y + t * d_y), axis=1)


def linear_program_2(  # noqa: PLR0917
    px: FloatArray,
    py: FloatArray,
    dx: FloatArray,
    dy: FloatArray,
    mask: BoolArray,
    radius: FloatArray,
    opt: FloatArray,
    direction: bool = False,
) -> tuple[IntArray, FloatArray]:
    """RVO2's ``linearProgram2`` for rows ``(R,)`` of lines ``(R, L)``.

    Args:
        px, py, dx, dy: each line's point and unit direction (the feasible side is to its
            left), ``(R, L)``; mask: which lines exist (a row's lines come first).
        radius: the speed disc ``(R,)``; opt: the optimisation velocity ``(R, 2)``.
        direction: ``opt`` is a direction to go furthest along (else a point to approach).

    Returns:
        ``fail``: the first line that made the program infeasible (``L`` when none), and
        the result ``(R, 2)`` (the best point before ``fail``).
    """
    rows, lines = mask.shape
    if direction:
        result = opt * radius[:, None]
    else:
        norm2 = (opt * opt).sum(axis=1)
        over = norm2 > radius * radius
        scale = np.where(over, radius / np.sqrt(np.where(over, norm2, 1.0)), 1.0)
        result = opt * scale[:, None]
    fail = np.full(rows, lines, dtype=np.intp)
    alive = np.ones(rows, dtype=bool)
    for i in range(lines):
        bad = (
            alive
            & mask[:, i]
            & (_det(dx[:, i], dy[:, i], px[:, i] - result[:, 0], py[:, i] - result[:, 1]) > 0.0)
        )
        if not bad.any():
            continue
        idx = np.flatnonzero(bad)
        ok, point = _lp1(
            px[idx], py[idx], dx[idx], dy[idx], mask[idx], i, radius[idx], opt[idx], direction
        )
        result[idx[ok]] = point[ok]
        failed = idx[~ok]
        fail[failed] = i
        alive[failed] = False
    return fail, result


def linear_program_3(  # noqa: PLR0917
    px: FloatArray,
    py: FloatArray,
    dx: FloatArray,
    dy: FloatArray,
    mask: BoolArray,
    begin: IntArray,
    radius: FloatArray,
    result: FloatArray,
) -> FloatArray:
    """RVO2's ``linearProgram3`` (no obstacle lines): the least-violating velocity.

    Starts from ``result`` (``linear_program_2``'s, infeasible from line ``begin``).
    """
    result = result.copy()
    distance = np.zeros(mask.shape[0])
    for i in range(mask.shape[1]):
        act = (
            mask[:, i]
            & (begin <= i)
            & (
                _det(dx[:, i], dy[:, i], px[:, i] - result[:, 0], py[:, i] - result[:, 1])
                > distance
            )
        )
        if not act.any():
            continue
        idx = np.flatnonzero(act)
        pxi, pyi, dxi, dyi = (
            px[idx, i : i + 1],
            py[idx, i : i + 1],
            dx[idx, i : i + 1],
            dy[idx, i : i + 1],
        )
        pxj, pyj, dxj, dyj = px[idx, :i], py[idx, :i], dx[idx, :i], dy[idx, :i]
        determinant = _det(dxi, dyi, dxj, dyj)
        parallel = np.abs(determinant) <= EPSILON
        same = parallel & (dxi * dxj + dyi * dyj > 0.0)
        safe = np.where(parallel, 1.0, determinant)
        along = _det(dxj, dyj, pxi - pxj, pyi - pyj) / safe
        qx = np.where(parallel, 0.5 * (pxi + pxj), pxi + along * dxi)
        qy = np.where(parallel, 0.5 * (pyi + pyj), pyi + along * dyi)
        ex, ey = dxj - dxi, dyj - dyi
        norm = np.hypot(ex, ey)
        norm = np.where(norm > 0.0, norm, 1.0)
        qmask = mask[idx, :i] & ~same
        order = np.argsort(~qmask, axis=1, kind="stable")  # kept lines first, in order
        take = np.take_along_axis
        qx, qy = take(qx, order, 1), take(qy, order, 1)
        ex, ey = take(ex / norm, order, 1), take(ey / norm, order, 1)
        qmask = take(qmask, order, 1)
        before = result[idx]
        opt = np.stack((-dyi[:, 0], dxi[:, 0]), axis=1)
        fail, point = linear_program_2(qx, qy, ex, ey, qmask, radius[idx], opt, direction=True)
        point = np.where((fail < qmask.sum(axis=1))[:, None], before, point)
        result[idx] = point
        distance[idx] = _det(dxi[:, 0], dyi[:, 0], pxi[:, 0] - point[:, 0], pyi[:, 0] - point[:, 1])
    return result


def orca_lines(  # noqa: PLR0917
    position: FloatArray,
    velocity: FloatArray,
    radius: FloatArray,
    active: BoolArray,
    cooperative: BoolArray,
    dt: FloatArray,
    time_horizon: FloatArray,
    neighbor_dist: FloatArray,
    max_neighbors: int | NDArray[np.intp],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, BoolArray]:
    """Every agent's ORCA half-planes, nearest neighbour first (RVO2's construction).

    Args:
        position, velocity: ``(E, A, 2)`` [m, m/s]; radius: ``(E, A)`` [m].
        active: ``(E, A)`` agents that exist; cooperative: neighbours that take half the
            avoidance (``False``: the agent takes it all).
        dt, time_horizon, neighbor_dist: ``(E,)`` [s, s, m].
        max_neighbors: the most lines per agent (an int, or one per episode ``(E,)``).

    Returns:
        ``px, py, dx, dy`` ``(E, A, L)`` and their mask, ``L = min(max_neighbors, A - 1)``.
    """
    e, a = active.shape
    rel = position[:, None, :, :] - position[:, :, None, :]  # (E, A_i, A_j, 2): p_j - p_i
    rvel = velocity[:, :, None, :] - velocity[:, None, :, :]  # v_i - v_j
    rx, ry = rel[..., 0], rel[..., 1]
    wx0, wy0 = rvel[..., 0], rvel[..., 1]
    d2 = rx * rx + ry * ry
    pair = active[:, :, None] & active[:, None, :] & ~np.eye(a, dtype=bool)[None]
    pair &= d2 < (neighbor_dist * neighbor_dist)[:, None, None]
    rsum = radius[:, :, None] + radius[:, None, :]
    r2 = rsum * rsum
    inv_tau = (1.0 / time_horizon)[:, None, None]
    inv_dt = (1.0 / dt)[:, None, None]
    apart = d2 > r2
    inv = np.where(apart, inv_tau, inv_dt)
    wx = wx0 - inv * rx
    wy = wy0 - inv * ry
    w2 = wx * wx + wy * wy
    dot1 = wx * rx + wy * ry
    cutoff = ~apart | ((dot1 < 0.0) & (dot1 * dot1 > r2 * w2))
    wlen = np.sqrt(w2)
    safe = np.where(wlen > 0.0, wlen, 1.0)
    ux_c, uy_c = wx / safe, wy / safe
    cut_scale = rsum * inv - wlen
    leg = np.sqrt(np.maximum(d2 - r2, 0.0))
    left = _det(rx, ry, wx, wy) > 0.0
    safe_d2 = np.where(d2 > 0.0, d2, 1.0)
    leg_dx = np.where(left, rx * leg - ry * rsum, -(rx * leg + ry * rsum)) / safe_d2
    leg_dy = np.where(left, rx * rsum + ry * leg, -(-rx * rsum + ry * leg)) / safe_d2
    dot2 = wx0 * leg_dx + wy0 * leg_dy
    dx = np.where(cutoff, uy_c, leg_dx)
    dy = np.where(cutoff, -ux_c, leg_dy)
    ux = np.where(cutoff, cut_scale * ux_c, dot2 * leg_dx - wx0)
    uy = np.where(cutoff, cut_scale * uy_c, dot2 * leg_dy - wy0)
    share = np.where(cooperative[:, None, :], 0.5, 1.0)
    px = velocity[:, :, None, 0] + share * ux
    py = velocity[:, :, None, 1] + share * uy
    # The nearest neighbours first (RVO2 keeps them sorted by distance).
    most = np.broadcast_to(np.asarray(max_neighbors, dtype=np.intp), (e,))
    lines = max(min(int(most.max(initial=0)), a - 1), 0)
    order = np.argsort(np.where(pair, d2, np.inf), axis=2, kind="stable")[:, :, :lines]
    stacked = np.take_along_axis(np.stack((px, py, dx, dy), axis=3), order[..., None], 2)
    mask = np.take_along_axis(pair, order, 2)
    mask &= np.arange(lines)[None, None, :] < most[:, None, None]
    px, py, dx, dy = (stacked[..., q] for q in range(4))
    return px, py, dx, dy, mask


def orca_velocities(  # noqa: PLR0917
    position: FloatArray,
    velocity: FloatArray,
    preferred: FloatArray,
    radius: FloatArray,
    max_speed: FloatArray,
    active: BoolArray,
    cooperative: BoolArray,
    dt: FloatArray,
    time_horizon: FloatArray,
    neighbor_dist: FloatArray,
    max_neighbors: int | NDArray[np.intp],
) -> FloatArray:
    """The new velocity ``(E, A, 2)`` of every agent (module docstring).

    Agents with ``max_speed = 0`` (static circles) or not ``active`` get velocity 0.
    """
    e, a = active.shape
    px, py, dx, dy, mask = orca_lines(
        position,
        velocity,
        radius,
        active,
        cooperative,
        dt,
        time_horizon,
        neighbor_dist,
        max_neighbors,
    )
    lines = mask.shape[2]
    flat = (e * a, lines)
    px, py, dx, dy, mask = (arr.reshape(flat) for arr in (px, py, dx, dy, mask))
    speed = max_speed.reshape(-1)
    fail, result = linear_program_2(px, py, dx, dy, mask, speed, preferred.reshape(-1, 2))
    bad = np.flatnonzero(fail < lines)
    if bad.shape[0]:
        result[bad] = linear_program_3(
            px[bad], py[bad], dx[bad], dy[bad], mask[bad], fail[bad], speed[bad], result[bad]
        )
    moving = (active & (max_speed > 0.0)).reshape(-1)
    result[~moving] = 0.0
    return result.reshape(e, a, 2)
