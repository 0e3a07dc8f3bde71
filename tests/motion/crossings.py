"""Scripted crossings for the ORCA checks (two head-on, four crossing, a doorway)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fuzzynav.motion.crowd import preferred_velocity
from fuzzynav.motion.orca import orca_velocities

Job = dict[str, Any]


def _job(agents: list[dict[str, Any]], steps: int) -> Job:
    return {
        "dt": 0.1,
        "neighbor_dist": 3.0,
        "max_neighbors": 10,
        "time_horizon": 2.0,
        "steps": steps,
        "agents": agents,
    }


def _agent(pos: tuple[float, float], goal: tuple[float, float], speed: float = 0.5) -> dict:
    return {"pos": list(pos), "goal": list(goal), "radius": 0.2, "max_speed": speed}


def head_on() -> Job:
    """Two agents swapping places along y = 0 (0.01 m off, so no exact symmetry)."""
    return _job([_agent((0.0, 0.0), (4.0, 0.0)), _agent((4.0, 0.01), (0.0, 0.01))], 120)


def four_crossing() -> Job:
    """Four agents on a circle of radius 2, each to the antipodal point, unevenly spaced.

    (Evenly spaced, equally fast agents deadlock in the middle, in RVO2 as here.)
    """
    agents = []
    for a, speed in ((0.05, 0.5), (1.7, 0.45), (3.3, 0.55), (4.6, 0.4)):
        start = (2 * math.cos(a), 2 * math.sin(a))
        agents.append(_agent(start, (-start[0], -start[1]), speed))
    return _job(agents, 400)


def doorway() -> Job:
    """Three agents through a gap between two walls of static circles (speed 0 agents).

    Two come from the left, one behind the other, and one from the right a little later.
    """
    agents = [
        _agent((-2.0, 0.2), (2.0, 0.4)),
        _agent((-2.8, -0.3), (2.0, -0.4)),
        _agent((3.5, 0.1), (-2.0, 0.3), 0.45),
    ]
    for y in (0.55, 0.85, 1.15, 1.45, -0.55, -0.85, -1.15, -1.45):
        agents.append({"pos": [0.0, y], "goal": [0.0, y], "radius": 0.15, "max_speed": 0.0})
    return _job(agents, 400)


def run_fuzzynav(job: Job) -> np.ndarray:
    """The job with :func:`fuzzynav.motion.orca.orca_velocities` (every agent cooperative)."""
    agents = job["agents"]
    pos = np.array([[a["pos"] for a in agents]], dtype=np.float64)
    goal = np.array([[a["goal"] for a in agents]], dtype=np.float64)
    radius = np.array([[a["radius"] for a in agents]])
    speed = np.array([[a["max_speed"] for a in agents]])
    a = len(agents)
    active = np.ones((1, a), dtype=bool)
    dt = np.array([job["dt"]])
    vel = np.zeros_like(pos)
    out = [pos[0].copy()]
    for _ in range(job["steps"]):
        pref = preferred_velocity(pos, goal, speed, dt[:, None])
        vel = orca_velocities(
            pos,
            vel,
            pref,
            radius,
            speed,
            active,
            active,
            dt,
            np.array([job["time_horizon"]]),
            np.array([job["neighbor_dist"]]),
            job["max_neighbors"],
        )
        pos = pos + vel * dt[:, None, None]
        out.append(pos[0].copy())
    return np.array(out)
