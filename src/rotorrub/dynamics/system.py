"""The compiled contract of a dynamical system, shared by models and integrators.

A system is four compiled functions over a state ``y`` (float64, C-contiguous)
and a parameter vector ``p`` (float64):

``rhs(t, y, p, out)``
    writes ``dy/dt`` into ``out``.
``jac(t, y, p, J, dfdt)``
    writes ``J[i, j] = d rhs_i / d y_j`` and ``dfdt[i] = d rhs_i / dt``;
    optional (``None``: the implicit method and the stiffness detection use
    forward differences of ``rhs``, see :mod:`rotorrub.dynamics.integrate.fdjac`).
``events(t, y, p, g)``
    writes the system's ``n_events`` switching functions into ``g``; a sign
    change of ``g[k]`` marks a kink of ``rhs`` (for the rotor: ``g[0]``, the
    disk-stator contact). Integrators end steps on their zeros, and add
    their own (section planes, :mod:`rotorrub.dynamics.integrate.output`) after them.
``jvp(t, y, p, v, out)``
    writes the Jacobian-vector product ``J v`` into ``out``; optional (the
    tangent equations then use ``jac``, or central differences without it).
``monitor(t, dt, y_old, y_new, p, acc, record) -> int``
    called after every accepted step; updates the accumulators ``acc`` when
    ``record`` is true and returns a status code (0 = carry on, see
    :data:`STATUS_NAMES`) so a model can stop a run that left its physical range.

The signatures are fixed first-class function types, so one compiled
integrator serves every system and is cached on disk (a Python-level
closure over the model would be recompiled in every process).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import types

from ._jit import jit

_vec = types.float64[::1]
_mat = types.float64[:, ::1]

RHS_SIG = types.void(types.float64, _vec, _vec, _vec)
JAC_SIG = types.void(types.float64, _vec, _vec, _mat, _vec)
EVENTS_SIG = types.void(types.float64, _vec, _vec, _vec)
JVP_SIG = types.void(types.float64, _vec, _vec, _vec, _vec)
MONITOR_SIG = types.int64(types.float64, types.float64, _vec, _vec, _vec, _vec, types.boolean)

RhsType = types.FunctionType(RHS_SIG)
JacType = types.FunctionType(JAC_SIG)
EventsType = types.FunctionType(EVENTS_SIG)
MonitorType = types.FunctionType(MONITOR_SIG)

STATUS_OK = 0
STATUS_PHYSICAL_LIMIT = 1  # the model left its physical range; the model names it (System.limit_status)
STATUS_BLOW_UP = 2
STATUS_STEP_UNDERFLOW = 3
STATUS_MAX_STEPS = 4
STATUS_DONE = 5  # a monitor asked to stop because it has what it needs (not a failure)
STATUS_NAMES = {
    STATUS_OK: "ok",
    STATUS_PHYSICAL_LIMIT: "physical-limit",
    STATUS_BLOW_UP: "blow-up",
    STATUS_STEP_UNDERFLOW: "step-underflow",
    STATUS_MAX_STEPS: "max-steps",
    STATUS_DONE: "done",
}
STATUS_CODES = {name: code for code, name in STATUS_NAMES.items()}


@jit(EVENTS_SIG)
def no_events(t, y, p, g):
    """Events of a system without kinks (``n_events = 0``: writes nothing)."""
    return


@jit(JAC_SIG)
def no_jacobian(t, y, p, J, dfdt):
    """Placeholder of a system without an analytic Jacobian (integrators then use finite differences)."""
    J[:, :] = math.nan
    dfdt[:] = math.nan


@jit(JVP_SIG)
def no_jvp(t, y, p, v, out):
    """Placeholder of a system without Jacobian-vector products (the tangent equations then use jac or differences)."""
    out[:] = math.nan


@jit(MONITOR_SIG)
def no_monitor(t, dt, y_old, y_new, p, acc, record):
    """Monitor that records nothing and never stops a run."""
    return 0


# Building blocks of tangent (variational) systems, Y = (y, v_1, ..., v_k):
# shared by the generic builder (rotorrub.dynamics.tangent) and the models'
# cached tangent kernels, so they sit in the contract both import.
@jit
def tangent_products(J, Y, n, k, out):
    """``out[n (j+1) + i] = sum_m J[i, m] Y[n (j+1) + m]`` for the k tangent vectors in Y."""
    for j in range(k):
        base = n * (j + 1)
        for i in range(n):
            s = 0.0
            for m in range(n):
                s += J[i, m] * Y[base + m]
            out[base + i] = s


@jit
def block_diagonal(J, dfdt, n, k, JJ, dfdt_all):
    """The tangent system's Jacobian without the second-derivative coupling: diag(J, ..., J)."""
    JJ[:, :] = 0.0
    dfdt_all[:] = 0.0
    for b in range(k + 1):
        for i in range(n):
            for m in range(n):
                JJ[b * n + i, b * n + m] = J[i, m]
    for i in range(n):
        dfdt_all[i] = dfdt[i]


@dataclass(frozen=True)
class System:
    """A compiled dynamical system ready for the integrators.

    ``p`` is the parameter vector handed to every compiled function;
    ``events`` writes ``n_events`` switching functions (module docstring);
    ``n_acc`` the length of the monitor's accumulator vector and
    ``acc_init`` its starting values (for maxima, use 0 or -inf).
    ``period`` is the natural sampling interval in the time units of ``rhs``
    (2 pi for a system forced at unit frequency). ``second_order`` declares
    the state as interleaved pairs ``(q_i, v_i)`` with ``dq_i/dt = v_i`` (or
    0 for a frozen coordinate) and nothing else in those rows; the implicit
    method then solves a system of half the size. ``limit_status`` is the
    name a run reports when the monitor returns
    :data:`STATUS_PHYSICAL_LIMIT` (the rotor: ``"bearing-failure"``).
    ``jvp`` (optional) gives exact Jacobian-vector products for the tangent
    equations. ``derivatives`` names how ``jac`` and the tangent products
    are formed (:func:`rotorrub.dynamics.tangent.system_from_function` sets
    it: ``"analytic"``, ``"complex-step"`` or ``"central-difference"``; empty
    for a system built directly, whose ``jac`` is analytic when given) and
    ``derivatives_note`` why (empty when there is nothing to say).
    """

    rhs: Any
    jac: Any | None
    p: np.ndarray
    state_names: tuple[str, ...]
    events: Any = no_events
    n_events: int = 0
    monitor: Any = no_monitor
    acc_init: tuple[float, ...] = ()
    period: float = 2.0 * math.pi
    name: str = "system"
    second_order: bool = False
    limit_status: str = "physical-limit"
    tangent: tuple | None = None  # cached (rhs, jac, events, monitor) of the tangent system, see analysis.tangent
    jvp: Any | None = None
    derivatives: str = ""
    derivatives_note: str = ""

    @property
    def n_states(self) -> int:
        return len(self.state_names)

    def status_name(self, code: int) -> str:
        """The name of a run's status code for this system (the physical limit by its model's name)."""
        if code == STATUS_PHYSICAL_LIMIT:
            return self.limit_status
        return STATUS_NAMES.get(int(code), f"code-{int(code)}")
