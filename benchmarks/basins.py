#!/usr/bin/env python
"""Basin benchmark: the rotor at 800 rad/s (paper-rigid, mu = 0.015), starts on an x1, y1 grid.

    python benchmarks/basins.py                 # 100 x 100 grid with early stop; baseline on a 20 x 20 subgrid
    python benchmarks/basins.py --n 40          # a smaller grid (the 100 x 100 time then extrapolated)
    python benchmarks/basins.py --quick         # 20 x 20, baseline on 10 x 10 (~2 min on 2 cores)

Measured in this run, all with the same workers (default 2) and the
default solver (AUTO, rtol 1e-7), other states at rest:

1. Baseline: every start of a ``--ref-n`` x ``--ref-n`` subgrid run to the
   default maximum (500 + 100 revolutions, ``early_stop=False``), and the
   same subgrid with the early stop: the ratio of the two wall times (the
   issue's target: >= 3), and the share of starts assigned alike
   (attractors paired by the distance of their Poincare sets).
2. The ``--n`` x ``--n`` grid with the early stop: wall time (target: under
   10 minutes for 100 x 100). When ``--n`` < 100 the 100 x 100 time is
   extrapolated linearly in the number of starts and printed as such, as is
   the full-length time of the big grid from the baseline's rate.

Wall times include describing each attractor (its Lyapunov exponent over
300 revolutions where it is not periodic), as the command does.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np


def run(n: int, workers: int, early: bool):
    from rotorrub.rotor.params import load_params
    from rotorrub.rotor.basins import rotor_basins
    from rotorrub.sweeps.executors import LocalPool, Serial

    p = load_params("paper-rigid", {"mu": 0.015})
    ex = Serial() if workers == 1 else LocalPool(workers)
    try:
        t = time.perf_counter()
        b = rotor_basins(p, 800.0, grid={"x1": (-1.5, 1.5, n), "y1": (-1.5, 1.5, n)}, early_stop=early, executor=ex)
        return b, time.perf_counter() - t
    finally:
        ex.close()


def agreement(a, b) -> float:
    from rotorrub.dynamics.basins import set_distance

    pair = {}
    for x in a.attractors:
        d = {y.id: set_distance(x, y) for y in b.attractors}
        pair[x.id] = min(d, key=d.get) if d else -99
    mapped = np.array([pair.get(int(v), int(v)) for v in a.labels])
    return float(np.mean(mapped == b.labels))


def line(label: str, b, secs: float) -> str:
    s = b.summary()
    parts = ", ".join(f"#{x['id']} {x['regime']}{'-' + str(x['period']) if x['period'] else ''} {x['fraction']:.3f}"
                      for x in s["attractors"])
    return (f"{label}: {b.labels.size} starts in {secs:.1f} s ({secs / b.labels.size * 1e3:.0f} ms/start), "
            f"{b.assignment.periods.mean():.0f} revolutions/start; {parts}; unresolved {s['unresolved']:.3f}, failed {s['failed']:.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=100, help="grid side with the early stop")
    ap.add_argument("--ref-n", type=int, default=20, help="grid side of the baseline subgrid (run both ways)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="--n 20 --ref-n 10")
    a = ap.parse_args()
    if a.quick:
        a.n, a.ref_n = 20, 10
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, {a.workers} workers")
    run(3, 1, True)  # warm-up: kernels from the cache, forkserver import
    full, t_full = run(a.ref_n, a.workers, False)
    print(line(f"baseline {a.ref_n}x{a.ref_n}, no early stop", full, t_full))
    early, t_early = run(a.ref_n, a.workers, True)
    print(line(f"baseline {a.ref_n}x{a.ref_n}, early stop   ", early, t_early))
    print(f"RATIO early stop speed-up on {a.ref_n}x{a.ref_n}: {t_full / t_early:.2f}x (target >= 3); "
          f"revolutions {full.assignment.periods.sum() / early.assignment.periods.sum():.2f}x fewer; "
          f"same assignment for {agreement(early, full) * 100:.1f} % of starts")
    big, t_big = run(a.n, a.workers, True)
    print(line(f"grid {a.n}x{a.n}, early stop", big, t_big))
    scale = 10_000 / (a.n * a.n)
    if a.n == 100:
        print(f"100x100 early stop wall time: {t_big:.1f} s = {t_big / 60:.2f} min (target < 10 min), measured")
    else:
        print(f"100x100 early stop wall time: EXTRAPOLATED {t_big * scale:.0f} s = {t_big * scale / 60:.1f} min "
              f"(x{scale:.2f} the {a.n}x{a.n} time; linear in starts, target < 10 min)")
    t_full_big = t_full / (a.ref_n * a.ref_n) * 10_000
    print(f"100x100 without early stop: EXTRAPOLATED {t_full_big:.0f} s = {t_full_big / 60:.1f} min "
          f"(the baseline's rate per start); ratio at 100x100 EXTRAPOLATED {t_full_big / (t_big * scale):.1f}x")


if __name__ == "__main__":
    main()
