"""Speed of the Python bindings (a benchmark script, not a test).

Run (in an environment with hitch installed, e.g. the one of ci.sh):

    python crates/python/bench.py            # add --ompl to compare with `pip install ompl`

Reports, on seeded queries (start and goal uniform in [-10, 10]² × [-π, π),
R = 1, like `benches/car.rs`):

1. the time of one `hitch.reeds_shepp(s, g).length` call from Python;
2. the time of the same Rust call, from a batched call on one thread
   (RAYON_NUM_THREADS=1, in a subprocess), whose per-query cost has no
   Python in it; the difference is the binding's per-call overhead;
3. the batched throughput `reeds_shepp_batch` on all cores, queries/s;
4. optionally OMPL's `ReedsSheppStateSpace.distance` called from Python.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np

import hitch

N_SCALAR = 200_000
N_BATCH = 1_000_000
REPEATS = 5


def queries(n: int, seed: int = 7) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = np.empty((n, 2, 3))
    q[:, :, :2] = rng.uniform(-10, 10, (n, 2, 2))
    q[:, :, 2] = rng.uniform(-np.pi, np.pi, (n, 2))
    return q[:, 0].copy(), q[:, 1].copy()


def best(f, repeats: int = REPEATS, clock=time.perf_counter) -> float:
    """The least time of `repeats` runs of f (seconds) on `clock`."""
    times = []
    for _ in range(repeats):
        t0 = clock()
        f()
        times.append(clock() - t0)
    return min(times)


# CPU time of the process (all its threads): on a shared machine it does not
# count the time the process waits for a core, unlike the wall clock.
cpu = time.process_time


def batch_seconds_per_query(n: int, clock=time.perf_counter) -> float:
    s, g = queries(n)
    hitch.reeds_shepp_batch(s[:1000], g[:1000])  # warm up the pool
    return best(lambda: hitch.reeds_shepp_batch(s, g), clock=clock) / n


def main() -> None:
    if "--rust-one-thread" in sys.argv:
        print(json.dumps([batch_seconds_per_query(N_SCALAR), batch_seconds_per_query(N_SCALAR, cpu)]))
        return
    s, g = queries(N_SCALAR)
    rows = [(tuple(a), tuple(b)) for a, b in zip(s.tolist(), g.tolist())]
    rs = hitch.reeds_shepp

    def scalar() -> None:
        for a, b in rows:
            rs(a, b).length

    per_call = best(scalar) / N_SCALAR
    per_call_cpu = best(scalar, clock=cpu) / N_SCALAR
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    out = subprocess.run(
        [sys.executable, __file__, "--rust-one-thread"], env=env, check=True, capture_output=True, text=True
    )
    rust, rust_cpu = json.loads(out.stdout)
    batch = batch_seconds_per_query(N_BATCH)
    batch_cpu = batch_seconds_per_query(N_BATCH, cpu)
    cores = os.cpu_count() or 1
    print(f"cores {cores}, load average {os.getloadavg()[0]:.1f}")
    print("                                           wall        CPU time")
    print(f"reeds_shepp(s, g).length from Python   {per_call * 1e9:8.0f} ns  {per_call_cpu * 1e9:8.0f} ns")
    print(f"the Rust call (batch, 1 thread)        {rust * 1e9:8.0f} ns  {rust_cpu * 1e9:8.0f} ns")
    print(f"binding overhead per call              {(per_call - rust) * 1e9:8.0f} ns  {(per_call_cpu - rust_cpu) * 1e9:8.0f} ns")
    print(
        f"reeds_shepp_batch, {N_BATCH} queries    {1 / batch / 1e6:6.2f} M/s  "
        f"{1 / batch_cpu / 1e6:6.2f} M per CPU-s (x{cores} cores = {cores / batch_cpu / 1e6:.2f} M/s)"
    )
    if "--ompl" in sys.argv:
        try:
            from ompl import base as ob
        except ImportError:
            print("ompl not installed (pip install ompl)")
            return
        space = ob.ReedsSheppStateSpace(1.0)
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(-20)
        bounds.setHigh(20)
        space.setBounds(bounds)
        a, b = space.allocState(), space.allocState()
        n = 50_000

        def ompl() -> None:
            for (x0, y0, t0), (x1, y1, t1) in rows[:n]:
                a.setX(x0), a.setY(y0), a.setYaw(t0)
                b.setX(x1), b.setY(y1), b.setYaw(t1)
                space.distance(a, b)

        o = best(ompl) / n
        print(f"OMPL ReedsSheppStateSpace.distance     {o * 1e9:8.0f} ns/call")
        print(f"ratio OMPL / hitch scalar              {o / per_call:8.2f}")
        print(f"ratio OMPL / hitch batched             {o / batch:8.2f}")


if __name__ == "__main__":
    main()
