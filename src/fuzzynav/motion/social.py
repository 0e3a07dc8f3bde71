"""The social-force model (Helbing & Molnar 1995), vectorised across agents and episodes.

Agent ``a`` at ``r_a`` with velocity ``v_a`` heads for its target along the unit vector
``e_a`` at its desired speed ``v0_a``. Its acceleration is::

    dv_a/dt = (w0_a - v_a) / tau  +  sum_b w(e_a, -f_ab) f_ab  +  sum_B f_aB

* ``w0_a``: the desired velocity (:func:`fuzzynav.motion.crowd.preferred_velocity`:
  ``v0_a e_a``, slower when the target is nearer than one update away); ``tau`` the
  relaxation time.
* ``f_ab = -grad_{r_ab} V(b)``, ``V(b) = V0 exp(-b / sigma)``, with ``r_ab = r_a - r_b`` and
  ``b`` the semi-minor axis of the ellipse through ``r_a`` with foci ``r_b`` and
  ``r_b + s_b`` (``s_b = Delta_t |v_b| e_b``, the step ``b`` is about to take)::

      2 b = sqrt((|r_ab| + |r_ab - s_b|)^2 - |s_b|^2)

  Its gradient is taken in closed form: with ``n1 = |r_ab|``, ``n2 = |r_ab - s_b|``,
  ``grad b = (n1 + n2) (r_ab / n1 + (r_ab - s_b) / n2) / (4 b)``, so
  ``f_ab = (V / sigma) grad b``. Coincident centres, or ``r_a`` on the segment from
  ``r_b`` to ``r_b + s_b`` (``b = 0``, where the gradient is undefined), give no force.
* ``w = 1`` when the source is in ``a``'s field of view (``e_a . (-f_ab) > |f_ab| cos phi``),
  else ``c`` (the out-of-view factor).
* ``f_aB = (U0 / R) exp(-d_aB / R) n_aB``: a static circle ``B`` (centre ``c_B``, radius
  ``r_B``) pushes along ``n_aB = (r_a - c_B) / |r_a - c_B|`` with ``d_aB = |r_a - c_B| - r_B -
  r_a`` the gap between the two surfaces (the boundary potential ``U0 exp(-d / R)`` of the
  paper, measured from the agent's disc).

Integration is the semi-implicit Euler step of the reference implementations: every update
period ``dt``, ``v <- cap(v + dt dv/dt, v_max)`` with ``v_max = max_speed_factor v0`` (the
paper's 1.3), then ``r <- r + dt v``. So an agent moves at constant velocity between two
updates and its path is exactly the linear interpolation of the samples.

Shapes: ``E`` episodes, ``A`` agents (padded, with a mask), ``S`` static circles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["SocialParams", "social_accelerations", "social_step"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class SocialParams:
    """The model's parameters, one value per episode ``(E,)`` (defaults: Helbing & Molnar 1995).

    Attributes:
        tau: relaxation time [s] (0.5).
        repulsion: ``V0`` [m^2/s^2] (2.1).
        repulsion_range: ``sigma`` [m] (0.3).
        step_time: ``Delta_t`` of the ellipse [s] (2.0).
        wall_repulsion: ``U0`` [m^2/s^2] (10).
        wall_range: ``R`` [m] (0.2).
        cos_view: ``cos phi`` of the half field of view ``phi`` (100 degrees).
        out_of_view: ``c`` (0.5).
        max_speed_factor: ``v_max / v0`` (1.3).
    """

    tau: FloatArray
    repulsion: FloatArray
    repulsion_range: FloatArray
    step_time: FloatArray
    wall_repulsion: FloatArray
    wall_range: FloatArray
    cos_view: FloatArray
    out_of_view: FloatArray
    max_speed_factor: FloatArray


def _unit(x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    n = np.hypot(x, y)
    safe = np.where(n > 0.0, n, 1.0)
    return np.where(n > 0.0, x / safe, 0.0), np.where(n > 0.0, y / safe, 0.0), n


def social_accelerations(  # noqa: PLR0917  # the model's arrays travel together
    position: FloatArray,
    velocity: FloatArray,
    desired: FloatArray,
    heading: FloatArray,
    active: BoolArray,
    radius: FloatArray,
    statics: tuple[FloatArray, FloatArray, FloatArray, BoolArray],
    params: SocialParams,
) -> FloatArray:
    """``dv/dt`` ``(E, A, 2)`` of every agent (module docstring).

    Args:
        position, velocity: ``(E, A, 2)`` [m, m/s].
        desired: ``w0`` ``(E, A, 2)`` [m/s]; heading: ``e`` ``(E, A, 2)`` unit (or 0).
        active: ``(E, A)`` agents that exist (and act as sources of repulsion).
        radius: ``(E, A)`` [m] (used against the static circles only).
        statics: centres ``x, y``, radii ``(E, S)`` and their mask.
        params: :class:`SocialParams`.
    """
    e, a = active.shape
    col = (slice(None), None, None)
    rx = position[:, :, None, 0] - position[:, None, :, 0]  # r_a - r_b, (E, A_a, A_b)
    ry = position[:, :, None, 1] - position[:, None, :, 1]
    speed_b = np.hypot(velocity[..., 0], velocity[..., 1])
    step = params.step_time[:, None] * speed_b
    sx = (step * heading[..., 0])[:, None, :]
    sy = (step * heading[..., 1])[:, None, :]
    qx, qy = rx - sx, ry - sy
    n1 = np.hypot(rx, ry)
    n2 = np.hypot(qx, qy)
    total = n1 + n2
    b = 0.5 * np.sqrt(np.maximum(total * total - (sx * sx + sy * sy), 0.0))
    pair = active[:, :, None] & active[:, None, :] & ~np.eye(a, dtype=bool)[None]
    ok = pair & (n1 > 0.0) & (n2 > 0.0) & (b > 0.0)
    s1 = np.where(ok, n1, 1.0)
    s2 = np.where(ok, n2, 1.0)
    sb = np.where(ok, 4.0 * b, 1.0)
    gx = total * (rx / s1 + qx / s2) / sb
    gy = total * (ry / s1 + qy / s2) / sb
    sigma = params.repulsion_range[col]
    mag = np.where(ok, params.repulsion[col] / sigma * np.exp(-b / sigma), 0.0)
    fx, fy = mag * gx, mag * gy
    seen = (
        -(heading[:, :, None, 0] * fx + heading[:, :, None, 1] * fy)
        > np.hypot(fx, fy) * params.cos_view[col]
    )
    w = np.where(seen, 1.0, params.out_of_view[col])
    acc_x = (w * fx).sum(axis=2)
    acc_y = (w * fy).sum(axis=2)
    cx, cy, cr, cmask = statics
    if cx.shape[1]:
        dx = position[:, :, None, 0] - cx[:, None, :]
        dy = position[:, :, None, 1] - cy[:, None, :]
        ux, uy, dist = _unit(dx, dy)
        gap = dist - cr[:, None, :] - radius[:, :, None]
        rr = params.wall_range[col]
        push = np.where(
            cmask[:, None, :] & (dist > 0.0),
            params.wall_repulsion[col] / rr * np.exp(-gap / rr),
            0.0,
        )
        acc_x = acc_x + (push * ux).sum(axis=2)
        acc_y = acc_y + (push * uy).sum(axis=2)
    inv_tau = (1.0 / params.tau)[:, None]
    acc_x = acc_x + (desired[..., 0] - velocity[..., 0]) * inv_tau
    acc_y = acc_y + (desired[..., 1] - velocity[..., 1]) * inv_tau
    out = np.stack((acc_x, acc_y), axis=-1)
    out[~active] = 0.0
    return out.reshape(e, a, 2)


def social_step(  # noqa: PLR0917
    position: FloatArray,
    velocity: FloatArray,
    desired: FloatArray,
    heading: FloatArray,
    active: BoolArray,
    mover: BoolArray,
    radius: FloatArray,
    speed: FloatArray,
    statics: tuple[FloatArray, FloatArray, FloatArray, BoolArray],
    params: SocialParams,
    dt: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """One semi-implicit Euler update: the new ``(position, velocity)`` ``(E, A, 2)`` each.

    Only ``mover`` agents move (the others, e.g. the robot seen as an agent, only repel and
    keep their position and velocity);
    ``speed`` ``(E, A)`` is each agent's ``v0`` (the cap is ``max_speed_factor v0``).
    """
    acc = social_accelerations(
        position, velocity, desired, heading, active, radius, statics, params
    )
    h = dt[:, None, None]
    vel = velocity + h * acc
    norm = np.hypot(vel[..., 0], vel[..., 1])
    cap = params.max_speed_factor[:, None] * speed
    over = norm > cap
    scale = np.where(over, cap / np.where(over, norm, 1.0), 1.0)
    vel = vel * scale[..., None]
    keep = ~(mover & active)
    vel[keep] = velocity[keep]
    pos = position + h * vel
    pos[keep] = position[keep]
    return pos, vel
