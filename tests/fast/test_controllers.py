"""Compiled twins of the batched controllers (area ``controllers``) and whole batched runs:
numba gives numpy's results bit for bit."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav import kernels
from fuzzynav.controllers import batched
from fuzzynav.controllers.registry import make_controller
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.sim.batch import simulate_batch
from fuzzynav.worlds import WorldSpec, generate_world
from tests.strategies import trapezoids, triangles

pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")

HALF_PI = 0.5 * math.pi


@pytest.fixture(autouse=True)
def _numpy_after() -> Iterator[None]:
    yield
    kernels.use("numpy")


def _bits(a: np.ndarray, b: np.ndarray) -> bool:  # type: ignore[type-arg]
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind == "f":
        return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))
    return a.dtype == b.dtype and np.array_equal(a, b)


@st.composite
def _obstacles(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # type: ignore[type-arg]
    rows, m = draw(st.integers(1, 6)), draw(st.integers(1, 5))
    special = st.sampled_from([-math.pi, -HALF_PI, -0.0, 0.0, HALF_PI, 3.0])
    angle = st.one_of(st.floats(-math.pi, math.pi), special)
    width = st.one_of(st.floats(0.0, HALF_PI), st.sampled_from([0.0, 0.3, HALF_PI]))
    shape = (rows, m)
    bearing = np.array(draw(st.lists(angle, min_size=rows * m, max_size=rows * m)))
    widths = np.array(draw(st.lists(width, min_size=rows * m, max_size=rows * m)))
    mask = np.array(draw(st.lists(st.booleans(), min_size=rows * m, max_size=rows * m)))
    return bearing.reshape(shape), widths.reshape(shape), mask.reshape(shape)


def _twin(name: str):  # type: ignore[no-untyped-def]
    kernels.use("numba")
    twin = kernels.lookup(f"controllers.{name}", getattr(batched, name))
    kernels.use("numpy")
    assert twin is not getattr(batched, name)
    return twin


@settings(max_examples=150, deadline=None)
@given(_obstacles(), st.sampled_from(["all", "cone", "cos"]))
def test_select_threat_twin_is_numpy_bit_for_bit(obstacles, front: str) -> None:  # type: ignore[no-untyped-def]
    expected = batched.select_threat(*obstacles, front)
    got = _twin("select_threat")(*obstacles, front)
    for e, g in zip(expected, got, strict=True):
        assert _bits(e, g), (front, obstacles, expected, got)


@settings(max_examples=100, deadline=None)
@given(_obstacles(), st.floats(-1e3, 1e3), st.sampled_from([-0.0, 0.0, 1e-300]))
def test_column_sums_twins_are_numpy_bit_for_bit(obstacles, scale: float, tiny: float) -> None:  # type: ignore[no-untyped-def]
    bearing, width, mask = obstacles
    terms = scale * bearing * width + tiny
    assert _bits(batched.masked_column_sum(terms, mask), _twin("masked_column_sum")(terms, mask))
    expected = batched.masked_column_subtract(terms, bearing, mask)
    got = _twin("masked_column_subtract")(terms, bearing, mask)
    for e, g in zip(expected, got, strict=True):
        assert _bits(e, g)


@settings(max_examples=150, deadline=None)
@given(st.one_of(triangles(), trapezoids()), st.data())
def test_term_degrees_twin_is_the_terms_own_formula_bit_for_bit(term, data) -> None:  # type: ignore[no-untyped-def]
    # Vertical steps included (a = b, c = d are drawn): the formula, not an interpolation.
    near = st.one_of(st.sampled_from(term.parameters), st.floats(-1e3, 1e3))
    x = np.array(data.draw(st.lists(near, min_size=1, max_size=12))).reshape(-1, 1)
    assert _bits(batched.term_degrees(term, x), _twin("term_degrees")(term, x))


def _scenes() -> list:  # type: ignore[type-arg]
    paper = [load_scenario(f"paper/{s}") for s in "abcdef"]
    return paper + [generate_world(WorldSpec(), 0, i).scenario for i in range(6)]


@pytest.mark.parametrize(
    ("name", "params"),
    [
        ("fuzzy", {}),
        ("fuzzy", {"front": "cos", "speed_law": "pause"}),
        ("fuzzy", {"front": "cone"}),
        ("spf", {}),
        ("fajen-warren", {}),
        ("apf", {}),
    ],
)
def test_batched_run_with_numba_is_numpy_bit_for_bit(name: str, params: dict) -> None:  # type: ignore[type-arg]
    scenes = _scenes()
    kernels.use("numpy")
    expected = simulate_batch(scenes, make_controller(name, **params), record_internals=True)
    kernels.use("numba")
    got = simulate_batch(scenes, make_controller(name, **params), record_internals=True)
    for e, g in zip(expected, got, strict=True):
        assert e.outcome == g.outcome
        assert e.columns == g.columns
        for column in e.columns:
            if column != "compute_us":  # measured time
                assert _bits(e[column], g[column]), (e.scenario_name, column)
