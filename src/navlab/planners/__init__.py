"""Planners and the registry that lists them (``navlab.planners.registry``)."""

from navlab.planners import registry
from navlab.planners.api import compare, plan

__all__ = ["compare", "plan", "registry"]
