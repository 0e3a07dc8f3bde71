"""One run of ``fuzzynav paper`` per test session, shared by every test that reads its output.

The run goes through the command line (``fuzzynav.cli.main``), into the directory that
``tests/conftest.py`` shares among the run's processes (``$FUZZYNAV_TEST_SHARED``) and
removes at the end. ``tests/experiments``, ``tests/test_report_browser.py`` and
``tests/ros/test_bag_dir.py`` use :func:`paper_output`; the first process to ask runs the
command, under a file lock, and the others (pytest-xdist's workers) read what it wrote.
Where the ``ros`` extra is installed (``make test`` installs it) the run also writes its
episodes' bags (``--bag-dir``, into :attr:`PaperOutput.bags`), which
``tests/ros/test_bag_dir.py`` reads.
"""

from __future__ import annotations

import atexit
import contextlib
import fcntl
import functools
import importlib.util
import io
import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True, slots=True)
class PaperOutput:
    """The output directory, exit code, stdout and stderr of ``fuzzynav paper``."""

    out: Path
    code: int
    stdout: str
    stderr: str
    bags: Path | None  # the --bag-dir (None without the ros extra)


@functools.cache
def paper_output() -> PaperOutput:
    """Run ``fuzzynav paper --out SHARED/paper`` once per test run and return what it did."""
    shared = os.environ.get("FUZZYNAV_TEST_SHARED")
    if shared is None:  # not under pytest's conftest: a private directory
        shared = tempfile.mkdtemp(prefix="fuzzynav-paper-test-")
        atexit.register(shutil.rmtree, shared, ignore_errors=True)
    root = Path(shared)
    record = root / "paper-run.json"
    with (root / "paper-run.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # the others wait here until the run is written
        if not record.exists():
            _run(root, record)
    done = json.loads(record.read_text(encoding="utf-8"))
    bags = Path(done["bags"]) if done["bags"] is not None else None
    return PaperOutput(Path(done["out"]), done["code"], done["stdout"], done["stderr"], bags)


def _run(root: Path, record: Path) -> None:
    from fuzzynav.cli import main

    out = root / "paper"
    bags = root / "bags" if importlib.util.find_spec("rosbags") is not None else None
    extra = ["--bag-dir", str(bags)] if bags is not None else []
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["paper", "--out", str(out), *extra])
    done = {"out": str(out), "code": code, "stdout": stdout.getvalue(),
            "stderr": stderr.getvalue(), "bags": None if bags is None else str(bags)}  # fmt: skip
    partial = record.with_suffix(".part")
    partial.write_text(json.dumps(done), encoding="utf-8")
    partial.replace(record)
