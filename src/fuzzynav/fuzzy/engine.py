"""The Mamdani inference engine: validated once, immutable, vectorised, exact.

For outputs ``o`` and inputs ``x`` (each clipped to its universe by default):

    strength_r = antecedent_r(mu(x))                (and/or/not: see ``fuzzynav.fuzzy.inference``)
    a_r        = weight_r * strength_r
    f_o(y)     = AGG_{r -> o is T} IMP(a_r, mu_T(y))  (IMP min | product, AGG max | sum)
    o          = defuzzify(f_o) over the universe of o, or default_o if f_o = 0

Defuzzification is exact (closed form, no resolution) when every term of the output is a
Triangle or Trapezoid; otherwise numerical (see ``fuzzynav.fuzzy.defuzz`` for the
equations and the measured error).

Input values: NaN is always an :class:`~fuzzynav.errors.InputValueError` naming the
variable. Policy ``clip`` (default) clips to the universe, so ``±inf`` become the universe's
ends (an infinitely far goal is "Far"); ``reject`` refuses any value outside the universe,
inf included; ``extend`` evaluates the terms at the value as it is and refuses ``±inf``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Literal, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynav import kernels
from fuzzynav.errors import InputValueError, UnknownNameError, did_you_mean
from fuzzynav.fuzzy.general import FllSystem, GeneralInference
from fuzzynav.fuzzy.inference import Inference, check_rule
from fuzzynav.fuzzy.rules import Rule
from fuzzynav.fuzzy.variables import InputVariable, OutputVariable, Variable

__all__ = ["Engine", "evaluate_flat"]

Conjunction = Literal["min", "product"]
Disjunction = Literal["max", "probsum"]
Implication = Literal["min", "product"]
Aggregation = Literal["max", "sum"]

CHUNK_ROWS = 8192
"""Rows per inner batch: temporaries stay ~1 MB each (cache-friendly), and a call of any
size needs memory only for its inputs and outputs plus one chunk."""

_OPERATORS: dict[str, tuple[str, ...]] = {
    "conjunction": ("min", "product"),
    "disjunction": ("max", "probsum"),
    "implication": ("min", "product"),
    "aggregation": ("max", "sum"),
}
_SCALARS = (float, int, np.floating, np.integer)
V = TypeVar("V", bound=Variable)


def _find(kind: str, name: str, variables: Sequence[V]) -> V:
    for v in variables:
        if v.name == name:
            return v
    names = [v.name for v in variables]
    raise UnknownNameError(
        f"engine: no {kind} variable {name!r}{did_you_mean(name, names)}"
        f" ({kind}s: {', '.join(names)})"
    )


class Engine:
    """A Mamdani fuzzy inference system (immutable; equal when its definition is equal).

    Args:
        name: an identifier.
        inputs: input variables (names unique among all variables).
        outputs: output variables.
        rules: rules as text (parsed by ``fuzzynav.fuzzy.parser.parse_rule``) or
            :class:`Rule` objects; every variable and term they name must exist, the
            antecedent may name only inputs and the consequent only outputs, and weights
            are finite numbers in [0, 1].
        conjunction: ``and`` operator, ``min`` or ``product``.
        disjunction: ``or`` operator, ``max`` or ``probsum`` (``a + b - a b``).
        implication: ``min`` (clip) or ``product`` (scale).
        aggregation: ``max`` or ``sum`` (unbounded sum).
        description: free text.

    Raises:
        InputValueError: a bad operator, weight, duplicate name or variable type.
        UnknownNameError: a rule names a missing variable or term (with "did you mean").
        RuleSyntaxError: a rule's text does not parse.
    """

    __slots__ = (
        "_aggregation",
        "_conjunction",
        "_description",
        "_disjunction",
        "_implication",
        "_inference",
        "_input_names",
        "_inputs",
        "_name",
        "_output_names",
        "_outputs",
        "_rules",
        "_system",
    )
    _name: str
    _description: str
    _inputs: tuple[InputVariable, ...]
    _outputs: tuple[OutputVariable, ...]
    _rules: tuple[Rule, ...]
    _conjunction: Conjunction
    _disjunction: Disjunction
    _implication: Implication
    _aggregation: Aggregation
    _input_names: tuple[str, ...]
    _output_names: tuple[str, ...]
    _inference: Inference | GeneralInference
    _system: FllSystem | None

    def __init__(
        self,
        name: str,
        inputs: Sequence[InputVariable],
        outputs: Sequence[OutputVariable],
        rules: Sequence[str | Rule],
        *,
        conjunction: Conjunction = "min",
        disjunction: Disjunction = "max",
        implication: Implication = "min",
        aggregation: Aggregation = "max",
        description: str = "",
    ) -> None:
        if not isinstance(name, str) or not name.isidentifier():
            raise InputValueError(f"engine: name must be an identifier, got {name!r}")
        ins, outs = tuple(inputs), tuple(outputs)
        for kind, group, cls in (("input", ins, InputVariable), ("output", outs, OutputVariable)):
            if not group:
                raise InputValueError(f"engine {name!r}: expected at least one {kind} variable")
            for v in group:
                if not isinstance(v, cls):
                    raise InputValueError(
                        f"engine {name!r}: expected {cls.__name__} among the {kind}s, "
                        f"got {type(v).__name__} {v!r}"
                    )
        seen: set[str] = set()
        for v in ins + outs:
            if v.name in seen:
                raise InputValueError(f"engine {name!r}: variable {v.name!r} is defined twice")
            seen.add(v.name)
        operators = {
            "conjunction": conjunction,
            "disjunction": disjunction,
            "implication": implication,
            "aggregation": aggregation,
        }
        for kind, value in operators.items():
            allowed = _OPERATORS[kind]
            if value not in allowed:
                raise InputValueError(
                    f"engine {name!r}: unknown {kind} {value!r}"
                    f"{did_you_mean(str(value), allowed)} (expected one of {', '.join(allowed)})"
                )
        parsed = tuple(check_rule(i, r, ins, outs) for i, r in enumerate(rules, start=1))
        sets = object.__setattr__
        sets(self, "_system", None)
        sets(self, "_name", name)
        sets(self, "_description", str(description))
        sets(self, "_inputs", ins)
        sets(self, "_outputs", outs)
        sets(self, "_rules", parsed)
        sets(self, "_conjunction", conjunction)
        sets(self, "_disjunction", disjunction)
        sets(self, "_implication", implication)
        sets(self, "_aggregation", aggregation)
        sets(self, "_input_names", tuple(v.name for v in ins))
        sets(self, "_output_names", tuple(v.name for v in outs))
        sets(
            self,
            "_inference",
            Inference(
                ins,
                outs,
                parsed,
                conjunction=conjunction,
                disjunction=disjunction,
                implication=implication,
                aggregation=aggregation,
            ),
        )

    @classmethod
    def from_system(cls, system: FllSystem) -> Engine:
        """An engine for a complete fuzzylite system (see ``fuzzynav.fuzzy.general``).

        Every feature of the fuzzylite language is evaluated; ``rules``, ``conjunction``,
        ``disjunction``, ``implication`` and ``aggregation`` describe only the classic
        single-block Mamdani engines, so here they are empty and the defaults: read
        :attr:`system` for the blocks and their operators.
        """
        self = object.__new__(cls)
        sets = object.__setattr__
        sets(self, "_system", system)
        sets(self, "_name", system.name)
        sets(self, "_description", system.description)
        sets(self, "_inputs", tuple(system.inputs))
        sets(self, "_outputs", tuple(system.outputs))
        sets(self, "_rules", ())
        sets(self, "_conjunction", "min")
        sets(self, "_disjunction", "max")
        sets(self, "_implication", "min")
        sets(self, "_aggregation", "max")
        sets(self, "_input_names", tuple(v.name for v in system.inputs))
        sets(self, "_output_names", tuple(v.name for v in system.outputs))
        sets(self, "_inference", GeneralInference(system))
        return self

    @property
    def system(self) -> FllSystem | None:
        """The complete fuzzylite system (None for a classic Mamdani engine)."""
        return self._system

    # -- immutability, equality --------------------------------------------------------

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError(f"Engine is immutable: cannot set {key!r}")

    def __delattr__(self, key: str) -> None:
        raise AttributeError(f"Engine is immutable: cannot delete {key!r}")

    def _key(self) -> tuple[object, ...]:
        if self._system is not None:
            return (self._system,)
        return (
            self._name,
            self._description,
            self._inputs,
            self._outputs,
            self._rules,
            self._conjunction,
            self._disjunction,
            self._implication,
            self._aggregation,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Engine):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return (
            f"Engine(name={self._name!r}, inputs={list(self._input_names)}, "
            f"outputs={list(self._output_names)}, rules={len(self._rules)}, "
            f"conjunction={self._conjunction!r}, disjunction={self._disjunction!r}, "
            f"implication={self._implication!r}, aggregation={self._aggregation!r})"
        )

    # -- accessors ---------------------------------------------------------------------

    @property
    def name(self) -> str:
        return self._name

    @property
    def description(self) -> str:
        return self._description

    @property
    def inputs(self) -> tuple[InputVariable, ...]:
        return self._inputs

    @property
    def outputs(self) -> tuple[OutputVariable, ...]:
        return self._outputs

    @property
    def rules(self) -> tuple[Rule, ...]:
        return self._rules

    @property
    def conjunction(self) -> Conjunction:
        return self._conjunction

    @property
    def disjunction(self) -> Disjunction:
        return self._disjunction

    @property
    def implication(self) -> Implication:
        return self._implication

    @property
    def aggregation(self) -> Aggregation:
        return self._aggregation

    def input(self, name: str) -> InputVariable:
        """The input variable ``name`` (:class:`UnknownNameError` with "did you mean")."""
        return _find("input", name, self._inputs)

    def output(self, name: str) -> OutputVariable:
        """The output variable ``name`` (:class:`UnknownNameError` with "did you mean")."""
        return _find("output", name, self._outputs)

    # -- FLL -----------------------------------------------------------------------------

    @classmethod
    def from_fll(cls, text: str) -> Engine:
        """Read an engine from FLL (fuzzylite language) text (``fuzzynav.fuzzy.fll``)."""
        from fuzzynav.fuzzy.fll import engine_from_fll  # noqa: PLC0415 - fll imports Engine

        return engine_from_fll(text)

    def to_fll(self) -> str:
        """This engine as FLL text; ``Engine.from_fll(e.to_fll()) == e``."""
        from fuzzynav.fuzzy.fll import engine_to_fll  # noqa: PLC0415 - fll imports Engine

        return engine_to_fll(self)

    # -- MATLAB .fis ----------------------------------------------------------------------

    @classmethod
    def from_fis(cls, text: str, *, source: str = "<string>") -> Engine:
        """Read an engine from MATLAB / Octave ``.fis`` text (``fuzzynav.fuzzy.matlab``)."""
        from fuzzynav.fuzzy.matlab import engine_from_fis  # noqa: PLC0415 - imports Engine

        return engine_from_fis(text, source=source)

    def to_fis(self) -> str:
        """This engine as ``.fis`` text; ``Engine.from_fis(e.to_fis()) == e`` where FIS can
        express ``e`` (a :class:`~fuzzynav.fuzzy.matlab.FISError` names what it cannot)."""
        from fuzzynav.fuzzy.matlab import engine_to_fis  # noqa: PLC0415 - imports Engine

        return engine_to_fis(self)

    # -- evaluation ----------------------------------------------------------------------

    def _check_keys(self, values: Mapping[str, object]) -> None:
        names = self._input_names
        for key in values:
            if key not in names:
                hint = " (an output, not an input)" if key in self._output_names else ""
                raise UnknownNameError(
                    f"engine {self._name!r}: unknown input {key!r}{hint}"
                    f"{did_you_mean(str(key), names)} (inputs: {', '.join(names)})"
                )
        missing = [n for n in names if n not in values]
        if missing:
            raise UnknownNameError(
                f"engine {self._name!r}: missing input {', '.join(map(repr, missing))}; "
                f"expected a value for each of {', '.join(names)}"
            )

    def evaluate_scalar(self, values: Mapping[str, float]) -> dict[str, float]:
        """Evaluate at one point in pure Python (the fast path for controllers).

        Args:
            values: a number for each input variable, by name.

        Returns:
            The crisp value of each output, by name.
        """
        try:
            result = self._inference.scalar(values)
        except KeyError:
            self._check_keys(values)
            raise
        except TypeError:
            if not isinstance(values, Mapping):
                raise InputValueError(
                    f"engine {self._name!r}: expected a mapping of input name to number, "
                    f"got {type(values).__name__}"
                ) from None
            raise
        if len(values) != len(self._input_names):
            self._check_keys(values)
        return result

    def evaluate(self, values: Mapping[str, ArrayLike]) -> dict[str, NDArray[np.float64]]:
        """Evaluate the engine, vectorised.

        Args:
            values: for each input, a number or an array of any shape; the inputs are
                broadcast together (numpy rules) to a shape ``s``.

        Returns:
            For each output, a float64 array of shape ``s`` (0-d when every input is a
            scalar). Work proceeds in chunks of :data:`CHUNK_ROWS` points, so the memory
            beyond inputs and outputs is bounded (a million points need ~50 MB).

        Raises:
            UnknownNameError: a missing or unknown input name.
            InputValueError: a non-numeric value, NaN, inputs that do not broadcast, or a
                value outside the universe under policy ``reject`` (inf under ``extend``).
        """
        if not isinstance(values, Mapping):
            raise InputValueError(
                f"engine {self._name!r}: expected a mapping of input name to value, "
                f"got {type(values).__name__}"
            )
        for v in values.values():
            if not isinstance(v, _SCALARS):
                break
        else:  # every input is a number: the pure-Python path, 0-d arrays out
            scalar = self.evaluate_scalar(values)  # type: ignore[arg-type]
            return {k: np.asarray(v, dtype=np.float64) for k, v in scalar.items()}
        self._check_keys(values)
        arrays = [_as_array(self._name, v.name, values[v.name]) for v in self._inputs]
        shape = arrays[0].shape
        if all(a.shape == shape for a in arrays):  # nothing to broadcast (the usual case)
            flat = [a.reshape(-1) for a in arrays]
            evaluate = kernels.lookup("fuzzy.evaluate_flat", evaluate_flat)
            outs = evaluate(self._inference, self._inputs, len(self._outputs), flat)
            return {n: o.reshape(shape) for n, o in zip(self._output_names, outs, strict=True)}
        try:
            shape = np.broadcast_shapes(*(a.shape for a in arrays))
        except ValueError:
            shapes = ", ".join(
                f"{n} {a.shape}" for n, a in zip(self._input_names, arrays, strict=True)
            )
            raise InputValueError(
                f"engine {self._name!r}: expected input arrays that broadcast together, "
                f"got shapes {shapes}"
            ) from None
        flat = [np.broadcast_to(a, shape).reshape(-1) for a in arrays]
        evaluate = kernels.lookup("fuzzy.evaluate_flat", evaluate_flat)
        outs = evaluate(self._inference, self._inputs, len(self._outputs), flat)
        return {n: o.reshape(shape) for n, o in zip(self._output_names, outs, strict=True)}


def evaluate_flat(
    inference: Inference | GeneralInference,
    inputs: Sequence[InputVariable],
    n_outputs: int,
    flat: Sequence[NDArray[np.float64]],
) -> list[NDArray[np.float64]]:
    """The ``n_outputs`` outputs at ``n`` points, ``flat[i]`` the values of input ``i``,
    shape ``(n,)``.

    Checks and clips each input (:meth:`InputVariable.checked`), then evaluates in chunks
    of :data:`CHUNK_ROWS`. The numpy path of :meth:`Engine.evaluate`; its compiled twin is
    ``fuzzynav.fast.fuzzy.evaluate_flat``.
    """
    checked = [v.checked(x) for v, x in zip(inputs, flat, strict=True)]
    total = checked[0].shape[0]
    outs = [np.empty(total) for _ in range(n_outputs)]
    for start in range(0, total, CHUNK_ROWS):
        stop = min(total, start + CHUNK_ROWS)
        results = inference.batch([x[start:stop] for x in checked])
        for out, result in zip(outs, results, strict=True):
            out[start:stop] = result
    return outs


def _as_array(engine: str, name: str, value: object) -> NDArray[np.float64]:
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputValueError(
            f"engine {engine!r}: input {name!r}: expected a number or an array of numbers, "
            f"got {type(value).__name__}"
        ) from None
