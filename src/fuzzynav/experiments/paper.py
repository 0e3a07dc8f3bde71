"""``fuzzynav paper``: the paper's six scenes with its controllers, figures, claims and report.

Nineteen nominal episodes: the packaged scenes ``paper/a`` ... ``paper/f`` (SPEC section 6), each
with ``fuzzy`` (the paper's A figures), ``spf`` (B figures) and ``fajen-warren`` (C, the
point model of claim 5), and SPEC version 1's fuzzy controller (``front=cone`` with the
overlapping ``phi_o`` sets of ``avoid_obstacle_v1``) in scene e. Every episode is built
exactly as ``fuzzynav run SCENE
--controller NAME`` builds it (the scenario's ``[controller]`` parameters apply only to the
controller it names; ``rng=None``), so ``summary.csv`` equals what ``fuzzynav run`` writes
(except ``compute_us_per_step``, a measured time).

:func:`reproduce` writes into ``out`` everything SPEC section 9 lists. The episodes and then
the robustness family of SPEC 7 (:mod:`fuzzynav.experiments.claims`, 24 batched tasks
of 24 or 48 scene variants) and the figures run in a process pool (``jobs`` workers, which ignore
SIGINT); a figure is submitted as soon as the episodes it shows are done, so the pool stays
busy. Workers receive and return plain
values (names, column dicts): a :class:`~fuzzynav.sim.Trajectory` holds read-only mapping
proxies, which do not pickle.

Importing this module imports neither matplotlib nor the simulator; both load on use.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fuzzynav.experiments.claims import ClaimResult, evaluate_claims, family_plan
from fuzzynav.experiments.episodes import (
    Run,
    RunSpec,
    build_controller,
    finish,
    pack,
    run_spec,
    simulate_task,
    unpack,
)
from fuzzynav.outdir import check_writable, prepare_out_dir

if TYPE_CHECKING:  # pragma: no cover - typing only
    from fuzzynav.scenarios.model import Scenario

__all__ = [
    "CONTROLLERS",
    "SCENES",
    "V1_PARAMS",
    "V1_SPEC",
    "PaperResult",
    "Run",
    "RunSpec",
    "build_controller",
    "panel_title",
    "paper_specs",
    "reproduce",
    "run_spec",
]

SCENES = ("a", "b", "c", "d", "e", "f")
"""The paper's scenes, packaged as ``paper/a`` ... ``paper/f``."""

CONTROLLERS = (("A", "fuzzy"), ("B", "spf"), ("C", "fajen-warren"))
"""``(panel letter, controller name)``: the paper's A and B figures, and C for claim 5."""

V1_PARAMS = (("front", "cone"), ("avoid_obstacle", "avoid_obstacle_v1"))
"""SPEC version 1's fuzzy controller: the front cone and the overlapping phi_o sets."""
V1_SPEC = RunSpec("V", "fuzzy", "e", params=V1_PARAMS)
"""SPEC version 1's fuzzy controller in scene e, shown beside the robustness family."""

SYSTEMS = ("go_to_target", "avoid_obstacle")
"""The fuzzy controller's two packaged systems (membership and surface figures)."""

#: Resolution of the figures [dots per inch].
DPI = 110
#: The scene shown by the speed / turn-rate figure and the animation.
SHOWCASE_SCENE = "f"

Progress = Callable[[str], None]


@dataclass(frozen=True, slots=True, eq=False)
class PaperResult:
    """What :func:`reproduce` did.

    Attributes:
        out: the output directory.
        runs: the nominal episodes, in :func:`paper_specs` order.
        claims: the verdicts of SPEC section 7's claims.
        files: every file written, in order of completion.
        timings: wall-clock seconds from the start until the last episode ended
            (``simulations``), until the last figure was written (``figures``) and until
            everything was written (``total``; the report itself states the total up to
            the moment it was written, less than a second earlier).
        jobs: worker processes used.
    """

    out: Path
    runs: tuple[Run, ...]
    claims: tuple[ClaimResult, ...]
    files: tuple[Path, ...]
    timings: Mapping[str, float]
    jobs: int


def paper_specs(perception: str = "oracle", faults: str = "none") -> tuple[RunSpec, ...]:
    """The eighteen episodes, ordered by panel (A, B, C) then scene (a ... f), then
    :data:`V1_SPEC` (with oracle perception only)."""
    specs = tuple(RunSpec(p, c, s, perception, faults) for p, c in CONTROLLERS for s in SCENES)
    return (*specs, V1_SPEC) if perception == "oracle" else specs


def panel_title(spec: RunSpec, scenario: Scenario) -> str:
    """The paper-style title: ``"A(c): fuzzy, r = 0.3 m"`` or ``"A(f): fuzzy, 3 obstacles"``."""
    obstacles = scenario.obstacles
    if len(obstacles) == 1:
        detail = f"r = {obstacles[0].radius:g} m"
    else:
        detail = f"{len(obstacles)} obstacle{'' if len(obstacles) == 1 else 's'}"
    return f"{spec.label}: {spec.controller}, {detail}"


# -- figure tasks (run in workers; each writes one file) --------------------------------
def _figure_task(kind: str, payload: Any, path: Path) -> Path:
    """Worker: draw one figure kind into ``path`` (see :mod:`fuzzynav.viz.paper_figures`)."""
    from fuzzynav.scenarios.loader import load_scenario  # noqa: PLC0415
    from fuzzynav.viz import paper_figures as pf  # noqa: PLC0415

    if kind == "panel":
        spec, packed = payload
        scenario = load_scenario(spec.scenario_name)
        pf.save_panel(
            unpack(packed),
            scenario,
            panel_title(spec, scenario),
            path,
            dpi=DPI,
            sensor=spec.perception,
        )
    elif kind == "grid":
        cells = []
        for spec, packed in payload:
            scenario = load_scenario(spec.scenario_name)
            cells.append((unpack(packed), scenario, panel_title(spec, scenario)))
        pf.save_grid(cells, len(SCENES), path, dpi=DPI)
    elif kind == "family":
        pf.save_family_figure(payload, path, dpi=DPI)
    elif kind in ("membership", "surface"):
        from fuzzynav.fuzzy.systems import load_system  # noqa: PLC0415

        pf.save_system_figure(load_system(payload), kind, path, dpi=DPI)
    elif kind in ("speed", "animation"):
        scenario = load_scenario(f"paper/{SHOWCASE_SCENE}")
        labels = [f"{spec.label}: {spec.controller}" for spec, _ in payload]
        trajectories = [unpack(packed) for _, packed in payload]
        if kind == "speed":
            pf.save_speed_turn_rate(trajectories, labels, scenario, path, dpi=DPI)
        else:
            from fuzzynav.viz.animation import animate  # noqa: PLC0415

            animate(trajectories, scenario, path, titles=labels, fps=10)
    else:  # pragma: no cover - programming error
        raise ValueError(f"_figure_task: unknown kind {kind!r}")
    return path


class _InlineExecutor(cf.Executor):
    """Runs each task at submission, in this process (``jobs == 1``)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> cf.Future[Any]:
        future: cf.Future[Any] = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # handed to the caller through the future
            future.set_exception(exc)
        return future


def _figure_plan(
    done: Mapping[RunSpec, Run], submitted: set[str], out: Path, specs: Sequence[RunSpec]
) -> Iterable[tuple[str, str, Any, Path]]:
    """Figures whose episodes are all done and that are not yet submitted.

    Yields ``(key, kind, payload, path)``; the animation (the longest task) comes first.
    """
    showcase = [s for s in specs if s.scene == SHOWCASE_SCENE and s.panel in "AB"]
    if "animation" not in submitted and all(s in done for s in showcase):
        payload = [(s, pack(done[s].trajectory)) for s in showcase]
        yield "animation", "animation", payload, out / f"animation_{SHOWCASE_SCENE}.gif"
        yield "speed", "speed", payload, out / "speed_turn_rate.png"
    grid = [s for s in specs if s.panel in "ABC"]
    if "grid" not in submitted and all(s in done for s in grid):
        payload = [(s, pack(done[s].trajectory)) for s in grid]
        yield "grid", "grid", payload, out / "trajectories.png"
    for spec, run in done.items():
        if spec.stem not in submitted:
            yield spec.stem, "panel", (spec, pack(run.trajectory)), out / f"{spec.stem}.png"


def _static_figures(out: Path) -> list[tuple[str, str, Any, Path]]:
    """The figures that need no episode: memberships and surfaces of both systems."""
    return [
        (f"{kind}_{name}", kind, name, out / f"{kind}_{name}.png")
        for name in SYSTEMS
        for kind in ("membership", "surface")
    ]


def _worker_init() -> None:
    """Workers ignore SIGINT: the parent alone handles Ctrl-C (one line, exit 130)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def worker_count(jobs: int, tasks: int) -> int:
    """``min(jobs, tasks, os.cpu_count())``, at least 1: more workers than that only wait."""
    return max(1, min(jobs, tasks, os.cpu_count() or 1))


def reproduce(
    out: str | os.PathLike[str] = "out/paper",
    *,
    jobs: int | None = None,
    progress: Progress | None = None,
    perception: str = "oracle",
    faults: str | None = None,
    family: bool | None = None,
    bags: Any = None,
) -> PaperResult:
    """Run the episodes and the robustness family; write every output of SPEC 9 into ``out``.

    The nominal episodes go first (an interrupted run still leaves their figures), then the
    robustness family of SPEC 7 (:func:`~fuzzynav.experiments.claims.family_plan`: one
    batched task per controller configuration and ``dt``), then the claims and the report.

    Args:
        out: output directory (created with its parents; an existing one is written into,
            nothing in it is deleted).
        jobs: worker processes (default ``os.cpu_count()``), capped at the number of tasks
            and of CPUs; 1 runs everything in this process.
        progress: called with one line of text per finished episode, family task and figure
            (e.g. ``"[ 7/19] B(a) spf: reached 14.20 s"``); ``None`` for silence.
        perception: ``"oracle"`` (default: the paper's setting), ``"sonar"`` or ``"lidar"``
            (:func:`fuzzynav.sensors.make_perception`; every episode draws its sensor noise
            from ``np.random.default_rng(0)``; the panels show the beams). The family always
            uses oracle perception; by default it is not run with a sensor.
        faults: sensor faults, e.g. ``"dropout=0.2,noise=0.02"`` (sensors only).
        family: run the robustness family and decide the claims (default: with oracle
            perception only, since SPEC 7's claims are about the paper's setting; ``False``:
            the figures and ``summary.csv`` only, no claims).
        bags: also write each nominal episode as a ROS 2 bag (``--bag-dir``: a
            :class:`fuzzynav.ros.bagdir.BagDir`, made by the CLI), in its worker.

    Returns:
        The runs, the claims' verdicts, the files written and the timings.

    Raises:
        fuzzynav.outdir.OutputDirError: ``out`` is a file, cannot be created or written.
        InputValueError: ``jobs < 1``.
        UnknownPerceptionError, FaultSpecError: a bad ``perception`` or ``faults``.
    """
    from fuzzynav.errors import InputValueError  # noqa: PLC0415
    from fuzzynav.experiments.report import write_outputs  # noqa: PLC0415
    from fuzzynav.sensors import make_perception  # noqa: PLC0415

    if jobs is None:
        jobs = os.cpu_count() or 1
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputValueError(f"reproduce: jobs: expected an integer >= 1, got {jobs!r}")
    chosen = make_perception(perception, faults=faults)  # validated before anything runs
    fault_text = chosen.faults.describe() if hasattr(chosen, "faults") else "none"
    say = progress or (lambda _line: None)
    out = Path(out)
    prepare_out_dir(out)
    check_writable(out)
    t0 = time.perf_counter()
    specs = paper_specs(chosen.name, fault_text)
    if family is None:
        family = chosen.name == "oracle"
    plan = family_plan() if family else []
    jobs = worker_count(jobs, len(specs) + len(plan))
    done: dict[RunSpec, Run] = {}
    files: list[Path] = []
    measures: dict[Any, Any] = {}
    decided: list[tuple[ClaimResult, ...]] = []
    executor: cf.Executor = (
        _InlineExecutor()
        if jobs == 1
        else cf.ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init)
    )
    with executor:
        try:
            sim_end = (
                _schedule(
                    executor, specs, plan, out, done, files, measures, decided, say=say, bags=bags
                )
                - t0
            )
        except BaseException:
            # Running tasks (a family task takes a minute) are not waited for: Ctrl-C ends
            # the run now. The pool's processes are private API, hence getattr; taken
            # before shutdown, which forgets them.
            processes = list(dict(getattr(executor, "_processes", None) or {}).values())
            for process in processes:
                process.terminate()
            executor.shutdown(wait=False, cancel_futures=True)  # no orphaned work
            for process in processes:
                process.join(timeout=5)
            raise
    fig_end = time.perf_counter()
    runs = tuple(done[s] for s in specs)
    claims: tuple[ClaimResult, ...] = decided[0] if decided else ()
    timings = {
        "simulations": sim_end,
        "figures": fig_end - t0,
        "total": time.perf_counter() - t0,  # up to the report (writing it takes < 1 s)
    }
    report_files = write_outputs(out, runs, claims, figures=files, timings=timings, jobs=jobs)
    timings["total"] = time.perf_counter() - t0
    return PaperResult(out, runs, claims, (*files, *report_files), timings, jobs)


def _schedule(  # noqa: PLR0917 - the scheduler's whole state, passed once
    executor: cf.Executor,
    specs: Sequence[RunSpec],
    plan: Sequence[tuple[str, float, list[tuple[str, float, bool]]]],
    out: Path,
    done: dict[RunSpec, Run],
    files: list[Path],
    measures: dict[Any, Any],
    decided: list[tuple[ClaimResult, ...]],
    *,
    say: Progress,
    bags: Any = None,
) -> float:
    """Run every episode, family task and figure on ``executor``; fill the containers.

    The nominal episodes are submitted first, then the figures that need none, then the
    family's tasks; each episode's panel (and the animation, the speed figure and the grid
    once their episodes are all done) is submitted as soon as it can be drawn. When the
    last family task is in, the claims are decided here (appended to ``decided``) and the
    robustness figure goes to the pool, beside the panels still being drawn (not after
    them, in this process). Returns the ``perf_counter`` time at which the last simulation
    finished.
    """
    from fuzzynav.experiments.claims import family_task  # noqa: PLC0415

    submitted: set[str] = set()
    n_figures = len(_static_figures(out)) + len(specs) + 3 + (1 if plan else 0)
    sim_end = time.perf_counter()
    pending: dict[cf.Future[Any], str] = {}
    for spec in specs:
        pending[executor.submit(simulate_task, spec, bags)] = "sim"
    for key, kind, payload, path in _static_figures(out):
        submitted.add(key)
        pending[executor.submit(_figure_task, kind, payload, path)] = "fig"
    for config, dt, variants in plan:
        pending[executor.submit(family_task, config, dt, variants)] = "family"
    n_family = 0
    while pending:
        finished, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
        for future in finished:
            kind = pending.pop(future)
            if kind == "sim":
                run = finish(*future.result())
                done[run.spec] = run
                sim_end = time.perf_counter()
                say(_run_line(len(done), len(specs), run))
            elif kind == "family":
                results = future.result()
                measures.update(results)
                n_family += 1
                sim_end = time.perf_counter()
                config, _, _, _, dt = results[0][0]
                say(f"[family {n_family:2d}/{len(plan)}] {config} dt={dt:g}: "
                    f"{len(results)} episodes")  # fmt: skip
                if n_family == len(plan):
                    decided.append(evaluate_claims(measures))
                    path = out / "robustness.png"
                    pending[executor.submit(_figure_task, "family", decided[0], path)] = "fig"
            else:
                files.append(future.result())
                say(f"[fig {len(files):2d}/{n_figures}] {files[-1].name}")
        for key, kind, payload, path in list(_figure_plan(done, submitted, out, specs)):
            submitted.add(key)
            pending[executor.submit(_figure_task, kind, payload, path)] = "fig"
    return sim_end


def _run_line(k: int, n: int, run: Run) -> str:
    m = run.metrics
    return (
        f"[{k:2d}/{n}] {run.spec.label} {run.spec.controller}: {m.outcome} "
        f"{m.time:.2f} s, path {m.path_length:.2f} m, min clearance {m.min_clearance:.3f} m"
    )


def runs_by_key(runs: Sequence[Run]) -> dict[tuple[str, str], Run]:
    """``{(controller, scene): run}``."""
    return {(r.spec.controller, r.spec.scene): r for r in runs}
