"""Slow, obvious twins of the robot models (fuzzynav.robot.models) and the car's footprint.

Written from the model equations (docs/robots.md), not from the code under test: fine
forward-Euler integration of the ODEs, and the rectangle's distance from dense samples of
its boundary.
"""

from __future__ import annotations

import math

import numpy as np


def euler_diff_drive(  # noqa: PLR0917
    x: float,
    y: float,
    theta: float,
    v: float,
    omega: float,
    dt: float,
    track: float,
    wheel_max: float,
    substeps: int = 20000,
) -> tuple[float, float, float]:
    """Wheel speeds, both scaled down together if one is too fast, then Euler steps."""
    right = v + omega * track / 2
    left = v - omega * track / 2
    top = max(abs(right), abs(left))
    if top > wheel_max:
        right, left = right * wheel_max / top, left * wheel_max / top
    speed, turn = (right + left) / 2, (right - left) / track
    h = dt / substeps
    for _ in range(substeps):
        x += speed * math.cos(theta) * h
        y += speed * math.sin(theta) * h
        theta += turn * h
    return x, y, theta


def euler_tricycle(  # noqa: PLR0917
    x: float,
    y: float,
    theta: float,
    phi: float,
    v: float,
    omega: float,
    dt: float,
    wheel_base: float,
    max_angle: float,
    max_rate: float,
    substeps: int = 20000,
) -> tuple[float, float, float, float]:
    """The steering wheel moves towards its target at the rate limit; Euler steps.

    Target: ``atan(L omega / v)`` clamped; at ``v = 0`` full lock towards ``omega``'s side,
    or the current angle when ``omega = 0`` too. Each substep uses the steering angle at
    its middle (the ramp is known in closed form), heading and position by Euler.
    """
    if v == 0.0:
        target = phi if omega == 0.0 else math.copysign(max_angle, omega)
    else:
        target = math.atan(wheel_base * omega / v)
    target = max(-max_angle, min(max_angle, target))
    h = dt / substeps

    def steer(t: float) -> float:
        moved = max_rate * t
        if abs(target - phi) <= moved:
            return target
        return phi + math.copysign(moved, target - phi)

    for i in range(substeps):
        a = steer((i + 0.5) * h)
        x += v * math.cos(theta) * h
        y += v * math.sin(theta) * h
        theta += v * math.tan(a) / wheel_base * h
    return x, y, theta, steer(dt)


def sampled_rectangle_clearance(  # noqa: PLR0917
    x: float,
    y: float,
    theta: float,
    offset: float,
    length: float,
    width: float,
    cx: float,
    cy: float,
    r: float,
    samples: int = 4000,
) -> float:
    """Distance from the circle's centre to dense boundary samples, minus ``r``.

    Negative (minus the distance to the boundary) when the centre is inside the rectangle.
    """
    c, s = math.cos(theta), math.sin(theta)
    bx, by = x + offset * c, y + offset * s
    t = np.linspace(0.0, 1.0, samples)
    hl, hw = length / 2, width / 2
    edges = [
        (-hl + 2 * hl * t, np.full_like(t, hw)),
        (-hl + 2 * hl * t, np.full_like(t, -hw)),
        (np.full_like(t, hl), -hw + 2 * hw * t),
        (np.full_like(t, -hl), -hw + 2 * hw * t),
    ]
    u = np.concatenate([e[0] for e in edges])
    w = np.concatenate([e[1] for e in edges])
    px, py = bx + u * c - w * s, by + u * s + w * c
    nearest = float(np.min(np.hypot(px - cx, py - cy)))
    lu = (cx - bx) * c + (cy - by) * s
    lw = -(cx - bx) * s + (cy - by) * c
    inside = abs(lu) < hl and abs(lw) < hw
    return (-nearest if inside else nearest) - r
