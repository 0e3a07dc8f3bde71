"""The benchmark over seeded random worlds (SPEC section 11): ``fuzzynav bench``.

World ``i`` of seed ``S`` is :func:`fuzzynav.worlds.generate_world` ``(spec, S, i)``. The
worlds are cut into chunks of ``chunk_size`` consecutive worlds; a task is one chunk: its
worlds are generated once, then each controller runs on all of them in one batched
simulation (:func:`fuzzynav.sim.batch.simulate_batch`), with oracle perception or a sensor
(``perception = "sonar"`` or ``"lidar"``, optionally with ``faults``; batched too, each
episode on its own generator, so as if simulated alone with :func:`fuzzynav.sim.simulate`).
A sensor's noise on world ``i`` is drawn from
``np.random.default_rng([S, i])``: every controller meets the same noise on a world
(common random numbers), and a chunk's results do not depend on the chunking or the
process that ran it. Tasks run in a process pool (``jobs``), or on a Dask cluster
(``scheduler``, :mod:`fuzzynav.distributed`): either way a task's rows come back to this
process, which alone writes the files, so the bytes do not depend on where a task ran.
With ``stuck = False`` (``--stuck off``) the no-progress rule is off in every world
(:attr:`fuzzynav.scenarios.Scenario.stuck_rule`).

Files in the output directory:

* ``bench.json``: the configuration; ``--resume`` accepts only the same one.
* ``parts/chunk-CCCC.CONTROLLER.csv`` (and ``.timing.csv``): one per finished (chunk,
  controller), each written to a temporary name, flushed, ``fsync``-ed and renamed, so a
  part is complete or absent, never half-written. The results part is renamed last: it
  marks the pair done, and ``--resume`` redoes only the pairs without a valid one. A part
  ends with a trailer line ``# rows=N sha256=H config=C``: its row count, the SHA-256 of
  the text above the trailer and a digest of ``bench.json``'s configuration; a part whose
  trailer is missing or does not match (truncated, edited, binary, from another
  configuration) is redone, with a line saying so. An unreadable ``bench.json`` (not UTF-8,
  not a JSON object) is written again, with a line saying so.
* ``results.csv``: once every part exists, the parts' rows in world order, then controller
  order (written atomically the same way). One row per world and controller: the world
  (id, seed, difficulty), every metric of SPEC section 8 except the measured compute time,
  and the ratios to the shortest path. Floats are written with ``repr``: the same
  configuration gives a byte-identical file.
* ``timing.csv``: ``compute_us_per_step`` per row (measured, so it differs run to run).
* ``summary.csv``, ``summary.md``: :func:`fuzzynav.experiments.bench_summary.summarize` of
  ``results.csv``; plots by :mod:`fuzzynav.viz.bench_plots`.

References and scores (SPEC 11 version 2, per episode): ``L_opt`` (``optimal_path``) is
the shortest collision-free path of the robot's centre from the start to the goal's
tolerance disc, with no walls (:func:`fuzzynav.worlds.difficulty.optimal_path`);
``T_opt = L_opt / V0`` with ``V0 = 0.3 m/s`` (SPEC's cruise speed, the same reference for
every controller); ``path_ratio_opt = L / L_opt``, ``time_ratio_opt = T / T_opt``;
``spl = success * L_opt / max(L, L_opt)`` (Anderson et al. 2018) and ``score = success *
T_opt / max(T, T_opt)``, both in [0, 1]. ``shortest_path`` stays the generator's
centre-to-centre path inside the field (a difficulty measure). Version 1's BARN-style
score ``T_opt / clip(T, 2 T_opt, 8 T_opt)`` saturated at 0.5 and is gone.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from fuzzynav.errors import FuzzynavError
from fuzzynav.experiments.bench_summary import (
    csv_text,
    format_value,
    read_results,
    summarize,
    summary_csv,
    summary_markdown,
)
from fuzzynav.outdir import prepare_out_dir, write_atomic
from fuzzynav.worlds.difficulty import DIFFICULTY_COLUMNS

__all__ = [
    "DIFFICULTY_COLUMNS",
    "RESULT_COLUMNS",
    "TIMING_COLUMNS",
    "V0",
    "BenchConfig",
    "BenchError",
    "compute_chunk",
    "episode_score",
    "episode_spl",
    "finish",
    "run_bench",
    "run_chunk",
    "store_chunk",
    "write_parts",
]

V0 = 0.3  # m/s: reference speed of the optimal time (SPEC section 2's cruise speed)
_METRICS = (
    "time",
    "path_length",
    "path_ratio",
    "min_clearance",
    "mean_clearance",
    "max_deviation",
    "mean_abs_curvature",
    "max_abs_curvature",
    "rms_turn_accel",
    "stops",
    "steps",
)
RESULT_COLUMNS = (
    *("world", "seed", "controller", "outcome", "n_obstacles", *DIFFICULTY_COLUMNS),
    *("straight_line", "shortest_path", "optimal_path", "optimal_time", *_METRICS),
    *("path_ratio_opt", "time_ratio_opt", "spl", "score"),
)
TIMING_COLUMNS = ("world", "controller", "compute_us_per_step")


class BenchError(FuzzynavError, ValueError):
    """A bench configuration or output directory is not usable."""


@dataclass(frozen=True, slots=True)
class BenchConfig:
    """What a bench runs (stored in ``bench.json``).

    Attributes:
        worlds: number of worlds ``N`` (>= 1); seed: their seed (>= 0).
        controllers: registered controller names, in column order.
        obstacles: obstacles per world (``None``: the generator's default).
        chunk_size: worlds per task (also the batch size of the simulation).
        perception: ``oracle`` (batched), ``sonar`` or ``lidar``.
        faults: the sensor faults' canonical text
            (:meth:`fuzzynav.sensors.Faults.describe`), ``"none"`` for none.
        stuck: whether the no-progress rule ends episodes (``--stuck on|off``).
        dynamic: moving obstacles added to each world (``--dynamic K``; docs/dynamic.md).
        motion: their kind (``--motion mixed|linear|waypoints|crowd|social``).
        family: the world family (:mod:`fuzzynav.worlds.families`; ``--family``); stored in
            ``bench.json`` only when not ``circles``, so older benches resume as they were.
        kernels: the backend of the hot loops, ``numpy`` or ``numba`` (``--kernels``,
            :mod:`fuzzynav.kernels`); every task applies it in its worker. Stored in
            ``bench.json`` only when not ``numpy``; ``--resume`` refuses to mix backends.
    """

    worlds: int
    seed: int
    controllers: tuple[str, ...]
    obstacles: int | None = None
    chunk_size: int = 250
    perception: str = "oracle"
    faults: str = "none"
    stuck: bool = True
    dynamic: int = 0
    motion: str = "mixed"
    family: str = "circles"
    kernels: str = "numpy"

    @property
    def chunks(self) -> int:
        return -(-self.worlds // self.chunk_size)

    def chunk_worlds(self, chunk: int) -> range:
        """World indices of ``chunk``."""
        return range(chunk * self.chunk_size, min(self.worlds, (chunk + 1) * self.chunk_size))

    def to_json(self) -> str:
        data = {**asdict(self), "controllers": list(self.controllers)}
        if not self.dynamic:  # a static bench's file (and digest) stays as it was
            del data["dynamic"], data["motion"]
        if self.family == "circles":
            del data["family"]
        if self.kernels == "numpy":
            del data["kernels"]
        return json.dumps(data, indent=2) + "\n"


def command(config: BenchConfig) -> str:
    """The ``fuzzynav bench`` command line that runs ``config`` (without ``--out``)."""
    words = [f"fuzzynav bench --worlds {config.worlds} --seed {config.seed}"]
    words.append(f"--controllers {','.join(config.controllers)}")
    if config.obstacles is not None:
        words.append(f"--obstacles {config.obstacles}")
    if config.family != "circles":
        words.append(f"--family {config.family}")
    if config.perception != "oracle":
        words.append(f"--perception {config.perception}")
    if config.faults != "none":
        words.append(f"--faults {config.faults}")
    if not config.stuck:
        words.append("--stuck off")
    if config.dynamic:
        words.append(f"--dynamic {config.dynamic} --motion {config.motion}")
    if config.kernels != "numpy":
        words.append(f"--kernels {config.kernels}")
    return " ".join(words)


def world_spec(config: BenchConfig) -> Any:
    """The :class:`fuzzynav.worlds.WorldSpec` of the bench (defaults but the obstacle count)."""
    from fuzzynav.worlds import WorldSpec  # noqa: PLC0415 - the generator loads on use

    if config.obstacles is None:
        return WorldSpec()
    return WorldSpec(n_min=config.obstacles, n_max=config.obstacles)


def episode_score(reached: bool, time: float, optimal_time: float) -> float:
    """``success * T_opt / max(T, T_opt)`` (0 for a failure; 1 when ``T_opt = 0``)."""
    return _efficiency(reached, time, optimal_time)


def episode_spl(reached: bool, length: float, optimal_length: float) -> float:
    """``success * L_opt / max(L, L_opt)`` (Anderson et al. 2018; 0 for a failure)."""
    return _efficiency(reached, length, optimal_length)


def _efficiency(reached: bool, actual: float, optimal: float) -> float:
    if not reached:
        return 0.0
    best = max(actual, optimal)
    return 1.0 if best <= 0.0 else optimal / best


def _ratio(actual: float, optimal: float) -> float:
    return actual / optimal if optimal > 0.0 else float("nan")


def _row(config: BenchConfig, world: Any, controller: str, metrics: Any, l_opt: float) -> list[str]:
    d = world.difficulty
    m = metrics.to_dict()
    optimal = l_opt / V0
    reached = m["outcome"] == "reached"
    values: list[object] = [world.index, config.seed, controller, m["outcome"]]
    values += [len(world.scenario.obstacles), d.density, d.narrowest_gap, d.path_ratio]
    values += [d.straight_line, d.shortest_path, l_opt, optimal]
    values += [float(m[k]) if isinstance(m[k], float) else m[k] for k in _METRICS]
    values += [_ratio(m["path_length"], l_opt), _ratio(m["time"], optimal)]
    values.append(episode_spl(reached, m["path_length"], l_opt))
    values.append(episode_score(reached, m["time"], optimal))
    return [format_value(v) for v in values]


_write_atomic = write_atomic  # via a temporary file, fsync and rename (all or nothing)


def _part(out: Path, chunk: int, controller: str, timing: bool = False) -> Path:
    return out / "parts" / f"chunk-{chunk:05d}.{controller}{'.timing' if timing else ''}.csv"


def config_digest(config: BenchConfig) -> str:
    """A short digest of ``config``'s ``bench.json`` text (it ties a part to its bench)."""
    return hashlib.sha256(config.to_json().encode("utf-8")).hexdigest()[:16]


def _seal(text: str, rows: int, digest: str) -> str:
    """``text`` with the trailer ``# rows=N sha256=H config=C`` (see the module docstring)."""
    body = hashlib.sha256(text.encode("utf-8")).hexdigest()
    return f"{text}# rows={rows} sha256={body} config={digest}\n"


def part_problem(path: Path, header: Sequence[str], rows: int, digest: str) -> str | None:
    """Why the part at ``path`` cannot be used (``None``: it is valid).

    Valid means: UTF-8 text, a trailer that gives ``rows`` rows, the SHA-256 of the text
    above it and ``digest``, and that text is ``header`` then exactly ``rows`` lines.
    """
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        return f"unreadable ({exc.strerror})"
    except UnicodeDecodeError:
        return "not UTF-8 text"
    body, _, trailer = text[:-1].rpartition("\n") if text.endswith("\n") else ("", "", "")
    body += "\n"
    fields = dict(f.split("=", 1) for f in trailer[2:].split() if "=" in f)
    if not trailer.startswith("# rows=") or set(fields) != {"rows", "sha256", "config"}:
        return "no trailer (truncated?)"
    if fields["config"] != digest:
        return "written by another bench configuration"
    if hashlib.sha256(body.encode("utf-8")).hexdigest() != fields["sha256"]:
        return "checksum mismatch"
    lines = body.splitlines()
    if fields["rows"] != str(rows) or len(lines) != rows + 1 or lines[0] != ",".join(header):
        return f"expected {rows} rows under the header, got {len(lines) - 1}"
    return None


ChunkResult = dict[str, tuple[list[list[str]], list[list[str]]]]
"""Per controller: ``(result rows, timing rows)`` of one chunk, fields formatted."""


def compute_chunk(
    config: BenchConfig,
    chunk: int,
    controllers: Sequence[str],
    progress: Callable[[int], None] | None = None,
    done: Callable[[str, list[list[str]], list[list[str]]], None] | None = None,
    *,
    bags: Any = None,
) -> ChunkResult:
    """Generate ``chunk``'s worlds and run ``controllers`` on them; their rows (no files).

    This is what a worker runs (in this process, a pool process or a Dask worker): it
    depends only on its arguments. ``progress(k)`` is called as ``k`` episodes end, and
    ``done(name, rows, timing)`` as each controller finishes. ``bags`` (``--bag-dir``: a
    :class:`fuzzynav.ros.bagdir.BagDir`, made by the CLI; this module never imports
    ``fuzzynav.ros``) also writes every episode as a bag ``world-<index>-<controller>``
    (:func:`_simulate_worlds`). It computes with ``config.kernels`` (and restores this
    process's backend afterwards).
    """
    from fuzzynav import kernels  # noqa: PLC0415

    before = kernels.active()
    kernels.use(config.kernels)
    try:
        return _compute_chunk(config, chunk, controllers, progress, done, bags=bags)
    finally:
        kernels.use(before)


def _compute_chunk(
    config: BenchConfig,
    chunk: int,
    controllers: Sequence[str],
    progress: Callable[[int], None] | None,
    done: Callable[[str, list[list[str]], list[list[str]]], None] | None,
    *,
    bags: Any,
) -> ChunkResult:
    from dataclasses import replace  # noqa: PLC0415

    from fuzzynav.controllers.registry import make_controller  # noqa: PLC0415
    from fuzzynav.metrics import compute_metrics  # noqa: PLC0415
    from fuzzynav.worlds import generate_world  # noqa: PLC0415
    from fuzzynav.worlds.difficulty import optimal_path  # noqa: PLC0415
    from fuzzynav.worlds.families import family_generate, family_optimal_path  # noqa: PLC0415

    spec = world_spec(config)
    if config.family == "circles":
        worlds = [generate_world(spec, config.seed, i) for i in config.chunk_worlds(chunk)]
    else:
        indices = config.chunk_worlds(chunk)
        worlds = [family_generate(config.family, spec, config.seed, i) for i in indices]
    if not config.stuck:
        worlds = [replace(w, scenario=replace(w.scenario, stuck_rule=False)) for w in worlds]
    if config.family != "circles":
        l_opt = [family_optimal_path(config.family, w, spec).length for w in worlds]
    else:
        l_opt = [optimal_path(w.scenario).length for w in worlds]  # of the static world
    if config.dynamic:
        from fuzzynav.worlds.moving import add_moving_obstacles  # noqa: PLC0415

        worlds = [add_moving_obstacles(w, spec, config.dynamic, config.motion) for w in worlds]
    result: ChunkResult = {}
    for name in controllers:
        trajectories = _simulate_worlds(
            config, worlds, make_controller(name), progress, bags=bags, name=name
        )
        rows, timing = [], []
        for world, trajectory, length in zip(worlds, trajectories, l_opt, strict=True):
            metrics = compute_metrics(trajectory, world.scenario)
            rows.append(_row(config, world, name, metrics, length))
            timing.append([str(world.index), name, format_value(metrics.compute_us_per_step)])
        result[name] = (rows, timing)
        if done is not None:
            done(name, rows, timing)
    return result


def write_parts(
    config: BenchConfig, out: Path, chunk: int, name: str, rows: list[list[str]], *, timing: Any
) -> None:
    """Write one (chunk, controller)'s parts, sealed; the results part last (it marks done)."""
    digest = config_digest(config)
    timing_text = _seal(csv_text(TIMING_COLUMNS, timing), len(timing), digest)
    _write_atomic(_part(out, chunk, name, timing=True), timing_text)
    _write_atomic(_part(out, chunk, name), _seal(csv_text(RESULT_COLUMNS, rows), len(rows), digest))


def store_chunk(task: tuple[Any, ...], result: ChunkResult, out: Path) -> None:
    """Write the parts of ``result``, what ``compute_chunk(*task)`` returned, into ``out``."""
    config, chunk = task[0], task[1]
    for name, (rows, timing) in result.items():
        write_parts(config, out, chunk, name, rows, timing=timing)


def run_chunk(
    config: BenchConfig,
    chunk: int,
    controllers: Sequence[str],
    out: Path,
    progress: Callable[[int], None] | None = None,
    *,
    bags: Any = None,
) -> int:
    """:func:`compute_chunk`, writing each controller's parts as it finishes.

    Returns the number of episodes run. ``progress(k)`` is called as ``k`` episodes end.
    """

    def done(name: str, rows: list[list[str]], timing: list[list[str]]) -> None:
        write_parts(config, out, chunk, name, rows, timing=timing)

    compute_chunk(config, chunk, controllers, progress, done, bags=bags)
    return len(config.chunk_worlds(chunk)) * len(controllers)


def _simulate_worlds(
    config: BenchConfig,
    worlds: Sequence[Any],
    controller: Any,
    progress: Callable[[int], None] | None,
    *,
    bags: Any = None,
    name: str = "",
) -> list[Any]:
    """One controller's trajectories on ``worlds``, batched (:func:`simulate_batch`).

    With a sensor, world ``i`` draws from its own ``rng = default_rng([seed, i])`` (the
    same draws for every controller: common random numbers), as if simulated alone.
    With ``bags`` each episode is also written as a bag; a sensor run then goes in
    batches of :data:`BAG_BATCH` worlds, so that the recorded scans stay small in memory
    (an episode's trajectory does not depend on its batch).
    """
    if bags is None:
        return _simulate_batch(config, worlds, controller, progress)
    step = len(worlds) if config.perception == "oracle" else BAG_BATCH
    trajectories: list[Any] = []
    for first in range(0, len(worlds), step):
        part = worlds[first : first + step]
        scans = bags.batch_scans(len(part))
        done = _simulate_batch(config, part, controller, progress, scans)
        for j, (world, trajectory) in enumerate(zip(part, done, strict=True)):
            bags.write_batched(
                f"world-{world.index:05d}-{name}",
                trajectory,
                world.scenario,
                scans.of(j),
                world=world.index,
                seed=config.seed,
                perception=config.perception,
                faults=config.faults,
            )
        trajectories.extend(done)
    return trajectories


#: Worlds per batch of a sensor bench that writes bags (``--bag-dir``): their scans are
#: held until the batch ends (about 12 kB per step and world with lidar).
BAG_BATCH = 16


def _simulate_batch(
    config: BenchConfig,
    worlds: Sequence[Any],
    controller: Any,
    progress: Callable[[int], None] | None,
    observed: Any = None,
) -> list[Any]:
    import numpy as np  # noqa: PLC0415

    from fuzzynav.sim.batch import simulate_batch  # noqa: PLC0415

    scenarios = [w.scenario for w in worlds]
    if config.perception == "oracle":
        return simulate_batch(scenarios, controller, progress=progress, observed=observed)
    from fuzzynav.sensors import make_perception  # noqa: PLC0415

    perception = make_perception(config.perception, faults=config.faults)
    rngs = [np.random.default_rng([config.seed, world.index]) for world in worlds]
    # Batched (each episode on its own stream): the same trajectories as simulate(rng=...).
    return simulate_batch(
        scenarios,
        controller,
        progress=progress,
        perception=perception,
        rngs=rngs,
        observed=observed,
    )


def _prepare(
    config: BenchConfig, out: Path, resume: bool, log: Callable[[str], None]
) -> list[tuple[int, list[str]]]:
    """Check or write ``bench.json``; the (chunk, controllers) still to run."""
    state = out / "bench.json"
    if out.exists() and not out.is_dir():
        raise BenchError(f"--out {out}: expected a directory, got a file")
    rewrite = False
    if state.exists():
        if not resume:
            raise BenchError(
                f"--out {out}: holds a bench already; pass --resume to finish it, or choose "
                "another --out"
            )
        stored: Any = None
        try:
            stored = json.loads(state.read_bytes().decode("utf-8"))
            problem = None if isinstance(stored, dict) else f"a JSON {type(stored).__name__}"
        except OSError as exc:
            problem = f"unreadable ({exc.strerror})"
        except UnicodeDecodeError:
            problem = "not UTF-8 text"
        except ValueError as exc:
            problem = f"invalid JSON ({exc})"
        if problem is not None:
            log(
                f"fuzzynav bench: --resume: {state}: expected a JSON object (the bench "
                f"configuration), got {problem}; writing it again (parts of another "
                "configuration will be redone)"
            )
            stored, rewrite = json.loads(config.to_json()), True
        mine = json.loads(config.to_json())
        # A bench.json written before a key existed holds that key's default.
        defaults = {
            "perception": "oracle",
            "faults": "none",
            "stuck": True,
            "dynamic": 0,
            "motion": "mixed",
            "family": "circles",
            "kernels": "numpy",
        }
        # A key left out of one file (its default) is compared too: numba never resumes numpy.
        for key in [*mine, *(k for k in defaults if k not in mine)]:
            value = mine.get(key, defaults.get(key))
            theirs = stored.get(key, defaults.get(key))
            if theirs != value:
                raise BenchError(
                    f"--resume: {state}: expected {key} = {theirs!r} (the stored "
                    f"bench), got {value!r}"
                )
    prepare_out_dir(out)
    prepare_out_dir(out / "parts")
    if rewrite or not state.exists():
        _write_atomic(state, config.to_json())
    for stale in (out / "parts").glob("*.tmp"):
        stale.unlink()
    digest = config_digest(config)
    todo = []
    for chunk in range(config.chunks):
        n = len(config.chunk_worlds(chunk))
        names = []
        for c in config.controllers:
            result, timing = _part(out, chunk, c), _part(out, chunk, c, timing=True)
            if not result.exists():
                names.append(c)  # never finished (an interrupted run): redone, nothing to say
                continue
            for part, header in ((result, RESULT_COLUMNS), (timing, TIMING_COLUMNS)):
                problem = part_problem(part, header, n, digest) if part.exists() else "missing"
                if problem is not None:
                    log(f"fuzzynav bench: --resume: {part}: {problem}; redoing it")
                    names.append(c)
                    break
        if names:
            todo.append((chunk, names))
    return todo


def run_bench(
    config: BenchConfig,
    out: str | Path,
    *,
    jobs: int = 1,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    max_tasks: int | None = None,
    plots: bool = True,
    scheduler: str | None = None,
    log: Callable[[str], None] | None = None,
    bags: Any = None,
) -> bool:
    """Run (or finish, with ``resume``) the bench ``config`` into ``out``.

    Args:
        config: what to run (controller names are checked against the registry).
        out: output directory (created).
        jobs: worker processes (1: in this process).
        resume: finish the bench stored in ``out`` (same configuration) instead of
            refusing a directory that holds one.
        progress: ``progress(done, total)`` in episodes, called as episodes end.
        max_tasks: stop after this many tasks (a deliberate partial run).
        plots: draw the plots (matplotlib) after the summary.
        scheduler: run the tasks on Dask (``"local:N"`` or ``"tcp://HOST:PORT"``, see
            :mod:`fuzzynav.distributed`; needs the ``dask`` extra) instead of ``jobs``.
        log: where the lines about redone parts go (default: stderr).
        bags: also write every episode run now as a ROS 2 bag (``--bag-dir``: a
            :class:`fuzzynav.ros.bagdir.BagDir`, made by the CLI), in its worker; not
            with ``scheduler`` (a Dask worker may not see this machine's directory).

    Returns:
        True when the bench is complete (results and summary written).

    Raises:
        BenchError: a bad configuration, or a directory that holds another bench.
    """
    out = Path(out)
    _check_config(config)
    if bags is not None and scheduler is not None:
        raise BenchError(
            "--bag-dir: expected local workers (--jobs), got --scheduler: a Dask worker "
            "may not see this machine's directory"
        )
    todo = _prepare(config, out, resume, log or _stderr)
    total = config.worlds * len(config.controllers)
    done = total - sum(len(config.chunk_worlds(c)) * len(n) for c, n in todo)
    if progress is not None:
        progress(done, total)
    tasks = todo if max_tasks is None else todo[:max_tasks]

    def advance(k: int) -> None:
        nonlocal done
        done += k
        if progress is not None:
            progress(done, total)

    if scheduler is not None:
        from fuzzynav.distributed import run_tasks  # noqa: PLC0415 - the dask extra

        def store(task: tuple[Any, ...], result: ChunkResult) -> None:
            store_chunk(task, result, out)
            advance(len(config.chunk_worlds(task[1])) * len(result))

        run_tasks(scheduler, compute_chunk, [(config, c, n) for c, n in tasks], store)
    elif jobs <= 1 or len(tasks) <= 1:
        for chunk, names in tasks:
            run_chunk(config, chunk, names, out, advance, bags=bags)
    else:
        _run_pool(config, tasks, out, jobs, advance, bags=bags)
    if len(tasks) < len(todo):
        return False
    finish(config, out, plots=plots)
    return True


def _run_pool(
    config: BenchConfig,
    tasks: Sequence[tuple[int, list[str]]],
    out: Path,
    jobs: int,
    advance: Callable[[int], None],
    *,
    bags: Any = None,
) -> None:
    """Run the tasks in ``jobs`` processes; episodes ended are reported through a queue.

    The workers ignore SIGINT: on Ctrl-C the parent terminates them (a part being written
    is left as a ``.tmp`` file, removed by the next ``--resume``) and re-raises.
    """
    import multiprocessing as mp  # noqa: PLC0415
    import os  # noqa: PLC0415
    from multiprocessing.managers import SyncManager  # noqa: PLC0415

    from fuzzynav import kernels  # noqa: PLC0415

    # A worker started by spawn or forkserver reads the backend from its environment; the
    # initializer applies it (each task applies config.kernels again, see compute_chunk).
    previous = os.environ.get(kernels.ENV)
    os.environ[kernels.ENV] = config.kernels
    manager = SyncManager()
    manager.start(_ignore_interrupt)
    try:
        queue = manager.Queue()
        pool = mp.get_context().Pool(
            min(jobs, len(tasks)), initializer=_init_worker, initargs=(config.kernels,)
        )
        try:
            pending = [pool.apply_async(_task, (config, c, n, out, queue, bags)) for c, n in tasks]
            pool.close()
            while pending:
                pending[0].wait(0.2)
                while not queue.empty():
                    advance(queue.get())
                for result in [r for r in pending if r.ready()]:
                    result.get()  # re-raises a worker's error here
                    pending.remove(result)
            pool.join()
        except BaseException:
            pool.terminate()
            pool.join()
            raise
    finally:
        manager.shutdown()
        if previous is None:
            del os.environ[kernels.ENV]
        else:
            os.environ[kernels.ENV] = previous


def _stderr(line: str) -> None:
    print(line, file=sys.stderr)


def _ignore_interrupt() -> None:
    import signal  # noqa: PLC0415

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _init_worker(backend: str) -> None:
    """A pool worker: ignore SIGINT (the parent handles it) and compute with ``backend``."""
    from fuzzynav import kernels  # noqa: PLC0415

    _ignore_interrupt()
    kernels.use(backend)


def _task(  # noqa: PLR0917 - a pool task's arguments, positional
    config: BenchConfig, chunk: int, names: list[str], out: Path, queue: Any, bags: Any
) -> int:
    return run_chunk(config, chunk, names, out, queue.put, bags=bags)


def _check_config(config: BenchConfig) -> None:
    from fuzzynav.controllers.registry import make_controller  # noqa: PLC0415

    for key, value, least in (
        ("worlds", config.worlds, 1),
        ("seed", config.seed, 0),
        ("chunk_size", config.chunk_size, 1),
    ):
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise BenchError(f"bench: {key}: expected an integer >= {least}, got {value!r}")
    if not config.controllers or len(set(config.controllers)) != len(config.controllers):
        raise BenchError(
            f"bench: controllers: expected distinct names, got {list(config.controllers)!r}"
        )
    for name in config.controllers:
        make_controller(name)  # raises UnknownControllerError with "did you mean"
    world_spec(config)  # raises WorldGenerationError for a bad obstacle count
    from fuzzynav.sensors import make_perception  # noqa: PLC0415

    make_perception(config.perception, faults=config.faults)  # did-you-mean, bad faults
    from fuzzynav.worlds.moving import MOTIONS  # noqa: PLC0415

    if (
        isinstance(config.dynamic, bool)
        or not isinstance(config.dynamic, int)
        or config.dynamic < 0
    ):
        raise BenchError(f"bench: dynamic: expected an integer >= 0, got {config.dynamic!r}")
    if config.motion not in MOTIONS:
        raise BenchError(
            f"bench: motion: expected one of: {', '.join(MOTIONS)}, got {config.motion!r}"
        )
    from fuzzynav import kernels  # noqa: PLC0415

    before = kernels.active()
    kernels.use(config.kernels)  # an unknown backend, numba missing: one line, here
    kernels.use(before)


def finish(config: BenchConfig, out: Path, *, plots: bool = True) -> None:
    """Assemble ``results.csv`` and ``timing.csv`` from the parts; write the summary."""
    order = {name: i for i, name in enumerate(config.controllers)}
    for timing, name, header in (
        (True, "timing.csv", TIMING_COLUMNS),
        (False, "results.csv", RESULT_COLUMNS),
    ):
        rows: list[list[str]] = []
        for chunk in range(config.chunks):
            for controller in config.controllers:
                lines = _part(out, chunk, controller, timing).read_text(encoding="utf-8")
                rows += [line.split(",") for line in lines.splitlines()[1:-1]]  # no trailer
        rows.sort(key=lambda r: (int(r[0]), order[r[header.index("controller")]]))
        _write_atomic(out / name, csv_text(header, rows))
    results = read_results(out / "results.csv")
    summary = summarize(results, config.controllers)
    _write_atomic(out / "summary.csv", summary_csv(summary))
    _write_atomic(out / "summary.md", summary_markdown(summary, config.worlds, command(config)))
    if plots:
        from fuzzynav.viz.bench_plots import save_success_plots  # noqa: PLC0415

        save_success_plots(results, config.controllers, out)
