"""
D* Lite vs A* from scratch
==========================

A robot that discovers obstacles as it drives must re-plan, many times. A* starts
each search from nothing; D* Lite (Koenig and Likhachev, 2002) keeps its search
from the goal and repairs only the part that the changed cells affect, so a re-plan
after a small change expands a small fraction of the cells. Both give the same
(optimal) costs. :func:`navlab.planners.incremental.replay.replay` (the command
``navlab replan``) drives a re-planner through a list of changes and answers every
step with A* from scratch too.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from navlab.io.builtin import movingai_arena
from navlab.io.changes import ChangeStep
from navlab.planners.incremental.replay import replay
from navlab.viz.replan import replay_frames

grid, _ = movingai_arena()
start, goal = (1, 10), (40, 40)
steps = [
    ChangeStep(position=(4, 10), blocked=((8, 10), (8, 11), (9, 12), (10, 13))),
    ChangeStep(position=(6, 12), freed=((8, 10),), blocked=((40, 39), (39, 39), (41, 39))),
    ChangeStep(position=None, blocked=((30, 30), (31, 30))),
    ChangeStep(position=(7, 13)),
]
out = replay(grid, start, goal, steps, "dstar-lite", record=True)
print("step  cost     D* Lite expanded   A* expanded")
for st in out:
    print(f"{st.step:4d}  {st.result.cost:7.3f}  {st.result.expanded:16d}  "
          f"{st.astar.expanded if st.astar is not None else '-':>12}")
    if st.astar is not None:
        assert np.isclose(st.result.cost, st.astar.cost)   # the same optimum

# %%
# Expansions per re-plan (the first plan is a full search for both):
fig, ax = plt.subplots(figsize=(6, 3))
x = np.arange(len(out))
ax.bar(x - 0.2, [st.result.expanded for st in out], 0.4, label="D* Lite")
ax.bar(x + 0.2, [st.astar.expanded if st.astar else 0 for st in out], 0.4,
       label="A* from scratch")
ax.set_xticks(x, ["plan"] + [f"step {s.step}" for s in out[1:]])
ax.set_ylabel("cells expanded")
ax.legend()
fig.tight_layout()

# %%
# The last step as ``navlab replan --gif`` draws it: the cells this re-plan
# expanded in blue, the path in orange.
frames = replay_frames(out, grid=grid)
fig2, ax2 = plt.subplots(figsize=(5, 5.4))
ax2.imshow(frames[-1])
ax2.set_axis_off()
