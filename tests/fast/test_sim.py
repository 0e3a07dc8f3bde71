"""The compiled twins of the simulator's step (fuzzynav.fast.sim) against the numpy path.

Bit for bit: each twin against its numpy reference on hypothesis-drawn inputs (angles at
the wrap's edges, obstacles on the robot, masked and empty columns, tiny turn rates), and
whole batched runs with ``--kernels numba`` against numpy, trajectory for trajectory.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")

from fuzzynav import kernels
from fuzzynav.controllers.batched import batch_controller
from fuzzynav.controllers.registry import make_controller
from fuzzynav.fast import sim as fast_sim
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, RobotSpec, Scenario
from fuzzynav.sim import NonFiniteCommandError, batch
from fuzzynav.sim.batch import BatchPerception, simulate_batch

EDGE_ANGLES = [math.pi, -math.pi, math.nextafter(math.pi, 0), math.nextafter(-math.pi, 0), 0.0]


@pytest.fixture(autouse=True)
def _numpy_after() -> Iterator[None]:
    yield
    kernels.use("numpy")


def angles() -> st.SearchStrategy[float]:
    return st.one_of(st.sampled_from(EDGE_ANGLES), st.floats(-7.0, 7.0))


@st.composite
def perceptions(draw: st.DrawFn) -> tuple[dict[str, Any], tuple[np.ndarray, ...]]:
    rows = draw(st.integers(1, 5))
    m = draw(st.integers(0, 6))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-5, 5, rows), rng.uniform(-5, 5, rows)
    theta = np.array([draw(angles()) for _ in range(rows)])
    ox, oy = rng.uniform(-6, 6, (rows, m)), rng.uniform(-6, 6, (rows, m))
    if m and draw(st.booleans()):
        ox[0, 0], oy[0, 0] = x[0], y[0]  # an obstacle on the robot: atan2(0, 0)
    if m and draw(st.booleans()):  # straight behind: the bearing's +-pi seam
        ox[-1, -1], oy[-1, -1] = (
            x[-1] - 2.0 * math.cos(theta[-1]),
            y[-1] - 2.0 * math.sin(theta[-1]),
        )
    radius = rng.uniform(0.05, 1.5, (rows, m))
    mask = rng.random((rows, m)) < draw(st.sampled_from([0.0, 0.5, 1.0]))
    r_eff = np.where(mask, radius + 0.2, 0.0)
    goal_x, goal_y = rng.uniform(-8, 8, rows), rng.uniform(-8, 8, rows)
    if draw(st.booleans()):
        goal_x[0], goal_y[0] = x[0], y[0]  # on the goal
    arrays = {
        "goal_x": goal_x, "goal_y": goal_y, "obstacle_x": ox, "obstacle_y": oy,
        "effective_radius": r_eff, "mask": mask,
    }  # fmt: skip
    return arrays, (x, y, theta)


@settings(max_examples=150, deadline=None)
@given(perceptions())
def test_observe_twin_is_the_numpy_perception_bit_for_bit(
    case: tuple[dict[str, Any], tuple[np.ndarray, ...]],
) -> None:
    arrays, (x, y, theta) = case
    args = (*arrays.values(), x, y, theta)
    want = batch.observe_arrays(*args)
    got = fast_sim.observe_arrays(*args)
    names = ("bearing", "distance", "width", "threat", "d_g", "phi_g")
    for name, a, b in zip(names, want, got, strict=True):
        assert a.shape == b.shape, name
        assert a.dtype == b.dtype, name
        assert np.array_equal(a, b), name


def scenario(i: int, rng: np.random.Generator, **changes: Any) -> Scenario:
    circles = tuple(
        Circle(float(rng.uniform(-3, 3)), float(rng.uniform(-3, 3)), float(rng.uniform(0.1, 1)))
        for _ in range(int(rng.integers(0, 5)))
    )
    base = Scenario(f"s{i}", Pose(0.0, 0.0, 0.0), Goal(float(rng.uniform(-4, 4)), 2.0), circles)
    return dataclasses.replace(base, **changes)


@st.composite
def steps(draw: st.DrawFn) -> tuple[Any, ...]:
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    n = draw(st.integers(1, 5))
    dts = st.sampled_from([0.05, 0.1, 0.01])
    limits = st.sampled_from([(0.5, 5.0), (0.0, 0.0), (2.0, 1.0)])
    scenarios = []
    for i in range(n):
        v_max, omega_max = draw(limits)
        robot = RobotSpec(v_max=v_max, omega_max=omega_max)
        changes = {"dt": draw(dts), "stuck_rule": draw(st.booleans()), "robot": robot}
        scenarios.append(scenario(i, rng, time_limit=2.0, **changes))
    run = batch._Run(scenarios, batch_controller(make_controller("apf")), "apf",
                     record_internals=False, progress=None)  # fmt: skip
    run.best[:] = rng.uniform(0.0, 6.0, run.best.shape)
    ids = np.sort(rng.choice(n, size=draw(st.integers(1, n)), replace=False))
    p = BatchPerception.from_scenarios(scenarios).subset(ids)
    rows = ids.shape[0]
    k = draw(st.integers(0, int(run.rules.max_steps.min()) - 1))
    x, y = rng.uniform(-4, 4, rows), rng.uniform(-4, 4, rows)
    theta = np.array([draw(angles()) for _ in range(rows)])
    special = st.sampled_from([0.0, -0.0, 1e-300, -1e-5, 0.0199, 0.02, 0.0201, -0.0201, 7.0])
    v = np.array([draw(st.one_of(special, st.floats(-3.0, 3.0))) for _ in range(rows)])
    omega = np.array([draw(st.one_of(special, st.floats(-8.0, 8.0))) for _ in range(rows)])
    if draw(st.integers(0, 9)) == 0:  # now and then a NaN or an infinity
        (v if draw(st.booleans()) else omega)[-1] = draw(st.sampled_from([np.nan, np.inf]))
    return run, k, ids, p, (x, y, theta), (v, omega)


@settings(max_examples=200, deadline=None)
@given(steps())
def test_advance_twin_is_the_numpy_step_and_end_tests_bit_for_bit(case: tuple[Any, ...]) -> None:
    run, k, ids, p, pose, command = case
    ended: dict[str, list[int]] = {"numpy": [], "numba": []}
    mine = copy.deepcopy(run)
    run.on_end, mine.on_end = ended["numpy"].append, ended["numba"].append
    if not all(np.isfinite(c).all() for c in command):
        with pytest.raises(NonFiniteCommandError) as want_error:
            batch.advance_unicycles(run, k, ids, p, pose, command)
        with pytest.raises(NonFiniteCommandError) as got_error:
            fast_sim.advance_unicycles(mine, k, ids, p, pose, command)
        assert str(got_error.value) == str(want_error.value)
        assert np.array_equal(run.pose, mine.pose)  # nothing written
        return
    want = batch.advance_unicycles(run, k, ids, p, pose, command)
    got = fast_sim.advance_unicycles(mine, k, ids, p, pose, command)
    for a, b in zip(want, got, strict=True):
        assert a.dtype == b.dtype
        assert np.array_equal(a, b)
        assert np.array_equal(np.signbit(a), np.signbit(b))  # signed zeros too
    for field in ("best", "pose", "command", "outcome", "steps"):
        a, b = getattr(run, field), getattr(mine, field)
        assert np.array_equal(a, b), field
        assert np.array_equal(np.signbit(a), np.signbit(b)), field
    assert ended["numpy"] == ended["numba"]


def worlds(count: int, seed: int = 11) -> list[Scenario]:
    from fuzzynav.worlds import WorldSpec, generate_world

    return [
        dataclasses.replace(generate_world(WorldSpec(), seed, i).scenario, time_limit=12.0)
        for i in range(count)
    ]


def edge_worlds() -> list[Scenario]:
    start = Pose(0.0, 0.0, 0.5)
    return [
        Scenario("inside", start, Goal(4.0, 0.0), (Circle(0.02, 0.0, 0.2),)),
        Scenario("at-goal", start, Goal(0.05, 0.0)),
        Scenario("empty", start, Goal(2.0, 1.0), time_limit=8.0),
    ]


def both(
    scenarios: list[Scenario], name: str, options: Callable[[], dict[str, Any]] = dict
) -> tuple[list[Any], list[Any]]:
    """The runs with numpy and with numba (``options()``: fresh arguments for each)."""
    out = []
    for backend in ("numpy", "numba"):
        kernels.use(backend)
        out.append(simulate_batch(scenarios, make_controller(name), **options()))
    kernels.use("numpy")
    return out[0], out[1]


def assert_same(want: list[Any], got: list[Any]) -> None:
    for a, b in zip(want, got, strict=True):
        assert (a.outcome, a.scenario_name) == (b.outcome, b.scenario_name)
        assert sorted(a.data) == sorted(b.data)
        for column in a.data:
            if column != "compute_us":  # measured time
                assert np.array_equal(a.data[column], b.data[column]), (a.scenario_name, column)


@pytest.mark.parametrize("name", ["fuzzy", "spf", "apf", "fajen-warren"])
def test_whole_batched_runs_with_numba_equal_numpy(name: str) -> None:
    want, got = both([*worlds(3), *edge_worlds()], name, lambda: {"record_internals": True})
    assert {t.outcome for t in want} >= {"collision", "reached"}
    assert_same(want, got)


def test_moving_obstacles_and_stuck_off_with_numba_equal_numpy() -> None:
    from fuzzynav.worlds import WorldSpec, generate_world
    from fuzzynav.worlds.moving import add_moving_obstacles

    spec = WorldSpec()
    moving = [add_moving_obstacles(generate_world(spec, 3, i), spec, 3) for i in range(3)]
    scenarios = [
        dataclasses.replace(w.scenario, time_limit=8.0, stuck_rule=i != 1)
        for i, w in enumerate(moving)
    ]
    assert_same(*both(scenarios, "fuzzy"))


def test_a_sensor_run_with_numba_equals_numpy() -> None:
    from fuzzynav.sensors import make_perception

    scenarios = [dataclasses.replace(s, time_limit=6.0) for s in worlds(2, seed=5)]
    lidar = make_perception("lidar", faults="noise=0.01")
    want, got = both(
        scenarios,
        "fuzzy",
        lambda: {"perception": lidar, "rngs": [np.random.default_rng(i) for i in (1, 2)]},
    )
    assert_same(want, got)
