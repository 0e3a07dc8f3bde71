"""``[[walls]]``, ``[[polygons]]`` and ``[map]`` in scenario files (issue 15; docs/scenarios.md).

Checked as strictly as circles: unknown keys, types, NaN and inf, coordinates within
:data:`fuzzynav.limits.EXTENT`, a wall of length 0 and thickness 0, a polygon of fewer than 3
points, with a repeated point, of zero area or crossing itself, an unreadable or malformed
map image, and a start or goal inside (or within the robot radius of) any of them. Each
failure is a one-line :class:`~fuzzynav.scenarios.schema.ScenarioError`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np

from fuzzynav import limits
from fuzzynav.geometry import Shapes
from fuzzynav.maps import MapError, occupancy, read_image, read_ros_yaml
from fuzzynav.scenarios.model import GridMap, Polygon, Wall
from fuzzynav.scenarios.schema import Key, ScenarioError, Table, check_number, check_table, describe

__all__ = ["check_clear", "parse_shapes"]

WALL = Table(
    (
        Key("start", "section", required=True),
        Key("end", "section", required=True),
        Key("thickness", minimum=0.0, strict=False),
    )
)
POLYGON = Table((Key("points", "section", required=True),))
MAP = Table(
    (
        Key("image", "string"),
        Key("yaml", "string"),
        Key("resolution", minimum=0.0),
        Key("origin", "section"),
        Key("threshold", minimum=0.0, strict=False),
        Key("negate", "section"),
    )
)


def _point(source: str, where: str, value: object) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise ScenarioError(f"{source}: {where}: expected a point [x, y], got {describe(value)}")
    x = check_number(source, f"{where}[0]", value[0], Key("x"))
    y = check_number(source, f"{where}[1]", value[1], Key("y"))
    for c in (x, y):
        limits.EXTENT.check(abs(c), f"{source}: {where}")
    return x, y


def _array(source: str, key: str, value: object) -> list[object]:
    if not isinstance(value, list):
        raise ScenarioError(
            f"{source}: {key}: expected an array of tables ([[{key}]]), got {describe(value)}"
        )
    limits.OBSTACLES.check(len(value), f"{source}: [[{key}]]")
    return value


def _cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _on(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> bool:
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def segments_meet(
    a: tuple[float, float], b: tuple[float, float], c: tuple[float, float], d: tuple[float, float]
) -> bool:
    """Whether the closed segments ``ab`` and ``cd`` share a point (touching counts)."""
    d1, d2 = _cross(c, d, a), _cross(c, d, b)
    d3, d4 = _cross(a, b, c), _cross(a, b, d)
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    return (
        (d1 == 0 and _on(a, c, d))
        or (d2 == 0 and _on(b, c, d))
        or (d3 == 0 and _on(c, a, b))
        or (d4 == 0 and _on(d, a, b))
    )


def polygon_problem(points: list[tuple[float, float]]) -> str:
    """What is wrong with a polygon's points ("" when nothing): see the module docstring."""
    n = len(points)
    if n < 3:
        return f"expected at least 3 points, got {n}"
    for i in range(n):
        if points[i] == points[(i + 1) % n]:
            return f"expected distinct consecutive points, got point {i} repeated"
    edges = [(points[i], points[(i + 1) % n]) for i in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            a, b = edges[i]
            c, d = edges[j]
            if j == i + 1 or (i == 0 and j == n - 1):
                # Neighbours share one vertex; they must not fold back over each other.
                shared, p, q = (b, a, d) if j == i + 1 else (a, b, c)
                if _cross(shared, p, q) == 0 and (
                    (p[0] - shared[0]) * (q[0] - shared[0])
                    + (p[1] - shared[1]) * (q[1] - shared[1])
                    > 0
                ):
                    return f"expected a simple polygon, got edges {i} and {j} overlapping"
                continue
            if segments_meet(a, b, c, d):
                return f"expected a simple polygon, got edges {i} and {j} crossing"
    area = 0.5 * sum(
        points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1]
        for i in range(n)
    )
    if area == 0.0:
        return "expected a polygon of non-zero area, got collinear points"
    return ""


def _walls(source: str, raw: object) -> tuple[Wall, ...]:
    out = []
    for i, entry in enumerate(_array(source, "walls", raw)):
        where = f"[walls][{i}]"
        values = check_table(source, where, entry, WALL)
        assert isinstance(entry, Mapping)
        x0, y0 = _point(source, f"{where}.start", entry["start"])
        x1, y1 = _point(source, f"{where}.end", entry["end"])
        thickness = float(values.get("thickness", 0.0))
        limits.EXTENT.check(thickness, f"{source}: {where}.thickness")
        if (x0, y0) == (x1, y1) and thickness == 0.0:
            raise ScenarioError(
                f"{source}: {where}: expected start != end or a thickness > 0, got a wall of "
                f"length 0 and thickness 0 at ({x0:g}, {y0:g})"
            )
        out.append(Wall(x0, y0, x1, y1, thickness))
    return tuple(out)


def _polygons(source: str, raw: object) -> tuple[Polygon, ...]:
    out = []
    for i, entry in enumerate(_array(source, "polygons", raw)):
        where = f"[polygons][{i}]"
        check_table(source, where, entry, POLYGON)
        assert isinstance(entry, Mapping)
        points_raw = entry["points"]
        if not isinstance(points_raw, list):
            raise ScenarioError(
                f"{source}: {where}.points: expected an array of points [[x, y], ...], "
                f"got {describe(points_raw)}"
            )
        limits.OBSTACLES.check(len(points_raw), f"{source}: {where}.points")
        points = [_point(source, f"{where}.points[{k}]", p) for k, p in enumerate(points_raw)]
        problem = polygon_problem(points)
        if problem:
            raise ScenarioError(f"{source}: {where}.points: {problem}")
        out.append(Polygon(tuple(points)))
    return tuple(out)


def _base_dir(source: str) -> Path:
    path = Path(source)
    return path.parent if source and not source.startswith("<") else Path.cwd()


def _grid_map(source: str, raw: object) -> GridMap | None:
    if raw is None:
        return None
    values = check_table(source, "[map]", raw, MAP)
    assert isinstance(raw, Mapping)
    base = _base_dir(source)
    if "yaml" in values:
        extra = [k for k in ("image", "resolution", "origin", "threshold", "negate") if k in raw]
        if extra:
            raise ScenarioError(
                f"{source}: [map].{extra[0]}: expected either yaml or image (the YAML file "
                "gives the image, resolution, origin and threshold), got both"
            )
        yaml_path = Path(str(values["yaml"]))
        if not yaml_path.is_absolute():
            yaml_path = base / yaml_path
        try:
            ros = read_ros_yaml(yaml_path)
            grey = read_image(ros.image)
        except MapError as exc:
            raise ScenarioError(f"{source}: [map].yaml: {exc}") from None
        occ = occupancy(grey, ros.occupied_thresh, negate=ros.negate)
        grid = _make_map(source, occ, ros.resolution, (ros.origin_x, ros.origin_y), str(yaml_path))
        return replace(grid, threshold=ros.occupied_thresh, negate=ros.negate)
    if "image" not in values:
        raise ScenarioError(f"{source}: [map].image: missing required key (expected a string)")
    if "resolution" not in values:
        raise ScenarioError(
            f"{source}: [map].resolution: missing required key (expected a number > 0)"
        )
    origin = _point(source, "[map].origin", raw.get("origin", [0.0, 0.0]))
    threshold = float(values.get("threshold", 0.5))
    if threshold >= 1.0:
        raise ScenarioError(
            f"{source}: [map].threshold: expected a number in [0, 1), got {threshold:g}"
        )
    negate = raw.get("negate", False)
    if not isinstance(negate, bool):
        raise ScenarioError(
            f"{source}: [map].negate: expected true or false, got {describe(negate)}"
        )
    image = Path(str(values["image"]))
    if not image.is_absolute():
        image = base / image
    try:
        grey = read_image(image)
    except MapError as exc:
        raise ScenarioError(f"{source}: [map].image: {exc}") from None
    occ = occupancy(grey, threshold, negate=negate)
    grid = _make_map(source, occ, float(values["resolution"]), origin, str(image))
    return replace(grid, threshold=threshold, negate=negate)


def _make_map(
    source: str, occ: np.ndarray, resolution: float, origin: tuple[float, float], image: str
) -> GridMap:
    limits.GRID_CELLS.check(occ.size, f"{source}: [map]")
    limits.EXTENT.check(resolution * max(occ.shape), f"{source}: [map].resolution")
    occ.setflags(write=False)
    return GridMap(occ, resolution, origin[0], origin[1], image)


def parse_shapes(
    source: str, doc: Mapping[str, object]
) -> tuple[tuple[Wall, ...], tuple[Polygon, ...], GridMap | None]:
    """The ``[[walls]]``, ``[[polygons]]`` and ``[map]`` of a parsed scenario document."""
    walls = _walls(source, doc.get("walls", []))
    polygons = _polygons(source, doc.get("polygons", []))
    grid_map = _grid_map(source, doc.get("map"))
    return walls, polygons, grid_map


def check_clear(  # noqa: PLR0917
    source: str,
    section: str,
    point: tuple[float, float],
    walls: tuple[Wall, ...],
    polygons: tuple[Polygon, ...],
    grid_map: GridMap | None,
    robot_radius: float,
) -> None:
    """Raise when ``point`` lies inside (or within ``robot_radius`` of) a wall, polygon or map."""
    if not walls and not polygons and grid_map is None:
        return
    shapes = Shapes(walls, polygons, grid_map)
    d = shapes.signed_distance(point[0], point[1])
    names = [f"[walls][{i}]" for i in range(len(walls))]
    names += [f"[polygons][{i}]" for i in range(len(polygons))]
    names += ["[map]"] if grid_map is not None else []
    for name, value in zip(names, d.tolist(), strict=True):
        if not value >= robot_radius:
            inside = "inside" if value < 0.0 else f"{value:g} m from"
            raise ScenarioError(
                f"{source}: {section}: expected a position clear of every obstacle inflated by "
                f"the robot radius {robot_radius:g} m, got ({point[0]:g}, {point[1]:g}) "
                f"{inside} {name}"
            )
