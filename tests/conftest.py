"""Test-suite settings.

Hypothesis: no per-example deadline (timings on a loaded 2-core CI machine are no test of
correctness; speed lives in benchmarks/), and under CI (``CI`` set) the examples are
derandomised so a CI run is reproducible; on a developer's machine they stay random, so
that new examples keep being tried.
"""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("dev", deadline=None)
settings.register_profile("ci", deadline=None, derandomize=True, print_blob=True)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

#: A directory shared by the test processes of one run (pytest-xdist's workers inherit it),
#: where session-wide results such as one ``fuzzynav paper`` run are computed once.
SHARED_ENV = "FUZZYNAV_TEST_SHARED"


def pytest_configure(config: object) -> None:
    """In the first process (the xdist controller, or the only one), make the shared dir."""
    if SHARED_ENV not in os.environ:
        import tempfile

        os.environ[SHARED_ENV] = tempfile.mkdtemp(prefix="fuzzynav-tests-")
        config._fuzzynav_shared_owner = True  # type: ignore[attr-defined]


def pytest_unconfigure(config: object) -> None:
    """The process that made the shared dir removes it, after every worker has ended."""
    if getattr(config, "_fuzzynav_shared_owner", False):
        import shutil

        shutil.rmtree(os.environ.pop(SHARED_ENV), ignore_errors=True)
