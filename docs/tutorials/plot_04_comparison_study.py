"""
The 10x10 comparison study, rerun
=================================

A published B.Sc. thesis (*A comparative study and evaluation of path planning
algorithms in 2D environment*, Daffodil International University) compares Dijkstra,
greedy best-first and A* on two 10x10 maps and reports, for each, the "nodes
travelled" (moves) and the path. navlab ships both scenarios
(:func:`navlab.io.builtin.study_scenarios`) and reruns them under the study's own cost
model (every move costs 1, diagonals may squeeze between obstacles) and under
MovingAI's (octile costs, no corner cutting), checking each reported figure against
the map.
"""

# %%
import navlab
from navlab.io.builtin import MOVINGAI_MODEL, STUDY_MODEL, study_scenarios
from navlab.bench.demo import explain_study
from navlab.viz import plot_comparison

ALGS = ["dijkstra", "greedy", "astar"]


def model_options(m):
    return dict(connectivity=m.connectivity, diagonal_cost=m.diagonal_cost,
                corner_cutting=m.corner_cutting)


for sc in study_scenarios():
    for label, model in (("the study's model", STUDY_MODEL), ("MovingAI's model", MOVINGAI_MODEL)):
        rs = navlab.compare(sc.grid, sc.start, sc.goal, ALGS, **model_options(model))
        print(f"{sc.name}, {label}:")
        for r in rs:
            got = f"{r.steps} moves, cost {r.cost:.4f}" if r.found else r.status.value
            print(f"  {r.algorithm:9s} {got:28s} study: {sc.reported_steps.get(r.algorithm)}")
        for line in explain_study(sc, rs, model):
            print("  -", line)
        print()

# %%
# Where the study's figures cannot be right: on the second scenario every optimal
# planner finds 10 moves under the study's own model (and the tests check that
# optimum against scipy's Dijkstra), so the reported 11 for A* is not an optimum. On the
# first scenario no path exists at all once diagonal moves may not squeeze between
# two obstacles. The pictures show navlab's paths and expansions under the study's model.
sc2 = study_scenarios()[1]
rs = navlab.compare(sc2.grid, sc2.start, sc2.goal, ALGS, record=True,
                    **model_options(STUDY_MODEL))
fig = plot_comparison(sc2.grid, rs, suptitle="study scenario 2, the study's cost model")

# %%
# The path the study's text lists for A*, checked against the map
# (:func:`navlab.path.check_path`):
from navlab.path import check_path

chk = check_path(sc2.grid, sc2.reported_paths["astar"], STUDY_MODEL)
print(chk.valid, chk.steps, chk.problems)
