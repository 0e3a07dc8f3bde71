"""VFH+: the enhanced vector field histogram (Ulrich & Borenstein 1998), from range readings.

Everything is in the robot frame (bearings ``> 0`` to the left, heading 0). Each control
step, from the observation's scan (``Observation.scan``; with oracle perception, which has
none, a noiseless 181-beam lidar scan is synthesised from the obstacle list, so ``vfh``
runs with every perception):

1. **Primary polar histogram** over ``n = round(2 pi / alpha)`` sectors, sector ``k``
   centred at ``psi_k = wrap(k alpha)``. Every return ``j`` (bearing ``beta_j``, range
   ``d_j <= d_max``) is an active cell of certainty 1, of magnitude
   ``m_j = a - b d_j^2`` with ``a - b d_max^2 = 1`` and ``a = 2`` (paper eq. 2: ``c^2 (a -
   b d^2)``), enlarged by ``gamma_j = asin(min(r_rs / d_j, 1))``, ``r_rs = r_robot +
   safety`` (eq. 3-4)::

       H^p_k = sum_j w m_j [ |wrap(psi_k - beta_j)| <= gamma_j ],    w = Delta / alpha

   The paper sums the cells of a certainty grid; a scan has one reading per beam of
   spacing ``Delta``, so each return is weighted by ``w``, its share of a sector: the
   thresholds then do not depend on the number of beams. Each ``w m_j`` is rounded to a
   multiple of ``2^-40`` (at most ``5e-13`` off), so every sum is exact, whatever the
   order of its terms: the mirrored scan gives the mirrored histogram to the bit.
2. **Binary histogram** with hysteresis (eq. 7): ``H^b_k = 1`` if ``H^p_k > tau_high``,
   ``0`` if ``H^p_k < tau_low``, else its previous value.
3. **Masked histogram** (eq. 8-10): the robot turns on circles of radius ``r = v /
   omega_max`` (``v`` the current speed) centred at ``(0, -r)`` (right) and ``(0, r)``
   (left). A return at ``(x_j, y_j)`` blocks the right side when ``x_j^2 + (y_j + r)^2 <
   (r + r_rs)^2`` (the left side likewise); ``phi_r`` is the largest bearing ``< 0`` of a
   right-blocking return (``-pi`` if none), ``phi_l`` the smallest ``> 0`` of a left-blocking
   one (``pi``). ``H^m_k = 0`` iff ``H^b_k = 0`` and ``phi_r <= psi_k <= phi_l``. Sectors
   are numbered ``-n/2 <= k < n/2`` (``psi_k = k alpha``, exactly odd in ``k``); the sector
   straight behind (``k = -n/2``, ``n`` even) lies on both sides: it is free only when
   neither side is blocked (``phi_r = -pi`` and ``phi_l = pi``).
4. **Valleys**: runs of free sectors (``H^m = 0``). In a valley of ``s`` sectors from its
   right border ``k_r`` to its left border ``k_l``, the candidate directions are
   (section 3.4) ``k_r + s_max / 2`` and ``k_l - s_max / 2`` and the target sector ``k_t``
   when it lies between them, if ``s > s_max`` (a wide valley); else the middle
   ``(k_r + k_l) / 2``.
5. **Cost** (eq. 11), ``Delta(c1, c2) = min(|c1 - c2|, n - |c1 - c2|)`` in sectors::

       g(c) = mu1 Delta(c, k_t) + mu2 Delta(c, 0) + mu3 Delta(c, k_prev)

   with the paper's weights for a goal-oriented robot ``mu1 = 5, mu2 = 2, mu3 = 2``
   (``mu1 > mu2 + mu3``); ``k_prev`` is the previous direction moved into the current
   frame by the heading change ``omega dt`` (odometry). The cheapest candidate wins.
6. **Ties** of cost are broken so that the mirrored world gives the mirrored choice: the
   candidate nearest the heading (smallest ``|c|``), then the one on the side of the
   smaller histogram mass (the sum of ``H^p`` over the sectors of that side,
   ``0 < psi_k < pi`` or ``-pi < psi_k < 0``: away from the obstacles). Only when the
   two masses are equal, as in a world symmetric about the heading (an obstacle exactly on
   the start-goal line), does the right one (``c < 0``) win: the one rule that is not
   mirror-symmetric. Such ties are common, not rare: at the start the goal is dead ahead,
   no previous direction exists, and ``c`` and ``-c`` cost the same whenever both are
   candidates. All candidates are computed in signed sectors (``-n/2 <= c < n/2``), where
   ``c -> -c`` is exact.

The command tracks the chosen direction ``phi_c`` (VFH's speed law, section 2 of
Borenstein & Koren 1991, with a turn slow-down)::

    omega = clip(k_omega phi_c, -omega_max, omega_max)
    v     = v0 (1 - min(H^p_c, h_m) / h_m) max(cos phi_c, 0)

With no candidate (every sector blocked) the robot stops and turns towards the goal at
``omega_max`` (with the goal dead ahead: to the side of the smaller mass, else right).
``internals``: ``phi_c``, ``h_c`` (``H^p`` at ``phi_c``), ``n_valleys``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fuzzynav.controllers.base import Observation
from fuzzynav.controllers.params import (
    ControllerParameterError,
    build_params,
    number,
    parameter_error,
)
from fuzzynav.limits import HISTOGRAM_SECTORS, LimitError
from fuzzynav.robot.types import Command
from fuzzynav.sensors.lidar import LIDAR
from fuzzynav.sensors.scan import Scan

if TYPE_CHECKING:
    from fuzzynav.controllers.batched_vfh import BatchVectorFieldHistogram

__all__ = [
    "VFHParams",
    "VectorFieldHistogram",
    "sector_bounds",
    "side_of_less_mass",
    "signed_sector",
    "synthetic_scan",
]

FloatArray = NDArray[np.float64]
_TWO_PI = 2.0 * math.pi
#: Histogram magnitudes are counted in units of this [-]: integers, so sums are exact.
_QUANTUM = 2.0**-40


@dataclass(frozen=True, slots=True)
class VFHParams:
    """Parameters of :class:`VectorFieldHistogram` (paper values where the paper has one)."""

    v0: float = number(0.3, "m/s", "cruise speed", minimum=0.0)
    sector: float = number(
        math.radians(5.0),
        "rad",
        "sector width alpha (paper: 5 deg)",
        strict_minimum=True,
        minimum=0.0,
    )
    window: float = number(
        2.0,
        "m",
        "active window d_max: returns beyond are ignored",
        strict_minimum=True,
        minimum=0.0,
    )
    safety: float = number(0.1, "m", "safety distance added to the robot radius", minimum=0.0)
    tau_low: float = number(1.0, "-", "binary histogram: free below this", minimum=0.0)
    tau_high: float = number(2.0, "-", "binary histogram: blocked above this", minimum=0.0)
    s_max: float = number(16.0, "sectors", "wide-valley width (paper: 16)", minimum=1.0)
    mu1: float = number(5.0, "-", "cost weight of the target direction (paper: 5)", minimum=0.0)
    mu2: float = number(2.0, "-", "cost weight of the current heading (paper: 2)", minimum=0.0)
    mu3: float = number(2.0, "-", "cost weight of the previous direction (paper: 2)", minimum=0.0)
    k_omega: float = number(3.0, "1/s", "heading gain: omega = k_omega phi_c", minimum=0.0)
    h_m: float = number(
        6.0, "-", "speed law: v = 0 at this histogram density", strict_minimum=True, minimum=0.0
    )


def _check_sectors(sector: float) -> None:
    """``2 pi / sector`` sectors within :data:`fuzzynav.limits.HISTOGRAM_SECTORS`."""
    try:
        HISTOGRAM_SECTORS.check(_TWO_PI / sector, "sector", how="2 pi / sector")
    except LimitError as exc:
        raise parameter_error("vfh", "sector", str(exc).partition(": ")[2]) from None


def synthetic_scan(observation: Observation) -> Scan:
    """A noiseless lidar scan (181 beams, 4 m) of the observation's obstacle circles.

    The circles are those of the observation (centre at ``(d cos phi, d sin phi)``, radius
    ``obstacle_radius``, not inflated), so oracle perception gives ``vfh`` the scan a
    perfect lidar would.
    """
    d = observation.obstacle_distance
    phi = observation.obstacle_bearing
    centres = np.column_stack((d * np.cos(phi), d * np.sin(phi)))
    return LIDAR.exact_scan(centres, np.asarray(observation.obstacle_radius, dtype=np.float64))


def _circular_distance(a: FloatArray | float, b: float, n: int) -> FloatArray:
    diff = np.abs(np.asarray(a, dtype=np.float64) - b) % n
    return np.asarray(np.minimum(diff, n - diff), dtype=np.float64)


def signed_sector(c: FloatArray | float, n: int) -> FloatArray:
    """Sector positions (integers or halves, any range) as ``-n/2 <= c < n/2`` (exact)."""
    half = n / 2.0
    return np.asarray((np.asarray(c, dtype=np.float64) + half) % n - half, dtype=np.float64)


def sector_bounds(n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(psi, psi_lo, psi_hi)`` of sectors ``0 .. n-1`` (index ``k`` is signed sector
    ``k`` or ``k - n``): their directions, exactly odd under ``k -> n - k``; a sector is
    unmasked when ``phi_r <= psi_lo`` and ``psi_hi <= phi_l`` (the sector behind, ``k =
    n/2`` for even ``n``, has ``psi_lo = -pi`` and ``psi_hi = pi``: it lies on both sides).
    """
    alpha = _TWO_PI / n
    psi = signed_sector(np.arange(n, dtype=np.float64), n) * alpha
    behind = np.arange(n) * 2 == n
    psi_lo = np.where(behind, -math.pi, psi)
    psi_hi = np.where(behind, math.pi, psi)
    return np.asarray(np.where(behind, -math.pi, psi)), psi_lo, psi_hi


def side_of_less_mass(h: FloatArray, psi: FloatArray) -> FloatArray:
    """``+1`` (left) or ``-1`` (right): the side of the smaller ``H^p`` mass, per row of
    ``(rows, n)`` (``-1`` on equal masses, the only case that is not mirror-symmetric).
    The histogram's values are multiples of ``2^-40``: the masses are exact integers.
    """
    units = np.rint(np.asarray(h) / _QUANTUM).astype(np.int64)
    left = np.where(psi > 0.0, units, 0).sum(axis=-1)
    right = np.where((psi < 0.0) & (psi > -math.pi), units, 0).sum(axis=-1)
    return np.asarray(np.where(left < right, 1.0, -1.0))


def quantised(magnitude: FloatArray) -> FloatArray:
    """Magnitudes as integer counts of :data:`_QUANTUM` (floats holding integers)."""
    return np.asarray(np.rint(magnitude / _QUANTUM), dtype=np.float64)


class VectorFieldHistogram:
    """VFH+ (Ulrich & Borenstein 1998) on range readings; see the module docstring.

    Args:
        **params: any of :class:`VFHParams`.

    Raises:
        FuzzynavError: an unknown parameter, a wrong type or range, ``tau_low > tau_high``.
    """

    name = "vfh"
    summary = "VFH+ polar-histogram avoidance from range readings (Ulrich & Borenstein 1998)"
    Params = VFHParams

    def __init__(self, **params: object) -> None:
        self.params = build_params(VFHParams, self.name, params)
        p = self.params
        if p.tau_low > p.tau_high:
            raise ControllerParameterError(
                f"controller 'vfh': parameter tau_low: expected a number <= tau_high "
                f"({p.tau_high:g}), got {p.tau_low:g}"
            )
        _check_sectors(p.sector)
        self.n_sectors = max(3, round(_TWO_PI / p.sector))
        self._alpha = _TWO_PI / self.n_sectors
        self._psi, self._psi_lo, self._psi_hi = sector_bounds(self.n_sectors)
        self._b = 1.0 / (p.window * p.window)  # a = 2, a - b d_max^2 = 1
        self._binary = np.zeros(self.n_sectors, dtype=bool)
        self._previous: float | None = None

    def reset(self) -> None:
        """Forget the binary histogram and the previous direction."""
        self._binary = np.zeros(self.n_sectors, dtype=bool)
        self._previous = None

    def batch(self) -> BatchVectorFieldHistogram:
        """The batched twin (:func:`fuzzynav.controllers.batched.batch_controller` uses it)."""
        from fuzzynav.controllers.batched_vfh import BatchVectorFieldHistogram  # noqa: PLC0415

        return BatchVectorFieldHistogram(self)

    def histogram(
        self, scan: Scan, robot_radius: float
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The primary polar histogram ``H^p`` (shape ``(n_sectors,)``) and the used returns.

        Returns:
            ``(H^p, beta, d)``: the histogram and the bearings [rad] and ranges [m] of the
            returns inside the active window.
        """
        p = self.params
        use = scan.valid & (scan.ranges <= p.window)
        beta = scan.angles[use]
        d = scan.ranges[use]
        r_rs = robot_radius + p.safety
        gamma = np.arcsin(np.minimum(r_rs / np.maximum(d, 1e-9), 1.0))
        magnitude = quantised((2.0 - self._b * d * d) * (scan.spacing / self._alpha))
        # Return j covers the sectors k with |wrap(k alpha - beta_j)| <= gamma_j, i.e. the
        # integers of [(beta_j - gamma_j)/alpha, (beta_j + gamma_j)/alpha] modulo n (an
        # interval shorter than pi: beta in [-pi, pi), gamma <= pi/2). Add each magnitude
        # over its interval with a difference array on [0, 2n) (shifted by n, so every
        # index is >= 0), then fold the two halves: O(n + returns), not O(n * returns).
        # The magnitudes are integers below 2^53 (counts of _QUANTUM): every sum is exact.
        n = self.n_sectors
        lo = np.ceil((beta - gamma) / self._alpha).astype(np.intp) + n
        hi = np.floor((beta + gamma) / self._alpha).astype(np.intp) + n + 1
        size = 2 * n + 2
        step = np.bincount(lo, magnitude, size) - np.bincount(hi, magnitude, size)
        cover = np.cumsum(step)[: 2 * n]
        h = (cover[:n] + cover[n:]) * _QUANTUM
        return np.asarray(h, dtype=np.float64), beta, d

    def update_binary(self, h: FloatArray) -> NDArray[np.bool_]:
        """Step 2: the binary histogram from ``H^p`` with hysteresis (the state it keeps)."""
        p = self.params
        binary = np.where(h > p.tau_high, True, np.where(h < p.tau_low, False, self._binary))
        self._binary = binary
        return binary

    def _masked(
        self, h: FloatArray, beta: FloatArray, d: FloatArray, obs: Observation
    ) -> FloatArray:
        """Binary histogram with hysteresis (kept as state), then the turning mask."""
        p = self.params
        binary = self.update_binary(h)
        r = max(obs.v, 0.0) / obs.omega_max if obs.omega_max > 0 else 0.0
        r_rs = obs.robot_radius + p.safety
        x, y = d * np.cos(beta), d * np.sin(beta)
        reach = (r + r_rs) ** 2
        right = (x * x + (y + r) ** 2 < reach) & (beta < 0.0)
        left = (x * x + (y - r) ** 2 < reach) & (beta > 0.0)
        phi_r = float(beta[right].max()) if right.any() else -math.pi
        phi_l = float(beta[left].min()) if left.any() else math.pi
        free = ~binary & (self._psi_lo >= phi_r) & (self._psi_hi <= phi_l)
        return np.asarray(~free, dtype=np.float64)

    def _candidates(self, masked: FloatArray, k_t: float) -> tuple[list[float], int]:
        """Candidate directions (signed sectors, may be halves or ``k_t``) and the number of
        valleys; ``k_t`` is the signed target sector."""
        n = self.n_sectors
        free = masked == 0.0
        if free.all():
            return [k_t], 1
        if not free.any():
            return [], 0
        start = int(np.flatnonzero(~free)[0])  # rotate so that index 0 is blocked
        order = (np.arange(n) + start) % n
        f = free[order]
        edges = np.diff(f.astype(np.int8), append=np.int8(0))
        rights = np.flatnonzero(np.diff(f.astype(np.int8), prepend=np.int8(0)) == 1)
        lefts = np.flatnonzero(edges == -1)
        s_max = self.params.s_max
        out: list[float] = []
        for r_i, l_i in zip(rights.tolist(), lefts.tolist(), strict=True):
            k_r, k_l = float(order[r_i]), float(order[r_i]) + (l_i - r_i)
            size = l_i - r_i + 1
            if size > s_max:
                c_r = float(signed_sector(k_r + s_max / 2.0, n))
                c_l = float(signed_sector(k_l - s_max / 2.0, n))
                out += [c_r, c_l]
                width = (c_l - c_r) % n
                if (k_t - c_r) % n <= width and (c_l - k_t) % n <= width:
                    out.append(k_t)
            else:
                out.append(float(signed_sector((k_r + k_l) / 2.0, n)))
        return out, len(rights)

    def command(self, observation: Observation) -> Command:
        """The command for one control period (see the module docstring)."""
        p = self.params
        obs = observation
        scan = obs.scan if obs.scan is not None else synthetic_scan(obs)
        h, beta, d = self.histogram(scan, obs.robot_radius)
        masked = self._masked(h, beta, d, obs)
        n = self.n_sectors
        k_t = obs.phi_g / self._alpha
        candidates, n_valleys = self._candidates(masked, k_t)
        limit = obs.omega_max
        if not candidates:
            self._previous = None
            side = math.copysign(1.0, obs.phi_g) if obs.phi_g else self._side(h)
            return Command(
                0.0, side * limit, {"phi_c": math.nan, "h_c": math.nan, "n_valleys": 0.0}
            )
        c = np.asarray(candidates)
        cost = p.mu1 * _circular_distance(c, k_t, n) + p.mu2 * _circular_distance(c, 0.0, n)
        if self._previous is not None:
            k_prev = (self._previous - obs.omega * obs.dt) / self._alpha
            cost = cost + p.mu3 * _circular_distance(c, k_prev, n)
        tied = cost == cost.min()
        tied &= np.abs(c) == np.abs(c[tied]).min()
        if np.count_nonzero(tied) > 1:
            preferred = tied & (c * self._side(h) > 0.0)
            tied = preferred if preferred.any() else tied
        best = float(c[int(tied.argmax())])
        phi_c = best * self._alpha
        self._previous = phi_c
        h_c = float(h[round(best) % n])
        v = p.v0 * (1.0 - min(h_c, p.h_m) / p.h_m) * max(math.cos(phi_c), 0.0)
        omega = min(max(p.k_omega * phi_c, -limit), limit)
        internals = {"phi_c": phi_c, "h_c": h_c, "n_valleys": float(n_valleys)}
        return Command(min(v, obs.v_max), omega, internals)

    def _side(self, h: FloatArray) -> float:
        """The tie-breaking side: ``+1`` left or ``-1`` right (:func:`side_of_less_mass`)."""
        return float(side_of_less_mass(h, self._psi))
