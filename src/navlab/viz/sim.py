r"""Pictures of simulated runs: the trajectory over the map, and an animation.

:func:`plot_run` draws one or more runs of one scenario, in metres:

* the known map's obstacles dark; obstacles that only the true world has (the
  scenario's additions) in brick red, obstacles the map shows that are not there
  hatched; cells the robot learned (its known map at the end) outlined in blue;
* each global plan as a thin line (older plans fainter), the last one dashed bold;
* the trajectory coloured by speed, with the robot's disc at the end, collisions as
  crosses, the moving obstacles' tracks dotted and their final discs;
* the scans kept at chosen moments as small dots;
* start and goal;
* unknown cells of the known map (grey in a ROS PGM) in their own shade, mid grey
  where they were planned as blocked, light grey where free, named in the legend.

:func:`animate_run` writes a GIF: the robot (its own colour, drawn no smaller than a
hundredth of the view so that it shows on a large map), its scan's beams and returns,
the true moving obstacles, the robot's tracks of them (dashed outline, id, a velocity
arrow of one second and the predicted discs one, two and three seconds ahead, fading),
the known map as it learns (the log-odds map's occupancy probability in grey levels),
and (for the DWA) the candidate curves of the dynamic window, the admissible ones in
green, the others in grey, the chosen one in bold.

With several runs (``--compare``), each run's trajectory has its own colour and dash
pattern (overlapping ones stay apart), and at each collision the moving obstacles are
drawn where they were at that moment, outlined in the colour of the run that hit.

Both frame a view of the map (:mod:`navlab.viz.view`): by default the known region with
the trajectories, plans and goal, plus a margin; ``view="path"`` frames the
trajectories, plans and goal alone, ``view="full"`` the whole map. The legend sits
below the map in as many columns as fit; on a map much wider than tall the speed
colour bar lies under the map, else beside it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption
from navlab.sim.navigator import SimRun
from navlab.viz._layout import (
    fit_legend,
    fit_titles,
    font_pt,
    unknown_colors,
    unknown_handles,
)
from navlab.viz.plot import FREE_COLOR, GOAL_COLOR, OBSTACLE_COLOR, START_COLOR, save_figure
from navlab.viz.view import View, view_box

__all__ = ["animate_run", "plot_run", "run_colors"]

ADDED_COLOR = "#b03a2e"
REMOVED_COLOR = "#d9d9d9"
LEARNED_COLOR = "#2f6fb0"
PLAN_COLOR = "#ff7f0e"
MOVING_COLOR = "#8e44ad"
SCAN_COLOR = "#17becf"
ROBOT_COLOR = "#e6007e"
TRACK_COLOR = "#4a235a"
_DASHES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1, 1, 1, 1, 1)))
_RUN_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
               "#bcbd22")


def run_colors(n: int) -> list[str]:
    """Distinct line colours for ``n`` runs on one picture."""
    return [_RUN_COLORS[i % len(_RUN_COLORS)] for i in range(n)]


def _extent(run: SimRun, view: View | None = None) -> tuple[float, float, float, float]:
    assert run.world is not None
    if view is not None:
        return view.world_extent(run.world.known)
    xmin, xmax, ymin, ymax = run.world.frame.extent
    return xmin, xmax, ymin, ymax


def run_view(runs: Sequence[SimRun], view: str | View = "known") -> View:
    """The view of the runs' map (:func:`navlab.viz.view.view_box`) that shows them.

    The trajectories, every global plan and the goal are always in view.
    """
    if isinstance(view, View):
        return view
    first = runs[0]
    w = first.world
    assert w is not None
    pts: list[Any] = []
    for r in runs:
        if len(r.trajectory):
            pts.append(w.frame.to_cell(r.trajectory[:, 1:3]))
        pts.append(w.frame.to_cell(np.asarray(r.goal, dtype=float)))
        for pl in r.plans:
            if pl.found and len(pl.path_xy):
                pts.append(w.frame.to_cell(pl.path_xy))
    return view_box(w.known, view, points=pts)


def _background(run: SimRun, view: View | None = None) -> NDArray[np.float64]:
    w = run.world
    assert w is not None
    sl = view.slices if view is not None else (slice(None), slice(None))
    known = w.known.occupancy[sl]
    true = w.true.occupancy[sl]
    rgba = np.empty((*known.shape, 4))
    rgba[...] = to_rgba(FREE_COLOR)
    rgba[known & ~true] = to_rgba(REMOVED_COLOR)
    rgba[true & ~known] = to_rgba(ADDED_COLOR)
    rgba[known & true] = to_rgba(OBSTACLE_COLOR)
    if w.known.unknown is not None:
        # unknown cells of the map in their own shade (where the truth adds nothing)
        unk = w.known.unknown[sl] & ~(true & ~known)
        rgba[unk] = unknown_colors(w.known)[sl][unk]
    return rgba


def _draw_world(ax: Any, run: SimRun, *, learned: NDArray[np.bool_] | None = None,
                view: View | None = None) -> None:
    ext = _extent(run, view)
    sl = view.slices if view is not None else (slice(None), slice(None))
    ax.imshow(_background(run, view), origin="upper", extent=ext, interpolation="nearest",
              zorder=0)
    w = run.world
    assert w is not None
    if learned is not None and learned[sl].any():
        # cells the robot knows as obstacles that its map did not have
        part = learned[sl]
        overlay = np.zeros((*part.shape, 4))
        overlay[part] = to_rgba(LEARNED_COLOR, 0.55)
        ax.imshow(overlay, origin="upper", extent=ext, interpolation="nearest", zorder=1)
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=font_pt(ax))
    ax.set_ylabel("y (m)", fontsize=font_pt(ax))
    ax.tick_params(labelsize=font_pt(ax))


def _map_handles(run: SimRun, view: View, learned: NDArray[np.bool_] | None) -> list[Any]:
    """Legend entries for the map layers in view."""
    w = run.world
    assert w is not None
    sl = view.slices
    known, true = w.known.occupancy[sl], w.true.occupancy[sl]
    mask = np.zeros(w.known.shape, dtype=bool)
    mask[sl] = True
    return [
        Patch(color=OBSTACLE_COLOR, label="obstacles on the map"),
        *([Patch(color=ADDED_COLOR, label="not on the map (true world only)")]
          if (true & ~known).any() else []),
        *([Patch(color=REMOVED_COLOR, label="on the map, not there")]
          if (known & ~true).any() else []),
        *unknown_handles(w.known, mask),
        *([Patch(color=LEARNED_COLOR, alpha=0.55, label="learned by the robot")]
          if learned is not None and learned[sl].any() else []),
    ]


def _draw_probability(ax: Any, run: SimRun, prob: NDArray[np.uint8] | None,
                      view: View | None) -> bool:
    """The observed layer's occupancy probability, in grey levels, where it is above 1/2.

    Cells off the given map's obstacles whose probability (0-255) exceeds 128 are drawn
    from light (barely) to dark grey (sure); returns whether any was.
    """
    if prob is None or run.world is None:
        return False
    sl = view.slices if view is not None else (slice(None), slice(None))
    raw = prob[sl]
    p = raw.astype(np.float64) / 255.0
    show = (raw > 128) & ~run.world.known.occupancy[sl]     # 128: never seen (one half)
    if not show.any():
        return False
    grey = np.zeros((*p.shape, 4))
    level = np.clip((p - 0.5) * 2.0, 0.0, 1.0)
    grey[..., :3] = (0.75 - 0.6 * level)[..., None]
    grey[..., 3] = np.where(show, 0.35 + 0.55 * level, 0.0)
    ax.imshow(grey, origin="upper", extent=_extent(run, view), interpolation="nearest",
              zorder=1)
    return True


def _draw_tracks(ax: Any, moving: Any, fontsize: float) -> None:
    """The robot's predicted moving obstacles: outline, id, velocity arrow, the future.

    The predicted discs 1, 2 and 3 s ahead (radius grown by the prediction's growth)
    fade with time ahead; the arrow shows one second of motion.
    """
    for k in range(len(moving)):
        (x, y), (vx, vy) = moving.xy[k], moving.v[k]
        r, g = float(moving.radius[k]), float(moving.growth[k])
        for tau, alpha in ((1.0, 0.22), (2.0, 0.12), (3.0, 0.06)):
            ax.add_patch(Circle((x + vx * tau, y + vy * tau), r + g * tau, color=TRACK_COLOR,
                                alpha=alpha, lw=0, zorder=4))
        ax.add_patch(Circle((x, y), r, fill=False, ec=TRACK_COLOR, lw=1.3, ls="--", zorder=6))
        if math.hypot(vx, vy) > 1e-6:
            ax.annotate("", (x + vx, y + vy), (x, y), zorder=7,
                        arrowprops={"arrowstyle": "->", "color": TRACK_COLOR, "lw": 1.4})
        ax.annotate(str(int(moving.ids[k])), (x, y), xytext=(0, 7),
                    textcoords="offset points", ha="center", va="bottom", color=TRACK_COLOR,
                    fontsize=fontsize, zorder=8)


#: the other robots of a fleet (``robots:``), one colour each
OTHER_ROBOT_COLORS = ("#8c564b", "#1a237e", "#7f7f00", "#bf5b17", "#5c5c5c", "#2e7d32")


def _people(w: Any) -> list[Any]:
    """The world's moving obstacles that are people (a fleet's other robots apart)."""
    from navlab.sim.agents import RobotDisc

    return [m for m in w.moving if not isinstance(m, RobotDisc)]


def _others(run: SimRun) -> list[tuple[str, SimRun, dict[str, Any], str]]:
    """A fleet's other robots: ``(name, run, summary, colour)`` each."""
    return [(rb["name"], r, rb, OTHER_ROBOT_COLORS[k % len(OTHER_ROBOT_COLORS)])
            for k, (r, rb) in enumerate(zip(run.fleet_runs[1:], run.robots[1:], strict=True))]


def _trajectory_segments(
    traj: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    pts = traj[:, 1:3]
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    speed = np.abs(traj[:-1, 4]) if traj.shape[0] > 1 else np.zeros(0)
    return segs, speed


def plot_run(runs: SimRun | Sequence[SimRun], path: str | os.PathLike[str] | None = None, *,
             title: str | None = None, width: float = 8.0, dpi: float = 100,
             view: str | View = "known") -> Figure:
    """The trajectory (or the trajectories, one colour each) over the scenario's map.

    Parameters
    ----------
    runs : SimRun or sequence of SimRun
        Runs of one scenario (different controllers or seeds).
    path : str or PathLike, optional
        Write the figure there (atomically).
    title : str, optional
    width : float
        Figure width, inches (at the default dpi, 800 pixels: the docs' width).
    dpi : float
    view : {"known", "full", "path"} or View, default "known"
        The part of the map to frame (see the module notes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    items = [runs] if isinstance(runs, SimRun) else list(runs)
    if not items:
        raise InvalidOption("plot_run needs at least one run")
    first = items[0]
    v = run_view(items, view)
    xmin, xmax, ymin, ymax = _extent(first, v)
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
    single = len(items) == 1
    wide = aspect < 0.45
    # the map's axes fill the width (less the colour bar beside it); titles and labels 1.2 in
    axes_w = width - 0.7 - (1.0 if single and not wide else 0.0)
    fig = Figure(figsize=(width, max(1.6, axes_w * min(aspect, 1.6)) + 1.2
                          + (0.6 if single and wide else 0.0)), dpi=dpi,
                 layout="constrained")
    ax = fig.add_subplot()
    learned = None
    if single and first.known_final is not None and first.world is not None:
        learned = first.known_final.occupancy & ~first.world.known.occupancy
    _draw_world(ax, first, learned=learned, view=v)
    probability = single and _draw_probability(ax, first, first.probability_final, v)
    colors = run_colors(len(items))
    handles: list[Any] = []
    if single:
        # plans
        n = len(first.plans)
        for k, pl in enumerate(first.plans):
            if not pl.found or len(pl.path_xy) == 0:
                continue
            last = k == n - 1
            ax.plot(pl.path_xy[:, 0], pl.path_xy[:, 1], color=PLAN_COLOR,
                    lw=1.8 if last else 1.0, ls="--" if last else "-",
                    alpha=1.0 if last else 0.35 + 0.4 * (k + 1) / max(n, 1), zorder=3)
        if any(p.found for p in first.plans):
            handles.append(Line2D([], [], color=PLAN_COLOR, lw=1.5, ls="--",
                                  label=f"global plans ({n})"))
        # scans
        for _t, scan in first.scans:
            p = scan.points()
            ax.scatter(p[:, 0], p[:, 1], s=1.2, color=SCAN_COLOR, alpha=0.6, zorder=2,
                       linewidths=0)
        if first.scans:
            handles.append(Line2D([], [], color=SCAN_COLOR, marker=".", ls="none",
                                  label=f"scans ({len(first.scans)} kept)"))
        segs, speed = _trajectory_segments(first.trajectory)
        if len(segs):
            vmax = max(float(speed.max()), 1e-6)
            lc = LineCollection(list(segs), cmap="viridis", linewidths=2.2, zorder=4)
            lc.set_array(speed / vmax)
            ax.add_collection(lc)
            if wide:
                cb = fig.colorbar(lc, ax=ax, location="bottom", shrink=0.5, aspect=40,
                                  pad=0.02)
            else:
                cb = fig.colorbar(lc, ax=ax, shrink=0.8, pad=0.01)
            cb.set_label(f"speed (0 to {vmax:.2f} m/s)", fontsize=font_pt(fig))
            cb.ax.tick_params(labelsize=font_pt(fig))
            cb.set_ticks([0, 1], labels=["0", f"{vmax:.2f}"])
        if first.robots:
            handles.append(Line2D([], [], color="#21918c", lw=2.2,
                                  label=f"{first.robots[0]['name']} (coloured by speed): "
                                  f"{first.robots[0]['reason']}"))
        for name, other, rb, col in _others(first):
            tr = other.trajectory
            ax.plot(tr[:, 1], tr[:, 2], color=col, lw=1.8, ls="--", zorder=4)
            ax.plot(tr[0, 1], tr[0, 2], marker="o", ms=7, color=col, mec="black", zorder=8,
                    ls="none")
            ax.plot(other.goal[0], other.goal[1], marker="*", ms=12, color=col, mec="black",
                    zorder=8, ls="none")
            ax.add_patch(Circle((tr[-1, 1], tr[-1, 2]), other.radius, fill=False, ec=col,
                                lw=1.2, zorder=5))
            handles.append(Line2D([], [], color=col, lw=1.8, ls="--", marker="*", ms=9,
                                  mec="black", label=f"{name}: {rb['reason']} (start o, "
                                  f"goal *)"))
    else:
        for n, (run, col) in enumerate(zip(items, colors, strict=True)):
            tr = run.trajectory
            ls = _DASHES[n % len(_DASHES)]
            ax.plot(tr[:, 1], tr[:, 2], color=col, lw=2.0, ls=ls, zorder=4)
            handles.append(Line2D([], [], color=col, lw=2.0, ls=ls,
                                  label=f"{run.controller}"
                                  + (f" + {run.planner}" if run.planner != "none" else "")
                                  + f" (seed {run.seed}): {run.reason}"))
    for n_run, (run, col) in enumerate(zip(items, colors, strict=True)):
        tr = run.trajectory
        end = tr[-1]
        ax.add_patch(Circle((end[1], end[2]), run.radius, fill=False,
                            ec=col if not single else "black", lw=1.2, zorder=5))
        for ev in run.events:
            if ev["kind"] == "collision":
                k = int(np.searchsorted(tr[:, 0], ev["t"], side="right")) - 1
                k = min(max(k + 1, 0), len(tr) - 1)
                ax.plot(tr[k, 1], tr[k, 2], marker="x", ms=11, mew=2.5, color="red", zorder=7)
                if run.world is not None and run.world.moving:
                    # every moving obstacle where it was at the collision
                    for m in run.world.moving:
                        q = m.position(float(ev["t"]))
                        ax.add_patch(Circle((q[0], q[1]), m.radius, fill=False, lw=1.4,
                                            ls="--", ec=col, zorder=6))
                    ax.annotate(f"{ev['t']:.1f} s", (tr[k, 1], tr[k, 2]),
                                xytext=(6, 6 + 11 * n_run), textcoords="offset points", color=col,
                                fontsize=font_pt(fig, 8), zorder=8)
    # moving obstacles: their tracks over the run and where they are at its end
    w = first.world
    assert w is not None
    people = _people(w)
    if people:
        tmax = max(r.time_s for r in items)
        ts = np.linspace(0.0, tmax, 200)
        for m in people:
            tr = np.array([m.position(t) for t in ts])
            ax.plot(tr[:, 0], tr[:, 1], ls=":", color=MOVING_COLOR, lw=1.2, zorder=3)
            q = m.position(tmax)
            ax.add_patch(Circle((q[0], q[1]), m.radius, color=MOVING_COLOR, alpha=0.45,
                                zorder=5))
        handles.append(Patch(color=MOVING_COLOR, alpha=0.45,
                             label=f"moving obstacles ({len(people)}) at the end, dotted tracks"))
    tr0 = first.trajectory
    ax.plot(tr0[0, 1], tr0[0, 2], marker="o", ms=9, color=START_COLOR, mec="black", zorder=8,
            ls="none")
    ax.plot(first.goal[0], first.goal[1], marker="*", ms=15, color=GOAL_COLOR, mec="black",
            zorder=8, ls="none")
    handles = [
        *_map_handles(first, v, learned),
        *handles,
        Line2D([], [], marker="o", color=START_COLOR, mec="black", ls="none",
               label="start" + (f" ({first.robots[0]['name']})" if first.robots else "")),
        Line2D([], [], marker="*", color=GOAL_COLOR, mec="black", ls="none", ms=12,
               label="goal" + (f" ({first.robots[0]['name']})" if first.robots else "")),
    ]
    if any(ev["kind"] == "collision" for r in items for ev in r.events):
        handles.append(Line2D([], [], marker="x", color="red", mew=2.5, ls="none",
                              label="collision"))
        if w.moving:
            handles.append(Circle((0, 0), 1, fill=False, ls="--", ec="black",
                                  label="moving obstacles at a collision"))
    if probability:
        handles.append(Patch(fc="#555555", ec="none", alpha=0.7,
                             label="learned: occupancy probability (darker: surer)"))
    if title is None:
        if single and first.robots:
            r = first
            arrived = sum(1 for rb in r.robots if rb["success"])
            title = (f"{r.scenario}: {len(r.robots)} robots, {r.controller}"
                     + (f" + {r.planner}" if r.planner != "none" else " alone")
                     + f", seed {r.seed}: {arrived} of {len(r.robots)} reached their goals, "
                     f"{sum(rb['collisions'] for rb in r.robots)} collisions")
        elif single:
            r = first
            title = (f"{r.scenario}: {r.controller}"
                     + (f" + {r.planner}" if r.planner != "none" else " alone")
                     + f", seed {r.seed}: {r.reason} in {r.time_s:.1f} s, "
                     f"{r.path_length_m:.2f} m, {r.replans} re-plans, "
                     f"{r.collisions} collisions")
        else:
            title = f"{first.scenario}: {len(items)} runs"
    ax.set_title(title, fontsize=font_pt(fig, 11))
    fit_titles(fig)
    fit_legend(fig, handles, fontsize=font_pt(fig), max_ncols=3)
    if path is not None:
        save_figure(fig, path)
    return fig


def _arc_points(x: float, y: float, th: float, v: float, w: float, horizon: float,
                n: int = 12) -> NDArray[np.float64]:
    ts = np.linspace(0.0, horizon, n)
    if abs(w) < 1e-9:
        return np.column_stack([x + v * ts * math.cos(th), y + v * ts * math.sin(th)])
    r = v / w
    a = th + w * ts
    return np.column_stack([x + r * (np.sin(a) - math.sin(th)), y - r * (np.cos(a) - math.cos(th))])


def _candidate_arc(run: SimRun, x: float, y: float, th: float, c: NDArray[np.float64],
                   hz: float, dist: float = math.inf) -> NDArray[np.float64]:
    """A candidate's curve over the horizon, cut where it first meets an obstacle."""
    speed = math.hypot(c[0], c[1]) if _holonomic(run) else abs(c[0])
    if speed > 0 and math.isfinite(dist):
        hz = min(hz, dist / speed)
    if not _holonomic(run):
        return _arc_points(x, y, th, c[0], c[1], hz)
    return np.array([[x, y], [x + c[0] * hz, y + c[1] * hz]])


class _Animation:
    """The GIF's figure and its frames: ``draw(k)`` draws trajectory sample ``k``."""

    def __init__(self, run: SimRun, *, max_frames: int, width: float, dpi: float,
                 view: str | View) -> None:
        w = run.world
        assert w is not None
        self.run = run
        traj = run.trajectory
        n = len(traj)
        every = max(1, math.ceil(n / max_frames))
        frames = list(range(0, n, every))
        if frames[-1] != n - 1:
            frames.append(n - 1)
        self.frames = frames
        self.view = run_view([run], view)
        xmin, xmax, ymin, ymax = _extent(run, self.view)
        aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
        self.fig = Figure(figsize=(width, max(1.6, (width - 0.7) * min(aspect, 1.6)) + 1.0),
                          dpi=dpi, layout="constrained")
        self.ax = self.fig.add_subplot()
        self.known0 = w.known.occupancy.copy()
        self.learned = np.zeros_like(self.known0)
        self.changes = list(run.known_changes)
        self.ci = 0
        self.scans = dict(run.scans)
        self.frame_scans = dict(run.frame_scans)
        self.predicted = dict(run.predicted)
        self.tracked_any = any(len(m) for _t, m in run.predicted)
        self.prob = list(run.probability_record)
        self.pi = -1
        # the robot drawn no smaller than a hundredth of the view's diagonal
        self.robot_r = max(run.radius, 0.01 * math.hypot(xmax - xmin, ymax - ymin))
        has_dwa = any(d is not None and "candidates" in d for d in run.debug)
        learned_any = any(len(ch) and ch[:, 2].astype(bool).any() for _t, ch in self.changes)
        mask = np.zeros(w.known.shape, dtype=bool)
        mask[self.view.slices] = True
        handles: list[Any] = [
            Patch(color=OBSTACLE_COLOR, label="obstacles on the map"),
            *([Patch(color=ADDED_COLOR, label="not on the map (true world only)")]
              if (w.true.occupancy & ~w.known.occupancy)[self.view.slices].any() else []),
            *unknown_handles(w.known, mask),
            *([Patch(color=LEARNED_COLOR, alpha=0.55, label="learned by the robot")]
              if learned_any and not run.probability_record else []),
            Line2D([], [], color=ROBOT_COLOR, marker="o", ms=8, ls="none", alpha=0.7,
                   label=run.robots[0]["name"] if run.robots else "robot"),
            Line2D([], [], color="#1f77b4", lw=1.6, label="trajectory"),
            Line2D([], [], color=PLAN_COLOR, lw=1.2, ls="--", label="global plan"),
            *([Line2D([], [], color=SCAN_COLOR, marker=".", lw=0.6, label="scan: beams, returns")]
              if self.scans or self.frame_scans else []),
            *([Patch(color=MOVING_COLOR, alpha=0.6, label="moving obstacle (true)")]
              if _people(w) else []),
            *[Line2D([], [], color=col, marker="o", ms=8, ls="--", alpha=0.7,
                     label=f"{name} (its own stack)") for name, _r, _rb, col in _others(run)],
            *([Line2D([], [], color=TRACK_COLOR, ls="--", marker=">", ms=5,
                      label="tracked: id, 1 s of velocity, 1-3 s ahead")]
              if self.tracked_any else []),
            *([Patch(fc="#555555", alpha=0.7, label="learned: occupancy probability")]
              if self.prob and learned_any else []),
            *([Line2D([], [], color="#2ca02c", lw=0.8, label="DWA: admissible"),
               Line2D([], [], color="#b0b0b0", lw=0.8, label="DWA: not admissible"),
               Line2D([], [], color="#006400", lw=2.2, label="DWA: chosen")]
              if has_dwa else []),
            Line2D([], [], marker="*", color=GOAL_COLOR, mec="black", ls="none", ms=10,
                   label="goal"),
        ]
        fit_legend(self.fig, handles, fontsize=font_pt(self.fig), max_ncols=3)

    def draw(self, k: int) -> None:
        """Draw the frame of trajectory sample ``k`` (frames must come in time order)."""
        run, ax = self.run, self.ax
        w = run.world
        assert w is not None
        traj = run.trajectory
        t = traj[k, 0]
        while self.ci < len(self.changes) and self.changes[self.ci][0] <= t:
            ch = self.changes[self.ci][1]
            self.learned[ch[:, 1], ch[:, 0]] = ch[:, 2].astype(bool)
            self.ci += 1
        ax.clear()
        while self.pi + 1 < len(self.prob) and self.prob[self.pi + 1][0] <= t + 1e-9:
            self.pi += 1
        if self.prob:
            _draw_world(ax, run, view=self.view)
            if self.pi >= 0:
                _draw_probability(ax, run, self.prob[self.pi][1], self.view)
        else:
            _draw_world(ax, run, learned=self.learned & ~self.known0, view=self.view)
        ax.plot(traj[:k + 1, 1], traj[:k + 1, 2], color="#1f77b4", lw=1.6, zorder=4)
        plan = None
        for pl in run.plans:
            if pl.t <= t and pl.found:
                plan = pl
        if plan is not None:
            ax.plot(plan.path_xy[:, 0], plan.path_xy[:, 1], color=PLAN_COLOR, lw=1.2,
                    ls="--", zorder=3)
        x, y, th = traj[k, 1], traj[k, 2], traj[k, 3]
        dbg = run.debug[k] if k < len(run.debug) else None
        if dbg is not None and "candidates" in dbg:
            c = dbg["candidates"]
            ok = dbg["admissible"]
            hz = dbg["horizon"]
            dist = dbg.get("dist", np.full(len(c), np.inf))
            stride = max(1, len(c) // 160)
            idx = range(0, len(c), stride)
            # one collection for the window's curves (a plot call each is slow)
            ax.add_collection(LineCollection(
                [_candidate_arc(run, x, y, th, c[j], hz, float(dist[j])) for j in idx],
                colors=["#2ca02c" if ok[j] else "#b0b0b0" for j in idx], linewidths=0.5,
                alpha=0.6, zorder=3))
            kc = dbg["chosen"]
            arc = _candidate_arc(run, x, y, th, c[kc], hz, float(dist[kc]))
            ax.plot(arc[:, 0], arc[:, 1], lw=2.2, color="#006400", zorder=5)
        # this period's scan (recorded runs), else the latest kept one: beams and returns
        scan = self.frame_scans.get(float(t))
        if scan is None:
            ks = [st for st in self.scans if st <= t]
            scan = self.scans[max(ks)] if ks else None
        if scan is not None:
            p = scan.points()
            if len(p):
                every = max(1, len(p) // 120)
                o = np.asarray(scan.origin, dtype=np.float64)
                ax.add_collection(LineCollection(
                    [np.array([o, q]) for q in p[::every]], colors=SCAN_COLOR, linewidths=0.4,
                    alpha=0.35, zorder=2))
                ax.scatter(p[:, 0], p[:, 1], s=3, color=SCAN_COLOR, zorder=2, linewidths=0)
        for m in _people(w):
            q = m.position(t)
            ax.add_patch(Circle((q[0], q[1]), m.radius, color=MOVING_COLOR, alpha=0.6,
                                zorder=5))
        for _name, other, _rb, col in _others(run):
            tr = other.trajectory
            j = max(int(np.searchsorted(tr[:, 0], t, side="right")) - 1, 0)
            ax.plot(tr[:j + 1, 1], tr[:j + 1, 2], color=col, lw=1.2, ls="--", zorder=4)
            ax.add_patch(Circle((tr[j, 1], tr[j, 2]), max(other.radius, self.robot_r),
                                color=col, alpha=0.7, zorder=6))
            ax.plot([tr[j, 1], tr[j, 1] + self.robot_r * math.cos(tr[j, 3])],
                    [tr[j, 2], tr[j, 2] + self.robot_r * math.sin(tr[j, 3])],
                    color="black", lw=1.0, zorder=7)
            ax.plot(other.goal[0], other.goal[1], marker="*", ms=11, color=col,
                    mec="black", zorder=8, ls="none")
        mv = self.predicted.get(float(t))
        if mv is not None and len(mv):
            _draw_tracks(ax, mv, font_pt(self.fig, 8))
        rr = self.robot_r
        ax.add_patch(Circle((x, y), rr, color=ROBOT_COLOR, alpha=0.7, zorder=6))
        ax.plot([x, x + rr * math.cos(th)], [y, y + rr * math.sin(th)],
                color="black", lw=1.2, zorder=7)
        ax.plot(run.goal[0], run.goal[1], marker="*", ms=13, color=GOAL_COLOR,
                mec="black", zorder=8, ls="none")
        # the title at its longest (the time with every digit) fits the frame's width
        head = f"{run.scenario}: {run.controller}" + (
            f" + {run.planner}" if run.planner != "none" else "")
        size = font_pt(self.fig, 11)
        room = 0.9 * self.fig.get_figwidth() * 72.0 / (0.55 * size)   # characters that fit
        tail = f"   t = {t:5.1f} s"
        if len(head) + len(tail) > room:
            head = head[:max(int(room) - len(tail) - 1, 8)] + "\u2026"
        ax.set_title(head + tail, fontsize=size)


def animate_run(run: SimRun, path: str | os.PathLike[str], *, fps: float = 10.0,
                max_frames: int = 150, width: float = 6.4, dpi: float = 100,
                view: str | View = "known") -> Path:
    """Write a GIF of the run (see the module notes); at most ``max_frames`` frames.

    The run needs ``record=True`` for the DWA's candidate curves and the map's learning.
    ``view`` frames a part of the map, as in :func:`plot_run` (the same for every frame).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    target = Path(path)
    if target.suffix.lower() != ".gif":
        raise InvalidOption(f"--gif {target}: use a .gif file name")
    anim = _Animation(run, max_frames=max_frames, width=width, dpi=dpi, view=view)
    canvas = FigureCanvasAgg(anim.fig)
    images = []
    for i, k in enumerate(anim.frames):
        anim.draw(k)
        canvas.draw()  # one draw a frame (a movie writer's savefig draws twice)
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy()))
        if i == 0:
            # the layout of the first frame holds for all: only the data move
            anim.fig.set_layout_engine("none")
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


def _holonomic(run: SimRun) -> bool:
    return run.holonomic
