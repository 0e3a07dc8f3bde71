"""The end of ``fuzzynav tune``: the best systems, their held-out test, the figures, the report.

The best candidate of ``history.csv`` (highest objective on the training worlds; ties to
the earliest) is written as ``best_go_to_target.fll`` and ``best_avoid_obstacle.fll``. Only
then are the held-out worlds (``test_seed``) generated and run, with the paper's systems,
the tuned ones and the reference controllers: nothing the search did saw them.
``heldout.csv`` holds one row per (controller, world); ``report.md`` the table with 95 %
Wilson intervals.

The held-out worlds are cut into chunks of :data:`HELDOUT_CHUNK` consecutive worlds; a task
is one chunk, on which every controller runs in one batched simulation. Tasks run in
``jobs`` processes or on a Dask ``scheduler``, and their results are put back in world
order here, so ``heldout.csv`` does not depend on either.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fuzzynav.outdir import write_atomic
from fuzzynav.tune.objective import EpisodeResult, make_fuzzy, make_worlds, run_episodes
from fuzzynav.tune.run import TuneConfig, _from_json, best_candidate, space_for

__all__ = ["HELDOUT_CHUNK", "HELDOUT_COLUMNS", "finish_tune", "heldout_table"]

HELDOUT_COLUMNS = ("controller", "world", "outcome", "path_length", "shortest_path", "spl")
HELDOUT_CHUNK = 100  # held-out worlds per task (fixed: the bytes do not depend on jobs)
PAPER, TUNED = "fuzzy (paper's sets)", "fuzzy (tuned sets)"

Chunk = dict[str, tuple[EpisodeResult, ...]]


def _controllers(config: TuneConfig, best: tuple[str, ...]) -> dict[str, Any]:
    from fuzzynav.controllers.registry import make_controller  # noqa: PLC0415

    controllers: dict[str, Any] = {
        PAPER: make_fuzzy(None, config.params),
        TUNED: make_fuzzy(best, config.params),
    }
    for name in config.references:
        controllers[name] = make_controller(name)
    return controllers


def _heldout_chunk(config_json: str, best: tuple[str, ...], start: int, count: int) -> Chunk:
    """Every controller on held-out worlds ``start .. start+count-1`` (one task)."""
    config = _from_json(config_json)
    worlds = make_worlds(config.test_seed, count, config.obstacles, start)
    return {name: run_episodes(c, worlds) for name, c in _controllers(config, best).items()}


def _run_heldout(
    config: TuneConfig,
    best: tuple[str, ...],
    jobs: int,
    scheduler: str | None,
    say: Callable[[str], None],
) -> dict[str, tuple[EpisodeResult, ...]]:
    """The held-out episodes per controller, in world order, however the tasks ran."""
    config_json = config.to_json()
    tasks = [
        (config_json, best, start, min(HELDOUT_CHUNK, config.test_worlds - start))
        for start in range(0, config.test_worlds, HELDOUT_CHUNK)
    ]
    chunks: dict[int, Chunk] = {}

    def store(task: tuple[Any, ...], result: Chunk) -> None:
        chunks[task[2]] = result
        say(f"held-out: {len(chunks)}/{len(tasks)} chunks of {HELDOUT_CHUNK} worlds")

    if scheduler is not None:
        from fuzzynav.distributed import run_tasks  # noqa: PLC0415

        run_tasks(scheduler, _heldout_chunk, tasks, store)
    elif jobs > 1 and len(tasks) > 1:
        with cf.ProcessPoolExecutor(max_workers=min(jobs, len(tasks))) as pool:
            futures = {pool.submit(_heldout_chunk, *task): task for task in tasks}
            try:
                for future in cf.as_completed(futures):
                    store(futures[future], future.result())
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
    else:
        for task in tasks:
            store(task, _heldout_chunk(*task))
    names = list(chunks[0])
    return {name: tuple(e for _, c in sorted(chunks.items()) for e in c[name]) for name in names}


def _rows(name: str, episodes: tuple[EpisodeResult, ...]) -> list[str]:
    return [
        f"{name},{e.world},{e.outcome},{e.path_length!r},{e.shortest_path!r},{e.spl!r}\n"
        for e in episodes
    ]


def heldout_table(results: dict[str, tuple[EpisodeResult, ...]]) -> str:
    """The Markdown table: success, collision, stuck rates (Wilson 95 %) and mean SPL."""
    from fuzzynav.experiments.bench_summary import wilson_interval  # noqa: PLC0415

    head = "| controller | success % | collision % | stuck % | timeout % | mean SPL |\n"
    head += "|---|---|---|---|---|---|\n"
    lines = []
    for name, episodes in results.items():
        n = len(episodes)
        cells = [name]
        for outcome in ("reached", "collision", "stuck", "timeout"):
            k = sum(e.outcome == outcome for e in episodes)
            lo, hi = wilson_interval(k, n)
            cells.append(f"{100 * k / n:.1f} [{100 * lo:.1f}, {100 * hi:.1f}]")
        cells.append(f"{math.fsum(e.spl for e in episodes) / n:.3f}")
        lines.append("| " + " | ".join(cells) + " |\n")
    return head + "".join(lines)


def finish_tune(
    config: TuneConfig,
    out: str | Path,
    *,
    plots: bool = True,
    progress: Callable[[str], None] | None = None,
    jobs: int = 1,
    scheduler: str | None = None,
) -> dict[str, tuple[EpisodeResult, ...]]:
    """Write the best systems, run the held-out worlds, write the figures and the report.

    The held-out tasks run in ``jobs`` processes, or on the Dask ``scheduler`` when given.
    """
    from fuzzynav.fuzzy.systems import system_text  # noqa: PLC0415

    out = Path(out)
    space = space_for(config)
    generation, candidate, value, z = best_candidate(out, space)
    best = space.systems(z)
    write_atomic(out / "best_go_to_target.fll", best[0].encode())
    write_atomic(out / "best_avoid_obstacle.fll", best[1].encode())
    say = progress or (lambda _: None)
    say(f"held-out worlds: {config.test_worlds} of seed {config.test_seed}")
    results = _run_heldout(config, tuple(best), jobs, scheduler, say)
    rows = [",".join(HELDOUT_COLUMNS) + "\n"]
    for name, episodes in results.items():
        rows += _rows(name, episodes)
    write_atomic(out / "heldout.csv", "".join(rows).encode())
    figures = []
    if plots:
        from fuzzynav.fuzzy import Engine  # noqa: PLC0415
        from fuzzynav.viz.trajectory import save_figure  # noqa: PLC0415
        from fuzzynav.viz.tune_plots import plot_learning_curve, plot_tuned_memberships  # noqa: PLC0415

        before = [Engine.from_fll(system_text(n)[0]) for n in ("go_to_target", "avoid_obstacle")]
        after = [Engine.from_fll(text) for text in best]
        save_figure(
            plot_learning_curve(out / "history.csv", config.objective), out / "learning_curve.png"
        )
        save_figure(plot_tuned_memberships(before, after), out / "memberships.png")
        figures = ["learning_curve.png", "memberships.png"]
    write_atomic(
        out / "report.md",
        _report(config, space, (generation, candidate, value), results, figures).encode(),
    )
    return results


def _report(
    config: TuneConfig,
    space: Any,
    best: tuple[int, int, float],
    results: dict[str, tuple[EpisodeResult, ...]],
    figures: list[str],
) -> str:
    generation, candidate, value = best
    lines = [
        "# fuzzynav tune: the fuzzy controller's membership functions, tuned and tested\n\n",
        f"Search: CMA-ES, {config.generations} generations x {config.popsize} candidates "
        f"(sigma0 = {config.sigma0}, seed {config.seed}) over {space.size} breakpoints; "
        f"objective `{config.objective}` (collision weight {config.collision_weight}) on "
        f"{config.train_worlds} training worlds of seed {config.train_seed}; speed law "
        f"`{config.speed_law}`.\n\n",
        f"Best candidate: generation {generation}, candidate {candidate}, training objective "
        f"{value:.4f}.\n\n",
        "Search space (movable breakpoints per variable):\n\n",
        *(f"- {row}\n" for row in space.describe()),
        f"\n## Held-out worlds: {config.test_worlds} of seed {config.test_seed}\n\n",
        "Rates in % with 95 % Wilson intervals; SPL = success x L_opt / max(L, L_opt).\n\n",
        heldout_table(results),
    ]
    paper, tuned = results[PAPER], results[TUNED]
    lines.append("\n" + _verdict(paper, tuned) + "\n")
    for figure in figures:
        lines.append(f"\n![{figure}]({figure})\n")
    return "".join(lines)


def _verdict(paper: tuple[EpisodeResult, ...], tuned: tuple[EpisodeResult, ...]) -> str:
    """Whether the tuned sets beat the paper's with non-overlapping success intervals."""
    from fuzzynav.experiments.bench_summary import wilson_interval  # noqa: PLC0415

    n = len(paper)
    kp = sum(e.outcome == "reached" for e in paper)
    kt = sum(e.outcome == "reached" for e in tuned)
    lp, hp = wilson_interval(kp, n)
    lt, ht = wilson_interval(kt, n)
    if lt > hp:
        return (
            f"The tuned sets beat the paper's on the held-out worlds: success {100 * kt / n:.1f} % "
            f"against {100 * kp / n:.1f} %, and the 95 % intervals do not overlap."
        )
    if ht < lp:
        return (
            f"The tuned sets do worse than the paper's on the held-out worlds: success "
            f"{100 * kt / n:.1f} % against {100 * kp / n:.1f} % (intervals do not overlap)."
        )
    return (
        f"The tuned sets do not beat the paper's with non-overlapping intervals on the held-out "
        f"worlds: success {100 * kt / n:.1f} % against {100 * kp / n:.1f} %."
    )
