"""Reader and writer of the full fuzzylite language (``fuzzynav.fuzzy.general``).

:func:`read_system` reads everything fuzzylite 8 writes: every term type with its optional
height, ``none`` operators, every T-norm and S-norm, activation methods with their
parameters, several rule blocks, ``enabled: false``, ``lock-previous``, ``default: nan``,
hedges, output variables in antecedents, Takagi-Sugeno and Tsukamoto outputs.
:func:`write_system` writes it back so that ``read_system(write_system(s)) == s``.

Rules are parsed by an explicit operator-precedence loop (``and`` binds tighter than
``or``, as in fuzzylite): no recursion, so 500 chained ``and`` or 1,000 hedges evaluate;
parentheses may nest :data:`MAX_NESTING` deep (a clear error with the column beyond).
"""

from __future__ import annotations

import itertools
import math
import re
from typing import Any

from fuzzynav.errors import FLLError, FuzzynavError, did_you_mean
from fuzzynav.fuzzy.expression import parse_expression
from fuzzynav.fuzzy.fll_reader import _Entry, _Reader, _Section
from fuzzynav.fuzzy.general import (
    ACTIVATIONS,
    COMPARATORS,
    DEFUZZIFIERS,
    HEDGES,
    INTEGRAL,
    NO_HEIGHT,
    SNORMS,
    TERM_ARITY,
    TNORMS,
    Block,
    FllInput,
    FllOutput,
    FllRule,
    FllSystem,
    FllTerm,
    Prop,
)

__all__ = ["MAX_NESTING", "read_system", "write_system"]

MAX_NESTING = 200
"""Deepest parenthesis nesting a rule may have."""
_RULE_TOKEN = re.compile(r"\s*(?:(?P<paren>[()])|(?P<word>[^\s()]+))")
_RULE_KEYWORDS = frozenset({"if", "then", "with", "and", "or", "is"})
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_FUZZYLITE_RESOLUTION = 1000


FULL_MARKER = "# fuzzynav: full-language"
"""First line after ``Engine:`` in what :func:`write_system` writes: fuzzylite ignores it
(a comment); fuzzynav reads the file back as the same complete system even when the
classic subset could express it, so that the round trip is exact."""


class _FullReader(_Reader):
    def _directive(self, number: int, body: str) -> None:
        if "".join(body.split()) == "full-language":
            return
        super()._directive(number, body)

    def number(self, entry: _Entry, text: str, what: str) -> float:
        low = text.lower()
        if low in ("nan", "+nan", "-nan"):
            return math.nan
        if low.lstrip("+-") in ("inf", "infinity"):
            return -math.inf if low.startswith("-") else math.inf
        if not _NUMBER.fullmatch(text):
            raise self.fail(entry.line, f"{what}: expected a number, got {text!r}")
        return float(text)

    def finite(self, entry: _Entry, text: str, what: str) -> float:
        value = self.number(entry, text, what)
        if not math.isfinite(value):
            raise self.fail(
                entry.line,
                f"{what}: expected a finite number, got {text!r} (NaN and infinity are "
                "allowed only for an output's 'default')",
            )
        return value

    def parameter(self, entry: _Entry, text: str, what: str) -> float:
        value = self.number(entry, text, what)
        if math.isnan(value):
            raise self.fail(
                entry.line,
                f"{what}: a parameter is {text!r}; expected a number (a NaN parameter leaves "
                "the term undefined; infinities are allowed)",
            )
        return value

    def norm(self, entry: _Entry | None, table: dict[str, Any], what: str) -> str | None:
        if entry is None or entry.value in ("", "none"):
            return None
        if entry.value not in table:
            raise self.fail(
                entry.line,
                f"{what} {entry.value!r} is not a fuzzylite {what}"
                f"{did_you_mean(entry.value, table)} (known: {', '.join(table)}, none)",
            )
        return entry.value

    # -- terms ---------------------------------------------------------------------------
    def full_term(self, entry: _Entry, known: frozenset[str], n_inputs: int) -> FllTerm:
        parts = entry.value.split()
        if len(parts) < 2:
            raise self.fail(
                entry.line, f"expected 'term: NAME TYPE PARAMETERS', got {entry.value!r}"
            )
        name, kind = self.name(entry.line, parts[0], "term"), parts[1]
        if kind not in FllTerm.fll_kinds:
            raise self.fail(
                entry.line,
                f"term type {kind!r} is not a fuzzylite term{did_you_mean(kind, FllTerm.fll_kinds)}"
                f" (known: {', '.join(sorted(FllTerm.fll_kinds))})",
            )
        if kind == "Function":
            text = entry.value.split(None, 2)[2] if len(parts) > 2 else ""
            try:
                expression = parse_expression(text, known)
            except FLLError as exc:
                raise self.fail(entry.line, f"term {name!r}: {exc}") from None
            return FllTerm(name, kind, (), 1.0, expression, text)
        values = [self.parameter(entry, p, f"term {name!r}") for p in parts[2:]]
        height = 1.0
        if kind in TERM_ARITY:
            arity = TERM_ARITY[kind]
            if len(values) == arity + 1 and kind not in NO_HEIGHT:
                height = values.pop()
            if len(values) != arity:
                raise self.fail(
                    entry.line,
                    f"term {name!r}: {kind} expects {arity} parameters (and an optional "
                    f"height), got {len(parts) - 2}",
                )
        elif kind == "Discrete":
            if len(values) % 2 == 1:
                height = values.pop()
            xs = values[0::2]
            if len(values) < 2 or any(b < a for a, b in itertools.pairwise(xs)):
                raise self.fail(
                    entry.line,
                    f"term {name!r}: Discrete expects pairs 'x y' with increasing x",
                )
        elif kind == "Linear" and len(values) not in (n_inputs, n_inputs + 1):
            raise self.fail(
                entry.line,
                f"term {name!r}: Linear expects {n_inputs} coefficients (one per input "
                f"variable) and an optional constant, got {len(values)}",
            )
        return FllTerm(name, kind, tuple(values), height)

    def terms(self, section: _Section, known: frozenset[str], n_inputs: int) -> tuple[FllTerm, ...]:
        # A term name given twice is allowed, as in pyfuzzylite (rules name the last).
        return tuple(self.full_term(t, known, n_inputs) for t in section.terms)

    def range_number(self, entry: _Entry, text: str) -> float:
        return self.finite(entry, text, "range")

    def universe(self, section: _Section, name: str) -> tuple[float, float]:
        entry, low, high = self.range_bounds(section, name)
        if not low <= high:
            raise self.fail(
                entry.line,
                f"range of {name!r} is reversed: expected LOW <= HIGH, got {entry.value}",
            )
        return low, high

    def full_input(self, section: _Section, known: frozenset[str], n: int) -> FllInput:
        name = self.name(section.line, section.value, section.kind)
        universe = self.universe(section, name)
        enabled = self.boolean(section, "enabled", True, only=None)
        locked = self.boolean(section, "lock-range", False, only=None)
        if section.reject and locked:
            raise self.fail(section.line, "'# fuzzynav: policy=reject' needs 'lock-range: false'")
        policy = "reject" if section.reject else "clip" if locked else "extend"
        terms = self.terms(section, known, n)
        result: FllInput = self._build(
            section, FllInput, name=name, universe=universe, terms=terms, policy=policy,
            enabled=enabled,
        )  # fmt: skip
        return result

    def full_output(self, section: _Section, known: frozenset[str], n: int) -> FllOutput:
        name = self.name(section.line, section.value, section.kind)
        universe = self.universe(section, name)
        entries = section.entries
        for key in ("defuzzifier",):
            if key not in entries:
                raise self.fail(section.line, f"OutputVariable {name!r}: missing '{key}:'")
        aggregation = self.norm(entries.get("aggregation"), SNORMS, "aggregation")
        parts = entries["defuzzifier"].value.split()
        line = entries["defuzzifier"].line
        if not parts or parts[0] not in DEFUZZIFIERS:
            got = parts[0] if parts else ""
            raise self.fail(
                line,
                f"defuzzifier {got!r} is not a fuzzylite defuzzifier"
                f"{did_you_mean(got, DEFUZZIFIERS)}"
                f" (known: {', '.join(DEFUZZIFIERS)})",
            )
        kind, resolution, weighted = parts[0], 0, ""
        if kind in INTEGRAL:
            if len(parts) > 2 or (len(parts) == 2 and not parts[1].isdigit()):
                raise self.fail(
                    line, f"defuzzifier: expected 'NAME [RESOLUTION]', got {' '.join(parts)!r}"
                )
            resolution = int(parts[1]) if len(parts) == 2 else 0
            if aggregation is None:
                raise self.fail(
                    entries.get("aggregation", entries["defuzzifier"]).line,
                    f"OutputVariable {name!r}: {kind} needs an aggregation (got none)",
                )
        else:
            if len(parts) > 2 or (
                len(parts) == 2 and parts[1] not in ("TakagiSugeno", "Tsukamoto", "Automatic")
            ):
                raise self.fail(
                    line,
                    f"defuzzifier: expected '{kind} [TakagiSugeno|Tsukamoto|Automatic]', "
                    f"got {' '.join(parts)!r}",
                )
            weighted = parts[1] if len(parts) == 2 and parts[1] != "Automatic" else ""
        default = math.nan
        if "default" in entries:
            default = self.number(entries["default"], entries["default"].value, "default")
        result: FllOutput = self._build(
            section, FllOutput, name=name, universe=universe, terms=self.terms(section, known, n),
            default=default, defuzzifier=kind, resolution=resolution,
            enabled=self.boolean(section, "enabled", True, only=None),
            lock_range=self.boolean(section, "lock-range", False, only=None),
            lock_previous=self.boolean(section, "lock-previous", False, only=None),
            aggregation=aggregation, weighted_type=weighted,
        )  # fmt: skip
        return result

    # -- rules ---------------------------------------------------------------------------
    def full_rule(
        self, entry: _Entry, index: int, inputs: dict[str, FllInput], outputs: dict[str, FllOutput]
    ) -> FllRule:
        text = " ".join(entry.value.split())
        where = f"rule {index}"

        def fail(column: int, message: str) -> FLLError:
            return self.fail(entry.line, f"{where}: column {column}: {message}")

        tokens = [(m.group(m.lastgroup or "word"), m.start(m.lastgroup or "word") + 1)
                  for m in _RULE_TOKEN.finditer(text)]  # fmt: skip
        tokens.append(("", len(text) + 1))
        variables: dict[str, Any] = {**inputs, **outputs}
        i = 0

        def word(expected: str) -> tuple[str, int]:
            nonlocal i
            w, c = tokens[i]
            if not w:
                raise fail(c, f"expected {expected}, got the end of the rule")
            i += 1
            return w, c

        w, c = word("'if'")
        if w != "if":
            raise fail(c, f"expected 'if' at the start of the rule, got {w!r}")

        def proposition(kind: str) -> Prop:
            name, col = word("a variable name")
            if name in _RULE_KEYWORDS or name in HEDGES or name in "()":
                raise fail(col, f"expected a variable name, got {name!r}")
            pool = variables if kind == "antecedent" else outputs
            if name not in pool:
                what = "a variable" if kind == "antecedent" else "an output variable"
                hint = " (an input)" if name in inputs else did_you_mean(name, pool)
                raise fail(col, f"{name!r} is not {what}{hint} (known: {', '.join(pool)})")
            is_, col2 = word(f"'is' after {name!r}")
            if is_ != "is":
                raise fail(col2, f"expected 'is' after {name!r}, got {is_!r}")
            hedges: list[str] = []
            while True:
                t, col3 = word("a term name")
                if t in HEDGES:
                    hedges.append(t)
                    if t == "any":
                        if kind != "antecedent":
                            raise fail(col3, "'any' is not allowed in a consequent")
                        return Prop(name, tuple(hedges), None)
                    continue
                break
            terms = variables[name].term_names
            if t in _RULE_KEYWORDS or t in "()":
                raise fail(col3, f"expected a term name after 'is', got {t!r}")
            if t not in terms:
                raise fail(
                    col3,
                    f"variable {name!r} has no term {t!r}{did_you_mean(t, terms)} "
                    f"(terms: {', '.join(terms)})",
                )
            return Prop(name, tuple(hedges), t)

        # antecedent: operator precedence with explicit stacks
        out: list[Prop | str] = []
        ops: list[tuple[str, int]] = []
        prec = {"or": 1, "and": 2}
        expect_operand = True
        while True:
            t, col = tokens[i]
            if expect_operand:
                if t == "(":
                    if sum(1 for o, _ in ops if o == "(") >= MAX_NESTING:
                        raise fail(col, f"parentheses nested deeper than {MAX_NESTING} levels")
                    ops.append(("(", col))
                    i += 1
                    continue
                out.append(proposition("antecedent"))
                expect_operand = False
                continue
            if t in prec:
                while ops and ops[-1][0] in prec and prec[ops[-1][0]] >= prec[t]:
                    out.append(ops.pop()[0])
                ops.append((t, col))
                i += 1
                expect_operand = True
                continue
            if t == ")":
                while ops and ops[-1][0] != "(":
                    out.append(ops.pop()[0])
                if not ops:
                    raise fail(col, "')' without a matching '('")
                ops.pop()
                i += 1
                continue
            if t == "then":
                break
            got = "the end of the rule" if not t else repr(t)
            raise fail(col, f"expected 'and', 'or', ')' or 'then', got {got}")
        while ops:
            op, col = ops.pop()
            if op == "(":
                raise fail(col, "this '(' is never closed")
            out.append(op)
        i += 1  # then
        consequent = [proposition("consequent")]
        weight = 1.0
        while tokens[i][0]:
            t, col = tokens[i]
            i += 1
            if t == "and":
                consequent.append(proposition("consequent"))
            elif t == "with":
                wt, wc = word("a weight after 'with'")
                if not _NUMBER.fullmatch(wt):
                    raise fail(wc, f"expected a weight (a number) after 'with', got {wt!r}")
                weight = float(wt)
                if tokens[i][0]:
                    raise fail(tokens[i][1], f"expected the end of the rule, got {tokens[i][0]!r}")
            else:
                raise fail(col, f"expected 'and', 'with' or the end of the rule, got {t!r}")
        return FllRule(text, tuple(out), tuple(consequent), weight)

    def block(self, section: _Section, index: int, inputs: Any, outputs: Any) -> tuple[Block, int]:
        entries = section.entries
        conjunction = self.norm(entries.get("conjunction"), TNORMS, "conjunction")
        disjunction = self.norm(entries.get("disjunction"), SNORMS, "disjunction")
        implication = self.norm(entries.get("implication"), TNORMS, "implication")
        activation: str = "General"
        params: tuple[str, ...] = ()
        if "activation" in entries:
            parts = tuple(entries["activation"].value.split())
            if not parts or parts[0] not in ACTIVATIONS:
                got = parts[0] if parts else ""
                raise self.fail(
                    entries["activation"].line,
                    f"activation {got!r} is not a fuzzylite activation"
                    f"{did_you_mean(got, ACTIVATIONS)}"
                    f" (known: {', '.join(ACTIVATIONS)})",
                )
            activation, params = parts[0], parts[1:]
            self.activation_params(entries["activation"], activation, params)
        rules = []
        for entry in section.rules:
            index += 1
            rule = self.full_rule(entry, index, inputs, outputs)
            ops = {o for o in rule.antecedent if isinstance(o, str)}
            for op, norm in (("and", conjunction), ("or", disjunction)):
                if op in ops and norm is None:
                    key = "conjunction" if op == "and" else "disjunction"
                    raise self.fail(
                        entry.line,
                        f"rule {index} uses {op!r} but RuleBlock {section.value!r} has "
                        f"'{key}: none'",
                    )
            rules.append(rule)
        description = entries["description"].value if "description" in entries else ""
        return Block(
            section.value, self.boolean(section, "enabled", True, only=None), conjunction,
            disjunction, implication, activation, params, tuple(rules), description,
        ), index  # fmt: skip

    def activation_params(self, entry: _Entry, kind: str, params: tuple[str, ...]) -> None:
        ok = True
        if kind in ("General", "Proportional"):
            ok = not params
        elif kind in ("First", "Last"):
            ok = len(params) in (0, 2) and (
                not params or (params[0].isdigit() and bool(_NUMBER.fullmatch(params[1])))
            )
        elif kind in ("Highest", "Lowest"):
            ok = len(params) <= 1 and (not params or params[0].isdigit())
        elif kind == "Threshold":
            ok = len(params) in (0, 2) and (
                not params or (params[0] in COMPARATORS and bool(_NUMBER.fullmatch(params[1])))
            )
        if not ok:
            raise self.fail(
                entry.line, f"activation {kind}: unexpected parameters {' '.join(params)!r}"
            )

    def system(self) -> FllSystem:
        by_kind, head = self.head()
        known = frozenset(self.variable_names(by_kind))
        n = len(by_kind["InputVariable"])
        inputs = {
            v.name: v for v in (self.full_input(s, known, n) for s in by_kind["InputVariable"])
        }
        outputs = {
            v.name: v for v in (self.full_output(s, known, n) for s in by_kind["OutputVariable"])
        }
        if not inputs:
            raise self.fail(
                head.line, f"engine {head.value!r}: expected at least one input variable"
            )
        if not outputs:
            raise self.fail(
                head.line, f"engine {head.value!r}: expected at least one output variable"
            )
        blocks, index = [], 0
        for section in by_kind["RuleBlock"]:
            block, index = self.block(section, index, inputs, outputs)
            blocks.append(block)
        description = head.entries["description"].value if "description" in head.entries else ""
        return FllSystem(
            head.value, description, tuple(inputs.values()), tuple(outputs.values()), tuple(blocks)
        )


def read_system(text: str, source: str) -> FllSystem:
    """The complete fuzzylite engine of an FLL text; :class:`FLLError` with the line."""
    try:
        return _FullReader(text, source).system()
    except FLLError:
        raise
    except FuzzynavError as exc:  # pragma: no cover - validation errors carry no line
        raise FLLError(f"{source}: {exc}") from exc


# -- writer ----------------------------------------------------------------------------
def _num(value: float) -> str:
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(float(value))


def _term(term: Any) -> str:
    if isinstance(term, FllTerm) and term.kind == "Function":
        return f"{term.name} Function {term.expression_text}"
    return f"{term.name} {term.fll_name} {' '.join(_num(p) for p in term.parameters)}".rstrip()


def write_system(system: FllSystem) -> str:
    """FLL text of ``system`` that :func:`read_system` reads back equal."""
    lines = [f"Engine: {system.name}", FULL_MARKER]
    if system.description:
        lines.append(f"  description: {system.description}")
    for v in system.inputs:
        lines += [
            f"InputVariable: {v.name}",
            f"  enabled: {str(v.enabled).lower()}",
            f"  range: {_num(v.universe[0])} {_num(v.universe[1])}",
            f"  lock-range: {'true' if v.policy == 'clip' else 'false'}",
        ]
        if v.policy == "reject":
            lines.append("  # fuzzynav: policy=reject")
        lines += [f"  term: {_term(t)}" for t in v.terms]
    for o in system.outputs:
        defuzz = o.defuzzifier
        if o.defuzzifier in INTEGRAL and o.resolution:
            defuzz += f" {o.resolution}"
        elif o.weighted_type:
            defuzz += f" {o.weighted_type}"
        lines += [
            f"OutputVariable: {o.name}",
            f"  enabled: {str(o.enabled).lower()}",
            f"  range: {_num(o.universe[0])} {_num(o.universe[1])}",
            f"  lock-range: {str(o.lock_range).lower()}",
            f"  aggregation: {o.aggregation or 'none'}",
            f"  defuzzifier: {defuzz}",
            f"  default: {_num(o.default)}",
            f"  lock-previous: {str(o.lock_previous).lower()}",
        ]
        lines += [f"  term: {_term(t)}" for t in o.terms]
    for b in system.blocks:
        lines.append(f"RuleBlock: {b.name}")
        if b.description:
            lines.append(f"  description: {b.description}")
        lines += [
            f"  enabled: {str(b.enabled).lower()}",
            f"  conjunction: {b.conjunction or 'none'}",
            f"  disjunction: {b.disjunction or 'none'}",
            f"  implication: {b.implication or 'none'}",
            f"  activation: {' '.join((b.activation, *b.activation_params))}",
        ]
        lines += [f"  rule: {r.text}" for r in b.rules]
    return "\n".join(lines) + "\n"
