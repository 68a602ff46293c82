"""
A* step by step
===============

Lecture notes teach A* as a table: take the node of least ``f = g + h`` from OPEN,
close it, generate its neighbours (or lower the ``g`` of those already on OPEN), and
start again until the goal comes off OPEN. :func:`navlab.explain.explain` (the command
``navlab explain``) prints that table for navlab's own compiled A*: it runs the
kernel that :func:`navlab.plan` runs, one expansion per call, and reads its state
between calls. Nothing here is a second, teaching-only search.

The map is the second scenario of a published 10x10 comparison study, under the
study's own cost model (8 neighbours, every move costs 1, diagonals may pass between
obstacles); the heuristic is then Chebyshev, ``max(|dx|, |dy|)``.
"""

# %%
from navlab.io.builtin import STUDY_MODEL, study_scenarios
from navlab.explain import explain, format_trace
from navlab.viz.explain import step_figure

sc = study_scenarios()[1]
first = explain(sc.grid, sc.start, sc.goal, "astar", moves=STUDY_MODEL, max_steps=3)
format_trace(first)

# %%
# Ties are part of the algorithm: with integer ``f`` navlab's A* keeps one stack per
# ``f`` value, so among equal ``f`` the newest node comes first. That is why step 2
# takes ``1,6`` (pushed last in step 1) before ``1,8``, and why ``1,8`` waits until
# step 8, when it finds a shorter way to ``2,8`` (``g`` 3 -> 2): an *update*.
trace = explain(sc.grid, sc.start, sc.goal, "astar", moves=STUDY_MODEL)
step8 = trace.steps[7]
print(step8.node)
print(step8.updated)

# %%
# Each step as a picture: CLOSED blue, OPEN yellow (dashed: the next to expand), the
# node just taken orange, with ``g``, ``h`` and ``f`` in every cell reached so far.
fig_step8 = step_figure(trace, 8)

# %%
# The last step: the goal comes off OPEN and the path is traced back through the
# parent links. It costs 10 moves; the study reports 11 for A* here.
fig_end = step_figure(trace, len(trace.steps))
print(trace.cost, trace.path)
