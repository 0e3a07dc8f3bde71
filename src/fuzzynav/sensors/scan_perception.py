"""Perception from range sensors, and the :class:`Perception` protocol the simulator takes.

A *perception* says how a controller's :class:`~fuzzynav.controllers.base.Observation` is
made; :meth:`Perception.bind` prepares it for one episode (scenario, ``rng``) and returns a
*perceiver* whose ``observe_xyt(x, y, theta, t, v, omega)`` the simulation loop calls each
control step (the signature of :class:`fuzzynav.perception.OraclePerception`). Three exist
(:func:`make_perception`):

* ``oracle``: the exact obstacle list (SPEC section 3); the default;
* ``sonar``, ``lidar``: a scan (:mod:`fuzzynav.sensors.sonar`, :mod:`~fuzzynav.sensors.lidar`),
  optionally corrupted by faults (:mod:`fuzzynav.sensors.faults`), accepted at the boundary
  (non-finite readings become *no return*), split into segments whose equivalent circles
  (:mod:`fuzzynav.sensors.segments`) fill the observation's obstacle arrays.

The goal's distance and bearing are exact in every case (the robot is assumed localised;
the sensors perceive obstacles only). The most threatening obstacle is chosen by the
oracle's rule: largest width among those with ``|phi_o| <= pi/2``, lowest index on ties.
With sensors an obstacle's index is its segment's order in the scan, which can change
from one step to the next. The scan itself is attached as ``Observation.scan``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fuzzynav.controllers.base import Observation
from fuzzynav.errors import UnknownNameError, did_you_mean
from fuzzynav.geometry import Shapes
from fuzzynav.perception import OraclePerception
from fuzzynav.robot.kinematics import wrap_angle
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sensors.faults import (
    NO_FAULTS,
    FaultInjector,
    Faults,
    FaultSpecError,
    accept_readings,
    parse_faults,
)
from fuzzynav.sensors.lidar import LIDAR
from fuzzynav.sensors.scan import Scan
from fuzzynav.sensors.segments import SegmentParams, estimate_obstacles
from fuzzynav.sensors.sensor import RangeSensor
from fuzzynav.sensors.sonar import SONAR

__all__ = [
    "PERCEPTIONS",
    "OracleSource",
    "Perceiver",
    "Perception",
    "ScanPerceiver",
    "SensorPerception",
    "UnknownPerceptionError",
    "make_perception",
    "scans_at",
]

FloatArray = NDArray[np.float64]
_HALF_PI = 0.5 * math.pi

#: Segmentation defaults per sensor: a lidar's beams are 2 degrees apart, a sonar's 22.5
#: (neighbouring cones on one surface differ more, so the relative part is larger).
_SEGMENTS = {"lidar": SegmentParams(0.1, 0.25, 2), "sonar": SegmentParams(0.15, 0.5, 0)}


class UnknownPerceptionError(UnknownNameError):
    """No perception has that name."""


@runtime_checkable
class Perceiver(Protocol):
    """Perception bound to one episode: pose, time and odometry in, observation out."""

    def observe_xyt(  # noqa: PLR0917  # the simulator's hot path: positional floats
        self, x: float, y: float, theta: float, t: float, v: float, omega: float
    ) -> Observation: ...


@runtime_checkable
class Perception(Protocol):
    """How observations are made; :meth:`bind` gives a fresh perceiver per episode."""

    name: str

    def bind(
        self, scenario: Scenario, *, rng: np.random.Generator, inflate: bool = True
    ) -> Perceiver: ...


@dataclass(frozen=True, slots=True)
class OracleSource:
    """Oracle perception (SPEC section 3): the exact obstacle list; no randomness."""

    name: str = "oracle"

    def bind(
        self, scenario: Scenario, *, rng: np.random.Generator, inflate: bool = True
    ) -> OraclePerception:
        """The :class:`~fuzzynav.perception.OraclePerception` of ``scenario``."""
        del rng  # deterministic
        return OraclePerception.from_scenario(scenario, inflate=inflate)


@dataclass(frozen=True, slots=True)
class SensorPerception:
    """Perception from a range sensor with optional faults (see the module docstring).

    Attributes:
        sensor: the sensor ring.
        faults: faults to inject (none by default).
        segment: the segmentation's jump threshold.
    """

    sensor: RangeSensor
    faults: Faults = NO_FAULTS
    segment: SegmentParams = field(default_factory=SegmentParams)

    @property
    def name(self) -> str:
        return self.sensor.name

    def bind(
        self, scenario: Scenario, *, rng: np.random.Generator, inflate: bool = True
    ) -> ScanPerceiver:
        """A perceiver for one episode of ``scenario`` drawing its noise from ``rng``.

        Raises:
            FaultSpecError: ``faults.stuck`` is not a beam of this sensor.
        """
        return ScanPerceiver(self, scenario, rng, inflate)


class ScanPerceiver:
    """One episode's sensor perception (it holds the faults' stuck value and delay line).

    Args:
        perception: the sensor, faults and segmentation.
        scenario: the obstacles (for the sensor), the goal, the robot, ``dt``.
        rng: the episode's generator (sensor noise, drop-outs, faults).
        inflate: widths use ``r_eff = r + r_robot`` (default) or ``r``.
    """

    def __init__(
        self,
        perception: SensorPerception,
        scenario: Scenario,
        rng: np.random.Generator,
        inflate: bool,
    ) -> None:
        self.sensor = perception.sensor
        self.segment = perception.segment
        self._rng = rng
        self._inject = FaultInjector(perception.faults, self.sensor.n_beams, self.sensor.range_max)
        obs = scenario.obstacles
        self._cx = np.array([c.x for c in obs], dtype=np.float64)
        self._cy = np.array([c.y for c in obs], dtype=np.float64)
        self._cr = np.array([c.radius for c in obs], dtype=np.float64)
        self._shapes = Shapes.from_scenario(scenario)
        self._goal = (float(scenario.goal.x), float(scenario.goal.y))
        self._robot_radius = float(scenario.robot.radius)
        self._inflation = self._robot_radius if inflate else 0.0
        self._limits = (float(scenario.robot.v_max), float(scenario.robot.omega_max))
        self._dt = float(scenario.dt)

    def move_circles(self, cx: FloatArray, cy: FloatArray) -> None:
        """Scan circles at ``cx, cy`` from now on (moving obstacles, docs/dynamic.md)."""
        self._cx, self._cy = cx, cy

    def observe_xyt(  # noqa: PLR0917  # the simulator's hot path: positional floats
        self, x: float, y: float, theta: float, t: float, v: float, omega: float
    ) -> Observation:
        """Scan at ``(x, y, theta)``, inject faults, accept, segment, observe."""
        sensor = self.sensor
        true = sensor.true_ranges(x, y, theta, self._cx, self._cy, self._cr)
        if self._shapes is not None:
            true = np.minimum(true, sensor.shape_ranges(x, y, theta, self._shapes))
        readings, _ = sensor.read(true, self._rng)
        raw = self._inject(readings, self._rng)
        ranges, valid = accept_readings(raw, sensor.range_min, sensor.range_max)
        scan = sensor.make_scan(ranges, valid)
        est = estimate_obstacles(scan, self.segment)
        width = np.minimum(2.0 * np.arctan2(est.radius + self._inflation, est.distance), _HALF_PI)
        width.setflags(write=False)
        threat = -1
        if width.shape[0]:
            score = np.copysign(width, _HALF_PI - np.abs(est.bearing))
            k = int(score.argmax())
            if score.item(k) >= 0.0:
                threat = k
        gx, gy = self._goal[0] - x, self._goal[1] - y
        return Observation(
            t,
            self._dt,
            math.hypot(gx, gy),
            wrap_angle(math.atan2(gy, gx) - theta),
            v,
            omega,
            est.bearing,
            est.distance,
            est.radius,
            width,
            threat,
            self._robot_radius,
            self._limits[0],
            self._limits[1],
            scan,
        )


PERCEPTIONS = ("oracle", "sonar", "lidar")
"""The perception names :func:`make_perception` knows."""


def make_perception(
    name: str = "oracle", *, faults: str | Faults | None = None
) -> OracleSource | SensorPerception:
    """The perception called ``name``, with ``faults`` (text or :class:`Faults`).

    Args:
        name: ``oracle`` (default), ``sonar`` or ``lidar``.
        faults: e.g. ``"dropout=0.2,noise=0.02"`` (see :func:`parse_faults`); sensors only.

    Raises:
        UnknownPerceptionError: an unknown name (with "did you mean").
        FaultSpecError, UnknownFaultError: bad faults, or faults with ``oracle``.
    """
    if name not in PERCEPTIONS:
        raise UnknownPerceptionError(
            f"--perception: unknown perception {name!r}{did_you_mean(str(name), PERCEPTIONS)} "
            f"(perceptions: {', '.join(PERCEPTIONS)})"
        )
    parsed = parse_faults(faults)
    if name == "oracle":
        if parsed.active:
            raise FaultSpecError(
                f"--faults: expected --perception sonar or lidar (faults corrupt sensor "
                f"readings), got --perception oracle with {parsed.describe()}"
            )
        return OracleSource()
    sensor = SONAR if name == "sonar" else LIDAR
    return SensorPerception(sensor, parsed, _SEGMENTS[name])


def scans_at(
    scenario: Scenario,
    sensor: str | RangeSensor,
    poses: Sequence[tuple[float, float, float]],
) -> tuple[Scan, ...]:
    """Noiseless scans of ``scenario``'s obstacles at ``poses`` (e.g. to draw the beams).

    Args:
        scenario: supplies the obstacles.
        sensor: ``"sonar"``, ``"lidar"`` or a :class:`RangeSensor`.
        poses: ``(x, y, theta)`` per scan [m, m, rad].

    Raises:
        UnknownPerceptionError: ``sensor`` names no sensor.
    """
    if isinstance(sensor, str):
        if sensor not in ("sonar", "lidar"):
            raise UnknownPerceptionError(
                f"scans_at: unknown sensor {sensor!r}{did_you_mean(sensor, ('sonar', 'lidar'))} "
                "(sensors: sonar, lidar)"
            )
        sensor = SONAR if sensor == "sonar" else LIDAR
    clean = sensor.noiseless
    cx = np.array([c.x for c in scenario.obstacles], dtype=np.float64)
    cy = np.array([c.y for c in scenario.obstacles], dtype=np.float64)
    cr = np.array([c.radius for c in scenario.obstacles], dtype=np.float64)
    rng = np.random.default_rng(0)  # noiseless: the draws do not change the readings
    shapes = Shapes.from_scenario(scenario)
    if shapes is None:
        return tuple(clean.scan(float(x), float(y), float(t), cx, cy, cr, rng) for x, y, t in poses)
    scans = []
    for x, y, t in poses:
        true = np.minimum(
            clean.true_ranges(float(x), float(y), float(t), cx, cy, cr),
            clean.shape_ranges(float(x), float(y), float(t), shapes),
        )
        scans.append(clean.make_scan(*clean.read(true, rng)))
    return tuple(scans)
