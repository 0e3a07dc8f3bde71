"""Compiled twins of the batched sensor perception (area ``rays``).

Three twins, each the numpy function's arithmetic in the same order, in loops:

* :func:`batch_ray_ranges` (of :func:`fuzzynav.sensors.batch_rays.batch_ray_ranges_numpy`):
  every kept (row, circle) pair cast along the beams of its cone. The range cull uses
  ``hypot`` (numba's equals numpy's bit for bit here). The cone's bearing and half-width
  use numba's ``atan2`` and ``asin``, which differ from numpy's in the last bit on this
  machine: the cone's edge may move by about 1e-16 rad, far inside its margin of 1e-6 rad,
  so a beam cast by one path and not the other is a miss in both, and the ranges are the
  same. Each triple is ``t = h / (p + sqrt(p^2 - h))`` with ``p = u_x c_x + u_y c_y``, a
  minimum per beam: equal bit for bit (the tests compare with the numpy path and the
  dense cast).
* :func:`scan_readings` (of :func:`fuzzynav.sensors.batched.scan_readings_numpy`): the
  sensor's noise, drop-outs and clipping, the faults (noise, dropout, stuck, nan, the
  delay line, updating the same state), the boundary. The random numbers are drawn by
  numpy from each episode's generator *before* (the caller's loop), so the stream does not
  change.
* :func:`scan_estimates` (of :func:`fuzzynav.sensors.batched.scan_estimates_numpy`): the
  bridged gaps, the segments and their equivalent circles row by row (``sin`` of numba
  equals numpy's here; the tests check it), padded to the largest number of segments.

No ``fastmath`` (it would reorder the arithmetic); ``error_model="numpy"`` (a division by
zero gives ``inf``/NaN as in numpy, never an exception). One signature each: float64 and
int64 arrays, C-contiguous (the wrappers make them so).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.sensors.batch_rays import _ANGLE_MARGIN, _MARGIN, _NEAR, beam_order
from fuzzynav.sensors.batched import FaultState
from fuzzynav.sensors.faults import Faults
from fuzzynav.sensors.segments import ALPHA_MAX, SegmentParams
from fuzzynav.sensors.sensor import RangeSensor

__all__ = ["batch_ray_ranges", "register", "scan_estimates", "scan_readings"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

_TWO_PI = 2.0 * math.pi


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _search(a: FloatArray, v: float, right: bool) -> int:  # pragma: no cover - compiled
    """``np.searchsorted(a, v, side="right" if right else "left")``."""
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if a[mid] < v or (right and a[mid] == v):
            lo = mid + 1
        else:
            hi = mid
    return lo


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _cast(  # noqa: PLR0917  # pragma: no cover - compiled
    directions: FloatArray,
    order: IntArray,
    sorted_angle: FloatArray,
    cx: FloatArray,
    cy: FloatArray,
    radius: FloatArray,
    mask: BoolArray,
    reach: float,
    out: FloatArray,
) -> None:
    rows, n = cx.shape
    m = directions.shape[0]
    finite_reach = np.isfinite(reach)
    limit = reach + _MARGIN
    for i in range(rows):
        blocked = False
        for k in range(n):
            if not mask[i, k]:
                continue
            px, py, r = cx[i, k], cy[i, k], radius[i, k]
            d = math.hypot(px, py)  # numpy's hypot, bit for bit (tested)
            if finite_reach and not d - r <= limit:
                continue
            h = px * px + py * py - r * r
            if h <= 0.0:
                blocked = True
                continue
            every = d <= r * (1.0 + _NEAR)
            # The cone (atan2, asin: numba's may differ from numpy's in the last bit, far
            # inside the margin of 1e-6 rad: the same hits, so the same ranges).
            centre = math.atan2(py, px)
            half = math.asin(min(r / d, 1.0)) + _ANGLE_MARGIN
            for s in range(3):
                shift = (s - 1) * _TWO_PI
                if every:
                    if s != 1:
                        continue
                    lo, hi = 0, m
                else:
                    lo = _search(sorted_angle, centre - half + shift, False)
                    hi = _search(sorted_angle, centre + half + shift, True)
                for q in range(lo, hi):
                    beam = order[q]
                    proj = directions[beam, 0] * px + directions[beam, 1] * py
                    t = h / (proj + np.sqrt(proj * proj - h))
                    if t >= 0.0 and t < out[i, beam]:
                        out[i, beam] = t
        if blocked:
            out[i, :] = 0.0


def batch_ray_ranges(  # noqa: PLR0917  # the signature of the numpy function
    directions: FloatArray,
    cx: FloatArray,
    cy: FloatArray,
    radius: FloatArray,
    mask: BoolArray,
    reach: float = math.inf,
) -> FloatArray:
    """Compiled :func:`fuzzynav.sensors.batch_rays.batch_ray_ranges` (module docstring)."""
    rows, m = cx.shape[0], directions.shape[0]
    out = np.full((rows, m), np.inf)
    if rows == 0 or m == 0 or cx.shape[1] == 0:
        return out
    order, sorted_angle = beam_order(directions)
    c = np.ascontiguousarray
    _cast(
        c(directions, dtype=np.float64),
        order.astype(np.int64),
        sorted_angle,
        c(cx, dtype=np.float64),
        c(cy, dtype=np.float64),
        c(radius, dtype=np.float64),
        c(mask, dtype=np.bool_),
        float(reach),
        out,
    )
    return out


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _readings(  # noqa: PLR0917  # pragma: no cover - compiled
    true: FloatArray,
    z: FloatArray,
    u: FloatArray,
    zf: FloatArray,
    u_drop: FloatArray,
    u_nan: FloatArray,
    episode: IntArray,
    stuck_value: FloatArray,
    has_stuck: BoolArray,
    line: FloatArray,
    calls: IntArray,
    sensor: tuple[float, float, float, float, float],
    faults: tuple[bool, float, float, int, float, int],
    ranges: FloatArray,
    valid: BoolArray,
) -> None:
    range_min, range_max, sigma_abs, sigma_rel, dropout = sensor
    active, f_noise, f_dropout, f_stuck, f_nan, delay = faults
    rows, m = true.shape
    depth = delay + 1
    raw = np.empty(m)
    for j in range(rows):
        for b in range(m):
            tr = true[j, b]
            hit = tr < range_max
            safe = tr if hit else range_max
            noisy = safe + (sigma_abs + sigma_rel * safe) * z[j, b]
            if hit and noisy < range_max and u[j, b] >= dropout:
                raw[b] = min(max(noisy, range_min), range_max)
            else:
                raw[b] = range_max
        src = raw
        if active:
            e = episode[j]
            for b in range(m):
                if raw[b] < range_max:
                    raw[b] = raw[b] + f_noise * zf[j, b]
            for b in range(m):
                if u_drop[j, b] < f_dropout:
                    raw[b] = range_max
            if f_stuck >= 0:
                if not has_stuck[e]:
                    stuck_value[e] = raw[f_stuck]
                    has_stuck[e] = True
                raw[f_stuck] = stuck_value[e]
            for b in range(m):
                if u_nan[j, b] < f_nan:
                    raw[b] = np.nan
            n_calls = calls[e]
            line[e, n_calls % depth, :] = raw
            calls[e] = n_calls + 1
            src = line[e, max(n_calls - delay, 0) % depth]
        for b in range(m):
            value = src[b]
            finite = np.isfinite(value)
            clipped = min(max(value if finite else range_max, range_min), range_max)
            ranges[j, b] = clipped
            valid[j, b] = finite and clipped < range_max


def scan_readings(  # noqa: PLR0917  # the signature of the numpy function
    sensor: RangeSensor,
    faults: Faults,
    true: FloatArray,
    draws: tuple[FloatArray, ...],
    episode: IntArray,
    state: FaultState,
) -> tuple[FloatArray, BoolArray]:
    """Compiled :func:`fuzzynav.sensors.batched.scan_readings` (module docstring)."""
    s, f = sensor, faults
    rows, m = true.shape
    ranges = np.empty((rows, m))
    valid = np.empty((rows, m), dtype=np.bool_)
    c = np.ascontiguousarray
    z, u, zf, u_drop, u_nan = (c(a, dtype=np.float64) for a in draws)
    _readings(
        c(true, dtype=np.float64),
        z,
        u,
        zf,
        u_drop,
        u_nan,
        episode.astype(np.int64),
        state.stuck,
        state.has_stuck,
        state.line,
        state.calls,
        (
            float(s.range_min),
            float(s.range_max),
            float(s.sigma_abs),
            float(s.sigma_rel),
            float(s.dropout),
        ),
        (
            f.active,
            float(f.noise),
            float(f.dropout),
            -1 if f.stuck is None else int(f.stuck),
            float(f.nan),
            int(f.delay),
        ),
        ranges,
        valid,
    )
    return ranges, valid


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _segments(  # noqa: PLR0917  # pragma: no cover - compiled
    ranges: FloatArray,
    valid: BoolArray,
    jump: tuple[float, float, int],
    full: bool,
    first: IntArray,
    count: IntArray,
    nseg: IntArray,
) -> None:
    """Each row's segments (as :func:`fuzzynav.sensors.segments.segments`)."""
    jump_abs, jump_rel, max_gap = jump
    rows, m = ranges.shape
    r = np.empty(m)
    ok = np.empty(m, dtype=np.bool_)
    was = np.empty(m, dtype=np.bool_)
    link = np.empty(m, dtype=np.bool_)
    starts = np.empty(m, dtype=np.int64)
    ends = np.empty(m, dtype=np.int64)
    for j in range(rows):
        for b in range(m):
            r[b] = ranges[j, b]
            ok[b] = valid[j, b]
        for gap in range(1, max_gap + 1):  # the bridge, on the flags as the gap began
            was[:] = ok
            for b in range(m):
                if was[b]:
                    continue
                before, after = b - 1, b + gap
                if not full and (before < 0 or after >= m):
                    continue
                before, after = before % m, after % m
                if was[b] or not was[before] or not was[after]:
                    continue
                hole = True
                for q in range(1, gap):
                    if was[(b + q) % m]:
                        hole = False
                if not hole:
                    continue
                a, c = r[before], r[after]
                if not abs(a - c) < jump_abs + jump_rel * min(a, c):
                    continue
                fill = max(a, c)
                for q in range(gap):
                    r[(b + q) % m] = fill
                    ok[(b + q) % m] = True
        ring = full
        for b in range(m):
            nb = (b + 1) % m
            a, c = r[b], r[nb]
            link[b] = ok[b] and ok[nb] and abs(a - c) < jump_abs + jump_rel * min(a, c)
            ring = ring and link[b]
        if not full:
            link[m - 1] = False
        if ring:
            first[j, 0], count[j, 0], nseg[j] = 0, m, 1
            continue
        k = 0
        e = 0
        for b in range(m):
            if ok[b] and not link[(b - 1) % m]:
                starts[k] = b
                k += 1
            if ok[b] and not link[b]:
                ends[e] = b
                e += 1
        nseg[j] = k
        if k == 0:
            continue
        wraps = ends[0] < starts[0]  # the first run wraps around the ring
        for q in range(k):
            end = ends[(q + 1) % k] if wraps else ends[q]
            first[j, q] = starts[q]
            count[j, q] = (end - starts[q]) % m + 1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _estimates(  # noqa: PLR0917  # pragma: no cover - compiled
    ranges: FloatArray,
    first: IntArray,
    count: IntArray,
    nseg: IntArray,
    beams: tuple[float, float, float],
    bearing: FloatArray,
    distance: FloatArray,
    radius: FloatArray,
    mask: BoolArray,
) -> None:
    """Each segment's equivalent circle (as ``estimate_obstacles``), padded per row."""
    a0, delta, cone = beams
    rows, m = ranges.shape
    for j in range(rows):
        for q in range(nseg[j]):
            f, k = first[j, q], count[j, q]
            b = a0 + (f + 0.5 * (k - 1)) * delta
            bearing[j, q] = (b + math.pi) % _TWO_PI - math.pi
            nearest = ranges[j, f]
            for o in range(1, k):
                nearest = min(nearest, ranges[j, (f + o) % m])
            extent = min(max(k * delta - cone, 0.25 * delta), ALPHA_MAX)
            sn = np.sin(0.5 * extent)
            rad = nearest * sn / (1.0 - sn)
            radius[j, q] = rad
            distance[j, q] = nearest + rad
            mask[j, q] = True


def scan_estimates(
    sensor: RangeSensor, params: SegmentParams, ranges: FloatArray, valid: BoolArray
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Compiled :func:`fuzzynav.sensors.batched.scan_estimates` (module docstring)."""
    rows, m = ranges.shape
    ranges = np.ascontiguousarray(ranges, dtype=np.float64)
    first = np.empty((rows, m), dtype=np.int64)
    count = np.empty((rows, m), dtype=np.int64)
    nseg = np.zeros(rows, dtype=np.int64)
    if m:
        jump = (float(params.jump_abs), float(params.jump_rel), int(params.max_gap))
        _segments(ranges, np.ascontiguousarray(valid), jump, sensor.full_circle, first, count, nseg)
    k = int(nseg.max()) if rows else 0
    bearing, distance, radius = np.zeros((rows, k)), np.zeros((rows, k)), np.zeros((rows, k))
    mask = np.zeros((rows, k), dtype=np.bool_)
    if k:
        beams = (float(sensor.angles[0]), float(sensor.spacing), float(sensor.cone))
        _estimates(ranges, first, count, nseg, beams, bearing, distance, radius, mask)
    return bearing, distance, radius, mask


def register() -> None:
    """Install the twins of this area in :mod:`fuzzynav.kernels`."""
    kernels.register("rays.batch_ray_ranges", batch_ray_ranges)
    kernels.register("rays.scan_readings", scan_readings)
    kernels.register("rays.scan_estimates", scan_estimates)
