"""The common step interface of the methods: one place that knows them all.

The loop (:mod:`.driver`) asks for three things of the method acting now
(``kind``, a method code of :mod:`.layout`; AUTO hands each step to DOP853 or
DOPRI5, or to RODAS):

* :func:`attempt` one trial step from ``(t, y, f0)`` of size ``h``: writes
  the end state ``y1`` and its slope ``f1`` and returns the error's mean
  square (0 for RK4, which has no estimate; non-finite for a failed trial);
* :func:`prepare_dense` and :func:`dense_at` the step's continuous extension;
* the method's traits, in tables indexed by the method code: right-hand
  sides per step (:data:`EVALS_PER_STEP`), order of the error estimate
  (:data:`.layout.EMBEDDED_ORDER`), PI controller constants.

Everything here is ``inline="always"`` and compiled into the loop, so the
dispatch costs a branch, not a call. Adding a method means its own module
(step and dense output), its row in these tables and branch below, and its
solver object and code in :mod:`.solvers` / :mod:`.layout`; the loop does not
change.
"""

from __future__ import annotations

from collections import namedtuple

from .._jit import jit
from .dense import hermite
from .dop853 import N_STAGES as DOP853_STAGES
from .dop853 import dop853_dense_eval, dop853_dense_prepare, dop853_step
from .dopri5 import dopri5_dense, dopri5_step, stiffness_ratio
from .fdjac import fd_jacobian
from .layout import EMBEDDED_ORDER, METHOD_DOP853, METHOD_DOPRI5, METHOD_RODAS
from .rk4 import rk4_step
from .rodas import rodas_step

# Method traits, indexed by the method code (DOPRI5 0, RODAS 1, RK4 2, AUTO 3 never acts itself, DOP853 4).
EVALS_PER_STEP = (6, 6, 4, 0, DOP853_STAGES)
DENSE_PREPARE_EVALS = (0, 0, 0, 0, 3)  # evaluations to ready a step's dense output (DOP853's extra stages)
ORDER = (EMBEDDED_ORDER[METHOD_DOPRI5], EMBEDDED_ORDER[METHOD_RODAS], 0, 0, EMBEDDED_ORDER[METHOD_DOP853])  # RK4: no estimate
# PI step-size control, err**-(1/(q+1) - c beta) * err_prev**beta: Hairer's DOPRI5
# (beta 0.04, c 0.75, also used for RODAS) and DOP853 conventions (c 0.2). For
# DOP853 Hairer's code defaults to beta = 0 (plain I control, like scipy's) and
# recommends up to 0.1 where that is unstable; on this rotor 0 rejects several
# times more trial steps than 0.08 (benchmarks/integrate.py prints both shares).
PI_BETA = (0.04, 0.04, 0.0, 0.0, 0.08)
PI_C = (0.75, 0.75, 0.0, 0.0, 0.2)

# The work arrays a step may use, made once per run (:func:`.driver.run`).
# ``k1 .. k6``, ``ytmp``: stage vectors; ``stages``: DOP853's 16 x n stages;
# ``dense_coef``: DOP853's extension coefficients; ``J``, ``dfdt``: the
# Jacobian and df/dt at the step's start; ``lu``, ``piv``, ``lin``: RODAS's
# factorisation and its scratch.
Work = namedtuple("Work", ["k1", "k2", "k3", "k4", "k5", "k6", "ytmp", "stages", "dense_coef", "J", "dfdt", "lu", "piv", "lin"])


@jit(inline="always")
def attempt(kind, rhs, p, t, y, f0, h, y1, f1, w, second_order, rtol, atol):
    """One trial step of method ``kind``; see the module docstring. RODAS needs ``w.J``, ``w.dfdt`` at ``(t, y)``."""
    if kind == METHOD_RODAS:
        return rodas_step(rhs, p, t, y, f0, h, w.J, w.dfdt, w.lu, w.piv, second_order, w.lin,
                          w.k1, w.k2, w.k3, w.k4, w.k5, w.k6, w.ytmp, y1, f1, rtol, atol)
    if kind == METHOD_DOP853:
        return dop853_step(rhs, p, t, y, f0, h, w.stages, w.ytmp, y1, f1, rtol, atol)
    if kind == METHOD_DOPRI5:
        return dopri5_step(rhs, p, t, y, f0, h, w.k2, w.k3, w.k4, w.k5, w.k6, w.ytmp, y1, f1, rtol, atol)
    rk4_step(rhs, p, t, y, f0, h, w.k2, w.k3, w.k4, w.ytmp, y1, f1)
    return 0.0


@jit(inline="always")
def needs_jacobian(kind):
    return kind == METHOD_RODAS


@jit(inline="always")
def jacobian_at(rhs, jac, p, t, y, f_scratch, w, fd):
    """``w.J``, ``w.dfdt`` at ``(t, y)``: the system's Jacobian, or forward differences (``fd``); returns the rhs evaluations spent."""
    if fd:
        return fd_jacobian(rhs, p, t, y, w.J, w.dfdt, f_scratch, w.ytmp, w.k1)
    jac(t, y, p, w.J, w.dfdt)
    return 0


@jit(inline="always")
def prepare_dense(kind, rhs, p, t, h, y, f0, y1, f1, w):
    """Ready the continuous extension of the step just accepted (DOP853's three extra stages; nothing for the others)."""
    if kind == METHOD_DOP853:
        dop853_dense_prepare(rhs, p, t, h, y, f0, y1, f1, w.stages, w.k1, w.dense_coef)


@jit(inline="always")
def dense_at(kind, theta, h, y, f0, y1, f1, w, out):
    """The step's continuous extension at ``t + theta h`` into ``out``: DOP853 order 7, DOPRI5 order 4, else cubic Hermite."""
    if kind == METHOD_DOP853:
        dop853_dense_eval(theta, y, w.dense_coef, out)
    elif kind == METHOD_DOPRI5:
        dopri5_dense(theta, h, y, f0, w.k3, w.k4, w.k5, w.k6, y1, f1, out)
    else:
        hermite(theta, h, y, f0, y1, f1, out)


@jit(inline="always")
def explicit_stiffness(kind, h, y1, f1, w):
    """Hairer's free estimate of ``h |lambda|`` from the last two stages of the explicit step just taken (both at t + h)."""
    if kind == METHOD_DOP853:
        return stiffness_ratio(h, y1, w.ytmp, f1, w.stages[DOP853_STAGES - 1])
    return stiffness_ratio(h, y1, w.ytmp, f1, w.k6)


__all__ = ["DENSE_PREPARE_EVALS", "EVALS_PER_STEP", "ORDER", "PI_BETA", "PI_C", "Work", "attempt", "dense_at",
           "explicit_stiffness", "jacobian_at", "needs_jacobian", "prepare_dense"]
