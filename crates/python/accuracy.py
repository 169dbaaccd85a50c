"""Where scipy.special.ellipj loses accuracy as m → 1, against the committed
mpmath data (crates/elliptic/tests/data/reference.csv, category `near1`:
mc = 1 − m = 10^−s, s ∈ [2, 16], u ∈ [−30, 30]). A script, not a test.

Run: python crates/python/accuracy.py   (needs scipy)

For each decade of mc it prints the largest relative error of sn, cn, dn
(in units of ε = 2.2e-16, divided by the condition number of the point when
it exceeds 1, as the Rust tests do) for hitch given mc, hitch given the
double m, and scipy given the same double m (`ellipj` takes only m).
"""

from __future__ import annotations

import csv
import math
import pathlib
from collections import defaultdict

import numpy as np
import scipy.special as sp

from hitch import elliptic as el

EPS = np.finfo(np.float64).eps
DATA = pathlib.Path(__file__).resolve().parents[1] / "elliptic" / "tests" / "data" / "reference.csv"


def main() -> None:
    rows = [r for r in csv.DictReader(open(DATA, newline="")) if r["cat"] == "near1" and r["func"] in ("sn", "cn", "dn")]
    table: dict = defaultdict(lambda: defaultdict(float))
    for r in rows:
        p, u, ref = float(r["p"]), float(r["x"]), float(r["ref"])
        cond = max(float(r["cond"]) if r["cond"] != "inf" else math.inf, 1.0)
        if ref == 0 or not math.isfinite(cond):
            continue
        i = ("sn", "cn", "dn").index(r["func"])
        if r["pk"] == "mc":
            mc = p
            key = "hitch(mc)"
            got = el.sn_cn_dn(u, mc=mc)[i]
        elif r["pk"] == "m":
            mc = 1.0 - p
            key = "hitch(m)"
            got = el.sn_cn_dn(u, p)[i]
            s = sp.ellipj(u, p)[i]
            e = abs(s - ref) / abs(ref) / EPS / cond
            decade = round(-math.log10(mc))
            table[decade]["scipy(m)"] = max(table[decade]["scipy(m)"], e)
        else:
            continue
        decade = round(-math.log10(mc))
        e = abs(got - ref) / abs(ref) / EPS / cond
        table[decade][key] = max(table[decade][key], e)
    print("| mc ≈ | hitch, given mc | hitch, given m | scipy.special.ellipj, given m |")
    print("|---|---|---|---|")
    for d in sorted(table):
        t = table[d]
        print(f"| 1e-{d} | {t['hitch(mc)']:.1f} ε | {t['hitch(m)']:.1f} ε | {t['scipy(m)']:.3g} ε |")


if __name__ == "__main__":
    main()
