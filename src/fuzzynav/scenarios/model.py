"""The validated, immutable content of a scenario file (SPEC section 6).

A :class:`Scenario` is what the TOML loader returns once every key has been checked; code
that receives one may rely on every number being finite and in range.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields

from fuzzynav.robot.models import ModelParams
from fuzzynav.robot.types import Limits, Pose

__all__ = [
    "Circle",
    "ControllerSpec",
    "CrowdSpec",
    "Goal",
    "GridMap",
    "Polygon",
    "RobotSpec",
    "Scenario",
    "Wall",
]


@dataclass(frozen=True, slots=True)
class Circle:
    """A circular obstacle: centre ``(x, y)`` [m], ``radius`` [m] > 0.

    A circle may move (``docs/dynamic.md``; evaluated by :mod:`fuzzynav.motion`): with
    ``vx, vy`` [m/s] its centre is ``(x + vx t, y + vy t)``; with ``waypoints`` (and
    ``speed`` [m/s] > 0) it goes round the closed loop ``(x, y) -> waypoints[0] -> ... ->
    (x, y)`` at constant speed. ``(x, y)`` is always its centre at ``t = 0``.
    """

    x: float
    y: float
    radius: float
    vx: float = 0.0
    vy: float = 0.0
    waypoints: tuple[tuple[float, float], ...] = ()
    speed: float = 0.0

    @property
    def moving(self) -> bool:
        """Whether the centre depends on time."""
        return bool(self.vx or self.vy or self.waypoints)


@dataclass(frozen=True, slots=True)
class CrowdSpec:
    """A crowd of circular agents that avoid each other (``[crowd]``, ``docs/dynamic.md``).

    Attributes:
        model: ``"orca"`` (reciprocal velocity obstacles, van den Berg et al. 2011) or
            ``"social"`` (the social-force model, Helbing & Molnar 1995).
        agents: number of agents ``K``.
        seed: their start and turn-back points are drawn from ``default_rng(seed)``.
        radius: agent radius [m].
        speed: preferred (and maximal) speed [m/s].
        region: ``(x_min, y_min, x_max, y_max)`` [m] the points are drawn in.
        dt: the crowd's own update period [s] (positions are exact between updates: each
            agent moves at constant velocity over one).
        time_horizon: ORCA's horizon for agent-agent avoidance [s].
        neighbor_dist: agents further than this [m] are ignored.
        max_neighbors: at most this many nearest neighbours are considered.
        reactive: the agents also avoid the robot, seen as one more agent at its current
            pose and velocity (``docs/dynamic.md``); ``False``: they ignore it.
        relaxation_time .. max_speed_factor: the social-force parameters
            (:class:`fuzzynav.motion.social.SocialParams`; ``view_angle`` is the half field
            of view ``phi`` in degrees); ignored by ORCA, as ORCA's three are by it.
    """

    model: str = "orca"
    agents: int = 0
    seed: int = 0
    radius: float = 0.15
    speed: float = 0.4
    region: tuple[float, float, float, float] = (0.0, -2.0, 6.0, 2.0)
    dt: float = 0.1
    time_horizon: float = 2.0
    neighbor_dist: float = 3.0
    max_neighbors: int = 10
    reactive: bool = False
    relaxation_time: float = 0.5
    repulsion: float = 2.1
    repulsion_range: float = 0.3
    step_time: float = 2.0
    wall_repulsion: float = 10.0
    wall_range: float = 0.2
    view_angle: float = 100.0
    out_of_view: float = 0.5
    max_speed_factor: float = 1.3


@dataclass(frozen=True, slots=True)
class Wall:
    """A wall: the segment from ``(x0, y0)`` to ``(x1, y1)`` [m] and a ``thickness`` [m] >= 0.

    The wall is the set of points within ``thickness / 2`` of its segment (a stadium: its
    ends are rounded), so its signed distance is exact: ``dist(p, segment) - thickness / 2``.
    """

    x0: float
    y0: float
    x1: float
    y1: float
    thickness: float = 0.0


@dataclass(frozen=True, slots=True)
class Polygon:
    """A closed polygon (convex or not, not self-intersecting): ``points`` ``(x, y)`` [m]."""

    points: tuple[tuple[float, float], ...]


@dataclass(frozen=True, slots=True, eq=False)
class GridMap:
    """An occupancy grid: ``occupied[j, i]`` covers the square ``[x0 + i res, x0 + (i + 1)
    res] x [y0 + j res, y0 + (j + 1) res]`` (row 0 at the bottom; see :mod:`fuzzynav.maps`).

    Attributes:
        occupied: booleans, shape ``(rows, columns)``, read-only.
        resolution: cell side [m] > 0.
        origin_x, origin_y: lower-left corner of cell ``(0, 0)`` [m].
        image: the file it was read from (a PNG/PGM image or a ROS YAML), as resolved.
        threshold: the darkness above which a pixel is occupied.
        negate: white means occupied (darkness read as ``v``).
    """

    occupied: object  # numpy bool array (kept untyped so the model needs no numpy)
    resolution: float
    origin_x: float
    origin_y: float
    image: str = ""
    threshold: float = 0.5
    negate: bool = False

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, GridMap):
            return NotImplemented
        mine, theirs = self.occupied, other.occupied
        same_cells = getattr(mine, "shape", None) == getattr(theirs, "shape", None) and bool(
            (mine == theirs).all()  # type: ignore[attr-defined]
        )
        return same_cells and (
            self.resolution,
            self.origin_x,
            self.origin_y,
            self.image,
            self.threshold,
            self.negate,
        ) == (
            other.resolution,
            other.origin_x,
            other.origin_y,
            other.image,
            other.threshold,
            other.negate,
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True, slots=True)
class Goal:
    """The goal position [m]; reached when the robot's centre is within ``tolerance``."""

    x: float
    y: float
    tolerance: float = 0.1


@dataclass(frozen=True, slots=True)
class RobotSpec(ModelParams):
    """The robot: disc of ``radius`` [m] with actuator limits and a kinematic model.

    ``model`` is one of :data:`fuzzynav.robot.models.MODELS`; the kinematic model's numbers
    are :class:`~fuzzynav.robot.models.ModelParams`' fields (inherited, keyword-only; only
    those of ``model`` are read from and written to scenario files). The Ackermann car's
    collision footprint is the ``length`` x ``width`` rectangle centred midway between its
    axles (:mod:`fuzzynav.robot.footprint`), every other model's the disc of ``radius``.
    """

    radius: float = 0.05
    v_max: float = 0.5
    omega_max: float = 5.0

    @property
    def limits(self) -> Limits:
        return Limits(v_max=self.v_max, omega_max=self.omega_max)

    @property
    def model_params(self) -> ModelParams:
        """The kinematic model's parameters (:class:`fuzzynav.robot.models.ModelParams`)."""
        return ModelParams(**{f.name: getattr(self, f.name) for f in fields(ModelParams)})


@dataclass(frozen=True, slots=True)
class ControllerSpec:
    """The scenario's default controller and parameter overrides (``[controller]``)."""

    name: str = "fuzzy"
    params: Mapping[str, object] = field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class Scenario:
    """A complete episode description.

    Attributes:
        name: e.g. ``"paper/a"``.
        dt: control period [s], > 0.
        time_limit: episode time limit [s], > 0.
        robot: the robot's size and limits.
        start: initial pose.
        goal: goal position and tolerance.
        obstacles: circular obstacles.
        controller: default controller and parameters.
        stuck_window: [s] the episode is ``stuck`` when the best goal distance improved by
            less than ``stuck_progress`` during this long (SPEC section 2: 10 s).
        stuck_progress: [m] (SPEC section 2: 0.05 m).
        stuck_rule: whether the no-progress rule ends the episode (``False``: it runs to
            its time limit unless it collides or arrives; SPEC 11 ``--stuck off``).
        source: the file it was read from ("" when built in code).
        description: one line saying what the scenario shows (for ``fuzzynav scenarios``).
        meta: extra data that plays no part in the episode (``[meta]``: e.g. a generated
            world's seed, difficulty and shortest path; see ``docs/scenarios.md``).
        inflate: perception's ``r_eff = r_o + r_robot`` (``True``, SPEC 3's default) or the
            paper's literal ``r_eff = r_o`` (``False``; ``[perception] inflate = false``).
        crowd: a crowd of moving agents (``[crowd]``), or ``None``.
        walls, polygons: ``[[walls]]`` and ``[[polygons]]`` (issue 15; ``docs/worlds.md``).
        grid_map: ``[map]``, an occupancy grid from an image, or ``None``.
    """

    name: str
    start: Pose
    goal: Goal
    obstacles: tuple[Circle, ...] = ()
    robot: RobotSpec = field(default_factory=RobotSpec)
    dt: float = 0.01
    time_limit: float = 60.0
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    stuck_window: float = 10.0
    stuck_progress: float = 0.05
    stuck_rule: bool = True
    source: str = ""
    description: str = ""
    meta: Mapping[str, float | str] = field(default_factory=dict)
    inflate: bool = True
    crowd: CrowdSpec | None = None
    walls: tuple[Wall, ...] = ()
    polygons: tuple[Polygon, ...] = ()
    grid_map: GridMap | None = None

    @property
    def dynamic(self) -> bool:
        """Whether any obstacle moves (a moving circle or a crowd)."""
        return self.crowd is not None or any(c.moving for c in self.obstacles)
