"""The complete language's Triangle and Trapezoid: the fast form equals the branch form."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.fuzzy.general import FllTerm

_COORD = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


def _branches(kind: str, p: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    """fuzzylite's definitions, branch by branch (the slow, obvious twin)."""
    out = np.empty_like(x)
    for i, v in enumerate(x.tolist()):
        if kind == "Triangle":
            a, b, c = p
            out[i] = (
                0.0 if v < a or v > c
                else 1.0 if v == b
                else (v - a) / (b - a) if v < b
                else (c - v) / (c - b)
            )  # fmt: skip
        else:
            a, b, c, d = p
            out[i] = (
                0.0 if v < a or v > d
                else 1.0 if b <= v <= c
                else (v - a) / (b - a) if v < b
                else (d - v) / (d - c)
            )  # fmt: skip
    return out


@settings(max_examples=300, deadline=None)
@given(
    st.lists(_COORD, min_size=4, max_size=4, unique=True),
    st.lists(_COORD, min_size=1, max_size=20),
    st.booleans(),
)
def test_fast_form_equals_the_branches(coords: list[float], xs: list[float], tri: bool) -> None:
    kind = "Triangle" if tri else "Trapezoid"
    p = tuple(sorted(coords)[: 3 if tri else 4])
    edges = [v for q in p for v in (q, np.nextafter(q, -np.inf), np.nextafter(q, np.inf))]
    x = np.array([*xs, *edges, np.inf, -np.inf])
    got = FllTerm("t", kind, p).membership(x, {})
    np.testing.assert_array_equal(got, _branches(kind, p, x))
    assert np.isnan(FllTerm("t", kind, p).membership(np.array([np.nan]), {})).all()
