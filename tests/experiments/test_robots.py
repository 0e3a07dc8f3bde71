"""The robot-model comparison of the paper's scenes (docs/robots.md)."""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzynav.experiments.robots import footprint_clearance, main, robot_rows, table_markdown
from fuzzynav.robot.footprint import rectangle_clearance


def test_rows_table_and_footprint_clearance() -> None:
    variants = (
        ("unicycle", "unicycle", {}),
        ("tricycle, lock 0.05 rad", "tricycle", {"max_steering_angle": 0.05}),
        ("ackermann", "ackermann", {}),
    )
    rows, runs = robot_rows(["paper/a"], variants)
    assert [r.model for r in rows] == [v[0] for v in variants]
    assert rows[0].outcome == "reached"
    assert rows[1].max_steer == pytest.approx(0.05)
    assert rows[0].max_steer == 0.0
    scenario, trajectory = runs["paper/a", "ackermann"]
    c = scenario.obstacles[0]
    robot = scenario.robot
    expected = min(
        rectangle_clearance(
            x, y, t, robot.wheel_base / 2, robot.length, robot.width, ((c.x, c.y, c.radius),)
        )
        for x, y, t in zip(trajectory.x, trajectory.y, trajectory.theta, strict=True)
    )
    assert footprint_clearance(trajectory, scenario) == pytest.approx(expected, abs=1e-12)
    assert rows[2].min_clearance == pytest.approx(expected, abs=1e-12)
    table = table_markdown(rows)
    lines = table.splitlines()
    assert len(lines) == 2 + len(variants)
    assert lines[3].startswith("| paper/a | tricycle, lock 0.05 rad | ")
    assert lines[3].endswith("| 0.050 |")
    assert lines[2].endswith("| - |")


def test_main_writes_the_figure_and_the_table(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import fuzzynav.experiments.robots as module

    monkeypatch.setattr(module, "list_scenarios", lambda: ("paper/a", "paper/f"))
    assert main(["--out", str(tmp_path)]) == 0
    png = (tmp_path / "robots_paper.png").read_bytes()
    assert png.startswith(b"\x89PNG")
    table = (tmp_path / "robots_table.md").read_text()
    assert "| paper/f | ackermann | " in table
    assert len(table.splitlines()) == 2 + 2 * len(module.VARIANTS)
