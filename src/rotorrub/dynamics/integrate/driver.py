"""The integration loop: step control, stroboscopic samples, dense output, events.

One compiled loop drives every method (:mod:`.dopri5`, :mod:`.dop853`,
:mod:`.rodas`, :mod:`.rk4`, and AUTO, which switches between an explicit
method, DOP853 or DOPRI5, and RODAS on detected stiffness) over any system
of :mod:`rotorrub.dynamics.system`, through the common step interface of
:mod:`.steps`. Its contract:

* **Sampling.** Time runs from ``t0`` over ``n_transient + n_periods``
  periods of length ``period``. Steps are shortened to land *exactly* on
  every ``t0 + k * period``; the state there, for ``k = n_transient + 1 ...
  n_transient + n_periods``, is written to ``samples`` (the stroboscopic /
  Poincare map). If ``samples_per_period = D > 0``, the interpolant of the
  step is sampled at ``t_rec + j * period / D``, ``j = 1 ... n_periods * D``,
  ``t_rec = t0 + n_transient * period``: on DOP853 steps its continuous
  extension of order 7 (three more evaluations for each step that holds a
  sample, counted in ``stats[S_RHS]``), on DOPRI5 steps its extension of
  order 4 (no further evaluation), on RODAS and RK4 steps the cubic Hermite
  interpolant of the step's ends (:mod:`.dense`).
* **Step control** (adaptive methods). A trial step passes when the RMS of
  ``err_i / (atol + rtol * max(|y_i|, |y1_i|))`` is <= 1; the next step is
  ``h * min(5, max(0.2, 0.9 * err**-(1/(q+1) - c b) * err_prev**b))``
  (PI control as in Hairer's codes: ``b = 0.04, c = 0.75`` for DOPRI5 and
  RODAS, ``b = 0.08, c = 0.2`` for DOP853, see ``PI_BETA_DOP853``;
  ``cfg[C_BETA] >= 0`` replaces ``b``; no growth right after a rejection;
  the powers within 1e-6, see :mod:`.control`), ``q`` the embedded order
  (4 DOPRI5, 3 RODAS, 7 DOP853: :data:`.layout.EMBEDDED_ORDER`), and at most ``hmax``. A rejected step retries with
  ``h * max(0.2, 0.9 * err**(-1/(q+1)))``. A step whose
  trial produced a non-finite value is rejected and quartered. RK4 takes
  ``rk4_steps`` equal steps per period and never rejects.
* **Events.** The system's ``n_events`` switching functions and the
  output's planes (:mod:`.output`) form one list. With ``locate_events``
  the sign of each is compared across each passing trial step; where some
  change sign, their zeros are found on the interpolant
  (:func:`.events.locate_zero`), the trial is rejected, and the step is
  retaken to end on the earliest. The retaken step is checked in turn and
  retaken again until its end lies within ``1e-9 * period`` of the zero
  (the interpolant is exact at a step's end, so this converges in a step
  or two; one pass alone leaves the zero off by the interpolant's error,
  O(h^4), which DOP853's long steps make ~1e-4 of a revolution). So no step
  straddles a kink of the right-hand side, and the method keeps its order.
  A zero within ``1e-9 * period`` of either end is accepted as is. Retaken steps are
  counted in ``stats[S_EVENTS]`` and their discarded trials as rejections.
  A RODAS step that starts on such a zero takes its Jacobian 1e-7 (in units
  of period / 2 pi) along the flow, i.e. on the side the step moves into:
  the kink makes the Jacobian one-sided there, and RODAS needs the right one.
  Without location (RK4, ``locate_events=False``) steps are not retaken,
  and a recorded crossing is the interpolant at the zero.
* **Output** (:class:`.output.Output`). Over the recorded window: the
  crossings of the events the event table records (row ``k``: direction,
  at most how many, whether the run then ends with status ``done``), each
  as ``(k, t, y)`` in ``crossings`` (a zero at ``t0`` is not a crossing);
  with ``cfg[C_EXTREMES]`` each component's smallest and largest value in
  ``extremes[0]`` and ``extremes[1]``, over the step ends and the interior
  extremes of each step's cubic Hermite interpolant.
* **Settling transients.** With ``cfg[C_SETTLE_TOL] > 0`` the transient
  count is a maximum: after each transient period the boundary states are
  tested by :func:`.settle.settled_period_n`, and once they repeat with some
  period ``n <= cfg[C_SETTLE_ORDER]`` (and at least ``cfg[C_SETTLE_MIN]``
  periods have passed) recording starts at the next period. The periods
  actually discarded are ``stats[S_TRANSIENT]``, ``n`` is
  ``stats[S_SETTLED_ORDER]`` (0 if the maximum was reached), and
  ``t_rec`` above moves accordingly.
* **Renormalised tangent vectors.** With ``cfg[C_ORTHO] = k > 0`` the
  state is ``(y, v_1, ..., v_k)`` (``n = m (k + 1)``, ``v_j`` the ``m``
  entries after ``y`` and the ``j - 1`` vectors before it). At each recorded
  period boundary, right after its sample is written (so the sample holds
  the vectors as integrated over the period), the ``v_j`` are replaced by
  the ``Q`` of their QR factorisation with ``R``'s diagonal positive
  (modified Gram-Schmidt, run twice: orthonormal to rounding even for
  nearly parallel vectors), ``f`` is evaluated afresh there and the step
  sequence goes on. The caller reads the growth over each period from the
  samples (``|R_jj|`` of the sampled vectors): the Lyapunov exponents' loop
  with no Python in it.
* **Failures.** The loop stops, leaving ``stats[S_T_FAIL]`` at the time
  reached, with status 2 (blow-up) when an accepted state is non-finite or
  exceeds ``blowup`` in magnitude, 3 when the step falls below ``hmin``, 4
  past ``max_steps``, or whatever nonzero code ``monitor`` returns.
  Samples not reached are left untouched (callers fill them with NaN).

``cfg`` and ``stats`` are float64 vectors with the layouts ``C_*`` and
``S_*`` of :mod:`.layout`; :func:`.solvers.config_vector` builds ``cfg`` from a solver object.
"""

from __future__ import annotations

import math

import numpy as np
from numba import types

from .._jit import jit
from ..system import (
    STATUS_BLOW_UP,
    STATUS_DONE,
    STATUS_MAX_STEPS,
    STATUS_OK,
    STATUS_STEP_UNDERFLOW,
    EventsType,
    JacType,
    MonitorType,
    RhsType,
)
from .control import log2_approx, pi_factor
from .dense import hermite
from .events import evaluate_events, hermite_extremes, locate_zero
from .dop853 import N_DENSE_COEF as DOP853_DENSE_COEF
from .dop853 import N_STAGES_DENSE as DOP853_STAGES_DENSE
from .layout import (
    C_ATOL,
    C_BETA,
    C_BLOWUP,
    C_EXPLICIT,
    C_EXTREMES,
    C_FD_JAC,
    C_H0,
    C_HMAX,
    C_HMIN,
    C_LOCATE,
    C_MAX_STEPS,
    C_METHOD,
    C_N_EVENTS,
    C_N_PERIODS,
    C_N_TRANSIENT,
    C_ORTHO,
    C_PERIOD,
    C_RK4_STEPS,
    C_RTOL,
    C_SAMPLES_PER_PERIOD,
    C_SECOND_ORDER,
    C_SETTLE_MIN,
    C_SETTLE_ORDER,
    C_SETTLE_TOL,
    C_T0,
    METHOD_AUTO,
    METHOD_DOP853,
    METHOD_DOPRI5,
    METHOD_RK4,
    METHOD_RODAS,
    N_STATS,
    S_ACCEPTED,
    S_CROSSINGS,
    S_EVENTS,
    S_JAC,
    S_REJECTED,
    S_RHS,
    S_SETTLED_ORDER,
    S_STIFF_STEPS,
    S_SWITCHES,
    S_T_END,
    S_T_FAIL,
    S_TRANSIENT,
)
from .linalg import spectral_radius
from .output import E_DIRECTION, E_MAX_POINTS, E_STOP
from .settle import history_length, settled_period_n
from .steps import (
    DENSE_PREPARE_EVALS,
    EVALS_PER_STEP,
    ORDER,
    PI_BETA,
    PI_C,
    Work,
    attempt,
    dense_at,
    explicit_stiffness,
    jacobian_at,
    needs_jacobian,
    prepare_dense,
)

# Stiffness switching (METHOD_AUTO). Both directions use the power-iteration
# estimate rho of the Jacobian's spectral radius, taken every
# STIFF_CHECK_EVERY accepted steps, never on a step shortened to land on a
# sample or an event (its size says nothing about the method's step). The
# explicit method (stable up to h |lambda| ~ 3.3 for DOPRI5, ~ 6.1 for DOP853
# on the negative real axis) hands over to RODAS once h * rho > STIFF_LIMIT
# (three quarters of that bound), checked only where Hairer's free stage
# estimate of h |lambda| exceeds SUSPECT_LIMIT; RODAS hands back once
# h * rho < NONSTIFF_LIMIT, where the explicit method's stable step, at its
# cost per step, is as cheap as the RODAS step (RODAS_COST: a RODAS step
# in steps of the explicit method). A switch needs a streak of positive
# checks (each counts STIFF_CHECK_EVERY steps, a negative one restarts it) of
# SWITCH_COUNT << level steps, one level per direction (hysteresis): a phase
# left within BACKOFF_SHORT times the streak that ended it, at a pace (time
# advanced per unit of work, RODAS steps weighted by RODAS_COST) no better than
# the phase before it, undoes the switch that began it without gain, so that
# switch's level rises by one (up to BACKOFF_MAX, per direction); each
# BACKOFF_RELAX times its streak of steps that a phase lasts lowers the level
# of the switch that began it by one. Being stuck on the explicit method in a
# stiff stretch costs far more than staying on RODAS in a non-stiff one, hence
# the lower cap towards RODAS.
# Constants per explicit method: (DOPRI5, DOP853).
STIFF_LIMIT = (2.5, 4.6)
NONSTIFF_LIMIT = (6.0, 7.5)
SUSPECT_LIMIT = (2.0, 3.7)
SWITCH_COUNT = 16
RODAS_COST = (2.2, 1.2)  # cost of a RODAS step in steps of the explicit method
STIFF_CHECK_EVERY = 4
BACKOFF_SHORT = 2
BACKOFF_RELAX = 32
BACKOFF_MAX_TO_RODAS = 3  # streak to switch to RODAS: at most 16 << 3 = 128 steps
BACKOFF_MAX_TO_EXPLICIT = 6  # streak to hand back: at most 16 << 6 = 1024 steps
BACKOFF_START_TO_RODAS = 1  # a run's start (a transient from any state) must show stiffness for 32 steps
FAC_MAX = 5.0
LOG2_ERR_FLOOR = math.log2(1e-4)  # the previous error enters the PI controller as at least 1e-4



_vec = types.float64[::1]
_mat = types.float64[:, ::1]
RUN_SIG = types.int64(RhsType, JacType, EventsType, MonitorType, _vec, _vec, _vec, _mat, _mat, _mat, _mat, _vec, _vec, _vec, _mat, _mat)


@jit
def _initial_step(rhs, p, t, y, f0, order, rtol, atol, ytmp, ftmp, hmax):
    """Hairer & Wanner's starting step (II.4, algorithm of DOPRI5)."""
    n = y.shape[0]
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, hmax)
    for i in range(n):
        ytmp[i] = y[i] + h0 * f0[i]
    rhs(t + h0, ytmp, p, ftmp)
    d2 = 0.0
    for i in range(n):
        sc = atol + rtol * abs(y[i])
        d2 += ((ftmp[i] - f0[i]) / sc) ** 2
    d2 = math.sqrt(d2 / n) / h0
    big = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if big <= 1e-15 else (0.01 / big) ** (1.0 / (order + 1))
    return min(100.0 * h0, h1, hmax)


# Rows of the work array `vecs` of :func:`run`.
V_Y, V_Y1, V_F0, V_F1, V_YTMP, V_K1, V_K2, V_K3, V_K4, V_K5, V_K6, V_CROSS = range(12)
N_VECS = 12


@jit(inline="always")
def _record_crossing(k, t, y, direction, table, n_rec, crossings, n_cross, t_first, ev_tol):
    """Append the crossing of event ``k`` at ``(t, y)`` if the table records it; returns ``(n_cross, stop)``."""
    wanted = table[k, E_MAX_POINTS]
    if n_rec[k] >= wanted:
        return n_cross, False
    d = table[k, E_DIRECTION]
    if (d != 0.0 and d != direction) or t - t_first <= ev_tol:
        return n_cross, False
    crossings[n_cross, 0] = k
    crossings[n_cross, 1] = t
    for i in range(y.shape[0]):
        crossings[n_cross, 2 + i] = y[i]
    n_rec[k] += 1
    return n_cross + 1, n_rec[k] >= wanted and table[k, E_STOP] != 0.0


@jit(inline="always")
def _orthonormalise(y: np.ndarray, m: int, k: int) -> None:
    """Replace the ``k`` vectors after the first ``m`` entries of ``y`` by their QR factor ``Q`` (R's diagonal > 0).

    Modified Gram-Schmidt twice ("twice is enough"): one pass leaves vectors
    whose growths differ by ``e^40`` over a period far from orthogonal. A
    zero or non-finite vector is left as it is (the caller sees its norm in
    the sample and stops).
    """
    for j in range(k):
        bj = m * (j + 1)
        for _ in range(2):
            for i in range(j):
                bi = m * (i + 1)
                r = 0.0
                for a in range(m):
                    r += y[bi + a] * y[bj + a]
                for a in range(m):
                    y[bj + a] -= r * y[bi + a]
        s = 0.0
        for a in range(m):
            s += y[bj + a] * y[bj + a]
        if s > 0.0 and math.isfinite(s):
            inv = 1.0 / math.sqrt(s)
            for a in range(m):
                y[bj + a] *= inv


@jit
def _loop(rhs, jac, events, monitor, p, cfg, planes, table, samples, dense, acc, stats, y_final, crossings, extremes,
          vecs, w, hist, g0, g1, gbuf, thetas, n_rec):
    """The loop of :func:`run` on the work arrays ``run`` allocated.

    The step functions (``inline="always"``, dispatched by :mod:`.steps`)
    are compiled into it: each takes a dozen arrays, and a call that passes
    them costs a noticeable share of a DOPRI5 step.
    """
    n = vecs.shape[1]
    method = int(cfg[C_METHOD])
    rtol = cfg[C_RTOL]
    atol = cfg[C_ATOL]
    t0 = cfg[C_T0]
    period = cfg[C_PERIOD]
    n_trans = int(cfg[C_N_TRANSIENT])
    n_per = int(cfg[C_N_PERIODS])
    n_dense_pp = int(cfg[C_SAMPLES_PER_PERIOD])
    hmax = cfg[C_HMAX]
    hmin = cfg[C_HMIN]
    max_steps = int(cfg[C_MAX_STEPS])
    n_sys = int(cfg[C_N_EVENTS])
    n_events = table.shape[0]
    locate = cfg[C_LOCATE] != 0.0 and method != METHOD_RK4 and n_events > 0
    recorded = False
    for k in range(n_events):
        recorded |= table[k, E_MAX_POINTS] > 0.0
    watch = locate or recorded  # events are evaluated: located, or (without location) only where recorded
    keep_extremes = cfg[C_EXTREMES] != 0.0
    n_ortho = int(cfg[C_ORTHO])
    m_ortho = n // (n_ortho + 1)
    blowup = cfg[C_BLOWUP]
    k_end = n_trans + n_per
    dt_dense = period / n_dense_pp if n_dense_pp > 0 else 0.0
    n_dense = n_per * n_dense_pp
    t_rec = t0 + n_trans * period
    ev_tol = 1e-9 * period
    settle_tol = cfg[C_SETTLE_TOL]
    settle_max_period_n = int(cfg[C_SETTLE_ORDER])
    settle_min = int(cfg[C_SETTLE_MIN])
    settling = settle_tol > 0.0 and n_trans > 0
    period_n_found = 0

    y = vecs[V_Y]
    y1 = vecs[V_Y1]
    f0 = vecs[V_F0]
    f1 = vecs[V_F1]
    ycross = vecs[V_CROSS]
    second_order = cfg[C_SECOND_ORDER] != 0.0
    fd_jac = cfg[C_FD_JAC] != 0.0
    for i in range(N_STATS):
        stats[i] = 0.0
    for i in range(n):
        extremes[0, i] = math.inf
        extremes[1, i] = -math.inf

    t = t0
    rhs(t, y, p, f0)
    n_rhs = 1
    n_jac = 0
    n_cross = 0
    stiff = method == METHOD_RODAS  # AUTO starts explicit
    n_switch = 0
    n_stiff_steps = 0
    streak = 0
    level_rodas = BACKOFF_START_TO_RODAS  # hysteresis levels of the switches to RODAS and back
    level_explicit = 0
    need = SWITCH_COUNT << level_rodas  # streak that ends the current phase
    since_switch = 0
    since_relax = 0
    t_phase = t0  # start of the current phase
    trials_phase = 0  # trial steps before it
    pace_before = 0.0  # time advanced per unit cost in the phase before the current one
    if method == METHOD_AUTO:
        explicit_kind = METHOD_DOP853 if cfg[C_EXPLICIT] != 0.0 else METHOD_DOPRI5
    else:
        explicit_kind = method
    ex = 1 if explicit_kind == METHOD_DOP853 else 0  # index of the switching constants
    kind = METHOD_RODAS if stiff else explicit_kind  # the method taking the next step
    evals = EVALS_PER_STEP[kind]  # its traits, looked up when it changes
    implicit = needs_jacobian(kind)
    beta_explicit = cfg[C_BETA] if cfg[C_BETA] >= 0.0 else PI_BETA[explicit_kind]
    beta_rodas = cfg[C_BETA] if cfg[C_BETA] >= 0.0 else PI_BETA[METHOD_RODAS]
    beta = beta_rodas if stiff else beta_explicit
    pi_c = PI_C[kind]
    if method == METHOD_RK4:
        h = period / cfg[C_RK4_STEPS]
    elif cfg[C_H0] > 0.0:
        h = min(cfg[C_H0], hmax)
    else:
        h = _initial_step(rhs, p, t, y, f0, ORDER[kind], rtol, atol, w.ytmp, w.k1, hmax)
        n_rhs += 1
    expo = 1.0 / (ORDER[kind] + 1)
    log2_err_old = LOG2_ERR_FLOOR  # log2 of the previous accepted error norm, for the PI controller

    if watch:
        evaluate_events(events, n_sys, planes, t, y, p, g0)
    k_next = 1  # index of the next period boundary to land on
    j_dense = 1  # index of the next dense sample
    recording = n_trans == 0
    n_acc = 0
    n_rej = 0
    n_ev = 0
    jac_fresh = False  # J, dfdt belong to the current (t, y)
    on_surface = False  # the current (t, y) was placed on an event's zero
    jac_nudge = 1e-7 * period / (2.0 * math.pi)
    h_event = 0.0  # > 0: the next trial must end on a located zero
    last_rejected = False
    status = STATUS_OK

    while True:
        if n_acc + n_rej >= max_steps:
            status = STATUS_MAX_STEPS
            break
        t_target = t0 + k_next * period
        if h_event > 0.0:
            h_try = h_event
            hit = False
        else:
            h_try = h
            hit = t + h_try >= t_target - 1e-12 * period
            if hit:
                h_try = t_target - t
        if implicit and not jac_fresh:
            if on_surface:
                # The step starts on a kink of f: take the one-sided
                # Jacobian of the side the flow enters (a hair along f0),
                # or RODAS, which needs the exact J, drops to order ~2.
                for i in range(n):
                    y1[i] = y[i] + jac_nudge * f0[i]
                n_rhs += jacobian_at(rhs, jac, p, t + jac_nudge, y1, f1, w, fd_jac)
            else:
                n_rhs += jacobian_at(rhs, jac, p, t, y, f1, w, fd_jac)
            n_jac += 1
            jac_fresh = True
        err2 = attempt(kind, rhs, p, t, y, f0, h_try, y1, f1, w, second_order, rtol, atol)
        n_rhs += evals

        if not math.isfinite(err2):
            n_rej += 1
            h_event = 0.0
            h = 0.25 * h_try
            last_rejected = True
            if method == METHOD_RK4 or h < hmin:
                status = STATUS_BLOW_UP if method == METHOD_RK4 else STATUS_STEP_UNDERFLOW
                break
            continue

        if err2 > 1.0:
            n_rej += 1
            h_event = 0.0
            h = h_try * max(0.2, 0.9 * err2 ** (-0.5 * expo))
            last_rejected = True
            if h < hmin:
                status = STATUS_STEP_UNDERFLOW
                break
            continue

        t_new = t_target if hit else t + h_try
        ends_on_surface = h_event > 0.0
        # Zeros of this step. An interior one is retaken (the earliest); one within the event tolerance of
        # either end is accepted. A retaken step is checked again: one retake puts its end on the zero only
        # to the interpolant's error, and the next, on an interval ending next to the zero, converges.
        k_first = -1
        theta_first = 2.0
        any_end = False
        any_record = False
        if watch:
            evaluate_events(events, n_sys, planes, t_new, y1, p, g1)
            for k in range(n_events):
                thetas[k] = -1.0
                recorded_k = table[k, E_MAX_POINTS] > 0.0
                # A sign change, or a zero reached exactly at the end (the next step, starting at 0, sees none).
                changed = g0[k] != 0.0 and (g1[k] == 0.0 or (g0[k] > 0.0) != (g1[k] > 0.0))
                if changed and (locate or recorded_k):
                    if g1[k] == 0.0:
                        theta = 1.0
                    else:
                        theta = locate_zero(events, n_sys, planes, k, p, t, h_try, y, f0, y1, f1, g0[k], g1[k], w.k1, gbuf)
                    thetas[k] = theta
                    any_record |= recorded_k
                    at_start = theta * h_try <= ev_tol
                    at_end = (1.0 - theta) * h_try <= ev_tol
                    any_end |= at_end and not at_start
                    if not (at_start or at_end) and theta < theta_first:
                        theta_first = theta
                        k_first = k
            if locate and k_first >= 0:
                n_rej += 1
                n_ev += 1
                h_event = theta_first * h_try
                continue
            if h_event == 0.0:
                ends_on_surface = any_end

        # ---- accept ----
        if n_dense > 0 and recording:
            prepared = False  # the continuous extension of this step
            while j_dense <= n_dense:
                td = t_rec + j_dense * dt_dense
                if td > t_new + 1e-12 * period:
                    break
                if not prepared:
                    prepare_dense(kind, rhs, p, t, h_try, y, f0, y1, f1, w)
                    n_rhs += DENSE_PREPARE_EVALS[kind]
                    prepared = True
                dense_at(kind, min(max((td - t) / h_try, 0.0), 1.0), h_try, y, f0, y1, f1, w, dense[j_dense - 1])
                j_dense += 1
        code = monitor(t, t_new - t, y, y1, p, acc, recording)
        # False for a NaN too (max() would skip it): RK4 has no error test to reject one.
        inside = True
        for i in range(n):
            inside &= abs(y1[i]) <= blowup
        done = False
        if recording and code == 0 and inside:
            if keep_extremes:
                hermite_extremes(h_try, y, f0, y1, f1, extremes[0], extremes[1])
            if any_record:
                # Each sign change belongs to one accepted step; its crossing is the interpolant at the zero
                # (the step's end or start when located, to within the event tolerance).
                for k in range(n_events):
                    theta = thetas[k]
                    if theta >= 0.0 and table[k, E_MAX_POINTS] > 0.0:
                        hermite(theta, h_try, y, f0, y1, f1, ycross)
                        n_cross, stop = _record_crossing(k, t + theta * h_try, ycross, 1.0 if g0[k] < 0.0 else -1.0, table,
                                                         n_rec, crossings, n_cross, t0, ev_tol)
                        done |= stop
        t = t_new
        # The new state becomes the current one by swapping buffers, not copying.
        y, y1 = y1, y
        f0, f1 = f1, f0
        g0, g1 = g1, g0
        n_acc += 1
        jac_fresh = False
        on_surface = ends_on_surface
        if code != 0:
            status = code
            break
        if not inside:
            status = STATUS_BLOW_UP
            break
        if done:
            status = STATUS_DONE
            break

        if method == METHOD_AUTO:
            since_switch += 1
            since_relax += 1
            if since_relax >= BACKOFF_RELAX * need:
                # A long phase: the switch that began it was right.
                if stiff:
                    level_rodas = max(level_rodas - 1, 0)
                else:
                    level_explicit = max(level_explicit - 1, 0)
                since_relax = 0
            check = n_acc % STIFF_CHECK_EVERY == 0 and not hit and h_event == 0.0
            if stiff:
                n_stiff_steps += 1
                if check:
                    if h_try * spectral_radius(w.J, w.k1, w.k2) < NONSTIFF_LIMIT[ex]:
                        streak += STIFF_CHECK_EVERY
                    else:
                        streak = 0
            elif check and explicit_stiffness(kind, h_try, y, f0, w) > SUSPECT_LIMIT[ex]:
                # Near its stability bound the explicit method is stability-
                # limited. Hairer's free estimate from the last two stages at
                # t + h flags the suspects, the Jacobian decides.
                n_rhs += jacobian_at(rhs, jac, p, t, y, w.k6, w, fd_jac)
                n_jac += 1
                if h_try * spectral_radius(w.J, w.k1, w.k2) > STIFF_LIMIT[ex]:
                    streak += STIFF_CHECK_EVERY
                else:
                    streak = 0
            if streak >= need:
                # Pace: time advanced per explicit-step equivalent of work, trials included.
                trials = n_acc + n_rej
                pace = (t - t_phase) / ((trials - trials_phase) * (RODAS_COST[ex] if stiff else 1.0))
                paid = pace > pace_before
                pace_before = pace
                t_phase = t
                trials_phase = trials
                if since_switch < BACKOFF_SHORT * need and not paid:
                    # Undone soon, and no faster than before: the switch that began this phase was a mistake.
                    if stiff:
                        level_rodas = min(level_rodas + 1, BACKOFF_MAX_TO_RODAS)
                    else:
                        level_explicit = min(level_explicit + 1, BACKOFF_MAX_TO_EXPLICIT)
                need = SWITCH_COUNT << (level_rodas if stiff else level_explicit)  # ends the next phase
                since_switch = 0
                since_relax = 0
                stiff = not stiff
                streak = 0
                n_switch += 1
                kind = METHOD_RODAS if stiff else explicit_kind
                evals = EVALS_PER_STEP[kind]
                implicit = needs_jacobian(kind)
                expo = 1.0 / (ORDER[kind] + 1)
                beta = beta_rodas if stiff else beta_explicit
                pi_c = PI_C[kind]
                # Switching to RODAS follows a check that just took J at (t, y).
                jac_fresh = stiff and not on_surface

        if h_event > 0.0:
            h_event = 0.0  # the step size before the event stays the basis
        elif method != METHOD_RK4:
            # PI control (Hairer's DOPRI5: exponents 1/(q+1) - 0.75 beta and beta).
            log2_err = 0.5 * log2_approx(max(err2, 1e-20))
            grow = pi_factor(log2_err, log2_err_old, expo - pi_c * beta, beta)
            grow = min(FAC_MAX, max(0.2, grow))
            if last_rejected:
                grow = min(1.0, grow)
            h_new = h_try * grow
            # A step shortened to land on a sample says nothing against the old size.
            h = max(h_new, h) if hit and h_try < h else h_new
            h = min(h, hmax)
            log2_err_old = max(log2_err, LOG2_ERR_FLOOR)
        last_rejected = False

        if hit:
            if k_next > n_trans:
                for i in range(n):
                    samples[k_next - n_trans - 1, i] = y[i]
                if n_ortho > 0:
                    _orthonormalise(y, m_ortho, n_ortho)
                    rhs(t, y, p, f0)  # the slope of the new vectors (the state's part is unchanged)
                    n_rhs += 1
                    if watch:
                        evaluate_events(events, n_sys, planes, t, y, p, g0)
            elif settling:
                row = (k_next - 1) % hist.shape[0]
                for i in range(n):
                    hist[row, i] = y[i]
                if settle_min <= k_next < n_trans:
                    period_n_found = settled_period_n(hist, k_next, settle_max_period_n, settle_tol)
                    if period_n_found > 0:
                        n_trans = k_next
                        k_end = n_trans + n_per
                        t_rec = t0 + n_trans * period
                        settling = False
            if k_next == n_trans:
                recording = True
            k_next += 1
            if k_next > k_end:
                break

    for i in range(n):
        y_final[i] = y[i]
    stats[S_ACCEPTED] = n_acc
    stats[S_REJECTED] = n_rej
    stats[S_RHS] = n_rhs
    stats[S_JAC] = n_jac
    stats[S_EVENTS] = n_ev
    stats[S_SWITCHES] = n_switch
    stats[S_STIFF_STEPS] = n_stiff_steps if method == METHOD_AUTO else (n_acc if stiff else 0)
    stats[S_T_END] = t
    stats[S_TRANSIENT] = n_trans
    stats[S_SETTLED_ORDER] = period_n_found
    stats[S_CROSSINGS] = n_cross
    stats[S_T_FAIL] = t if status != STATUS_OK else math.nan
    return status


@jit(RUN_SIG, allocates=True)
def run(rhs, jac, events, monitor, y0, p, cfg, planes, table, samples, dense, acc, stats, y_final, crossings, extremes):
    """Integrate one trajectory (see module docstring); returns a status code.

    Allocates the work arrays and hands them to :func:`_loop`, which is
    compiled without reference counting and has the step functions inlined.
    ``planes`` (rows ``normal, offset``) and ``table`` (one row per event,
    columns :data:`.output.E_DIRECTION` ...) come from
    :meth:`.output.Output.event_tables`; ``crossings`` has a row
    ``(k, t, y)`` per crossing the table may record; ``extremes`` is 2 x n.
    """
    n = y0.shape[0]
    settling = cfg[C_SETTLE_TOL] > 0.0 and int(cfg[C_N_TRANSIENT]) > 0
    hist = np.empty((history_length(int(cfg[C_SETTLE_ORDER])) if settling else 1, n))
    vecs = np.zeros((N_VECS, n))
    for i in range(n):
        vecs[V_Y, i] = y0[i]
    n_lu = n // 2 if cfg[C_SECOND_ORDER] != 0.0 else n
    method = int(cfg[C_METHOD])
    explicit853 = method == METHOD_DOP853 or (method == METHOD_AUTO and cfg[C_EXPLICIT] != 0.0)
    w = Work(
        vecs[V_K1], vecs[V_K2], vecs[V_K3], vecs[V_K4], vecs[V_K5], vecs[V_K6], vecs[V_YTMP],
        np.zeros((DOP853_STAGES_DENSE if explicit853 else 1, n)),
        np.zeros((DOP853_DENSE_COEF if explicit853 and dense.shape[0] > 0 else 1, n)),
        np.zeros((n, n)), np.zeros(n), np.zeros((n_lu, n_lu)), np.zeros(n_lu, dtype=np.int64), np.empty(n_lu),
    )
    m = max(table.shape[0], 1)
    return _loop(
        rhs, jac, events, monitor, p, cfg, planes, table, samples, dense, acc, stats, y_final, crossings, extremes,
        vecs, w, hist, np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(m, dtype=np.int64),
    )
