"""A compiled Mamdani inference as flat arrays, for a compiled evaluator.

:meth:`fuzzynav.fuzzy.inference.Inference.tables` describes the whole batched evaluation
(fuzzification, rule strengths, activations, the exact inclusion-exclusion centroid) as
integer and float arrays with offsets, which a compiled twin (``fuzzynav.fast.fuzzy``)
walks point by point in the same operation order as the numpy path. Numpy only: this
module knows neither numba nor robots.

Fuzzification (one row ``d`` per (input, term) some rule uses) has a kind per row:

* ``INTERP``: ``np.interp`` on the term's vertices (``x``: abscissae, ``y``: degrees), the
  numpy path's choice for piecewise-linear terms without a vertical step;
* ``TRIANGLE`` / ``TRAPEZOID``: the term's own formula (``x``: its parameters), for those
  with a vertical step;
* ``NUMPY``: any other term, evaluated by numpy before the compiled call (``numpy_terms``).

Antecedents are postfix programs (``code``, ``arg``): ``LOAD i`` pushes degree ``i``,
``LOAD_NOT i`` pushes ``1 - d_i``, ``NOT`` replaces the top ``t`` by ``1 - t``, ``AND`` and
``OR`` combine the two top entries (left below right) with the engine's operators.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynav.fuzzy.polyline import Defuzzifier
from fuzzynav.fuzzy.rules import Antecedent, Not, Proposition
from fuzzynav.fuzzy.terms import Trapezoid, Triangle
from fuzzynav.fuzzy.variables import InputVariable

__all__ = ["AND", "INTERP", "LOAD", "LOAD_NOT", "NOT", "NUMPY", "OR", "TRAPEZOID", "TRIANGLE"]
__all__ += ["Tables", "build_tables"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
VectorFn = Callable[[FloatArray], FloatArray]

INTERP, TRIANGLE, TRAPEZOID, NUMPY = 0, 1, 2, 3
LOAD, LOAD_NOT, NOT, AND, OR = 0, 1, 2, 3, 4


@dataclass(frozen=True, slots=True, eq=False)
class Tables:
    """Flat arrays of one inference (see the module docstring); ``*_off`` are offsets.

    Attributes:
        low, high, clip: per input: universe and 1 where the policy is ``clip``.
        deg_input, deg_kind, deg_off, deg_x, deg_y: per degree row: the input, the kind
            and the slice ``deg_off[d]:deg_off[d + 1]`` of ``deg_x`` / ``deg_y``.
        numpy_terms: ``(d, function)`` of the rows of kind ``NUMPY``.
        code, arg, rule_off, weights: per rule: its postfix program and weight.
        conj_min, disj_max, merge_by_sum: 1 for ``min``, ``max``, aggregation ``sum``.
        target, target_off: per rule: the global slots it activates.
        slot_off: per output: its slots ``slot_off[o]:slot_off[o + 1]``.
        exact: per output: 1 where the compiled twin defuzzifies (inclusion-exclusion).
        center, lo, hi, default: per output.
        parent_off, parents, piece_off, sub, piece_low, piece_high, piece_weights: per
            exact output: its subsets' parents and its pieces (weights ``(2, 3 P)``
            columns ``3 piece_off[o]:3 piece_off[o + 1]``).
    """

    low: FloatArray
    high: FloatArray
    clip: IntArray
    deg_input: IntArray
    deg_kind: IntArray
    deg_off: IntArray
    deg_x: FloatArray
    deg_y: FloatArray
    numpy_terms: tuple[tuple[int, VectorFn], ...]
    code: IntArray
    arg: IntArray
    rule_off: IntArray
    weights: FloatArray
    conj_min: int
    disj_max: int
    merge_by_sum: int
    target: IntArray
    target_off: IntArray
    slot_off: IntArray
    exact: IntArray
    center: FloatArray
    lo: FloatArray
    hi: FloatArray
    default: FloatArray
    parent_off: IntArray
    parents: IntArray
    piece_off: IntArray
    sub: IntArray
    piece_low: FloatArray
    piece_high: FloatArray
    piece_weights: FloatArray


def _postfix(
    node: Antecedent, index: dict[tuple[str, str], int], out: list[tuple[int, int]]
) -> None:
    if isinstance(node, Proposition):
        out.append((LOAD_NOT if node.negated else LOAD, index[node.variable, node.term]))
    elif isinstance(node, Not):
        _postfix(node.operand, index, out)
        out.append((NOT, 0))
    else:
        _postfix(node.left, index, out)
        _postfix(node.right, index, out)
        out.append((AND if node.op == "and" else OR, 0))


def _offsets(sizes: Sequence[int]) -> IntArray:
    return np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)]).astype(np.int64)


def build_tables(
    inputs: Sequence[InputVariable],
    *,
    pairs: Sequence[tuple[str, str]],
    vector_fns: Sequence[VectorFn],
    antecedents: Sequence[Antecedent],
    weights: Sequence[float],
    targets: Sequence[Sequence[tuple[int, int]]],
    n_slots: Sequence[int],
    defuzzifiers: Sequence[Defuzzifier],
    conjunction: str,
    disjunction: str,
    merge_by_sum: bool,
) -> Tables:
    """The :class:`Tables` of an inference's parts (called by ``Inference.tables``)."""
    names = [v.name for v in inputs]
    index = {pair: d for d, pair in enumerate(pairs)}
    deg_input, deg_kind, xs, ys = [], [], [], []
    numpy_terms: list[tuple[int, VectorFn]] = []
    for d, ((variable, term_name), fn) in enumerate(zip(pairs, vector_fns, strict=True)):
        i = names.index(variable)
        term = inputs[i].term(term_name)
        deg_input.append(i)
        if fn is term:  # not interpolated: the term's own formula
            if type(term) is Triangle or type(term) is Trapezoid:
                deg_kind.append(TRIANGLE if type(term) is Triangle else TRAPEZOID)
                xs.append(list(term.parameters))
            else:
                deg_kind.append(NUMPY)
                numpy_terms.append((d, fn))
                xs.append([])
        else:
            deg_kind.append(INTERP)
            xs.append([x for x, _ in term.vertices()])  # type: ignore[attr-defined]
            ys.append([y for _, y in term.vertices()])  # type: ignore[attr-defined]
        if len(ys) < len(xs):
            ys.append([0.0] * len(xs[-1]))
    programs: list[list[tuple[int, int]]] = []
    for antecedent in antecedents:
        program: list[tuple[int, int]] = []
        _postfix(antecedent, index, program)
        programs.append(program)
    slot_off = _offsets(n_slots)
    flat_targets = [int(slot_off[o]) + k for t in targets for o, k in t]
    exact, parents, pieces = [], [], []
    for defuzzifier in defuzzifiers:
        arrays = defuzzifier.kernel_arrays()
        exact.append(0 if arrays is None else 1)
        parents.append(np.zeros((0, 2), np.int64) if arrays is None else arrays["parents"])
        pieces.append(arrays)
    subs = [np.zeros(0, np.int64) if a is None else a["sub"] for a in pieces]

    def floats(key: str, width: int) -> list[NDArray[np.generic]]:
        empty = np.zeros((width, 0) if width else 0)
        return [empty if a is None else a[key] for a in pieces]

    return Tables(
        low=np.array([v.universe[0] for v in inputs], dtype=np.float64),
        high=np.array([v.universe[1] for v in inputs], dtype=np.float64),
        clip=np.array([v.policy == "clip" for v in inputs], dtype=np.int64),
        deg_input=np.array(deg_input, dtype=np.int64),
        deg_kind=np.array(deg_kind, dtype=np.int64),
        deg_off=_offsets([len(x) for x in xs]),
        deg_x=np.array([x for row in xs for x in row], dtype=np.float64),
        deg_y=np.array([y for row in ys for y in row], dtype=np.float64),
        numpy_terms=tuple(numpy_terms),
        code=np.array([c for p in programs for c, _ in p], dtype=np.int64),
        arg=np.array([a for p in programs for _, a in p], dtype=np.int64),
        rule_off=_offsets([len(p) for p in programs]),
        weights=np.array(weights, dtype=np.float64),
        conj_min=int(conjunction == "min"),
        disj_max=int(disjunction == "max"),
        merge_by_sum=int(merge_by_sum),
        target=np.array(flat_targets, dtype=np.int64),
        target_off=_offsets([len(t) for t in targets]),
        slot_off=slot_off,
        exact=np.array(exact, dtype=np.int64),
        center=np.array([f.center for f in defuzzifiers], dtype=np.float64),
        lo=np.array([f.universe[0] for f in defuzzifiers], dtype=np.float64),
        hi=np.array([f.universe[1] for f in defuzzifiers], dtype=np.float64),
        default=np.array([f.default for f in defuzzifiers], dtype=np.float64),
        parent_off=_offsets([len(p) for p in parents]),
        parents=np.concatenate(parents).astype(np.int64).reshape(-1, 2),
        piece_off=_offsets([len(s) for s in subs]),
        sub=np.concatenate(subs).astype(np.int64),
        piece_low=np.concatenate(floats("low", 0)).astype(np.float64),
        piece_high=np.concatenate(floats("high", 0)).astype(np.float64),
        piece_weights=np.ascontiguousarray(np.concatenate(floats("weights", 2), axis=1)),
    )
