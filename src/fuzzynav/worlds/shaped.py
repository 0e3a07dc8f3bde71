"""The world families made of walls, polygons and maps (issue 15; docs/worlds.md).

Every family's world ``i`` of seed ``s`` is drawn from its own generator,
``default_rng(SeedSequence(s, spawn_key=(i, k)))`` with ``k`` the family's number in
:data:`FAMILY_KEYS` (so a family's worlds do not depend on the circle worlds nor on each
other), inside the circle worlds' field (:attr:`WorldSpec.box`, default 6 x 4 m, the start
``(0, 0)`` facing the goal ``(4, 0)``) whose four edges are walls of thickness 0:

* ``corridor``: with probability 1/2 the whole field is one row of rooms, otherwise a
  corridor: the field's top and bottom walls move in to ``y = +-h / 2``, ``h`` uniform in
  ``[1, 2.5]`` m. One to three partitions (walls of thickness :data:`PARTITION`) cross it
  at ``x`` uniform in ``[0.6, 3.4]`` m, at least 0.5 m apart; each has one or two doorways,
  of clear width uniform in ``[0.25, 0.5]`` m (the robot's diameter is 0.1 m, so always
  passable), placed uniformly along it and not overlapping.
* ``utrap``: one U-shaped polygon (arms and back :data:`U_THICKNESS` thick), inner width
  uniform in ``[0.6, 1.2]`` m, depth in ``[0.5, 1.0]`` m, centred at ``x`` in
  ``[1.6, 2.4]``, ``y`` in ``[-0.3, 0.3]`` m; with probability 1/2 it opens towards the
  start (the robot, facing the goal, drives into the U: the classic local minimum of
  reactive controllers), otherwise towards the goal (the robot meets its back).
* ``barn``: an occupancy grid of :data:`BARN_CELL` cells over the field, drawn by cellular
  automata as in BARN (Perille et al. 2020): each cell occupied with probability ``p``
  uniform in ``[0.2, 0.3]``, then 2-4 smoothing passes (a cell with ``>= 5`` of its 8
  neighbours occupied becomes occupied, one with ``<= 1`` free; the field's outside counts
  as free), then no occupied cell is left within 0.35 m of the start or the goal. Stored as a map
  (``[map]``, a PNG beside the world's TOML): exact distances, exact ray casts, and each
  8-connected group of cells is one obstacle for oracle perception.

A world is kept when its start and goal are clear of every obstacle inflated by the robot
radius and the robot's centre has a path to the goal (the reference path of
:func:`reference_path`, which must be finite); otherwise the family draws it again (up to
``spec.world_tries`` times). Its difficulty: ``density`` is the obstacles' area over the
field's (walls ``length x thickness``, polygons by the shoelace formula, map cells),
``narrowest_gap`` is :func:`fuzzynav.worlds.measures.chord_gap` (circle worlds keep their
gates), ``shortest_path`` the reference path's length; and BARN's five measures
(:mod:`fuzzynav.worlds.measures`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Goal, GridMap, Polygon, Scenario, Wall
from fuzzynav.world import World
from fuzzynav.worlds.difficulty import Difficulty
from fuzzynav.worlds.generator import (
    GeneratedWorld,
    WorldGenerationError,
    WorldSpec,
    check_seed_index,
    world_meta,
)
from fuzzynav.worlds.measures import Measures, chord_gap, measure_world
from fuzzynav.worlds.shortest_path import Box, ShortestPath

__all__ = [
    "BARN_CELL",
    "FAMILY_KEYS",
    "PARTITION",
    "U_THICKNESS",
    "box_walls",
    "family_rng",
    "generate_shaped",
    "reference_path",
    "shape_density",
]

FAMILY_KEYS = {"corridor": 1, "utrap": 2, "barn": 3}
"""Each shaped family's key in its worlds' seed sequence."""
PARTITION = 0.05
"""[m] the corridor family's partition thickness."""
U_THICKNESS = 0.1
"""[m] the U-trap's arm and back thickness."""
BARN_CELL = 0.05
"""[m] the barn family's map cell (the robot's diameter is two cells, BARN's about three)."""
_CLEAR = 0.35  # [m] cells this close to the start or the goal are cleared (barn)

BoolArray = NDArray[np.bool_]


def family_rng(family: str, seed: int, index: int) -> np.random.Generator:
    """The generator of world ``index`` of ``seed`` in a shaped family."""
    key = FAMILY_KEYS[family]
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index, key)))


def box_walls(box: Box) -> tuple[Wall, ...]:
    """The four edges of ``box`` as walls of thickness 0 (bottom, right, top, left)."""
    corners = [
        (box.x_min, box.y_min),
        (box.x_max, box.y_min),
        (box.x_max, box.y_max),
        (box.x_min, box.y_max),
    ]
    return tuple(
        Wall(a[0], a[1], b[0], b[1])
        for a, b in zip(corners, corners[1:] + corners[:1], strict=True)
    )


def reference_path(scenario: Scenario) -> ShortestPath:
    """The families' shortest path: :func:`fuzzynav.worlds.difficulty.optimal_path`.

    That is the grid path of :mod:`fuzzynav.worlds.grid_path` for walls, polygons and maps
    today; the hook for an exact visibility graph of walls and polygons: once
    ``optimal_path`` gives one, every family's ``shortest_path`` and ``L_opt`` use it.
    """
    from fuzzynav.worlds.difficulty import optimal_path  # noqa: PLC0415

    return optimal_path(scenario)


def _corridor(spec: WorldSpec, rng: np.random.Generator) -> tuple[tuple[Wall, ...], str]:
    box = spec.box
    rooms = bool(rng.random() < 0.5)
    if rooms:
        y_lo, y_hi = box.y_min, box.y_max
    else:
        h = float(rng.uniform(1.0, min(2.5, box.y_max - box.y_min)))
        y_lo, y_hi = -0.5 * h, 0.5 * h
    walls = list(box_walls(Box(box.x_min, box.x_max, y_lo, y_hi)))
    k = int(rng.integers(1, 4))
    xs: list[float] = []
    while len(xs) < k:
        x = float(rng.uniform(0.6, 3.4))
        if all(abs(x - other) >= 0.5 for other in xs):
            xs.append(x)
    half = 0.5 * PARTITION
    for x in sorted(xs):
        n_doors = int(rng.integers(1, 3))
        doors: list[tuple[float, float]] = []
        while len(doors) < n_doors:
            width = float(rng.uniform(0.25, 0.5))
            lo = float(rng.uniform(y_lo, y_hi - width))
            if all(lo + width + PARTITION < a or b + PARTITION < lo for a, b in doors):
                doors.append((lo, lo + width))
        doors.sort()
        # The wall pieces between the doorways; their rounded ends stop at the door edges.
        edges = [y_lo - half, *[v for door in doors for v in door], y_hi + half]
        for a, b in zip(edges[0::2], edges[1::2], strict=True):
            if b - a > PARTITION:
                walls.append(Wall(x, a + half, x, b - half, PARTITION))
    kind = "rooms" if rooms else f"a corridor {y_hi - y_lo:.2f} m wide"
    return tuple(walls), f"{kind}, {k} partition(s) with doorways"


def _utrap(spec: WorldSpec, rng: np.random.Generator) -> tuple[Polygon, str]:
    w = float(rng.uniform(0.6, 1.2))
    d = float(rng.uniform(0.5, 1.0))
    cx = float(rng.uniform(1.6, 2.4))
    cy = float(rng.uniform(-0.3, 0.3))
    towards_start = bool(rng.random() < 0.5)
    t = U_THICKNESS
    x_open, x_back = cx - 0.5 * d, cx + 0.5 * d
    top, bottom = cy + 0.5 * w, cy - 0.5 * w
    pts = [
        (x_open, bottom - t),
        (x_back + t, bottom - t),
        (x_back + t, top + t),
        (x_open, top + t),
        (x_open, top),
        (x_back, top),
        (x_back, bottom),
        (x_open, bottom),
    ]
    if not towards_start:  # mirror about x = cx: the U opens towards the goal
        pts = [(2.0 * cx - x, y) for x, y in reversed(pts)]
    way = "towards the start (a trap)" if towards_start else "towards the goal"
    return Polygon(tuple(pts)), f"a U {w:.2f} m wide, {d:.2f} m deep, open {way}"


def _smooth(occ: BoolArray) -> BoolArray:
    pad = np.pad(occ.astype(np.int8), 1)
    rows, cols = occ.shape
    count = sum(
        pad[1 + dj : 1 + dj + rows, 1 + di : 1 + di + cols]
        for dj in (-1, 0, 1)
        for di in (-1, 0, 1)
        if dj or di
    )
    return np.asarray((occ | (count >= 5)) & ~(count <= 1))


def _barn(
    spec: WorldSpec, rng: np.random.Generator, start: Pose, goal: tuple[float, float]
) -> tuple[GridMap, str]:
    box = spec.box
    cols = round((box.x_max - box.x_min) / BARN_CELL)
    rows = round((box.y_max - box.y_min) / BARN_CELL)
    fill = float(rng.uniform(0.2, 0.3))
    passes = int(rng.integers(2, 5))
    occ = rng.random((rows, cols)) < fill
    for _ in range(passes):
        occ = _smooth(occ)
    cx = box.x_min + (np.arange(cols) + 0.5) * BARN_CELL
    cy = box.y_min + (np.arange(rows) + 0.5) * BARN_CELL
    gx, gy = np.meshgrid(cx, cy)
    for px, py in ((start.x, start.y), goal):
        occ &= np.hypot(gx - px, gy - py) > _CLEAR + 0.5 * math.sqrt(2.0) * BARN_CELL
    occ = np.ascontiguousarray(occ)
    occ.setflags(write=False)
    grid = GridMap(occ, BARN_CELL, box.x_min, box.y_min, "", 0.5)
    return grid, f"a BARN-like map (fill {fill:.2f}, {passes} smoothing passes)"


def shape_density(scenario: Scenario, box: Box) -> float:
    """The obstacles' area over the field's (overlaps counted twice; module docstring)."""
    area = 0.0
    for c in scenario.obstacles:
        area += math.pi * c.radius**2
    for w in scenario.walls:
        area += math.hypot(w.x1 - w.x0, w.y1 - w.y0) * w.thickness
        area += math.pi * (0.5 * w.thickness) ** 2
    for poly in scenario.polygons:
        p = np.asarray(poly.points, dtype=np.float64)
        area += 0.5 * abs(
            float(np.dot(p[:, 0], np.roll(p[:, 1], -1)))
            - float(np.dot(p[:, 1], np.roll(p[:, 0], -1)))
        )
    grid = scenario.grid_map
    if grid is not None:
        area += float(np.count_nonzero(np.asarray(grid.occupied))) * grid.resolution**2
    return area / ((box.x_max - box.x_min) * (box.y_max - box.y_min))


def generate_shaped(family: str, spec: WorldSpec, seed: int, index: int) -> GeneratedWorld:
    """World ``index`` of ``seed`` in the shaped ``family`` (module docstring).

    Raises:
        WorldGenerationError: no valid world within ``spec.world_tries`` draws.
    """
    check_seed_index("generate_shaped", seed, index)
    rng = family_rng(family, seed, index)
    box = spec.box
    start = Pose(0.0, 0.0, 0.0)
    goal = (spec.width - 2.0 * spec.margin, 0.0)
    rr = spec.robot.radius
    for attempt in range(1, spec.world_tries + 1):
        walls: tuple[Wall, ...] = box_walls(box)
        polygons: tuple[Polygon, ...] = ()
        grid: GridMap | None = None
        if family == "corridor":
            walls, what = _corridor(spec, rng)
        elif family == "utrap":
            polygon, what = _utrap(spec, rng)
            polygons = (polygon,)
        elif family == "barn":
            grid, what = _barn(spec, rng, start, goal)
        else:
            raise WorldGenerationError(f"generate_shaped: unknown family {family!r}")
        scenario = Scenario(
            name=f"world_{index:04d}",
            start=start,
            goal=Goal(goal[0], goal[1]),
            robot=spec.robot,
            dt=spec.dt,
            time_limit=spec.time_limit,
            walls=walls,
            polygons=polygons,
            grid_map=grid,
        )
        world = World.from_scenario(scenario)
        clear = world.clearance(np.array([start.x, goal[0]]), np.array([start.y, goal[1]]), rr)
        if not bool((clear >= 0.0).all()):
            continue
        path = reference_path(scenario)
        if not path.exists:
            continue
        cap = min(box.x_max - box.x_min, box.y_max - box.y_min)
        difficulty = Difficulty(
            density=shape_density(scenario, box),
            narrowest_gap=chord_gap(world, path, cap),
            shortest_path=path.length,
            straight_line=math.hypot(goal[0] - start.x, goal[1] - start.y),
        )
        measures = measure_world(world, path)
        scenario = replace(
            scenario,
            description=(
                f"{family} world {index} of seed {seed}: {what}, shortest path {path.length:.3f} m"
            ),
            meta=family_meta(family, spec, seed, index, difficulty, measures),
        )
        return GeneratedWorld(index, seed, scenario, difficulty, path, attempt, measures)
    raise WorldGenerationError(
        f"generate_shaped: expected a {family} world with a free path within "
        f"{spec.world_tries} draws, got none (seed {seed}, world {index})"
    )


def family_meta(  # noqa: PLR0917  # the world's identity and its numbers
    family: str,
    spec: WorldSpec,
    seed: int,
    index: int,
    difficulty: Difficulty,
    measures: Measures,
) -> dict[str, float | str]:
    """A family world's ``[meta]``: the circle worlds' keys, ``family`` and BARN's five."""
    base = world_meta(spec, seed, index, difficulty)
    meta: dict[str, float | str] = {"generator": base.pop("generator"), "family": family, **base}
    meta.update(measures.as_dict())
    return meta
