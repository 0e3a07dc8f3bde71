"""The full fuzzylite language: every term, hedge, norm, activation and defuzzifier.

An :class:`FllSystem` is what an FLL file says, completely: input and output variables
(``enabled``, ``lock-range``, ``lock-previous``, ``default: nan``, an aggregation per
output), several rule blocks with their own operators and activation method, rules with
hedges, output variables in antecedents (chaining) and Takagi-Sugeno / Tsukamoto outputs.
:class:`Evaluator` evaluates it vectorised over points, in fuzzylite's order:

1. inputs are set (clipped to their range under ``lock-range: true``);
2. every enabled rule block activates its rules in order; a proposition on an input is the
   term's membership at the input, on an output the degree so far of that term in the
   output's fuzzy set (its activations grouped by the output's aggregation, or summed when
   it has none); hedges apply right to left (``very not T`` is ``very(not(T))``), ``any``
   is 1; a rule's activation is ``weight * antecedent``; the activation method decides
   which rules trigger (``General``: all, in order, so later rules see earlier ones);
3. each output is defuzzified in order; NaN where no rule fired, then ``lock-previous``
   (the last value before, along the batch), then ``default`` (unless NaN), then the
   output ``lock-range`` clip.

Exactness: an integral defuzzifier over piecewise-linear terms (Triangle, Trapezoid,
Rectangle, Ramp, Binary, Discrete, at any height) with implication Minimum or
AlgebraicProduct and aggregation Maximum or UnboundedSum uses the exact paths of
:mod:`fuzzynav.fuzzy.defuzz`. Any other case (smooth terms, other norms) is integrated
numerically on a grid refined by doubling (from 1,025 points) until two successive
answers differ by at most :data:`NUMERIC_TOLERANCE` times the range, or the grid reaches
:data:`NUMERIC_MAX_POINTS` points; trapezoidal integration of the sampled set, so for a
set with a bounded second derivative the error falls 4x per doubling. Weighted
defuzzifiers are closed forms (exact).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynav.errors import InputValueError
from fuzzynav.fuzzy.defuzz import make_defuzzifier
from fuzzynav.fuzzy.expression import Expression
from fuzzynav.fuzzy.polyline import Defuzzifier, PolylineBase
from fuzzynav.fuzzy.terms import PiecewiseLinear, Term
from fuzzynav.fuzzy.variables import InputVariable, OutputVariable, Variable

__all__ = [
    "ACTIVATIONS",
    "DEFUZZIFIERS",
    "HEDGES",
    "SNORMS",
    "TERM_ARITY",
    "TNORMS",
    "Block",
    "Evaluator",
    "FllInput",
    "FllOutput",
    "FllRule",
    "FllSystem",
    "FllTerm",
    "Prop",
]

FloatArray = NDArray[np.float64]
Norm = Callable[[FloatArray, FloatArray], FloatArray]
NUMERIC_TOLERANCE = 1e-7
NUMERIC_MAX_POINTS = 8_193


def _w(cond: object, a: object, b: object) -> FloatArray:
    return np.where(cond, a, b).astype(np.float64, copy=False)  # type: ignore[call-overload, no-any-return]


TNORMS: dict[str, Norm] = {
    "Minimum": np.minimum,
    "AlgebraicProduct": np.multiply,
    "BoundedDifference": lambda a, b: np.maximum(0.0, a + b - 1.0),
    "DrasticProduct": lambda a, b: _w(np.maximum(a, b) == 1.0, np.minimum(a, b), 0.0),
    "EinsteinProduct": lambda a, b: (a * b) / (2.0 - (a + b - a * b)),
    "HamacherProduct": lambda a, b: _w(
        a + b != 0.0, (a * b) / np.where(a + b - a * b == 0, 1.0, a + b - a * b), 0.0
    ),
    "NilpotentMinimum": lambda a, b: _w(a + b > 1.0, np.minimum(a, b), 0.0),
}
SNORMS: dict[str, Norm] = {
    "Maximum": np.maximum,
    "AlgebraicSum": lambda a, b: a + b - a * b,
    "BoundedSum": lambda a, b: np.minimum(1.0, a + b),
    "DrasticSum": lambda a, b: _w(np.minimum(a, b) == 0.0, np.maximum(a, b), 1.0),
    "EinsteinSum": lambda a, b: (a + b) / (1.0 + a * b),
    "HamacherSum": lambda a, b: _w(
        a * b != 1.0, (a + b - 2.0 * a * b) / np.where(a * b == 1.0, 1.0, 1.0 - a * b), 1.0
    ),
    "NilpotentMaximum": lambda a, b: _w(a + b < 1.0, np.maximum(a, b), 1.0),
    "NormalizedSum": lambda a, b: (a + b) / np.maximum(1.0, a + b),
    "UnboundedSum": np.add,
}
HEDGES: dict[str, Callable[[FloatArray], FloatArray]] = {
    "not": lambda x: 1.0 - x,
    "very": lambda x: x * x,
    "somewhat": np.sqrt,
    "extremely": lambda x: _w(x <= 0.5, 2.0 * x * x, 1.0 - 2.0 * (1.0 - x) ** 2),
    "seldom": lambda x: _w(
        x <= 0.5, np.sqrt(0.5 * np.maximum(x, 0.0)), 1.0 - np.sqrt(0.5 * np.maximum(1.0 - x, 0.0))
    ),
    "any": np.ones_like,
}
ACTIVATIONS = ("General", "First", "Last", "Highest", "Lowest", "Proportional", "Threshold")
INTEGRAL = {
    "Centroid": "centroid", "Bisector": "bisector", "MeanOfMaximum": "mom",
    "SmallestOfMaximum": "som", "LargestOfMaximum": "lom",
}  # fmt: skip
WEIGHTED = ("WeightedAverage", "WeightedSum")
DEFUZZIFIERS = (*INTEGRAL, *WEIGHTED)
COMPARATORS: dict[str, Callable[[FloatArray, float], NDArray[np.bool_]]] = {
    "<": np.less, "<=": np.less_equal, "==": np.equal, "!=": np.not_equal,
    ">=": np.greater_equal, ">": np.greater,
}  # fmt: skip

TERM_ARITY: dict[str, int] = {
    "Arc": 2, "Bell": 3, "Binary": 2, "Concave": 2, "Constant": 1, "Cosine": 2,
    "Gaussian": 2, "GaussianProduct": 4, "PiShape": 4, "Ramp": 2, "Rectangle": 2,
    "SShape": 2, "SemiEllipse": 2, "Sigmoid": 2, "SigmoidDifference": 4,
    "SigmoidProduct": 4, "Spike": 2, "Trapezoid": 4, "Triangle": 3, "ZShape": 2,
}  # fmt: skip
"""Parameters per term type (besides the optional height); Discrete, Linear and Function
take a variable number."""
MONOTONIC = frozenset({"Arc", "Concave", "Ramp", "Sigmoid", "SShape", "ZShape"})
TAKAGI_SUGENO = frozenset({"Constant", "Linear", "Function"})
PIECEWISE_LINEAR = frozenset({"Triangle", "Trapezoid", "Rectangle", "Ramp", "Binary", "Discrete"})
NO_HEIGHT = frozenset({"Constant", "Linear", "Function"})


def _sigmoid(x: FloatArray, inflection: float, slope: float) -> FloatArray:
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + np.exp(-slope * (x - inflection)))


def _sshape(x: FloatArray, s: float, e: float) -> FloatArray:
    return _w(
        x <= s, 0.0,
        _w(x <= 0.5 * (s + e), 2.0 * ((x - s) / (e - s)) ** 2,
           _w(x < e, 1.0 - 2.0 * ((x - e) / (e - s)) ** 2, 1.0)),
    )  # fmt: skip


def _zshape(x: FloatArray, s: float, e: float) -> FloatArray:
    return _w(
        x <= s, 1.0,
        _w(x < 0.5 * (s + e), 1.0 - 2.0 * ((x - s) / (e - s)) ** 2,
           _w(x < e, 2.0 * ((x - e) / (e - s)) ** 2, 0.0)),
    )  # fmt: skip


class _Vertices(PiecewiseLinear):
    """A piecewise-linear shape given by its vertices (for the exact defuzzifiers)."""

    __slots__ = ("_v",)
    _v: tuple[tuple[float, float], ...]

    def __init__(self, name: str, vertices: tuple[tuple[float, float], ...]) -> None:
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "_v", vertices)

    def vertices(self) -> tuple[tuple[float, float], ...]:
        return self._v

    def degree(self, x: float) -> float:
        v = self._v
        if x <= v[0][0]:
            return max(y for vx, y in v if vx == v[0][0]) if x == v[0][0] else v[0][1]
        if x >= v[-1][0]:
            return max(y for vx, y in v if vx == v[-1][0]) if x == v[-1][0] else v[-1][1]
        at = [y for vx, y in v if vx == x]
        if at:
            return max(at)  # a vertical step: the higher side, as the other terms
        for (xa, ya), (xb, yb) in itertools.pairwise(v):
            if xa < x < xb:
                return ya + (yb - ya) * (x - xa) / (xb - xa)
        raise AssertionError("unreachable: vertices are sorted")  # pragma: no cover

    def __call__(self, x: ArrayLike) -> FloatArray:
        v = self._v
        return np.interp(np.asarray(x, dtype=np.float64), [p[0] for p in v], [p[1] for p in v])

    def __hash__(self) -> int:
        return hash((self.name, self._v))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Vertices) and (self.name, self._v) == (other.name, other._v)


@dataclass(frozen=True, slots=True)
class FllTerm(Term):
    """Any fuzzylite term: ``kind`` (its FLL type), ``params``, ``height`` (default 1).

    ``Linear`` params are the coefficients of the input variables (in order) and an
    optional constant; ``Function`` has its parsed ``expression`` (``params`` empty);
    ``Discrete`` params are ``x1 y1 x2 y2 ...`` with increasing x.
    """

    kind: str = "Triangle"
    params: tuple[float, ...] = ()
    height: float = 1.0
    expression: Expression | None = field(default=None, compare=False)
    expression_text: str = ""
    fll_kinds: ClassVar[tuple[str, ...]] = (
        *TERM_ARITY, "Discrete", "Linear", "Function",
    )  # fmt: skip

    @property
    def fll_name(self) -> str:  # type: ignore[override]
        return self.kind

    @property
    def parameters(self) -> tuple[float, ...]:
        return self.params if self.height == 1.0 else (*self.params, self.height)

    @property
    def is_piecewise_linear(self) -> bool:
        return self.kind in PIECEWISE_LINEAR

    @property
    def is_monotonic(self) -> bool:
        return self.kind in MONOTONIC

    def polyline(self) -> _Vertices | None:
        """The exact piecewise-linear shape, or None if the term is not piecewise linear."""
        p, h, k = self.params, self.height, self.kind
        v: list[tuple[float, float]]
        if k == "Triangle":
            v = [(p[0], 0.0), (p[1], h), (p[2], 0.0)]
        elif k == "Trapezoid":
            v = [(p[0], 0.0), (p[1], h), (p[2], h), (p[3], 0.0)]
        elif k == "Rectangle":
            s, e = min(p), max(p)
            v = [(s, 0.0), (s, h), (e, h), (e, 0.0)]
        elif k == "Ramp" and p[0] != p[1]:
            v = [(p[0], 0.0), (p[1], h)] if p[0] < p[1] else [(p[1], h), (p[0], 0.0)]
        elif k == "Binary" and p[1] != p[0]:
            v = [(p[0], 0.0), (p[0], h)] if p[1] > p[0] else [(p[0], h), (p[0], 0.0)]
        elif k == "Discrete":
            v = [(p[i], h * p[i + 1]) for i in range(0, len(p), 2)]
        else:
            return None
        if not all(math.isfinite(a) and math.isfinite(b) for a, b in v):
            return None
        return _Vertices(self.name, tuple(v))

    def degree(self, x: float) -> float:
        return float(self.membership(np.asarray([x]), {})[0])

    def __call__(self, x: ArrayLike) -> FloatArray:
        return self.membership(np.asarray(x, dtype=np.float64), {})

    def membership(
        self, x: FloatArray, env: Mapping[str, FloatArray], inputs: Sequence[FloatArray] = ()
    ) -> FloatArray:
        """The degree at ``x``; ``env`` (variable values) for Function, ``inputs`` for Linear."""
        with np.errstate(all="ignore"):
            return self.membership_quiet(x, env, inputs)

    def membership_quiet(
        self, x: FloatArray, env: Mapping[str, FloatArray], inputs: Sequence[FloatArray] = ()
    ) -> FloatArray:
        """:meth:`membership` for a caller that holds ``np.errstate(all="ignore")`` itself."""
        p, h, k = self.params, self.height, self.kind
        x = np.asarray(x, dtype=np.float64)
        if k == "Triangle" and p[0] < p[1] < p[2]:
            # The same numbers as the branches below, with two divisions and a clip: left of
            # b the rising side is the smaller one, right of b the falling side; outside
            # [a, c] the smaller one is negative (0 after the clip); NaN stays NaN.
            a, b, c = p
            y = np.maximum(np.minimum((x - a) / (b - a), (c - x) / (c - b)), 0.0)
        elif k == "Trapezoid" and p[0] < p[1] <= p[2] < p[3]:
            a, b, c, d = p
            up, down = (x - a) / (b - a), (d - x) / (d - c)
            y = np.maximum(np.minimum(np.minimum(up, down), 1.0), 0.0)
        elif k == "Triangle":
            a, b, c = p
            y = _w(
                (x < a) | (x > c),
                0.0,
                _w(x == b, 1.0, _w(x < b, (x - a) / (b - a), (c - x) / (c - b))),
            )
        elif k == "Trapezoid":
            a, b, c, d = p
            y = _w(
                (x < a) | (x > d),
                0.0,
                _w((b <= x) & (x <= c), 1.0, _w(x < b, (x - a) / (b - a), (d - x) / (d - c))),
            )
        elif k == "Rectangle":
            y = _w((min(p) <= x) & (x <= max(p)), 1.0, 0.0)
        elif k == "Ramp":
            s, e = p
            if s == e:
                y = np.full_like(x, np.nan)
            elif s < e:
                y = _w(x >= e, 1.0, _w(x > s, (x - s) / (e - s), 0.0))
            else:
                y = _w(x <= e, 1.0, _w(x < s, (s - x) / (s - e), 0.0))
        elif k == "Binary":
            s, d = p
            y = _w(((d > s) & (x >= s)) | ((d < s) & (x <= s)), 1.0, 0.0)
        elif k == "Discrete":
            y = np.interp(x, p[0::2], p[1::2])
        elif k == "Arc":
            s, e = p
            r = e - s
            c = s + r
            inside = ((s > e) & (c <= x) & (x <= s)) | ((s < e) & (s <= x) & (x <= c))
            beyond = ((s > e) & (x < e)) | ((s < e) & (x > e))
            y = _w(
                inside,
                np.sqrt(np.maximum(r * r - (x - c) ** 2, 0.0)) / abs(r),
                _w(beyond, 1.0, 0.0),
            )
        elif k == "Bell":
            c, wd, s = p
            y = 1.0 / (1.0 + np.abs((x - c) / wd) ** (2.0 * s))
        elif k == "Concave":
            i, e = p
            y = _w(
                (i <= e) & (x < e),
                (e - i) / (2.0 * e - i - x),
                _w((i >= e) & (x > e), (i - e) / (i - 2.0 * e + x), 1.0),
            )
        elif k == "Cosine":
            c, wd = p
            within = (x >= c - 0.5 * wd) & (x <= c + 0.5 * wd)
            y = _w(within, 0.5 * (1.0 + np.cos(2.0 / wd * np.pi * (x - c))), 0.0)
        elif k == "Gaussian":
            m, sd = p
            y = np.exp(-((x - m) ** 2) / (2.0 * sd * sd))
        elif k == "GaussianProduct":
            ma, sa, mb, sb = p
            ga = _w(x < ma, np.exp(-((x - ma) ** 2) / (2.0 * sa * sa)), 1.0)
            gb = _w(x > mb, np.exp(-((x - mb) ** 2) / (2.0 * sb * sb)), 1.0)
            y = ga * gb
        elif k == "PiShape":
            bl, tl, tr, br = p
            y = _sshape(x, bl, tl) * _zshape(x, tr, br)
        elif k == "SShape":
            y = _sshape(x, *p)
        elif k == "ZShape":
            y = _zshape(x, *p)
        elif k == "SemiEllipse":
            s, e = min(p), max(p)
            r = (e - s) / 2.0
            c = s + r
            y = _w((x >= s) & (x <= e), np.sqrt(np.maximum(r * r - (x - c) ** 2, 0.0)) / r, 0.0)
        elif k == "Sigmoid":
            y = _sigmoid(x, p[0], p[1])
        elif k == "SigmoidDifference":
            left, rising, falling, right = p
            y = np.abs(_sigmoid(x, left, rising) - _sigmoid(x, right, falling))
        elif k == "SigmoidProduct":
            left, rising, falling, right = p
            y = _sigmoid(x, left, rising) * _sigmoid(x, right, falling)
        elif k == "Spike":
            c, wd = p
            y = np.exp(-np.abs(10.0 / wd * (x - c)))
        elif k == "Constant":
            return np.full_like(x, p[0])
        elif k == "Linear":
            n = len(inputs)
            total = np.full_like(x, p[n] if len(p) > n else 0.0)
            for coefficient, value in zip(p[:n], inputs, strict=True):
                total = total + coefficient * value
            return total
        elif k == "Function":
            assert self.expression is not None  # the reader always parses it
            return np.broadcast_arrays(self.expression({**env, "x": x}), x)[0].astype(np.float64)
        else:  # pragma: no cover - the reader refuses unknown kinds
            raise InputValueError(f"term {self.name!r}: unknown type {k!r}")
        return h * y

    def tsukamoto(self, w: FloatArray) -> FloatArray:
        """The x where this monotonic term has degree ``w`` (Tsukamoto's inverse)."""
        p, h, k = self.params, self.height, self.kind
        with np.errstate(all="ignore"):
            if k == "Ramp":
                return p[0] + (p[1] - p[0]) * w / h
            if k == "Sigmoid":
                return p[0] + np.log(h / w - 1.0) / -p[1]
            if k == "Concave":
                i, e = p
                return h * (i - e) / w + 2.0 * e - i
            if k == "SShape":
                s, e = p
                return _w(
                    w <= h / 2,
                    s + (e - s) * np.sqrt(w / (2 * h)),
                    e - (e - s) * np.sqrt((h - w) / (2 * h)),
                )
            if k == "ZShape":
                s, e = p
                return _w(
                    w <= h / 2,
                    e - (e - s) * np.sqrt(w / (2 * h)),
                    s + (e - s) * np.sqrt((h - w) / (2 * h)),
                )
            if k == "Arc":
                s, e = p
                r = e - s
                sign = -1.0 if s < e else 1.0
                return s + r + sign * np.sqrt(r * r - (w * r / h) ** 2)
        raise InputValueError(f"term {self.name!r} ({k}) has no Tsukamoto inverse")


def _check_variable(v: Variable) -> None:
    """fuzzylite's looser rules: a range may be empty (LOW == HIGH), terms may be none."""
    low, high = (float(b) for b in v.universe)
    if not v.name.isidentifier():
        raise InputValueError(f"variable {v.name!r}: expected an identifier (letters, digits, _)")
    if not (math.isfinite(low) and math.isfinite(high) and low <= high):
        raise InputValueError(
            f"variable {v.name!r}: expected a finite range LOW <= HIGH, got [{low!r}, {high!r}]"
        )
    object.__setattr__(v, "universe", (low, high))
    object.__setattr__(v, "terms", tuple(v.terms))
    for term in v.terms:  # a name given twice is allowed (pyfuzzylite: rules name the last)
        if not term.name.isidentifier():
            raise InputValueError(f"variable {v.name!r}: term {term.name!r} is not an identifier")


@dataclass(frozen=True, slots=True)
class FllInput(InputVariable):
    """An input variable with fuzzylite's ``enabled`` flag (disabled: its propositions are 0)."""

    enabled: bool = True

    def __post_init__(self) -> None:
        _check_variable(self)


@dataclass(frozen=True, slots=True)
class FllOutput(OutputVariable):
    """An output variable as fuzzylite has it.

    ``defuzzifier`` is the FLL name (``Centroid`` ... ``WeightedSum``) and ``resolution``
    the integral defuzzifier's resolution as written (0: not written); ``weighted_type``
    is ``""`` (automatic), ``TakagiSugeno`` or ``Tsukamoto``; ``aggregation`` an S-norm
    name or None; ``default`` may be NaN (the output is NaN when no rule fires).
    """

    enabled: bool = True
    lock_range: bool = False
    lock_previous: bool = False
    aggregation: str | None = "Maximum"
    weighted_type: str = ""

    def __post_init__(self) -> None:
        _check_variable(self)

    def _key(self) -> tuple[object, ...]:
        d = self.default
        return (self.name, self.universe, self.terms, "nan" if math.isnan(d) else d,
                self.defuzzifier, self.resolution, self.enabled, self.lock_range,
                self.lock_previous, self.aggregation, self.weighted_type)  # fmt: skip

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FllOutput) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


@dataclass(frozen=True, slots=True)
class Prop:
    """``variable is [hedges] term`` (``term`` None: ``variable is [hedges] any``)."""

    variable: str
    hedges: tuple[str, ...]
    term: str | None


Program = tuple[Prop | str, ...]
"""An antecedent in postfix: propositions and the operators ``and`` / ``or``."""


@dataclass(frozen=True, slots=True)
class FllRule:
    """A rule: ``text`` as written (normalised spaces), the antecedent in postfix."""

    text: str
    antecedent: Program
    consequent: tuple[Prop, ...]
    weight: float = 1.0


@dataclass(frozen=True, slots=True)
class Block:
    """A rule block with its operators (None for ``none``) and activation."""

    name: str
    enabled: bool
    conjunction: str | None
    disjunction: str | None
    implication: str | None
    activation: str
    activation_params: tuple[str, ...]
    rules: tuple[FllRule, ...]
    description: str = ""


@dataclass(frozen=True, slots=True)
class FllSystem:
    """A complete fuzzylite engine."""

    name: str
    description: str
    inputs: tuple[FllInput, ...]
    outputs: tuple[FllOutput, ...]
    blocks: tuple[Block, ...]
    descriptions: tuple[tuple[str, str], ...] = ()  # (variable name, description)


class _Grid(PolylineBase):
    """Integral defuzzification of sampled sets (the numerical path)."""

    def run(self, X: FloatArray, F: FloatArray) -> FloatArray:
        return self._defuzzify(np.broadcast_to(X, F.shape), F)


def _proxy(output: FllOutput) -> OutputVariable:
    return OutputVariable(
        output.name, output.universe, tuple(output.terms), default=0.0,
        defuzzifier=INTEGRAL[output.defuzzifier], resolution=max(3, output.resolution or 3),
    )  # fmt: skip


class Evaluator:
    """The compiled evaluation of an :class:`FllSystem` (vectorised over points)."""

    def __init__(self, system: FllSystem) -> None:
        self.system = system
        self._inputs = {v.name: i for i, v in enumerate(system.inputs)}
        self._outputs = {v.name: i for i, v in enumerate(system.outputs)}
        self._terms = [_term_index(v.terms) for v in system.outputs]
        self._in_terms = [
            {t.name: v.terms[k] for t in v.terms for k in [_term_index(v.terms)[t.name]]}
            for v in system.inputs
        ]
        self._cache: dict[tuple[object, ...], Defuzzifier] = {}
        self._proxies = [_proxy(o) if o.defuzzifier in INTEGRAL else None for o in system.outputs]
        self._exact_terms: list[list[PiecewiseLinear] | None] = []
        for o in system.outputs:
            shapes = [t.polyline() if isinstance(t, FllTerm) else t for t in o.terms]
            exact = [s for s in shapes if isinstance(s, PiecewiseLinear)]
            self._exact_terms.append(exact if len(exact) == len(shapes) else None)

    # -- rules -------------------------------------------------------------------------
    def _prop(self, prop: Prop, ctx: _Context) -> FloatArray:
        n = ctx.n
        if prop.hedges and prop.hedges[-1] == "any":
            y = np.ones(n)
            for hedge in reversed(prop.hedges[:-1]):
                y = HEDGES[hedge](y)
            return y
        assert prop.term is not None
        if prop.variable in self._inputs:
            i = self._inputs[prop.variable]
            if not self.system.inputs[i].enabled:
                return np.zeros(n)
            term = self._in_terms[i][prop.term]
            y = ctx.membership(term, ctx.x[i])
            if y.shape != (n,) or y.dtype != np.float64:
                y = np.broadcast_to(y, (n,)).astype(np.float64)
        else:
            o = self._outputs[prop.variable]
            if not self.system.outputs[o].enabled:
                return np.zeros(n)
            y = ctx.grouped(o).get(self._terms[o][prop.term], np.zeros(n))
        for hedge in reversed(prop.hedges):
            y = HEDGES[hedge](y)
        return y

    def _antecedent(self, rule: FllRule, block: Block, ctx: _Context) -> FloatArray:
        stack: list[FloatArray] = []
        for item in rule.antecedent:
            if isinstance(item, Prop):
                stack.append(self._prop(item, ctx))
                continue
            b, a = stack.pop(), stack.pop()
            name = block.conjunction if item == "and" else block.disjunction
            assert name is not None  # the reader refuses 'and'/'or' with operator none
            norm = TNORMS[name] if item == "and" else SNORMS[name]
            stack.append(norm(a, b))
        return stack[0] * rule.weight

    def _trigger(self, rule: FllRule, degree: FloatArray, block: Block, ctx: _Context) -> None:
        d = degree
        for c in rule.consequent:
            o = self._outputs[c.variable]
            if not self.system.outputs[o].enabled:
                continue
            # As in fuzzylite, a hedge of one conclusion carries over to the next ones.
            for hedge in reversed(c.hedges):
                d = HEDGES[hedge](d)
            assert c.term is not None
            ctx.acts[o].append((self._terms[o][c.term], d, block.implication))

    def _block(self, block: Block, ctx: _Context) -> None:
        kind, params = block.activation, block.activation_params
        rules = block.rules
        if kind == "General":
            for rule in rules:
                self._trigger(rule, self._antecedent(rule, block, ctx), block, ctx)
            return
        if kind in ("First", "Last"):
            limit = int(params[0]) if params else 1
            threshold = float(params[1]) if len(params) > 1 else 0.0
            count = np.zeros(ctx.n)
            for rule in rules if kind == "First" else rules[::-1]:
                d = self._antecedent(rule, block, ctx)
                fire = (count < limit) & (d > 0.0) & (d >= threshold)
                count += fire
                self._trigger(rule, np.where(fire, d, 0.0), block, ctx)
            return
        degrees = np.stack([self._antecedent(r, block, ctx) for r in rules]) if rules else None
        if degrees is None:
            return
        if kind in ("Highest", "Lowest"):
            limit = int(params[0]) if params else 1
            key = -degrees if kind == "Highest" else degrees
            order = np.argsort(key, axis=0, kind="stable")
            rank = np.empty_like(order)
            np.put_along_axis(rank, order, np.arange(len(rules))[:, None], axis=0)
            # rank among the positive degrees only: positives sort before zeros for Highest;
            # for Lowest the zeros come first, so subtract how many zeros each column has.
            if kind == "Lowest":
                rank = rank - (degrees <= 0.0).sum(axis=0)
            keep = (degrees > 0.0) & (rank < limit)
            degrees = np.where(keep, degrees, 0.0)
        elif kind == "Proportional":
            total = np.where(degrees > 0.0, degrees, 0.0).sum(axis=0)
            with np.errstate(all="ignore"):
                degrees = np.where(degrees > 0.0, degrees / total, 0.0)
        elif kind == "Threshold":
            op, value = (params[0], float(params[1])) if len(params) == 2 else (">", 0.0)
            degrees = np.where(COMPARATORS[op](degrees, value), degrees, 0.0)
        for rule, d in zip(rules, degrees, strict=True):
            self._trigger(rule, d, block, ctx)

    # -- evaluation --------------------------------------------------------------------
    def evaluate(self, xs: Sequence[FloatArray]) -> list[FloatArray]:
        """Outputs for inputs ``xs[i]`` of shape ``(n,)`` (already checked and clipped)."""
        n = xs[0].shape[0] if xs else 1
        with np.errstate(all="ignore"):  # once here: the terms' own checks are skipped
            return self._evaluate(xs, n)

    def _evaluate(self, xs: Sequence[FloatArray], n: int) -> list[FloatArray]:
        system = self.system
        ctx = _Context(self, list(xs), n)
        for block in system.blocks:
            if block.enabled:
                self._block(block, ctx)
        results: list[FloatArray] = []
        for o, output in enumerate(system.outputs):
            if not output.enabled:
                value = np.full(n, np.nan)
            elif output.defuzzifier in INTEGRAL:
                value = self._integral(o, ctx)
            else:
                value = self._weighted(o, ctx)
            value = np.asarray(value, dtype=np.float64).copy()
            if output.lock_previous:
                previous = np.nan
                for j in range(n):
                    if math.isnan(value[j]):
                        value[j] = previous
                    else:
                        previous = value[j]
            if not math.isnan(output.default):
                value[np.isnan(value)] = output.default
            if output.lock_range:
                value = np.clip(value, *output.universe)
            ctx.env[output.name] = value
            results.append(value)
        return results

    def _integral(self, o: int, ctx: _Context) -> FloatArray:
        output = self.system.outputs[o]
        acts = ctx.acts[o]
        n = ctx.n
        if not acts:
            return np.full(n, np.nan)
        implications = {imp for _, _, imp in acts}
        exact = self._exact_terms[o]
        aggregation = output.aggregation
        if (
            exact is not None
            and len(implications) == 1
            and implications <= {"Minimum", "AlgebraicProduct"}
            and aggregation in ("Maximum", "UnboundedSum")
        ):
            imp: Literal["min", "product"] = "min" if implications == {"Minimum"} else "product"
            agg: Literal["max", "sum"] = "max" if aggregation == "Maximum" else "sum"
            merge = agg == "max" or imp == "product"
            slots: dict[int, FloatArray] = {}
            rows: list[tuple[int, FloatArray]] = []
            for k, d, _ in acts:
                if merge and k in slots:
                    slots[k] = np.maximum(slots[k], d) if agg == "max" else slots[k] + d
                elif merge:
                    slots[k] = d
                else:
                    rows.append((k, d))
            rows = list(slots.items()) if merge else rows
            key = (o, imp, agg, tuple(k for k, _ in rows))
            if key not in self._cache:
                proxy = self._proxies[o]
                assert proxy is not None
                defuzz = make_defuzzifier(proxy, [exact[k] for k, _ in rows], imp, agg)
                defuzz.default = math.nan
                self._cache[key] = defuzz
            A = np.stack([np.broadcast_to(d, (n,)) for _, d in rows])
            return self._cache[key].batch(np.ascontiguousarray(A, dtype=np.float64))
        return self._numeric(o, ctx)

    def _numeric(self, o: int, ctx: _Context) -> FloatArray:
        output = self.system.outputs[o]
        proxy = self._proxies[o]
        assert proxy is not None
        grid = _Grid(proxy)
        grid.default = math.nan
        low, high = output.universe
        tol = NUMERIC_TOLERANCE * (high - low)
        points = 1025
        previous: FloatArray | None = None
        while True:
            X = np.linspace(low, high, points)
            F = self._aggregate(o, ctx, X)
            value = grid.run(X[None, :], F)
            if previous is not None:
                both = np.isfinite(value) & np.isfinite(previous)
                same_nan = np.isnan(value) == np.isnan(previous)
                diff = np.abs(value - previous)
                if (same_nan.all() and (diff[both] <= tol).all()) or points >= NUMERIC_MAX_POINTS:
                    return value
            previous = value
            points = 2 * points - 1

    def _aggregate(self, o: int, ctx: _Context, X: FloatArray) -> FloatArray:
        """The aggregated set of output ``o`` sampled at ``X``: shape ``(n, len(X))``."""
        output = self.system.outputs[o]
        aggregation = output.aggregation
        assert aggregation is not None  # the reader requires one for integral defuzzifiers
        snorm = SNORMS[aggregation]
        F = np.zeros((ctx.n, X.size))
        for k, d, imp in ctx.acts[o]:
            if imp is None:
                raise InputValueError(
                    f"output {output.name!r}: an integral defuzzifier needs an implication, "
                    "but the rule block has 'implication: none'"
                )
            mu = ctx.sampled(output.terms[k], X)
            with np.errstate(all="ignore"):
                F = snorm(F, TNORMS[imp](np.broadcast_to(d, (ctx.n,))[:, None], mu))
        return F

    def _weighted(self, o: int, ctx: _Context) -> FloatArray:
        output = self.system.outputs[o]
        n = ctx.n
        if not ctx.acts[o]:
            return np.full(n, np.nan)
        kind = output.weighted_type or _infer_type(output, {k for k, _, _ in ctx.acts[o]})
        total = np.zeros(n)
        weights = np.zeros(n)
        for k, w in ctx.grouped(o).items():
            term = output.terms[k]
            assert isinstance(term, FllTerm)
            z = term.tsukamoto(w) if kind == "Tsukamoto" else ctx.membership(term, w)
            total = total + w * z
            weights = weights + w
        with np.errstate(all="ignore"):
            value = total / weights
            if output.defuzzifier == "WeightedSum":
                value = value * weights
        if value.shape == (n,) and value.dtype == np.float64:
            return value
        return np.broadcast_to(value, (n,)).astype(np.float64)


def _term_index(terms: Sequence[Term]) -> dict[str, int]:
    """Term name -> index; a name given twice means its last term, as in pyfuzzylite 8."""
    return {t.name: k for k, t in enumerate(terms)}


def _infer_type(output: FllOutput, used: set[int]) -> str:
    kinds = set()
    for k in used:
        term = output.terms[k]
        kind = term.kind if isinstance(term, FllTerm) else term.fll_name
        kinds.add(
            "TakagiSugeno" if kind in TAKAGI_SUGENO
            else "Tsukamoto" if kind in MONOTONIC else "Automatic"
        )  # fmt: skip
    if len(kinds) > 1:
        raise InputValueError(
            f"output {output.name!r}: cannot infer the type of {output.defuzzifier}, the "
            f"activated terms mix {', '.join(sorted(kinds))} (fuzzylite refuses it too)"
        )
    return kinds.pop() if kinds else "Automatic"


class _Context:
    """The state of one evaluation: inputs, activations per output, variable values."""

    def __init__(self, evaluator: Evaluator, x: list[FloatArray], n: int) -> None:
        self.evaluator = evaluator
        self.x = x
        self.n = n
        system = evaluator.system
        self.acts: list[list[tuple[int, FloatArray, str | None]]] = [[] for _ in system.outputs]
        self.env: dict[str, FloatArray] = {v.name: x[i] for i, v in enumerate(system.inputs)}
        for v in system.outputs:
            self.env[v.name] = np.full(n, np.nan)

    def membership(self, term: Term, x: FloatArray) -> FloatArray:
        """``term`` at ``x`` (one value per point, or a scalar)."""
        if isinstance(term, FllTerm):
            return term.membership_quiet(x, self.env, self.x)  # in Evaluator.evaluate's errstate
        return term(x)

    def sampled(self, term: Term, X: FloatArray) -> FloatArray:
        """``term`` on the grid ``X`` (shape ``(M,)``) at every point: shape ``(1|n, M)``."""
        if isinstance(term, FllTerm) and term.kind in TAKAGI_SUGENO:
            env = {k: np.asarray(v)[:, None] for k, v in self.env.items()}
            inputs = [np.asarray(v)[:, None] for v in self.x]
            return np.asarray(term.membership(X[None, :], env, inputs), dtype=np.float64)
        return np.asarray(term(X), dtype=np.float64)[None, :]

    def grouped(self, o: int) -> dict[int, FloatArray]:
        output = self.evaluator.system.outputs[o]
        snorm = SNORMS[output.aggregation] if output.aggregation else np.add
        groups: dict[int, FloatArray] = {}
        for k, d, _ in self.acts[o]:
            if k in groups:
                groups[k] = snorm(groups[k], d)
            else:
                groups[k] = d if d.shape == (self.n,) else np.broadcast_to(d, (self.n,))
        return groups


class GeneralInference:
    """The ``Inference`` interface (``scalar``, ``batch``) over an :class:`Evaluator`."""

    def __init__(self, system: FllSystem) -> None:
        self.evaluator = Evaluator(system)
        self._names = tuple(v.name for v in system.inputs)
        self._out = tuple(v.name for v in system.outputs)
        self._policies = tuple((v.name, *v.universe, v.policy) for v in system.inputs)

    def scalar(self, values: Mapping[str, object]) -> dict[str, float]:
        from fuzzynav.fuzzy.inference import _outside, _to_float  # noqa: PLC0415

        xs = []
        for name, low, high, policy in self._policies:
            value = values[name]
            x = value if type(value) is float else _to_float(name, value)
            if not low <= x <= high:
                x = _outside(name, x, low, high, policy)
            xs.append(np.array([x]))
        results = self.evaluator.evaluate(xs)
        return {n: float(r[0]) for n, r in zip(self._out, results, strict=True)}

    def batch(self, xs: Sequence[FloatArray]) -> list[FloatArray]:
        return self.evaluator.evaluate(xs)
