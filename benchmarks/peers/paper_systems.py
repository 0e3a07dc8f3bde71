"""The paper's two fuzzy systems, transcribed from SPEC section 4 as plain data.

This transcription is deliberately independent of fuzzynav's packaged FLL files: the
reference (:mod:`peers.reference`), scikit-fuzzy and simpful are built from it, while
fuzzynav and pyfuzzylite read the packaged FLL text. If the two ever disagree, the
benchmark's accuracy check reports a large error for one side.

Operators (SPEC section 4): AND = min, implication = min, aggregation = max, centroid
over the output universe, output 0 when no rule fires, inputs clipped to their universes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

__all__ = ["PAPER_SYSTEMS", "Rule", "System", "Term", "Variable"]

Shape = Literal["trimf", "trapmf"]


@dataclass(frozen=True, slots=True)
class Term:
    """A linguistic term with a MATLAB-style piecewise-linear membership function.

    Attributes:
        name: the term's name, e.g. ``"Far"``.
        shape: ``"trimf"`` (parameters ``a <= b <= c``) or ``"trapmf"`` (``a <= b <= c <= d``).
        params: the vertices, in the variable's unit; they may lie outside the universe.
    """

    name: str
    shape: Shape
    params: tuple[float, ...]


@dataclass(frozen=True, slots=True)
class Variable:
    """A linguistic variable.

    Attributes:
        name: the paper's symbol, e.g. ``"d_g"``.
        universe: ``(low, high)``, in the variable's unit.
        terms: its terms, in SPEC order.
    """

    name: str
    universe: tuple[float, float]
    terms: tuple[Term, ...]

    def term(self, name: str) -> Term:
        """Return the term called ``name`` (KeyError if absent)."""
        for term in self.terms:
            if term.name == name:
                return term
        raise KeyError(name)


@dataclass(frozen=True, slots=True)
class Rule:
    """``if v1 is T1 and v2 is T2 ... then out is C`` (conjunctions only, weight 1).

    Attributes:
        antecedent: ``((variable, term), ...)`` joined by AND.
        consequent: ``(output variable, term)``.
    """

    antecedent: tuple[tuple[str, str], ...]
    consequent: tuple[str, str]


@dataclass(frozen=True, slots=True)
class System:
    """A two-input, one-output Mamdani system.

    Attributes:
        name: ``"go_to_target"`` or ``"avoid_obstacle"`` (the packaged FLL file's stem).
        inputs: input variables, in the order the benchmark feeds them.
        output: the output variable.
        rules: the rules, in SPEC order.
    """

    name: str
    inputs: tuple[Variable, ...]
    output: Variable
    rules: tuple[Rule, ...]


_PI = math.pi


def _omega(name: str) -> Variable:
    """The turn-rate output ``omega`` [rad/s] shared by both systems."""
    return Variable(
        name,
        (-5.0, 5.0),
        (
            Term("TurnRight", "trimf", (-10.0, -5.0, 0.0)),
            Term("Zero", "trimf", (-5.0, 0.0, 5.0)),
            Term("TurnLeft", "trimf", (0.0, 5.0, 10.0)),
        ),
    )


GO_TO_TARGET = System(
    "go_to_target",
    (
        Variable(
            "d_g",
            (0.0, 0.5),
            (Term("Near", "trimf", (-0.5, 0.0, 0.5)), Term("Far", "trimf", (0.0, 0.5, 1.0))),
        ),
        Variable(
            "phi_g",
            (-_PI, _PI),
            (
                Term("Right", "trapmf", (-2 * _PI, -_PI, -1.0, 0.0)),
                Term("TargetDirection", "trimf", (-1.0, 0.0, 1.0)),
                Term("Left", "trapmf", (0.0, 1.0, _PI, 2 * _PI)),
            ),
        ),
    ),
    _omega("omega_g"),
    (
        Rule((("phi_g", "Right"),), ("omega_g", "TurnRight")),
        Rule((("phi_g", "Left"),), ("omega_g", "TurnLeft")),
        Rule((("d_g", "Far"), ("phi_g", "TargetDirection")), ("omega_g", "Zero")),
    ),
)

AVOID_OBSTACLE = System(
    "avoid_obstacle",
    (
        Variable(
            "theta_o",
            (0.0, _PI / 2),
            (
                Term("Small", "trimf", (-_PI / 2, 0.0, _PI / 2)),
                Term("Big", "trimf", (0.0, _PI / 2, _PI)),
            ),
        ),
        Variable(
            "phi_o",
            (-_PI, _PI),
            (
                # SPEC 4 version 2: the mirror-image sets of the packaged avoid_obstacle.fll
                Term("Right", "trapmf", (-_PI - 1.0, -_PI, -0.05, 0.05)),
                Term("Left", "trapmf", (-0.05, 0.05, _PI, _PI + 1.0)),
            ),
        ),
    ),
    _omega("omega_o"),
    (
        Rule((("theta_o", "Big"), ("phi_o", "Right")), ("omega_o", "TurnLeft")),
        Rule((("theta_o", "Big"), ("phi_o", "Left")), ("omega_o", "TurnRight")),
        Rule((("theta_o", "Small"),), ("omega_o", "Zero")),
    ),
)

PAPER_SYSTEMS: dict[str, System] = {s.name: s for s in (GO_TO_TARGET, AVOID_OBSTACLE)}
