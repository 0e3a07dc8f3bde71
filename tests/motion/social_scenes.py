"""Scripted scenes for the social-force checks, run with ``social_step``."""

from __future__ import annotations

import math

import numpy as np

from fuzzynav.motion.crowd import preferred_velocity
from fuzzynav.motion.social import SocialParams, social_step

Scene = dict[str, object]


def params(e: int = 1, **over: float) -> SocialParams:
    """Helbing & Molnar's defaults (``over`` replaces some), ``e`` episodes."""
    base = {
        "tau": 0.5,
        "repulsion": 2.1,
        "repulsion_range": 0.3,
        "step_time": 2.0,
        "wall_repulsion": 10.0,
        "wall_range": 0.2,
        "cos_view": math.cos(math.radians(100.0)),
        "out_of_view": 0.5,
        "max_speed_factor": 1.3,
    }
    base.update(over)
    return SocialParams(**{k: np.full(e, v) for k, v in base.items()})


def head_on() -> Scene:
    """Two agents swapping places along y = 0 (0.01 m off, so no exact symmetry)."""
    return {"starts": [(0.0, 0.0), (6.0, 0.01)], "goals": [(6.0, 0.0), (0.0, 0.01)], "steps": 350}


def four_crossing() -> Scene:
    """Four agents on a circle of radius 2.5, each to the antipodal point, unevenly spaced."""
    starts = [(2.5 * math.cos(a), 2.5 * math.sin(a)) for a in (0.05, 1.7, 3.3, 4.6)]
    return {"starts": starts, "goals": [(-x, -y) for x, y in starts], "steps": 450}


def perpendicular() -> Scene:
    """Two agents crossing at right angles, meeting near the origin."""
    return {"starts": [(-3.0, 0.0), (0.05, -3.0)], "goals": [(3.0, 0.0), (0.05, 3.0)], "steps": 350}


def run(  # noqa: PLR0917
    scene: Scene,
    speed: float = 0.4,
    dt: float = 0.1,
    p: SocialParams | None = None,
    circles: tuple[tuple[float, float, float], ...] = (),
    radius: float = 0.15,
) -> np.ndarray:
    """Positions ``(steps + 1, A, 2)``: each agent walks to its goal (no turning back)."""
    starts = np.array(scene["starts"], dtype=np.float64)[None]
    goals = np.array(scene["goals"], dtype=np.float64)[None]
    a = starts.shape[1]
    pos, vel = starts.copy(), np.zeros_like(starts)
    active = np.ones((1, a), dtype=bool)
    rad = np.full((1, a), radius)
    spd = np.full((1, a), speed)
    cx = np.array([[c[0] for c in circles]]).reshape(1, -1)
    cy = np.array([[c[1] for c in circles]]).reshape(1, -1)
    cr = np.array([[c[2] for c in circles]]).reshape(1, -1)
    statics = (cx, cy, cr, np.ones(cx.shape, dtype=bool))
    p = p if p is not None else params()
    h = np.array([dt])
    out = [pos[0].copy()]
    for _ in range(int(scene["steps"])):  # type: ignore[call-overload]
        gap = goals - pos
        norm = np.hypot(gap[..., 0], gap[..., 1])[..., None]
        heading = np.divide(gap, norm, out=np.zeros_like(gap), where=norm > 0)
        desired = preferred_velocity(pos, goals, spd, h[:, None])
        pos, vel = social_step(pos, vel, desired, heading, active, active, rad, spd, statics, p, h)
        out.append(pos[0].copy())
    return np.array(out)
