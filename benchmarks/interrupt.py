#!/usr/bin/env python
"""Cost of an interruptible ``simulate``: chunked compiled calls against one call, same run.

    python benchmarks/interrupt.py            # 4 speeds, 5 repeats (~1-2 min on 2 cores)
    python benchmarks/interrupt.py --quick    # 3 repeats

``rotorrub.simulate`` integrates in compiled calls of about ``CHUNK_RHS``
right-hand-side evaluations so that Ctrl-C acts between them. The baseline,
measured in the same run and interleaved with it, is the same simulation in
one compiled call (``CHUNK_RHS`` and ``PROBE_PERIODS`` set beyond the run).
For each speed (paper-rigid, 200 + 100 revolutions, 128 dense samples per
revolution, the default solver) it prints the best-of-N wall time of both,
their ratio, the ratio of right-hand-side evaluations (the work, free of
timing noise), the number of calls, and the longest call (the bound on how
long Ctrl-C waits), and the largest difference of the Poincare samples.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rotorrub.rotor.simulation as sim
from rotorrub.dynamics.integrate import solve
from rotorrub.rotor.params import load_params

SPEEDS = (100.0, 361.0, 900.0, 1500.0)


def timed_run(params, speed, chunked: bool):
    saved = sim.CHUNK_RHS, sim.PROBE_PERIODS
    if not chunked:
        sim.CHUNK_RHS, sim.PROBE_PERIODS = 10**18, 10**9
    calls = []
    real = solve.run

    def counting(*args):
        t = time.perf_counter()
        code = real(*args)
        calls.append(time.perf_counter() - t)
        return code

    solve.run = counting  # integrate() looks the compiled loop up in its module at call time
    try:
        t = time.perf_counter()
        r = sim.simulate(params, speed, transient=200, periods=100)
        wall = time.perf_counter() - t
    finally:
        solve.run = real
        sim.CHUNK_RHS, sim.PROBE_PERIODS = saved
    return wall, r, calls


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 5")
    args = ap.parse_args()
    repeats = 3 if args.quick else 5
    p = load_params("paper-rigid")
    sim.simulate(p, 361.0, transient=2, periods=2)  # kernels loaded before timing
    print(f"CHUNK_RHS = {sim.CHUNK_RHS}, PROBE_PERIODS = {sim.PROBE_PERIODS}; best of {repeats}, interleaved")
    print(f"{'speed':>7} {'one call [s]':>12} {'chunked [s]':>11} {'ratio':>6} {'rhs ratio':>9} {'calls':>5} "
          f"{'longest call [s]':>16} {'max |dP|':>9}")
    for speed in SPEEDS:
        one, chunked = [], []
        for _ in range(repeats):
            w1, r1, _c1 = timed_run(p, speed, chunked=False)
            w2, r2, c2 = timed_run(p, speed, chunked=True)
            one.append(w1)
            chunked.append(w2)
        dp = float(np.nanmax(np.abs(r1.poincare - r2.poincare)))
        print(f"{speed:7.0f} {min(one):12.3f} {min(chunked):11.3f} {min(chunked) / min(one):6.3f} "
              f"{r2.trajectory.n_rhs / r1.trajectory.n_rhs:9.4f} {len(c2):5d} {max(c2):16.3f} {dp:9.2e}")


if __name__ == "__main__":
    main()
