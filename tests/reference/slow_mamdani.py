"""A slow, obvious Mamdani evaluator: the oracle the engine is tested against.

It shares no code with ``fuzzynav.fuzzy`` beyond reading an engine's public attributes in
:func:`system_from_engine`; everything else (membership formulas, rule evaluation,
quadrature) is written again here, as plainly as possible.

Evaluation at one input point: each rule's strength from its antecedent tree, times its
weight; then the aggregated set ``f(y) = AGG_r IMP(a_r, mu_r(y))`` is evaluated pointwise
on a grid of ``points`` (default 200,001) equally spaced points of the output universe,
rule by rule (no merging of slots).

Quadrature. The composite trapezoid rule alone is not accurate enough: ``f`` is piecewise
linear with kinks (where a term is clipped, where two clipped terms cross), and a kink
inside a grid cell of width ``h`` costs up to ``|slope jump| h² / 8``, ~5e-11 per kink on
the paper's [-5, 5] universe, a few 1e-10 in the centroid. So every grid cell on which
``f`` is not linear (``f`` at its quarter points differs from the chord by more than 1e-13 max f)
is split in two, recursively, up to 40 times. Cells that pass are integrated exactly (``f``
is linear there); a kink that escapes detection lies within ~1e-13 of a cell end and
costs less than 1e-17 relative. For piecewise-linear systems the reference is therefore exact to
rounding (checked: refinement on a 2,001-point grid and on a 200,001-point grid agree to
1e-14). Smooth terms (Gaussian, ...) are non-linear on every cell; refinement is then
skipped (more than 20,000 non-linear cells) and the plain trapezoid rule has error O(h²),
~1e-10 on 200,001 points.

The resulting polyline ``(X, F)`` (``f`` linear between consecutive points) gives the
centroid (moment / area), the bisector (cumulative area, quadratic in the crossing cell)
and the maxima (som, lom; mom = the length-weighted mean of the maximising plateaus, or
of the maximising points if there is no plateau).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

Node = tuple[Any, ...]


# -- membership functions, written out ------------------------------------------------


def membership(shape: str, params: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    """Degree of membership at ``x`` (MATLAB / fuzzylite meaning of the parameters)."""
    x = np.asarray(x, dtype=float)
    if shape == "tri":
        return _tri(x, *params)
    if shape == "trap":
        return _trap(x, *params)
    if shape == "gauss":
        mean, sigma = params
        return np.exp(-((x - mean) ** 2) / (2 * sigma**2))
    if shape == "sigmoid":
        inflection, slope = params
        with np.errstate(over="ignore"):
            return 1 / (1 + np.exp(-slope * (x - inflection)))
    if shape == "bell":
        center, width, slope = params
        with np.errstate(over="ignore"):
            return 1 / (1 + np.abs((x - center) / width) ** (2 * slope))
    raise ValueError(shape)


def _rise(x: np.ndarray, a: float, b: float) -> np.ndarray:
    return np.where(x >= b, 1.0, 0.0) if a == b else (x - a) / (b - a)


def _fall(x: np.ndarray, c: float, d: float) -> np.ndarray:
    return np.where(x <= c, 1.0, 0.0) if c == d else (d - x) / (d - c)


def _tri(x: np.ndarray, a: float, b: float, c: float) -> np.ndarray:
    return np.clip(np.minimum(_rise(x, a, b), _fall(x, b, c)), 0.0, 1.0)


def _trap(x: np.ndarray, a: float, b: float, c: float, d: float) -> np.ndarray:
    return np.clip(np.minimum(_rise(x, a, b), _fall(x, c, d)), 0.0, 1.0)


# -- the system, as plain data ----------------------------------------------------------


def system_from_engine(engine: Any) -> dict[str, Any]:
    """A plain description of an engine, read from its public attributes only."""
    shapes = {
        "Triangle": "tri",
        "Trapezoid": "trap",
        "Gaussian": "gauss",
        "Sigmoid": "sigmoid",
        "Bell": "bell",
    }

    def terms(v: Any) -> dict[str, tuple[str, tuple[float, ...]]]:
        return {t.name: (shapes[t.fll_name], tuple(t.parameters)) for t in v.terms}

    def node(n: Any) -> Node:
        kind = type(n).__name__
        if kind == "Proposition":
            return ("is", n.variable, n.term, n.negated)
        if kind == "Not":
            return ("not", node(n.operand))
        return (n.op, node(n.left), node(n.right))

    return {
        "inputs": {v.name: (v.universe, terms(v)) for v in engine.inputs},
        "outputs": {
            v.name: (v.universe, terms(v), v.default, v.defuzzifier) for v in engine.outputs
        },
        "rules": [
            (node(r.antecedent), r.weight, [(a.variable, a.term) for a in r.consequent])
            for r in engine.rules
        ],
        "operators": (
            engine.conjunction,
            engine.disjunction,
            engine.implication,
            engine.aggregation,
        ),
    }


def _strength(n: Node, system: dict[str, Any], x: dict[str, float]) -> float:
    conj, disj = system["operators"][:2]
    if n[0] == "is":
        _, var, term, negated = n
        shape, params = system["inputs"][var][1][term]
        degree = float(membership(shape, params, np.array(x[var])))
        return 1 - degree if negated else degree
    if n[0] == "not":
        return 1 - _strength(n[1], system, x)
    a, b = _strength(n[1], system, x), _strength(n[2], system, x)
    if n[0] == "and":
        return min(a, b) if conj == "min" else a * b
    return max(a, b) if disj == "max" else a + b - a * b


def aggregated(system: dict[str, Any], values: dict[str, float], output: str) -> Any:
    """``f`` of ``output`` at ``values`` (inputs clipped), as a function of y arrays."""
    x = {}
    for name, ((lo, hi), _) in system["inputs"].items():
        x[name] = min(max(float(values[name]), lo), hi)
    _, _, implication, aggregation = system["operators"]
    terms = system["outputs"][output][1]
    activated = []
    for antecedent, weight, consequent in system["rules"]:
        a = weight * _strength(antecedent, system, x)
        activated += [(a, terms[t]) for o, t in consequent if o == output]

    def f(y: np.ndarray) -> np.ndarray:
        total = np.zeros(np.shape(y))
        for a, (shape, params) in activated:
            mu = membership(shape, params, y)
            g = np.minimum(a, mu) if implication == "min" else a * mu
            total = np.maximum(total, g) if aggregation == "max" else total + g
        return total

    return f


# -- quadrature on a refined polyline ---------------------------------------------------


def polyline(f: Any, lo: float, hi: float, points: int = 200_001) -> tuple[np.ndarray, np.ndarray]:
    """Points ``X`` (sorted) and ``F = f(X)`` with ``f`` linear between them (see above)."""
    X = np.linspace(lo, hi, points)
    F = f(X)
    xs, fs = [X], [F]
    a, b, fa, fb = X[:-1], X[1:], F[:-1], F[1:]
    tolerance = 1e-13 * F.max()  # relative: activations may be tiny
    for _ in range(40):
        q = np.stack([a + (b - a) * s for s in (0.25, 0.5, 0.75)])
        fq = f(q)
        chord = np.stack([fa + (fb - fa) * s for s in (0.25, 0.5, 0.75)])
        bad = np.any(np.abs(fq - chord) > tolerance, axis=0)
        if not bad.any() or bad.sum() > 20_000:
            break
        a, b, fa, fb, fm = a[bad], b[bad], fa[bad], fb[bad], fq[1][bad]
        m = q[1][bad]
        xs.append(m)
        fs.append(fm)
        a, b, fa, fb = (
            np.concatenate([a, m]),
            np.concatenate([m, b]),
            np.concatenate([fa, fm]),
            np.concatenate([fm, fb]),
        )
    Xall, Fall = np.concatenate(xs), np.concatenate(fs)
    order = np.argsort(Xall, kind="stable")
    return Xall[order], Fall[order]


def defuzzify(X: np.ndarray, F: np.ndarray, kind: str, default: float) -> float:
    """Defuzzify the polyline ``(X, F)``: centroid, bisector, som, lom or mom."""
    areas = (X[1:] - X[:-1]) * (F[1:] + F[:-1]) / 2
    total = areas.sum()
    if kind in ("centroid", "bisector") and total <= 0:
        return default
    if kind == "centroid":
        x0, x1, f0, f1 = X[:-1], X[1:], F[:-1], F[1:]
        moment = ((x1 - x0) * (x0 * (2 * f0 + f1) + x1 * (f0 + 2 * f1)) / 6).sum()
        return float(moment / total)
    if kind == "bisector":
        # The bisector does not change when F is scaled: scale it to a maximum of 1 so that
        # f0 * f0 below cannot underflow (degrees of 1e-178 occur with Gaussian tails).
        scale = float(F.max())
        F, areas, total = F / scale, areas / scale, total / scale
        cumulative = np.cumsum(areas)
        i = int(np.searchsorted(cumulative, total / 2))
        need = total / 2 - (cumulative[i - 1] if i else 0.0)
        x0, w, f0, f1 = X[i], X[i + 1] - X[i], F[i], F[i + 1]
        slope = (f1 - f0) / w
        # The root of f0 u + slope u^2 / 2 = need in [0, w], in the form without cancellation.
        root = math.sqrt(max(f0 * f0 + 2 * slope * need, 0.0))
        if f0 + root <= 0.0:
            return float(x0)
        return float(x0 + 2 * need / (f0 + root))
    top = F.max()
    if top <= 0:
        return default
    threshold = top * (1 - 1e-12)
    at_max = threshold <= F
    if kind == "som":
        return float(X[at_max][0])
    if kind == "lom":
        return float(X[at_max][-1])
    plateau = at_max[:-1] & at_max[1:]
    length = (X[1:] - X[:-1])[plateau].sum()
    if length > 0:
        return float(((X[1:] ** 2 - X[:-1] ** 2) / 2)[plateau].sum() / length)
    return float(np.unique(X[at_max]).mean())


def evaluate(
    system: dict[str, Any], values: dict[str, float], points: int = 200_001
) -> dict[str, float]:
    """The reference output of every output variable at one input point."""
    result = {}
    for name, ((lo, hi), _, default, kind) in system["outputs"].items():
        X, F = polyline(aggregated(system, values, name), lo, hi, points)
        result[name] = defuzzify(X, F, kind, default)
    return result
