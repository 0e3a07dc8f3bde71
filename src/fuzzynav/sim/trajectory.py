"""The record of one episode, :class:`Trajectory`, and its CSV and NPZ files (SPEC 13).

Rows are control instants ``k = 0 .. K`` (``t_0 = 0`` is the start, ``K`` steps). Row ``k``
holds the pose at ``t_k`` and the command applied during ``[t_k, t_k+1)`` together with the
controller's internals and the controller's compute time for that command. The last row
(the terminal pose) has no step after it: it repeats the last applied command and internals
(zero-order hold, so a step plot ends cleanly) with ``compute_us = 0``; a one-row trajectory
(the episode ended at its start) has ``v = omega = 0``. Metrics use rows ``0 .. K-1`` for
commands.

CSV file (SPEC 13, version 2): plain CSV that ``pandas.read_csv`` and ``csv.DictReader``
read with no options; the header is the first line, then one row per control instant,
every float written with ``repr`` so it reads back bit for bit (``nan`` marks an internal
the controller did not report at that step)::

    t,x,y,theta,v,omega,compute_us,d_g,...
    0.0,0.0,0.0,0.0,0.3,0.0,12.5,4.0,...

The metadata go into a sidecar JSON file beside it, the CSV's path with the suffix
``.json`` (``trajectory.csv`` -> ``trajectory.json``)::

    {"fuzzynav-trajectory": 2, "outcome": "reached", "scenario": "paper/a",
     "controller": "fuzzy", "columns": ["t", "x", ...]}

:meth:`Trajectory.load_csv` reads both; it still reads version 1's single file (leading
``# key: value`` comment lines, JSON-encoded values, then the header).
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import FuzzynavError, UnknownNameError, did_you_mean
from fuzzynav.robot.models import MODELS

__all__ = [
    "BASE_COLUMNS",
    "COMPUTE_COLUMN",
    "OUTCOMES",
    "Trajectory",
    "TrajectoryFileError",
]

FloatArray = NDArray[np.float64]

OUTCOMES = ("reached", "collision", "timeout", "stuck")
BASE_COLUMNS = ("t", "x", "y", "theta", "v", "omega")
COMPUTE_COLUMN = "compute_us"
_FORMAT_KEY = "fuzzynav-trajectory"
_FORMAT_VERSION = 2
_LEGACY_VERSION = 1  # metadata as leading comment lines in the CSV itself
_META_KEYS = ("outcome", "scenario", "controller")


class TrajectoryFileError(FuzzynavError, ValueError):
    """A trajectory file is missing or malformed; the message names the file and line."""


@dataclass(frozen=True, slots=True, eq=False)
class Trajectory:
    """One episode: columns of equal length, one row per control instant.

    Attributes:
        outcome: one of ``reached``, ``collision``, ``timeout``, ``stuck``.
        scenario_name: the scenario's name.
        controller_name: the controller's name.
        data: read-only mapping column name -> read-only float array, shape ``(rows,)``;
            always holds ``t, x, y, theta, v, omega`` (s, m, m, rad, m/s, rad/s).
        robot: the robot's kinematic model (:data:`fuzzynav.robot.models.MODELS`); the
            sidecar records it (key ``robot``) when it is not ``unicycle``, and a steered
            model's trajectory has the steering angle as column ``steer`` [rad].
    """

    outcome: str
    scenario_name: str
    controller_name: str
    data: Mapping[str, FloatArray]
    robot: str = "unicycle"

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise FuzzynavError(
                f"Trajectory: expected outcome in {OUTCOMES}, got {self.outcome!r}"
                + did_you_mean(self.outcome, OUTCOMES)
            )
        missing = [c for c in BASE_COLUMNS if c not in self.data]
        if missing:
            raise FuzzynavError(f"Trajectory: expected columns {BASE_COLUMNS}, missing {missing}")
        frozen: dict[str, FloatArray] = {}
        rows = None
        for name, values in self.data.items():
            arr = np.array(values, dtype=np.float64)  # a private copy
            if arr.ndim != 1 or (rows is not None and arr.shape[0] != rows):
                raise FuzzynavError(
                    f"Trajectory: expected 1-d columns of {rows} rows, got {name!r} of "
                    f"shape {arr.shape}"
                )
            rows = arr.shape[0]
            arr.setflags(write=False)
            frozen[str(name)] = arr
        if not rows:
            raise FuzzynavError("Trajectory: expected at least one row (the start), got 0")
        object.__setattr__(self, "data", MappingProxyType(frozen))

    # -- access ---------------------------------------------------------------------------
    def __len__(self) -> int:
        return int(self.data["t"].shape[0])

    @property
    def columns(self) -> tuple[str, ...]:
        """Column names in file order."""
        return tuple(self.data)

    def __getitem__(self, name: str) -> FloatArray:
        try:
            return self.data[name]
        except KeyError:
            raise UnknownNameError(
                f"Trajectory: no column {name!r}; columns are {list(self.data)}"
                + did_you_mean(name, self.data)
            ) from None

    @property
    def t(self) -> FloatArray:
        """Time [s], shape ``(rows,)``."""
        return self.data["t"]

    @property
    def x(self) -> FloatArray:
        """Robot centre x [m]."""
        return self.data["x"]

    @property
    def y(self) -> FloatArray:
        """Robot centre y [m]."""
        return self.data["y"]

    @property
    def theta(self) -> FloatArray:
        """Heading [rad] in ``[-pi, pi)``."""
        return self.data["theta"]

    @property
    def v(self) -> FloatArray:
        """Applied linear speed [m/s] during the step starting at each row."""
        return self.data["v"]

    @property
    def omega(self) -> FloatArray:
        """Applied turn rate [rad/s] during the step starting at each row."""
        return self.data["omega"]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Trajectory):
            return NotImplemented
        return (
            (self.outcome, self.scenario_name, self.controller_name, self.robot)
            == (other.outcome, other.scenario_name, other.controller_name, other.robot)
            and self.columns == other.columns
            and all(np.array_equal(self.data[c], other.data[c], equal_nan=True) for c in self.data)
        )

    __hash__ = None  # type: ignore[assignment]  # equality by value over mutable-typed arrays

    def _meta(self) -> dict[str, str]:
        return {
            "outcome": self.outcome,
            "scenario": self.scenario_name,
            "controller": self.controller_name,
        }

    # -- CSV ------------------------------------------------------------------------------
    def to_csv_text(self) -> str:
        """The CSV file's text: the header, then one row per control instant."""
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(self.columns)
        cols = [self.data[c].tolist() for c in self.columns]
        for row in zip(*cols, strict=True):
            buf.write(",".join(map(float.__repr__, row)))
            buf.write("\n")
        return buf.getvalue()

    def metadata(self) -> dict[str, object]:
        """The sidecar's content: format version, outcome, scenario, controller, columns.

        ``robot`` (the kinematic model) is added after ``controller`` when it is not the
        unicycle, so a unicycle's sidecar is as it always was.
        """
        meta: dict[str, object] = {_FORMAT_KEY: _FORMAT_VERSION, **self._meta()}
        if self.robot != "unicycle":
            meta["robot"] = self.robot
        meta["columns"] = list(self.columns)
        return meta

    @staticmethod
    def sidecar_path(path: str | Path) -> Path:
        """The metadata file of the CSV file ``path`` (its suffix replaced by ``.json``)."""
        return Path(path).with_suffix(".json")

    def save_csv(self, path: str | Path) -> None:
        """Write the CSV file ``path`` and its sidecar JSON (overwrites both)."""
        Path(path).write_text(self.to_csv_text(), encoding="utf-8")
        self.sidecar_path(path).write_text(
            json.dumps(self.metadata(), indent=2) + "\n", encoding="utf-8"
        )

    @classmethod
    def load_csv(cls, path: str | Path) -> Trajectory:
        """Read a file written by :meth:`save_csv` (and its sidecar).

        Raises:
            TrajectoryFileError: a file is missing, or a line is malformed (the message
                gives ``path:line``).
        """
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise TrajectoryFileError(f"{path}: cannot read trajectory: {exc.strerror}") from None
        if text.startswith("#"):  # version 1: the metadata are comment lines
            return cls.from_csv_text(text, source=str(path))
        side = cls.sidecar_path(path)
        try:
            meta_text = side.read_text(encoding="utf-8")
        except OSError as exc:
            raise TrajectoryFileError(
                f"{side}: cannot read the trajectory's metadata (outcome, scenario, "
                f"controller): {exc.strerror}"
            ) from None
        try:
            meta = json.loads(meta_text)
        except json.JSONDecodeError as exc:
            raise TrajectoryFileError(
                f"{side}:{exc.lineno}: expected JSON, got {exc.msg.lower()}"
            ) from None
        return cls.from_csv_text(text, metadata=meta, source=str(path), meta_source=str(side))

    @classmethod
    def from_csv_text(
        cls,
        text: str,
        *,
        metadata: Mapping[str, object] | None = None,
        source: str = "<csv>",
        meta_source: str = "<metadata>",
    ) -> Trajectory:
        """Parse CSV text (see :meth:`load_csv`); ``source`` names it in errors.

        Args:
            text: the CSV (version 2: header first; version 1: comment lines first).
            metadata: the sidecar's object (version 2; ignored for version 1 text).
            source, meta_source: names of the CSV and the sidecar in error messages.
        """
        lines = text.splitlines()
        i = 0
        if text.startswith("#"):
            decoded, i = _legacy_meta(lines, source)
        else:
            decoded = _sidecar_meta(metadata, meta_source)
        if i >= len(lines):
            raise TrajectoryFileError(f"{source}:{i + 1}: expected a header line, got end of file")
        header = next(csv.reader([lines[i]]))
        if len(set(header)) != len(header):
            raise TrajectoryFileError(f"{source}:{i + 1}: duplicate column names in {header}")
        n = len(header)
        rows: list[list[float]] = []
        for lineno in range(i + 2, len(lines) + 1):
            line = lines[lineno - 1]
            if not line.strip():
                continue
            fields = line.split(",")
            if len(fields) != n:
                raise TrajectoryFileError(
                    f"{source}:{lineno}: expected {n} comma-separated numbers, got {len(fields)}"
                )
            try:
                rows.append([float(f) for f in fields])
            except ValueError:
                bad = next(f for f in fields if not _is_float(f))
                raise TrajectoryFileError(
                    f"{source}:{lineno}: expected a number, got {bad!r}"
                ) from None
        if not rows:
            raise TrajectoryFileError(f"{source}: expected at least one data row, got none")
        table = np.array(rows, dtype=np.float64).reshape(len(rows), n)
        data = {name: table[:, j] for j, name in enumerate(header)}
        robot = _robot_meta(metadata if not text.startswith("#") else None, meta_source)
        try:
            return cls(decoded["outcome"], decoded["scenario"], decoded["controller"], data, robot)
        except FuzzynavError as exc:
            raise TrajectoryFileError(f"{source}: {exc}") from None

    # -- NPZ ------------------------------------------------------------------------------
    def save_npz(self, path: str | Path) -> None:
        """Write an uncompressed ``.npz`` (exactly ``path``; no suffix is added)."""
        meta = self.metadata()
        arrays: dict[str, np.ndarray] = {
            f"col{j}": self.data[c] for j, c in enumerate(self.columns)
        }
        arrays["__meta__"] = np.array(json.dumps(meta))
        with Path(path).open("wb") as fh:
            np.savez(fh, **arrays)  # type: ignore[arg-type]  # numpy's stub types **kwds oddly

    @classmethod
    def load_npz(cls, path: str | Path) -> Trajectory:
        """Read a file written by :meth:`save_npz` (no pickles are loaded).

        Raises:
            TrajectoryFileError: the file is missing or not a fuzzynav trajectory.
        """
        try:
            with np.load(Path(path), allow_pickle=False) as npz:
                meta = json.loads(str(npz["__meta__"]))
                if meta.get(_FORMAT_KEY) not in (_LEGACY_VERSION, _FORMAT_VERSION):
                    raise TrajectoryFileError(
                        f"{path}: expected {_FORMAT_KEY} version {_FORMAT_VERSION}, "
                        f"got {meta.get(_FORMAT_KEY)!r}"
                    )
                data = {c: npz[f"col{j}"] for j, c in enumerate(meta["columns"])}
                robot = _robot_meta(meta, str(path))
                return cls(meta["outcome"], meta["scenario"], meta["controller"], data, robot)
        except TrajectoryFileError:
            raise
        except FuzzynavError as exc:
            raise TrajectoryFileError(f"{path}: {exc}") from None
        except OSError as exc:
            raise TrajectoryFileError(f"{path}: cannot read trajectory: {exc}") from None
        except (KeyError, ValueError, TypeError) as exc:
            raise TrajectoryFileError(
                f"{path}: expected a fuzzynav trajectory .npz, got {type(exc).__name__}: {exc}"
            ) from None


def _legacy_meta(lines: list[str], source: str) -> tuple[dict[str, str], int]:
    """Version 1's metadata comment lines: the decoded values and the header's index."""
    meta: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].startswith("#"):
        key, sep, text_value = lines[i][1:].partition(":")
        if not sep:
            raise TrajectoryFileError(
                f"{source}:{i + 1}: expected a '# key: value' comment, got {lines[i]!r}"
            )
        meta[key.strip()] = text_value.strip()
        i += 1
    if meta.get(_FORMAT_KEY) != str(_LEGACY_VERSION):
        raise TrajectoryFileError(
            f"{source}:1: expected '# {_FORMAT_KEY}: {_LEGACY_VERSION}', "
            f"got {meta.get(_FORMAT_KEY)!r}"
        )
    decoded: dict[str, str] = {}
    for key in _META_KEYS:
        if key not in meta:
            raise TrajectoryFileError(f"{source}: expected a '# {key}: ...' line, got none")
        value: object
        try:
            value = json.loads(meta[key])
        except json.JSONDecodeError:
            value = None
        if not isinstance(value, str):
            raise TrajectoryFileError(
                f"{source}: '# {key}:' expected a JSON string, got {meta[key]!r}"
            )
        decoded[key] = value
    return decoded, i


def _sidecar_meta(metadata: Mapping[str, object] | None, source: str) -> dict[str, str]:
    """The sidecar's outcome, scenario and controller, checked."""
    if not isinstance(metadata, Mapping):
        raise TrajectoryFileError(
            f"{source}: expected a JSON object with {', '.join(_META_KEYS)}, got "
            f"{type(metadata).__name__}"
        )
    if metadata.get(_FORMAT_KEY) != _FORMAT_VERSION:
        raise TrajectoryFileError(
            f"{source}: {_FORMAT_KEY}: expected {_FORMAT_VERSION}, "
            f"got {metadata.get(_FORMAT_KEY)!r}"
        )
    decoded: dict[str, str] = {}
    for key in _META_KEYS:
        value = metadata.get(key)
        if not isinstance(value, str):
            raise TrajectoryFileError(f"{source}: {key}: expected a string, got {value!r}")
        decoded[key] = value
    return decoded


def _robot_meta(metadata: Mapping[str, object] | None, source: str) -> str:
    """The sidecar's ``robot`` (absent: ``unicycle``), one of the known models."""
    if not isinstance(metadata, Mapping) or "robot" not in metadata:
        return "unicycle"
    value = metadata["robot"]
    if value not in MODELS:
        raise TrajectoryFileError(
            f"{source}: robot: expected one of {', '.join(MODELS)}, got {value!r}"
        )
    return str(value)


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
