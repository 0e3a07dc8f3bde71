"""The layering of docs/architecture.md, checked in fresh interpreters and on the source.

Dependencies point one way: ``cli``/``viz`` -> ``sim`` -> ``controllers`` -> ``fuzzy``;
controllers see an ``Observation``, never the world; only ``viz`` imports matplotlib, and
only when a plot is drawn. Each import check runs in a subprocess, so what the test process
has already imported cannot hide a violation.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "fuzzynav"


def _modules_after_import(*modules: str) -> set[str]:
    """``sys.modules`` keys of a fresh interpreter after importing ``modules``."""
    code = (
        "import importlib, json, sys\n"
        f"for name in {list(modules)!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stdout.strip().splitlines()[-1]))


def _under(loaded: set[str], package: str) -> set[str]:
    return {m for m in loaded if m == package or m.startswith(package + ".")}


CORE = (
    "fuzzynav",
    "fuzzynav.fuzzy",
    "fuzzynav.sim",
    "fuzzynav.controllers",
    "fuzzynav.metrics",
    "fuzzynav.scenarios",
)


def _modules_on_disk(package: str) -> list[str]:
    """Every module of ``package`` (e.g. ``"fuzzynav.controllers"``) found under ``src``."""
    root = SRC.joinpath(*package.split(".")[1:])
    names = []
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(SRC).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts and parts[-1] == "__main__":
            continue
        names.append(".".join(("fuzzynav", *parts)))
    return names


def test_core_does_not_import_matplotlib() -> None:
    loaded = _modules_after_import(*CORE)
    assert set(CORE) <= loaded  # the imports happened
    assert not _under(loaded, "matplotlib")


def test_no_core_module_imports_matplotlib() -> None:
    """Every module outside cli and viz, imported together, leaves matplotlib unloaded."""
    modules = [
        m
        for m in _modules_on_disk("fuzzynav")
        if not m.startswith(("fuzzynav.cli", "fuzzynav.viz"))
    ]
    assert "fuzzynav.fuzzy" in modules
    loaded = _modules_after_import(*modules)
    assert not _under(loaded, "matplotlib")


def test_importing_viz_does_not_import_matplotlib() -> None:
    loaded = _modules_after_import("fuzzynav.viz")
    assert "fuzzynav.viz" in loaded
    assert not _under(loaded, "matplotlib")


def test_fuzzy_knows_nothing_about_robots() -> None:
    loaded = _modules_after_import(*_modules_on_disk("fuzzynav.fuzzy"))
    for layer in ("robot", "controllers", "sim", "scenarios", "world", "perception"):
        assert not _under(loaded, f"fuzzynav.{layer}"), layer


def test_controllers_do_not_see_the_world() -> None:
    modules = _modules_on_disk("fuzzynav.controllers")
    assert "fuzzynav.controllers.base" in modules
    loaded = _modules_after_import("fuzzynav.controllers.registry", *modules)
    for layer in ("world", "sim", "perception"):
        assert not _under(loaded, f"fuzzynav.{layer}"), layer


def _imported_names(path: Path) -> set[str]:
    """Every module named by an import anywhere in the source file ``path``."""
    package = ".".join(("fuzzynav", *path.relative_to(SRC).with_suffix("").parts[:-1]))
    return _names_in(path.read_text(encoding="utf-8"), package)


def _names_in(text: str, package: str) -> set[str]:
    """Modules named by ``import`` / ``from ... import`` statements at any depth of ``text``.

    ``from fuzzynav import viz`` counts as ``fuzzynav.viz``; relative imports are resolved
    against ``package`` (the importing module's package).
    """
    tree = ast.parse(text)
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parent, base] if base else parent)
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def _source_files() -> list[Path]:
    return sorted(SRC.rglob("*.py"))


def test_the_source_tree_is_found() -> None:
    files = {p.relative_to(SRC).as_posix() for p in _source_files()}
    assert {"__init__.py", "cli/__init__.py", "viz/trajectory.py"} <= files


#: Who may import each front-end layer: the command line is imported only by itself and
#: ``python -m fuzzynav``; figures are drawn only by the front ends (the command line and
#: the paper reproduction in ``experiments``, which draws its figures), never by the library.
FRONT_END_IMPORTERS = {
    "cli": ("cli", "__main__.py"),
    "viz": ("viz", "cli", "experiments", "gym", "tune"),  # gym: render() draws its frames
    "ros": ("ros", "cli"),  # the ROS interface sits at the edge: only the CLI uses it
    "tune": ("tune", "cli"),
}


@pytest.mark.parametrize("layer", sorted(FRONT_END_IMPORTERS))
def test_only_the_front_ends_import_cli_and_viz(layer: str) -> None:
    """The library (fuzzy, robot, controllers, sim, ...) never imports cli or viz."""
    target = f"fuzzynav.{layer}"
    offenders = []
    for path in _source_files():
        if path.relative_to(SRC).parts[0] in FRONT_END_IMPORTERS[layer]:
            continue
        hits = {n for n in _imported_names(path) if n == target or n.startswith(target + ".")}
        if hits:
            offenders.append(f"{path.relative_to(SRC)}: {sorted(hits)}")
    assert not offenders


def test_only_viz_imports_matplotlib_in_the_source() -> None:
    offenders = [
        str(path.relative_to(SRC))
        for path in _source_files()
        if path.relative_to(SRC).parts[0] != "viz"
        and any(n.split(".")[0] == "matplotlib" for n in _imported_names(path))
    ]
    assert not offenders


def test_the_import_scanner_sees_lazy_and_relative_imports() -> None:
    text = (
        "def f():\n"
        "    import matplotlib.pyplot\n"
        "    from .. import viz\n"
        "    from .trajectory import Trajectory\n"
    )
    names = _names_in(text, "fuzzynav.sim")
    assert "matplotlib.pyplot" in names
    assert "fuzzynav.viz" in names
    assert "fuzzynav.sim.trajectory" in names


def test_the_import_probe_sees_matplotlib_when_it_is_imported() -> None:
    """The subprocess probe itself can fail: importing matplotlib shows up in its result."""
    assert _under(_modules_after_import("matplotlib.figure"), "matplotlib")


#: Layers a package's source may not name in any import, lazy ones inside functions included.
FORBIDDEN = {
    "fuzzy": ("robot", "controllers", "sim", "scenarios", "world", "perception", "cli", "viz"),
    "controllers": ("world", "sim", "perception", "cli", "viz"),
    # figures sit below the front ends that draw them: the arrows point one way
    "viz": ("experiments", "cli", "distributed"),
    "distributed": ("cli", "viz", "experiments"),
    # robot models are pure kinematics and geometry (issue 15): no scenarios, sim, world
    "robot": ("controllers", "sim", "scenarios", "world", "perception", "cli", "viz"),
    # moving obstacles (docs/dynamic.md): below the loops, the world and perception
    "motion": ("sim", "world", "perception", "sensors", "controllers", "experiments", "cli", "viz"),
}


def test_only_fuzzynav_distributed_imports_dask() -> None:
    """The ``dask`` extra is named by one package; the core never loads it."""
    offenders = [
        str(path.relative_to(SRC))
        for path in _source_files()
        if path.relative_to(SRC).parts[0] != "distributed"
        and any(n.split(".")[0] in ("dask", "distributed") for n in _imported_names(path))
    ]
    assert not offenders
    loaded = _modules_after_import(*CORE, "fuzzynav.distributed", "fuzzynav.experiments.bench")
    assert not _under(loaded, "dask")
    assert not _under(loaded, "distributed")


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_no_lazy_import_crosses_a_layer(package: str) -> None:
    offenders = []
    for path in sorted((SRC / package).rglob("*.py")):
        for name in _imported_names(path):
            if any(f"{name}.".startswith(f"fuzzynav.{layer}.") for layer in FORBIDDEN[package]):
                offenders.append(f"{path.relative_to(SRC)}: {name}")
    assert not offenders


def test_only_the_gym_package_imports_gymnasium_in_the_source() -> None:
    """gymnasium is an optional extra: only ``fuzzynav/gym/`` names it."""
    offenders = [
        str(path.relative_to(SRC))
        for path in _source_files()
        if path.relative_to(SRC).parts[0] != "gym"
        and any(n.split(".")[0] == "gymnasium" for n in _imported_names(path))
    ]
    assert not offenders
    assert any(
        "gymnasium" in _imported_names(path) for path in (SRC / "gym").rglob("*.py")
    )  # the scan does see the gym package's imports


def test_nothing_outside_the_gym_package_imports_it() -> None:
    offenders = [
        str(path.relative_to(SRC))
        for path in _source_files()
        if path.relative_to(SRC).parts[0] != "gym"
        and any(n == "fuzzynav.gym" or n.startswith("fuzzynav.gym.") for n in _imported_names(path))
    ]
    assert not offenders


def test_the_core_never_imports_gymnasium() -> None:
    """Every module outside gym, imported together, leaves gymnasium unloaded."""
    modules = [
        m
        for m in _modules_on_disk("fuzzynav")
        if not m.startswith(("fuzzynav.cli", "fuzzynav.viz", "fuzzynav.gym"))
    ]
    assert "fuzzynav.sim.step" in modules
    loaded = _modules_after_import(*modules)
    assert not _under(loaded, "gymnasium")


def test_no_module_imports_the_ros_extras_at_import() -> None:
    """rosbags, rclpy and mcap load only when a bag is written or read, or the node runs."""
    modules = _modules_on_disk("fuzzynav")
    assert "fuzzynav.ros.node" in modules
    assert "fuzzynav.cli.replay" in modules
    loaded = _modules_after_import(*modules, "fuzzynav.cli")
    for extra in ("rosbags", "rclpy", "mcap", "mcap_ros2"):
        assert not _under(loaded, extra), extra


#: Optional extras and the one package of fuzzynav that may import each.
EXTRA_IMPORTERS = {"cma": "tune"}


@pytest.mark.parametrize("extra", sorted(EXTRA_IMPORTERS))
def test_only_its_room_imports_an_optional_extra(extra: str) -> None:
    offenders = [
        str(path.relative_to(SRC))
        for path in _source_files()
        if path.relative_to(SRC).parts[0] != EXTRA_IMPORTERS[extra]
        and any(n.split(".")[0] == extra for n in _imported_names(path))
    ]
    assert not offenders


def _module_graph(package: str) -> dict[str, set[str]]:
    """``module -> modules of package it imports`` (any depth, lazy imports included)."""
    modules = set(_modules_on_disk(package))
    graph: dict[str, set[str]] = {}
    for name in modules:
        parts = name.split(".")[1:]
        path = SRC.joinpath(*parts).with_suffix(".py")
        if not path.exists():
            path = SRC.joinpath(*parts, "__init__.py")
        graph[name] = {m for m in _imported_names(path) if m in modules and m != name}
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """One import cycle of ``graph`` (empty when there is none), by depth-first search."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str]:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return [*stack[stack.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return []

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return []


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) == []


def test_experiments_has_no_import_cycle() -> None:
    """paper -> claims -> episodes, report -> episodes: the arrows point one way.

    The package's ``__init__`` re-exports from its modules, so it is left out (it imports
    them; none of them needs it).
    """
    graph = _module_graph("fuzzynav.experiments")
    graph.pop("fuzzynav.experiments", None)
    for deps in graph.values():
        deps.discard("fuzzynav.experiments")
    assert "fuzzynav.experiments.episodes" in graph
    assert not _cycle(graph), " -> ".join(_cycle(graph))


def test_only_fuzzynav_fast_imports_numba() -> None:
    """numba is the optional extra ``fast``: only ``fuzzynav/fast/`` names it, and importing
    every other module (the switch :mod:`fuzzynav.kernels` included) loads neither."""
    offenders = [
        path.relative_to(SRC).as_posix()
        for path in _source_files()
        if path.relative_to(SRC).parts[0] != "fast"
        and any(n.split(".")[0] in ("numba", "llvmlite") for n in _imported_names(path))
    ]
    assert offenders == []
    modules = [m for m in _modules_on_disk("fuzzynav") if not m.startswith("fuzzynav.fast")]
    loaded = _modules_after_import(*modules)
    assert "fuzzynav.kernels" in loaded
    assert not _under(loaded, "numba")
    assert not _under(loaded, "fuzzynav.fast")
