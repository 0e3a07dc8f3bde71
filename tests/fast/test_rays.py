"""The compiled twins of area ``rays`` (fuzzynav.fast.rays) against the numpy path, bit for bit.

Each twin is called directly and compared with its numpy original by exact equality
(``np.array_equal``, NaN nowhere in the outputs) on hypothesis-drawn inputs and on real
worlds; a whole batched sensor run with ``--kernels numba`` gives the same trajectories as
with numpy.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")

from fuzzynav import kernels
from fuzzynav.controllers.registry import make_controller
from fuzzynav.fast import rays as fast
from fuzzynav.sensors import LIDAR, SONAR, make_perception
from fuzzynav.sensors.batch_rays import (
    batch_ray_ranges_dense,
    batch_ray_ranges_numpy,
)
from fuzzynav.sensors.batched import (
    FaultState,
    scan_estimates_numpy,
    scan_readings_numpy,
)
from fuzzynav.sensors.faults import parse_faults
from fuzzynav.sensors.segments import SegmentParams
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.sim.trajectory import Trajectory
from fuzzynav.worlds import WorldSpec, generate_world

SENSORS = {"lidar": LIDAR, "sonar": SONAR}
SEGMENTS = {"lidar": SegmentParams(0.1, 0.25, 2), "sonar": SegmentParams(0.15, 0.5, 0)}


@pytest.fixture
def numba_backend() -> Iterator[None]:
    kernels.use("numba")
    try:
        yield
    finally:
        kernels.use("numpy")


def circles(seed: int, rows: int, n: int, spread: float) -> tuple[np.ndarray, ...]:
    """Random circles round the origin, with origin-inside, surface and seam cases."""
    rng = np.random.default_rng(seed)
    cx, cy = rng.uniform(-spread, spread, (rows, n)), rng.uniform(-spread, spread, (rows, n))
    radius = rng.uniform(0.0, 1.5, (rows, n))
    mask = rng.random((rows, n)) < 0.8
    if n >= 4 and rows >= 2:
        cx[0, 0], cy[0, 0] = 0.05, 0.0  # the origin inside
        cx[-1, 1], cy[-1, 1] = radius[-1, 1] * (1.0 + 1e-12), 0.0  # at the surface
        cx[-1, 2], cy[-1, 2] = -3.0, 1e-9  # behind, across the +-pi seam of the beams
        cx[-1, 3], cy[-1, 3] = -3.0, -1e-9
        mask[0, 0] = mask[-1, 1:4] = True
    return cx, cy, radius, mask


@settings(max_examples=60, deadline=None)
@given(
    sensor=st.sampled_from(sorted(SENSORS)),
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(1, 9),
    n=st.integers(0, 14),
    spread=st.floats(0.5, 8.0),
    reach=st.sampled_from([4.0, 2.0, math.inf]),
)
def test_ray_cast_twin_equals_numpy_bit_for_bit(  # noqa: PLR0917  # hypothesis draws
    sensor: str, seed: int, rows: int, n: int, spread: float, reach: float
) -> None:
    directions = SENSORS[sensor]._directions
    cx, cy, radius, mask = circles(seed, rows, n, spread)
    got = fast.batch_ray_ranges(directions, cx, cy, radius, mask, reach)
    want = batch_ray_ranges_numpy(directions, cx, cy, radius, mask, reach)
    assert got.shape == want.shape == (rows, directions.shape[0])
    assert np.array_equal(got, want)
    assert np.array_equal(got, batch_ray_ranges_dense(directions, cx, cy, radius, mask, reach))


@pytest.mark.parametrize("sensor", sorted(SENSORS))
def test_ray_cast_twin_on_real_worlds(sensor: str) -> None:
    """Worlds 0-29 of seed 0, one random pose each, rotated rays off the grid too."""
    rng = np.random.default_rng(5)
    scenes = [generate_world(WorldSpec(), 0, i).scenario for i in range(30)]
    m = max(len(s.obstacles) for s in scenes)
    cx, cy, cr = np.zeros((30, m)), np.zeros((30, m)), np.zeros((30, m))
    mask = np.zeros((30, m), dtype=bool)
    for i, s in enumerate(scenes):
        k = len(s.obstacles)
        x, y, t = rng.uniform(0, 10), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi)
        dx = np.array([c.x for c in s.obstacles]) - x
        dy = np.array([c.y for c in s.obstacles]) - y
        cx[i, :k] = math.cos(t) * dx + math.sin(t) * dy
        cy[i, :k] = math.cos(t) * dy - math.sin(t) * dx
        cr[i, :k] = [c.radius for c in s.obstacles]
        mask[i, :k] = True
    sens = SENSORS[sensor]
    for spin in (0.0, 0.123):
        c, s = math.cos(spin), math.sin(spin)
        directions = sens._directions @ np.array([[c, s], [-s, c]])
        got = fast.batch_ray_ranges(directions, cx, cy, cr, mask, sens.range_max)
        want = batch_ray_ranges_numpy(directions, cx, cy, cr, mask, sens.range_max)
        assert np.array_equal(got, want)
        assert (got < sens.range_max).sum() > 30  # real hits were compared


def _draws(rng: np.random.Generator, rows: int, m: int, active: bool) -> tuple[np.ndarray, ...]:
    shape = (rows, m) if active else (0, m)
    return (
        rng.standard_normal((rows, m)),
        rng.random((rows, m)),
        rng.standard_normal(shape),
        rng.random(shape),
        rng.random(shape),
    )


FAULTS = [
    "none",
    "noise=0.05",
    "dropout=0.3",
    "stuck=3",
    "delay=2",
    "nan=0.1",
    "dropout=0.2,noise=0.02,stuck=3,delay=2,nan=0.05",
]


@settings(max_examples=40, deadline=None)
@given(
    sensor=st.sampled_from(sorted(SENSORS)),
    faults=st.sampled_from(FAULTS),
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(1, 6),
    dropout=st.sampled_from([0.0, 0.25]),
)
def test_readings_twin_equals_numpy_and_keeps_the_same_state(
    sensor: str, faults: str, seed: int, rows: int, dropout: float
) -> None:
    """Several scans in a row (the stuck value and the delay line), episodes out of order."""
    sens = dataclasses.replace(SENSORS[sensor], dropout=dropout)
    f = parse_faults(faults)
    m = sens.n_beams
    rng = np.random.default_rng(seed)
    n = rows + 2
    mine, theirs = FaultState.empty(n, f, m), FaultState.empty(n, f, m)
    for _ in range(4):
        episode = rng.permutation(n)[:rows].astype(np.intp)
        true = rng.uniform(0.0, 1.3 * sens.range_max, (rows, m))
        true[rng.random((rows, m)) < 0.3] = np.inf
        draws = _draws(rng, rows, m, f.active)
        got = fast.scan_readings(sens, f, true, draws, episode, mine)
        want = scan_readings_numpy(sens, f, true, draws, episode, theirs)
        for a, b in zip(got, want, strict=True):
            assert a.dtype == b.dtype
            assert np.array_equal(a, b)
        for field in dataclasses.fields(FaultState):
            assert np.array_equal(
                getattr(mine, field.name), getattr(theirs, field.name), equal_nan=True
            )
    assert np.isfinite(got[0]).all()


@settings(max_examples=80, deadline=None)
@given(
    sensor=st.sampled_from(sorted(SENSORS)),
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(1, 6),
    p_valid=st.sampled_from([0.0, 0.3, 0.8, 0.97, 1.0]),
    smooth=st.booleans(),
    max_gap=st.integers(0, 3),
)
def test_estimates_twin_equals_numpy_bit_for_bit(  # noqa: PLR0917  # hypothesis draws
    sensor: str, seed: int, rows: int, p_valid: float, smooth: bool, max_gap: int
) -> None:
    sens = SENSORS[sensor]
    params = dataclasses.replace(SEGMENTS[sensor], max_gap=max_gap)
    rng = np.random.default_rng(seed)
    m = sens.n_beams
    if smooth:  # runs of similar ranges: long segments, whole rings
        ranges = np.cumsum(rng.normal(0.0, 0.02, (rows, m)), axis=1) + 1.0
    else:
        ranges = rng.uniform(sens.range_min, sens.range_max, (rows, m))
    valid = rng.random((rows, m)) < p_valid
    ranges = np.clip(np.where(valid, ranges, sens.range_max), sens.range_min, sens.range_max)
    valid &= ranges < sens.range_max
    got = fast.scan_estimates(sens, params, ranges, valid)
    want = scan_estimates_numpy(sens, params, ranges, valid)
    for a, b in zip(got, want, strict=True):
        assert a.shape == b.shape
        assert a.dtype == b.dtype
        assert np.array_equal(a, b)


def test_estimates_twin_on_a_whole_ring_and_an_empty_scan() -> None:
    m = LIDAR.n_beams
    ranges = np.stack((np.full(m, 1.0), np.full(m, LIDAR.range_max)))
    valid = np.stack((np.ones(m, dtype=bool), np.zeros(m, dtype=bool)))
    got = fast.scan_estimates(LIDAR, SEGMENTS["lidar"], ranges, valid)
    want = scan_estimates_numpy(LIDAR, SEGMENTS["lidar"], ranges, valid)
    assert got[3].tolist() == [[True], [False]]
    for a, b in zip(got, want, strict=True):
        assert np.array_equal(a, b)


@pytest.mark.parametrize(
    ("sensor", "faults", "name"),
    [
        ("lidar", None, "fuzzy"),
        ("lidar", "dropout=0.2,noise=0.02,stuck=3,delay=2,nan=0.05", "vfh"),
        ("sonar", "noise=0.01,dropout=0.1,nan=0.02", "spf"),
    ],
)
def test_batched_sensor_episodes_with_numba_equal_numpy(
    sensor: str, faults: str | None, name: str, numba_backend: None
) -> None:
    del numba_backend
    scenes = [
        dataclasses.replace(generate_world(WorldSpec(), 0, i).scenario, time_limit=6.0)
        for i in range(4)
    ]
    perception = make_perception(sensor, faults=faults)

    def run() -> list[Trajectory]:
        rngs = [np.random.default_rng([7, i]) for i in range(len(scenes))]
        return simulate_batch(scenes, make_controller(name), perception=perception, rngs=rngs)

    compiled = run()
    kernels.use("numpy")
    reference = run()
    assert sum(len(t) for t in reference) > 100
    for a, b in zip(compiled, reference, strict=True):
        assert a.outcome == b.outcome
        assert len(a) == len(b)
        assert set(a.columns) == set(b.columns)
        for column in set(a.columns) - {"compute_us"}:  # the measured time differs
            assert np.array_equal(a[column], b[column], equal_nan=True), column
