"""What ``fuzzynav tune`` maximises: the fuzzy controller's score on a fixed set of worlds.

A candidate is a pair of FLL texts (go-to-target, avoid-obstacle). It is run, with the
fuzzy controller's other parameters fixed, on the same worlds for every candidate (common
random numbers: the worlds and, with oracle perception, the episodes are deterministic), in
one :func:`~fuzzynav.sim.batch.simulate_batch` call. Per episode (SPEC 11):

* ``spl = success * L_opt / max(L, L_opt)`` (Anderson et al. 2018), ``L_opt`` the shortest
  path to the goal's tolerance disc (:func:`fuzzynav.worlds.difficulty.optimal_path`, as the
  bench uses), ``L`` the episode's path length (:func:`fuzzynav.experiments.bench.episode_spl`);
* ``collision``: 1 if the episode ended in a collision.

The objectives (``objective=``), to be maximised:

* ``spl`` (default): ``mean(spl) - collision_weight * collision_rate``;
* ``success``: ``success_rate - collision_weight * collision_rate``.

``collision_weight`` defaults to 1: a candidate that trades one collision for one more
success gains nothing under ``success`` and loses under ``spl``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from fuzzynav.errors import InputValueError

__all__ = ["OBJECTIVES", "EpisodeResult", "Evaluation", "evaluate", "make_fuzzy", "make_worlds"]

OBJECTIVES = ("spl", "success")


@dataclass(frozen=True, slots=True)
class EpisodeResult:
    """One episode: the world's index, its outcome, path length and ``L_opt`` [m]."""

    world: int
    outcome: str
    path_length: float
    shortest_path: float

    @property
    def spl(self) -> float:
        from fuzzynav.experiments.bench import episode_spl  # noqa: PLC0415

        return episode_spl(self.outcome == "reached", self.path_length, self.shortest_path)


@dataclass(frozen=True, slots=True)
class Evaluation:
    """The episodes of one candidate and its objective value."""

    episodes: tuple[EpisodeResult, ...]
    objective: str
    collision_weight: float

    def rate(self, outcome: str) -> float:
        return sum(e.outcome == outcome for e in self.episodes) / len(self.episodes)

    @property
    def spl(self) -> float:
        return math.fsum(e.spl for e in self.episodes) / len(self.episodes)

    @property
    def value(self) -> float:
        """The objective (larger is better)."""
        gain = self.spl if self.objective == "spl" else self.rate("reached")
        return gain - self.collision_weight * self.rate("collision")


def make_worlds(seed: int, count: int, obstacles: int | None = None, start: int = 0) -> list[Any]:
    """Worlds ``start .. start+count-1`` of ``seed`` from the bench's generator (SPEC 11)."""
    from fuzzynav.worlds import WorldSpec, generate_world  # noqa: PLC0415

    spec = WorldSpec() if obstacles is None else WorldSpec(n_min=obstacles, n_max=obstacles)
    return [generate_world(spec, seed, i) for i in range(start, start + count)]


def make_fuzzy(systems: Sequence[str] | None, params: dict[str, object] | None = None) -> Any:
    """The fuzzy controller with the FLL texts ``systems`` (``None``: the packaged ones)."""
    from fuzzynav.controllers.registry import make_controller  # noqa: PLC0415
    from fuzzynav.fuzzy import Engine  # noqa: PLC0415

    extra: dict[str, object] = dict(params or {})
    if systems is not None:
        go, avoid = systems
        extra["go_to_target"] = Engine.from_fll(go)
        extra["avoid_obstacle"] = Engine.from_fll(avoid)
    return make_controller("fuzzy", **extra)


def run_episodes(controller: Any, worlds: Sequence[Any]) -> tuple[EpisodeResult, ...]:
    """``controller`` on every world (batched); one result per world, in order."""
    from fuzzynav.metrics import compute_metrics  # noqa: PLC0415
    from fuzzynav.sim.batch import simulate_batch  # noqa: PLC0415
    from fuzzynav.worlds.difficulty import optimal_path  # noqa: PLC0415

    trajectories = simulate_batch([w.scenario for w in worlds], controller)
    out = []
    for world, trajectory in zip(worlds, trajectories, strict=True):
        metrics = compute_metrics(trajectory, world.scenario)
        out.append(
            EpisodeResult(
                world.index,
                metrics.outcome,
                float(metrics.path_length),
                float(optimal_path(world.scenario).length),
            )
        )
    return tuple(out)


def evaluate(
    systems: Sequence[str] | None,
    worlds: Sequence[Any],
    *,
    objective: str = "spl",
    collision_weight: float = 1.0,
    params: dict[str, object] | None = None,
) -> Evaluation:
    """The fuzzy controller with ``systems`` on ``worlds``, scored by ``objective``."""
    if objective not in OBJECTIVES:
        raise InputValueError(
            f"tune: objective: expected one of {', '.join(OBJECTIVES)}, got {objective!r}"
        )
    if not worlds:
        raise InputValueError("tune: expected at least one world")
    episodes = run_episodes(make_fuzzy(systems, params), worlds)
    return Evaluation(episodes, objective, collision_weight)
