"""Euler elasticae: the least energy ``∫u₂²`` at unit speed and fixed
``length`` from the origin to a goal ``(x, y, theta)``; all optima are
returned."""

from ._hitch import Elastica
from ._hitch import ElasticaSolution as Solution
from ._hitch import elastica_solve as solve

__all__ = ["Elastica", "Solution", "solve"]
