"""``fuzzynav run SCENARIO``: simulate one episode and write its trajectory, metrics and plot.

::

    fuzzynav run paper/c [--controller NAME] [--set KEY=VALUE ...] [--out DIR] [--seed S]
                         [--robot unicycle|diff-drive|tricycle|ackermann]
                         [--perception oracle|sonar|lidar] [--faults SPEC] [--inflate on|off]
                         [--bag FILE.mcap|FILE.db3 [--ros-distro humble] [--cmd-vel-stamped]]
                         [--kernels numpy|numba]

The controller is ``--controller`` or else the scenario's ``[controller].name`` (default
``fuzzy``). Its parameters are the scenario's ``[controller]`` values (used only when the
scenario names that same controller: another controller's parameters would not fit), then
each ``--set KEY=VALUE`` in order. A value is read as a TOML scalar (``0.2``, ``-3``,
``true``, ``"pause"``); a bare word such as ``pause`` is taken as a string.

Into ``DIR`` (default ``out/run-<scenario>-<controller>``, created with its parents; an
existing directory is written into, nothing in it is deleted) go ``trajectory.csv`` (SPEC
section 13), ``metrics.json`` (the keys of SPEC section 8; NaN written as ``null``) and
``trajectory.png`` (:mod:`fuzzynav.viz` loads matplotlib only when it draws; with a sensor
perception it also shows the sensor's beams at three instants). ``--perception`` and
``--faults`` (:mod:`fuzzynav.sensors.options`) choose how obstacles are perceived; the
sensor noise and faults are drawn from the run's rng (``--seed``). ``--inflate off`` is the
paper's literal width ``theta_o = 2 atan(r_o / d_o)`` (SPEC 3; a scenario says it with
``[perception] inflate = false``; ``on`` overrides that). ``trajectory.csv`` is plain CSV
with its metadata in ``trajectory.json`` beside it. One summary line goes to
stdout (it names the perception and faults when they are not the oracle's). Every
outcome (``reached``, ``collision``, ``timeout``, ``stuck``) is a result: exit code 0.
Bad input is exit code 2 with one line on stderr (see :mod:`fuzzynav.cli`). ``--bag``
also writes the run as a ROS 2 bag (:mod:`fuzzynav.ros.bag`, ``docs/ros2.md``).
``--robot MODEL`` runs the scenario with another robot model (:mod:`fuzzynav.robot.models`,
``docs/robots.md``): the scenario's own ``[robot]`` numbers are kept, the new model's
keys take their defaults unless the scenario's robot is already of that model.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import math
import os
import re
import signal
import threading
import tomllib
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from fuzzynav.cli.kernels import add_kernels_option, kernels_from_options
from fuzzynav.cli.progress import Heartbeat, Reporter
from fuzzynav.controllers.params import ControllerParameterError, UnknownParameterError
from fuzzynav.controllers.registry import make_controller
from fuzzynav.errors import FuzzynavError
from fuzzynav.metrics import compute_metrics
from fuzzynav.outdir import first_missing, prepare_out_dir, remove_empty
from fuzzynav.robot.models import MODELS
from fuzzynav.ros.options import add_bag_options, bag_from_options
from fuzzynav.scenarios.loader import load_scenario, parse_scenario
from fuzzynav.scenarios.model import Scenario
from fuzzynav.scenarios.schema import ScenarioError
from fuzzynav.scenarios.writer import scenario_to_toml
from fuzzynav.sensors.faults import NO_FAULTS
from fuzzynav.sensors.options import add_perception_options, perception_from_options
from fuzzynav.sim import Trajectory, simulate
from fuzzynav.viz.trajectory import default_title, plot_trajectory, save_figure

__all__ = ["RunInputError", "format_summary", "metrics_json", "parse_set", "register"]

#: A ``--set`` value that is not TOML but reads naturally as a string (``speed_law=pause``).
# A bare word or path (``pause``, ``/tmp/go.fll``, ``../my.fll``) is taken as a string.
_BARE_WORD = re.compile(r"[A-Za-z0-9_./][A-Za-z0-9_.\-/]*")
_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


class RunInputError(FuzzynavError, ValueError):
    """A ``fuzzynav run`` argument is invalid (``--set``, ``--out``)."""


class RunOutputError(FuzzynavError, RuntimeError):
    """A figure of the run could not be drawn (the data files are written)."""


#: From this many obstacles ``run`` says that it is drawing (the plot takes a while).
_MANY_OBSTACLES = 2000


def register(sub: Any) -> None:
    """Add the ``run`` parser to the ``fuzzynav`` sub-parsers ``sub``."""
    parser = sub.add_parser(
        "run",
        help="simulate one scenario; write trajectory.csv, metrics.json, trajectory.png",
        description=(
            "Simulate one episode and write trajectory.csv, metrics.json and trajectory.png "
            "into the output directory; print one summary line."
        ),
    )
    parser.add_argument("scenario", metavar="SCENARIO", help="packaged name (paper/c) or .toml")
    parser.add_argument(
        "--controller", metavar="NAME", help="controller (default: the scenario's, else fuzzy)"
    )
    parser.add_argument(
        "--set",
        dest="overrides",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="controller parameter override, a TOML scalar (repeatable)",
    )
    parser.add_argument(
        "--out", metavar="DIR", help="output directory (default: out/run-<scenario>-<controller>)"
    )
    parser.add_argument("--seed", metavar="S", type=int, help="seed of the simulation's rng")
    parser.add_argument(
        "--animate", action="store_true", help="also write animation.gif (the robot moving)"
    )
    parser.add_argument(
        "--quiet", action="store_true", help="no progress lines on stderr for long runs"
    )
    add_perception_options(parser)
    add_bag_options(parser)
    parser.add_argument(
        "--robot",
        choices=MODELS,
        default=None,
        help="robot model (default: the scenario's [robot] model, else unicycle)",
    )
    parser.add_argument(
        "--inflate",
        choices=("on", "off"),
        default=None,
        help="obstacle width from r_o + r_robot (on) or the paper's literal r_o (off); "
        "default: the scenario's [perception] inflate (on)",
    )
    add_kernels_option(parser)
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run the episode described by ``args``; return the exit code (0 for any outcome)."""
    kernels_from_options(args)  # numba missing: one line, exit 2, before any work
    reading = Reporter("run", quiet=bool(args.quiet))
    with Heartbeat(reading, lambda: f"reading {args.scenario}"):  # 10,000 obstacles: seconds
        scenario = load_scenario(args.scenario)
    if args.robot is not None:
        scenario = with_robot_model(scenario, args.robot)
    overrides = parse_set(args.overrides)
    if args.seed is not None and args.seed < 0:
        raise RunInputError(f"--seed: expected an integer >= 0, got {args.seed}")
    name = args.controller if args.controller is not None else scenario.controller.name
    controller = _controller(name, scenario, overrides)
    perception = perception_from_options(args)
    bag = bag_from_options(args, perception)  # None without --bag; it records the scans

    out = Path(args.out) if args.out is not None else _default_out(scenario.name, name)
    created = first_missing(out)
    prepare_out_dir(out)
    names = ("trajectory.csv", "trajectory.json", "metrics.json", "trajectory.png")
    for target in (out / n for n in (*names, *(("animation.gif",) if args.animate else ()))):
        if target.is_dir():  # found before the work, not after
            raise RunInputError(f"{target}: cannot write: it is a directory")
    try:
        return _episode(args, scenario, name, controller, perception, out, bag)
    finally:
        remove_empty(out, created)  # nothing written (an error, Ctrl-C): no empty directory


def _episode(  # noqa: PLR0917 - the parts handle() has checked, passed on
    args: argparse.Namespace,
    scenario: Scenario,
    name: str,
    controller: Any,
    perception: Any,
    out: Path,
    bag: Any = None,
) -> int:
    """Simulate, then write the run directory's files together (see :func:`_write_all`).

    With ``bag`` (``--bag``), the simulation runs through the bag's recording perception
    (the same readings: the run is bit for bit the one without ``--bag``) and the bag is
    written after the run directory.
    """
    report = Reporter("run", quiet=bool(args.quiet))
    rng = np.random.default_rng(args.seed) if args.seed is not None else None

    def stepped(k: int, max_steps: int) -> None:
        report(k, max_steps, "steps", extra=f" (t = {k * scenario.dt:.6g} s)")

    source = perception if bag is None else bag.perception
    inflate = None if args.inflate is None else args.inflate == "on"
    trajectory = simulate(
        scenario, controller, rng=rng, perception=source, progress=stepped, inflate=inflate
    )
    metrics = compute_metrics(trajectory, scenario).to_dict()
    sensor = perception.name
    data: dict[str, Any] = {
        # the CSV and its sidecar (SPEC 13) as two files of the set, placed together
        "trajectory.csv": lambda p: p.write_text(trajectory.to_csv_text(), encoding="utf-8"),
        "trajectory.json": lambda p: p.write_text(
            json.dumps(trajectory.metadata(), indent=2) + "\n", encoding="utf-8"
        ),
        "metrics.json": lambda p: p.write_text(metrics_json(metrics), encoding="utf-8"),
    }
    figures: dict[str, Any] = {
        "trajectory.png": lambda p: _plot(trajectory, scenario, name, p, sensor),
    }
    if args.animate:
        figures["animation.gif"] = lambda p: _animate(trajectory, scenario, name, p)
    many = len(scenario.obstacles) >= _MANY_OBSTACLES
    drawing = f"drawing {', '.join(figures)} ({len(scenario.obstacles)} obstacles)"
    report.note(drawing, force=many)
    with Heartbeat(report, lambda: drawing):
        failed = _write_all(out, data, figures)
    if bag is not None:
        _write(bag.path, lambda p: bag.write(p, trajectory, scenario, seed=args.seed))
    faults = getattr(perception, "faults", NO_FAULTS).describe()
    print(format_summary(scenario.name, name, metrics, out, perception=sensor, faults=faults))
    if failed:
        raise RunOutputError(f"{failed}; {', '.join(data)} are written in {out}")
    return 0


def with_robot_model(scenario: Scenario, model: str) -> Scenario:
    """``scenario`` with its robot's ``model`` replaced, checked as a file would be.

    Raises:
        RunInputError: the scenario does not fit the model (e.g. the car's body overlaps an
            obstacle at the start); one line naming ``--robot``.
    """
    if scenario.robot.model == model:
        return scenario
    robot = dataclasses.replace(scenario.robot, model=model)
    changed = dataclasses.replace(scenario, robot=robot)
    try:
        checked = parse_scenario(scenario_to_toml(changed), source=scenario.source)
    except ScenarioError as exc:
        raise RunInputError(f"--robot {model}: {exc}") from None
    return dataclasses.replace(checked, source=scenario.source)


def _controller(name: str, scenario: Scenario, overrides: Mapping[str, object]) -> Any:
    """The controller: the scenario's ``[controller]`` values, then ``--set``.

    A bad value is reported where it was written: ``my.toml: [controller].v0: ...`` or
    ``--set v0: ...``.
    """
    params: dict[str, object] = {}
    if name == scenario.controller.name:
        params.update(scenario.controller.params)
        try:
            make_controller(name, **params)
        except (ControllerParameterError, UnknownParameterError) as exc:
            if exc.parameter not in params:
                raise
            raise ScenarioError(
                f"{scenario.source}: [controller].{exc.parameter}: {exc.detail}"
            ) from None
    params.update(overrides)
    try:
        return make_controller(name, **params)
    except (ControllerParameterError, UnknownParameterError) as exc:
        if exc.parameter not in overrides:
            raise
        raise RunInputError(f"--set {exc.parameter}: {exc.detail}") from None


def _write_all(out: Path, data: Mapping[str, Any], figures: Mapping[str, Any]) -> str:
    """Write a run directory: every file appears, or none of the data files do.

    Each file is written to a temporary name in ``out`` (``.<pid>.<name>``, same suffix);
    when all are written they are renamed into place with SIGINT held off, so Ctrl-C or an
    error leaves either the old files or the new set, never a mix, and no temporary file.
    A figure that cannot be drawn does not stop the data files: they are placed, and the
    reason is returned (``""`` when everything was written).

    Raises:
        RunInputError: a data file cannot be written (nothing is placed).
    """
    temporary: dict[str, Path] = {}
    failed = ""
    try:
        for name, writer in data.items():
            temporary[name] = out / f".{os.getpid()}.{name}"
            _write(temporary[name], writer)
        for name, writer in figures.items():
            path = out / f".{os.getpid()}.{name}"
            try:
                writer(path)
            except OSError as exc:
                raise RunInputError(f"{out / name}: cannot write: {exc.strerror or exc}") from None
            except Exception as exc:  # any drawing failure: keep the data
                path.unlink(missing_ok=True)
                reason = str(exc).splitlines()[0] if str(exc) else ""
                failed = f"{out / name}: cannot draw it ({type(exc).__name__}: {reason})"
                break
            temporary[name] = path
        with _sigint_held():
            for name, path in list(temporary.items()):
                try:
                    os.replace(path, out / name)
                except OSError as exc:
                    raise RunInputError(
                        f"{out / name}: cannot write: {exc.strerror or exc}"
                    ) from None
                del temporary[name]
    finally:
        for path in temporary.values():
            path.unlink(missing_ok=True)
    return failed


@contextlib.contextmanager
def _sigint_held() -> Iterator[None]:
    """Hold SIGINT off in the main thread (a Ctrl-C then arrives after the block)."""
    can = threading.current_thread() is threading.main_thread() and hasattr(
        signal, "pthread_sigmask"
    )
    if can:
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        if can:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def parse_set(items: Sequence[str]) -> dict[str, object]:
    """Parse ``--set KEY=VALUE`` items into ``{key: value}`` (a later key wins).

    A value is a TOML scalar: integer, float, boolean or string (quoted, or a bare word that
    is not a TOML literal, e.g. ``pause`` or a path such as ``/tmp/go.fll``). NaN and inf
    are refused here, so the message names the option; whether the key and the value fit
    the controller is checked by the controller's parameters.

    Raises:
        RunInputError: an item without ``=``, an empty or malformed key, a value that is
            not a TOML scalar, or a non-finite number.
    """
    parsed: dict[str, object] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        text = text.strip()
        if not sep or not _KEY.fullmatch(key):
            raise RunInputError(f"--set {item!r}: expected KEY=VALUE with a parameter name as KEY")
        try:
            value = tomllib.loads(f"value = {text}")["value"]
        except tomllib.TOMLDecodeError:
            if not _BARE_WORD.fullmatch(text):
                raise RunInputError(
                    f"--set {key}: expected a number, true/false or a string, got {text!r}"
                ) from None
            value = text
        if isinstance(value, (list, dict)) or not isinstance(value, (bool, int, float, str)):
            raise RunInputError(
                f"--set {key}: expected a number, true/false or a string, got {text!r}"
            )
        if isinstance(value, float) and not math.isfinite(value):
            raise RunInputError(f"--set {key}: expected a finite number, got {text!r}")
        parsed[key] = value
    return parsed


def metrics_json(metrics: Mapping[str, object]) -> str:
    """Metrics as JSON text: numbers as JSON numbers, NaN/inf as ``null``, keys in order."""

    def plain(value: object) -> object:
        if isinstance(value, (bool, np.bool_)):
            return bool(value)
        if isinstance(value, (int, np.integer)):
            return int(value)
        if isinstance(value, (float, np.floating)):
            return float(value) if math.isfinite(value) else None
        return value

    return json.dumps({k: plain(v) for k, v in metrics.items()}, indent=2, allow_nan=False) + "\n"


def format_summary(
    scenario: str,
    controller: str,
    metrics: Mapping[str, Any],
    out: Path | str,
    *,
    perception: str = "oracle",
    faults: str = "none",
) -> str:
    """The summary line, e.g. ``paper/c fuzzy: reached in 14.21 s, path 4.37 m, ...``.

    With a sensor the controller is followed by ``(lidar, faults dropout=0.2)``, e.g.
    ``paper/c fuzzy (lidar): reached in ...``.

    Args:
        scenario: scenario name.
        controller: controller name.
        metrics: the metrics mapping (``outcome``, ``time`` [s], ``path_length`` [m],
            ``min_clearance`` [m]).
        out: the output directory.
        perception: the perception's name (not mentioned when ``oracle``).
        faults: the faults' canonical text (not mentioned when ``none``).
    """
    scenario = _CONTROL.sub(lambda m: repr(m[0])[1:-1], scenario)  # one line, always
    outcome = str(metrics["outcome"])
    verb = "in" if outcome == "reached" else "at"
    how = ""
    if perception != "oracle":
        how = f" ({perception}" + (f", faults {faults})" if faults != "none" else ")")
    return (
        f"{scenario} {controller}{how}: {outcome} {verb} {_quantity(metrics['time'], 2, 's')}, "
        f"path {_quantity(metrics['path_length'], 2, 'm')}, "
        f"min clearance {_quantity(metrics['min_clearance'], 3, 'm')} -> {out}"
    )


def _quantity(value: Any, digits: int, unit: str) -> str:
    """``"14.21 s"``; ``"n/a"`` for a missing or non-finite number (no obstacle: inf)."""
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        return "n/a"
    if not math.isfinite(number):
        return "n/a"
    return f"{number:.{digits}f} {unit}" if abs(number) < 1e9 else f"{number:.3e} {unit}"


def _default_out(scenario: str, controller: str) -> Path:
    """``out/run-<scenario>-<controller>`` with path separators and oddities as ``-``."""
    slug = re.sub(r"[^A-Za-z0-9._-]+", "-", f"{scenario}-{controller}").strip("-.")
    return Path("out") / f"run-{slug or 'episode'}"


def _write(path: Path, writer: Any) -> None:
    """Call ``writer(path)``; an OS error becomes a one-line :class:`RunInputError`."""
    try:
        writer(path)
    except OSError as exc:
        raise RunInputError(f"{path}: cannot write: {exc.strerror or exc}") from None


def _plot(
    trajectory: Trajectory,
    scenario: Scenario,
    controller: str,
    path: Path,
    sensor: str = "oracle",
) -> None:
    figure = plot_trajectory(trajectory, scenario, title=default_title(scenario, controller))
    if sensor != "oracle":
        from fuzzynav.viz.beams import draw_beams_along  # noqa: PLC0415 (matplotlib)

        draw_beams_along(figure.axes[0], trajectory, scenario, sensor, count=3)
    save_figure(figure, path)


def _animate(trajectory: Trajectory, scenario: Scenario, controller: str, path: Path) -> None:
    from fuzzynav.viz.animation import animate  # noqa: PLC0415 (matplotlib only when asked)

    animate([trajectory], scenario, path, titles=[default_title(scenario, controller)])
