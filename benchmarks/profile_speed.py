"""cProfile (CPU-time clock) of simulate_batch, before and after issue 12's speed work.

Run::

    .venv/bin/python benchmarks/profile_speed.py [--before 40d6b25] [--worlds 20]

For dwa and vfh with oracle perception and fuzzy with lidar, on worlds ``0..N-1`` of seed 0
in one batch: the top functions by own CPU time of the package at git revision ``--before``
(unpacked by ``git archive``) and of this tree, each in a child process. Writes
``benchmarks/results/profile_speed.md``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from peers.timing import child, unpack

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"

SNIPPET = r"""
import cProfile, io, pstats, sys, time
import numpy as np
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
prof = cProfile.Profile(time.process_time)
prof.runcall(simulate_batch, scenarios, make_controller(name), **kw)
out = io.StringIO()
pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(12)
root = sys.argv[4]
print("\n".join(l.replace(root, "") for l in out.getvalue().splitlines() if l.strip()))
"""

CASES = (("dwa", "oracle"), ("vfh", "oracle"), ("fuzzy", "lidar"))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="40d6b25")
    parser.add_argument("--worlds", type=int, default=20)
    args = parser.parse_args()
    lines = [
        "# cProfile of simulate_batch, before and after (top functions by own CPU time)",
        "",
        f"`.venv/bin/python benchmarks/profile_speed.py --before {args.before} "
        f"--worlds {args.worlds}`: worlds 0..{args.worlds - 1} of seed 0 in one batch; "
        "cProfile with the process CPU-time clock (the machine was loaded; read the shares).",
        "",
    ]
    with tempfile.TemporaryDirectory(prefix="fuzzynav-profile-") as tmp:
        (Path(tmp) / "before").mkdir()
        trees = {"before": unpack(args.before, Path(tmp) / "before", ROOT),
                 "after": Path(__file__).resolve().parent.parent / "src"}  # fmt: skip
        for name, perception in CASES:
            for who, src in trees.items():
                argv = [sys.executable, "-c", SNIPPET, name, perception, str(args.worlds),
                        str(src) + "/"]  # fmt: skip
                text = child(src, argv)[0]
                lines += [f"## {name}, {perception}, {who}", "", "```", text, "```", ""]
                print(lines[-4][:2000], flush=True)
    (RESULTS / "profile_speed.md").write_text("\n".join(lines), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
