"""Per-episode metrics (SPEC section 8), computed from a trajectory and the scenario's geometry.

Notation: rows ``k = 0..K`` of the trajectory (pose ``p_k = (x_k, y_k)`` at ``t_k``); the
applied commands are rows ``0..K-1`` (``v_k, omega_k`` held over ``[t_k, t_k+1)``, see
:mod:`fuzzynav.sim.trajectory`); ``S`` the scenario's start, ``G`` its goal, ``r`` the robot
radius.

- ``time`` = ``t_K`` [s]; ``steps`` = ``K``.
- ``path_length`` = ``sum_k |p_k+1 - p_k|`` [m] (the polyline through the rows).
- ``path_ratio`` = ``path_length / |G - S|`` (NaN when ``S = G``).
- ``min_clearance`` / ``mean_clearance`` [m]: over rows ``0..K`` of
  ``min_i (|p_k - c_i| - r_i) - r`` (robot surface to the nearest obstacle surface;
  negative when overlapping; ``inf`` without obstacles). Rows are equally spaced in time,
  so the mean is a time average. For the Ackermann car (``[robot] model = "ackermann"``)
  the robot's surface is its rectangle (:mod:`fuzzynav.robot.footprint`, exact).
- ``max_deviation`` [m]: ``max_k |cross(G - S, p_k - S)| / |G - S|``, the distance from
  the (infinite) start-goal line (distance to ``S`` when ``S = G``).
- ``mean_abs_curvature`` / ``max_abs_curvature`` [1/m]: of ``|omega_k / v_k|`` over the
  applied commands with ``v_k > 0.01`` m/s (exact per step: each step is an arc of
  curvature ``omega / v``; turning on the spot is excluded, so the numbers stay finite);
  NaN when no command moves forward that fast.
- ``rms_turn_accel`` [rad/s^2]: ``sqrt(mean(((omega_k+1 - omega_k) / (t_k+1 - t_k))^2))``
  over consecutive applied commands (0 with fewer than two).
- ``stops``: maximal runs of consecutive applied commands with ``|v_k| < 0.01`` m/s whose
  duration ``sum (t_k+1 - t_k)`` is ``>= 0.1`` s; in a ``reached`` episode a run that lasts
  until the end (the final approach to the goal) is not counted.
- ``compute_us_per_step`` [us]: mean of the ``compute_us`` column over the applied commands
  (NaN when the trajectory has no such column or no step).

Version 2 of SPEC 8 adds measures that do not grow as ``dt`` shrinks (over the applied
commands ``k = 0..K-1``; the step from rest to the first command is not counted):

- ``omega_tv`` [rad/s]: ``sum_k |omega_k+1 - omega_k|``, the total variation of omega.
- ``curvature_tv`` [1/m]: ``sum |kappa_k+1 - kappa_k|``, ``kappa_k = omega_k / v_k``, over
  the consecutive pairs of commands that both have ``v > 0.01`` m/s.
- ``omega_jumps``: the number of ``k`` with ``|omega_k+1 - omega_k| > 0.25`` rad/s.
- ``avoidance_intervals``: the number of maximal runs of commands with ``mu_big >= 0.5``
  (from the ``mu_big`` column the fuzzy controller records; ``None`` without it).
- With exactly one obstacle (centre ``c``, radius ``r``, ``r_eff = r + r_robot``; ``u`` the
  start-goal direction, ``h`` the centre's distance from the start-goal line):
  ``excess_deviation`` [m] ``= max_deviation - (r_eff - h)``; ``detour_radius`` [m], the
  radius of the algebraic least-squares circle (Kasa fit: ``x^2 + y^2 + D x + E y + F = 0``)
  through the rows ``k = 0..K`` whose position along ``u`` lies within ``r_eff + 0.5`` of
  the centre's (NaN with fewer than 3 such rows, or a degenerate fit). Both NaN with no
  obstacle or several.
- ``initial_turn`` [rad/s]: ``max |omega_k|`` over the commands with ``t_k < 1`` s.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, replace

import numpy as np

from fuzzynav.robot.footprint import rectangle_clearance_arrays
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim.trajectory import COMPUTE_COLUMN, Trajectory
from fuzzynav.world import World

__all__ = [
    "AVOID_MU",
    "OMEGA_JUMP",
    "STOP_DURATION",
    "STOP_SPEED",
    "Metrics",
    "compute_metrics",
    "count_runs",
    "fit_circle",
]

STOP_SPEED = 0.01  # m/s: below this the robot counts as stopped (SPEC section 8)
STOP_DURATION = 0.1  # s: shortest stop that counts (SPEC section 8)
CURVATURE_MIN_SPEED = 0.01  # m/s: curvature omega / v is taken only above this speed
OMEGA_JUMP = 0.25  # rad/s: a change of omega in one step above this is a jump (SPEC 8)
AVOID_MU = 0.5  # mu_Big from which the fuzzy robot counts as avoiding (SPEC 7, 8)
DETOUR_MARGIN = 0.5  # m: the detour circle is fitted within r_eff + this of the obstacle
INITIAL_TURN_TIME = 1.0  # s: initial_turn looks at the commands before this time
_DURATION_SLACK = 1e-9  # s: ten steps of 0.01 s sum to 0.09999999999999999


@dataclass(frozen=True, slots=True)
class Metrics:
    """The metrics of one episode (definitions in the module docstring)."""

    outcome: str
    time: float
    path_length: float
    path_ratio: float
    min_clearance: float
    mean_clearance: float
    max_deviation: float
    mean_abs_curvature: float
    max_abs_curvature: float
    rms_turn_accel: float
    stops: int
    steps: int
    compute_us_per_step: float
    omega_tv: float
    curvature_tv: float
    omega_jumps: int
    avoidance_intervals: int | None
    excess_deviation: float
    detour_radius: float
    initial_turn: float

    def to_dict(self) -> dict[str, str | int | float]:
        """The metrics as plain Python values, keyed as in SPEC section 8 (may hold inf/NaN)."""
        return asdict(self)

    def to_json(self) -> str:
        """Strict JSON text (an object with SPEC 8's keys); inf and NaN become ``null``."""
        d = {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in self.to_dict().items()
        }
        return json.dumps(d, indent=2, allow_nan=False)


def _stops(trajectory: Trajectory) -> int:
    v = trajectory.v[:-1]
    dt = np.diff(trajectory.t)
    count = 0
    run = 0.0
    in_run = False
    for k in range(v.shape[0]):
        if abs(v[k]) < STOP_SPEED:
            run += float(dt[k])
            in_run = True
        else:
            if in_run and run >= STOP_DURATION - _DURATION_SLACK:
                count += 1
            run, in_run = 0.0, False
    if in_run and run >= STOP_DURATION - _DURATION_SLACK and trajectory.outcome != "reached":
        count += 1
    return count


def count_runs(flags: np.ndarray) -> int:
    """Number of maximal runs of ``True`` in a boolean sequence."""
    f = np.asarray(flags, dtype=bool)
    if f.size == 0:
        return 0
    return int(f[0]) + int(np.count_nonzero(f[1:] & ~f[:-1]))


def fit_circle(x: np.ndarray, y: np.ndarray) -> float:
    """Radius of the algebraic (Kasa) least-squares circle through the points [m].

    Solves ``x^2 + y^2 + D x + E y + F = 0`` for ``(D, E, F)`` in the least-squares sense;
    the radius is ``sqrt(D^2/4 + E^2/4 - F)``. NaN with fewer than 3 points or when the
    points are collinear (a singular system).
    """
    if x.shape[0] < 3:
        return math.nan
    mx, my = float(np.mean(x)), float(np.mean(y))  # centred for conditioning
    xc, yc = x - mx, y - my
    a = np.column_stack([xc, yc, np.ones_like(xc)])
    b = -(xc * xc + yc * yc)
    sol, _, rank, _ = np.linalg.lstsq(a, b, rcond=None)
    if rank < 3:
        return math.nan
    d, e, f = (float(c) for c in sol)
    r2 = 0.25 * (d * d + e * e) - f
    return math.sqrt(r2) if r2 > 0.0 else math.nan


def _detour(
    trajectory: Trajectory, scenario: Scenario, max_deviation: float
) -> tuple[float, float]:
    """``(excess_deviation, detour_radius)`` in a one-obstacle scene, else NaN (see above)."""
    if len(scenario.obstacles) != 1:
        return math.nan, math.nan
    (c,) = scenario.obstacles
    r_eff = float(c.radius) + float(scenario.robot.radius)
    sx, sy = float(scenario.start.x), float(scenario.start.y)
    ux, uy = float(scenario.goal.x) - sx, float(scenario.goal.y) - sy
    base = math.hypot(ux, uy)
    if base == 0.0:
        return math.nan, math.nan
    ux, uy = ux / base, uy / base
    h = abs(ux * (float(c.y) - sy) - uy * (float(c.x) - sx))
    along_c = ux * (float(c.x) - sx) + uy * (float(c.y) - sy)
    x, y = trajectory.x, trajectory.y
    along = ux * (x - sx) + uy * (y - sy)
    near = np.abs(along - along_c) <= r_eff + DETOUR_MARGIN
    return max_deviation - (r_eff - h), fit_circle(x[near], y[near])


def _dynamic_clearance(trajectory: Trajectory, scenario: Scenario) -> np.ndarray:
    """Clearance per row with every moving obstacle where it was at that row's time."""
    from fuzzynav.motion.plan import clearance_along  # noqa: PLC0415  # dynamic runs only

    fixed = replace(scenario, obstacles=tuple(c for c in scenario.obstacles if not c.moving))
    fixed = replace(fixed, crowd=None)
    x, y = trajectory.x, trajectory.y
    static = World.from_scenario(fixed).clearance(x, y, float(scenario.robot.radius))
    moving = clearance_along(scenario, trajectory.t, x, y, trajectory.theta, trajectory.v)
    return np.minimum(static, moving)


def compute_metrics(trajectory: Trajectory, scenario: Scenario) -> Metrics:
    """The metrics of ``trajectory`` run in ``scenario`` (SPEC section 8).

    Only the trajectory's columns and the scenario's start, goal, obstacles and robot
    radius are used.
    """
    x, y, t = trajectory.x, trajectory.y, trajectory.t
    steps = len(trajectory) - 1
    path_length = float(np.hypot(np.diff(x), np.diff(y)).sum())

    sx, sy = float(scenario.start.x), float(scenario.start.y)
    ux, uy = float(scenario.goal.x) - sx, float(scenario.goal.y) - sy
    base = math.hypot(ux, uy)
    if base > 0.0:
        path_ratio = path_length / base
        deviation = np.abs(ux * (y - sy) - uy * (x - sx)) / base
    else:
        path_ratio = math.nan
        deviation = np.hypot(x - sx, y - sy)

    world = World.from_scenario(scenario)
    clearance = world.clearance(x, y, float(scenario.robot.radius))
    if getattr(scenario, "dynamic", False):  # moving obstacles: each row against its instant
        clearance = _dynamic_clearance(trajectory, scenario)
    elif scenario.robot.model == "ackermann":
        clearance = _car_clearance(x, y, trajectory.theta, scenario)

    v, omega = trajectory.v[:-1], trajectory.omega[:-1]
    moving = v > CURVATURE_MIN_SPEED
    curvature = np.abs(omega[moving] / v[moving])
    if omega.shape[0] >= 2:
        accel = np.diff(omega) / np.diff(t[:-1])
        rms = float(np.sqrt(np.mean(accel * accel)))
    else:
        rms = 0.0
    d_omega = np.abs(np.diff(omega))
    kappa = np.where(moving, omega / np.where(moving, v, 1.0), 0.0)
    both = moving[1:] & moving[:-1]
    curvature_tv = float(np.abs(np.diff(kappa))[both].sum())
    if "mu_big" in trajectory.columns:
        avoidance: int | None = count_runs(trajectory["mu_big"][:-1] >= AVOID_MU)
    else:
        avoidance = None
    early = t[:-1] < INITIAL_TURN_TIME
    initial_turn = float(np.abs(omega[early]).max()) if early.any() else math.nan
    max_deviation = float(deviation.max())
    excess, detour_radius = _detour(trajectory, scenario, max_deviation)
    if COMPUTE_COLUMN in trajectory.columns and steps > 0:
        compute_us = float(np.mean(trajectory[COMPUTE_COLUMN][:-1]))
    else:
        compute_us = math.nan

    return Metrics(
        outcome=trajectory.outcome,
        time=float(t[-1]),
        path_length=path_length,
        path_ratio=path_ratio,
        min_clearance=float(clearance.min()),
        mean_clearance=float(clearance.mean()),
        max_deviation=max_deviation,
        mean_abs_curvature=float(curvature.mean()) if curvature.size else math.nan,
        max_abs_curvature=float(curvature.max()) if curvature.size else math.nan,
        rms_turn_accel=rms,
        stops=_stops(trajectory),
        steps=steps,
        compute_us_per_step=compute_us,
        omega_tv=float(d_omega.sum()),
        curvature_tv=curvature_tv,
        omega_jumps=int(np.count_nonzero(d_omega > OMEGA_JUMP)),
        avoidance_intervals=avoidance,
        excess_deviation=excess,
        detour_radius=detour_radius,
        initial_turn=initial_turn,
    )


def _car_clearance(
    x: np.ndarray, y: np.ndarray, theta: np.ndarray, scenario: Scenario
) -> np.ndarray:
    """The Ackermann car's rectangle to the nearest circle, per row [m]."""
    robot, n = scenario.robot, x.shape[0]
    circles = scenario.obstacles

    def rows(values: list[float]) -> np.ndarray:
        return np.broadcast_to(np.array(values, dtype=np.float64), (n, len(circles)))

    return rectangle_clearance_arrays(
        np.asarray(x, dtype=np.float64),
        np.asarray(y, dtype=np.float64),
        np.asarray(theta, dtype=np.float64),
        np.full(n, 0.5 * robot.wheel_base),
        np.full(n, robot.length),
        np.full(n, robot.width),
        rows([c.x for c in circles]),
        rows([c.y for c in circles]),
        rows([c.radius for c in circles]),
        np.ones((n, len(circles)), dtype=bool),
    )
