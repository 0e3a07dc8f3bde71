"""Issue 12's three speed targets and the robot-steps per second, before and after, side by side.

Run::

    .venv/bin/python benchmarks/bench_targets.py [--before REF] [--bench-worlds 1000]
        [--study-worlds 500] [--rate-worlds 100] [--jobs 2] [--skip-before bench,study]

*before* is the package at git revision ``REF`` (default ``40d6b25``, the commit issue 12's
speed work started from), unpacked by ``git archive`` into a temporary directory and run
with ``PYTHONPATH`` pointing there; *after* is this working tree. Each measurement runs the
two in turn in child processes, so both see the same machine:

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
line per target saying whether it was met; writes ``benchmarks/results/targets.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
SIX = "fuzzy,spf,fajen-warren,apf,dwa,vfh"
BENCH_TARGET, BENCH_AIM, BENCH_SIZE = 60.0, 30.0, 1000
STUDY_TARGET, STUDY_AIM, STUDY_SIZE = 180.0, 90.0, 500
LIDAR_TARGET = 5.0

# Runs in a child process (the tree's package on PYTHONPATH); prints one JSON line.
LIDAR_SNIPPET = r"""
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

RATE_SNIPPET = r"""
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

RATE_CASES = [(c, "oracle") for c in SIX.split(",")] + [
    (c, s) for s in ("sonar", "lidar") for c in ("fuzzy", "spf", "vfh")
]


def unpack(ref: str, into: Path) -> Path:
    """``git archive REF src benchmarks`` unpacked into ``into``; its ``src`` directory."""
    data = subprocess.run(
        ["git", "-C", str(ROOT), "archive", "--format=tar", ref, "src", "benchmarks"],
        check=True,
        capture_output=True,
    ).stdout
    tar_path = into / "tree.tar"
    tar_path.write_bytes(data)
    with tarfile.open(tar_path) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def child(src: Path, argv: list[str], cwd: Path | None = None) -> tuple[str, float, float]:
    """Run ``argv`` with ``src`` first on PYTHONPATH: (stdout, wall s, CPU s of the child)."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    before = os.times()
    tic = time.perf_counter()
    done = subprocess.run(argv, env=env, cwd=cwd, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - tic
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )
    return done.stdout, wall, cpu


def verdict(value: float | None, target: float, scaled: bool) -> str:
    if value is None:
        return "not measured"
    if value <= target:
        return "estimated met (scaled)" if scaled else "MET"
    return "estimated NOT met (scaled)" if scaled else "NOT MET"


def bench_time(src: Path, worlds: int, jobs: int, work: Path) -> tuple[float, float]:
    out = work / f"bench-{abs(hash(str(src)))}"
    argv = [sys.executable, "-m", "fuzzynav", "bench", "--worlds", str(worlds), "--seed", "0",
            "--controllers", SIX, "--jobs", str(jobs), "--out", str(out), "--no-plots",
            "--quiet"]  # fmt: skip
    _, wall, cpu = child(src, argv)
    return wall, cpu


def study_time(src: Path, worlds: int, jobs: int, work: Path) -> tuple[float, float]:
    script = src.parent / "benchmarks" / "study_sensors.py"
    out = work / f"study-{abs(hash(str(src)))}"
    argv = [sys.executable, str(script), "--worlds", str(worlds), "--jobs", str(jobs),
            "--out", str(out)]  # fmt: skip
    _, wall, cpu = child(src, argv)
    return wall, cpu


def main() -> int:  # one report, part after part
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="40d6b25", help="git revision of 'before'")
    parser.add_argument("--bench-worlds", type=int, default=BENCH_SIZE)
    parser.add_argument("--study-worlds", type=int, default=STUDY_SIZE)
    parser.add_argument("--rate-worlds", type=int, default=100)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--skip-before", default="", help="comma list of: bench, study")
    parser.add_argument("--parts", default="bench,study,lidar,rates")
    args = parser.parse_args()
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
        + f" --parts {args.parts}`; "
        f"{os.cpu_count()} cores, load average {load:.1f} at the start. CPU = user + sys of "
        "the child processes. before = the package at the revision above, after = this tree.",
        "",
    ]
    verdicts: list[str] = []
    with tempfile.TemporaryDirectory(prefix="fuzzynav-targets-") as tmp:
        work = Path(tmp)
        (work / "before").mkdir()
        trees = {"before": unpack(args.before, work / "before"), "after": ROOT / "src"}

        def timed(kind: str, worlds: int, size: int, run, target: float, aim: float) -> None:  # noqa: PLR0917
            rows = {}
            for who, src in trees.items():
                if who == "before" and kind in skip:
                    continue
                rows[who] = run(src, worlds, args.jobs, work)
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
            if len(rows) == 2:
                ratio_wall = rows["before"][0] / rows["after"][0]
                ratio_cpu = rows["before"][1] / rows["after"][1]
                lines.append(f"| before / after | {ratio_wall:.1f}x | {ratio_cpu:.1f}x |")
            lines.append("")
            wall_after = rows["after"][0] * scale
            verdicts.append(
                f"{kind}: {wall_after:.1f} s wall, target <= {target:g} s (aim {aim:g} s): "
                + verdict(wall_after, target, scale != 1)
            )

        if "bench" in parts:
            timed("bench", args.bench_worlds, BENCH_SIZE, bench_time, BENCH_TARGET, BENCH_AIM)
        if "study" in parts:
            timed("study", args.study_worlds, STUDY_SIZE, study_time, STUDY_TARGET, STUDY_AIM)
        if "lidar" in parts:
            got = {
                who: json.loads(child(src, [sys.executable, "-c", LIDAR_SNIPPET])[0])
                for who, src in trees.items()
            }
            lines += [
                "## One lidar step, 181 beams, 20 circles, 256 episodes [us per episode-step, CPU]",
                "",
                "| | before | after | before / after |",
                "|---|---:|---:|---:|",
            ]
            for key, label in (("rays", "ray casting"), ("whole", "whole perception")):
                b, a = got["before"][key], got["after"][key]
                lines.append(f"| {label} | {b:.1f} | {a:.1f} | {b / a:.1f}x |")
                verdicts.append(
                    f"lidar step ({label}): {a:.1f} us, target <= {LIDAR_TARGET:g} us: "
                    + verdict(a, LIDAR_TARGET, False)
                )
            lines.append("")
            print("\n".join(lines[-6:]), flush=True)
        if "rates" in parts:
            lines += [
                "## Robot-steps per second per core, simulate_batch, worlds "
                f"0..{args.rate_worlds - 1}",
                "",
                "| controller | perception | before | after | after / before | same outcomes |",
                "|---|---|---:|---:|---:|---|",
            ]
            for name, perception in RATE_CASES:
                argv = [sys.executable, "-c", RATE_SNIPPET, name, perception, str(args.rate_worlds)]
                got = {who: json.loads(child(src, argv)[0]) for who, src in trees.items()}
                b, a = (got[w]["steps"] / got[w]["cpu"] for w in ("before", "after"))
                same = got["before"]["outcomes"] == got["after"]["outcomes"]
                lines.append(
                    f"| {name} | {perception} | {b:,.0f} | {a:,.0f} | {a / b:.1f}x | "
                    f"{'yes' if same else 'NO'} |"
                )
                print(lines[-1], flush=True)
            lines.append("")
    lines += ["## Targets", "", *(f"- {v}" for v in verdicts), ""]
    print("\n".join(lines[-len(verdicts) - 1 :]))
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "targets.md").write_text("\n".join(lines), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
