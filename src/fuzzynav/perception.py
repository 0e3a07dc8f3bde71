"""Oracle perception: the exact obstacle list turned into an :class:`Observation` (SPEC 3).

From the robot pose ``(x, y, theta)``, the goal ``(X_g, Y_g)`` and circles
``(X_o,i, Y_o,i, r_i)`` (the paper's eq. 1 and 3)::

    phi_g     = wrap(atan2(Y_g - y, X_g - x) - theta)       d_g    = |goal - robot|
    phi_o,i   = wrap(atan2(Y_o,i - y, X_o,i - x) - theta)   d_o,i  = |centre_i - robot|
    theta_o,i = min(2 atan(r_eff,i / d_o,i), pi/2),          r_eff,i = r_i + r_robot

(``r_eff,i = r_i`` with ``inflate=False``, the paper read literally). ``theta_o,i = pi/2``
exactly when the robot's disc touches the obstacle (``d_o,i = r_eff,i``) and stays ``pi/2``
inside. ``wrap`` maps to ``[-pi, pi)``; bearings ``> 0`` lie to the robot's left.

The most threatening obstacle is the one of largest ``theta_o,i`` among those in front
(``|phi_o,i| <= pi/2``); ties go to the lowest index; ``-1`` when none is in front.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from fuzzynav.controllers.base import Observation
from fuzzynav.geometry import Shapes
from fuzzynav.robot.kinematics import wrap_angle
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sensors.lidar import LIDAR
from fuzzynav.sensors.scan import Scan

__all__ = ["OraclePerception", "observe"]

# The noiseless lidar whose scan oracle perception attaches in worlds with walls, polygons
# or a map (so that vfh, which reads ranges, sees them as a perfect lidar would).
_EXACT_LIDAR = LIDAR.noiseless

FloatArray = NDArray[np.float64]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
# Up to this many obstacles a plain-float loop beats numpy's per-call overhead (5 us
# against 12 us for 3 obstacles); above it the vectorised path wins. Both compute the
# same equations and are tested against each other and a slow twin.
SCALAR_PATH_MAX = 16


@dataclass(frozen=True, slots=True, eq=False)
class OraclePerception:
    """Exact perception of one scenario, with its constant arrays prepared once.

    Attributes:
        goal_x, goal_y: goal position [m].
        obstacle_x, obstacle_y: circle centres [m], shape ``(n,)``.
        obstacle_radius: ``r_i`` [m], shape ``(n,)``, read-only.
        effective_radius: ``r_eff,i`` [m], shape ``(n,)``, read-only.
        robot_radius, v_max, omega_max, dt: copied into every observation.
        inflate: whether ``r_eff,i = r_i + robot_radius`` (else ``r_i``).
        circles: ``(x, y, r_eff)`` per obstacle as plain floats, for the scalar path.
        shapes: the scenario's walls, polygons and map, seen after the circles (each wall,
            polygon and map component as one obstacle, :meth:`fuzzynav.geometry.Shapes.
            perceive`, radius 0), or ``None``.
    """

    goal_x: float
    goal_y: float
    obstacle_x: FloatArray
    obstacle_y: FloatArray
    obstacle_radius: FloatArray
    effective_radius: FloatArray
    robot_radius: float
    v_max: float
    omega_max: float
    dt: float
    inflate: bool
    circles: tuple[tuple[float, float, float], ...]
    shapes: Shapes | None = None

    @classmethod
    def from_scenario(cls, scenario: Scenario, *, inflate: bool = True) -> OraclePerception:
        """Prepare the perception of ``scenario``'s goal and obstacles."""
        obs = scenario.obstacles
        ox = np.array([c.x for c in obs], dtype=np.float64)
        oy = np.array([c.y for c in obs], dtype=np.float64)
        radius = np.array([c.radius for c in obs], dtype=np.float64)
        r_robot = float(scenario.robot.radius)
        r_eff = radius + r_robot if inflate else radius.copy()
        for arr in (ox, oy, radius, r_eff):
            arr.setflags(write=False)
        return cls(
            goal_x=float(scenario.goal.x),
            goal_y=float(scenario.goal.y),
            obstacle_x=ox,
            obstacle_y=oy,
            obstacle_radius=radius,
            effective_radius=r_eff,
            robot_radius=r_robot,
            v_max=float(scenario.robot.v_max),
            omega_max=float(scenario.robot.omega_max),
            dt=float(scenario.dt),
            inflate=inflate,
            circles=tuple(zip(ox.tolist(), oy.tolist(), r_eff.tolist(), strict=True)),
            shapes=Shapes.from_scenario(scenario),
        )

    def observe_xyt(  # noqa: PLR0917  # positional floats: the simulator's hot path
        self, x: float, y: float, theta: float, t: float, v: float, omega: float
    ) -> Observation:
        """The observation at pose ``(x, y, theta)`` (floats; the simulator's hot path).

        Args:
            x, y: robot centre [m]; theta: heading [rad], in ``[-pi, pi)``.
            t: time [s]; v, omega: current speed and turn rate (odometry).
        """
        gx = self.goal_x - x
        gy = self.goal_y - y
        if len(self.circles) <= SCALAR_PATH_MAX:
            bearing, distance, width, threat = self._obstacles_scalar(x, y, theta)
        else:
            bearing, distance, width, threat = self._obstacles_vector(x, y, theta)
        radius = self.obstacle_radius
        scan = None
        if self.shapes is not None:
            bearing, distance, width, radius, threat = self._with_shapes(
                x, y, theta, bearing, distance, width
            )
            scan = self._exact_scan(x, y, theta)
        return Observation(
            t=t,
            dt=self.dt,
            d_g=math.hypot(gx, gy),
            phi_g=wrap_angle(math.atan2(gy, gx) - theta),
            v=v,
            omega=omega,
            obstacle_bearing=bearing,
            obstacle_distance=distance,
            obstacle_radius=radius,
            obstacle_width=width,
            threat=threat,
            robot_radius=self.robot_radius,
            v_max=self.v_max,
            omega_max=self.omega_max,
            scan=scan,
        )

    def _exact_scan(self, x: float, y: float, theta: float) -> Scan:
        """A noiseless lidar scan of circles and shapes (what ``vfh`` reads in such worlds)."""
        assert self.shapes is not None
        lidar = _EXACT_LIDAR
        true = np.minimum(
            lidar.true_ranges(x, y, theta, self.obstacle_x, self.obstacle_y, self.obstacle_radius),
            lidar.shape_ranges(x, y, theta, self.shapes),
        )
        valid = true < lidar.range_max
        ranges = np.where(valid, np.clip(true, lidar.range_min, lidar.range_max), lidar.range_max)
        return lidar.make_scan(ranges, valid)

    def _obstacles_scalar(
        self, x: float, y: float, theta: float
    ) -> tuple[FloatArray, FloatArray, FloatArray, int]:
        """Bearings, distances, widths (read-only, shape ``(n,)``) and threat, float loop."""
        bearings: list[float] = []
        distances: list[float] = []
        widths: list[float] = []
        threat, widest = -1, -1.0
        atan2, hypot = math.atan2, math.hypot
        for i, (cx, cy, r_eff) in enumerate(self.circles):
            dx = cx - x
            dy = cy - y
            # atan2 in [-pi, pi] minus theta in [-pi, pi) lies in (-2 pi, 2 pi]: one fold
            # by 2 pi wraps it (exactly: both operands lie within a factor 2 of each other).
            b = atan2(dy, dx) - theta
            if b >= _PI:
                b -= _TWO_PI
            elif b < -_PI:
                b += _TWO_PI
            d = hypot(dx, dy)
            w = min(2.0 * atan2(r_eff, d), _HALF_PI)
            if -_HALF_PI <= b <= _HALF_PI and w > widest:
                threat, widest = i, w
            bearings.append(b)
            distances.append(d)
            widths.append(w)
        out = (np.array(bearings), np.array(distances), np.array(widths))
        for arr in out:
            arr.setflags(write=False)
        return out[0], out[1], out[2], threat

    def _obstacles_vector(
        self, x: float, y: float, theta: float
    ) -> tuple[FloatArray, FloatArray, FloatArray, int]:
        """Same as :meth:`_obstacles_scalar`, vectorised with numpy (many obstacles)."""
        dx = self.obstacle_x - x
        dy = self.obstacle_y - y
        distance = np.hypot(dx, dy)
        bearing = np.arctan2(dy, dx)
        bearing -= theta
        np.subtract(bearing, _TWO_PI, out=bearing, where=bearing >= _PI)
        np.add(bearing, _TWO_PI, out=bearing, where=bearing < -_PI)
        width = np.arctan2(self.effective_radius, distance)
        width *= 2.0
        np.minimum(width, _HALF_PI, out=width)
        threat = -1
        if width.shape[0]:
            # +width in front (|phi_o| <= pi/2, where the difference is >= +0), -width
            # behind; widths are > 0, so the argmax is the widest obstacle in front (the
            # first one on ties) whenever its score is >= 0.
            score = np.copysign(width, _HALF_PI - np.abs(bearing))
            k = int(score.argmax())
            if score.item(k) >= 0.0:
                threat = k
        for arr in (distance, bearing, width):
            arr.setflags(write=False)
        return bearing, distance, width, threat

    def _with_shapes(  # noqa: PLR0917
        self,
        x: float,
        y: float,
        theta: float,
        bearing: FloatArray,
        distance: FloatArray,
        width: FloatArray,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, int]:
        """The circles' arrays followed by the walls', polygons' and map's (radius 0)."""
        assert self.shapes is not None
        inflation = self.robot_radius if self.inflate else 0.0
        sb, sd, sw = self.shapes.perceive(x, y, theta, inflation)
        bearing = np.concatenate((bearing, sb))
        distance = np.concatenate((distance, sd))
        width = np.concatenate((width, sw))
        radius = np.concatenate((self.obstacle_radius, np.zeros(sb.shape[0])))
        threat = -1
        if width.shape[0]:
            score = np.copysign(width, _HALF_PI - np.abs(bearing))
            k = int(score.argmax())
            if score.item(k) >= 0.0:
                threat = k
        for arr in (bearing, distance, width, radius):
            arr.setflags(write=False)
        return bearing, distance, width, radius, threat

    def __call__(
        self, pose: Pose, *, t: float = 0.0, v: float = 0.0, omega: float = 0.0
    ) -> Observation:
        """The observation at ``pose`` (see the module docstring for the equations)."""
        return self.observe_xyt(
            float(pose.x), float(pose.y), wrap_angle(float(pose.theta)), t, v, omega
        )


def observe(
    pose: Pose,
    scenario: Scenario,
    *,
    t: float = 0.0,
    dt: float | None = None,
    v: float = 0.0,
    omega: float = 0.0,
    inflate: bool = True,
) -> Observation:
    """What a controller sees at ``pose`` in ``scenario`` (oracle perception, SPEC 3).

    One-off convenience; a loop should build an :class:`OraclePerception` once.

    Args:
        pose: robot pose (world frame).
        scenario: supplies the goal, the obstacles, the robot's radius and limits.
        t: time [s]; dt: control period [s] (default: the scenario's).
        v, omega: the robot's current speed [m/s] and turn rate [rad/s].
        inflate: ``r_eff = r_o + r_robot`` (default) or the paper-literal ``r_eff = r_o``.
    """
    perception = OraclePerception.from_scenario(scenario, inflate=inflate)
    obs = perception(pose, t=t, v=v, omega=omega)
    if dt is not None and dt != obs.dt:
        obs = replace(obs, dt=float(dt))
    return obs
