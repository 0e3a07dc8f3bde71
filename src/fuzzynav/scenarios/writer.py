"""Write a :class:`Scenario` as scenario TOML that :func:`load_scenario` reads back exactly.

Every field is written explicitly (no reliance on defaults), floats with ``repr`` (the
shortest text that reads back to the same double), strings as TOML basic strings. So
``parse_scenario(scenario_to_toml(s)) == s`` up to ``source`` (the file it was read from).
Non-finite numbers cannot be written (the loader rejects them): :class:`ScenarioError`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path

from fuzzynav.scenarios.dynamic import SOCIAL_KEYS
from fuzzynav.scenarios.loader import ROBOT_MODEL_KEYS
from fuzzynav.scenarios.model import Circle, CrowdSpec, GridMap, Scenario
from fuzzynav.scenarios.schema import ScenarioError

__all__ = ["scenario_to_toml", "write_scenario"]


def _value(where: str, value: object) -> str:
    """One TOML scalar: a boolean, an integer, a float (``repr``) or a string."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ScenarioError(
                f"scenario writer: {where}: expected a finite number, got {value!r}"
            )
        return repr(value)
    if isinstance(value, str):
        # JSON's escapes are TOML's basic-string ones; TOML also forbids a raw DEL.
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    raise ScenarioError(
        f"scenario writer: {where}: expected a number, a string or a boolean, got {value!r}"
    )


def _key(where: str, key: str) -> str:
    if key and all(ch.isalnum() or ch in "_-" for ch in key) and key.isascii():
        return key
    raise ScenarioError(f"scenario writer: {where}: expected a bare TOML key, got {key!r}")


def _table(lines: list[str], header: str, items: Mapping[str, object]) -> None:
    lines += ["", header]
    lines += [f"{_key(header, k)} = {_value(f'{header}.{k}', v)}" for k, v in items.items()]


def _pair(where: str, x: float, y: float) -> str:
    return f"[{_value(where, float(x))}, {_value(where, float(y))}]"


def _map_lines(grid: GridMap) -> list[str]:
    """``[map]``: the image (or ROS YAML) by its resolved path, so it reads back anywhere."""
    if grid.image.endswith((".yaml", ".yml")):
        return ["", "[map]", f"yaml = {_value('[map].yaml', grid.image)}"]
    lines = ["", "[map]", f"image = {_value('[map].image', grid.image)}"]
    lines.append(f"resolution = {_value('[map].resolution', float(grid.resolution))}")
    lines.append(f"origin = {_pair('[map].origin', grid.origin_x, grid.origin_y)}")
    lines.append(f"threshold = {_value('[map].threshold', float(grid.threshold))}")
    if grid.negate:
        lines.append("negate = true")
    return lines


def scenario_to_toml(scenario: Scenario) -> str:
    """The scenario as TOML text (see the module docstring).

    Raises:
        ScenarioError: a number is not finite, or a key is not a bare TOML key.
    """
    s = scenario
    lines = ["# fuzzynav scenario (SPEC section 6)"]
    top = {
        "name": s.name,
        "description": s.description,
        "dt": float(s.dt),
        "time_limit": float(s.time_limit),
        "stuck_window": float(s.stuck_window),
        "stuck_progress": float(s.stuck_progress),
    }
    lines += [f"{k} = {_value(k, v)}" for k, v in top.items()]
    if not s.stuck_rule:  # written only when off, so files of the default stay as they were
        lines.append("stuck_rule = false")
    robot = s.robot
    robot_items: dict[str, object] = {
        "radius": float(robot.radius),
        "v_max": float(robot.v_max),
        "omega_max": float(robot.omega_max),
    }
    if robot.model != "unicycle":  # a unicycle's file stays as it always was
        robot_items["model"] = robot.model
        for key in ROBOT_MODEL_KEYS[robot.model]:
            robot_items[key.name] = float(getattr(robot, key.name))
    _table(lines, "[robot]", robot_items)
    start = s.start
    _table(
        lines,
        "[start]",
        {"x": float(start.x), "y": float(start.y), "theta": float(start.theta)},
    )
    goal = s.goal
    _table(
        lines,
        "[goal]",
        {"x": float(goal.x), "y": float(goal.y), "tolerance": float(goal.tolerance)},
    )
    for c in s.obstacles:
        _table(
            lines,
            "[[obstacles]]",
            {"x": float(c.x), "y": float(c.y), "radius": float(c.radius)},
        )
        _motion(lines, c)  # nothing for a static circle: its lines stay as they were
    for w in s.walls:
        lines += ["", "[[walls]]", f"start = {_pair('[[walls]]', w.x0, w.y0)}"]
        lines.append(f"end = {_pair('[[walls]]', w.x1, w.y1)}")
        if w.thickness:
            lines.append(f"thickness = {_value('[[walls]].thickness', float(w.thickness))}")
    for poly in s.polygons:
        points = ", ".join(_pair("[[polygons]]", px, py) for px, py in poly.points)
        lines += ["", "[[polygons]]", f"points = [{points}]"]
    if s.grid_map is not None:
        lines += _map_lines(s.grid_map)
    _table(lines, "[controller]", {"name": s.controller.name, **s.controller.params})
    if s.meta:
        _table(lines, "[meta]", dict(s.meta))
    if s.crowd is not None:
        _crowd(lines, s.crowd)
    return "\n".join(lines) + "\n"


def _motion(lines: list[str], c: Circle) -> None:
    """A moving circle's keys (docs/dynamic.md), appended to its ``[[obstacles]]`` table."""
    if c.vx or c.vy:
        lines.append(f"vx = {_value('[[obstacles]].vx', float(c.vx))}")
        lines.append(f"vy = {_value('[[obstacles]].vy', float(c.vy))}")
    if c.waypoints:
        points = ", ".join(
            f"[{_value('[[obstacles]].waypoints', float(x))}, "
            f"{_value('[[obstacles]].waypoints', float(y))}]"
            for x, y in c.waypoints
        )
        lines.append(f"waypoints = [{points}]")
        lines.append(f"speed = {_value('[[obstacles]].speed', float(c.speed))}")


def _crowd(lines: list[str], crowd: CrowdSpec) -> None:
    _table(
        lines,
        "[crowd]",
        {
            "model": crowd.model,
            "agents": int(crowd.agents),
            "seed": int(crowd.seed),
            "radius": float(crowd.radius),
            "speed": float(crowd.speed),
            "dt": float(crowd.dt),
            "time_horizon": float(crowd.time_horizon),
            "neighbor_dist": float(crowd.neighbor_dist),
            "max_neighbors": int(crowd.max_neighbors),
        },
    )
    if crowd.reactive:
        lines.append("reactive = true")
    if crowd.model == "social":  # ORCA files are written as before
        lines += [f"{k} = {_value(f'[crowd].{k}', float(getattr(crowd, k)))}" for k in SOCIAL_KEYS]
    region = ", ".join(_value("[crowd].region", float(v)) for v in crowd.region)
    lines.append(f"region = [{region}]")


def write_scenario(scenario: Scenario, path: str | os.PathLike[str]) -> Path:
    """Write :func:`scenario_to_toml` to ``path`` (UTF-8) and return the path."""
    out = Path(path)
    out.write_text(scenario_to_toml(scenario), encoding="utf-8")
    return out
