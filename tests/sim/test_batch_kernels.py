"""The culled batch kernels (issue 12's speed work) against their dense twins and the singles."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.controllers.batched_dwa import batch_arc_clearance
from fuzzynav.controllers.dwa import arc_clearance
from fuzzynav.sensors import LIDAR, SONAR
from fuzzynav.sensors.batch_rays import batch_ray_ranges, batch_ray_ranges_dense
from fuzzynav.sensors.rays import ray_circle_ranges

SENSORS = {"lidar": LIDAR, "sonar": SONAR}


def circles(seed: int, rows: int, n: int) -> tuple[np.ndarray, ...]:
    """Random circles round the origin, with origin-inside, surface and behind cases."""
    rng = np.random.default_rng(seed)
    cx, cy = rng.uniform(-5, 5, (rows, n)), rng.uniform(-5, 5, (rows, n))
    radius = rng.uniform(0.05, 1.5, (rows, n))
    mask = rng.random((rows, n)) < 0.8
    if n >= 4:
        cx[0, 0], cy[0, 0] = 0.05, 0.0  # the origin inside
        cx[-1, 1], cy[-1, 1] = radius[-1, 1] * (1.0 + 1e-12), 0.0  # at the surface
        cx[-1, 2], cy[-1, 2] = -3.0, 1e-9  # behind, across the +-pi seam of the beams
        cx[-1, 3], cy[-1, 3] = -3.0, -1e-9
        mask[0, 0] = mask[-1, 1:4] = True
    return cx, cy, radius, mask


@pytest.mark.parametrize("sensor", sorted(SENSORS))
@pytest.mark.parametrize("reach", [4.0, math.inf])
@pytest.mark.parametrize("seed", range(6))
def test_angular_cull_gives_the_dense_cast_bit_for_bit(
    sensor: str, reach: float, seed: int
) -> None:
    directions = SENSORS[sensor]._directions
    cx, cy, radius, mask = circles(seed, 7, 12)
    got = batch_ray_ranges(directions, cx, cy, radius, mask, reach)
    want = batch_ray_ranges_dense(directions, cx, cy, radius, mask, reach)
    assert np.array_equal(got, want)
    assert (got[0] == 0.0).all()  # the origin inside
    assert np.isfinite(got).any()
    assert np.isinf(got).any()


@settings(max_examples=60, deadline=None)
@given(
    x=st.floats(-6, 6),
    y=st.floats(-6, 6),
    r=st.floats(0.01, 3),
    spin=st.floats(-math.pi, math.pi),
)
def test_one_circle_anywhere_matches_the_single_caster(
    x: float, y: float, r: float, spin: float
) -> None:
    """Any circle, and rays rotated off the grid (not sorted, not uniform from -pi)."""
    c, s = math.cos(spin), math.sin(spin)
    directions = LIDAR._directions @ np.array([[c, s], [-s, c]])
    got = batch_ray_ranges(
        directions, np.array([[x]]), np.array([[y]]), np.array([[r]]), np.ones((1, 1), bool)
    )
    want = ray_circle_ranges(directions, np.array([[x, y]]), np.array([r]))
    finite = np.isfinite(want)
    assert np.array_equal(np.isfinite(got[0]), finite)
    np.testing.assert_allclose(got[0][finite], want[finite], rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_arc_pre_test_keeps_every_meeting(seed: int) -> None:
    """The inversion interval's culled pairs give the single clearance, surfaces included."""
    rng = np.random.default_rng(seed)
    rows, samples, m = 5, 147, 8
    v = rng.uniform(0.0, 0.5, (rows, samples))
    v[:, :4] = 0.0
    omega = rng.uniform(-2.0, 2.0, (rows, samples))
    omega[:, 5], omega[:, 6] = 0.0, 1e-13  # straight, floored curvature
    ox, oy = rng.uniform(-3, 3, (rows, m)), rng.uniform(-3, 3, (rows, m))
    radius = rng.uniform(0.1, 0.8, (rows, m))
    for j, rel in enumerate((-1e-12, 0.0, 1e-12, 1e-8, 1e-3)):
        radius[j, 0] = math.hypot(ox[j, 0], oy[j, 0]) * (1.0 + rel)  # at the surface
    pair_row, pair_col = np.nonzero(np.ones((rows, m), bool))
    got = batch_arc_clearance(
        v, omega, pair_row, ox[pair_row, pair_col], oy[pair_row, pair_col],
        radius[pair_row, pair_col], 2.0,
    )  # fmt: skip
    for j in range(rows):
        want = arc_clearance(v[j], omega[j], ox[j], oy[j], radius[j], 2.0)
        np.testing.assert_array_equal(np.isnan(got[j]), np.isnan(want))
        np.testing.assert_allclose(got[j], want, rtol=0, atol=1e-12, equal_nan=True)
    assert (got < 2.0).any()
