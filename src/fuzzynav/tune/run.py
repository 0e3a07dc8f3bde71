"""The CMA-ES loop of ``fuzzynav tune``: resumable, byte-identical for a seed and a budget.

Each generation asks CMA-ES (the ``cma`` package, Hansen) for ``popsize`` candidates ``z``,
maps them to FLL systems (:class:`~fuzzynav.tune.space.SearchSpace`), evaluates them all on
the same training worlds (:func:`~fuzzynav.tune.objective.evaluate`), and tells CMA-ES
``-value`` (it minimises). After every generation the directory holds:

* ``tune.json``: the configuration (a resume must match it, except ``generations`` and
  ``references``: the search depends on neither, so ``--resume --generations G`` extends or
  ends a run at ``G`` generations with the bytes of a run started with ``G``, and
  ``--reference`` changes only the held-out report);
* ``history.csv``: one row per candidate evaluated so far (generation, candidate, the
  objective, its parts, ``z``);
* ``state.pickle``: CMA-ES's state and its random generator, written after
  ``history.csv``; a resume continues from it and drops history rows past it.

Both are written to a temporary name, fsynced and renamed, so an interruption at any point
leaves a consistent pair. The normal draws come from a
:class:`numpy.random.Generator` seeded with ``seed`` and pickled with the strategy, not from
numpy's global generator, so a resumed run draws exactly what an uninterrupted one draws.

Candidates of a generation are evaluated in ``jobs`` worker processes (each builds the
training worlds once), or as tasks on a Dask ``scheduler`` (:mod:`fuzzynav.distributed`:
``local:N`` or ``tcp://HOST:PORT``; a worker builds the worlds at its first task). Results
come back to this process in the order of the candidates, which alone writes the files, so
the bytes depend neither on ``jobs`` nor on the scheduler.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import os
import pickle
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fuzzynav.errors import FuzzynavError, InputValueError
from fuzzynav.outdir import prepare_out_dir, write_atomic
from fuzzynav.tune.objective import OBJECTIVES, Evaluation, evaluate, make_worlds
from fuzzynav.tune.space import SearchSpace

__all__ = [
    "HISTORY_COLUMNS",
    "TuneConfig",
    "TuneError",
    "evaluate_on_scheduler",
    "run_tune",
    "space_for",
]

HISTORY_COLUMNS = (
    "generation",
    "candidate",
    "value",
    "spl",
    "success",
    "collision",
    "stuck",
    "timeout",
)


class TuneError(FuzzynavError, ValueError):
    """A tuning configuration or output directory is not usable."""


@dataclass(frozen=True, slots=True)
class TuneConfig:
    """What ``fuzzynav tune`` runs (stored in ``tune.json``).

    Attributes:
        train_seed, train_worlds: the training worlds (worlds ``0..train_worlds-1`` of
            ``train_seed``); test_seed, test_worlds: the held-out worlds (used only after
            the search, never by it).
        generations, popsize: the budget (``generations * popsize`` evaluations).
        sigma0: CMA-ES's initial step size in ``z`` (the map's log-gap coordinates).
        seed: CMA-ES's random seed.
        objective, collision_weight: see :mod:`fuzzynav.tune.objective`.
        speed_law: the fuzzy controller's speed law (``slow`` or ``pause``), held fixed.
        symmetric: tune mirror-symmetric variables on their positive half.
        obstacles: obstacles per world (None: the generator's default).
        references: other controllers run on the held-out worlds for the report.
    """

    train_seed: int = 1000
    train_worlds: int = 200
    test_seed: int = 0
    test_worlds: int = 1000
    generations: int = 30
    popsize: int = 10
    sigma0: float = 0.5
    seed: int = 1
    objective: str = "spl"
    collision_weight: float = 1.0
    speed_law: str = "slow"
    symmetric: bool = True
    obstacles: int | None = None
    references: tuple[str, ...] = ("spf", "apf")

    def __post_init__(self) -> None:
        counts = ("train_worlds", "test_worlds", "generations", "popsize")
        for name in counts:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise TuneError(
                    f"tune: --{name.replace('_', '-')}: expected an integer >= 1, got {value!r}"
                )
        if self.popsize < 2:
            raise TuneError(f"tune: --popsize: expected an integer >= 2, got {self.popsize}")
        for name in ("train_seed", "test_seed", "seed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise TuneError(
                    f"tune: --{name.replace('_', '-')}: expected an integer >= 0, got {value!r}"
                )
        if self.train_seed == self.test_seed:
            raise TuneError(
                f"tune: --train-seed and --test-seed are both {self.train_seed}: the held-out "
                "worlds must not be the training worlds"
            )
        if not (self.sigma0 > 0.0 and np.isfinite(self.sigma0)):
            raise TuneError(f"tune: --sigma0: expected a finite number > 0, got {self.sigma0!r}")
        if self.objective not in OBJECTIVES:
            raise TuneError(
                f"tune: --objective: expected one of {', '.join(OBJECTIVES)}, "
                f"got {self.objective!r}"
            )
        if not (self.collision_weight >= 0.0 and np.isfinite(self.collision_weight)):
            raise TuneError(
                "tune: --collision-weight: expected a finite number >= 0, "
                f"got {self.collision_weight!r}"
            )
        if self.speed_law not in ("slow", "pause"):
            raise TuneError(f"tune: --speed-law: expected slow or pause, got {self.speed_law!r}")

    @property
    def params(self) -> dict[str, object]:
        """The fuzzy controller's fixed parameters."""
        return {"speed_law": self.speed_law}

    def to_json(self) -> str:
        data = {**asdict(self), "references": list(self.references)}
        return json.dumps(data, indent=2, sort_keys=True) + "\n"


def space_for(config: TuneConfig) -> SearchSpace:
    """The search space over the packaged systems of the paper's fuzzy controller."""
    from fuzzynav.fuzzy.systems import system_text  # noqa: PLC0415

    texts = (system_text("go_to_target")[0], system_text("avoid_obstacle")[0])
    return SearchSpace(texts, symmetric=config.symmetric)


class _Randn:
    """CMA-ES's normal draws from a seeded Generator (picklable with the strategy)."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


def _strategy(config: TuneConfig, space: SearchSpace) -> Any:
    try:
        import cma  # noqa: PLC0415
    except ImportError:
        raise TuneError(
            "tune: needs the optional package cma: pip install 'fuzzynav[tune]'"
        ) from None
    options = {
        "popsize": config.popsize,
        "seed": config.seed + 1,  # cma reads 0 as "from the clock"; draws come from randn
        "randn": _Randn(config.seed),
        "verbose": -9,
        "verb_log": 0,
        "verb_disp": 0,
        "tolfun": 0.0,
        "tolfunhist": 0.0,
        "tolflatfitness": 10**9,
        "tolx": 0.0,
        "tolstagnation": 10**9,
        "maxiter": 10**9,
    }
    return cma.CMAEvolutionStrategy(space.start(), config.sigma0, options)


# Worker-process state: the training worlds of the last configuration, built once per
# process (by the pool's initializer, or at a Dask worker's first task), keyed by what they
# depend on so that a worker serving another run builds its own.
_WORLDS: dict[tuple[int, int, int | None], list[Any]] = {}


def _worlds(config: TuneConfig) -> list[Any]:
    key = (config.train_seed, config.train_worlds, config.obstacles)
    if key not in _WORLDS:
        _WORLDS.clear()
        _WORLDS[key] = make_worlds(*key)
    return _WORLDS[key]


def _init_worker(config_json: str) -> None:
    _worlds(_from_json(config_json))


def _evaluate_task(config_json: str, systems: tuple[str, ...]) -> Evaluation:
    config = _from_json(config_json)
    return evaluate(
        systems,
        _worlds(config),
        objective=config.objective,
        collision_weight=config.collision_weight,
        params=config.params,
    )


def _evaluate_at(k: int, config_json: str, systems: tuple[str, ...]) -> Evaluation:
    """:func:`_evaluate_task` of candidate ``k`` (a Dask task; ``k`` orders the results)."""
    return _evaluate_task(config_json, systems)


def evaluate_on_scheduler(
    scheduler: str, config_json: str, systems: Sequence[tuple[str, ...]]
) -> list[Evaluation]:
    """Every candidate of ``systems`` as a task on the Dask ``scheduler``, in order."""
    from fuzzynav.distributed import run_tasks  # noqa: PLC0415

    results: dict[int, Evaluation] = {}

    def store(task: tuple[Any, ...], result: Evaluation) -> None:
        results[task[0]] = result

    tasks = [(k, config_json, s) for k, s in enumerate(systems)]
    run_tasks(scheduler, _evaluate_at, tasks, store)
    return [results[k] for k in range(len(systems))]


def _from_json(text: str) -> TuneConfig:
    data = json.loads(text)
    data["references"] = tuple(data["references"])
    return TuneConfig(**data)


def _row(generation: int, k: int, e: Evaluation, z: Sequence[float]) -> str:
    values = [generation, k, e.value, e.spl, e.rate("reached"), e.rate("collision")]
    values += [e.rate("stuck"), e.rate("timeout"), *z]
    return ",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in values) + "\n"


def _header(space: SearchSpace) -> str:
    return ",".join((*HISTORY_COLUMNS, *(f"z{i}" for i in range(space.size)))) + "\n"


def _load(out: Path, config: TuneConfig, resume: bool) -> tuple[Any, int, list[str]] | None:
    """``(strategy, generations done, history rows)`` of a run to resume, or None."""
    state = out / "tune.json"
    if not state.exists():
        return None
    if not resume:
        raise TuneError(
            f"--out {out}: holds a tuning run already; pass --resume to finish it, or "
            "choose another --out"
        )
    try:
        stored = _from_json(state.read_text(encoding="utf-8"))
    except (OSError, ValueError, TypeError, KeyError) as exc:
        raise TuneError(f"{state}: expected a tuning configuration, got {exc}") from None
    if replace(stored, generations=config.generations, references=config.references) != config:
        mine, theirs = asdict(config), asdict(stored)
        key = next(k for k in mine if mine[k] != theirs[k])
        raise TuneError(
            f"--resume: {state}: expected {key} = {theirs[key]!r} (the stored run), got "
            f"{mine[key]!r}"
        )
    pickled = out / "state.pickle"
    if not pickled.exists():
        return None
    try:
        strategy, done = pickle.loads(pickled.read_bytes())
    except Exception as exc:
        raise TuneError(
            f"{pickled}: expected a saved CMA-ES state, got {type(exc).__name__}"
        ) from None
    if done > config.generations:
        raise TuneError(
            f"--resume: --generations {config.generations}: the run in {out} has {done} "
            "generations done already; give at least that many"
        )
    lines = (out / "history.csv").read_text(encoding="utf-8").splitlines(keepends=True)[1:]
    rows = [r for r in lines if int(r.split(",", 1)[0]) < done]
    return strategy, done, rows


def run_tune(
    config: TuneConfig,
    out: str | Path,
    *,
    jobs: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int, int, float], None] | None = None,
    max_generations: int | None = None,
) -> bool:
    """Run (or resume) the search into ``out``; True when all generations are done.

    Candidates run in ``jobs`` processes, or on the Dask ``scheduler`` when given (then
    ``jobs`` is not used). ``progress(generation, generations, best value so far)`` is
    called after each generation. ``max_generations`` stops early (a deliberate partial
    run, for tests).
    """
    out = Path(out)
    space = space_for(config)
    loaded = _load(out, config, resume)
    prepare_out_dir(out)
    write_atomic(out / "tune.json", config.to_json().encode())  # a resume may change G
    rows: list[str]
    if loaded is None:
        strategy, done, rows = _strategy(config, space), 0, []
    else:
        strategy, done, rows = loaded
    header = _header(space)
    config_json = config.to_json()
    stop = (
        config.generations
        if max_generations is None
        else min(config.generations, done + max_generations)
    )
    executor: cf.Executor | None = None
    if scheduler is None and jobs > 1:
        executor = cf.ProcessPoolExecutor(
            max_workers=min(jobs, config.popsize, os.cpu_count() or 1),
            initializer=_init_worker,
            initargs=(config_json,),
        )
    elif scheduler is None:
        _init_worker(config_json)
    try:
        for generation in range(done, stop):
            candidates = strategy.ask()
            systems = [space.systems(np.asarray(z)) for z in candidates]
            if scheduler is not None:
                results = evaluate_on_scheduler(scheduler, config_json, systems)
            elif executor is None:
                results = [_evaluate_task(config_json, s) for s in systems]
            else:
                results = list(executor.map(_evaluate_task, [config_json] * len(systems), systems))
            strategy.tell(candidates, [-r.value for r in results])
            rows += [
                _row(generation, k, r, z)
                for k, (r, z) in enumerate(zip(results, candidates, strict=True))
            ]
            write_atomic(out / "history.csv", (header + "".join(rows)).encode())
            write_atomic(out / "state.pickle", pickle.dumps((strategy, generation + 1)))
            if progress is not None:
                progress(
                    generation + 1, config.generations, max(float(r.split(",")[2]) for r in rows)
                )
    finally:
        if executor is not None:
            executor.shutdown(cancel_futures=True)
    return stop == config.generations


def best_candidate(out: Path, space: SearchSpace) -> tuple[int, int, float, np.ndarray]:
    """``(generation, candidate, value, z)`` of the best row of ``history.csv``.

    Ties go to the earliest row (so the bytes do not depend on anything but the history).
    """
    lines = (out / "history.csv").read_text(encoding="utf-8").splitlines()[1:]
    if not lines:
        raise InputValueError(f"{out / 'history.csv'}: expected at least one candidate")
    best: tuple[int, int, float, np.ndarray] | None = None
    for line in lines:
        cells = line.split(",")
        value = float(cells[2])
        if best is None or value > best[2]:
            z = np.array([float(c) for c in cells[len(HISTORY_COLUMNS) :]])
            best = (int(cells[0]), int(cells[1]), value, z)
    assert best is not None
    if best[3].shape != (space.size,):
        raise InputValueError(f"{out / 'history.csv'}: expected {space.size} z columns")
    return best
