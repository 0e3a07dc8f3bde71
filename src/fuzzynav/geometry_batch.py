"""Walls, polygons and maps of many worlds at once: the batched twin of :class:`Shapes`.

:class:`ShapesBatch` holds the :class:`~fuzzynav.geometry.Shapes` of ``rows`` worlds (one
per row of a batched simulation, ``None`` for a world without shapes) as flat arrays: every
row's wall segments one after the other, its polygon edges, its map's boundary runs and its
perception groups, each entry tagged with its row. It answers, for one point per row, the
three questions :class:`Shapes` answers for one point:

* :meth:`ShapesBatch.min_signed_distance`: the smallest signed distance of each row's
  shapes (what the simulator's clearance and collision read);
* :meth:`ShapesBatch.perceive`: oracle perception of every group (each wall, polygon and
  map component) of every row;
* :meth:`ShapesBatch.cast`: ray casting, each row's rays against its own shapes.

Every value is computed with the single path's elementwise arithmetic (the same
expressions in the same order, on the same operands; only the broadcasting differs), and
the reductions over a row's segments are minima, maxima and counts, which do not depend on
how the segments are grouped: the results equal :class:`Shapes`' bit for bit (the tests
check exact equality). A map's ray casting is the exact cell traversal of
:meth:`Shapes.cast`, run per row that has a map (vectorised over that row's rays); its
signed distance and perception are flat like the rest.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynav.geometry import SEEN_RANGE, Shapes, subtended

__all__ = ["ShapesBatch"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi


def _wrap(a: FloatArray) -> FloatArray:
    return np.asarray((a + _PI) % _TWO_PI - _PI, dtype=np.float64)


def _cat(parts: Sequence[NDArray[Any]], shape: tuple[int, ...], dtype: type = np.float64) -> Any:
    return np.concatenate(parts) if parts else np.zeros(shape, dtype=dtype)


def _seg_distance(
    px: FloatArray, py: FloatArray, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`fuzzynav.geometry.segment_distance` with one point per segment (``(k,)``)."""
    ex = b[:, 0] - a[:, 0]
    ey = b[:, 1] - a[:, 1]
    length2 = ex * ex + ey * ey
    wx = px - a[:, 0]
    wy = py - a[:, 1]
    s = np.clip((wx * ex + wy * ey) / np.where(length2 > 0.0, length2, 1.0), 0.0, 1.0)
    qx = a[:, 0] + s * ex
    qy = a[:, 1] + s * ey
    return np.hypot(px - qx, py - qy), qx, qy


def _ray_segments(  # noqa: PLR0917  # the origins, the rays, the segments
    ox: FloatArray, oy: FloatArray, ux: FloatArray, uy: FloatArray, a: FloatArray, b: FloatArray
) -> FloatArray:
    """``t`` of the rays ``(k, m)`` from ``(ox, oy)`` ``(k,)`` against segment ``k``; inf misses."""
    ex = (b[:, 0] - a[:, 0])[:, None]
    ey = (b[:, 1] - a[:, 1])[:, None]
    wx = (a[:, 0] - ox)[:, None]
    wy = (a[:, 1] - oy)[:, None]
    denom = ux * ey - uy * ex
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = (wx * ey - wy * ex) / denom
        s = (wx * uy - wy * ux) / denom
    hit = (denom != 0.0) & (t >= 0.0) & (s >= 0.0) & (s <= 1.0)
    return np.where(hit, t, np.inf)


def _ray_circles(  # noqa: PLR0917  # the origins, the rays, the circles
    ox: FloatArray, oy: FloatArray, ux: FloatArray, uy: FloatArray, c: FloatArray, r: FloatArray
) -> FloatArray:
    """``t`` of the rays ``(k, m)`` against circle ``k`` from outside; inf for a miss."""
    cx = (c[:, 0] - ox)[:, None]
    cy = (c[:, 1] - oy)[:, None]
    proj = ux * cx + uy * cy
    h = cx * cx + cy * cy - (r * r)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = h / (proj + np.sqrt(proj * proj - h))
    return np.where(t >= 0.0, t, np.inf)


Blocks = tuple[IntArray, IntArray]


def _blocks(row: IntArray) -> Blocks:
    """For entries sorted by row: the rows that have entries and where each one starts."""
    if row.shape[0] == 0:
        return row, row
    change = np.empty(row.shape[0], dtype=bool)
    change[0] = True
    np.not_equal(row[1:], row[:-1], out=change[1:])
    first = np.flatnonzero(change)
    return row[first], first


def _row_min(values: FloatArray, blocks: Blocks, rows: int) -> FloatArray:
    """Minimum of entries (sorted by row) per row, along axis 0; ``inf`` for a row without."""
    out = np.full((rows, *values.shape[1:]), np.inf)
    has, first = blocks
    if has.shape[0]:
        out[has] = np.minimum.reduceat(values, first, axis=0)
    return out


def _row_any(values: BoolArray, row: IntArray, rows: int) -> BoolArray:
    out = np.zeros(rows, dtype=bool)
    out[row[values]] = True
    return out


class ShapesBatch:
    """The shapes of ``rows`` worlds as flat arrays (see the module docstring).

    Args:
        shapes: one :class:`Shapes` (or ``None``) per row.
    """

    def __init__(self, shapes: Sequence[Shapes | None]) -> None:
        self.shapes = list(shapes)
        self.rows = len(self.shapes)
        wall: dict[str, list[NDArray[Any]]] = {"a": [], "b": [], "h": [], "row": []}
        edge: dict[str, list[NDArray[Any]]] = {"a": [], "b": [], "row": []}
        poly_starts: list[IntArray] = []
        poly_row: list[IntArray] = []
        grid: dict[str, list[NDArray[Any]]] = {"a": [], "b": [], "row": []}
        group: dict[str, list[NDArray[Any]]] = {"a": [], "b": [], "row": [], "id": []}
        group_starts: list[IntArray] = []
        group_half: list[FloatArray] = []
        group_row: list[IntArray] = []
        group_local: list[IntArray] = []
        n_edges = n_segments = n_groups = 0
        self.map_rows: list[int] = []
        for j, s in enumerate(self.shapes):
            if s is None:
                continue
            k = s.wall_a.shape[0]
            wall["a"].append(s.wall_a)
            wall["b"].append(s.wall_b)
            wall["h"].append(s.wall_half)
            wall["row"].append(np.full(k, j, dtype=np.intp))
            e = s.poly_a.shape[0]
            edge["a"].append(s.poly_a)
            edge["b"].append(s.poly_b)
            edge["row"].append(np.full(e, j, dtype=np.intp))
            poly_starts.append(s.poly_starts + n_edges)
            poly_row.append(np.full(s.poly_starts.shape[0], j, dtype=np.intp))
            n_edges += e
            if s.grid is not None:
                grid["a"].append(s.grid_a)
                grid["b"].append(s.grid_b)
                grid["row"].append(np.full(s.grid_a.shape[0], j, dtype=np.intp))
                if s.occupied.size:
                    self.map_rows.append(j)
            g = s.n_groups
            sg = s.group_a.shape[0]
            group["a"].append(s.group_a)
            group["b"].append(s.group_b)
            group["row"].append(np.full(sg, j, dtype=np.intp))
            group["id"].append(s.group_id + n_groups)
            group_starts.append(s.group_starts + n_segments)
            group_half.append(s.group_half_of)
            group_row.append(np.full(g, j, dtype=np.intp))
            group_local.append(np.arange(g, dtype=np.intp))
            n_segments += sg
            n_groups += g
        ints = np.intp
        self.wall_a = _cat(wall["a"], (0, 2))
        self.wall_b = _cat(wall["b"], (0, 2))
        self.wall_half = _cat(wall["h"], (0,))
        self.wall_row = _cat(wall["row"], (0,), ints)
        self.poly_a = _cat(edge["a"], (0, 2))
        self.poly_b = _cat(edge["b"], (0, 2))
        self.edge_row = _cat(edge["row"], (0,), ints)
        self.poly_starts = _cat(poly_starts, (0,), ints)
        self.poly_row = _cat(poly_row, (0,), ints)
        self.grid_a = _cat(grid["a"], (0, 2))
        self.grid_b = _cat(grid["b"], (0, 2))
        self.grid_row = _cat(grid["row"], (0,), ints)
        self.group_a = _cat(group["a"], (0, 2))
        self.group_b = _cat(group["b"], (0, 2))
        self.segment_row = _cat(group["row"], (0,), ints)
        self.group_id = _cat(group["id"], (0,), ints)
        self.group_starts = _cat(group_starts, (0,), ints)
        self.group_half = _cat(group_half, (0,))
        self.group_row = _cat(group_row, (0,), ints)
        self.group_local = _cat(group_local, (0,), ints)
        self.n_groups = np.bincount(self.group_row, minlength=self.rows).astype(np.intp)
        self._wall_blocks = _blocks(self.wall_row)
        self._poly_blocks = _blocks(self.poly_row)
        self._edge_blocks = _blocks(self.edge_row)
        self._grid_blocks = _blocks(self.grid_row)
        self._thick()
        self._maps()

    def _thick(self) -> None:
        """A thick wall's two sides (the segment offset by ``+-h``), as :meth:`Shapes.cast`."""
        thick = self.wall_half > 0.0
        self.thick = thick
        at, bt, ht = self.wall_a[thick], self.wall_b[thick], self.wall_half[thick]
        e = bt - at
        length = np.hypot(e[:, 0], e[:, 1])
        normal = np.column_stack((-e[:, 1], e[:, 0])) / np.where(length > 0.0, length, 1.0)[:, None]
        off = normal * ht[:, None]
        self.thick_a, self.thick_b, self.thick_half = at, bt, ht
        self.thick_sides = (at + off, bt + off, at - off, bt - off)
        self.thick_long = (length > 0.0)[:, None]
        self._thick_blocks = _blocks(self.wall_row[thick])

    def _maps(self) -> None:
        """Every row's occupancy grid in one flat array (for :meth:`_occupied_at`)."""
        rows = self.rows
        self.map_offset = np.zeros(rows, dtype=np.intp)
        self.map_cols = np.zeros(rows, dtype=np.intp)
        self.map_rows_n = np.zeros(rows, dtype=np.intp)
        self.map_x0 = np.zeros(rows)
        self.map_y0 = np.zeros(rows)
        self.map_res = np.ones(rows)
        self.has_map = np.zeros(rows, dtype=bool)
        cells: list[BoolArray] = []
        offset = 0
        for j, s in enumerate(self.shapes):
            if s is None or s.grid is None:
                continue
            self.has_map[j] = True
            r, c = s.occupied.shape
            self.map_offset[j] = offset
            self.map_rows_n[j], self.map_cols[j] = r, c
            self.map_x0[j], self.map_y0[j] = s.origin
            self.map_res[j] = s.res
            cells.append(s.occupied.ravel())
            offset += r * c
        self.map_cells = np.concatenate(cells) if cells else np.zeros(0, dtype=bool)

    def subset(self, keep: IntArray | BoolArray) -> ShapesBatch:
        """The shapes of the rows ``keep`` (an index or boolean array)."""
        idx = np.arange(self.rows)[keep]
        return ShapesBatch([self.shapes[i] for i in idx.tolist()])

    # --- signed distance -------------------------------------------------------------

    def _occupied_at(self, px: FloatArray, py: FloatArray) -> BoolArray:
        """:meth:`Shapes.occupied_at` of each row's map at its point (False without a map)."""
        res = self.map_res
        i = np.floor((px - self.map_x0) / res)
        j = np.floor((py - self.map_y0) / res)
        cols, rows = self.map_cols, self.map_rows_n
        ok = self.has_map & (i >= 0) & (i < cols) & (j >= 0) & (j < rows)
        ii = np.where(ok, i, 0).astype(np.intp)
        jj = np.where(ok, j, 0).astype(np.intp)
        flat = np.where(ok, self.map_offset + jj * cols + ii, 0)
        if self.map_cells.shape[0] == 0:
            return np.zeros(px.shape, dtype=bool)
        return np.asarray(ok & self.map_cells[flat])

    def min_signed_distance(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """``min`` of :meth:`Shapes.signed_distance` per row at ``(x, y)`` ``(rows,)``.

        ``inf`` for a row without shapes (or whose shapes have no entries).
        """
        rows = self.rows
        best = np.full(rows, np.inf)
        if self.wall_row.shape[0]:
            r = self.wall_row
            d, _, _ = _seg_distance(x[r], y[r], self.wall_a, self.wall_b)
            np.minimum(best, _row_min(d - self.wall_half, self._wall_blocks, rows), out=best)
        if self.poly_row.shape[0]:
            np.minimum(
                best, _row_min(self._polygon_signed(x, y), self._poly_blocks, rows), out=best
            )
        if self.has_map.any():
            near = np.full(rows, np.inf)
            if self.grid_row.shape[0]:
                r = self.grid_row
                d, _, _ = _seg_distance(x[r], y[r], self.grid_a, self.grid_b)
                near = _row_min(d, self._grid_blocks, rows)
            signed = np.where(self._occupied_at(x, y), -near, near)
            np.minimum(best, np.where(self.has_map, signed, np.inf), out=best)
        return best

    def _inside_polygons(self, x: FloatArray, y: FloatArray) -> BoolArray:
        """:meth:`Shapes.inside_polygons` of each row's point, one entry per polygon."""
        a, b = self.poly_a, self.poly_b
        r = self.edge_row
        px, py = x[r], y[r]
        ay, by = a[:, 1], b[:, 1]
        straddle = (ay > py) != (by > py)
        dy = np.where(by != ay, by - ay, 1.0)
        x_cross = a[:, 0] + (py - ay) * (b[:, 0] - a[:, 0]) / dy
        crossing = (straddle & (px < x_cross)).astype(np.intp)
        counts = np.add.reduceat(crossing, self.poly_starts)
        return np.asarray(counts % 2 == 1)

    def _polygon_signed(self, x: FloatArray, y: FloatArray) -> FloatArray:
        r = self.edge_row
        d, _, _ = _seg_distance(x[r], y[r], self.poly_a, self.poly_b)
        near = np.minimum.reduceat(d, self.poly_starts)
        return np.asarray(np.where(self._inside_polygons(x, y), -near, near))

    # --- ray casting -----------------------------------------------------------------

    def cast(
        self, x: FloatArray, y: FloatArray, ux: FloatArray, uy: FloatArray, max_range: float
    ) -> FloatArray:
        """:meth:`Shapes.cast` of every row: rays ``(ux, uy)`` ``(rows, m)`` from ``(x, y)``.

        Returns:
            ``(rows, m)`` [m]: ``inf`` for a miss (and for a row without shapes), 0 from
            inside an obstacle.
        """
        rows, m = ux.shape
        best = np.full((rows, m), np.inf)
        if self.wall_row.shape[0]:
            np.minimum(best, self._cast_walls(x, y, ux, uy), out=best)
        if self.poly_row.shape[0]:
            r = self.edge_row
            t = _row_min(
                _ray_segments(x[r], y[r], ux[r], uy[r], self.poly_a, self.poly_b),
                self._edge_blocks,
                rows,
            )
            inside = _row_any(self._inside_polygons(x, y), self.poly_row, rows)
            t[inside] = 0.0
            np.minimum(best, t, out=best)
        for j in self.map_rows:
            shapes = self.shapes[j]
            assert shapes is not None
            u = np.column_stack((ux[j], uy[j]))
            grid = shapes._cast_grid((float(x[j]), float(y[j])), u, max_range)
            np.minimum(best[j], grid, out=best[j])
        return best

    def _cast_walls(
        self, x: FloatArray, y: FloatArray, ux: FloatArray, uy: FloatArray
    ) -> FloatArray:
        rows = self.rows
        a, b, h, r = self.wall_a, self.wall_b, self.wall_half, self.wall_row
        ox, oy, wx, wy = x[r], y[r], ux[r], uy[r]
        d, _, _ = _seg_distance(ox, oy, a, b)
        inside = _row_any(d < h, r, rows)
        t = _row_min(_ray_segments(ox, oy, wx, wy, a, b), self._wall_blocks, rows)
        thick = self.thick
        if thick.any():
            at, bt, ht = self.thick_a, self.thick_b, self.thick_half
            a0, b0, a1, b1 = self.thick_sides
            ox, oy, wx, wy = ox[thick], oy[thick], wx[thick], wy[thick]
            sides = np.minimum(
                _ray_segments(ox, oy, wx, wy, a0, b0), _ray_segments(ox, oy, wx, wy, a1, b1)
            )
            sides = np.where(self.thick_long, sides, np.inf)
            ends = np.minimum(
                _ray_circles(ox, oy, wx, wy, at, ht), _ray_circles(ox, oy, wx, wy, bt, ht)
            )
            np.minimum(t, _row_min(np.minimum(sides, ends), self._thick_blocks, rows), out=t)
        t[inside] = 0.0
        return t

    # --- perception ------------------------------------------------------------------

    def perceive(
        self,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray,
        inflation: FloatArray,
        seen_range: float = SEEN_RANGE,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """:func:`fuzzynav.geometry.perceive_groups` of every group of every row.

        Args:
            x, y, theta, inflation: each row's pose and inflation (``r_robot`` or 0).

        Returns:
            ``(bearing, distance, width)``, each ``(groups,)``, in the order of
            :attr:`group_row` (row by row, each row's groups as :meth:`Shapes.perceive`
            orders them).
        """
        starts, gid = self.group_starts, self.group_id
        if starts.shape[0] == 0:
            return np.zeros(0), np.zeros(0), np.zeros(0)
        a, b, half = self.group_a, self.group_b, self.group_half
        sx, sy = x[self.segment_row], y[self.segment_row]
        grow = self.group_row
        return subtended(
            (sx, sy),
            (x[grow], y[grow], theta[grow]),
            _seg_distance(sx, sy, a, b),
            a,
            b,
            (starts, gid),
            half,
            inflation[grow],
            seen_range,
        )
