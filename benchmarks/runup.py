#!/usr/bin/env python
"""Run-up benchmark: cost per revolution of a run-up against constant-speed runs at the same speeds.

    python benchmarks/runup.py                 # 100-2500 rad/s at 20 rad/s^2 (120 s simulated, ~25,000 revolutions)
    python benchmarks/runup.py --to 700        # a labelled sub-range (100-700 rad/s, ~1,900 revolutions)

Measured in this run, same process, kernels loaded first (not timed):

1. The run-up (``paper-rigid-calibrated`` by default, linear ramp, the
   default solver ``auto`` at rtol 1e-7, 32 dense samples per revolution,
   from the settled motion at the start speed; the settling is timed
   apart): wall time, revolutions, accepted steps per revolution.
2. Constant-speed runs at ``--points`` speeds spread over the range, each
   first settled (``transient="auto"``, not timed) and then timed over
   ``--revs`` revolutions from that state, with the same solver and dense
   output: wall time and steps per revolution at each speed.
3. The baseline: the constant-speed cost the run-up's revolutions would
   have at their own speeds, i.e. the constant-speed cost per revolution
   interpolated (linearly in speed) at each run-up revolution's speed and
   summed. Printed: the ratio run-up / baseline of CPU time (process
   time: less disturbed by other processes on a shared machine than wall
   time, which is printed too) and of accepted steps (target: <= 1.5 per
   revolution).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--preset", default="paper-rigid-calibrated")
    ap.add_argument("--from", dest="start", type=float, default=100.0)
    ap.add_argument("--to", dest="end", type=float, default=2500.0)
    ap.add_argument("--rate", type=float, default=20.0)
    ap.add_argument("--points", type=int, default=9, help="constant-speed reference speeds")
    ap.add_argument("--revs", type=int, default=60, help="timed revolutions per constant-speed reference")
    args = ap.parse_args()

    import rotorrub
    from rotorrub.rotor.runup import Linear
    from rotorrub.rotor.runup.run import runup, settled_start

    p = rotorrub.load_params(args.preset)
    rotorrub.simulate(p, 300.0, transient=0, periods=1)  # load the kernels
    runup(p, Linear(300.0, 301.0, rate=100.0), settle=False)
    prof = Linear(args.start, args.end, rate=args.rate)
    full = args.start == 100.0 and args.end == 2500.0 and args.rate == 20.0
    label = "full range" if full else "SUB-RANGE (not the issue's full run)"
    print(f"# run-up benchmark, {label}: {args.preset}, {args.start:g}-{args.end:g} rad/s at {args.rate:g} rad/s^2, "
          f"{prof.duration:g} s simulated, {prof.revolutions:,} revolutions; {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs", flush=True)

    t0 = time.perf_counter()
    y0, _ = settled_start(p, prof.start)
    t_settle = time.perf_counter() - t0
    t0, c0 = time.perf_counter(), time.process_time()
    r = runup(p, prof, initial=y0, settle=False)
    t_run, c_run = time.perf_counter() - t0, time.process_time() - c0
    steps = r.counts["accepted"]
    print(f"runup      : {t_run:8.2f} s wall {c_run:8.2f} s CPU  {r.revolutions:7d} rev  {c_run / r.revolutions * 1e3:7.3f} ms CPU/rev  "
          f"{steps / r.revolutions:7.1f} steps/rev  status {r.status}  (start settling {t_settle:.2f} s, not counted)", flush=True)

    speeds = np.linspace(prof.start, prof.end, args.points)
    wall, cpu, spr = [], [], []
    for w in speeds:
        y, _ = settled_start(p, float(w))
        t0, c0 = time.perf_counter(), time.process_time()
        sim = rotorrub.simulate(p, float(w), transient=0, periods=args.revs, samples_per_period=r.samples_per_revolution, y0=y)
        wall.append((time.perf_counter() - t0) / args.revs)
        cpu.append((time.process_time() - c0) / args.revs)
        spr.append(sim.trajectory.n_accepted / args.revs)
        print(f"constant   : {w:8.1f} rad/s  {cpu[-1] * 1e3:7.3f} ms CPU/rev  {spr[-1]:7.1f} steps/rev  status {sim.status}", flush=True)

    # Each run-up revolution costs what a constant-speed revolution at its speed would (interpolated in speed).
    w_rev = r.tracking["speed"]
    base_wall = float(np.sum(np.interp(w_rev, speeds, wall)))
    base_cpu = float(np.sum(np.interp(w_rev, speeds, cpu)))
    base_steps = float(np.sum(np.interp(w_rev, speeds, spr)))
    print(f"baseline   : {base_wall:8.2f} s wall {base_cpu:8.2f} s CPU for the same {r.revolutions} revolutions at constant speed, "
          f"{base_steps / r.revolutions:7.1f} steps/rev")
    print(f"RATIO CPU per revolution   run-up / constant = {c_run / base_cpu:.3f}   (target <= 1.5)")
    print(f"RATIO wall per revolution  run-up / constant = {t_run / base_wall:.3f}   (noisy on a shared machine)")
    print(f"RATIO steps per revolution run-up / constant = {steps / base_steps:.3f}")


if __name__ == "__main__":
    main()
