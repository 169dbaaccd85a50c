#!/usr/bin/env python3
"""Independent re-check of tests/data/reference.csv (written by gen_reference.py).

Recomputes rows at >= 80 digits with mpmath's own unreduced routines (ellipf,
ellipe(phi, m), ellipfun on the raw argument, K via the AGM, E(ref|m) = e for
einv, sin/cos(am) = sn/cn) and reports rows that disagree beyond 1e-23
relative.  Usage: python3 crates/elliptic/tools/check_reference.py [SEED [N]]
(N random rows, default all)."""
import csv, random, sys, math, time, os
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mpmath
from mpmath import mp, mpf
import gen_reference as g
rows = list(csv.DictReader(open(os.path.join(HERE, '..', 'tests', 'data', 'reference.csv'))))
rng = random.Random(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
N = int(sys.argv[2]) if len(sys.argv) > 2 else len(rows)
samp = rng.sample(rows, N)
bad = 0; t = time.time()
for r in samp:
    f, pk, p = r['func'], r['pk'], float(r['p'])
    x = float(r['x']) if r['x'] else None
    dps = 80
    if pk == 'mc' and p < 1e-6: dps += int(-math.log10(p)) + 20
    if f in ('zeta', 'Zphi') and pk == 'm' and 0 < p < 1e-3: dps += int(-math.log10(p)) + 10
    if x: dps += int(max(0, math.log10(abs(x))))
    with mp.workdps(dps):
        ref = mpf(r['ref'])
        m = g.make_m(pk, p); mc = g.make_mc(pk, p)
        if f == 'K':
            v = mp.pi / (2 * mpmath.agm(1, mpmath.sqrt(mc)))
        elif f == 'E':
            v = mpmath.ellipe(m)
        elif f == 'F':
            v = mpmath.ellipf(x, m)
        elif f == 'Einc':
            v = mpmath.ellipe(x, m)
        elif f == 'Zphi':
            v = mpmath.ellipe(x, m) - mpmath.ellipe(m) / mpmath.ellipk(m) * mpmath.ellipf(x, m)
        elif f in ('sn', 'cn', 'dn'):
            v = mpmath.re(mpmath.ellipfun(f, x, m=m))
        elif f == 'am':
            sn = mpmath.re(mpmath.ellipfun('sn', x, m=m)); cn = mpmath.re(mpmath.ellipfun('cn', x, m=m))
            a = ref
            tl = mpf(10)**-23 * max(1, abs(a)); ok = abs(mpmath.sin(a) - sn) < tl and abs(mpmath.cos(a) - cn) < tl and abs(a - mp.pi * x / (2 * mpmath.ellipk(m))) < 1.6
            v = ref if ok else mpf(1e300)
        elif f == 'eps':
            am = g.compute('am', pk, p, x, dps)[0]
            v = mpmath.ellipe(am, m)
        elif f == 'zeta':
            am = g.compute('am', pk, p, x, dps)[0]
            v = mpmath.ellipe(am, m) - mpmath.ellipe(m) / mpmath.ellipk(m) * x
        elif f == 'einv':
            # check E(ref) == e, accounting for 25-digit rounding of ref
            e = mpmath.ellipe(ref, m)
            dl = mpmath.sqrt(1 - m * mpmath.sin(ref) ** 2)
            err = abs(e - x)
            tol = mpf(10) ** -23 * abs(ref) * dl + mpf(10) ** -30
            if err > tol:
                bad += 1; print('BAD', r, err, tol)
            continue
        if ref == 0:
            ok = abs(v) < mpf(10) ** -60
        else:
            ok = abs(v - ref) <= mpf(10) ** -23 * abs(ref)
        if not ok:
            bad += 1
            print('BAD', r, mpmath.nstr(v, 30))
print('checked', N, 'bad', bad, 'time', time.time() - t)
