"""The robot with a trailer: poses ``(x, y, theta, phi)`` (``phi`` the
trailer's angle relative to the robot, radians), hitch offset ``lr ≥ 0``
behind the reference point and trailer length ``lt > 0``.

``simulate`` integrates a control table; ``park`` and ``repark`` plan
between two poses with the methods and options of ``hitch park`` /
``hitch repark`` (``method``: ``"nilpotent"``, ``"improved"``, ``"exact"``
(default) or ``"optimal"``; ``coords``: ``"paper"`` or ``"privileged"``)."""

from ._hitch import TrailerPlan as Plan
from ._hitch import TrailerSamples as Samples
from ._hitch import TrailerTrajectory as Trajectory
from ._hitch import park, repark, simulate

__all__ = ["Plan", "Samples", "Trajectory", "park", "repark", "simulate"]
