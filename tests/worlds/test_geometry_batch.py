"""fuzzynav.geometry_batch: many worlds at once equal each world alone, bit for bit.

:class:`ShapesBatch` against :class:`fuzzynav.geometry.Shapes` (exact equality) on
hypothesis-drawn batches of walls, polygons and maps (some rows without shapes), and
against the slow twins of tests/reference/slow_geometry.py directly (sampled signed
distances, ray marching).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from fuzzynav.geometry import Shapes
from fuzzynav.geometry_batch import ShapesBatch
from fuzzynav.scenarios.model import GridMap, Polygon, Wall
from tests.reference import slow_geometry as ref
from tests.worlds.test_geometry import SETTINGS, grids, polygons, walls

worlds = st.one_of(
    st.none(),
    st.builds(
        lambda ws, ps, g: Shapes(ws, ps, g) if (ws or ps or g is not None) else None,
        st.lists(walls(), max_size=3),
        st.lists(polygons(), max_size=2),
        st.none() | grids(),
    ),
)
batches = st.lists(worlds, min_size=1, max_size=5)
poses = st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-math.pi, math.pi))


def _rays(n: int, count: int = 23) -> tuple[np.ndarray, np.ndarray]:
    angles = np.linspace(-math.pi, math.pi, count, endpoint=False) + 0.01 * np.arange(n)[:, None]
    return np.cos(angles), np.sin(angles)


@SETTINGS
@given(batches, st.data())
def test_each_row_equals_its_world_alone(shapes: list[Shapes | None], data: st.DataObject) -> None:
    n = len(shapes)
    pose = [data.draw(poses) for _ in range(n)]
    x = np.array([p[0] for p in pose])
    y = np.array([p[1] for p in pose])
    theta = np.array([p[2] for p in pose])
    inflation = np.array([data.draw(st.sampled_from([0.0, 0.05, 0.2])) for _ in range(n)])
    batch = ShapesBatch(shapes)
    sd = batch.min_signed_distance(x, y)
    ux, uy = _rays(n)
    cast = batch.cast(x, y, ux, uy, 2.5)
    bearing, distance, width = batch.perceive(x, y, theta, inflation)
    for j, s in enumerate(shapes):
        own = batch.group_row == j
        if s is None:
            assert sd[j] == math.inf
            assert np.isinf(cast[j]).all()
            assert not own.any()
            continue
        assert sd[j] == s.min_signed_distance(float(x[j]), float(y[j]))
        u = np.column_stack((ux[j], uy[j]))
        assert cast[j].tolist() == s.cast(float(x[j]), float(y[j]), u, 2.5).tolist()
        b, d, w = s.perceive(float(x[j]), float(y[j]), float(theta[j]), float(inflation[j]))
        assert bearing[own].tolist() == b.tolist()
        assert distance[own].tolist() == d.tolist()
        assert width[own].tolist() == w.tolist()
        assert batch.group_local[own].tolist() == list(range(s.n_groups))


@SETTINGS
@given(batches, st.data())
def test_a_subset_is_the_batch_of_its_rows(
    shapes: list[Shapes | None], data: st.DataObject
) -> None:
    n = len(shapes)
    keep = np.array(data.draw(st.lists(st.booleans(), min_size=n, max_size=n)), dtype=bool)
    x = np.linspace(-2.0, 2.0, n)
    y = np.linspace(1.0, -1.5, n)
    whole = ShapesBatch(shapes)
    part = whole.subset(keep)
    again = ShapesBatch([s for s, k in zip(shapes, keep.tolist(), strict=True) if k])
    assert part.rows == int(keep.sum())
    got = part.min_signed_distance(x[keep], y[keep])
    assert got.tolist() == again.min_signed_distance(x[keep], y[keep]).tolist()
    assert got.tolist() == whole.min_signed_distance(x, y)[keep].tolist()


@SETTINGS
@given(st.lists(walls(), min_size=1, max_size=3), st.lists(polygons(), max_size=1), poses)
def test_rows_match_the_slow_twins(ws: list[Wall], ps: list[Polygon], pose) -> None:  # type: ignore[no-untyped-def]
    """The batch's signed distance (sampled twin) and rays (ray marching), row 1 of 2."""
    px, py, theta = pose
    batch = ShapesBatch([Shapes([Wall(9, 9, 9, 9, 0.2)], [], None), Shapes(ws, ps, None)])
    x, y = np.array([0.0, px]), np.array([0.0, py])
    p = (px, py)
    want = min(
        [ref.wall_sd(p, (w.x0, w.y0), (w.x1, w.y1), w.thickness, 1e-3) for w in ws]
        + [ref.polygon_sd(p, poly.points, 1e-3) for poly in ps]
    )
    assume(abs(want) > 2e-3)  # the polygons' sign is unambiguous
    got = float(batch.min_signed_distance(x, y)[1])
    assert abs(got - want) <= 1e-3 + 1e-12

    def unsigned(q: tuple[float, float]) -> float:
        d = [ref.seg_unsigned(q, (w.x0, w.y0), (w.x1, w.y1), w.thickness / 2) for w in ws]
        for poly in ps:
            pts = poly.points
            d += [
                ref.seg_unsigned(q, pts[i], pts[(i + 1) % len(pts)], 0.0) for i in range(len(pts))
            ]
        return min(d)

    assume(want > 1e-2)  # outside everything: marching starts in free space
    u = (math.cos(theta), math.sin(theta))
    cast = batch.cast(x, y, np.array([[1.0], [u[0]]]), np.array([[0.0], [u[1]]]), 20.0)
    marched = ref.march(unsigned, p, u, 20.0, eps=1e-8)
    if math.isinf(marched):
        assert math.isinf(cast[1, 0]) or cast[1, 0] >= 20.0 - 1e-6
    else:
        assert abs(cast[1, 0] - marched) <= 1e-6


@SETTINGS
@given(grids(), grids(), poses, poses)
def test_two_maps_in_one_batch_match_brute_force(g0: GridMap, g1: GridMap, p0, p1) -> None:  # type: ignore[no-untyped-def]
    """Each row's map signed distance against the brute-force twin over every cell."""
    assume(np.asarray(g0.occupied).any() and np.asarray(g1.occupied).any())
    batch = ShapesBatch([Shapes([], [], g0), None, Shapes([], [], g1)])
    x = np.array([p0[0], 0.0, p1[0]])
    y = np.array([p0[1], 0.0, p1[1]])
    sd = batch.min_signed_distance(x, y)
    for j, g in ((0, g0), (2, g1)):
        cells = np.asarray(g.occupied).tolist()
        want = ref.grid_sd((x[j], y[j]), cells, g.resolution, (g.origin_x, g.origin_y))
        assert abs(sd[j] - want) <= 1e-12
    assert sd[1] == math.inf
