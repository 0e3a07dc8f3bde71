"""examples/tuned/: the study's tuned FLL files are what their own history says they are.

Each run directory holds the run's ``tune.json`` and ``history.csv`` beside the two
``best_*.fll`` files. The files must be the systems of the best row of that history (the
map of :mod:`fuzzynav.tune.space`, no simulation), and the same systems as the paper's but
for the breakpoints: the same variables, universes, term names and kinds, and rules.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzynav.fuzzy import Engine
from fuzzynav.fuzzy.systems import load_system
from fuzzynav.tune.run import _from_json, best_candidate, space_for

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "tuned"
RUNS = ("spl", "success")
SYSTEMS = ("go_to_target", "avoid_obstacle")


def test_both_runs_are_there() -> None:
    assert {p.name for p in EXAMPLES.iterdir() if p.is_dir()} == set(RUNS)


@pytest.mark.parametrize("run", RUNS)
def test_the_files_are_the_best_candidate_of_their_history(run: str) -> None:
    out = EXAMPLES / run
    config = _from_json((out / "tune.json").read_text(encoding="utf-8"))
    assert (config.train_seed, config.test_seed) == (1000, 0)
    space = space_for(config)
    *_, z = best_candidate(out, space)
    for name, text in zip(SYSTEMS, space.systems(z), strict=True):
        assert (out / f"best_{name}.fll").read_text(encoding="utf-8") == text


@pytest.mark.parametrize("run", RUNS)
def test_the_files_differ_from_the_paper_only_in_breakpoints(run: str) -> None:
    for name in SYSTEMS:
        tuned = Engine.from_fll((EXAMPLES / run / f"best_{name}.fll").read_text("utf-8"))
        paper = load_system(name)
        assert tuned.rules == paper.rules
        moved = 0
        for ours, theirs in zip(
            (*tuned.inputs, *tuned.outputs), (*paper.inputs, *paper.outputs), strict=True
        ):
            assert (ours.name, ours.universe) == (theirs.name, theirs.universe)
            assert [(type(t), t.name) for t in ours.terms] == [
                (type(t), t.name) for t in theirs.terms
            ]
            for term, original in zip(ours.terms, theirs.terms, strict=True):
                xs = [x for x, _ in term.vertices()]  # type: ignore[attr-defined]
                assert xs == sorted(xs)
                moved += xs != [x for x, _ in original.vertices()]  # type: ignore[attr-defined]
        assert moved > 0, name
