"""World families beside today's circle worlds (issue 15; docs/worlds.md).

* ``circles`` (the default): :func:`fuzzynav.worlds.generate_world` as it is; its results
  do not change.
* ``walled``: the same world with the field's four edges as walls (thickness 0). The
  generator's shortest path already keeps the robot in the field shrunk by its radius (the
  box ``B`` of :mod:`fuzzynav.worlds.shortest_path`), which is exactly the free space those
  walls leave, so the world's difficulty measures and its exact shortest path carry over;
  ``L_opt`` (to the goal's tolerance disc) is computed with that box.
* ``corridor``, ``utrap``, ``barn``: rooms or a corridor with doorways, a U-shaped trap,
  a BARN-like cellular-automaton map (:mod:`fuzzynav.worlds.shaped`), each with BARN's five
  measures (:mod:`fuzzynav.worlds.measures`) and a grid shortest path.

:func:`family_generate` draws world ``i`` of any family; :func:`family_world` turns a
circle world into a ``walled`` one.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from fuzzynav.errors import InputValueError, did_you_mean
from fuzzynav.world import World
from fuzzynav.worlds.generator import GeneratedWorld, WorldSpec, generate_world
from fuzzynav.worlds.measures import measure_world
from fuzzynav.worlds.shaped import FAMILY_KEYS, box_walls, generate_shaped
from fuzzynav.worlds.shortest_path import Box, ShortestPath, shortest_path_to_disc

__all__ = [
    "FAMILIES",
    "check_family",
    "family_generate",
    "family_optimal_path",
    "family_world",
    "shaped",
]

FAMILIES = ("circles", "walled", "corridor", "utrap", "barn")
"""The world families ``fuzzynav bench --family`` knows."""


def check_family(name: str, where: str = "--family") -> str:
    """``name`` if it is a family, else an :class:`InputValueError` with "did you mean"."""
    if name not in FAMILIES:
        raise InputValueError(
            f"{where}: unknown world family {name!r}{did_you_mean(name, FAMILIES)} "
            f"(families: {', '.join(FAMILIES)})"
        )
    return name


def shaped(family: str) -> bool:
    """Whether ``family``'s worlds are drawn by :mod:`fuzzynav.worlds.shaped`."""
    return family in FAMILY_KEYS


def family_generate(family: str, spec: WorldSpec, seed: int, index: int) -> GeneratedWorld:
    """World ``index`` of ``seed`` in ``family`` (``circles``: :func:`generate_world`)."""
    check_family(family)
    if shaped(family):
        return generate_shaped(family, spec, seed, index)
    return family_world(family, generate_world(spec, seed, index), spec)


def family_world(family: str, world: GeneratedWorld, spec: WorldSpec) -> GeneratedWorld:
    """The circle world ``world`` as a member of ``family`` (``circles``: unchanged).

    ``walled``: the field's edges become walls and BARN's measures are added; the shaped
    families draw their own worlds (:func:`family_generate`): they refuse here.
    """
    check_family(family)
    if family == "circles":
        return world
    if shaped(family):
        raise InputValueError(
            f"family_world: {family!r} worlds are drawn by family_generate, not from circles"
        )
    scenario = replace(
        world.scenario,
        walls=box_walls(spec.box),
        description=world.scenario.description + "; the field's edges are walls",
    )
    measures = measure_world(World.from_scenario(scenario), world.path)
    meta = dict(scenario.meta)
    meta = {"generator": meta.pop("generator"), "family": family, **meta}
    meta.update(measures.as_dict())
    return replace(world, scenario=replace(scenario, meta=meta), measures=measures)


def family_optimal_path(family: str, world: GeneratedWorld, spec: WorldSpec) -> ShortestPath:
    """``L_opt``'s path of a family's world (exact for ``circles`` and ``walled``)."""
    from fuzzynav.worlds.difficulty import optimal_path  # noqa: PLC0415

    check_family(family)
    if family == "circles":
        return optimal_path(world.scenario)
    if shaped(family):
        return world.path  # the reference path, to the goal's tolerance disc already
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
