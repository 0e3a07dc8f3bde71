"""Speed of the robot models (issue 15): one episode and a batch per model, side by side.

Run::

    .venv/bin/python benchmarks/bench_robot_models.py [--rounds 3] [--batch 64]

``paper/f`` with the fuzzy controller on each model of ``fuzzynav.robot.models.MODELS``
(default parameters): ``simulate`` (one episode) and ``simulate_batch`` (``--batch``
copies of the episode), in ``--rounds`` interleaved rounds. Reported: median seconds and
microseconds per step, and each model's ratio to the unicycle in the same run (the ratios
are what count on a loaded machine).
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

import fuzzynav
from fuzzynav.robot.models import MODELS
from fuzzynav.sim.batch import simulate_batch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--batch", type=int, default=64)
    args = parser.parse_args()
    base = fuzzynav.load_scenario("paper/f")
    scenarios = {
        m: dataclasses.replace(base, robot=dataclasses.replace(base.robot, model=m)) for m in MODELS
    }
    times: dict[tuple[str, str], list[float]] = {}
    steps: dict[str, int] = {}
    for _ in range(args.rounds):
        for model, scenario in scenarios.items():
            tic = time.perf_counter()
            trajectory = fuzzynav.simulate(scenario, fuzzynav.make_controller("fuzzy"))
            times.setdefault((model, "simulate"), []).append(time.perf_counter() - tic)
            steps[model] = len(trajectory) - 1
            tic = time.perf_counter()
            simulate_batch([scenario] * args.batch, fuzzynav.make_controller("fuzzy"))
            times.setdefault((model, "batch"), []).append(time.perf_counter() - tic)
    print(f"paper/f, fuzzy, {args.rounds} rounds, batch of {args.batch} (median)")
    print(f"{'model':<11} {'simulate s':>10} {'us/step':>8} {'ratio':>6}  "
          f"{'batch s':>8} {'us/ep-step':>10} {'ratio':>6}")  # fmt: skip
    base_single = statistics.median(times["unicycle", "simulate"])
    base_batch = statistics.median(times["unicycle", "batch"])
    for model in MODELS:
        single = statistics.median(times[model, "simulate"])
        batch = statistics.median(times[model, "batch"])
        per = 1e6 * single / steps[model]
        per_batch = 1e6 * batch / (steps[model] * args.batch)
        print(
            f"{model:<11} {single:>10.3f} {per:>8.1f} {single / base_single:>6.2f}  "
            f"{batch:>8.3f} {per_batch:>10.2f} {batch / base_batch:>6.2f}"
        )


if __name__ == "__main__":
    main()
