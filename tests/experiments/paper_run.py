"""One run of ``fuzzynav paper`` per test session, shared by every test that reads its output.

The run goes through the command line (``fuzzynav.cli.main``), into a temporary directory
removed at interpreter exit. Both ``tests/experiments`` and ``tests/test_report_browser.py``
use :func:`paper_output`; it runs the command on first use only. Where the ``ros`` extra
is installed (``make test`` installs it) the run also writes its episodes' bags
(``--bag-dir``, into :attr:`PaperOutput.bags`), which ``tests/ros/test_bag_dir.py`` reads.
"""

from __future__ import annotations

import atexit
import contextlib
import functools
import importlib.util
import io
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
    """Run ``fuzzynav paper --out TMP/paper`` once and return what it did."""
    from fuzzynav.cli import main

    root = Path(tempfile.mkdtemp(prefix="fuzzynav-paper-test-"))
    atexit.register(shutil.rmtree, root, ignore_errors=True)
    out = root / "paper"
    bags = root / "bags" if importlib.util.find_spec("rosbags") is not None else None
    extra = ["--bag-dir", str(bags)] if bags is not None else []
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["paper", "--out", str(out), *extra])
    return PaperOutput(out, code, stdout.getvalue(), stderr.getvalue(), bags)
