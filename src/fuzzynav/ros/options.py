"""The ``--bag``, ``--bag-dir``, ``--ros-distro`` and ``--cmd-vel-stamped`` options.

``add_bag_options(parser)`` adds them to ``run``; ``bag_from_options(args, perception)``
checks them before anything is simulated (the suffix, the distribution, that ``rosbags``
is installed: each a one-line error, exit code 2) and returns a :class:`BagRequest` whose
``perception`` records the scans, or ``None`` without ``--bag``.
``add_bag_dir_options(parser)`` and ``bag_dir_from_options(args)`` do the same for the
commands of many episodes (``paper``, ``bench``: one bag per episode, a
:class:`~fuzzynav.ros.bagdir.BagDir`). Importing this module does not import ``rosbags``.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fuzzynav.ros import require
from fuzzynav.ros.bag import BagOptions, storage_of
from fuzzynav.ros.bagdir import BAG_STORAGES, BagDir, write_recorded
from fuzzynav.ros.messages import DEFAULT_DISTRO, DISTROS, typestore
from fuzzynav.ros.record import RecordingPerception
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim.simulate import PerceptionSource
from fuzzynav.sim.trajectory import Trajectory

__all__ = [
    "BagRequest",
    "add_bag_dir_options",
    "add_bag_options",
    "bag_dir_from_options",
    "bag_from_options",
]


def add_bag_options(parser: Any) -> None:
    """Add ``--bag FILE``, ``--ros-distro NAME`` and ``--cmd-vel-stamped`` to ``parser``."""
    parser.add_argument(
        "--bag",
        metavar="FILE",
        help="also write the run as a ROS 2 bag: FILE.mcap, FILE.db3 (sqlite3), or a "
        "directory name (rosbag2 directory); needs fuzzynav[ros]; see docs/ros2.md",
    )
    _add_message_options(parser)


def add_bag_dir_options(parser: Any) -> None:
    """Add ``--bag-dir DIR``, ``--bag-storage``, ``--ros-distro``, ``--cmd-vel-stamped``."""
    parser.add_argument(
        "--bag-dir",
        metavar="DIR",
        help="also write every episode as a ROS 2 bag in DIR (one per episode); needs "
        "fuzzynav[ros]; see docs/ros2.md",
    )
    parser.add_argument(
        "--bag-storage",
        choices=tuple(BAG_STORAGES),
        default="mcap",
        help="storage of the --bag-dir bags: mcap (default) or db3 (sqlite3)",
    )
    _add_message_options(parser)


def _add_message_options(parser: Any) -> None:
    parser.add_argument(
        "--ros-distro",
        metavar="NAME",
        default=DEFAULT_DISTRO,
        help=f"message definitions of the bag: {', '.join(DISTROS)} ({DEFAULT_DISTRO})",
    )
    parser.add_argument(
        "--cmd-vel-stamped",
        action="store_true",
        help="write /cmd_vel as geometry_msgs/msg/TwistStamped (default: Twist)",
    )


@dataclass(frozen=True, slots=True, eq=False)
class BagRequest:
    """A checked ``--bag`` request: where, how, and the perception that records scans."""

    path: Path
    options: BagOptions
    perception: RecordingPerception

    def write(
        self,
        path: str | os.PathLike[str],
        trajectory: Trajectory,
        scenario: Scenario,
        **info: object,
    ) -> Path:
        """Write the bag of a run made with :attr:`perception` (``info``: JSON extras)."""
        return write_recorded(path, trajectory, scenario, self.perception, self.options, **info)


def bag_from_options(args: argparse.Namespace, perception: PerceptionSource) -> BagRequest | None:
    """The checked request of ``--bag`` (``None`` without it); see the module docstring."""
    bag = getattr(args, "bag", None)
    if bag is None:
        return None
    storage_of(bag)
    distro = getattr(args, "ros_distro", DEFAULT_DISTRO)
    require("rosbags.rosbag2", "--bag")
    typestore(distro)
    options = BagOptions(distro, bool(getattr(args, "cmd_vel_stamped", False)))
    return BagRequest(Path(bag), options, RecordingPerception(perception))


def bag_dir_from_options(args: argparse.Namespace) -> BagDir | None:
    """The checked, prepared :class:`BagDir` of ``--bag-dir`` (``None`` without it).

    Checked before any work: that ``rosbags`` is installed, the distribution, and that the
    directory can be created and written (each a one-line error, exit code 2).
    """
    directory = getattr(args, "bag_dir", None)
    if directory is None:
        return None
    require("rosbags.rosbag2", "--bag-dir")
    distro = getattr(args, "ros_distro", DEFAULT_DISTRO)
    typestore(distro)
    options = BagOptions(distro, bool(getattr(args, "cmd_vel_stamped", False)))
    bags = BagDir(Path(directory), str(getattr(args, "bag_storage", "mcap")), options)
    bags.prepare()
    return bags
