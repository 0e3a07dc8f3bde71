"""The scenario loader: the packaged scenes, the format's defaults, and every bad input."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from fuzzynav.errors import FuzzynavError
from fuzzynav.scenarios.loader import list_scenarios, load_scenario
from fuzzynav.scenarios.schema import (
    ScenarioError,
    ScenarioNotFoundError,
    UnknownScenarioError,
)

# SPEC section 6, copied by hand: panel -> obstacles (x, y, r).
PAPER = {
    "a": [(2.0, 0.05, 0.10)],
    "b": [(2.0, 0.05, 0.20)],
    "c": [(2.0, 0.05, 0.30)],
    "d": [(2.0, 0.05, 0.40)],
    "e": [(2.0, 0.05, 0.50)],
    "f": [(1.5, 0.30, 0.20), (2.5, -0.30, 0.30), (3.2, 0.40, 0.15)],
}

VALID = """\
name = "test"
dt = 0.01
time_limit = 60.0

[robot]
radius = 0.05
v_max = 0.5
omega_max = 5.0

[start]
x = 0.0
y = 0.0
theta = 0.0

[goal]
x = 4.0
y = 0.0
tolerance = 0.1

[[obstacles]]
x = 2.0
y = 0.05
radius = 0.1

[[obstacles]]
x = 3.0
y = 1.0
radius = 0.2

[controller]
name = "spf"
v0 = 0.25
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scene.toml"
    path.write_text(text, encoding="utf-8")
    return path


def replace(old: str, new: str, text: str = VALID) -> str:
    assert old in text, old  # a guard on the test itself, not on user input
    return text.replace(old, new, 1)


def error_of(path: Path | str) -> str:
    with pytest.raises(FuzzynavError) as info:
        load_scenario(path)
    message = str(info.value)
    assert "\n" not in message
    return message


# -- the packaged scenes ----------------------------------------------------------------


def test_list_scenarios_gives_the_six_paper_scenes() -> None:
    # and claim 5's pair of SPEC 7 version 2
    assert list_scenarios() == (
        "claims/far",
        "claims/near",
        "dynamic/crossing",
        *(f"paper/{p}" for p in "abcdef"),
        "worlds/room",
    )


@pytest.mark.parametrize("panel", sorted(PAPER))
def test_paper_scene_geometry_is_the_spec_table(panel: str) -> None:
    s = load_scenario(f"paper/{panel}")
    assert s.name == f"paper/{panel}"
    assert (s.start.x, s.start.y, s.start.theta) == (0.0, 0.0, 0.0)
    assert (s.goal.x, s.goal.y, s.goal.tolerance) == (4.0, 0.0, 0.1)
    assert [(c.x, c.y, c.radius) for c in s.obstacles] == PAPER[panel]
    assert (s.robot.radius, s.robot.v_max, s.robot.omega_max) == (0.05, 0.5, 5.0)
    assert (s.dt, s.time_limit) == (0.01, 60.0)
    assert s.description
    assert Path(s.source).name == f"{panel}.toml"


def test_a_path_works_like_a_name(tmp_path: Path) -> None:
    packaged = load_scenario("paper/c")
    copy = tmp_path / "copy.toml"
    copy.write_text(Path(packaged.source).read_text(encoding="utf-8"), encoding="utf-8")
    for name_or_path in (str(copy), copy):
        s = load_scenario(name_or_path)
        assert s.obstacles == packaged.obstacles
        assert s.start == packaged.start
        assert s.goal == packaged.goal
        assert s.source == str(copy)


def test_values_and_controller_parameters_are_read(tmp_path: Path) -> None:
    s = load_scenario(write(tmp_path, VALID))
    assert s.name == "test"
    assert len(s.obstacles) == 2
    assert s.obstacles[1].radius == 0.2
    assert s.controller.name == "spf"
    assert dict(s.controller.params) == {"v0": 0.25}


def test_defaults_when_optional_keys_are_missing(tmp_path: Path) -> None:
    s = load_scenario(write(tmp_path, "[start]\nx = 0\ny = 0\n[goal]\nx = 1\ny = 2\n"))
    assert s.name == "scene"  # the file's stem
    assert s.obstacles == ()
    assert (s.robot.radius, s.robot.v_max, s.robot.omega_max) == (0.05, 0.5, 5.0)
    assert (s.dt, s.time_limit, s.goal.tolerance) == (0.01, 60.0, 0.1)
    assert (s.stuck_window, s.stuck_progress) == (10.0, 0.05)
    assert s.start.theta == 0.0
    assert s.controller.name == "fuzzy"
    assert isinstance(s.goal.x, float)  # TOML integers become floats


def test_optional_keys_stuck_window_and_progress(tmp_path: Path) -> None:
    text = replace("dt = 0.01", "dt = 0.02\nstuck_window = 5\nstuck_progress = 0.0")
    s = load_scenario(write(tmp_path, text))
    assert (s.dt, s.stuck_window, s.stuck_progress) == (0.02, 5.0, 0.0)


@pytest.mark.parametrize("theta", [4.0, -4.0, math.pi, 10.0])
def test_start_heading_is_wrapped(tmp_path: Path, theta: float) -> None:
    s = load_scenario(write(tmp_path, replace("theta = 0.0", f"theta = {theta!r}")))
    assert -math.pi <= s.start.theta < math.pi
    assert math.isclose(math.cos(s.start.theta), math.cos(theta), abs_tol=1e-12)
    assert math.isclose(math.sin(s.start.theta), math.sin(theta), abs_tol=1e-12)


# -- bad input: one line naming the file, the place and what was expected ----------------


def test_toml_syntax_error_gives_line_and_column(tmp_path: Path) -> None:
    path = write(tmp_path, replace("v_max = 0.5", "v_max 0.5"))
    message = error_of(path)
    line = VALID.splitlines().index("v_max = 0.5") + 1
    assert message.startswith(f"{path}:{line}:")
    assert "TOML syntax error" in message


@pytest.mark.parametrize(
    ("old", "new", "place", "suggestion"),
    [
        ("dt = 0.01", "dtt = 0.01", "dtt", "dt"),
        ("radius = 0.05", "radus = 0.05", "[robot].radus", "radius"),
        ("tolerance = 0.1", "tolerence = 0.1", "[goal].tolerence", "tolerance"),
        ("radius = 0.2", "raduis = 0.2", "[obstacles][1].raduis", "radius"),
        ("[robot]", "[robto]", "robto", "robot"),
        ("theta = 0.0", "heading = 0.0", "[start].heading", None),
    ],
)
def test_unknown_key_names_the_place_and_suggests(
    tmp_path: Path, old: str, new: str, place: str, suggestion: str | None
) -> None:
    path = write(tmp_path, replace(old, new))
    message = error_of(path)
    assert message.startswith(f"{path}: {place}: unknown key")
    if suggestion:
        assert f"did you mean {suggestion!r}?" in message


@pytest.mark.parametrize(
    ("old", "new", "place", "got"),
    [
        ("radius = 0.2", 'radius = "big"', "[obstacles][1].radius", "'big' (a string)"),
        ("radius = 0.2", "radius = true", "[obstacles][1].radius", "true (a boolean)"),
        ("x = 4.0", "x = false", "[goal].x", "false (a boolean)"),
        ("dt = 0.01", "dt = [0.01]", "dt", "an array"),
        ("omega_max = 5.0", "omega_max = 1979-05-27", "[robot].omega_max", "(a date/time)"),
    ],
)
def test_wrong_type(tmp_path: Path, old: str, new: str, place: str, got: str) -> None:
    path = write(tmp_path, replace(old, new))
    message = error_of(path)
    assert message.startswith(f"{path}: {place}: expected a")
    assert got in message


def test_wrong_type_of_name_and_of_a_section(tmp_path: Path) -> None:
    message = error_of(write(tmp_path, replace('name = "test"', "name = 3")))
    assert ": name: expected a string, got 3" in message
    message = error_of(write(tmp_path, "start = 1\n[goal]\nx = 1\ny = 1\n"))
    assert ": [start]: expected a table, got 1" in message
    text = VALID.replace("[[obstacles]]\nx = 3.0", "[obstacles_]\nx = 3.0")
    assert "unknown key" in error_of(write(tmp_path, text))


def test_obstacles_must_be_an_array_of_tables(tmp_path: Path) -> None:
    text = "obstacles = 3\n[start]\nx = 0\ny = 0\n[goal]\nx = 1\ny = 0\n"
    assert ": obstacles: expected an array of tables" in error_of(write(tmp_path, text))


def test_the_message_of_the_issue(tmp_path: Path) -> None:
    path = write(tmp_path, replace("radius = 0.2", "radius = -0.1"))
    assert error_of(path) == f"{path}: [obstacles][1].radius: expected a number > 0, got -0.1"


@pytest.mark.parametrize("value", ["-0.1", "0", "0.0", "nan", "-nan", "inf", "-inf"])
def test_bad_obstacle_radius(tmp_path: Path, value: str) -> None:
    path = write(tmp_path, replace("radius = 0.1", f"radius = {value}"))
    message = error_of(path)
    assert message.startswith(f"{path}: [obstacles][0].radius: expected a number > 0, got ")


NUMBER_LINES = [
    ("dt = 0.01", "dt"),
    ("time_limit = 60.0", "time_limit"),
    ("radius = 0.05", "[robot].radius"),
    ("v_max = 0.5", "[robot].v_max"),
    ("omega_max = 5.0", "[robot].omega_max"),
    ("x = 0.0", "[start].x"),
    ("y = 0.0\ntheta", "[start].y"),
    ("theta = 0.0", "[start].theta"),
    ("x = 4.0", "[goal].x"),
    ("tolerance = 0.1", "[goal].tolerance"),
    ("x = 2.0", "[obstacles][0].x"),
    ("y = 0.05", "[obstacles][0].y"),
    ("v0 = 0.25", "[controller].v0"),
]


@pytest.mark.parametrize("literal", ["nan", "inf", "-inf"])
@pytest.mark.parametrize(("line", "place"), NUMBER_LINES)
def test_nan_and_inf_are_rejected_everywhere(
    tmp_path: Path, line: str, place: str, literal: str
) -> None:
    key = line.split(" = ", maxsplit=1)[0]
    rest = line.split("\n", 1)[1] if "\n" in line else None
    new = f"{key} = {literal}" + (f"\n{rest}" if rest else "")
    path = write(tmp_path, replace(line, new))
    message = error_of(path)
    assert message.startswith(f"{path}: {place}: expected ")
    assert message.endswith(f"got {literal}")


@pytest.mark.parametrize(
    ("line", "place"),
    [
        ("dt = 0.01", "dt"),
        ("time_limit = 60.0", "time_limit"),
        ("tolerance = 0.1", "[goal].tolerance"),
        ("v_max = 0.5", "[robot].v_max"),
        ("omega_max = 5.0", "[robot].omega_max"),
        ("radius = 0.05", "[robot].radius"),
    ],
)
@pytest.mark.parametrize("value", ["0", "-0.01"])
def test_non_positive_values(tmp_path: Path, line: str, place: str, value: str) -> None:
    key = line.split(" = ", maxsplit=1)[0]
    path = write(tmp_path, replace(line, f"{key} = {value}"))
    got = f"{value} (an integer)" if value == "0" else value
    assert error_of(path) == f"{path}: {place}: expected a number > 0, got {got}"


@pytest.mark.parametrize("section", ["start", "goal"])
def test_missing_section(tmp_path: Path, section: str) -> None:
    start = VALID.index(f"[{section}]")
    end = VALID.index("\n\n", start)
    path = write(tmp_path, VALID[:start] + VALID[end:])
    assert error_of(path) == f"{path}: [{section}]: missing required section"


def test_missing_required_key(tmp_path: Path) -> None:
    path = write(tmp_path, replace("radius = 0.1\n", ""))
    message = error_of(path)
    assert message.startswith(f"{path}: [obstacles][0].radius: missing required key")


@pytest.mark.parametrize("section", ["start", "goal"])
def test_start_or_goal_inside_an_inflated_obstacle(tmp_path: Path, section: str) -> None:
    # 0.12 m from the centre of a 0.1 m obstacle: outside the bare disc, inside the disc
    # inflated by the robot radius 0.05 m.
    x, y = (2.0, -0.07) if section == "start" else (2.0, 0.17)
    text = VALID
    for key, value in (("x", x), ("y", y)):
        head, tail = text.split(f"[{section}]\n", 1)
        old = tail.split("\n", 2)[0 if key == "x" else 1]
        tail = tail.replace(old, f"{key} = {value}", 1)
        text = f"{head}[{section}]\n{tail}"
    path = write(tmp_path, text)
    message = error_of(path)
    assert message.startswith(f"{path}: [{section}]: expected a position clear of every obstacle")
    assert "[obstacles][0]" in message


def test_a_point_just_outside_the_inflated_obstacle_is_accepted(tmp_path: Path) -> None:
    text = replace("x = 0.0\ny = 0.0", "x = 2.0\ny = -0.101")  # 0.151 m > 0.1 + 0.05
    assert load_scenario(write(tmp_path, text)).start.y == -0.101


def test_controller_parameter_of_a_bad_kind(tmp_path: Path) -> None:
    path = write(tmp_path, replace("v0 = 0.25", "v0 = [1, 2]"))
    assert error_of(path).startswith(f"{path}: [controller].v0: expected a number, a string")
    path = write(tmp_path, replace('name = "spf"', "name = 1"))
    assert error_of(path).startswith(f"{path}: [controller].name: expected a string")


def test_missing_file(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(ScenarioNotFoundError) as info:
        load_scenario(missing)
    assert isinstance(info.value, FileNotFoundError)
    assert str(info.value) == f"{missing}: no such scenario file"
    with pytest.raises(ScenarioNotFoundError):
        load_scenario("nope.toml")


def test_a_directory_is_not_a_file(tmp_path: Path) -> None:
    assert "expected a scenario file, got a directory" in error_of(tmp_path)


def test_unknown_scenario_name_suggests_and_lists() -> None:
    with pytest.raises(UnknownScenarioError) as info:
        load_scenario("paper/g")
    message = str(info.value)
    assert isinstance(info.value, KeyError)
    assert isinstance(info.value, ScenarioError)
    assert "unknown scenario 'paper/g'; did you mean 'paper/" in message
    assert all(f"paper/{p}" in message for p in "abcdef")
    assert "\n" not in message


def test_not_a_name_or_a_path() -> None:
    with pytest.raises(ScenarioError, match=r"expected a name or a path to a \.toml file, got 3"):
        load_scenario(3)  # type: ignore[arg-type]


def test_obstacle_entries_must_be_tables(tmp_path: Path) -> None:
    text = "obstacles = [1]\n[start]\nx = 0\ny = 0\n[goal]\nx = 1\ny = 0\n"
    assert ": [obstacles][0]: expected a table, got 1" in error_of(write(tmp_path, text))


coordinate = st.floats(-50, 50, allow_nan=False, allow_infinity=False)
positive = st.floats(1e-6, 10, allow_nan=False, allow_infinity=False)
step = st.floats(1e-4, 1.0, allow_nan=False, allow_infinity=False)  # limits.DT, limits.STEPS


@settings(
    max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    start=st.tuples(coordinate, coordinate, st.floats(-3.0, 3.0)),
    goal=st.tuples(coordinate, coordinate, positive),
    circles=st.lists(st.tuples(coordinate, coordinate, positive), max_size=4),
    dt=step,
)
def test_any_valid_file_reads_back_exactly(
    tmp_path: Path,
    start: tuple[float, float, float],
    goal: tuple[float, float, float],
    circles: list[tuple[float, float, float]],
    dt: float,
) -> None:
    def clear(px: float, py: float) -> bool:
        return all(math.hypot(px - x, py - y) >= r + 0.05 for x, y, r in circles)

    assume(clear(start[0], start[1]) and clear(goal[0], goal[1]))
    lines = [f"dt = {dt!r}", "[start]", f"x = {start[0]!r}", f"y = {start[1]!r}",
             f"theta = {start[2]!r}", "[goal]", f"x = {goal[0]!r}", f"y = {goal[1]!r}",
             f"tolerance = {goal[2]!r}"]  # fmt: skip
    for x, y, r in circles:
        lines += ["[[obstacles]]", f"x = {x!r}", f"y = {y!r}", f"radius = {r!r}"]
    s = load_scenario(write(tmp_path, "\n".join(lines) + "\n"))
    assert (s.start.x, s.start.y, s.start.theta) == start
    assert (s.goal.x, s.goal.y, s.goal.tolerance) == goal
    assert [(c.x, c.y, c.radius) for c in s.obstacles] == circles
    assert s.dt == dt
