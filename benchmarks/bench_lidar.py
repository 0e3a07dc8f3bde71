"""Lidar speed: fuzzynav's exact ray casting against IR-SIM's lidar, in the same world (issue 6).

Run::

    .venv/bin/python benchmarks/bench_lidar.py [--irsim-python .venv-irsim/bin/python]
        [--skip-irsim]

(or ``FUZZYNAV_IRSIM_PYTHON``; IR-SIM is ``ir-sim`` from PyPI in its own venv;
``--skip-irsim`` leaves its rows out.)

The world: 20 non-overlapping circles (radii 0.1-0.4 m) in a 6 x 4 m field, drawn from a
fixed seed, and ``N_POSES`` random robot poses clear of them; both simulators get the same
circles and poses. Measured, side by side, in ``ROUNDS`` interleaved rounds:

- **fuzzynav** ``LIDAR.scan(x, y, theta, circles, rng)``: 181 beams over 360 degrees,
  0.05-4.0 m, exact ray/circle intersection for every beam against every circle, *with*
  the Gaussian noise (sigma 0.01 m) and the read-out; and ``LIDAR.true_ranges`` (the exact
  ranges only, no random numbers: what IR-SIM computes with ``noise: False``).
- **IR-SIM** ``robot.lidar.step(state)`` (``benchmarks/irsim/lidar_worker.py`` in IR-SIM's
  interpreter): its ``lidar2d`` with 181 beams over 360 degrees, same range, no noise;
  IR-SIM's circles are shapely polygons.

Scans per second = scans / wall time of the loop over the poses. Agreement: fuzzynav's
exact ranges at IR-SIM's beam angles (``linspace(-pi, pi, 181)``) for the first pose,
against IR-SIM's ranges (IR-SIM's polygonal circles make them differ by up to about
``r (1 - cos(pi / 64))`` radially, more along an oblique beam).

**Batched** (issue 12): one lidar step of ``BATCH`` episodes at once, each with its own 20
circles (radii 0.1-0.5 m in an 8 x 8 m field) and generator, with the numpy kernels and
the compiled (numba) twins (:mod:`fuzzynav.fast.rays`; needs ``fuzzynav[fast]``, else
those rows are left out), in interleaved rounds: the ray casting
(:func:`fuzzynav.sensors.batch_rays.batch_ray_ranges`) and the whole batched perception
(:meth:`fuzzynav.sensors.batched.BatchSensorPerception.observe`: rays, each episode's
noise draws, readings, segments, observation), in us of CPU time per episode-step; target
at most ``BATCH_TARGET`` us. The numba rows' first call (compilation, or loading it from
numba's cache) is timed apart and reported.

Written to ``benchmarks/results/lidar.md``.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import fuzzynav
from fuzzynav import kernels
from fuzzynav.robot.types import Pose
from fuzzynav.scenarios.model import Circle, Goal, Scenario
from fuzzynav.sensors import LIDAR, make_perception
from fuzzynav.sensors.batch_rays import batch_ray_ranges
from fuzzynav.sensors.batched import BatchSensorPerception
from fuzzynav.sensors.rays import cast_rays
from fuzzynav.sim.batch import BatchPerception
from peers.timing import (
    add_irsim_argument,
    check_interpreter,
    load_average,
    machine_description,
    rounds_and_machine,
)

HERE = Path(__file__).resolve().parent
WORKER = HERE / "irsim" / "lidar_worker.py"
RESULTS = HERE / "results" / "lidar.md"

N_CIRCLES = 20
N_POSES = 50
SEED = 2026
ROUNDS = 3
OUR_SCANS = 20000  # per round (about 0.5-1 s)
IRSIM_SCANS = 1000  # per round
TARGET = 10.0  # the issue: at least 10 x IR-SIM's scans per second
BATCH = 256  # episodes of the batched step (issue 12)
BATCH_STEPS = 20  # steps per round and backend
BATCH_TARGET = 5.0  # issue 12: at most 5 us per episode-step


def make_world(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """20 circles ``(n, 3)`` and ``N_POSES`` poses ``(k, 3)`` clear of them by 0.05 m."""
    rng = np.random.default_rng(seed)
    circles: list[tuple[float, float, float]] = []
    while len(circles) < N_CIRCLES:
        x, y, r = rng.uniform(0.0, 6.0), rng.uniform(-2.0, 2.0), rng.uniform(0.1, 0.4)
        if all(math.hypot(x - a, y - b) > r + c + 0.05 for a, b, c in circles):
            circles.append((x, y, r))
    poses: list[tuple[float, float, float]] = []
    while len(poses) < N_POSES:
        x, y, t = rng.uniform(0.0, 6.0), rng.uniform(-2.0, 2.0), rng.uniform(-math.pi, math.pi)
        if all(math.hypot(x - a, y - b) > c + 0.1 for a, b, c in circles):
            poses.append((x, y, t))
    return np.array(circles), np.array(poses)


def time_ours(circles: np.ndarray, poses: np.ndarray, noisy: bool) -> float:
    """fuzzynav lidar scans per second over the poses (one round)."""
    cx, cy, cr = (np.ascontiguousarray(circles[:, i]) for i in range(3))
    rng = np.random.default_rng(0)
    pose_list = [tuple(p) for p in poses.tolist()]
    k = len(pose_list)
    start = time.perf_counter()
    if noisy:
        for i in range(OUR_SCANS):
            x, y, t = pose_list[i % k]
            LIDAR.scan(x, y, t, cx, cy, cr, rng)
    else:
        for i in range(OUR_SCANS):
            x, y, t = pose_list[i % k]
            LIDAR.true_ranges(x, y, t, cx, cy, cr)
    return OUR_SCANS / (time.perf_counter() - start)


class BatchedStep:
    """One lidar step of ``BATCH`` episodes, each with its own circles and generator."""

    def __init__(self) -> None:
        rng = np.random.default_rng(1)
        scenarios = []
        for i in range(BATCH):
            xs, ys = rng.uniform(-4, 4, N_CIRCLES), rng.uniform(-4, 4, N_CIRCLES)
            rs = rng.uniform(0.1, 0.5, N_CIRCLES)
            circles = tuple(
                Circle(float(a), float(b), float(c)) for a, b, c in zip(xs, ys, rs, strict=True)
            )
            scenarios.append(Scenario(f"s{i}", Pose(0.0, 0.0, 0.0), Goal(5.0, 0.0), circles))
        self.scenarios = scenarios
        self.source = make_perception("lidar")
        self.oracle = BatchPerception.from_scenarios(scenarios)
        self.ids = np.arange(BATCH)
        x, y = rng.uniform(-1, 1, BATCH), rng.uniform(-1, 1, BATCH)
        theta = rng.uniform(-np.pi, np.pi, BATCH)
        self.pose = (x, y, theta)
        self.zeros = np.zeros(BATCH)
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        batch = self.fresh()
        dx, dy = batch.cx - x[:, None], batch.cy - y[:, None]
        self.ray_args = (
            self.source.sensor._directions,
            c * dx + s * dy,
            c * dy - s * dx,
            batch.cr,
            batch.mask,
            LIDAR.range_max,
        )

    def fresh(self) -> BatchSensorPerception:
        rngs = [np.random.default_rng(i) for i in range(BATCH)]
        return BatchSensorPerception(self.source, self.scenarios, rngs)

    def first_call(self) -> float:
        """Wall seconds of one whole step (with numba: its compilation or cache load)."""
        tic = time.perf_counter()
        self.fresh().observe(self.oracle, self.ids, self.pose, self.zeros, self.zeros, self.zeros)
        batch_ray_ranges(*self.ray_args)
        return time.perf_counter() - tic

    def time(self) -> tuple[float, float]:
        """(rays, whole perception) in us of CPU time per episode-step (one round)."""
        batch = self.fresh()
        tic = time.process_time()
        for _ in range(BATCH_STEPS):
            batch.observe(self.oracle, self.ids, self.pose, self.zeros, self.zeros, self.zeros)
        whole = (time.process_time() - tic) / (BATCH_STEPS * BATCH) * 1e6
        tic = time.process_time()
        for _ in range(BATCH_STEPS):
            batch_ray_ranges(*self.ray_args)
        rays = (time.process_time() - tic) / (BATCH_STEPS * BATCH) * 1e6
        return rays, whole


def time_batched() -> tuple[dict[str, tuple[list[float], list[float]]], dict[str, float]]:
    """Per backend, the rounds' (rays, whole) us per episode-step; and first-call seconds."""
    step = BatchedStep()
    backends = ["numpy"]
    try:
        kernels.use("numba")
        backends.append("numba")
    except kernels.KernelsError as err:
        print(f"bench_lidar: {err}: numba rows left out", file=sys.stderr)
    first = {}
    for backend in backends:
        kernels.use(backend)
        first[backend] = step.first_call()
    rates: dict[str, tuple[list[float], list[float]]] = {b: ([], []) for b in backends}
    for _ in range(ROUNDS):
        for backend in backends:
            kernels.use(backend)
            rays, whole = step.time()
            rates[backend][0].append(rays)
            rates[backend][1].append(whole)
    kernels.use("numpy")
    return rates, first


def render_batched(
    rates: dict[str, tuple[list[float], list[float]]], first: dict[str, float]
) -> list[str]:
    """The batched section of the report."""
    lines = [
        "",
        f"## One batched lidar step: {BATCH} episodes, {N_CIRCLES} circles each (issue 12)",
        "",
        f"CPU time per episode-step, median of {ROUNDS} interleaved rounds of {BATCH_STEPS} "
        "steps; `--kernels numba` runs the compiled twins (fuzzynav.fast.rays), equal to "
        "numpy bit for bit.",
        "",
        "| kernels | ray casting [us] | whole perception [us] |",
        "|---|---:|---:|",
    ]
    for backend, (rays, whole) in rates.items():
        lines.append(
            f"| {backend} | {statistics.median(rays):.1f} | {statistics.median(whole):.1f} |"
        )
    if "numba" in rates:
        ratio = [statistics.median(rates["numpy"][i]) / statistics.median(rates["numba"][i])
                 for i in range(2)]  # fmt: skip
        best = statistics.median(rates["numba"][1])
        lines += [
            f"| numpy / numba | {ratio[0]:.1f} x | {ratio[1]:.1f} x |",
            "",
            f"Target (issue 12): at most {BATCH_TARGET:g} us per episode-step: whole perception "
            f"{best:.1f} us with numba, {'met' if best <= BATCH_TARGET else 'NOT met'}; "
            f"ray casting {statistics.median(rates['numba'][0]):.1f} us. "
            f"First call with numba (compilation or numba's cache): {first['numba']:.1f} s "
            f"wall (numpy: {first['numpy']:.2f} s).",
        ]
    lines += ["", "Per-round us (rays, whole):", ""]
    lines += [
        f"- {backend}: rays " + ", ".join(f"{r:.1f}" for r in rays)
        + "; whole " + ", ".join(f"{w:.1f}" for w in whole)
        for backend, (rays, whole) in rates.items()
    ]  # fmt: skip
    return lines


def run_irsim(python: str, circles: np.ndarray, poses: np.ndarray) -> dict[str, object]:
    """One IR-SIM worker run (one round); its JSON result."""
    spec = {
        "circles": circles.tolist(),
        "poses": poses.tolist(),
        "beams": LIDAR.n_beams,
        "range_min": LIDAR.range_min,
        "range_max": LIDAR.range_max,
        "scans": IRSIM_SCANS,
        "repeat": 1,
    }
    done = subprocess.run(
        [python, str(WORKER)],
        input=json.dumps(spec),
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
        cwd=HERE,
    )
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def agreement(circles: np.ndarray, poses: np.ndarray, irsim: dict[str, object]) -> str:
    """Max |ours - IR-SIM| over beams both hit, and hit/miss disagreements, at pose 0."""
    angles = np.asarray(irsim["angles"], dtype=float)
    theirs = np.asarray(irsim["ranges"], dtype=float)
    x, y, t = poses[0]
    dirs = np.column_stack((np.cos(angles), np.sin(angles)))
    ours = cast_rays(x, y, t, dirs, circles[:, 0], circles[:, 1], circles[:, 2], LIDAR.range_max)
    hit_ours = ours < LIDAR.range_max
    hit_theirs = theirs < LIDAR.range_max
    both = hit_ours & hit_theirs
    err = np.abs(ours[both] - theirs[both])
    bound = float(circles[:, 2].max()) * (1.0 - math.cos(math.pi / 64))
    return (
        f"{int(both.sum())} beams hit in both; |difference| median {np.median(err):.1e} m, "
        f"max {err.max():.1e} m; {int((hit_ours != hit_theirs).sum())} beams hit in one only. "
        f"IR-SIM's circles are 64-gons (shapely's default buffer), up to {bound:.1e} m inside "
        "the true circle radially, more along a beam that meets the surface obliquely"
    )


def render(
    rows: list[tuple[str, list[float]]],
    agree: str | None,
    machine: dict[str, str],
    batched: list[str],
) -> str:
    base = statistics.median(rows[-1][1]) if agree is not None else math.nan
    lines = [
        "# Lidar speed: fuzzynav against IR-SIM's lidar",
        "",
        f"Produced by `benchmarks/bench_lidar.py`: {LIDAR.n_beams} beams over 360 degrees,",
        f"{LIDAR.range_min:g}-{LIDAR.range_max:g} m, among {N_CIRCLES} circles (seed {SEED}),",
        f"cycling over {N_POSES} poses; median of {ROUNDS} interleaved rounds.",
        "",
        "| lidar | scans/s | ratio to IR-SIM |",
        "|---|---:|---:|",
    ]
    for label, rates in rows:
        med = statistics.median(rates)
        ratio = f"{med / base:.1f}" if agree is not None else "-"
        lines.append(f"| {label} | {med:,.0f} | {ratio} |")
    noisy = statistics.median(rows[0][1]) / base
    verdict = "met" if noisy >= TARGET else "NOT met"
    if agree is None:
        lines += ["", "IR-SIM left out (`--skip-irsim`): the ratios are not measured."]
    else:
        lines += [
            "",
            f"Target (issue 6): fuzzynav's lidar >= {TARGET:g} x IR-SIM's: {noisy:.1f} x "
            f"(with noise), {verdict}.",
            "",
            f"Agreement at the first pose: {agree}.",
        ]
    lines += batched
    lines += rounds_and_machine(rows, "scans/s", machine)
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_irsim_argument(parser)
    parser.add_argument("--out", type=Path, default=RESULTS, help="the Markdown report")
    parser.add_argument("--skip-irsim", action="store_true", help="leave IR-SIM's rows out")
    args = parser.parse_args()
    if not args.skip_irsim:
        check_interpreter(args.irsim_python, "bench_lidar")
    load_at_start = load_average()
    circles, poses = make_world(SEED)
    noisy: list[float] = []
    exact: list[float] = []
    theirs: list[float] = []
    result: dict[str, object] = {}
    for _ in range(ROUNDS):
        noisy.append(time_ours(circles, poses, noisy=True))
        exact.append(time_ours(circles, poses, noisy=False))
        if not args.skip_irsim:
            result = run_irsim(args.irsim_python, circles, poses)
            theirs.append(float(result["scans_per_second"][0]))  # type: ignore[index]
    rows = [
        ("fuzzynav `LIDAR.scan` (exact + noise)", noisy),
        ("fuzzynav `LIDAR.true_ranges` (exact, no noise)", exact),
    ]
    versions = {"fuzzynav": fuzzynav.__version__}
    agree = None
    if not args.skip_irsim:
        rows.append((f"IR-SIM {result['version']} `lidar2d.step` (no noise)", theirs))
        versions["ir-sim"] = str(result["version"])
        agree = agreement(circles, poses, result)
    rates, first = time_batched()
    machine = machine_description(load_at_start, versions)
    report = render(rows, agree, machine, render_batched(rates, first))
    print(report, end="")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(report, encoding="utf-8")
    print(f"written: {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
