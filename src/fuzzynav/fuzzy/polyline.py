"""The defuzzifier base, piecewise-linear geometry, the polyline and numerical paths.

Notation as in :mod:`fuzzynav.fuzzy.defuzz` (slots ``k`` with memberships ``l_k`` and
activations ``a_k``, the aggregated set ``f`` on the universe ``U = [lo, hi]``); that
module picks the path (:func:`~fuzzynav.fuzzy.defuzz.make_defuzzifier`).

**Elementary intervals** (piecewise-linear terms only: Triangle, Trapezoid). ``U`` is split
at every term vertex inside it and at every crossing of two terms' segments. On each
elementary interval every term is one line ``l_k(x) = y0_k + (x - x0) (y1_k - y0_k) / h``
and no two lines cross inside, so their order is fixed.

A polyline is ``f`` given by points ``(X, F)``, arrays of shape ``(n, M)`` (one row per
evaluation), ``X`` non-decreasing along each row and ``f`` linear between consecutive points.
A repeated ``x`` is a zero-width segment: a vertical step of ``f`` (both values are kept,
so the maxima see the higher one), which the integrals ignore.

**General exact path** (implication product, aggregation sum, and the bisector and the
maximum-based defuzzifiers). On each interval ``f`` is piecewise linear with kinks only at
``l_k(x) = a_j`` (min implication) or ``a_i l_i(x) = a_j l_j(x)`` (product with max): these
candidate points, sorted, and ``f`` evaluated exactly at them, give ``f`` as a polyline,
which is integrated exactly (area ``h (f0 + f1) / 2``, moment
``h (x0 (2 f0 + f1) + x1 (f0 + 2 f1)) / 6``). The bisector solves the quadratic of the
crossing segment in the stable form ``u = 2 r / (f0 + sqrt(f0² + 2 m r))``, with ``f0``,
``m`` and ``r`` divided by the segment's larger value (``u`` does not change) so that tiny
sets do not underflow.
Kinks are placed in absolute coordinates, so this path's relative error is about
``1e-16 / a_min`` for the smallest positive activation ``a_min`` (1e-10 at ``a = 1e-6``);
the inclusion-exclusion path has no such loss.

**Numerical path** (any Gaussian, Sigmoid or Bell term). ``f`` is sampled on ``resolution``
equally spaced points of ``U`` (endpoints included) and its linear interpolant is integrated
exactly (the trapezoid rule for the area). The error is O(h²), ``h = (hi - lo) /
(resolution - 1)``: about ``h² / (12 σ)`` for a set whose narrowest feature has width
``σ`` (a Gaussian's sigma, a sigmoid's ``1 / |slope|``). Measured with the default 10,001
points against a 200,001-point integration over 400 random systems of Gaussian, Sigmoid
and Bell terms (universes up to 20 wide, σ >= 0.1, every operator combination): centroid
error median 2e-12 x width, worst 1.5e-8 x width; a half-Gaussian of σ = 0.1 on a
universe 7.5 wide is off by 4e-7 (``h²/(12σ)`` = 5e-7). The bisector and the maxima are
located to within ``h``. Raise ``resolution`` for narrow shapes on wide universes.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynav.fuzzy.terms import PiecewiseLinear, Term
from fuzzynav.fuzzy.variables import OutputVariable

__all__ = [
    "MAX_RELATIVE_TOLERANCE",
    "Aggregation",
    "Defuzzifier",
    "Implication",
    "Numeric",
    "Polyline",
    "PolylineBase",
    "elementary_breakpoints",
    "line_on",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
Implication = Literal["min", "product"]
Aggregation = Literal["max", "sum"]

MAX_RELATIVE_TOLERANCE = 1e-12
"""``f(x) >= (1 - tol) max f`` counts as a maximum (som, lom, mom)."""
_LINE_ULPS = 4.0 * np.finfo(np.float64).eps
"""Rounding of a line's value ``y0 + s dy`` relative to ``|y0| + |dy|`` (a few ulp). A
value this close below a clip level ``a`` is taken as ``a``: at the kink ``l(s) = a`` the
line's rounding would otherwise spoil the relative accuracy of a tiny ``a``."""
_ELEMENT_BUDGET = 1 << 20
"""Elements of the largest temporary array of the general paths (8 MiB); rows are
sub-chunked to stay below it."""


def line_on(term: PiecewiseLinear, x0: float, x1: float) -> tuple[float, float, int]:
    """The line of ``term`` on ``[x0, x1]`` (which contains no vertex inside).

    Returns:
        ``(y0, y1, segment)``: the limits from inside at ``x0`` and ``x1`` and the index of
        the term's segment (``-1`` / ``len(vertices)`` for the constant outer parts).
    """
    vertices = term.vertices()
    mid = 0.5 * (x0 + x1)
    if mid < vertices[0][0]:
        return vertices[0][1], vertices[0][1], -1
    if mid > vertices[-1][0]:
        return vertices[-1][1], vertices[-1][1], len(vertices)
    for i in range(len(vertices) - 1):
        (xa, ya), (xb, yb) = vertices[i], vertices[i + 1]
        if xa <= mid <= xb and xa < xb:
            y0 = ya if x0 == xa else ya + (yb - ya) * (x0 - xa) / (xb - xa)
            y1 = yb if x1 == xb else ya + (yb - ya) * (x1 - xa) / (xb - xa)
            return y0, y1, i
    raise AssertionError("unreachable: vertices are sorted")  # pragma: no cover


def elementary_breakpoints(
    terms: Sequence[PiecewiseLinear], universe: tuple[float, float]
) -> tuple[float, ...]:
    """Split points of ``universe``: its ends, the vertices inside, the pairwise crossings.

    On each interval between consecutive points every term is linear and the order of the
    terms is fixed.
    """
    lo, hi = universe
    points = {lo, hi}
    for term in terms:
        points.update(x for x, _ in term.vertices() if lo < x < hi)
    base = sorted(points)
    distinct = list(dict.fromkeys(terms))
    for x0, x1 in itertools.pairwise(base):
        lines = [line_on(t, x0, x1)[:2] for t in distinct]
        for (a0, a1), (b0, b1) in itertools.combinations(lines, 2):
            d0, d1 = a0 - b0, a1 - b1
            if d0 * d1 < 0.0:
                x = x0 + (x1 - x0) * d0 / (d0 - d1)
                if x0 < x < x1:
                    points.add(x)
    return tuple(sorted(points))


class Defuzzifier:
    """Maps slot activations to a crisp output.

    ``batch(A)``: ``A`` of shape ``(K, n)`` (one row per slot) to shape ``(n,)``;
    ``scalar(a)``: ``a`` a sequence of ``K`` floats to a float. Both return ``default``
    where the aggregated set vanishes.
    """

    def __init__(self, output: OutputVariable) -> None:
        self.universe = output.universe
        self.center = 0.5 * (output.universe[0] + output.universe[1])
        self.default = float(output.default)
        self.kind = output.defuzzifier

    def batch(self, A: FloatArray) -> FloatArray:  # pragma: no cover - abstract
        raise NotImplementedError

    def kernel_arrays(self) -> dict[str, FloatArray | IntArray] | None:
        """This defuzzifier as flat arrays for a compiled twin, or None if it has none."""
        return None

    def scalar(self, a: Sequence[float]) -> float:
        """Pure-Python evaluation; the default implementation calls :meth:`batch`."""
        return float(self.batch(np.asarray(a, dtype=np.float64).reshape(-1, 1))[0])

    def _finish(self, area: FloatArray, moment: FloatArray) -> FloatArray:
        """``centre + moment / area`` clipped to the universe, ``default`` where area = 0."""
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            value = np.clip(self.center + moment / area, *self.universe)
        return np.where(area > 0.0, value, self.default)


class PolylineBase(Defuzzifier):
    """Defuzzifies ``f`` given as a polyline ``(X, F)`` (shape ``(n, M)``, X sorted)."""

    def _defuzzify(self, X: FloatArray, F: FloatArray) -> FloatArray:
        if self.kind == "centroid":
            return self._centroid(X, F)
        if self.kind == "bisector":
            return self._bisector(X, F)
        return self._maximum(X, F)

    def _centroid(self, X: FloatArray, F: FloatArray) -> FloatArray:
        Xc = X - self.center
        dx = np.diff(Xc, axis=1)
        F0, F1 = F[:, :-1], F[:, 1:]
        area = 0.5 * np.einsum("ij,ij->i", dx, F0 + F1)
        moment = np.einsum("ij,ij->i", dx, Xc[:, :-1] * (2 * F0 + F1) + Xc[:, 1:] * (F0 + 2 * F1))
        return self._finish(area, moment / 6.0)

    def _bisector(self, X: FloatArray, F: FloatArray) -> FloatArray:
        X = np.broadcast_to(X, F.shape)
        dx = np.diff(X, axis=1)
        F0, F1 = F[:, :-1], F[:, 1:]
        seg = 0.5 * dx * (F0 + F1)
        cum = np.cumsum(seg, axis=1)
        half = 0.5 * cum[:, -1]
        j = np.argmax(cum >= half[:, None], axis=1)[:, None]
        before = np.take_along_axis(cum, j, 1)[:, 0] - np.take_along_axis(seg, j, 1)[:, 0]
        r = np.maximum(half - before, 0.0)  # area still to cover inside segment j
        f0 = np.take_along_axis(F0, j, 1)[:, 0]
        f1 = np.take_along_axis(F1, j, 1)[:, 0]
        w = np.take_along_axis(dx, j, 1)[:, 0]
        x0 = np.take_along_axis(X[:, :-1], j, 1)[:, 0]
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            # u is homogeneous of degree 0 in (f0, f1, r): scaled by the segment's top so
            # that f0² and m r cannot underflow for tiny f (activations ~1e-160).
            top = np.maximum(f0, f1)
            scale = np.where(top > 0.0, top, 1.0)
            f0, f1, r = f0 / scale, f1 / scale, r / scale
            m = np.where(w > 0.0, (f1 - f0) / w, 0.0)
            den = f0 + np.sqrt(np.maximum(f0 * f0 + 2.0 * m * r, 0.0))
            u = np.where(den > 0.0, 2.0 * r / den, 0.0)
        x = np.clip(x0 + np.clip(u, 0.0, w), *self.universe)
        return np.where(half > 0.0, x, self.default)

    def _maximum(self, X: FloatArray, F: FloatArray) -> FloatArray:
        X = np.broadcast_to(X, F.shape)
        fmax = F.max(axis=1)
        threshold = fmax * (1.0 - MAX_RELATIVE_TOLERANCE)
        top = threshold[:, None] <= F
        rows = np.arange(F.shape[0])
        if self.kind == "som":
            x = X[rows, np.argmax(top, axis=1)]
        elif self.kind == "lom":
            x = X[rows, F.shape[1] - 1 - np.argmax(top[:, ::-1], axis=1)]
        else:  # mom: length-weighted mean of the plateaus, else mean of the isolated points
            Xc = X - self.center
            plateau = top[:, :-1] & top[:, 1:]
            dx = np.where(plateau, np.diff(Xc, axis=1), 0.0)
            length = dx.sum(axis=1)
            mid = (dx * 0.5 * (Xc[:, :-1] + Xc[:, 1:])).sum(axis=1)
            # Distinct maximising points: a top point repeating the previous top point's x
            # (the end of one interval and the start of the next) is not counted again.
            points = top.copy()
            points[:, 1:] &= ~(top[:, :-1] & (np.diff(Xc, axis=1) == 0.0))
            with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                x = self.center + np.where(
                    length > 0.0,
                    mid / np.where(length > 0.0, length, 1.0),
                    (Xc * points).sum(axis=1) / np.maximum(points.sum(axis=1), 1),
                )
        return np.where(fmax > 0.0, np.clip(x, *self.universe), self.default)


def _steps_at(terms: Sequence[PiecewiseLinear], x: float) -> bool:
    """Whether a term has a vertical step (two vertices, two degrees) exactly at ``x``."""
    return any(
        xa == xb == x and ya != yb
        for t in terms
        for (xa, ya), (xb, yb) in itertools.pairwise(t.vertices())
    )


def _point(
    terms: Sequence[PiecewiseLinear], x: float
) -> tuple[float, float, IntArray, FloatArray, FloatArray]:
    """The zero-width interval at ``x``: every term constant at its degree there."""
    values = np.array([t.degree(x) for t in terms], dtype=np.float64)
    active: IntArray = np.flatnonzero(values > 0.0)
    return x, x, active, values[active], np.zeros(len(active))


class Polyline(PolylineBase):
    """Exact general path for piecewise-linear outputs (see the module docstring)."""

    def __init__(
        self,
        output: OutputVariable,
        terms: Sequence[PiecewiseLinear],
        implication: Implication,
        aggregation: Aggregation,
    ) -> None:
        super().__init__(output)
        self._min = implication == "min"
        self._max = aggregation == "max"
        breaks = elementary_breakpoints(terms, output.universe)
        self._intervals: list[tuple[float, float, IntArray, FloatArray, FloatArray]] = []
        for x0, x1 in itertools.pairwise(breaks):
            lines = [line_on(t, x0, x1)[:2] for t in terms]
            on = [k for k, (y0, y1) in enumerate(lines) if y0 > 0.0 or y1 > 0.0]
            y0s = np.array([lines[k][0] for k in on], dtype=np.float64)
            dys = np.array([lines[k][1] - lines[k][0] for k in on], dtype=np.float64)
            self._intervals.append((x0, x1, np.array(on, dtype=np.intp), y0s, dys))
        # A vertical step exactly at an end of the universe (two vertices of one term at
        # that x): the value there (the higher side, as Term.degree has it) is not the
        # limit from inside, so it becomes a zero-width interval of its own and the maxima
        # see it. Appended at the right end, prepended at the left: X stays sorted.
        lo, hi = output.universe
        if _steps_at(terms, hi):
            self._intervals.append(_point(terms, hi))
        if _steps_at(terms, lo):
            self._intervals.insert(0, _point(terms, lo))
        width = max(2 + len(ix[2]) ** 2 + len(ix[2]) for ix in self._intervals)
        self._rows = max(1, _ELEMENT_BUDGET // (width * max(1, len(terms))))

    def polyline(self, A: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``f`` as a polyline: ``X``, ``F`` of shape ``(n, M)``, ``X`` sorted per row."""
        n = A.shape[1]
        xs: list[FloatArray] = []
        fs: list[FloatArray] = []
        for x0, x1, active, y0, dy in self._intervals:
            Aj = A[active].T  # (n, K_j)
            cands = [np.zeros((n, 1)), np.ones((n, 1))]
            with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                if len(active) and self._min:
                    if self._max:  # l_k(s) = a_j for all k, j
                        s = (Aj[:, None, :] - y0[None, :, None]) / dy[None, :, None]
                        cands.append(s.reshape(n, -1))
                    else:  # l_k(s) = a_k
                        cands.append((Aj - y0) / dy)
                elif len(active) > 1 and self._max:  # a_i l_i(s) = a_j l_j(s)
                    i, k = np.triu_indices(len(active), 1)
                    num = Aj[:, k] * y0[k] - Aj[:, i] * y0[i]
                    cands.append(num / (Aj[:, i] * dy[i] - Aj[:, k] * dy[k]))
            S = np.concatenate(cands, axis=1)
            S[~np.isfinite(S)] = 0.0
            np.clip(S, 0.0, 1.0, out=S)
            S.sort(axis=1)
            if len(active):
                L = y0 + S[:, :, None] * dy  # (n, C, K_j)
                if self._min:  # at a clip kink L = a up to L's rounding: take a itself
                    Ac = Aj[:, None, :]
                    G = np.where(Ac - L <= _LINE_ULPS * (np.abs(y0) + np.abs(dy)), Ac, L)
                else:
                    G = Aj[:, None, :] * L
                F = G.max(axis=2) if self._max else G.sum(axis=2)
            else:
                F = np.zeros_like(S)
            xs.append(np.minimum(x0 + S * (x1 - x0), x1))  # x1 exactly at S = 1: sorted
            fs.append(F)
        return np.concatenate(xs, axis=1), np.concatenate(fs, axis=1)

    def batch(self, A: FloatArray) -> FloatArray:
        n = A.shape[1]
        out = np.empty(n)
        for start in range(0, n, self._rows):
            stop = min(n, start + self._rows)
            out[start:stop] = self._defuzzify(*self.polyline(A[:, start:stop]))
        return out


class Numeric(PolylineBase):
    """Numerical path: ``f`` sampled on ``resolution`` points of the universe."""

    def __init__(
        self,
        output: OutputVariable,
        terms: Sequence[Term],
        implication: Implication,
        aggregation: Aggregation,
    ) -> None:
        super().__init__(output)
        self._min = implication == "min"
        self._max = aggregation == "max"
        self._x = np.linspace(output.universe[0], output.universe[1], output.resolution)
        self._mu = np.stack([t(self._x) for t in terms])  # (K, R)
        self._rows = max(1, _ELEMENT_BUDGET // output.resolution)

    def batch(self, A: FloatArray) -> FloatArray:
        n = A.shape[1]
        out = np.empty(n)
        X = self._x[None, :]
        for start in range(0, n, self._rows):
            stop = min(n, start + self._rows)
            F = np.zeros((stop - start, self._x.size))
            for k, mu in enumerate(self._mu):
                a = A[k, start:stop, None]
                G = np.minimum(a, mu) if self._min else a * mu
                if self._max:
                    np.maximum(F, G, out=F)
                else:
                    F += G
            out[start:stop] = self._defuzzify(np.broadcast_to(X, F.shape), F)
        return out
