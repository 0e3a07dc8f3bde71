"""A slow, obvious social-force model: one agent at a time, in floats, Euler steps.

Helbing & Molnar (1995) as written: the potential ``V0 exp(-b / sigma)`` of the ellipse's
semi-minor axis ``b``, its gradient by central finite differences (not the closed form of
:mod:`fuzzynav.motion.social`), the field-of-view weight, the boundary potential
``U0 exp(-d / R)`` of each static circle, then ``v <- cap(v + dt a)``, ``r <- r + dt v``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

Vec = tuple[float, float]
H = 1e-6  # the finite-difference step [m]


def _b(rx: float, ry: float, sx: float, sy: float) -> float:
    total = math.hypot(rx, ry) + math.hypot(rx - sx, ry - sy)
    return 0.5 * math.sqrt(max(total * total - (sx * sx + sy * sy), 0.0))


def _v(rx: float, ry: float, sx: float, sy: float, v0: float, sigma: float) -> float:  # noqa: PLR0917
    return v0 * math.exp(-_b(rx, ry, sx, sy) / sigma)


def pair_force(  # noqa: PLR0917
    ra: Vec, rb: Vec, vb: Vec, eb: Vec, step_time: float, v0: float, sigma: float
) -> Vec:
    """``-grad V`` at ``r_a - r_b`` (central differences)."""
    speed = math.hypot(*vb)
    sx, sy = step_time * speed * eb[0], step_time * speed * eb[1]
    rx, ry = ra[0] - rb[0], ra[1] - rb[1]
    gx = (_v(rx + H, ry, sx, sy, v0, sigma) - _v(rx - H, ry, sx, sy, v0, sigma)) / (2 * H)
    gy = (_v(rx, ry + H, sx, sy, v0, sigma) - _v(rx, ry - H, sx, sy, v0, sigma)) / (2 * H)
    return -gx, -gy


def step(  # noqa: PLR0917
    pos: Sequence[Vec],
    vel: Sequence[Vec],
    desired: Sequence[Vec],
    heading: Sequence[Vec],
    radius: Sequence[float],
    speed: Sequence[float],
    mover: Sequence[bool],
    circles: Sequence[tuple[float, float, float]],
    params: dict[str, float],
    dt: float,
) -> tuple[list[Vec], list[Vec]]:
    """One update of every agent (all active); returns the new positions and velocities."""
    p = params
    cos_view = math.cos(math.radians(p["view_angle"]))
    new_pos, new_vel = [], []
    for a in range(len(pos)):
        if not mover[a]:
            new_pos.append(pos[a])
            new_vel.append(vel[a])
            continue
        ax = (desired[a][0] - vel[a][0]) / p["tau"]
        ay = (desired[a][1] - vel[a][1]) / p["tau"]
        for b in range(len(pos)):
            if b == a:
                continue
            fx, fy = pair_force(
                pos[a], pos[b], vel[b], heading[b], p["step_time"], p["repulsion"], p["sigma"]
            )
            seen = -(heading[a][0] * fx + heading[a][1] * fy) > math.hypot(fx, fy) * cos_view
            w = 1.0 if seen else p["out_of_view"]
            ax += w * fx
            ay += w * fy
        for cx, cy, cr in circles:
            dx, dy = pos[a][0] - cx, pos[a][1] - cy
            dist = math.hypot(dx, dy)
            push = (
                p["wall_repulsion"]
                / p["wall_range"]
                * math.exp(-(dist - cr - radius[a]) / p["wall_range"])
            )
            ax += push * dx / dist
            ay += push * dy / dist
        vx, vy = vel[a][0] + dt * ax, vel[a][1] + dt * ay
        cap = p["max_speed_factor"] * speed[a]
        norm = math.hypot(vx, vy)
        if norm > cap:
            vx, vy = vx * cap / norm, vy * cap / norm
        new_vel.append((vx, vy))
        new_pos.append((pos[a][0] + dt * vx, pos[a][1] + dt * vy))
    return new_pos, new_vel
