"""Pictures of runs among moving obstacles (issue 26): what the GIF and the plots show.

Counted from the drawn artists, against the run's own record: the robot's tracks
(one dashed outline and three fading future discs per predicted obstacle, the id, the
velocity arrow ending one second ahead), the scan's beams starting at the scanner, the
robot in its own colour and never smaller than a hundredth of the view, the log-odds map
in grey levels, the title inside the frame; a comparison plot draws the moving
obstacles where they were at each collision, and its trajectories have distinct dashes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle

from navlab.sim import load_scenario, simulate
from navlab.viz.sim import ROBOT_COLOR, TRACK_COLOR, _Animation, plot_run
from tests.viz.fit import assert_fits


@pytest.fixture(scope="module")
def crossing_run():
    scen = load_scenario("crossing")
    return simulate(scen, seed=0, record=True, scan_every=scen.sim.dt)


def _frame_with_tracks(run):
    times = run.trajectory[:, 0]
    for k, t in enumerate(times):
        m = dict(run.predicted).get(float(t))
        if m is not None and len(m) and math.hypot(*m.v[0]) > 0.2:
            return k, m
    raise AssertionError("no frame with a moving track")


def _is(color, rgba, tol=1e-6):
    from matplotlib.colors import to_rgba

    return np.allclose(to_rgba(color)[:3], rgba[:3], atol=tol)


def test_a_frame_draws_the_tracks_the_beams_and_the_robot(crossing_run):
    run = crossing_run
    anim = _Animation(run, max_frames=400, width=6.4, dpi=100, view="known")
    k, moving = _frame_with_tracks(run)
    anim.draw(k)
    ax = anim.ax
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    tracks = [c for c in circles if _is(TRACK_COLOR, c.get_edgecolor()) and not c.get_fill()]
    future = [c for c in circles if c.get_fill() and _is(TRACK_COLOR, c.get_facecolor())]
    assert len(tracks) == len(moving)
    assert len(future) == 3 * len(moving)
    # the future discs are where the prediction puts them 1, 2 and 3 s ahead, fading
    for tau in (1.0, 2.0, 3.0):
        xy, r = moving.at(tau)
        assert any(np.allclose(c.center, xy[0]) and math.isclose(c.radius, r[0])
                   for c in future), tau
    alphas = sorted({round(c.get_alpha(), 3) for c in future}, reverse=True)
    assert len(alphas) == 3
    # the velocity arrow: from the centre to one second ahead
    arrows = [a for a in ax.texts if getattr(a, "arrow_patch", None) is not None]
    assert any(np.allclose(a.xy, moving.xy[0] + moving.v[0]) for a in arrows)
    assert str(int(moving.ids[0])) in {t.get_text() for t in ax.texts}
    # the beams: segments from the scanner's origin to the returns
    scan = dict(run.frame_scans)[float(run.trajectory[k, 0])]
    beams = [c for c in ax.collections if isinstance(c, LineCollection)
             and any(np.allclose(seg[0], scan.origin) for seg in c.get_segments())]
    assert beams and 10 <= len(beams[0].get_segments()) <= 2 * 120
    # the robot in its own colour, at least its radius
    robot = [c for c in circles if c.get_fill() and _is(ROBOT_COLOR, c.get_facecolor())]
    assert len(robot) == 1 and robot[0].radius >= run.radius
    assert "robot" in [t.get_text() for t in anim.fig.legends[0].get_texts()]


def test_on_a_large_map_the_robot_is_at_least_a_hundredth_of_the_view(crossing_run):
    run = crossing_run
    anim = _Animation(run, max_frames=5, width=6.4, dpi=100, view="full")
    anim.draw(0)
    (x0, x1), (y0, y1) = anim.ax.get_xlim(), anim.ax.get_ylim()
    robot = [c for c in anim.ax.patches if isinstance(c, Circle) and c.get_fill()
             and _is(ROBOT_COLOR, c.get_facecolor())]
    assert robot[0].radius >= 0.01 * math.hypot(x1 - x0, y1 - y0) - 1e-12


def test_the_title_stays_inside_the_frame_and_the_known_map_is_in_grey_levels():
    scen = load_scenario("corridor-box")
    scen = scen.with_overrides(time_limit=8.0)
    run = simulate(scen, seed=0, record=True, scan_every=scen.sim.dt)
    run.scenario = "a scenario with a very long name indeed, " * 3
    anim = _Animation(run, max_frames=10, width=4.0, dpi=100, view="known")
    anim.draw(anim.frames[-1])
    canvas = FigureCanvasAgg(anim.fig)
    canvas.draw()
    box = anim.ax.title.get_window_extent(canvas.get_renderer())
    assert box.x0 >= 0 and box.x1 <= anim.fig.bbox.x1
    # the box the robot learned: grey levels where the probability is above one half
    images = anim.ax.get_images()
    assert len(images) >= 2
    grey = images[-1].get_array()
    shown = grey[..., 3] > 0
    assert shown.any()
    assert np.allclose(grey[shown][:, 0], grey[shown][:, 1])      # grey: r = g = b
    prob = run.probability_record[-1][1]
    assert int(shown.sum()) == int(((prob > 128) & ~run.world.known.occupancy).sum())


def test_a_comparison_draws_the_movers_at_each_collision_and_distinct_dashes():
    # blind to motion, both are walked into on crossing-timed (seed 0)
    scen = load_scenario("crossing-timed").with_overrides(prediction="none")
    runs = [simulate(scen.with_overrides(controller=c), seed=0)
            for c in ("pure-pursuit", "nd")]
    fig = plot_run(runs)
    assert_fits(fig)
    ax = fig.axes[0]
    styles = {ln.get_linestyle() for ln in ax.lines if ln.get_linewidth() == 2.0}
    assert len(styles) == 2
    hits = [(r, ev) for r in runs for ev in r.events if ev["kind"] == "collision"]
    assert hits, "no collision to draw: pick runs that collide"
    at_hit = [c for c in ax.patches if isinstance(c, Circle) and not c.get_fill()
              and c.get_linestyle() == "--"]
    assert len(at_hit) == len(hits) * len(runs[0].world.moving)
    for r, ev in hits:
        q = r.world.moving[0].position(float(ev["t"]))
        assert any(np.allclose(c.center, q) for c in at_hit)


def test_a_fleet_plot_and_frame_draw_every_robot_where_its_run_puts_it():
    """A fleet (``robots:``): the plot draws each other robot's trajectory, goal and legend
    line, and counts only the people as moving obstacles; a GIF frame draws each other
    robot at its own trajectory's position at that time."""
    from navlab.viz.sim import OTHER_ROBOT_COLORS

    run = simulate(load_scenario("swap"), seed=0, record=True, scan_every=0.1)
    fig = plot_run(run)
    FigureCanvasAgg(fig)
    ax = fig.axes[0]
    other = run.fleet_runs[1].trajectory
    col = OTHER_ROBOT_COLORS[0]
    from matplotlib.colors import to_rgba

    lines = [ln for ln in ax.lines if _is(col, to_rgba(ln.get_color()))
             and len(ln.get_xdata()) > 2]
    assert len(lines) == 1
    np.testing.assert_allclose(lines[0].get_xdata(), other[:, 1])
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any(lb.startswith("robot-2: goal reached") for lb in labels), labels
    assert not any(lb.startswith("moving obstacles") for lb in labels), labels  # no people
    assert "2 robots" in ax.get_title() and "2 of 2 reached" in ax.get_title()
    anim = _Animation(run, max_frames=400, width=6.4, dpi=100, view="known")
    k = len(run.trajectory) // 2
    anim.draw(k)
    t = run.trajectory[k, 0]
    j = int(np.searchsorted(other[:, 0], t, side="right")) - 1
    discs = [c for c in anim.ax.patches if isinstance(c, Circle) and c.get_fill()
             and _is(col, c.get_facecolor())]
    assert len(discs) == 1
    np.testing.assert_allclose(discs[0].center, other[j, 1:3])
