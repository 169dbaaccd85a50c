#!/usr/bin/env python3
"""Dense random scan of sn, cn, dn against mpmath (a check beyond the
committed reference data; nothing here is used by CI).

    python3 crates/elliptic/tools/scan_jacobi.py MODE SEED N > scan.txt
    cargo run --release -p hitch-probe -- elliptic scan_jacobi < scan.txt

MODE: bulk0 (m uniform in [0, 0.9]), bulk (m in [0.9, 0.999]),
near1 (m_c = 10^-s, s in [2, 16], through m or m_c), tiny (m_c = 10^-s,
s in [16, 300]), mgt1 (m = 1 + 10^-s, s in [1, 15.5]); u uniform in
[-3K, 3K] (mgt1: [-10, 10]). Each line: kind (m | mc), parameter, u, sn,
cn, dn to 25 digits, and the condition numbers |u f'/f| of sn, cn, dn.
Needs mpmath 1.3.0.
"""
import random
import sys

from mpmath import ellipfun, ellipk, mp, mpf

mode, seed, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
random.seed(seed)
for _ in range(n):
    mp.dps = 40
    if mode == "near1":
        mc = float(10 ** random.uniform(-16, -2))
        kind = random.choice(["m", "mc"])
        p = 1.0 - mc if kind == "m" else mc
    elif mode == "tiny":
        kind, p = "mc", float(10 ** random.uniform(-300, -16))
    elif mode == "mgt1":
        kind, p = "m", 1 + float(10 ** random.uniform(-15.5, -1))
    elif mode == "bulk0":
        kind, p = "m", random.uniform(0.0, 0.9)
    elif mode == "bulk":
        kind, p = "m", random.uniform(0.9, 0.999)
    else:
        sys.exit("unknown mode " + mode)
    # Enough digits that m = 1 − m_c is exact and 40 digits remain.
    mp.dps = 340 if kind == "mc" else 60
    m = mpf(p) if kind == "m" else 1 - mpf(p)
    if mode == "mgt1":
        u = random.uniform(-10, 10)
    else:
        big_k = float(ellipk(m))
        u = random.uniform(-3 * big_k, 3 * big_k)
    uu = mpf(u)
    sn, cn, dn = [mp.re(ellipfun(f, uu, m=m)) for f in ("sn", "cn", "dn")]
    ks = abs(uu * cn * dn / sn) if sn != 0 else 1
    kc = abs(uu * sn * dn / cn) if cn != 0 else 1
    kd = abs(uu * m * sn * cn / dn)
    print(kind, repr(p), repr(u), *(mp.nstr(v, 25) for v in (sn, cn, dn)),
          *(mp.nstr(v, 5) for v in (ks, kc, kd)))
