#!/usr/bin/env python
"""Integrator benchmark for rotorrub: speed, work-precision, and the targets.

    python benchmarks/integrate.py            # full run (~10-15 min on 2 cores)
    python benchmarks/integrate.py --quick    # reduced run (~3 min)

Everything is measured in the same run, and every ratio is against a baseline
measured in that run:

1. One trajectory of 1000 periods at 361 rad/s from rest (all-zero state),
   rigid and dynamic stator: wall time, accepted / rejected steps, ns per
   accepted step (wall / accepted, so rejected trials are paid for), for our
   methods at rtol 1e-6 / atol 1e-9; against scipy ``solve_ivp(DOP853)`` at
   the same tolerances with (a) the plain-Python right-hand side of
   ``tests/reference_model.py`` and (b) the compiled numba right-hand side
   wrapped in a Python function. scipy with the Python rhs is measured on a
   shorter window from rest and scaled per period (said in the output); the
   same window gives the errors against a tight reference.
2. Work-precision at 100, 255 and 1500 rad/s (rigid): error of the state after
   50 periods from rest against an rtol 1e-12 reference (our DOPRI5,
   cross-checked with scipy DOP853 at rtol 1e-12), against wall time, for our
   methods and for scipy DOP853 / LSODA / Radau / BDF (compiled rhs, analytic
   Jacobian for the implicit ones). Configurations estimated to take longer
   than the limit are skipped (said in the output). Our methods: best of 5
   runs per entry, interleaved between the methods, wall and CPU time, and
   the error also as the max over all period ends; AUTO against the better
   of DOP853 and RODAS at its error, with its switch counts.
3. A summary that evaluates the targets (T6: AUTO within 1.1x of the better
   of its two methods in the geometric mean, 1.25x at every entry).
4. Notes: the measurements behind statements in the integrator's docstrings.

    python benchmarks/integrate.py --wp-only  # section 2 for our methods, T6, notes (~2 min)

Error = max abs difference of the dimensionless state (all components).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import os
import platform
import signal
import sys
import time
from pathlib import Path

import numba as nb
import numpy as np
import scipy
from numba import types
from scipy.integrate import solve_ivp

from rotorrub.dynamics.integrate import Output, integrate
from rotorrub.dynamics.integrate import solvers as S
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params
from rotorrub.dynamics.system import JacType, RhsType

ROOT = Path(__file__).resolve().parents[1]
TWO_PI = 2.0 * math.pi

# --------------------------------------------------------------------------
# Settings
# --------------------------------------------------------------------------
RTOL1, ATOL1 = 1e-6, 1e-9  # section 1 (and the "same tolerance" comparison)
SPEED1 = 361.0
N_LONG = 1000
REF_RTOL, REF_ATOL = 1e-12, 1e-14
WP_SPEEDS = (100.0, 255.0, 1500.0)
N_WP = 50
ATOL_PER_RTOL = 1e-3  # work-precision sweeps: atol = 1e-3 * rtol
ERROR_LEVELS = (1e-4, 1e-6, 1e-8, 1e-10)


def settings(quick: bool) -> dict:
    if quick:
        return dict(
            n_short=10,
            our_rtols=(1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10),
            rk4_steps=(400, 1600, 6400, 25600),
            scipy_rtols=(1e-4, 1e-7),
            scipy_limit=8.0,
            xcheck_limit=15.0,
            repeats=2,
            wp_repeats=3,
            long_repeats=2,
            py_repeats=3,
        )
    return dict(
        n_short=50,
        our_rtols=(1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10),
        rk4_steps=(200, 400, 800, 1600, 3200, 6400, 12800, 25600),
        scipy_rtols=(1e-3, 1e-5, 1e-7, 1e-9),
        scipy_limit=60.0,
        xcheck_limit=120.0,
        repeats=3,
        wp_repeats=5,
        long_repeats=3,
        py_repeats=2,
    )


# --------------------------------------------------------------------------
# Small utilities
# --------------------------------------------------------------------------
def _cpu_stat():
    try:
        with open("/proc/stat") as fh:
            f = [int(x) for x in fh.readline().split()[1:]]
        return sum(f[:8]), f[7] if len(f) > 7 else 0
    except (OSError, ValueError, IndexError):
        return None


_LAST_STAT = [_cpu_stat()]


def load() -> str:
    """Load average, and the CPU time stolen by the hypervisor since the previous call."""
    a, b, c = os.getloadavg()
    out = f"load avg {a:.2f} {b:.2f} {c:.2f} on {os.cpu_count()} CPUs"
    now = _cpu_stat()
    last = _LAST_STAT[0]
    if now and last and now[0] > last[0]:
        out += f", steal {100.0 * (now[1] - last[1]) / (now[0] - last[0]):.0f} % since last report"
    _LAST_STAT[0] = now
    return out


def banner(title: str) -> None:
    print()
    print("=" * 100)
    print(title)
    print("=" * 100)


def table(headers, rows, left=1) -> None:
    """Print an aligned table; the first ``left`` columns are left-aligned."""
    rows = [[("" if c is None else str(c)) for c in r] for r in rows]
    w = [max(len(str(h)), *(len(r[i]) for r in rows)) if rows else len(str(h)) for i, h in enumerate(headers)]

    def line(cells):
        out = []
        for i, c in enumerate(cells):
            out.append(str(c).ljust(w[i]) if i < left else str(c).rjust(w[i]))
        return "  ".join(out).rstrip()

    print(line(headers))
    print("  ".join("-" * x for x in w))
    for r in rows:
        print(line(r))


def ft(s) -> str:
    """Seconds, readable."""
    if s is None or not math.isfinite(s):
        return "-"
    if s >= 100:
        return f"{s:.0f}"
    if s >= 10:
        return f"{s:.1f}"
    if s >= 1:
        return f"{s:.2f}"
    if s >= 0.01:
        return f"{s:.3f}"
    return f"{s:.2e}"


def fe(e) -> str:
    return "-" if e is None or not math.isfinite(e) else f"{e:.2e}"


def fr(x) -> str:
    if x is None or not math.isfinite(x):
        return "-"
    return f"{x:.0f}x" if x >= 100 else (f"{x:.1f}x" if x >= 10 else f"{x:.2f}x")


def fi(n) -> str:
    return "-" if n is None else f"{int(n):,}"


def max_err(y, ref) -> float:
    y = np.asarray(y, dtype=float)
    if not np.all(np.isfinite(y)):
        return math.nan
    return float(np.max(np.abs(y - ref)))


class Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise Timeout()


def with_alarm(seconds, fn, *a, **kw):
    """Run ``fn`` with a wall-clock limit (SIGALRM, no cost per rhs call)."""
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, max(seconds, 0.01))
    try:
        return fn(*a, **kw)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


# --------------------------------------------------------------------------
# The plain-Python reference rhs
# --------------------------------------------------------------------------
def import_reference_rhs():
    """The independent plain-Python model the tests use (written from docs/model.md)."""
    path = ROOT / "tests" / "reference_model.py"
    spec = importlib.util.spec_from_file_location("_reference_model", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.reference_rhs, "tests/reference_model.py: reference_rhs"


# --------------------------------------------------------------------------
# Our integrators
# --------------------------------------------------------------------------
OUR_METHODS = [m for m in ("dopri5", "dop853", "rodas", "auto") if m in S.SOLVERS]


def default_solver():
    try:
        from rotorrub.rotor.simulation import default_solver as ds

        return ds()
    except Exception:  # noqa: BLE001 - the package may not define one
        return None


def solver_label(sol) -> str:
    if sol.name == "rk4":
        return f"rk4 {sol.steps_per_period}/period"
    return f"{sol.name} rtol {sol.rtol:.0e} atol {sol.atol:.0e}"


def run_ours(system, solver, periods, repeats, y0=None, budget=2.0):
    """Best wall time over ``repeats`` (fewer once ``budget`` seconds are spent) and the trajectory."""
    y0 = np.zeros(system.n_states) if y0 is None else y0
    best = math.inf
    tr = None
    for i in range(max(repeats, 1)):
        t0 = time.perf_counter()
        tr = integrate(system, y0, solver, transient=0, periods=periods)
        w = time.perf_counter() - t0
        best = min(best, w)
        if w * (i + 1) > budget:
            break
    return best, tr


def auto_note(e) -> str:
    if e.get("method") != "auto" or not e.get("acc"):
        return ""
    return f" ({e.get('switches', 0)} switches, {100.0 * e.get('stiff', 0) / e['acc']:.0f} % steps rodas)"


def ours_entry(system, solver, periods, repeats, ref=None, family="ours", budget=2.0, ref_samples=None):
    try:
        wall, tr = run_ours(system, solver, periods, repeats, budget=budget)
    except Exception as exc:  # noqa: BLE001 - report, keep going
        return dict(family=family, method=solver.name, label=solver_label(solver), wall=math.nan, acc=None,
                    rej=None, ev=None, nfev=None, njac=None, err=math.nan, status=f"error: {exc!r}"[:60],
                    rtol=getattr(solver, "rtol", None), solver=solver)
    err = max_err(tr.y_final, ref) if (ref is not None and tr.ok) else math.nan
    err_pe = max_err(tr.samples, ref_samples) if (ref_samples is not None and tr.ok) else math.nan
    return dict(family=family, method=solver.name, label=solver_label(solver), wall=wall, acc=tr.n_accepted,
                err_pe=err_pe,
                rej=tr.n_rejected, ev=tr.n_events, nfev=tr.n_rhs, njac=tr.n_jac, err=err, status=tr.status,
                rtol=getattr(solver, "rtol", None), solver=solver, y_final=tr.y_final,
                switches=getattr(tr, "n_switches", 0), stiff=getattr(tr, "n_stiff_steps", 0))


BATCH_S = 0.02  # runs shorter than this are repeated within one timing (timer and scheduling noise)


def interleaved_entries(system, solvers, periods, repeats, ref, ref_samples):
    """One entry per solver: best wall and CPU time of ``repeats`` runs, the solvers taking turns.

    Taking turns spreads a change of the machine's load over all solvers alike, so the ratios
    between them are steadier than the times.
    """
    y0 = np.zeros(system.n_states)
    best = [dict(wall=math.inf, cpu=math.inf, tr=None, k=1) for _ in solvers]
    for rep in range(max(repeats, 1)):
        for b, sol in zip(best, solvers, strict=True):
            try:
                w0, c0 = time.perf_counter(), time.process_time()
                for _ in range(b["k"]):
                    tr = integrate(system, y0, sol, transient=0, periods=periods)
                w = (time.perf_counter() - w0) / b["k"]
                c = (time.process_time() - c0) / b["k"]
            except Exception as exc:  # noqa: BLE001 - report, keep going
                b["exc"] = exc
                continue
            if rep == 0:
                b["k"] = max(1, min(50, int(BATCH_S / max(w, 1e-6))))
            b["wall"] = min(b["wall"], w)
            b["cpu"] = min(b["cpu"], c)
            b["tr"] = tr
    out = []
    for b, sol in zip(best, solvers, strict=True):
        tr = b["tr"]
        if tr is None:
            out.append(dict(family="ours", method=sol.name, label=solver_label(sol), wall=math.nan, cpu=math.nan,
                            acc=None, rej=None, ev=None, nfev=None, njac=None, err=math.nan, err_pe=math.nan,
                            status=f"error: {b.get('exc')!r}"[:60], rtol=getattr(sol, "rtol", None), solver=sol))
            continue
        out.append(dict(family="ours", method=sol.name, label=solver_label(sol), wall=b["wall"], cpu=b["cpu"],
                        acc=tr.n_accepted, rej=tr.n_rejected, ev=tr.n_events, nfev=tr.n_rhs, njac=tr.n_jac,
                        err=max_err(tr.y_final, ref) if tr.ok else math.nan,
                        err_pe=max_err(tr.samples, ref_samples) if tr.ok else math.nan, status=tr.status,
                        rtol=getattr(sol, "rtol", None), solver=sol, y_final=tr.y_final,
                        switches=tr.n_switches, stiff=tr.n_stiff_steps))
    return out


def front_cost(points, err):
    """Cost of reaching ``err`` on the work-precision front of ``points`` [(error, cost), ...].

    The front keeps the points that no other point beats in both error and cost; between two
    of them the cost is interpolated linearly in log-log; an error looser than the loosest
    point costs that point; one tighter than the tightest is out of reach (None).
    """
    pts = [(e, c) for e, c in points if math.isfinite(e) and math.isfinite(c)]
    front = sorted(p for p in pts if not any(q[0] <= p[0] and q[1] < p[1] for q in pts))
    if not front or err < front[0][0]:
        return None
    if err >= front[-1][0]:
        return front[-1][1]
    for (e0, c0), (e1, c1) in zip(front, front[1:], strict=False):
        if e0 <= err <= e1:
            f = math.log(err / e0) / math.log(e1 / e0) if e1 > e0 else 0.0
            return math.exp(math.log(c0) + f * math.log(c1 / c0))
    return None


AUTO_PARTS = ("dop853", "rodas")
AUTO_FLOOR = 3.0  # errors below 3x the two references' difference are not resolved


def auto_ratios(d):
    """AUTO against the better of its two methods at equal error, one row per AUTO entry.

    Error = max over the period ends; cost = CPU time; both sides read off their fronts
    (:func:`front_cost`) at the AUTO entry's error, so a lucky or unlucky single run of either
    side does not decide. Entries below the resolved error (``AUTO_FLOOR`` x the references'
    difference) or beyond the reach of both methods are left out (ratio None).
    """
    ents = [e for e in d["entries"] if e["family"] == "ours" and e["status"] == "ok"]
    fronts = {m: [(e["err_pe"], e["cpu"]) for e in ents if e["method"] == m] for m in ("auto",) + AUTO_PARTS}
    floor = AUTO_FLOOR * d["ref_diff"] if math.isfinite(d["ref_diff"]) else 0.0
    rows = []
    for e in ents:
        if e["method"] != "auto":
            continue
        best = [c for c in (front_cost(fronts[m], e["err_pe"]) for m in AUTO_PARTS) if c is not None]
        own = front_cost(fronts["auto"], e["err_pe"])
        ok = e["err_pe"] >= floor and best and own is not None
        rows.append(dict(entry=e, own=own, best=min(best) if best else None,
                         ratio=own / min(best) if ok else None))
    return rows


def auto_table(W, d):
    rows = []
    for r in auto_ratios(d):
        e = r["entry"]
        rows.append([e["label"], ft(e["cpu"]), fe(e["err_pe"]), fi(e["switches"]),
                     f"{100.0 * e['stiff'] / e['acc']:.0f}" if e["acc"] else "-", ft(r["own"]), ft(r["best"]),
                     f"{r['ratio']:.2f}" if r["ratio"] is not None else "not resolved"])
    print(f"  AUTO at {W:g} rad/s against the better of {' and '.join(AUTO_PARTS)} at its error (cpu s on the fronts):")
    table(["auto entry", "cpu s", "err period ends", "switches", "% steps rodas", "auto front", "best front",
           "auto / best"], rows)


# --------------------------------------------------------------------------
# scipy
# --------------------------------------------------------------------------
def numba_funcs(system):
    n = system.n_states
    p = np.ascontiguousarray(system.p, dtype=np.float64)
    rhs = system.rhs
    jacf = system.jac

    def f(t, y):
        out = np.empty(n)
        rhs(t, y, p, out)
        return out

    def jac(t, y):
        J = np.empty((n, n))
        dfdt = np.empty(n)
        jacf(t, y, p, J, dfdt)
        return J

    return f, jac


def python_func(ref_rhs, params, speed):
    def f(t, y):
        return ref_rhs(t, y, params, speed)

    return f


def scipy_solve(f, jac, method, n, periods, rtol, atol, t_eval=None):
    kw = {"jac": jac} if (jac is not None and method in ("Radau", "BDF", "LSODA")) else {}
    if t_eval is not None:
        kw["t_eval"] = t_eval
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, periods * TWO_PI), np.zeros(n), method=method, rtol=rtol, atol=atol, **kw)
    return time.perf_counter() - t0, sol


def scipy_entry(f, jac, method, n, periods, rtol, atol, ref, limit, rhs_kind="numba", repeats=1, pilot=True,
                budget=1.0, ref_samples=None):
    """``ref_samples`` given: also record the state at every period end (t_eval) and its max error."""
    t_eval = TWO_PI * np.arange(1, periods + 1) if ref_samples is not None else None
    """Run one scipy configuration with a pilot estimate and a hard limit."""
    label = f"scipy {method} rtol {rtol:.0e} atol {atol:.0e}"
    base = dict(family="scipy", method=method, label=label, rtol=rtol, acc=None, rej=None, ev=None, nfev=None,
                njac=None, err=math.nan, wall=math.nan, status="", est=None, rhs_kind=rhs_kind)
    if pilot and periods > 4:
        pp = 2
        try:
            tp, _ = with_alarm(limit, scipy_solve, f, jac, method, n, pp, rtol, atol)
        except Timeout:
            return {**base, "status": f"skipped: pilot ({pp} periods) > {limit:.0f} s"}
        est = tp * periods / pp
        if est > limit:
            return {**base, "status": f"skipped: est. {est:.0f} s > {limit:.0f} s", "est": est}
    best = math.inf
    sol = None
    for i in range(max(repeats, 1)):
        try:
            w, sol = with_alarm(1.5 * limit, scipy_solve, f, jac, method, n, periods, rtol, atol, t_eval)
        except Timeout:
            return {**base, "status": f"timeout > {1.5 * limit:.0f} s"}
        best = min(best, w)
        if w * (i + 1) > budget:
            break
    if sol.status != 0:
        return {**base, "wall": best, "status": f"failed: {sol.message}"[:60], "nfev": sol.nfev}
    extra = {}
    if ref_samples is not None:
        extra["err_pe"] = max_err(sol.y.T, ref_samples)
        steps = None  # t_eval hides the step count; nfev still counts the work
    else:
        steps = len(sol.t) - 1
    return {**base, "wall": best, "acc": steps, "nfev": sol.nfev, "njac": sol.njev,
            "err": max_err(sol.y[:, -1], ref) if ref is not None else math.nan, "status": "ok",
            "y_final": sol.y[:, -1].copy(), **extra}


# --------------------------------------------------------------------------
# Compiled cost of one rhs / jac call (context for ns per step)
# --------------------------------------------------------------------------
_vec = types.float64[::1]
_mat = types.float64[:, ::1]


@nb.njit(types.float64(RhsType, _vec, _vec, _vec, types.int64))
def _loop_rhs(rhs, y, p, out, n):
    acc = 0.0
    for i in range(n):
        rhs(1e-3 * i, y, p, out)
        acc += out[1]
    return acc


@nb.njit(types.float64(JacType, _vec, _vec, _mat, _vec, types.int64))
def _loop_jac(jac, y, p, J, dfdt, n):
    acc = 0.0
    for i in range(n):
        jac(1e-3 * i, y, p, J, dfdt)
        acc += J[1, 0]
    return acc


def call_cost_ns(system, y, n=200_000):
    y = np.ascontiguousarray(y, dtype=np.float64)
    p = np.ascontiguousarray(system.p, dtype=np.float64)
    out = np.empty(system.n_states)
    J = np.empty((system.n_states, system.n_states))
    dfdt = np.empty(system.n_states)
    _loop_rhs(system.rhs, y, p, out, 10)
    _loop_jac(system.jac, y, p, J, dfdt, 10)
    best_r = best_j = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        _loop_rhs(system.rhs, y, p, out, n)
        best_r = min(best_r, (time.perf_counter() - t0) / n * 1e9)
        t0 = time.perf_counter()
        _loop_jac(system.jac, y, p, J, dfdt, n // 4)
        best_j = min(best_j, (time.perf_counter() - t0) / (n // 4) * 1e9)
    return best_r, best_j


# --------------------------------------------------------------------------
# Section 1
# --------------------------------------------------------------------------
def section1(cfg, ref_rhs, ref_src):
    banner(f"1. One trajectory at {SPEED1:g} rad/s from rest: ours vs scipy solve_ivp(DOP853)   [{load()}]")
    n_short = cfg["n_short"]
    print(f"Tolerances: rtol {RTOL1:g}, atol {ATOL1:g} (all methods). Contact location on (package default).")
    print(f"Plain-Python rhs: {ref_src}.")
    print(f"Our methods: {N_LONG} periods measured in full (best of {cfg['long_repeats']}); window runs best of 5;")
    print(f"scipy with the Python rhs best of {cfg['py_repeats']}, with the numba rhs best of 3.")
    print(f"scipy DOP853 with the plain-Python rhs is measured on the first {n_short} periods from rest and")
    print(f"scaled x{N_LONG // n_short} to {N_LONG} periods (per-period cost of the window); the same {n_short}-period")
    print("window is timed for every solver (same-window ratio) and gives the errors against a reference")
    print(f"(our DOPRI5 at rtol {REF_RTOL:g} / atol {REF_ATOL:g}, cross-checked with scipy DOP853 "
          "at the same tolerances).")
    res = {}
    for preset in ("paper-rigid", "paper-stator"):
        P = load_params(preset)
        system = rotor_system(P, SPEED1)
        n = system.n_states
        r = dict(preset=preset, n=n)
        # consistency of the two right-hand sides
        rng = np.random.default_rng(1)
        dev = 0.0
        fpy = python_func(ref_rhs, P, SPEED1)
        fnb, jnb = numba_funcs(system)
        for _ in range(50):
            y = rng.normal(size=n) * 0.5
            y[4] *= 0.5
            y[6] *= 0.5
            a = fnb(0.7, y)
            b = np.asarray(fpy(0.7, y))
            dev = max(dev, float(np.max(np.abs(a - b) / (1.0 + np.abs(a)))))
        r["rhs_dev"] = dev

        # long runs
        longs = {}
        for m in OUR_METHODS:
            sol = S.make_solver(m, rtol=RTOL1, atol=ATOL1)
            longs[m] = ours_entry(system, sol, N_LONG, cfg["long_repeats"], budget=math.inf)
        ds = default_solver()
        if ds is not None:
            longs["default"] = ours_entry(system, ds, N_LONG, cfg["long_repeats"], family="default",
                                          budget=math.inf)
        r["long"] = longs
        y_typ = longs["dopri5"].get("y_final")
        r["cost"] = call_cost_ns(system, y_typ if y_typ is not None and np.all(np.isfinite(y_typ)) else np.full(n, 0.3))

        # window: reference and cross-check
        t0 = time.perf_counter()
        tr = integrate(system, np.zeros(n), S.Dopri5(rtol=REF_RTOL, atol=REF_ATOL), transient=0, periods=n_short)
        r["ref_wall"] = time.perf_counter() - t0
        ref = tr.y_final.copy()
        refs = tr.samples.copy()
        r["ref_ok"] = tr.status
        xc = scipy_entry(fnb, None, "DOP853", n, n_short, REF_RTOL, REF_ATOL, ref, cfg["xcheck_limit"],
                         ref_samples=refs)
        r["xcheck"] = xc
        # window: our methods at the benchmark tolerance and tighter ones (for iso-error)
        win = {}
        for m in OUR_METHODS:
            for rt in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
                win[(m, rt)] = ours_entry(system, S.make_solver(m, rtol=rt, atol=rt * 1e-3), n_short, 5, ref,
                                          ref_samples=refs)
        if ds is not None:
            win[("default", None)] = ours_entry(system, ds, n_short, 5, ref, family="default", ref_samples=refs)
        r["win"] = win
        # window: scipy
        r["sp_py"] = scipy_entry(fpy, None, "DOP853", n, n_short, RTOL1, ATOL1, ref, 600.0, rhs_kind="python",
                                 pilot=False, repeats=cfg["py_repeats"], budget=math.inf, ref_samples=refs)
        r["sp_nb"] = scipy_entry(fnb, None, "DOP853", n, n_short, RTOL1, ATOL1, ref, 600.0, pilot=False,
                                 repeats=3, ref_samples=refs)
        res[preset] = r

    # ---- tables
    print()
    print(f"1a. {N_LONG} periods at {SPEED1:g} rad/s from rest (our integrators)")
    rows = []
    for preset, r in res.items():
        for m, e in r["long"].items():
            tot = (e["acc"] or 0) + (e["rej"] or 0)
            lab = m if m != "default" else f"default ({e['label']})"
            rows.append([preset, lab, ft(e["wall"]), fi(e["acc"]), fi(e["rej"]), fi(e["ev"]),
                         f"{100.0 * (e['rej'] or 0) / tot:.1f}" if tot else "-",
                         f"{(e['acc'] or 0) / N_LONG:.0f}",
                         f"{e['wall'] / e['acc'] * 1e9:.0f}" if e["acc"] else "-",
                         f"{e['wall'] / e['nfev'] * 1e9:.0f}" if e["nfev"] else "-", e["status"] + auto_note(e)])
    table(["model", "method", "wall s", "accepted", "rejected", "(events)", "rej %", "acc/period", "ns/acc step",
           "ns/rhs eval", "status"], rows, left=2)
    print("ns/acc step = wall / accepted (rejected trials included); ns/rhs eval = wall / rhs evaluations;")
    print("'events' = trials retaken to end on the contact surface (counted among the rejected).")
    print()
    print("Cost of one compiled call (tight numba loop at one state of the trajectory, indirect call as in the loop):")
    rows = []
    for preset, r in res.items():
        cr, cj = r["cost"]
        e = r["long"]["dopri5"]
        nsa = e["wall"] / e["acc"] * 1e9 if e["acc"] else math.nan
        rows.append([preset, f"{cr:.0f}", f"{cj:.0f}", f"{6 * cr:.0f}", f"{nsa:.0f}",
                     f"{100 * 6 * cr * (1 + (e['rej'] or 0) / max(e['acc'] or 1, 1)) / nsa:.0f}"])
    table(["model", "rhs ns", "jac ns", "6 rhs ns (DOPRI5 floor)", "DOPRI5 ns/acc", "rhs share %"], rows)

    print()
    print(f"1b. First {n_short} periods from rest (same window for all), rtol {RTOL1:g} atol {ATOL1:g}")
    for preset, r in res.items():
        xc = r["xcheck"]
        print(f"  {preset}: reference = our dopri5 rtol {REF_RTOL:g} atol {REF_ATOL:g} ({ft(r['ref_wall'])} s, "
              f"{r['ref_ok']}); scipy DOP853 same tol: "
              + (f"max|diff| = {fe(xc['err'])} at the end, {fe(xc['err_pe'])} over period ends ({ft(xc['wall'])} s)"
                 if xc["status"] == "ok" else xc["status"]))
        print(f"  {preset}: python rhs vs compiled rhs, max rel. deviation on 50 random states = {r['rhs_dev']:.1e}")
    rows = []
    for preset, r in res.items():
        for m in OUR_METHODS + (["default"] if ("default", None) in r["win"] else []):
            e = r["win"][(m, RTOL1) if m != "default" else ("default", None)]
            rows.append([preset, f"ours {m}", "compiled", ft(e["wall"]), f"{e['wall'] / n_short * 1e3:.2f}",
                         ft(r["long"][m]["wall"]), "measured", fi(e["acc"]), fi(e["nfev"]), fe(e["err"]),
                         fe(e["err_pe"])])
        for key, kind in (("sp_py", "python"), ("sp_nb", "numba")):
            e = r[key]
            ok = e["status"] == "ok"
            rows.append([preset, "scipy DOP853", kind, ft(e["wall"]), f"{e['wall'] / n_short * 1e3:.2f}",
                         ft(e["wall"] * N_LONG / n_short), f"scaled x{N_LONG // n_short}", fi(e["acc"]),
                         fi(e["nfev"]), fe(e["err"]) if ok else e["status"], fe(e.get("err_pe")) if ok else ""])
    table(["model", "solver", "rhs", f"wall s ({n_short} per.)", "ms/period", f"{N_LONG} periods s", "how",
           "steps", "rhs evals", "err at end", "err period ends"], rows, left=3)
    print("err at end = max abs error of the state after the window; err period ends = max over the states at")
    print("every period end of the window (less sensitive to where one step happens to fall).")

    print()
    print("1c. Speed-up of ours over scipy DOP853 at the same tolerances (rtol 1e-6 / atol 1e-9)")
    rows = []
    for preset, r in res.items():
        py = r["sp_py"]
        nbe = r["sp_nb"]
        for m in OUR_METHODS + (["default"] if ("default", None) in r["win"] else []):
            w = r["win"][(m, RTOL1) if m != "default" else ("default", None)]
            lg = r["long"][m]
            rows.append([preset, m, fr(py["wall"] / w["wall"]), fr(py["wall"] * N_LONG / n_short / lg["wall"]),
                         fr(nbe["wall"] / w["wall"]), fr(nbe["wall"] * N_LONG / n_short / lg["wall"]),
                         fe(w["err_pe"]), fe(py["err_pe"]), f"{w['err_pe'] / py['err_pe']:.2g}"
                         if py.get("err_pe") and math.isfinite(py["err_pe"]) else "-"])
    table(["model", "ours", "vs py: window", "vs py: 1000 per.", "vs numba: window", "vs numba: 1000 per.",
           "err ours", "err DOP853 py", "err ratio"], rows, left=2)
    print("window = same first periods for both; 1000 per. = our measured 1000-period time against scipy's window")
    print("time scaled per period. Errors: max over period ends. err ratio < 1: ours more accurate.")
    print()
    print("1d. Iso-error: cheapest of our runs (rtol 1e-6..1e-10, atol = 1e-3 rtol) whose error (max over period")
    print("    ends) <= scipy DOP853's with the Python rhs at rtol 1e-6")
    rows = []
    for preset, r in res.items():
        py = r["sp_py"]
        for m in OUR_METHODS:
            cands = [r["win"][(m, rt)] for rt in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10)]
            ok = [e for e in cands if math.isfinite(e["err_pe"]) and e["err_pe"] <= py.get("err_pe", math.nan)]
            if ok:
                b = min(ok, key=lambda e: e["wall"])
                rows.append([preset, m, f"{b['rtol']:.0e}", fe(b["err_pe"]), fe(py.get("err_pe")), ft(b["wall"]),
                             fr(py["wall"] / b["wall"])])
            else:
                rows.append([preset, m, "none <= 1e-10", "-", fe(py.get("err_pe")), "-", "-"])
    table(["model", "ours", "rtol needed", "err ours", "err DOP853 py", "wall s (window)",
           "speed-up vs DOP853 python"], rows, left=2)
    print(f"[{load()}]")
    return res


# --------------------------------------------------------------------------
# Section 2
# --------------------------------------------------------------------------
def section2(cfg):
    banner(f"2. Work-precision, rigid stator, {N_WP} periods from rest   [{load()}]")
    print(f"Error = max abs difference of the dimensionless state after {N_WP} periods against a reference made")
    print(f"with our dopri5 at rtol {REF_RTOL:g} / atol {REF_ATOL:g}, cross-checked with scipy DOP853 "
          "at the same tolerances;")
    print("err period ends = the same over the states at every period end (our methods; a single time can hit a")
    print("lucky cancellation): the error of the AUTO comparison and of T6.")
    print(f"Sweeps: atol = {ATOL_PER_RTOL:g} x rtol. scipy uses the compiled numba rhs (and the analytic Jacobian for")
    print(f"LSODA, Radau, BDF). scipy runs estimated from a 2-period pilot to exceed {cfg['scipy_limit']:.0f} s "
          "are skipped,")
    print("and so are tighter tolerances of the same method; wall = best of up to 3 runs for short runs.")
    print(f"Our methods: best of {cfg['wp_repeats']} runs per entry, interleaved (one run of each method in turn, per")
    print(f"rtol), a run shorter than {1e3 * BATCH_S:.0f} ms repeated and averaged; wall and process CPU time (the CPU")
    print("time is what the load of other processes on the machine disturbs least).")
    P = load_params("paper-rigid")
    out = {}
    for W in WP_SPEEDS:
        system = rotor_system(P, W)
        n = system.n_states
        t0 = time.perf_counter()
        tr = integrate(system, np.zeros(n), S.Dopri5(rtol=REF_RTOL, atol=REF_ATOL), transient=0, periods=N_WP)
        ref_wall = time.perf_counter() - t0
        ref = tr.y_final.copy()
        fnb, jnb = numba_funcs(system)
        xc = (scipy_entry(fnb, None, "DOP853", n, N_WP, REF_RTOL, REF_ATOL, ref, cfg["xcheck_limit"])
              if cfg["xcheck_limit"] > 0 else dict(status="not run (--wp-only)", wall=math.nan, err=math.nan))
        refs = tr.samples.copy()
        # A second reference by another method: where the two differ, errors are not resolved.
        tr2 = integrate(system, np.zeros(n), S.Dop853(rtol=REF_RTOL, atol=REF_ATOL), transient=0, periods=N_WP)
        ref_diff = max_err(tr2.samples, refs)
        entries = []
        for rt in cfg["our_rtols"]:
            entries.extend(interleaved_entries(system, [S.make_solver(m, rtol=rt, atol=rt * ATOL_PER_RTOL)
                                                        for m in OUR_METHODS], N_WP, cfg["wp_repeats"], ref, refs))
        for k in cfg["rk4_steps"]:
            entries.append(ours_entry(system, S.RK4(steps_per_period=k), N_WP, cfg["repeats"], ref))
        ds = default_solver()
        if ds is not None:
            entries.append(ours_entry(system, ds, N_WP, cfg["repeats"], ref, family="default"))
        for method in ("DOP853", "LSODA", "Radau", "BDF"):
            skipped = False
            for rt in cfg["scipy_rtols"]:
                if skipped:
                    entries.append(dict(family="scipy", method=method, label=f"scipy {method} rtol {rt:.0e} atol "
                                        f"{rt * ATOL_PER_RTOL:.0e}", wall=math.nan, acc=None, rej=None, ev=None,
                                        nfev=None, njac=None, err=math.nan, rtol=rt,
                                        status="skipped: a looser tolerance was over the limit"))
                    continue
                e = scipy_entry(fnb, jnb, method, n, N_WP, rt, rt * ATOL_PER_RTOL, ref, cfg["scipy_limit"],
                                repeats=cfg["repeats"])
                entries.append(e)
                if e["status"] != "ok" and not e["status"].startswith("failed"):
                    skipped = True
        out[W] = dict(entries=entries, ref_wall=ref_wall, ref_steps=tr.n_accepted, ref_status=tr.status, xcheck=xc,
                      ref_diff=ref_diff)

        print()
        print(f"2.{WP_SPEEDS.index(W) + 1} {W:g} rad/s   [{load()}]")
        print(f"  reference: our dopri5 rtol {REF_RTOL:g}: {ft(ref_wall)} s, {tr.n_accepted:,} steps, {tr.status}; "
              + (f"scipy DOP853 rtol {REF_RTOL:g}: {ft(xc['wall'])} s, max|diff| = {fe(xc['err'])}"
                 if xc["status"] == "ok" else f"scipy DOP853 cross-check {xc['status']}"))
        print(f"  our dopri5 and dop853 at rtol {REF_RTOL:g} differ by {fe(ref_diff)} over the period ends")
        rows = []
        for e in entries:
            tot = (e["acc"] or 0) + (e["rej"] or 0)
            rows.append([e["label"] + ("  [default]" if e["family"] == "default" else ""), ft(e["wall"]),
                         ft(e.get("cpu")), fe(e["err"]), fe(e.get("err_pe")), fi(e["acc"]), fi(e["rej"]),
                         f"{100.0 * e['rej'] / tot:.1f}" if (e["rej"] is not None and tot) else "-",
                         fi(e["nfev"]), fi(e["njac"]), e["status"] + auto_note(e)])
        table(["solver / setting", "wall s", "cpu s", "error", "err period ends", "steps", "rejected", "rej %",
               "rhs evals", "jac evals", "status"], rows)
        auto_table(W, out[W])
    return out


# --------------------------------------------------------------------------
# Section 3
# --------------------------------------------------------------------------
def fastest(entries, level, family=None, method=None):
    c = [e for e in entries if math.isfinite(e["err"]) and e["err"] <= level and math.isfinite(e["wall"])
         and e["status"] == "ok"
         and (family is None or e["family"] in (family if isinstance(family, tuple) else (family,)))
         and (method is None or e["method"] == method)]
    return min(c, key=lambda e: e["wall"]) if c else None


def verdict(ok) -> str:
    return "PASS" if ok else "FAIL"


def auto_target(r2) -> None:
    """T6: AUTO within 1.1x of the better of DOP853 and RODAS (geometric mean), 1.25x at every entry."""
    logs, worst = [], None
    for _W, d in r2.items():
        for r in auto_ratios(d):
            if r["ratio"] is not None:
                logs.append(math.log(r["ratio"]))
                if worst is None or r["ratio"] > worst[0]:
                    worst = (r["ratio"], f"{_W:g} rad/s {r['entry']['label']}")
    sw = ", ".join(f"{W:g} rad/s: " + "/".join(fi(e["switches"]) for e in d["entries"]
                                              if e["family"] == "ours" and e["method"] == "auto")
                   for W, d in r2.items())
    print(f"T6. AUTO against the better of {' and '.join(AUTO_PARTS)} at equal error (max over period ends, cpu time "
          "on the work-precision fronts)")
    print(f"    AUTO's switches per rtol ({', '.join(f'{r:.0e}' for r in sorted({e['rtol'] for d in r2.values() for e in d['entries'] if e['method'] == 'auto'}, reverse=True))}): {sw}")
    if not logs:
        print("    no comparable entries")
        return
    gm = math.exp(sum(logs) / len(logs))
    print(f"    geometric mean over {len(logs)} entries {gm:.3f} (target <= 1.1: {verdict(gm <= 1.1)}); worst "
          f"{worst[0]:.2f} at {worst[1]} (target <= 1.25: {verdict(worst[0] <= 1.25)})")


def section3(cfg, r1, r2):
    banner(f"3. Summary against the targets   [{load()}]")
    n_short = cfg["n_short"]

    print(f"T1. >= 300x faster than solve_ivp(DOP853) with the plain-Python rhs at the same tolerances "
          f"(rtol {RTOL1:g}, atol {ATOL1:g}), error no worse")
    rows = []
    for preset, r in r1.items():
        py = r["sp_py"]
        for m in OUR_METHODS + (["default"] if ("default", None) in r["win"] else []):
            w = r["win"][(m, RTOL1) if m != "default" else ("default", None)]
            lg = r["long"][m]
            sw = py["wall"] / w["wall"]
            sl = py["wall"] * N_LONG / n_short / lg["wall"]
            err_ok = math.isfinite(w["err_pe"]) and w["err_pe"] <= py.get("err_pe", math.nan)
            rows.append([preset, m if m != "default" else f"default ({w['label']})", fr(sw), fr(sl),
                         fe(w["err_pe"]), fe(py.get("err_pe")),
                         verdict(min(sw, sl) >= 300 and err_ok) + ("" if err_ok else " (error worse)")])
        best = None
        for m in OUR_METHODS:
            for rt in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
                e = r["win"][(m, rt)]
                if math.isfinite(e["err_pe"]) and e["err_pe"] <= py.get("err_pe", math.nan):
                    if best is None or e["wall"] < best["wall"]:
                        best = e
        if best:
            sw = py["wall"] / best["wall"]
            rows.append([preset, f"best at equal error: {best['label']}", fr(sw), "", fe(best["err_pe"]),
                         fe(py.get("err_pe")), verdict(sw >= 300)])
    table(["model", "ours", f"speed-up ({n_short}-per. window)", "speed-up (1000 per., scaled)", "err ours",
           "err scipy", "verdict (both speed-ups >= 300x, error no worse)"], rows, left=2)
    print("    errors: max over the period ends of the window, against the rtol 1e-12 reference")
    print()
    print(f"T2. Fastest entry reaching each error level ({N_WP} periods from rest, rigid); 'ours' = "
          f"{'/'.join(OUR_METHODS + ['rk4'])} at any setting")
    for W, d in r2.items():
        ents = d["entries"]
        xc = d["xcheck"]
        if xc["status"] == "ok":
            print(f"  {W:g} rad/s (reference cross-check difference {fe(xc['err'])}: levels below it are not resolved)")
        else:
            print(f"  {W:g} rad/s (reference not cross-checked: {xc['status']})")
        rows = []
        for lv in ERROR_LEVELS:
            b = fastest(ents, lv)
            bo = fastest(ents, lv, family=("ours", "default"))
            bs = fastest(ents, lv, family="scipy")
            per = []
            for m in OUR_METHODS + ["rk4"]:
                e = fastest(ents, lv, family="ours", method=m)
                per.append(f"{ft(e['wall'])}" if e else "-")
            rows.append([f"{lv:.0e}", f"{b['label']} ({ft(b['wall'])} s)" if b else "none",
                         f"{bo['label']} ({ft(bo['wall'])} s)" if bo else "none",
                         f"{bs['label'].replace('scipy ', '')} ({ft(bs['wall'])} s)" if bs else "none",
                         fr(bs["wall"] / bo["wall"]) if (bs and bo) else "-", *per])
        table(["err <=", "fastest overall", "fastest of ours", "fastest scipy", "scipy/ours"]
              + [f"{m} s" for m in OUR_METHODS + ["rk4"]], rows)
        dft = [e for e in ents if e["family"] == "default"]
        if dft:
            e = dft[0]
            bo = fastest(ents, e["err"], family="ours") if math.isfinite(e["err"]) else None
            print(f"    default {e['label']}: {ft(e['wall'])} s, error {fe(e['err'])}; fastest of ours at that error: "
                  + (f"{bo['label']} {ft(bo['wall'])} s -> default/best = {e['wall'] / bo['wall']:.2f}" if bo else "-"))
    print()
    print("  Our methods at the package tolerance rtol 1e-6 (atol 1e-9), per speed:")
    rows = []
    for W, d in r2.items():
        for m in OUR_METHODS:
            e = next((x for x in d["entries"] if x["family"] == "ours" and x["method"] == m
                      and x["rtol"] == 1e-6), None)
            if e:
                rows.append([f"{W:g}", m, ft(e["wall"]), fe(e["err"]), fi(e["acc"]), e["status"]])
    table(["rad/s", "method", "wall s", "error", "steps", "status"], rows, left=2)
    print()
    print("  Relative cost of each of our methods vs our fastest, at each level (1.00 = fastest of ours; "
          "geometric mean over speeds and levels reached):")
    rows = []
    for m in OUR_METHODS + ["rk4"]:
        cells = []
        logs = []
        for _W, d in r2.items():
            for lv in (1e-6, 1e-8):
                bo = fastest(d["entries"], lv, family="ours")
                e = fastest(d["entries"], lv, family="ours", method=m)
                if bo and e:
                    cells.append(f"{e['wall'] / bo['wall']:.2f}")
                    logs.append(math.log(e["wall"] / bo["wall"]))
                else:
                    cells.append("-")
        rows.append([m, *cells, f"{math.exp(sum(logs) / len(logs)):.2f}" if logs else "-"])
    table(["method"] + [f"{W:g}@{lv:.0e}" for W in r2 for lv in (1e-6, 1e-8)] + ["geo-mean"], rows)

    print()
    W0 = WP_SPEEDS[0]
    ents = r2[W0]["entries"]
    rd = next((e for e in ents if e["family"] == "ours" and e["method"] == "rodas" and e["rtol"] == 1e-6), None)
    au = next((e for e in ents if e["family"] == "ours" and e["method"] == "auto" and e["rtol"] == 1e-6), None)
    dp = next((e for e in ents if e["family"] == "ours" and e["method"] == "dopri5" and e["rtol"] == 1e-6), None)
    if rd and dp:
        s = dp["wall"] / rd["wall"]
        print(f"T3. {W0:g} rad/s, rtol 1e-6 (atol 1e-9): dopri5 {ft(dp['wall'])} s (err {fe(dp['err'])}, "
              f"{dp['acc']:,} steps), rodas {ft(rd['wall'])} s (err {fe(rd['err'])}, {rd['acc']:,} steps)")
        print(f"    speed-up of rodas over dopri5 = {s:.2f}x   target >= 5x: {verdict(s >= 5)}")
        if au:
            print(f"    (auto: {ft(au['wall'])} s, err {fe(au['err'])}: {dp['wall'] / au['wall']:.2f}x over dopri5)")
        # Re-measure the pair interleaved (the machine is shared: drift between separate runs is large).
        system = rotor_system(load_params("paper-rigid"), W0)
        best = {}
        rounds = 2 if cfg["repeats"] < 3 else 4
        for _ in range(rounds):
            for m in OUR_METHODS:
                w, _tr = run_ours(system, S.make_solver(m, rtol=1e-6, atol=1e-9), N_WP, 1)
                best[m] = min(best.get(m, math.inf), w)
        txt = ", ".join(f"{m} {ft(best[m])} s" for m in OUR_METHODS)
        si = best["dopri5"] / best["rodas"]
        print(f"    interleaved re-measurement (best of {rounds} rounds): {txt} -> rodas/dopri5 speed-up {si:.2f}x"
              f"   target >= 5x: {verdict(si >= 5)}"
              + (f"; auto {best['dopri5'] / best['auto']:.2f}x" if "auto" in best else ""))
        bd = fastest(ents, max(dp["err"], rd["err"]), family="ours", method="dopri5")
        br = fastest(ents, max(dp["err"], rd["err"]), family="ours", method="rodas")
        if bd and br:
            print(f"    at equal error (<= {fe(max(dp['err'], rd['err']))}): fastest dopri5 {ft(bd['wall'])} s, "
                  f"fastest rodas {ft(br['wall'])} s -> {bd['wall'] / br['wall']:.2f}x")
    print()
    e = r1["paper-rigid"]["long"]["dopri5"]
    ns = e["wall"] / e["acc"] * 1e9
    cr = r1["paper-rigid"]["cost"][0]
    print(f"T4. DOPRI5 ns per accepted step, rigid, {SPEED1:g} rad/s, {N_LONG} periods: {ns:.0f} ns "
          f"(6 rhs calls alone: {6 * cr:.0f} ns)   target <= 500 ns: {verdict(ns <= 500)}")
    print()
    auto_target(r2)
    print()
    print("T5. Rejected-step share with contact location (rejected / (accepted + rejected); event retakes are "
          "counted as rejections)")
    rows = []
    worst = 0.0
    for preset, r in r1.items():
        for m, x in r["long"].items():
            tot = (x["acc"] or 0) + (x["rej"] or 0)
            if not tot:
                continue
            sh = 100.0 * x["rej"] / tot
            worst = max(worst, sh)
            rows.append([f"{preset} {SPEED1:g} rad/s, {N_LONG} per.", m, f"{sh:.1f}",
                         f"{100.0 * (x['rej'] - x['ev']) / tot:.1f}", f"{100.0 * x['ev'] / tot:.1f}",
                         verdict(sh < 10)])
    for W, d in r2.items():
        for x in d["entries"]:
            if x["family"] in ("ours", "default") and x["method"] != "rk4" and (
                    x["rtol"] == 1e-6 or x["family"] == "default") and x["acc"]:
                tot = x["acc"] + x["rej"]
                sh = 100.0 * x["rej"] / tot
                worst = max(worst, sh)
                rows.append([f"rigid {W:g} rad/s, {N_WP} per.", x["label"], f"{sh:.1f}",
                             f"{100.0 * (x['rej'] - x['ev']) / tot:.1f}", f"{100.0 * x['ev'] / tot:.1f}",
                             verdict(sh < 10)])
    table(["case", "method", "rejected %", "error-test %", "event retakes %", "< 10 %"], rows, left=2)
    print(f"    worst share {worst:.1f} %")


# --------------------------------------------------------------------------
def warm(ref_rhs):
    t0 = time.perf_counter()
    for preset in ("paper-rigid", "paper-stator"):
        system = rotor_system(load_params(preset), SPEED1)
        y0 = np.zeros(system.n_states)
        for m in OUR_METHODS:
            integrate(system, y0, S.make_solver(m), transient=0, periods=2)
        integrate(system, y0, S.RK4(steps_per_period=400), transient=0, periods=1)
        call_cost_ns(system, np.full(system.n_states, 0.3), n=100)
        f, j = numba_funcs(system)
        f(0.0, y0)
        j(0.0, y0)
    return time.perf_counter() - t0


def source_state() -> str:
    """Commit and a hash of the package sources as they are on disk (the tree may be uncommitted)."""
    import hashlib
    import subprocess

    try:
        head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=10).stdout.strip() or "?"
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--", "src"], capture_output=True,
                               text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        head, dirty = "?", ""
    h = hashlib.sha1()
    for f in sorted((ROOT / "src" / "rotorrub").rglob("*.py")):
        h.update(f.read_bytes())
    return f"git {head}{' + uncommitted changes in src/' if dirty else ''}, src/rotorrub/*.py sha1 {h.hexdigest()[:10]}"


def section4() -> None:
    """The measurements behind statements in the integrator's docstrings and comments, re-taken here."""
    banner(f"4. Notes: measurements behind the integrator's documentation   [{load()}]")
    P = load_params("paper-rigid")
    print("DOP853 step control: rejected share of trial steps, PI (beta 0.08, the default) against plain I control")
    print("(beta 0, scipy's and Hairer's default), rtol 1e-6 / atol 1e-9, 50 periods from rest:")
    rows = []
    for W in (100.0, 361.0, 1500.0):
        system = rotor_system(P, W)
        y0 = np.zeros(system.n_states)
        cells = []
        for beta in (None, 0.0):
            tr = integrate(system, y0, S.Dop853(rtol=1e-6, atol=1e-9, pi_beta=beta), transient=0, periods=N_WP)
            tot = tr.n_accepted + tr.n_rejected
            cells.append(f"{100.0 * (tr.n_rejected - tr.n_events) / tot:.1f}")
        rows.append([f"{W:g}", *cells])
    table(["rad/s", "rejected % (error test), beta 0.08", "beta 0"], rows)
    print()
    print("DOP853 dense output (order-7 extension) against a reference (DOP853 rtol 1e-12, atol 1e-14, same dense")
    print("times), 20 periods from rest, 64 samples per period: max error between the steps and at the period ends:")
    rows = []
    for W, rt in ((1500.0, 1e-7), (100.0, 1e-7)):
        system = rotor_system(P, W)
        y0 = np.zeros(system.n_states)
        ref = integrate(system, y0, S.Dop853(rtol=1e-12, atol=1e-14), transient=0, periods=20, output=Output(samples_per_period=64))
        tr = integrate(system, y0, S.Dop853(rtol=rt, atol=rt * 1e-2), transient=0, periods=20, output=Output(samples_per_period=64))
        d_all = np.abs(tr.dense - ref.dense)
        comp = int(np.argmax(np.max(d_all, axis=0)))
        rows.append([f"{W:g}", f"{rt:.0e}", fe(float(np.max(d_all))), system.state_names[comp],
                     fe(max_err(tr.samples, ref.samples))])
    table(["rad/s", "rtol", "dense max error", "worst component", "period ends max error"], rows)
    print("At 100 rad/s the steps are stability-limited (stiff film): the stiff components are less accurate")
    print("between the step ends than at them, which is why AUTO hands such stretches to RODAS.")
    print()
    print("Not re-measured by this run (they need a different build of the kernels; earlier measurements on this")
    print("machine, moved here from the docstrings of rotorrub.dynamics._jit):")
    print("  - numba's reference counting, if the kernels were compiled with it, added one atomic increment and")
    print("    decrement per array argument and call: 0.67 against 0.51 us per DOPRI5 step.")
    print("  - fastmath flags (package defaults against none): 10-15 % faster steps; the compiling run may differ")
    print("    from cached runs in the last bits (2.6e-10 in a period-1 Poincare point at rtol 1e-7).")
    print("  - 'reassoc' on the rotor's right-hand side: LLVM moved a division behind the atan, 7 % of a DOPRI5 step.")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="reduced run (~3 min)")
    ap.add_argument("--scipy-limit", type=float, default=None, help="seconds allowed per scipy configuration")
    ap.add_argument("--wp-only", action="store_true",
                    help="only the work-precision of our methods (section 2 without scipy and RK4), T6 and the notes")
    args = ap.parse_args(argv)
    cfg = settings(args.quick)
    if args.scipy_limit is not None:
        cfg["scipy_limit"] = args.scipy_limit
    t_start = time.perf_counter()
    ref_rhs, ref_src = import_reference_rhs()
    print(f"rotorrub integrator benchmark ({'quick' if args.quick else 'full'})  {time.strftime('%Y-%m-%d %H:%M:%S')}")
    print(f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
          f"numba {nb.__version__},"
          f" {platform.machine()}; our methods: {', '.join(OUR_METHODS)}, rk4")
    print(f"sources: {source_state()}")
    ds = default_solver()
    print(f"package default solver (rotorrub.rotor.simulation.default_solver): {solver_label(ds) if ds else 'none defined'}")
    print(f"[{load()}]  (the machine is shared: timings include that load)")
    tw = warm(ref_rhs)
    print(f"numba warm-up (compile or load cache): {tw:.1f} s")
    if args.wp_only:
        cfg.update(scipy_rtols=(), rk4_steps=(), xcheck_limit=0.0)
        r2 = section2(cfg)
        banner(f"3. Summary (work-precision only)   [{load()}]")
        auto_target(r2)
    else:
        r1 = section1(cfg, ref_rhs, ref_src)
        r2 = section2(cfg)
        section3(cfg, r1, r2)
    section4()
    print()
    print(f"total benchmark time {time.perf_counter() - t_start:.0f} s   [{load()}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
