"""Robot models: slow Euler twins, the stated error bound, limits, v = 0, batched = single."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.robot.footprint import rectangle_clearance, rectangle_clearance_arrays
from fuzzynav.robot.models import (
    POSITION_TOLERANCE,
    BatchRobot,
    ModelParams,
    diff_drive_scale,
    model_step,
    steering_target,
    tricycle_step,
    tricycle_step_arrays,
)
from tests.reference.slow_kinematics import (
    euler_diff_drive,
    euler_tricycle,
    sampled_rectangle_clearance,
)

speeds = st.floats(-0.5, 0.5, allow_nan=False)
rates = st.floats(-5.0, 5.0, allow_nan=False)
headings = st.floats(-math.pi, math.pi, exclude_max=True)
bases = st.floats(0.05, 0.5)
max_angles = st.floats(0.1, 1.4)
steer_rates = st.floats(0.2, 20.0)


# -- differential drive ---------------------------------------------------------------------


@given(v=speeds, omega=rates, track=st.floats(0.02, 1.0), wheel=st.floats(0.01, 1.0))
def test_wheel_saturation_keeps_the_curvature_and_the_wheel_limit(v, omega, track, wheel):
    v1, w1 = diff_drive_scale(v, omega, track, wheel)
    right, left = v1 + w1 * track / 2, v1 - w1 * track / 2
    assert max(abs(right), abs(left)) <= wheel * (1 + 1e-12)
    # Same direction, scaled by one factor f in (0, 1]: the curvature omega / v is kept.
    assert v1 * omega == pytest.approx(w1 * v, abs=1e-12)
    assert abs(v1) <= abs(v) + 1e-15
    assert abs(w1) <= abs(omega) + 1e-15
    assert v1 * v >= 0.0
    assert w1 * omega >= 0.0
    fastest = max(abs(v + omega * track / 2), abs(v - omega * track / 2))
    if fastest <= wheel:
        assert (v1, w1) == (v, omega)
    else:  # a wheel is exactly at its limit
        assert max(abs(right), abs(left)) == pytest.approx(wheel, rel=1e-12)


@settings(max_examples=10)
@given(v=speeds, omega=rates, theta=headings, wheel=st.floats(0.05, 0.6))
def test_diff_drive_step_against_the_euler_twin(v, omega, theta, wheel):
    params = ModelParams(model="diff-drive", track_width=0.1, max_wheel_speed=wheel)
    dt = 0.05
    x1, y1, t1, phi1, _, _ = model_step(params, 0.3, -0.2, theta, 0.0, v, omega, dt)
    ex, ey, et = euler_diff_drive(0.3, -0.2, theta, v, omega, dt, 0.1, wheel)
    assert (x1, y1) == pytest.approx((ex, ey), abs=1e-6)
    assert math.remainder(t1 - et, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert phi1 == 0.0


# -- tricycle -------------------------------------------------------------------------------


@given(v=speeds, omega=rates, phi=st.floats(-1.0, 1.0), base=bases, angle=max_angles)
def test_steering_target_realises_omega_when_it_can(v, omega, phi, base, angle):
    target = steering_target(v, omega, phi, base, angle)
    assert abs(target) <= angle
    if v != 0.0 and abs(math.atan(base * omega / v)) < angle:
        assert v * math.tan(target) / base == pytest.approx(omega, rel=1e-9, abs=1e-12)
    if v == 0.0:
        expected = min(max(phi, -angle), angle) if omega == 0.0 else math.copysign(angle, omega)
        assert target == expected


@given(
    v=speeds,
    omega=rates,
    phi=st.floats(-1.0, 1.0),
    theta=headings,
    base=bases,
    angle=max_angles,
    rate=steer_rates,
    dt=st.floats(1e-3, 0.2),
)
def test_steering_stays_within_its_angle_and_rate(v, omega, phi, theta, base, angle, rate, dt):  # noqa: PLR0917
    phi = max(-angle, min(angle, phi))
    _, _, _, phi1, _ = tricycle_step(0.0, 0.0, theta, phi, v, omega, dt, base, angle, rate)
    assert abs(phi1) <= angle
    assert abs(phi1 - phi) <= rate * dt * (1 + 1e-12) + 1e-15
    target = steering_target(v, omega, phi, base, angle)
    # It moves towards the target and never past it.
    assert (phi1 - phi) * (target - phi) >= 0.0
    assert abs(target - phi1) <= abs(target - phi)


@given(omega=rates, phi=st.floats(-0.9, 0.9), theta=headings, rate=steer_rates)
def test_standing_still_turns_the_wheel_but_not_the_robot(omega, phi, theta, rate):
    x1, y1, t1, phi1, turn = tricycle_step(1.0, 2.0, theta, phi, 0.0, omega, 0.01, 0.1, 1.0, rate)
    assert (x1, y1, t1, turn) == (1.0, 2.0, theta, 0.0)
    if omega == 0.0:
        assert phi1 == phi  # nothing asked, nothing moves
    else:
        assert (phi1 - phi) * omega >= 0.0  # towards the side asked for
        step = math.copysign(rate * 0.01, omega)
        expected = min(phi + step, 1.0) if omega > 0 else max(phi + step, -1.0)
        assert phi1 == pytest.approx(expected, abs=1e-15)


@settings(max_examples=12)
@given(
    v=st.floats(0.05, 0.5) | st.floats(-0.5, -0.05),
    omega=rates,
    phi=st.floats(-0.8, 0.8),
    theta=headings,
    rate=st.floats(0.5, 10.0),
)
def test_tricycle_step_against_the_fine_euler_twin(v, omega, phi, theta, rate):
    args = (0.1, 0.8, rate)
    dt = 0.05
    x1, y1, t1, phi1, _ = tricycle_step(0.0, 0.0, theta, phi, v, omega, dt, *args)
    ex, ey, et, ephi = euler_tricycle(0.0, 0.0, theta, phi, v, omega, dt, *args, substeps=40000)
    assert phi1 == pytest.approx(ephi, abs=1e-12)
    # Euler's own error at h = dt / 40000 is about v^2 h |kappa| / 2 < 1e-7 here.
    assert (x1, y1) == pytest.approx((ex, ey), abs=2e-7)
    assert math.remainder(t1 - et, 2 * math.pi) == pytest.approx(0.0, abs=2e-7)


def test_the_stated_bound_holds_with_one_substep_and_substeps_shrink_the_error() -> None:
    """With a loose tolerance (one substep) the error is within the bound and > 1e-9."""
    v, phi, omega, dt, base, rate = 0.5, -0.6, 5.0, 0.1, 0.1, 10.0  # a full-step ramp
    x_ref = euler_tricycle(0.0, 0.0, 0.0, phi, v, omega, dt, base, 1.0, rate, substeps=200000)
    phi_end = phi + rate * dt
    bound_one = (v * dt) ** 2 * abs(math.tan(phi_end) - math.tan(phi)) / (4 * base)
    loose = tricycle_step(0.0, 0.0, 0.0, phi, v, omega, dt, base, 1.0, rate, tolerance=1.0)
    fine = tricycle_step(0.0, 0.0, 0.0, phi, v, omega, dt, base, 1.0, rate)
    err_loose = math.hypot(loose[0] - x_ref[0], loose[1] - x_ref[1])
    err_fine = math.hypot(fine[0] - x_ref[0], fine[1] - x_ref[1])
    euler_error = 1e-7  # the twin's own (h = 5e-7 s)
    assert 1e-6 < err_loose <= bound_one + euler_error
    assert err_fine <= POSITION_TOLERANCE + euler_error
    assert err_fine < err_loose / 10


def test_constant_steering_is_an_exact_circle() -> None:
    base, phi, v = 0.1, 0.3, 0.4
    radius = base / math.tan(phi)
    x = y = theta = 0.0
    for _ in range(500):
        x, y, theta, phi1, _ = tricycle_step(
            x, y, theta, phi, v, v * math.tan(phi) / base, 0.01, base, 1.0, 3.0
        )
        assert phi1 == phi
        assert math.hypot(x, y - radius) == pytest.approx(radius, abs=1e-12)


@settings(max_examples=20)
@given(st.data())
def test_batched_tricycle_equals_single(data) -> None:
    n = data.draw(st.integers(1, 8))
    rows = [
        data.draw(st.tuples(headings, st.floats(-0.8, 0.8), speeds, rates, bases, steer_rates))
        for _ in range(n)
    ]
    theta, phi, v, omega, base, rate = (np.array(c) for c in zip(*rows, strict=True))
    angle = np.full(n, 0.9)
    dt = np.full(n, 0.02)
    x0 = np.linspace(-1, 1, n)
    out = tricycle_step_arrays(x0, -x0, theta, phi, v, omega, dt, base, angle, rate)
    for i in range(n):
        row = (x0[i], -x0[i], theta[i], phi[i], v[i], omega[i], 0.02, base[i], 0.9, rate[i])
        single = tricycle_step(*(float(a) for a in row))
        got = tuple(float(a[i]) for a in out)
        assert got == pytest.approx(single, abs=1e-9)


@given(
    st.lists(
        st.tuples(
            st.sampled_from(["unicycle", "diff-drive", "tricycle", "ackermann"]), speeds, rates
        ),
        min_size=1,
        max_size=6,
    )
)
def test_batch_robot_step_equals_model_step(rows) -> None:
    params = [ModelParams(model=m, max_wheel_speed=0.3) for m, _, _ in rows]
    robot = BatchRobot.stack(params)
    n = len(rows)
    v = np.array([r[1] for r in rows])
    omega = np.array([r[2] for r in rows])
    theta = np.linspace(-3, 3, n)
    phi = np.where(robot.code >= 2, 0.2, 0.0)
    out = robot.step(np.zeros(n), np.ones(n), theta, phi, v, omega, np.full(n, 0.01))
    for i, p in enumerate(params):
        single = model_step(
            p, 0.0, 1.0, float(theta[i]), float(phi[i]), float(v[i]), float(omega[i]), 0.01
        )
        assert tuple(float(a[i]) for a in out) == pytest.approx(single, abs=1e-9)


# -- the car's rectangle --------------------------------------------------------------------


@given(
    theta=headings,
    cx=st.floats(-0.4, 0.4),
    cy=st.floats(-0.4, 0.4),
    r=st.floats(0.01, 0.2),
    length=st.floats(0.05, 0.4),
    width=st.floats(0.03, 0.3),
)
def test_rectangle_clearance_against_boundary_samples(theta, cx, cy, r, length, width):  # noqa: PLR0917
    exact = rectangle_clearance(0.02, -0.01, theta, 0.05, length, width, ((cx, cy, r),))
    sampled = sampled_rectangle_clearance(0.02, -0.01, theta, 0.05, length, width, cx, cy, r)
    spacing = 2 * max(length, width) / 4000
    # Samples are never nearer than the boundary itself: outside the exact gap is at most
    # the sampled one, inside at least; both within the sample spacing.
    if sampled >= -r:
        assert sampled - spacing <= exact <= sampled + 1e-12
    else:
        assert sampled - 1e-12 <= exact <= sampled + spacing
    batched = rectangle_clearance_arrays(
        np.array([0.02]),
        np.array([-0.01]),
        np.array([theta]),
        np.array([0.05]),
        np.array([length]),
        np.array([width]),
        np.array([[cx, 9.0]]),
        np.array([[cy, 9.0]]),
        np.array([[r, 1.0]]),
        np.array([[True, False]]),
    )
    assert float(batched[0]) == pytest.approx(exact, abs=1e-12)
