"""The robot's own types, shared by the controllers and the simulator.

* :mod:`navlab.robot.model`: the robot's kinds (holonomic and differential-drive discs),
  its limits (:class:`RobotSpec`), its pose and velocity (:class:`State`), a velocity
  command (:class:`Command`) and the exact motion for a constant command.
* :mod:`navlab.robot.scan`: a range scan (:class:`Scan`).

This layer stands on :mod:`navlab.core` only: a controller written against it runs on
the simulator's robot or on a real one, and never imports :mod:`navlab.sim`.
"""

from navlab.robot.model import KINDS, Command, RobotSpec, State, wrap_angle
from navlab.robot.scan import Scan

__all__ = ["KINDS", "Command", "RobotSpec", "Scan", "State", "wrap_angle"]
