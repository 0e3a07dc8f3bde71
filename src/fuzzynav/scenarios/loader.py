"""Read scenario TOML files (SPEC section 6) into validated :class:`Scenario` values.

``load_scenario("paper/a")`` reads a packaged scenario; ``load_scenario("my.toml")`` (or a
:class:`pathlib.Path`) reads a file. Everything is checked once, here: unknown keys (with
"did you mean"), types (a boolean is not a number), ranges, NaN and inf (TOML has ``nan``
and ``inf`` literals), missing sections, a start or goal inside an obstacle inflated by the
robot radius, TOML syntax errors (with line and column). Each failure is a
:class:`~fuzzynav.scenarios.schema.ScenarioError` with a one-line message. The format is
documented key by key in ``docs/scenarios.md``.
"""

from __future__ import annotations

import math
import os
import re
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

from fuzzynav import limits
from fuzzynav.errors import did_you_mean
from fuzzynav.inputs import InputFileError, InputFileNotFoundError, read_text
from fuzzynav.robot.footprint import rectangle_clearance
from fuzzynav.robot.kinematics import wrap_angle
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.dynamic import crowd_spec, moving_circle
from fuzzynav.scenarios.model import Circle, ControllerSpec, Goal, RobotSpec, Scenario
from fuzzynav.scenarios.schema import (
    Key,
    ScenarioError,
    ScenarioNotFoundError,
    Table,
    UnknownScenarioError,
    check_number,
    check_table,
    describe,
)
from fuzzynav.scenarios.shapes import check_clear, parse_shapes

__all__ = ["list_scenarios", "load_scenario", "parse_scenario"]

TOP = Table(
    (
        Key("name", "string"),
        Key("description", "string"),
        Key("dt", minimum=0.0),
        Key("time_limit", minimum=0.0),
        Key("stuck_window", minimum=0.0),
        Key("stuck_progress", minimum=0.0, strict=False),
        Key("stuck_rule", "section"),  # a boolean, checked in parse_scenario
        # Sections are checked by their own tables; listed here so they are known keys.
        Key("robot", "section"),
        Key("start", "section"),
        Key("goal", "section"),
        Key("obstacles", "section"),
        Key("controller", "section"),
        Key("meta", "section"),
        Key("perception", "section"),
        Key("crowd", "section"),
        Key("walls", "section"),
        Key("polygons", "section"),
        Key("map", "section"),
    )
)
ROBOT = Table(
    (
        Key("radius", minimum=0.0),
        Key("v_max", minimum=0.0),
        Key("omega_max", minimum=0.0),
    )
)
# [robot] model = "..." and the keys each model takes beside ROBOT's (docs/robots.md).
_STEERED = (
    Key("wheel_base", minimum=0.0),
    Key("max_steering_angle", minimum=0.0),  # and < pi/2, checked in _robot
    Key("max_steering_rate", minimum=0.0),
)
ROBOT_MODEL_KEYS: dict[str, tuple[Key, ...]] = {
    "unicycle": (),
    "diff-drive": (Key("track_width", minimum=0.0), Key("max_wheel_speed", minimum=0.0)),
    "tricycle": _STEERED,
    "ackermann": (*_STEERED, Key("length", minimum=0.0), Key("width", minimum=0.0)),
}
START = Table((Key("x", required=True), Key("y", required=True), Key("theta")))
GOAL = Table((Key("x", required=True), Key("y", required=True), Key("tolerance", minimum=0.0)))
OBSTACLE = Table(
    (
        Key("x", required=True),
        Key("y", required=True),
        Key("radius", required=True, minimum=0.0),
        # Moving circles (docs/dynamic.md): checked by fuzzynav.scenarios.dynamic.
        Key("vx"),
        Key("vy"),
        Key("waypoints", "section"),
        Key("speed", minimum=0.0),
    )
)
# [meta]: data about the scenario that plays no part in the episode (a generated world's
# seed, difficulty measures and shortest path; fuzzynav.worlds writes it).
META = Table(
    (
        Key("generator", "string"),
        Key("seed", minimum=0.0, strict=False),
        Key("world", minimum=0.0, strict=False),
        Key("width", minimum=0.0),
        Key("height", minimum=0.0),
        Key("x_min"),
        Key("y_min"),
        Key("density", minimum=0.0, strict=False),
        Key("narrowest_gap", minimum=0.0, strict=False),
        Key("shortest_path", minimum=0.0),
        Key("straight_line", minimum=0.0),
        Key("path_ratio", minimum=0.0),
        # A world family's (fuzzynav.worlds.families): its name and BARN's five measures.
        Key("family", "string"),
        Key("closest_obstacle", minimum=0.0, strict=False),
        Key("visibility", minimum=0.0, strict=False),
        Key("dispersion", minimum=0.0, strict=False),
        Key("characteristic_dimension", minimum=0.0, strict=False),
        Key("tortuosity", minimum=0.0),
    )
)
_SECTIONS = ("robot", "start", "goal", "obstacles", "controller", "meta", "perception")
# Issue 15's sections (fuzzynav.scenarios.shapes): "walls", "polygons", "map".
_REQUIRED_SECTIONS = ("start", "goal")

_PACKAGE = "fuzzynav.scenarios"
_DATA = "data"


def _packaged() -> dict[str, resources.abc.Traversable]:
    """Packaged scenario names (``"paper/a"``) to their resources."""
    root = resources.files(_PACKAGE).joinpath(_DATA)
    found: dict[str, resources.abc.Traversable] = {}

    def walk(node: resources.abc.Traversable, prefix: str) -> None:
        for child in node.iterdir():
            if child.is_dir():
                walk(child, f"{prefix}{child.name}/")
            elif child.name.endswith(".toml"):
                found[f"{prefix}{child.name[: -len('.toml')]}"] = child

    walk(root, "")
    return dict(sorted(found.items()))


def list_scenarios() -> tuple[str, ...]:
    """The names of the packaged scenarios, sorted (``("paper/a", ..., "paper/f")``)."""
    return tuple(_packaged())


_TOML_AT = re.compile(r"^(?P<what>.*?)\s*\(at line (?P<line>\d+), column (?P<col>\d+)\)$")


_CONTROL = re.compile(r"[\x00-\x1f\x7f]")
# What the nesting scan looks at, and where each kind of string ends (after its opening).
_SPECIAL = re.compile(r'"""|\'\'\'|["\'#\[\]{}\n]')
_STRING_END = {
    '"""': re.compile(r'(?:[^\\]|\\.)*?"""', re.DOTALL),
    "'''": re.compile(r".*?'''", re.DOTALL),
    '"': re.compile(r'(?:[^"\\\n]|\\.)*"'),
    "'": re.compile(r"[^'\n]*'"),
}


def check_nesting(source: str, text: str) -> None:
    """Refuse TOML whose arrays and inline tables nest deeper than the ceiling.

    ``tomllib`` parses nested values recursively, so ``x = [[[[...]]]]`` 500 levels deep
    would end in a ``RecursionError``; this scan (strings and comments skipped) finds the
    first bracket past :data:`fuzzynav.limits.TOML_DEPTH` and names its line and column.

    Raises:
        ScenarioError: too deep.
    """
    ceiling = limits.TOML_DEPTH.ceiling()
    if text.count("[") + text.count("{") <= ceiling:
        return
    depth, line, start, i, n = 0, 1, 0, 0, len(text)
    while True:
        match = _SPECIAL.search(text, i)
        if match is None:
            return
        token, i = match[0], match.start()
        if token == "\n":
            line, start = line + 1, i + 1
        elif token == "#":
            end = text.find("\n", i)
            i = n if end < 0 else end
            continue
        elif token in _STRING_END:
            end_match = _STRING_END[token].match(text, i + len(token))
            if end_match is None:
                return  # an unterminated string: tomllib reports it
            newlines = text.count("\n", i, end_match.end())
            if newlines:
                line += newlines
                start = text.rindex("\n", i, end_match.end()) + 1
            i = end_match.end()
            continue
        elif token in "[{":
            depth += 1
            if depth > ceiling:
                raise ScenarioError(
                    f"{source}:{line}:{i - start + 1}: arrays and inline tables nest more than "
                    f"{limits.format_amount(ceiling)} levels deep (set {limits.TOML_DEPTH.env} "
                    "to raise the ceiling)"
                )
        else:
            depth = max(0, depth - 1)
        i += 1


def _parse(source: str, text: str) -> dict[str, object]:
    check_nesting(source, text)
    try:
        return tomllib.loads(text)
    except RecursionError:  # pragma: no cover - check_nesting stops this first
        raise ScenarioError(f"{source}: TOML nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        if isinstance(exc, tomllib.TOMLDecodeError):
            raise _syntax_error(source, exc) from None
        raise ScenarioError(f"{source}: TOML syntax error: {str(exc).splitlines()[0]}") from None


def _syntax_error(source: str, exc: tomllib.TOMLDecodeError) -> ScenarioError:
    message = str(exc).splitlines()[0] if str(exc) else "invalid TOML"
    match = _TOML_AT.match(message)
    if match:
        return ScenarioError(
            f"{source}:{match['line']}:{match['col']}: TOML syntax error: {match['what']}"
        )
    return ScenarioError(f"{source}: TOML syntax error: {message}")


def _controller(source: str, value: object) -> ControllerSpec:
    """``[controller]``: ``name`` plus free parameters (checked by the registry later)."""
    if not isinstance(value, Mapping):
        raise ScenarioError(f"{source}: [controller]: expected a table, got {describe(value)}")
    name = value.get("name", ControllerSpec().name)
    if not isinstance(name, str):
        raise ScenarioError(f"{source}: [controller].name: expected a string, got {describe(name)}")
    params: dict[str, object] = {}
    for key, raw in value.items():
        if key == "name":
            continue
        where = f"[controller].{key}"
        if isinstance(raw, bool | str):
            params[key] = raw
        elif isinstance(raw, int | float):
            check_number(source, where, raw, Key(key))  # finite; the controller checks more
            params[key] = raw  # as written: "got 3 (an integer)" when a string was expected
        else:
            raise ScenarioError(
                f"{source}: {where}: expected a number, a string or a boolean, got {describe(raw)}"
            )
    return ControllerSpec(name=name, params=params)


def _clear(
    source: str,
    section: str,
    point: tuple[float, float],
    obstacles: tuple[Circle, ...],
    robot_radius: float,
) -> None:
    """Raise when ``point`` ``(x, y)`` is inside an obstacle inflated by the robot radius."""
    x, y = point
    for i, c in enumerate(obstacles):
        if math.hypot(x - c.x, y - c.y) < c.radius + robot_radius:
            raise ScenarioError(
                f"{source}: {section}: expected a position clear of every obstacle inflated by "
                f"the robot radius {robot_radius:g} m, got ({x:g}, {y:g}) inside [obstacles][{i}]"
                f" (centre ({c.x:g}, {c.y:g}), radius {c.radius:g} m)"
            )


def _check_extent(
    source: str, section: str, values: Mapping[str, object], *, skip: tuple[str, ...] = ()
) -> None:
    """Lengths (coordinates, radii) within :data:`fuzzynav.limits.EXTENT` of the origin."""
    ceiling = limits.EXTENT.ceiling()
    for key, value in values.items():
        if key in skip or key in ("v_max", "omega_max") or not isinstance(value, float):
            continue
        if not abs(value) <= ceiling:
            limits.EXTENT.check(abs(value), f"{source}: {section}.{key}")


def _check_steps(source: str, top: Mapping[str, object]) -> None:
    """``dt`` within :data:`~fuzzynav.limits.DT`; ``time_limit / dt`` steps within STEPS."""
    base = Scenario(name="", start=Pose(0.0, 0.0, 0.0), goal=Goal(0.0, 0.0))
    dt = float(top.get("dt", base.dt))  # type: ignore[arg-type]
    limits.DT.check(dt, f"{source}: dt")
    time_limit = float(top.get("time_limit", base.time_limit))  # type: ignore[arg-type]
    limits.STEPS.check(time_limit / dt, f"{source}: time_limit", how="time_limit / dt")


def parse_scenario(text: str, *, source: str = "<string>", default_name: str = "") -> Scenario:
    """Parse and validate scenario TOML text.

    Args:
        text: the TOML document.
        source: where it came from, used in messages and kept as ``Scenario.source``.
        default_name: the name when the file has no ``name`` key.

    Raises:
        ScenarioError: one line naming ``source``, the place and what was expected.
    """
    doc = _parse(source, text)
    top = check_table(source, None, doc, TOP)
    for section in _REQUIRED_SECTIONS:
        if section not in doc:
            raise ScenarioError(f"{source}: [{section}]: missing required section")
    name = top.get("name", default_name)
    if isinstance(name, str) and _CONTROL.search(name):  # it heads a one-line summary
        raise ScenarioError(
            f"{source}: name: expected one line without control characters, got {describe(name)}"
        )
    _check_steps(source, top)
    robot = _robot(source, doc.get("robot", {}))
    start_raw = check_table(source, "[start]", doc["start"], START)
    _check_extent(source, "[start]", start_raw, skip=("theta",))
    start = Pose(
        float(start_raw["x"]),
        float(start_raw["y"]),
        wrap_angle(float(start_raw.get("theta", 0.0))),
    )
    goal_raw = check_table(source, "[goal]", doc["goal"], GOAL)
    _check_extent(source, "[goal]", goal_raw)
    goal = Goal(
        float(goal_raw["x"]),
        float(goal_raw["y"]),
        float(goal_raw.get("tolerance", Goal(0.0, 0.0).tolerance)),
    )
    raw_obstacles = doc.get("obstacles", [])
    if not isinstance(raw_obstacles, list):
        raise ScenarioError(
            f"{source}: obstacles: expected an array of tables ([[obstacles]]), "
            f"got {describe(raw_obstacles)}"
        )
    limits.OBSTACLES.check(len(raw_obstacles), f"{source}: [[obstacles]]")
    obstacles = []
    for i, raw in enumerate(raw_obstacles):
        o = check_table(source, f"[obstacles][{i}]", raw, OBSTACLE)
        _check_extent(source, f"[obstacles][{i}]", o)
        circle = Circle(float(o["x"]), float(o["y"]), float(o["radius"]))
        obstacles.append(moving_circle(source, f"[obstacles][{i}]", raw, o, circle))
    circles = tuple(obstacles)
    _clear(source, "[start]", (start.x, start.y), circles, robot.radius)
    if robot.model == "ackermann":
        _clear_body(source, start, circles, robot)
    _clear(source, "[goal]", (goal.x, goal.y), circles, robot.radius)
    walls, polygons, grid_map = parse_shapes(source, doc)
    for section, point in (("[start]", (start.x, start.y)), ("[goal]", (goal.x, goal.y))):
        check_clear(source, section, point, walls, polygons, grid_map, robot.radius)
    controller = _controller(source, doc.get("controller", {}))
    meta = check_table(source, "[meta]", doc.get("meta", {}), META)
    inflate = _perception(source, doc.get("perception", {}))
    crowd = crowd_spec(source, doc.get("crowd"), start, goal)
    base = Scenario(name="", start=start, goal=goal)
    stuck_rule = doc.get("stuck_rule", base.stuck_rule)
    if not isinstance(stuck_rule, bool):
        raise ScenarioError(
            f"{source}: stuck_rule: expected a boolean (true or false), got {describe(stuck_rule)}"
        )
    return Scenario(
        name=str(name),
        start=start,
        goal=goal,
        obstacles=circles,
        robot=robot,
        dt=float(top.get("dt", base.dt)),
        time_limit=float(top.get("time_limit", base.time_limit)),
        controller=controller,
        stuck_window=float(top.get("stuck_window", base.stuck_window)),
        stuck_progress=float(top.get("stuck_progress", base.stuck_progress)),
        stuck_rule=stuck_rule,
        source=source,
        description=str(top.get("description", "")),
        meta=meta,
        inflate=inflate,
        crowd=crowd,
        walls=walls,
        polygons=polygons,
        grid_map=grid_map,
    )


def _robot(source: str, raw: object) -> RobotSpec:
    """``[robot]``: size, limits, ``model`` and the keys of that model only."""
    model: object = "unicycle"
    if isinstance(raw, Mapping):
        model = raw.get("model", "unicycle")
        if not isinstance(model, str):
            raise ScenarioError(
                f"{source}: [robot].model: expected a string, got {describe(model)}"
            )
        if model not in ROBOT_MODEL_KEYS:
            raise ScenarioError(
                f"{source}: [robot].model: unknown model {model!r}"
                f"{did_you_mean(model, tuple(ROBOT_MODEL_KEYS))}"
                f" (expected one of: {', '.join(ROBOT_MODEL_KEYS)})"
            )
        raw = {k: v for k, v in raw.items() if k != "model"}
    assert isinstance(model, str)
    table = Table((*ROBOT.keys, *ROBOT_MODEL_KEYS[model]))
    if isinstance(raw, Mapping):
        for name in raw:
            owners = [m for m, keys in ROBOT_MODEL_KEYS.items() if name in {k.name for k in keys}]
            if name not in table.names and owners:  # another model's key: say whose
                shown = ("model", *table.names)
                raise ScenarioError(
                    f"{source}: [robot].{name}: unknown key for model {model!r}"
                    f"{did_you_mean(name, shown)} (expected one of: {', '.join(shown)}; "
                    f"a key of model {' or '.join(owners)})"
                )
    values = check_table(source, "[robot]", raw, table)
    _check_extent(source, "[robot]", values, skip=("max_steering_angle", "max_steering_rate"))
    angle = values.get("max_steering_angle")
    if isinstance(angle, float) and not angle < 0.5 * math.pi:
        raise ScenarioError(
            f"{source}: [robot].max_steering_angle: expected a number > 0 and < pi/2 "
            f"(1.5707963...), got {describe(raw['max_steering_angle'])}"  # type: ignore[index]
        )
    defaults = RobotSpec()
    numbers = {
        key: float(values.get(key, getattr(defaults, key)))
        for key in ("radius", "v_max", "omega_max", *(k.name for k in ROBOT_MODEL_KEYS[model]))
    }
    return RobotSpec(model=model, **numbers)


def _clear_body(source: str, start: Pose, obstacles: tuple[Circle, ...], robot: RobotSpec) -> None:
    """Raise when the Ackermann car's rectangle at the start pose overlaps an obstacle."""
    for i, c in enumerate(obstacles):
        gap = rectangle_clearance(
            start.x,
            start.y,
            start.theta,
            0.5 * robot.wheel_base,
            robot.length,
            robot.width,
            ((c.x, c.y, c.radius),),
        )
        if gap < 0.0:
            raise ScenarioError(
                f"{source}: [start]: expected the car's {robot.length:g} x {robot.width:g} m "
                f"body clear of every obstacle, got it overlapping [obstacles][{i}] "
                f"(centre ({c.x:g}, {c.y:g}), radius {c.radius:g} m)"
            )


def _perception(source: str, raw: object) -> bool:
    """``[perception] inflate = true|false`` (SPEC 3: ``r_eff = r_o + r_robot`` or ``r_o``)."""
    if not isinstance(raw, Mapping):
        raise ScenarioError(f"{source}: [perception]: expected a table, got {describe(raw)}")
    for name in raw:
        if name != "inflate":
            raise ScenarioError(
                f"{source}: [perception].{name}: unknown key{did_you_mean(name, ('inflate',))}"
                " (expected one of: inflate)"
            )
    value = raw.get("inflate", True)
    if not isinstance(value, bool):
        raise ScenarioError(
            f"{source}: [perception].inflate: expected true or false, got {describe(value)}"
        )
    return value


def _is_path(name_or_path: str | os.PathLike[str]) -> bool:
    if isinstance(name_or_path, os.PathLike):
        return True
    # A packaged name never starts with "." or "/" nor names something on disk.
    return (
        name_or_path.endswith(".toml")
        or name_or_path.startswith((".", os.sep, "~"))
        or os.path.lexists(name_or_path)
    )


def load_scenario(name_or_path: str | os.PathLike[str]) -> Scenario:
    """Load a packaged scenario by name (``"paper/a"``) or a scenario file by path.

    A string is a path when it ends in ``.toml`` (or is a :class:`os.PathLike`, or names an
    existing file); otherwise it must be a packaged name.

    Raises:
        ScenarioNotFoundError: the file does not exist.
        UnknownScenarioError: no packaged scenario has that name ("did you mean" + list).
        ScenarioError: the content is invalid (one line: file, place, expected, got).
    """
    if not isinstance(name_or_path, str | os.PathLike):
        raise ScenarioError(
            f"scenario: expected a name or a path to a .toml file, got {name_or_path!r}"
        )
    packaged = _packaged()
    key = os.fspath(name_or_path)
    if not isinstance(name_or_path, os.PathLike) and key in packaged:
        resource = packaged[key]
        return parse_scenario(
            resource.read_text(encoding="utf-8"), source=str(resource), default_name=key
        )
    if _is_path(name_or_path):
        path = Path(key)
        try:
            text = read_text(path, what="scenario file")
        except InputFileNotFoundError as exc:
            raise ScenarioNotFoundError(str(exc)) from None
        except InputFileError as exc:
            raise ScenarioError(str(exc)) from None
        return parse_scenario(text, source=key, default_name=path.stem)
    raise UnknownScenarioError(
        f"unknown scenario {key!r}{did_you_mean(key, packaged)} "
        f"(packaged: {', '.join(packaged)}; or give a path to a .toml file)"
    )
