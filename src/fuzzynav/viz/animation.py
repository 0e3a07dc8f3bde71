"""Animated GIF of one or more episodes in the same scenario, side by side.

:func:`animate` draws each trajectory in its own panel over the scenario (obstacles to scale
with their robot-radius outline, goal, start) and moves the robot's footprint along it,
leaving a trail. Frames are taken at equal intervals of simulated time; when the episode is
long the animation plays faster than real time so that it has at most ``max_frames``
frames (the speed-up is written in the figure). Frames are drawn by blitting (the static
scene is rendered once) and written with Pillow (a dependency of matplotlib), as
matplotlib's ``PillowWriter`` does, but with one shared palette so that colours do not
flicker and the file stays small.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from fuzzynav.errors import InputValueError
from fuzzynav.scenarios.model import Scenario

__all__ = ["animate", "frame_times"]

#: Frames that repeat the final state, so a looping GIF pauses on the result.
_HOLD_FRAMES = 8
_MARGIN = 0.15  # m around the scene
_COLOURS = ("C0", "C1", "C2", "C4", "C5")


def frame_times(t_end: float, fps: float, max_frames: int) -> tuple[np.ndarray, float]:
    """Simulated instants [s] of the frames and the playback speed-up.

    ``n = min(max_frames, floor(t_end * fps) + 1)`` frames equally spaced over
    ``[0, t_end]``; the speed-up is ``t_end / ((n - 1) / fps)`` (1 = real time).

    Args:
        t_end: duration of the longest episode [s], >= 0.
        fps: frames per second of the GIF, > 0.
        max_frames: upper bound on the number of frames, >= 2.
    """
    n = int(min(max_frames, math.floor(t_end * fps) + 1))
    if n < 2:
        return np.array([0.0, t_end]), 1.0
    times = np.linspace(0.0, t_end, n)
    return times, max(1.0, t_end * fps / (n - 1))


def _write_gif(frames: Sequence[np.ndarray], path: Path, fps: float) -> None:
    """Write RGB frames (each ``(h, w, 3)`` uint8) as a looping GIF at ``fps``.

    The palette (at most 64 colours, no dithering) is computed once from the last frame,
    which shows every artist, and applied to all frames.
    """
    from PIL import Image  # noqa: PLC0415

    last = Image.fromarray(frames[-1])
    palette = last.quantize(colors=64, method=Image.Quantize.MEDIANCUT)
    images = [
        Image.fromarray(f).quantize(palette=palette, dither=Image.Dither.NONE) for f in frames
    ]
    images[0].save(
        path,
        save_all=True,
        append_images=images[1:],
        duration=round(1000.0 / fps),
        loop=0,
        optimize=False,
    )


def _bounds(trajectories: Sequence[Any], scenario: Scenario) -> tuple[float, ...]:
    r = scenario.robot.radius
    xs = [scenario.start.x, scenario.goal.x]
    ys = [scenario.start.y, scenario.goal.y]
    for traj in trajectories:
        xs += [float(np.min(traj["x"])) - r, float(np.max(traj["x"])) + r]
        ys += [float(np.min(traj["y"])) - r, float(np.max(traj["y"])) + r]
    for o in scenario.obstacles:
        xs += [o.x - o.radius - r, o.x + o.radius + r]
        ys += [o.y - o.radius - r, o.y + o.radius + r]
    return min(xs) - _MARGIN, max(xs) + _MARGIN, min(ys) - _MARGIN, max(ys) + _MARGIN


def animate(
    trajectories: Sequence[Any],
    scenario: Scenario,
    path: str | os.PathLike[str],
    *,
    titles: Sequence[str] | None = None,
    fps: float = 10.0,
    max_frames: int = 120,
    dpi: int = 80,
) -> Path:
    """Write an animated GIF of ``trajectories`` (one panel each) in ``scenario``.

    Args:
        trajectories: episodes with columns ``t`` [s], ``x``, ``y`` [m], ``theta`` [rad]
            and an ``outcome``; all run in ``scenario``.
        scenario: the scene (obstacles, robot radius, start, goal).
        path: the ``.gif`` to write (its directory must exist).
        titles: one title per panel (default: the trajectories' controller names).
        fps: frames per second of the GIF, > 0.
        max_frames: at most this many frames (plus a short hold on the last one), >= 2.
        dpi: resolution [dots per inch]; the figure is 4.6 inch wide per panel (7 at least).

    Returns:
        ``path`` as a :class:`~pathlib.Path`.

    Raises:
        InputValueError: no trajectory, titles of the wrong length, ``fps <= 0``,
            ``max_frames < 2`` or a trajectory without rows.
    """
    if len(trajectories) == 0:
        raise InputValueError("animate: expected at least one trajectory, got none")
    if titles is None:
        titles = [
            str(getattr(t, "controller_name", f"run {i}")) for i, t in enumerate(trajectories)
        ]
    if len(titles) != len(trajectories):
        raise InputValueError(
            f"animate: expected {len(trajectories)} titles (one per trajectory), got {len(titles)}"
        )
    if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
        raise InputValueError(f"animate: fps: expected a number > 0, got {fps!r}")
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 2:
        raise InputValueError(f"animate: max_frames: expected an integer >= 2, got {max_frames!r}")
    if any(len(t) == 0 for t in trajectories):
        raise InputValueError("animate: expected trajectories with at least one row")

    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415
    from matplotlib.figure import Figure  # noqa: PLC0415
    from matplotlib.patches import Circle  # noqa: PLC0415

    x0, x1, y0, y1 = _bounds(trajectories, scenario)
    n = len(trajectories)
    width = max(4.6 * n, 7.0)  # inch; a single panel is drawn larger
    height = min(max(width / n * (y1 - y0) / (x1 - x0) + 0.9, 2.4), 6.0)
    fig = Figure(figsize=(width, height), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, n, squeeze=False)[0]
    radius = scenario.robot.radius
    t_end = max(float(np.asarray(t["t"])[-1]) for t in trajectories)
    times, speedup = frame_times(t_end, fps, max_frames)

    movers = []
    crowd: list[Any] = []  # moving obstacles' patches, per panel (docs/dynamic.md)
    plan, moving = None, np.zeros(0, dtype=np.intp)
    if getattr(scenario, "dynamic", False):
        from fuzzynav.viz.moving import centres_at, moving_columns  # noqa: PLC0415

        plan, moving = moving_columns(scenario)
    for k, (ax, traj, title) in enumerate(zip(axes, trajectories, titles, strict=True)):
        colour = _COLOURS[k % len(_COLOURS)]
        if plan is not None:
            for j in moving.tolist():
                r_j = float(plan.radius[0, j])
                crowd.append(ax.add_patch(Circle((0.0, 0.0), r_j, fc="C4", ec="0.25", lw=0.8)))
        for o in scenario.obstacles:
            if o.moving:
                continue
            ax.add_patch(Circle((o.x, o.y), o.radius, fc="0.62", ec="0.25", lw=0.8))
            ax.add_patch(Circle((o.x, o.y), o.radius + radius, fill=False, ec="0.25", lw=0.6,
                                ls=(0, (4, 3))))  # fmt: skip
        goal = scenario.goal
        ax.add_patch(Circle((goal.x, goal.y), goal.tolerance, fc="C3", alpha=0.15, lw=0))
        ax.plot([goal.x], [goal.y], marker="*", ms=11, color="C3", ls="none")
        ax.plot([scenario.start.x], [scenario.start.y], marker="o", ms=5, color="C2", ls="none")
        (trail,) = ax.plot([], [], color=colour, lw=1.5)
        body = Circle((0.0, 0.0), radius, fc="white", ec=colour, lw=1.4, zorder=5)
        ax.add_patch(body)
        (heading,) = ax.plot([], [], color=colour, lw=1.4, zorder=6)
        status = ax.text(0.02, 0.04, "", transform=ax.transAxes, fontsize=8)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(title, fontsize=10)
        ax.grid(lw=0.4, alpha=0.5)
        columns = {c: np.asarray(traj[c], dtype=float) for c in ("t", "x", "y", "theta")}
        movers.append((columns, str(traj.outcome), trail, body, heading, status))
    clock = fig.suptitle("")
    tail = f" (×{speedup:.1f} speed)" if speedup > 1.0 + 1e-9 else ""

    # Blitting: lay out and draw the static scene once, then per frame restore it and draw
    # only the moving artists (a full redraw per frame costs ~10x more).
    dynamic = [a for m in movers for a in m[2:]] + [clock, *crowd]
    for artist in dynamic:
        artist.set_animated(True)
    canvas = fig.canvas
    canvas.draw()
    fig.set_layout_engine("none")  # freeze the constrained layout computed by the draw
    background = canvas.copy_from_bbox(fig.bbox)  # type: ignore[attr-defined]
    frames = []
    for now in [*times, *([times[-1]] * _HOLD_FRAMES)]:
        canvas.restore_region(background)  # type: ignore[attr-defined]
        for columns, outcome, trail, body, heading, status in movers:
            t = columns["t"]
            i = int(np.clip(np.searchsorted(t, now + 1e-9, side="right") - 1, 0, t.size - 1))
            x, y, th = columns["x"][i], columns["y"][i], columns["theta"][i]
            trail.set_data(columns["x"][: i + 1], columns["y"][: i + 1])
            body.center = (x, y)
            heading.set_data([x, x + radius * math.cos(th)], [y, y + radius * math.sin(th)])
            status.set_text(f"{outcome} at {t[-1]:.2f} s" if i == t.size - 1 else "")
        if plan is not None:
            cx, cy = centres_at(plan, moving, np.array([now]))
            for q, patch in enumerate(crowd):
                j = q % moving.shape[0]
                patch.center = (float(cx[0, j]), float(cy[0, j]))
        clock.set_text(f"{scenario.name}: t = {now:5.2f} s{tail}")
        for artist in dynamic:
            fig.draw_artist(artist)
        frames.append(np.asarray(canvas.buffer_rgba())[..., :3].copy())  # type: ignore[attr-defined]
    path = Path(path)
    _write_gif(frames, path, fps)
    return path
