"""The corridor, utrap and barn families (issue 15): reproducible, valid, written as scenario
files that load and run with every controller, with BARN's five measures; circle worlds
unchanged."""

from __future__ import annotations

import csv
import hashlib
import itertools
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzynav.cli import main
from fuzzynav.controllers.registry import make_controller
from fuzzynav.maps import occupancy, read_image
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Goal, Scenario, Wall
from fuzzynav.sim.simulate import simulate
from fuzzynav.sim.trajectory import OUTCOMES
from fuzzynav.world import World
from fuzzynav.worlds import WorldSpec
from fuzzynav.worlds.families import FAMILIES, family_generate, family_world
from fuzzynav.worlds.grid_path import map_clear
from fuzzynav.worlds.measures import RANGE, measure_world, path_samples, ray_lengths
from fuzzynav.worlds.png import grid_png
from fuzzynav.worlds.shaped import PARTITION, U_THICKNESS, family_rng, generate_shaped
from fuzzynav.worlds.shortest_path import Segment, ShortestPath

SHAPED = ("corridor", "utrap", "barn")
CONTROLLERS = ("fuzzy", "spf", "fajen-warren", "apf", "dwa", "vfh")
SPEC = WorldSpec()


@pytest.fixture(scope="module")
def worlds():  # type: ignore[no-untyped-def]
    """World 0 of seed 0 of each shaped family (drawing one takes seconds: the grid path)."""
    return {f: family_generate(f, SPEC, 0, 0) for f in SHAPED}


def _check_valid(world) -> None:  # type: ignore[no-untyped-def]
    s = world.scenario
    w = World.from_scenario(s)
    rr = s.robot.radius
    # Start and goal clear of every obstacle inflated by the robot radius.
    assert w.point_clearance(s.start.x, s.start.y, rr) >= 0.0
    assert w.point_clearance(s.goal.x, s.goal.y, rr) >= 0.0
    # A path for the inflated robot that ends on the goal. Among walls and polygons it is
    # the exact tangent path, whose vertices lie on the inflated obstacles' boundary (so
    # their clearance is 0 to rounding, 1e-16 here); on maps a path of free cell centres.
    assert world.path.exists
    assert math.isfinite(world.path.length)
    pts = world.path.polyline()
    assert (w.clearance(pts[:, 0], pts[:, 1], rr) >= -1e-9).all()
    assert math.hypot(pts[-1, 0] - s.goal.x, pts[-1, 1] - s.goal.y) <= s.goal.tolerance + 1e-9
    # The field's edges (or a corridor inside them) enclose the robot.
    box = SPEC.box
    assert (pts[:, 0] > box.x_min).all()
    assert (pts[:, 0] < box.x_max).all()
    assert (pts[:, 1] > box.y_min).all()
    assert (pts[:, 1] < box.y_max).all()
    d = world.difficulty
    assert 0.0 <= d.density < 1.0
    assert d.narrowest_gap >= 2.0 * rr - 1e-9  # a passage the robot fits through
    assert d.shortest_path == world.path.length
    m = world.measures
    assert m is not None
    assert 0.0 < m.closest_obstacle <= RANGE
    assert 2.0 * rr <= m.characteristic_dimension <= 2.0 * RANGE
    assert 0.0 < m.visibility <= RANGE
    assert 0.0 <= m.dispersion <= 16.0
    assert m.tortuosity >= 1.0 - 1e-9
    assert s.meta["family"] in SHAPED


@pytest.mark.parametrize("family", SHAPED)
def test_a_family_world_is_valid_and_measured(worlds, family: str) -> None:  # type: ignore[no-untyped-def]
    _check_valid(worlds[family])


@settings(
    max_examples=2,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(family=st.sampled_from(SHAPED), index=st.integers(1, 2**40))
def test_any_index_gives_a_valid_world(family: str, index: int) -> None:
    _check_valid(generate_shaped(family, SPEC, 7, index))


@pytest.mark.parametrize("family", SHAPED)
def test_a_world_is_its_seed_and_index(worlds, family: str) -> None:  # type: ignore[no-untyped-def]
    again = family_generate(family, SPEC, 0, 0)
    first = worlds[family]
    assert again.scenario == first.scenario
    assert again.path == first.path
    assert again.measures == first.measures
    # Another index, seed or family draws from another stream (hypothesis draws whole worlds).
    draws = {
        (f, seed, i): family_rng(f, seed, i).random(4).tobytes()
        for f in SHAPED
        for seed in (0, 1)
        for i in (0, 1)
    }
    assert len(set(draws.values())) == len(draws)


def test_corridor_doorways_are_wide_enough(worlds) -> None:  # type: ignore[no-untyped-def]
    s = worlds["corridor"].scenario
    partitions = [w for w in s.walls if w.thickness == PARTITION]
    assert partitions
    for x in {w.x0 for w in partitions}:
        pieces = sorted((min(w.y0, w.y1), max(w.y0, w.y1)) for w in partitions if w.x0 == x)
        # Clear gaps between the pieces' rounded ends (or a piece and the corridor's edge).
        gaps = [b[0] - a[1] - PARTITION for a, b in itertools.pairwise(pieces)]
        edges = [w.y0 for w in s.walls if w.thickness == 0.0 and w.y0 == w.y1]
        gaps += [pieces[0][0] - 0.5 * PARTITION - min(edges)]
        gaps += [max(edges) - pieces[-1][1] - 0.5 * PARTITION]
        doors = [g for g in gaps if g > 1e-9]
        assert doors
        assert min(doors) >= 0.25 - 1e-9


def test_the_utrap_is_a_concave_u_before_the_goal(worlds) -> None:  # type: ignore[no-untyped-def]
    s = worlds["utrap"].scenario
    (poly,) = s.polygons
    pts = np.asarray(poly.points)
    assert pts.shape == (8, 2)
    xs = pts[:, 0]
    assert s.start.x < xs.min()
    assert xs.max() < s.goal.x
    w = World.from_scenario(s)
    # The U's inside (between its arms) is free; its arms are U_THICKNESS thick.
    cx, cy = 0.5 * (xs.min() + xs.max()), 0.5 * (pts[:, 1].min() + pts[:, 1].max())
    assert float(w.signed_distance(cx, cy)[-1]) > 0.0
    assert pts[:, 1].max() - pts[:, 1].min() > 2.0 * U_THICKNESS


def test_barn_maps_clear_start_and_goal_and_fill_between(worlds) -> None:  # type: ignore[no-untyped-def]
    s = worlds["barn"].scenario
    occ = np.asarray(s.grid_map.occupied)
    assert occ.shape == (80, 120)  # 6 x 4 m of 5 cm cells
    assert 0.02 < occ.mean() < 0.5
    w = World.from_scenario(replace(s, walls=()))
    assert float(w.signed_distance(s.start.x, s.start.y)[-1]) >= 0.3
    assert float(w.signed_distance(s.goal.x, s.goal.y)[-1]) >= 0.3


def test_map_clear_is_the_signed_distance_decision(worlds) -> None:  # type: ignore[no-untyped-def]
    """The grid path's local test against the slow one: distance to every boundary run."""
    rng = np.random.default_rng(1)
    for s in (worlds["barn"].scenario, load_scenario("worlds/room")):
        px = rng.uniform(-1.5, 6.0, 1500)
        py = rng.uniform(-2.5, 3.0, 1500)
        for rr in (0.05, 0.03, 0.12):
            slow = World.from_scenario(replace(s, walls=(), polygons=(), obstacles=()))
            expected = slow.clearance(px, py, rr) >= 0.0
            assert s.grid_map is not None
            assert (map_clear(s.grid_map, px, py, rr) == expected).all()


def _march(world: World, x: float, y: float, u: np.ndarray) -> float:
    """Slow twin of a ray cast: sphere tracing (step by the distance to the nearest surface,
    which cannot overshoot one) until that distance is below 1e-7 m."""
    t = 0.0
    for _ in range(200_000):
        d = world.signed_distance(x + t * u[0], y + t * u[1])
        gap = float(d.min()) if d.shape[-1] else RANGE
        if gap <= 1e-7:
            return t
        t += gap
        if t >= RANGE:
            return RANGE
    raise AssertionError("sphere tracing did not converge")


@pytest.mark.parametrize("family", SHAPED)
def test_ray_lengths_agree_with_ray_marching(worlds, family: str) -> None:  # type: ignore[no-untyped-def]
    s = worlds[family].scenario
    w = World.from_scenario(s)
    angles = np.linspace(0.0, 2.0 * math.pi, 7, endpoint=False) + 0.1
    dirs = np.column_stack((np.cos(angles), np.sin(angles)))
    for x, y in path_samples(worlds[family].path)[::25].tolist():
        exact = ray_lengths(w, x, y, dirs)
        slow = [_march(w, x, y, u) for u in dirs]
        assert np.allclose(exact, slow, atol=2e-3)


def test_measures_of_a_straight_corridor_are_its_closed_form() -> None:
    """Walls at y = +-0.5 m, a path along y = 0: every measure by hand."""
    walls = (Wall(-10.0, -0.5, 20.0, -0.5), Wall(-10.0, 0.5, 20.0, 0.5))
    s = Scenario("c", Pose(0.0, 0.0, 0.0), Goal(4.0, 0.0), walls=walls)
    path = ShortestPath(4.0, (Segment(0.0, 0.0, 4.0, 0.0),))
    m = measure_world(World.from_scenario(s), path)
    assert m.closest_obstacle == pytest.approx(0.5)
    assert m.characteristic_dimension == pytest.approx(1.0)  # the vertical chord
    angles = 2.0 * math.pi * np.arange(16) / 16
    sin = np.abs(np.sin(angles))
    rays = np.where(sin > 1e-12, np.minimum(0.5 / np.where(sin > 0, sin, 1), RANGE), RANGE)
    assert m.visibility == pytest.approx(float(rays.mean()))
    # Within 0.5 m only the two rays straight up and down hit: four changes round the circle.
    assert m.dispersion == pytest.approx(4.0)
    assert m.tortuosity == pytest.approx(1.0)


def test_walled_worlds_gain_the_measures_circles_do_not() -> None:
    from fuzzynav.worlds import generate_world

    world = generate_world(SPEC, 0, 4)
    assert world.measures is None
    assert "family" not in world.scenario.meta
    walled = family_world("walled", world, SPEC)
    assert walled.measures is not None
    assert walled.scenario.meta["family"] == "walled"
    assert walled.difficulty == world.difficulty
    with pytest.raises(ValueError, match="family_generate"):
        family_world("barn", world, SPEC)
    assert set(SHAPED) < set(FAMILIES)


def test_the_png_reads_back_as_the_grid(worlds, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    grid = worlds["barn"].scenario.grid_map
    path = tmp_path / "m.png"
    path.write_bytes(grid_png(grid))
    assert (occupancy(read_image(path), 0.5) == np.asarray(grid.occupied)).all()


@pytest.mark.parametrize("family", SHAPED)
def test_written_worlds_load_and_run_with_every_controller(  # type: ignore[no-untyped-def]
    worlds, family: str, tmp_path: Path
) -> None:
    out = tmp_path / family
    assert main(["worlds", "--n", "1", "--seed", "0", "--out", str(out), "--family", family,
                 "--quiet"]) == 0  # fmt: skip
    rows = list(csv.DictReader((out / "index.csv").open()))
    assert len(rows) == 1
    assert rows[0]["family"] == family
    for key in ("closest_obstacle", "visibility", "dispersion", "characteristic_dimension"):
        assert math.isfinite(float(rows[0][key]))
    s = load_scenario(out / "world_0000.toml")
    assert (out / "world_0000.png").exists() == (family == "barn")
    drawn = worlds[family].scenario
    assert s.walls == drawn.walls
    assert s.polygons == drawn.polygons
    if family == "barn":
        assert s.grid_map is not None
        assert drawn.grid_map is not None
        assert (np.asarray(s.grid_map.occupied) == np.asarray(drawn.grid_map.occupied)).all()
    assert s.meta["shortest_path"] == drawn.meta["shortest_path"]
    short = replace(s, time_limit=0.5)
    world = World.from_scenario(short)
    for name in CONTROLLERS:
        tr = simulate(short, make_controller(name))
        assert tr.outcome in OUTCOMES
        xs, ys = np.asarray(tr["x"]), np.asarray(tr["y"])
        assert np.isfinite(xs).all()
        assert np.isfinite(np.asarray(tr["v"])).all()
        gaps = [
            world.point_clearance(float(x), float(y), s.robot.radius)
            for x, y in zip(xs, ys, strict=True)
        ]
        assert min(gaps[:-1]) >= 0.0


# Digests of `fuzzynav worlds --n 5 --seed 0` written by main before the families
# (`git archive main` at 022d6fc, run with PYTHONPATH): the default output must not change.
MAIN_WORLDS = {
    "index.csv": "c2257cb54c0c40bb8ca3208def9105bc",
    "world_0000.toml": "83bb39b6cb949f95d7f4436488a30192",
    "world_0001.toml": "56ad887888c994f7bde2bf385b1b9752",
    "world_0002.toml": "dde8a01ba95d2bb53467b8fa0a93ecf9",
    "world_0003.toml": "e1b36c68f0d396fee222e626cbe45e20",
    "world_0004.toml": "5f67623193e2b610543d9f904023e6f5",
}


def test_default_worlds_output_is_unchanged(tmp_path: Path) -> None:
    assert main(["worlds", "--n", "5", "--seed", "0", "--out", str(tmp_path), "--quiet"]) == 0
    got = {p.name: hashlib.md5(p.read_bytes()).hexdigest() for p in tmp_path.iterdir()}
    assert got == MAIN_WORLDS
