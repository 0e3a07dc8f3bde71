"""numpy's elementwise semantics for scalars inside numba kernels (bit for bit).

``np.minimum`` and ``np.maximum`` propagate NaN (Python's ``min``/``max`` do not);
``np.mod`` is ``fmod`` with the sign fixed, which numba's ``%`` computes slowly (about
50 ns): :func:`mod` takes the exact shortcuts first (``fmod(a, b) = a`` for ``0 <= a <
b``, ``a - b`` for ``b <= a < 2 b``, exact by Sterbenz's lemma; numpy's own ``a + b`` for
``-b < a < 0``) and numpy's algorithm otherwise.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["maximum", "minimum", "mod"]


@numba.njit(cache=True, error_model="numpy")
def minimum(a: float, b: float) -> float:  # pragma: no cover - compiled
    """``np.minimum``: NaN if either is NaN."""
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return a if a <= b else b


@numba.njit(cache=True, error_model="numpy")
def maximum(a: float, b: float) -> float:  # pragma: no cover - compiled
    """``np.maximum``: NaN if either is NaN."""
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return a if a >= b else b


@numba.njit(cache=True, error_model="numpy")
def mod(a: float, b: float) -> float:  # pragma: no cover - compiled
    """``np.mod(a, b)`` for ``b > 0`` (module docstring)."""
    if a >= 0.0:
        if a < b:
            return a + 0.0  # -0.0 becomes +0.0, as numpy's copysign(0, b)
        if a < 2.0 * b:
            return a - b
    elif a > -b:
        return a + b
    m: float = np.fmod(a, b)
    if m != 0.0:
        if (b < 0.0) != (m < 0.0):
            m += b
    else:
        m = math.copysign(0.0, b)
    return m
