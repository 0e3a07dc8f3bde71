"""Walls, polygons and occupancy grids: one signed-distance and ray-casting interface (issue 15).

A :class:`Shapes` holds a world's obstacles that are not circles and answers the three
questions the simulator asks of every kind:

* ``signed_distance(x, y)``: distance to each obstacle's surface, negative inside; one
  entry per wall, per polygon and one for the whole map, in that order (after the circles in
  :meth:`fuzzynav.world.World.signed_distance`). Exact for all three kinds:

  - a wall of thickness ``w`` is the set of points within ``w / 2`` of its segment, so its
    signed distance is ``dist(p, segment) - w / 2`` (a wall of thickness 0 is never
    entered: its signed distance is ``>= 0``);
  - a polygon's is ``+-`` the distance to its nearest edge, negative inside (even-odd rule);
  - a map's is ``+-`` the distance to the boundary between occupied and free cells (the
    cells beyond the image are free), negative in an occupied cell.

* ``cast(x, y, directions, max_range)``: the distance along each ray to the first surface
  (``inf`` for a miss, 0 when the origin is inside). Walls and polygons are intersected in
  closed form (ray against segment; a thick wall is two offset segments and two end
  circles). A map is traversed cell by cell exactly: every crossing of a vertical and a
  horizontal grid line along the ray is computed, sorted, and the cell entered at each
  crossing looked up, so the cells are visited in the order of Amanatides and Woo's
  algorithm (vectorised over the rays) and the range is the exact entry distance of the
  first occupied cell. A ray running exactly along a grid line sees the cells on the side
  of ``floor`` (above / right of the line).

* ``perceive(x, y, theta, inflation)``: what oracle perception reports of each obstacle
  (one per wall, per polygon, per 8-connected group of occupied cells), as for a circle:
  a bearing, a distance and an angular width (see :func:`perceive_groups` and
  ``docs/worlds.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynav.scenarios.model import GridMap, Polygon, Scenario, Wall

__all__ = [
    "SEEN_RANGE",
    "Shapes",
    "has_shapes",
    "perceive_groups",
    "segment_distance",
    "subtended",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi

#: Oracle perception sees a wall, polygon or map region within this distance [m]: a long
#: wall is seen as its part within it. 1 m: a wall 1 m away then looks like a small
#: obstacle, one 0.7 m away already Big (a width of pi/2), as a large circle would.
SEEN_RANGE = 1.0


def has_shapes(scenario: Scenario) -> bool:
    """Whether ``scenario`` has walls, polygons or a map (anything beyond circles)."""
    return bool(
        getattr(scenario, "walls", ())
        or getattr(scenario, "polygons", ())
        or getattr(scenario, "grid_map", None) is not None
    )


def _wrap(a: FloatArray) -> FloatArray:
    return np.asarray((a + _PI) % _TWO_PI - _PI, dtype=np.float64)


def segment_distance(
    px: FloatArray, py: FloatArray, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Distance from points to segments, with the nearest points.

    Args:
        px, py: shape ``S``; a, b: segment ends, shape ``(n, 2)``.

    Returns:
        ``(d, qx, qy)``, each of shape ``S + (n,)``.
    """
    ex = b[:, 0] - a[:, 0]
    ey = b[:, 1] - a[:, 1]
    length2 = ex * ex + ey * ey
    wx = px[..., None] - a[:, 0]
    wy = py[..., None] - a[:, 1]
    s = np.clip((wx * ex + wy * ey) / np.where(length2 > 0.0, length2, 1.0), 0.0, 1.0)
    qx = a[:, 0] + s * ex
    qy = a[:, 1] + s * ey
    return np.hypot(px[..., None] - qx, py[..., None] - qy), qx, qy


def _ray_segments(
    o: tuple[float, float], u: FloatArray, a: FloatArray, b: FloatArray
) -> FloatArray:
    """``t`` of each ray (rows of ``u``) against each segment ``(a, b)``: ``(m, n)``, inf misses."""
    ex = b[:, 0] - a[:, 0]
    ey = b[:, 1] - a[:, 1]
    wx = a[:, 0] - o[0]
    wy = a[:, 1] - o[1]
    ux = u[:, 0:1]
    uy = u[:, 1:2]
    denom = ux * ey - uy * ex
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = (wx * ey - wy * ex) / denom
        s = (wx * uy - wy * ux) / denom
    hit = (denom != 0.0) & (t >= 0.0) & (s >= 0.0) & (s <= 1.0)
    return np.where(hit, t, np.inf)


def _ray_circles(o: tuple[float, float], u: FloatArray, c: FloatArray, r: FloatArray) -> FloatArray:
    """``t`` of each ray against each circle from outside: ``(m, n)``, inf for a miss."""
    cx = c[:, 0] - o[0]
    cy = c[:, 1] - o[1]
    proj = u[:, 0:1] * cx + u[:, 1:2] * cy
    h = cx * cx + cy * cy - r * r
    with np.errstate(invalid="ignore", divide="ignore"):
        t = h / (proj + np.sqrt(proj * proj - h))
    return np.where(t >= 0.0, t, np.inf)


def _reduce(values: FloatArray, starts: IntArray, ufunc: np.ufunc, empty: float) -> FloatArray:
    """``ufunc.reduceat`` over the last axis, groups starting at ``starts`` (all non-empty)."""
    if starts.shape[0] == 0:
        return np.full((*values.shape[:-1], 0), empty)
    return np.asarray(ufunc.reduceat(values, starts, axis=-1), dtype=np.float64)


def _components(occupied: BoolArray) -> IntArray:
    """8-connected component label per cell (-1 for free cells), labels from 0."""
    label = np.full(occupied.shape, -1, dtype=np.intp)
    rows, cols = occupied.shape
    n = 0
    for j0, i0 in zip(*np.nonzero(occupied), strict=True):
        if label[j0, i0] >= 0:
            continue
        stack = [(int(j0), int(i0))]
        label[j0, i0] = n
        while stack:
            j, i = stack.pop()
            for dj in (-1, 0, 1):
                for di in (-1, 0, 1):
                    jj, ii = j + dj, i + di
                    if 0 <= jj < rows and 0 <= ii < cols and occupied[jj, ii] and label[jj, ii] < 0:
                        label[jj, ii] = n
                        stack.append((jj, ii))
        n += 1
    return label


def _boundary(occupied: BoolArray) -> tuple[FloatArray, FloatArray, IntArray]:
    """The grid's occupied/free boundary as merged unit-edge runs, in cell units.

    Returns:
        ``(a, b, component)``: run ends ``(k, 2)`` (cell units from the origin) and the
        component of the occupied cell each run borders, sorted by component.
    """
    label = _components(occupied)
    rows, cols = occupied.shape
    pad = np.full((rows + 2, cols + 2), -1, dtype=np.intp)
    pad[1:-1, 1:-1] = label
    occ = pad >= 0
    runs: list[tuple[float, float, float, float, int]] = []
    # Vertical edges on line x = i between padded columns i and i + 1 (cells i - 1 and i).
    left, right = occ[:, :-1], occ[:, 1:]
    for side, mask in ((0, left & ~right), (1, right & ~left)):
        jj, ii = np.nonzero(mask)
        comp = np.where(side == 0, pad[jj, ii], pad[jj, ii + 1])
        runs += _merge(ii.astype(float), jj - 1, comp, vertical=True)
    below, above = occ[:-1, :], occ[1:, :]
    for side, mask in ((0, below & ~above), (1, above & ~below)):
        jj, ii = np.nonzero(mask)
        comp = np.where(side == 0, pad[jj, ii], pad[jj + 1, ii])
        runs += _merge(jj.astype(float), ii - 1, comp, vertical=False)
    runs.sort(key=lambda r: r[4])
    arr = np.array([r[:4] for r in runs], dtype=np.float64).reshape(-1, 4)
    comp_arr = np.array([r[4] for r in runs], dtype=np.intp)
    return arr[:, 0:2].copy(), arr[:, 2:4].copy(), comp_arr


def _merge(
    line: FloatArray, along: IntArray, comp: IntArray, *, vertical: bool
) -> list[tuple[float, float, float, float, int]]:
    """Merge unit edges on one grid line, consecutive along it and of one component."""
    order = np.lexsort((along, comp, line))
    out: list[tuple[float, float, float, float, int]] = []
    start = None
    prev: tuple[float, int, int] | None = None
    for k in order.tolist():
        key = (float(line[k]), int(comp[k]), int(along[k]))
        if prev is not None and key[0] == prev[0] and key[1] == prev[1] and key[2] == prev[2] + 1:
            prev = key
            continue
        if prev is not None and start is not None:
            out.append(_run(prev[0], start, prev[2] + 1, prev[1], vertical))
        start, prev = key[2], key
    if prev is not None and start is not None:
        out.append(_run(prev[0], start, prev[2] + 1, prev[1], vertical))
    return out


def _run(
    line: float, lo: int, hi: int, comp: int, vertical: bool
) -> tuple[float, float, float, float, int]:
    if vertical:
        return (line, float(lo), line, float(hi), comp)
    return (float(lo), line, float(hi), line, comp)


class Shapes:
    """The walls, polygons and map of one world, prepared once (see the module docstring).

    Args:
        walls, polygons: as in the scenario; grid_map: the occupancy grid or ``None``.
    """

    def __init__(
        self, walls: Sequence[Wall], polygons: Sequence[Polygon], grid_map: GridMap | None
    ) -> None:
        self.wall_a = np.array([(w.x0, w.y0) for w in walls], dtype=np.float64).reshape(-1, 2)
        self.wall_b = np.array([(w.x1, w.y1) for w in walls], dtype=np.float64).reshape(-1, 2)
        self.wall_half = np.array([0.5 * w.thickness for w in walls], dtype=np.float64)
        edges_a: list[tuple[float, float]] = []
        edges_b: list[tuple[float, float]] = []
        starts: list[int] = []
        for poly in polygons:
            pts = list(poly.points)
            starts.append(len(edges_a))
            edges_a += pts
            edges_b += pts[1:] + pts[:1]
        self.poly_a = np.array(edges_a, dtype=np.float64).reshape(-1, 2)
        self.poly_b = np.array(edges_b, dtype=np.float64).reshape(-1, 2)
        self.poly_starts = np.array(starts, dtype=np.intp)
        self.grid = grid_map
        if grid_map is not None:
            occ = np.asarray(grid_map.occupied, dtype=bool)
            self.res = float(grid_map.resolution)
            # Free cells are the same as no cells: keep the occupied cells' bounding box.
            jj, ii = np.nonzero(occ)
            j0, i0 = (int(jj.min()), int(ii.min())) if jj.size else (0, 0)
            j1, i1 = (int(jj.max()) + 1, int(ii.max()) + 1) if jj.size else (0, 0)
            occ = np.ascontiguousarray(occ[j0:j1, i0:i1])
            self.occupied = occ
            self.origin = (
                float(grid_map.origin_x) + i0 * self.res,
                float(grid_map.origin_y) + j0 * self.res,
            )
            ga, gb, comp = _boundary(occ)
            self.grid_a = ga * self.res + np.array(self.origin)
            self.grid_b = gb * self.res + np.array(self.origin)
            self.grid_comp = comp
        else:
            self.occupied = np.zeros((0, 0), dtype=bool)
            self.res = 1.0
            self.origin = (0.0, 0.0)
            self.grid_a = self.grid_b = np.zeros((0, 2))
            self.grid_comp = np.zeros(0, dtype=np.intp)
        self._groups()

    def _groups(self) -> None:
        """Perception's segment groups: each wall, each polygon, each map component."""
        n_w = self.wall_a.shape[0]
        grid_starts: list[int] = []
        if self.grid_comp.shape[0]:
            change = np.flatnonzero(np.diff(self.grid_comp)) + 1
            grid_starts = [0, *change.tolist()]
        offset_p = n_w
        offset_g = n_w + self.poly_a.shape[0]
        self.group_a = np.concatenate((self.wall_a, self.poly_a, self.grid_a))
        self.group_b = np.concatenate((self.wall_b, self.poly_b, self.grid_b))
        half = np.zeros(self.group_a.shape[0])
        half[:n_w] = self.wall_half
        self.group_half = half
        self.group_starts = np.array(
            [
                *range(n_w),
                *(self.poly_starts + offset_p).tolist(),
                *(s + offset_g for s in grid_starts),
            ],
            dtype=np.intp,
        )
        sizes = np.diff(np.append(self.group_starts, self.group_a.shape[0]))
        self.group_id = np.repeat(np.arange(self.group_starts.shape[0]), sizes)
        self.group_half_of = half[self.group_starts] if self.group_starts.shape[0] else half[:0]

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> Shapes | None:
        """The scenario's walls, polygons and map, or ``None`` when it has none."""
        walls = tuple(getattr(scenario, "walls", ()))
        polygons = tuple(getattr(scenario, "polygons", ()))
        grid_map = getattr(scenario, "grid_map", None)
        if not walls and not polygons and grid_map is None:
            return None
        return cls(walls, polygons, grid_map)

    @property
    def n_entries(self) -> int:
        """Signed-distance entries: one per wall, per polygon, and one for a map."""
        return int(self.wall_a.shape[0] + self.poly_starts.shape[0] + (self.grid is not None))

    @property
    def n_groups(self) -> int:
        """Obstacles seen by oracle perception: walls, polygons, map components."""
        return int(self.group_starts.shape[0])

    # --- signed distance -------------------------------------------------------------

    def signed_distance(self, x: object, y: object) -> FloatArray:
        """Signed distances [m], shape ``S + (n_entries,)`` (walls, polygons, map)."""
        px = np.asarray(x, dtype=np.float64)
        py = np.asarray(y, dtype=np.float64)
        parts = []
        if self.wall_a.shape[0]:
            d, _, _ = segment_distance(px, py, self.wall_a, self.wall_b)
            parts.append(d - self.wall_half)
        if self.poly_starts.shape[0]:
            parts.append(self._polygon_signed(px, py))
        if self.grid is not None:
            parts.append(self._grid_signed(px, py)[..., None])
        if not parts:
            return np.zeros((*px.shape, 0))
        return np.concatenate(parts, axis=-1)

    def inside_polygons(self, px: FloatArray, py: FloatArray) -> BoolArray:
        """Whether each point lies inside each polygon (even-odd rule), ``S + (n_polygons,)``."""
        a, b = self.poly_a, self.poly_b
        ay, by = a[:, 1], b[:, 1]
        straddle = (ay > py[..., None]) != (by > py[..., None])
        dy = np.where(by != ay, by - ay, 1.0)
        x_cross = a[:, 0] + (py[..., None] - ay) * (b[:, 0] - a[:, 0]) / dy
        crossing = (straddle & (px[..., None] < x_cross)).astype(np.intp)
        counts = np.add.reduceat(crossing, self.poly_starts, axis=-1)
        return np.asarray(counts % 2 == 1)

    def _polygon_signed(self, px: FloatArray, py: FloatArray) -> FloatArray:
        d, _, _ = segment_distance(px, py, self.poly_a, self.poly_b)
        near = _reduce(d, self.poly_starts, np.minimum, np.inf)
        return np.where(self.inside_polygons(px, py), -near, near)

    def occupied_at(self, px: FloatArray, py: FloatArray) -> BoolArray:
        """Whether the map cell under each point is occupied (beyond the map: free)."""
        occ = self.occupied
        i = np.floor((px - self.origin[0]) / self.res)
        j = np.floor((py - self.origin[1]) / self.res)
        rows, cols = occ.shape
        ok = (i >= 0) & (i < cols) & (j >= 0) & (j < rows)
        ii = np.where(ok, i, 0).astype(np.intp)
        jj = np.where(ok, j, 0).astype(np.intp)
        return np.asarray(ok & occ[jj, ii]) if occ.size else np.zeros(np.shape(px), dtype=bool)

    def _grid_signed(self, px: FloatArray, py: FloatArray) -> FloatArray:
        if self.grid_a.shape[0] == 0:
            return np.full(px.shape, np.inf)
        d, _, _ = segment_distance(px, py, self.grid_a, self.grid_b)
        near = d.min(axis=-1)
        return np.asarray(np.where(self.occupied_at(px, py), -near, near), dtype=np.float64)

    def min_signed_distance(self, x: float, y: float) -> float:
        """``min`` over :meth:`signed_distance` at one point (``inf`` without entries)."""
        d = self.signed_distance(x, y)
        return float(d.min()) if d.shape[-1] else math.inf

    # --- ray casting -----------------------------------------------------------------

    def cast(
        self, x: float, y: float, directions: FloatArray, max_range: float = math.inf
    ) -> FloatArray:
        """First-hit distance of rays from ``(x, y)`` along unit ``directions`` ``(m, 2)``.

        Returns:
            Shape ``(m,)`` [m]: ``inf`` for a miss (map cells are looked at up to
            ``max_range``; walls and polygons at any distance), 0 from inside an obstacle.
        """
        o = (float(x), float(y))
        m = directions.shape[0]
        best = np.full(m, np.inf)
        if self.wall_a.shape[0]:
            best = np.minimum(best, self._cast_walls(o, directions))
        if self.poly_starts.shape[0]:
            t = _ray_segments(o, directions, self.poly_a, self.poly_b).min(axis=1)
            if self.inside_polygons(np.array(o[0]), np.array(o[1])).any():
                t = np.zeros(m)
            best = np.minimum(best, t)
        if self.grid is not None and self.occupied.size:
            best = np.minimum(best, self._cast_grid(o, directions, max_range))
        return best

    def _cast_walls(self, o: tuple[float, float], u: FloatArray) -> FloatArray:
        a, b, h = self.wall_a, self.wall_b, self.wall_half
        d, _, _ = segment_distance(np.array(o[0]), np.array(o[1]), a, b)
        if (d < h).any():
            return np.zeros(u.shape[0])
        t = _ray_segments(o, u, a, b)
        thick = h > 0.0
        if thick.any():
            at, bt, ht = a[thick], b[thick], h[thick]
            e = bt - at
            length = np.hypot(e[:, 0], e[:, 1])
            normal = (
                np.column_stack((-e[:, 1], e[:, 0])) / np.where(length > 0.0, length, 1.0)[:, None]
            )
            off = normal * ht[:, None]
            sides = np.minimum(
                _ray_segments(o, u, at + off, bt + off), _ray_segments(o, u, at - off, bt - off)
            )
            sides = np.where(length > 0.0, sides, np.inf)
            ends = np.minimum(_ray_circles(o, u, at, ht), _ray_circles(o, u, bt, ht))
            t = np.minimum(t.min(axis=1), np.minimum(sides, ends).min(axis=1))
            return np.asarray(t, dtype=np.float64)
        return np.asarray(t.min(axis=1), dtype=np.float64)

    def _cast_grid(self, o: tuple[float, float], u: FloatArray, max_range: float) -> FloatArray:
        """Exact cell traversal (all grid-line crossings, sorted), vectorised over rays."""
        res = self.res
        occ = self.occupied
        rows, cols = occ.shape
        gx = (o[0] - self.origin[0]) / res
        gy = (o[1] - self.origin[1]) / res
        # Rays that miss the occupied cells' box (slab test) or reach it beyond range: inf.
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ax = np.where(u[:, 0] != 0.0, (0.0 - gx) / u[:, 0], -np.inf)
            bx = np.where(u[:, 0] != 0.0, (cols - gx) / u[:, 0], np.inf)
            ay = np.where(u[:, 1] != 0.0, (0.0 - gy) / u[:, 1], -np.inf)
            by = np.where(u[:, 1] != 0.0, (rows - gy) / u[:, 1], np.inf)
        inside_x = (0.0 <= gx <= cols) | (u[:, 0] != 0.0)
        inside_y = (0.0 <= gy <= rows) | (u[:, 1] != 0.0)
        t_in = np.maximum(np.minimum(ax, bx), np.minimum(ay, by))
        t_out = np.minimum(np.maximum(ax, bx), np.maximum(ay, by))
        limit = max_range / res if math.isfinite(max_range) else math.inf
        near = inside_x & inside_y & (t_out >= np.maximum(t_in, 0.0)) & (t_in <= limit)
        out = np.full(u.shape[0], np.inf)
        if near.any():
            out[near] = self._traverse(gx, gy, u[near], max_range)
        return out

    def _traverse(self, gx: float, gy: float, u: FloatArray, max_range: float) -> FloatArray:
        res = self.res
        occ = self.occupied
        rows, cols = occ.shape
        if math.isfinite(max_range):
            t_max = max_range / res
        else:
            corners = np.array([[0, 0], [cols, 0], [0, rows], [cols, rows]], dtype=np.float64)
            t_max = float(np.hypot(corners[:, 0] - gx, corners[:, 1] - gy).max()) + 1.0
        # Lines beyond the map only bound free cells: start at the map's edge, stop past it.
        span = math.ceil(t_max) + 2
        kx = np.arange(min(span, cols + 2), dtype=np.float64)
        ky = np.arange(min(span, rows + 2), dtype=np.float64)
        ux = u[:, 0:1]
        uy = u[:, 1:2]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            first_x = np.where(
                ux > 0.0, max(math.floor(gx) + 1.0, 0.0), min(math.ceil(gx) - 1.0, float(cols))
            )
            tx = np.where(ux != 0.0, (first_x + np.sign(ux) * kx - gx) / ux, np.inf)
            first_y = np.where(
                uy > 0.0, max(math.floor(gy) + 1.0, 0.0), min(math.ceil(gy) - 1.0, float(rows))
            )
            ty = np.where(uy != 0.0, (first_y + np.sign(uy) * ky - gy) / uy, np.inf)
        crossings = np.sort(np.concatenate((np.zeros((u.shape[0], 1)), tx, ty), axis=1), axis=1)
        enter, leave = crossings[:, :-1], crossings[:, 1:]
        real = (leave > enter) & np.isfinite(leave) & (enter <= t_max)
        mid = np.where(real, 0.5 * (enter + leave), 0.0)
        i = np.floor(gx + mid * ux)
        j = np.floor(gy + mid * uy)
        ok = real & (i >= 0) & (i < cols) & (j >= 0) & (j < rows)
        ii = np.where(ok, i, 0).astype(np.intp)
        jj = np.where(ok, j, 0).astype(np.intp)
        hit = ok & occ[jj, ii]
        first = hit.argmax(axis=1)
        rows_idx = np.arange(u.shape[0])
        t = np.where(hit[rows_idx, first], enter[rows_idx, first] * res, np.inf)
        return np.asarray(t, dtype=np.float64)

    # --- perception ------------------------------------------------------------------

    def perceive(
        self, x: float, y: float, theta: float, inflation: float, seen_range: float = SEEN_RANGE
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Bearing, distance and width of each wall, polygon and map component.

        See :func:`perceive_groups`.
        """
        return perceive_groups(
            x,
            y,
            theta,
            self.group_a,
            self.group_b,
            self.group_starts,
            self.group_id,
            self.group_half_of,
            inflation,
            seen_range,
        )


def perceive_groups(  # noqa: PLR0917  # the pose, the groups, the two lengths
    x: float,
    y: float,
    theta: float,
    a: FloatArray,
    b: FloatArray,
    starts: IntArray,
    group_id: IntArray,
    half: FloatArray,
    inflation: float,
    seen_range: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Oracle perception of groups of segments (a wall, a polygon's edges, a map region).

    For each group ``g`` (segments ``a, b``; half thickness ``h_g``), from the robot at
    ``p``:

    * ``d_g``: the distance from ``p`` to the nearest point ``q_g`` of its segments, and
      the reported distance ``max(d_g - h_g, 0)`` (the nearest surface point);
    * the visible part: every segment clipped to the disc of radius ``seen_range + h_g``
      about ``p``; each piece subtends the arc between the directions of its ends; the
      group's interval ``[lo, hi]`` is the smallest one (relative to the direction of
      ``q_g``) holding these arcs and ``q_g``'s direction (so a group beyond the range is
      seen as the point ``q_g``);
    * inflated like a circle: ``delta = atan((h_g + inflation) / d_g)`` on each side, so a
      wall shrunk to a point of thickness ``2 r`` is seen exactly as a circle of radius
      ``r``: ``width = min(hi - lo + 2 delta, pi / 2)``;
    * bearing: the middle of the interval, ``wrap(dir(q_g) + (lo + hi) / 2 - theta)``.

    Returns:
        ``(bearing, distance, width)``, each of shape ``(groups,)``, read-only.
    """
    n_groups = starts.shape[0]
    if n_groups == 0:
        empty = np.zeros(0)
        empty.setflags(write=False)
        return empty, empty, empty
    px, py = np.array(x), np.array(y)
    d, qx, qy = segment_distance(px, py, a, b)
    bearing, distance, width = subtended(
        (x, y), (x, y, theta), (d, qx, qy), a, b, (starts, group_id), half, inflation, seen_range
    )
    for arr in (bearing, distance, width):
        arr.setflags(write=False)
    return bearing, distance, width


def subtended(  # noqa: PLR0917  # the points, the segments, their groups, the inflation
    seg_xy: tuple[Any, Any],
    group_pose: tuple[Any, Any, Any],
    nearest_points: tuple[FloatArray, FloatArray, FloatArray],
    a: FloatArray,
    b: FloatArray,
    groups: tuple[IntArray, IntArray],
    half: FloatArray,
    inflation: Any,
    seen_range: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`perceive_groups`' interval arithmetic, for one robot or for one per row.

    ``seg_xy`` is the robot's position seen from each segment and ``group_pose`` its pose
    seen from each group: scalars for one robot (:func:`perceive_groups`), arrays of shape
    ``(segments,)`` and ``(groups,)`` for a batch (:class:`fuzzynav.geometry_batch.
    ShapesBatch`); ``nearest_points`` is ``segment_distance``'s ``(d, qx, qy)`` per segment,
    ``groups`` the groups' ``(starts, group_id)``; ``inflation`` a scalar or per group. Every
    operation is elementwise, so both give the same bits.
    """
    x, y = seg_xy
    gx, gy, theta = group_pose
    d, qx, qy = nearest_points
    starts, group_id = groups
    order = np.lexsort((d, group_id))
    nearest = order[starts]
    d_g = d[nearest]
    ref = np.arctan2(qy[nearest] - gy, qx[nearest] - gx)
    # Clip each segment to the disc of radius R about p: |w + s e|^2 <= R^2, s in [0, 1].
    radius = seen_range + half[group_id]
    wx, wy = a[:, 0] - x, a[:, 1] - y
    ex, ey = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    qa = ex * ex + ey * ey
    qb = wx * ex + wy * ey
    qc = wx * wx + wy * wy - radius * radius
    disc = qb * qb - qa * qc
    root = np.sqrt(np.maximum(disc, 0.0))
    safe = np.where(qa > 0.0, qa, 1.0)
    s0 = np.clip((-qb - root) / safe, 0.0, 1.0)
    s1 = np.clip((-qb + root) / safe, 0.0, 1.0)
    seen = np.where(qa > 0.0, (disc >= 0.0) & (s0 < s1), qc <= 0.0)
    ang0 = np.arctan2(wy + s0 * ey, wx + s0 * ex)
    ang1 = np.arctan2(wy + s1 * ey, wx + s1 * ex)
    start = _wrap(ang0 - ref[group_id])
    end = start + _wrap(ang1 - ang0)
    lo = np.where(seen, np.minimum(start, end), np.inf)
    hi = np.where(seen, np.maximum(start, end), -np.inf)
    lo_g = np.minimum(np.minimum.reduceat(lo, starts), 0.0)
    hi_g = np.maximum(np.maximum.reduceat(hi, starts), 0.0)
    delta = np.arctan2(half + inflation, d_g)
    width = np.minimum(hi_g - lo_g + 2.0 * delta, _HALF_PI)
    bearing = _wrap(ref + 0.5 * (lo_g + hi_g) - theta)
    distance = np.maximum(d_g - half, 0.0)
    return bearing, distance, width
