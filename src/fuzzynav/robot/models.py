"""Robot models beside the unicycle: differential drive, tricycle, Ackermann car.

Every model takes the controllers' ``(v, omega)`` commands (already saturated to the
robot's ``|v| <= v_max``, ``|omega| <= omega_max``, as for the unicycle) through a
conversion of its own, so every controller runs on every robot (``docs/robots.md``):

``unicycle``
    :func:`fuzzynav.robot.kinematics.step_xyt`, unchanged (the paper's eq. 2).

``diff-drive``
    Wheel speeds ``v_r = v + omega b / 2``, ``v_l = v - omega b / 2`` (``b`` the track
    width). When a wheel would exceed ``max_wheel_speed`` both wheels are scaled by the same
    factor ``f = max_wheel_speed / max(|v_r|, |v_l|)``, i.e. ``(v, omega) -> f (v, omega)``:
    the curvature ``omega / v`` is kept and so is the path, only slower. Then the exact
    unicycle arc.

``tricycle`` (and ``ackermann``, the same kinematics with a rectangular footprint)
    A steered front wheel at ``wheel_base`` ``L`` ahead of the rear axle; the pose is the
    middle of the rear axle. ``x' = v cos theta``, ``y' = v sin theta``,
    ``theta' = v tan(phi) / L``, the steering angle ``phi`` a state with
    ``|phi| <= max_steering_angle`` and ``|phi'| <= max_steering_rate``.

    Conversion: the steering angle that would give ``omega`` at speed ``v`` is
    ``phi* = atan(L omega / v)``, clamped to ``+-max_steering_angle``. At ``v = 0`` no
    steering angle gives a turn: ``phi* = sign(omega) max_steering_angle`` (the wheel is
    turned towards the wanted side while standing), and ``phi*`` is the current angle when
    ``omega = 0`` too (nothing asked, nothing moves). ``phi`` then moves towards ``phi*`` at
    ``max_steering_rate`` and stops there.

    Integration over a step of length ``dt``: the steering ramps linearly for
    ``t_r = min(dt, |phi* - phi| / rate)`` and then stays constant. The constant part is an
    exact arc. The ramp is cut into ``n`` equal substeps; on each the heading change is exact
    (``v / (L s) ln(cos phi_a / cos phi_b)`` for a ramp of rate ``s``) and the position
    follows the arc of that heading change. Heading is exact to rounding; the position
    error of a substep of arc length ``S`` whose curvature changes monotonically by
    ``dk`` is at most ``dk S^2 / 4`` (the heading error along it is at most
    ``dk min(s, S - s)``, and ``|e^{ia} - e^{ib}| <= |a - b|``). Errors of substeps add
    (the heading is exact at every boundary), so a step's position error is at most
    ``(|v| t_r / n)^2 |tan phi_b - tan phi_a| / (4 L)``; ``n`` is the least that makes this
    ``<= tolerance`` (:data:`POSITION_TOLERANCE`, 1e-9 m per step).

Batched forms (``*_arrays``) do the same arithmetic row by row (each row its own substep
count), so a batched run equals the single one to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynav.robot.footprint import rectangle_clearance_arrays
from fuzzynav.robot.kinematics import step_arrays, step_xyt, wrap_angle

__all__ = [
    "MODELS",
    "POSITION_TOLERANCE",
    "BatchRobot",
    "ModelParams",
    "diff_drive_scale",
    "diff_drive_scale_arrays",
    "model_step",
    "steering_substeps",
    "steering_target",
    "tricycle_step",
    "tricycle_step_arrays",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: The robot models a scenario's ``[robot] model`` can name.
MODELS = ("unicycle", "diff-drive", "tricycle", "ackermann")
_CODE = {name: i for i, name in enumerate(MODELS)}
UNICYCLE, DIFF_DRIVE, TRICYCLE, ACKERMANN = range(4)

#: Bound on the position error [m] of one control step of a steering ramp (module doc).
POSITION_TOLERANCE = 1e-9


@dataclass(frozen=True, slots=True, kw_only=True)
class ModelParams:
    """The numbers a model needs (only those of its kind are used); keyword-only.

    :class:`fuzzynav.scenarios.model.RobotSpec` derives from it (one list of fields).

    Attributes:
        model: one of :data:`MODELS`.
        track_width: ``b`` [m], diff-drive.
        max_wheel_speed: [m/s], diff-drive.
        wheel_base: ``L`` [m], tricycle and Ackermann.
        max_steering_angle: [rad] in ``(0, pi/2)``, tricycle and Ackermann.
        max_steering_rate: [rad/s] > 0, tricycle and Ackermann.
        length, width: [m], the Ackermann car's rectangle (centred ``wheel_base / 2``
            ahead of the pose, :mod:`fuzzynav.robot.footprint`).
    """

    model: str = "unicycle"
    track_width: float = 0.1
    max_wheel_speed: float = 0.5
    wheel_base: float = 0.1
    max_steering_angle: float = 1.0
    max_steering_rate: float = 3.0
    length: float = 0.16
    width: float = 0.08

    @property
    def code(self) -> int:
        """The model's index in :data:`MODELS`."""
        return _CODE[self.model]

    @property
    def steered(self) -> bool:
        """Whether the model has a steering angle (tricycle, Ackermann)."""
        return self.model in ("tricycle", "ackermann")


# -- differential drive ---------------------------------------------------------------------


def diff_drive_scale(
    v: float, omega: float, track_width: float, max_wheel_speed: float
) -> tuple[float, float]:
    """``(v, omega)`` scaled so that no wheel exceeds ``max_wheel_speed`` (curvature kept)."""
    half = 0.5 * omega * track_width
    fastest = max(abs(v + half), abs(v - half))
    if fastest <= max_wheel_speed:
        return v, omega
    f = max_wheel_speed / fastest
    return v * f, omega * f


def diff_drive_scale_arrays(
    v: FloatArray, omega: FloatArray, track_width: FloatArray, max_wheel_speed: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Vectorised :func:`diff_drive_scale` (same arithmetic per row)."""
    half = 0.5 * omega * track_width
    fastest = np.maximum(np.abs(v + half), np.abs(v - half))
    over = fastest > max_wheel_speed
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # masked rows
        f = np.where(over, max_wheel_speed / fastest, 1.0)
    return np.where(over, v * f, v), np.where(over, omega * f, omega)


# -- tricycle / Ackermann -------------------------------------------------------------------


def steering_target(
    v: float, omega: float, phi: float, wheel_base: float, max_angle: float
) -> float:
    """The steering angle the command asks for (module doc), clamped to ``+-max_angle``."""
    if v == 0.0:
        if omega == 0.0:
            return min(max(phi, -max_angle), max_angle)
        return math.copysign(max_angle, omega)
    target = math.atan(wheel_base * omega / v)
    return min(max(target, -max_angle), max_angle)


def _steering_target_arrays(
    v: FloatArray, omega: FloatArray, phi: FloatArray, wheel_base: FloatArray, max_angle: FloatArray
) -> FloatArray:
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        target = np.arctan(wheel_base * omega / v)
    standing = np.where(omega == 0.0, phi, np.copysign(max_angle, omega))
    target = np.where(v == 0.0, standing, target)
    return np.minimum(np.maximum(target, -max_angle), max_angle)


def steering_substeps(
    v: float,
    t_ramp: float,
    phi_a: float,
    phi_b: float,
    wheel_base: float,
    *,
    tolerance: float = POSITION_TOLERANCE,
) -> int:
    """The least ``n >= 1`` with ``(|v| t_ramp / n)^2 |tan phi_b - tan phi_a| / (4 L) <= tol``."""
    dk = abs(math.tan(phi_b) - math.tan(phi_a)) / wheel_base
    need = abs(v) * t_ramp * math.sqrt(dk / (4.0 * tolerance))
    return max(1, math.ceil(need))


def _ramp_turn(v_over_l: float, phi_a: float, d: float, h: float) -> float:
    """Exact heading change ``(v/L) int_0^h tan(phi_a + d t / h) dt`` (``d`` the angle change).

    ``ln(cos a / cos(a + d)) = -log1p(-2 sin^2(d/2) - tan(a) sin(d))``, precise for small
    ``d``; divided by ``d`` it is the mean of ``tan`` over the ramp.
    """
    if d == 0.0:
        return v_over_l * h * math.tan(phi_a)
    s = math.sin(0.5 * d)
    mean_tan = -math.log1p(-2.0 * s * s - math.tan(phi_a) * math.sin(d)) / d
    return v_over_l * h * mean_tan


def _arc(x: float, y: float, theta: float, length: float, turn: float) -> tuple[float, float]:
    """Position after an arc of ``length`` [m] turning by ``turn`` [rad] from heading ``theta``."""
    h = 0.5 * turn
    sinc = 1.0 - h * h / 6.0 + h**4 / 120.0 if abs(h) < 1e-3 else math.sin(h) / h
    s = length * sinc
    return x + s * math.cos(theta + h), y + s * math.sin(theta + h)


def tricycle_step(  # noqa: PLR0917  # the model's state, input and parameters
    x: float,
    y: float,
    theta: float,
    phi: float,
    v: float,
    omega: float,
    dt: float,
    wheel_base: float,
    max_angle: float,
    max_rate: float,
    tolerance: float = POSITION_TOLERANCE,
) -> tuple[float, float, float, float, float]:
    """One control step of the tricycle (module doc).

    Returns:
        ``(x1, y1, theta1, phi1, turn)``: the new pose (``theta1`` wrapped), the steering
        angle at the end of the step and the heading change over the step (unwrapped;
        ``turn / dt`` is the mean turn rate actually made).
    """
    target = steering_target(v, omega, phi, wheel_base, max_angle)
    change = target - phi
    reach = abs(change) / max_rate
    if reach >= dt:
        t_ramp, phi_end = dt, phi + math.copysign(max_rate * dt, change)
    else:
        t_ramp, phi_end = reach, target
    v_over_l = v / wheel_base
    heading = theta
    if t_ramp > 0.0:
        n = steering_substeps(v, t_ramp, phi, phi_end, wheel_base, tolerance=tolerance) if v else 1
        h = t_ramp / n
        d = (phi_end - phi) / n
        for i in range(n):
            a = phi + (phi_end - phi) * i / n
            turn = _ramp_turn(v_over_l, a, d, h)
            x, y = _arc(x, y, heading, v * h, turn)
            heading += turn
    rest = dt - t_ramp
    if rest > 0.0:
        turn = v_over_l * math.tan(phi_end) * rest
        x, y = _arc(x, y, heading, v * rest, turn)
        heading += turn
    return x, y, wrap_angle(heading), phi_end, heading - theta


def tricycle_step_arrays(  # noqa: PLR0917
    x: FloatArray,
    y: FloatArray,
    theta: FloatArray,
    phi: FloatArray,
    v: FloatArray,
    omega: FloatArray,
    dt: FloatArray,
    wheel_base: FloatArray,
    max_angle: FloatArray,
    max_rate: FloatArray,
    tolerance: float = POSITION_TOLERANCE,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Vectorised :func:`tricycle_step`: each row its own substep count, same arithmetic."""
    x, y, theta, phi, v, omega, dt, wheel_base, max_angle, max_rate = (
        np.broadcast_to(np.asarray(a, dtype=np.float64), np.shape(x)).astype(np.float64)
        for a in (x, y, theta, phi, v, omega, dt, wheel_base, max_angle, max_rate)
    )
    target = _steering_target_arrays(v, omega, phi, wheel_base, max_angle)
    change = target - phi
    reach = np.abs(change) / max_rate
    ramp_all = reach >= dt
    t_ramp = np.where(ramp_all, dt, reach)
    phi_end = np.where(ramp_all, phi + np.copysign(max_rate * dt, change), target)
    v_over_l = v / wheel_base
    heading = theta.copy()
    dk = np.abs(np.tan(phi_end) - np.tan(phi)) / wheel_base
    need = np.abs(v) * t_ramp * np.sqrt(dk / (4.0 * tolerance))
    n = np.maximum(1, np.ceil(need)).astype(np.intp)
    n = np.where(v == 0.0, 1, n)
    ramping = t_ramp > 0.0
    h = t_ramp / n
    d = (phi_end - phi) / n
    for i in range(int(n[ramping].max(initial=0))):
        live = ramping & (i < n)
        a = phi + (phi_end - phi) * i / n
        s = np.sin(0.5 * d)
        with np.errstate(divide="ignore", invalid="ignore"):
            mean_tan = -np.log1p(-2.0 * s * s - np.tan(a) * np.sin(d)) / d
        mean_tan = np.where(d == 0.0, np.tan(a), mean_tan)
        turn = v_over_l * h * mean_tan
        x1, y1 = _arc_arrays(x, y, heading, v * h, turn)
        x = np.where(live, x1, x)
        y = np.where(live, y1, y)
        heading = np.where(live, heading + turn, heading)
    rest = dt - t_ramp
    turn = v_over_l * np.tan(phi_end) * rest
    x1, y1 = _arc_arrays(x, y, heading, v * rest, turn)
    moving = rest > 0.0
    x = np.where(moving, x1, x)
    y = np.where(moving, y1, y)
    heading = np.where(moving, heading + turn, heading)
    theta1 = np.asarray(wrap_angle(heading), dtype=np.float64)
    return x, y, theta1, phi_end, heading - theta


def _arc_arrays(
    x: FloatArray, y: FloatArray, theta: FloatArray, length: FloatArray, turn: FloatArray
) -> tuple[FloatArray, FloatArray]:
    h = 0.5 * turn
    with np.errstate(divide="ignore", invalid="ignore"):
        sinc = np.where(np.abs(h) < 1e-3, 1.0 - h * h / 6.0 + h**4 / 120.0, np.sin(h) / h)
    s = length * sinc
    return x + s * np.cos(theta + h), y + s * np.sin(theta + h)


# -- one step of any model ------------------------------------------------------------------


def model_step(  # noqa: PLR0917  # the loop's state and command, in order
    params: ModelParams,
    x: float,
    y: float,
    theta: float,
    phi: float,
    v: float,
    omega: float,
    dt: float,
) -> tuple[float, float, float, float, float, float]:
    """One step of the model; ``(v, omega)`` already saturated to the box limits.

    Returns:
        ``(x1, y1, theta1, phi1, v_applied, omega_applied)``: the new pose and steering angle
        (``phi`` is 0 and unchanged for the unicycle and the diff-drive), and the command the
        robot actually made: the scaled one for the diff-drive, ``(v, turn / dt)`` for the
        steered models (the mean turn rate over the step).
    """
    code = params.code
    if code == DIFF_DRIVE:
        v, omega = diff_drive_scale(v, omega, params.track_width, params.max_wheel_speed)
    if code in (UNICYCLE, DIFF_DRIVE):
        x1, y1, t1 = step_xyt(x, y, theta, v, omega, dt)
        return x1, y1, t1, phi, v, omega
    x1, y1, t1, phi1, turn = tricycle_step(
        x,
        y,
        theta,
        phi,
        v,
        omega,
        dt,
        params.wheel_base,
        params.max_steering_angle,
        params.max_steering_rate,
    )
    return x1, y1, t1, phi1, v, turn / dt


@dataclass(frozen=True, slots=True, eq=False)
class BatchRobot:
    """The models of ``n`` rows as arrays (``code`` indexes :data:`MODELS`)."""

    code: IntArray
    track_width: FloatArray
    max_wheel_speed: FloatArray
    wheel_base: FloatArray
    max_steering_angle: FloatArray
    max_steering_rate: FloatArray
    length: FloatArray
    width: FloatArray

    @classmethod
    def stack(cls, params: Sequence[ModelParams]) -> BatchRobot:
        """One row per :class:`ModelParams`."""
        return cls(
            np.array([p.code for p in params], dtype=np.intp),
            np.array([p.track_width for p in params], dtype=np.float64),
            np.array([p.max_wheel_speed for p in params], dtype=np.float64),
            np.array([p.wheel_base for p in params], dtype=np.float64),
            np.array([p.max_steering_angle for p in params], dtype=np.float64),
            np.array([p.max_steering_rate for p in params], dtype=np.float64),
            np.array([p.length for p in params], dtype=np.float64),
            np.array([p.width for p in params], dtype=np.float64),
        )

    @property
    def all_unicycle(self) -> bool:
        """Whether every row is a unicycle (the loops then keep the unicycle's code path)."""
        return bool((self.code == UNICYCLE).all())

    def subset(self, keep: IntArray | NDArray[np.bool_]) -> BatchRobot:
        """The rows ``keep`` (an index or boolean array)."""
        return BatchRobot(*(getattr(self, f)[keep] for f in self.__slots__))

    def clearance(  # noqa: PLR0917
        self,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        disc: FloatArray,
        circle_x: FloatArray,
        circle_y: FloatArray,
        circle_radius: FloatArray,
        mask: NDArray[np.bool_],
    ) -> FloatArray:
        """Each row's footprint clearance: ``disc`` (the disc's), the car's rectangle's."""
        car = self.code == ACKERMANN
        if not car.any():
            return disc
        x, y, theta = pose
        rect = rectangle_clearance_arrays(
            x,
            y,
            theta,
            0.5 * self.wheel_base,
            self.length,
            self.width,
            circle_x,
            circle_y,
            circle_radius,
            mask,
        )
        return np.where(car, rect, disc)

    def step(  # noqa: PLR0917
        self,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray,
        phi: FloatArray,
        v: FloatArray,
        omega: FloatArray,
        dt: FloatArray,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Vectorised :func:`model_step` (each row by its own model)."""
        diff = self.code == DIFF_DRIVE
        if diff.any():
            vs, ws = diff_drive_scale_arrays(v, omega, self.track_width, self.max_wheel_speed)
            v, omega = np.where(diff, vs, v), np.where(diff, ws, omega)
        x1, y1, t1 = step_arrays(x, y, theta, v, omega, dt)
        phi1 = np.asarray(phi, dtype=np.float64).copy()
        steered = self.code >= TRICYCLE
        if steered.any():
            rows = np.flatnonzero(steered)
            dts = np.broadcast_to(np.asarray(dt, dtype=np.float64), x1.shape)[rows]
            tx, ty, tt, tp, turn = tricycle_step_arrays(
                x[rows],
                y[rows],
                theta[rows],
                phi1[rows],
                v[rows],
                omega[rows],
                dts,
                self.wheel_base[rows],
                self.max_steering_angle[rows],
                self.max_steering_rate[rows],
            )
            omega = np.asarray(omega, dtype=np.float64).copy()
            x1[rows], y1[rows], t1[rows], phi1[rows] = tx, ty, tt, tp
            omega[rows] = turn / dts
        return x1, y1, t1, phi1, np.asarray(v, dtype=np.float64), omega
