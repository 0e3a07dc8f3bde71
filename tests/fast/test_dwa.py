"""The compiled twin of the batched ``dwa`` (``fuzzynav.fast.dwa``) equals numpy, to the bit.

The numpy path (``batched_dwa._numpy_command``) is the reference: the twin must give the
same commands and internals, exactly, on hypothesis-drawn observations (obstacles at or
inside the grown surface, dead ahead, a goal dead ahead, standing robots), on every
observation of real episodes, and along whole batched episodes.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav import kernels
from fuzzynav.controllers.batched import BatchCommand, BatchObservation
from fuzzynav.controllers.batched_dwa import _numpy_command
from fuzzynav.controllers.registry import make_controller
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world

pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")
from fuzzynav.fast.dwa import batch_command  # after the skip

PI = math.pi
# Values that hit the rules' edges: zero (dead ahead, no turn), +-pi (behind), tiny ones.
ANGLES = st.one_of(st.sampled_from([0.0, -PI, PI / 2, -PI / 2, 1e-13]), st.floats(-PI, PI))


@pytest.fixture
def numba_backend() -> Iterator[None]:
    kernels.use("numba")
    try:
        yield
    finally:
        kernels.use("numpy")


@st.composite
def observations(draw: st.DrawFn, max_rows: int = 4, max_obstacles: int = 5) -> BatchObservation:
    """A batch of 1..max_rows rows, each with its own obstacles (padded and masked)."""
    rows = draw(st.integers(1, max_rows))
    m = draw(st.integers(0, max_obstacles))
    floats = lambda lo, hi: st.floats(lo, hi, allow_nan=False)  # noqa: E731
    speed = st.one_of(st.just(0.0), floats(0.0, 0.4))
    turn = st.one_of(st.just(0.0), floats(-2.0, 2.0))

    def column(strategy: st.SearchStrategy[float], n: int = rows) -> np.ndarray:
        return np.array(draw(st.lists(strategy, min_size=n, max_size=n)), dtype=np.float64)

    def grid(strategy: st.SearchStrategy[float]) -> np.ndarray:
        return column(strategy, rows * m).reshape(rows, m)

    robot = column(floats(0.05, 0.2))
    radius = grid(floats(0.02, 0.5))
    # Distances from inside the grown circle to beyond the cull radius.
    distance = grid(st.one_of(floats(0.0, 0.8), floats(0.8, 3.0)))
    mask = np.array(draw(st.lists(st.booleans(), min_size=rows * m, max_size=rows * m)))
    mask = mask.reshape(rows, m).astype(bool)
    if draw(st.booleans()) and m:  # one obstacle exactly on the grown surface
        distance[0, 0] = radius[0, 0] + robot[0] + 0.05
    zeros = np.zeros((rows, m))
    return BatchObservation(
        episode=np.arange(rows),
        t=np.zeros(rows),
        dt=column(st.sampled_from([0.01, 0.05, 0.1])),
        d_g=column(floats(0.05, 6.0)),
        phi_g=column(ANGLES),
        v=column(speed),
        omega=column(turn),
        obstacle_bearing=np.where(mask, grid(ANGLES), 0.0),
        obstacle_distance=np.where(mask, distance, 0.0),
        obstacle_radius=np.where(mask, radius, 0.0),
        obstacle_width=zeros,
        obstacle_mask=mask,
        threat=np.full(rows, -1),
        robot_radius=robot,
        v_max=column(st.sampled_from([0.2, 0.3, 0.5])),
        omega_max=column(st.sampled_from([0.0, 0.5, 1.0, 3.0])),
    )


def assert_same(one: BatchCommand, two: BatchCommand, where: str = "") -> None:
    np.testing.assert_array_equal(two.v, one.v, err_msg=where)
    np.testing.assert_array_equal(two.omega, one.omega, err_msg=where)
    assert set(one.internals) == set(two.internals)
    for key, value in one.internals.items():
        np.testing.assert_array_equal(two.internals[key], value, err_msg=f"{where} {key}")


@settings(max_examples=150)
@given(observations(), st.sampled_from([{}, {"n_v": 1, "n_omega": 1}, {"n_v": 4, "n_omega": 6}]))
def test_the_twin_equals_numpy_on_drawn_observations(obs: BatchObservation, params: dict) -> None:
    batch = make_controller("dwa", **params).batch()
    assert_same(_numpy_command(batch, obs), batch_command(batch, obs))


def recorded(name: str, worlds: int) -> list[BatchObservation]:
    """Every observation of a numpy batched run of ``name`` on worlds 0.. of seed 0."""
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(worlds)]
    out: list[BatchObservation] = []
    simulate_batch(scenarios, make_controller(name), observed=lambda k, ids, o: out.append(o))
    return out


def test_the_twin_equals_numpy_on_real_observations() -> None:
    batch = make_controller("dwa").batch()
    steps = recorded("dwa", 4)
    assert len(steps) > 500  # whole episodes, batches shrinking as episodes end
    for k, obs in enumerate(steps):
        assert_same(_numpy_command(batch, obs), batch_command(batch, obs), f"step {k}")


def test_the_backend_switch_reaches_the_twin(numba_backend: None) -> None:
    assert kernels.lookup("dwa.batch_command", _numpy_command) is batch_command


def test_whole_batched_episodes_are_the_same_with_numba(numba_backend: None) -> None:
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(10)]
    fast = simulate_batch(scenarios, make_controller("dwa"), record_internals=True)
    kernels.use("numpy")
    slow = simulate_batch(scenarios, make_controller("dwa"), record_internals=True)
    for one, two in zip(slow, fast, strict=True):
        assert one.outcome == two.outcome
        for column in ("x", "y", "theta", "v", "omega"):
            np.testing.assert_array_equal(getattr(two, column), getattr(one, column))


@given(
    st.one_of(st.floats(), st.sampled_from([0.0, -0.0, 2 * PI, -2 * PI, 4 * PI, -PI])),
    st.sampled_from([2 * PI, 72.0, 71.0, 1.0, 3.0]),
)
def test_the_kernels_mod_is_numpys(a: float, b: float) -> None:
    from fuzzynav.fast._npmath import mod

    with np.errstate(invalid="ignore"):
        expected = np.mod(a, b)
    got = mod(a, b)
    assert np.array_equal(np.float64(got), expected, equal_nan=True)
    assert math.copysign(1.0, got) == math.copysign(1.0, expected) or math.isnan(got)
