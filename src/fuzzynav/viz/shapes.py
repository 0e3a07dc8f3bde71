"""Walls, polygons and an occupancy map drawn to scale on a trajectory's axes (issue 15)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from fuzzynav.scenarios.model import Scenario
from fuzzynav.worlds.shape_bounds import shape_extent

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["draw_shapes", "shape_bounds"]

_FACE = "0.62"
_EDGE = "0.25"


def shape_bounds(scenario: Scenario) -> tuple[list[float], list[float]]:
    """x and y coordinates the figure must show: wall ends, polygon points, the map's box.

    :func:`fuzzynav.worlds.shape_bounds.shape_extent` (one definition for figures and grids).
    """
    return shape_extent(scenario)


def draw_shapes(ax: Axes, scenario: Scenario) -> None:
    """Walls (gid ``wall``), polygons (``polygon``) and the map's occupied cells (``map``)."""
    from matplotlib.patches import Polygon as PolygonPatch  # noqa: PLC0415

    for w in scenario.walls:
        ex, ey = w.x1 - w.x0, w.y1 - w.y0
        length = float(np.hypot(ex, ey))
        if w.thickness > 0.0 and length > 0.0:
            nx, ny = -ey / length * w.thickness / 2, ex / length * w.thickness / 2
            corners = [
                (w.x0 + nx, w.y0 + ny),
                (w.x1 + nx, w.y1 + ny),
                (w.x1 - nx, w.y1 - ny),
                (w.x0 - nx, w.y0 - ny),
            ]
            ax.add_patch(PolygonPatch(corners, fc=_FACE, ec=_EDGE, lw=0.8, zorder=2, gid="wall"))
        else:
            ax.plot([w.x0, w.x1], [w.y0, w.y1], color=_EDGE, lw=1.5, zorder=2, gid="wall")
    for poly in scenario.polygons:
        ax.add_patch(
            PolygonPatch(list(poly.points), fc=_FACE, ec=_EDGE, lw=0.8, zorder=2, gid="polygon")
        )
    grid = scenario.grid_map
    if grid is not None:
        occ = np.asarray(grid.occupied, dtype=np.float64)
        rows, cols = occ.shape
        extent = (
            grid.origin_x,
            grid.origin_x + cols * grid.resolution,
            grid.origin_y,
            grid.origin_y + rows * grid.resolution,
        )
        masked = np.ma.masked_where(occ == 0.0, occ)
        image = ax.imshow(
            masked,
            origin="lower",
            extent=extent,
            cmap="Greys",
            vmin=0.0,
            vmax=1.6,
            interpolation="nearest",
            zorder=1.5,
        )
        image.set_gid("map")
