"""A crowd that avoids the robot (``[crowd] reactive = true``), ORCA and social force."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fuzzynav import compute_metrics, make_controller
from fuzzynav.motion import MotionPlan
from fuzzynav.motion.crowd import rollout
from fuzzynav.motion.plan import clearance_along
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, CrowdSpec, Goal, Scenario
from fuzzynav.sim import simulate
from fuzzynav.sim.batch import simulate_batch
from tests.sim.test_batch import assert_same

MODELS = ["orca", "social"]


def _scene(model: str, reactive: bool, seed: int = 5, agents: int = 3) -> Scenario:
    crowd = CrowdSpec(
        model=model,
        agents=agents,
        seed=seed,
        radius=0.15,
        speed=0.3,
        region=(0.5, -1.5, 3.5, 1.5),
        reactive=reactive,
    )
    return Scenario(
        "reactive",
        Pose(0.0, 0.0, 0.0),
        Goal(4.0, 0.0),
        (Circle(2.0, 1.2, 0.2),),
        time_limit=30.0,
        crowd=crowd,
    )


@pytest.mark.parametrize("model", MODELS)
def test_agents_go_round_a_robot_standing_on_their_path(model: str) -> None:
    """The blind crowd walks through a robot placed on agent 0's path; the reactive one not."""
    blind = _scene(model, reactive=False)
    path = rollout([blind]).samples[0, :, 0]
    mid = path[path.shape[0] // 8]  # on the way to the turn-back point
    r_robot = blind.robot.radius
    plan = MotionPlan([replace(blind, crowd=replace(blind.crowd, reactive=True))])
    robot = np.array([[mid[0], mid[1], 0.0, 0.0]])
    one = np.zeros(1, dtype=np.intp)
    gaps = []
    for k in range(1, 400):
        x, y = plan.positions(np.array([k * 0.05]), one, robot)
        gaps.append(np.hypot(x[0, 1:] - mid[0], y[0, 1:] - mid[1]).min() - 0.15 - r_robot)
    # ORCA lets discs touch (to rounding); the social force keeps a personal space.
    assert min(gaps) > (-1e-6 if model == "orca" else 0.2)
    blind_gap = np.hypot(path[:, 0] - mid[0], path[:, 1] - mid[1]).min() - 0.15 - r_robot
    assert blind_gap < -0.15  # the blind agent walked right through it


@pytest.mark.parametrize("model", MODELS)
def test_a_robot_blind_plan_ignores_the_robot_state(model: str) -> None:
    scene = _scene(model, reactive=False)
    plan = MotionPlan([scene])
    assert not plan.reactive
    t = np.array([3.0])
    one = np.zeros(1, dtype=np.intp)
    a = plan.positions(t, one, np.array([[2.0, 0.0, 0.3, 0.0]]))
    b = plan.positions(t, one)
    np.testing.assert_array_equal(a[0], b[0])


@pytest.mark.parametrize("model", MODELS)
def test_reactive_batch_equals_single_and_the_metrics_replay_it(model: str) -> None:
    scenes = [_scene(model, True, seed) for seed in (1, 2, 3)]
    scenes.append(_scene(model, False, 4))  # a blind crowd in the same batch
    singles = [simulate(s, make_controller("fuzzy")) for s in scenes]
    batch = simulate_batch(scenes, make_controller("fuzzy"), record_internals=True)
    for one, many in zip(singles, batch, strict=True):
        assert_same(one, many)
    # The robot changed what the crowd did (the reactive runs differ from blind ones).
    blind = simulate(
        replace(scenes[0], crowd=replace(scenes[0].crowd, reactive=False)), make_controller("fuzzy")
    )
    assert len(blind) != len(singles[0]) or not np.array_equal(blind.x, singles[0].x)
    # The metrics replay the crowd along the trajectory: a collision is a contact there.
    for run, s in zip(singles, scenes, strict=True):
        gap = clearance_along(s, run.t, run.x, run.y, run.theta, run.v)
        m = compute_metrics(run, s)
        assert m.min_clearance <= gap.min() + 1e-12
        if run.outcome == "collision":
            assert m.min_clearance < 0.0
