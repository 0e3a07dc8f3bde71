"""A mirrored world gives the mirrored path (SPEC 4, version 2), for every controller.

The mirror is the reflection in the start-goal line ``y = y_s`` (every scene here starts
facing +x with the goal on that line): obstacles ``y -> 2 y_s - y``; the path must come out
as ``(x, 2 y_s - y, -theta)`` with ``omega -> -omega``, to ``1e-9`` along the whole episode.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np
import pytest

from fuzzynav import kernels
from fuzzynav.controllers.registry import make_controller
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.scenarios.model import Circle, Scenario
from fuzzynav.sim import simulate

TOLERANCE = 1e-9
CONFIGS = [
    ("fuzzy", {"front": "all"}),
    ("fuzzy", {"front": "cone"}),
    ("fuzzy", {"front": "cos"}),
    ("fuzzy", {"speed_law": "pause"}),
    ("spf", {}),
    ("fajen-warren", {}),
    ("apf", {}),
    ("dwa", {}),
    ("vfh", {}),
]
SLOW = {"dwa", "vfh"}  # many rollouts or beams per step: fewer random worlds here
#: (their batched twins run more of them below).


def mirrored(scenario: Scenario) -> Scenario:
    y0 = float(scenario.start.y)
    assert scenario.start.theta == 0.0  # the line is y = y0
    assert scenario.goal.y == y0
    return dataclasses.replace(
        scenario,
        obstacles=tuple(Circle(c.x, 2 * y0 - c.y, c.radius) for c in scenario.obstacles),
    )


def random_worlds(n: int) -> list[Scenario]:
    from fuzzynav.worlds import WorldSpec, generate_world

    return [generate_world(WorldSpec(), 21, i).scenario for i in range(n)]


def scenes(name: str) -> list[Scenario]:
    paper = [load_scenario(f"paper/{s}") for s in "abcdef"]
    return paper + random_worlds(1 if name in SLOW else 4)


@pytest.mark.parametrize(("name", "params"), CONFIGS, ids=str)
def test_the_mirrored_world_gives_the_mirrored_path(name: str, params: dict[str, str]) -> None:
    for scenario in scenes(name):
        y0 = float(scenario.start.y)
        one = simulate(scenario, make_controller(name, **params))
        two = simulate(mirrored(scenario), make_controller(name, **params))
        where = f"{name} {params} {scenario.name}"
        assert one.outcome == two.outcome, where
        assert len(one) == len(two), where
        np.testing.assert_allclose(two.x, one.x, rtol=0, atol=TOLERANCE, err_msg=where)
        np.testing.assert_allclose(two.y, 2 * y0 - one.y, rtol=0, atol=TOLERANCE, err_msg=where)
        np.testing.assert_allclose(two.omega, -one.omega, rtol=0, atol=TOLERANCE, err_msg=where)
        np.testing.assert_allclose(two.v, one.v, rtol=0, atol=TOLERANCE, err_msg=where)


@pytest.fixture(params=["numpy", "numba"])
def backend(request: pytest.FixtureRequest) -> Iterator[str]:
    """Each kernel backend in turn (``fuzzynav.kernels``; numba from the extra ``fast``)."""
    if request.param == "numba":
        pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")
    kernels.use(request.param)
    try:
        yield request.param
    finally:
        kernels.use("numpy")


@pytest.mark.parametrize("name", sorted(SLOW))
def test_the_batched_twin_gives_the_mirrored_path(name: str, backend: str) -> None:
    """The batched dwa and vfh (as the bench runs them), in 8 random worlds at once, with
    numpy and with the compiled twins."""
    from fuzzynav.sim.batch import simulate_batch

    worlds = random_worlds(8)
    runs = simulate_batch([*worlds, *map(mirrored, worlds)], make_controller(name))
    for scenario, one, two in zip(worlds, runs[:8], runs[8:], strict=True):
        y0 = float(scenario.start.y)
        assert one.outcome == two.outcome, scenario.name
        assert len(one) == len(two), scenario.name
        np.testing.assert_allclose(two.x, one.x, rtol=0, atol=TOLERANCE, err_msg=scenario.name)
        np.testing.assert_allclose(two.y, 2 * y0 - one.y, rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(two.omega, -one.omega, rtol=0, atol=TOLERANCE)


SYMMETRIC = {  # documented in docs/controllers.md ("Symmetry" and "Ties")
    ("fuzzy", "front=all"): "reached",
    ("fuzzy", "front=cone"): "reached",
    ("fuzzy", "front=cos"): "collision",
    ("fuzzy", "speed_law=pause"): "reached",
    ("spf", ""): "collision",
    ("fajen-warren", ""): "collision",
    ("apf", ""): "reached",
    ("dwa", ""): "reached",
    ("vfh", ""): "reached",
}
#: The side of the first turn, where a tie rule (not rounding) decides it: dwa's and vfh's
#: documented right turn; apf's force points straight back, ``atan2(+0, F_x < 0) = +pi``.
FIRST_TURN = {"apf": 1.0, "dwa": -1.0, "vfh": -1.0}


@pytest.mark.parametrize(("name", "params"), list(SYMMETRIC), ids=str)
def test_an_obstacle_exactly_on_the_line(name: str, params: str) -> None:
    """The symmetric world: the potential models' obstacle term vanishes at phi_o = 0, so
    they drive straight into it; the fuzzy centroids at bearing 0 are 0 only to rounding
    (about 4e-16 rad/s), which the unstable equilibrium amplifies: the robot holds the line
    for seconds, then leaves it and passes, or with front=cos grazes the obstacle. apf,
    dwa and vfh hold the line exactly until a tie rule sends them to a documented side."""
    scenario = dataclasses.replace(load_scenario("paper/c"), obstacles=(Circle(2.0, 0.0, 0.3),))
    kwargs = dict(item.split("=") for item in params.split()) if params else {}
    trajectory = simulate(scenario, make_controller(name, **kwargs))
    assert trajectory.outcome == SYMMETRIC[(name, params)]
    y = np.asarray(trajectory.y)
    omega = np.asarray(trajectory.omega)
    if name in FIRST_TURN:
        first = int(np.flatnonzero(omega != 0.0)[0])
        assert np.all(y[: first + 1] == 0.0)  # exact symmetry until the tie is broken
        assert np.sign(omega[first]) == FIRST_TURN[name]
        assert np.abs(y).max() > 0.1  # and the obstacle is passed, not hit
    elif name != "fuzzy":
        assert np.all(y == 0.0)  # exact symmetry: never a turn
    else:
        assert abs(float(trajectory.omega[0])) < 1e-12  # the equilibrium, to rounding
        early = np.asarray(trajectory.t) < 5.0
        assert np.abs(y[early]).max() < 1e-6  # held for seconds
        assert np.abs(y).max() > 0.1  # then left


@pytest.mark.parametrize("name", sorted(SLOW))
def test_the_batched_twins_break_the_tie_on_the_line(name: str, backend: str) -> None:
    """The symmetric world above, batched (with numpy and with the compiled twins): the
    exact symmetry holds until the documented tie rule turns right, as in the single run."""
    from fuzzynav.sim.batch import simulate_batch

    scenario = dataclasses.replace(load_scenario("paper/c"), obstacles=(Circle(2.0, 0.0, 0.3),))
    (trajectory,) = simulate_batch([scenario], make_controller(name))
    assert trajectory.outcome == SYMMETRIC[(name, "")]
    y, omega = np.asarray(trajectory.y), np.asarray(trajectory.omega)
    first = int(np.flatnonzero(omega != 0.0)[0])
    assert np.all(y[: first + 1] == 0.0)
    assert np.sign(omega[first]) == FIRST_TURN[name]
    assert np.abs(y).max() > 0.1
