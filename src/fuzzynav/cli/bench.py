"""``fuzzynav bench``: every controller on every seeded random world (SPEC section 11).

::

    fuzzynav bench --worlds N --seed S --controllers fuzzy,spf,apf --out DIR
                   [--jobs J] [--resume] [--obstacles K] [--chunk-size C] [--no-plots]
                   [--perception oracle|sonar|lidar] [--faults SPEC] [--stuck on|off]
                   [--scheduler local:N|tcp://HOST:PORT] [--kernels numpy|numba]
                   [--dynamic K] [--motion mixed|linear|waypoints|crowd|social]
                   [--bag-dir DIR [--bag-storage mcap|db3] [--ros-distro NAME]]

Writes ``results.csv``, ``timing.csv``, ``summary.csv``, ``summary.md`` and
``success_vs_*.png`` into ``DIR`` (see :mod:`fuzzynav.experiments.bench`), prints the
summary table, and shows a progress bar with the time left on stderr. ``--jobs`` defaults
to every core. Ctrl-C stops it (exit code 130) keeping every finished part; ``--resume``
finishes the rest (it refuses a different configuration, perception and faults
included). With ``--perception sonar|lidar`` every episode is simulated on its own (about
20x slower than the batched oracle path); the sensor noise of world ``i`` comes from
``np.random.default_rng([S, i])``, the same for every controller. ``--stuck off`` turns
the no-progress rule off (episodes run to their time limit). ``--scheduler`` runs the
chunks on Dask (``local:N`` worker processes, or the scheduler at ``tcp://HOST:PORT``;
``$DASK_SCHEDULER_ADDRESS`` when the flag is absent; needs ``pip install
'fuzzynav[dask]'``): the same seed gives the same ``results.csv`` bytes as a local run
(``docs/scaling.md``). ``--kernels numba`` computes the hot loops with compiled twins
(``pip install 'fuzzynav[fast]'``; default ``$FUZZYNAV_KERNELS``, else numpy); every
worker, local or Dask, uses it, and ``--resume`` refuses a bench of the other backend.
``--dynamic K`` adds ``K`` moving obstacles to every world
(:mod:`fuzzynav.worlds.moving`, ``docs/dynamic.md``). ``--bag-dir DIR`` also writes every
episode run now as a ROS 2 bag, ``DIR/world-00012-fuzzy.mcap`` and so on
(:mod:`fuzzynav.ros.bagdir`; needs ``fuzzynav[ros]``; local workers only); each bag appears
whole or not at all. Bad input: exit code 2, one line on stderr.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any, TextIO

from fuzzynav.cli.kernels import add_kernels_option, kernels_from_options
from fuzzynav.distributed import parse_scheduler, require_dask, scheduler_from_env
from fuzzynav.errors import did_you_mean
from fuzzynav.experiments.bench import BenchConfig, BenchError, run_bench
from fuzzynav.limits import JOBS, OBSTACLES, WORLDS, format_amount
from fuzzynav.ros.options import add_bag_dir_options, bag_dir_from_options
from fuzzynav.sensors.options import add_perception_options, perception_from_options

__all__ = ["Progress", "handle", "register"]

_MAX_SEED = 2**53  # world seeds are written as TOML numbers: exact up to 2**53


def _family(name: str) -> str:
    """``--family``: a known family, else a :class:`BenchError` (exit 2)."""
    from fuzzynav.worlds.families import FAMILIES  # noqa: PLC0415

    if name not in FAMILIES:
        raise BenchError(
            f"--family: unknown world family {name!r}{did_you_mean(name, FAMILIES)} "
            f"(families: {', '.join(FAMILIES)})"
        )
    return name


def register(sub: Any) -> None:
    """Add the ``bench`` parser to the ``fuzzynav`` sub-parsers ``sub``."""
    parser = sub.add_parser(
        "bench",
        help="benchmark controllers over seeded random worlds; results.csv, summary.md",
        description=(
            "Run every controller on every seeded random world; write results.csv, "
            "timing.csv, summary.csv, summary.md and success_vs_*.png into DIR."
        ),
    )
    parser.add_argument("--worlds", metavar="N", type=int, default=1000, help="worlds (1000)")
    parser.add_argument("--seed", metavar="S", type=int, default=0, help="seed (0)")
    parser.add_argument(
        "--controllers",
        metavar="LIST",
        default="fuzzy,spf",
        help="comma-separated controller names (fuzzy,spf)",
    )
    parser.add_argument("--out", metavar="DIR", default="out/bench", help="(out/bench)")
    parser.add_argument("--jobs", metavar="J", type=int, help="worker processes (all cores)")
    parser.add_argument("--resume", action="store_true", help="finish the bench in DIR")
    parser.add_argument(
        "--obstacles", metavar="K", type=int, help="obstacles per world (generator's default)"
    )
    parser.add_argument(
        "--chunk-size", metavar="C", type=int, default=250, help="worlds per task (250)"
    )
    parser.add_argument("--no-plots", action="store_true", help="skip the success plots")
    parser.add_argument(
        "--family",
        default="circles",
        help="world family: circles (default), walled, corridor, utrap or barn (docs/worlds.md)",
    )
    parser.add_argument(
        "--stuck",
        choices=("on", "off"),
        default="on",
        help="the no-progress rule (on); off: episodes run to their time limit",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="run on Dask: local:N or tcp://HOST:PORT ($DASK_SCHEDULER_ADDRESS; dask extra)",
    )
    parser.add_argument(
        "--dynamic", metavar="K", type=int, default=0, help="moving obstacles per world (0)"
    )
    parser.add_argument(
        "--motion",
        choices=("mixed", "linear", "waypoints", "crowd", "social"),
        default="mixed",
        help="their kind with --dynamic (mixed: each drawn from the three)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    add_perception_options(parser)
    add_bag_dir_options(parser)
    add_kernels_option(parser)
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the bench of ``args``; 0 when complete, 130 when interrupted."""
    names = tuple(n.strip() for n in str(args.controllers).split(",") if n.strip())
    if not names:
        raise BenchError(
            f"--controllers: expected a comma-separated list, got {args.controllers!r}"
        )
    jobs = min(os.cpu_count() or 1, int(JOBS.ceiling())) if args.jobs is None else args.jobs
    if jobs < 1:
        raise BenchError(f"--jobs: expected an integer >= 1, got {jobs}")
    JOBS.check(jobs, "--jobs")
    for option, value in (("--worlds", args.worlds), ("--chunk-size", args.chunk_size)):
        if value < 1:
            raise BenchError(f"{option}: expected an integer >= 1, got {value}")
    WORLDS.check(args.worlds, "--worlds")
    if args.seed > _MAX_SEED:
        raise BenchError(
            f"--seed: expected an integer in [0, 2**53], got {format_amount(args.seed)}"
        )
    if args.obstacles is not None:
        OBSTACLES.check(args.obstacles, "--obstacles")
    if args.seed < 0:
        raise BenchError(f"--seed: expected an integer >= 0, got {args.seed}")
    if args.dynamic < 0:
        raise BenchError(f"--dynamic: expected an integer >= 0, got {args.dynamic}")
    OBSTACLES.check(args.dynamic, "--dynamic")
    if args.obstacles is not None and args.obstacles < 0:
        raise BenchError(f"--obstacles: expected an integer >= 0, got {args.obstacles}")
    backend = kernels_from_options(args)  # numba missing: one line, exit 2
    scheduler = scheduler_from_env(args.scheduler)
    if scheduler is not None:
        parse_scheduler(scheduler)
        require_dask()
    perception = perception_from_options(args)
    if args.bag_dir is not None and scheduler is not None:
        raise BenchError(
            "--bag-dir: expected local workers (--jobs), got --scheduler: a Dask worker "
            "may not see this machine's directory"
        )
    bags = bag_dir_from_options(args)  # None without --bag-dir; no rosbags: one line, exit 2
    faults = getattr(perception, "faults", None)
    config = BenchConfig(
        args.worlds,
        args.seed,
        names,
        args.obstacles,
        args.chunk_size,
        perception=perception.name,
        faults=faults.describe() if faults is not None else "none",
        stuck=args.stuck == "on",
        dynamic=args.dynamic,
        motion=args.motion,
        family=_family(args.family),
        kernels=backend,
    )
    progress = Progress(sys.stderr, quiet=bool(args.quiet))
    tic = time.perf_counter()
    try:
        run_bench(
            config,
            args.out,
            jobs=jobs,
            resume=args.resume,
            progress=progress,
            plots=not args.no_plots,
            scheduler=scheduler,
            bags=bags,
        )
    except KeyboardInterrupt:
        progress.close()
        print(
            f"fuzzynav bench: interrupted; finished parts are kept in {args.out}: run the same "
            "command with --resume to finish",
            file=sys.stderr,
        )
        return 130
    finally:
        if bags is not None:
            bags.clean()  # a worker stopped mid-bag leaves no partial bag
    progress.close()
    summary = os.path.join(args.out, "summary.md")
    with open(summary, encoding="utf-8") as fh:
        print(fh.read(), end="")
    total = config.worlds * len(names)
    ran = total - (progress.first or 0)
    print(f"{total} episodes ({ran} run now) in {time.perf_counter() - tic:.1f} s -> {args.out}")
    return 0


class Progress:
    """A one-line progress bar with the elapsed time and an estimate of the time left.

    Called as ``progress(done, total)`` (episodes). The estimate is ``elapsed * (total -
    done) / (done - done_at_start)``: the episodes done in this run set the pace. On a
    terminal the line is redrawn in place (at most 10 times a second); otherwise a line is
    printed at most every 5 s.
    """

    def __init__(self, stream: TextIO, width: int = 30, *, quiet: bool = False) -> None:
        self.stream = stream
        self.quiet = quiet
        self.width = width
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.start = time.perf_counter()
        self.first: int | None = None
        self.last_draw = -1e9
        self.drawn = False

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if self.first is None:
            self.first = done
        if self.quiet:
            return
        final = done >= total
        if not final and now - self.last_draw < (0.1 if self.tty else 5.0):
            return
        self.last_draw = now
        elapsed = now - self.start
        fraction = done / total if total else 1.0
        filled = round(self.width * fraction)
        bar = "#" * filled + "-" * (self.width - filled)
        ran = done - self.first
        left = f"~{_clock(elapsed * (total - done) / ran)} left" if ran > 0 else "estimating"
        line = (
            f"bench [{bar}] {done}/{total} episodes {100 * fraction:3.0f}%  "
            f"{_clock(elapsed)} elapsed, {left}"
        )
        self.stream.write(("\r" + line) if self.tty else line + "\n")
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        """End the bar's line (on a terminal)."""
        if self.tty and self.drawn:
            self.stream.write("\n")
            self.stream.flush()


def _clock(seconds: float) -> str:
    s = max(0, round(seconds))
    return (
        f"{s // 60:02d}:{s % 60:02d}"
        if s < 3600
        else f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
    )
