"""VFH+ vectorised across episodes (:class:`BatchVectorFieldHistogram`).

Same equations as :class:`fuzzynav.controllers.vfh.VectorFieldHistogram` (its module
docstring), for all rows at once:

* the scan: the rows' own scans when the observation carries them
  (:class:`fuzzynav.sensors.batched.SensorBatchObservation`), else the synthetic noiseless
  lidar scan of each row's obstacle circles, cast for all rows together
  (:func:`fuzzynav.sensors.batch_rays.batch_ray_ranges`; circles farther than the active
  window are skipped: their ranges exceed the window, and VFH ignores such returns);
* the histograms: one ``bincount`` over ``(row, bin)`` of the quantised magnitudes
  (integers: the sums are exact, so each bin is the single controller's number), one
  ``cumsum`` per row;
* the valleys: runs of free sectors found for all rows from the flattened edges of the
  rotated free masks; candidates listed in the single controller's order (valleys by
  position, then right border, left border, target), the cheapest chosen with the single
  controller's tie rule (nearest the heading, then the side of smaller mass, then right).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.controllers.batched import BatchCommand, BatchObservation
from fuzzynav.controllers.vfh import (
    _QUANTUM,
    VectorFieldHistogram,
    quantised,
    side_of_less_mass,
    signed_sector,
)
from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.lidar import LIDAR

__all__ = ["BatchVectorFieldHistogram"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]


def _circular(a: FloatArray, b: FloatArray | float, n: int) -> FloatArray:
    diff = np.abs(a - b) % n
    return np.asarray(np.minimum(diff, n - diff), dtype=np.float64)


def _row_starts(row: IntArray) -> IntArray:
    """Indices where a new row begins in an ascending array of row numbers."""
    return np.flatnonzero(np.r_[True, row[1:] != row[:-1]]) if row.shape[0] else row


class BatchVectorFieldHistogram:
    """:class:`~fuzzynav.controllers.vfh.VectorFieldHistogram` for a batch.

    State per episode: the binary histogram ``(n, sectors)`` and the previous direction
    (NaN for none).

    Args:
        controller: the configured single controller whose parameters to use.
    """

    name = "vfh"
    batched = True

    def __init__(self, controller: VectorFieldHistogram) -> None:
        self.params = controller.params
        self.n_sectors = controller.n_sectors
        self._alpha = controller._alpha
        self._psi = controller._psi
        self._psi_lo, self._psi_hi = controller._psi_lo, controller._psi_hi
        self._b = controller._b
        self._binary = np.zeros((0, self.n_sectors), dtype=bool)
        self._previous = np.zeros(0)

    def reset(self, n: int) -> None:
        """Forget the binary histograms and previous directions of ``n`` episodes."""
        self._binary = np.zeros((n, self.n_sectors), dtype=bool)
        self._previous = np.full(n, math.nan)

    def _scan(self, obs: BatchObservation) -> tuple[FloatArray, FloatArray, BoolArray, float]:
        """``(angles (M,), ranges (rows, M), valid (rows, M), spacing)`` of every row."""
        ranges = getattr(obs, "scan_ranges", None)
        if ranges is not None:
            sensor = obs.sensor  # type: ignore[attr-defined]
            return sensor.angles, ranges, obs.scan_valid, sensor.spacing  # type: ignore[attr-defined]
        d, phi = obs.obstacle_distance, obs.obstacle_bearing
        t = batch_ray_ranges(
            LIDAR._directions,
            d * np.cos(phi),
            d * np.sin(phi),
            obs.obstacle_radius,
            obs.obstacle_mask,
            self.params.window,
        )
        valid = t < LIDAR.range_max
        ranges = np.where(valid, np.clip(t, LIDAR.range_min, LIDAR.range_max), LIDAR.range_max)
        return LIDAR.angles, ranges, valid, LIDAR.spacing

    def _histogram(
        self,
        angles: FloatArray,
        ranges: FloatArray,
        use: BoolArray,
        spacing: float,
        r_rs: FloatArray,
    ) -> FloatArray:
        """``H^p`` of every row, ``(rows, sectors)`` (as the single controller's)."""
        rows = ranges.shape[0]
        n = self.n_sectors
        row, beam = np.nonzero(use)
        beta = angles[beam]
        d = ranges[row, beam]
        gamma = np.arcsin(np.minimum(r_rs[row] / np.maximum(d, 1e-9), 1.0))
        magnitude = quantised((2.0 - self._b * d * d) * (spacing / self._alpha))
        size = 2 * n + 2
        lo = np.ceil((beta - gamma) / self._alpha).astype(np.intp) + n + row * size
        hi = np.floor((beta + gamma) / self._alpha).astype(np.intp) + n + 1 + row * size
        total = rows * size
        step = np.bincount(lo, magnitude, total) - np.bincount(hi, magnitude, total)
        cover = np.cumsum(step.reshape(rows, size), axis=1)[:, : 2 * n]
        h = (cover[:, :n] + cover[:, n:]) * _QUANTUM
        return np.asarray(h, dtype=np.float64)

    def _free(  # noqa: PLR0917  # the scan, the histogram and the odometry
        self,
        obs: BatchObservation,
        h: FloatArray,
        angles: FloatArray,
        ranges: FloatArray,
        use: BoolArray,
        r_rs: FloatArray,
    ) -> BoolArray:
        """Binary histogram (hysteresis, kept per episode) and turning mask: free sectors."""
        p = self.params
        e = obs.episode
        binary = np.where(h > p.tau_high, True, np.where(h < p.tau_low, False, self._binary[e]))
        self._binary[e] = binary
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(obs.omega_max > 0, np.maximum(obs.v, 0.0) / obs.omega_max, 0.0)
        beta = angles[None, :]
        x, y = ranges * np.cos(beta), ranges * np.sin(beta)
        reach = ((r + r_rs) ** 2)[:, None]
        rr = r[:, None]
        right = use & (x * x + (y + rr) ** 2 < reach) & (beta < 0.0)
        left = use & (x * x + (y - rr) ** 2 < reach) & (beta > 0.0)
        phi_r = np.where(right, beta, -np.inf).max(axis=1)
        phi_r = np.where(right.any(axis=1), phi_r, -math.pi)
        phi_l = np.where(left, beta, np.inf).min(axis=1)
        phi_l = np.where(left.any(axis=1), phi_l, math.pi)
        return ~binary & (self._psi_lo >= phi_r[:, None]) & (self._psi_hi <= phi_l[:, None])

    def _candidates(
        self, free: BoolArray, k_t: FloatArray
    ) -> tuple[IntArray, FloatArray, FloatArray]:
        """Candidates of all rows: ``(row, value, n_valleys per row)``, rows ascending."""
        _rows, n = free.shape
        s_max = self.params.s_max
        all_free = free.all(axis=1)
        mixed = free.any(axis=1) & ~all_free
        n_valleys = np.where(all_free, 1.0, 0.0)
        m_rows = np.flatnonzero(mixed)
        start = (~free[m_rows]).argmax(axis=1)  # rotate: index 0 is blocked
        order = (np.arange(n)[None, :] + start[:, None]) % n
        f = np.take_along_axis(free[m_rows], order, axis=1)
        prev = np.zeros_like(f)
        prev[:, 1:] = f[:, :-1]
        nxt = np.zeros_like(f)
        nxt[:, :-1] = f[:, 1:]
        v_row, r_i = np.nonzero(f & ~prev)
        _, l_i = np.nonzero(f & ~nxt)
        np.add.at(n_valleys, m_rows[v_row], 1.0)
        k_r = order[v_row, r_i].astype(np.float64)
        k_l = k_r + (l_i - r_i)
        size = l_i - r_i + 1
        kt = k_t[m_rows[v_row]]
        wide = size > s_max
        c_r = signed_sector(k_r + s_max / 2.0, n)
        c_l = signed_sector(k_l - s_max / 2.0, n)
        width = (c_l - c_r) % n
        values = np.empty((v_row.shape[0], 3))
        values[:, 0] = np.where(wide, c_r, signed_sector((k_r + k_l) / 2.0, n))
        values[:, 1] = c_l
        values[:, 2] = kt
        ok = np.empty((v_row.shape[0], 3), dtype=bool)
        ok[:, 0] = True
        ok[:, 1] = wide
        ok[:, 2] = wide & ((kt - c_r) % n <= width) & ((c_l - kt) % n <= width)
        cand_row = np.repeat(m_rows[v_row], 3).reshape(-1, 3)[ok]
        cand_val = values[ok]
        free_rows = np.flatnonzero(all_free)
        cand_row = np.concatenate((cand_row, free_rows))
        cand_val = np.concatenate((cand_val, k_t[free_rows]))
        sort = np.argsort(cand_row, kind="stable")
        return cand_row[sort], cand_val[sort], n_valleys

    def command(self, observation: BatchObservation) -> BatchCommand:
        """The command of every row (see the single controller).

        With the numba backend (:mod:`fuzzynav.kernels`), its compiled twin
        :func:`fuzzynav.fast.vfh.batch_command` computes the same numbers.
        """
        return kernels.lookup("vfh.batch_command", _numpy_command)(self, observation)

    def _choose(
        self,
        obs: BatchObservation,
        h: FloatArray,
        cand_row: IntArray,
        c: FloatArray,
        k_t: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """Each row's cheapest candidate (NaN for none), with the tie rules, and the side
        of the smaller mass (:func:`side_of_less_mass`)."""
        p = self.params
        n = self.n_sectors
        previous = self._previous[obs.episode]
        cost = p.mu1 * _circular(c, k_t[cand_row], n) + p.mu2 * _circular(c, 0.0, n)
        k_prev = (previous - obs.omega * obs.dt) / self._alpha
        has_prev = ~np.isnan(previous)[cand_row]
        cost = np.where(has_prev, cost + p.mu3 * _circular(c, k_prev[cand_row], n), cost)
        side = side_of_less_mass(h, self._psi)
        best = np.full(obs.rows, math.nan)
        starts = _row_starts(cand_row)
        if starts.shape[0]:
            counts = np.diff(np.r_[starts, cost.shape[0]])
            tied = cost == np.repeat(np.minimum.reduceat(cost, starts), counts)
            turn = np.where(tied, np.abs(c), np.inf)
            tied &= np.abs(c) == np.repeat(np.minimum.reduceat(turn, starts), counts)
            first = np.flatnonzero(tied)
            first = first[_row_starts(cand_row[first])]
            best[cand_row[first]] = c[first]
            preferred = np.flatnonzero(tied & (c * side[cand_row] > 0.0))
            preferred = preferred[_row_starts(cand_row[preferred])]
            best[cand_row[preferred]] = c[preferred]
        return best, side

    def _finish(
        self,
        obs: BatchObservation,
        h: FloatArray,
        best: FloatArray,
        side: FloatArray,
        n_valleys: FloatArray,
    ) -> BatchCommand:
        """The command tracking each row's chosen direction ``best`` (NaN: none)."""
        p = self.params
        rows, n = obs.rows, self.n_sectors
        has = ~np.isnan(best)
        limit = obs.omega_max
        phi_c = np.where(has, best * self._alpha, math.nan)
        self._previous[obs.episode] = phi_c
        sector = np.where(has, np.rint(np.where(has, best, 0.0)), 0).astype(np.intp) % n
        h_c = np.where(has, h[np.arange(rows), sector], math.nan)
        with np.errstate(invalid="ignore"):
            v = p.v0 * (1.0 - np.minimum(h_c, p.h_m) / p.h_m) * np.maximum(np.cos(phi_c), 0.0)
            omega = np.minimum(np.maximum(p.k_omega * phi_c, -limit), limit)
        turn = np.where(obs.phi_g != 0.0, np.copysign(limit, obs.phi_g), side * limit)
        v = np.where(has, np.minimum(v, obs.v_max), 0.0)
        omega = np.where(has, omega, turn)
        internals = {"phi_c": phi_c, "h_c": h_c, "n_valleys": n_valleys}
        return BatchCommand(v, omega, internals)


def _numpy_command(self: BatchVectorFieldHistogram, observation: BatchObservation) -> BatchCommand:
    """:meth:`BatchVectorFieldHistogram.command` with numpy (the reference of the twin)."""
    p = self.params
    obs = observation
    r_rs = obs.robot_radius + p.safety
    angles, ranges, valid, spacing = self._scan(obs)
    use = valid & (ranges <= p.window)
    h = self._histogram(angles, ranges, use, spacing, r_rs)
    free = self._free(obs, h, angles, ranges, use, r_rs)
    k_t = obs.phi_g / self._alpha
    cand_row, c, n_valleys = self._candidates(free, k_t)
    best, side = self._choose(obs, h, cand_row, c, k_t)
    return self._finish(obs, h, best, side, n_valleys)
