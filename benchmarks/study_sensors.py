"""Success rate against lidar noise and drop-outs, for fuzzy, spf and vfh (issue 6).

Run::

    .venv/bin/python benchmarks/study_sensors.py [--worlds N] [--jobs J] [--scheduler ADDR]
        [--kernels numpy|numba]

Each condition is a ``fuzzynav bench`` (:mod:`fuzzynav.experiments.bench`) on the worlds
``0..N-1`` of seed 0 with ``--perception lidar --faults noise=SIGMA,dropout=P``: extra
Gaussian range noise ``SIGMA`` [m] (on top of the lidar's own 0.01 m) with no drop-out,
and drop-out probability ``P`` with no extra noise. The lidar noise of world ``i`` comes
from ``np.random.default_rng([0, i])`` in every condition and for every controller (common
random numbers: the controllers are compared on the same draws). All (condition, chunk)
tasks share one process pool (``--jobs``, every core by default). Success = ``reached``;
intervals are 95 % Wilson score intervals
(:func:`fuzzynav.experiments.bench_summary.wilson_interval`).

``--kernels numba`` (the extra ``fuzzynav[fast]``) runs every task with the compiled twins
of :mod:`fuzzynav.fast` (:func:`fuzzynav.kernels.use` in each worker): the same
``results.csv`` as numpy, bit for bit (``tests/fast``), faster.

Writes ``benchmarks/results/sensors.md`` (the table, the command, the wall time) and
``benchmarks/results/sensors.png`` (success against noise and against drop-out, one line
per controller, Wilson error bars).

Cost: sensor episodes are batched (``simulate_batch`` with each world's own generator, the
same trajectories as alone); the 5 conditions x 3 controllers x 500 worlds (7,500
episodes) took 31 minutes on 2 cores when every episode was simulated on its own (SPEC
version 1); the default ``--worlds`` (``DEFAULT_WORLDS``) is kept small for a quick look.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import functools
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from fuzzynav import kernels
from fuzzynav.experiments.bench import (
    BenchConfig,
    compute_chunk,
    finish,
    run_bench,
    run_chunk,
    store_chunk,
)
from fuzzynav.experiments.bench_summary import wilson_interval

CONTROLLERS = ("fuzzy", "spf", "vfh")
NOISES = (0.0, 0.05, 0.1)  # [m] extra range noise (standard deviation)
DROPOUTS = (0.2, 0.4)  # probability that a beam returns nothing (0 is the noise-0 run)
DEFAULT_WORLDS = 80  # 5 conditions x 3 controllers x 80 worlds: about 5 min on 2 idle cores
SEED = 0
RESULTS = Path(__file__).resolve().parent / "results"


def conditions() -> list[tuple[float, float]]:
    """``(noise [m], dropout)`` pairs: the noise sweep, then the drop-out sweep."""
    return [(s, 0.0) for s in NOISES] + [(0.0, p) for p in DROPOUTS]


def faults_text(noise: float, dropout: float) -> str:
    parts = [f"dropout={dropout:g}"] if dropout else []
    parts += [f"noise={noise:g}"] if noise else []
    return ",".join(parts) or "none"


def run_chunk_with(backend: str, *args: object) -> None:
    """:func:`run_chunk` computed with the kernels ``backend`` (in a worker)."""
    kernels.use(backend)
    run_chunk(*args)  # type: ignore[arg-type]


def compute_chunk_with(backend: str, *args: object) -> dict:
    """:func:`compute_chunk` computed with the kernels ``backend`` (on a Dask worker)."""
    kernels.use(backend)
    return compute_chunk(*args)  # type: ignore[arg-type]


def run_study(
    worlds: int, jobs: int, work: Path, scheduler: str | None = None, backend: str = "numpy"
) -> dict[tuple[float, float], Path]:
    """Run every condition's bench into ``work``; the output directory per condition.

    With ``scheduler`` (``local:N`` or ``tcp://HOST:PORT``) the tasks run on Dask and their
    rows are written here (:func:`fuzzynav.distributed.run_tasks`), else in a local pool.
    """
    # Few large chunks: a batch steps until its longest episode ends, so every step's fixed
    # cost is paid once per chunk; 15 (condition, controller) tasks per chunk already keep
    # the workers busy (at least two tasks per worker).
    per_condition = max(1, -(-2 * jobs // (len(conditions()) * len(CONTROLLERS))))
    chunk = max(1, -(-worlds // per_condition))
    configs = {}
    for noise, dropout in conditions():
        config = BenchConfig(
            worlds, SEED, CONTROLLERS, chunk_size=chunk, perception="lidar",
            faults=faults_text(noise, dropout),
        )  # fmt: skip
        out = work / f"noise{noise:g}-dropout{dropout:g}"
        run_bench(config, out, max_tasks=0)  # writes bench.json, runs nothing
        configs[(noise, dropout)] = (config, out)
    tasks = [
        (config, c, name, out)
        for config, out in configs.values()
        for c in range(config.chunks)
        for name in CONTROLLERS
    ]
    done, total, tic = 0, len(tasks), time.perf_counter()
    if scheduler is not None:
        from fuzzynav.distributed import run_tasks

        where = {(cfg, c, name): out for cfg, c, name, out in tasks}

        def store(task: tuple, result: dict) -> None:
            nonlocal done
            store_chunk(task, result, where[task])
            done += 1
            print(
                f"\r{done}/{total} tasks, {time.perf_counter() - tic:.0f} s",
                end="",
                file=sys.stderr,
            )

        run_tasks(
            scheduler,
            functools.partial(compute_chunk_with, backend),
            [(cfg, c, [name]) for cfg, c, name, _ in tasks],
            store,
        )
        tasks = []
    with cf.ProcessPoolExecutor(jobs) as pool:
        futures = [
            pool.submit(run_chunk_with, backend, cfg, c, [name], out) for cfg, c, name, out in tasks
        ]
        for future in cf.as_completed(futures):
            future.result()
            done += 1
            elapsed = time.perf_counter() - tic
            print(f"\r{done}/{total} tasks, {elapsed:.0f} s", end="", file=sys.stderr)
    print(file=sys.stderr)
    for config, out in configs.values():
        finish(config, out, plots=False)
    return {key: out for key, (_, out) in configs.items()}


def success_table(
    dirs: dict[tuple[float, float], Path],
) -> dict[tuple[float, float, str], tuple[int, int]]:
    """``(reached, episodes)`` per (noise, dropout, controller)."""
    table = {}
    for (noise, dropout), out in dirs.items():
        with (out / "results.csv").open(newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
        for name in CONTROLLERS:
            mine = [r for r in rows if r["controller"] == name]
            table[(noise, dropout, name)] = (
                sum(r["outcome"] == "reached" for r in mine),
                len(mine),
            )
    return table


def markdown(table: dict[tuple[float, float, str], tuple[int, int]], worlds: int, jobs: int,
             seconds: float, cpu_seconds: float, *, backend: str = "numpy") -> str:  # fmt: skip
    """The results table as Markdown (``seconds`` wall, ``cpu_seconds`` in the workers)."""
    episodes = len(conditions()) * len(CONTROLLERS) * worlds
    lines = [
        "# Success rate against lidar noise and drop-outs",
        "",
        f"`.venv/bin/python benchmarks/study_sensors.py --worlds {worlds} --jobs {jobs}"
        f"{' --kernels ' + backend if backend != 'numpy' else ''}`: "
        f"worlds 0-{worlds - 1} of seed {SEED} (`fuzzynav bench --worlds {worlds} --seed "
        f"{SEED} --controllers {','.join(CONTROLLERS)} --perception lidar --faults ...`), "
        f"{len(conditions())} conditions x {len(CONTROLLERS)} controllers = "
        f"{episodes} episodes in {seconds / 60:.1f} min "
        f"on {jobs} processes ({os.cpu_count()} cores; the workers used "
        f"{cpu_seconds / 60:.1f} CPU-minutes, {cpu_seconds / episodes:.2f} s "
        f"per episode: {cpu_seconds / 60 / jobs:.1f} min of wall time on {jobs} idle cores).",
        "",
        "Success (`reached`) in % with the 95 % Wilson interval. *noise*: extra Gaussian "
        "range noise (standard deviation, on top of the lidar's own 0.01 m); *drop-out*: "
        "probability that a beam returns nothing. The same draws for every controller on a "
        "world (common random numbers).",
        "",
        "| noise [m] | drop-out | " + " | ".join(CONTROLLERS) + " |",
        "|---:|---:|" + "---:|" * len(CONTROLLERS),
    ]
    for noise, dropout in conditions():
        cells = []
        for name in CONTROLLERS:
            k, n = table[(noise, dropout, name)]
            low, high = wilson_interval(k, n)
            cells.append(f"{100 * k / n:.0f} [{100 * low:.0f}, {100 * high:.0f}]")
        lines.append(f"| {noise:g} | {dropout:g} | " + " | ".join(cells) + " |")
    if worlds < 500:
        lines += [
            "",
            f"Reduced from the issue's 500 worlds to {worlds}; `--worlds 500` runs the full study.",
        ]
    return "\n".join(lines) + "\n"


def plot(table: dict[tuple[float, float, str], tuple[int, int]], path: Path) -> None:
    """Success against noise (left) and drop-out (right), Wilson error bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    sweeps = (
        (axes[0], [(s, 0.0) for s in NOISES], 0, "extra range noise sigma [m] (no drop-out)"),
        (axes[1], [(0.0, p) for p in (0.0, *DROPOUTS)], 1, "drop-out probability (no extra noise)"),
    )
    for ax, points, axis, label in sweeps:
        for i, name in enumerate(CONTROLLERS):
            xs, ys, lo, hi = [], [], [], []
            for point in points:
                k, n = table[(*point, name)]
                low, high = wilson_interval(k, n)
                p = k / n
                xs.append(point[axis])
                ys.append(100 * p)
                lo.append(100 * (p - low))
                hi.append(100 * (high - p))
            shift = (i - 1) * 0.004 * (max(xs) - min(xs))  # keep the error bars apart
            ax.errorbar([x + shift for x in xs], ys, yerr=[lo, hi], marker="o", capsize=3,
                        label=name)  # fmt: skip
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("success rate [%] (95 % Wilson interval)")
    axes[0].set_ylim(0, 100)
    axes[0].legend()
    fig.suptitle("Lidar perception: success of fuzzy, spf and vfh")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--worlds", type=int, default=DEFAULT_WORLDS)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", type=Path, default=RESULTS)
    parser.add_argument("--scheduler", help="run on Dask: local:N or tcp://HOST:PORT")
    parser.add_argument(
        "--kernels",
        choices=kernels.BACKENDS,
        default="numpy",
        help="numpy (default) or numba (compiled twins; pip install 'fuzzynav[fast]')",
    )
    args = parser.parse_args()
    try:
        kernels.use(args.kernels)  # fails here, in one line, if numba is missing
    except kernels.KernelsError as err:
        print(f"study_sensors.py: {err}", file=sys.stderr)
        return 2
    tic = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="fuzzynav-sensors-") as work:
        dirs = run_study(args.worlds, args.jobs, Path(work), args.scheduler, args.kernels)
        table = success_table(dirs)
    seconds = time.perf_counter() - tic
    cpu = resource.getrusage(resource.RUSAGE_CHILDREN)  # the pool's workers, joined
    cpu_seconds = cpu.ru_utime + cpu.ru_stime
    args.out.mkdir(parents=True, exist_ok=True)
    text = markdown(table, args.worlds, args.jobs, seconds, cpu_seconds, backend=args.kernels)
    (args.out / "sensors.md").write_text(text, encoding="utf-8")
    plot(table, args.out / "sensors.png")
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
