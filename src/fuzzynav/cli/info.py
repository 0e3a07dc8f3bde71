"""``fuzzynav scenarios`` and ``fuzzynav controllers``: what can be run, and with what.

``fuzzynav scenarios`` prints one line per packaged scenario: name, number of obstacles
and its description. ``fuzzynav controllers`` prints each controller's name and summary,
then one indented line per parameter: name, default, unit and description.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, TextIO

from fuzzynav.controllers.registry import list_controllers
from fuzzynav.scenarios.loader import list_scenarios, load_scenario
from fuzzynav.scenarios.model import Scenario

__all__ = ["format_controllers", "format_scenarios", "register"]


def format_scenarios() -> str:
    """The listing of ``fuzzynav scenarios`` (one line per packaged scenario)."""
    scenarios = [load_scenario(name) for name in list_scenarios()]
    width = max((len(s.name) for s in scenarios), default=4)
    lines = [f"{'name':<{width}}  obstacles  description"]
    lines += [f"{s.name:<{width}}  {_count(s):>9}  {s.description}" for s in scenarios]
    return "\n".join(lines)


def _default(value: object) -> str:
    if value is None:
        return "packaged"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def format_controllers() -> str:
    """The listing of ``fuzzynav controllers``: names, summaries and parameters."""
    lines: list[str] = []
    for info in list_controllers():
        lines.append(f"{info.name}: {info.summary}")
        width = max((len(p.name) for p in info.parameters), default=0)
        for p in info.parameters:
            default = _default(p.default)
            unit = "" if p.unit == "-" else f" {p.unit}"
            lines.append(f"  {p.name:<{width}} = {default + unit:<12} {p.description}")
    return "\n".join(lines)


def _print(text: str, out: TextIO | None = None) -> int:
    print(text, file=out or sys.stdout)
    return 0


def register(sub: Any) -> None:
    """Add the ``scenarios`` and ``controllers`` sub-commands to ``sub`` (argparse)."""
    scenarios = sub.add_parser("scenarios", help="list the packaged scenarios")
    scenarios.set_defaults(handler=_scenarios)
    controllers = sub.add_parser(
        "controllers", help="list the controllers with their parameters and defaults"
    )
    controllers.set_defaults(handler=_controllers)


def _scenarios(_: argparse.Namespace) -> int:
    return _print(format_scenarios())


def _controllers(_: argparse.Namespace) -> int:
    return _print(format_controllers())


def _count(s: Scenario) -> int:
    """Obstacles of every kind: circles, walls, polygons and a map (one)."""
    return len(s.obstacles) + len(s.walls) + len(s.polygons) + (s.grid_map is not None)
