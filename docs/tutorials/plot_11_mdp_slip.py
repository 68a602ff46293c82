"""
The MDP policy vs the shortest path under slip
==============================================

When moves slip (with probability ``p`` the robot goes to a neighbouring direction
instead), the shortest path is no longer the best plan: along a wall a slip bumps
into it, and a plan replayed blindly drifts off. Value iteration on the slipping
model (a Markov decision process, :mod:`navlab.mdp`) gives a *policy*, a move for
every cell, that minimises the expected cost. Here the three strategies drive the
same robot through the same slipping world (seeded, the same random draws for each):
A*'s path replayed open loop, A* re-planned after every move, and the MDP's policy.
"""

# %%
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import navlab
from navlab.mdp.execute import compare_execution
from navlab.viz.mdp import plot_execution

occ = np.zeros((12, 20), bool)
occ[0, :] = occ[-1, :] = True
occ[:, 0] = occ[:, -1] = True
occ[1:8, 9:11] = True           # a block: the short way round hugs it
grid = navlab.GridMap.from_occupancy(occ, name="room")
start, goal = (2, 2), (17, 2)

cmp = compare_execution(grid, start, goal, slip=0.2, collision_cost=5.0, episodes=400,
                        seed=0)
for s in cmp.stats:
    print(f"{s.name:18s} success {s.success_rate:5.1%}  mean cost {s.mean_cost:7.2f}  "
          f"bumps {s.mean_bumps:5.2f}")

# %%
# The policy's arrows and some of each strategy's runs (``navlab policy --plot``):
png = plot_execution(cmp, Path(tempfile.mkdtemp()) / "execution.png", traces=10)
image = plt.imread(png)
# (shown at its own size: one pixel of the picture a pixel of the page)
fig, ax = plt.subplots(figsize=(image.shape[1] / 100, image.shape[0] / 100), dpi=100)
ax.imshow(image)
ax.set_axis_off()
fig.subplots_adjust(0, 0, 1, 1)
