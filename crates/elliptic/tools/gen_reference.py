#!/usr/bin/env python3
"""High-precision reference data for the ``hitch-elliptic`` crate.

Usage (from the workspace root)::

    pip install mpmath==1.3.0
    python3 crates/elliptic/tools/gen_reference.py

writes ``crates/elliptic/tests/data/reference.csv`` and prints the row counts
per function x category (paste them into ``tests/data/README.md``).  The
output is deterministic: inputs come from ``random.Random(20261212)`` and the
mpmath version is pinned (asserted) to 1.3.0.

Conventions
-----------
* Parameter ``m = k**2`` (DLMF / scipy), ``mc = 1 - m``.
* ``K(m)``, ``E(m)``: complete integrals of the first / second kind.
* ``F(phi|m)``, ``Einc = E(phi|m)``: incomplete integrals for any real phi,
  quasi-periodic: ``F(phi + j*pi) = F(phi) + 2jK``, ``E(phi + j*pi) = E(phi) + 2jE``.
* ``sn, cn, dn`` (``mpmath.ellipfun``); ``am(u|m)`` the continuous amplitude
  (``am(u + 2K) = am(u) + pi``); ``eps(u|m) = int_0^u dn^2 = E(am(u|m)|m)``
  (Jacobi epsilon); ``zeta(u|m) = eps(u|m) - (E/K) u`` (Jacobi zeta);
  ``Zphi(phi|m) = E(phi|m) - (E/K) F(phi|m)``;
  ``einv(e|m)`` = the real phi with ``E(phi|m) = e``.

Inputs
------
Every input is an exactly representable double, written as Python
``repr(float)`` and converted with ``mpf(float)`` (exact).  Column ``pk``
says how the double ``p`` defines the parameter:

* ``m``  : m = p
* ``mc`` : m = 1 - p, computed exactly (working precision is raised so that
  1 - p is exact; this is how mc down to 1e-300 is tested)
* ``k``  : m = p**2, exactly.

Evaluation
----------
Each value is computed at a base precision (40 digits, raised where the
parameter needs more digits to be exact or where the function cancels, e.g.
zeta / Zphi for tiny m) and again at 25 more digits; the two must agree to
32 significant digits, otherwise the precision is doubled and the comparison
repeated.  A result that comes out exactly 0 where the true value is not
known to be 0 also forces more precision.  The higher-precision value is
written with 25 significant digits.

For 0 <= m < 1 and m < 0 the Jacobi functions are evaluated on the reduced
argument r = u - 2jK, j = round(u/(2K)) (sn, cn change sign with j, dn does
not), am = j*pi + atan2(sn(r), cn(r)) and eps = 2jE + E(am(r)|m) with
E(am(r)|m) from Carlson's RF/RD using sin = sn(r), cos = cn(r),
sqrt(1 - m sin^2) = dn(r).  F and E(phi) are reduced the same way,
phi = j*pi + psi, |psi| <= pi/2, then F(psi) = s RF(c^2, c^2 + mc s^2, 1),
E(psi) = s RF - (m/3) s^3 RD(c^2, c^2 + mc s^2, 1).  For m > 1 (sn, cn, dn
only) mpmath's ellipfun is called directly and every row is checked against
the reciprocal-modulus transformation (DLMF 22.17.2-4).  einv is solved with
mpmath.findroot (bracketing Anderson solver on |psi| <= pi/2 after the same
quasi-period reduction), polished by Newton steps, with a safeguarded
bisection/Newton fallback.

Output format (CSV, header ``func,cat,pk,p,x,ref,cond``)
--------------------------------------------------------
* ``func``: K, E, F, Einc, Zphi, sn, cn, dn, am, eps, zeta, einv
* ``cat`` : bulk, near1, tinymc, smallm, largeu, nearK, nearpi2, mgt1, negm, zero
* ``pk``, ``p``: parameter kind and value (see above)
* ``x``   : u (sn, cn, dn, am, eps, zeta), phi (F, Einc, Zphi), e (einv),
  empty for K and E
* ``ref`` : reference value, 25 significant digits (trailing zeros dropped),
  ``mpmath.nstr(v, 25, min_fixed=0, max_fixed=0)``: exponent form such as
  ``1.234567890123456789012345e-5`` / ``1.45e+2``, no exponent when it would
  be 0 (``1.6953...``), ``0.0`` for exact zeros; all parse with Rust
  ``str::parse::<f64>``
* ``cond``: condition number |x f'(x) / f(x)| w.r.t. x, 3 significant
  digits; 1 for K and E, 0 when x == 0, ``inf`` when f(x) == 0 and x != 0.

Categories
----------
* bulk   : m uniform in [0, 0.99], u / phi uniform in [-6, 6]
* near1  : mc = 10^-s, s uniform in [2, 16]; rows for pk = mc, pk = m
  (m = 1 - mc rounded) and pk = k (k = sqrt(1 - mc) rounded) with the same
  x; u in [-30, 30], phi in [-6, 6]
* tinymc : pk = mc, mc = 10^-s, s uniform in [16, 300] (K, E, F, Einc, sn,
  cn, dn); u in [-30, 30] or [-800, 800], phi in [-6, 6]
* smallm : m = 10^-s, s uniform in [3, 300], and m = 0 exactly
* largeu : |u| or |phi| log-uniform in [10, 1e5] (random sign), m in
  [0, 0.99] or mc = 10^-s, s in [2, 16]
* nearK  : u = double nearest n*K(m), n in {-5..5}\\{0}, that +-1 and +-3 ulps,
  and double nearest n*K +- 1e-8*K; bulk m, m = 0.5 and near-1 m (all pk)
* nearpi2: phi = double nearest n*pi/2, n in {-6..6}\\{0}, +-1 and +-3 ulps,
  and that +- 1e-8 (F, Einc, Zphi)
* mgt1   : m uniform in (1, 100] and m = 1 + 10^-s, s in [2, 15.5]; u in
  [-10, 10] (sn, cn, dn)
* negm   : m uniform in [-100, 0) (K, E, F, Einc, sn, cn, dn)
* zero   : x = 0 exactly, various m
For einv the x value is e = E(phi|m) rounded to double, phi drawn from the
phi range of the category; the reference is the exact solution for that e.
Rows whose m would round to exactly 1 (pk = k near 1) are redrawn.
"""

import math
import os
import random
import sys
import time
from collections import OrderedDict

import mpmath
from mpmath import mp, mpf

assert mpmath.__version__ == "1.3.0", mpmath.__version__

BASE_DPS = 40
OUT_DIGITS = 25
AGREE_DIGITS = 32
MAX_DPS = 4000

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "tests", "data", "reference.csv")

FUNCS = ["K", "E", "F", "Einc", "Zphi", "sn", "cn", "dn", "am", "eps", "zeta", "einv"]
CATS = ["bulk", "near1", "tinymc", "smallm", "largeu", "nearK", "nearpi2", "mgt1", "negm", "zero"]
XFUNCS = [f for f in FUNCS if f not in ("K", "E")]
PHI_FUNCS = ("F", "Einc", "Zphi")
U_FUNCS = ("sn", "cn", "dn", "am", "eps", "zeta")


# ----------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------

def to_double(v):
    """Round an mpf to the nearest double (mpmath's float() truncates)."""
    return mpmath.libmp.to_float(mpf(v)._mpf_, rnd=mpmath.libmp.round_nearest)


def make_m(pk, p):
    if pk == "m":
        return mpf(p)
    if pk == "mc":
        return 1 - mpf(p)
    if pk == "k":
        return mpf(p) ** 2
    raise ValueError(pk)


def make_mc(pk, p):
    if pk == "mc":
        return mpf(p)
    return 1 - make_m(pk, p)


def carlson_FE(s, c, d2, m, need_e=True):
    """F and E of an amplitude psi with |psi| <= pi/2, given s = sin psi,
    c = cos psi >= 0 and d2 = 1 - m s^2."""
    c2 = c * c
    rf = mpmath.elliprf(c2, d2, 1)
    F = s * rf
    if not need_e:
        return F, None
    E = F - m / 3 * s ** 3 * mpmath.elliprd(c2, d2, 1)
    return F, E


def inc_FE(phi, m, mc, Kc, Ec):
    """Incomplete F(phi|m), E(phi|m) for real phi and m < 1."""
    j = mpmath.nint(phi / mp.pi)
    psi = phi - j * mp.pi
    s, c = mpmath.sin(psi), mpmath.cos(psi)
    d2 = c * c + mc * s * s
    F, E = carlson_FE(s, c, d2, m)
    if j != 0:
        F += 2 * j * Kc
        E += 2 * j * Ec
    return F, E, d2


def jacobi_reduced(u, m, Kc):
    """sn, cn, dn of u and the reduced data (j, sn_r, cn_r, dn_r), m < 1."""
    j = mpmath.nint(u / (2 * Kc))
    r = u - 2 * j * Kc
    snr = mpmath.ellipfun("sn", r, m=m)
    cnr = mpmath.ellipfun("cn", r, m=m)
    dnr = mpmath.ellipfun("dn", r, m=m)
    out = []
    for v in (snr, cnr, dnr):
        if isinstance(v, mpmath.mpc):  # m < 0: q < 0, theta values come back complex
            assert abs(v.imag) <= mpf(10) ** (-mp.dps + 5), (u, m, v)
            v = v.real
        out.append(v)
    snr, cnr, dnr = out
    sgn = -1 if int(j) % 2 else 1
    return sgn * snr, sgn * cnr, dnr, j, snr, cnr, dnr


def solve_einv(e, m, mc, Kc, Ec):
    j = mpmath.nint(e / (2 * Ec))
    r = e - 2 * j * Ec
    half = mp.pi / 2

    def Ef(psi):
        s, c = mpmath.sin(psi), mpmath.cos(psi)
        return carlson_FE(s, c, c * c + mc * s * s, m)[1]

    def g(psi):
        return Ef(psi) - r

    def dg(psi):
        s, c = mpmath.sin(psi), mpmath.cos(psi)
        return mpmath.sqrt(c * c + mc * s * s)

    tol = mpf(10) ** (-mp.dps + 5)
    psi = None
    try:
        psi = mpmath.findroot(g, (-half, half), solver="anderson", tol=tol ** 2)
        for _ in range(5):  # Newton polish
            step = g(psi) / dg(psi)
            psi -= step
            if abs(step) <= tol * max(1, abs(psi)):
                break
        if not (-half <= psi <= half) or abs(g(psi)) > tol * max(1, abs(r)):
            psi = None
    except (ValueError, ZeroDivisionError):
        psi = None
    if psi is None:  # safeguarded Newton / bisection
        lo, hi = -half, half
        psi = r / Ec * half
        for _ in range(20 * mp.dps):
            f = g(psi)
            if f > 0:
                hi = psi
            else:
                lo = psi
            d = dg(psi)
            new = psi - f / d if d != 0 else (lo + hi) / 2
            if not (lo < new < hi):
                new = (lo + hi) / 2
            if abs(new - psi) <= tol * max(1, abs(psi)) or hi - lo <= tol:
                psi = new
                break
            psi = new
    phi = j * mp.pi + psi
    s = mpmath.sin(psi)
    deriv = 1 / mpmath.sqrt(mpmath.cos(psi) ** 2 + mc * s * s)
    return phi, deriv


# ----------------------------------------------------------------------------
# evaluation at a given precision: returns (value, derivative wrt x or None)
# ----------------------------------------------------------------------------

def compute(func, pk, p, x, dps):
    with mp.workdps(dps):
        m = make_m(pk, p)
        mc = make_mc(pk, p)
        if func == "K":
            return mpmath.ellipk(m), None
        if func == "E":
            return mpmath.ellipe(m), None
        X = mpf(x)
        if X == 0:  # exact values at the origin (theta quotients leave ~1e-(dps+7) noise)
            if func in ("cn", "dn"):
                return mpf(1), mpf(0)
            if func in ("F", "einv"):
                return mpf(0), 1 / mpf(1)
            return mpf(0), mpf(1)  # derivative unused (cond = 0 at x = 0)
        if m > 1:
            assert func in ("sn", "cn", "dn")
            v = mpmath.ellipfun(func, X, m=m)
            if isinstance(v, mpmath.mpc):
                assert abs(v.imag) <= mpf(10) ** (-dps + 5), v
                v = v.real
            # reciprocal-modulus transformation, DLMF 22.17
            sm = mpmath.sqrt(m)
            w = sm * X
            if func == "sn":
                t = mpmath.ellipfun("sn", w, m=1 / m) / sm
            elif func == "cn":
                t = mpmath.ellipfun("dn", w, m=1 / m)
            else:
                t = mpmath.ellipfun("cn", w, m=1 / m)
            assert abs(t - v) <= mpf(10) ** (-dps + 8) * max(1, abs(v)), (func, p, x, v, t)
            sn = mpmath.ellipfun("sn", X, m=m)
            cn = mpmath.ellipfun("cn", X, m=m)
            dn = mpmath.ellipfun("dn", X, m=m)
            sn, cn, dn = (mpmath.re(a) for a in (sn, cn, dn))
            d = {"sn": cn * dn, "cn": -sn * dn, "dn": -m * sn * cn}[func]
            return v, d
        Kc = mpmath.ellipk(m)
        Ec = mpmath.ellipe(m)
        if func in PHI_FUNCS:
            F, E, d2 = inc_FE(X, m, mc, Kc, Ec)
            dl = mpmath.sqrt(d2)
            if func == "F":
                return F, 1 / dl
            if func == "Einc":
                return E, dl
            return E - Ec / Kc * F, dl - Ec / Kc / dl
        if func == "einv":
            return solve_einv(X, m, mc, Kc, Ec)
        sn, cn, dn, j, snr, cnr, dnr = jacobi_reduced(X, m, Kc)
        if func == "sn":
            return sn, cn * dn
        if func == "cn":
            return cn, -sn * dn
        if func == "dn":
            return dn, -m * sn * cn
        if func == "am":
            return j * mp.pi + mpmath.atan2(snr, cnr), dn
        # eps / zeta
        _, Er = carlson_FE(snr, cnr, dnr * dnr, m)
        eps = 2 * j * Ec + Er
        if func == "eps":
            return eps, dn * dn
        if func == "zeta":
            return eps - Ec / Kc * X, dn * dn - Ec / Kc
    raise ValueError(func)


def known_zero(func, pk, p, x):
    if func in ("K", "E"):
        return False
    if x == 0.0 and func not in ("cn", "dn"):
        return True
    if func in ("zeta", "Zphi") and pk == "m" and p == 0.0:
        return True
    return False


def base_dps(func, pk, p, x):
    d = BASE_DPS
    if pk == "mc" and 0 < p < 1e-6:
        d += int(-math.log10(p)) + 20
    if func in ("zeta", "Zphi") and pk == "m" and 0 < p < 1e-3:
        d += int(-math.log10(p)) + 10
    if x is not None and abs(x) > 100:
        d += int(math.log10(abs(x)))
    return d


STATS = {"escalations": 0, "max_dps": 0}


def evaluate(func, pk, p, x):
    d = base_dps(func, pk, p, x)
    kz = known_zero(func, pk, p, x)
    prev = compute(func, pk, p, x, d)
    while True:
        d2 = d + 25
        cur = compute(func, pk, p, x, d2)
        with mp.workdps(d2 + 10):
            a, b = prev[0], cur[0]
            if b == 0:
                ok = a == 0 and kz
            else:
                ok = abs(a - b) <= mpf(10) ** (-AGREE_DIGITS) * abs(b)
        if ok:
            STATS["max_dps"] = max(STATS["max_dps"], d2)
            return cur, d2
        STATS["escalations"] += 1
        d = 2 * d
        if d > MAX_DPS:
            raise RuntimeError("no convergence: %r" % ((func, pk, p, x),))
        prev = compute(func, pk, p, x, d)


def fmt_ref(v):
    if v == 0:
        return "0.0"
    s = mpmath.nstr(v, OUT_DIGITS, min_fixed=0, max_fixed=0)
    float(s)
    return s


def fmt_cond(func, x, val, deriv, dps):
    if func in ("K", "E"):
        return "1"
    if x == 0.0:
        return "0"
    if val == 0:
        return "inf"
    with mp.workdps(dps):
        c = abs(mpf(x) * deriv / val)
    return "%.3g" % to_double(c)


# ----------------------------------------------------------------------------
# input generation
# ----------------------------------------------------------------------------

rng = random.Random(20261212)


def near1_params(smin=2.0, smax=16.0):
    """(mc, m, k) doubles for mc = 10^-s; redraw if m or k round to 1."""
    while True:
        s = rng.uniform(smin, smax)
        mc = 10.0 ** (-s)
        m = 1.0 - mc  # correctly rounded 1 - mc
        with mp.workdps(60):
            k = to_double(mpmath.sqrt(1 - mpf(mc)))
        if m < 1.0 and k < 1.0:
            return [("mc", mc), ("m", m), ("k", k)]


def e_of_phi(pk, p, phi):
    with mp.workdps(60):
        m = make_m(pk, p)
        mc = make_mc(pk, p)
        F, E, _ = inc_FE(mpf(phi), m, mc, mpmath.ellipk(m), mpmath.ellipe(m))
        return to_double(E)


def x_for(func, pk, p, urange, phirange):
    """Draw an x for func: u from urange, phi from phirange (tuples (lo, hi))."""
    if func in U_FUNCS:
        return rng.uniform(*urange)
    phi = rng.uniform(*phirange)
    if func == "einv":
        return e_of_phi(pk, p, phi)
    return phi


def loguniform_signed(lo, hi):
    v = 10.0 ** rng.uniform(math.log10(lo), math.log10(hi))
    return v if rng.random() < 0.5 else -v


def build_inputs():
    rows = []  # (func, cat, pk, p, x)

    def add(func, cat, pk, p, x):
        rows.append((func, cat, pk, p, x))

    # bulk
    for func in FUNCS:
        n = 200 if func in ("K", "E") else 400
        for _ in range(n):
            m = rng.uniform(0.0, 0.99)
            x = None if func in ("K", "E") else x_for(func, "m", m, (-6, 6), (-6, 6))
            add(func, "bulk", "m", m, x)

    # near1
    for func in FUNCS:
        n = 60 if func in ("K", "E") else 100
        for _ in range(n):
            kinds = near1_params()
            if func in ("K", "E"):
                for pk, p in kinds:
                    add(func, "near1", pk, p, None)
                continue
            if func in U_FUNCS:
                u = rng.uniform(-30, 30)
                for pk, p in kinds:
                    add(func, "near1", pk, p, u)
            else:
                phi = rng.uniform(-6, 6)
                for pk, p in kinds:
                    x = e_of_phi(pk, p, phi) if func == "einv" else phi
                    add(func, "near1", pk, p, x)

    # tinymc
    for func in ("K", "E", "F", "Einc", "sn", "cn", "dn"):
        for i in range(150):
            mc = 10.0 ** (-rng.uniform(16, 300))
            if func in ("K", "E"):
                x = None
            elif func in ("F", "Einc"):
                x = rng.uniform(-6, 6)
            else:
                x = rng.uniform(-30, 30) if i % 2 == 0 else rng.uniform(-800, 800)
            add(func, "tinymc", "mc", mc, x)

    # smallm
    for func in FUNCS:
        for i in range(63):
            m = 0.0 if i < 3 else 10.0 ** (-rng.uniform(3, 300))
            x = None if func in ("K", "E") else x_for(func, "m", m, (-6, 6), (-6, 6))
            add(func, "smallm", "m", m, x)

    # largeu
    for func in XFUNCS:
        for i in range(200):
            if i % 4 == 3:
                pk, p = "mc", 10.0 ** (-rng.uniform(2, 16))
            else:
                pk, p = "m", rng.uniform(0.0, 0.99)
            big = loguniform_signed(10, 1e5)
            if func == "einv":
                x = e_of_phi(pk, p, big)
            else:
                x = big
            add(func, "largeu", pk, p, x)

    # parameter sets for nearK / nearpi2
    def special_params():
        ps = [("m", rng.uniform(0.0, 0.99)) for _ in range(6)]
        ps.append(("m", 0.5))
        for _ in range(2):
            ps.extend(near1_params())
        return ps

    # nearK
    for pk, p in special_params():
        with mp.workdps(80):
            Kc = mpmath.ellipk(make_m(pk, p))
        for n in [i for i in range(-5, 6) if i != 0]:
            with mp.workdps(80):
                u0 = to_double(n * Kc)
                ua = to_double(n * Kc + mpf("1e-8") * Kc)
                ub = to_double(n * Kc - mpf("1e-8") * Kc)
            us = [u0,
                  math.nextafter(u0, math.inf), math.nextafter(u0, -math.inf),
                  u0 + 3 * math.ulp(u0), u0 - 3 * math.ulp(u0), ua, ub]
            for func in U_FUNCS:
                for u in us:
                    add(func, "nearK", pk, p, u)

    # nearpi2
    for pk, p in special_params():
        for n in [i for i in range(-6, 7) if i != 0]:
            with mp.workdps(80):
                f0 = to_double(n * mp.pi / 2)
            fs = [f0,
                  math.nextafter(f0, math.inf), math.nextafter(f0, -math.inf),
                  f0 + 3 * math.ulp(f0), f0 - 3 * math.ulp(f0), f0 + 1e-8, f0 - 1e-8]
            for func in PHI_FUNCS:
                for phi in fs:
                    add(func, "nearpi2", pk, p, phi)

    # mgt1
    for func in ("sn", "cn", "dn"):
        for i in range(300):
            if i % 2 == 0:
                m = 1.0
                while m <= 1.0:
                    m = rng.uniform(1.0, 100.0)
            else:
                m = 1.0
                while m <= 1.0:
                    m = 1.0 + 10.0 ** (-rng.uniform(2, 15.5))
            add(func, "mgt1", "m", m, rng.uniform(-10, 10))

    # negm
    for func in ("K", "E", "F", "Einc", "sn", "cn", "dn"):
        for _ in range(100):
            m = 0.0
            while m >= 0.0:
                m = rng.uniform(-100.0, 0.0)
            x = None
            if func in ("F", "Einc"):
                x = rng.uniform(-6, 6)
            elif func in ("sn", "cn", "dn"):
                x = rng.uniform(-10, 10)
            add(func, "negm", "m", m, x)

    # zero
    zparams = [("m", 0.0), ("m", 1e-300), ("m", 0.3), ("m", 0.9), ("m", rng.uniform(0, 0.99))]
    zparams += near1_params()
    zparams += [("mc", 1e-200)]
    for func in XFUNCS:
        ps = list(zparams)
        if func in ("F", "Einc", "sn", "cn", "dn"):
            ps.append(("m", -7.5))
        if func in ("sn", "cn", "dn"):
            ps.append(("m", 4.0))
        for pk, p in ps:
            add(func, "zero", pk, p, 0.0)
    return rows


# ----------------------------------------------------------------------------
# sanity checks
# ----------------------------------------------------------------------------

def sanity():
    with mp.workdps(BASE_DPS):
        for m in (mpf("0.3"), mpf("0.9"), 1 - mpf(10) ** -12, mpf(-4), mpf(7)):
            for u in (mpf("0.7"), mpf("-3.1"), mpf("12.25")):
                sn = mpmath.re(mpmath.ellipfun("sn", u, m=m))
                cn = mpmath.re(mpmath.ellipfun("cn", u, m=m))
                dn = mpmath.re(mpmath.ellipfun("dn", u, m=m))
                tol = mpf(10) ** (-BASE_DPS + 6)
                assert abs(sn ** 2 + cn ** 2 - 1) < tol
                assert abs(dn ** 2 + m * sn ** 2 - 1) < tol
        # eps(K) = E, zeta(K) = 0, am(K) = pi/2
        for p in (0.3, 0.9):
            Kd = to_double(mpmath.ellipk(p))
            with mp.workdps(80):
                Kc, Ec = mpmath.ellipk(p), mpmath.ellipe(p)
                u = mpf(Kd)
                corr = (u - Kc)  # eps'(K) = dn(K)^2 = 1 - m
                ev = compute("eps", "m", p, Kd, 60)[0]
                assert abs(ev - (Ec + corr * (1 - mpf(p)))) < mpf(10) ** -40
                # direct quadrature of dn^2
                q = mpmath.quad(lambda t: mpmath.ellipfun("dn", t, m=p) ** 2, [0, u])
                assert abs(q - ev) < mpf(10) ** -40
        # K(m0) = 2 E(m0) with m0 = k0^2
        m0 = mpf("0.826114765984970")
        assert abs(mpmath.ellipk(m0) - 2 * mpmath.ellipe(m0)) < 1e-12
        k0 = mpf("0.908908557548541")
        assert abs(k0 ** 2 - m0) < 1e-14
        # F / E quasi-periodicity and agreement with mpmath's own ellipf/ellipe
        for m in (mpf("0.25"), mpf("0.99")):
            for phi in (mpf("0.4"), mpf("-2.9"), mpf("7.7")):
                F, E, _ = inc_FE(phi, m, 1 - m, mpmath.ellipk(m), mpmath.ellipe(m))
                assert abs(F - mpmath.ellipf(phi, m)) < mpf(10) ** -35
                assert abs(E - mpmath.ellipe(phi, m)) < mpf(10) ** -35
        # einv inverts Einc
        for m in (0.2, 0.999999):
            for phi in (0.3, -1.5, 5.0):
                e = e_of_phi("m", m, phi)
                ph = compute("einv", "m", m, e, 50)[0]
                E = compute("Einc", "m", m, to_double(ph), 50)[0]
                assert abs(E - e) < 1e-14 * max(1, abs(e))
        # am continuity: am(u + 2K) = am(u) + pi
        Kc = mpmath.ellipk(mpf("0.7"))
        a1 = compute("am", "m", 0.7, 0.3, 50)[0]
        with mp.workdps(50):
            a2 = compute("am", "m", 0.7, to_double(mpf(0.3) + 2 * mpmath.ellipk(mpf(0.7))), 50)[0]
            assert abs(a2 - a1 - mp.pi) < 1e-14
    print("sanity checks passed")


# ----------------------------------------------------------------------------

def main():
    t0 = time.time()
    sanity()
    inputs = build_inputs()
    print("%d inputs" % len(inputs))
    counts = OrderedDict()
    lines = ["func,cat,pk,p,x,ref,cond"]
    skipped = 0
    for i, (func, cat, pk, p, x) in enumerate(inputs):
        (val, deriv), dps = evaluate(func, pk, p, x)
        with mp.workdps(dps):
            if not mpmath.isfinite(val):
                skipped += 1
                continue
            ref = fmt_ref(val)
        cond = fmt_cond(func, x, val, deriv, dps)
        xs = "" if x is None else repr(float(x))
        lines.append(",".join([func, cat, pk, repr(float(p)), xs, ref, cond]))
        counts[(func, cat)] = counts.get((func, cat), 0) + 1
        if (i + 1) % 2000 == 0:
            print("  %d / %d  (%.0f s)" % (i + 1, len(inputs), time.time() - t0), flush=True)
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")

    # sanity: every ref parses as a float
    for ln in lines[1:]:
        parts = ln.split(",")
        float(parts[5])
        float(parts[3])
    print("wrote %s: %d rows (skipped %d non-finite), escalations %d, max dps %d"
          % (os.path.normpath(OUT), len(lines) - 1, skipped, STATS["escalations"], STATS["max_dps"]))

    # table func x cat
    cats = [c for c in CATS if any((f, c) in counts for f in FUNCS)]
    w = max(len(c) for c in cats) + 1
    hdr = "| func | " + " | ".join(cats) + " | total |"
    print(hdr)
    print("|" + "---|" * (len(cats) + 2))
    tot_c = {c: 0 for c in cats}
    for fn in FUNCS:
        r = [counts.get((fn, c), 0) for c in cats]
        for c, v in zip(cats, r):
            tot_c[c] += v
        print("| %s | " % fn + " | ".join(str(v) for v in r) + " | %d |" % sum(r))
    print("| total | " + " | ".join(str(tot_c[c]) for c in cats) + " | %d |" % sum(tot_c.values()))
    print("run time %.1f s" % (time.time() - t0))


if __name__ == "__main__":
    main()
