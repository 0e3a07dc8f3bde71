"""World families beside today's circle worlds (issue 15; docs/worlds.md).

* ``circles`` (the default): :func:`fuzzynav.worlds.generate_world` as it is; its results
  do not change.
* ``walled``: the same world with the field's four edges as walls (thickness 0). The
  generator's shortest path already keeps the robot in the field shrunk by its radius (the
  box ``B`` of :mod:`fuzzynav.worlds.shortest_path`), which is exactly the free space those
  walls leave, so the world's difficulty measures and its exact shortest path carry over;
  ``L_opt`` (to the goal's tolerance disc) is computed with that box.

Not yet: corridors with doorways, U-traps and BARN-like grid worlds.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from fuzzynav.errors import InputValueError, did_you_mean
from fuzzynav.scenarios.model import Wall
from fuzzynav.worlds.generator import GeneratedWorld, WorldSpec
from fuzzynav.worlds.shortest_path import Box, ShortestPath, shortest_path_to_disc

__all__ = ["FAMILIES", "check_family", "family_optimal_path", "family_world"]

FAMILIES = ("circles", "walled")
"""The world families ``fuzzynav bench --family`` knows."""


def check_family(name: str, where: str = "--family") -> str:
    """``name`` if it is a family, else an :class:`InputValueError` with "did you mean"."""
    if name not in FAMILIES:
        raise InputValueError(
            f"{where}: unknown world family {name!r}{did_you_mean(name, FAMILIES)} "
            f"(families: {', '.join(FAMILIES)})"
        )
    return name


def _edges(box: Box) -> tuple[Wall, ...]:
    corners = [
        (box.x_min, box.y_min),
        (box.x_max, box.y_min),
        (box.x_max, box.y_max),
        (box.x_min, box.y_max),
    ]
    return tuple(
        Wall(a[0], a[1], b[0], b[1])
        for a, b in zip(corners, corners[1:] + corners[:1], strict=True)
    )


def family_world(family: str, world: GeneratedWorld, spec: WorldSpec) -> GeneratedWorld:
    """``world`` as a member of ``family`` (``circles``: unchanged)."""
    check_family(family)
    if family == "circles":
        return world
    scenario = replace(
        world.scenario,
        walls=_edges(spec.box),
        description=world.scenario.description + "; the field's edges are walls",
    )
    return replace(world, scenario=scenario)


def family_optimal_path(family: str, world: GeneratedWorld, spec: WorldSpec) -> ShortestPath:
    """``L_opt``'s path of a family's world (exact for ``circles`` and ``walled``)."""
    from fuzzynav.worlds.difficulty import optimal_path  # noqa: PLC0415

    check_family(family)
    if family == "circles":
        return optimal_path(world.scenario)
    s = world.scenario
    rr = float(s.robot.radius)
    box = spec.box
    inner = Box(box.x_min + rr, box.x_max - rr, box.y_min + rr, box.y_max - rr)
    centres = np.array([(c.x, c.y) for c in s.obstacles], dtype=np.float64).reshape(-1, 2)
    radii = np.array([c.radius + rr for c in s.obstacles], dtype=np.float64)
    return shortest_path_to_disc(
        (s.start.x, s.start.y),
        (s.goal.x, s.goal.y),
        float(s.goal.tolerance),
        centres,
        radii,
        box=inner,
    )
