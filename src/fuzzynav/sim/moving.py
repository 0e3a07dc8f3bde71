"""The loops' hook for moving obstacles (docs/dynamic.md).

A dynamic scenario (moving circles or a ``[crowd]``) is run as a static one whose circle
centres are replaced, at every control instant ``t_k = k dt``, by
:meth:`fuzzynav.motion.MotionPlan.positions`: the world (collision, clearance) and the
perception (oracle, sonar, lidar) are those of that instant. Static scenarios never reach
this module, so their runs are unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TypeVar

import numpy as np

from fuzzynav.motion import MotionPlan
from fuzzynav.perception import OraclePerception
from fuzzynav.scenarios.model import Circle, Scenario
from fuzzynav.world import World

__all__ = ["frozen_scenarios", "move_perceiver", "move_world", "plan_of"]

P = TypeVar("P")


def plan_of(scenarios: Sequence[Scenario]) -> MotionPlan | None:
    """The motion plan of ``scenarios``, or ``None`` when none of them is dynamic."""
    if not any(s.dynamic for s in scenarios):
        return None
    return MotionPlan(scenarios)


def frozen_scenarios(scenarios: Sequence[Scenario], plan: MotionPlan) -> list[Scenario]:
    """Each scenario as a static one with its obstacles (crowd included) at ``t = 0``."""
    x, y = plan.positions(np.zeros(len(scenarios)))
    out = []
    for i, s in enumerate(scenarios):
        k = int(plan.counts[i])
        circles = tuple(
            Circle(float(x[i, j]), float(y[i, j]), float(plan.radius[i, j])) for j in range(k)
        )
        out.append(replace(s, obstacles=circles, crowd=None))
    return out


def move_world(world: World, cx: np.ndarray, cy: np.ndarray) -> World:
    """``world`` with its circle centres replaced (each ``(n,)``)."""
    for arr in (cx, cy):
        arr.setflags(write=False)
    return replace(world, circle_x=cx, circle_y=cy)


def move_perceiver(perceiver: P, cx: np.ndarray, cy: np.ndarray) -> P:
    """``perceiver`` seeing the circles at centres ``cx, cy`` (oracle or a sensor's)."""
    if isinstance(perceiver, OraclePerception):
        r_eff = perceiver.effective_radius.tolist()
        return replace(
            perceiver,
            obstacle_x=cx,
            obstacle_y=cy,
            circles=tuple(zip(cx.tolist(), cy.tolist(), r_eff, strict=True)),
        )
    perceiver.move_circles(cx, cy)  # type: ignore[attr-defined]
    return perceiver
