"""Run a scripted crossing in pyrvo (RVO2's C++ ORCA); read JSON on stdin, print JSON.

Run by tests/motion/test_orca_rvo2.py in the .venv-rvo interpreter (FUZZYNAV_RVO_PYTHON).
Input: ``{"dt", "neighbor_dist", "max_neighbors", "time_horizon", "steps", "agents": [{"pos",
"goal", "radius", "max_speed"}]}``; output: positions ``[step][agent] = [x, y]``, rows
``0..steps``. Each step the preferred velocity points at the goal at ``max_speed`` (at
``distance / dt`` when nearer), as fuzzynav.motion.crowd.preferred_velocity does.
"""

import json
import math
import sys

import pyrvo


def main() -> None:
    job = json.load(sys.stdin)
    dt = job["dt"]
    sim = pyrvo.RVOSimulator(
        dt,
        job["neighbor_dist"],
        job["max_neighbors"],
        job["time_horizon"],
        job["time_horizon"],
        0.1,
        1.0,
    )
    ids = []
    for a in job["agents"]:
        i = sim.add_agent(tuple(a["pos"]))
        sim.set_agent_radius(i, a["radius"])
        sim.set_agent_max_speed(i, a["max_speed"])
        ids.append(i)
    out = []
    for step in range(job["steps"] + 1):
        rows = []
        for i in ids:
            p = sim.get_agent_position(i)
            rows.append([p.x, p.y])
        out.append(rows)
        if step == job["steps"]:
            break
        for i, a in zip(ids, job["agents"], strict=False):
            p = sim.get_agent_position(i)
            gx, gy = a["goal"][0] - p.x, a["goal"][1] - p.y
            dist = math.hypot(gx, gy)
            pace = min(a["max_speed"], dist / dt)
            scale = pace / dist if dist > 0.0 else 0.0
            sim.set_agent_pref_velocity(i, (gx * scale, gy * scale))
        sim.do_step()
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
