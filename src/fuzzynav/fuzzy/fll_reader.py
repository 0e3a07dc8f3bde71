"""The FLL reader (behind :func:`fuzzynav.fuzzy.fll.engine_from_fll`).

Two passes: the lines are grouped into sections (``Engine``, ``InputVariable``,
``OutputVariable``, ``RuleBlock``) with their ``key: value`` entries, each checked against
the keys of its section; then each section becomes a fuzzynav object. Every error names the
source and the line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from fuzzynav.errors import FLLError, FuzzynavError, RuleSyntaxError, did_you_mean
from fuzzynav.fuzzy.parser import KEYWORDS, parse_rule
from fuzzynav.fuzzy.rules import Antecedent, Binary, Not, Proposition, Rule
from fuzzynav.fuzzy.terms import Bell, Gaussian, Sigmoid, Term, Trapezoid, Triangle
from fuzzynav.fuzzy.variables import InputVariable, OutputVariable

if TYPE_CHECKING:
    from fuzzynav.fuzzy.engine import Engine

__all__ = ["REJECT_MARKER", "RESERVED", "read_engine"]

REJECT_MARKER = "# fuzzynav: policy=reject"
"""Comment line that marks an input variable with policy ``reject`` (fuzzylite ignores it)."""


def _words(text: str) -> tuple[str, ...]:
    return tuple(text.split())


_HEDGES = frozenset({"any", "extremely", "not", "seldom", "somewhat", "very"})
RESERVED = KEYWORDS | _HEDGES
"""Words that cannot name a variable or a term (rule keywords and fuzzylite hedges)."""

_KEYS: dict[str, tuple[str, ...]] = {
    "Engine": ("description",),
    "InputVariable": _words("description enabled range lock-range term"),
    "OutputVariable": _words(
        "description enabled range lock-range aggregation defuzzifier default lock-previous term"
    ),
    "RuleBlock": _words("description enabled conjunction disjunction implication activation rule"),
}
_TERMS: dict[str, type[Term]] = {
    t.fll_name: t for t in (Bell, Gaussian, Sigmoid, Trapezoid, Triangle)
}
_TERM_ARITY = {"Bell": 3, "Gaussian": 2, "Sigmoid": 2, "Trapezoid": 4, "Triangle": 3}
TNORMS = {"Minimum": "min", "AlgebraicProduct": "product"}
SNORMS = {"Maximum": "max", "AlgebraicSum": "probsum"}
AGGREGATIONS = {"Maximum": "max", "UnboundedSum": "sum"}
DEFUZZIFIERS = {
    "Centroid": "centroid", "Bisector": "bisector", "MeanOfMaximum": "mom",
    "SmallestOfMaximum": "som", "LargestOfMaximum": "lom",
}  # fmt: skip
_FUZZYLITE_RESOLUTION = 1000  # IntegralDefuzzifier.default_resolution in fuzzylite
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_INTEGER = re.compile(r"\d+")
_DIRECTIVE = re.compile(r"\s*#\s*fuzzynav\s*:(.*)$")  # "# fuzzynav: ..." lines, spaces free


@dataclass(slots=True)
class _Entry:
    line: int
    key: str
    value: str


@dataclass(slots=True)
class _Section:
    kind: str
    line: int
    value: str
    entries: dict[str, _Entry] = field(default_factory=dict)
    terms: list[_Entry] = field(default_factory=list)
    rules: list[_Entry] = field(default_factory=list)
    reject: bool = False


class _Reader:
    """Reads the text into sections, then builds the engine from them."""

    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.sections: list[_Section] = []
        self._split(text)

    def fail(self, line: int, message: str) -> FLLError:
        return FLLError(f"{self.source}:{line}: {message}")

    # -- pass 1: lines -> sections -----------------------------------------------------
    def _split(self, text: str) -> None:
        for number, raw in enumerate(text.splitlines(), start=1):
            directive = _DIRECTIVE.match(raw)
            if directive:
                self._directive(number, directive.group(1))
                continue
            content = raw.split("#", 1)[0].strip()
            if not content:
                continue
            key, colon, value = content.partition(":")
            key, value = key.strip(), value.strip()
            if not colon:
                raise self.fail(number, f"expected 'key: value', got {content!r}")
            if key in _KEYS:
                self.sections.append(_Section(key, number, value))
                continue
            if not self.sections:
                raise self.fail(
                    number,
                    f"expected a section ('Engine: NAME' first), got {key!r}"
                    f"{did_you_mean(key, _KEYS)}",
                )
            self._entry(self.sections[-1], _Entry(number, key, value))

    def _directive(self, number: int, body: str) -> None:
        if "".join(body.split()) != "policy=reject":
            raise self.fail(
                number,
                f"unknown fuzzynav directive {body.strip()!r}; expected {REJECT_MARKER!r}",
            )
        if not self.sections or self.sections[-1].kind != "InputVariable":
            raise self.fail(number, f"{REJECT_MARKER!r} belongs inside an InputVariable")
        self.sections[-1].reject = True

    def _entry(self, section: _Section, entry: _Entry) -> None:
        allowed = _KEYS[section.kind]
        if entry.key not in allowed:
            raise self.fail(
                entry.line,
                f"unknown key {entry.key!r} in {section.kind} "
                f"{section.value!r}{did_you_mean(entry.key, allowed + tuple(_KEYS))}"
                f" (supported keys: {', '.join(allowed)})",
            )
        if entry.key == "term":
            section.terms.append(entry)
        elif entry.key == "rule":
            section.rules.append(entry)
        elif entry.key in section.entries:
            first = section.entries[entry.key].line
            raise self.fail(entry.line, f"{entry.key!r} given twice (first at line {first})")
        else:
            section.entries[entry.key] = entry

    # -- values --------------------------------------------------------------------------
    def number(self, entry: _Entry, text: str, what: str) -> float:
        if text.lower() in ("nan", "+nan", "-nan"):
            raise self.fail(
                entry.line,
                f"{what}: got {text!r}; fuzzynav needs a finite number "
                "(it never uses NaN, e.g. write 'default: 0.0')",
            )
        if text.lower().lstrip("+-") in ("inf", "infinity"):
            raise self.fail(entry.line, f"{what}: expected a finite number, got {text!r}")
        if not _NUMBER.fullmatch(text):
            raise self.fail(entry.line, f"{what}: expected a number, got {text!r}")
        return float(text)

    def choice(self, entry: _Entry, table: dict[str, str], known: str) -> str:
        if entry.value in table:
            return table[entry.value]
        hint = "" if entry.value in known.split() else did_you_mean(entry.value, table)
        raise self.fail(
            entry.line,
            f"{entry.key} {entry.value!r} is not supported{hint} (supported: {', '.join(table)})",
        )

    def boolean(self, section: _Section, key: str, default: bool, *, only: bool | None) -> bool:
        entry = section.entries.get(key)
        if entry is None:
            return default
        if entry.value not in ("true", "false"):
            raise self.fail(entry.line, f"{key}: expected 'true' or 'false', got {entry.value!r}")
        value = entry.value == "true"
        if only is not None and value != only:
            raise self.fail(
                entry.line,
                f"'{key}: {entry.value}' is not supported "
                f"(fuzzynav supports only '{key}: {str(only).lower()}')",
            )
        return value

    def name(self, line: int, name: str, what: str) -> str:
        if not name.isidentifier():
            raise self.fail(line, f"{what} name: expected an identifier, got {name!r}")
        if name in RESERVED:
            raise self.fail(line, f"{what} name {name!r} is a reserved word in rules")
        return name

    # -- pass 2: sections -> objects ---------------------------------------------------
    def head(self) -> tuple[dict[str, list[_Section]], _Section]:
        """The sections by kind, and the one ``Engine`` section (its name checked).

        Both readers start here: this one (the classic subset) and the complete
        language's (:mod:`fuzzynav.fuzzy.fll_full`, a subclass).
        """
        by_kind: dict[str, list[_Section]] = {kind: [] for kind in _KEYS}
        for section in self.sections:
            by_kind[section.kind].append(section)
        if not by_kind["Engine"]:
            raise self.fail(1, "missing 'Engine: NAME' (the first section)")
        if len(by_kind["Engine"]) > 1:
            raise self.fail(by_kind["Engine"][1].line, "a second 'Engine:' section; expected one")
        head = by_kind["Engine"][0]
        self.name(head.line, head.value, "Engine")
        return by_kind, head

    def variable_names(self, by_kind: dict[str, list[_Section]]) -> list[str]:
        """Input then output names; a name defined twice is an error at its second line."""
        sections = by_kind["InputVariable"] + by_kind["OutputVariable"]
        names = [s.value for s in sections]
        for section in sections:
            if names.count(section.value) > 1:
                raise self.fail(section.line, f"variable {section.value!r} is defined twice")
        return names

    def term(self, entry: _Entry) -> Term:
        parts = entry.value.split()
        if len(parts) < 2:
            raise self.fail(
                entry.line, f"expected 'term: NAME TYPE PARAMETERS', got {entry.value!r}"
            )
        name, kind, params = self.name(entry.line, parts[0], "term"), parts[1], parts[2:]
        if kind not in _TERMS:
            raise self.fail(
                entry.line,
                f"term type {kind!r} is not supported{did_you_mean(kind, _TERMS)}"
                f" (supported: {', '.join(sorted(_TERMS))})",
            )
        arity = _TERM_ARITY[kind]
        if len(params) != arity:
            raise self.fail(
                entry.line,
                f"term {name!r}: {kind} expects {arity} parameters, got "
                f"{len(params)} ({' '.join(params) or 'none'}); a height is not supported",
            )
        values = [self.number(entry, p, f"term {name!r}") for p in params]
        try:
            return _TERMS[kind](name, *values)
        except FuzzynavError as exc:
            raise self.fail(entry.line, str(exc)) from exc

    def range_bounds(self, section: _Section, name: str) -> tuple[_Entry, float, float]:
        """The ``range:`` entry of a variable and its two numbers (:meth:`range_number`)."""
        entry = section.entries.get("range")
        if entry is None:
            raise self.fail(section.line, f"{section.kind} {name!r}: missing 'range: LOW HIGH'")
        bounds = entry.value.split()
        if len(bounds) != 2:
            raise self.fail(entry.line, f"range: expected two numbers, got {entry.value!r}")
        low, high = (self.range_number(entry, b) for b in bounds)
        return entry, low, high

    def range_number(self, entry: _Entry, text: str) -> float:
        """One bound of a range (the classic subset: a finite number)."""
        return self.number(entry, text, "range")

    def common(self, section: _Section) -> dict[str, Any]:
        name = self.name(section.line, section.value, section.kind)
        self.boolean(section, "enabled", True, only=True)
        entry, low, high = self.range_bounds(section, name)
        if not low < high:
            kind = "empty" if low == high else "reversed"
            raise self.fail(
                entry.line, f"range of {name!r} is {kind}: expected LOW < HIGH, got {entry.value}"
            )
        if not section.terms:
            raise self.fail(section.line, f"{section.kind} {name!r}: expected at least one term")
        terms = tuple(self.term(t) for t in section.terms)
        return {"name": name, "universe": (low, high), "terms": terms}

    def input(self, section: _Section) -> InputVariable:
        kwargs = self.common(section)
        locked = self.boolean(section, "lock-range", False, only=None)
        if section.reject and locked:
            raise self.fail(section.line, f"{REJECT_MARKER!r} needs 'lock-range: false'")
        policy = "reject" if section.reject else "clip" if locked else "extend"
        variable: InputVariable = self._build(section, InputVariable, policy=policy, **kwargs)
        return variable

    def output(self, section: _Section) -> tuple[OutputVariable, str]:
        kwargs = self.common(section)
        self.boolean(section, "lock-previous", False, only=False)
        name, entries = kwargs["name"], section.entries
        for key in ("aggregation", "defuzzifier", "default"):
            if key not in entries:
                raise self.fail(section.line, f"OutputVariable {name!r}: missing '{key}:'")
        aggregation = self.choice(entries["aggregation"], AGGREGATIONS, _KNOWN_SNORMS)
        parts = entries["defuzzifier"].value.split()
        entry = _Entry(entries["defuzzifier"].line, "defuzzifier", parts[0] if parts else "")
        defuzzifier = self.choice(entry, DEFUZZIFIERS, "WeightedAverage WeightedSum")
        resolution = _FUZZYLITE_RESOLUTION
        if len(parts) > 2 or (len(parts) == 2 and not _INTEGER.fullmatch(parts[1])):
            raise self.fail(
                entry.line,
                f"defuzzifier: expected 'NAME [RESOLUTION]', got {entries['defuzzifier'].value!r}",
            )
        if len(parts) == 2:
            resolution = int(parts[1])
        default = self.number(entries["default"], entries["default"].value, "default")
        low, high = kwargs["universe"]
        if self.boolean(section, "lock-range", False, only=None) and not low <= default <= high:
            raise self.fail(
                entries["lock-range"].line,
                f"'lock-range: true' clips the default "
                f"{default!r} to the range; fuzzynav supports it only with a default inside",
            )
        variable: OutputVariable = self._build(
            section, OutputVariable, default=default, defuzzifier=defuzzifier,
            resolution=resolution, **kwargs,
        )  # fmt: skip
        return variable, aggregation

    def _build(self, section: _Section, cls: Any, **kwargs: Any) -> Any:
        try:
            return cls(**kwargs)
        except FuzzynavError as exc:
            raise self.fail(section.line, str(exc)) from exc

    def rule_blocks(self, blocks: list[_Section]) -> tuple[dict[str, Any], list[_Entry]]:
        operators: dict[str, Any] = {}
        first: _Section | None = None
        rules: list[_Entry] = []
        for block in blocks:
            self.boolean(block, "enabled", True, only=True)
            found = {"conjunction": "min", "disjunction": "max", "implication": "min"}
            for key, table, known in (
                ("conjunction", TNORMS, _KNOWN_TNORMS),
                ("disjunction", SNORMS, _KNOWN_SNORMS),
                ("implication", TNORMS, _KNOWN_TNORMS),
                ("activation", {"General": "general"}, _KNOWN_ACTIVATIONS),
            ):
                if key in block.entries:
                    found[key] = self.choice(block.entries[key], table, known)
            found.pop("activation", None)
            if first is not None and found != operators:
                raise self.fail(
                    block.line,
                    f"RuleBlock {block.value!r} uses operators {found} but "
                    f"RuleBlock {first.value!r} (line {first.line}) uses {operators}; fuzzynav "
                    "supports several rule blocks only with the same operators",
                )
            first, operators = first or block, found
            rules.extend(block.rules)
        return operators, rules

    def rule(
        self, entry: _Entry, index: int, inputs: dict[str, InputVariable],
        outputs: dict[str, OutputVariable],
    ) -> Rule:  # fmt: skip
        try:
            rule = parse_rule(entry.value, index=index)
        except RuleSyntaxError as exc:
            raise self.fail(entry.line, str(exc)) from exc
        for prop in _propositions(rule.antecedent):
            if prop.variable not in inputs:
                why = (
                    "is an output (fuzzynav allows only inputs in an antecedent)"
                    if prop.variable in outputs
                    else f"is not an input variable{did_you_mean(prop.variable, inputs)}"
                    f" (inputs: {', '.join(inputs)})"
                )
                raise self.fail(entry.line, f"rule {index}: {prop.variable!r} {why}")
            self.known_term(entry, index, inputs[prop.variable], prop.term)
        for assignment in rule.consequent:
            if assignment.variable not in outputs:
                raise self.fail(
                    entry.line,
                    f"rule {index}: {assignment.variable!r} is not an output "
                    f"variable{did_you_mean(assignment.variable, outputs)}"
                    f" (outputs: {', '.join(outputs)})",
                )
            self.known_term(entry, index, outputs[assignment.variable], assignment.term)
        return rule

    def known_term(self, entry: _Entry, index: int, variable: Any, term: str) -> None:
        if term not in variable.term_names:
            raise self.fail(
                entry.line,
                f"rule {index}: variable {variable.name!r} has no term {term!r}"
                f"{did_you_mean(term, variable.term_names)}"
                f" (terms: {', '.join(variable.term_names)})",
            )

    def engine(self) -> Engine:
        # Imported here: engine.py delegates Engine.from_fll to this module.
        from fuzzynav.fuzzy.engine import Engine  # noqa: PLC0415

        by_kind, head = self.head()
        inputs = {v.name: v for v in map(self.input, by_kind["InputVariable"])}
        built = [self.output(s) for s in by_kind["OutputVariable"]]
        outputs = {v.name: v for v, _ in built}
        aggregations = {agg for _, agg in built}
        if len(aggregations) > 1:
            line = by_kind["OutputVariable"][1].line
            raise self.fail(line, "outputs use different aggregations; fuzzynav needs one for all")
        self.variable_names(by_kind)
        operators, rule_entries = self.rule_blocks(by_kind["RuleBlock"])
        rules = [self.rule(e, i, inputs, outputs) for i, e in enumerate(rule_entries, start=1)]
        description = head.entries["description"].value if "description" in head.entries else ""
        aggregation: Any = aggregations.pop() if aggregations else "max"
        try:
            return Engine(
                head.value, list(inputs.values()), list(outputs.values()), rules,
                aggregation=aggregation,
                description=description, **operators,
            )  # fmt: skip
        except FuzzynavError as exc:
            raise self.fail(head.line, str(exc)) from exc


_KNOWN_TNORMS = "BoundedDifference DrasticProduct EinsteinProduct HamacherProduct NilpotentMinimum"
_KNOWN_SNORMS = (
    "AlgebraicSum BoundedSum DrasticSum EinsteinSum HamacherSum NilpotentMaximum NormalizedSum "
    "UnboundedSum Maximum"
)
_KNOWN_ACTIVATIONS = "First Last Highest Lowest Proportional Threshold"


def _propositions(node: Antecedent) -> list[Proposition]:
    if isinstance(node, Proposition):
        return [node]
    if isinstance(node, Not):
        return _propositions(node.operand)
    assert isinstance(node, Binary)  # the union is closed: not user input
    return _propositions(node.left) + _propositions(node.right)


def read_engine(text: str, source: str) -> Engine:
    """Build an engine from FLL text (see :func:`fuzzynav.fuzzy.fll.engine_from_fll`)."""
    return _Reader(text, source).engine()
