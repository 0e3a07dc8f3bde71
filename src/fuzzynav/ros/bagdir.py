"""One bag per episode: ``fuzzynav paper --bag-dir DIR`` and ``fuzzynav bench --bag-dir DIR``.

A :class:`BagDir` says where and how (storage, distribution, ``/cmd_vel`` type) the bags
go; it is a small frozen value, so it travels to worker processes with the tasks, and
each worker writes the bags of its own episodes with the one writer of ``run --bag``
(:func:`fuzzynav.ros.bag.write_bag`, which writes to a temporary name and renames the
finished bag into place). The names:

* ``paper``: ``<panel>_<scene>-<controller>.<ext>``, e.g. ``A_f-fuzzy.mcap`` (the panel
  figure's stem, then the controller: ``B_c-spf``, ``C_a-fajen-warren``, ``V_e-fuzzy``);
* ``bench``: ``world-<index>-<controller>.<ext>``, the world's index zero-padded to five
  digits (``world-00012-dwa.mcap``), so the files sort by world.

A worker terminated mid-bag (Ctrl-C, an error elsewhere) leaves its temporary directory
``.<name>.partial-<pid>``; :meth:`BagDir.clean` removes those, so no half-written bag
stays. Scans: a single episode records them through
:class:`~fuzzynav.ros.record.RecordingPerception`; a batched one through
:class:`BatchScans`, the ``observed`` hook of :func:`fuzzynav.sim.batch.simulate_batch`.
Importing this module does not import ``rosbags``.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fuzzynav.outdir import check_writable, prepare_out_dir
from fuzzynav.ros.bag import BagOptions, write_bag
from fuzzynav.ros.record import RecordingPerception
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sensors.scan import Scan
from fuzzynav.sim.simulate import PerceptionSource
from fuzzynav.sim.trajectory import Trajectory

__all__ = ["BAG_STORAGES", "BagDir", "BatchScans", "write_recorded"]

#: ``--bag-storage`` choices -> file suffix.
BAG_STORAGES = {"mcap": ".mcap", "db3": ".db3"}


def write_recorded(
    path: str | os.PathLike[str],
    trajectory: Trajectory,
    scenario: Scenario,
    perception: RecordingPerception,
    options: BagOptions,
    **info: object,
) -> Path:
    """Write the bag of a run simulated through ``perception`` (``info``: JSON extras)."""
    scans = perception.scans if perception.name != "oracle" else None
    extra: dict[str, object] = {"perception": perception.name, **info}
    faults = getattr(perception.inner, "faults", None)
    if faults is not None:
        extra["faults"] = faults.describe()
    return write_bag(path, trajectory, scenario, scans=scans, options=options, info=extra)


@dataclass(frozen=True, slots=True)
class BagDir:
    """Where the bags of many episodes go (module docstring).

    Attributes:
        directory: the bag directory (created by :meth:`prepare`).
        storage: ``"mcap"`` (default) or ``"db3"`` (rosbag2's SQLite 3 storage).
        options: distribution and ``/cmd_vel`` type.
    """

    directory: Path
    storage: str = "mcap"
    options: BagOptions = field(default_factory=BagOptions)

    def path(self, name: str) -> Path:
        """The bag file of episode ``name`` (``"A_f-fuzzy"`` -> ``DIR/A_f-fuzzy.mcap``)."""
        return self.directory / f"{name}{BAG_STORAGES[self.storage]}"

    def prepare(self) -> None:
        """Create the directory and check that a file can be written there (one line)."""
        prepare_out_dir(self.directory, option="--bag-dir")
        check_writable(self.directory, option="--bag-dir")

    def clean(self) -> None:
        """Remove the temporary directories of bags whose writer was stopped."""
        for partial in self.directory.glob(".*.partial-*"):
            shutil.rmtree(partial, ignore_errors=True)

    @staticmethod
    def recording(perception: PerceptionSource | None) -> RecordingPerception:
        """``perception`` (``None``: oracle) wrapped so that its scans are kept."""
        if perception is None:
            from fuzzynav.sensors import make_perception  # noqa: PLC0415

            perception = make_perception("oracle")
        return RecordingPerception(perception)

    def write_single(
        self,
        name: str,
        trajectory: Trajectory,
        scenario: Scenario,
        perception: RecordingPerception,
        **info: object,
    ) -> Path:
        """Write episode ``name``, simulated alone through :meth:`recording`'s perception."""
        return write_recorded(
            self.path(name), trajectory, scenario, perception, self.options, **info
        )

    @staticmethod
    def batch_scans(n: int) -> BatchScans:
        """A recorder of the scans of a batch of ``n`` episodes (``observed`` hook)."""
        return BatchScans(n)

    def write_batched(
        self,
        name: str,
        trajectory: Trajectory,
        scenario: Scenario,
        scans: list[Scan] | None,
        **info: object,
    ) -> Path:
        """Write episode ``name`` of a batch (``scans``: :meth:`BatchScans.of`)."""
        return write_bag(
            self.path(name), trajectory, scenario, scans=scans, options=self.options, info=info
        )


@dataclass(eq=False)
class BatchScans:
    """The scans of a batched sensor run, per episode in step order (``observed`` hook).

    Called as ``recorder(k, ids, obs)`` by :func:`~fuzzynav.sim.batch.simulate_batch`:
    row ``j`` of a sensor observation is episode ``ids[j]``'s scan at step ``k``, the
    one :meth:`SensorBatchObservation.row
    <fuzzynav.sensors.batched.SensorBatchObservation.row>` attaches. Oracle
    observations carry no scan and record nothing.
    """

    n: int
    scans: list[list[Scan]] = field(init=False)

    def __post_init__(self) -> None:
        self.scans = [[] for _ in range(self.n)]

    def __call__(self, k: int, ids: np.ndarray[Any, Any], obs: Any) -> None:
        ranges = getattr(obs, "scan_ranges", None)
        if ranges is None:
            return
        valid, sensor = obs.scan_valid, obs.sensor
        for j, episode in enumerate(ids.tolist()):
            self.scans[episode].append(sensor.make_scan(ranges[j].copy(), valid[j].copy()))

    def of(self, episode: int) -> list[Scan] | None:
        """Episode ``episode``'s scans (``None`` when none were recorded: oracle)."""
        return self.scans[episode] or None
