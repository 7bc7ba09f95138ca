"""Integration in bounded compiled calls, so that Ctrl-C acts within a fraction of a second (any system).

The compiled loop cannot see Ctrl-C: Python raises KeyboardInterrupt only
when a compiled call returns. :func:`integrate_in_chunks` integrates a run
in calls of about ``chunk_rhs`` right-hand-side evaluations (default
:data:`CHUNK_RHS`: a fraction of a second on one core for the rotor), sized from
the evaluations per sampling period counted so far: deterministic (counts,
not clocks, decide the chunks), so a run gives the same result every time.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..system import System
from .output import Output
from .settle import Settle, history_length, settled_period_n
from .solve import Trajectory, integrate
from .solvers import Solver

CHUNK_RHS = 500_000
PROBE_PERIODS = 2  # the first call, which measures the evaluations per sampling period
COUNTERS = ("n_accepted", "n_rejected", "n_rhs", "n_jac", "n_events", "n_switches", "n_stiff_steps")


def chunk_periods(done: int, rhs: int, remaining: int, chunk_rhs: int = CHUNK_RHS) -> int:
    """Sampling periods in the next call: about ``chunk_rhs`` evaluations at the rate seen so far (``rhs`` over ``done``)."""
    if done == 0:
        return min(PROBE_PERIODS, remaining)
    per_period = max(rhs / done, 1.0)
    return int(min(max(chunk_rhs // per_period, 1), remaining))


def integrate_in_chunks(
    system: System,
    y0: np.ndarray,
    solver: Solver,
    *,
    transient: int,
    periods: int,
    samples_per_period: int = 0,
    settle: Settle | None = None,
    merge_accumulators: Callable[[np.ndarray, np.ndarray], None] | None = None,
    chunk_rhs: int = CHUNK_RHS,
) -> Trajectory:
    """:func:`~.solve.integrate` of ``system`` in calls that Ctrl-C can interrupt between.

    Same contract and result layout as one call of ``integrate`` (samples
    at ``t = k * system.period``, ``samples_per_period`` dense samples per
    period, the :class:`~.settle.Settle` test after every transient period
    on the same ring buffer as the compiled loop's, by the same compiled
    :func:`~.settle.settled_period_n`); ``transient`` and ``periods`` are
    counts of sampling periods. The monitor's accumulators over the sampled
    window are folded from the calls' by ``merge_accumulators(total,
    part)`` (in place; needed for a system with accumulators, whose meaning
    only the model knows: a maximum stays a maximum, a time adds). Each
    call starts its step-size sequence afresh from the state at a sampling
    time, so results agree with a single call to the tolerance (the rotor,
    rtol 1e-7: 1e-8 at 100 rad/s, 1e-12 at 361 rad/s), not bit for bit;
    chaotic runs then diverge like any perturbed chaotic run. A
    KeyboardInterrupt propagates within one call's time. Raises ValueError
    for a system with accumulators and no ``merge_accumulators``, and for
    what ``integrate`` refuses.
    """
    if system.acc_init and merge_accumulators is None:
        raise ValueError(f"merge_accumulators: {system.name} has monitor accumulators; say how two stretches' combine")
    period = system.period
    n = system.n_states
    y = np.array(y0, dtype=float)
    counts = dict.fromkeys(COUNTERS, 0)

    def add(tr: Trajectory) -> None:
        for key in counts:
            counts[key] += getattr(tr, key)

    samples = np.full((periods, n), np.nan)
    dense = np.full((periods * samples_per_period, n), np.nan)
    acc = np.array(system.acc_init, dtype=np.float64)
    settling = settle is not None and transient > 0
    hist = np.empty((history_length(int(settle.max_order)) if settling else 1, n))
    period_n = 0  # the period n the transient settled on (0: none)
    k = 0  # sampling periods done
    status, t_end, t_fail = "ok", 0.0, None
    # transient: discarded, ended early once the samples repeat (Settle)
    while k < transient:
        m = chunk_periods(k, counts["n_rhs"], transient - k, chunk_rhs)
        if settling:
            tr = integrate(system, y, solver, transient=0, periods=m, t0=k * period)
        else:
            tr = integrate(system, y, solver, transient=m - 1, periods=1, t0=k * period)
        add(tr)
        t_end = tr.t_end
        if not tr.ok:
            status, t_fail = tr.status, tr.t_fail
            break
        y = tr.y_final
        if settling:
            for j in range(m):
                kk = k + j + 1
                hist[(kk - 1) % hist.shape[0]] = tr.samples[j]
                if int(settle.min_transient) <= kk < transient:
                    period_n = int(settled_period_n(hist, kk, int(settle.max_order), float(settle.tol)))
                    if period_n:
                        y = tr.samples[j].copy()
                        k = kk
                        break
            if period_n:
                break
        k += m
    used = k if status == "ok" else transient
    # the sampled window
    done = 0
    rec_rhs = 0
    while status == "ok" and done < periods:
        m = chunk_periods(done, rec_rhs, periods - done, chunk_rhs) if done else chunk_periods(k, counts["n_rhs"], periods, chunk_rhs)
        tr = integrate(system, y, solver, transient=0, periods=m, output=Output(samples_per_period=samples_per_period),
                       t0=(used + done) * period)
        add(tr)
        rec_rhs += tr.n_rhs
        t_end = tr.t_end
        samples[done:done + m] = tr.samples
        dense[done * samples_per_period:(done + m) * samples_per_period] = tr.dense
        if merge_accumulators is not None:
            merge_accumulators(acc, tr.acc)
        if not tr.ok:
            status, t_fail = tr.status, tr.t_fail
            break
        y = tr.y_final
        done += m
    t_rec = used * period
    return Trajectory(
        samples=samples,
        sample_t=t_rec + period * np.arange(1, periods + 1),
        dense=dense,
        dense_t=t_rec + period / max(samples_per_period, 1) * np.arange(1, periods * samples_per_period + 1),
        y_final=np.array(y, dtype=float) if status == "ok" else np.array(tr.y_final, dtype=float),
        acc=acc if system.acc_init else tr.acc.copy(),
        status=status,
        t_end=float(t_end),
        t_fail=t_fail,
        transient=used,
        settled_order=period_n,
        **counts,
    )
