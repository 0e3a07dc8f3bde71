"""Issue 12's three speed targets and the robot-steps per second, before and after, side by side.

Run::

    .venv/bin/python benchmarks/bench_targets.py [--before REF] [--bench-worlds 1000]
        [--study-worlds 500] [--rate-worlds 100] [--jobs 2] [--skip-before bench,study]
        [--kernels numpy,numba]

*before* is the package at git revision ``REF`` (default ``40d6b25``, the commit issue 12's
speed work started from), unpacked by ``git archive`` into a temporary directory and run
with ``PYTHONPATH`` pointing there; *numpy* and *numba* are this working tree with each
backend of the hot loops (``$FUZZYNAV_KERNELS``, :mod:`fuzzynav.kernels`; ``--kernels``
chooses which of the two run). Each measurement runs them in turn in child processes, so
all see the same machine (numba's first run of a signature compiles it; the compiled code
is cached on disk, so a warm-up child runs first):

1. ``fuzzynav bench --worlds N --seed 0 --controllers fuzzy,spf,fajen-warren,apf,dwa,vfh
   --jobs J``: wall time and CPU time (user + sys of the children); target: at most 60 s
   for N = 1000 on 2 cores (aim 30 s);
2. ``benchmarks/study_sensors.py --worlds N --jobs J`` (lidar, fuzzy/spf/vfh, 5
   conditions): target at most 180 s for N = 500 (aim 90 s);
3. one lidar step (181 beams, 20 circles) for a batch of 256 episodes: the ray casting
   (:func:`fuzzynav.sensors.batch_rays.batch_ray_ranges`) and the whole batched
   perception (rays, noise draws from each episode's generator, segments, observation), in
   us per episode-step of CPU time; target: at most 5 us;
4. robot-steps per second per core (CPU time) of ``simulate_batch`` for every controller
   with oracle perception and for fuzzy, spf and vfh with sonar and lidar, on worlds
   ``0..M-1`` of seed 0 in one batch.

When N is smaller than the target's size, the time is scaled linearly to it (marked
"scaled"): a target is then *not* shown to be met, only estimated. ``--skip-before``
leaves out the (slow) before run of ``bench`` or ``study``. Prints a table per part and a
line per target and backend saying whether it was met (MET / NOT MET); writes
``benchmarks/results/targets.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from peers.timing import child, unpack, verdict

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
SIX = "fuzzy,spf,fajen-warren,apf,dwa,vfh"
BENCH_TARGET, BENCH_AIM, BENCH_SIZE = 60.0, 30.0, 1000
STUDY_TARGET, STUDY_AIM, STUDY_SIZE = 180.0, 90.0, 500
LIDAR_TARGET = 5.0

# Runs in a child process (the tree's package on PYTHONPATH); prints one JSON line.
KERNELS = """
try:
    from fuzzynav import kernels
    kernels.from_env()
except ImportError:  # a tree from before the switch: numpy
    pass
"""

LIDAR_SNIPPET = (
    KERNELS
    + r"""
import json, time, numpy as np
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, Scenario
from fuzzynav.sensors import make_perception
from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.batched import BatchSensorPerception
from fuzzynav.sim.batch import BatchPerception
rows, circles, repeat = 256, 20, 20
rng = np.random.default_rng(1)
scenarios = []
for i in range(rows):
    xs, ys = rng.uniform(-4, 4, circles), rng.uniform(-4, 4, circles)
    rs = rng.uniform(0.1, 0.5, circles)
    obstacles = tuple(Circle(float(a), float(b), float(c)) for a, b, c in zip(xs, ys, rs))
    scenarios.append(Scenario(f"s{i}", Pose(0.0, 0.0, 0.0), Goal(5.0, 0.0), obstacles))
source = make_perception("lidar")
oracle = BatchPerception.from_scenarios(scenarios)
ids = np.arange(rows)
x, y = rng.uniform(-1, 1, rows), rng.uniform(-1, 1, rows)
theta = rng.uniform(-np.pi, np.pi, rows)
zeros = np.zeros(rows)
batch = BatchSensorPerception(source, scenarios, [np.random.default_rng(i) for i in range(rows)])
batch.observe(oracle, ids, (x, y, theta), zeros, zeros, zeros)
tic = time.process_time()
for _ in range(repeat):
    batch.observe(oracle, ids, (x, y, theta), zeros, zeros, zeros)
whole = (time.process_time() - tic) / (repeat * rows) * 1e6
c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
dx, dy = batch.cx - x[:, None], batch.cy - y[:, None]
args = (source.sensor._directions, c * dx + s * dy, c * dy - s * dx, batch.cr, batch.mask, 4.0)
tic = time.process_time()
for _ in range(repeat):
    batch_ray_ranges(*args)
rays = (time.process_time() - tic) / (repeat * rows) * 1e6
print(json.dumps({"rays": rays, "whole": whole}))
"""
)

RATE_SNIPPET = (
    KERNELS
    + r"""
import json, sys, time, numpy as np
from fuzzynav.controllers.registry import make_controller
from fuzzynav.sensors import make_perception
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world
name, perception, worlds = sys.argv[1], sys.argv[2], int(sys.argv[3])
scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(worlds)]
kw = {}
if perception != "oracle":
    kw = {"perception": make_perception(perception),
          "rngs": [np.random.default_rng([0, i]) for i in range(worlds)]}
tic = time.process_time()
out = simulate_batch(scenarios, make_controller(name), **kw)
cpu = time.process_time() - tic
steps = sum(len(t) - 1 for t in out)
print(json.dumps({"steps": steps, "cpu": cpu, "outcomes": [t.outcome for t in out]}))
"""
)

RATE_CASES = [(c, "oracle") for c in SIX.split(",")] + [
    (c, s) for s in ("sonar", "lidar") for c in ("fuzzy", "spf", "vfh")
]


Variant = tuple[Path, str]
"""A tree's ``src`` directory and the backend it runs with."""


def bench_time(run: Variant, worlds: int, jobs: int, work: Path) -> tuple[float, float]:
    src, kernels = run
    out = work / f"bench-{abs(hash(str(src)))}-{kernels}"
    argv = [sys.executable, "-m", "fuzzynav", "bench", "--worlds", str(worlds), "--seed", "0",
            "--controllers", SIX, "--jobs", str(jobs), "--out", str(out), "--no-plots",
            "--quiet"]  # fmt: skip
    _, wall, cpu = child(src, argv, kernels=kernels)
    return wall, cpu


def study_time(run: Variant, worlds: int, jobs: int, work: Path) -> tuple[float, float]:
    src, kernels = run
    script = src.parent / "benchmarks" / "study_sensors.py"
    out = work / f"study-{abs(hash(str(src)))}-{kernels}"
    argv = [sys.executable, str(script), "--worlds", str(worlds), "--jobs", str(jobs),
            "--out", str(out)]  # fmt: skip
    _, wall, cpu = child(src, argv, kernels=kernels)
    return wall, cpu


def warm_up(src: Path) -> None:
    """Compile (or load from numba's disk cache) every twin once, outside the timings."""
    argv = [sys.executable, "-c", RATE_SNIPPET, "fuzzy", "oracle", "1"]
    for name, perception in RATE_CASES:
        argv[3:5] = [name, perception]
        child(src, argv, kernels="numba")


def main() -> int:  # one report, part after part
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="40d6b25", help="git revision of 'before'")
    parser.add_argument("--bench-worlds", type=int, default=BENCH_SIZE)
    parser.add_argument("--study-worlds", type=int, default=STUDY_SIZE)
    parser.add_argument("--rate-worlds", type=int, default=100)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--skip-before", default="", help="comma list of: bench, study")
    parser.add_argument("--parts", default="bench,study,lidar,rates")
    parser.add_argument(
        "--kernels", default="numpy,numba", help="this tree's backends to run (numpy,numba)"
    )
    args = parser.parse_args()
    backends = [b for b in args.kernels.split(",") if b]
    parts = set(args.parts.split(","))
    skip = set(filter(None, args.skip_before.split(",")))
    load = os.getloadavg()[0]
    lines = [
        "# Issue 12's targets, before and after side by side",
        "",
        f"`.venv/bin/python benchmarks/bench_targets.py --before {args.before} "
        f"--bench-worlds {args.bench_worlds} --study-worlds {args.study_worlds} "
        f"--rate-worlds {args.rate_worlds} --jobs {args.jobs}"
        + (f" --skip-before {args.skip_before}" if skip else "")
        + f" --parts {args.parts} --kernels {args.kernels}`; "
        f"{os.cpu_count()} cores, load average {load:.1f} at the start. CPU = user + sys of "
        "the child processes. before = the package at the revision above; numpy, numba = "
        "this tree with each backend of the hot loops (--kernels).",
        "",
    ]
    verdicts: list[str] = []
    with tempfile.TemporaryDirectory(prefix="fuzzynav-targets-") as tmp:
        work = Path(tmp)
        (work / "before").mkdir()
        trees: dict[str, Variant] = {
            "before": (unpack(args.before, work / "before", ROOT), "numpy")
        }
        trees |= {backend: (ROOT / "src", backend) for backend in backends}
        if "numba" in trees:
            warm_up(ROOT / "src")
        after = [who for who in trees if who != "before"]

        def timed(  # noqa: PLR0917
            kind: str,
            worlds: int,
            size: int,
            run: Callable[[Variant, int, int, Path], tuple[float, float]],
            target: float,
            aim: float,
        ) -> None:
            rows = {}
            for who, variant in trees.items():
                if who == "before" and kind in skip:
                    continue
                rows[who] = run(variant, worlds, args.jobs, work)
                print(f"{kind} {who}: wall {rows[who][0]:.1f} s, CPU {rows[who][1]:.1f} s",
                      flush=True)  # fmt: skip
            scale = size / worlds
            lines.extend([
                f"## {kind}: {worlds} worlds, --jobs {args.jobs}"
                + (f" (times scaled x{scale:g} to {size} worlds)" if scale != 1 else ""),
                "",
                "| | wall [s] | CPU [s] |",
                "|---|---:|---:|",
            ])  # fmt: skip
            for who, (wall, cpu) in rows.items():
                lines.append(f"| {who} | {wall * scale:.1f} | {cpu * scale:.1f} |")
            for who in after:
                if "before" in rows:
                    ratio_wall = rows["before"][0] / rows[who][0]
                    ratio_cpu = rows["before"][1] / rows[who][1]
                    lines.append(f"| before / {who} | {ratio_wall:.1f}x | {ratio_cpu:.1f}x |")
            lines.append("")
            for who in after:
                wall_after = rows[who][0] * scale
                verdicts.append(
                    f"{kind} ({who}): {wall_after:.1f} s wall, target <= {target:g} s "
                    f"(aim {aim:g} s): " + verdict(wall_after, target, scale != 1)
                )

        if "bench" in parts:
            timed("bench", args.bench_worlds, BENCH_SIZE, bench_time, BENCH_TARGET, BENCH_AIM)
        if "study" in parts:
            timed("study", args.study_worlds, STUDY_SIZE, study_time, STUDY_TARGET, STUDY_AIM)
        if "lidar" in parts:
            got = {
                who: json.loads(child(src, [sys.executable, "-c", LIDAR_SNIPPET], kernels=k)[0])
                for who, (src, k) in trees.items()
            }
            lines += [
                "## One lidar step, 181 beams, 20 circles, 256 episodes [us per episode-step, CPU]",
                "",
                "| | " + " | ".join(trees) + " | " + " | ".join(f"before / {w}" for w in after)
                + " |",
                "|---|" + "---:|" * (len(trees) + len(after)),
            ]  # fmt: skip
            for key, label in (("rays", "ray casting"), ("whole", "whole perception")):
                b = got["before"][key]
                cells = [f"{got[w][key]:.1f}" for w in trees]
                cells += [f"{b / got[w][key]:.1f}x" for w in after]
                lines.append(f"| {label} | " + " | ".join(cells) + " |")
                for who in after:
                    a = got[who][key]
                    verdicts.append(
                        f"lidar step ({label}, {who}): {a:.1f} us, target <= "
                        f"{LIDAR_TARGET:g} us: " + verdict(a, LIDAR_TARGET, False)
                    )
            lines.append("")
            print("\n".join(lines[-6:]), flush=True)
        if "rates" in parts:
            lines += [
                "## Robot-steps per second per core, simulate_batch, worlds "
                f"0..{args.rate_worlds - 1}",
                "",
                "| controller | perception | " + " | ".join(trees) + " | "
                + " | ".join(f"{w} / before" for w in after) + " | same outcomes |",
                "|---|---|" + "---:|" * (len(trees) + len(after)) + "---|",
            ]  # fmt: skip
            for name, perception in RATE_CASES:
                argv = [sys.executable, "-c", RATE_SNIPPET, name, perception, str(args.rate_worlds)]
                got = {
                    who: json.loads(child(src, argv, kernels=k)[0])
                    for who, (src, k) in trees.items()
                }
                rate = {w: got[w]["steps"] / got[w]["cpu"] for w in trees}
                same = all(got[w]["outcomes"] == got["before"]["outcomes"] for w in after)
                cells = [f"{rate[w]:,.0f}" for w in trees]
                cells += [f"{rate[w] / rate['before']:.1f}x" for w in after]
                lines.append(
                    f"| {name} | {perception} | " + " | ".join(cells)
                    + f" | {'yes' if same else 'NO'} |"
                )  # fmt: skip
                print(lines[-1], flush=True)
            lines.append("")
    lines += ["## Targets", "", *(f"- {v}" for v in verdicts), ""]
    print("\n".join(lines[-len(verdicts) - 1 :]))
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "targets.md").write_text("\n".join(lines), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
