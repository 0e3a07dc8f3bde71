"""The social-force crowd: the vectorised model against a slow Euler twin, and its properties."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from fuzzynav.motion.crowd import CrowdState, rollout
from fuzzynav.motion.social import social_step
from fuzzynav.scenarios.loader import parse_scenario
from fuzzynav.scenarios.schema import ScenarioError
from fuzzynav.scenarios.writer import scenario_to_toml
from tests.motion import social_scenes
from tests.reference import slow_social

coordinate = st.integers(-30, 30).map(lambda i: i / 10.0)
velocity = st.integers(-6, 6).map(lambda i: i / 10.0)
SLOW_PARAMS = {
    "tau": 0.5,
    "repulsion": 2.1,
    "sigma": 0.3,
    "step_time": 2.0,
    "wall_repulsion": 10.0,
    "wall_range": 0.2,
    "view_angle": 100.0,
    "out_of_view": 0.5,
    "max_speed_factor": 1.3,
}


def _unit(v: tuple[float, float]) -> tuple[float, float]:
    n = math.hypot(*v)
    return (v[0] / n, v[1] / n) if n > 0 else (0.0, 0.0)


@st.composite
def states(draw: st.DrawFn) -> dict:
    a = draw(st.integers(2, 6))
    pos = draw(st.lists(st.tuples(coordinate, coordinate), min_size=a, max_size=a, unique=True))
    vel = draw(st.lists(st.tuples(velocity, velocity), min_size=a, max_size=a))
    goal = draw(st.lists(st.tuples(coordinate, coordinate), min_size=a, max_size=a))
    mover = draw(st.lists(st.sampled_from([True, True, False]), min_size=a, max_size=a))
    n_c = draw(st.integers(0, 2))
    circles = draw(
        st.lists(
            st.tuples(coordinate, coordinate, st.sampled_from([0.1, 0.3])),
            min_size=n_c,
            max_size=n_c,
        )
    )
    return {"pos": pos, "vel": vel, "goal": goal, "mover": mover, "circles": circles}


def _far_from_ties(s: dict) -> bool:
    """No pair where the gradient is singular (``b`` near 0) or the view weight is a tie."""
    cos_view = math.cos(math.radians(100.0))
    heading = [_unit((g[0] - p[0], g[1] - p[1])) for p, g in zip(s["pos"], s["goal"], strict=True)]
    for a, pa in enumerate(s["pos"]):
        for b, pb in enumerate(s["pos"]):
            if a == b:
                continue
            speed = math.hypot(*s["vel"][b])
            sx, sy = 2.0 * speed * heading[b][0], 2.0 * speed * heading[b][1]
            rx, ry = pa[0] - pb[0], pa[1] - pb[1]
            if slow_social._b(rx, ry, sx, sy) < 0.05:
                return False
            f = slow_social.pair_force(pa, pb, s["vel"][b], heading[b], 2.0, 2.1, 0.3)
            norm = math.hypot(*f)
            if (
                norm > 0
                and abs(-(heading[a][0] * f[0] + heading[a][1] * f[1]) / norm - cos_view) < 1e-4
            ):
                return False
    return all(math.hypot(p[0] - c[0], p[1] - c[1]) > 0.01 for p in s["pos"] for c in s["circles"])


@settings(max_examples=60, deadline=None)
@given(states())
def test_step_matches_the_slow_euler_twin(s: dict) -> None:
    assume(_far_from_ties(s))
    a = len(s["pos"])
    heading = [_unit((g[0] - p[0], g[1] - p[1])) for p, g in zip(s["pos"], s["goal"], strict=True)]
    desired = [(0.4 * h[0], 0.4 * h[1]) for h in heading]
    radius, speed = [0.15] * a, [0.4] * a
    want_pos, want_vel = slow_social.step(
        s["pos"],
        s["vel"],
        desired,
        heading,
        radius,
        speed,
        s["mover"],
        s["circles"],
        SLOW_PARAMS,
        0.1,
    )
    c = s["circles"]
    statics = (
        np.array([[x for x, _, _ in c]]).reshape(1, -1),
        np.array([[y for _, y, _ in c]]).reshape(1, -1),
        np.array([[r for _, _, r in c]]).reshape(1, -1),
        np.ones((1, len(c)), dtype=bool),
    )
    mover = np.array([s["mover"]])
    got_pos, got_vel = social_step(
        np.array([s["pos"]], dtype=np.float64),
        np.array([s["vel"]], dtype=np.float64),
        np.array([desired]),
        np.array([heading]),
        np.ones((1, a), dtype=bool),
        mover,
        np.array([radius]),
        np.array([speed]),
        statics,
        social_scenes.params(),
        np.array([0.1]),
    )
    np.testing.assert_allclose(got_vel[0], np.array(want_vel), atol=1e-6, rtol=1e-6)
    np.testing.assert_allclose(got_pos[0], np.array(want_pos), atol=1e-7)


def test_a_rollout_matches_the_slow_twin_step_by_step() -> None:
    """Four agents crossing, 60 steps: every step's state within 1e-6 m of the twin's."""
    scene = social_scenes.four_crossing()
    fast = social_scenes.run({**scene, "steps": 60})
    pos = [tuple(p) for p in np.array(scene["starts"], dtype=float)]
    vel = [(0.0, 0.0)] * 4
    goals = scene["goals"]
    for k in range(60):
        heading = [_unit((g[0] - p[0], g[1] - p[1])) for p, g in zip(pos, goals, strict=True)]
        dist = [math.hypot(g[0] - p[0], g[1] - p[1]) for p, g in zip(pos, goals, strict=True)]
        desired = [
            (min(0.4, d / 0.1) * h[0], min(0.4, d / 0.1) * h[1])
            for h, d in zip(heading, dist, strict=True)
        ]
        pos, vel = slow_social.step(
            pos, vel, desired, heading, [0.15] * 4, [0.4] * 4, [True] * 4, [], SLOW_PARAMS, 0.1
        )
        np.testing.assert_allclose(fast[k + 1], np.array(pos), atol=1e-6)


def _overlap(path: np.ndarray, radius: float = 0.15) -> float:
    a = path.shape[1]
    gaps = [
        np.hypot(*(path[:, i] - path[:, j]).T).min() - 2 * radius
        for i in range(a)
        for j in range(i + 1, a)
    ]
    return -min(gaps)


@pytest.mark.parametrize(
    "make", [social_scenes.head_on, social_scenes.four_crossing, social_scenes.perpendicular]
)
def test_crossings_arrive_without_overlap(make: object) -> None:
    scene = make()  # type: ignore[operator]
    path = social_scenes.run(scene)
    goals = np.array(scene["goals"])
    assert np.hypot(*(path[-1] - goals).T).max() < 0.05  # every agent arrived
    assert _overlap(path) < 0.0  # no two discs ever touched
    # ... and they did avoid each other: the straight lines would have collided.
    straight = (
        np.array(scene["starts"])[None]
        + np.linspace(0, 1, 200)[:, None, None] * (goals - np.array(scene["starts"]))[None]
    )
    assert _overlap(straight) > 0.0 or make is social_scenes.perpendicular


def test_overlap_does_not_grow_when_agents_start_overlapping() -> None:
    """Two agents placed overlapping, walking side by side: pushed apart, they never overlap
    again (though their goals are as close as their starts)."""
    scene = {"starts": [(0.0, 0.0), (0.0, 0.2)], "goals": [(5.0, 0.0), (5.0, 0.2)], "steps": 100}
    path = social_scenes.run(scene)
    depth = 0.3 - np.hypot(*(path[:, 0] - path[:, 1]).T)
    assert depth[0] > 0.0
    apart = int(np.argmax(depth < 0.0))
    assert apart > 0
    assert np.all(np.diff(depth[: apart + 1]) < 0.0)  # shrinking while they overlap
    assert np.all(depth[apart:] < 0.0)


@settings(max_examples=25, deadline=None)
@given(
    st.tuples(coordinate, coordinate),
    st.tuples(coordinate, coordinate),
    st.sampled_from([0.2, 0.4, 0.6]),
)
def test_free_space_agent_reaches_its_goal(start: tuple, goal: tuple, speed: float) -> None:
    distance = math.hypot(goal[0] - start[0], goal[1] - start[1])
    assume(distance > 0.1)
    steps = int((distance / speed + 3.0) / 0.1)
    path = social_scenes.run({"starts": [start], "goals": [goal], "steps": steps}, speed=speed)
    assert math.hypot(*(path[-1, 0] - np.array(goal))) < 0.02
    speeds = np.hypot(*np.diff(path[:, 0], axis=0).T) / 0.1
    assert speeds.max() <= 1.3 * speed + 1e-12  # the cap


@pytest.mark.parametrize(
    "make", [social_scenes.head_on, social_scenes.four_crossing, social_scenes.perpendicular]
)
def test_mirror_symmetry(make: object) -> None:
    """The scene mirrored in the x axis gives the mirrored paths (exactly)."""
    scene = make()  # type: ignore[operator]
    flip = {
        "starts": [(x, -y) for x, y in scene["starts"]],
        "goals": [(x, -y) for x, y in scene["goals"]],
        "steps": scene["steps"],
    }
    circles = ((2.0, 0.7, 0.3),)
    path = social_scenes.run(scene, circles=circles)
    mirrored = social_scenes.run(flip, circles=((2.0, -0.7, 0.3),))
    np.testing.assert_array_equal(mirrored[..., 0], path[..., 0])
    np.testing.assert_array_equal(mirrored[..., 1], -path[..., 1])


def test_static_circles_keep_agents_off() -> None:
    """An agent aimed at a wall circle (a little off centre) goes round it."""
    scene = {"starts": [(-3.0, 0.05)], "goals": [(3.0, 0.05)], "steps": 400}
    path = social_scenes.run(scene, circles=((0.0, 0.0, 0.4),))
    gap = np.hypot(*path[:, 0].T) - 0.4 - 0.15
    assert gap.min() > 0.0
    assert math.hypot(*(path[-1, 0] - np.array([3.0, 0.05]))) < 0.05


SOCIAL_TOML = """
name = "social"
[start]
x = 0.0
y = 0.0
theta = 0.0
[goal]
x = 6.0
y = 0.0
[[obstacles]]
x = 3.0
y = 0.5
radius = 0.3
[crowd]
model = "social"
agents = 4
seed = 3
{extra}
"""


def test_scenario_crowd_is_seeded_batched_and_round_trips() -> None:
    s = parse_scenario(
        SOCIAL_TOML.format(extra="repulsion = 3.0\nview_angle = 90"), source="s.toml"
    )
    assert s.crowd is not None
    assert (s.crowd.model, s.crowd.repulsion, s.crowd.view_angle) == ("social", 3.0, 90.0)
    assert parse_scenario(scenario_to_toml(s), source="s.toml") == s
    other = replace(s, crowd=replace(s.crowd, seed=4, agents=3))
    alone = rollout([s]).samples[0]
    both = rollout([other, s])
    np.testing.assert_array_equal(both.samples[1, : alone.shape[0], :4], alone)
    again = CrowdState([s])
    for _ in range(5):
        again.step()
    np.testing.assert_array_equal(again.pos[0, :4], alone[5])
    path = alone
    assert _overlap(path) < 0.0
    gap = np.hypot(path[..., 0] - 3.0, path[..., 1] - 0.5) - 0.3 - 0.15
    assert gap.min() > 0.0


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("view_angle = 200", "[crowd].view_angle: expected a number in (0, 180]"),
        ("out_of_view = 1.5", "[crowd].out_of_view: expected a number in [0, 1]"),
        ("repulsion = 0", "[crowd].repulsion: expected a number > 0"),
        ("reactive = 1", "[crowd].reactive: expected true or false"),
        ('model = "helbing"', "[crowd].model: expected one of: orca, social"),
    ],
)
def test_bad_social_keys_are_refused_in_one_line(extra: str, message: str) -> None:
    text = SOCIAL_TOML.format(extra=extra)
    if extra.startswith("model"):
        text = text.replace('model = "social"\n', "")
    with pytest.raises(ScenarioError) as err:
        parse_scenario(text, source="s.toml")
    assert message in str(err.value)
    assert str(err.value).startswith("s.toml: ")
