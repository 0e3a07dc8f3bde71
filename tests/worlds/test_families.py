"""World families (fuzzynav.worlds.families): walled worlds and the bench's --family."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fuzzynav.errors import InputValueError
from fuzzynav.experiments.bench import BenchConfig, command
from fuzzynav.world import World
from fuzzynav.worlds import WorldSpec, generate_world
from fuzzynav.worlds.difficulty import optimal_path
from fuzzynav.worlds.families import check_family, family_optimal_path, family_world


@pytest.mark.parametrize("index", [0, 3])
def test_a_walled_world_is_its_circle_world_inside_the_field(index: int) -> None:
    spec = WorldSpec()
    world = generate_world(spec, 0, index)
    walled = family_world("walled", world, spec)
    assert walled.scenario.obstacles == world.scenario.obstacles
    assert len(walled.scenario.walls) == 4
    assert walled.difficulty == world.difficulty
    box = spec.box
    ends = {(w.x0, w.y0) for w in walled.scenario.walls}
    assert ends == {
        (box.x_min, box.y_min),
        (box.x_max, box.y_min),
        (box.x_max, box.y_max),
        (box.x_min, box.y_max),
    }
    # The walls bound the field: just outside an edge the clearance is negative.
    w = World.from_scenario(walled.scenario)
    assert float(w.clearance(box.x_min + 0.01, 0.5 * (box.y_min + box.y_max), 0.05)) < 0.0
    # L_opt kept in the field is at least the open plane's, and its path stays inside.
    boxed = family_optimal_path("walled", walled, spec)
    assert boxed.length >= optimal_path(world.scenario).length - 1e-9
    pts = boxed.polyline()
    rr = spec.robot.radius
    assert (pts[:, 0] >= box.x_min + rr - 1e-6).all()
    assert (pts[:, 0] <= box.x_max - rr + 1e-6).all()
    assert (pts[:, 1] >= box.y_min + rr - 1e-6).all()
    assert (pts[:, 1] <= box.y_max - rr + 1e-6).all()
    assert np.isfinite(boxed.length)


def test_circles_is_the_unchanged_default() -> None:
    spec = WorldSpec()
    world = generate_world(spec, 0, 1)
    assert family_world("circles", world, spec) is world
    assert family_optimal_path("circles", world, spec) == optimal_path(world.scenario)
    config = BenchConfig(40, 0, ("fuzzy",))
    assert "family" not in json.loads(config.to_json())  # old benches resume as they were
    assert "--family" not in command(config)
    walled = BenchConfig(40, 0, ("fuzzy",), family="walled")
    assert json.loads(walled.to_json())["family"] == "walled"
    assert "--family walled" in command(walled)


def test_an_unknown_family_says_what_it_knows() -> None:
    families = r"\(families: circles, walled, corridor, utrap, barn\)"
    with pytest.raises(InputValueError, match=r"did you mean 'walled'\? " + families):
        check_family("wallled")


def test_a_walled_world_file_reads_back(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from fuzzynav.scenarios.loader import load_scenario
    from fuzzynav.scenarios.writer import write_scenario

    spec = WorldSpec()
    walled = family_world("walled", generate_world(spec, 0, 2), spec)
    back = load_scenario(write_scenario(walled.scenario, tmp_path / "w.toml"))
    assert back.walls == walled.scenario.walls
    assert back.obstacles == walled.scenario.obstacles
