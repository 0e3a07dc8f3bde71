"""``[robot] model`` in scenario files: strict checks, round trips, ``run --robot``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fuzzynav.cli import main
from fuzzynav.robot.models import MODELS
from fuzzynav.scenarios.loader import ROBOT_MODEL_KEYS, load_scenario, parse_scenario
from fuzzynav.scenarios.schema import ScenarioError
from fuzzynav.scenarios.writer import scenario_to_toml

BASE = (
    "[start]\nx = 0\ny = 0\n[goal]\nx = 1\ny = 0\n[[obstacles]]\nx = 0.5\ny = 0.5\nradius = 0.1\n"
)


def parse(robot: str):  # type: ignore[no-untyped-def]
    return parse_scenario(BASE + "[robot]\n" + robot + "\n", source="s.toml")


@pytest.mark.parametrize("model", MODELS)
def test_each_model_reads_its_keys_and_round_trips(model: str) -> None:
    keys = "".join(f"{k.name} = {0.9 - 0.1 * i!r}\n" for i, k in enumerate(ROBOT_MODEL_KEYS[model]))
    scenario = parse(f'model = "{model}"\n{keys}')
    assert scenario.robot.model == model
    for i, key in enumerate(ROBOT_MODEL_KEYS[model]):
        assert getattr(scenario.robot, key.name) == pytest.approx(0.9 - 0.1 * i)
    text = scenario_to_toml(scenario)
    again = parse_scenario(text, source="s.toml")
    assert again == scenario
    assert ("model" in text) == (model != "unicycle")


def test_a_unicycle_file_is_written_as_before() -> None:
    text = scenario_to_toml(load_scenario("paper/a"))
    robot = text.split("[robot]\n")[1].split("\n\n")[0]
    assert robot.splitlines() == ["radius = 0.05", "v_max = 0.5", "omega_max = 5.0"]


@pytest.mark.parametrize(
    ("robot", "message"),
    [
        ('model = "tricyle"', "[robot].model: unknown model 'tricyle'; did you mean 'tricycle'?"),
        ("model = 3", "[robot].model: expected a string, got 3 (an integer)"),
        (
            'model = "tricycle"\ntrack_width = 0.2',
            "[robot].track_width: unknown key for model 'tricycle'",
        ),
        ("wheel_base = 0.2", "a key of model tricycle or ackermann"),
        ('model = "diff-drive"\nmax_wheel_sped = 0.3', "did you mean 'max_wheel_speed'?"),
        (
            'model = "tricycle"\nmax_steering_angle = 1.6',
            "[robot].max_steering_angle: expected a number > 0 and < pi/2",
        ),
        (
            'model = "tricycle"\nmax_steering_rate = 0',
            "[robot].max_steering_rate: expected a number > 0, got 0",
        ),
        (
            'model = "tricycle"\nwheel_base = nan',
            "[robot].wheel_base: expected a number > 0, got nan",
        ),
        (
            'model = "ackermann"\nlength = 2.0\nwidth = 0.9',
            "[start]: expected the car's 2 x 0.9 m body clear",
        ),
    ],
)
def test_bad_robot_sections_are_one_line_errors(robot: str, message: str) -> None:
    with pytest.raises(ScenarioError) as info:
        parse(robot)
    text = str(info.value)
    assert text.startswith("s.toml: ")
    assert message in text
    assert "\n" not in text


def test_cli_run_with_a_bad_model_file_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(BASE + '[robot]\nmodel = "tricycle"\ntrack_width = 0.2\n')
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1
    assert "bad.toml: [robot].track_width: unknown key for model 'tricycle'" in err
    assert not (tmp_path / "o").exists()


def test_cli_run_robot_flag_records_the_model(tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert main(["run", "paper/a", "--robot", "tricycle", "--out", str(out), "--quiet"]) == 0
    meta = json.loads((out / "trajectory.json").read_text())
    assert meta["robot"] == "tricycle"
    assert "steer" in meta["columns"]


def test_cli_run_robot_flag_that_does_not_fit_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "tight.toml"
    # A car body (default 0.16 x 0.08 m) at the start overlaps a circle the disc clears.
    path.write_text(
        "[start]\nx = 0\ny = 0\n[goal]\nx = 1\ny = 0\n"
        "[[obstacles]]\nx = 0.14\ny = 0.0\nradius = 0.08\n"
    )
    assert main(["run", str(path), "--robot", "ackermann", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1
    assert "--robot ackermann: " in err
    assert "body clear of every obstacle" in err
