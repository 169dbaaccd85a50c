#!/usr/bin/env python3
"""Per-family table of hitch against OMPL on the same car problems.

    compare.py RUNS_CSV [--limit S] [--hitch-wall W] [--probe HITCH_JSON]

RUNS_CSV holds the rows of `ompl_families` (see compare.sh): hitch's
methods (`hitch:M`), `rrtconnect` (RRTConnect + simplifySolution()) and
`rrtstar` (RRT*), each with CPU and wall seconds measured by the same clocks.
A run succeeds if it returned a path certified by hitch's check (OMPL's paths
re-checked through the harness; hitch's are certified by construction) within
S CPU seconds (default 2; RRT*'s own budget is its 1 s). Per family and hitch
method:

* success of the hitch method, of RRT* and of RRTConnect + simplify;
* lengths: the median length of the hitch method and of RRT* over the
  problems *both* solved (the same problems on both sides) and the median of
  the per-problem ratio hitch / RRT*; `len ok`: hitch's median ≤ RRT*'s;
* times: the median CPU time over all problems of the family (a failed run
  counts with the time it took, as in the family report) of the hitch method
  and of RRTConnect + simplify; `time ok`: hitch's median ≤ OMPL's;
* median cusps (hitch's count for every path).

hitch's failures under S CPU seconds that took at least 0.95 W wall seconds
(W: hitch's wall-clock limit) are listed: a loaded machine may have cut them.

With --probe (`hitch-probe families report --json` on the same problems),
also hitch's own report per family and method (wall clock, its time
limits) and how many of its paths have the length of the run above.

Standard library only.
"""

import argparse
import csv
import json
import statistics
from collections import defaultdict


def median(v):
    return statistics.median(v) if v else float("nan")


def fmt(x, nd=2):
    return "–" if x != x else f"{x:.{nd}f}"


def family(problem):
    # `clutter-000-car-clutter` → `clutter`; `large-map-000-…` → `large-map`.
    head = problem.split("-car-")[0]
    return head.rsplit("-", 1)[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs")
    ap.add_argument("--limit", type=float, default=2.0)
    ap.add_argument("--probe")
    ap.add_argument("--hitch-wall", type=float, default=8.0)
    a = ap.parse_args()
    with open(a.runs) as f:
        rows = list(csv.DictReader(f))
    runs = {}
    for r in rows:
        ok = r["solved"] == "1" and r["certified"] == "1"
        runs[(r["problem"], r["planner"])] = {
            "ok": ok and float(r["cpu_seconds"]) <= a.limit,
            "returned": r["solved"] == "1",
            "certified": r["certified"] == "1",
            "length": float(r["length"]),
            "ompl_length": float(r["ompl_length"]),
            "cpu": float(r["cpu_seconds"]),
            "wall": float(r["wall_seconds"]),
            "cusps": int(r["cusps"]),
        }
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    methods = [p for p in planners if p.startswith("hitch:")]
    problems = sorted({r["problem"] for r in rows})
    by_family = defaultdict(list)
    for p in problems:
        by_family[family(p)].append(p)
    families = sorted(by_family) + ["all"]
    by_family["all"] = problems

    print(
        "| family | problems | hitch method | hitch solved | RRT* 1 s solved | RRTConnect+simplify solved "
        "| both solved | hitch median m | RRT* median m | median hitch/RRT* | len ok "
        "| hitch median ms | RRTConnect+simplify median ms | time ok "
        "| hitch median cusps | RRT* median cusps | RRTConnect+simplify median cusps |"
    )
    print("|" + "---|" * 17)
    for fam in families:
        probs = by_family[fam]
        star = [runs.get((p, "rrtstar")) for p in probs]
        rc = [runs.get((p, "rrtconnect")) for p in probs]
        star_ok = sum(1 for s in star if s and s["ok"])
        rc_ok = sum(1 for s in rc if s and s["ok"])
        rc_ms = median([s["cpu"] * 1e3 for s in rc if s])
        for m in methods:
            hs = [runs.get((p, m)) for p in probs]
            h_ok = sum(1 for h in hs if h and h["ok"])
            both = [
                (h["length"], s["length"])
                for h, s in zip(hs, star)
                if h and h["ok"] and s and s["ok"]
            ]
            hm = median([x for x, _ in both])
            sm = median([y for _, y in both])
            ratio = median([x / y for x, y in both if y > 0])
            h_ms = median([h["cpu"] * 1e3 for h in hs if h])
            len_ok = "–" if not both else ("yes" if hm <= sm else "no")
            time_ok = "yes" if h_ms <= rc_ms else "no"
            print(
                f"| {fam} | {len(probs)} | {m[6:]} | {h_ok} | {star_ok} | {rc_ok} | {len(both)} "
                f"| {fmt(hm)} | {fmt(sm)} | {fmt(ratio, 3)} | {len_ok} "
                f"| {fmt(h_ms, 0)} | {fmt(rc_ms, 0)} | {time_ok} "
                f"| {fmt(median([h['cusps'] for h in hs if h and h['ok']]), 0)} "
                f"| {fmt(median([s['cusps'] for s in star if s and s['ok']]), 0)} "
                f"| {fmt(median([s['cusps'] for s in rc if s and s['ok']]), 0)} |"
            )

    ompl = {k: v for k, v in runs.items() if not k[1].startswith("hitch:")}
    returned = [v for v in ompl.values() if v["returned"]]
    uncertified = sorted(f"{p} {q}" for (p, q), v in ompl.items() if v["returned"] and not v["certified"])
    gap = max((abs(v["length"] - v["ompl_length"]) for v in returned), default=0.0)
    wall = sum(v["wall"] for v in runs.values())
    cpu = sum(v["cpu"] for v in runs.values())
    print()
    print(
        f"OMPL paths returned: {len(returned)} of {len(ompl)} runs; re-checked by hitch's certificate: "
        f"{len(returned) - len(uncertified)} certified"
        + (f", not certified: {', '.join(uncertified)}" if uncertified else "")
        + f"; largest |OMPL length − hitch's Reeds–Shepp length of the same waypoints| {gap:.2e} m."
    )
    print(f"All runs: {cpu:.0f} CPU s in {wall:.0f} wall s (wall / CPU {wall / max(cpu, 1e-9):.2f}: the machine's load).")
    cut = sorted(
        f"{p} {q[6:]} ({v['cpu']:.2f} CPU s, {v['wall']:.1f} wall s)"
        for (p, q), v in runs.items()
        if q.startswith("hitch:") and not v["returned"] and v["cpu"] < a.limit and v["wall"] >= 0.95 * a.hitch_wall
    )
    print(
        f"hitch failures under {a.limit:g} CPU s that took ≥ {0.95 * a.hitch_wall:g} wall s "
        f"(possibly cut by hitch's wall-clock limit on the loaded machine, counted as failures): "
        + (", ".join(cut) if cut else "none")
        + "."
    )
    unsolved = [p for p in problems if not any(runs.get((p, q), {}).get("ok") for q in planners)]
    print(f"Solved by no planner of either side: {', '.join(unsolved) if unsolved else 'none'}.")

    if a.probe:
        with open(a.probe) as f:
            doc = json.load(f)
        pr = [r for r in doc["runs"] if r["vehicle"] == "car"]
        print()
        print("hitch-probe families report on the same problems (wall clock, its limits):")
        print()
        print("| family | method | problems | solved | median m | median ms (wall) | same length as above |")
        print("|---|---|---|---|---|---|---|")
        groups = defaultdict(list)
        for r in pr:
            groups[(r["family"], r["method"])].append(r)
            groups[("all", r["method"])].append(r)
        for (fam, m), rs in sorted(groups.items(), key=lambda kv: (kv[0][0] == "all", kv[0])):
            ok = [r for r in rs if r["solved"]]
            same = sum(
                1
                for r in ok
                if (x := runs.get((r["problem"], "hitch:" + m))) and x["returned"] and abs(x["length"] - r["value"]) <= 1e-9
            )
            print(
                f"| {fam} | {m} | {len(rs)} | {len(ok)} | {fmt(median([r['value'] for r in ok]))} "
                f"| {fmt(median([r['seconds'] * 1e3 for r in rs]), 0)} | {same} of {len(ok)} |"
            )


if __name__ == "__main__":
    main()
