"""The differential-drive robot: sub-Riemannian geodesics on SE(2), length
``∫√(u₁² + α²u₂²)``, from the origin to a goal ``(x, y, theta)``; all
minimizers are returned."""

from ._hitch import Se2Geodesic as Geodesic
from ._hitch import Se2Solution as Solution
from ._hitch import se2_solve as solve

__all__ = ["Geodesic", "Solution", "solve"]
