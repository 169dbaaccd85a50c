"""Elliptic functions against the committed mpmath data
(crates/elliptic/tests/data/reference.csv, generator in crates/elliptic/tools)
and against scipy.special; scalars and arrays."""

from __future__ import annotations

import csv
import math
from collections import defaultdict
from typing import Dict, List, Tuple

import numpy as np
import pytest

import hitch
from hitch import elliptic as el

EPS = np.finfo(np.float64).eps
# The Rust crate's targets (hitch_elliptic::prec): max excess error 4 ε (2 ε
# for K and E), median excess 0.5 ε; excess = relative error / max(cond, 1).
MAX_EXCESS, COMPLETE_MAX, MEDIAN_EXCESS = 4.0, 2.0, 0.5
FUNCS = {"K", "E", "F", "Einc", "sn", "cn", "dn", "am"}


def rows(root) -> List[Dict[str, str]]:
    with open(root / "crates/elliptic/tests/data/reference.csv", newline="") as f:
        return [r for r in csv.DictReader(f) if r["func"] in FUNCS and r["pk"] in ("m", "mc")]


def num(s: str) -> float:
    return 0.0 if s == "" else float(s)


def evaluate(func: str, x: np.ndarray, p: np.ndarray, mc: bool) -> np.ndarray:
    kw = {"mc": p} if mc else {"m": p}
    if func == "K":
        return el.ellipk(**kw)
    if func == "E":
        return el.ellipe(**kw)
    if func == "F":
        return el.ellipkinc(x, **kw)
    if func == "Einc":
        return el.ellipeinc(x, **kw)
    if func == "am":
        return el.am(x, **kw)
    s, c, d = el.sn_cn_dn(x, **kw)
    return {"sn": s, "cn": c, "dn": d}[func]


def test_against_mpmath(root) -> None:
    groups: Dict[Tuple[str, str], List[Dict[str, str]]] = defaultdict(list)
    for r in rows(root):
        groups[(r["func"], r["pk"])].append(r)
    assert sum(len(v) for v in groups.values()) > 10000
    excess: Dict[str, List[float]] = defaultdict(list)
    for (func, pk), rs in groups.items():
        x = np.array([num(r["x"]) for r in rs])
        p = np.array([num(r["p"]) for r in rs])
        ref = np.array([float(r["ref"]) for r in rs])
        cond = np.array([math.inf if r["cond"] == "inf" else float(r["cond"]) for r in rs])
        got = evaluate(func, x, p, pk == "mc")
        with np.errstate(divide="ignore", invalid="ignore"):
            err = np.where(ref == 0, np.abs(got), np.abs((got - ref) / ref)) / EPS
        err = np.where(np.isnan(err), np.inf, err)
        excess[func].extend(err / np.maximum(cond, 1.0))
    for func, e in excess.items():
        a = np.array(e)
        top = COMPLETE_MAX if func in ("K", "E") else MAX_EXCESS
        assert a.max() <= top, (func, a.max())
        assert np.median(a) <= MEDIAN_EXCESS, (func, np.median(a))


def test_against_scipy_in_the_bulk() -> None:
    sp = pytest.importorskip("scipy.special")
    rng = np.random.default_rng(7)
    u = rng.uniform(-6, 6, 5000)
    m = rng.uniform(0, 0.9, 5000)
    ours = el.ellipj(u, m)
    theirs = sp.ellipj(u, m)
    for a, b in zip(ours, theirs):
        assert np.allclose(a, b, rtol=1e-12, atol=1e-13)
    assert np.allclose(el.ellipk(m), sp.ellipk(m), rtol=1e-14)
    assert np.allclose(el.ellipe(m), sp.ellipe(m), rtol=1e-14)
    phi = rng.uniform(-3, 3, 5000)
    assert np.allclose(el.ellipkinc(phi, m), sp.ellipkinc(phi, m), rtol=1e-12)
    assert np.allclose(el.ellipeinc(phi, m), sp.ellipeinc(phi, m), rtol=1e-12)
    p = 10.0 ** rng.uniform(-300, 0, 100)
    assert np.allclose(el.ellipkm1(p), sp.ellipkm1(p), rtol=1e-13)


def test_near_one_no_worse_than_scipy(root) -> None:
    """Near m = 1 (the `near1` rows, mc = 10^-s) hitch's sn, cn, dn given mc
    are within a few ε of mpmath, where scipy, which takes m, is not."""
    sp = pytest.importorskip("scipy.special")
    rs = [r for r in rows(root) if r["cat"] == "near1" and r["pk"] == "mc" and r["func"] in ("cn", "dn")]
    assert len(rs) > 100
    ours, theirs = [], []
    for r in rs:
        u, mc, ref = float(r["x"]), float(r["p"]), float(r["ref"])
        if ref == 0:
            continue
        i = 1 if r["func"] == "cn" else 2
        ours.append(abs(el.sn_cn_dn(u, mc=mc)[i] - ref) / abs(ref) / max(float(r["cond"]), 1.0))
        theirs.append(abs(sp.ellipj(u, 1.0 - mc)[i] - ref) / abs(ref) / max(float(r["cond"]), 1.0))
    assert max(ours) <= MAX_EXCESS * EPS
    assert max(theirs) > 1e3 * max(ours)


def test_scalars_and_broadcasting() -> None:
    s, c, d = el.sn_cn_dn(0.5, 0.3)
    assert isinstance(s, float) and isinstance(d, float)
    assert s * s + c * c == pytest.approx(1.0, abs=4 * EPS)
    u = np.linspace(0, 3, 12).reshape(3, 4)
    S, C, D = el.sn_cn_dn(u, 0.3)
    assert S.shape == (3, 4)
    assert S[1, 2] == el.sn_cn_dn(float(u[1, 2]), 0.3)[0]
    mm = np.array([0.1, 0.5, 0.9])
    K = el.ellipk(mm)
    assert [K[i] for i in range(3)] == [el.ellipk(float(v)) for v in mm]
    assert el.ellipk(mc=1e-300) == el.ellipkm1(1e-300)
    assert el.ellipk(1.0) == math.inf
    assert math.isnan(el.ellipk(2.0))  # outside the domain: NaN, as in scipy
    assert math.isnan(el.sn_cn_dn(math.nan, 0.5)[0])
    with pytest.raises(hitch.InvalidInputError):
        el.sn_cn_dn(np.zeros(3), np.zeros(4))  # shapes do not broadcast
    with pytest.raises(hitch.InvalidInputError):
        el.ellipk("abc")
    with pytest.raises(hitch.InvalidInputError):
        el.sn_cn_dn(0.5)  # neither m nor mc
    with pytest.raises(ValueError):
        el.sn_cn_dn(0.5, 0.2, mc=0.8)  # both
