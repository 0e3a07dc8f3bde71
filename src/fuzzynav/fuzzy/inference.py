"""Compiled Mamdani inference: fuzzification, rule strengths, activations, defuzzification.

An :class:`Inference` is built once from validated engine parts (the :class:`Engine`
constructor does the validation) and offers two evaluators with the same result:

* :meth:`Inference.batch`: numpy, inputs of shape ``(n,)`` (already checked and clipped),
  outputs of shape ``(n,)``;
* :meth:`Inference.scalar`: pure Python floats (precomputed tuples and closures, zero
  activations skipped), the fast path for controllers.

Rule strength: a proposition ``v is T`` has degree ``mu_T(x_v)``; ``v is not T`` and
``not (...)`` give ``1 - degree``; ``and`` is the conjunction (``min`` or ``product``),
``or`` the disjunction (``max`` or ``probsum``: ``a + b - a b``). The activation of a rule is
its strength times its weight. Activations of the same consequent term are merged into one
*slot* where that is exact: by ``max`` for aggregation ``max`` (both implications), by sum
for aggregation ``sum`` with implication ``product``; aggregation ``sum`` with implication
``min`` keeps one slot per rule and consequent.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from operator import itemgetter

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError, UnknownNameError, did_you_mean
from fuzzynav.fuzzy.defuzz import Aggregation, Defuzzifier, Implication, make_defuzzifier
from fuzzynav.fuzzy.rules import Antecedent, Not, Proposition, Rule
from fuzzynav.fuzzy.tables import Tables, build_tables
from fuzzynav.fuzzy.terms import PiecewiseLinear, Term
from fuzzynav.fuzzy.variables import InputVariable, OutputVariable

__all__ = ["Inference", "check_rule", "propositions"]

FloatArray = NDArray[np.float64]
ScalarFn = Callable[[Sequence[float]], float]
VectorFn = Callable[[FloatArray], FloatArray]


def _vector_membership(term: Term) -> VectorFn:
    """``term`` on arrays; ``np.interp`` for piecewise-linear terms without vertical steps."""
    if isinstance(term, PiecewiseLinear):
        xp = np.array([x for x, _ in term.vertices()])
        fp = np.array([y for _, y in term.vertices()])
        steps = (np.diff(xp) == 0.0) & (np.diff(fp) != 0.0)
        if not steps.any():
            return lambda x: np.interp(x, xp, fp)
    return term


def _scalar_node(
    node: Antecedent, index: dict[tuple[str, str], int], conj: str, disj: str
) -> ScalarFn:
    if isinstance(node, Proposition):
        i = index[node.variable, node.term]
        if node.negated:
            return lambda d: 1.0 - d[i]
        return itemgetter(i)
    if isinstance(node, Not):
        inner = _scalar_node(node.operand, index, conj, disj)
        return lambda d: 1.0 - inner(d)
    left = _scalar_node(node.left, index, conj, disj)
    right = _scalar_node(node.right, index, conj, disj)
    if node.op == "and":
        if conj == "min":
            return lambda d: min(left(d), right(d))
        return lambda d: left(d) * right(d)
    if disj == "max":
        return lambda d: max(left(d), right(d))

    def probsum(d: Sequence[float]) -> float:
        a, b = left(d), right(d)
        return a + b - a * b

    return probsum


def _vector_node(
    node: Antecedent,
    degrees: Sequence[FloatArray],
    index: dict[tuple[str, str], int],
    conj: str,
    disj: str,
) -> FloatArray:
    if isinstance(node, Proposition):
        d = degrees[index[node.variable, node.term]]
        return 1.0 - d if node.negated else d
    if isinstance(node, Not):
        return 1.0 - _vector_node(node.operand, degrees, index, conj, disj)
    a = _vector_node(node.left, degrees, index, conj, disj)
    b = _vector_node(node.right, degrees, index, conj, disj)
    if node.op == "and":
        return np.minimum(a, b) if conj == "min" else a * b
    return np.maximum(a, b) if disj == "max" else a + b - a * b


def propositions(node: Antecedent) -> list[Proposition]:
    """The propositions of an antecedent tree, left to right."""
    if isinstance(node, Proposition):
        return [node]
    if isinstance(node, Not):
        return propositions(node.operand)
    return propositions(node.left) + propositions(node.right)


class Inference:
    """The compiled evaluators of one engine (built by :class:`~fuzzynav.fuzzy.Engine`).

    Args:
        inputs, outputs, rules: validated engine parts.
        conjunction, disjunction, implication, aggregation: validated operator names.
    """

    def __init__(
        self,
        inputs: Sequence[InputVariable],
        outputs: Sequence[OutputVariable],
        rules: Sequence[Rule],
        *,
        conjunction: str,
        disjunction: str,
        implication: Implication,
        aggregation: Aggregation,
    ) -> None:
        input_index = {v.name: i for i, v in enumerate(inputs)}
        output_index = {v.name: i for i, v in enumerate(outputs)}
        # Fuzzification table: every (input, term) some rule uses, in first-use order.
        index: dict[tuple[str, str], int] = {}
        for rule in rules:
            for p in propositions(rule.antecedent):
                index.setdefault((p.variable, p.term), len(index))
        self._degree_scalar = tuple(
            (input_index[v], inputs[input_index[v]].term(t).degree) for v, t in index
        )
        self._degree_vector = tuple(
            (input_index[v], _vector_membership(inputs[input_index[v]].term(t))) for v, t in index
        )
        self._index = index
        self._conj, self._disj = conjunction, disjunction
        self._antecedents = tuple(r.antecedent for r in rules)
        self._weights = tuple(float(r.weight) for r in rules)
        # Slots per output and, per rule, the (output, slot) pairs it activates.
        merge_by_sum = aggregation == "sum"
        one_slot_per_rule = aggregation == "sum" and implication == "min"
        slot_terms: list[list[Term]] = [[] for _ in outputs]
        slot_of: list[dict[str, int]] = [{} for _ in outputs]
        targets: list[list[tuple[int, int]]] = [[] for _ in rules]
        for r, rule in enumerate(rules):
            for assignment in rule.consequent:
                o = output_index[assignment.variable]
                term = outputs[o].term(assignment.term)
                if one_slot_per_rule or assignment.term not in slot_of[o]:
                    slot_of[o][assignment.term] = len(slot_terms[o])
                    slot_terms[o].append(term)
                targets[r].append((o, slot_of[o][assignment.term]))
        self._targets = tuple(tuple(t) for t in targets)
        self._n_slots = tuple(len(s) for s in slot_terms)
        self._sum = merge_by_sum
        self.defuzzifiers: tuple[Defuzzifier, ...] = tuple(
            make_defuzzifier(out, slot_terms[o], implication, aggregation)
            for o, out in enumerate(outputs)
        )
        self._outputs_scalar = tuple(
            (o.name, d.scalar, float(o.default))
            for o, d in zip(outputs, self.defuzzifiers, strict=True)
        )
        self._rules_scalar = tuple(
            (_scalar_node(a, index, conjunction, disjunction), w, t)
            for a, w, t in zip(self._antecedents, self._weights, self._targets, strict=True)
        )
        self._policies = tuple((v.name, *v.universe, v.policy) for v in inputs)
        self._inputs = tuple(inputs)
        self._tables: Tables | None = None

    def tables(self) -> Tables:
        """This inference as flat arrays, for a compiled evaluator (built once, cached)."""
        if self._tables is None:
            self._tables = build_tables(
                self._inputs,
                pairs=list(self._index),
                vector_fns=[fn for _, fn in self._degree_vector],
                antecedents=self._antecedents,
                weights=self._weights,
                targets=self._targets,
                n_slots=self._n_slots,
                defuzzifiers=self.defuzzifiers,
                conjunction=self._conj,
                disjunction=self._disj,
                merge_by_sum=self._sum,
            )
        return self._tables

    def scalar(self, values: Mapping[str, object]) -> dict[str, float]:
        """Evaluate at one point, in pure Python.

        Args:
            values: a number per input name (a missing name raises ``KeyError``; the
                engine turns it into an :class:`~fuzzynav.errors.UnknownNameError`).

        Returns:
            The crisp value per output name.
        """
        xs: list[float] = []
        for name, low, high, policy in self._policies:
            value = values[name]
            x = value if type(value) is float else _to_float(name, value)
            if not low <= x <= high:  # NaN lands here too
                x = _outside(name, x, low, high, policy)
            xs.append(x)
        d = [f(xs[i]) for i, f in self._degree_scalar]
        acts = [[0.0] * k for k in self._n_slots]
        if self._sum:
            for strength, weight, targets in self._rules_scalar:
                s = strength(d) * weight
                if s > 0.0:
                    for o, k in targets:
                        acts[o][k] += s
        else:
            for strength, weight, targets in self._rules_scalar:
                s = strength(d) * weight
                if s > 0.0:
                    for o, k in targets:
                        row = acts[o]
                        if s > row[k]:  # noqa: PLR1730 - hot loop: a comparison beats max()
                            row[k] = s
        out = {}
        for (name, defuzzify, default), a in zip(self._outputs_scalar, acts, strict=True):
            out[name] = defuzzify(a) if any(a) else default
        return out

    def batch(self, xs: Sequence[FloatArray]) -> list[FloatArray]:
        """Evaluate ``n`` points; ``xs[i]`` of shape ``(n,)``, checked and clipped."""
        n = xs[0].shape[0]
        degrees = [fn(xs[i]) for i, fn in self._degree_vector]
        acts = [np.zeros((k, n)) for k in self._n_slots]
        for antecedent, weight, targets in zip(
            self._antecedents, self._weights, self._targets, strict=True
        ):
            s = _vector_node(antecedent, degrees, self._index, self._conj, self._disj)
            if weight != 1.0:
                s = s * weight
            for o, k in targets:
                if self._sum:
                    acts[o][k] += s
                else:
                    np.maximum(acts[o][k], s, out=acts[o][k])
        return [d.batch(a) for d, a in zip(self.defuzzifiers, acts, strict=True)]


def _to_float(name: str, value: object) -> float:
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputValueError(
            f"input {name!r}: expected a number, got {type(value).__name__} {value!r}"
        ) from None


def _outside(name: str, x: float, low: float, high: float, policy: str) -> float:
    """The value to use for ``x`` outside ``[low, high]`` (or NaN) under ``policy``."""
    if math.isnan(x):
        raise InputValueError(f"input {name!r}: expected a number, got NaN")
    if policy == "clip":
        return low if x < low else high
    if policy == "reject" or not math.isfinite(x):
        expected = f"a value in [{low!r}, {high!r}]" if policy == "reject" else "a finite value"
        raise InputValueError(f"input {name!r}: expected {expected} (policy {policy!r}), got {x!r}")
    return x


def check_rule(
    number: int,
    rule: object,
    inputs: Sequence[InputVariable],
    outputs: Sequence[OutputVariable],
) -> Rule:
    """``rule`` parsed (if text) and checked against the variables; errors name the rule."""
    if isinstance(rule, str):
        from fuzzynav.fuzzy.parser import parse_rule  # noqa: PLC0415 - optional, lazy

        rule = parse_rule(rule, index=number)
    if not isinstance(rule, Rule):
        raise InputValueError(
            f"rule {number}: expected rule text or a Rule, got {type(rule).__name__}"
        )
    where = f"rule {number} ({rule.text!r})"
    weight = rule.weight
    if not (isinstance(weight, int | float) and math.isfinite(weight) and 0.0 <= weight <= 1.0):
        raise InputValueError(f"{where}: expected a weight in [0, 1], got {weight!r}")
    if not rule.consequent:
        raise InputValueError(f"{where}: expected at least one consequent")
    in_names = [v.name for v in inputs]
    out_names = [v.name for v in outputs]
    pairs = [("input", p.variable, p.term) for p in propositions(rule.antecedent)]
    pairs += [("output", a.variable, a.term) for a in rule.consequent]
    for kind, var, term in pairs:
        own, other = (inputs, out_names) if kind == "input" else (outputs, in_names)
        names = [v.name for v in own]
        if var not in names:
            part = "antecedent (if ...)" if kind == "input" else "consequent (then ...)"
            if var in other:
                raise UnknownNameError(
                    f"{where}: {var!r} is not an {kind} variable; the {part} names {kind}s "
                    f"only ({', '.join(names)})"
                )
            raise UnknownNameError(
                f"{where}: unknown {kind} variable {var!r}{did_you_mean(var, names)}"
                f" ({kind}s: {', '.join(names)})"
            )
        variable = own[names.index(var)]
        if term not in variable.term_names:
            raise UnknownNameError(
                f"{where}: variable {var!r} has no term {term!r}"
                f"{did_you_mean(term, variable.term_names)}"
                f" (terms: {', '.join(variable.term_names)})"
            )
    return rule
