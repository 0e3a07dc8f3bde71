"""Run a scripted crossing in PySocialForce; read JSON on stdin, print JSON.

Run by tests/motion/test_social_pysocialforce.py in the .venv-sf interpreter
(FUZZYNAV_SF_PYTHON). Only the two forces of Helbing & Molnar (1995) are switched on:
``GoalAttractiveForce`` (relaxation to ``v0 e``) and ``PedRepulsiveForce`` (the elliptical
potential with the field of view), each with factor 1; no groups, no obstacles. One bug of
PySocialForce is worked around below (a shim, not a change of its model).
Input: ``{"dt", "steps", "tau", "v0", "sigma", "fov_phi", "fov_factor",
"max_speed_multiplier", "agents": [{"pos", "vel", "goal"}]}``; output: positions
``[step][agent] = [x, y]``, rows ``0..steps``.
"""

import json
import sys
import tempfile
import types

import numpy as np
import pysocialforce as psf
from pysocialforce import forces, potentials
from pysocialforce.utils import stateutils

# PySocialForce 1.1.2's PedPedPotential.grad_r_ab passes the (directions, distances) pair
# of stateutils.desired_directions where the directions are meant (a crash: that force is
# off in its default simulator). The potential module gets a stateutils whose
# desired_directions returns the directions only; nothing else changes.
potentials.stateutils = types.SimpleNamespace(
    vec_diff=stateutils.vec_diff,
    speeds=stateutils.speeds,
    desired_directions=lambda state: stateutils.desired_directions(state)[0],
)


class HelbingMolnar(psf.Simulator):
    def make_forces(self, force_configs):
        chosen = [forces.GoalAttractiveForce(), forces.PedRepulsiveForce()]
        for force in chosen:
            force.init(self, force_configs)
        return chosen


def main() -> None:
    job = json.load(sys.stdin)
    config = f"""
step_width = {job["dt"]}
tau = {job["tau"]}
max_speed_multiplier = {job["max_speed_multiplier"]}
[scene]
enable_group = false
[goal_attractive_force]
factor = 1.0
[ped_repulsive_force]
factor = 1.0
v0 = {job["v0"]}
sigma = {job["sigma"]}
fov_phi = {job["fov_phi"]}
fov_factor = {job["fov_factor"]}
"""
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(config)
    state = np.array([[*a["pos"], *a["vel"], *a["goal"]] for a in job["agents"]], dtype=float)
    sim = HelbingMolnar(state, config_file=f.name)
    sim.step(job["steps"])
    states, _ = sim.get_states()
    print(json.dumps(states[:, :, 0:2].tolist()))


if __name__ == "__main__":
    main()
