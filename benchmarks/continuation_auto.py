#!/usr/bin/env python
"""Continuation against AUTO-07p's compiled core: the same branches, CPU seconds and ratios.

    python benchmarks/continuation_auto.py                       # rotorrub only, unless bifpy is found
    python benchmarks/continuation_auto.py --bifpy-python /tmp/bifpy-venv/bin/python

Problems (issue 26, item 4), each from a plain Python right-hand side (no ``jac=``) and with ``jac=``:

1. **duffing**: x'' + 0.2x' + x + x^3 = cos(w t), continued in w from 0.5 to 2.5 (its two folds);
2. **ueda-sym**: x'' + 0.1x' + x^3 = B cos t, the symmetric orbit continued in B from 6.5 to 20
   (branch point, two folds), no switching;
3. **ueda-asym**: the same to B = 17 with switching at the branch point and at the period doublings
   up to period 4 (the asymmetric branch and its period-2 and period-4 branches). AUTO: the symmetric
   run, then restarts with ISW = -1 at its branch point and at each next period doubling (DS = -0.02,
   DSMAX = 0.05, NMX = 60 on the switched branches). Where AUTO does not detect the next doubling (so
   far: the period-2 branch's, at these settings) the run is reported as incomplete and the ratio uses
   the issue's figure.

rotorrub's time is ``time.process_time`` of one call after a warm-up call (compilation is per process and
cached on disk, so not counted). AUTO's is the CPU time of its compiled executable alone (bifpy's
``transpile=True`` path generates and compiles a Fortran model; the benchmark runs that executable once
more in its directory and takes the child's CPU time from ``getrusage``): tracing, gfortran and Python
are not counted. AUTO runs in a child process with ``--bifpy-python`` (or ``$BIFPY_PYTHON``), a separate
virtual environment with ``bifpy`` installed: bifpy is never a rotorrub dependency. Without it, or where
its run fails, the AUTO half is skipped with a message and the issue's AUTO figures are printed as the
reference. AUTO is given orthogonal collocation with NTST mesh intervals (``--ntst``, default 60) and
NCOL = 4; the located values of both are printed beside each other, so that the accuracy can be compared.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

TWO_PI = 2.0 * math.pi
ISSUE_AUTO_CPU = {"duffing": 0.26, "ueda-sym": 0.45, "ueda-asym": 0.78}  # issue 26's AUTO core CPU seconds
HERE = Path(__file__).resolve().parent


def ueda(t, y, p):
    return np.array([y[1], -0.1 * y[1] - y[0] ** 3 + p[0] * np.cos(t)])


def ueda_jac(t, y, p):
    return np.array([[0.0, 1.0], [-3.0 * y[0] ** 2, -0.1]])


def duffing_tau(t, y, p):  # in tau = w t (period 2 pi), y = (x, dx/dtau)
    w = p[0]
    return np.array([y[1], (-0.2 * w * y[1] - y[0] - y[0] ** 3 + np.cos(t)) / (w * w)])


def duffing_tau_jac(t, y, p):
    w = p[0]
    return np.array([[0.0, 1.0], [(-1.0 - 3.0 * y[0] ** 2) / (w * w), -0.2 / w]])


def problems(symmetric: np.ndarray) -> dict[str, tuple[Callable, Callable, dict]]:
    return {
        "duffing": (duffing_tau, duffing_tau_jac,
                    dict(y0=[0.3, 0.0], p=[0.5], to=2.5, step=0.05)),
        "ueda-sym": (ueda, ueda_jac, dict(y0=symmetric, p=[6.5], to=20.0, max_points=300, switch=False)),
        "ueda-asym": (ueda, ueda_jac, dict(y0=symmetric, p=[6.5], to=17.0, max_points=60, max_period=4)),
    }


def run_rotorrub(f: Callable, jac: Callable | None, kw: dict):
    from rotorrub.dynamics.orbits import continue_branch

    kw = dict(kw)
    y0, p, to = kw.pop("y0"), kw.pop("p"), kw.pop("to")

    def call():
        return continue_branch(f, y0, p, param=0, to=to, period=TWO_PI, jac=jac, **kw)

    call()  # warm-up: compilation (disk cache) and first-call costs
    t0 = time.process_time()
    br = call()
    return time.process_time() - t0, br


def count_points(br) -> int:
    return len(br.points) + sum(count_points(c) for c in br.children)


def orbit_samples(rhs: Callable, y0: np.ndarray, period: float, n: int = 201) -> tuple[list, list]:
    """The periodic orbit from y0 over one period in AUTO's autonomous form (forcing as a unit oscillator)."""
    from scipy.integrate import solve_ivp

    w = TWO_PI / period
    s = solve_ivp(rhs, (0.0, period), y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    t = np.linspace(0.0, period, n)
    y = s.sol(t)
    states = np.column_stack([y[0], y[1], np.sin(w * t), np.cos(w * t)])
    return list(t / period), states.tolist()


def auto_jobs(symmetric: np.ndarray, ntst: int) -> list[dict]:
    from rotorrub.dynamics.orbits import find_orbit

    d = find_orbit(duffing_tau, [0.3, 0.0], [0.5], period=TWO_PI)
    w = 0.5
    td, sd = orbit_samples(lambda t, y: [y[1], -0.2 * y[1] - y[0] - y[0] ** 3 + math.cos(w * t)],
                           np.array([d.state[0], d.state[1] * w]), TWO_PI / w)
    tu, su = orbit_samples(lambda t, y: [y[1], -0.1 * y[1] - y[0] ** 3 + 6.5 * math.cos(t)], symmetric, TWO_PI)
    base = dict(ntst=ntst, ncol=4, iad=3, ilp=1, isp=2, isw=1, iplt=0, nbc=0, nint=0, itmx=8, itnw=7, nwtn=3,
                jac=0, epsl=1e-7, epsu=1e-7, epss=1e-7, ds=0.02, dsmin=1e-5, npr=10_000, iads=1,
                a0=0.0, a1=1e6)
    return [
        dict(name="duffing", model="duffing", p0=0.5, period=TWO_PI / 0.5, times=td, states=sd,
             settings=dict(base, nmx=400, dsmax=0.2, rl0=0.5, rl1=2.5)),
        dict(name="ueda-sym", model="ueda", p0=6.5, period=TWO_PI, times=tu, states=su,
             settings=dict(base, nmx=600, dsmax=0.5, rl0=6.5, rl1=20.0)),
        dict(name="ueda-asym", model="ueda", p0=6.5, period=TWO_PI, times=tu, states=su,
             settings=dict(base, nmx=600, dsmax=0.5, rl0=6.5, rl1=17.0),
             switch=["BRANCH_POINT", "PERIOD_DOUBLING", "PERIOD_DOUBLING"], switch_settings=dict(nmx=60, ds=-0.02, dsmax=0.05)),
    ]


def run_auto(python: str, jobs: list[dict]) -> list[dict] | str:
    try:
        r = subprocess.run([python, str(HERE / "_auto_child.py")], input=json.dumps({"runs": jobs}),
                           capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"the bifpy child did not run ({e})"
    if r.returncode != 0:
        return f"the bifpy child failed: {r.stderr.strip().splitlines()[-1] if r.stderr.strip() else r.returncode}"
    return json.loads(r.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bifpy-python", default=os.environ.get("BIFPY_PYTHON"),
                    help="python of a virtual environment with bifpy installed (default $BIFPY_PYTHON)")
    ap.add_argument("--ntst", type=int, default=60, help="AUTO's mesh intervals (NCOL = 4)")
    ap.add_argument("--only", choices=["duffing", "ueda-sym", "ueda-asym"], action="append")
    args = ap.parse_args()

    from rotorrub.dynamics.orbits import find_orbit

    symmetric = find_orbit(ueda, [2.717, 0.438], [6.5], period=TWO_PI).state
    print(f"# continuation vs AUTO-07p, {os.cpu_count()} CPUs, CPU seconds")
    ours: dict[str, float] = {}
    for name, (f, jac, kw) in problems(symmetric).items():
        if args.only and name not in args.only:
            continue
        for label, j in (("plain", None), ("jac=", jac)):
            cpu, br = run_rotorrub(f, j, kw)
            if j is None:
                ours[name] = cpu
            bifs = ", ".join(f"{b.kind} {b.value:.12g}" + (f" (n={b.n})" if b.n > 1 else "")
                             for b in br.all_bifurcations())
            print(f"rotorrub {name:<9} {label:<5} {cpu:6.2f} s  {count_points(br):4d} points  {bifs}")

    auto_cpu: dict[str, float] = {}
    if not args.bifpy_python:
        print("AUTO: skipped (no --bifpy-python / $BIFPY_PYTHON: a venv with bifpy==0.3.0 and gfortran on PATH)")
    else:
        jobs = [j for j in auto_jobs(symmetric, args.ntst) if not args.only or j["name"] in args.only]
        res = run_auto(args.bifpy_python, jobs)
        if isinstance(res, str):
            print(f"AUTO: skipped ({res})")
        else:
            wanted = {j["name"]: len(j.get("switch", [])) for j in jobs}
            for r in res:
                sp = ", ".join(f"{k} {v:.12g}" for k, v in r["special"])
                complete = r["switched"] == wanted[r["name"]]
                if complete:
                    auto_cpu[r["name"]] = r["cpu"]
                note = "" if complete else (f"  (incomplete: {r['switched']} of {wanted[r['name']]} switches, "
                                            "the next special point not detected; not used for the ratio)")
                print(f"AUTO     {r['name']:<9} core  {r['cpu']:6.2f} s  {r['points']:4d} points  {sp}{note}")
    for name, cpu in ours.items():
        ref, where = (auto_cpu[name], "measured") if name in auto_cpu else (ISSUE_AUTO_CPU[name], "issue's figure")
        print(f"ratio    {name:<9} rotorrub plain / AUTO core = {cpu:.2f} / {ref:.2f} = {cpu / ref:5.2f}"
              f"  (AUTO: {where}; target <= 1)")


if __name__ == "__main__":
    sys.exit(main())
