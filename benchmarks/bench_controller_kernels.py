"""simulate_batch with the numpy kernels against the numba ones (issue 12), side by side.

For each controller, the same ``--worlds`` generated worlds (seed 0, as ``fuzzynav bench``)
are run in one batch with ``fuzzynav.kernels.use("numpy")`` and then ``use("numba")``
(compiled on a two-world warm-up first, so compile time is reported apart), and the
trajectories are compared (equal to the last bit is expected). CPU seconds by
``time.process_time``, the least of ``--repeat`` alternated runs of each backend.
``--profile`` prints the top lines of a cProfile of one more numba run.

    nice -n 5 .venv/bin/python benchmarks/bench_controller_kernels.py --worlds 100
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

import numpy as np

from fuzzynav import kernels
from fuzzynav.controllers.registry import make_controller
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world


def _run(scenarios: list, name: str) -> tuple[float, list]:  # type: ignore[type-arg]
    tic = time.process_time()
    trajectories = simulate_batch(scenarios, make_controller(name))
    return time.process_time() - tic, trajectories


def _same(a: list, b: list) -> bool:  # type: ignore[type-arg]
    for ta, tb in zip(a, b, strict=True):
        if ta.outcome != tb.outcome or len(ta) != len(tb):
            return False
        for column in ("x", "y", "theta", "v", "omega"):
            if not np.array_equal(ta[column], tb[column]):
                return False
    return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--controllers", default="fuzzy,spf,fajen-warren,apf")
    parser.add_argument("--repeat", type=int, default=2, help="alternated runs of each")
    parser.add_argument("--profile", action="store_true", help="cProfile one more numba run")
    args = parser.parse_args()
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(args.worlds)]
    kernels.use("numba")
    for name in args.controllers.split(","):
        tic = time.perf_counter()
        simulate_batch(scenarios[:2], make_controller(name))
        print(f"{name}: numba warm-up (compile or cache load) {time.perf_counter() - tic:.1f} s")
    print("| controller | worlds | robot-steps | numpy CPU s | numba CPU s | speed-up | same |")
    print("|---|---|---|---|---|---|---|")
    for name in args.controllers.split(","):
        cpu_np = cpu_nb = float("inf")
        for _ in range(args.repeat):  # alternated, the least of each: a loaded machine
            kernels.use("numpy")
            cpu, ref = _run(scenarios, name)
            cpu_np = min(cpu_np, cpu)
            kernels.use("numba")
            cpu, got = _run(scenarios, name)
            cpu_nb = min(cpu_nb, cpu)
        if args.profile:
            profile = cProfile.Profile()
            profile.enable()
            _run(scenarios, name)
            profile.disable()
            pstats.Stats(profile).sort_stats("tottime").print_stats(15)
        steps = sum(len(t) - 1 for t in ref)
        print(
            f"| {name} | {args.worlds} | {steps} | {cpu_np:.2f} | {cpu_nb:.2f} "
            f"| {cpu_np / cpu_nb:.2f} | {_same(ref, got)} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
