"""The validated, immutable content of a scenario file (SPEC section 6).

A :class:`Scenario` is what the TOML loader returns once every key has been checked; code
that receives one may rely on every number being finite and in range.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from fuzzynav.robot.models import ModelParams
from fuzzynav.robot.types import Limits, Pose

__all__ = ["Circle", "ControllerSpec", "Goal", "RobotSpec", "Scenario"]


@dataclass(frozen=True, slots=True)
class Circle:
    """A circular obstacle: centre ``(x, y)`` [m], ``radius`` [m] > 0."""

    x: float
    y: float
    radius: float


@dataclass(frozen=True, slots=True)
class Goal:
    """The goal position [m]; reached when the robot's centre is within ``tolerance``."""

    x: float
    y: float
    tolerance: float = 0.1


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """The robot: disc of ``radius`` [m] with actuator limits and a kinematic model.

    ``model`` is one of :data:`fuzzynav.robot.models.MODELS`; the Ackermann car's
    collision footprint is the ``length`` x ``width`` rectangle centred midway between its
    axles (:mod:`fuzzynav.robot.footprint`), every other model's the disc of ``radius``.
    """

    radius: float = 0.05
    v_max: float = 0.5
    omega_max: float = 5.0
    # The kinematic model and its numbers (fuzzynav.robot.models, docs/robots.md); only
    # those of ``model`` are read from and written to scenario files.
    model: str = "unicycle"
    track_width: float = 0.1
    max_wheel_speed: float = 0.5
    wheel_base: float = 0.1
    max_steering_angle: float = 1.0
    max_steering_rate: float = 3.0
    length: float = 0.16
    width: float = 0.08

    @property
    def limits(self) -> Limits:
        return Limits(v_max=self.v_max, omega_max=self.omega_max)

    @property
    def model_params(self) -> ModelParams:
        """The kinematic model's parameters (:class:`fuzzynav.robot.models.ModelParams`)."""
        return ModelParams(
            self.model,
            self.track_width,
            self.max_wheel_speed,
            self.wheel_base,
            self.max_steering_angle,
            self.max_steering_rate,
            self.length,
            self.width,
        )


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
