"""Paths as arrays of cells: checks, metrics (later: simplification, smoothing, export)."""

from navlab.path.validate import PathCheck, check_path

__all__ = ["PathCheck", "check_path"]
