"""``fuzzynav tune``: learn the fuzzy controller's membership functions, test them held out.

::

    fuzzynav tune --controller fuzzy --train-seed 1000 --train-worlds 200 --test-seed 0
                  --test-worlds 1000 --generations G --popsize P --out DIR
                  [--jobs J | --scheduler local:N|tcp://HOST:PORT] [--resume]
                  [--objective spl|success] [--collision-weight W]
                  [--speed-law slow|pause] [--sigma0 S] [--seed S] [--asymmetric]
                  [--reference spf,apf] [--no-plots]

Writes ``tune.json``, ``history.csv``, ``state.pickle`` (after every generation),
``best_go_to_target.fll``, ``best_avoid_obstacle.fll``, ``heldout.csv``,
``learning_curve.png``, ``memberships.png`` and ``report.md`` into ``DIR`` (see
:mod:`fuzzynav.tune`). Needs the optional package ``cma`` (``pip install 'fuzzynav[tune]'``).
``--scheduler`` (or ``$DASK_SCHEDULER_ADDRESS``) runs the candidates and the held-out chunks
on Dask instead of ``--jobs`` processes (``fuzzynav[dask]``); the files are the same bytes.
Ctrl-C stops it (exit code 130) keeping every finished generation; ``--resume`` goes on.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any

__all__ = ["handle", "register"]


def register(sub: Any) -> None:
    """Add the ``tune`` parser to the ``fuzzynav`` sub-parsers ``sub``."""
    p = sub.add_parser(
        "tune",
        help="tune the fuzzy controller's membership functions (CMA-ES); held-out report",
        description=(
            "Tune the breakpoints of the fuzzy controller's membership functions with CMA-ES "
            "on training worlds, then test the best systems on held-out worlds."
        ),
    )
    p.add_argument("--controller", default="fuzzy", help="the controller to tune (fuzzy)")
    p.add_argument("--train-seed", type=int, default=1000, metavar="S", help="(1000)")
    p.add_argument("--train-worlds", type=int, default=200, metavar="N", help="(200)")
    p.add_argument("--test-seed", type=int, default=0, metavar="S", help="(0)")
    p.add_argument("--test-worlds", type=int, default=1000, metavar="N", help="(1000)")
    p.add_argument("--generations", type=int, default=30, metavar="G", help="(30)")
    p.add_argument("--popsize", type=int, default=10, metavar="P", help="(10)")
    p.add_argument("--sigma0", type=float, default=0.5, metavar="S", help="initial step (0.5)")
    p.add_argument("--seed", type=int, default=1, metavar="S", help="CMA-ES seed (1)")
    p.add_argument("--objective", default="spl", help="spl (default) or success")
    p.add_argument("--collision-weight", type=float, default=1.0, metavar="W", help="(1.0)")
    p.add_argument("--speed-law", default="slow", help="slow (default) or pause")
    p.add_argument("--asymmetric", action="store_true", help="do not keep mirror symmetry")
    p.add_argument("--obstacles", type=int, metavar="K", help="obstacles per world")
    p.add_argument(
        "--reference", default="spf,apf", metavar="LIST", help="other controllers held out"
    )
    p.add_argument("--out", default="out/tune", metavar="DIR", help="(out/tune)")
    p.add_argument("--jobs", type=int, metavar="J", help="worker processes (all cores)")
    p.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="run on Dask: local:N workers, or a scheduler at tcp://HOST:PORT "
        "(default $DASK_SCHEDULER_ADDRESS; needs fuzzynav[dask])",
    )
    p.add_argument("--resume", action="store_true", help="finish the run in DIR")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the tuning of ``args``; 0 when complete, 130 when interrupted."""
    from fuzzynav.controllers.registry import make_controller  # noqa: PLC0415
    from fuzzynav.distributed import parse_scheduler, require_dask, scheduler_from_env  # noqa: PLC0415
    from fuzzynav.tune.report import finish_tune, heldout_table  # noqa: PLC0415
    from fuzzynav.tune.run import TuneConfig, TuneError, run_tune  # noqa: PLC0415

    if args.controller != "fuzzy":
        raise TuneError(
            f"tune: --controller: only 'fuzzy' has membership functions to tune, got "
            f"{args.controller!r}"
        )
    references = tuple(n.strip() for n in str(args.reference).split(",") if n.strip())
    for name in references:
        make_controller(name)  # an unknown name is one clear error, before any work
    config = TuneConfig(
        train_seed=args.train_seed,
        train_worlds=args.train_worlds,
        test_seed=args.test_seed,
        test_worlds=args.test_worlds,
        generations=args.generations,
        popsize=args.popsize,
        sigma0=args.sigma0,
        seed=args.seed,
        objective=args.objective,
        collision_weight=args.collision_weight,
        speed_law=args.speed_law,
        symmetric=not args.asymmetric,
        obstacles=args.obstacles,
        references=references,
    )
    jobs = (os.cpu_count() or 1) if args.jobs is None else args.jobs
    if jobs < 1:
        raise TuneError(f"tune: --jobs: expected an integer >= 1, got {jobs}")
    scheduler = scheduler_from_env(args.scheduler)
    if scheduler is not None:
        parse_scheduler(scheduler)
        require_dask()
    tic = time.perf_counter()

    def progress(generation: int, total: int, best: float) -> None:
        print(
            f"tune: generation {generation}/{total}, best training {config.objective} "
            f"objective {best:.4f} ({time.perf_counter() - tic:.0f} s)",
            file=sys.stderr,
            flush=True,
        )

    try:
        run_tune(
            config,
            args.out,
            jobs=jobs,
            scheduler=scheduler,
            resume=args.resume,
            progress=progress,
        )
        results = finish_tune(
            config,
            args.out,
            jobs=jobs,
            scheduler=scheduler,
            plots=not args.no_plots,
            progress=lambda line: print(f"tune: {line}", file=sys.stderr, flush=True),
        )
    except KeyboardInterrupt:
        print(
            f"fuzzynav tune: interrupted; finished generations are kept in {args.out}: run "
            "the same command with --resume to go on",
            file=sys.stderr,
        )
        return 130
    print(heldout_table(results), end="")
    print(f"tuned in {time.perf_counter() - tic:.0f} s -> {args.out}")
    return 0
