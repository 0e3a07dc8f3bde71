"""The compiled twin of the batched ``vfh`` (``fuzzynav.fast.vfh``) equals numpy, to the bit.

The numpy path (``batched_vfh._numpy_command``) is the reference: the twin must give the
same commands, internals and state (binary histograms, previous directions), exactly, on
hypothesis-drawn observations and states, on every observation of real episodes (oracle
and a faulty lidar), and along whole batched episodes.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav import kernels
from fuzzynav.controllers.batched import BatchObservation
from fuzzynav.controllers.batched_vfh import BatchVectorFieldHistogram, _numpy_command
from fuzzynav.controllers.registry import make_controller
from fuzzynav.sensors import make_perception
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world

pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")
from fuzzynav.fast.vfh import batch_command  # after the skip

PI = math.pi
ANGLES = st.one_of(st.sampled_from([0.0, -PI, PI / 2, -PI / 2]), st.floats(-PI, PI))
FAULTY = "dropout=0.2,noise=0.02,nan=0.05"


@pytest.fixture
def numba_backend() -> Iterator[None]:
    kernels.use("numba")
    try:
        yield
    finally:
        kernels.use("numpy")


@st.composite
def observations(draw: st.DrawFn, max_rows: int = 4, max_obstacles: int = 6) -> BatchObservation:
    """1..max_rows rows of obstacle circles (the controller casts its own scan)."""
    rows = draw(st.integers(1, max_rows))
    m = draw(st.integers(0, max_obstacles))
    floats = lambda lo, hi: st.floats(lo, hi, allow_nan=False)  # noqa: E731

    def column(strategy: st.SearchStrategy[float], n: int = rows) -> np.ndarray:
        return np.array(draw(st.lists(strategy, min_size=n, max_size=n)), dtype=np.float64)

    def grid(strategy: st.SearchStrategy[float]) -> np.ndarray:
        return column(strategy, rows * m).reshape(rows, m)

    mask = np.array(draw(st.lists(st.booleans(), min_size=rows * m, max_size=rows * m)))
    mask = mask.reshape(rows, m).astype(bool)
    return BatchObservation(
        episode=np.arange(rows),
        t=np.zeros(rows),
        dt=column(st.sampled_from([0.01, 0.1])),
        d_g=column(floats(0.05, 6.0)),
        phi_g=column(ANGLES),
        v=column(st.one_of(st.just(0.0), floats(-0.1, 0.4))),
        omega=column(st.one_of(st.just(0.0), floats(-2.0, 2.0))),
        obstacle_bearing=np.where(mask, grid(ANGLES), 0.0),
        obstacle_distance=np.where(mask, grid(floats(0.1, 2.5)), 0.0),
        obstacle_radius=np.where(mask, grid(floats(0.05, 0.6)), 0.0),
        obstacle_width=np.zeros((rows, m)),
        obstacle_mask=mask,
        threat=np.full(rows, -1),
        robot_radius=column(floats(0.05, 0.2)),
        v_max=column(st.sampled_from([0.2, 0.3, 0.5])),
        omega_max=column(st.sampled_from([0.0, 0.5, 1.0, 3.0])),
    )


def twins(rows: int, **params: object) -> tuple[BatchVectorFieldHistogram, ...]:
    one = make_controller("vfh", **params).batch()
    one.reset(rows)
    return one, copy.deepcopy(one)


def step_both(
    one: BatchVectorFieldHistogram,
    two: BatchVectorFieldHistogram,
    obs: BatchObservation,
    where: str = "",
) -> None:
    """One step of each; commands, internals and states must be the same bits."""
    a, b = _numpy_command(one, obs), batch_command(two, obs)
    np.testing.assert_array_equal(b.v, a.v, err_msg=where)
    np.testing.assert_array_equal(b.omega, a.omega, err_msg=where)
    assert set(a.internals) == set(b.internals)
    for key, value in a.internals.items():
        np.testing.assert_array_equal(b.internals[key], value, err_msg=f"{where} {key}")
    np.testing.assert_array_equal(two._binary, one._binary, err_msg=where)
    np.testing.assert_array_equal(two._previous, one._previous, err_msg=where)


@settings(max_examples=120)
@given(
    observations(),
    st.randoms(use_true_random=False),
    st.sampled_from([{}, {"s_max": 4.0}, {"sector": math.radians(7.0), "tau_low": 0.1}]),
)
def test_the_twin_equals_numpy_on_drawn_observations_and_states(
    obs: BatchObservation, rnd: object, params: dict
) -> None:
    one, two = twins(obs.rows, **params)
    rng = np.random.default_rng(rnd.getrandbits(32))  # type: ignore[attr-defined]
    state = rng.random(one._binary.shape) < 0.3  # some sectors blocked by hysteresis
    previous = np.where(rng.random(obs.rows) < 0.3, math.nan, rng.uniform(-PI, PI, obs.rows))
    for c in (one, two):
        c._binary[...] = state
        c._previous[...] = previous
    for k in range(3):  # the state carries over
        step_both(one, two, obs, f"step {k}")


def recorded(worlds: int, perception: str | None = None) -> list[BatchObservation]:
    """Every observation of a numpy batched vfh run on worlds 0.. of seed 0."""
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(worlds)]
    out: list[BatchObservation] = []
    extra: dict[str, object] = {}
    if perception is not None:
        extra["perception"] = make_perception(perception, faults=FAULTY)
        extra["rngs"] = [np.random.default_rng(i) for i in range(worlds)]
    simulate_batch(
        scenarios, make_controller("vfh"), observed=lambda k, ids, o: out.append(o), **extra
    )
    return out


@pytest.mark.parametrize("perception", [None, "lidar"])
def test_the_twin_equals_numpy_on_real_observations(perception: str | None) -> None:
    worlds = 3
    steps = recorded(worlds, perception)
    assert len(steps) > 500  # whole episodes, batches shrinking as episodes end
    assert perception is None or hasattr(steps[0], "scan_ranges")
    one, two = twins(worlds)
    for k, obs in enumerate(steps):
        step_both(one, two, obs, f"step {k}")


def test_the_backend_switch_reaches_the_twin(numba_backend: None) -> None:
    assert kernels.lookup("vfh.batch_command", _numpy_command) is batch_command


@pytest.mark.parametrize("perception", [None, "lidar"])
def test_whole_batched_episodes_are_the_same_with_numba(
    numba_backend: None, perception: str | None
) -> None:
    n = 10 if perception is None else 4
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(n)]

    def run() -> list:
        extra: dict[str, object] = {}
        if perception is not None:
            extra["perception"] = make_perception(perception, faults=FAULTY)
            extra["rngs"] = [np.random.default_rng(i) for i in range(n)]
        return simulate_batch(scenarios, make_controller("vfh"), **extra)

    fast = run()
    kernels.use("numpy")
    slow = run()
    for one, two in zip(slow, fast, strict=True):
        assert one.outcome == two.outcome
        for column in ("x", "y", "theta", "v", "omega"):
            np.testing.assert_array_equal(getattr(two, column), getattr(one, column))
