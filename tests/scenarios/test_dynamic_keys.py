"""Scenario keys of moving obstacles: read, refused in one line, written back exactly."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from tests.strategies import lattice_points, waypoint_loops

from fuzzynav.scenarios.loader import parse_scenario
from fuzzynav.scenarios.model import Circle, CrowdSpec
from fuzzynav.scenarios.schema import ScenarioError
from fuzzynav.scenarios.writer import scenario_to_toml

HEAD = """
[start]
x = 0.0
y = 0.0
[goal]
x = 4.0
y = 0.0
"""


def _obstacle(extra: str) -> str:
    return HEAD + f"[[obstacles]]\nx = 2.0\ny = 1.0\nradius = 0.2\n{extra}\n"


def _refused(text: str) -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, source="s.toml")
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("s.toml: ")
    return message


def test_moving_keys_are_read() -> None:
    s = parse_scenario(_obstacle("vx = 0.5\nvy = -0.25"))
    assert s.obstacles[0] == Circle(2.0, 1.0, 0.2, 0.5, -0.25)
    assert s.dynamic
    loop = parse_scenario(_obstacle("waypoints = [[3, 1], [3.0, 2.0]]\nspeed = 0.4"))
    assert loop.obstacles[0].waypoints == ((3.0, 1.0), (3.0, 2.0))
    assert loop.obstacles[0].speed == 0.4
    crowd = parse_scenario(HEAD + "[crowd]\nagents = 4\nseed = 2\nregion = [0, -1, 4, 1]\n")
    assert crowd.crowd == CrowdSpec(agents=4, seed=2, region=(0.0, -1.0, 4.0, 1.0))
    assert not parse_scenario(_obstacle("")).dynamic


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        ('vx = "fast"', "[obstacles][0].vx: expected a finite number, got"),
        ("vy = nan", "[obstacles][0].vy: expected a finite number, got nan"),
        ("speed = 0.5", "[obstacles][0].speed: expected waypoints beside it"),
        ("waypoints = [[3, 1]]", "[obstacles][0].speed: missing required key"),
        ("waypoints = [[3, 1]]\nspeed = 0", "[obstacles][0].speed: expected a number > 0, got 0"),
        ("waypoints = [[3, 1]]\nspeed = -1.0", "expected a number > 0, got -1.0"),
        (
            "waypoints = []\nspeed = 1",
            "[obstacles][0].waypoints: expected an array of at least one",
        ),
        ("waypoints = [3, 1]\nspeed = 1", "[obstacles][0].waypoints[0]: expected a point [x, y]"),
        ("waypoints = [[3, 1, 2]]\nspeed = 1", "[obstacles][0].waypoints[0]: expected a point"),
        ("waypoints = [[3, inf]]\nspeed = 1", "[obstacles][0].waypoints[0]: expected a point"),
        ("waypoints = [[3, true]]\nspeed = 1", "[obstacles][0].waypoints[0]: expected a point"),
        ("waypoints = [[2, 1], [3, 1]]\nspeed = 1", "waypoints[0]: expected a point different"),
        ("waypoints = [[3, 1], [3, 1]]\nspeed = 1", "waypoints[1]: expected a point different"),
        ("waypoints = [[3, 1]]\nspeed = 1\nvx = 0.1", "expected either vx, vy"),
        ("waypoint = [[3, 1]]", "[obstacles][0].waypoint: unknown key; did you mean 'waypoints'?"),
    ],
)
def test_bad_motion_keys_are_refused_in_one_line(extra: str, expected: str) -> None:
    assert expected in _refused(_obstacle(extra))


@pytest.mark.parametrize(
    ("crowd", "expected"),
    [
        ('model = "helbing"', "[crowd].model: expected one of: orca, social, got"),
        ("agents = 2.5", "[crowd].agents: expected an integer, got 2.5"),
        ("agents = -1", "[crowd].agents: expected a number >= 0, got -1"),
        ("agents = 100000", "[crowd].agents: expected at most 500, got 100000"),
        ("radius = 0", "[crowd].radius: expected a number > 0, got 0"),
        ("region = [0, 0, 0, 1]", "[crowd].region: expected [x_min, y_min, x_max, y_max]"),
        ("region = [0, 0, 1]", "[crowd].region: expected [x_min, y_min, x_max, y_max]"),
        ("max_neighbors = 0", "[crowd].max_neighbors: expected a number >= 1, got 0"),
        ("agent = 3", "[crowd].agent: unknown key; did you mean 'agents'?"),
    ],
)
def test_bad_crowd_keys_are_refused_in_one_line(crowd: str, expected: str) -> None:
    assert expected in _refused(HEAD + f"[crowd]\n{crowd}\n")


def test_the_start_is_checked_against_where_the_circle_is_at_t0() -> None:
    message = _refused(HEAD + "[[obstacles]]\nx = 0.1\ny = 0.0\nradius = 0.2\nvx = 1.0\n")
    assert "[start]: expected a position clear of every obstacle" in message


def test_the_command_line_refuses_a_bad_file_with_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(_obstacle("waypoints = [[3, 1]]\nspeed = -2"), encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "fuzzynav", "run", str(bad), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1
    assert "[obstacles][0].speed" in done.stderr
    assert not (tmp_path / "o").exists()


@given(waypoint_loops(), lattice_points, st.integers(0, 9), st.integers(0, 2**31))
def test_moving_scenarios_round_trip(loop: tuple, velocity: tuple, agents: int, seed: int) -> None:
    start, points, speed = loop
    base = parse_scenario(HEAD)
    scenario = dataclasses.replace(
        base,
        obstacles=(
            Circle(2.0, 3.0, 0.2, velocity[0], velocity[1]),
            Circle(
                start[0] + 10,
                start[1],
                0.1,
                waypoints=tuple((x + 10, y) for x, y in points),
                speed=speed,
            ),
        ),
        crowd=CrowdSpec(agents=agents, seed=seed, radius=0.1, region=(-1.0, -2.0, 5.0, 2.5)),
    )
    back = parse_scenario(scenario_to_toml(scenario))
    assert dataclasses.replace(back, source="") == dataclasses.replace(scenario, source="")


def test_a_static_scenario_is_written_as_before() -> None:
    text = scenario_to_toml(parse_scenario(_obstacle("")))
    assert "vx" not in text
    assert "waypoints" not in text
    assert "[crowd]" not in text
