"""Compiled twins of the batched controllers' per-obstacle loops (area ``controllers``).

Each replaces a numpy function of :mod:`fuzzynav.controllers.batched` whose cost is the
number of numpy calls (one per obstacle column, or a dozen per step), not arithmetic:

* ``select_threat``: the fuzzy controller's ``front`` choice (``all``, ``cone``, ``cos``),
  first maximum per row as ``argmax``; ``cos`` uses numba's ``cos``, equal to numpy's on
  this machine (tests/fast/test_controllers.py checks it on drawn and real inputs);
* ``masked_column_sum``: the steering potentials' repulsion sum, column by column from 0;
* ``masked_column_subtract``: the potential field's repulsion, subtracted column by column;
* ``term_degrees``: the fuzzy controller's ``mu_Big`` (a Triangle or Trapezoid term's own
  formula, as ``Term.__call__`` computes it).

Same operations in the same order: the results are numpy's bit for bit. The ``exp``,
``tan`` and ``arctan2`` around them stay in numpy (numba's differ in the last bit).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.controllers.batched import select_threat as numpy_select_threat
from fuzzynav.fast.fuzzy import _trapezoid, _triangle
from fuzzynav.fuzzy.terms import Term, Trapezoid, Triangle

__all__ = [
    "masked_column_subtract",
    "masked_column_sum",
    "register",
    "select_threat",
    "term_degrees",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

_FRONTS = {"all": 0, "cone": 1, "cos": 2}
_HALF_PI = 0.5 * math.pi


@numba.njit(cache=True)
def _select(
    bearing: FloatArray, width: FloatArray, mask: BoolArray, front: int
) -> tuple[NDArray[np.int64], FloatArray, FloatArray]:  # pragma: no cover - compiled
    rows, m = bearing.shape
    col = np.empty(rows, dtype=np.int64)
    theta = np.empty(rows)
    phi = np.empty(rows)
    for i in range(rows):
        best = -np.inf
        at = 0
        for j in range(m):
            b = bearing[i, j]
            if not mask[i, j]:
                score = -np.inf
            elif front == 0:
                score = width[i, j]
            elif front == 1:
                score = width[i, j] if abs(b) <= _HALF_PI else -np.inf
            else:
                score = width[i, j] * np.cos(b) if abs(b) < _HALF_PI else 0.0
            if j == 0 or score > best:
                best, at = score, j
        has = best > 0.0 if front == 2 else np.isfinite(best)
        col[i] = at if has else -1
        theta[i] = best if has else 0.0
        phi[i] = bearing[i, at] if has else 0.0
    return col, theta, phi


@numba.njit(cache=True)
def _column_sum(terms: FloatArray, mask: BoolArray) -> FloatArray:  # pragma: no cover
    rows, m = terms.shape
    total = np.zeros(rows)
    for i in range(rows):
        s = 0.0
        for j in range(m):
            s += terms[i, j] if mask[i, j] else 0.0
        total[i] = s
    return total


@numba.njit(cache=True)
def _column_subtract(
    x: FloatArray, y: FloatArray, mask: BoolArray
) -> tuple[FloatArray, FloatArray]:  # pragma: no cover - compiled
    rows, m = x.shape
    rx = np.zeros(rows)
    ry = np.zeros(rows)
    for i in range(rows):
        sx = 0.0
        sy = 0.0
        for j in range(m):
            if mask[i, j]:  # (subtracting the numpy path's 0.0 changes nothing)
                sx -= x[i, j]
                sy -= y[i, j]
        rx[i] = sx
        ry[i] = sy
    return rx, ry


@numba.njit(cache=True)
def _degrees(x: FloatArray, kind: int, p: FloatArray) -> FloatArray:  # pragma: no cover
    out = np.empty(x.shape[0])
    for j in range(x.shape[0]):
        if kind == 0:
            out[j] = _triangle(x[j], p[0], p[1], p[2])
        else:
            out[j] = _trapezoid(x[j], p[0], p[1], p[2], p[3])
    return out


def _floats(a: FloatArray) -> FloatArray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _bools(a: BoolArray) -> BoolArray:
    return np.ascontiguousarray(a, dtype=np.bool_)


def select_threat(
    bearing: FloatArray, width: FloatArray, mask: BoolArray, front: str
) -> tuple[IntArray, FloatArray, FloatArray]:
    """Twin of :func:`fuzzynav.controllers.batched.select_threat` (same result)."""
    code = _FRONTS.get(front)
    if code is None:
        return numpy_select_threat(bearing, width, mask, front)
    col, theta, phi = _select(_floats(bearing), _floats(width), _bools(mask), code)
    return col.astype(np.intp), theta, phi


def term_degrees(term: Term, x: FloatArray) -> FloatArray:
    """Twin of :func:`fuzzynav.controllers.batched.term_degrees` (Triangle, Trapezoid)."""
    kind = type(term)
    if kind is not Triangle and kind is not Trapezoid:
        return np.asarray(term(x), dtype=np.float64)
    flat = _floats(np.asarray(x, dtype=np.float64).reshape(-1))
    params = np.array(term.parameters, dtype=np.float64)
    out = _degrees(flat, 0 if kind is Triangle else 1, params)
    return out.reshape(np.shape(x))


def masked_column_sum(terms: FloatArray, mask: BoolArray) -> FloatArray:
    """Twin of :func:`fuzzynav.controllers.batched.masked_column_sum`."""
    return _column_sum(_floats(terms), _bools(mask))


def masked_column_subtract(
    x: FloatArray, y: FloatArray, mask: BoolArray
) -> tuple[FloatArray, FloatArray]:
    """Twin of :func:`fuzzynav.controllers.batched.masked_column_subtract`."""
    return _column_subtract(_floats(x), _floats(y), _bools(mask))


def register() -> None:
    """Install the controllers' twins."""
    kernels.register("controllers.select_threat", select_threat)
    kernels.register("controllers.masked_column_sum", masked_column_sum)
    kernels.register("controllers.masked_column_subtract", masked_column_subtract)
    kernels.register("controllers.term_degrees", term_degrees)
