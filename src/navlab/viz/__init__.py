"""Pictures of maps and plan results (matplotlib, no GUI backend needed).

Planners never plot; these functions only read a :class:`~navlab.core.grid.GridMap`
and :class:`~navlab.core.result.PlanResult` objects.
"""

from navlab.viz.plot import (
    draw_map,
    draw_result,
    expansion_image,
    plot_comparison,
    plot_result,
    save_figure,
)
from navlab.viz.robot import plot_robot_plans

__all__ = [
    "draw_map",
    "draw_result",
    "expansion_image",
    "plot_comparison",
    "plot_result",
    "plot_robot_plans",
    "save_figure",
]
