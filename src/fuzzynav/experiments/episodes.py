"""The episodes of the paper reproduction: what to run (:class:`RunSpec`), how a controller is
built for it (:func:`build_controller`), the record of a finished one (:class:`Run`), and the
scene variants of SPEC 7's robustness family (:func:`variant_scenario`).

This module is the common ground of :mod:`~fuzzynav.experiments.paper`,
:mod:`~fuzzynav.experiments.claims`, :mod:`~fuzzynav.experiments.analysis` and
:mod:`~fuzzynav.experiments.report`: they import it, it imports none of them, so the
arrows point one way (``tests/test_layers.py`` checks that ``fuzzynav.experiments`` has no
import cycle).

Importing this module imports neither matplotlib nor the simulator; both load on use.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover - typing only
    from fuzzynav.controllers.base import Controller
    from fuzzynav.metrics import Metrics
    from fuzzynav.scenarios.model import Scenario
    from fuzzynav.sim.trajectory import Trajectory

__all__ = [
    "NOMINAL_OFFSET",
    "Params",
    "Run",
    "RunSpec",
    "build_controller",
    "finish",
    "pack",
    "run_spec",
    "simulate_task",
    "unpack",
    "variant_name",
    "variant_scenario",
]

Params = tuple[tuple[str, Any], ...]
"""Controller parameters as ``((name, value), ...)``: hashable and picklable."""

NOMINAL_OFFSET = 0.05
"""[m] the paper scenes' obstacle offset from the start-goal line (SPEC 6)."""


@dataclass(frozen=True, slots=True)
class RunSpec:
    """One episode of the reproduction: a controller in a packaged scene.

    Attributes:
        panel: ``"A"``, ``"B"`` or ``"C"`` (the paper's figure letter; C is ours), ``"V"``
            (SPEC version 1's fuzzy controller, shown beside the robustness family).
        controller: registered controller name.
        scene: ``"a"`` ... ``"f"`` (``paper/<scene>``), or a packaged name with a slash.
        perception: ``"oracle"`` (the paper's setting), ``"sonar"`` or ``"lidar"``.
        faults: the sensor faults' canonical text (``"none"``: none).
        params: controller parameters added to (and overriding) the scenario's.
    """

    panel: str
    controller: str
    scene: str
    perception: str = "oracle"
    faults: str = "none"
    params: Params = ()

    @property
    def scenario_name(self) -> str:
        return self.scene if "/" in self.scene else f"paper/{self.scene}"

    @property
    def label(self) -> str:
        """The paper's panel name, e.g. ``"B(c)"``."""
        return f"{self.panel}({self.scene})"

    @property
    def stem(self) -> str:
        """File stem of the panel figure, e.g. ``"B_c"``."""
        return f"{self.panel}_{self.scene}"


@dataclass(frozen=True, slots=True, eq=False)
class Run:
    """A finished episode: its spec, scenario, trajectory and metrics.

    Attributes:
        spec: what was run.
        scenario: the loaded scenario.
        trajectory: the simulated episode.
        metrics: its metrics (SPEC section 8).
        wall_seconds: wall-clock time of the simulation in its worker [s].
    """

    spec: RunSpec
    scenario: Scenario
    trajectory: Trajectory
    metrics: Metrics
    wall_seconds: float


def build_controller(name: str, scenario: Scenario, params: Params = ()) -> Controller:
    """The controller ``name`` as ``fuzzynav run`` builds it for ``scenario``.

    The scenario's ``[controller]`` parameters apply only when it names this controller;
    ``params`` are added on top (as ``fuzzynav run --set`` adds them).
    """
    from fuzzynav.controllers.registry import make_controller  # noqa: PLC0415

    merged: dict[str, object] = {}
    if scenario.controller.name == name:
        merged.update(scenario.controller.params)
    merged.update(dict(params))
    return make_controller(name, **merged)


def variant_scenario(base: Scenario, offset: float, mirror: bool, dt: float) -> Scenario:
    """A scene of SPEC 7's robustness family.

    Every obstacle's ``y`` is moved by ``offset - 0.05`` m (in a-e, whose one obstacle sits
    at ``y = 0.05``, that puts it at ``y = offset``), then mirrored (``y -> -y``) when
    ``mirror``; the control period becomes ``dt``. Start and goal lie on ``y = 0`` and stay.
    """
    from fuzzynav.scenarios.model import Circle  # noqa: PLC0415

    shift = offset - NOMINAL_OFFSET
    sign = -1.0 if mirror else 1.0
    obstacles = tuple(
        Circle(float(c.x), sign * (float(c.y) + shift), float(c.radius)) for c in base.obstacles
    )
    return dataclasses.replace(
        base, name=variant_name(base.name, offset, mirror, dt), obstacles=obstacles, dt=dt
    )


def variant_name(name: str, offset: float, mirror: bool, dt: float) -> str:
    """``"paper/a@offset=0.1,mirror,dt=0.005"``: a variant's scenario name."""
    return f"{name}@offset={offset:g}{',mirror' if mirror else ''},dt={dt:g}"


# -- transport between processes --------------------------------------------------------
Packed = tuple[str, str, str, dict[str, Any]]


def pack(trajectory: Trajectory) -> Packed:
    """Plain, picklable form of a trajectory (outcome, names, column arrays)."""
    return (
        trajectory.outcome,
        trajectory.scenario_name,
        trajectory.controller_name,
        {name: trajectory[name] for name in trajectory.columns},
    )


def unpack(packed: Packed) -> Trajectory:
    """The :class:`~fuzzynav.sim.trajectory.Trajectory` of :func:`pack`'s output."""
    from fuzzynav.sim.trajectory import Trajectory  # noqa: PLC0415

    outcome, scenario_name, controller_name, data = packed
    return Trajectory(outcome, scenario_name, controller_name, data)


def simulate_task(spec: RunSpec, bags: Any = None) -> tuple[RunSpec, Packed, float]:
    """Worker: simulate one episode (the scenario is loaded in the worker).

    ``bags`` (``paper --bag-dir``: a :class:`fuzzynav.ros.bagdir.BagDir`, made by the CLI;
    this module never imports ``fuzzynav.ros``) also writes the episode as a bag named
    ``<stem>-<controller>``; the run is bit for bit the one without it.
    """
    from fuzzynav.scenarios.loader import load_scenario  # noqa: PLC0415
    from fuzzynav.sensors import make_perception  # noqa: PLC0415
    from fuzzynav.sim import simulate  # noqa: PLC0415

    start = time.perf_counter()
    scenario = load_scenario(spec.scenario_name)
    perception: Any = None
    if spec.perception != "oracle":
        perception = make_perception(spec.perception, faults=spec.faults)
    if bags is not None:
        perception = bags.recording(perception)
    controller = build_controller(spec.controller, scenario, spec.params)
    # rng=None: default_rng(0) per episode, so a sensor run is reproducible.
    trajectory = simulate(scenario, controller, rng=None, perception=perception)
    seconds = time.perf_counter() - start
    if bags is not None:
        params = params_text(spec.params)
        info = {"panel": spec.label, **({"params": params} if params else {})}
        bags.write_single(
            f"{spec.stem}-{spec.controller}", trajectory, scenario, perception, **info
        )
    return spec, pack(trajectory), seconds


def finish(spec: RunSpec, packed: Packed, seconds: float) -> Run:
    """The :class:`Run` of a worker's result (metrics computed here)."""
    from fuzzynav.metrics import compute_metrics  # noqa: PLC0415
    from fuzzynav.scenarios.loader import load_scenario  # noqa: PLC0415

    scenario = load_scenario(spec.scenario_name)
    trajectory = unpack(packed)
    return Run(spec, scenario, trajectory, compute_metrics(trajectory, scenario), seconds)


def run_spec(spec: RunSpec) -> Run:
    """Simulate one episode in this process and compute its metrics."""
    return finish(*simulate_task(spec))


def params_text(params: Mapping[str, object] | Params) -> str:
    """``"front=cone, speed_law=pause"``: parameters as ``--set`` would take them."""
    items = params.items() if isinstance(params, Mapping) else params
    return ", ".join(f"{k}={v}" for k, v in items)
