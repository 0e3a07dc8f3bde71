"""The packaged worlds/room (walls, a polygon, an image map, a circle) with every controller
and every perception (issue 15's done-when), and its scenario sections' validation."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.controllers.registry import make_controller
from fuzzynav.scenarios.loader import load_scenario, parse_scenario
from fuzzynav.scenarios.schema import ScenarioError
from fuzzynav.scenarios.writer import scenario_to_toml
from fuzzynav.sensors import make_perception
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.sim.simulate import simulate
from fuzzynav.sim.trajectory import OUTCOMES
from fuzzynav.world import World

CONTROLLERS = ("fuzzy", "spf", "fajen-warren", "apf", "dwa", "vfh")
PERCEPTIONS = ("oracle", "sonar", "lidar")


@pytest.fixture(scope="module")
def room():  # type: ignore[no-untyped-def]
    s = load_scenario("worlds/room")
    return replace(s, time_limit=1.5)  # 75 steps each: the test is about running


@pytest.mark.parametrize("perception", PERCEPTIONS)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_room_runs_with_every_controller_and_perception(room, controller, perception) -> None:  # type: ignore[no-untyped-def]
    source = None if perception == "oracle" else make_perception(perception)
    tr = simulate(room, make_controller(controller), perception=source)
    assert tr.outcome in OUTCOMES
    world = World.from_scenario(room)
    xs, ys = np.asarray(tr["x"]), np.asarray(tr["y"])
    gaps = [
        world.point_clearance(float(x), float(y), room.robot.radius)
        for x, y in zip(xs, ys, strict=True)
    ]
    # Every row before the last is clear; a collision is seen at the row it happens.
    assert min(gaps[:-1]) >= 0.0
    assert (gaps[-1] < 0.0) == (tr.outcome == "collision")
    assert np.isfinite(np.asarray(tr["v"])).all()


def test_the_room_is_what_the_file_says() -> None:
    s = load_scenario("worlds/room")
    assert len(s.walls) == 5
    assert len(s.polygons) == 1
    assert s.grid_map is not None
    occ = np.asarray(s.grid_map.occupied)
    assert occ.shape == (100, 40)
    # The lower block (x 2.70..3.00, y -1.00..-0.40): occupied; the free middle: not.
    world = World.from_scenario(s)
    assert world.signed_distance(2.85, -0.7)[-1] < 0.0
    assert world.signed_distance(2.85, 0.0)[-1] > 0.0
    # Nearest occupied point: the upper block's corner (3.04, 0.10).
    assert world.signed_distance(2.85, 0.0)[-1] == pytest.approx(math.hypot(0.19, 0.10))


def test_sensors_see_the_walls() -> None:
    """At the start the lidar's backward beam reads the back wall, 0.99 m away."""
    s = load_scenario("worlds/room")
    from fuzzynav.sensors.scan_perception import scans_at

    scan = scans_at(s, "lidar", [(0.2, 0.0, 0.0)])[0]
    back = int(np.argmin(np.abs(np.abs(scan.angles) - math.pi)))
    off = float(scan.angles[back]) - math.pi
    assert scan.ranges[back] == pytest.approx((1.0 - 0.01) / abs(math.cos(off)), abs=1e-9)


def test_a_batch_of_shape_worlds_runs_as_each_alone(room) -> None:  # type: ignore[no-untyped-def]
    short = replace(room, time_limit=0.5)
    got = simulate_batch([short, short], make_controller("fuzzy"))
    want = simulate(short, make_controller("fuzzy"), record_internals=False)
    for tr in got:
        assert tr.outcome == want.outcome
        assert np.array_equal(np.asarray(tr["x"]), np.asarray(want["x"]))


def test_the_writer_round_trips_the_room(tmp_path: Path) -> None:
    s = load_scenario("worlds/room")
    back = parse_scenario(scenario_to_toml(s), source=str(tmp_path / "x.toml"))
    assert back.walls == s.walls
    assert back.polygons == s.polygons
    assert back.grid_map == s.grid_map


BASE = """
[start]
x = 0.0
y = 0.0
[goal]
x = 3.0
y = 0.0
"""


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (
            "[[polygons]]\npoints = [[1, 0], [2, 0]]",
            "[polygons][0].points: expected at least 3 points",
        ),
        (
            "[[polygons]]\npoints = [[1, 0], [2, 1], [2, 0], [1, 1]]",
            "[polygons][0].points: expected a simple polygon, got edges 0 and 2 crossing",
        ),
        (
            "[[polygons]]\npoints = [[-1, -1], [1, -1], [0, 1]]",
            "[start]: expected a position clear",
        ),
        ("[[walls]]\nstart = [1, 0]\nend = [1, 0]", "[walls][0]: expected start != end"),
        (
            "[[walls]]\nstart = [1, 0]\nend = [1, nan]",
            "[walls][0].end[1]: expected a finite number",
        ),
        ("[[walls]]\nstart = [1, 0]\nstop = [1, 2]", "[walls][0].stop: unknown key"),
        ("[[walls]]\nstart = [3, -1]\nend = [3, 1]", "[goal]: expected a position clear"),
        ('[map]\nimage = "missing.png"\nresolution = 0.1', "[map].image: "),
        ('[map]\nimage = "room.png"', "[map].resolution: missing required key"),
    ],
)
def test_bad_shapes_are_one_line_errors(tmp_path: Path, extra: str, message: str) -> None:
    path = tmp_path / "bad.toml"
    with pytest.raises(ScenarioError) as info:
        parse_scenario(BASE + extra, source=str(path))
    text = str(info.value)
    assert "\n" not in text
    assert text.startswith(str(path))
    assert message in text


def test_an_unreadable_image_names_the_file(tmp_path: Path) -> None:
    (tmp_path / "junk.png").write_bytes(b"not an image")
    with pytest.raises(ScenarioError, match=r"junk.png: expected a PNG or PGM"):
        parse_scenario(
            BASE + '[map]\nimage = "junk.png"\nresolution = 0.1', source=str(tmp_path / "s.toml")
        )


def test_a_ros_map_pair_reads(tmp_path: Path) -> None:
    """map_server YAML + binary PGM: dark pixels occupied, origin at the lower-left corner."""
    pixels = np.full((4, 5), 254, dtype=np.uint8)
    pixels[0, 4] = 0  # the top-right pixel
    (tmp_path / "m.pgm").write_bytes(b"P5\n# made by a test\n5 4\n255\n" + pixels.tobytes())
    (tmp_path / "m.yaml").write_text(
        "image: m.pgm\nresolution: 0.5\norigin: [10.0, 20.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        encoding="utf-8",
    )
    s = parse_scenario(BASE + '[map]\nyaml = "m.yaml"', source=str(tmp_path / "s.toml"))
    assert s.grid_map is not None
    occ = np.asarray(s.grid_map.occupied)
    assert occ.shape == (4, 5)
    assert occ.sum() == 1
    assert occ[3, 4]  # top image row is the grid's last row
    world = World.from_scenario(s)
    assert world.signed_distance(12.25, 21.75)[-1] < 0.0  # centre of cell (4, 3)


def test_the_png_reader_agrees_with_pillow(tmp_path: Path) -> None:
    """Grey, RGB, RGBA and palette PNGs (Pillow chooses the filters) read as Pillow reads them."""
    pil = pytest.importorskip("PIL.Image")
    from fuzzynav.maps import read_image

    rng = np.random.default_rng(3)
    grey = (rng.random((23, 31)) * 255).astype(np.uint8)
    grey[5:9] = 0
    img = pil.fromarray(grey)
    for mode in ("L", "RGB", "RGBA", "P"):
        path = tmp_path / f"{mode}.png"
        img.convert(mode).save(path, optimize=mode == "P")
        back = np.asarray(pil.open(path).convert("RGB"), dtype=np.float64).mean(axis=2) / 255.0
        assert np.allclose(read_image(path), back, atol=1e-12), mode


def test_the_trajectory_figure_draws_every_kind(room) -> None:  # type: ignore[no-untyped-def]
    from fuzzynav.viz.trajectory import plot_trajectory

    tr = simulate(replace(room, time_limit=0.2), make_controller("fuzzy"))
    fig = plot_trajectory(tr, room)
    ax = fig.axes[0]
    gids = [a.get_gid() for a in (*ax.patches, *ax.lines, *ax.images)]
    assert gids.count("wall") == 5
    assert gids.count("polygon") == 1
    assert gids.count("map") == 1
    xmin, xmax = ax.get_xlim()
    assert xmin < -0.8 < 4.8 < xmax  # the walls are in view
