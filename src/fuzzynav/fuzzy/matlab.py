"""MATLAB / Octave ``.fis`` files: reader and writer (see ``docs/fis.md``).

The reader accepts the MATLAB dialect (``%`` comments), the Octave dialect (``#`` and
``##`` comments, hedges in the fractional part of a rule's index, quoted names such as
``'Food-Quality'``) and fuzzylite's own FIS export (its extra method and MF names). A
``.fis`` becomes FLL text of the complete language and then an engine, so everything the
engine does applies; ``to_fis`` writes it back (``from_fis(to_fis(e)) == e``) or says which
feature FIS cannot express.

Mapping (MATLAB parameter order -> fuzzylite's)::

    trimf [a b c]          Triangle a b c          gaussmf [sigma c]     Gaussian c sigma
    trapmf [a b c d]       Trapezoid a b c d
    gauss2mf [s1 c1 s2 c2] GaussianProduct c1 s1 c2 s2
    gbellmf [a b c]        Bell c a b              sigmf [a c]           Sigmoid c a
    dsigmf [a1 c1 a2 c2]   SigmoidDifference c1 a1 a2 c2
    psigmf [a1 c1 a2 c2]   SigmoidProduct c1 a1 a2 c2
    smf [a b]  SShape a b  zmf [a b]  ZShape a b   pimf [a b c d]  PiShape a b c d
    constant [c]  Constant c                       linear [c1 .. cn k]   Linear c1 .. cn k

and fuzzylite's own names with fuzzylite's order: ``rampmf rectmf spikemf cosinemf
concavemf binarymf arcmf semiellipsemf discretemf``. Rule indices: ``k`` the k-th MF,
``0`` absent, ``-k`` NOT; the fractional part (Octave) a hedge: ``.05`` somewhat, ``.2``
very, ``.3`` extremely, ``.4`` very very, ``.01`` seldom. Connection ``1`` AND, ``2`` OR.
"""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

from fuzzynav.errors import FLLError

if TYPE_CHECKING:
    from fuzzynav.fuzzy.engine import Engine
    from fuzzynav.fuzzy.general import FllSystem
    from fuzzynav.fuzzy.variables import Variable

__all__ = ["FISError", "engine_from_fis", "engine_to_fis"]


class FISError(FLLError):
    """A ``.fis`` text is malformed or uses what the reader does not know."""


# MATLAB name -> (fuzzylite name, permutation of the parameters into fuzzylite's order)
_MF: dict[str, tuple[str, tuple[int, ...] | None]] = {
    "trimf": ("Triangle", (0, 1, 2)),
    "trapmf": ("Trapezoid", (0, 1, 2, 3)),
    "gaussmf": ("Gaussian", (1, 0)),
    "gauss2mf": ("GaussianProduct", (1, 0, 3, 2)),
    "gbellmf": ("Bell", (2, 0, 1)),
    "sigmf": ("Sigmoid", (1, 0)),
    "dsigmf": ("SigmoidDifference", (1, 0, 2, 3)),
    "psigmf": ("SigmoidProduct", (1, 0, 2, 3)),
    "smf": ("SShape", (0, 1)),
    "zmf": ("ZShape", (0, 1)),
    "pimf": ("PiShape", (0, 1, 2, 3)),
    "constant": ("Constant", (0,)),
    "linear": ("Linear", None),
    "rampmf": ("Ramp", None),
    "rectmf": ("Rectangle", None),
    "spikemf": ("Spike", None),
    "cosinemf": ("Cosine", None),
    "concavemf": ("Concave", None),
    "binarymf": ("Binary", None),
    "arcmf": ("Arc", None),
    "semiellipsemf": ("SemiEllipse", None),
    "discretemf": ("Discrete", None),
    "function": ("Function", None),  # fuzzylite's FIS: an expression, not numbers
}
_FLL_TO_MF = {fll: (mf, perm) for mf, (fll, perm) in _MF.items()}
_TNORM = {
    "min": "Minimum", "prod": "AlgebraicProduct", "bounded_difference": "BoundedDifference",
    "drastic_product": "DrasticProduct", "einstein_product": "EinsteinProduct",
    "hamacher_product": "HamacherProduct", "nilpotent_minimum": "NilpotentMinimum",
}  # fmt: skip
_SNORM = {
    "max": "Maximum", "probor": "AlgebraicSum", "sum": "UnboundedSum",
    "bounded_sum": "BoundedSum", "drastic_sum": "DrasticSum", "einstein_sum": "EinsteinSum",
    "hamacher_sum": "HamacherSum", "nilpotent_maximum": "NilpotentMaximum",
    "normalized_sum": "NormalizedSum",
}  # fmt: skip
_DEFUZZ = {
    "centroid": "Centroid", "bisector": "Bisector", "mom": "MeanOfMaximum",
    "som": "SmallestOfMaximum", "lom": "LargestOfMaximum", "wtaver": "WeightedAverage",
    "wtsum": "WeightedSum",
}  # fmt: skip
_HEDGE_OF_FRACTION = {1: ("seldom",), 5: ("somewhat",), 20: ("very",), 30: ("extremely",),
                      40: ("very", "very"), 99: ("any",)}  # fmt: skip
_FRACTION_OF_HEDGES = {v: k for k, v in _HEDGE_OF_FRACTION.items()}
_SECTION = re.compile(r"\[(System|Input\d+|Output\d+|Rules)\]$")
_KEYVAL = re.compile(r"([A-Za-z]\w*)\s*=\s*(.*)$")
_MF_LINE = re.compile(r"'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]$")


def _identifier(name: str) -> str:
    ident = re.sub(r"\W", "_", name)
    if not ident or ident[0].isdigit():
        ident = "_" + ident
    return ident


class _Reader:
    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.sections: list[tuple[str, int, dict[str, tuple[int, str]], list[tuple[int, str]]]] = []
        for number, raw in enumerate(text.splitlines(), start=1):
            line = raw.split("%", 1)[0]
            if line.lstrip().startswith("#"):
                continue
            line = line.strip()
            if not line:
                continue
            m = _SECTION.match(line)
            if m:
                self.sections.append((m.group(1), number, {}, []))
                continue
            if not self.sections:
                raise self.fail(number, 1, f"expected a section such as [System], got {line!r}")
            kind, _, keys, rules = self.sections[-1]
            if kind == "Rules":
                rules.append((number, line))
                continue
            kv = _KEYVAL.match(line)
            if not kv:
                raise self.fail(number, 1, f"expected 'Key=Value' in [{kind}], got {line!r}")
            if kv.group(1) in keys:
                raise self.fail(
                    number,
                    1,
                    f"{kv.group(1)}= given twice in [{kind}] (first on line "
                    f"{keys[kv.group(1)][0]})",
                )
            keys[kv.group(1)] = (number, kv.group(2).strip())

    def fail(self, line: int, column: int, message: str) -> FISError:
        return FISError(f"{self.source}:{line}:{column}: {message}")

    def string(
        self, keys: dict[str, tuple[int, str]], key: str, line: int, default: str | None = None
    ) -> str:
        if key not in keys:
            if default is not None:
                return default
            raise self.fail(line, 1, f"missing {key}=...")
        number, value = keys[key]
        if len(value) >= 2 and value[0] == value[-1] == "'":
            return value[1:-1]
        raise self.fail(number, 1, f"{key}: expected a quoted string, got {value!r}")

    def numbers(self, number: int, text: str, what: str) -> list[float]:
        try:
            return [float(v) for v in text.replace(",", " ").split()]
        except ValueError:
            raise self.fail(number, 1, f"{what}: expected numbers, got {text!r}") from None

    def to_fll(self) -> tuple[str, bool]:
        by = {kind: (line, keys, rules) for kind, line, keys, rules in self.sections}
        if "System" not in by:
            raise self.fail(1, 1, "missing the [System] section")
        line, system, _ = by["System"]
        name = _identifier(self.string(system, "Name", line))
        kind = self.string(system, "Type", line, "mamdani").lower()
        if kind not in ("mamdani", "sugeno", "tsukamoto", "hybrid"):  # the last two: fuzzylite
            raise self.fail(
                system["Type"][0],
                1,
                f"Type: expected 'mamdani', 'sugeno', 'tsukamoto' or 'hybrid', got {kind!r}",
            )
        if kind == "hybrid":
            raise self.fail(
                system["Type"][0],
                1,
                "Type='hybrid': a FIS file has one DefuzzMethod for every output, so it cannot "
                "express a hybrid engine's per-output defuzzifiers (fuzzylite's own importer "
                "applies DefuzzMethod to all outputs); read the engine's .fll instead",
            )

        def method(key: str, table: dict[str, str], default: str) -> str:
            value = self.string(system, key, line, default)
            if value == "":  # fuzzylite's export of 'none'
                return "none"
            if value not in table:
                n = system[key][0] if key in system else line
                raise self.fail(
                    n, 1, f"{key}: unknown method {value!r} (known: {', '.join(table)})"
                )
            return table[value]

        conj = method("AndMethod", _TNORM, "min")
        disj = method("OrMethod", _SNORM, "max")
        imp = method("ImpMethod", _TNORM, "min" if kind == "mamdani" else "prod")
        agg = method("AggMethod", _SNORM, "max" if kind == "mamdani" else "sum")
        defuzz = method("DefuzzMethod", _DEFUZZ, "centroid" if kind == "mamdani" else "wtaver")
        lines = [f"Engine: {name}", "# fuzzynav: full-language"]
        variables: list[tuple[str, list[str]]] = []  # (identifier, term identifiers)
        inputs = sorted((k for k in by if k.startswith("Input")), key=lambda k: int(k[5:]))
        outputs = sorted((k for k in by if k.startswith("Output")), key=lambda k: int(k[6:]))
        n_inputs = len(inputs)
        renamed = False
        for section in inputs + outputs:
            sline, keys, _ = by[section]
            original = self.string(keys, "Name", sline)
            ident = _identifier(original)
            renamed |= ident != original
            rng = (
                self.numbers(keys["Range"][0], keys["Range"][1].strip("[]"), "Range")
                if "Range" in keys
                else None
            )
            if rng is None or len(rng) != 2:
                raise self.fail(sline, 1, f"[{section}]: expected Range=[LOW HIGH]")
            is_input = section.startswith("Input")
            lines.append(f"{'InputVariable' if is_input else 'OutputVariable'}: {ident}")
            lines += ["  enabled: true", f"  range: {rng[0]!r} {rng[1]!r}"]
            if is_input:
                lines.append("  lock-range: false")
            else:
                defuzz_line = defuzz + (
                    " TakagiSugeno" if kind == "sugeno" and defuzz.startswith("Weighted") else ""
                )
                lines += ["  lock-range: false", f"  aggregation: {agg}",
                          f"  defuzzifier: {defuzz_line}",
                          "  default: nan", "  lock-previous: false"]  # fmt: skip
            count = int(float(keys.get("NumMFs", (0, "0"))[1]))
            terms = []
            for k in range(1, count + 1):
                key = f"MF{k}"
                if key not in keys:
                    raise self.fail(sline, 1, f"[{section}]: missing {key}= (NumMFs={count})")
                number, value = keys[key]
                m = _MF_LINE.match(value)
                if not m:
                    raise self.fail(
                        number, 1, f"{key}: expected 'NAME':'TYPE',[PARAMETERS], got {value!r}"
                    )
                tname, mf = _identifier(m.group(1)), m.group(2)
                renamed |= tname != m.group(1)
                if mf == "function":  # fuzzylite's FIS: the expression between the brackets
                    expression = m.group(3).strip()
                    if not expression or "\n" in expression:
                        raise self.fail(number, 1, f"{key}: expected an expression in [...]")
                    terms.append(tname)
                    lines.append(f"  term: {tname} Function {expression}")
                    continue
                params = self.numbers(number, m.group(3), key)
                if mf not in _MF:
                    raise self.fail(
                        number,
                        value.find(mf) + len(key) + 2,
                        f"unknown membership function {mf!r} (known: {', '.join(_MF)})",
                    )
                fll, perm = _MF[mf]
                height = ""
                if perm is not None and len(params) > len(perm) and not any(params[len(perm) :]):
                    # MATLAB's old files pad every MF to the longest parameter list with
                    # zeros (gaussmf [0.2 0.5 0 0]); fuzzylite's own conversions of them drop
                    # the padding too (a height of 0 would make the term identically 0)
                    del params[len(perm) :]
                elif (
                    fll == "Linear"
                    and len(params) > n_inputs + 1
                    and not any(params[n_inputs + 1 :])
                ):
                    del params[n_inputs + 1 :]
                if perm is not None and fll != "Constant" and len(params) == len(perm) + 1:
                    height = f" {params.pop()!r}"  # fuzzylite's export: a trailing height
                if perm is not None:
                    if len(params) != len(perm):
                        raise self.fail(
                            number,
                            1,
                            f"{key}: {mf} expects {len(perm)} parameters, got {len(params)}",
                        )
                    params = [params[i] for i in perm]
                elif fll == "Linear" and len(params) not in (n_inputs, n_inputs + 1):
                    raise self.fail(
                        number,
                        1,
                        f"{key}: linear expects {n_inputs + 1} parameters, got {len(params)}",
                    )
                terms.append(tname)
                lines.append(f"  term: {tname} {fll} {' '.join(repr(p) for p in params)}{height}")
            variables.append((ident, terms))
        lines += ["RuleBlock: rules", "  enabled: true", f"  conjunction: {conj}",
                  f"  disjunction: {disj}", f"  implication: {imp}",
                  "  activation: General"]  # fmt: skip
        rules = by.get("Rules", (0, {}, []))[2]
        for number, text in rules:
            lines.append(f"  rule: {self.rule(number, text, variables, n_inputs)}")
        return "\n".join(lines) + "\n", renamed

    def rule(
        self, number: int, text: str, variables: list[tuple[str, list[str]]], n_inputs: int
    ) -> str:
        m = re.fullmatch(r"([^,]*),([^(]*)\(([^)]*)\)\s*:\s*(\S+)", text)
        if not m:
            raise self.fail(
                number, 1, f"expected 'IN1 IN2 ..., OUT1 ... (WEIGHT) : 1|2', got {text!r}"
            )
        ins = self.numbers(number, m.group(1), "rule inputs")
        outs = self.numbers(number, m.group(2), "rule outputs")
        if len(ins) != n_inputs or len(outs) != len(variables) - n_inputs:
            raise self.fail(
                number,
                1,
                f"rule: expected {n_inputs} input and {len(variables) - n_inputs} output "
                f"indices, got {len(ins)} and {len(outs)}",
            )
        weight = self.numbers(number, m.group(3), "rule weight")
        connection = m.group(4)
        if connection not in ("1", "2") or len(weight) != 1:
            raise self.fail(
                number,
                text.rfind(":") + 2,
                f"rule: expected '(WEIGHT) : 1' (and) or ': 2' (or), got {text!r}",
            )

        def props(indices: list[float], offset: int) -> list[str]:
            out = []
            for j, value in enumerate(indices):
                if value == 0:
                    continue
                name, terms = variables[offset + j]
                whole = int(abs(value))
                fraction = round((abs(value) - whole) * 100)
                if fraction == 99 and whole == 0:  # fuzzylite's 0.99: 'any', no term
                    out.append(f"{name} is {'not ' if value < 0 else ''}any")
                    continue
                if not 1 <= whole <= len(terms) or (
                    fraction and fraction not in _HEDGE_OF_FRACTION
                ):
                    raise self.fail(
                        number,
                        1,
                        f"rule: index {value!r} of {name!r} does not name one of its "
                        f"{len(terms)} MFs",
                    )
                hedges = (("not",) if value < 0 else ()) + _HEDGE_OF_FRACTION.get(fraction, ())
                out.append(f"{name} is {' '.join((*hedges, terms[whole - 1]))}")
            return out

        antecedent = props(ins, 0)
        consequent = props(outs, n_inputs)
        if not antecedent and consequent:
            raise self.fail(
                number,
                1,
                "rule: no input index: fuzzylite's FIS export of a rule whose antecedent names "
                "output variables (chaining), which FIS cannot express (fuzzylite's importer "
                "drops the rule); read the engine's .fll instead",
            )
        if not antecedent or not consequent:
            raise self.fail(number, 1, "rule: expected at least one input and one output index")
        joined = (" and " if connection == "1" else " or ").join(antecedent)
        rule = f"if {joined} then {' and '.join(consequent)}"
        return rule if weight[0] == 1.0 else f"{rule} with {weight[0]!r}"


def engine_from_fis(text: str, *, source: str = "<string>") -> Engine:
    """An engine from ``.fis`` text; errors are ``source:line:column: ...``."""
    from fuzzynav.fuzzy.fll import engine_from_fll  # noqa: PLC0415

    fll, _ = _Reader(text, source).to_fll()
    try:
        return engine_from_fll(fll, source=source, allow_no_rules=True)
    except FLLError as exc:
        raise FISError(f"{source}: {str(exc).split(': ', 1)[-1]}") from None


def fis_to_fll(text: str, *, source: str = "<string>") -> str:
    """The FLL text a ``.fis`` text becomes."""
    return _Reader(text, source).to_fll()[0]


def _system(engine: Engine) -> FllSystem:
    if engine.system is not None:
        return engine.system
    from fuzzynav.fuzzy.fll_full import FULL_MARKER, read_system  # noqa: PLC0415

    text = engine.to_fll().replace("\n", f"\n{FULL_MARKER}\n", 1)
    return read_system(text, engine.name)


def _fmt(value: float) -> str:
    return repr(int(value)) if value == int(value) else repr(value)


def engine_to_fis(engine: Engine) -> str:
    """``engine`` as MATLAB ``.fis`` text; a :class:`FISError` names what FIS cannot express."""
    from fuzzynav.fuzzy.general import INTEGRAL, MONOTONIC, FllTerm, Prop  # noqa: PLC0415

    system = _system(engine)

    def refuse(what: str) -> FISError:
        return FISError(f"{engine.name}: FIS cannot express {what}")

    blocks = list(system.blocks)
    if len(blocks) != 1:
        raise refuse(f"{len(blocks)} rule blocks (FIS has one)")
    block = blocks[0]
    if not block.enabled or block.activation != "General":
        raise refuse(f"a disabled block or activation {block.activation!r}")
    outs = system.outputs
    aggs = {o.aggregation for o in outs}
    defuzz = {(o.defuzzifier, o.weighted_type) for o in outs}
    if len(aggs) != 1 or len(defuzz) != 1:
        raise refuse("outputs with different aggregations or defuzzifiers")
    inv = {v: k for k, v in _TNORM.items()}
    sinv = {v: k for k, v in _SNORM.items()}
    dinv = {v: k for k, v in _DEFUZZ.items()}
    defuzzifier, weighted = defuzz.pop()
    kind = "mamdani" if defuzzifier in INTEGRAL else "sugeno"
    if weighted == "Tsukamoto":
        raise refuse("Tsukamoto outputs")
    if (
        kind == "sugeno"
        and weighted in (None, "", "Automatic")
        and all(t.fll_name in MONOTONIC for o in outs for t in o.terms)
    ):
        kind = "tsukamoto"  # fuzzylite's type; read back as the same automatic defuzzifier
    for iv in system.inputs:
        if not iv.enabled:
            raise refuse(f"the disabled input {iv.name!r}")
    for o in outs:
        if not o.enabled or o.lock_range or o.lock_previous or not math.isnan(o.default):
            raise refuse(
                f"output {o.name!r}: enabled, lock-range, lock-previous or a default "
                f"({o.default!r}; MATLAB gives the middle of the range when no rule fires)"
            )
    agg = aggs.pop()
    lines = ["[System]", f"Name='{system.name}'", f"Type='{kind}'", "Version=2.0",
             f"NumInputs={len(system.inputs)}", f"NumOutputs={len(outs)}",
             f"NumRules={len(block.rules)}",
             # none (no operator) is '', as fuzzylite's export writes it
             f"AndMethod='{inv[block.conjunction] if block.conjunction else ''}'",
             f"OrMethod='{sinv[block.disjunction] if block.disjunction else ''}'",
             f"ImpMethod='{inv[block.implication] if block.implication else ''}'",
             f"AggMethod='{sinv[agg] if agg else ''}'",
             f"DefuzzMethod='{dinv[defuzzifier]}'"]  # fmt: skip
    groups: tuple[tuple[str, tuple[Variable, ...]], ...] = (
        ("Input", system.inputs),
        ("Output", outs),
    )
    for label, group in groups:
        for i, v in enumerate(group, start=1):
            lines += [
                "",
                f"[{label}{i}]",
                f"Name='{v.name}'",
                f"Range=[{v.universe[0]!r} {v.universe[1]!r}]",
                f"NumMFs={len(v.terms)}",
            ]
            for k, t in enumerate(v.terms, start=1):
                fll = t.fll_name
                if fll not in _FLL_TO_MF or (isinstance(t, FllTerm) and t.height != 1.0):
                    raise refuse(
                        f"term {t.name!r} ({fll}{', with a height' if fll in _FLL_TO_MF else ''})"
                    )
                mf, perm = _FLL_TO_MF[fll]
                if fll == "Function":
                    text = getattr(t, "expression_text", "")
                    lines.append(f"MF{k}='{t.name}':'function',[{text}]")
                    continue
                params = list(t.parameters)
                if perm is not None:
                    out = [0.0] * len(perm)
                    for j, src in enumerate(perm):
                        out[src] = params[j]
                    params = out
                lines.append(f"MF{k}='{t.name}':'{mf}',[{' '.join(repr(p) for p in params)}]")
    lines += ["", "[Rules]"]
    names = [v.name for v in (*system.inputs, *outs)]
    for rule in block.rules:
        ops = {o for o in rule.antecedent if isinstance(o, str)}
        if len(ops) > 1 or any(
            isinstance(p, Prop) and p.variable not in names[: len(system.inputs)]
            for p in rule.antecedent
        ):
            raise refuse(f"rule {rule.text!r} (FIS rules are one 'and' or 'or' over inputs)")
        index = [0.0] * len(names)
        for p in (*[q for q in rule.antecedent if isinstance(q, Prop)], *rule.consequent):
            hedges = p.hedges
            sign = -1.0 if hedges[:1] == ("not",) else 1.0
            hedges = hedges[1:] if sign < 0 else hedges
            if (
                (p.term is None) != (hedges == ("any",))
                or (hedges and hedges not in _FRACTION_OF_HEDGES)
                or index[names.index(p.variable)] != 0
            ):
                raise refuse(f"rule {rule.text!r} (hedges or a variable named twice)")
            terms = [t.name for t in (*system.inputs, *outs)[names.index(p.variable)].terms]
            whole = 0 if p.term is None else terms.index(p.term) + 1
            index[names.index(p.variable)] = sign * (
                whole + _FRACTION_OF_HEDGES.get(hedges, 0) / 100
            )
        n = len(system.inputs)
        conn = "2" if ops == {"or"} else "1"
        lines.append(
            f"{' '.join(_fmt(v) for v in index[:n])}, {' '.join(_fmt(v) for v in index[n:])} "
            f"({rule.weight!r}) : {conn}"
        )
    return "\n".join(lines) + "\n"


def evaluate_sampled(engine: Engine, values: dict[str, float], samples: int) -> dict[str, float]:
    """``evalfis``'s answer: integral outputs from the set sampled at ``samples`` points.

    The centroid is ``sum(x f(x)) / sum(f(x))`` over ``linspace(low, high, samples)``
    (MATLAB's ``NumSamplePoints``, 101 by default) and the middle of the range where no
    rule fires; the other integral defuzzifiers follow MATLAB's ``defuzz`` on the samples
    (bisector: the first sample where the running sum reaches half; mom, som, lom: the
    mean, the smallest and the largest in magnitude of the maximising samples); weighted
    (Sugeno) outputs are exact, as in MATLAB.
    """
    import numpy as np  # noqa: PLC0415

    from fuzzynav.fuzzy.general import INTEGRAL, Evaluator, _Context  # noqa: PLC0415

    if samples < 2:
        raise FISError(f"--samples: expected at least 2 points, got {samples}")
    system = _system(engine)
    exact = engine.evaluate_scalar(values)
    evaluator = Evaluator(system)
    xs = [np.array([float(values[v.name])]) for v in system.inputs]
    ctx = _Context(evaluator, xs, 1)
    with np.errstate(all="ignore"):  # as Evaluator.evaluate holds it for the terms
        for block in system.blocks:
            if block.enabled:
                evaluator._block(block, ctx)
    out: dict[str, float] = {}
    for o, output in enumerate(system.outputs):
        if output.defuzzifier not in INTEGRAL:
            out[output.name] = exact[output.name]
            continue
        low, high = output.universe
        X = np.linspace(low, high, samples)
        F = evaluator._aggregate(o, ctx, X)[0]
        if not F.any():
            out[output.name] = 0.5 * (low + high)
        elif output.defuzzifier == "Centroid":
            out[output.name] = float((X * F).sum() / F.sum())
        elif output.defuzzifier == "Bisector":  # the first sample reaching half the sum
            k = int(np.argmax(np.cumsum(F) >= 0.5 * F.sum()))
            out[output.name] = float(X[max(k, 1)])
        else:  # mean / smallest / largest (in magnitude, as MATLAB) of the maximising samples
            top = X[F.max() == F]
            if output.defuzzifier == "MeanOfMaximum":
                out[output.name] = float(top.mean())
            elif output.defuzzifier == "SmallestOfMaximum":
                out[output.name] = float(top[np.argmin(np.abs(top))])
            else:
                out[output.name] = float(top[np.argmax(np.abs(top))])
    return out
