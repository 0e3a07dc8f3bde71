"""Moving obstacles in figures (docs/dynamic.md): their tracks, and where they were when.

:func:`draw_moving` adds to a trajectory plot every moving obstacle's centre track over the
episode (dotted) and its disc at the instants of the robot's footprints, numbered like
them (a footprint and a disc with the same number are the same instant). The animation
(:mod:`fuzzynav.viz.animation`) moves the discs frame by frame with :func:`centres_at`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynav.scenarios.model import Scenario

__all__ = ["centres_at", "draw_moving", "moving_columns"]

FloatArray = NDArray[np.float64]

_MOVING: dict[str, Any] = {"fc": "C4", "ec": "C4", "alpha": 0.18, "lw": 0.8}
_TRACK: dict[str, Any] = {"color": "C4", "lw": 0.9, "ls": ":", "alpha": 0.8}


def moving_columns(scenario: Scenario) -> tuple[Any, NDArray[np.intp]]:
    """The scenario's :class:`~fuzzynav.motion.MotionPlan` and its moving columns."""
    from fuzzynav.motion import MotionPlan  # noqa: PLC0415

    plan = MotionPlan([scenario])
    k = int(plan.counts[0])
    moving = [c.moving for c in scenario.obstacles] + [True] * (k - len(scenario.obstacles))
    return plan, np.flatnonzero(np.array(moving, dtype=bool))


def centres_at(
    plan: Any, columns: NDArray[np.intp], t: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Centres ``(T, c)`` of the moving ``columns`` at times ``t`` ``(T,)`` [s]."""
    t = np.asarray(t, dtype=np.float64)
    x, y = plan.positions(t, np.zeros(t.shape[0], dtype=np.intp))
    return x[:, columns], y[:, columns]


def draw_moving(ax: Any, scenario: Scenario, t: FloatArray, count: int) -> None:
    """Tracks over ``t`` [s] (the trajectory's times) and discs at ``count`` instants."""
    from matplotlib.collections import PatchCollection  # noqa: PLC0415
    from matplotlib.patches import Circle  # noqa: PLC0415

    plan, columns = moving_columns(scenario)
    if columns.shape[0] == 0 or len(t) == 0:
        return
    t = np.asarray(t, dtype=np.float64)
    x, y = centres_at(plan, columns, t)
    for j in range(columns.shape[0]):
        ax.plot(x[:, j], y[:, j], **_TRACK, zorder=3, gid="moving-track")
    if count == 0:
        return
    rows = np.unique(np.linspace(0, t.shape[0] - 1, count).round().astype(int))
    radius = plan.radius[0, columns]
    discs = [Circle((x[i, j], y[i, j]), radius[j]) for i in rows for j in range(columns.shape[0])]
    ax.add_collection(PatchCollection(discs, **_MOVING, zorder=3, gid="moving-obstacles"))
    for n, i in enumerate(rows):
        for j in range(columns.shape[0]):
            ax.text(
                x[i, j],
                y[i, j],
                str(n),
                fontsize=6,
                ha="center",
                va="center",
                color="C4",
                clip_on=True,
            )
