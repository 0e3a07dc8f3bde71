"""``fuzzynav paper``: reproduce the paper's figures and test its claims in one command.

::

    fuzzynav paper [--out DIR] [--jobs J] [--perception oracle|sonar|lidar] [--faults SPEC]
                   [--bag-dir DIR [--bag-storage mcap|db3] [--ros-distro NAME]]
                   [--kernels numpy|numba]

Runs the six paper scenes with ``fuzzy`` (A), ``spf`` (B) and ``fajen-warren`` (C) in ``J``
worker processes (default: the number of CPUs) and writes into ``DIR`` (default
``out/paper``; created with its parents, an existing directory is written into and nothing
in it is deleted) everything SPEC section 9 lists: the panels ``A_a.png`` ... ``C_f.png``,
``trajectories.png``, the membership functions and decision surfaces of both fuzzy systems,
``speed_turn_rate.png``, ``animation_f.gif``, ``robustness.png`` (the robustness family of
SPEC 7), ``V_e.png`` (SPEC version 1's controller in scene e), ``summary.csv``,
``claims.md``, ``claims.json``, ``report.md`` and ``report.html``. Workers ignore SIGINT;
Ctrl-C stops the run with one line on stderr and exit code 130 (the files written so far
stay). The worker count is capped at the number of tasks and of CPUs. One progress line
per episode, family task and figure goes to stdout,
then the claims' verdicts and the time taken. A claim that FAILs is a result, not an error:
the exit code is 0 (2 for bad arguments, see :mod:`fuzzynav.cli`). With ``--perception
sonar|lidar`` (and ``--faults``) every controller perceives the obstacles through that
sensor instead of the paper's exact obstacle list, and the panels show its beams.
``--bag-dir DIR`` also writes each nominal episode as a ROS 2 bag, ``DIR/A_f-fuzzy.mcap``
and so on (:mod:`fuzzynav.ros.bagdir`; needs ``fuzzynav[ros]``, checked before any work);
each bag appears whole or not at all. ``--kernels numba`` computes the hot loops with
compiled twins in every worker (:mod:`fuzzynav.cli.kernels`; needs ``fuzzynav[fast]``).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from fuzzynav.cli.kernels import add_kernels_option, kernels_from_options
from fuzzynav.errors import FuzzynavError
from fuzzynav.limits import JOBS
from fuzzynav.ros.options import add_bag_dir_options, bag_dir_from_options
from fuzzynav.sensors.options import add_perception_options, perception_from_options

__all__ = ["PaperArgumentError", "handle", "register"]


class PaperArgumentError(FuzzynavError, ValueError):
    """A ``fuzzynav paper`` argument is invalid."""


def register(sub: Any) -> None:
    """Add the ``paper`` parser to the ``fuzzynav`` sub-parsers ``sub``."""
    parser = sub.add_parser(
        "paper",
        help="reproduce the paper: all figures, summary.csv, claims.md, report.html",
        description=(
            "Run the paper's six scenes with fuzzy (A), spf (B) and fajen-warren (C); write "
            "every figure, summary.csv, claims.md, report.md and a self-contained report.html."
        ),
    )
    parser.add_argument(
        "--out", metavar="DIR", default="out/paper", help="output directory (default: out/paper)"
    )
    parser.add_argument(
        "--jobs", metavar="J", type=int, default=None, help="worker processes (default: CPUs)"
    )
    add_perception_options(parser)
    add_bag_dir_options(parser)
    add_kernels_option(parser)
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Reproduce the paper as ``args`` says; return the exit code (0, whatever the claims)."""
    from fuzzynav.experiments.paper import reproduce  # noqa: PLC0415

    jobs = args.jobs
    if jobs is not None and jobs < 1:
        raise PaperArgumentError(f"--jobs: expected an integer >= 1, got {jobs}")
    if jobs is not None:
        JOBS.check(jobs, "--jobs")
    kernels_from_options(args)  # numba missing: one line, exit 2; workers inherit it
    perception_from_options(args)  # bad --perception / --faults: exit 2 before any work
    bags = bag_dir_from_options(args)  # None without --bag-dir; no rosbags: one line, exit 2

    def say(line: str) -> None:
        print(line, flush=True)

    try:
        result = reproduce(
            args.out,
            jobs=jobs,
            progress=say,
            perception=args.perception,
            faults=args.faults,
            bags=bags,
        )
    except KeyboardInterrupt:
        print(
            f"fuzzynav paper: interrupted; the files written so far are in {args.out}",
            file=sys.stderr,
            flush=True,
        )
        return 130
    finally:
        if bags is not None:
            bags.clean()  # a worker stopped mid-bag leaves no partial bag
    for claim in result.claims:
        print(
            f"claim {claim.number}: {claim.verdict} (nominal "
            f"{'holds' if claim.nominal_holds else 'fails'}, family "
            f"{100 * claim.family_fraction:.0f} % of {len(claim.cases)})  {claim.decision}"
        )
    passed = sum(c.passed for c in result.claims)
    t = result.timings
    workers = f"{result.jobs} worker{'s' if result.jobs != 1 else ''}"
    verdicts = (
        f"{passed}/{len(result.claims)} claims PASS"
        if result.claims
        else f"claims not decided (perception {args.perception}: SPEC 7's claims are about "
        "the paper's oracle setting)"
    )
    print(
        f"{verdicts}; {len(result.files)} files in "
        f"{result.out} ({t['total']:.1f} s on {workers}: episodes "
        f"{t['simulations']:.1f} s, figures {t['figures']:.1f} s); open "
        f"{result.out / 'report.html'}"
    )
    if bags is not None:
        print(f"{len(result.runs)} bags ({bags.storage}) in {bags.directory}")
    return 0
