#!/usr/bin/env python
"""Lyapunov benchmark: the cost of the exponents against the trajectory alone, and a user's own system.

    python benchmarks/lyapunov.py                      # rotor: 3 solvers x 2 speeds, k-scaling, user systems (~5 min)
    python benchmarks/lyapunov.py --pynamicalsys /tmp/pyns-venv/bin/python   # and pynamicalsys 1.7 side by side

Timing: CPU time (``time.process_time``); each measurement repeats its call
until at least ``--min-seconds`` (1 s) have passed and takes the time per
call; the best of ``--repeats`` (5) measurements, the candidates taken in
turn (interleaved), so a slow spell of a shared machine hits both.

1. **Rotor** (``paper-rigid``, kernels warmed first): the trajectory alone
   (``integrate``, ``periods`` revolutions, one call) against
   ``rotor_lyapunov`` over the same revolutions from the same state (the
   tangent equations with one vector, renormalised once per revolution in
   compiled code), with the same solver: DOP853, DOPRI5 and ``auto``, at
   rtol 1e-8, atol 1e-10. The ratio is against the trajectory measured in
   this run. Target: <= 3x for every solver at 361 and 900 rad/s.
2. **Spectrum**: the same with ``k`` exponents (``n_exponents``), ``auto``.
3. **A user's own system**, each side in a fresh process (so the first
   call pays every compilation): the largest exponent of the Ueda
   oscillator ``x'' + 0.05 x' + x^3 = 7.5 cos t`` (t_total 1000 periods
   after 100, renormalised every period) and Lorenz's three exponents
   (t_total 1000 after 50, every unit time), by ``max_lyapunov`` (with
   and without the analytic Jacobian) and, given ``--pynamicalsys PYTHON``
   (an interpreter with pynamicalsys 1.7 installed; skipped with a message
   otherwise), by pynamicalsys's ``lyapunov`` (RK45 at the same
   tolerances; it needs the Jacobian). First call and best later call.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from functools import partial

TOL = {"rtol": 1e-8, "atol": 1e-10}


def per_call(fn: Callable[[], object], min_seconds: float) -> float:
    """CPU seconds per call of ``fn``, repeated until ``min_seconds`` have passed."""
    calls, t0 = 0, time.process_time()
    while True:
        fn()
        calls += 1
        dt = time.process_time() - t0
        if dt >= min_seconds:
            return dt / calls


def best_interleaved(fns: dict[str, Callable[[], object]], repeats: int, min_seconds: float) -> dict[str, float]:
    """The best of ``repeats`` :func:`per_call` measurements of each function, taken in turn."""
    best = dict.fromkeys(fns, math.inf)
    for _ in range(repeats):
        for name, fn in fns.items():
            best[name] = min(best[name], per_call(fn, min_seconds))
    return best


def rotor(args: argparse.Namespace) -> None:
    import rotorrub
    from rotorrub.dynamics.integrate import Auto, Dop853, Dopri5, integrate
    from rotorrub.rotor.models import rotor_system

    p = rotorrub.load_params("paper-rigid")
    solvers = {"dop853": Dop853(**TOL), "dopri5": Dopri5(**TOL), "auto": Auto(**TOL)}
    ks = [int(k) for k in args.ks.split(",")]
    for k in ks:
        rotorrub.rotor_lyapunov(p, 361.0, transient=0, periods=20, n_exponents=k)  # warm-up
    for speed in (float(s) for s in args.speeds.split(",")):
        y = rotorrub.simulate(p, speed, transient=200, periods=1, samples_per_period=0).trajectory.y_final
        system = rotor_system(p, speed)
        for name, solver in solvers.items():
            tr = integrate(system, y, solver, transient=0, periods=args.periods)
            r = rotorrub.rotor_lyapunov(p, speed, transient=0, periods=args.periods, solver=solver, y0=y)
            t = best_interleaved({
                "trajectory": partial(integrate, system, y, solver, transient=0, periods=args.periods),
                "exponent": partial(rotorrub.rotor_lyapunov, p, speed, transient=0, periods=args.periods, solver=solver,
                                    y0=y),
            }, args.repeats, args.min_seconds)
            print(f"{speed:6.0f} rad/s {name:<7} trajectory {t['trajectory']:6.3f} s ({tr.n_accepted} steps), "
                  f"exponent {t['exponent']:6.3f} s (mle {r.mle:+.4f} +- {r.uncertainty:.4f}/rev): "
                  f"ratio {t['exponent'] / t['trajectory']:5.2f}", flush=True)
        solver = solvers["auto"]
        fns = {"trajectory": partial(integrate, system, y, solver, transient=0, periods=args.periods)}
        for k in ks:
            fns[k] = partial(rotorrub.rotor_lyapunov, p, speed, transient=0, periods=args.periods, solver=solver, y0=y,
                             n_exponents=k)
        t = best_interleaved(fns, args.repeats, args.min_seconds)
        for k in ks:
            r = rotorrub.rotor_lyapunov(p, speed, transient=0, periods=args.periods, solver=solver, y0=y, n_exponents=k)
            lead = " ".join(f"{v:+.3f}" for v in r.exponents[:4])
            print(f"{speed:6.0f} rad/s auto    k = {k}: {t[k]:6.3f} s, ratio {t[k] / t['trajectory']:5.2f} "
                  f"({t[k] / t['trajectory'] / (k + 1):4.2f} per state copy; exponents/rev {lead}"
                  f"{' ...' if k > 4 else ''})", flush=True)


# The user systems, as a user writes them; {head} imports the library, {case} builds and runs one case.
ROTORRUB_USER = """
import json, sys, time
import numpy as np
t0 = time.process_time()
from rotorrub.dynamics.lyapunov import max_lyapunov
t_import = time.process_time() - t0

def ueda(t, y, p):
    return np.array([y[1], -p[0] * y[1] - y[0] ** 3 + p[1] * np.cos(t)])

def ueda_jac(t, y, p):
    return np.array([[0.0, 1.0], [-3.0 * y[0] ** 2, -p[0]]])

def lorenz(t, y, p):
    return np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])

def lorenz_jac(t, y, p):
    return np.array([[-p[0], p[0], 0.0], [p[1] - y[2], -1.0, -y[0]], [y[1], y[0], -p[2]]])

case, with_jac, repeats = sys.argv[1], sys.argv[2] == "jac", int(sys.argv[3])
two_pi = 2.0 * np.pi
if case == "ueda":
    run = lambda: max_lyapunov(ueda, [2.5, 0.0], [0.05, 7.5], two_pi * 1000, t_transient=two_pi * 100,
                               interval=two_pi, jac=ueda_jac if with_jac else None)
else:
    run = lambda: max_lyapunov(lorenz, [1.0, 1.0, 1.0], [10.0, 28.0, 8.0 / 3.0], 1000.0, t_transient=50.0,
                               n_exponents=3, jac=lorenz_jac if with_jac else None)
times = []
for _ in range(repeats):
    t0 = time.process_time()
    r = run()
    times.append(time.process_time() - t0)
print(json.dumps({"import": t_import, "times": times, "exponents": [float(v) for v in r.exponents],
                  "uncertainty": float(r.uncertainty)}))
"""

PYNAMICALSYS_USER = """
import json, sys, time
import numpy as np
t0 = time.process_time()
from numba import njit
from pynamicalsys import ContinuousDynamicalSystem
t_import = time.process_time() - t0

@njit
def ueda(t, u, p):
    d = np.zeros_like(u)
    d[0] = u[1]
    d[1] = -p[0] * u[1] - u[0] ** 3 + p[1] * np.cos(t)
    return d

@njit
def ueda_jac(t, u, p):
    J = np.zeros((2, 2))
    J[0, 1] = 1.0
    J[1, 0] = -3.0 * u[0] ** 2
    J[1, 1] = -p[0]
    return J

case, repeats = sys.argv[1], int(sys.argv[3])
two_pi = 2.0 * np.pi
if case == "ueda":
    ds = ContinuousDynamicalSystem(equations_of_motion=ueda, jacobian=ueda_jac, system_dimension=2, number_of_parameters=2)
    ds.integrator("rk45", atol=1e-10, rtol=1e-8)
    run = lambda: np.atleast_1d(ds.lyapunov([2.5, 0.0], two_pi * 1000, parameters=[0.05, 7.5],
                                            transient_time=two_pi * 100, num_exponents=1))
else:
    ds = ContinuousDynamicalSystem(model="lorenz system")
    ds.integrator("rk45", atol=1e-10, rtol=1e-8)
    run = lambda: np.atleast_1d(ds.lyapunov([1.0, 1.0, 1.0], 1000.0, parameters=[10.0, 28.0, 8.0 / 3.0],
                                            transient_time=50.0, num_exponents=3))
times = []
for _ in range(repeats):
    t0 = time.process_time()
    l = run()
    times.append(time.process_time() - t0)
print(json.dumps({"import": t_import, "times": times, "exponents": [float(v) for v in l], "uncertainty": None}))
"""


def fresh_process(python: str, script: str, case: str, jac: str, repeats: int, env: dict[str, str]) -> dict | None:
    """Run ``script`` for one case in a fresh interpreter; its JSON line, or None (the reason printed) if it failed."""
    done = subprocess.run([python, "-c", textwrap.dedent(script), case, jac, str(repeats)], capture_output=True, text=True,
                          env=env, check=False)
    if done.returncode != 0:
        print(f"  {case} ({python}): failed: {done.stderr.strip().splitlines()[-1] if done.stderr.strip() else done.returncode}")
        return None
    return json.loads(done.stdout.strip().splitlines()[-1])


def user_systems(args: argparse.Namespace) -> None:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [os.path.join(os.path.dirname(__file__), "..", "src"),
                                                      env.get("PYTHONPATH", "")]))
    sides = [("rotorrub (jac)", sys.executable, ROTORRUB_USER, "jac"),
             ("rotorrub (complex step)", sys.executable, ROTORRUB_USER, "nojac")]
    if args.pynamicalsys:
        sides.append(("pynamicalsys 1.7 (jac)", args.pynamicalsys, PYNAMICALSYS_USER, "jac"))
    else:
        print("  pynamicalsys: skipped (give --pynamicalsys PYTHON, an interpreter with pynamicalsys 1.7 installed)")
    for case, label in (("ueda", "Ueda x'' + 0.05 x' + x^3 = 7.5 cos t, largest exponent, 1000 periods"),
                        ("lorenz", "Lorenz (10, 28, 8/3), 3 exponents, t 1000")):
        print(label)
        for name, python, script, jac in sides:
            out = fresh_process(python, script, case, jac, args.user_repeats, env)
            if out is None:
                continue
            first, later = out["times"][0], min(out["times"][1:], default=math.nan)
            u = out["uncertainty"]
            values = " ".join(f"{v:+.4f}" for v in out["exponents"]) + (f" (+- {u:.4f})" if u is not None else "")
            print(f"  {name:<24} first call {first:6.2f} s, later {later:6.3f} s (import {out['import']:.2f} s): {values}",
                  flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=int, default=200)
    ap.add_argument("--speeds", default="361,900")
    ap.add_argument("--ks", default="1,2,4,8", help="numbers of exponents for the spectrum's cost")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--min-seconds", type=float, default=1.0)
    ap.add_argument("--user-repeats", type=int, default=4, help="calls in each fresh process (the first compiles)")
    ap.add_argument("--pynamicalsys", default=None, help="a Python with pynamicalsys 1.7 installed")
    ap.add_argument("--only", choices=("rotor", "user"), default=None)
    args = ap.parse_args()
    if args.only != "user":
        rotor(args)
    if args.only != "rotor":
        user_systems(args)


if __name__ == "__main__":
    main()
