"""``fuzzynav bench --dynamic K``: moving obstacles on top of the seeded worlds."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from fuzzynav import cli
from fuzzynav.experiments.bench import BenchConfig, run_bench
from fuzzynav.sim.moving import frozen_scenarios, plan_of
from fuzzynav.worlds import WorldSpec, generate_world
from fuzzynav.worlds.moving import MOTIONS, add_moving_obstacles

CONFIG = BenchConfig(3, 4, ("fuzzy", "apf"), chunk_size=2, dynamic=3)


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.parametrize("motion", MOTIONS)
def test_moving_obstacles_are_seeded_and_leave_the_world_alone(motion: str) -> None:
    spec = WorldSpec()
    world = generate_world(spec, 9, 5)
    moved = add_moving_obstacles(world, spec, 4, motion)
    again = add_moving_obstacles(generate_world(spec, 9, 5), spec, 4, motion)
    assert moved.scenario == again.scenario  # same seed, same obstacles
    assert (
        moved.scenario != add_moving_obstacles(generate_world(spec, 9, 6), spec, 4, motion).scenario
    )
    static = moved.scenario.obstacles[: len(world.scenario.obstacles)]
    assert static == world.scenario.obstacles  # the static world is untouched
    extra = moved.scenario.obstacles[len(static) :]
    agents = moved.scenario.crowd.agents if moved.scenario.crowd is not None else 0
    assert len(extra) + agents == 4
    assert all(c.moving for c in extra)
    if motion != "mixed":
        assert agents == (4 if motion in ("crowd", "social") else 0)  # the two crowd models
        assert all(bool(c.waypoints) == (motion == "waypoints") for c in extra)
    # At t = 0 every moving obstacle is clear of the robot's start and goal.
    frozen = frozen_scenarios([moved.scenario], plan_of([moved.scenario]))[0]
    s = moved.scenario
    for c in frozen.obstacles:
        for px, py in ((s.start.x, s.start.y), (s.goal.x, s.goal.y)):
            assert np.hypot(c.x - px, c.y - py) >= c.radius + s.robot.radius + 0.3 - 1e-9


def test_a_linear_obstacle_crosses_the_start_goal_segment() -> None:
    spec = WorldSpec()
    moved = add_moving_obstacles(generate_world(spec, 2, 0), spec, 3, "linear").scenario
    for c in moved.obstacles[-3:]:
        # Solve y(t) = 0 (start and goal at y = 0): the crossing lies between them in x.
        t = -c.y / c.vy
        assert 2.0 - 1e-9 <= t <= 20.0 + 1e-9
        assert moved.start.x < c.x + c.vx * t < moved.goal.x


def test_dynamic_bench_runs_is_reproducible_and_says_so(tmp_path: Path) -> None:
    assert run_bench(CONFIG, tmp_path / "a", jobs=1, plots=False)
    assert run_bench(CONFIG, tmp_path / "b", jobs=2, plots=False)
    a = (tmp_path / "a" / "results.csv").read_bytes()
    assert a == (tmp_path / "b" / "results.csv").read_bytes()
    rows = _rows(tmp_path / "a" / "results.csv")
    assert len(rows) == 6
    stored = json.loads((tmp_path / "a" / "bench.json").read_text(encoding="utf-8"))
    assert stored["dynamic"] == 3
    assert stored["motion"] == "mixed"
    assert "--dynamic 3 --motion mixed" in (tmp_path / "a" / "summary.md").read_text(
        encoding="utf-8"
    )
    static = BenchConfig(3, 4, ("fuzzy", "apf"), chunk_size=2)
    assert "dynamic" not in json.loads(static.to_json())  # static benches: file as before
    assert run_bench(static, tmp_path / "c", jobs=1, plots=False)
    assert (tmp_path / "c" / "results.csv").read_bytes() != a


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--dynamic", "-1"], "--dynamic: expected an integer >= 0, got -1"),
        (["--motion", "fast"], "invalid choice: 'fast'"),
    ],
)
def test_bad_dynamic_arguments_exit_2(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = cli.main(["bench", "--worlds", "1", "--out", str(tmp_path / "b"), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1
    assert message in err
