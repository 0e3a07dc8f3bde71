"""The paper's scenes driven by different robot models, paths side by side in each panel.

:func:`robots_figure` draws one panel per scene: the obstacles (to scale, the robot-radius
outline dashed), the goal's tolerance disc, and one path per robot model, each in its own
colour and line style, with its end marked by the outcome. matplotlib is imported on use.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzynav.scenarios.model import Scenario

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

__all__ = ["robots_figure"]

_STYLE: dict[str, dict[str, Any]] = {
    "unicycle": {"color": "#1f77b4", "ls": "-", "lw": 1.8},
    "diff-drive": {"color": "#2ca02c", "ls": "-.", "lw": 1.4},
    "tricycle": {"color": "#d62728", "ls": "--", "lw": 1.6},
    "ackermann": {"color": "#9467bd", "ls": ":", "lw": 1.6},
    "tricycle, lock 0.05 rad": {"color": "#8c564b", "ls": (0, (1, 1)), "lw": 1.6},
}
_END = {"reached": "o", "collision": "X", "timeout": "s", "stuck": "D"}


def robots_figure(
    panels: Sequence[tuple[Scenario, Sequence[tuple[str, Any]]]], *, ncols: int = 3, title: str = ""
) -> Figure:
    """One panel per scene with the paths of several robot models.

    Args:
        panels: ``(scenario, [(label, trajectory), ...])`` per scene (a label is a model
            name or a variant such as ``"tricycle, lock 0.05 rad"``).
        ncols: panels per row.
        title: the figure's title.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415
    from matplotlib.figure import Figure  # noqa: PLC0415
    from matplotlib.lines import Line2D  # noqa: PLC0415
    from matplotlib.patches import Circle  # noqa: PLC0415

    nrows = -(-len(panels) // ncols)
    fig = Figure(figsize=(3.6 * ncols, 2.3 * nrows + 0.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = list(fig.subplots(nrows, ncols, squeeze=False).ravel())
    models: dict[str, None] = {}
    for ax, (scenario, runs) in zip(axes, panels, strict=False):
        r_robot = scenario.robot.radius
        for c in scenario.obstacles:
            ax.add_patch(Circle((c.x, c.y), c.radius, fc="0.75", ec="0.3", lw=0.8))
            ax.add_patch(
                Circle((c.x, c.y), c.radius + r_robot, fill=False, ec="0.3", lw=0.6, ls="--")
            )
        goal = scenario.goal
        ax.add_patch(
            Circle((goal.x, goal.y), goal.tolerance, fc="#ff7f0e", alpha=0.15, ec="#ff7f0e")
        )
        ax.plot([goal.x], [goal.y], marker="*", ms=11, color="#ff7f0e", ls="none")
        ax.plot([scenario.start.x], [scenario.start.y], marker="o", ms=6, color="k", ls="none")
        for model, trajectory in runs:
            style = _STYLE.get(model, {"color": "k", "ls": "-", "lw": 1.2})
            x = np.asarray(trajectory["x"], dtype=np.float64)
            y = np.asarray(trajectory["y"], dtype=np.float64)
            ax.plot(x, y, **style)
            marker = _END.get(trajectory.outcome, "o")
            ax.plot(
                [x[-1]], [y[-1]], marker=marker, ms=6, mfc="white", mec=style["color"], ls="none"
            )
            models.setdefault(model, None)
        ax.set_title(scenario.name, fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x [m]", fontsize=8)
        ax.set_ylabel("y [m]", fontsize=8)
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    handles = [Line2D([], [], **_STYLE.get(m, {"color": "k"})) for m in models]
    fig.legend(handles, list(models), loc="outside lower center", ncols=len(models), frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
