"""Invariants of the engine on random systems (hypothesis), and the paper's mirror symmetry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from tests.fuzzy.paper_systems import avoid_obstacle, go_to_target, with_defuzzifier
from tests.reference import slow_mamdani
from tests.strategies import engines, input_points, smooth_terms

ALL_DEFUZZIFIERS = ("centroid", "bisector", "som", "lom", "mom")
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.data())
def test_exact_path_equals_fine_numerical_integration(data: st.DataObject) -> None:
    # Random piecewise-linear systems, every operator combination: the engine's closed
    # forms against the slow reference (exact to rounding on piecewise-linear sets).
    engine = data.draw(engines(defuzzifiers=("centroid", "bisector")))
    point = data.draw(input_points(engine))
    system = slow_mamdani.system_from_engine(engine)
    note(repr(system))
    expected = slow_mamdani.evaluate(system, point, points=2001)
    got = engine.evaluate_scalar(point)
    for out in engine.outputs:
        width = out.universe[1] - out.universe[0]
        assert got[out.name] == pytest.approx(expected[out.name], abs=1e-9 * width)


@SETTINGS
@given(st.data())
def test_maximum_defuzzifiers_return_a_maximiser(data: st.DataObject) -> None:
    # som <= mom <= lom would not hold for mom over separate plateaus; what must hold is
    # that som and lom maximise f, nothing left of som (right of lom) does, and mom lies
    # between them.
    engine = data.draw(engines(defuzzifiers=("som",)))
    point = data.draw(input_points(engine))
    system = slow_mamdani.system_from_engine(engine)
    note(repr(system))
    for out in engine.outputs:
        f = slow_mamdani.aggregated(system, point, out.name)
        X, F = slow_mamdani.polyline(f, *out.universe, points=2001)
        top = F.max()
        values = {}
        for kind in ("som", "lom", "mom"):
            e = with_defuzzifier(engine, kind)
            values[kind] = e.evaluate_scalar(point)[out.name]
        if top <= 0:
            assert values == dict.fromkeys(values, out.default)
            continue
        tol = 1e-9 * max(1.0, top)
        assert float(f(np.array(values["som"]))) >= top - tol
        assert float(f(np.array(values["lom"]))) >= top - tol
        assert values["mom"] >= values["som"] - 1e-9
        assert values["mom"] <= values["lom"] + 1e-9
        left_of_som = values["som"] - 1e-6 > X
        assert np.all(F[left_of_som] < top * (1 - 1e-12))  # nothing further left is a maximum


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_numerical_path_matches_the_reference_within_its_documented_error(
    data: st.DataObject,
) -> None:
    # Smooth output terms sampled on 10,001 points: the trapezoid rule's error is
    # ~ h^2 f'' / 12, so for a feature of width sigma the centroid moves by about
    # h^2 / (12 sigma). The strategy's narrowest feature is sigma = 0.1 (Gaussian; Sigmoid
    # and Bell are wider), hence the tolerance h^2 / 0.1 (an 8x margin).
    engine = data.draw(engines(output_terms=smooth_terms(), defuzzifiers=("centroid",)))
    point = data.draw(input_points(engine))
    system = slow_mamdani.system_from_engine(engine)
    note(repr(system))
    expected = slow_mamdani.evaluate(system, point)
    got = engine.evaluate_scalar(point)
    for out in engine.outputs:
        width = out.universe[1] - out.universe[0]
        assert got[out.name] == pytest.approx(expected[out.name], abs=(width / 10_000) ** 2 / 0.1)


@SETTINGS
@given(st.data())
def test_outputs_lie_in_the_universe_and_batch_equals_the_loop_of_scalars(
    data: st.DataObject,
) -> None:
    engine = data.draw(engines(defuzzifiers=ALL_DEFUZZIFIERS))
    points = data.draw(st.lists(input_points(engine), min_size=1, max_size=6))
    batch = engine.evaluate({v.name: np.array([p[v.name] for p in points]) for v in engine.inputs})
    for i, point in enumerate(points):
        scalar = engine.evaluate_scalar(point)
        for out in engine.outputs:
            lo, hi = out.universe
            assert lo <= scalar[out.name] <= hi or scalar[out.name] == out.default
            assert batch[out.name][i] == pytest.approx(scalar[out.name], abs=1e-12 * (hi - lo))


@settings(max_examples=300, deadline=None)
@given(st.floats(0.0, 0.5), st.floats(-math.pi, math.pi))
def test_go_to_target_mirrored_bearing_gives_mirrored_turn(d: float, phi: float) -> None:
    engine = go_to_target()
    left = engine.evaluate_scalar({"d_g": d, "phi_g": phi})["omega_g"]
    right = engine.evaluate_scalar({"d_g": d, "phi_g": -phi})["omega_g"]
    assert right == pytest.approx(-left, abs=1e-12)


@settings(max_examples=300, deadline=None)
@given(st.floats(0.0, math.pi / 2), st.floats(0.0, math.pi))
def test_avoid_obstacle_mirrored_bearing_gives_mirrored_turn(theta: float, phi: float) -> None:
    # SPEC 4 v2: Right(phi) = Left(-phi) over the whole range, also near phi_o = 0 (version
    # 1's sets overlapped on [-0.1, 0], and this test had to leave that strip out).
    engine = avoid_obstacle()
    left = engine.evaluate_scalar({"theta_o": theta, "phi_o": phi})["omega_o"]
    right = engine.evaluate_scalar({"theta_o": theta, "phi_o": -phi})["omega_o"]
    assert right == pytest.approx(-left, abs=1e-12)
    # An obstacle to the left turns the robot right. For theta -> 0 the turn vanishes
    # (about -1e-6 theta); rounding of the centroid (~1e-16 x the universe width) can then
    # give +4e-16, hence the same 1e-12 allowance as the mirror check.
    assert left <= 1e-12


def test_obstacle_dead_ahead_gives_no_turn_and_either_side_turns_away() -> None:
    # SPEC section 4 version 2: mirror-image sets; dead ahead is the symmetric equilibrium.
    engine = avoid_obstacle()
    assert engine.evaluate_scalar({"theta_o": math.pi / 2, "phi_o": 0.0})["omega_o"] == (
        pytest.approx(0.0, abs=1e-12)
    )
    assert engine.evaluate_scalar({"theta_o": math.pi / 2, "phi_o": 0.06})["omega_o"] < -1.0
    assert engine.evaluate_scalar({"theta_o": math.pi / 2, "phi_o": -0.06})["omega_o"] > 1.0
