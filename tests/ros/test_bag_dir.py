"""``paper --bag-dir`` and ``bench --bag-dir``: one bag per episode, each read back whole."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzynav
from fuzzynav.cli import main
from fuzzynav.experiments.episodes import RunSpec, run_spec
from fuzzynav.experiments.paper import paper_specs
from fuzzynav.ros.bagdir import BagDir, BatchScans
from fuzzynav.ros.readbag import read_messages, topics
from fuzzynav.ros.replay import yaw_of
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.sim.trajectory import Trajectory
from tests.experiments.paper_run import paper_output

from .conftest import Run

STEPPED = ("/odom", "/tf", "/cmd_vel", "/fuzzynav/internals")


def _assert_odom_is(path: Path, trajectory: Trajectory) -> None:
    """/odom (read by rosbags) equals ``trajectory``'s poses to 1e-9, one per row."""
    odom = [m.msg for m in read_messages(path, only={"/odom"})]
    assert len(odom) == len(trajectory)
    x = np.array([m.pose.pose.position.x for m in odom])
    y = np.array([m.pose.pose.position.y for m in odom])
    yaw = np.array([yaw_of(m.pose.pose.orientation) for m in odom])
    np.testing.assert_allclose(x, trajectory.x, atol=1e-9, rtol=0)
    np.testing.assert_allclose(y, trajectory.y, atol=1e-9, rtol=0)
    assert np.max(np.abs(np.angle(np.exp(1j * (yaw - trajectory.theta))))) < 1e-9


def _assert_whole(path: Path) -> int:
    """The bag opens with rosbags and has one /odom per row, one command per step."""
    found = {t: n for t, (_, n) in topics(path).items()}
    rows = found["/odom"]
    assert rows > 1
    assert found["/tf"] == rows
    assert found["/cmd_vel"] == found["/fuzzynav/internals"] == rows - 1
    assert found["/obstacles"] == found["/goal_pose"] == found["/fuzzynav/run"] == 1
    return rows


# -- paper --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def paper_bags() -> Path:
    paper = paper_output()  # shared with tests/experiments: one paper run per session
    assert paper.code == 0, paper.stderr
    assert paper.bags is not None
    return paper.bags


def test_paper_writes_one_bag_per_episode(paper_bags: Path) -> None:
    specs = paper_specs()
    names = sorted(p.name for p in paper_bags.iterdir())
    assert names == sorted(f"{s.stem}-{s.controller}.mcap" for s in specs)
    assert len(names) == len(specs) == 19
    with (paper_output().out / "summary.csv").open(newline="", encoding="utf-8") as fh:
        steps = {(r["panel"], r["scene"]): int(r["steps"]) for r in csv.DictReader(fh)}
    for spec in specs:
        rows = _assert_whole(paper_bags / f"{spec.stem}-{spec.controller}.mcap")
        assert rows == steps[(spec.panel, spec.scene)] + 1, spec
    assert f"19 bags (mcap) in {paper_bags}" in paper_output().stdout


def test_paper_bag_odom_equals_the_episode(paper_bags: Path) -> None:
    run = run_spec(RunSpec("A", "fuzzy", "f"))
    _assert_odom_is(paper_bags / "A_f-fuzzy.mcap", run.trajectory)
    info = next(read_messages(paper_bags / "V_e-fuzzy.mcap", only={"/fuzzynav/run"})).msg.data
    assert '"panel": "V(e)"' in info
    assert "front=cone" in info


# -- bench --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def bench_bags(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("bench-bags")
    out, bags = root / "bench", root / "bags"
    argv = ["bench", "--worlds", "2", "--seed", "3", "--controllers", "fuzzy,spf"]
    argv += ["--out", str(out), "--bag-dir", str(bags), "--bag-storage", "db3"]
    argv += ["--jobs", "2", "--chunk-size", "1", "--no-plots", "--quiet"]
    assert main(argv) == 0
    return out, bags


def test_bench_writes_one_bag_per_episode(bench_bags: tuple[Path, Path]) -> None:
    out, bags = bench_bags
    with (out / "results.csv").open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4
    expected = sorted(f"world-{int(r['world']):05d}-{r['controller']}.db3" for r in rows)
    assert sorted(p.name for p in bags.iterdir()) == expected
    for name in expected:
        _assert_whole(bags / name)


def test_bench_bag_odom_equals_the_episode_alone(bench_bags: tuple[Path, Path]) -> None:
    """The batched bench's bag equals the world simulated on its own, to 1e-9."""
    from fuzzynav.experiments.bench import BenchConfig, world_spec
    from fuzzynav.worlds import generate_world

    world = generate_world(world_spec(BenchConfig(2, 3, ("fuzzy",))), 3, 1)
    alone = fuzzynav.simulate(world.scenario, fuzzynav.make_controller("fuzzy"))
    _assert_odom_is(bench_bags[1] / "world-00001-fuzzy.db3", alone)


def test_batch_scans_are_the_single_run_s(lidar_run: Run) -> None:
    """The scans recorded from a batched lidar run equal those of the run alone."""
    scenario = fuzzynav.load_scenario("paper/f")
    recorder = BatchScans(2)
    perception = fuzzynav.make_perception("lidar")
    rngs = [np.random.default_rng(0), np.random.default_rng(0)]
    trajectories = simulate_batch(
        [scenario, scenario],
        fuzzynav.make_controller("fuzzy"),
        perception=perception,
        rngs=rngs,
        observed=recorder,
    )
    for episode in (0, 1):
        scans = recorder.of(episode)
        assert scans is not None
        assert len(scans) == len(trajectories[episode]) - 1 == len(lidar_run.scans)
        for batched, alone in zip(scans, lidar_run.scans, strict=True):
            assert alone is not None
            np.testing.assert_array_equal(batched.valid, alone.valid)
            np.testing.assert_allclose(batched.ranges, alone.ranges, atol=1e-9, rtol=0)
    assert BatchScans(1).of(0) is None  # nothing recorded: no /scan in the bag


# -- bad input, interrupts ----------------------------------------------------------------


@pytest.mark.parametrize("command", ["paper", "bench"])
def test_without_rosbags_the_flag_says_what_to_install(
    command: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setitem(sys.modules, "rosbags.rosbag2", None)  # import fails: not installed
    bags, out = tmp_path / "bags", tmp_path / "out"
    assert main([command, "--out", str(out), "--bag-dir", str(bags)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "--bag-dir" in err
    assert "pip install 'fuzzynav[ros]'" in err
    assert not bags.exists()
    assert not out.exists()


def test_scheduler_with_bag_dir_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["bench", "--out", str(tmp_path / "o"), "--bag-dir", str(tmp_path / "b")]
    assert main([*argv, "--scheduler", "local:1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "--scheduler" in err
    assert not (tmp_path / "b").exists()


def test_a_bag_dir_that_is_a_file_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    argv = ["bench", "--worlds", "1", "--out", str(tmp_path / "o"), "--bag-dir", str(blocker)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "--bag-dir" in err
    assert "expected a directory" in err


@pytest.mark.parametrize("command", ["paper", "bench"])
def test_an_interrupt_leaves_no_partial_bag(
    command: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A worker stopped mid-bag leaves ``.NAME.partial-PID``; the command removes it."""
    import fuzzynav.cli.bench as cli_bench
    from fuzzynav.experiments import paper

    bags = tmp_path / "bags"
    finished = BagDir(bags).path("A_a-fuzzy")

    def interrupted(*_args: object, **_kwargs: object) -> None:
        (bags / f".{finished.name}.partial-4242" / "A_a-fuzzy").mkdir(parents=True)
        finished.write_bytes(b"a finished bag stays")
        raise KeyboardInterrupt

    monkeypatch.setattr(paper, "reproduce", interrupted)
    monkeypatch.setattr(cli_bench, "run_bench", interrupted)
    argv = [command, "--out", str(tmp_path / "out"), "--bag-dir", str(bags), "--worlds", "1"]
    assert main(argv if command == "bench" else argv[:-2]) == 130
    assert "interrupted" in capsys.readouterr().err
    assert [p.name for p in bags.iterdir()] == [finished.name]
