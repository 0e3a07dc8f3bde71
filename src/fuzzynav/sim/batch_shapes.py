"""Worlds with walls, polygons or a map in the batched loop (issue 15; docs/worlds.md).

:func:`fuzzynav.sim.batch.simulate_batch` steps such worlds together like circle worlds;
this module supplies what differs, each the batched twin of the single path's part:

* :class:`ShapeBatchPerception`: the batch's :class:`~fuzzynav.sim.batch.BatchPerception`
  plus every row's shapes (:class:`fuzzynav.geometry_batch.ShapesBatch`). Its clearance is
  the circles' and the shapes' (as :meth:`fuzzynav.world.World.point_clearance`); its
  observation is :class:`fuzzynav.perception.OraclePerception`'s in such worlds: each row's
  circles, then its walls, polygons and map components (radius 0), laid out row by row so
  that column ``i`` of row ``j`` is obstacle ``i`` of the single observation, the threat by
  the same rule, and the noiseless lidar scan of circles and shapes that ``vfh`` reads
  (the observation is a :class:`~fuzzynav.sensors.batched.SensorBatchObservation`, so a
  ``--bag-dir`` recorder keeps those scans, as the single run's recorder does);
* :class:`ShapeSensorPerception`: the batched sonar or lidar
  (:class:`~fuzzynav.sensors.batched.BatchSensorPerception`) whose true ranges are also
  cast against each row's shapes before the readings are made (as
  :class:`~fuzzynav.sensors.scan_perception.ScanPerceiver` does);
* :func:`split_batch`: a batch that mixes worlds with and without shapes runs as two
  batches (a world without shapes carries no scan in its oracle observation), merged back
  in order.

Circles use the batched loop's arithmetic (numpy's ``atan2``, ``hypot``: equal to the
single path's ``math`` to rounding, as for circle worlds); the shapes' values equal the
single path's bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynav.controllers.base import Observation
from fuzzynav.controllers.batched import BatchObservation
from fuzzynav.geometry import Shapes
from fuzzynav.geometry_batch import ShapesBatch
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.batched import BatchSensorPerception, SensorBatchObservation
from fuzzynav.sensors.lidar import LIDAR
from fuzzynav.sensors.sensor import RangeSensor
from fuzzynav.sim.batch import BatchPerception

__all__ = [
    "ShapeBatchPerception",
    "ShapeOracleObservation",
    "ShapeSensorPerception",
    "split_batch",
    "with_shapes",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

_HALF_PI = 0.5 * math.pi
#: The scan oracle perception attaches in worlds with shapes (as OraclePerception's).
_EXACT_LIDAR = LIDAR.noiseless


def world_directions(sensor: RangeSensor, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The sensor's rays of every row in the world frame, ``(rows, rays)`` each.

    ``cos`` and ``sin`` of each heading come from :mod:`math`, as in
    :meth:`~fuzzynav.sensors.sensor.RangeSensor.shape_ranges`, so the rays are the single
    path's bit for bit.
    """
    th = theta.tolist()
    c = np.array([math.cos(t) for t in th])[:, None]
    s = np.array([math.sin(t) for t in th])[:, None]
    d = sensor._directions
    return c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]


def shape_ranges(
    sensor: RangeSensor, shapes: ShapesBatch, pose: tuple[FloatArray, FloatArray, FloatArray]
) -> FloatArray:
    """Every row's exact range per beam to its shapes [m], ``(rows, n_beams)`` (inf misses)."""
    x, y, theta = pose
    ux, uy = world_directions(sensor, theta)
    t = shapes.cast(x, y, ux, uy, sensor.range_max)
    if sensor.rays_per_beam > 1:
        return np.asarray(t.reshape(x.shape[0], sensor.n_beams, sensor.rays_per_beam).min(axis=2))
    return t


def _circle_ranges(
    sensor: RangeSensor,
    p: BatchPerception,
    pose: tuple[FloatArray, FloatArray, FloatArray],
) -> FloatArray:
    """Every row's range per beam to its circles (as ``BatchSensorPerception`` casts them)."""
    x, y, theta = pose
    c, sn = np.cos(theta)[:, None], np.sin(theta)[:, None]
    dx = p.obstacle_x - x[:, None]
    dy = p.obstacle_y - y[:, None]
    t = batch_ray_ranges(
        sensor._directions,
        c * dx + sn * dy,
        c * dy - sn * dx,
        p.obstacle_radius,
        p.mask,
        sensor.range_max,
    )
    return np.asarray(t.reshape(x.shape[0], sensor.n_beams, sensor.rays_per_beam).min(axis=2))


@dataclass(frozen=True, eq=False)
class ShapeOracleObservation(BatchObservation):
    """An oracle observation of worlds with shapes, with each row's exact lidar scan.

    The scan (``scan_ranges``, ``scan_valid``, as in
    :class:`~fuzzynav.sensors.batched.SensorBatchObservation`) is cast when first read
    (``vfh``, a ``--bag-dir`` recorder, :meth:`row`), so controllers that read only the
    obstacle list do not pay for it; it is the scan the single run's observation carries.

    Attributes:
        sensor: the noiseless lidar.
        scene: the perception and the poses the scan is cast from.
    """

    sensor: RangeSensor
    scene: tuple[ShapeBatchPerception, tuple[FloatArray, FloatArray, FloatArray]]

    @cached_property
    def _scan(self) -> tuple[FloatArray, BoolArray]:
        perception, pose = self.scene
        return perception.exact_scan(pose)

    @property
    def scan_ranges(self) -> FloatArray:
        """Readings [m], ``(rows, n_beams)``."""
        return self._scan[0]

    @property
    def scan_valid(self) -> BoolArray:
        """``(rows, n_beams)``, True for a return."""
        return self._scan[1]

    def row(self, j: int) -> Observation:
        """Row ``j`` as a single observation, with its scan attached."""
        base = BatchObservation.row(self, j)
        scan = self.sensor.make_scan(self.scan_ranges[j].copy(), self.scan_valid[j].copy())
        return replace(base, scan=scan)


@dataclass(frozen=True, slots=True, eq=False)
class ShapeBatchPerception(BatchPerception):
    """Oracle perception of worlds with shapes (module docstring).

    Attributes:
        shapes: the rows' walls, polygons and maps.
        inflation: ``r_robot`` where the row's widths are inflated, else 0, ``(rows,)``.
    """

    shapes: ShapesBatch
    inflation: FloatArray

    @classmethod
    def around(
        cls, p: BatchPerception, scenarios: Sequence[Scenario], inflate: bool | None
    ) -> ShapeBatchPerception:
        """``p`` (the scenarios' batch perception) with their shapes."""
        on = [bool(getattr(s, "inflate", True)) if inflate is None else inflate for s in scenarios]
        inflation = np.where(np.array(on, dtype=bool), p.robot_radius, 0.0)
        shapes = ShapesBatch([Shapes.from_scenario(s) for s in scenarios])
        fields = {f: getattr(p, f) for f in BatchPerception.__slots__}
        return cls(**fields, shapes=shapes, inflation=inflation)

    def subset(self, keep: IntArray | BoolArray) -> ShapeBatchPerception:
        """The perception of the rows ``keep`` (an index or boolean array)."""
        fields = {f: getattr(self, f)[keep] for f in BatchPerception.__slots__}
        return ShapeBatchPerception(
            **fields, shapes=self.shapes.subset(keep), inflation=self.inflation[keep]
        )

    def clearance(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """The circles' clearance and the shapes': ``min(circles, shapes - r_robot)``."""
        circles = BatchPerception.clearance(self, x, y)
        shapes = self.shapes.min_signed_distance(x, y) - self.robot_radius
        return np.asarray(np.minimum(circles, shapes), dtype=np.float64)

    def observe(
        self,
        episode: IntArray,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        t: FloatArray,
        v: FloatArray,
        omega: FloatArray,
    ) -> ShapeOracleObservation:
        """Oracle observations of all rows: circles, then shapes, and the exact scan."""
        base = BatchPerception.observe(self, episode, pose, t, v, omega)
        bearing, distance, radius, width, mask, threat = self.with_shapes(base, pose)
        return ShapeOracleObservation(
            episode=base.episode,
            t=base.t,
            dt=base.dt,
            d_g=base.d_g,
            phi_g=base.phi_g,
            v=base.v,
            omega=base.omega,
            obstacle_bearing=bearing,
            obstacle_distance=distance,
            obstacle_radius=radius,
            obstacle_width=width,
            obstacle_mask=mask,
            threat=threat,
            robot_radius=base.robot_radius,
            v_max=base.v_max,
            omega_max=base.omega_max,
            sensor=_EXACT_LIDAR,
            scene=(self, pose),
        )

    def exact_scan(
        self, pose: tuple[FloatArray, FloatArray, FloatArray]
    ) -> tuple[FloatArray, BoolArray]:
        """The noiseless lidar scan of every row (OraclePerception's ``_exact_scan``)."""
        sensor = _EXACT_LIDAR
        true = np.minimum(
            _circle_ranges(sensor, self, pose), shape_ranges(sensor, self.shapes, pose)
        )
        valid = true < sensor.range_max
        ranges = np.where(
            valid, np.clip(true, sensor.range_min, sensor.range_max), sensor.range_max
        )
        return ranges, valid

    def with_shapes(
        self, base: BatchObservation, pose: tuple[FloatArray, FloatArray, FloatArray]
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, BoolArray, IntArray]:
        """Each row's circles (``base``) followed by its shapes, padded; and the threat."""
        x, y, theta = pose
        sb, sd, sw = self.shapes.perceive(x, y, theta, self.inflation)
        rows, m = base.obstacle_mask.shape
        k = base.obstacle_mask.sum(axis=1)
        count = k + self.shapes.n_groups
        width_all = int(count.max()) if rows else 0
        out = [np.zeros((rows, width_all)) for _ in range(4)]
        mask = np.arange(width_all)[None, :] < count[:, None]
        circ_row, circ_col = np.nonzero(base.obstacle_mask)
        grow = self.shapes.group_row
        gcol = k[grow] + self.shapes.group_local
        circles = (base.obstacle_bearing, base.obstacle_distance, base.obstacle_radius)
        shapes = (sb, sd, np.zeros(sb.shape[0]))
        for arr, c_val, s_val in zip(
            out, (*circles, base.obstacle_width), (*shapes, sw), strict=True
        ):
            arr[circ_row, circ_col] = c_val[circ_row, circ_col]
            arr[grow, gcol] = s_val
        bearing, distance, radius, width = out
        if width_all:
            score = np.where(mask, np.copysign(width, _HALF_PI - np.abs(bearing)), -np.inf)
            best = score.argmax(axis=1)
            threat = np.where(score[np.arange(rows), best] >= 0.0, best, -1)
        else:
            threat = np.full(rows, -1, dtype=np.intp)
        del m
        return bearing, distance, radius, width, mask, threat


class ShapeSensorPerception(BatchSensorPerception):
    """A batched sonar or lidar whose beams also meet each row's shapes (module docstring).

    Made from a :class:`BatchSensorPerception` by :meth:`around`; the rows' shapes come
    from the batch's :class:`ShapeBatchPerception` at each call of :meth:`observe`.
    """

    _pending: ShapesBatch | None

    @classmethod
    def around(cls, inner: BatchSensorPerception) -> ShapeSensorPerception:
        """``inner`` (its sensor, generators and fault state) seeing shapes too."""
        out = cls.__new__(cls)
        out.__dict__.update(inner.__dict__)
        out._pending = None
        return out

    def observe(  # noqa: PLR0917  # BatchSensorPerception.observe's arguments
        self,
        rows_perception: object,
        episode: IntArray,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        t: FloatArray,
        v: FloatArray,
        omega: FloatArray,
    ) -> SensorBatchObservation:
        """:meth:`BatchSensorPerception.observe`, the true ranges taking the shapes in."""
        assert isinstance(rows_perception, ShapeBatchPerception)
        self._pending = rows_perception.shapes
        try:
            return BatchSensorPerception.observe(self, rows_perception, episode, pose, t, v, omega)
        finally:
            self._pending = None

    def _true_ranges(
        self,
        episode: IntArray,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        true: FloatArray,
    ) -> FloatArray:
        if self._pending is not None:
            true = np.minimum(true, shape_ranges(self.sensor, self._pending, pose))
        return true


def with_shapes(
    p: BatchPerception,
    observer: Callable[..., BatchObservation] | None,
    scenarios: Sequence[Scenario],
    inflate: bool | None,
) -> tuple[ShapeBatchPerception, Callable[..., BatchObservation] | None]:
    """The batch perception and sensor observer of worlds with shapes."""
    shaped = ShapeBatchPerception.around(p, scenarios, inflate)
    if observer is None:
        return shaped, None
    inner = getattr(observer, "__self__", None)
    assert isinstance(inner, BatchSensorPerception)
    return shaped, ShapeSensorPerception.around(inner).observe


def split_batch(  # noqa: PLR0917  # simulate_batch and its arguments, passed on
    simulate_batch: Callable[..., list[Any]],
    scenarios: Sequence[Scenario],
    controller: Any,
    shaped: Sequence[bool],
    rngs: Sequence[np.random.Generator] | None,
    observed: Callable[[int, IntArray, BatchObservation], None] | None,
    **kwargs: Any,
) -> list[Any]:
    """Run the worlds with shapes and those without as two batches; results in order."""
    out: list[Any] = [None] * len(scenarios)
    for flag in (True, False):
        idx = np.array([i for i, s in enumerate(shaped) if s is flag], dtype=np.intp)
        if idx.shape[0] == 0:
            continue
        part_observed = None
        if observed is not None:

            def part_observed(
                k: int, ids: IntArray, obs: BatchObservation, idx: IntArray = idx
            ) -> None:
                observed(k, idx[ids], obs)

        done = simulate_batch(
            [scenarios[i] for i in idx.tolist()],
            controller,
            rngs=None if rngs is None else [rngs[i] for i in idx.tolist()],
            observed=part_observed,
            **kwargs,
        )
        for i, trajectory in zip(idx.tolist(), done, strict=True):
            out[i] = trajectory
    return out
