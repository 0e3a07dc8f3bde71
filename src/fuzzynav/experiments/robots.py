"""The paper's scenes driven by every robot model: a figure and a table (``docs/robots.md``).

::

    python -m fuzzynav.experiments.robots [--out DIR] [--controller fuzzy]

runs the paper's scenes (``paper/a`` .. ``paper/f``) with one controller on each robot
of :data:`VARIANTS` (every model of :data:`fuzzynav.robot.models.MODELS` with its default
parameters and the scene's own radius and limits, plus a saturating diff-drive and a
tricycle with a tight steering lock), writes ``DIR/robots_paper.png`` (the unicycle's and the
tricycle's paths side by side in each scene, :func:`fuzzynav.viz.robot_plots.robots_figure`)
and ``DIR/robots_table.md`` (outcome, time, minimum clearance of the robot's footprint,
path length, largest steering angle), and prints the table.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzynav.controllers.registry import make_controller
from fuzzynav.metrics import compute_metrics
from fuzzynav.scenarios.loader import list_scenarios, load_scenario
from fuzzynav.scenarios.model import Scenario
from fuzzynav.sim import Trajectory, simulate

__all__ = ["RobotRow", "footprint_clearance", "main", "robot_rows", "table_markdown"]

#: The robots of the table: ``(label, model, parameters other than the defaults)``. The
#: default diff-drive never saturates in these scenes (wheels 0.5 m/s = v_max), nor does
#: the default tricycle's 1 rad lock bind, so a tight variant of each shows the limits act.
VARIANTS: tuple[tuple[str, str, dict[str, float]], ...] = (
    ("unicycle", "unicycle", {}),
    ("diff-drive", "diff-drive", {}),
    ("diff-drive, wheels 0.3 m/s", "diff-drive", {"max_wheel_speed": 0.3}),
    ("tricycle", "tricycle", {}),
    ("tricycle, lock 0.05 rad", "tricycle", {"max_steering_angle": 0.05}),
    ("ackermann", "ackermann", {}),
)
#: The robots drawn in the figure (every variant is in the table).
FIGURE_MODELS = ("unicycle", "tricycle", "tricycle, lock 0.05 rad")


@dataclass(frozen=True, slots=True)
class RobotRow:
    """One scene driven by one robot (``model`` is the variant's label)."""

    scene: str
    model: str
    outcome: str
    time: float
    min_clearance: float
    path_length: float
    max_steer: float


def with_model(scenario: Scenario, model: str, **numbers: float) -> Scenario:
    """``scenario`` with its robot's model (and any of its ``numbers``) replaced."""
    robot = dataclasses.replace(scenario.robot, model=model, **numbers)
    return dataclasses.replace(scenario, robot=robot)


def footprint_clearance(trajectory: Trajectory, scenario: Scenario) -> float:
    """Smallest gap [m] between the robot's footprint and an obstacle over the episode.

    ``compute_metrics``' ``min_clearance``: the disc of the robot radius for every model
    but the Ackermann car, whose rectangle is measured exactly.
    """
    return compute_metrics(trajectory, scenario).min_clearance


def robot_rows(
    scenes: Sequence[str],
    variants: Sequence[tuple[str, str, dict[str, float]]] = VARIANTS,
    controller: str = "fuzzy",
) -> tuple[list[RobotRow], dict[tuple[str, str], tuple[Scenario, Trajectory]]]:
    """Run every scene with every robot variant; the rows and the runs by ``(scene, label)``."""
    rows: list[RobotRow] = []
    runs: dict[tuple[str, str], tuple[Scenario, Trajectory]] = {}
    for scene in scenes:
        base = load_scenario(scene)
        for label, model, numbers in variants:
            scenario = with_model(base, model, **numbers)
            trajectory = simulate(scenario, make_controller(controller))
            metrics = compute_metrics(trajectory, scenario)
            steer = trajectory["steer"] if "steer" in trajectory.columns else np.zeros(1)
            rows.append(
                RobotRow(
                    scene,
                    label,
                    trajectory.outcome,
                    metrics.time,
                    footprint_clearance(trajectory, scenario),
                    metrics.path_length,
                    float(np.abs(steer).max()),
                )
            )
            runs[scene, label] = (scenario, trajectory)
    return rows, runs


def table_markdown(rows: Sequence[RobotRow]) -> str:
    """The rows as a Markdown table."""
    lines = [
        "| scene | robot | outcome | time [s] | min clearance [m] | path [m] | max steer [rad] |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        steer = f"{r.max_steer:.3f}" if r.model.startswith(("tricycle", "ackermann")) else "-"
        clearance = f"{r.min_clearance:.3f}" if math.isfinite(r.min_clearance) else "inf"
        lines.append(
            f"| {r.scene} | {r.model} | {r.outcome} | {r.time:.2f} | {clearance} | "
            f"{r.path_length:.3f} | {steer} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Write the figure and the table (see the module docstring); exit code 0."""
    parser = argparse.ArgumentParser(prog="python -m fuzzynav.experiments.robots")
    parser.add_argument("--out", default="out/robots", help="output directory")
    parser.add_argument("--controller", default="fuzzy", help="controller (default: fuzzy)")
    args = parser.parse_args(argv)
    from fuzzynav.viz.robot_plots import robots_figure  # noqa: PLC0415
    from fuzzynav.viz.trajectory import save_figure  # noqa: PLC0415

    scenes = [name for name in list_scenarios() if name.startswith("paper/")]
    rows, runs = robot_rows(scenes, VARIANTS, args.controller)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    panels = [
        (runs[scene, "unicycle"][0], [(m, runs[scene, m][1]) for m in FIGURE_MODELS])
        for scene in scenes
    ]
    title = (
        f"The paper's scenes, {args.controller}: unicycle, tricycle (1 rad lock) and a tricycle "
        "with a 0.05 rad lock (docs/robots.md)"
    )
    save_figure(robots_figure(panels, title=title), out / "robots_paper.png", dpi=110)
    table = table_markdown(rows)
    (out / "robots_table.md").write_text(table, encoding="utf-8")
    sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
