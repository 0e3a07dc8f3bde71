"""Timing and machine-description helpers shared by the benchmarks.

The child-process helpers (:func:`unpack`, :func:`child`, :func:`verdict`) serve the
before/after scripts of issue 12 (``bench_targets.py``, ``profile_speed.py``): a git
revision unpacked beside this tree and run in child processes, CPU time measured from the
children's ``os.times``.

(``fuzzylite_worker.py`` runs in another interpreter and keeps its own copy of
:func:`median_call_seconds`, so that it imports nothing from this project.)
"""

from __future__ import annotations

import argparse
import cProfile
import datetime
import io
import os
import platform
import pstats
import statistics
import subprocess
import sys
import tarfile
import time
import timeit
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

__all__ = [
    "child",
    "cprofile_top",
    "load_average",
    "machine_description",
    "median_block_seconds",
    "median_call_seconds",
    "once_seconds",
    "steps_per_cpu",
    "unpack",
    "verdict",
]

T = TypeVar("T")

_ENV_OF_INTEREST = (
    "OPENBLAS_CORETYPE",
    "OPENBLAS_NUM_THREADS",
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
)
"""Environment variables that can change numpy's speed; printed, never changed."""


def median_call_seconds(fn: Callable[[], object], repeats: int, min_time: float) -> float:
    """Median wall-clock seconds per call of ``fn``.

    The loop count is doubled until one timeit run takes at least ``min_time`` seconds,
    then ``repeats`` runs are timed and the median per-call time is returned.
    """
    timer = timeit.Timer(fn)
    number = 1
    while timer.timeit(number) < min_time:
        number *= 2
    return statistics.median(t / number for t in timer.repeat(repeats, number))


def median_block_seconds(fn: Callable[[T], object], blocks: Sequence[Sequence[T]]) -> float:
    """Median wall-clock seconds of ``[fn(x) for x in block]`` over ``blocks``.

    Timing a long loop in blocks and taking the median block keeps a burst of work by
    another process from inflating the result.
    """
    times = []
    for block in blocks:
        start = time.perf_counter()
        for x in block:
            fn(x)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def once_seconds(fn: Callable[[], object], repeats: int) -> float:
    """Median wall-clock seconds of ``repeats`` single calls of ``fn`` (for long calls)."""
    return statistics.median(timeit.repeat(fn, number=1, repeat=repeats))


def _cpu_model() -> str:
    """The CPU model from /proc/cpuinfo (``platform.processor()`` where that is absent)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def load_average() -> str:
    """The 1, 5 and 15 minute load averages, e.g. ``"0.52 0.31 0.20"``."""
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def machine_description(load_at_start: str, extra: dict[str, str] | None = None) -> dict[str, str]:
    """What the numbers were measured on: CPU, cores, load, Python, numpy, env, date."""
    affinity = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    description = {
        "date (UTC)": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M"),
        "cpu": _cpu_model(),
        "cores": f"{os.cpu_count()} logical ({affinity} usable by this process)",
        "python": f"{platform.python_version()} ({sys.executable})",
        "numpy": np.__version__,
        "load average (1, 5, 15 min)": f"{load_at_start} at the start, {load_average()} at the end",
        "niceness of this process": str(os.nice(0)),
        "environment": ", ".join(
            f"{name}={os.environ.get(name, '(unset)')}" for name in _ENV_OF_INTEREST
        ),
    }
    description.update(extra or {})
    return description


IRSIM_PYTHON = Path(__file__).resolve().parents[2] / ".venv-irsim" / "bin" / "python"
"""IR-SIM's interpreter, in the venv that ``make bench`` creates (``.venv-irsim``)."""


def add_irsim_argument(parser: argparse.ArgumentParser) -> None:
    """``--irsim-python`` (default: ``$FUZZYNAV_IRSIM_PYTHON`` or :data:`IRSIM_PYTHON`)."""
    parser.add_argument(
        "--irsim-python",
        default=os.environ.get("FUZZYNAV_IRSIM_PYTHON", str(IRSIM_PYTHON)),
        help="the interpreter of IR-SIM's venv (made by `make bench`)",
    )


def check_interpreter(python: str, who: str) -> None:
    """Stop with one line when IR-SIM's interpreter is missing."""
    if not Path(python).exists():
        raise SystemExit(f"{who}: IR-SIM interpreter {python} not found; run `make bench`")


def rounds_and_machine(
    rows: Sequence[tuple[str, Sequence[float]]], unit: str, machine: dict[str, str]
) -> list[str]:
    """The report's closing lines: the rate of every round, then the machine."""
    lines = ["", f"Per-round {unit}:", ""]
    lines += [f"- {label}: " + ", ".join(f"{r:,.0f}" for r in rates) for label, rates in rows]
    lines += ["", "Machine:", ""]
    lines += [f"- {key}: {value}" for key, value in machine.items()]
    return lines


def unpack(ref: str, into: Path, root: Path) -> Path:
    """``git archive REF src benchmarks`` of the repository ``root`` unpacked into ``into``.

    Returns the unpacked ``src`` directory (put it first on ``PYTHONPATH``).
    """
    data = subprocess.run(
        ["git", "-C", str(root), "archive", "--format=tar", ref, "src", "benchmarks"],
        check=True,
        capture_output=True,
    ).stdout
    tar_path = into / "tree.tar"
    tar_path.write_bytes(data)
    with tarfile.open(tar_path) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def child(
    src: Path, argv: list[str], cwd: Path | None = None, kernels: str | None = None
) -> tuple[str, float, float]:
    """Run ``argv`` with ``src`` first on PYTHONPATH: (stdout, wall s, CPU s of the child).

    ``kernels`` sets ``$FUZZYNAV_KERNELS`` for the child (``numpy`` or ``numba``; a tree
    older than the switch ignores it).
    """
    env = {**os.environ, "PYTHONPATH": str(src)}
    if kernels is not None:
        env["FUZZYNAV_KERNELS"] = kernels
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
    """``MET`` / ``NOT MET`` (``estimated ... (scaled)`` when measured on a smaller size)."""
    if value is None:
        return "not measured"
    if value <= target:
        return "estimated met (scaled)" if scaled else "MET"
    return "estimated NOT met (scaled)" if scaled else "NOT MET"


def steps_per_cpu(run: Callable[[], list[Any]]) -> tuple[int, float, list[Any]]:
    """``run()`` (trajectories): its robot-steps, the process CPU seconds it took, and them."""
    tic = time.process_time()
    trajectories = run()
    cpu = time.process_time() - tic
    return sum(len(t) - 1 for t in trajectories), cpu, trajectories


def cprofile_top(run: Callable[[], object], title: str, lines: int = 12) -> str:
    """A markdown section: cProfile's ``lines`` top functions by own time of ``run()``."""
    prof = cProfile.Profile()
    prof.runcall(run)
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(lines)
    body = "\n".join(line for line in out.getvalue().splitlines() if line.strip())
    return f"## {title}\n\n```\n{body}\n```\n"
