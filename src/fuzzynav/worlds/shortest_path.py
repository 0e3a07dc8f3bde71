"""Exact shortest paths among discs: a visibility graph of tangents and arcs (Dijkstra).

The robot's centre moves in the free space ``F = B \\ U_i D_i``, where ``D_i`` are the
obstacles inflated by the robot radius (open discs, centre ``c_i``, radius ``R_i``) and
``B`` is an optional axis-aligned box (the field shrunk by the robot radius; ``None``: the
whole plane). A shortest path in ``F`` is made of straight segments tangent to the discs
and arcs along their boundaries (it bends only where it wraps a disc). So the graph is:

* nodes: the start, the goal, and every endpoint of a tangent segment on a disc;
* segment edges: the common tangents of every pair of "discs", the start and the goal
  being discs of radius 0. For discs ``(c_a, R_a)``, ``(c_b, R_b)`` at distance ``D``,
  ``u = (c_b - c_a) / D``, ``u_perp`` its left normal, and a unit vector
  ``m = k u +- sqrt(1 - k^2) u_perp``:

  - outer tangents (both discs on one side): ``k = (R_a - R_b) / D``,
    endpoints ``c_a + R_a m`` and ``c_b + R_b m``;
  - inner tangents (crossing between them): ``k = (R_a + R_b) / D``,
    endpoints ``c_a + R_a m`` and ``c_b - R_b m``

  (the segment is then perpendicular to both radii). A tangent exists when ``|k| <= 1``;
  it is kept when it enters no disc (distance from every centre ``>= R``) and both ends
  lie in ``B`` (``B`` is convex, so the whole segment does);
* arc edges: on each disc, its nodes and the "barrier" angles where its circle crosses
  another disc or the box's edges, sorted by angle; consecutive angles are joined by an
  arc of length ``R (a_{k+1} - a_k)`` when the arc's midpoint is free. Between two
  consecutive angles nothing changes, so the midpoint decides for the whole arc.

Dijkstra on this graph gives the exact length (up to rounding) and the path as pieces.

To a goal *disc* (:func:`shortest_path_to_disc`, SPEC 11 version 2: the goal's tolerance
disc ``G`` of radius ``t`` around ``g``): when no inflated obstacle meets ``G``, the
shortest length to ``G`` is ``L(g) - t`` exactly. Any path to ``g`` crosses ``G``'s circle
at least ``t`` before its end, so ``L_G <= L(g) - t``; and a shortest path to ``G`` ends
along ``G``'s normal (first-order optimality: its last segment points at ``g``), so
prolonging it by the free radius reaches ``g``: ``L(g) <= L_G + t``. The path is the one to
``g`` with its last segment shortened by ``t`` (it is a straight segment of length ``>= t``,
since ``G`` is free).
Tolerances: a segment "enters" a disc when its distance to the centre is below
``R (1 - 1e-9)`` (tangent segments touch their own discs at distance ``R``).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.worlds.visibility import Shape, vertex_discs

__all__ = ["Arc", "Box", "Segment", "ShortestPath", "shortest_path", "shortest_path_to_disc"]

FloatArray = NDArray[np.float64]

# Relative slack for "a segment touches its own disc": tangency is exact up to rounding.
_REL_TOL = 1e-9
_ABS_TOL = 1e-12
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, slots=True)
class Box:
    """Axis-aligned box ``[x_min, x_max] x [y_min, y_max]`` [m] the path must stay in."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def contains(self, x: float, y: float, tol: float = _ABS_TOL) -> bool:
        """Whether ``(x, y)`` lies in the box (closed, with slack ``tol``)."""
        return (
            self.x_min - tol <= x <= self.x_max + tol and self.y_min - tol <= y <= self.y_max + tol
        )


@dataclass(frozen=True, slots=True)
class Segment:
    """A straight piece from ``(x0, y0)`` to ``(x1, y1)`` [m]."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def length(self) -> float:
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)


@dataclass(frozen=True, slots=True)
class Arc:
    """A piece along a circle: centre, radius [m], start angle and signed sweep [rad]."""

    cx: float
    cy: float
    radius: float
    start: float
    sweep: float

    @property
    def length(self) -> float:
        return self.radius * abs(self.sweep)


@dataclass(frozen=True, slots=True)
class ShortestPath:
    """The result of :func:`shortest_path`.

    Attributes:
        length: [m]; ``inf`` when the goal cannot be reached.
        pieces: segments and arcs from the start to the goal (empty when unreachable).
    """

    length: float
    pieces: tuple[Segment | Arc, ...]

    @property
    def exists(self) -> bool:
        return math.isfinite(self.length)

    def polyline(self, max_angle: float = math.radians(2.0)) -> FloatArray:
        """The path as points, shape ``(k, 2)``; arcs sampled every ``<= max_angle`` rad.

        Chords of a sampled arc lie inside the disc by at most ``R (1 - cos(max_angle/2))``.
        """
        points: list[tuple[float, float]] = []
        for piece in self.pieces:
            if isinstance(piece, Segment):
                if not points:
                    points.append((piece.x0, piece.y0))
                points.append((piece.x1, piece.y1))
            else:
                steps = max(1, math.ceil(abs(piece.sweep) / max_angle))
                first = 0 if not points else 1
                angles = piece.start + piece.sweep * (np.arange(first, steps + 1) / steps)
                points.extend(
                    zip(
                        (piece.cx + piece.radius * np.cos(angles)).tolist(),
                        (piece.cy + piece.radius * np.sin(angles)).tolist(),
                        strict=True,
                    )
                )
        return np.array(points, dtype=np.float64).reshape(-1, 2)


def _check(start: ArrayLike, goal: ArrayLike, centres: FloatArray, radii: FloatArray) -> None:
    if centres.ndim != 2 or centres.shape[1] != 2 or radii.shape != (centres.shape[0],):
        raise InputValueError(
            f"shortest_path: expected centres of shape (n, 2) and radii of shape (n,), got "
            f"{centres.shape} and {radii.shape}"
        )
    values = np.concatenate([np.ravel(start), np.ravel(goal), centres.ravel(), radii])
    if not np.isfinite(values).all() or (radii <= 0.0).any():
        raise InputValueError(
            "shortest_path: expected finite coordinates and radii > 0, got "
            f"start={start!r}, goal={goal!r}, radii={radii.tolist()!r}"
        )


def _tangents(c: FloatArray, r: FloatArray) -> tuple[FloatArray, ...]:
    """:func:`_tangents_of`; coincident centres (two discs on one wall end) give NaN, no
    tangent and no warning."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return _tangents_of(c, r)


def _tangents_of(c: FloatArray, r: FloatArray) -> tuple[FloatArray, ...]:
    """All candidate tangent segments between discs ``(c, r)`` (points have ``r = 0``).

    Returns:
        ``(a, b, disc_a, disc_b, angle_a, angle_b)``: endpoints ``(K, 2)``, the discs they
        touch ``(K,)`` and the angle of each endpoint around its disc's centre ``(K,)``.
    """
    m = c.shape[0]
    ia, ib = np.triu_indices(m, 1)
    d = c[ib] - c[ia]
    dist = np.hypot(d[:, 0], d[:, 1])
    u = d / dist[:, None]
    u_perp = np.stack([-u[:, 1], u[:, 0]], axis=1)
    ra, rb = r[ia], r[ib]
    both = (ra > 0.0) & (rb > 0.0)
    points = (ra == 0.0) & (rb == 0.0)
    parts = []
    for inner in (False, True):
        k = ((ra + rb) if inner else (ra - rb)) / dist
        for sign in (1.0, -1.0):
            keep = np.abs(k) <= 1.0
            if inner:
                keep &= both
            if sign < 0.0:
                keep &= ~points  # the start-goal segment once
            s = np.sqrt(np.clip(1.0 - k * k, 0.0, None))
            mm = k[:, None] * u + sign * s[:, None] * u_perp
            mb = -mm if inner else mm
            a = c[ia] + ra[:, None] * mm
            b = c[ib] + rb[:, None] * mb
            ang_a = np.arctan2(mm[:, 1], mm[:, 0])
            ang_b = np.arctan2(mb[:, 1], mb[:, 0])
            parts.append((a[keep], b[keep], ia[keep], ib[keep], ang_a[keep], ang_b[keep]))
    return tuple(np.concatenate([p[i] for p in parts]) for i in range(6))


def _segment_clear(a: FloatArray, b: FloatArray, c: FloatArray, r: FloatArray) -> NDArray[np.bool_]:
    """Whether each segment ``a[k] -> b[k]`` stays out of every open disc; shape ``(K,)``."""
    if c.shape[0] == 0:
        return np.ones(a.shape[0], dtype=bool)
    ab = b - a
    ac = c[None, :, :] - a[:, None, :]
    den = np.einsum("ki,ki->k", ab, ab)
    t = np.einsum("kni,ki->kn", ac, ab) / np.where(den > 0.0, den, 1.0)[:, None]
    t = np.clip(t, 0.0, 1.0)
    near = a[:, None, :] + t[..., None] * ab[:, None, :] - c[None, :, :]
    dist = np.hypot(near[..., 0], near[..., 1])
    return np.asarray((dist >= r * (1.0 - _REL_TOL) - _ABS_TOL).all(axis=1))


def _barriers(cx: float, cy: float, rad: float, others: FloatArray, box: Box | None) -> list[float]:
    """Angles where the circle ``(cx, cy, rad)`` crosses another disc or a box edge."""
    angles: list[float] = []
    for ox, oy, orad in others.tolist():
        dist = math.hypot(ox - cx, oy - cy)
        if abs(rad - orad) < dist < rad + orad:
            base = math.atan2(oy - cy, ox - cx)
            half = math.acos((rad * rad + dist * dist - orad * orad) / (2.0 * rad * dist))
            angles += [base - half, base + half]
    if box is not None:
        for edge, centre, use_cos in (
            (box.x_min, cx, True),
            (box.x_max, cx, True),
            (box.y_min, cy, False),
            (box.y_max, cy, False),
        ):
            q = (edge - centre) / rad
            if -1.0 < q < 1.0:
                if use_cos:
                    angles += [math.acos(q), -math.acos(q)]
                else:
                    angles += [math.asin(q), math.pi - math.asin(q)]
    return angles


def shortest_path(  # noqa: PLR0917
    start: ArrayLike,
    goal: ArrayLike,
    centres: ArrayLike,
    radii: ArrayLike,
    box: Box | None = None,
    shapes: Sequence[Shape] = (),
) -> ShortestPath:
    """The shortest path from ``start`` to ``goal`` avoiding open discs, inside ``box``.

    ``shapes``: walls and polygons inflated by their ``R`` (:mod:`fuzzynav.worlds.visibility`):
    their vertices join the discs, and every segment and arc is also kept out of them.

    Args:
        start, goal: ``(x, y)`` [m], outside every disc and inside ``box``.
        centres: disc centres [m], shape ``(n, 2)``.
        radii: disc radii [m] (already inflated by the robot radius), shape ``(n,)``, > 0.
        box: the region the path must stay in (``None``: unbounded).

    Returns:
        The :class:`ShortestPath` (``length = inf`` when the goal is unreachable).

    Raises:
        InputValueError: wrong shapes, non-finite numbers or radii <= 0.
    """
    cen = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    rad = np.asarray(radii, dtype=np.float64).reshape(-1)
    _check(start, goal, cen, rad)
    if shapes:
        vc, vr = vertex_discs(shapes)
        cen, rad = np.vstack([cen, vc]), np.concatenate([rad, vr])
        _check(start, goal, cen, rad)
    s = np.asarray(start, dtype=np.float64).reshape(2)
    g = np.asarray(goal, dtype=np.float64).reshape(2)
    c = np.vstack([s, g, cen])
    r = np.concatenate([[0.0, 0.0], rad])
    a, b, da, db, ang_a, ang_b = _tangents(c, r)
    ok: NDArray[np.bool_] = _segment_clear(a, b, cen, rad)
    for q in np.flatnonzero(ok) if shapes else ():
        x0, y0, x1, y1 = float(a[q, 0]), float(a[q, 1]), float(b[q, 0]), float(b[q, 1])
        ok[q] = all(
            sh.segment_distance(x0, y0, x1, y1) >= sh.inflate * (1.0 - _REL_TOL) - _ABS_TOL
            for sh in shapes
        )
    if box is not None:
        for p in (a, b):
            ok &= (p[:, 0] >= box.x_min - _ABS_TOL) & (p[:, 0] <= box.x_max + _ABS_TOL)
            ok &= (p[:, 1] >= box.y_min - _ABS_TOL) & (p[:, 1] <= box.y_max + _ABS_TOL)
    a, b, da, db, ang_a, ang_b = (arr[ok] for arr in (a, b, da, db, ang_a, ang_b))

    # Nodes: 0 start, 1 goal, then one per tangent endpoint on a disc, then barriers.
    adjacency: list[list[tuple[float, int, Segment | Arc]]] = [[], []]
    on_disc: list[list[tuple[float, int]]] = [[] for _ in range(c.shape[0])]

    def node_at(disc: int, angle: float) -> int:
        if disc < 2:
            return disc
        adjacency.append([])
        on_disc[disc].append((angle, len(adjacency) - 1))
        return len(adjacency) - 1

    for k in range(a.shape[0]):
        na = node_at(int(da[k]), float(ang_a[k]))
        nb = node_at(int(db[k]), float(ang_b[k]))
        x0, y0, x1, y1 = float(a[k, 0]), float(a[k, 1]), float(b[k, 0]), float(b[k, 1])
        length = math.hypot(x1 - x0, y1 - y0)
        adjacency[na].append((length, nb, Segment(x0, y0, x1, y1)))
        adjacency[nb].append((length, na, Segment(x1, y1, x0, y0)))

    for disc in range(2, c.shape[0]):
        entries = on_disc[disc]
        if not entries:
            continue
        cx, cy, rr = float(c[disc, 0]), float(c[disc, 1]), float(r[disc])
        others = np.delete(np.column_stack([cen, rad]), disc - 2, axis=0)
        near = [  # the discs this circle's arcs can enter (plain floats: a short loop)
            (ox, oy, orad * (1.0 - _REL_TOL))
            for ox, oy, orad in others.tolist()
            if math.hypot(ox - cx, oy - cy) < orad + rr
        ]
        ring = [(e[0] % _TWO_PI, e[1]) for e in entries]
        ring += [(ang % _TWO_PI, -1) for ang in _barriers(cx, cy, rr, others, box)]
        for sh in shapes:
            ring += [(ang % _TWO_PI, -1) for ang in sh.barriers(cx, cy, rr)]
        ring.sort()
        if len(ring) < 2:
            continue
        for i, (a0, n0) in enumerate(ring):
            a1, n1 = ring[(i + 1) % len(ring)]
            if i + 1 == len(ring):
                a1 += _TWO_PI
            if n0 < 0 or n1 < 0:
                continue  # arcs to a barrier lead nowhere: the next arc beyond it is blocked
            mid = 0.5 * (a0 + a1)
            qx, qy = cx + rr * math.cos(mid), cy + rr * math.sin(mid)
            if box is not None and not box.contains(qx, qy):
                continue
            if any(math.hypot(qx - ox, qy - oy) < orad for ox, oy, orad in near):
                continue
            if any(sh.distance(qx, qy) < sh.inflate * (1.0 - _REL_TOL) for sh in shapes):
                continue
            length = rr * (a1 - a0)
            adjacency[n0].append((length, n1, Arc(cx, cy, rr, a0, a1 - a0)))
            adjacency[n1].append((length, n0, Arc(cx, cy, rr, a1, a0 - a1)))
    return _dijkstra(adjacency)


def _dijkstra(adjacency: list[list[tuple[float, int, Segment | Arc]]]) -> ShortestPath:
    """Shortest path from node 0 to node 1 (lengths >= 0)."""
    n = len(adjacency)
    best = [math.inf] * n
    previous: list[tuple[int, Segment | Arc] | None] = [None] * n
    best[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        dist, node = heapq.heappop(heap)
        if dist > best[node]:
            continue
        if node == 1:
            break
        for length, nxt, piece in adjacency[node]:
            alt = dist + length
            if alt < best[nxt]:
                best[nxt] = alt
                previous[nxt] = (node, piece)
                heapq.heappush(heap, (alt, nxt))
    if not math.isfinite(best[1]):
        return ShortestPath(math.inf, ())
    pieces: list[Segment | Arc] = []
    node = 1
    while node != 0:
        link = previous[node]
        if link is None:  # pragma: no cover - a finite distance always has a chain
            break
        node, piece = link
        pieces.append(piece)
    pieces.reverse()
    return ShortestPath(best[1], tuple(p for p in pieces if p.length > 0.0))


def shortest_path_to_disc(
    start: ArrayLike,
    goal: ArrayLike,
    tolerance: float,
    centres: ArrayLike,
    radii: ArrayLike,
    *,
    box: Box | None = None,
    shapes: Sequence[Shape] = (),
) -> ShortestPath:
    """The shortest path from ``start`` to the disc of radius ``tolerance`` around ``goal``.

    ``L(goal) - tolerance`` with the last segment shortened (see the module docstring); 0
    with no pieces when ``start`` lies in the disc.

    Raises:
        InputValueError: as :func:`shortest_path`; a negative or non-finite
            ``tolerance``; or an inflated disc that meets the goal disc (its normal-ending
            argument does not hold there, so no exact length is given).
    """
    t = float(tolerance)
    if not (math.isfinite(t) and t >= 0.0):
        raise InputValueError(
            f"shortest_path_to_disc: tolerance: expected a finite number >= 0, got {tolerance!r}"
        )
    cen = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    rad = np.asarray(radii, dtype=np.float64).reshape(-1)
    _check(start, goal, cen, rad)
    g = np.asarray(goal, dtype=np.float64).reshape(2)
    s = np.asarray(start, dtype=np.float64).reshape(2)
    gap = np.hypot(cen[:, 0] - g[0], cen[:, 1] - g[1]) - rad
    if (gap < t).any():
        k = int(np.argmin(gap))
        raise InputValueError(
            f"shortest_path_to_disc: expected the goal disc (radius {t:g} m) free of every "
            f"inflated obstacle, got obstacle {k} at {float(gap[k]):.6g} m from the goal"
        )
    for k, sh in enumerate(shapes):
        if sh.distance(float(g[0]), float(g[1])) - sh.inflate < t:
            raise InputValueError(
                f"shortest_path_to_disc: expected the goal disc (radius {t:g} m) free of every "
                f"inflated obstacle, got shape {k} nearer"
            )
    if math.hypot(*(s - g)) <= t:
        return ShortestPath(0.0, ())
    full = shortest_path(s, g, cen, rad, box, shapes)
    if not full.exists or t == 0.0:
        return full
    *head, last = full.pieces
    if not isinstance(last, Segment) or last.length < t:  # pragma: no cover - see docstring
        raise InputValueError("shortest_path_to_disc: the path does not end straight into the disc")
    keep = (last.length - t) / last.length
    end = Segment(
        last.x0,
        last.y0,
        last.x0 + keep * (last.x1 - last.x0),
        last.y0 + keep * (last.y1 - last.y0),
    )
    pieces = (*head, end) if end.length > 0.0 else tuple(head)
    return ShortestPath(full.length - t, pieces)
