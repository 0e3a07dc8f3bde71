"""The compiled twin of the Mamdani engine's batched evaluation (area ``fuzzy``).

:func:`evaluate_flat` replaces :func:`fuzzynav.fuzzy.engine.evaluate_flat` (what
:meth:`Engine.evaluate <fuzzynav.fuzzy.Engine.evaluate>` calls) by one compiled call per
evaluation: check and clip the inputs, fuzzify, run every rule's antecedent program,
merge the activations into slots and, for each output on the exact inclusion-exclusion
path (centroid with implication min and aggregation max: the paper's two systems), the
closed-form centroid. It walks the arrays of
:meth:`Inference.tables <fuzzynav.fuzzy.inference.Inference.tables>` point by point in the
numpy path's operation order (the same IEEE operations: ``+ - * /``, min and max), so the
result is bit for bit the numpy one (tests/fast/test_fuzzy.py).

Falls back to numpy for what it does not compile: a complete fuzzylite system
(``Engine.from_system``); terms other than Triangle, Trapezoid and step-free
piecewise-linear ones are fuzzified by numpy before the call (their ``exp`` differs from
numba's in the last bit); outputs on the general polyline or numerical path (bisector,
maxima, implication product, aggregation sum, smooth terms) are defuzzified by numpy from
the compiled activations; a NaN input is reported by the numpy path.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import NDArray

from fuzzynav import kernels
from fuzzynav.fuzzy.engine import evaluate_flat as numpy_evaluate_flat
from fuzzynav.fuzzy.general import GeneralInference
from fuzzynav.fuzzy.inference import Inference
from fuzzynav.fuzzy.tables import (
    AND,
    INTERP,
    LOAD,
    LOAD_NOT,
    NOT,
    NUMPY,
    TRIANGLE,
    Tables,
)
from fuzzynav.fuzzy.variables import InputVariable

__all__ = ["evaluate_flat", "register"]

FloatArray = NDArray[np.float64]

_PREPARED: weakref.WeakKeyDictionary[Inference, _Prepared] = weakref.WeakKeyDictionary()
_NO_ROWS = np.zeros((0, 0))


@numba.njit(cache=True)
def _triangle(x: float, a: float, b: float, c: float) -> float:  # pragma: no cover - compiled
    """``Triangle.__call__`` at one point, in its operation order."""
    rise = (x - a) / (b - a) if b > a else (1.0 if x >= b else 0.0)
    fall = (c - x) / (c - b) if c > b else (1.0 if x <= b else 0.0)
    out = min(rise, fall)
    if x <= a or x >= c:
        out = 0.0
    if x == b:
        out = 1.0
    return min(max(out, 0.0), 1.0)


@numba.njit(cache=True)
def _trapezoid(x: float, a: float, b: float, c: float, d: float) -> float:  # pragma: no cover
    """``Trapezoid.__call__`` at one point, in its operation order."""
    rise = (x - a) / (b - a) if b > a else (1.0 if x >= b else 0.0)
    fall = (d - x) / (d - c) if d > c else (1.0 if x <= c else 0.0)
    out = min(min(rise, fall), 1.0)  # noqa: PLW3301 - the numpy formula's order
    if x <= a or x >= d:
        out = 0.0
    if b <= x <= c:
        out = 1.0
    return min(max(out, 0.0), 1.0)


@numba.njit(cache=True)
def _kernel(  # noqa: PLR0917 - one compiled call walks every table (arrays, not objects)
    X: FloatArray,
    low: FloatArray,
    high: FloatArray,
    clip: NDArray[np.int64],
    deg_input: NDArray[np.int64],
    deg_kind: NDArray[np.int64],
    deg_off: NDArray[np.int64],
    deg_x: FloatArray,
    deg_y: FloatArray,
    given: FloatArray,
    code: NDArray[np.int64],
    arg: NDArray[np.int64],
    rule_off: NDArray[np.int64],
    weights: FloatArray,
    conj_min: int,
    disj_max: int,
    merge_by_sum: int,
    target: NDArray[np.int64],
    target_off: NDArray[np.int64],
    slot_off: NDArray[np.int64],
    exact: NDArray[np.int64],
    center: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    default: FloatArray,
    parent_off: NDArray[np.int64],
    parents: NDArray[np.int64],
    piece_off: NDArray[np.int64],
    sub: NDArray[np.int64],
    piece_low: FloatArray,
    piece_high: FloatArray,
    piece_weights: FloatArray,
) -> tuple[int, FloatArray, FloatArray]:  # pragma: no cover - compiled
    n_in, n = X.shape
    n_out = exact.shape[0]
    values = np.empty((n_out, n))
    acts = np.zeros((slot_off[n_out], n))
    # Inputs: a NaN is reported (the numpy path raises the error), clip as np.clip does.
    Xc = np.empty((n_in, n))
    for i in range(n_in):
        for j in range(n):
            x = X[i, j]
            if np.isnan(x):
                return 1, values, acts
            if clip[i] == 1:
                x = min(max(x, low[i]), high[i])
            Xc[i, j] = x
    # Fuzzification, one row per (input, term).
    n_deg = deg_kind.shape[0]
    degrees = np.empty((n_deg, n))
    for d in range(n_deg):
        kind = deg_kind[d]
        i = deg_input[d]
        p0, p1 = deg_off[d], deg_off[d + 1]
        if kind == INTERP:
            degrees[d] = np.interp(Xc[i], deg_x[p0:p1], deg_y[p0:p1])
        elif kind == NUMPY:
            degrees[d] = given[d]
        elif kind == TRIANGLE:
            a, b, c = deg_x[p0], deg_x[p0 + 1], deg_x[p0 + 2]
            for j in range(n):
                degrees[d, j] = _triangle(Xc[i, j], a, b, c)
        else:
            a, b, c, e = deg_x[p0], deg_x[p0 + 1], deg_x[p0 + 2], deg_x[p0 + 3]
            for j in range(n):
                degrees[d, j] = _trapezoid(Xc[i, j], a, b, c, e)
    stack = np.empty(max(1, code.shape[0]))
    n_rules = weights.shape[0]
    width = 1
    pieces = 1
    for o in range(n_out):
        width = max(width, slot_off[o + 1] - slot_off[o] + parent_off[o + 1] - parent_off[o])
        pieces = max(pieces, piece_off[o + 1] - piece_off[o])
    cs = np.empty(width)
    z = np.empty(3 * pieces)  # one column of Z: c' of every piece, then r², then r³
    for j in range(n):
        # Rules: strength, weight, activation of the target slots.
        for r in range(n_rules):
            top = 0
            for q in range(rule_off[r], rule_off[r + 1]):
                op = code[q]
                if op == LOAD:
                    stack[top] = degrees[arg[q], j]
                    top += 1
                elif op == LOAD_NOT:
                    stack[top] = 1.0 - degrees[arg[q], j]
                    top += 1
                elif op == NOT:
                    stack[top - 1] = 1.0 - stack[top - 1]
                else:
                    a, b = stack[top - 2], stack[top - 1]
                    top -= 1
                    if op == AND:
                        stack[top - 1] = min(a, b) if conj_min == 1 else a * b
                    else:
                        stack[top - 1] = max(a, b) if disj_max == 1 else a + b - a * b
            s = stack[0]
            w = weights[r]
            if w != 1.0:
                s = s * w
            for q in range(target_off[r], target_off[r + 1]):
                k = target[q]
                if merge_by_sum == 1:
                    acts[k, j] += s
                elif s > acts[k, j]:
                    acts[k, j] = s
        # Exact centroids: the inclusion-exclusion pieces of each such output.
        for o in range(n_out):
            if exact[o] == 0:
                continue
            s0 = slot_off[o]
            k_terms = slot_off[o + 1] - s0
            q0, q1 = parent_off[o], parent_off[o + 1]
            for k in range(k_terms):
                cs[k] = acts[s0 + k, j]
            for q in range(q0, q1):
                cs[k_terms + q - q0] = min(cs[parents[q, 0]], acts[s0 + parents[q, 1], j])
            p0, p1 = piece_off[o], piece_off[o + 1]
            n_p = p1 - p0
            w0 = 3 * p0
            for p in range(n_p):
                c = min(cs[sub[p0 + p]], piece_high[p0 + p])
                r_ = max(c - piece_low[p0 + p], 0.0)
                rr = r_ * r_
                z[p] = c
                z[n_p + p] = rr
                z[2 * n_p + p] = r_ * rr
            area = 0.0
            moment = 0.0
            for q in range(3 * n_p):  # summed in Z's row order, from the first term
                ta = piece_weights[0, w0 + q] * z[q]
                tm = piece_weights[1, w0 + q] * z[q]
                if q == 0:
                    area, moment = ta, tm
                else:
                    area += ta
                    moment += tm
            if area > 0.0:
                value = center[o] + moment / area
                values[o, j] = min(max(value, lo[o]), hi[o])
            else:
                values[o, j] = default[o]
    return 0, values, acts


_INTS = (
    "clip", "deg_input", "deg_kind", "deg_off", "code", "arg", "rule_off", "target",
    "target_off", "slot_off", "exact", "parent_off", "parents", "piece_off", "sub",
)  # fmt: skip
_FLOATS = (
    "low", "high", "deg_x", "deg_y", "weights", "center", "lo", "hi", "default",
    "piece_low", "piece_high", "piece_weights",
)  # fmt: skip
_OPERATORS = ("conj_min", "disj_max", "merge_by_sum")
_HEAD = len(_INTS) + 1 + len(_FLOATS) + 1 + len(_OPERATORS)


def _pack(t: Tables) -> tuple[NDArray[np.int64], FloatArray]:
    """Every table in one int64 and one float64 array (one dispatch costs per argument).

    ``ints`` starts with a head: the offsets of the integer tables (from 0, after the
    head), those of the float tables in ``floats``, then the three operator flags.
    """
    int_parts = [np.asarray(getattr(t, k), dtype=np.int64).reshape(-1) for k in _INTS]
    float_parts = [np.asarray(getattr(t, k), dtype=np.float64).reshape(-1) for k in _FLOATS]
    int_off = np.cumsum([0] + [p.size for p in int_parts]) + _HEAD
    float_off = np.cumsum([0] + [p.size for p in float_parts])
    flags = [getattr(t, k) for k in _OPERATORS]
    head = np.concatenate([int_off, float_off, flags]).astype(np.int64)
    ints = np.concatenate([head, *int_parts]).astype(np.int64)
    return ints, np.concatenate(float_parts).astype(np.float64)


@numba.njit(cache=True)
def _packed(
    X: FloatArray, given: FloatArray, ints: NDArray[np.int64], floats: FloatArray
) -> tuple[int, FloatArray, FloatArray]:  # pragma: no cover - compiled
    """:func:`_kernel` on the arrays of :func:`_pack`."""
    f0 = 16  # len(_INTS) + 1: where the float offsets start in the head
    i = [ints[ints[k] : ints[k + 1]] for k in range(15)]
    f = [floats[ints[f0 + k] : ints[f0 + k + 1]] for k in range(12)]
    flags = ints[f0 + 13 : f0 + 16]
    parents = np.ascontiguousarray(i[12]).reshape(-1, 2)
    piece_weights = np.ascontiguousarray(f[11]).reshape(2, -1)
    return _kernel(
        X, f[0], f[1], i[0], i[1], i[2], i[3], f[2], f[3], given, i[4], i[5], i[6], f[4],
        flags[0], flags[1], flags[2], i[7], i[8], i[9], i[10], f[5], f[6], f[7], f[8],
        i[11], parents, i[13], i[14], f[9], f[10], piece_weights,
    )  # fmt: skip


@dataclass(frozen=True, slots=True)
class _Prepared:
    """What :func:`evaluate_flat` needs of one inference, built once."""

    ints: NDArray[np.int64]
    floats: FloatArray
    strict: tuple[int, ...]  # inputs whose policy is not clip
    numpy_terms: tuple[tuple[int, int, Callable[[FloatArray], FloatArray]], ...]
    n_degrees: int
    numpy_outputs: tuple[tuple[int, int, int], ...]  # (output, first slot, end slot)


def _prepare(inference: Inference, inputs: Sequence[InputVariable]) -> _Prepared:
    t = inference.tables()
    ints, floats = _pack(t)
    return _Prepared(
        ints,
        floats,
        tuple(i for i, v in enumerate(inputs) if v.policy != "clip"),
        tuple((d, int(t.deg_input[d]), fn) for d, fn in t.numpy_terms),
        int(t.deg_kind.shape[0]),
        tuple(
            (o, int(t.slot_off[o]), int(t.slot_off[o + 1]))
            for o in range(t.exact.shape[0])
            if not t.exact[o]
        ),
    )


def evaluate_flat(
    inference: Inference | GeneralInference,
    inputs: Sequence[InputVariable],
    n_outputs: int,
    flat: Sequence[FloatArray],
) -> list[FloatArray]:
    """The compiled twin of :func:`fuzzynav.fuzzy.engine.evaluate_flat` (same result)."""
    if type(inference) is not Inference:
        return numpy_evaluate_flat(inference, inputs, n_outputs, flat)
    prepared = _PREPARED.get(inference)
    if prepared is None:
        prepared = _PREPARED[inference] = _prepare(inference, inputs)
    for i in prepared.strict:
        inputs[i].checked(flat[i])  # raises on a value the policy refuses; kept as it is
    n = flat[0].shape[0]
    X = np.empty((len(flat), n))
    for i, x in enumerate(flat):
        X[i] = x
    given = _NO_ROWS
    if prepared.numpy_terms:
        given = np.zeros((prepared.n_degrees, n))
        for d, i, fn in prepared.numpy_terms:
            given[d] = fn(inputs[i].checked(X[i]))
    status, values, acts = _packed(X, given, prepared.ints, prepared.floats)
    if status:  # a NaN: the numpy path raises the error naming the input
        return numpy_evaluate_flat(inference, inputs, n_outputs, flat)
    outs = list(values)
    for o, first, end in prepared.numpy_outputs:
        outs[o] = inference.defuzzifiers[o].batch(acts[first:end])
    return outs


def register() -> None:
    """Install the twin of ``fuzzy.evaluate_flat``."""
    kernels.register("fuzzy.evaluate_flat", evaluate_flat)
