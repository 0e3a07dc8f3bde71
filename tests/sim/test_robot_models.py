"""Every controller on every robot model in paper/a; batched and step-wise = single; files."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.controllers.registry import list_controllers, make_controller
from fuzzynav.robot.footprint import rectangle_clearance
from fuzzynav.robot.models import MODELS, ModelParams, model_step
from fuzzynav.robot.types import Command, Pose
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Circle, Goal, Scenario
from fuzzynav.sim import Trajectory, simulate
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.sim.rules import RUNNING
from fuzzynav.sim.step import StepParams, initial_state, transition
from fuzzynav.sim.trajectory import OUTCOMES

CONTROLLERS = [c.name for c in list_controllers()]
STEERED = ("tricycle", "ackermann")


def with_model(scenario: Scenario, model: str, **numbers: float) -> Scenario:
    robot = dataclasses.replace(scenario.robot, model=model, **numbers)
    return dataclasses.replace(scenario, robot=robot)


@pytest.mark.parametrize("model", MODELS)
def test_every_controller_runs_on_every_robot_and_batched_equals_single(model: str) -> None:
    """paper/a with each controller: a finite trajectory, the model's own rules, batch = single.

    The diff-drive's wheels are limited to 0.35 m/s so that the saturation is active.
    """
    extra = {"max_wheel_speed": 0.35} if model == "diff-drive" else {}
    scenario = with_model(load_scenario("paper/a"), model, **extra)
    robot = scenario.robot
    for name in CONTROLLERS:
        single = simulate(scenario, make_controller(name))
        assert single.robot == model
        assert single.outcome in OUTCOMES
        for column in ("x", "y", "theta", "v", "omega"):
            assert np.isfinite(single[column]).all()
        if model == "diff-drive":
            v, w = single.v, single.omega
            wheels = np.maximum(
                np.abs(v + w * robot.track_width / 2), np.abs(v - w * robot.track_width / 2)
            )
            assert wheels.max() <= robot.max_wheel_speed * (1 + 1e-12)
        if model in STEERED:
            steer = single["steer"]
            assert np.abs(steer).max() <= robot.max_steering_angle
            assert np.abs(np.diff(steer)).max() <= robot.max_steering_rate * scenario.dt * (
                1 + 1e-9
            )
            assert steer[0] == 0.0
        else:
            assert "steer" not in single.columns
        [batched] = simulate_batch([scenario], make_controller(name))
        assert batched.outcome == single.outcome, name
        assert batched.robot == model
        assert batched.columns[:7] == single.columns[:7]
        assert ("steer" in batched.columns) == (model in STEERED)
        for column in ("x", "y", "theta", "v", "omega", *(("steer",) if model in STEERED else ())):
            np.testing.assert_allclose(
                batched[column], single[column], rtol=0, atol=1e-9, err_msg=name
            )


def test_a_tight_steering_limit_changes_the_path() -> None:
    """paper/a: the default tricycle reaches; with a 0.05 rad lock the angle saturates."""
    scenario = load_scenario("paper/a")
    unicycle = simulate(scenario, make_controller("fuzzy"))
    tricycle = simulate(with_model(scenario, "tricycle"), make_controller("fuzzy"))
    assert tricycle.outcome == "reached"
    tight = simulate(
        with_model(scenario, "tricycle", max_steering_angle=0.05), make_controller("fuzzy")
    )
    assert np.abs(tight["steer"]).max() == 0.05
    n = min(len(unicycle), len(tight))
    assert np.abs(unicycle.y[:n] - tight.y[:n]).max() > 0.01


def test_a_mixed_batch_equals_each_single_run() -> None:
    base = load_scenario("paper/c")
    scenarios = [with_model(base, m, max_wheel_speed=0.3) for m in MODELS]
    scenarios.append(load_scenario("paper/e"))
    batched = simulate_batch(scenarios, make_controller("fuzzy"))
    for scenario, got in zip(scenarios, batched, strict=True):
        want = simulate(scenario, make_controller("fuzzy"))
        assert got.outcome == want.outcome
        assert got.columns[:7] == want.columns[:7]
        np.testing.assert_allclose(got.x, want.x, rtol=0, atol=1e-9)
        np.testing.assert_allclose(got.theta, want.theta, rtol=0, atol=1e-9)


def test_transition_steps_each_row_by_its_model() -> None:
    """The step-wise form (gym) against model_step, command by command, for every model."""
    base = load_scenario("paper/b")
    scenarios = [with_model(base, m, max_wheel_speed=0.3) for m in MODELS]
    params = StepParams.from_scenarios(scenarios)
    n = params.n
    starts = [np.array([getattr(s.start, a) for s in scenarios]) for a in ("x", "y", "theta")]
    state = initial_state(params, *starts)
    poses = [(s.start.x, s.start.y, s.start.theta, 0.0) for s in scenarios]
    rng = np.random.default_rng(3)
    for _ in range(40):
        v = rng.uniform(-0.1, 0.5, n)
        omega = rng.uniform(-5, 5, n)
        state, _ = transition(state, (v, omega), params.perception.dt, params)
        for i, s in enumerate(scenarios):
            x, y, t, phi, _, _ = model_step(
                s.robot.model_params, *poses[i], float(v[i]), float(omega[i]), s.dt
            )
            poses[i] = (x, y, t, phi)
            assert state.phi is not None
            got = (state.x[i], state.y[i], state.theta[i], state.phi[i])
            assert got == pytest.approx(poses[i], abs=1e-12)
    assert (state.outcome == RUNNING).all()


def test_ackermann_collides_by_its_rectangle_not_by_the_disc() -> None:
    """A circle 0.065 m from the line driven: the 0.05 m disc passes, the 0.14 m wide car hits."""
    circle = (0.5, 0.085, 0.02)
    scenario = Scenario(
        name="side", start=Pose(0.0, 0.0, 0.0), goal=Goal(1.0, 0.0), obstacles=(Circle(*circle),)
    )
    car = with_model(scenario, "ackermann", length=0.2, width=0.14, wheel_base=0.1)
    disc = simulate(scenario, _Straight())
    rect = simulate(car, _Straight())
    assert disc.outcome == "reached"
    assert rect.outcome == "collision"

    def gap(k: int) -> float:
        return rectangle_clearance(rect.x[k], rect.y[k], rect.theta[k], 0.05, 0.2, 0.14, (circle,))

    assert gap(len(rect) - 1) < 0.0 <= gap(len(rect) - 2)  # ended at the first overlap
    [batched] = simulate_batch([car], _Straight())
    assert batched.outcome == "collision"
    assert len(batched) == len(rect)


class _Straight:
    """Drive straight ahead at 0.3 m/s (a scripted controller)."""

    name = "straight"

    def reset(self) -> None:
        pass

    def command(self, observation):  # type: ignore[no-untyped-def]
        return Command(0.3, 0.0)


def test_trajectory_files_record_the_model_and_the_steering(tmp_path: Path) -> None:
    scenario = with_model(load_scenario("paper/a"), "tricycle")
    trajectory = simulate(scenario, make_controller("fuzzy"))
    path = tmp_path / "t.csv"
    trajectory.save_csv(path)
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["robot"] == "tricycle"
    assert "steer" in meta["columns"]
    again = Trajectory.load_csv(path)
    assert again == trajectory
    assert again.robot == "tricycle"
    trajectory.save_npz(tmp_path / "t.npz")
    assert Trajectory.load_npz(tmp_path / "t.npz").robot == "tricycle"
    # A unicycle's sidecar has no robot key (its files are as they were).
    plain = simulate(load_scenario("paper/a"), make_controller("fuzzy"))
    assert "robot" not in plain.metadata()


def test_unknown_robot_in_a_sidecar_is_one_line(tmp_path: Path) -> None:
    trajectory = simulate(
        with_model(load_scenario("paper/a"), "diff-drive"), make_controller("spf")
    )
    path = tmp_path / "t.csv"
    trajectory.save_csv(path)
    side = path.with_suffix(".json")
    side.write_text(side.read_text().replace('"diff-drive"', '"hovercraft"'))
    with pytest.raises(ValueError, match=r"robot: expected one of unicycle.*got 'hovercraft'"):
        Trajectory.load_csv(path)


def test_unicycle_model_params_step_is_the_unicycle() -> None:
    from fuzzynav.robot.kinematics import step_xyt

    got = model_step(ModelParams(), 0.1, 0.2, 0.3, 0.0, 0.4, 2.0, 0.01)
    assert got[:3] == step_xyt(0.1, 0.2, 0.3, 0.4, 2.0, 0.01)
    assert math.isclose(got[5], 2.0)
