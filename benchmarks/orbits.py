#!/usr/bin/env python
"""Periodic-orbit benchmark: a period-1 branch by continuation against the brute-force sweep.

    python benchmarks/orbits.py                  # 300-500 rad/s (~20 s)
    python benchmarks/orbits.py --range 100:2500 # the issue's full range (~2.5 min: the sweep dominates)

Measured in this run, on ``paper-rigid``, kernels warmed first:

1. **Branch vs sweep** on the same sub-range: ``rotorrub.rotor_branch`` (one
   process, period-1 branch, no branch switching, default shooting solver
   rtol 1e-9) against ``rotorrub.sweep`` of the same range at 1 rad/s
   steps (default sweep: transient auto, 100 sampled revolutions, a process
   pool over all cores). Prints both wall times and the ratio.
2. **Cost of a Newton step in trajectories**: one revolution integrated
   with the 8 tangent vectors (the monodromy) against one revolution of the
   state alone, same solver, at 150, 361, 900 and 1500 rad/s; and the runs the
   branch spent per point.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--range", default="300:500", help="START:STOP [rad/s] of the compared sub-range")
    ap.add_argument("--preset", default="paper-rigid")
    args = ap.parse_args()
    a, b = (float(v) for v in args.range.split(":"))

    import rotorrub
    from rotorrub.dynamics.integrate import integrate
    from rotorrub.rotor.models import rotor_system
    from rotorrub.dynamics.orbits.maps import default_solver, make_map

    p = rotorrub.load_params(args.preset)
    rotorrub.rotor_orbit(p, 361.0)  # warm-up: kernels loaded or compiled
    print(f"# {args.preset}, {a:g}-{b:g} rad/s, {os.cpu_count()} CPUs")

    # 2. one Newton step in trajectories
    solver = default_solver()
    for speed in (150.0, 361.0, 900.0, 1500.0):
        system = rotor_system(p, speed)
        y = rotorrub.rotor_orbit(p, speed).state
        pmap, y, pv = make_map(system, y, None, solver=solver)
        reps = 20
        t0 = time.perf_counter()
        for _ in range(reps):
            integrate(system, y, solver, transient=0, periods=1)
        plain = (time.perf_counter() - t0) / reps
        t0 = time.perf_counter()
        for _ in range(reps):
            pmap(y, pv, monodromy=True)
        tangent = (time.perf_counter() - t0) / reps
        print(f"newton-step {speed:6.0f} rad/s: one revolution {plain * 1e3:7.2f} ms, with monodromy {tangent * 1e3:7.2f} ms"
              f" = {tangent / plain:5.2f} trajectories")

    # 1. branch vs sweep on the same range
    t0 = time.perf_counter()
    br = rotorrub.rotor_branch(p, "speed", start=a, to=b, switch=False, max_points=2000)
    t_branch = time.perf_counter() - t0
    main_branch = br.branch
    npts = len(main_branch.points)
    print(f"branch: {npts} points in {t_branch:.1f} s, status {main_branch.status}; "
          f"runs with tangents {main_branch.tangent_runs}, state-only {main_branch.state_runs} "
          f"({main_branch.tangent_runs / max(npts, 1):.1f} + {main_branch.state_runs / max(npts, 1):.1f} per point)")
    for bif in br.bifurcations:
        print(f"  {bif.kind:<17} {bif.value:.8g} rad/s")
    speeds = np.arange(a, b + 0.5, 1.0)
    t0 = time.perf_counter()
    rotorrub.sweep(p, "speed", speeds)
    t_sweep = time.perf_counter() - t0
    print(f"sweep: {speeds.size} speeds at 1 rad/s in {t_sweep:.1f} s (process pool over all cores)")
    print(f"ratio sweep / branch = {t_sweep / t_branch:.2f}  (target > 1: the branch is faster)")


if __name__ == "__main__":
    main()
