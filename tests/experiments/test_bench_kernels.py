"""``--kernels numpy|numba``: the backend reaches every worker, is part of the bench's
configuration (``--resume`` never mixes backends) and a missing numba is one line, exit 2."""

from __future__ import annotations

import importlib.util
import json
import multiprocessing as mp
import os
import sys
from pathlib import Path
from typing import Any

import pytest

from fuzzynav import cli, kernels
from fuzzynav.cli import bench as bench_cli
from fuzzynav.cli import run as run_cli_module
from fuzzynav.experiments import bench
from fuzzynav.experiments.bench import BenchConfig, BenchError, config_digest, run_bench

CONFIG = BenchConfig(worlds=4, seed=5, controllers=("fuzzy", "apf"), chunk_size=2)
NUMBA = BenchConfig(
    CONFIG.worlds, CONFIG.seed, CONFIG.controllers, chunk_size=CONFIG.chunk_size, kernels="numba"
)
needs_numba = pytest.mark.skipif(
    importlib.util.find_spec("numba") is None, reason="make test installs fuzzynav[fast]"
)


@pytest.fixture(autouse=True)
def _numpy_after(monkeypatch: pytest.MonkeyPatch) -> Any:
    """Every test leaves this process on numpy, with the environment as it was."""
    monkeypatch.delenv(kernels.ENV, raising=False)
    yield
    kernels.use("numpy")


def test_numpy_is_left_out_of_bench_json_so_old_benches_keep_their_digest() -> None:
    assert "kernels" not in json.loads(CONFIG.to_json())
    assert json.loads(NUMBA.to_json())["kernels"] == "numba"
    assert config_digest(CONFIG) != config_digest(NUMBA)
    assert bench.command(NUMBA).endswith("--kernels numba")
    assert "--kernels" not in bench.command(CONFIG)


@needs_numba
def test_a_task_computes_with_its_configs_backend_and_restores_the_callers(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """What a Dask worker runs (compute_chunk) applies config.kernels itself."""
    seen: list[str] = []
    original = bench._simulate_worlds

    def spy(*args: Any, **kwargs: Any) -> Any:
        seen.append(kernels.active())
        return original(*args, **kwargs)

    monkeypatch.setattr(bench, "_simulate_worlds", spy)
    numba_rows = bench.compute_chunk(NUMBA, 0, ["apf"])
    assert seen == ["numba"]
    assert kernels.active() == "numpy"
    numpy_rows = bench.compute_chunk(CONFIG, 0, ["apf"])
    assert seen == ["numba", "numpy"]
    assert numba_rows["apf"][0] == numpy_rows["apf"][0]  # the result rows, not the timing


def _active() -> str:
    return kernels.active()


@needs_numba
def test_a_spawned_pool_worker_gets_the_backend_from_its_initializer() -> None:
    ctx = mp.get_context("spawn")  # nothing inherited from this process's state
    with ctx.Pool(1, initializer=bench._init_worker, initargs=("numba",)) as pool:
        assert pool.apply(_active) == "numba"


@needs_numba
def test_numba_bench_in_a_pool_gives_the_numpy_results_bytes(tmp_path: Path) -> None:
    assert run_bench(CONFIG, tmp_path / "numpy", jobs=1, plots=False)
    assert run_bench(NUMBA, tmp_path / "numba", jobs=2, plots=False)
    want = (tmp_path / "numpy" / "results.csv").read_bytes()
    assert (tmp_path / "numba" / "results.csv").read_bytes() == want
    assert kernels.ENV not in os.environ  # the pool's setting is undone


@needs_numba
@pytest.mark.parametrize(("first", "then"), [(CONFIG, NUMBA), (NUMBA, CONFIG)])
def test_resume_refuses_the_other_backend(
    first: BenchConfig, then: BenchConfig, tmp_path: Path
) -> None:
    out = tmp_path / "b"
    assert not run_bench(first, out, jobs=1, max_tasks=1, plots=False)
    with pytest.raises(BenchError, match=r"--resume: .*expected kernels = '"):
        run_bench(then, out, jobs=1, resume=True, plots=False)
    assert run_bench(first, out, jobs=1, resume=True, plots=False)


def _main(argv: list[str], monkeypatch: pytest.MonkeyPatch) -> int:
    def build() -> cli._Parser:
        parser = cli._Parser(prog="fuzzynav")
        sub = parser.add_subparsers(dest="command", parser_class=cli._Parser)
        bench_cli.register(sub)
        run_cli_module.register(sub)
        return parser

    monkeypatch.setattr(cli, "build_parser", build)
    return cli.main(argv)


@pytest.mark.parametrize("command", ["bench", "run"])
@pytest.mark.parametrize("how", ["flag", "environment"])
def test_missing_numba_is_one_line_exit_2(
    command: str,
    how: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails as if absent
    out = tmp_path / "out"
    argv = (
        ["bench", "--worlds", "1", "--no-plots", "--out", str(out)]
        if command == "bench"
        else ["run", "paper/a", "--out", str(out)]
    )
    if how == "flag":
        argv.append("--kernels=numba")
    else:
        monkeypatch.setenv(kernels.ENV, "numba")
    assert _main(argv, monkeypatch) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "pip install 'fuzzynav[fast]'" in err[0]
    assert not out.exists()  # nothing half-written


def test_unknown_backend_in_the_environment_is_one_line_exit_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv(kernels.ENV, "cuda")
    assert _main(["bench", "--worlds", "1", "--out", str(tmp_path / "b")], monkeypatch) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "got 'cuda'" in err[0]


def test_the_flag_refuses_an_unknown_backend(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["bench", "--kernels", "cuda", "--out", str(tmp_path / "b")]
    assert _main(argv, monkeypatch) == 2
    assert "invalid choice: 'cuda'" in capsys.readouterr().err
