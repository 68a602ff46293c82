"""A car's run as a picture: the plan, the path driven, the body at poses along it.

:func:`plot_car_run` draws the scenario's true world in metres, the planned path of the
rear axle (solid forward, dashed where it reverses, cusps marked), the path the car
drove, the body's outline at intervals and at every cusp, the start and the goal, and
a legend below. :func:`animate_car_run` makes a GIF of the same picture with the body
driving along (its trail so far, the time and the speed in the title).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon

from navlab.viz._layout import fit_legend, fit_titles, font_pt

__all__ = ["animate_car_run", "plot_car_run"]

_FORWARD = "#1f77b4"
_REVERSE = "#8e44ad"
_DRIVEN = "#e67e22"
_BODY = "#555555"


def plot_car_run(scen: Any, run: Any, path: str | os.PathLike[str] | None = None, *,
                 width: float = 8.0, dpi: float = 100, bodies: bool = True) -> Figure:
    """The car's run over its world (see the module notes).

    ``bodies=False`` leaves the body's outlines along the drive out (the animation
    draws one that moves).
    """
    from navlab.viz.plot import save_figure

    world = scen.world()
    f = world.frame
    xmin, xmax, ymin, ymax = f.extent
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
    axes_w = width - 0.7
    fig = Figure(figsize=(width, max(1.8, axes_w * min(aspect, 1.4)) + 1.2), dpi=dpi,
                 layout="constrained")
    ax = fig.add_subplot()
    true, known = world.true.occupancy, world.known.occupancy
    img = np.ones((*true.shape, 3))
    img[known] = 0.2
    img[true & ~known] = (0.75, 0.35, 0.3)
    ax.imshow(img, origin="upper", extent=(xmin, xmax, ymin, ymax), interpolation="nearest",
              zorder=0)
    handles: list[Any] = [Patch(facecolor="0.2", label="obstacle")]
    if (true & ~known).any():
        handles.append(Patch(facecolor=(0.75, 0.35, 0.3), label="obstacle not on the map"))
    car = scen.robot
    body = car.footprint
    if run.poses is not None:
        p, d = run.poses, run.directions
        for k in range(1, len(p)):
            ax.plot(p[k - 1:k + 1, 0], p[k - 1:k + 1, 1], color=_FORWARD if d[k] > 0 else _REVERSE,
                    ls="-" if d[k] > 0 else "--", lw=1.6, zorder=3)
        handles.append(Line2D([], [], color=_FORWARD, lw=1.6, label="plan, forward"))
        if (d < 0).any():
            handles.append(Line2D([], [], color=_REVERSE, lw=1.6, ls="--", label="plan, reverse"))
        cusp = np.flatnonzero(np.diff(d.astype(int)) != 0)
        if len(cusp):
            ax.plot(p[cusp, 0], p[cusp, 1], "D", ms=6, mfc="white", mec="black", zorder=5)
            handles.append(Line2D([], [], ls="", marker="D", mfc="white", mec="black",
                                  label="cusp"))
    tr = run.trajectory
    if bodies:
        ax.plot(tr[:, 1], tr[:, 2], color=_DRIVEN, lw=1.0, zorder=4)
        handles.append(Line2D([], [], color=_DRIVEN, lw=1.0, label="driven (rear axle)"))
    else:
        handles.append(Line2D([], [], color="black", lw=1.4, label="driven so far"))
    # the body every ~ its length along the drive, at every stop, and at the end
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(tr[:, 1:3], axis=0).T))])
    marks = [0]
    for i in range(1, len(tr)):
        stop = abs(tr[i, 4]) < 1e-9 < abs(tr[i - 1, 4])
        if s[i] - s[marks[-1]] >= car.length or stop:
            marks.append(i)
    marks.append(len(tr) - 1)
    if bodies:
        for i in sorted(set(marks)):
            ax.add_patch(Polygon(body.outline((tr[i, 1], tr[i, 2], tr[i, 3]), y_down=False),
                                 closed=True, fill=False, ec=_BODY, lw=0.7, alpha=0.6,
                                 zorder=4))
        handles.append(Patch(facecolor="none", edgecolor=_BODY, label="body along the drive"))
    else:
        handles.append(Patch(facecolor=_BODY, alpha=0.5, edgecolor="black", label="the car"))
    for pose, color, label in (((scen.start[0], scen.start[1], scen.heading), "tab:green",
                                "start"),
                               ((scen.goal[0], scen.goal[1], scen.goal_heading), "tab:red",
                                "goal pose")):
        ax.add_patch(Polygon(body.outline(pose, y_down=False), closed=True, fill=True,
                             fc=color, alpha=0.25, ec=color, lw=1.5, zorder=6))
        ax.annotate("", xy=(pose[0] + 0.6 * car.length * math.cos(pose[2]),
                            pose[1] + 0.6 * car.length * math.sin(pose[2])),
                    xytext=(pose[0], pose[1]),
                    arrowprops={"arrowstyle": "->", "color": color, "lw": 1.5}, zorder=7)
        handles.append(Patch(facecolor=color, alpha=0.4, edgecolor=color, label=label))
    for e in run.events:
        if e["kind"] == "collision":
            ax.plot(*e["where"], "x", color="red", ms=10, mew=2, zorder=8)
    if run.collisions:
        handles.append(Line2D([], [], ls="", marker="x", color="red", mew=2, label="collision"))
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=font_pt(ax))
    ax.set_ylabel("y (m)", fontsize=font_pt(ax))
    ax.tick_params(labelsize=font_pt(ax))
    ax.set_title(f"{scen.name}: car {car.length:g} x {car.width:g} m, hybrid-astar + "
                 f"{scen.controller}\n{run.reason} in {run.time_s:.1f} s, {run.cusps_driven} "
                 f"cusps, {run.collisions} collisions", fontsize=font_pt(ax))
    fit_titles(fig)
    fit_legend(fig, handles, fontsize=font_pt(fig), max_ncols=4)
    if path is not None:
        save_figure(fig, path)
    return fig


def animate_car_run(scen: Any, run: Any, path: str | os.PathLike[str], *, fps: float = 10.0,
                    max_frames: int = 120, width: float = 6.4, dpi: float = 100) -> Path:
    """Write a GIF of the car's run, at most ``max_frames`` frames (atomically)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    from navlab.core.errors import InvalidOption

    target = Path(path)
    if target.suffix.lower() != ".gif":
        raise InvalidOption(f"--gif {target}: use a .gif file name")
    fig = plot_car_run(scen, run, width=width, dpi=dpi, bodies=False)
    ax = fig.axes[0]
    tr = run.trajectory
    frames = np.unique(np.linspace(0, len(tr) - 1, min(max_frames, len(tr))).astype(int))
    body = scen.robot.footprint
    car = Polygon(body.outline((tr[0, 1], tr[0, 2], tr[0, 3]), y_down=False), closed=True,
                  fc=_BODY, alpha=0.5, ec="black", lw=1.2, zorder=9)
    ax.add_patch(car)
    (trail,) = ax.plot([], [], color="black", lw=1.4, zorder=9)
    canvas = FigureCanvasAgg(fig)
    images = []
    for i, k in enumerate(frames):
        car.set_xy(body.outline((tr[k, 1], tr[k, 2], tr[k, 3]), y_down=False))
        trail.set_data(tr[:k + 1, 1], tr[:k + 1, 2])
        ax.set_title(f"{scen.name}: t = {tr[k, 0]:5.1f} s, v = {tr[k, 4]:+.2f} m/s, steering "
                     f"{math.degrees(tr[k, 5]):+.0f} deg", fontsize=font_pt(ax))
        canvas.draw()
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy()))
        if i == 0:
            fig.set_layout_engine("none")   # the first frame's layout holds for all
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.stem}.tmp.gif")
    try:
        images[0].save(tmp, save_all=True, append_images=images[1:],
                       duration=round(1000 / fps), loop=0)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target
