"""Worlds with walls, polygons and maps: batched against episode by episode (issue 15).

Run::

    nice -n 5 .venv/bin/python benchmarks/bench_shapes.py [--worlds 10] [--room-copies 8]
        [--controllers fuzzy,spf,fajen-warren,apf,dwa,vfh] [--time-limit 20]

Two world sets, each run with every controller in two modes side by side (interleaved
controller by controller, so a change of machine load hits both alike):

- ``walled``: the first ``--worlds`` worlds of ``fuzzynav bench --family walled`` (seed 0,
  the default spec: 8 circles inside the field's four edges as walls);
- ``room``: ``--room-copies`` copies of the packaged ``worlds/room`` (walls thick and thin,
  a non-convex polygon, an image map, a circle; the copies start 1 cm apart in ``y`` so
  they are not one episode repeated).

Modes: ``one by one`` is ``[simulate(s, controller) for s in worlds]``, what
``simulate_batch`` did for such worlds before they were batched; ``batched`` is
``simulate_batch(worlds, controller)``. Both with oracle perception and without recorded
internals in the batch (``simulate``'s default records them; that costs little).
Robot-steps per second = the episodes' steps over the process CPU time of the call
(``time.process_time``: other processes on the machine do not count, but a loaded machine
still slows the caches). The Markdown table is printed and written to
``benchmarks/results/shapes.md`` with the machine description.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from fuzzynav.controllers.registry import make_controller
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim import simulate
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world
from fuzzynav.worlds.families import family_world
from peers.timing import load_average, machine_description

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results" / "shapes.md"
CONTROLLERS = "fuzzy,spf,fajen-warren,apf,dwa,vfh"


def walled(n: int) -> list[Scenario]:
    spec = WorldSpec()
    return [family_world("walled", generate_world(spec, 0, i), spec).scenario for i in range(n)]


def rooms(n: int) -> list[Scenario]:
    room = load_scenario("worlds/room")
    start = room.start
    return [
        dataclasses.replace(
            room, name=f"room-{i}", start=Pose(start.x, start.y + 0.01 * i, start.theta)
        )
        for i in range(n)
    ]


def _time(run: object) -> tuple[int, float]:
    tic = time.process_time()
    trajectories = run()  # type: ignore[operator]
    cpu = time.process_time() - tic
    return sum(len(t) - 1 for t in trajectories), cpu


def measure(worlds: Sequence[Scenario], name: str) -> tuple[tuple[int, float], tuple[int, float]]:
    """``(steps, CPU s)`` one by one, then batched."""
    single = _time(lambda: [simulate(s, make_controller(name)) for s in worlds])
    batched = _time(lambda: simulate_batch(worlds, make_controller(name)))
    if single[0] != batched[0]:  # the same episodes: a difference is a bug, not noise
        raise SystemExit(f"{name}: {single[0]} steps one by one, {batched[0]} batched")
    return single, batched


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=10)
    parser.add_argument("--room-copies", type=int, default=8)
    parser.add_argument("--controllers", default=CONTROLLERS)
    parser.add_argument("--time-limit", type=float, default=None, help="cap [s] per episode")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args()
    load = load_average()
    sets = {"walled": walled(args.worlds), "room": rooms(args.room_copies)}
    if args.time_limit is not None:
        sets = {
            k: [dataclasses.replace(s, time_limit=min(s.time_limit, args.time_limit)) for s in v]
            for k, v in sets.items()
        }
    lines = [
        "| worlds | controller | episodes | robot-steps | one by one [steps/s] "
        "| batched [steps/s] | batched / one by one |",
        "|---|---|---|---|---|---|---|",
    ]
    print("\n".join(lines), flush=True)
    for name in args.controllers.split(","):
        for label, worlds in sets.items():
            (steps, cpu1), (_, cpu2) = measure(worlds, name)
            row = (
                f"| {label} | {name} | {len(worlds)} | {steps} | {steps / cpu1:,.0f} "
                f"| {steps / cpu2:,.0f} | {cpu1 / cpu2:.1f} x |"
            )
            print(row, flush=True)
            lines.append(row)
    machine = machine_description(load)
    text = [
        "# Worlds with shapes: batched against episode by episode",
        "",
        f"`{' '.join([Path(sys.argv[0]).name, *sys.argv[1:]])}`",
        "",
        *lines,
        "",
        *(f"- {k}: {v}" for k, v in machine.items()),
        "",
    ]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(text), encoding="utf-8")
    print(f"written: {args.out}")


if __name__ == "__main__":
    main()
