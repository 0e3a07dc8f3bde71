"""Worlds with walls, polygons and a map, batched: the same trajectories as one by one.

The batched loop (:mod:`fuzzynav.sim.batch_shapes`, :mod:`fuzzynav.geometry_batch`) against
:func:`fuzzynav.sim.simulate`, the single loop, whose geometry is checked against the slow
twins in ``tests/worlds/test_geometry.py``: every controller on walled worlds and on
``worlds/room`` (walls thick and thin, a non-convex polygon, an image map, a circle), with
oracle perception, sonar and lidar; mixed batches; the recorded scans.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fuzzynav.controllers.registry import CONTROLLERS, make_controller
from fuzzynav.perception import OraclePerception
from fuzzynav.robot.types import Pose
from fuzzynav.ros.bagdir import BatchScans
from fuzzynav.ros.record import RecordingPerception
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Circle, Goal, Polygon, Scenario, Wall
from fuzzynav.sensors import make_perception
from fuzzynav.sim import Trajectory, simulate
from fuzzynav.sim.batch import BatchPerception, simulate_batch
from fuzzynav.sim.batch_shapes import ShapeBatchPerception, ShapeOracleObservation
from fuzzynav.world import World
from fuzzynav.worlds import WorldSpec, generate_world
from fuzzynav.worlds.families import family_world

TOLERANCE = 1e-9
#: Controllers whose single run is slow (many rollouts or a histogram per step).
SLOW = {"dwa", "vfh"}


def short(scenarios: list[Scenario], seconds: float) -> list[Scenario]:
    return [dataclasses.replace(s, time_limit=min(s.time_limit, seconds)) for s in scenarios]


def walled(n: int, seed: int = 0) -> list[Scenario]:
    spec = WorldSpec()
    return [family_world("walled", generate_world(spec, seed, i), spec).scenario for i in range(n)]


def trap() -> Scenario:
    """A U of thick and thin walls and a polygon in front of the start: close encounters."""
    walls = (
        Wall(1.2, -0.6, 1.2, 0.6, 0.06),
        Wall(0.6, 0.6, 1.2, 0.6),
        Wall(0.6, -0.6, 1.2, -0.6, 0.02),
        Wall(2.5, 0.9, 2.5, 0.9, 0.3),  # a point wall: a disc
    )
    poly = (Polygon(((2.0, -0.3), (2.6, -0.2), (2.2, 0.0), (2.6, 0.3), (2.0, 0.2))),)
    return Scenario(
        "trap",
        Pose(0.3, 0.05, 0.1),
        Goal(3.8, 0.0),
        (Circle(3.0, -0.6, 0.2),),
        walls=walls,
        polygons=poly,
        time_limit=8.0,
    )


def scenes(name: str) -> list[Scenario]:
    """Every kind of shape, long enough for walls to matter.

    ``apf`` not in walled world 0 of seed 0, nor in the trap after 3 s: in a local minimum
    (forces of 1e-4 N from terms of order 1) it amplifies the last-bit difference of the
    circles' arithmetic (numpy's atan2 and hypot in the batch, math's alone: 3e-20 m at
    step 175 of world 0) tenfold every 7 steps, past 1e-9 m at step 701. The shapes' values
    are the same bit for bit (``test_rows_are_the_single_observations_bit_for_bit``).
    """
    room = load_scenario("worlds/room")
    if name in SLOW:
        return [*short([room], 3.0), *short(walled(1), 6.0), trap()]
    if name == "apf":
        return [*short([room], 10.0), *short(walled(3, seed=1), 12.0), *short([trap()], 3.0)]
    return [*short([room], 10.0), *short(walled(3), 12.0), trap()]


def assert_same(single: Trajectory, batch: Trajectory) -> None:
    """Same outcome, rows and columns; every column but the measured time within 1e-9."""
    where = f"{single.scenario_name} {single.controller_name}"
    assert batch.outcome == single.outcome, where
    assert len(batch) == len(single), where
    assert set(batch.columns) == set(single.columns), where
    for column in set(single.columns) - {"compute_us"}:
        np.testing.assert_allclose(
            batch[column], single[column], rtol=0, atol=TOLERANCE, err_msg=f"{where} {column}"
        )


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_batch_equals_single_for_every_controller(name: str) -> None:
    scenarios = scenes(name)
    batch = simulate_batch(scenarios, make_controller(name), record_internals=True)
    for scenario, batched in zip(scenarios, batch, strict=True):
        assert_same(simulate(scenario, make_controller(name)), batched)
    assert any(len(t) > 100 for t in batch)


@pytest.mark.parametrize(
    ("name", "sensor"), [("fuzzy", "sonar"), ("vfh", "lidar"), ("spf", "lidar")]
)
def test_sensor_batch_equals_single(name: str, sensor: str) -> None:
    scenarios = scenes("dwa")
    faults = "noise=0.01,dropout=0.1,nan=0.02" if sensor == "sonar" else None
    perception = make_perception(sensor, faults=faults)
    rngs = [np.random.default_rng([5, i]) for i in range(len(scenarios))]
    batch = simulate_batch(
        scenarios, make_controller(name), perception=perception, rngs=rngs, record_internals=True
    )
    for i, (scenario, batched) in enumerate(zip(scenarios, batch, strict=True)):
        single = simulate(
            scenario,
            make_controller(name),
            perception=perception,
            rng=np.random.default_rng([5, i]),
        )
        assert_same(single, batched)


def test_a_mixed_batch_equals_single_and_keeps_its_order() -> None:
    circles = [generate_world(WorldSpec(), 0, i).scenario for i in range(2)]
    scenarios = short([circles[0], trap(), circles[1], *walled(1)], 6.0)
    ended: list[int] = []
    batch = simulate_batch(
        scenarios, make_controller("vfh"), progress=ended.append, record_internals=True
    )
    assert [t.scenario_name for t in batch] == [s.name for s in scenarios]
    for scenario, batched in zip(scenarios, batch, strict=True):
        assert_same(simulate(scenario, make_controller("vfh")), batched)
    assert sum(ended) == len(scenarios)


def test_shape_worlds_do_not_depend_on_the_batch() -> None:
    scenarios = short([*walled(3, seed=2), trap()], 5.0)
    forward = simulate_batch(scenarios, make_controller("fuzzy"))
    backward = simulate_batch(scenarios[::-1], make_controller("fuzzy"))
    alone = simulate_batch(scenarios[1:2], make_controller("fuzzy"))
    for a, b in zip(forward, backward[::-1], strict=True):
        np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(forward[1].x, alone[0].x)


def test_rows_are_the_single_observations_bit_for_bit() -> None:
    """Obstacles, threat and scan of every row equal OraclePerception's (circles to 1e-12)."""
    scenarios = [load_scenario("worlds/room"), trap(), *walled(2)]
    p = ShapeBatchPerception.around(BatchPerception.from_scenarios(scenarios), scenarios, None)
    rng = np.random.default_rng(1)
    n = len(scenarios)
    for _ in range(20):
        pose = (rng.uniform(-0.5, 4.5, n), rng.uniform(-0.9, 0.9, n), rng.uniform(-3, 3, n))
        obs = p.observe(np.arange(n), pose, np.zeros(n), np.zeros(n), np.zeros(n))
        assert isinstance(obs, ShapeOracleObservation)
        clearance = p.clearance(pose[0], pose[1])
        for j, scenario in enumerate(scenarios):
            oracle = OraclePerception.from_scenario(scenario)
            x, y, th = (float(a[j]) for a in pose)
            single = oracle.observe_xyt(x, y, th, 0.0, 0.0, 0.0)
            row = obs.row(j)
            k = len(scenario.obstacles)
            assert row.threat == single.threat
            for field in ("obstacle_bearing", "obstacle_distance", "obstacle_width"):
                got, want = getattr(row, field), getattr(single, field)
                np.testing.assert_allclose(got[:k], want[:k], rtol=0, atol=1e-12)
                np.testing.assert_array_equal(got[k:], want[k:])  # shapes: bit for bit
            np.testing.assert_array_equal(row.obstacle_radius, single.obstacle_radius)
            assert row.scan is not None
            assert single.scan is not None
            np.testing.assert_array_equal(row.scan.valid, single.scan.valid)
            np.testing.assert_allclose(row.scan.ranges, single.scan.ranges, rtol=0, atol=1e-12)
            want_c = World.from_scenario(scenario).point_clearance(x, y, scenario.robot.radius)
            assert math.isclose(float(clearance[j]), want_c, rel_tol=0, abs_tol=1e-12)


@pytest.mark.parametrize("sensor", ["oracle", "lidar"])
def test_the_recorded_scans_are_the_single_run_s(sensor: str) -> None:
    """What ``--bag-dir`` records from a batch: each step's scan, as recorded alone."""
    scenarios = short([trap(), *walled(1)], 3.0)
    perception = make_perception(sensor)
    recorder = BatchScans(len(scenarios))
    rngs = None if sensor == "oracle" else [np.random.default_rng(0) for _ in scenarios]
    batch = simulate_batch(
        scenarios, make_controller("fuzzy"), perception=perception, rngs=rngs, observed=recorder
    )
    for e, scenario in enumerate(scenarios):
        rec = RecordingPerception(perception)
        simulate(scenario, make_controller("fuzzy"), perception=rec)
        scans = recorder.of(e)
        assert scans is not None
        assert len(scans) == len(batch[e]) - 1 == len(rec.scans)
        for batched, alone in zip(scans, rec.scans, strict=True):
            assert alone is not None
            np.testing.assert_array_equal(batched.valid, alone.valid)
            np.testing.assert_allclose(batched.ranges, alone.ranges, rtol=0, atol=1e-9)


def test_moving_circles_and_other_robots_among_walls() -> None:
    """Moving obstacles and the diff-drive and tricycle models in a walled world."""
    base = short(walled(1, seed=4), 6.0)[0]
    first = base.obstacles[0]
    moving = dataclasses.replace(
        base,
        name="moving",
        obstacles=(dataclasses.replace(first, vx=0.0, vy=0.3), *base.obstacles[1:]),
    )
    robots = [
        dataclasses.replace(base, name=model, robot=dataclasses.replace(base.robot, model=model))
        for model in ("diff-drive", "tricycle")
    ]
    scenarios = [moving, *robots]
    batch = simulate_batch(scenarios, make_controller("spf"), record_internals=True)
    for scenario, batched in zip(scenarios, batch, strict=True):
        assert_same(simulate(scenario, make_controller("spf")), batched)
