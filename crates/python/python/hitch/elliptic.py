"""Jacobi elliptic functions and elliptic integrals, on scalars and arrays.

The conventions of ``scipy.special``: the parameter ``m = k²``; every
function takes ``mc = 1 − m`` instead (keyword only) for full precision as
m → 1, where ``1 − m`` formed in floating point has lost the digits of mc.
Inputs broadcast like NumPy ufuncs; scalars in give a float out. Values
outside the domain give NaN, as in scipy.

Accuracy: a few ulps up to m → 1 (``crates/elliptic/RESULTS.md``); scipy's
``ellipj`` loses accuracy near m = 1 (``crates/python/README.md`` has the
measured table).
"""

from __future__ import annotations

from typing import Any, Callable, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _hitch

__all__ = ["am", "ellipe", "ellipeinc", "ellipj", "ellipk", "ellipkinc", "ellipkm1", "sn_cn_dn"]

Value = Union[float, npt.NDArray[np.float64]]


def _param(m: Optional[npt.ArrayLike], mc: Optional[npt.ArrayLike]) -> Tuple[Any, bool]:
    if (m is None) == (mc is None):
        from . import _invalid

        raise _invalid("m", "give exactly one of m and mc")
    return (mc, True) if m is None else (m, False)


def _out(a: npt.NDArray[np.float64], shape: Tuple[int, ...]) -> Value:
    return float(a[0]) if shape == () else a.reshape(shape)


def _float(a: npt.ArrayLike, field: str) -> npt.NDArray[np.float64]:
    try:
        return np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as e:
        from . import _invalid

        raise _invalid(field, f"cannot convert to float64: {e}") from None


def _two(f: Callable[..., Any], x: npt.ArrayLike, p: npt.ArrayLike, *args: Any) -> Tuple[Any, Tuple[int, ...]]:
    try:
        xa, pa = np.broadcast_arrays(_float(x, "u"), _float(p, "m"))
    except ValueError as e:
        if isinstance(e, _hitch.HitchError):
            raise
        from . import _invalid

        raise _invalid("m", f"shapes do not broadcast: {e}") from None
    shape = xa.shape
    r = f(np.ascontiguousarray(xa).ravel(), np.ascontiguousarray(pa).ravel(), *args)
    return r, shape


def _one(name: str, p: npt.ArrayLike) -> Value:
    pa = _float(p, "m")
    return _out(_hitch._ell1(name, np.ascontiguousarray(pa).ravel()), pa.shape)


def sn_cn_dn(
    u: npt.ArrayLike, m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None
) -> Tuple[Value, Value, Value]:
    """The Jacobi elliptic functions ``(sn, cn, dn)(u | m)``.

    Any real u and m (m > 1 and m < 0 by the modulus transformations);
    NaN for non-finite input.
    """
    p, is_mc = _param(m, mc)
    (s, c, d, _), shape = _two(lambda a, b: _hitch._ellj(a, b, is_mc, False), u, p)
    return _out(s, shape), _out(c, shape), _out(d, shape)


def ellipj(
    u: npt.ArrayLike, m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None
) -> Tuple[Value, Value, Value, Value]:
    """``(sn, cn, dn, ph)`` like ``scipy.special.ellipj``; ``ph`` is the
    amplitude am(u | m) (0 ≤ m ≤ 1)."""
    p, is_mc = _param(m, mc)
    (s, c, d, a), shape = _two(lambda x, y: _hitch._ellj(x, y, is_mc, True), u, p)
    return _out(s, shape), _out(c, shape), _out(d, shape), _out(a, shape)


def am(u: npt.ArrayLike, m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None) -> Value:
    """The Jacobi amplitude am(u | m), continuous in u; 0 ≤ m ≤ 1."""
    p, is_mc = _param(m, mc)
    r, shape = _two(lambda x, y: _hitch._ell2("am", x, y, is_mc), u, p)
    return _out(r, shape)


def ellipk(m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None) -> Value:
    """Complete elliptic integral of the first kind K(m); m < 1, K(1) = inf."""
    p, is_mc = _param(m, mc)
    return _one("k_mc" if is_mc else "k", p)


def ellipkm1(p: npt.ArrayLike) -> Value:
    """K(1 − p), like ``scipy.special.ellipkm1``: accurate for small p."""
    return _one("k_mc", p)


def ellipe(m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None) -> Value:
    """Complete elliptic integral of the second kind E(m); m ≤ 1."""
    p, is_mc = _param(m, mc)
    return _one("e_mc" if is_mc else "e", p)


def ellipkinc(
    phi: npt.ArrayLike, m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None
) -> Value:
    """Incomplete elliptic integral of the first kind F(phi | m), phi in radians."""
    p, is_mc = _param(m, mc)
    r, shape = _two(lambda x, y: _hitch._ell2("f", x, y, is_mc), phi, p)
    return _out(r, shape)


def ellipeinc(
    phi: npt.ArrayLike, m: Optional[npt.ArrayLike] = None, *, mc: Optional[npt.ArrayLike] = None
) -> Value:
    """Incomplete elliptic integral of the second kind E(phi | m), phi in radians."""
    p, is_mc = _param(m, mc)
    r, shape = _two(lambda x, y: _hitch._ell2("einc", x, y, is_mc), phi, p)
    return _out(r, shape)
