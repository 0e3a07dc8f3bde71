"""fuzzynav.geometry against its slow twins (tests/reference/slow_geometry.py), by hypothesis."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from fuzzynav.geometry import Shapes
from fuzzynav.perception import OraclePerception
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, GridMap, Polygon, Scenario, Wall
from fuzzynav.world import World
from tests.reference import slow_geometry as ref

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
coords = st.integers(-32, 32).map(lambda i: i / 16.0)
angles = st.floats(-math.pi, math.pi, allow_nan=False)


@st.composite
def walls(draw: st.DrawFn) -> Wall:
    x0, y0, x1, y1 = (draw(coords) for _ in range(4))
    thickness = draw(st.sampled_from([0.0, 0.0, 0.05, 0.3]))
    if (x0, y0) == (x1, y1) and thickness == 0.0:
        thickness = 0.1
    return Wall(x0, y0, x1, y1, thickness)


@st.composite
def polygons(draw: st.DrawFn) -> Polygon:
    """Star-shaped (so simple) polygons, convex or not, 3 to 8 points."""
    n = draw(st.integers(3, 8))
    cx, cy = draw(coords), draw(coords)
    cuts = sorted(draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n, unique=True)))
    assume(all(b - a > 0.02 for a, b in itertools.pairwise(cuts)))
    assume(1.0 - cuts[-1] + cuts[0] > 0.02)
    radii = draw(st.lists(st.floats(0.2, 1.5), min_size=n, max_size=n))
    pts = tuple(
        (cx + r * math.cos(2 * math.pi * c), cy + r * math.sin(2 * math.pi * c))
        for c, r in zip(cuts, radii, strict=True)
    )
    return Polygon(pts)


@st.composite
def grids(draw: st.DrawFn) -> GridMap:
    rows, cols = draw(st.integers(1, 7)), draw(st.integers(1, 7))
    cells = draw(st.lists(st.booleans(), min_size=rows * cols, max_size=rows * cols))
    occ = np.array(cells, dtype=bool).reshape(rows, cols)
    res = draw(st.sampled_from([0.1, 0.25, 0.3]))
    return GridMap(occ, res, draw(coords), draw(coords))


points = st.tuples(st.floats(-3, 3), st.floats(-3, 3))


@SETTINGS
@given(walls(), points)
def test_wall_signed_distance_matches_the_sampled_twin(wall: Wall, p: tuple[float, float]) -> None:
    got = Shapes([wall], [], None).signed_distance(*p)
    want = ref.wall_sd(p, (wall.x0, wall.y0), (wall.x1, wall.y1), wall.thickness, 1e-3)
    assert got.shape == (1,)
    assert want - 1e-3 <= got[0] <= want + 1e-12


@SETTINGS
@given(polygons(), points)
def test_polygon_signed_distance_matches_the_sampled_twin(
    poly: Polygon, p: tuple[float, float]
) -> None:
    want = ref.polygon_sd(p, poly.points, 1e-3)
    assume(abs(want) > 2e-3)  # the sign is unambiguous
    got = Shapes([], [poly], None).signed_distance(*p)[0]
    assert abs(got - want) <= 1e-3


@SETTINGS
@given(grids(), points)
def test_grid_signed_distance_is_exact(grid: GridMap, p: tuple[float, float]) -> None:
    assume(np.asarray(grid.occupied).any())
    cells = np.asarray(grid.occupied).tolist()
    want = ref.grid_sd(p, cells, grid.resolution, (grid.origin_x, grid.origin_y))
    got = Shapes([], [], grid).signed_distance(*p)[0]
    assert got == pytest.approx(want, abs=1e-12)


def _march_check(shapes: Shapes, unsigned, origin, theta: float, max_range: float) -> None:  # type: ignore[no-untyped-def]
    u = (math.cos(theta), math.sin(theta))
    got = float(shapes.cast(origin[0], origin[1], np.array([u]), max_range)[0])
    want = ref.march(unsigned, origin, u, max_range, eps=1e-8)
    if math.isinf(want):
        assert math.isinf(got) or got >= max_range - 1e-6
    else:
        assert got == pytest.approx(want, abs=1e-6)


@SETTINGS
@given(st.lists(walls(), min_size=1, max_size=3), points, angles)
def test_wall_ray_casting_matches_ray_marching(ws: list[Wall], p, theta: float) -> None:  # type: ignore[no-untyped-def]
    def unsigned(q: tuple[float, float]) -> float:
        return min(ref.seg_unsigned(q, (w.x0, w.y0), (w.x1, w.y1), w.thickness / 2) for w in ws)

    assume(unsigned(p) > 1e-3)
    _march_check(Shapes(ws, [], None), unsigned, p, theta, 20.0)


@SETTINGS
@given(polygons(), points, angles)
def test_polygon_ray_casting_matches_ray_marching(poly: Polygon, p, theta: float) -> None:  # type: ignore[no-untyped-def]
    pts = poly.points
    n = len(pts)

    def unsigned(q: tuple[float, float]) -> float:
        return min(ref.seg_unsigned(q, pts[i], pts[(i + 1) % n], 0.0) for i in range(n))

    assume(ref.polygon_sd(p, pts, 1e-3) > 1e-2)
    _march_check(Shapes([], [poly], None), unsigned, p, theta, 20.0)


@SETTINGS
@given(grids(), points, angles, st.sampled_from([math.inf, 1.0, 2.5]))
def test_grid_ray_casting_matches_ray_marching(grid: GridMap, p, theta: float, rng_max) -> None:  # type: ignore[no-untyped-def]
    cells = np.asarray(grid.occupied).tolist()
    origin = (grid.origin_x, grid.origin_y)

    def unsigned(q: tuple[float, float]) -> float:
        return ref.grid_unsigned(q, cells, grid.resolution, origin)

    assume(unsigned(p) > 1e-3)
    _march_check(Shapes([], [], grid), unsigned, p, theta, rng_max if rng_max < 20 else 20.0)


def test_a_ray_from_inside_reads_zero() -> None:
    shapes = Shapes(
        [Wall(0, 0, 1, 0, 0.2)],
        [Polygon(((3, 0), (4, 0), (4, 1)))],
        GridMap(np.ones((1, 1), bool), 1.0, 6.0, 0.0),
    )
    u = np.array([[1.0, 0.0], [0.0, 1.0]])
    for origin in ((0.5, 0.05), (3.9, 0.5), (6.5, 0.5)):
        assert shapes.cast(origin[0], origin[1], u).tolist() == [0.0, 0.0]


@SETTINGS
@given(st.lists(walls(), max_size=2), st.lists(polygons(), max_size=2), st.none() | grids(), points)
def test_batched_equals_single(ws, ps, grid, p) -> None:  # type: ignore[no-untyped-def]
    """Many rays (points) at once give what each ray (point) gives alone."""
    assume(ws or ps or grid is not None)
    shapes = Shapes(ws, ps, grid)
    theta = np.linspace(-math.pi, math.pi, 37)
    u = np.column_stack((np.cos(theta), np.sin(theta)))
    many = shapes.cast(p[0], p[1], u, 3.0)
    one = [float(shapes.cast(p[0], p[1], u[k : k + 1], 3.0)[0]) for k in range(u.shape[0])]
    assert many.tolist() == one
    xs = np.array([p[0], p[0] + 0.3, -p[0]])
    ys = np.array([p[1], p[1] - 0.2, p[1]])
    sd = shapes.signed_distance(xs, ys)
    for k in range(3):
        assert sd[k].tolist() == shapes.signed_distance(xs[k], ys[k]).tolist()


@SETTINGS
@given(st.floats(0.05, 1.0), points, angles, st.floats(0.0, 0.2))
def test_a_point_wall_is_seen_as_the_circle_it_is(r: float, p, theta: float, infl: float) -> None:  # type: ignore[no-untyped-def]
    """A wall of length 0 and thickness 2 r: bearing and width of the circle of radius r."""
    assume(math.hypot(p[0] - 0.4, p[1] + 0.2) > r + 0.01)
    bearing, distance, width = Shapes([Wall(0.4, -0.2, 0.4, -0.2, 2 * r)], [], None).perceive(
        p[0], p[1], theta, infl
    )
    d_c = math.hypot(p[0] - 0.4, p[1] + 0.2)
    want_b = (math.atan2(-0.2 - p[1], 0.4 - p[0]) - theta + math.pi) % (2 * math.pi) - math.pi
    assert distance[0] == pytest.approx(d_c - r, abs=1e-12)
    assert math.cos(bearing[0] - want_b) == pytest.approx(1.0, abs=1e-12)
    assert width[0] == pytest.approx(min(2 * math.atan2(r + infl, d_c), math.pi / 2), abs=1e-12)


@SETTINGS
@given(polygons(), points, st.floats(0.5, 5.0))
def test_the_interval_holds_every_visible_point(poly: Polygon, p, seen: float) -> None:  # type: ignore[no-untyped-def]
    """Uninflated, every boundary point within range lies within width / 2 of the bearing."""
    assume(ref.polygon_sd(p, poly.points, 1e-3) > 0.05)
    bearing, distance, width = Shapes([], [poly], None).perceive(p[0], p[1], 0.0, 0.0, seen)
    assume(width[0] < math.pi / 2 - 1e-9)  # not capped
    pts = poly.points
    n = len(pts)
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        for k in range(21):
            q = (a[0] + (b[0] - a[0]) * k / 20, a[1] + (b[1] - a[1]) * k / 20)
            if math.hypot(q[0] - p[0], q[1] - p[1]) <= seen:
                off = math.atan2(q[1] - p[1], q[0] - p[0]) - bearing[0]
                off = (off + math.pi) % (2 * math.pi) - math.pi
                assert abs(off) <= width[0] / 2 + 1e-9
    near = min(ref.seg_unsigned(p, pts[i], pts[(i + 1) % n], 0.0) for i in range(n))
    assert distance[0] == pytest.approx(near, abs=1e-12)


def test_a_long_wall_is_seen_as_its_part_in_range() -> None:
    """A 100 m wall 1 m to the left, seen within 4 m: bearing straight left, width capped."""
    bearing, distance, width = Shapes([Wall(-50, 1, 50, 1)], [], None).perceive(0, 0, 0, 0.0, 4.0)
    assert distance[0] == pytest.approx(1.0)
    assert bearing[0] == pytest.approx(math.pi / 2)
    assert width[0] == pytest.approx(math.pi / 2)  # capped: 2 acos(1/4) > pi / 2
    # From the wall's end only its first sqrt(15) m are in range.
    b2, _, w2 = Shapes([Wall(0, 1, 50, 1)], [], None).perceive(0, 0, 0, 0.0, 4.0)
    far = math.atan2(1.0, math.sqrt(15.0))
    assert w2[0] == pytest.approx(math.pi / 2 - far, abs=1e-12)
    assert b2[0] == pytest.approx(0.5 * (math.pi / 2 + far), abs=1e-12)
    # Within the default 1 m, a wall exactly 1 m away is one point: width 0 uninflated.
    _, _, w3 = Shapes([Wall(-50, 1, 50, 1)], [], None).perceive(0, 0, 0, 0.0)
    assert w3[0] == pytest.approx(0.0, abs=1e-6)


def _scenario(**kw: object) -> Scenario:
    return Scenario(name="t", start=Pose(0.0, 0.0, 0.0), goal=Goal(3.0, 0.0), **kw)  # type: ignore[arg-type]


def test_world_and_perception_take_every_kind() -> None:
    grid = GridMap(np.ones((2, 2), bool), 0.1, 2.0, -0.1)
    s = _scenario(
        obstacles=(Circle(1.0, 1.0, 0.1),),
        walls=(Wall(0.5, -1, 0.5, -0.3),),
        polygons=(Polygon(((1.5, 0.3), (1.7, 0.3), (1.6, 0.5))),),
        grid_map=grid,
    )
    world = World.from_scenario(s)
    assert world.n_obstacles == 4
    d = world.signed_distance(2.1, 0.0)
    assert d.shape == (4,)
    assert d[3] < 0  # inside the map's cells
    assert bool(world.collides(2.1, 0.0, 0.05))
    assert world.point_clearance(0.0, 0.0, 0.05) == pytest.approx(
        float(world.clearance(0.0, 0.0, 0.05))
    )
    obs = OraclePerception.from_scenario(s)(Pose(0.0, 0.0, 0.0))
    assert obs.n_obstacles == 4  # circle, wall, polygon, one map component
    assert obs.obstacle_radius.tolist()[1:] == [0.0, 0.0, 0.0]
    assert obs.scan is not None
    assert obs.is_finite()
