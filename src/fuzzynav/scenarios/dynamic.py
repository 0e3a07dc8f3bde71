"""Scenario keys for moving obstacles (docs/dynamic.md), checked as strictly as circles.

``[[obstacles]]`` takes ``vx, vy`` (constant velocity [m/s]) or ``waypoints = [[x, y], ...]``
with ``speed`` [m/s] > 0 (a closed loop from ``(x, y)``), not both; ``[crowd]`` takes an ORCA
crowd (:class:`~fuzzynav.scenarios.model.CrowdSpec`). Every failure is one
:class:`~fuzzynav.scenarios.schema.ScenarioError` line naming the file and the place.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from fuzzynav import limits
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, CrowdSpec, Goal
from fuzzynav.scenarios.schema import Key, ScenarioError, Table, check_table, describe

__all__ = ["CROWD", "CROWD_MODELS", "crowd_spec", "moving_circle"]

#: The crowd models ``[crowd] model`` accepts: ORCA and the social-force model.
CROWD_MODELS = ("orca", "social")
#: The social-force keys of ``[crowd]`` (``fuzzynav.motion.social``), each a number > 0 but
#: ``step_time`` (>= 0) and ``out_of_view`` (in [0, 1]); ``view_angle`` in (0, 180].
SOCIAL_KEYS = (
    "relaxation_time",
    "repulsion",
    "repulsion_range",
    "step_time",
    "wall_repulsion",
    "wall_range",
    "view_angle",
    "out_of_view",
    "max_speed_factor",
)

CROWD = Table(
    (
        Key("model", "string"),
        Key("agents", minimum=0.0, strict=False),
        Key("seed", minimum=0.0, strict=False),
        Key("radius", minimum=0.0),
        Key("speed", minimum=0.0),
        Key("region", "section"),
        Key("dt", minimum=0.0),
        Key("time_horizon", minimum=0.0),
        Key("neighbor_dist", minimum=0.0),
        Key("max_neighbors", minimum=1.0, strict=False),
        Key("reactive", "section"),  # a boolean, checked by crowd_spec
        *(Key(k, minimum=0.0, strict=k not in {"step_time", "out_of_view"}) for k in SOCIAL_KEYS),
    )
)
#: The most waypoints a loop may have.
MAX_WAYPOINTS = 10_000
#: The most agents of a crowd (ORCA's pairs grow as K^2).
MAX_AGENTS = 500


def _pair(source: str, where: str, raw: object) -> tuple[float, float]:
    ok = (
        isinstance(raw, list)
        and len(raw) == 2
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in raw)
    )
    if ok:
        x, y = float(raw[0]), float(raw[1])  # type: ignore[index]
        if math.isfinite(x) and math.isfinite(y):
            ceiling = limits.EXTENT.ceiling()
            if abs(x) <= ceiling and abs(y) <= ceiling:
                return x, y
            limits.EXTENT.check(max(abs(x), abs(y)), f"{source}: {where}")
    raise ScenarioError(
        f"{source}: {where}: expected a point [x, y] of two finite numbers, got {describe(raw)}"
    )


def moving_circle(
    source: str, where: str, raw: Mapping[str, object], checked: Mapping[str, object], base: Circle
) -> Circle:
    """``base`` with the motion keys of ``raw`` (already type-checked in ``checked``)."""
    vx = float(checked.get("vx", 0.0))  # type: ignore[arg-type]
    vy = float(checked.get("vy", 0.0))  # type: ignore[arg-type]
    has_velocity = "vx" in raw or "vy" in raw
    if "waypoints" not in raw:
        if "speed" in raw:
            raise ScenarioError(
                f"{source}: {where}.speed: expected waypoints beside it (speed is the "
                "waypoint loop's speed; a constant velocity is vx, vy)"
            )
        if has_velocity:
            for key, value in (("vx", vx), ("vy", vy)):
                if abs(value) > limits.EXTENT.ceiling():
                    limits.EXTENT.check(abs(value), f"{source}: {where}.{key}")
        return Circle(base.x, base.y, base.radius, vx, vy)
    if has_velocity:
        raise ScenarioError(
            f"{source}: {where}: expected either vx, vy (constant velocity) or waypoints "
            "(a loop), got both"
        )
    points = raw["waypoints"]
    if not isinstance(points, list) or not points:
        raise ScenarioError(
            f"{source}: {where}.waypoints: expected an array of at least one point [x, y], "
            f"got {describe(points)}"
        )
    if len(points) > MAX_WAYPOINTS:
        raise ScenarioError(
            f"{source}: {where}.waypoints: expected at most {MAX_WAYPOINTS} points, "
            f"got {len(points)}"
        )
    loop = [_pair(source, f"{where}.waypoints[{i}]", p) for i, p in enumerate(points)]
    ring = [(base.x, base.y), *loop, (base.x, base.y)]
    for i in range(len(ring) - 1):
        if ring[i] == ring[i + 1]:
            what = "(x, y)" if i == 0 else f"waypoints[{i - 1}]"
            raise ScenarioError(
                f"{source}: {where}.waypoints[{min(i, len(loop) - 1)}]: expected a point "
                f"different from the one before it on the loop ({what}), got "
                f"[{ring[i + 1][0]:g}, {ring[i + 1][1]:g}] twice"
            )
    if "speed" not in raw:
        raise ScenarioError(
            f"{source}: {where}.speed: missing required key with waypoints (expected a number > 0)"
        )
    speed = float(checked["speed"])  # type: ignore[arg-type]
    return Circle(base.x, base.y, base.radius, waypoints=tuple(loop), speed=speed)


def _integer(source: str, where: str, value: object) -> int:
    if isinstance(value, int) and not isinstance(value, bool):
        return value
    if isinstance(value, float) and value.is_integer():
        return int(value)
    raise ScenarioError(f"{source}: {where}: expected an integer, got {describe(value)}")


def crowd_spec(source: str, raw: object, start: Pose, goal: Goal) -> CrowdSpec | None:
    """``[crowd]`` as a :class:`CrowdSpec` (``None`` when absent).

    The default region is the box spanned by start and goal, widened by 2 m up and down.
    """
    if raw is None:
        return None
    checked = check_table(source, "[crowd]", raw, CROWD)
    if not isinstance(raw, Mapping):  # pragma: no cover - check_table refused it
        raise ScenarioError(f"{source}: [crowd]: expected a table, got {describe(raw)}")
    model = str(checked.get("model", "orca"))
    if model not in CROWD_MODELS:
        raise ScenarioError(
            f"{source}: [crowd].model: expected one of: {', '.join(CROWD_MODELS)}, got "
            f"{describe(model)}"
        )
    agents = _integer(source, "[crowd].agents", raw.get("agents", 0))
    if agents > MAX_AGENTS:
        raise ScenarioError(
            f"{source}: [crowd].agents: expected at most {MAX_AGENTS}, got {agents}"
        )
    seed = _integer(source, "[crowd].seed", raw.get("seed", 0))
    neighbors = _integer(source, "[crowd].max_neighbors", raw.get("max_neighbors", 10))
    region_raw = raw.get("region")
    if region_raw is None:
        region = (
            min(start.x, goal.x),
            min(start.y, goal.y) - 2.0,
            max(start.x, goal.x),
            max(start.y, goal.y) + 2.0,
        )
    else:
        ok = isinstance(region_raw, list) and len(region_raw) == 4
        lo = _pair(source, "[crowd].region", region_raw[:2]) if ok else (0.0, 0.0)
        hi = _pair(source, "[crowd].region", region_raw[2:]) if ok else (0.0, 0.0)
        if not ok or not (hi[0] > lo[0] and hi[1] > lo[1]):
            raise ScenarioError(
                f"{source}: [crowd].region: expected [x_min, y_min, x_max, y_max] with "
                f"x_max > x_min and y_max > y_min, got {describe(region_raw)}"
            )
        region = (lo[0], lo[1], hi[0], hi[1])
    reactive = raw.get("reactive", False)
    if not isinstance(reactive, bool):
        raise ScenarioError(
            f"{source}: [crowd].reactive: expected true or false, got {describe(reactive)}"
        )
    base = CrowdSpec()
    social = {k: float(checked.get(k, getattr(base, k))) for k in SOCIAL_KEYS}
    if social["view_angle"] > 180.0:
        raise ScenarioError(
            f"{source}: [crowd].view_angle: expected a number in (0, 180] (degrees), got "
            f"{social['view_angle']:g}"
        )
    if social["out_of_view"] > 1.0:
        raise ScenarioError(
            f"{source}: [crowd].out_of_view: expected a number in [0, 1], got "
            f"{social['out_of_view']:g}"
        )
    return CrowdSpec(
        model=model,
        agents=agents,
        seed=seed,
        radius=float(checked.get("radius", base.radius)),
        speed=float(checked.get("speed", base.speed)),
        region=region,
        dt=float(checked.get("dt", base.dt)),
        time_horizon=float(checked.get("time_horizon", base.time_horizon)),
        neighbor_dist=float(checked.get("neighbor_dist", base.neighbor_dist)),
        max_neighbors=neighbors,
        reactive=reactive,
        **social,
    )
