"""Safety costs in the style of ROS ``costmap_2d``'s inflation layer.

The cost of a cell depends only on its clearance ``d`` (metres, from the cell centre to
the nearest obstacle's edge, see :mod:`navlab.cspace.clearance`), with the parameters
named as ROS names them:

=================================  =====================================================
``d == 0`` (an obstacle)           ``LETHAL_OBSTACLE`` = 254
``d <= inscribed_radius``          ``INSCRIBED_INFLATED_OBSTACLE`` = 253 (the robot's
                                   centre there means a collision)
``d <= inflation_radius``          ``252 * exp(-cost_scaling_factor * (d - inscribed_radius))``,
                                   truncated to an integer as ROS does
farther                            ``FREE_SPACE`` = 0
=================================  =====================================================

The planners do not read these bytes: they get a :class:`~navlab.core.grid.GridMap`
whose cells within the inscribed radius are blocked and whose ``cost`` layer is
``base + safety_weight * s`` with the *normalised* safety cost ``s = exp(...)`` in
``(0, 1]`` (untruncated, so the cost decays smoothly), ``0`` beyond the inflation
radius. Costs stay ``>= 1``, so every distance heuristic stays admissible and every
registered planner works unchanged.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from navlab.core.errors import InvalidOption

__all__ = [
    "DEFAULT_COST_SCALING_FACTOR",
    "DEFAULT_INFLATION_RADIUS",
    "FREE_SPACE",
    "INSCRIBED_INFLATED_OBSTACLE",
    "LETHAL_OBSTACLE",
    "MAX_NON_OBSTACLE",
    "check_cost_parameters",
    "check_radius",
    "default_inflation_radius",
    "normalised_safety_cost",
    "ros_cost",
]

LETHAL_OBSTACLE = 254
INSCRIBED_INFLATED_OBSTACLE = 253
MAX_NON_OBSTACLE = 252
FREE_SPACE = 0
#: ROS defaults of the inflation layer.
DEFAULT_INFLATION_RADIUS = 0.55
DEFAULT_COST_SCALING_FACTOR = 10.0
#: Tolerance (as a fraction of a cell) of "within the radius" comparisons.
_TOL = 1e-9


def default_inflation_radius(inscribed_radius: float) -> float:
    """ROS's 0.55 m, or twice the inscribed radius for robots too large for that.

    Examples
    --------
    >>> default_inflation_radius(0.15), default_inflation_radius(0.4)
    (0.55, 0.8)
    """
    return max(DEFAULT_INFLATION_RADIUS, 2.0 * inscribed_radius)


def _number(value: object, name: str) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidOption(f"{name} must be a number, got {value!r}") from None
    if isinstance(value, bool) or not math.isfinite(v):
        raise InvalidOption(f"{name} must be a finite number, got {value!r}")
    return v


def check_radius(value: object, name: str = "radius") -> float:
    """A robot radius (metres): a finite number ``>= 0``.

    Examples
    --------
    >>> check_radius(-0.1)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: radius must be a number >= 0 (metres), got -0.1
    """
    v = _number(value, name)
    if v < 0:
        raise InvalidOption(f"{name} must be a number >= 0 (metres), got {value!r}")
    return v


def check_cost_parameters(
    inscribed_radius: float, inflation_radius: float | None, cost_scaling_factor: float
) -> tuple[float, float]:
    """Validate ``inflation_radius`` and ``cost_scaling_factor``; fill the default radius.

    Returns
    -------
    (float, float)
        ``(inflation_radius, cost_scaling_factor)``.

    Examples
    --------
    >>> check_cost_parameters(0.15, None, 10.0)
    (0.55, 10.0)
    >>> check_cost_parameters(0.3, 0.2, 10.0)
    Traceback (most recent call last):
    ...
    navlab.core.errors.InvalidOption: inflation_radius 0.2 m is less than the inscribed radius 0.3 m
    """
    if inflation_radius is None:
        inflation = default_inflation_radius(inscribed_radius)
    else:
        inflation = _number(inflation_radius, "inflation_radius")
        if inflation < inscribed_radius:
            raise InvalidOption(
                f"inflation_radius {inflation_radius:g} m is less than the inscribed radius "
                f"{inscribed_radius:g} m"
            )
    k = _number(cost_scaling_factor, "cost_scaling_factor")
    if k < 0:
        raise InvalidOption(f"cost_scaling_factor must be >= 0 (1/m), got {cost_scaling_factor!r}")
    return inflation, k


def normalised_safety_cost(
    distance_m: NDArray[np.float64],
    inscribed_radius: float,
    inflation_radius: float,
    cost_scaling_factor: float,
    resolution: float,
) -> NDArray[np.float64]:
    """The safety cost in ``[0, 1]``: 1 within the inscribed radius, then the decay.

    Examples
    --------
    >>> d = np.array([0.0, 0.1, 0.15, 0.25, 0.6])
    >>> normalised_safety_cost(d, 0.1, 0.55, 10.0, 0.05).round(4).tolist()
    [1.0, 1.0, 0.6065, 0.2231, 0.0]
    """
    d = np.asarray(distance_m, dtype=np.float64)
    tol = _TOL * resolution
    with np.errstate(over="ignore", invalid="ignore"):
        s = np.exp(-cost_scaling_factor * (d - inscribed_radius))
    s = np.where(d <= inscribed_radius + tol, 1.0, s)
    return np.where(d <= inflation_radius + tol, s, 0.0)


def ros_cost(
    distance_m: NDArray[np.float64],
    inscribed_radius: float,
    inflation_radius: float,
    cost_scaling_factor: float,
    resolution: float,
) -> NDArray[np.uint8]:
    """``costmap_2d``'s cost bytes for distances (metres) to the nearest obstacle.

    Examples
    --------
    >>> d = np.array([0.0, 0.05, 0.1, 0.15, 0.3, 0.6])
    >>> ros_cost(d, 0.1, 0.55, 10.0, 0.05).tolist()
    [254, 253, 253, 152, 34, 0]
    """
    d = np.asarray(distance_m, dtype=np.float64)
    tol = _TOL * resolution
    s = normalised_safety_cost(d, inscribed_radius, inflation_radius, cost_scaling_factor,
                               resolution)
    c = np.floor(MAX_NON_OBSTACLE * s).astype(np.uint8)
    c = np.where(d <= inscribed_radius + tol, INSCRIBED_INFLATED_OBSTACLE, c)
    return np.where(d <= tol, LETHAL_OBSTACLE, c).astype(np.uint8)
