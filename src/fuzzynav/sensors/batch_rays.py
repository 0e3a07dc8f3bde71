"""Ray casting for many episodes at once: the rays of every row against its own circles.

The equations are those of :mod:`fuzzynav.sensors.rays` (``t = h / (p + sqrt(p^2 - h))``,
``p = u . c``, ``h = |c|^2 - r^2``; 0 when the origin is inside a circle; ``inf`` for a
miss). Two exact culls keep the work to the (row, circle, beam) triples that can hit:

* **range**: only the (row, circle) *pairs* whose surface lies within ``reach`` of the
  robot are cast (a circle farther away cannot give a range below ``reach``);
* **angle** (:func:`batch_ray_ranges`): a circle of radius ``r`` at distance ``d > r``
  is met only by the rays within ``asin(r / d)`` of its bearing, so each pair is cast
  along the beams of that cone only (widened by ``_ANGLE_MARGIN`` rad for rounding; the
  exact formula then decides, a ray of the cone that misses still reads ``inf``). Pairs
  with the origin inside (``h <= 0``) block the whole row (0); pairs with ``d`` within
  ``1e-6`` relative of ``r`` are cast along every beam.

Every triple is computed with the same elementwise arithmetic as the dense cast
(:func:`batch_ray_ranges_dense`, the reference twin in the tests), and each row's range
of a beam is the minimum over its triples: a minimum does not depend on the order or on
terms that are ``inf``, so the angular cull returns the dense cast's values bit for bit,
and each row's ranges below ``reach`` are those of
:func:`~fuzzynav.sensors.rays.ray_circle_ranges` on that row's circles alone: the result
does not depend on the batch. The projection ``p`` is written out as
``u_x c_x + u_y c_y`` (the single path's matrix product may round it differently in the
last bit: the tests bound the difference by 1e-12 m).

With ``fuzzynav.kernels.use("numba")`` :func:`batch_ray_ranges` runs the compiled twin
``fuzzynav.fast.rays.batch_ray_ranges`` (the same triples and the same arithmetic in one
loop: equal bit for bit, tested in ``tests/fast/test_rays.py``);
:func:`batch_ray_ranges_numpy` is always the numpy path.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels

__all__ = [
    "batch_ray_ranges",
    "batch_ray_ranges_dense",
    "batch_ray_ranges_numpy",
    "beam_order",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

#: Circles with ``|c| - r <= reach + _MARGIN`` are cast [m] (rounding headroom).
_MARGIN = 1e-6
#: The cone of beams cast per circle is widened by this much on each side [rad].
_ANGLE_MARGIN = 1e-6
#: Circles with ``d <= r (1 + _NEAR)`` (origin on or next to the surface): every beam.
_NEAR = 1e-6
_TWO_PI = 2.0 * math.pi


def _pairs(
    cx: FloatArray, cy: FloatArray, radius: FloatArray, mask: BoolArray, reach: float
) -> tuple[IntArray, IntArray, FloatArray]:
    """The kept (row, column) pairs and every entry's ``h = |c|^2 - r^2``."""
    h_all = cx * cx + cy * cy - radius * radius
    keep = mask
    if math.isfinite(reach):
        keep = mask & (np.hypot(cx, cy) - radius <= reach + _MARGIN)
    pair_row, pair_col = np.nonzero(keep)
    return pair_row, pair_col, h_all


def beam_order(directions: FloatArray) -> tuple[IntArray, FloatArray]:
    """The rays sorted by angle: their indices and sorted angles [rad]."""
    beam_angle = np.arctan2(directions[:, 1], directions[:, 0])
    order = np.argsort(beam_angle, kind="stable")
    return order, beam_angle[order]


def batch_ray_ranges_dense(  # noqa: PLR0917  # the rays, the circles of every row
    directions: FloatArray,
    cx: FloatArray,
    cy: FloatArray,
    radius: FloatArray,
    mask: BoolArray,
    reach: float = math.inf,
) -> FloatArray:
    """:func:`batch_ray_ranges` without the angular cull: every kept pair on every beam.

    The reference twin (and the path of issue 12's first version): a ``(P, M)`` grid
    reduced per row with ``np.minimum.reduceat``.
    """
    rows = cx.shape[0]
    m = directions.shape[0]
    out = np.full((rows, m), np.inf)
    pair_row, pair_col, h_all = _pairs(cx, cy, radius, mask, reach)
    if pair_row.shape[0] == 0:
        return out
    px, py = cx[pair_row, pair_col][:, None], cy[pair_row, pair_col][:, None]
    h = h_all[pair_row, pair_col][:, None]
    proj = directions[:, 0] * px + directions[:, 1] * py  # (P, M)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = h / (proj + np.sqrt(proj * proj - h))
    t = np.where(t >= 0.0, t, np.inf)
    inside = h[:, 0] <= 0.0
    if inside.any():
        t[inside] = 0.0
    starts = np.flatnonzero(np.r_[True, pair_row[1:] != pair_row[:-1]])
    out[pair_row[starts]] = np.minimum.reduceat(t, starts, axis=0)
    return out


def batch_ray_ranges(  # noqa: PLR0917  # the rays, the circles of every row
    directions: FloatArray,
    cx: FloatArray,
    cy: FloatArray,
    radius: FloatArray,
    mask: BoolArray,
    reach: float = math.inf,
) -> FloatArray:
    """First-hit distance of every ray of every row [m] (module docstring).

    Args:
        directions: the rays' unit vectors in the robot frame, shape ``(M, 2)``.
        cx, cy: circle centres in each row's robot frame [m], shape ``(rows, n)``.
        radius: radii [m], ``(rows, n)``.
        mask: ``(rows, n)``, True for real circles.
        reach: circles whose surface lies beyond it are skipped [m]; ranges above
            ``reach`` may then read ``inf``.

    Returns:
        Shape ``(rows, M)``: ``inf`` for a miss, 0 from inside a circle.
    """
    impl = kernels.lookup("rays.batch_ray_ranges", batch_ray_ranges_numpy)
    return impl(directions, cx, cy, radius, mask, reach)


def batch_ray_ranges_numpy(  # noqa: PLR0917  # the rays, the circles of every row
    directions: FloatArray,
    cx: FloatArray,
    cy: FloatArray,
    radius: FloatArray,
    mask: BoolArray,
    reach: float = math.inf,
) -> FloatArray:
    """:func:`batch_ray_ranges` with numpy (the reference of the compiled twin)."""
    rows = cx.shape[0]
    m = directions.shape[0]
    out = np.full(rows * m, np.inf)
    pair_row, pair_col, h_all = _pairs(cx, cy, radius, mask, reach)
    if pair_row.shape[0] == 0 or m == 0:
        return out.reshape(rows, m)
    px, py = cx[pair_row, pair_col], cy[pair_row, pair_col]
    h, r = h_all[pair_row, pair_col], radius[pair_row, pair_col]
    inside = h <= 0.0
    # The beams sorted by angle, and each pair's cone [c - w, c + w] as index ranges into
    # them (three shifts by 2 pi cover a cone that wraps around +-pi).
    order, sorted_angle = beam_order(directions)
    d = np.hypot(px, py)
    with np.errstate(invalid="ignore", divide="ignore"):
        half = np.arcsin(np.minimum(r / d, 1.0)) + _ANGLE_MARGIN
    centre = np.arctan2(py, px)
    lo_parts, count_parts, pair_parts = [], [], []
    every = d <= r * (1.0 + _NEAR)
    for shift in (-_TWO_PI, 0.0, _TWO_PI):
        lo = np.searchsorted(sorted_angle, centre - half + shift, side="left")
        hi = np.searchsorted(sorted_angle, centre + half + shift, side="right")
        if shift == 0.0:
            lo = np.where(every, 0, lo)
            hi = np.where(every, m, hi)
        else:
            hi = np.where(every, lo, hi)
        count = np.where(inside, 0, np.maximum(hi - lo, 0))
        lo_parts.append(lo)
        count_parts.append(count)
        pair_parts.append(np.arange(pair_row.shape[0]))
    lo_all = np.concatenate(lo_parts)
    count_all = np.concatenate(count_parts)
    pair_all = np.concatenate(pair_parts)
    total = int(count_all.sum())
    if total:
        first = np.cumsum(count_all) - count_all  # each group's first triple
        group = np.repeat(np.arange(count_all.shape[0]), count_all)
        beam = order[np.arange(total) - first[group] + lo_all[group]]
        pair = pair_all[group]
        ppx, ppy, hh = px[pair], py[pair], h[pair]
        proj = directions[beam, 0] * ppx + directions[beam, 1] * ppy
        with np.errstate(invalid="ignore", divide="ignore"):
            t = hh / (proj + np.sqrt(proj * proj - hh))
        t = np.where(t >= 0.0, t, np.inf)
        np.minimum.at(out, pair_row[pair] * m + beam, t)
    out = out.reshape(rows, m)
    if inside.any():
        out[pair_row[inside]] = 0.0
    return out
