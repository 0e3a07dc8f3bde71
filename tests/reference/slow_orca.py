"""A slow, obvious ORCA: RVO2's ``Agent::computeNewVelocity`` one agent at a time, in floats.

Follows van den Berg, Guy, Lin & Manocha (2011) and RVO2's linear programs line by line
(``linearProgram1/2/3``, no obstacle lines), to check :mod:`fuzzynav.motion.orca`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

EPS = 1e-5

Vec = tuple[float, float]


def _det(a: Vec, b: Vec) -> float:
    return a[0] * b[1] - a[1] * b[0]


def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1]


def _add(a: Vec, b: Vec, s: float = 1.0) -> Vec:
    return (a[0] + s * b[0], a[1] + s * b[1])


Line = tuple[Vec, Vec]  # (point, direction)


def _lp1(lines: Sequence[Line], no: int, radius: float, opt: Vec, direction: bool) -> Vec | None:
    point, d = lines[no]
    dot = _dot(point, d)
    disc = dot * dot + radius * radius - _dot(point, point)
    if disc < 0.0:
        return None
    root = math.sqrt(disc)
    left, right = -dot - root, -dot + root
    for i in range(no):
        p_i, d_i = lines[i]
        den = _det(d, d_i)
        num = _det(d_i, _add(point, p_i, -1.0))
        if abs(den) <= EPS:
            if num < 0.0:
                return None
            continue
        t = num / den
        if den >= 0.0:
            right = min(right, t)
        else:
            left = max(left, t)
        if left > right:
            return None
    if direction:
        t = right if _dot(opt, d) > 0.0 else left
    else:
        t = _dot(d, _add(opt, point, -1.0))
        t = left if t < left else right if t > right else t
    return _add(point, d, t)


def lp2(lines: Sequence[Line], radius: float, opt: Vec, direction: bool) -> tuple[int, Vec]:
    if direction:
        result = (opt[0] * radius, opt[1] * radius)
    elif _dot(opt, opt) > radius * radius:
        n = math.hypot(*opt)
        result = (opt[0] / n * radius, opt[1] / n * radius)
    else:
        result = opt
    for i, (p, d) in enumerate(lines):
        if _det(d, _add(p, result, -1.0)) > 0.0:
            got = _lp1(lines, i, radius, opt, direction)
            if got is None:
                return i, result
            result = got
    return len(lines), result


def lp3(lines: Sequence[Line], begin: int, radius: float, result: Vec) -> Vec:
    distance = 0.0
    for i in range(begin, len(lines)):
        p_i, d_i = lines[i]
        if _det(d_i, _add(p_i, result, -1.0)) > distance:
            proj: list[Line] = []
            for j in range(i):
                p_j, d_j = lines[j]
                det = _det(d_i, d_j)
                if abs(det) <= EPS:
                    if _dot(d_i, d_j) > 0.0:
                        continue
                    point = (0.5 * (p_i[0] + p_j[0]), 0.5 * (p_i[1] + p_j[1]))
                else:
                    point = _add(p_i, d_i, _det(d_j, _add(p_i, p_j, -1.0)) / det)
                e = (d_j[0] - d_i[0], d_j[1] - d_i[1])
                n = math.hypot(*e)
                proj.append((point, (e[0] / n, e[1] / n)))
            before = result
            fail, got = lp2(proj, radius, (-d_i[1], d_i[0]), True)
            result = before if fail < len(proj) else got
            distance = _det(d_i, _add(p_i, result, -1.0))
    return result


def new_velocity(  # noqa: PLR0917
    i: int,
    pos: Sequence[Vec],
    vel: Sequence[Vec],
    pref: Vec,
    radius: Sequence[float],
    max_speed: float,
    cooperative: Sequence[bool],
    dt: float,
    tau: float,
    neighbor_dist: float,
    max_neighbors: int,
) -> Vec:
    """Agent ``i``'s new velocity among all agents (RVO2's construction)."""
    near = sorted(
        (_dot(_add(pos[j], pos[i], -1.0), _add(pos[j], pos[i], -1.0)), j)
        for j in range(len(pos))
        if j != i
    )
    near = [(d2, j) for d2, j in near if d2 < neighbor_dist * neighbor_dist][:max_neighbors]
    lines: list[Line] = []
    for d2, j in near:
        rel = _add(pos[j], pos[i], -1.0)
        rv = _add(vel[i], vel[j], -1.0)
        rr = radius[i] + radius[j]
        if d2 > rr * rr:
            w = _add(rv, rel, -1.0 / tau)
            w2 = _dot(w, w)
            dot1 = _dot(w, rel)
            if dot1 < 0.0 and dot1 * dot1 > rr * rr * w2:
                wl = math.sqrt(w2)
                unit = (w[0] / wl, w[1] / wl)
                d = (unit[1], -unit[0])
                u = ((rr / tau - wl) * unit[0], (rr / tau - wl) * unit[1])
            else:
                leg = math.sqrt(d2 - rr * rr)
                if _det(rel, w) > 0.0:
                    d = (
                        (rel[0] * leg - rel[1] * rr) / d2,
                        (rel[0] * rr + rel[1] * leg) / d2,
                    )
                else:
                    d = (
                        -(rel[0] * leg + rel[1] * rr) / d2,
                        -(-rel[0] * rr + rel[1] * leg) / d2,
                    )
                dot2 = _dot(rv, d)
                u = (dot2 * d[0] - rv[0], dot2 * d[1] - rv[1])
        else:
            w = _add(rv, rel, -1.0 / dt)
            wl = math.hypot(*w)
            if wl == 0.0:  # coincident centres at rest: no direction to push; no line
                continue
            unit = (w[0] / wl, w[1] / wl)
            d = (unit[1], -unit[0])
            u = ((rr / dt - wl) * unit[0], (rr / dt - wl) * unit[1])
        share = 0.5 if cooperative[j] else 1.0
        lines.append((_add(vel[i], u, share), d))
    fail, result = lp2(lines, max_speed, pref, False)
    if fail < len(lines):
        result = lp3(lines, fail, max_speed, result)
    return result
