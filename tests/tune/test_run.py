"""fuzzynav tune: deterministic, resumable, and its objective equals direct runs of its files."""

from __future__ import annotations

import json
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("cma", reason="the tune extra (cma) is not installed")

from fuzzynav.cli import main
from fuzzynav.scenarios.writer import write_scenario
from fuzzynav.tune.objective import make_worlds
from fuzzynav.tune.run import TuneConfig, run_tune
from fuzzynav.worlds.difficulty import optimal_path

TINY = TuneConfig(
    train_seed=1000,
    train_worlds=3,
    test_seed=0,
    test_worlds=2,
    generations=2,
    popsize=4,
    references=("spf",),
)
# state.pickle holds CMA-ES's wall-clock counters too, so it is not compared byte for byte.
FILES = ("tune.json", "history.csv")


def _bytes(out: Path) -> dict[str, bytes]:
    return {name: (out / name).read_bytes() for name in FILES}


def test_a_tiny_run_is_deterministic_and_resumes_to_the_same_bytes(tmp_path: Path) -> None:
    from fuzzynav.tune.run import TuneError

    a, b = tmp_path / "a", tmp_path / "b"
    assert run_tune(TINY, a)
    assert not run_tune(TINY, b, max_generations=1)  # interrupted after one generation
    assert len((b / "history.csv").read_text().splitlines()) == 1 + TINY.popsize
    assert run_tune(TINY, b, resume=True)
    assert _bytes(a) == _bytes(b)
    rows = (a / "history.csv").read_text().splitlines()
    assert len(rows) == 1 + TINY.generations * TINY.popsize
    # the candidates differ (the search moves), and a rerun in parallel gives the same bytes
    assert len({r.split(",", 8)[-1] for r in rows[1:]}) == len(rows) - 1
    c = tmp_path / "c"
    assert run_tune(TINY, c, jobs=2)
    assert _bytes(a) == _bytes(c)

    # the search does not depend on the budget: a finished 1-generation run extended to 2
    # (--resume --generations 2) has the bytes of the 2-generation run; it cannot shrink
    d, one = tmp_path / "d", replace(TINY, generations=1)
    assert run_tune(one, d)
    assert run_tune(TINY, d, resume=True)
    assert _bytes(a) == _bytes(d)
    with pytest.raises(TuneError, match="2 generations done already"):
        run_tune(one, d, resume=True)
    # other reference controllers change only the held-out report: accepted, nothing rerun
    assert run_tune(replace(TINY, references=("apf",)), d, resume=True)
    assert (d / "history.csv").read_bytes() == (a / "history.csv").read_bytes()


def test_a_run_refuses_another_config_and_a_second_start(tmp_path: Path) -> None:
    from fuzzynav.tune.run import TuneError

    run_tune(TINY, tmp_path, max_generations=1)
    with pytest.raises(TuneError, match="--resume"):
        run_tune(TINY, tmp_path)
    other = TuneConfig(**{**json.loads(TINY.to_json()), "popsize": 6, "references": ("spf",)})
    with pytest.raises(TuneError, match="popsize"):
        run_tune(other, tmp_path, resume=True)


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny ``fuzzynav tune`` run from the command line (its output directory)."""
    out = tmp_path_factory.mktemp("cli") / "tune"
    argv = [
        "tune",
        "--train-worlds",
        "5",
        "--test-worlds",
        "3",
        "--generations",
        "2",
        "--popsize",
        "4",
        "--reference",
        "spf",
        "--jobs",
        "1",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    return out


def test_the_objective_equals_direct_runs_of_the_written_fll_files(
    cli_run: Path, tmp_path: Path
) -> None:
    out = cli_run
    history = (out / "history.csv").read_text().splitlines()[1:]
    best = max(history, key=lambda r: float(r.split(",")[2]))
    best_value, best_spl = float(best.split(",")[2]), float(best.split(",")[3])
    spls, collisions = [], 0
    for world in make_worlds(1000, 5):
        path = write_scenario(world.scenario, tmp_path / f"w{world.index}.toml")
        run_out = tmp_path / f"run{world.index}"
        code = main(
            [
                "run",
                str(path),
                "--controller",
                "fuzzy",
                "--out",
                str(run_out),
                "--set",
                f"go_to_target={out / 'best_go_to_target.fll'}",
                "--set",
                f"avoid_obstacle={out / 'best_avoid_obstacle.fll'}",
            ]
        )
        assert code == 0
        metrics = json.loads((run_out / "metrics.json").read_text())
        reached = metrics["outcome"] == "reached"
        collisions += metrics["outcome"] == "collision"
        lopt = optimal_path(world.scenario).length  # SPEC 11 v2, as the bench
        spls.append(lopt / max(metrics["path_length"], lopt) if reached else 0.0)
    assert best_spl == pytest.approx(float(np.mean(spls)), abs=1e-9)
    assert best_value == pytest.approx(float(np.mean(spls)) - collisions / 5, abs=1e-9)
    report = (out / "report.md").read_text()
    assert "fuzzy (tuned sets)" in report
    assert "fuzzy (paper's sets)" in report
    assert (out / "learning_curve.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "memberships.png").read_bytes()[:4] == b"\x89PNG"
    heldout = (out / "heldout.csv").read_text().splitlines()
    assert len(heldout) == 1 + 3 * 3  # paper, tuned, spf on 3 worlds


def test_bad_tune_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    cases = [
        (["--train-seed", "0", "--test-seed", "0"], "held-out worlds must not be"),
        (["--popsize", "1"], "--popsize"),
        (["--objective", "speed"], "--objective"),
        (["--controller", "spf"], "only 'fuzzy'"),
        (["--reference", "nosuch"], "nosuch"),
    ]
    for extra, needle in cases:
        code = main(["tune", "--out", str(tmp_path / "x"), *extra])
        err = capsys.readouterr().err
        assert code == 2, extra
        assert needle in err, err
        assert len(err.strip().splitlines()) == 1, err
    monkeypatch.setitem(sys.modules, "cma", None)  # as if the extra were not installed
    code = main(["tune", "--train-worlds", "1", "--out", str(tmp_path / "y")])
    err = capsys.readouterr().err
    assert code == 2
    assert "pip install 'fuzzynav[tune]'" in err
    assert len(err.strip().splitlines()) == 1


def test_the_tuned_fll_files_load_in_fuzzylite_and_give_fuzzynavs_outputs(
    cli_run: Path, fuzzylite_python: str
) -> None:
    """fuzzylite reads the written files as they are and computes what fuzzynav computes."""
    from fuzzynav.fuzzy import Engine
    from fuzzynav.fuzzy.systems import system_text
    from tests.fuzzy.test_fuzzylite_interop import _fuzzylite, _tolerance

    grids = {
        "go_to_target": np.meshgrid(np.linspace(-0.1, 0.7, 9), np.linspace(-3.6, 3.6, 13)),
        "avoid_obstacle": np.meshgrid(np.linspace(-0.2, 1.8, 9), np.linspace(-3.6, 3.6, 13)),
    }
    for name, (a, b) in grids.items():
        text = (cli_run / f"best_{name}.fll").read_text()
        assert text != system_text(name)[0]  # the search moved the sets
        engine = Engine.from_fll(text)
        inputs = {v.name: x.ravel() for v, x in zip(engine.inputs, (a, b), strict=True)}
        reply = _fuzzylite(fuzzylite_python, text, inputs, None)
        ours = engine.evaluate(inputs)
        for output in engine.outputs:
            area = np.asarray(reply["areas"][output.name])
            theirs = np.asarray(reply["outputs"][output.name])
            mine = np.asarray(ours[output.name]).ravel()
            fired = area > 0
            assert fired.sum() > len(fired) // 2
            assert np.all(mine[~fired] == output.default)
            assert np.all(theirs[~fired] == output.default)
            tol = _tolerance(engine, output, area[fired], output.resolution)
            assert np.all(np.abs(mine[fired] - theirs[fired]) <= tol), name
