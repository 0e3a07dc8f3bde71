"""Hypothesis strategies shared by the tests: terms, variables, rules and whole engines."""

from __future__ import annotations

from hypothesis import strategies as st

from fuzzynav.fuzzy import (
    Assignment,
    Bell,
    Binary,
    Engine,
    Gaussian,
    InputVariable,
    Not,
    OutputVariable,
    Proposition,
    Rule,
    Sigmoid,
    Term,
    Trapezoid,
    Triangle,
)

# Coordinates on a 1/64 lattice keep hypothesis away from slopes of 1e300 while still
# producing coincident vertices, vertical edges and shoulders outside the universe.
coordinates = st.integers(-640, 640).map(lambda i: i / 64.0)
levels = st.floats(0.0, 1.0, allow_nan=False)


@st.composite
def triangles(draw: st.DrawFn, name: str = "T") -> Triangle:
    """Random valid triangles ``a <= b <= c``, ``a < c`` (vertical edges allowed)."""
    a, b, c = sorted(draw(st.lists(coordinates, min_size=3, max_size=3)))
    if a == c:
        c = a + 1.0
    return Triangle(name, a, b, c)


@st.composite
def trapezoids(draw: st.DrawFn, name: str = "T") -> Trapezoid:
    """Random valid trapezoids ``a <= b <= c <= d``, ``a < d``."""
    a, b, c, d = sorted(draw(st.lists(coordinates, min_size=4, max_size=4)))
    if a == d:
        d = a + 1.0
    return Trapezoid(name, a, b, c, d)


@st.composite
def gaussians(draw: st.DrawFn, name: str = "T") -> Gaussian:
    """Random Gaussians with ``sigma`` in [0.1, 5]."""
    return Gaussian(name, draw(coordinates), draw(st.floats(0.1, 5.0)))


@st.composite
def smooth_terms(draw: st.DrawFn, name: str = "T") -> Term:
    """Random Gaussian, Sigmoid or Bell terms."""
    kind = draw(st.sampled_from(["gauss", "sigmoid", "bell"]))
    if kind == "gauss":
        return draw(gaussians(name))
    if kind == "sigmoid":
        return Sigmoid(name, draw(coordinates), draw(st.floats(-5.0, 5.0)))
    return Bell(name, draw(coordinates), draw(st.floats(0.2, 5.0)), draw(st.floats(0.5, 4.0)))


def piecewise_linear_terms(name: str = "T") -> st.SearchStrategy[Term]:
    """Random triangles or trapezoids."""
    return st.one_of(triangles(name), trapezoids(name))


def any_terms(name: str = "T") -> st.SearchStrategy[Term]:
    """Random terms of any shape."""
    return st.one_of(triangles(name), trapezoids(name), smooth_terms(name))


@st.composite
def universes(draw: st.DrawFn) -> tuple[float, float]:
    """Random non-empty universes inside [-10, 10]."""
    lo, hi = sorted(draw(st.lists(coordinates, min_size=2, max_size=2, unique=True)))
    return (lo, hi)


@st.composite
def antecedents(draw: st.DrawFn, inputs: list[InputVariable], depth: int = 2) -> object:
    """Random antecedent trees over ``inputs`` (and, or, not, negated propositions)."""
    if depth == 0 or draw(st.booleans()):
        v = draw(st.sampled_from(inputs))
        term = draw(st.sampled_from(v.term_names))
        return Proposition(v.name, term, negated=draw(st.integers(0, 4)) == 0)
    if draw(st.integers(0, 5)) == 0:
        return Not(draw(antecedents(inputs, depth - 1)))
    op = draw(st.sampled_from(["and", "or"]))
    return Binary(op, draw(antecedents(inputs, depth - 1)), draw(antecedents(inputs, depth - 1)))


@st.composite
def engines(
    draw: st.DrawFn,
    *,
    output_terms: st.SearchStrategy[Term] | None = None,
    defuzzifiers: tuple[str, ...] = ("centroid",),
    resolution: int = 10_001,
) -> Engine:
    """Random valid engines: 1-2 inputs, 1-2 outputs, 1-4 rules, any operators.

    Args:
        output_terms: the strategy of output terms (default piecewise linear).
        defuzzifiers: the defuzzifiers to draw from.
        resolution: of the outputs (used only for non-piecewise-linear terms).
    """
    inputs = []
    for i in range(draw(st.integers(1, 2))):
        n = draw(st.integers(1, 3))
        terms = tuple(draw(any_terms(f"A{k}")) for k in range(n))
        inputs.append(InputVariable(f"x{i}", draw(universes()), terms))
    outputs = []
    for i in range(draw(st.integers(1, 2))):
        n = draw(st.integers(1, 4))
        strategy = output_terms
        terms = tuple(
            draw(piecewise_linear_terms(f"B{k}") if strategy is None else strategy)
            for k in range(n)
        )
        terms = tuple(type(t)(f"B{k}", *t.parameters) for k, t in enumerate(terms))
        outputs.append(
            OutputVariable(
                f"y{i}",
                draw(universes()),
                terms,
                default=draw(st.sampled_from([0.0, -1.5])),
                defuzzifier=draw(st.sampled_from(defuzzifiers)),
                resolution=resolution,
            )
        )
    rules = []
    for _ in range(draw(st.integers(1, 4))):
        antecedent = draw(antecedents(inputs))
        out = draw(st.sampled_from(outputs))
        consequent = (Assignment(out.name, draw(st.sampled_from(out.term_names))),)
        weight = draw(st.sampled_from([1.0, 0.5, 0.25, 1.0]))
        rules.append(Rule(antecedent, consequent, weight))  # type: ignore[arg-type]
    return Engine(
        "random",
        inputs,
        outputs,
        rules,
        conjunction=draw(st.sampled_from(["min", "product"])),
        disjunction=draw(st.sampled_from(["max", "probsum"])),
        implication=draw(st.sampled_from(["min", "product"])),
        aggregation=draw(st.sampled_from(["max", "sum"])),
    )


@st.composite
def input_points(draw: st.DrawFn, engine: Engine) -> dict[str, float]:
    """A random input point (inside the universes, or a little outside: clipped)."""
    point = {}
    for v in engine.inputs:
        lo, hi = v.universe
        margin = 0.1 * (hi - lo)
        point[v.name] = draw(st.floats(lo - margin, hi + margin, allow_nan=False))
    return point


# Moving obstacles (docs/dynamic.md): points on a 1/16 m lattice, loops of distinct points.
lattice_points = st.tuples(
    st.integers(-64, 64).map(lambda i: i / 16.0), st.integers(-64, 64).map(lambda i: i / 16.0)
)


@st.composite
def waypoint_loops(draw: st.DrawFn) -> tuple[tuple[float, float], list[tuple[float, float]], float]:
    """``(start, waypoints, speed)`` with no two consecutive points of the loop equal."""
    start = draw(lattice_points)
    points = draw(st.lists(lattice_points, min_size=1, max_size=6))
    ring = [start]
    for p in points:
        if p != ring[-1]:
            ring.append(p)
    if len(ring) == 1:
        ring.append((start[0] + 1.0, start[1]))
    if ring[-1] == start:
        ring[-1] = (start[0], start[1] + 0.5)
        if len(ring) > 2 and ring[-1] == ring[-2]:
            ring.pop()
    speed = draw(st.integers(1, 40).map(lambda i: i / 20.0))
    return start, ring[1:], speed
