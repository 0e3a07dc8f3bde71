"""Batched dwa, vfh and sensor perception against today's per-episode paths (issue 12).

Run::

    .venv/bin/python benchmarks/bench_scale.py [--worlds 200] [--before-worlds 10]
        [--profile] [--kernels numpy|numba]

Side by side in one process, on the worlds ``0..N-1`` of seed 0 (default spec):

* **before**: the code paths of ``main`` before issue 12, which are still in the package:
  ``dwa`` and ``vfh`` through :class:`fuzzynav.controllers.batched.Replicated` (one copy of
  the single controller per episode, stepped one by one: what ``simulate_batch`` did for
  them), and every sensor episode through :func:`fuzzynav.sim.simulate` alone (what
  ``fuzzynav bench --perception`` did), on the first ``--before-worlds`` worlds;
* **after**: :func:`fuzzynav.sim.batch.simulate_batch` with the batched twins
  (``BatchDynamicWindow``, ``BatchVectorFieldHistogram``,
  :class:`fuzzynav.sensors.batched.BatchSensorPerception`) on all ``--worlds`` worlds in
  one batch.

Robot-steps per second per core = the episodes' steps over the process CPU time of the
simulation calls (``time.process_time``: a loaded machine slows both columns alike, the
ratio is what counts). Sensor episode ``i`` draws from ``default_rng([0, i])`` on both
paths. Then one lidar step (181 beams, 20 circles, 256 episodes at random poses) is timed:
the batched perception (rays, noise, segments, observation) and its ray casting alone,
per episode-step, against the single :class:`~fuzzynav.sensors.scan_perception.ScanPerceiver`.

``--kernels numba`` runs both with the compiled twins (:mod:`fuzzynav.kernels`).
``--profile`` also writes cProfile's top functions (by own time) of one before and one
after run per case to ``benchmarks/results/profile_before.txt`` and ``profile_after.txt``.

Writes ``benchmarks/results/scale.md``.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from fuzzynav import kernels
from fuzzynav.controllers.batched import Replicated
from fuzzynav.controllers.registry import make_controller
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, Scenario
from fuzzynav.sensors import make_perception
from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.batched import BatchSensorPerception
from fuzzynav.sim import simulate
from fuzzynav.sim.batch import BatchPerception, simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world
from peers.timing import cprofile_top as profile
from peers.timing import steps_per_cpu as rate

RESULTS = Path(__file__).resolve().parent / "results"
CONTROLLERS = ("fuzzy", "spf", "fajen-warren", "apf", "dwa", "vfh")
PERCEPTIONS = ("oracle", "sonar", "lidar")


def before(name: str, perception: str, scenarios: list[Scenario]) -> list[Any]:
    """Today's path: Replicated dwa/vfh in a batch; sensor episodes one by one."""
    if perception == "oracle":
        controller: Any = make_controller(name)
        if name in ("dwa", "vfh"):
            controller = Replicated(controller)
        return simulate_batch(scenarios, controller)
    source = make_perception(perception)
    return [
        simulate(
            s,
            make_controller(name),
            perception=source,
            rng=np.random.default_rng([0, i]),
            record_internals=False,
        )
        for i, s in enumerate(scenarios)
    ]


def after(name: str, perception: str, scenarios: list[Scenario]) -> list[Any]:
    """The batched path of issue 12."""
    if perception == "oracle":
        return simulate_batch(scenarios, make_controller(name))
    rngs = [np.random.default_rng([0, i]) for i in range(len(scenarios))]
    return simulate_batch(
        scenarios, make_controller(name), perception=make_perception(perception), rngs=rngs
    )


def lidar_step(rows: int = 256, circles: int = 20, repeat: int = 20) -> list[str]:
    """Per episode-step cost of one lidar observation, batched and single [us]."""
    rng = np.random.default_rng(1)
    scenarios = []
    for i in range(rows):
        obstacles = tuple(
            Circle(float(x), float(y), float(r))
            for x, y, r in zip(
                rng.uniform(-4, 4, circles),
                rng.uniform(-4, 4, circles),
                rng.uniform(0.1, 0.5, circles),
                strict=True,
            )
        )
        scenarios.append(Scenario(f"s{i}", Pose(0.0, 0.0, 0.0), Goal(5.0, 0.0), obstacles))
    source = make_perception("lidar")
    oracle = BatchPerception.from_scenarios(scenarios)
    ids = np.arange(rows)
    x, y = rng.uniform(-1, 1, rows), rng.uniform(-1, 1, rows)
    theta = rng.uniform(-np.pi, np.pi, rows)
    zeros = np.zeros(rows)
    batch = BatchSensorPerception(
        source,
        scenarios,
        [np.random.default_rng(i) for i in range(rows)],
    )
    tic = time.process_time()
    for _ in range(repeat):
        batch.observe(oracle, ids, (x, y, theta), zeros, zeros, zeros)
    whole = (time.process_time() - tic) / (repeat * rows) * 1e6
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    dx, dy = batch.cx - x[:, None], batch.cy - y[:, None]
    tic = time.process_time()
    for _ in range(repeat):
        batch_ray_ranges(
            source.sensor._directions,
            c * dx + s * dy,
            c * dy - s * dx,
            batch.cr,
            batch.mask,
            4.0,
        )
    rays = (time.process_time() - tic) / (repeat * rows) * 1e6
    perceivers = [
        source.bind(sc, rng=np.random.default_rng(i)) for i, sc in enumerate(scenarios[:32])
    ]
    tic = time.process_time()
    for _ in range(repeat):
        for j, perceiver in enumerate(perceivers):
            perceiver.observe_xyt(float(x[j]), float(y[j]), float(theta[j]), 0.0, 0.0, 0.0)
    single = (time.process_time() - tic) / (repeat * len(perceivers)) * 1e6
    return [
        "| lidar step (181 beams, 20 circles) | us per episode-step |",
        "|---|---|",
        f"| single ScanPerceiver (before) | {single:.1f} |",
        f"| batched perception, 256 episodes (after) | {whole:.1f} |",
        f"| of which ray casting | {rays:.1f} |",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=200)
    parser.add_argument("--before-worlds", type=int, default=10)
    parser.add_argument("--controllers", default=",".join(CONTROLLERS))
    parser.add_argument("--perceptions", default=",".join(PERCEPTIONS))
    parser.add_argument("--profile", action="store_true")
    parser.add_argument("--kernels", choices=kernels.BACKENDS, default="numpy")
    args = parser.parse_args()
    kernels.use(args.kernels)
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(args.worlds)]
    few = scenarios[: args.before_worlds]
    lines = [
        "# Batched dwa, vfh and sensors against the per-episode paths (issue 12)",
        "",
        f"Command: `.venv/bin/python benchmarks/bench_scale.py --worlds {args.worlds} "
        f"--before-worlds {args.before_worlds} --kernels {args.kernels}`. "
        "Robot-steps per second per core (CPU time); "
        f"before on worlds 0..{len(few) - 1}, after on 0..{len(scenarios) - 1} in one batch; "
        f"{platform.python_implementation()} {platform.python_version()}, numpy "
        f"{np.__version__}, {os.cpu_count()} cores; load average at the start "
        f"{os.getloadavg()[0]:.1f} (ratios side by side count, not the absolute numbers).",
        "",
        "| controller | perception | before steps/s | after steps/s | speed-up | same outcomes |",
        "|---|---|---|---|---|---|",
    ]
    prof_before = ["# cProfile, before (top functions by own time)", ""]
    prof_after = ["# cProfile, after (top functions by own time)", ""]
    for perception in args.perceptions.split(","):
        for name in args.controllers.split(","):
            if perception == "oracle" and name not in ("dwa", "vfh"):
                continue  # already batched before issue 12
            steps_b, cpu_b, tb = rate(partial(before, name, perception, few))
            steps_a, cpu_a, ta = rate(partial(after, name, perception, scenarios))
            same = all(
                a.outcome == b.outcome and len(a) == len(b) for a, b in zip(tb, ta, strict=False)
            )
            rb, ra = steps_b / cpu_b, steps_a / cpu_a
            lines.append(
                f"| {name} | {perception} | {rb:,.0f} | {ra:,.0f} | {ra / rb:.1f}x | "
                f"{'yes' if same else 'NO'} |"
            )
            print(lines[-1], flush=True)
            if args.profile and name in ("dwa", "vfh", "fuzzy") and perception != "sonar":
                title = f"{name}, {perception}"
                prof_before.append(profile(partial(before, name, perception, few), title))
                prof_after.append(profile(partial(after, name, perception, scenarios), title))
    lines += ["", *lidar_step(), ""]
    print("\n".join(lines[-6:]))
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "scale.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    if args.profile:
        (RESULTS / "profile_before.txt").write_text("\n".join(prof_before), encoding="utf-8")
        (RESULTS / "profile_after.txt").write_text("\n".join(prof_after), encoding="utf-8")


if __name__ == "__main__":
    main()
