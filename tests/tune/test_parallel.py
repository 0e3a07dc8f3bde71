"""fuzzynav tune: the same bytes in one process, in ``--jobs`` processes and on Dask.

The search (``history.csv``) and the held-out test (``heldout.csv``, cut into chunks of
worlds) are run three ways: one process, two worker processes, and a ``LocalCluster``
(``local:2``, bound to 127.0.0.1, no dashboard). Chunking itself must not change a byte: the
held-out test in chunks of 2 worlds equals the one-chunk run.
"""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("cma", reason="the tune extra (cma) is not installed")
import distributed  # noqa: F401  # the dask extra: make test installs it

from fuzzynav.tune import report
from fuzzynav.tune.report import finish_tune
from fuzzynav.tune.run import TuneConfig, run_tune

TINY = TuneConfig(
    train_seed=1000,
    train_worlds=4,
    test_seed=0,
    test_worlds=5,
    generations=2,
    popsize=4,
    references=("spf",),
)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("tune") / "jobs1"
    assert run_tune(TINY, out, jobs=1)
    finish_tune(TINY, out, plots=False)
    return out


def test_a_local_cluster_gives_the_bytes_of_one_process(
    reference: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "dask"
    assert run_tune(TINY, out, scheduler="local:2")
    assert (out / "history.csv").read_bytes() == (reference / "history.csv").read_bytes()
    monkeypatch.setattr(report, "HELDOUT_CHUNK", 2)  # three tasks of 2, 2 and 1 worlds
    finish_tune(TINY, out, plots=False, scheduler="local:2")
    for name in ("heldout.csv", "best_go_to_target.fll", "best_avoid_obstacle.fll"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name


def test_held_out_chunks_in_processes_give_the_bytes_of_one_chunk(
    reference: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "jobs2"
    out.mkdir()
    for name in ("tune.json", "history.csv"):
        (out / name).write_bytes((reference / name).read_bytes())
    monkeypatch.setattr(report, "HELDOUT_CHUNK", 2)
    results = finish_tune(TINY, out, plots=False, jobs=2)
    assert (out / "heldout.csv").read_bytes() == (reference / "heldout.csv").read_bytes()
    assert [len(v) for v in results.values()] == [TINY.test_worlds] * 3
    assert [e.world for e in results["spf"]] == list(range(TINY.test_worlds))
    report_md = (out / "report.md").read_text()
    assert report_md == (reference / "report.md").read_text()
