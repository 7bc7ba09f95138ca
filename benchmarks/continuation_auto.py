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
   run, then restarts with ISW = -1 at its branch point and at each next period doubling (DS = -0.01,
   DSMAX = 0.02, NMX = 120 on the switched branches: with DS = -0.02, DSMAX = 0.05, NMX = 60 it misses
   the period-2 branch's doubling). Where AUTO does not report a point the run is reported as
   incomplete and not used for a ratio (the issue's figure is printed instead).

Timing (CPU seconds, best of ``--repeats`` runs, default 5, so that one slow run on a shared machine does
not set the ratio): rotorrub's is ``time.process_time`` of a call after a warm-up call (compilation is per
process and cached on disk, so not counted). AUTO's is the CPU time of its compiled executable alone
(bifpy's ``transpile=True`` path generates and compiles a Fortran model; the benchmark runs that executable
again in its directory and takes the child's CPU time from ``getrusage``): tracing, gfortran and Python are
not counted. AUTO runs in a child process with ``--bifpy-python`` (or ``$BIFPY_PYTHON``), a separate virtual
environment with ``bifpy`` installed: bifpy is never a rotorrub dependency. Without it, or where its run
fails, the AUTO half is skipped with a message and the issue's AUTO figures are printed as the reference.

Accuracy: every located value of both is compared with the independent reference of
tests/orbit_reference.py (the bifurcation's defining system solved with scipy, started at rotorrub's
located point), and each row prints its largest relative error; a reference point that a run does not
report is counted as missed. AUTO runs on a ladder of settings (``--auto``, default NTST 60, 120 and 240
mesh intervals at EPSL = EPSU = EPSS = 1e-7, and NTST 120 at 1e-10; NCOL = 4); rotorrub at its defaults
(Newton tolerance 1e-8, integration rtol 1e-9) and at AUTO's Newton tolerance (tol 1e-7, integration
rtol 1e-8: the defaults' ratio of the two) and with AUTO's largest step DSMAX as ``max_step`` (the
default is 10 x ``step``; the two arclengths are not scaled alike: AUTO's includes the orbit's L2 norm over
the period and the raw parameter, rotorrub's the state at t = 0 and the parameter scaled to the interval).
The ratio lines compare (a) rotorrub's defaults with AUTO's first complete setting of the ladder, (b) at equal
accuracy: the fastest complete rotorrub row whose error is at most the AUTO row's, for every complete AUTO
row; both errors are printed beside the ratio.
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


AUTO_DSMAX = {"duffing": 0.2, "ueda-sym": 0.5, "ueda-asym": 0.5}  # AUTO's largest step on each problem
ROTORRUB_SETTINGS = {  # label -> continue_branch keywords ("dsmax": max_step = AUTO's DSMAX on the problem)
    "default": {},
    "tol 1e-7": {"tol": 1e-7, "rtol": 1e-8},  # AUTO's EPSU as the Newton tolerance, the integration 10x tighter
    "dsmax": {"max_step": "dsmax"},  # AUTO's largest step as max_step (the two arclengths are scaled differently)
}


def run_rotorrub(name: str, f: Callable, jac: Callable | None, kw: dict, settings: dict, repeats: int):
    """(best CPU seconds, every run's CPU seconds, the branch) of ``repeats`` calls after a warm-up call."""
    from rotorrub.dynamics.integrate import Auto
    from rotorrub.dynamics.orbits import continue_branch

    kw = dict(kw)
    y0, p, to = kw.pop("y0"), kw.pop("p"), kw.pop("to")
    settings = {k: AUTO_DSMAX[name] if v == "dsmax" else v for k, v in settings.items()}
    if "rtol" in settings:
        rtol = settings.pop("rtol")
        settings["solver"] = Auto(rtol=rtol, atol=rtol * 1e-2)

    def call():
        return continue_branch(f, y0, p, param=0, to=to, period=TWO_PI, jac=jac, **kw, **settings)

    br = call()  # warm-up: compilation (disk cache) and first-call costs
    cpus = []
    for _ in range(repeats):
        t0 = time.process_time()
        br = call()
        cpus.append(time.process_time() - t0)
    return min(cpus), cpus, br


def breakdown(f: Callable, kw: dict) -> str:
    """Where one more default call's CPU time goes: the period-map runs by kind, and the rest (Python)."""
    from rotorrub.dynamics.orbits import continue_branch
    from rotorrub.dynamics.orbits.maps import ShootingMap

    kw = dict(kw)
    y0, p, to = kw.pop("y0"), kw.pop("p"), kw.pop("to")
    spent: dict[str, list[float]] = {}
    call_map = ShootingMap.__call__

    def timed(self, y, p, monodromy=True, direction=None):
        t0 = time.process_time()
        ev = call_map(self, y, p, monodromy, direction)
        tight = getattr(self.solver, "rtol", 1.0) <= 1e-12
        kind = ("location " if tight else "") + ("with monodromy" if monodromy else "state-only")
        entry = spent.setdefault(kind, [0, 0.0])
        entry[0] += 1
        entry[1] += time.process_time() - t0
        return ev

    ShootingMap.__call__ = timed
    try:
        t0 = time.process_time()
        continue_branch(f, y0, p, param=0, to=to, period=TWO_PI, **kw)
        total = time.process_time() - t0
    finally:
        ShootingMap.__call__ = call_map
    runs = sum(v[1] for v in spent.values())
    parts = ", ".join(f"{n} {kind} runs {t:.3f} s ({1e6 * t / n:.0f} us each)" for kind, (n, t) in sorted(spent.items()))
    return f"{parts}; outside the runs {total - runs:.3f} s (of {total:.3f} s, timed calls)"


def references(name: str, br) -> list[tuple[str, float]]:
    """(kind, value) of every bifurcation rotorrub located, each solved again by the independent reference."""
    sys.path.insert(0, str(HERE.parent / "tests"))
    from orbit_reference import reference_duffing_fold, reference_ueda

    out = []
    for b in br.all_bifurcations():
        if name == "duffing":
            w = b.value
            value = reference_duffing_fold(b.state[0], b.state[1] * w, w)  # dx/dt = w dx/dtau
        else:
            symmetric = name == "ueda-sym" or (b.kind == "branch-point" and b.n == 1)
            kind = {"fold": "symmetric-fold" if symmetric else "fold"}.get(b.kind, b.kind)
            value, _ = reference_ueda(kind, b.state, b.value, n=b.n)
        out.append((b.kind, float(value)))
    return out


def accuracy(found: list[tuple[str, float]], refs: list[tuple[str, float]]) -> tuple[float, int]:
    """(largest relative error over the reference points found, NaN if none was; how many were missed): a
    point is found when one of the same kind lies within 1e-6 relative of it."""
    worst, missed = math.nan, 0
    for kind, value in refs:
        errors = [abs(v - value) / abs(value) for k, v in found if k == kind]
        if not errors or min(errors) > 1e-6:
            missed += 1
            continue
        worst = min(errors) if math.isnan(worst) else max(worst, min(errors))
    return worst, missed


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


def auto_jobs(symmetric: np.ndarray, ntst: int, eps: float) -> list[dict]:
    from rotorrub.dynamics.orbits import find_orbit

    d = find_orbit(duffing_tau, [0.3, 0.0], [0.5], period=TWO_PI)
    w = 0.5
    td, sd = orbit_samples(lambda t, y: [y[1], -0.2 * y[1] - y[0] - y[0] ** 3 + math.cos(w * t)],
                           np.array([d.state[0], d.state[1] * w]), TWO_PI / w)
    tu, su = orbit_samples(lambda t, y: [y[1], -0.1 * y[1] - y[0] ** 3 + 6.5 * math.cos(t)], symmetric, TWO_PI)
    base = dict(ntst=ntst, ncol=4, iad=3, ilp=1, isp=2, isw=1, iplt=0, nbc=0, nint=0, itmx=8, itnw=7, nwtn=3,
                jac=0, epsl=eps, epsu=eps, epss=eps, ds=0.02, dsmin=1e-5, npr=10_000, iads=1,
                a0=0.0, a1=1e6)
    return [
        dict(name="duffing", model="duffing", p0=0.5, period=TWO_PI / 0.5, times=td, states=sd,
             settings=dict(base, nmx=400, dsmax=AUTO_DSMAX["duffing"], rl0=0.5, rl1=2.5)),
        dict(name="ueda-sym", model="ueda", p0=6.5, period=TWO_PI, times=tu, states=su,
             settings=dict(base, nmx=600, dsmax=AUTO_DSMAX["ueda-sym"], rl0=6.5, rl1=20.0)),
        dict(name="ueda-asym", model="ueda", p0=6.5, period=TWO_PI, times=tu, states=su,
             settings=dict(base, nmx=600, dsmax=AUTO_DSMAX["ueda-asym"], rl0=6.5, rl1=17.0),
             switch=["BRANCH_POINT", "PERIOD_DOUBLING", "PERIOD_DOUBLING"], switch_settings=dict(nmx=120, ds=-0.01, dsmax=0.02)),
    ]


def run_auto(python: str, jobs: list[dict], repeats: int) -> list[dict] | str:
    try:
        r = subprocess.run([python, str(HERE / "_auto_child.py")], input=json.dumps({"runs": jobs, "repeats": repeats}),
                           capture_output=True, text=True, timeout=900)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"the bifpy child did not run ({e})"
    if r.returncode != 0:
        return f"the bifpy child failed: {r.stderr.strip().splitlines()[-1] if r.stderr.strip() else r.returncode}"
    return json.loads(r.stdout.strip().splitlines()[-1])


AUTO_KINDS = {"FOLD": "fold", "BRANCH_POINT": "branch-point", "PERIOD_DOUBLING": "period-doubling"}


def parse_ladder(text: str) -> list[tuple[int, float]]:
    """``"60:1e-7,120:1e-7"`` -> [(60, 1e-7), (120, 1e-7)]: AUTO's (NTST, EPSL = EPSU = EPSS) settings."""
    out = []
    for item in text.split(","):
        ntst, _, eps = item.partition(":")
        out.append((int(ntst), float(eps or 1e-7)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bifpy-python", default=os.environ.get("BIFPY_PYTHON"),
                    help="python of a virtual environment with bifpy installed (default $BIFPY_PYTHON)")
    ap.add_argument("--auto", default="60:1e-7,120:1e-7,240:1e-7,120:1e-10",
                    help="AUTO's settings, NTST:EPS pairs (NCOL = 4; EPSL = EPSU = EPSS = EPS)")
    ap.add_argument("--repeats", type=int, default=5, help="timed runs per row; the best is reported")
    ap.add_argument("--only", choices=["duffing", "ueda-sym", "ueda-asym"], action="append")
    args = ap.parse_args()

    from rotorrub.dynamics.orbits import find_orbit

    symmetric = find_orbit(ueda, [2.717, 0.438], [6.5], period=TWO_PI).state
    print(f"# continuation vs AUTO-07p, {os.cpu_count()} CPUs, CPU seconds (best of {args.repeats}); "
          "err: largest relative error of a located value against the independent reference")
    names = [n for n in problems(symmetric) if not args.only or n in args.only]
    ours: dict[str, list[tuple[str, float, float, int]]] = {}  # name -> (label, cpu, err, missed)
    refs: dict[str, list[tuple[str, float]]] = {}
    for name in names:
        f, jac, kw = problems(symmetric)[name]
        ours[name] = []
        for label, settings in ROTORRUB_SETTINGS.items():
            for variant, j in (("plain", None), ("jac=", jac)):
                if variant == "jac=" and label != "default":
                    continue
                cpu, cpus, br = run_rotorrub(name, f, j, kw, settings, args.repeats)
                if name not in refs:
                    refs[name] = references(name, br)
                found = [(b.kind, b.value) for b in br.all_bifurcations()]
                err, missed = accuracy(found, refs[name])
                if variant == "plain":
                    ours[name].append((label, cpu, err, missed))
                bifs = ", ".join(f"{b.kind} {b.value:.12g}" + (f" (n={b.n})" if b.n > 1 else "")
                                 for b in br.all_bifurcations())
                print(f"rotorrub {name:<9} {variant:<5} {label:<9} {cpu:6.3f} s (runs {' '.join(f'{c:.3f}' for c in cpus)})"
                      f"  {count_points(br):4d} points  err {err:.1e}{f' ({missed} missed)' if missed else ''}  {bifs}")
        print(f"reference {name:<9} " + ", ".join(f"{k} {v:.14g}" for k, v in refs[name]))
        print(f"where    {name:<9} plain default: {breakdown(f, kw)}")

    autos: dict[str, list[tuple[str, float, float, int]]] = {name: [] for name in names}
    if not args.bifpy_python:
        print("AUTO: skipped (no --bifpy-python / $BIFPY_PYTHON: a venv with bifpy==0.3.0 and gfortran on PATH)")
    else:
        for ntst, eps in parse_ladder(args.auto):
            jobs = [j for j in auto_jobs(symmetric, ntst, eps) if j["name"] in names]
            res = run_auto(args.bifpy_python, jobs, args.repeats)
            if isinstance(res, str):
                print(f"AUTO: skipped ({res})")
                break
            wanted = {j["name"]: len(j.get("switch", [])) for j in jobs}
            for r in res:
                found = [(AUTO_KINDS.get(k, k), v) for k, v in r["special"]]
                err, missed = accuracy(found, refs[r["name"]])
                complete = r["switched"] == wanted[r["name"]] and missed == 0
                label = f"ntst {ntst} eps {eps:g}"
                if complete:
                    autos[r["name"]].append((label, r["cpu"], err, missed))
                note = "" if complete else (f"  (incomplete: {missed} reference point(s) not reported, "
                                            f"{r['switched']} of {wanted[r['name']]} switches; not used for a ratio)")
                sp = ", ".join(f"{k} {v:.12g}" for k, v in r["special"])
                print(f"AUTO     {r['name']:<9} {label:<17} {r['cpu']:6.3f} s (runs {' '.join(f'{c:.3f}' for c in r['cpus'])})"
                      f"  {r['points']:4d} points  err {err:.1e}{note}  {sp}")
    for name in names:
        label, cpu, err, _ = ours[name][0]
        # AUTO's first complete setting of the ladder (NTST 60 where it completes) against rotorrub's defaults
        first_auto = autos[name][0] if autos[name] else None
        if first_auto is None:
            ref = ISSUE_AUTO_CPU[name]
            print(f"ratio    {name:<9} defaults: rotorrub {cpu:.3f} / AUTO {ref:.3f} (issue's figure: AUTO not measured "
                  f"complete here) = {cpu / ref:5.2f}  (target <= 1)")
        else:
            print(f"ratio    {name:<9} defaults: rotorrub {cpu:.3f} (err {err:.0e}) / AUTO {first_auto[0]} {first_auto[1]:.3f} "
                  f"(err {first_auto[2]:.0e}) = {cpu / first_auto[1]:5.2f}  (target <= 1)")
        for a_label, a_cpu, a_err, _ in autos[name]:
            matching = [o for o in ours[name] if o[3] == 0 and o[2] <= a_err]
            if not matching:
                print(f"ratio    {name:<9} equal accuracy vs AUTO {a_label}: no rotorrub row reaches its err {a_err:.0e}")
                continue
            o_label, o_cpu, o_err, _ = min(matching, key=lambda o: o[1])
            print(f"ratio    {name:<9} equal accuracy vs AUTO {a_label} (err {a_err:.0e}): rotorrub {o_label} "
                  f"{o_cpu:.3f} (err {o_err:.0e}) / {a_cpu:.3f} = {o_cpu / a_cpu:5.2f}  (target <= 1)")


if __name__ == "__main__":
    sys.exit(main())
