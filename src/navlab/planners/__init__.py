"""Planners and the registry that lists them (``navlab.planners.registry``).

The names are imported on first use (:mod:`navlab.core.lazy`), so that reading the
registry's names does not load every planner's kernels.
"""

from typing import TYPE_CHECKING

from navlab.core.lazy import lazy_exports

if TYPE_CHECKING:
    from navlab.planners import registry
    from navlab.planners.api import compare, plan
    from navlab.planners.bound import BatchResult, Planner, plan_many

_EXPORTS = {
    "registry": "navlab.planners.registry",
    "compare": "navlab.planners.api",
    "plan": "navlab.planners.api",
    "BatchResult": "navlab.planners.bound",
    "Planner": "navlab.planners.bound",
    "plan_many": "navlab.planners.bound",
}
__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)

__all__ = ["BatchResult", "Planner", "compare", "plan", "plan_many", "registry"]
