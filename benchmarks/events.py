#!/usr/bin/env python
"""Cost of the output specification: a section plane, recorded crossings, extremes, against the plain run.

    python benchmarks/events.py            # 3 speeds, 5 repeats (~1 min on 2 cores)
    python benchmarks/events.py --quick    # 3 repeats

The baseline, measured in the same run and interleaved with the others, is
the plain run: paper-rigid from rest, 300 revolutions, the default solver
(AUTO, rtol 1e-7), no dense samples, the rotor's contact event located (as
always). Against it, best of N wall time and right-hand-side evaluations
(the work, free of timing noise) of the same run with

* ``contact``: the crossings of the rotor's own contact event recorded;
* ``section``: a plane (dx1/dtau = 0, x1's turning points) added and its
  crossings recorded;
* ``extremes``: each component's extremes kept.

It also prints the largest difference of the period samples against the
plain run: none for ``contact`` and ``extremes`` (recording changes no
step), and for ``section`` the effect of the plane's extra step ends, which
a chaotic or unsettled trajectory can grow beyond its tolerance over 300
revolutions.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from rotorrub.dynamics.integrate import Crossing, Output, Plane, integrate
from rotorrub.rotor.specs import default_solver
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.models.rotor import EVENT_CONTACT
from rotorrub.rotor.params import load_params

SPEEDS = (100.0, 361.0, 900.0)
PERIODS = 300


def outputs(n_states: int) -> dict[str, Output]:
    turning = np.zeros(n_states)
    turning[1] = 1.0  # dx1/dtau = 0
    return {
        "plain": Output(),
        "contact": Output(crossings=(Crossing(EVENT_CONTACT, max_points=100_000),)),
        "section": Output(crossings=(Crossing(Plane(tuple(turning)), direction=-1, max_points=100_000),)),
        "extremes": Output(extremes=True),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 5")
    args = ap.parse_args()
    repeats = 3 if args.quick else 5
    params = load_params("paper-rigid")
    solver = default_solver()
    print(f"paper-rigid from rest, {PERIODS} revolutions, {type(solver).__name__} rtol {solver.rtol:g}; best of {repeats}, interleaved")
    print(f"{'speed':>6} {'output':>9} {'wall [s]':>9} {'ratio':>6} {'rhs ratio':>9} {'crossings':>9} {'max |dP|':>9}")
    for speed in SPEEDS:
        system = rotor_system(params, speed)
        y0 = np.zeros(system.n_states)
        specs = outputs(system.n_states)
        integrate(system, y0, solver, transient=0, periods=2)  # compile / warm
        best = {name: np.inf for name in specs}
        runs = {}
        for _ in range(repeats):
            for name, out in specs.items():
                t = time.perf_counter()
                tr = integrate(system, y0, solver, transient=0, periods=PERIODS, output=out)
                best[name] = min(best[name], time.perf_counter() - t)
                runs[name] = tr
        base = runs["plain"]
        for name, tr in runs.items():
            d = float(np.nanmax(np.abs(tr.samples - base.samples)))
            print(f"{speed:6.0f} {name:>9} {best[name]:9.3f} {best[name] / best['plain']:6.3f} "
                  f"{tr.n_rhs / base.n_rhs:9.4f} {tr.crossing_t.size:9d} {d:9.2e}")


if __name__ == "__main__":
    main()
