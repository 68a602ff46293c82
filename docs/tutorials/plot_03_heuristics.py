"""
Heuristics and connectivity
===========================

A heuristic is *admissible* when it never overestimates the cost still to go. The
exact obstacle-free distance of the move model is the best admissible one:
Manhattan (``dx + dy``) on a 4-connected grid, octile (``max + (d - 1) min``) on an
8-connected grid with diagonal cost ``d``, which is Chebyshev (``max``) when ``d = 1``.
Euclidean distance is admissible but weaker; Manhattan on an 8-connected grid
overestimates (one diagonal step costs √2, Manhattan counts 2), and
then A* may return a longer path. navlab says so in the result.
"""

# %%
import numpy as np

import navlab
from navlab.viz import plot_comparison

occ = np.zeros((20, 20), bool)
occ[3:17, 9] = True
occ[9, 9:15] = True
grid = navlab.GridMap.from_occupancy(occ, name="open room")
start, goal = (6, 0), (18, 18)

cases = [
    ("4-connected, manhattan", dict(connectivity=4, heuristic="manhattan")),
    ("8-connected, octile", dict(heuristic="octile")),
    ("8-connected, euclidean", dict(heuristic="euclidean")),
    ("8-connected, chebyshev", dict(heuristic="chebyshev")),
    ("8-connected, manhattan", dict(heuristic="manhattan")),
    ("8 conn., diagonal 1, chebyshev", dict(diagonal_cost=1.0, heuristic="chebyshev")),
]
results = []
for name, opts in cases:
    r = navlab.plan(grid, start, goal, "astar", record=True, **opts)
    results.append(r)
    print(f"{name:32s} cost {r.cost:7.3f}  expanded {r.expanded:4d}  "
          f"admissible {r.heuristic_admissible}")

# %%
# The inadmissible case carries its warning (and ``optimal`` is false):
bad = results[4]
print(bad.optimal, bad.notes)

# %%
# The expanded cells: the closer an admissible ``h`` is to the true distance, the
# fewer cells A* expands. The inadmissible Manhattan heuristic pulls the search
# straight at the goal and pays for it here: its path is longer than the optimum
# that every admissible heuristic finds.
fig = plot_comparison(grid, results, ncols=3)
