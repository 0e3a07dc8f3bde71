"""fuzzynav's social-force model against PySocialForce on scripted crossings, in a separate venv.

PySocialForce 1.1.2 (``make .venv-sf/.installed``; ``make test`` passes its interpreter as
``FUZZYNAV_SF_PYTHON``) with only Helbing & Molnar's two forces on (``sf_crossings.py``).
Its potential gradient is a forward difference of step 1e-3 m (ours is the closed form), and
its ellipse's ``Delta_t`` is its step width, so ours gets ``step_time = dt`` here. The
agents start at their desired velocity (PySocialForce's desired speed is the initial one)
and the comparison stops before any comes within 0.6 m of its goal (PySocialForce stops
an agent 0.5 m short). Tolerance: 5 mm on every agent at every step (measured: see
``docs/dynamic.md``).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.motion.crowd import preferred_velocity
from fuzzynav.motion.social import social_step
from tests.motion import social_scenes

SCRIPT = Path(__file__).with_name("sf_crossings.py")
TOLERANCE = 5e-3  # m
DT, V0 = 0.1, 0.5


def _job(scene: dict) -> dict:
    agents = []
    for (x, y), (gx, gy) in zip(scene["starts"], scene["goals"], strict=True):
        d = math.hypot(gx - x, gy - y)
        agents.append(
            {"pos": [x, y], "vel": [V0 * (gx - x) / d, V0 * (gy - y) / d], "goal": [gx, gy]}
        )
    return {
        "dt": DT,
        "steps": scene["steps"],
        "tau": 0.5,
        "v0": 2.1,
        "sigma": 0.3,
        "fov_phi": 100.0,
        "fov_factor": 0.5,
        "max_speed_multiplier": 1.3,
        "agents": agents,
    }


def _ours(job: dict) -> np.ndarray:
    pos = np.array([[a["pos"] for a in job["agents"]]], dtype=np.float64)
    vel = np.array([[a["vel"] for a in job["agents"]]], dtype=np.float64)
    goals = np.array([[a["goal"] for a in job["agents"]]], dtype=np.float64)
    n = pos.shape[1]
    on = np.ones((1, n), dtype=bool)
    speed = np.full((1, n), V0)
    p = social_scenes.params(step_time=DT)
    empty = np.zeros((1, 0))
    statics = (empty, empty, empty, np.zeros((1, 0), dtype=bool))
    out = [pos[0].copy()]
    for _ in range(job["steps"]):
        gap = goals - pos
        heading = gap / np.hypot(gap[..., 0], gap[..., 1])[..., None]
        desired = preferred_velocity(pos, goals, speed, np.array([[DT]]))
        pos, vel = social_step(
            pos, vel, desired, heading, on, on, np.zeros((1, n)), speed, statics, p, np.array([DT])
        )
        out.append(pos[0].copy())
    return np.array(out)


def _theirs(job: dict) -> np.ndarray:
    python = os.environ.get("FUZZYNAV_SF_PYTHON")
    if not python or not Path(python).exists():
        pytest.fail("FUZZYNAV_SF_PYTHON is not set or missing: run `make test`")
    done = subprocess.run(  # in a scratch directory: PySocialForce writes file.log there
        [python, str(SCRIPT)],
        cwd=tempfile.gettempdir(),
        input=json.dumps(job),
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return np.array(json.loads(done.stdout))


SCENES = {
    "head_on": {
        "starts": [(0.0, 0.0), (8.0, 0.05)],
        "goals": [(8.0, 0.0), (0.0, 0.05)],
        "steps": 120,
    },
    "perpendicular": {
        "starts": [(-4.0, 0.0), (0.1, -4.0)],
        "goals": [(4.0, 0.0), (0.1, 4.0)],
        "steps": 120,
    },
    "four": {
        "starts": [(4 * math.cos(a), 4 * math.sin(a)) for a in (0.05, 1.7, 3.3, 4.6)],
        "goals": [(-4 * math.cos(a), -4 * math.sin(a)) for a in (0.05, 1.7, 3.3, 4.6)],
        "steps": 120,
    },
}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_social_force_follows_pysocialforce(name: str) -> None:
    job = _job(SCENES[name])
    ours, theirs = _ours(job), _theirs(job)
    assert ours.shape == theirs.shape
    goals = np.array([a["goal"] for a in job["agents"]])
    assert np.hypot(*(ours - goals[None]).transpose(2, 0, 1)).min() > 0.6  # stopped in time
    gap = np.hypot(*(ours - theirs).transpose(2, 0, 1))
    assert gap.max() < TOLERANCE, (
        f"largest gap {gap.max():.2e} m at step {gap.argmax() // gap.shape[1]}"
    )
    # The agents did interact: without the repulsion the paths would be straight lines.
    straight = (
        ours[0][None]
        + np.arange(ours.shape[0])[:, None, None]
        * DT
        * np.array([a["vel"] for a in job["agents"]])[None]
    )
    assert np.hypot(*(ours - straight).transpose(2, 0, 1)).max() > 0.1
