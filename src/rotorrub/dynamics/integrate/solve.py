"""Python entry to the compiled loop: allocate, run, package the result."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import interrupts
from ..system import System, no_jacobian
from . import layout
from .driver import run
from .output import Output, crossing_rows
from .settle import Settle
from .solvers import Solver, config_vector


@dataclass
class Trajectory:
    """What one integration produced.

    ``samples[i]`` is the state at ``sample_t[i] = t0 + period * (transient + i + 1)``
    (NaN rows if the run stopped before); ``dense`` the interpolated states at
    ``dense_t`` (uniform, the output's ``samples_per_period`` per period over
    the sampled window); ``acc`` the system monitor's accumulators over that
    window. ``crossing_event``, ``crossing_t``, ``crossing_y``: the recorded
    event crossings in time order (event index, time, state; the planes of
    the output are numbered after the system's events), ``extremes`` (2,
    states): each component's smallest and largest value over the window
    (None unless the output asked for them).
    ``transient`` is the number of periods actually discarded (less than
    asked for when a :class:`~.settle.Settle` criterion ended it early, then
    ``settled_order`` is the period it settled on; otherwise 0).
    ``y_final`` is the state where the run ended, at time ``t_end``;
    ``t_fail`` that time when the status is not ``"ok"`` (else None). The
    counters: accepted and rejected trial steps (event retakes among the
    rejected), right-hand-side and Jacobian evaluations, event retakes,
    AUTO's method switches and its steps taken by RODAS.
    """

    samples: np.ndarray
    sample_t: np.ndarray
    dense: np.ndarray
    dense_t: np.ndarray
    y_final: np.ndarray
    acc: np.ndarray
    status: str
    t_end: float
    t_fail: float | None
    n_accepted: int
    n_rejected: int
    n_rhs: int
    n_jac: int
    n_events: int
    n_switches: int = 0
    n_stiff_steps: int = 0
    transient: int = 0
    settled_order: int = 0
    crossing_event: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    crossing_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    crossing_y: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    extremes: np.ndarray | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def crossings(self, event: int) -> tuple[np.ndarray, np.ndarray]:
        """``(t, y)`` of the recorded crossings of event ``event`` (index in the run's event list)."""
        mine = self.crossing_event == event
        return self.crossing_t[mine], self.crossing_y[mine]


def integrate(
    system: System,
    y0: np.ndarray,
    solver: Solver,
    *,
    transient: int,
    periods: int,
    t0: float = 0.0,
    settle: Settle | None = None,
    output: Output | None = None,
    orthonormalise: int = 0,
) -> Trajectory:
    """Integrate ``system`` from ``y0`` at ``t0`` for ``transient + periods`` periods.

    With ``settle``, ``transient`` is a maximum: the transient ends once the
    period samples repeat (criterion in :mod:`.settle`). See :mod:`.driver`
    for the numerical contract (landing on sample times, events, failure
    codes). ``output`` (:class:`.output.Output`) says what else to keep:
    dense samples, event crossings, extremes; the period samples are always
    kept. A crossing with ``stop`` ends the run with status ``"done"``.
    ``orthonormalise = k > 0``: ``y0`` is a state followed by ``k`` tangent
    vectors, re-orthonormalised (QR) after each recorded sample, which holds
    them before that (:mod:`.driver`; what the Lyapunov exponents need).
    Never raises for a numerical failure: the trajectory's ``status`` says
    what happened and when. Raises ValueError for unusable input: ``y0`` of
    the wrong shape or not finite, a second-order system of odd size,
    ``transient < 0`` or ``periods < 1``, an output that names an event the
    system does not have.
    """
    output = output or Output()
    samples_per_period = output.samples_per_period
    n = system.n_states
    y0 = np.ascontiguousarray(y0, dtype=np.float64)
    if y0.shape != (n,):
        raise ValueError(f"initial state must have {n} entries ({', '.join(system.state_names)}), got shape {y0.shape}")
    if not np.all(np.isfinite(y0)):
        raise ValueError("initial state must be finite")
    if system.second_order and n % 2:
        raise ValueError(f"a second-order system has (position, velocity) pairs, but {system.name} has {n} states")
    transient = int(transient)
    periods = int(periods)
    if orthonormalise < 0 or n % (int(orthonormalise) + 1):
        raise ValueError(f"orthonormalise: {n} states do not split into a state and {orthonormalise} vectors of its size")
    if transient < 0 or periods < 1:
        raise ValueError(f"need transient >= 0 and periods >= 1, got {transient} and {periods}")
    planes, table = output.event_tables(n, system.n_events)
    cfg = config_vector(
        solver, period=system.period, t0=t0, transient=transient, periods=periods, samples_per_period=samples_per_period
    )
    cfg[layout.C_N_EVENTS] = system.n_events
    cfg[layout.C_EXTREMES] = 1.0 if output.extremes else 0.0
    cfg[layout.C_SECOND_ORDER] = 1.0 if system.second_order else 0.0
    cfg[layout.C_FD_JAC] = 1.0 if system.jac is None else 0.0
    cfg[layout.C_ORTHO] = int(orthonormalise)
    if settle is not None:
        cfg[layout.C_SETTLE_TOL] = settle.tol
        cfg[layout.C_SETTLE_ORDER] = int(settle.max_order)
        cfg[layout.C_SETTLE_MIN] = int(settle.min_transient)
    samples = np.full((periods, n), np.nan)
    dense = np.full((periods * samples_per_period, n), np.nan)
    records = np.zeros((output.max_crossings, n + 2))
    extremes = np.zeros((2, n))
    acc = np.array(system.acc_init, dtype=np.float64)
    if acc.size == 0:
        acc = np.zeros(1)
    stats = np.zeros(layout.N_STATS)
    y_final = np.empty(n)
    interrupts.check()  # a Ctrl-C that a library swallowed since the last call
    code = run(
        system.rhs, no_jacobian if system.jac is None else system.jac, system.events, system.monitor, y0,
        np.ascontiguousarray(system.p, dtype=np.float64), cfg, planes, table, samples, dense, acc, stats, y_final, records, extremes,
    )
    crossing_event, crossing_t, crossing_y = crossing_rows(records, int(stats[layout.S_CROSSINGS]))
    period = system.period
    status = system.status_name(int(code))
    transient = int(stats[layout.S_TRANSIENT])
    t_rec = t0 + transient * period
    return Trajectory(
        samples=samples,
        sample_t=t_rec + period * np.arange(1, periods + 1),
        dense=dense,
        dense_t=t_rec + period / max(samples_per_period, 1) * np.arange(1, periods * samples_per_period + 1),
        y_final=y_final,
        acc=acc,
        status=status,
        t_end=float(stats[layout.S_T_END]),
        t_fail=None if status == "ok" else float(stats[layout.S_T_FAIL]),
        n_accepted=int(stats[layout.S_ACCEPTED]),
        n_rejected=int(stats[layout.S_REJECTED]),
        n_rhs=int(stats[layout.S_RHS]),
        n_jac=int(stats[layout.S_JAC]),
        n_events=int(stats[layout.S_EVENTS]),
        n_switches=int(stats[layout.S_SWITCHES]),
        n_stiff_steps=int(stats[layout.S_STIFF_STEPS]),
        transient=transient,
        settled_order=int(stats[layout.S_SETTLED_ORDER]),
        crossing_event=crossing_event,
        crossing_t=crossing_t,
        crossing_y=crossing_y,
        extremes=extremes if output.extremes else None,
    )
