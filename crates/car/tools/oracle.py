#!/usr/bin/env python3
"""Independent high-precision oracle for Dubins and Reeds-Shepp path lengths.

Written without the closed-form formulas of Reeds & Shepp (1990) or of
hitch-car: every word is solved geometrically, by turning circles and
shooting, over a *superset* of the Reeds-Shepp words (all gear patterns of
CSC, CCC and CC_uC_uC; the C_{pi/2} families with both letters everywhere),
first located in float64 by scanning the one free parameter, then refined at
40 significant digits with mpmath and checked by integrating the path at 40
digits (end error < 1e-30). The answer is the least verified length.

Because the words are a superset and every candidate is verified, the oracle
can only err by *missing* a solution (a root between two scan samples of
the same sign); hitch-car can only err by missing one or by a wrong formula.
The two are independent.

Usage (regenerates the committed CSV; takes ~15 minutes on one core):

    python3 crates/car/tools/oracle.py --n 2000 --seed 20261212 \
        > crates/car/tests/data/car_oracle.csv
    python3 crates/car/tools/oracle.py --n 300 --seed 5 --half 2 \
        > crates/car/tests/data/car_oracle_close.csv
    python3 crates/car/tools/oracle.py --markov --n 1000 --seed 3 --half 4 \
        > crates/car/tests/data/car_oracle_markov.csv

Requires python3 and mpmath==1.3.0 (pip install mpmath==1.3.0).
Columns: x,y,theta (the goal; start (0,0,0), R = 1; inputs are printed with
repr() so they round-trip exactly), dubins, dubins_word, reeds_shepp,
reeds_shepp_word (lengths to 25 significant digits).
"""

import argparse
import itertools
import math
import random
import sys

import mpmath
from mpmath import mp, mpf

mp.dps = 40
K = {"L": 1, "R": -1, "S": 0}
OPP = {"L": "R", "R": "L"}
N_SCAN = 256


class FloatNS:
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    atan2 = staticmethod(math.atan2)
    sqrt = staticmethod(math.sqrt)
    acos = staticmethod(math.acos)
    hypot = staticmethod(math.hypot)
    pi = math.pi

    @staticmethod
    def num(v):
        return float(v)


class MpNS:
    sin = staticmethod(mp.sin)
    cos = staticmethod(mp.cos)
    atan2 = staticmethod(mp.atan2)
    sqrt = staticmethod(mp.sqrt)
    acos = staticmethod(mp.acos)
    hypot = staticmethod(mp.hypot)
    pi = +mp.pi

    @staticmethod
    def num(v):
        return mpf(v)


def mod2pi(ns, a):
    """a mod 2*pi in [0, 2*pi)."""
    tp = 2 * ns.pi
    r = a - tp * math.floor(float(a / tp))
    while r < 0:
        r += tp
    while r >= tp:
        r -= tp
    return r


def integrate(ns, pose, segs):
    """Integrate (letter, signed length) segments from pose = (x, y, th).

    Arcs use x += k (sin(th + k l) - sin th), y += k (cos th - cos(th + k l)),
    the direct antiderivative (not hitch-car's chord form)."""
    x, y, th = pose
    for letter, l in segs:
        k = K[letter]
        if k == 0:
            x += l * ns.cos(th)
            y += l * ns.sin(th)
        else:
            th2 = th + k * l
            x += k * (ns.sin(th2) - ns.sin(th))
            y += k * (ns.cos(th) - ns.cos(th2))
            th = th2
    return x, y, th


def center(ns, pose, letter):
    x, y, th = pose
    k = K[letter]
    return x - k * ns.sin(th), y + k * ns.cos(th)


def arclen(ns, a, b, letter, gear):
    """Arc length travelled on a circle from angular position a to b."""
    return mod2pi(ns, (b - a) * K[letter] * gear)


def ang(ns, p, c):
    return ns.atan2(p[1] - c[1], p[0] - c[0])


def pose_error(ns, segs, goal):
    e = integrate(ns, (ns.num(0), ns.num(0), ns.num(0)), segs)
    dth = e[2] - goal[2]
    dth = dth - 2 * ns.pi * round(float(dth / (2 * ns.pi)))
    return max(abs(e[0] - goal[0]), abs(e[1] - goal[1]), abs(dth))


# ---------------------------------------------------------------- families


def shoot(ns, A, gS, B, goal, t):
    """Word A S B: A[0] has free length t, B[-1] a free length fixed by the
    heading; the other segments of A and B are quarter turns (letter, gear, _). Returns
    (f, s, v, segs) with f = cross(heading, gap) (zero on a solution) and s
    the signed straight length."""
    q = ns.pi / 2  # the fixed quarter turns, at the working precision
    segsA = [(A[0][0], A[0][1] * t)] + [(l, g * q) for l, g, _ in A[1:]]
    xa, ya, tha = integrate(ns, (ns.num(0), ns.num(0), ns.num(0)), segsA)
    turn_b = sum(K[l] * g * q for l, g, _ in B[:-1])
    kl, gl = K[B[-1][0]], B[-1][1]
    v = mod2pi(ns, (goal[2] - tha - turn_b) * kl * gl)
    segsB = [(l, g * q) for l, g, _ in B[:-1]] + [(B[-1][0], gl * v)]
    back = [(l, -sl) for l, sl in reversed(segsB)]
    xb, yb, _ = integrate(ns, goal, back)
    c, s_ = ns.cos(tha), ns.sin(tha)
    dx, dy = xb - xa, yb - ya
    f = c * dy - s_ * dx
    s = c * dx + s_ * dy
    return f, s, v, segsA + [("S", s)] + segsB


def scan_roots(fn, lo, hi, n=N_SCAN):
    """Brackets [a, b] where fn changes sign (fn returns None where
    undefined). Jumps (|fa - fb| large) are kept; the refinement rejects
    them."""
    out = []
    prev = None
    h = (hi - lo) / n
    for i in range(n + 1):
        a = lo + i * h
        fa = fn(a)
        if fa is not None and prev is not None:
            pa, pf = prev
            if pf == 0 or (pf < 0) != (fa < 0):
                if abs(pf - fa) < 1.0:
                    out.append((pa, a))
        prev = (a, fa) if fa is not None else None
    return out


def refine(fn_mp, a, b):
    """Root of fn_mp in [a, b] at 40 digits (Illinois, then bisection)."""
    a, b = mpf(a), mpf(b)
    fa, fb = fn_mp(a), fn_mp(b)
    if fa is None or fb is None:
        return None
    if fa == 0:
        return a
    if fb == 0:
        return b
    if (fa < 0) == (fb < 0):
        return None
    for _ in range(200):
        # Illinois-modified regula falsi
        m = b - fb * (b - a) / (fb - fa)
        fm = fn_mp(m)
        if fm is None:
            m = (a + b) / 2
            fm = fn_mp(m)
            if fm is None:
                return None
        if abs(fm) < mpf(10) ** (-38) or abs(b - a) < mpf(10) ** (-38):
            return m
        if (fm < 0) == (fb < 0):
            b, fb = m, fm
            fa = fa / 2
        else:
            a, fa = m, fm
            fb = fb / 2
    return (a + b) / 2


class Cand:
    __slots__ = ("length", "segs", "gears", "redo")

    def __init__(self, length, segs, gears, redo):
        self.length = length
        self.segs = segs
        self.gears = gears
        self.redo = redo  # callable: mp -> list of (length, segs)


def word_of(segs, gears, signs):
    w = ""
    for (l, sl), g in zip(segs, gears):
        w += l
        if signs:
            w += "+" if g > 0 else "-"
    return w


def shooting_family(goal_f, goal_m, A, gS, B, out):
    gears = [g for _, g, _ in A] + [gS] + [g for _, g, _ in B]

    def ff(t):
        return shoot(FloatNS, A, gS, B, goal_f, t)[0]

    tp = 2 * math.pi
    for a, b in scan_roots(ff, 0.0, tp):
        # quick float solution at the midpoint of the bracket via secant
        lo, hi = a, b
        flo, fhi = ff(lo), ff(hi)
        for _ in range(60):
            m = 0.5 * (lo + hi)
            fm = ff(m)
            if (fm < 0) == (flo < 0):
                lo, flo = m, fm
            else:
                hi, fhi = m, fm
        t = 0.5 * (lo + hi)
        f, s, v, segs = shoot(FloatNS, A, gS, B, goal_f, t)
        if s * gS < -1e-9 or abs(f) > 1e-6:
            continue
        if pose_error(FloatNS, segs, goal_f) > 1e-7:
            continue
        length = sum(abs(sl) for _, sl in segs)

        def redo(a=a, b=b):
            def fm_(t):
                return shoot(MpNS, A, gS, B, goal_m, t)[0]

            t = refine(fm_, a, b)
            if t is None:
                return []
            f, s, v, segs = shoot(MpNS, A, gS, B, goal_m, t)
            if s * gS < -mpf(10) ** -30:
                return []
            return [segs]

        out.append(Cand(length, segs, gears, redo))


def ccc_family(ns, goal, X1, gears):
    X2 = OPP[X1]
    o = (ns.num(0), ns.num(0), ns.num(0))
    c1 = center(ns, o, X1)
    c3 = center(ns, goal, X1)
    d = ns.hypot(c3[0] - c1[0], c3[1] - c1[1])
    if d > 4 or d == 0:
        return []
    psi = ns.atan2(c3[1] - c1[1], c3[0] - c1[0])
    g = ns.acos(d / 4)
    res = []
    for beta in (psi + g, psi - g):
        c2 = (c1[0] + 2 * ns.cos(beta), c1[1] + 2 * ns.sin(beta))
        s1 = ((c1[0] + c2[0]) / 2, (c1[1] + c2[1]) / 2)
        s2 = ((c2[0] + c3[0]) / 2, (c2[1] + c3[1]) / 2)
        t = arclen(ns, ang(ns, (o[0], o[1]), c1), ang(ns, s1, c1), X1, gears[0])
        u = arclen(ns, ang(ns, s1, c2), ang(ns, s2, c2), X2, gears[1])
        v = arclen(ns, ang(ns, s2, c3), ang(ns, (goal[0], goal[1]), c3), X1, gears[2])
        res.append([(X1, gears[0] * t), (X2, gears[1] * u), (X1, gears[2] * v)])
    return res


def cccc_eval(ns, goal, X1, gears, alpha, branch, full=False):
    X2 = OPP[X1]
    o = (ns.num(0), ns.num(0), ns.num(0))
    c1 = center(ns, o, X1)
    c4 = center(ns, goal, X2)
    c2 = (c1[0] + 2 * ns.cos(alpha), c1[1] + 2 * ns.sin(alpha))
    dx, dy = c4[0] - c2[0], c4[1] - c2[1]
    d = ns.hypot(dx, dy)
    if d >= 4 or d == 0:
        return None
    h = ns.sqrt(4 - (d / 2) ** 2)
    m = ((c2[0] + c4[0]) / 2, (c2[1] + c4[1]) / 2)
    sgn = 1 if branch else -1
    c3 = (m[0] - sgn * h * dy / d, m[1] + sgn * h * dx / d)
    s12 = ((c1[0] + c2[0]) / 2, (c1[1] + c2[1]) / 2)
    s23 = ((c2[0] + c3[0]) / 2, (c2[1] + c3[1]) / 2)
    s34 = ((c3[0] + c4[0]) / 2, (c3[1] + c4[1]) / 2)
    u2 = arclen(ns, ang(ns, s12, c2), ang(ns, s23, c2), X2, gears[1])
    u3 = arclen(ns, ang(ns, s23, c3), ang(ns, s34, c3), X1, gears[2])
    if not full:
        return u2 - u3
    t = arclen(ns, ang(ns, (o[0], o[1]), c1), ang(ns, s12, c1), X1, gears[0])
    v = arclen(ns, ang(ns, s34, c4), ang(ns, (goal[0], goal[1]), c4), X2, gears[3])
    return [(X1, gears[0] * t), (X2, gears[1] * u2), (X1, gears[2] * u3), (X2, gears[3] * v)]


def cccc_family(goal_f, goal_m, X1, gears, out):
    for branch in (True, False):

        def ff(a):
            return cccc_eval(FloatNS, goal_f, X1, gears, a, branch)

        for a, b in scan_roots(ff, 0.0, 2 * math.pi):
            lo, hi = a, b
            flo = ff(lo)
            ok = True
            for _ in range(60):
                m = 0.5 * (lo + hi)
                fm = ff(m)
                if fm is None:
                    ok = False
                    break
                if (fm < 0) == (flo < 0):
                    lo, flo = m, fm
                else:
                    hi = m
            if not ok:
                continue
            al = 0.5 * (lo + hi)
            if abs(ff(al)) > 1e-6:
                continue
            segs = cccc_eval(FloatNS, goal_f, X1, gears, al, branch, full=True)
            if segs is None or pose_error(FloatNS, segs, goal_f) > 1e-7:
                continue
            length = sum(abs(sl) for _, sl in segs)

            def redo(a=a, b=b, branch=branch):
                def fm_(al):
                    return cccc_eval(MpNS, goal_m, X1, gears, al, branch)

                al = refine(fm_, a, b)
                if al is None:
                    return []
                segs = cccc_eval(MpNS, goal_m, X1, gears, al, branch, full=True)
                return [segs] if segs is not None else []

            out.append(Cand(length, segs, list(gears), redo))


def solve(goal_f, reverse):
    """All float candidates for one model."""
    goal_m = tuple(mpf(v) for v in goal_f)
    out = []
    gear_sets = list(itertools.product((1, -1), repeat=3)) if reverse else [(1, 1, 1)]
    hp = math.pi / 2
    # CSC
    for X1, X3 in itertools.product("LR", repeat=2):
        for g1, g2, g3 in gear_sets:
            shooting_family(goal_f, goal_m, [(X1, g1, None)], g2, [(X3, g3, None)], out)
    # CCC (closed-form circle geometry)
    for X1 in "LR":
        for gears in gear_sets:
            for segs in ccc_family(FloatNS, goal_f, X1, gears):
                if pose_error(FloatNS, segs, goal_f) > 1e-7:
                    continue
                length = sum(abs(sl) for _, sl in segs)

                def redo(X1=X1, gears=gears):
                    return ccc_family(MpNS, goal_m, X1, gears)

                out.append(Cand(length, segs, list(gears), redo))
    if reverse:
        # CC_u C_u C (any gears)
        for X1 in "LR":
            for gears in itertools.product((1, -1), repeat=4):
                cccc_family(goal_f, goal_m, X1, gears, out)
        for g in (1, -1):
            for X1, X2, X4 in itertools.product("LR", repeat=3):
                # C | C_{pi/2} S C
                shooting_family(goal_f, goal_m, [(X1, g, None), (X2, -g, hp)], -g, [(X4, -g, None)], out)
                # C S C_{pi/2} | C
                shooting_family(goal_f, goal_m, [(X1, g, None)], g, [(X2, g, hp), (X4, -g, None)], out)
            for X1, X2, X4, X5 in itertools.product("LR", repeat=4):
                # C | C_{pi/2} S C_{pi/2} | C
                shooting_family(
                    goal_f, goal_m, [(X1, g, None), (X2, -g, hp)], -g, [(X4, -g, hp), (X5, g, None)], out
                )
    return out, goal_m


def best_length(goal_f, reverse):
    out, goal_m = solve(goal_f, reverse)
    if not out:
        raise RuntimeError(f"no candidate for {goal_f}")
    fmin = min(c.length for c in out)
    best = None
    for c in sorted(out, key=lambda c: c.length):
        if c.length > fmin + 1e-6:
            break
        for segs in c.redo():
            err = pose_error(MpNS, segs, goal_m)
            if err > mpf(10) ** -30:
                continue
            length = sum(abs(sl) for _, sl in segs)
            gears = [1 if sl > 0 else -1 if sl < 0 else g for (_, sl), g in zip(segs, c.gears)]
            if best is None or length < best[0]:
                best = (length, word_of(segs, gears, reverse))
    if best is None:
        raise RuntimeError(f"no candidate verified at 40 digits for {goal_f}")
    return best


# ---------------------------------------------------------------- Markov


def markov_length(px, py):
    """Shortest forward path from (0, 0, 0) to the point (px, py), heading
    free (R = 1): words C S and C C, each solved by shooting on the first arc
    t in [0, 2 pi): for C S the point must lie on the forward tangent ray
    (cross(heading, p - q(t)) = 0, dot > 0); for C C it must lie on the
    opposite circle after the switch (|p - c2(t)| = 1)."""
    best = None
    for X1 in "LR":
        k = K[X1]

        def cs(ns, t, X1=X1):
            x, y, th = integrate(ns, (ns.num(0), ns.num(0), ns.num(0)), [(X1, t)])
            dx, dy = ns.num(px) - x, ns.num(py) - y
            c, s_ = ns.cos(th), ns.sin(th)
            return c * dy - s_ * dx, c * dx + s_ * dy

        def cc(ns, t, X1=X1):
            q = integrate(ns, (ns.num(0), ns.num(0), ns.num(0)), [(X1, t)])
            c2 = center(ns, q, OPP[X1])
            return ns.hypot(ns.num(px) - c2[0], ns.num(py) - c2[1]) - 1, q, c2

        for a, b in scan_roots(lambda t: cs(FloatNS, t)[0], 0.0, 2 * math.pi, 1024):
            t = refine(lambda t: cs(MpNS, t)[0], a, b)
            if t is None:
                continue
            f, s = cs(MpNS, t)
            if abs(f) > mpf(10) ** -30 or s < 0:
                continue
            segs = [(X1, t), ("S", s)]
            end = integrate(MpNS, (mpf(0), mpf(0), mpf(0)), segs)
            if max(abs(end[0] - px), abs(end[1] - py)) > mpf(10) ** -30:
                continue
            length = t + s
            if best is None or length < best[0]:
                best = (length, X1 + "S")
        for a, b in scan_roots(lambda t: cc(FloatNS, t)[0], 0.0, 2 * math.pi, 1024):
            t = refine(lambda t: cc(MpNS, t)[0], a, b)
            if t is None:
                continue
            f, q, c2 = cc(MpNS, t)
            if abs(f) > mpf(10) ** -30:
                continue
            v = arclen(MpNS, ang(MpNS, (q[0], q[1]), c2), ang(MpNS, (mpf(px), mpf(py)), c2), OPP[X1], 1)
            segs = [(X1, t), (OPP[X1], v)]
            end = integrate(MpNS, (mpf(0), mpf(0), mpf(0)), segs)
            if max(abs(end[0] - px), abs(end[1] - py)) > mpf(10) ** -30:
                continue
            length = t + v
            if best is None or length < best[0]:
                best = (length, X1 + OPP[X1])
        del k
    if px == 0 and py == 0:
        best = (mpf(0), "LS")
    if best is None:
        raise RuntimeError(f"no Markov path to {(px, py)}")
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=20261212)
    ap.add_argument("--half", type=float, default=10.0, help="x, y uniform in [-half, half]")
    ap.add_argument("--markov", action="store_true", help="Markov's problem: columns x,y,markov,markov_word")
    args = ap.parse_args()
    assert mpmath.__version__ == "1.3.0", f"pin mpmath 1.3.0, have {mpmath.__version__}"
    rng = random.Random(args.seed)
    if args.markov:
        print("x,y,markov,markov_word")
        for i in range(args.n):
            x = rng.uniform(-args.half, args.half)
            y = rng.uniform(-args.half, args.half)
            m, w = markov_length(x, y)
            print(f"{x!r},{y!r},{mpmath.nstr(m, 25)},{w}", flush=True)
        return
    print("x,y,theta,dubins,dubins_word,reeds_shepp,reeds_shepp_word")
    for i in range(args.n):
        x = rng.uniform(-args.half, args.half)
        y = rng.uniform(-args.half, args.half)
        th = rng.uniform(-math.pi, math.pi)
        if th >= math.pi:
            th = -math.pi
        g = (x, y, th)
        d, dw = best_length(g, False)
        r, rw = best_length(g, True)
        print(f"{x!r},{y!r},{th!r},{mpmath.nstr(d, 25)},{dw},{mpmath.nstr(r, 25)},{rw}", flush=True)
        if i % 100 == 0:
            print(f"{i}/{args.n}", file=sys.stderr, flush=True)


if __name__ == "__main__":
    main()
