"""Draw docs/images/shape_perception.png: how oracle perception sees a wall and a polygon.

For each obstacle: the part within the seen range (1 m, the dashed circle) in bold, the two
extreme rays of the inflated interval, the bearing (middle of the interval) as an arrow
whose length is the reported distance (the nearest point, marked). Run from the repository
root: ``python tools/shape_perception_figure.py``.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib as mpl

mpl.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from fuzzynav.geometry import SEEN_RANGE, Shapes
from fuzzynav.scenarios.model import Polygon, Wall

OUT = Path(__file__).resolve().parents[1] / "docs/images/shape_perception.png"
ROBOT = (0.0, 0.0, 0.0)
R_ROBOT = 0.05


def main() -> None:
    wall = Wall(-1.2, 0.8, 1.6, 0.8, 0.04)
    poly = Polygon(((0.35, -0.25), (0.9, -0.1), (0.6, -0.35), (0.95, -0.7), (0.4, -0.6)))
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    x, y, theta = ROBOT
    ax.add_patch(plt.Circle((x, y), R_ROBOT, color="tab:blue"))
    ax.add_patch(plt.Circle((x, y), SEEN_RANGE, fill=False, ls="--", color="0.6"))
    ax.plot([wall.x0, wall.x1], [wall.y0, wall.y1], color="0.3", lw=3, label="wall")
    pts = np.array([*poly.points, poly.points[0]])
    ax.fill(pts[:, 0], pts[:, 1], color="0.8", ec="0.3", label="polygon")
    for shape, colour, where in (
        (Shapes([wall], [], None), "tab:red", (0.75, 0.88)),
        (Shapes([], [poly], None), "tab:green", (1.0, -0.55)),
    ):
        bearing, distance, width = (float(v[0]) for v in shape.perceive(x, y, theta, R_ROBOT))
        for side in (-0.5, 0.5):
            a = theta + bearing + side * width
            ax.plot([x, 1.15 * math.cos(a)], [y, 1.15 * math.sin(a)], color=colour, lw=1)
        a = theta + bearing
        ax.annotate(
            "",
            xy=(distance * math.cos(a), distance * math.sin(a)),
            xytext=(x, y),
            arrowprops={"arrowstyle": "->", "color": colour, "lw": 2},
        )
        ax.text(
            *where,
            f"width {math.degrees(width):.0f} deg\nbearing {math.degrees(bearing):.0f} deg\n"
            f"distance {distance:.2f} m",
            color=colour,
            fontsize=8,
        )
    ax.set_aspect("equal")
    ax.set_xlim(-1.3, 1.7)
    ax.set_ylim(-1.1, 1.25)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Oracle perception of a wall and a polygon (seen range dashed)")
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=110)


if __name__ == "__main__":
    main()
