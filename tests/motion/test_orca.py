"""The vectorised ORCA against the slow one-agent-at-a-time twin, and the crowd's rules."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzynav
from fuzzynav.motion.crowd import place_agents, rollout
from fuzzynav.motion.orca import orca_velocities
from fuzzynav.scenarios.loader import parse_scenario
from tests.reference import slow_orca

coordinate = st.integers(-40, 40).map(lambda i: i / 10.0)
speed = st.integers(-10, 10).map(lambda i: i / 10.0)


@st.composite
def crowds(draw: st.DrawFn) -> dict:
    """2-7 agents (some overlapping, some static and non-cooperative) in 1-3 episodes."""
    e = draw(st.integers(1, 3))
    a = draw(st.integers(2, 7))
    shape = (e, a)

    def grid(values: st.SearchStrategy[float], extra: tuple[int, ...] = ()) -> np.ndarray:
        n = int(np.prod(shape + extra))
        return np.array(draw(st.lists(values, min_size=n, max_size=n))).reshape(shape + extra)

    return {
        "position": grid(coordinate, (2,)),
        "velocity": grid(speed, (2,)),
        "preferred": grid(speed, (2,)),
        "radius": grid(st.sampled_from([0.1, 0.2, 0.35])),
        "max_speed": grid(st.sampled_from([0.0, 0.3, 0.5, 1.0])),
        "active": grid(st.sampled_from([True, True, True, False])).astype(bool),
        "cooperative": grid(st.booleans()).astype(bool),
        "dt": np.array(draw(st.lists(st.sampled_from([0.05, 0.1, 0.25]), min_size=e, max_size=e))),
        "time_horizon": np.array(
            draw(st.lists(st.sampled_from([1.0, 2.0, 5.0]), min_size=e, max_size=e))
        ),
        "neighbor_dist": np.array(
            draw(st.lists(st.sampled_from([1.0, 3.0, 15.0]), min_size=e, max_size=e))
        ),
        "max_neighbors": np.array(draw(st.lists(st.integers(1, 6), min_size=e, max_size=e))),
    }


@settings(max_examples=150)
@given(crowds())
def test_vectorised_orca_equals_the_slow_twin(c: dict) -> None:
    got = orca_velocities(**c)
    e, a = c["active"].shape
    for i in range(e):
        idx = [j for j in range(a) if c["active"][i, j]]
        pos = [tuple(c["position"][i, j]) for j in idx]
        vel = [tuple(c["velocity"][i, j]) for j in idx]
        for q, j in enumerate(idx):
            if c["max_speed"][i, j] == 0.0:
                assert tuple(got[i, j]) == (0.0, 0.0)
                continue
            want = slow_orca.new_velocity(
                q,
                pos,
                vel,
                tuple(c["preferred"][i, j]),
                [c["radius"][i, k] for k in idx],
                float(c["max_speed"][i, j]),
                [bool(c["cooperative"][i, k]) for k in idx],
                float(c["dt"][i]),
                float(c["time_horizon"][i]),
                float(c["neighbor_dist"][i]),
                int(c["max_neighbors"][i]),
            )
            assert np.hypot(*(got[i, j] - want)) < 1e-9, (i, j, got[i, j], want)
        for j in range(a):
            if not c["active"][i, j]:
                assert tuple(got[i, j]) == (0.0, 0.0)


CROWD = """
time_limit = 20.0
[start]
x = 0.0
y = 0.0
[goal]
x = 4.0
y = 0.0
[[obstacles]]
x = 2.0
y = 1.2
radius = 0.3
[crowd]
agents = 4
seed = 7
region = [0.5, -1.5, 3.5, 1.5]
"""


def test_crowd_is_seeded_clear_and_avoids_everything() -> None:
    s = parse_scenario(CROWD)
    assert s.crowd is not None
    starts, turns = place_agents(s.crowd, s.obstacles, (0.0, 0.0, 4.0, 0.0, 0.05))
    again, _ = place_agents(s.crowd, s.obstacles, (0.0, 0.0, 4.0, 0.0, 0.05))
    assert np.array_equal(starts, again)
    other = parse_scenario(CROWD.replace("seed = 7", "seed = 8"))
    assert not np.array_equal(
        starts, place_agents(other.crowd, s.obstacles, (0.0, 0.0, 4.0, 0.0, 0.05))[0]
    )
    assert (np.hypot(*(turns - starts).T) >= 1.0).all()
    samples = rollout([s]).samples[0]  # (S + 1, K, 2)
    r = s.crowd.radius
    pair = np.hypot(*(samples[:, :, None] - samples[:, None]).transpose(3, 0, 1, 2))
    k = samples.shape[1]
    pair[:, np.arange(k), np.arange(k)] = np.inf
    assert pair.min() > 2 * r - 1e-6  # ORCA keeps the agents apart
    wall = np.hypot(samples[..., 0] - 2.0, samples[..., 1] - 1.2)
    assert wall.min() > r + 0.3 - 1e-6  # and off the static circle
    steps = np.hypot(*np.diff(samples, axis=0).transpose(2, 0, 1))
    assert steps.max() <= s.crowd.speed * s.crowd.dt + 1e-12
    # The agents shuttle: someone reaches its turn-back point and heads home.
    reached = np.hypot(*(samples - turns[None]).transpose(2, 0, 1)).min(axis=0)
    assert (reached < 0.05).any()


def test_crowd_positions_interpolate_the_samples_exactly() -> None:
    s = parse_scenario(CROWD)
    plan = fuzzynav.motion.MotionPlan([s])
    x, y = plan.positions(np.array([1.25]))
    samples = rollout([s]).samples[0]
    mid = 0.5 * (samples[12] + samples[13])
    assert np.allclose(np.stack((x[0, 1:], y[0, 1:]), axis=1), mid, atol=1e-12)
