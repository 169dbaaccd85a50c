"""hitch: optimal motion planning for wheeled robots (a car, and a car
towing a trailer) by sub-Riemannian geometry, from Python and NumPy.

Conventions: poses are ``(x, y, theta)`` for the car and
``(x, y, theta, phi)`` for the robot with a trailer (``phi`` the angle of
the trailer relative to the robot), angles in radians, lengths in the units
of the poses (metres in the scenarios). Arrays are NumPy ``float64``.

Modules: :mod:`hitch.elliptic` (Jacobi elliptic functions and integrals, like
``scipy.special``), :mod:`hitch.engel` (the Engel group's optimal
geodesics), :mod:`hitch.se2` (differential drive), :mod:`hitch.elastica`
(Euler elasticae), :mod:`hitch.trailer` (simulate, park, repark). The car
paths (:func:`dubins`, :func:`reeds_shepp`, :func:`markov` and their batched
forms) and :func:`plan` (a scenario among obstacles) are at the top level.

Every error is a :class:`HitchError` (a ``ValueError``) with ``field`` (the
argument at fault) and ``reason``.
"""

from __future__ import annotations

from typing import Literal, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from . import _hitch
from ._hitch import (
    CarPath,
    HitchError,
    InvalidInputError,
    NoSolutionError,
    ScenarioError,
    ScenarioPlan,
    __version__,
    dubins,
    markov,
    plan,
    reeds_shepp,
)
from . import elastica, elliptic, engel, se2, trailer

__all__ = [
    "CarPath",
    "HitchError",
    "InvalidInputError",
    "NoSolutionError",
    "ScenarioError",
    "ScenarioPlan",
    "__version__",
    "dubins",
    "dubins_batch",
    "elastica",
    "elliptic",
    "engel",
    "markov",
    "plan",
    "reeds_shepp",
    "reeds_shepp_batch",
    "se2",
    "trailer",
]

Poses = npt.ArrayLike
Lengths = npt.NDArray[np.float64]
Words = npt.NDArray[np.str_]


def _poses(a: Poses, field: str) -> npt.NDArray[np.float64]:
    try:
        arr = np.ascontiguousarray(a, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise _invalid(field, f"cannot convert to a float64 array: {e}") from None
    if arr.ndim == 1 and arr.shape[0] == 3:
        arr = arr.reshape(1, 3)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise _invalid(field, f"expected an array of shape (N, 3), got {arr.shape}")
    return arr


def _invalid(field: str, reason: str) -> InvalidInputError:
    e = InvalidInputError(f"{field}: {reason}")
    e.field = field
    e.reason = reason
    return e


def _batch(
    model: str,
    starts: Poses,
    goals: Poses,
    radius: float,
    reverse_factor: float,
    gear_change: float,
    words: bool,
) -> Union[Lengths, Tuple[Lengths, Words]]:
    s = _poses(starts, "starts")
    g = _poses(goals, "goals")
    if g.shape[0] == 1 and s.shape[0] > 1:
        g = np.ascontiguousarray(np.broadcast_to(g, s.shape))
    if s.shape[0] == 1 and g.shape[0] > 1:
        s = np.ascontiguousarray(np.broadcast_to(s, g.shape))
    lengths, w = _hitch._car_batch(
        model, s, g, float(radius), float(reverse_factor), float(gear_change), bool(words)
    )
    if words:
        return lengths, np.array(w if w else [], dtype=np.str_)
    return lengths


@overload
def reeds_shepp_batch(
    starts: Poses,
    goals: Poses,
    *,
    radius: float = ...,
    reverse_factor: float = ...,
    gear_change: float = ...,
    words: Literal[False] = ...,
) -> Lengths: ...
@overload
def reeds_shepp_batch(
    starts: Poses,
    goals: Poses,
    *,
    radius: float = ...,
    reverse_factor: float = ...,
    gear_change: float = ...,
    words: Literal[True],
) -> Tuple[Lengths, Words]: ...
def reeds_shepp_batch(
    starts: Poses,
    goals: Poses,
    *,
    radius: float = 1.0,
    reverse_factor: float = 1.0,
    gear_change: float = 0.0,
    words: bool = False,
) -> Union[Lengths, Tuple[Lengths, Words]]:
    """Reeds–Shepp lengths of N queries at once (rayon, GIL released).

    ``starts`` and ``goals`` are arrays of shape (N, 3) (a single row is
    broadcast), ``radius`` the minimal turning radius. Returns the lengths,
    shape (N,), in the units of the poses (each equal to
    ``reeds_shepp(s, g, ...).length``), and with ``words=True`` also the
    words as an array of str. The first failing row raises a
    :class:`HitchError` whose ``field`` is ``starts[i]`` or ``goals[i]``.
    """
    return _batch("reeds_shepp", starts, goals, radius, reverse_factor, gear_change, words)


@overload
def dubins_batch(
    starts: Poses, goals: Poses, *, radius: float = ..., words: Literal[False] = ...
) -> Lengths: ...
@overload
def dubins_batch(
    starts: Poses, goals: Poses, *, radius: float = ..., words: Literal[True]
) -> Tuple[Lengths, Words]: ...
def dubins_batch(
    starts: Poses, goals: Poses, *, radius: float = 1.0, words: bool = False
) -> Union[Lengths, Tuple[Lengths, Words]]:
    """Dubins lengths of N queries at once (rayon, GIL released); as
    :func:`reeds_shepp_batch`, forward only."""
    return _batch("dubins", starts, goals, radius, 1.0, 0.0, words)
