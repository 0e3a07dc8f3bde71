"""Sensor perception for many episodes at once (the batched twin of ``ScanPerceiver``).

:class:`BatchSensorPerception` makes, for all rows of a batched simulation, exactly what
:class:`fuzzynav.sensors.scan_perception.ScanPerceiver` makes for one episode, in the same
order (see :mod:`fuzzynav.sensors.scan_perception`):

1. true ranges: every row's rays against its own circles at once
   (:func:`fuzzynav.sensors.batch_rays.batch_ray_ranges`; circles beyond ``range_max``
   skipped: they cannot give a return);
2. readings (noise, drop-outs) and faults (noise, dropout, stuck, nan, delay): the random
   numbers are drawn *row by row from each episode's own generator*, in the single path's
   order and amounts (``m`` normals, ``m`` uniforms; with faults ``m`` normals and ``2 m``
   uniforms more), so an episode's draws do not depend on the batch, its order or its
   size; the arithmetic on them is vectorised. The stuck value and the delay line (a ring
   of ``delay + 1`` scans) are kept per episode;
3. the boundary (non-finite readings rejected), the segments of all rows
   (:func:`batch_segments`, the same tests as :mod:`fuzzynav.sensors.segments`), their
   equivalent circles and widths, and the threat (the oracle's rule), padded to the step's
   largest number of segments.

Steps 1-3 are :func:`~fuzzynav.sensors.batch_rays.batch_ray_ranges`,
:func:`scan_readings` and :func:`scan_estimates`; with ``fuzzynav.kernels.use("numba")``
each runs its compiled twin from :mod:`fuzzynav.fast.rays` (equal bit for bit; the random
draws and the widths' ``arctan2`` stay in numpy, see ``docs/sensors.md``).

The observation is a :class:`SensorBatchObservation`: a
:class:`~fuzzynav.controllers.batched.BatchObservation` that also carries every row's
scan (``scan_ranges``, ``scan_valid``; ``row(j)`` attaches it as ``Observation.scan``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.controllers.base import Observation
from fuzzynav.controllers.batched import BatchObservation
from fuzzynav.robot.kinematics import wrap_angle
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.faults import FaultInjector, Faults
from fuzzynav.sensors.scan_perception import SensorPerception
from fuzzynav.sensors.segments import ALPHA_MAX, SegmentParams
from fuzzynav.sensors.sensor import RangeSensor

__all__ = [
    "BatchSensorPerception",
    "FaultState",
    "SensorBatchObservation",
    "batch_segments",
    "scan_estimates",
    "scan_estimates_numpy",
    "scan_readings",
    "scan_readings_numpy",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

_HALF_PI = 0.5 * math.pi


@dataclass(frozen=True, slots=True, eq=False)
class SensorBatchObservation(BatchObservation):
    """A batched observation with every row's scan.

    Attributes:
        scan_ranges: readings [m], ``(rows, n_beams)``, finite.
        scan_valid: ``(rows, n_beams)``, True for a return.
        sensor: the sensor (beam angles, spacing, limits).
    """

    scan_ranges: FloatArray
    scan_valid: BoolArray
    sensor: RangeSensor

    def row(self, j: int) -> Observation:
        """Row ``j`` as a single observation, with its scan attached."""
        base = BatchObservation.row(self, j)
        ranges = self.scan_ranges[j].copy()
        valid = self.scan_valid[j].copy()
        return replace(base, scan=self.sensor.make_scan(ranges, valid))


def _jump_ok(a: FloatArray, b: FloatArray, params: SegmentParams) -> BoolArray:
    return np.abs(a - b) < params.jump_abs + params.jump_rel * np.minimum(a, b)


def _bridge(
    r: FloatArray, valid: BoolArray, params: SegmentParams, full: bool
) -> tuple[FloatArray, BoolArray]:
    """:func:`fuzzynav.sensors.segments._bridge` for every row (``(rows, m)`` arrays)."""
    m = r.shape[1]
    if params.max_gap <= 0:
        return r, valid
    r, valid = r.copy(), valid.copy()

    def shifted(shift: int) -> tuple[IntArray, BoolArray]:
        idx = np.arange(m) + shift
        inside = (idx >= 0) & (idx < m) if not full else np.ones(m, dtype=bool)
        return idx % m, inside

    before, before_in = shifted(-1)
    for gap in range(1, params.max_gap + 1):
        after, after_in = shifted(gap)
        hole = ~valid & before_in & after_in & valid[:, before] & valid[:, after]
        for j in range(1, gap):
            inner, _ = shifted(j)
            hole &= ~valid[:, inner]
        if not hole.any():
            continue
        row, col = np.nonzero(hole & _jump_ok(r[:, before], r[:, after], params))
        fill = np.maximum(r[row, before[col]], r[row, after[col]])
        for j in range(gap):
            k = (col + j) % m
            r[row, k] = fill
            valid[row, k] = True
    return r, valid


def batch_segments(
    ranges: FloatArray, valid: BoolArray, params: SegmentParams, full_circle: bool
) -> tuple[IntArray, IntArray, IntArray]:
    """The segments of every row (as :func:`fuzzynav.sensors.segments.segments`).

    Returns:
        ``(row, first, count)`` per segment, ordered by row, then by first beam.
    """
    r, ok = _bridge(ranges, valid, params, full_circle)
    rows, m = r.shape
    nxt = np.arange(1, m + 1) % m
    link = ok & ok[:, nxt] & _jump_ok(r, r[:, nxt], params)
    if not full_circle:
        link[:, -1] = False
    ring: BoolArray = np.asarray(link.all(axis=1)) if full_circle else np.zeros(rows, dtype=bool)
    prev_link = link[:, np.arange(-1, m - 1)]
    s_row, s_col = np.nonzero(ok & ~prev_link & ~ring[:, None])
    _e_row, e_col = np.nonzero(ok & ~link & ~ring[:, None])
    if s_row.shape[0]:
        # A row whose first run wraps around the ring: its ends are rotated by one.
        starts = np.flatnonzero(np.r_[True, s_row[1:] != s_row[:-1]])
        sizes = np.diff(np.r_[starts, s_row.shape[0]])
        wraps = e_col[starts] < s_col[starts]
        pos = np.arange(s_row.shape[0]) - np.repeat(starts, sizes)
        shift = np.repeat(wraps, sizes)
        size = np.repeat(sizes, sizes)
        take = np.repeat(starts, sizes) + np.where(shift, (pos + 1) % size, pos)
        e_col = e_col[take]
    count = (e_col - s_col) % m + 1
    ring_rows = np.flatnonzero(ring)
    seg_row = np.concatenate((s_row, ring_rows))
    first = np.concatenate((s_col, np.zeros(ring_rows.shape[0], dtype=np.intp)))
    count = np.concatenate((count, np.full(ring_rows.shape[0], m, dtype=np.intp)))
    order = np.argsort(seg_row, kind="stable")
    return seg_row[order], first[order].astype(np.intp), count[order].astype(np.intp)


@dataclass(frozen=True, slots=True, eq=False)
class FaultState:
    """The faults' state of every episode, updated in place.

    Attributes:
        stuck: the stuck beam's value per episode (NaN before its first scan).
        has_stuck: ``(n,)``, True once ``stuck`` holds a value.
        line: the delay line, ``(n, delay + 1, n_beams)``, a ring of raw scans.
        calls: scans taken per episode.
    """

    stuck: FloatArray
    has_stuck: BoolArray
    line: FloatArray
    calls: IntArray

    @classmethod
    def empty(cls, n: int, faults: Faults, beams: int) -> FaultState:
        """The state of ``n`` fresh episodes."""
        return cls(
            np.full(n, math.nan),
            np.zeros(n, dtype=bool),
            np.zeros((n, faults.delay + 1, beams)),
            np.zeros(n, dtype=np.intp),
        )


def scan_readings(  # noqa: PLR0917  # the sensor, its faults, the rows, their draws and state
    sensor: RangeSensor,
    faults: Faults,
    true: FloatArray,
    draws: tuple[FloatArray, ...],
    episode: IntArray,
    state: FaultState,
) -> tuple[FloatArray, BoolArray]:
    """Readings, faults and the boundary of every row: ``(ranges, valid)`` (module docstring).

    ``draws`` is ``(z, u, z_fault, u_dropout, u_nan)`` (the last three empty without
    faults); ``state`` is updated for the rows ``episode``. With the numba backend the
    compiled twin ``fuzzynav.fast.rays.scan_readings`` runs (equal bit for bit).
    """
    impl = kernels.lookup("rays.scan_readings", scan_readings_numpy)
    return impl(sensor, faults, true, draws, episode, state)


def scan_readings_numpy(  # noqa: PLR0917  # as scan_readings
    sensor: RangeSensor,
    faults: Faults,
    true: FloatArray,
    draws: tuple[FloatArray, ...],
    episode: IntArray,
    state: FaultState,
) -> tuple[FloatArray, BoolArray]:
    """:func:`scan_readings` with numpy (the reference of the compiled twin)."""
    s, f = sensor, faults
    z, u, zf, u_drop, u_nan = draws
    raw = s.noisy(true, z, u)
    if f.active:
        ret = raw < s.range_max
        raw[ret] += f.noise * zf[ret]
        raw[u_drop < f.dropout] = s.range_max
        if f.stuck is not None:
            first = ~state.has_stuck[episode]
            state.stuck[episode[first]] = raw[first, f.stuck]
            state.has_stuck[episode] = True
            raw[:, f.stuck] = state.stuck[episode]
        raw[u_nan < f.nan] = np.nan
        depth = f.delay + 1
        calls = state.calls[episode]
        state.line[episode, calls % depth] = raw
        state.calls[episode] = calls + 1
        raw = state.line[episode, np.maximum(calls - f.delay, 0) % depth]
    finite = np.isfinite(raw)
    ranges = np.clip(np.where(finite, raw, s.range_max), s.range_min, s.range_max)
    return ranges, finite & (ranges < s.range_max)


class BatchSensorPerception:
    """Sensor perception of ``n`` episodes (module docstring).

    Args:
        perception: the sensor, faults and segmentation.
        scenarios: the episodes (their obstacles, goals, robots).
        rngs: one generator per episode (as ``simulate(rng=...)`` takes for one).
        inflate: widths use ``r_eff = r + r_robot`` (default) or ``r``; ``None``: each
            scenario's own ``inflate`` (as ``simulate`` reads it).

    Raises:
        FaultSpecError: ``faults.stuck`` is not a beam of this sensor.
    """

    def __init__(
        self,
        perception: SensorPerception,
        scenarios: Sequence[Scenario],
        rngs: Sequence[np.random.Generator],
        inflate: bool | None = True,
    ) -> None:
        self.sensor = perception.sensor
        self.segment = perception.segment
        self.faults = perception.faults
        sensor = self.sensor
        FaultInjector(self.faults, sensor.n_beams, sensor.range_max)  # validates stuck
        self.rngs = list(rngs)
        n = len(scenarios)
        m = max((len(s.obstacles) for s in scenarios), default=0)
        self.cx = np.zeros((n, m))
        self.cy = np.zeros((n, m))
        self.cr = np.zeros((n, m))
        self.mask = np.zeros((n, m), dtype=bool)
        for i, s in enumerate(scenarios):
            k = len(s.obstacles)
            self.cx[i, :k] = [c.x for c in s.obstacles]
            self.cy[i, :k] = [c.y for c in s.obstacles]
            self.cr[i, :k] = [c.radius for c in s.obstacles]
            self.mask[i, :k] = True
        inflated = [
            bool(getattr(s, "inflate", True)) if inflate is None else inflate for s in scenarios
        ]
        self.inflation = np.array(
            [
                float(s.robot.radius) if on else 0.0
                for s, on in zip(scenarios, inflated, strict=True)
            ]
        )
        self.state = FaultState.empty(n, self.faults, sensor.n_beams)

    def _draws(self, episode: IntArray, beams: int) -> tuple[FloatArray, ...]:
        """Each row's random numbers from its episode's generator, in the single order."""
        rows = episode.shape[0]
        active = self.faults.active
        z, u = np.empty((rows, beams)), np.empty((rows, beams))
        shape = (rows, beams) if active else (0, beams)
        zf, u_drop, u_nan = np.empty(shape), np.empty(shape), np.empty(shape)
        rngs = self.rngs
        # Drawn straight into the rows (``out=``): the same numbers as ``size=beams``.
        for j, e in enumerate(episode.tolist()):
            rng = rngs[e]
            rng.standard_normal(out=z[j])
            rng.random(out=u[j])
            if active:
                rng.standard_normal(out=zf[j])
                rng.random(out=u_drop[j])
                rng.random(out=u_nan[j])
        return z, u, zf, u_drop, u_nan

    def move_circles(self, episode: IntArray, cx: FloatArray, cy: FloatArray) -> None:
        """The circles of episodes ``episode`` at centres ``cx, cy`` ``(rows, m)`` from now on."""
        self.cx[episode] = cx
        self.cy[episode] = cy

    def _true_ranges(
        self,
        episode: IntArray,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        true: FloatArray,
    ) -> FloatArray:
        """The rows' true ranges per beam from the circles' ``true``; a subclass that sees
        more than circles (:class:`fuzzynav.sim.batch_shapes.ShapeSensorPerception`) takes
        the minimum with its own."""
        del episode, pose
        return true

    def observe(  # noqa: PLR0917  # as BatchPerception.observe, plus its rows
        self,
        rows_perception: object,
        episode: IntArray,
        pose: tuple[FloatArray, FloatArray, FloatArray],
        t: FloatArray,
        v: FloatArray,
        omega: FloatArray,
    ) -> SensorBatchObservation:
        """The observations of the rows ``episode`` at ``pose`` (module docstring).

        ``rows_perception`` is the batch's oracle perception of these rows
        (:class:`fuzzynav.sim.batch.BatchPerception`): goals, robots, ``dt``.
        """
        p = rows_perception
        s = self.sensor
        x, y, theta = pose
        c, sn = np.cos(theta)[:, None], np.sin(theta)[:, None]
        dx = self.cx[episode] - x[:, None]
        dy = self.cy[episode] - y[:, None]
        t_rays = batch_ray_ranges(
            s._directions,
            c * dx + sn * dy,
            c * dy - sn * dx,
            self.cr[episode],
            self.mask[episode],
            s.range_max,
        )
        rows = episode.shape[0]
        true = self._true_ranges(
            episode, pose, t_rays.reshape(rows, s.n_beams, s.rays_per_beam).min(axis=2)
        )
        draws = self._draws(episode, s.n_beams)
        ranges, valid = scan_readings(s, self.faults, true, draws, episode, self.state)
        bearing, distance, radius, mask = scan_estimates(s, self.segment, ranges, valid)
        inflation = self.inflation[episode][:, None]
        width = np.minimum(2.0 * np.arctan2(radius + inflation, distance), _HALF_PI)
        width = np.where(mask, width, 0.0)
        k = width.shape[1]
        if k:
            score = np.where(mask, np.copysign(width, _HALF_PI - np.abs(bearing)), -np.inf)
            best = score.argmax(axis=1)
            threat = np.where(score[np.arange(rows), best] >= 0.0, best, -1)
        else:
            threat = np.full(rows, -1, dtype=np.intp)
        gx = p.goal_x - x  # type: ignore[attr-defined]
        gy = p.goal_y - y  # type: ignore[attr-defined]
        return SensorBatchObservation(
            episode=episode,
            t=t,
            dt=p.dt,  # type: ignore[attr-defined]
            d_g=np.hypot(gx, gy),
            phi_g=np.asarray(wrap_angle(np.arctan2(gy, gx) - theta), dtype=np.float64),
            v=v,
            omega=omega,
            obstacle_bearing=bearing,
            obstacle_distance=distance,
            obstacle_radius=radius,
            obstacle_width=width,
            obstacle_mask=mask,
            threat=threat,
            robot_radius=p.robot_radius,  # type: ignore[attr-defined]
            v_max=p.v_max,  # type: ignore[attr-defined]
            omega_max=p.omega_max,  # type: ignore[attr-defined]
            scan_ranges=ranges,
            scan_valid=valid,
            sensor=s,
        )


def scan_estimates(
    sensor: RangeSensor, params: SegmentParams, ranges: FloatArray, valid: BoolArray
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Segments' bearing, distance and radius, padded ``(rows, k)``, and their mask.

    As :func:`fuzzynav.sensors.segments.estimate_obstacles` for every row; ``k`` is the
    largest number of segments of a row. With the numba backend the compiled twin
    ``fuzzynav.fast.rays.scan_estimates`` runs (equal bit for bit).
    """
    impl = kernels.lookup("rays.scan_estimates", scan_estimates_numpy)
    return impl(sensor, params, ranges, valid)


def scan_estimates_numpy(
    sensor: RangeSensor, params: SegmentParams, ranges: FloatArray, valid: BoolArray
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """:func:`scan_estimates` with numpy (the reference of the compiled twin)."""
    s = sensor
    rows, m = ranges.shape
    seg_row, first, count = batch_segments(ranges, valid, params, s.full_circle)
    delta = s.spacing
    a0 = float(s.angles[0]) if m else 0.0
    bearing = a0 + (first + 0.5 * (count - 1)) * delta
    bearing = (bearing + math.pi) % (2.0 * math.pi) - math.pi
    total = int(count.sum())
    seg_start = np.r_[0, np.cumsum(count)[:-1]] if count.shape[0] else count
    offset = np.arange(total) - np.repeat(seg_start, count)
    beam = (np.repeat(first, count) + offset) % m
    values = ranges[np.repeat(seg_row, count), beam]
    nearest = np.minimum.reduceat(values, seg_start) if total else np.zeros(0)
    extent = np.clip(count * delta - s.cone, 0.25 * delta, ALPHA_MAX)
    sn = np.sin(0.5 * extent)
    radius = nearest * sn / (1.0 - sn)
    distance = nearest + radius
    per_row = np.bincount(seg_row, minlength=rows)
    k = int(per_row.max()) if rows else 0
    row_start = np.r_[0, np.cumsum(per_row)[:-1]]
    col = np.arange(seg_row.shape[0]) - row_start[seg_row]
    out = [np.zeros((rows, k)) for _ in range(3)]
    mask = np.zeros((rows, k), dtype=bool)
    for arr, val in zip(out, (bearing, distance, radius), strict=True):
        arr[seg_row, col] = val
    mask[seg_row, col] = True
    return out[0], out[1], out[2], mask
