"""Output directories of the commands (``run``, ``paper``, ``bench``, ``worlds``).

One rule for all of them: a directory that exists is written into and nothing in it is ever
deleted; a missing one is created with its parents; a path that names a file, or that cannot
be created, is a one-line :class:`OutputDirError` (exit code 2 on the command line).
Files that a resume reads back are written with :func:`write_atomic` (all or nothing).
"""

from __future__ import annotations

import os
from pathlib import Path

from fuzzynav.errors import FuzzynavError

__all__ = [
    "OutputDirError",
    "check_writable",
    "first_missing",
    "prepare_out_dir",
    "remove_empty",
    "write_atomic",
]


class OutputDirError(FuzzynavError, OSError):
    """An output directory cannot be used."""


def prepare_out_dir(out: str | Path, *, option: str = "--out") -> Path:
    """Create ``out`` (and its parents) unless it exists; return it as a :class:`Path`.

    Args:
        out: the directory.
        option: how the user gave it, for the message (e.g. ``--out``).

    Raises:
        OutputDirError: ``out`` is a file, or it cannot be created.
    """
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise OutputDirError(f"{option} {path}: expected a directory, got a file")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputDirError(
            f"{option} {path}: cannot create directory: {exc.strerror or exc}"
        ) from None
    return path


def check_writable(out: str | Path, *, option: str = "--out") -> None:
    """One clean :class:`OutputDirError` before any work when ``out`` cannot take a file.

    A probe file ``.fuzzynav-write-test-<pid>`` is written and removed.
    """
    probe = Path(out) / f".fuzzynav-write-test-{os.getpid()}"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputDirError(
            f"{option} {out}: cannot write into the directory: {exc.strerror or exc}"
        ) from None


def first_missing(out: str | Path) -> Path | None:
    """The outermost directory that creating ``out`` would create (``None``: it exists)."""
    path = Path(out)
    if path.exists():
        return None
    while path.parent != path and not path.parent.exists():
        path = path.parent
    return path


def remove_empty(out: str | Path, created: Path | None) -> None:
    """Remove ``out`` and its parents up to ``created`` while they are empty directories.

    Used when a command fails or is interrupted before writing anything: a directory it
    created is not left behind. Nothing that holds a file is removed.
    """
    if created is None:
        return
    path = Path(out)
    while True:
        try:
            path.rmdir()  # only an empty directory
        except OSError:
            return
        if path in (created, path.parent):
            return
        path = path.parent


def write_atomic(path: Path, data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8, no newline translation) to ``path`` all or nothing.

    It goes to ``path`` + ``.tmp``, is flushed and ``fsync``-ed, then renamed over ``path``:
    an interruption at any point leaves the old file or the new one, never half of one.
    """
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("wb") as fh:
        fh.write(data.encode("utf-8") if isinstance(data, str) else data)
        fh.flush()
        os.fsync(fh.fileno())
    tmp.replace(path)
