"""The Engel group (the nilpotent approximation of the robot with a
trailer): optimal geodesics from the origin to a point ``(x, y, z, v)``,
each with a certificate (class, residual, ``t / t_cut``, solver stage)."""

from ._hitch import EngelCertificate as Certificate
from ._hitch import EngelGeodesic as Geodesic
from ._hitch import engel_solve as solve
from ._hitch import engel_solve_all as solve_all

__all__ = ["Certificate", "Geodesic", "solve", "solve_all"]
