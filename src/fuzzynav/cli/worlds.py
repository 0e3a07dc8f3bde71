"""``fuzzynav worlds``: write seeded random worlds as scenario files (SPEC section 11).

::

    fuzzynav worlds --n N [--seed S] --out DIR [--obstacles K | K1-K2]
                    [--width W] [--height H] [--r-min R] [--r-max R] [--random-start-goal]

Writes ``DIR/world_0000.toml`` ... (scenario TOML that ``fuzzynav run`` takes; each with a
``[meta]`` table: generator, seed, world index, difficulty and shortest path length) and
``DIR/index.csv`` (one row per world: ``world, file, seed, obstacles, density,
narrowest_gap, shortest_path, straight_line, path_ratio, attempts``; floats in full
precision). ``DIR`` is created with its parents; existing world files of the same names
are replaced, nothing else is touched. Every file is written to a temporary name and then
renamed, so an interrupted run leaves no half-written file. One summary line goes to
stdout. Bad input: exit code 2 with one line on stderr.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
import re
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from fuzzynav import limits
from fuzzynav.cli.progress import Heartbeat, Reporter
from fuzzynav.errors import FuzzynavError, InputValueError
from fuzzynav.outdir import first_missing, prepare_out_dir, remove_empty
from fuzzynav.scenarios.writer import scenario_to_toml
from fuzzynav.worlds.families import check_family, family_generate
from fuzzynav.worlds.generator import GeneratedWorld, WorldGenerationError, WorldSpec
from fuzzynav.worlds.measures import MEASURE_COLUMNS
from fuzzynav.worlds.png import grid_png

_MAX_SEED = 2**53  # seeds are written into [meta] as TOML numbers: exact up to 2**53

__all__ = ["INDEX_COLUMNS", "WorldsInputError", "handle", "parse_obstacles", "register"]

INDEX_COLUMNS = (
    "world",
    "file",
    "seed",
    "obstacles",
    "density",
    "narrowest_gap",
    "shortest_path",
    "straight_line",
    "path_ratio",
    "attempts",
)
FAMILY_COLUMNS = (*INDEX_COLUMNS, "family", *MEASURE_COLUMNS)
"""``index.csv``'s columns for a family beside ``circles``."""
_RANGE = re.compile(r"^\s*(\d+)\s*(?:[-:]\s*(\d+)\s*)?$")


class WorldsInputError(FuzzynavError, ValueError):
    """A ``fuzzynav worlds`` argument is invalid."""


def parse_obstacles(text: str) -> tuple[int, int]:
    """``"8"`` -> ``(8, 8)``; ``"4-12"`` or ``"4:12"`` -> ``(4, 12)`` (inclusive)."""
    match = _RANGE.match(text)
    if not match:
        raise WorldsInputError(
            f"worlds: --obstacles: expected an integer K or a range K1-K2, got {text!r}"
        )
    low = int(match[1])
    high = int(match[2]) if match[2] is not None else low
    if high < low:
        raise WorldsInputError(f"worlds: --obstacles: expected K1 <= K2, got {text!r}")
    return low, high


def register(sub: Any) -> None:
    """Add the ``worlds`` parser to the ``fuzzynav`` sub-parsers ``sub``."""
    parser = sub.add_parser(
        "worlds",
        help="write seeded random worlds as scenario files, with an index.csv",
        description=(
            "Draw N random worlds (circles in a walled field, a free path guaranteed) and "
            "write them as scenario TOML files with their difficulty and shortest path."
        ),
    )
    parser.add_argument("--n", type=int, required=True, metavar="N", help="number of worlds")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed (default 0)")
    parser.add_argument("--out", required=True, metavar="DIR", help="output directory")
    parser.add_argument(
        "--obstacles", default="8", metavar="K", help="obstacles per world: K or K1-K2 (8)"
    )
    defaults = WorldSpec()
    parser.add_argument("--width", type=float, default=defaults.width, help="field width [m]")
    parser.add_argument("--height", type=float, default=defaults.height, help="field height [m]")
    parser.add_argument("--r-min", type=float, default=defaults.r_min, help="min radius [m]")
    parser.add_argument("--r-max", type=float, default=defaults.r_max, help="max radius [m]")
    parser.add_argument(
        "--random-start-goal", action="store_true", help="draw the start and the goal too"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    parser.add_argument(
        "--family",
        default="circles",
        help="world family: circles (default), walled, corridor, utrap or barn (docs/worlds.md)",
    )
    parser.set_defaults(handler=handle)


#: The flag of each WorldSpec field the command line sets, for messages.
FLAGS = {
    "width": "--width",
    "height": "--height",
    "margin": "--width",
    "n_min": "--obstacles",
    "n_max": "--obstacles",
    "r_min": "--r-min",
    "r_max": "--r-max",
}
_FIELD = re.compile(r"\b(" + "|".join(FLAGS) + r")\b")


def _check_flags(args: argparse.Namespace, low: int, high: int) -> None:
    """Each number finite and in range, and what they drive within its ceiling."""
    for flag, value in (("--width", args.width), ("--height", args.height)):
        if not (math.isfinite(value) and value > 0):
            raise WorldsInputError(f"worlds: {flag}: expected a number > 0, got {value!r}")
    for flag, value in (("--r-min", args.r_min), ("--r-max", args.r_max)):
        if not (math.isfinite(value) and value > 0):
            raise WorldsInputError(f"worlds: {flag}: expected a number > 0, got {value!r}")
    limits.EXTENT.check(args.width, "worlds: --width")
    limits.EXTENT.check(args.height, "worlds: --height")
    cell = WorldSpec().cell
    cells = math.ceil(args.width / cell) * math.ceil(args.height / cell)
    limits.GRID_CELLS.check(
        cells, "worlds: --width x --height", how=f"(width / {cell:g} m) x (height / {cell:g} m)"
    )
    limits.OBSTACLES.check(high, "worlds: --obstacles")
    needed = low * math.pi * args.r_min**2
    if needed > args.width * args.height:
        raise WorldsInputError(
            f"worlds: --obstacles {low}: {low} circles of radius >= {args.r_min:g} m (--r-min) "
            f"cover {needed:.4g} m^2, more than the {args.width:g} x {args.height:g} m field"
        )


def _spec(args: argparse.Namespace) -> WorldSpec:
    low, high = parse_obstacles(str(args.obstacles))
    _check_flags(args, low, high)
    width = float(args.width)
    margin = WorldSpec().margin if width > 2.0 * WorldSpec().margin else 0.25 * width
    try:
        return WorldSpec(
            width=width,
            height=float(args.height),
            margin=margin,
            n_min=low,
            n_max=high,
            r_min=float(args.r_min),
            r_max=float(args.r_max),
            random_start_goal=bool(args.random_start_goal),
        )
    except WorldGenerationError as exc:  # "WorldSpec.r_max: ..." in the user's terms
        text = str(exc)
        name, _, rest = text.removeprefix("WorldSpec.").partition(": ")
        if name not in FLAGS:
            raise
        rest = _FIELD.sub(lambda m: FLAGS[m[1]], rest)
        raise WorldsInputError(f"worlds: {FLAGS[name]}: {rest}") from None


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def index_row(world: GeneratedWorld, file: str) -> dict[str, object]:
    """One ``index.csv`` row (floats as ``repr``: they read back exactly).

    A world of a family beside ``circles`` also has ``family`` and BARN's five measures
    (:data:`FAMILY_COLUMNS`).
    """
    d = world.difficulty
    extra: dict[str, object] = {}
    if world.measures is not None:
        extra["family"] = str(world.scenario.meta.get("family", ""))
        extra.update({k: repr(v) for k, v in world.measures.as_dict().items()})
    return {
        "world": world.index,
        "file": file,
        "seed": world.seed,
        "obstacles": len(world.scenario.obstacles),
        "density": repr(d.density),
        "narrowest_gap": repr(d.narrowest_gap),
        "shortest_path": repr(d.shortest_path),
        "straight_line": repr(d.straight_line),
        "path_ratio": repr(d.path_ratio),
        "attempts": world.attempts,
        **extra,
    }


def handle(args: argparse.Namespace) -> int:
    """Run ``fuzzynav worlds`` (see the module docstring); return the exit code."""
    if args.n < 0:
        raise WorldsInputError(f"worlds: --n: expected an integer >= 0, got {args.n}")
    limits.WORLDS.check(args.n, "worlds: --n")
    if not 0 <= args.seed <= _MAX_SEED:
        seed = limits.format_amount(args.seed)
        raise WorldsInputError(f"worlds: --seed: expected an integer in [0, 2**53], got {seed}")
    spec = _spec(args)
    family = str(getattr(args, "family", "circles"))
    try:
        check_family(family)
    except InputValueError as exc:
        raise WorldsInputError(f"worlds: {exc}") from None
    created = first_missing(args.out)
    out = prepare_out_dir(args.out, option="worlds: --out")
    report = Reporter("worlds", quiet=bool(args.quiet))
    tic = time.perf_counter()
    buffer = io.StringIO()
    columns = INDEX_COLUMNS if family == "circles" else FAMILY_COLUMNS
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    done = [0]
    try:
        with Heartbeat(report, lambda: f"drawing world {done[0] + 1}/{args.n}"):
            for index in range(args.n):
                world = family_generate(family, spec, args.seed, index)
                name = f"{world.scenario.name}.toml"
                scenario = world.scenario
                if scenario.grid_map is not None:  # the map as a PNG beside the TOML
                    image = f"{scenario.name}.png"
                    _atomic_write_bytes(out / image, grid_png(scenario.grid_map))
                    grid = replace(scenario.grid_map, image=image)
                    scenario = replace(scenario, grid_map=grid)
                _atomic_write(out / name, scenario_to_toml(scenario))
                writer.writerow(index_row(world, name))
                done[0] += 1
        _atomic_write(out / "index.csv", buffer.getvalue())
    finally:
        remove_empty(out, created)
    elapsed = time.perf_counter() - tic
    rate = args.n / elapsed if elapsed > 0 else float("inf")
    print(f"wrote {args.n} worlds (seed {args.seed}) to {out} in {elapsed:.2f} s ({rate:.0f}/s)")
    return 0
