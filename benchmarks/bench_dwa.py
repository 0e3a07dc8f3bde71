"""Speed of ``dwa`` (one robot, one control step) and of the world generator (issue 5).

Run::

    .venv/bin/python benchmarks/bench_dwa.py [--rounds 5]

DWA: the observations of a whole ``dwa`` episode are recorded once per scene (``paper/f``,
three circles; a generated world of 8 and one of 16 circles); then ``command`` is timed on
every one of them, in ``--rounds`` interleaved rounds, for the default grid (7 x 21 = 147
samples) and a finer one (11 x 31 = 341). Reported: median over rounds of the mean and of
the 99th percentile per step [ms]. The target (issue 5) is <= 1 ms per step; PythonRobotics'
``dynamic_window_approach.py`` takes about 22 ms per step on this machine (issue 5's
figure, not re-measured here).

Batched (issue 12): the observations of a batched ``dwa`` and ``vfh`` run on worlds 0..N-1
of seed 0 (``--batch-worlds``, default 50) are recorded once; then each step's command is
timed with the numpy path and with the compiled twin (``fuzzynav.fast``, extra ``fast``),
interleaved, in ``--rounds`` rounds: ms per step and us per robot-step (a row of the
batch). Compile time: the twins' first call in a fresh process with an empty numba cache,
and with the cache filled.

Bench: ``fuzzynav bench --worlds N --seed 0 --controllers dwa,vfh --jobs 1`` in a fresh
process per backend (``--bench-worlds``, default 100; 0 skips it), wall time per
controller from its ``timing.csv``, and whether the two ``results.csv`` are the same bytes.

Generator: ``generate_world`` for worlds 0..499 of seed 0 with 8 circles, worlds per second
(median over rounds), and the same for the whole ``fuzzynav worlds --n 1000`` pipeline
(generation, TOML text, files) into a temporary directory.

Writes ``benchmarks/results/dwa.md``.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from fuzzynav.controllers.base import Observation
from fuzzynav.controllers.batched import BatchObservation, batch_controller
from fuzzynav.controllers.batched_dwa import _numpy_command as dwa_numpy
from fuzzynav.controllers.batched_vfh import _numpy_command as vfh_numpy
from fuzzynav.controllers.dwa import DynamicWindow
from fuzzynav.controllers.registry import make_controller
from fuzzynav.perception import OraclePerception
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim import simulate
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world

RESULTS = Path(__file__).resolve().parent / "results" / "dwa.md"


def observations(scenario: Scenario) -> list[Observation]:
    """The observations along a ``dwa`` episode of ``scenario`` (oracle perception)."""
    traj = simulate(scenario, DynamicWindow(), record_internals=False)
    perceive = OraclePerception.from_scenario(scenario)
    return [
        perceive.observe_xyt(
            float(traj.x[k]),
            float(traj.y[k]),
            float(traj.theta[k]),
            float(traj.t[k]),
            float(traj.v[k - 1]) if k else 0.0,
            float(traj.omega[k - 1]) if k else 0.0,
        )
        for k in range(len(traj) - 1)
    ]


def time_steps(controller: DynamicWindow, obs: list[Observation]) -> np.ndarray:
    """Seconds per ``command`` call, one per observation."""
    clock = time.perf_counter
    out = np.empty(len(obs))
    for i, o in enumerate(obs):
        tic = clock()
        controller.command(o)
        out[i] = clock() - tic
    return out


def bench_dwa(rounds: int) -> list[str]:
    scenes = {
        "paper/f (3 circles)": load_scenario("paper/f"),
        "random world, 8 circles": generate_world(WorldSpec(), 0, 1).scenario,
        "random world, 16 circles": generate_world(WorldSpec(n_min=16, n_max=16), 0, 1).scenario,
    }
    grids = {"7 x 21": {}, "11 x 31": {"n_v": 11, "n_omega": 31}}
    recorded = {name: observations(s) for name, s in scenes.items()}
    means: dict[tuple[str, str], list[float]] = {}
    p99s: dict[tuple[str, str], list[float]] = {}
    for _ in range(rounds):
        for scene, obs in recorded.items():
            for grid, params in grids.items():
                t = time_steps(DynamicWindow(**params), obs)
                means.setdefault((scene, grid), []).append(float(t.mean()) * 1e3)
                p99s.setdefault((scene, grid), []).append(float(np.percentile(t, 99)) * 1e3)
    lines = [
        "| scene | samples | steps | mean ms/step | p99 ms/step |",
        "|---|---|---|---|---|",
    ]
    for (scene, grid), values in means.items():
        lines.append(
            f"| {scene} | {grid} | {len(recorded[scene])} | {statistics.median(values):.3f} "
            f"| {statistics.median(p99s[scene, grid]):.3f} |"
        )
    return lines


def recorded_batch(name: str, worlds: int) -> list[BatchObservation]:
    """Every observation of a numpy batched run of ``name`` on worlds 0.. of seed 0."""
    scenarios = [generate_world(WorldSpec(), 0, i).scenario for i in range(worlds)]
    out: list[BatchObservation] = []
    simulate_batch(scenarios, make_controller(name), observed=lambda k, ids, o: out.append(o))
    return out


def bench_batched(rounds: int, worlds: int) -> list[str]:
    """ms per step and us per robot-step of the batched dwa and vfh, numpy and numba."""
    from fuzzynav.fast.dwa import batch_command as dwa_numba
    from fuzzynav.fast.vfh import batch_command as vfh_numba

    paths: dict[str, tuple[Callable[..., object], Callable[..., object]]] = {
        "dwa": (dwa_numpy, dwa_numba),
        "vfh": (vfh_numpy, vfh_numba),
    }
    lines = [
        f"Batched, {worlds} worlds of seed 0 (every step of the numpy run, replayed):",
        "",
        "| controller | steps | robot-steps | numpy ms/step | numba ms/step "
        "| numpy us/robot-step | numba us/robot-step | ratio |",
        "|---|---|---|---|---|---|---|---|",
    ]
    clock = time.perf_counter
    for name, (slow, fast) in paths.items():
        steps = recorded_batch(name, worlds)
        robot_steps = sum(o.rows for o in steps)
        fresh = batch_controller(make_controller(name))
        fresh.reset(worlds)
        fast(copy.deepcopy(fresh), steps[0])  # compile (or load the cache) first
        totals: dict[str, list[float]] = {"numpy": [], "numba": []}
        for _ in range(rounds):
            for label, impl in (("numpy", slow), ("numba", fast)):
                controller = copy.deepcopy(fresh)
                tic = clock()
                for obs in steps:
                    impl(controller, obs)
                totals[label].append(clock() - tic)
        a, b = statistics.median(totals["numpy"]), statistics.median(totals["numba"])
        lines.append(
            f"| {name} | {len(steps)} | {robot_steps} | {a / len(steps) * 1e3:.3f} "
            f"| {b / len(steps) * 1e3:.3f} | {a / robot_steps * 1e6:.1f} "
            f"| {b / robot_steps * 1e6:.1f} | {a / b:.1f}x |"
        )
    return lines


_COMPILE = """
import time, tempfile, os
from fuzzynav.controllers.registry import make_controller
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world
from fuzzynav import kernels
kernels.use("numba")
scenario = generate_world(WorldSpec(), 0, 0).scenario
for name in ("dwa", "vfh"):
    tic = time.perf_counter()
    simulate_batch([scenario], make_controller(name), progress=None)
    print(name, time.perf_counter() - tic)
"""


def bench_compile() -> list[str]:
    """Seconds for a one-world batched episode in a fresh process: empty cache, filled."""
    rows = ["| twin | first episode, empty numba cache [s] | with the cache filled [s] |"]
    rows.append("|---|---|---|")
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        runs = []
        for _ in range(2):
            done = subprocess.run(
                [sys.executable, "-c", _COMPILE],
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            runs.append(dict(line.split() for line in done.stdout.splitlines()))
    for name in ("dwa", "vfh"):
        rows.append(f"| {name} | {float(runs[0][name]):.1f} | {float(runs[1][name]):.1f} |")
    return rows


_BENCH = """
import sys
from fuzzynav import kernels
from fuzzynav.cli import main
kernels.use(sys.argv[1])
sys.exit(main(sys.argv[2:]))
"""


def bench_cli(worlds: int) -> list[str]:
    """``fuzzynav bench`` of dwa, then of vfh, in a fresh process per backend."""
    lines = [
        f"`fuzzynav bench --worlds {worlds} --seed 0 --controllers C --jobs 1 --no-plots`, "
        "in a fresh process after `fuzzynav.kernels.use(backend)` (numba cache filled):",
        "",
        "| controller | numpy s | numba s | ratio | results.csv the same bytes |",
        "|---|---|---|---|---|",
    ]
    subprocess.run([sys.executable, "-c", _COMPILE], capture_output=True, check=True)  # warm
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("dwa", "vfh"):
            wall, digest = {}, {}
            for backend in ("numpy", "numba"):
                out = Path(tmp) / f"{name}-{backend}"
                argv = ["bench", "--worlds", str(worlds), "--seed", "0", "--controllers", name]
                argv += ["--jobs", "1", "--no-plots", "--quiet", "--out", str(out)]
                tic = time.perf_counter()
                subprocess.run([sys.executable, "-c", _BENCH, backend, *argv], check=True)
                wall[backend] = time.perf_counter() - tic
                data = (out / "results.csv").read_bytes()
                digest[backend] = hashlib.md5(data).hexdigest()
            same = "yes" if digest["numpy"] == digest["numba"] else "NO"
            lines.append(
                f"| {name} | {wall['numpy']:.1f} | {wall['numba']:.1f} "
                f"| {wall['numpy'] / wall['numba']:.1f}x | {same} (`{digest['numpy']}`) |"
            )
    return lines


def bench_generator(rounds: int) -> list[str]:
    from fuzzynav.cli import _Parser
    from fuzzynav.cli import worlds as worlds_cli

    rates, pipeline = [], []
    spec = WorldSpec()
    for _ in range(rounds):
        tic = time.perf_counter()
        for i in range(500):
            generate_world(spec, 0, i)
        rates.append(500 / (time.perf_counter() - tic))
        with tempfile.TemporaryDirectory() as tmp:
            parser = _Parser(prog="fuzzynav")
            worlds_cli.register(parser.add_subparsers(parser_class=_Parser))
            args = parser.parse_args(["worlds", "--n", "1000", "--out", tmp])
            tic = time.perf_counter()
            args.handler(args)
            pipeline.append(time.perf_counter() - tic)
    return [
        "| generator | figure |",
        "|---|---|",
        f"| generate_world, 8 circles | {statistics.median(rates):.0f} worlds/s |",
        f"| fuzzynav worlds --n 1000 (files included) | {statistics.median(pipeline):.2f} s |",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--batch-worlds", type=int, default=50)
    parser.add_argument("--bench-worlds", type=int, default=100)
    args = parser.parse_args()
    load = os.getloadavg()[0]
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, " + (
        f"Python {platform.python_version()}, numpy {np.__version__}, "
        f"load average {load:.1f} at the start (other processes share the cores)"
    )
    text = "\n".join(
        [
            "# dwa and world generator speed (benchmarks/bench_dwa.py)",
            "",
            f"Machine: {machine}; median of {args.rounds} rounds.",
            "",
            *bench_dwa(args.rounds),
            "",
            *bench_batched(args.rounds, args.batch_worlds),
            "",
            "Compile time (a fresh process, one-world episode):",
            "",
            *bench_compile(),
            "",
            *(bench_cli(args.bench_worlds) if args.bench_worlds else []),
            "",
            *bench_generator(max(1, args.rounds // 2)),
            "",
        ]
    )
    print(text)
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
