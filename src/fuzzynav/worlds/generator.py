"""Seeded random worlds (SPEC section 11): circles in a field, a path guaranteed.

A world of :class:`WorldSpec` ``spec`` is drawn as follows (all lengths in metres):

1. The field is ``[-margin, width - margin] x [-height/2, height/2]``: with the defaults
   (6 x 4 m, margin 1 m) the start is ``(0, 0)`` facing +x and the goal ``(4, 0)``, the
   paper's geometry. With ``random_start_goal`` both are drawn uniformly in the field shrunk
   by ``clearance + robot_radius``, at least ``width / 2`` apart, the start facing the goal.
2. The number of obstacles ``n`` is drawn uniformly from ``[n_min, n_max]``; each circle's
   radius uniformly from ``[r_min, r_max]`` and its centre uniformly such that the circle
   lies inside the field. A circle is redrawn (up to ``placement_tries`` times) when it
   overlaps an earlier one (``|c_i - c_j| < r_i + r_j``) or comes within ``clearance`` of
   the robot's disc at the start or the goal (``|c - p| < r + robot_radius + clearance``).
3. The world is kept when a collision-free path for the robot exists, by two checks that
   must agree: the occupancy grid (:mod:`fuzzynav.worlds.grid`, cells <= ``cell``) connects
   the start's and the goal's cells, and the exact visibility graph
   (:mod:`fuzzynav.worlds.shortest_path`) finds a path, both *inside the field* (the
   robot's disc within its edges). Otherwise every circle is drawn again. This is a
   condition on the world only: the field's edges are not walls, the simulator has none
   (SPEC 11), so a robot may drive round the outside; the bench's reference ``L_opt``
   (:func:`fuzzynav.worlds.difficulty.optimal_path`) has no walls either.

Seeding: world ``i`` of seed ``s`` uses ``np.random.default_rng(SeedSequence(s,
spawn_key=(i,)))``, the ``i``-th child of ``SeedSequence(s).spawn(...)``; so world ``i``
is the same whatever the number of worlds asked for, and the same on every machine.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.limits import GRID_CELLS
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, RobotSpec, Scenario
from fuzzynav.worlds.difficulty import Difficulty, density, narrowest_gap
from fuzzynav.worlds.grid import occupancy_grid
from fuzzynav.worlds.measures import Measures
from fuzzynav.worlds.shortest_path import Box, ShortestPath, shortest_path

__all__ = [
    "GENERATOR",
    "GeneratedWorld",
    "WorldGenerationError",
    "WorldSpec",
    "check_seed_index",
    "generate_world",
    "iter_worlds",
    "world_rng",
]

FloatArray = NDArray[np.float64]

GENERATOR = "fuzzynav.worlds v1"
"""Written into every world's ``[meta].generator``; changes when the algorithm does."""


# Seeds and indices are written into [meta] as TOML numbers read back as floats: exact
# up to 2**53.
_MAX_SEED = 2**53


class WorldGenerationError(InputValueError):
    """A world specification is invalid, or no valid world can be drawn from it."""


@dataclass(frozen=True, slots=True)
class WorldSpec:
    """How random worlds are drawn (see the module docstring).

    Attributes:
        width, height: field size [m] (> 0).
        margin: distance of the start and goal from the field's left and right edges [m].
        n_min, n_max: the number of obstacles is uniform in ``[n_min, n_max]``.
        r_min, r_max: obstacle radii are uniform in ``[r_min, r_max]`` [m] (``0 < r_min``).
        clearance: gap between an obstacle and the robot's disc at start and goal [m].
        random_start_goal: draw the start and the goal instead of the fixed ones.
        cell: largest occupancy-grid cell side [m] (``<= 0.02``, SPEC 11).
        robot: the robot (radius and limits) written into every world.
        dt, time_limit: written into every world [s].
        placement_tries: redraws of one circle before the whole world is redrawn.
        world_tries: redraws of a whole world before giving up.
    """

    width: float = 6.0
    height: float = 4.0
    margin: float = 1.0
    n_min: int = 8
    n_max: int = 8
    r_min: float = 0.1
    r_max: float = 0.4
    clearance: float = 0.3
    random_start_goal: bool = False
    cell: float = 0.02
    robot: RobotSpec = field(default_factory=RobotSpec)
    dt: float = 0.01
    time_limit: float = 60.0
    placement_tries: int = 200
    world_tries: int = 100

    def __post_init__(self) -> None:
        checks = (
            ("width", self.width > 0.0),
            ("height", self.height > 0.0),
            ("margin", 0.0 <= self.margin < self.width / 2.0),
            ("n_min", isinstance(self.n_min, int) and self.n_min >= 0),
            ("n_max", isinstance(self.n_max, int) and self.n_max >= self.n_min),
            ("r_min", self.r_min > 0.0),
            ("r_max", self.r_max >= self.r_min and 2.0 * self.r_max < min(self.width, self.height)),
            ("clearance", self.clearance >= 0.0),
            ("robot", 0.0 < self.robot.radius < 0.5 * min(self.width, self.height)),
            ("cell", 0.0 < self.cell <= 0.02),
            ("dt", self.dt > 0.0),
            ("time_limit", self.time_limit > 0.0),
            ("placement_tries", self.placement_tries >= 1),
            ("world_tries", self.world_tries >= 1),
        )
        for name, ok in checks:
            value = getattr(self, name)
            if not ok or (isinstance(value, float) and not math.isfinite(value)):
                raise WorldGenerationError(
                    f"WorldSpec.{name}: expected {_EXPECTED[name]}, got {value!r}"
                )
        # The occupancy grid is allocated whole: its cell count is checked first.
        cells = math.ceil(self.width / self.cell) * math.ceil(self.height / self.cell)
        GRID_CELLS.check(cells, "WorldSpec.width x height", how="grid cells")

    @property
    def box(self) -> Box:
        """The field (the generator's free path stays inside it; not walls in simulation)."""
        half = 0.5 * self.height
        return Box(-self.margin, self.width - self.margin, -half, half)


_EXPECTED = {
    "width": "a number > 0",
    "height": "a number > 0",
    "margin": "a number in [0, width / 2)",
    "n_min": "an integer >= 0",
    "n_max": "an integer >= n_min",
    "r_min": "a number > 0",
    "r_max": "a number >= r_min with 2 r_max < min(width, height)",
    "clearance": "a number >= 0",
    "robot": "a RobotSpec with 0 < radius < min(width, height) / 2",
    "cell": "a number in (0, 0.02]",
    "dt": "a number > 0",
    "time_limit": "a number > 0",
    "placement_tries": "an integer >= 1",
    "world_tries": "an integer >= 1",
}


@dataclass(frozen=True, slots=True, eq=False)
class GeneratedWorld:
    """One random world.

    Attributes:
        index: ``i`` in ``0..N-1``; seed: the seed it was drawn from.
        scenario: the world as a scenario (its ``meta`` holds the difficulty).
        difficulty: the measures of :mod:`fuzzynav.worlds.difficulty`.
        path: the exact shortest path of the robot's centre.
        attempts: how many whole worlds were drawn before this one was kept (>= 1).
        measures: BARN's five measures (:mod:`fuzzynav.worlds.measures`), given by the
            families beside ``circles`` (``None``: not computed).
    """

    index: int
    seed: int
    scenario: Scenario
    difficulty: Difficulty
    path: ShortestPath
    attempts: int
    measures: Measures | None = None


def world_rng(seed: int, index: int) -> np.random.Generator:
    """The generator of world ``index`` of ``seed`` (the ``index``-th spawned child)."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


def _start_goal(spec: WorldSpec, rng: np.random.Generator) -> tuple[Pose, tuple[float, float]]:
    box = spec.box
    if not spec.random_start_goal:
        return Pose(0.0, 0.0, 0.0), (spec.width - 2.0 * spec.margin, 0.0)
    inset = spec.clearance + spec.robot.radius
    lo = np.array([box.x_min + inset, box.y_min + inset])
    hi = np.array([box.x_max - inset, box.y_max - inset])
    for _ in range(spec.placement_tries):
        s, g = rng.uniform(lo, hi), rng.uniform(lo, hi)
        if math.hypot(*(g - s)) >= 0.5 * spec.width:
            heading = math.atan2(g[1] - s[1], g[0] - s[0])
            return Pose(float(s[0]), float(s[1]), heading), (float(g[0]), float(g[1]))
    raise WorldGenerationError(
        f"WorldSpec: expected a field where start and goal can be {0.5 * spec.width:g} m "
        f"apart, got {spec.width:g} x {spec.height:g} m with clearance {spec.clearance:g} m"
    )


def _circles(
    spec: WorldSpec, rng: np.random.Generator, start: Pose, goal: tuple[float, float]
) -> list[tuple[float, float, float]] | None:
    box = spec.box
    n = int(rng.integers(spec.n_min, spec.n_max + 1))
    keep_out = spec.robot.radius + spec.clearance
    circles: list[tuple[float, float, float]] = []
    for _ in range(n):
        for _ in range(spec.placement_tries):
            r = float(rng.uniform(spec.r_min, spec.r_max))
            x = float(rng.uniform(box.x_min + r, box.x_max - r))
            y = float(rng.uniform(box.y_min + r, box.y_max - r))
            if math.hypot(x - start.x, y - start.y) < r + keep_out:
                continue
            if math.hypot(x - goal[0], y - goal[1]) < r + keep_out:
                continue
            if any(math.hypot(x - cx, y - cy) < r + cr for cx, cy, cr in circles):
                continue
            circles.append((x, y, r))
            break
        else:
            return None
    return circles


def check_seed_index(where: str, seed: object, index: object) -> None:
    """A :class:`WorldGenerationError` unless both are integers in ``[0, 2**53]``."""
    for name, value in (("seed", seed), ("index", index)):
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= _MAX_SEED:
            raise WorldGenerationError(
                f"{where}: {name}: expected an integer in [0, 2**53], got {value!r}"
            )


def generate_world(spec: WorldSpec, seed: int, index: int) -> GeneratedWorld:
    """World ``index`` of ``seed`` (see the module docstring).

    Raises:
        WorldGenerationError: no valid world within ``spec.world_tries`` draws.
    """
    check_seed_index("generate_world", seed, index)
    rng = world_rng(seed, index)
    box = spec.box
    rr = spec.robot.radius
    inner = Box(box.x_min + rr, box.x_max - rr, box.y_min + rr, box.y_max - rr)
    for attempt in range(1, spec.world_tries + 1):
        start, goal = _start_goal(spec, rng)
        circles = _circles(spec, rng, start, goal)
        if circles is None:
            continue
        arr = np.array(circles, dtype=np.float64).reshape(-1, 3)
        centres, radii = arr[:, :2], arr[:, 2]
        grid = occupancy_grid(box, centres, radii, rr, spec.cell)
        if not grid.connected((start.x, start.y), goal):
            continue
        path = shortest_path((start.x, start.y), goal, centres, radii + rr, inner)
        if not path.exists:
            continue
        difficulty = Difficulty(
            density=density(radii, box),
            narrowest_gap=narrowest_gap(path, centres, radii, box),
            shortest_path=path.length,
            straight_line=math.hypot(goal[0] - start.x, goal[1] - start.y),
        )
        scenario = _scenario(spec, seed, index, start, goal, circles, difficulty)
        return GeneratedWorld(index, seed, scenario, difficulty, path, attempt)
    raise WorldGenerationError(
        f"generate_world: expected a world with a free path within {spec.world_tries} draws, "
        f"got none (seed {seed}, world {index}: too many or too large obstacles?)"
    )


def world_meta(
    spec: WorldSpec, seed: int, index: int, difficulty: Difficulty
) -> dict[str, float | str]:
    """A generated world's ``[meta]``: its identity, its field and its difficulty."""
    return {
        "generator": GENERATOR,
        "seed": seed,
        "world": index,
        "width": spec.width,
        "height": spec.height,
        "x_min": spec.box.x_min,
        "y_min": spec.box.y_min,
        "density": difficulty.density,
        "narrowest_gap": difficulty.narrowest_gap,
        "shortest_path": difficulty.shortest_path,
        "straight_line": difficulty.straight_line,
        "path_ratio": difficulty.path_ratio,
    }


def _scenario(  # noqa: PLR0917  # private: one call site, every piece of a world
    spec: WorldSpec,
    seed: int,
    index: int,
    start: Pose,
    goal: tuple[float, float],
    circles: list[tuple[float, float, float]],
    difficulty: Difficulty,
) -> Scenario:
    meta = world_meta(spec, seed, index, difficulty)
    return Scenario(
        name=f"world_{index:04d}",
        start=start,
        goal=Goal(goal[0], goal[1]),
        obstacles=tuple(Circle(x, y, r) for x, y, r in circles),
        robot=spec.robot,
        dt=spec.dt,
        time_limit=spec.time_limit,
        description=(
            f"random world {index} of seed {seed}: {len(circles)} obstacles, "
            f"density {difficulty.density:.3f}, shortest path {difficulty.shortest_path:.3f} m"
        ),
        meta=meta,
    )


def iter_worlds(spec: WorldSpec, seed: int, n: int, first: int = 0) -> Iterator[GeneratedWorld]:
    """Worlds ``first .. first + n - 1`` of ``seed``, in order."""
    if not (isinstance(n, int) and n >= 0 and isinstance(first, int) and first >= 0):
        raise WorldGenerationError(
            f"iter_worlds: expected integers n >= 0 and first >= 0, got n={n!r}, first={first!r}"
        )
    for index in range(first, first + n):
        yield generate_world(spec, seed, index)
