"""Moving obstacles in the loops: the instant's world, batched equal to single, static untouched."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from fuzzynav import compute_metrics, load_scenario, make_controller
from fuzzynav.controllers.base import Observation
from fuzzynav.controllers.registry import CONTROLLERS
from fuzzynav.motion import MotionPlan
from fuzzynav.robot.types import Command, Pose
from fuzzynav.scenarios.loader import list_scenarios
from fuzzynav.scenarios.model import Circle, CrowdSpec, Goal, Scenario
from fuzzynav.sensors import make_perception
from fuzzynav.sim import SimulationError, simulate
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.sim.moving import frozen_scenarios, plan_of
from fuzzynav.sim.step import StepParams
from tests.sim.test_batch import assert_same


@dataclass
class Recorder:
    """Drives at a constant command and keeps every observation."""

    v: float = 0.0
    omega: float = 0.0
    name: str = "recorder"
    seen: list[Observation] = field(default_factory=list)

    def reset(self) -> None:
        self.seen.clear()

    def command(self, observation: Observation) -> Command:
        self.seen.append(observation)
        return Command(self.v, self.omega)


def _scene(*circles: Circle, crowd: CrowdSpec | None = None, limit: float = 20.0) -> Scenario:
    return Scenario(
        "moving", Pose(0.0, 0.0, 0.0), Goal(4.0, 0.0), circles, time_limit=limit, crowd=crowd
    )


def test_a_circle_that_runs_into_a_standing_robot_is_a_collision_at_that_instant() -> None:
    """Centre at x(t) = 2 - 0.3 t: contact (gap 0.25 m) at t = 5.833 s; the first row past it."""
    scene = _scene(Circle(2.0, 0.0, 0.2, -0.3, 0.0))
    run = simulate(scene, Recorder())
    assert run.outcome == "collision"
    k = len(run) - 1
    assert k == 584  # t = 5.84 s, the first control instant after contact
    assert 2.0 - 0.3 * run.t[k] < 0.25 < 2.0 - 0.3 * run.t[k - 1]


def test_oracle_sees_each_obstacle_where_it_is_at_that_instant() -> None:
    loop = Circle(1.0, 1.0, 0.1, waypoints=((2.0, 1.0), (2.0, 2.0)), speed=0.4)
    scene = _scene(Circle(3.0, -1.0, 0.2, 0.1, 0.05), loop, limit=5.0)
    rec = Recorder()
    run = simulate(scene, rec)
    assert run.outcome == "timeout"
    plan = MotionPlan([scene])
    for obs in rec.seen[::37]:
        x, y = plan.positions(np.array([obs.t]))
        want = np.hypot(x[0], y[0])  # the robot stays at the origin facing +x
        np.testing.assert_allclose(obs.obstacle_distance, want, rtol=0, atol=1e-12)
        np.testing.assert_allclose(obs.obstacle_bearing, np.arctan2(y[0], x[0]), atol=1e-12)


def test_lidar_reads_the_moving_circle_where_it_is() -> None:
    """A circle coming straight at the robot: the beam dead ahead reads d(t) - r (+noise)."""
    scene = _scene(Circle(3.0, 0.0, 0.2, -0.3, 0.0), limit=5.0)
    rec = Recorder()
    simulate(scene, rec, perception=make_perception("lidar"))
    for obs in rec.seen[::50]:
        assert obs.scan is not None
        ahead = int(np.argmin(np.abs(obs.scan.angles)))
        want = 3.0 - 0.3 * obs.t - 0.2
        assert abs(float(obs.scan.ranges[ahead]) - want) < 0.06


def dynamic_scenes() -> list[Scenario]:
    crowd = CrowdSpec(agents=3, seed=5, radius=0.12, speed=0.3, region=(0.5, -1.5, 3.5, 1.5))
    return [
        load_scenario("dynamic/crossing"),
        _scene(Circle(2.0, 1.0, 0.2, 0.0, -0.3), Circle(2.5, -0.4, 0.2), limit=30.0),
        _scene(Circle(2.5, 0.3, 0.2, waypoints=((2.5, -0.5),), speed=0.2), crowd=crowd),
        load_scenario("paper/b"),  # a static one in the same batch
    ]


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_dynamic_batch_equals_single_for_every_controller(name: str) -> None:
    scenes = dynamic_scenes()
    singles = [simulate(s, make_controller(name)) for s in scenes]
    batch = simulate_batch(scenes, make_controller(name), record_internals=True)
    for single, batched in zip(singles, batch, strict=True):
        assert_same(single, batched)
    assert len(singles[0]) > 100


@pytest.mark.parametrize("sensor", ["sonar", "lidar"])
def test_dynamic_sensor_batch_equals_single(sensor: str) -> None:
    scenes = dynamic_scenes()[:3]
    p = make_perception(sensor)
    singles = [
        simulate(s, make_controller("fuzzy"), perception=p, rng=np.random.default_rng(i))
        for i, s in enumerate(scenes)
    ]
    rngs = [np.random.default_rng(i) for i in range(len(scenes))]
    batch = simulate_batch(
        scenes, make_controller("fuzzy"), perception=p, rngs=rngs, record_internals=True
    )
    for single, batched in zip(singles, batch, strict=True):
        assert_same(single, batched)


def test_min_clearance_is_against_the_obstacles_of_each_instant() -> None:
    scene = load_scenario("dynamic/crossing")
    run = simulate(scene, make_controller("apf"))
    plan = MotionPlan([scene])
    slow = math.inf
    for t, x, y in zip(run.t, run.x, run.y, strict=True):
        cx, cy = plan.positions(np.array([t]))
        gaps = np.hypot(cx[0] - x, cy[0] - y) - plan.radius[0] - scene.robot.radius
        slow = min(slow, float(gaps.min()))
    assert compute_metrics(run, scene).min_clearance == pytest.approx(slow, abs=1e-12)
    # Not the clearance against the obstacles frozen where they started:
    frozen = compute_metrics(run, frozen_scenarios([scene], plan)[0])
    assert abs(frozen.min_clearance - slow) > 0.01


def test_static_scenarios_never_build_a_plan() -> None:
    static = [load_scenario(n) for n in list_scenarios() if not n.startswith("dynamic/")]
    assert static
    assert all(plan_of([s]) is None for s in static)
    assert plan_of([load_scenario("dynamic/crossing")]) is not None


def test_step_api_refuses_moving_obstacles() -> None:
    with pytest.raises(SimulationError, match="static obstacles"):
        StepParams.from_scenarios([load_scenario("dynamic/crossing")])
