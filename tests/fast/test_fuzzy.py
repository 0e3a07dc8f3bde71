"""The compiled twin of the engine's batched evaluation (area ``fuzzy``): numpy's bits."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from fuzzynav import kernels
from fuzzynav.fuzzy import Engine, InputVariable, Triangle
from fuzzynav.fuzzy.systems import load_system
from tests.fuzzy.paper_systems import avoid_obstacle, go_to_target, with_defuzzifier
from tests.strategies import engines, smooth_terms

pytest.importorskip("numba", reason="make test installs fuzzynav[fast]")

SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(autouse=True)
def _numpy_after() -> Iterator[None]:
    yield
    kernels.use("numpy")


def _both(engine: Engine, values: dict[str, np.ndarray]) -> tuple[dict, dict]:  # type: ignore[type-arg]
    kernels.use("numpy")
    expected = engine.evaluate(values)
    kernels.use("numba")
    got = engine.evaluate(values)
    kernels.use("numpy")
    return expected, got


def _assert_bits(expected: dict, got: dict) -> None:  # type: ignore[type-arg]
    assert expected.keys() == got.keys()
    for name, e in expected.items():
        g = got[name]
        assert g.shape == e.shape
        assert g.dtype == e.dtype
        # Bit for bit (the sign of a zero included), not merely equal.
        assert np.array_equal(g.view(np.int64), e.view(np.int64)), (name, e, g)


@st.composite
def _arrays(draw: st.DrawFn, engine: Engine) -> dict[str, np.ndarray]:  # type: ignore[type-arg]
    n = draw(st.integers(1, 12))
    values = {}
    for v in engine.inputs:
        lo, hi = v.universe
        margin = 0.1 * (hi - lo)
        edges = [lo, hi, *(x for t in v.terms for x in t.parameters if lo <= x <= hi)]
        element = st.one_of(st.floats(lo - margin, hi + margin), st.sampled_from(edges))
        values[v.name] = np.array(draw(st.lists(element, min_size=n, max_size=n)))
    return values


@SETTINGS
@given(st.data())
def test_twin_equals_numpy_on_random_piecewise_linear_engines(data: st.DataObject) -> None:
    # Every operator combination and defuzzifier: the exact centroid in the kernel, the
    # others from the kernel's activations; inputs hit vertices and universe ends.
    engine = data.draw(engines(defuzzifiers=("centroid", "bisector", "som", "lom", "mom")))
    values = data.draw(_arrays(engine))
    note(repr(engine))
    _assert_bits(*_both(engine, values))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_twin_equals_numpy_with_smooth_terms(data: st.DataObject) -> None:
    # Gaussian, sigmoid and bell inputs are fuzzified by numpy, smooth outputs defuzzified
    # numerically by numpy: still bit for bit.
    engine = data.draw(engines(output_terms=smooth_terms(), resolution=201))
    values = data.draw(_arrays(engine))
    _assert_bits(*_both(engine, values))


def test_twin_equals_numpy_on_the_paper_systems() -> None:
    rng = np.random.default_rng(12)
    n = 4000
    goal = {"d_g": rng.uniform(-0.2, 0.8, n), "phi_g": rng.uniform(-4.0, 4.0, n)}
    obstacle = {"theta_o": rng.uniform(-0.2, 1.8, n), "phi_o": rng.uniform(-4.0, 4.0, n)}
    grid = np.linspace(-np.pi, np.pi, 201)
    obstacle_grid = {"theta_o": np.linspace(0, np.pi / 2, 201)[:, None], "phi_o": grid}
    for engine, values in (
        (load_system("go_to_target"), goal),
        (load_system("avoid_obstacle"), obstacle),
        (load_system("avoid_obstacle"), obstacle_grid),
        (go_to_target(), goal),
        (avoid_obstacle(), obstacle),
    ):
        _assert_bits(*_both(engine, values))
    for kind in ("bisector", "mom", "som", "lom"):  # the polyline path behind the kernel
        _assert_bits(*_both(with_defuzzifier(go_to_target(), kind), goal))


def test_twin_equals_the_scalar_path_and_keeps_shapes() -> None:
    engine = load_system("avoid_obstacle")
    theta = np.linspace(0.0, 1.6, 7)[:, None]
    phi = np.linspace(-3.2, 3.2, 5)
    kernels.use("numba")
    got = engine.evaluate({"theta_o": theta, "phi_o": phi})["omega_o"]
    assert got.shape == (7, 5)
    for i, t in enumerate(theta[:, 0]):
        for j, p in enumerate(phi):
            expected = engine.evaluate_scalar({"theta_o": float(t), "phi_o": float(p)})
            assert got[i, j] == pytest.approx(expected["omega_o"], abs=1e-12)


def test_twin_reports_bad_input_as_numpy_does() -> None:
    engine = load_system("go_to_target")
    kernels.use("numba")
    with pytest.raises(ValueError, match=r"input 'phi_g': expected numbers, got NaN"):
        engine.evaluate({"d_g": np.zeros(3), "phi_g": np.array([0.0, np.nan, 1.0])})
    strict = Engine(
        "strict",
        [InputVariable("x", (0.0, 1.0), (Triangle("A", 0.0, 0.5, 1.0),), policy="reject")],
        list(engine.outputs),
        ["if x is A then omega_g is Zero"],
    )
    with pytest.raises(ValueError, match=r"policy 'reject'"):
        strict.evaluate({"x": np.array([0.5, 2.0])})
    assert strict.evaluate({"x": np.array([0.5, 1.0])})["omega_g"].shape == (2,)
    assert engine.evaluate({"d_g": np.zeros(0), "phi_g": np.zeros(0)})["omega_g"].shape == (0,)
