"""``fuzzynav scenarios`` and ``fuzzynav controllers``."""

from __future__ import annotations

import argparse

import pytest

from fuzzynav.cli import info
from fuzzynav.controllers.registry import list_controllers


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> list[str]:
    parser = argparse.ArgumentParser(prog="fuzzynav")
    info.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    assert args.handler(args) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    return captured.out.splitlines()


def test_scenarios_lists_the_six_paper_scenes(capsys: pytest.CaptureFixture[str]) -> None:
    lines = run(["scenarios"], capsys)
    assert lines[0].split()[:2] == ["name", "obstacles"]
    rows = {line.split()[0]: line.split() for line in lines[1:]}
    # the paper's six, claim 5's pair (SPEC 7 version 2), the moving-obstacle example and
    # the walls/polygon/map example
    assert sorted(rows) == [
        "claims/far",
        "claims/near",
        "dynamic/crossing",
        *(f"paper/{p}" for p in "abcdef"),
        "worlds/room",
    ]
    assert int(rows["worlds/room"][1]) == 8  # a circle, 5 walls, a polygon, a map
    assert [int(rows[f"paper/{p}"][1]) for p in "abcdef"] == [1, 1, 1, 1, 1, 3]
    assert all(len(row) > 3 for row in rows.values())  # a description follows


def test_controllers_lists_names_parameters_defaults_and_units(
    capsys: pytest.CaptureFixture[str],
) -> None:
    lines = run(["controllers"], capsys)
    heads = [line.split(":")[0] for line in lines if not line.startswith(" ")]
    # Every registered controller is listed, the paper's three first.
    assert heads == [c.name for c in list_controllers()]
    assert heads[:3] == ["fuzzy", "spf", "fajen-warren"]
    text = "\n".join(lines)
    spf = text.split("\nspf:")[1].split("\nfajen-warren:")[0]
    params = {line.split()[0]: line.split()[2:4] for line in spf.strip().splitlines()[1:]}
    assert params["k_o"] == ["198", "1/s^2"]
    assert params["r_ref"] == ["0.1", "m"]
    assert params["v0"] == ["0.3", "m/s"]
    assert "speed_law      = slow" in text
    assert "go_to_target   = packaged" in text
