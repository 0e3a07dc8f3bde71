"""Compiled twin of the batched VFH+ (area ``vfh``): one kernel per step after the scan.

:meth:`fuzzynav.controllers.batched_vfh.BatchVectorFieldHistogram.command` computes with
numpy; :func:`batch_command` computes the same numbers, bit for bit
(``tests/fast/test_vfh.py``): the scan as before (the rays are not this area's), the
enlargement angles ``asin(r_rs / d)`` with numpy (numba's ``asin`` differs from numpy's
in the last bit on this machine), then :func:`_step` for the histogram, the binary
histogram (its hysteresis state updated in place), the turning mask, the valleys and
their candidates in the numpy path's order, the costs and the tie rules; the speed law
is the numpy path's own code (``_finish``).

The histogram's magnitudes are integer counts of ``2^-40`` (``fuzzynav.controllers.vfh``),
so every sum is exact whatever its order; every other expression keeps the numpy path's
operations in its order.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np

from fuzzynav import kernels
from fuzzynav.controllers.batched import BatchCommand, BatchObservation
from fuzzynav.controllers.vfh import _QUANTUM
from fuzzynav.fast._npmath import mod as _mod

if TYPE_CHECKING:
    from fuzzynav.controllers.batched_vfh import BatchVectorFieldHistogram

__all__ = ["batch_command", "register"]

_PI = math.pi


@numba.njit(cache=True, error_model="numpy")
def _circular(a: float, b: float, n: float) -> float:  # pragma: no cover - compiled
    """``min(|a - b| mod n, n - |a - b| mod n)``, as ``batched_vfh._circular``."""
    diff = _mod(abs(a - b), n)
    other = n - diff
    return diff if diff <= other else other


@numba.njit(cache=True, error_model="numpy")
def _signed(c: float, n: float) -> float:  # pragma: no cover - compiled
    """:func:`fuzzynav.controllers.vfh.signed_sector` of one position."""
    half = n / 2.0
    return _mod(c + half, n) - half


@numba.njit(cache=True, error_model="numpy")
def _step(  # noqa: PLR0917  # pragma: no cover - compiled
    par: np.ndarray,
    n: int,
    psi: np.ndarray,
    psi_lo: np.ndarray,
    psi_hi: np.ndarray,
    angles: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    ranges: np.ndarray,
    use: np.ndarray,
    enlarge: np.ndarray,
    r_rs: np.ndarray,
    episode: np.ndarray,
    binary_state: np.ndarray,
    previous: np.ndarray,
    ov: np.ndarray,
    ow: np.ndarray,
    dt: np.ndarray,
    omega_max: np.ndarray,
    phi_g: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """Histogram to choice (module docstring); ``binary_state`` is updated in place.

    ``par``: alpha, b, spacing / alpha, tau_low, tau_high, s_max, mu1, mu2, mu3.
    Returns ``(h (rows, n), best (rows,), side (rows,), n_valleys (rows,))``.
    """
    alpha, b, weight, tau_low, tau_high = par[0], par[1], par[2], par[3], par[4]
    s_max, mu1, mu2, mu3 = par[5], par[6], par[7], par[8]
    rows, beams = ranges.shape
    nf = float(n)
    h = np.empty((rows, n))
    best = np.full(rows, np.nan)
    side = np.empty(rows)
    n_valleys = np.zeros(rows)
    step = np.empty(2 * n + 2)
    free = np.empty(n, dtype=np.bool_)
    f = np.empty(n, dtype=np.bool_)
    cand = np.empty(3 * n + 1)
    costs = np.empty(3 * n + 1)
    for r in range(rows):
        # The primary histogram (integer counts of _QUANTUM: exact sums).
        step[:] = 0.0
        for j in range(beams):
            if use[r, j]:
                d = ranges[r, j]
                gamma = enlarge[r, j]
                magnitude = np.rint((2.0 - b * d * d) * weight / _QUANTUM)
                lo = math.ceil((angles[j] - gamma) / alpha) + n
                hi = math.floor((angles[j] + gamma) / alpha) + n + 1
                step[lo] += magnitude
                step[hi] -= magnitude
        cover = 0.0
        for k in range(2 * n):
            cover += step[k]
            step[k] = cover
        left_mass, right_mass = 0, 0
        for k in range(n):
            hk = (step[k] + step[k + n]) * _QUANTUM
            h[r, k] = hk
            units = int(np.rint(hk / _QUANTUM))
            if psi[k] > 0.0:
                left_mass += units
            elif psi[k] < 0.0 and psi[k] > -_PI:
                right_mass += units
        side[r] = 1.0 if left_mass < right_mass else -1.0
        # The binary histogram (hysteresis) and the turning mask.
        e = episode[r]
        radius = max(ov[r], 0.0) / omega_max[r] if omega_max[r] > 0 else 0.0
        spread = r_rs[r] + radius
        reach = spread * spread
        phi_r, phi_l = -np.inf, np.inf
        any_r, any_l = False, False
        for j in range(beams):
            if use[r, j]:
                beta = angles[j]
                x = ranges[r, j] * cos_a[j]
                y = ranges[r, j] * sin_a[j]
                yr, yl = y + radius, y - radius
                if x * x + yr * yr < reach and beta < 0.0:
                    any_r = True
                    phi_r = max(phi_r, beta)
                if x * x + yl * yl < reach and beta > 0.0:
                    any_l = True
                    phi_l = min(phi_l, beta)
        if not any_r:
            phi_r = -_PI
        if not any_l:
            phi_l = _PI
        n_free = 0
        first_blocked = -1
        for k in range(n):
            hk = h[r, k]
            blocked = True if hk > tau_high else (False if hk < tau_low else binary_state[e, k])
            binary_state[e, k] = blocked
            free[k] = (not blocked) and psi_lo[k] >= phi_r and psi_hi[k] <= phi_l
            if free[k]:
                n_free += 1
            elif first_blocked < 0:
                first_blocked = k
        # The candidates, in the numpy path's order.
        k_t = phi_g[r] / alpha
        count = 0
        if n_free == n:
            n_valleys[r] = 1.0
            cand[0] = k_t
            count = 1
        elif n_free:
            start = first_blocked
            for j in range(n):
                f[j] = free[(j + start) % n]
            j = 0
            while j < n:
                if not f[j]:
                    j += 1
                    continue
                r_i = j
                while j + 1 < n and f[j + 1]:
                    j += 1
                l_i = j
                j += 1
                n_valleys[r] += 1.0
                k_r = float((r_i + start) % n)
                k_l = k_r + (l_i - r_i)
                size = l_i - r_i + 1
                wide = size > s_max
                c_r = _signed(k_r + s_max / 2.0, nf)
                c_l = _signed(k_l - s_max / 2.0, nf)
                width = _mod(c_l - c_r, nf)
                cand[count] = c_r if wide else _signed((k_r + k_l) / 2.0, nf)
                count += 1
                if wide:
                    cand[count] = c_l
                    count += 1
                    if _mod(k_t - c_r, nf) <= width and _mod(c_l - k_t, nf) <= width:
                        cand[count] = k_t
                        count += 1
        if count == 0:
            continue
        # The cheapest, ties to the smallest |c|, then the side of less mass, then first.
        has_prev = not math.isnan(previous[e])
        k_prev = (previous[e] - ow[r] * dt[r]) / alpha
        low = np.inf
        for i in range(count):
            c = cand[i]
            cost = mu1 * _circular(c, k_t, nf) + mu2 * _circular(c, 0.0, nf)
            if has_prev:
                cost = cost + mu3 * _circular(c, k_prev, nf)
            costs[i] = cost
            low = min(low, cost)
        turn = np.inf
        for i in range(count):
            if costs[i] == low:
                turn = min(turn, abs(cand[i]))
        chosen = math.nan
        for i in range(count):
            c = cand[i]
            if costs[i] == low and abs(c) == turn:
                if math.isnan(chosen):
                    chosen = c
                if c * side[r] > 0.0:
                    chosen = c
                    break
        best[r] = chosen
    return h, best, side, n_valleys


def batch_command(
    controller: BatchVectorFieldHistogram, observation: BatchObservation
) -> BatchCommand:
    """The compiled twin of ``BatchVectorFieldHistogram.command`` (module docstring)."""
    p, obs = controller.params, observation
    r_rs = obs.robot_radius + p.safety
    angles, ranges, valid, spacing = controller._scan(obs)
    ranges = np.ascontiguousarray(ranges, dtype=np.float64)
    use = np.ascontiguousarray(valid & (ranges <= p.window))
    enlarge = np.arcsin(np.minimum(r_rs[:, None] / np.maximum(ranges, 1e-9), 1.0))
    alpha = controller._alpha
    weights = (p.tau_low, p.tau_high, p.s_max, p.mu1, p.mu2, p.mu3)
    par = np.array([alpha, controller._b, spacing / alpha, *weights])
    angles = np.ascontiguousarray(angles, dtype=np.float64)
    h, best, side, n_valleys = _step(
        par,
        controller.n_sectors,
        controller._psi,
        controller._psi_lo,
        controller._psi_hi,
        angles,
        np.cos(angles),
        np.sin(angles),
        ranges,
        use,
        enlarge,
        r_rs,
        obs.episode.astype(np.int64, copy=False),
        controller._binary,
        controller._previous,
        obs.v,
        obs.omega,
        obs.dt,
        obs.omega_max,
        obs.phi_g,
    )
    return controller._finish(obs, h, best, side, n_valleys)


def register() -> None:
    """Install the twin of ``BatchVectorFieldHistogram.command``."""
    kernels.register("vfh.batch_command", batch_command)
