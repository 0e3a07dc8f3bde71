"""Defuzzification of the aggregated Mamdani set; exact where the output is piecewise linear.

Setting (one output variable, universe ``U = [lo, hi]``). A *slot* ``k = 1..K`` is one
activated consequent term with membership ``l_k(x)`` and activation ``a_k >= 0`` (the rule
strength times the rule weight). The aggregated set is

    f(x) = AGG_k IMP(a_k, l_k(x)),   IMP in {min (clip), product (scale)},
                                     AGG in {max, sum (unbounded)},

and the defuzzifiers are

    centroid  x* = ∫_U x f(x) dx / ∫_U f(x) dx
    bisector  the smallest x* with ∫_lo^x* f = ∫_x*^hi f
    som, lom  the smallest / largest x in U with f(x) = max_U f (relative tolerance 1e-12)
    mom       the mean of the maximising set {x : f(x) = max f}: the length-weighted mean of
              its plateaus, or the mean of its isolated points when it has no plateau. This
              is the continuous limit of what MATLAB and pyfuzzylite 8 compute (the mean of
              the maximising grid points), not fuzzylite 6's (som + lom) / 2 of the first
              plateau.

If ``f`` vanishes on ``U`` (no rule fired, or every activated term is 0 on U) the output is
the variable's ``default``. Results are clipped to ``U`` (they lie in it mathematically; the
clip only removes rounding); the default is returned as it is.

**Exact centroid, implication min and aggregation max** (the paper's case; branch-free).
Activations are first merged per term (``min(a1, l) v min(a2, l) = min(a1 v a2, l)``). On an
interval ``f = max_k min(a_k, l_k)`` and by inclusion-exclusion

    ∫ max_k g_k = Σ_{S ≠ ∅} (-1)^(|S|+1) ∫ min(c_S, λ_S),   c_S = min_{k∈S} a_k,

where ``λ_S`` is the lowest line of ``S``, fixed on the interval. Terms identically 0 on an
interval drop out, and adjacent pieces with the same subset and the same line are merged.
Each piece is closed-form. On a line from ``y0`` to ``y1`` over ``[x0, x1]`` (width
``h``, ``low = min(y0, y1)``, ``high = max(y0, y1)``, slope of ``c - l``:
``μ = (y0 - y1) / h``), with ``c' = min(c, high)`` and ``r = (c' - low)₊``:

    ∫ min(c, l) dx    = c' h - r² / (2 |μ|)
    ∫ x min(c, l) dx  = c' h x_mid - x_a r² / (2 |μ|) - σ r³ / (6 μ²)

where ``x_a = x1, σ = -1`` on a falling line and ``x_a = x0, σ = +1`` on a rising one
(``c - l`` is positive on one side of the cut only, so one of ``(c - y0)₊``, ``(c - y1)₊``
vanishes); flat lines have ``r = 0``. The coefficients are computed from ``t = 1 / μ``
(``t²`` underflows harmlessly on a near-vertical edge where ``μ²`` would overflow); a line
with ``|μ| < 1e-150`` counts as flat. Every piece is proportional to ``c`` (or to the full
line), so the relative error stays at rounding level (~1e-15) even for tiny activations;
moments are taken about the universe centre to avoid cancellation. Batched, the pieces
are rows of one ``(3P, n)`` array ``[c', r², r³]`` and area and moment one matrix product.

The other paths (the general exact polyline path for any operators and defuzzifier, and
the numerical path for smooth terms) and their accuracy are described in
:mod:`fuzzynav.fuzzy.polyline`.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynav.fuzzy.polyline import (
    Aggregation,
    Defuzzifier,
    Implication,
    Numeric,
    Polyline,
    elementary_breakpoints,
    line_on,
)
from fuzzynav.fuzzy.terms import PiecewiseLinear, Term
from fuzzynav.fuzzy.variables import OutputVariable

__all__ = [
    "Aggregation",
    "Defuzzifier",
    "Implication",
    "elementary_breakpoints",
    "make_defuzzifier",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
Method = Literal["auto", "inclusion-exclusion", "polyline", "numeric"]

_MAX_ACTIVE_TERMS = 10
"""Above this many overlapping terms on one interval inclusion-exclusion (2^K subsets) is
slower than the polyline path."""
_MAX_INVERSE_SLOPE = 1e150
"""A line rising or falling by less than ``1e-150 h`` over a piece of width ``h`` counts as
flat (its ``t²`` must stay finite). The error, at most ``|y1 - y0| h <= 1e-150 h²`` per
piece, matters only if ``f`` itself is below ~1e-140 there (a term some 1e150 times wider
than the universe); ``auto`` then takes the polyline path, which is exact."""


class _Constant(Defuzzifier):
    """An output that no rule names: always the default."""

    def batch(self, A: FloatArray) -> FloatArray:
        return np.full(A.shape[1], self.default)

    def scalar(self, a: Sequence[float]) -> float:
        return self.default


class _InclusionExclusion(Defuzzifier):
    """Exact centroid for implication min and aggregation max (see the module docstring)."""

    def __init__(self, output: OutputVariable, terms: Sequence[PiecewiseLinear]) -> None:
        super().__init__(output)
        k_terms = len(terms)
        breaks = elementary_breakpoints(terms, output.universe)
        subsets: dict[tuple[int, ...], int] = {(k,): k for k in range(k_terms)}
        self._parents: list[tuple[int, int]] = []  # subset = parent subset + one term

        def subset_id(members: tuple[int, ...]) -> int:
            if members not in subsets:
                parent = subset_id(members[:-1])
                subsets[members] = k_terms + len(self._parents)
                self._parents.append((parent, members[-1]))
            return subsets[members]

        # A piece: [subset, sign, x0, x1, y0, y1]; merged with the previous piece of the
        # same subset when the lowest line continues (same term, same segment).
        pieces: list[list[float]] = []
        last: dict[tuple[tuple[int, ...], int, int], list[float]] = {}
        for x0, x1 in itertools.pairwise(breaks):
            lines = [line_on(t, x0, x1) for t in terms]
            active = [k for k in range(k_terms) if lines[k][0] > 0.0 or lines[k][1] > 0.0]
            for size in range(1, len(active) + 1):
                for members in itertools.combinations(active, size):
                    lowest = min(members, key=lambda k: lines[k][0] + lines[k][1])
                    y0, y1, segment = lines[lowest]
                    key = (members, lowest, segment)
                    previous = last.get(key)
                    if previous is not None and previous[3] == x0:
                        previous[3], previous[5] = x1, y1
                        continue
                    piece = [float(subset_id(members)), (-1.0) ** (size + 1), x0, x1, y0, y1]
                    pieces.append(piece)
                    last[key] = piece
        self._k_terms = k_terms
        self._n_subsets = k_terms + len(self._parents)
        P = np.array(pieces, dtype=np.float64).reshape(-1, 6)
        sub, sign, x0s, x1s, y0s, y1s = P.T
        h = x1s - x0s
        low, high = np.minimum(y0s, y1s), np.maximum(y0s, y1s)
        decreasing = y0s > y1s
        # In the inverse slope t = 1 / μ = h / (y0 - y1): k1 = |t| / 2, k2 = σ t² / 6. Not
        # μ: on a near-vertical edge (h -> 0) μ² overflows where t² underflows to 0, the
        # right limit (the cut has no width).
        with np.errstate(over="ignore"):  # |t| = inf: a nearly flat line, made flat below
            t = h / np.where(high > low, y0s - y1s, 1.0)
        sloped = (high > low) & (np.abs(t) < _MAX_INVERSE_SLOPE)
        # False if a nearly flat line was made flat (make_defuzzifier then prefers the
        # polyline path).
        self.exact = bool(np.all(sloped == (high > low)))
        t = np.where(sloped, t, 0.0)
        k1 = 0.5 * np.abs(t)  # ∫u₊ = k1 r² on a cut line
        k2 = np.where(decreasing, -1.0, 1.0) * (t * t) / 6.0
        anchor = np.where(decreasing, x1s, x0s) - self.center
        xm = 0.5 * (x0s + x1s) - self.center
        self._sub: IntArray = sub.astype(np.intp)
        self._low, self._high = low[:, None], high[:, None]
        # area   = Σ sign (c' h - k1 r²)
        # moment = Σ sign (c' h xm - anchor k1 r² - k2 r³),  c' = min(c, high), r = (c' - low)₊
        zeros = np.zeros_like(h)
        self._weights = np.stack(
            [
                np.concatenate([sign * h, -sign * k1, zeros]),
                np.concatenate([sign * h * xm, -sign * anchor * k1, -sign * k2]),
            ]
        )
        self._scalar_pieces = tuple(
            (
                int(i),
                float(lo),
                float(hi),
                float(s * w),
                float(s * w * m),
                float(s * a),
                float(s * a * q),
                float(s * b),
            )
            for i, lo, hi, s, w, m, a, q, b in zip(
                self._sub, low, high, sign, h, xm, k1, anchor, k2, strict=True
            )
        )

    @property
    def n_pieces(self) -> int:
        """Number of inclusion-exclusion pieces (a measure of the cost per evaluation)."""
        return len(self._scalar_pieces)

    def kernel_arrays(self) -> dict[str, FloatArray | IntArray]:
        """``parents`` (rows: parent subset, term), ``sub``, ``low``, ``high`` per piece and
        the ``(2, 3P)`` ``weights`` of :meth:`batch`, for the compiled twin."""
        return {
            "parents": np.array(self._parents, dtype=np.int64).reshape(-1, 2),
            "sub": self._sub.astype(np.int64),
            "low": self._low[:, 0].copy(),
            "high": self._high[:, 0].copy(),
            "weights": np.ascontiguousarray(self._weights, dtype=np.float64),
        }

    def batch(self, A: FloatArray) -> FloatArray:
        n, p = A.shape[1], len(self._sub)
        Cs = np.empty((self._n_subsets, n))
        Cs[: self._k_terms] = A
        for i, (parent, k) in enumerate(self._parents, start=self._k_terms):
            np.minimum(Cs[parent], A[k], out=Cs[i])
        Z = np.empty((3 * p, n))  # rows: c', r², r³ per piece
        C, R2, R3 = Z[:p], Z[p : 2 * p], Z[2 * p :]
        np.take(Cs, self._sub, axis=0, out=C)
        np.minimum(C, self._high, out=C)
        np.subtract(C, self._low, out=R3)
        np.maximum(R3, 0.0, out=R3)
        np.multiply(R3, R3, out=R2)
        R3 *= R2
        area, moment = _column_dot(self._weights, Z)
        return self._finish(area, moment)

    def scalar(self, a: Sequence[float]) -> float:
        cs = list(a)
        for parent, k in self._parents:
            x, y = cs[parent], a[k]
            cs.append(x if x < y else y)
        area = moment = 0.0
        for sub, low, high, h, hx, k1, k1x, k2 in self._scalar_pieces:
            c = cs[sub]
            if c <= 0.0:
                continue
            if c > high:  # noqa: PLR1730 - hot loop: a comparison beats min()
                c = high
            area += c * h
            moment += c * hx
            r = c - low
            if r > 0.0:
                rr = r * r
                area -= k1 * rr
                moment -= k1x * rr + k2 * rr * r
        if area <= 0.0:
            return self.default
        value = self.center + moment / area
        lo, hi = self.universe
        return lo if value < lo else (hi if value > hi else value)


def make_defuzzifier(
    output: OutputVariable,
    terms: Sequence[Term],
    implication: Implication,
    aggregation: Aggregation,
    *,
    method: Method = "auto",
) -> Defuzzifier:
    """The defuzzifier of ``output`` for slots whose memberships are ``terms``.

    Args:
        output: the output variable (universe, defuzzifier kind, default, resolution).
        terms: one term per slot (rows of the activation array ``A``), possibly repeated
            (aggregation ``sum`` with implication ``min`` keeps one slot per rule).
        implication: ``min`` or ``product``.
        aggregation: ``max`` or ``sum``.
        method: ``auto`` picks inclusion-exclusion for the exact centroid with min/max,
            the polyline path for other piecewise-linear cases, numeric otherwise; tests
            force a method to compare the paths with each other.
    """
    if not terms:
        return _Constant(output)
    linear = [t for t in terms if isinstance(t, PiecewiseLinear)]
    exact = len(linear) == len(terms)
    if method == "numeric" or (method == "auto" and not exact):
        return Numeric(output, terms, implication, aggregation)
    if not exact:
        raise ValueError(f"method {method!r} needs piecewise-linear terms")
    fits_ie = (
        output.defuzzifier == "centroid"
        and implication == "min"
        and aggregation == "max"
        and len(set(linear)) == len(linear)
    )
    if method == "inclusion-exclusion" or (method == "auto" and fits_ie):
        if not fits_ie:
            raise ValueError("inclusion-exclusion needs centroid, min, max, distinct terms")
        breaks = elementary_breakpoints(linear, output.universe)
        widest = max(
            sum(1 for t in linear if max(line_on(t, a, b)[:2]) > 0.0)
            for a, b in itertools.pairwise(breaks)
        )
        if widest <= _MAX_ACTIVE_TERMS or method == "inclusion-exclusion":
            ie = _InclusionExclusion(output, linear)
            if ie.exact or method == "inclusion-exclusion":
                return ie
    return Polyline(output, linear, implication, aggregation)


def _column_dot(weights: FloatArray, Z: FloatArray) -> FloatArray:
    """``weights @ Z``, each column summed in the same order whatever the number of columns.

    A matrix product (BLAS) rounds a column differently depending on how many columns there
    are, so a batched evaluation would depend, in the last bits, on its batch. A reduction
    over a non-contiguous axis adds the terms one after the other for every column; one
    column is doubled first, since numpy would then sum a contiguous axis pairwise.
    """
    if Z.shape[1] == 1:
        return _column_dot(weights, np.repeat(Z, 2, axis=1))[:, :1]
    return np.asarray((weights[:, :, None] * Z[None]).sum(axis=1), dtype=np.float64)
