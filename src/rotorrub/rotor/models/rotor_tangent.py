"""Cached tangent-system kernels of the rotor (see :mod:`rotorrub.dynamics.tangent`).

State ``Y = (y, v_1, ..., v_k)``; the parameter vector is
:func:`rotorrub.dynamics.tangent.tangent_parameters`'s: the rotor's, then
``n^2 + n`` scratch entries (the Jacobian and dJ/dt of the current call),
then ``n`` (8 or 12). Module-level functions calling the rotor's kernels
directly, so numba caches them on disk like every other kernel. They
allocate nothing: the state part is a view of ``Y``, ``f`` is written
straight into ``out`` and the Jacobian into the scratch (an allocation per
call cost more than the products themselves).
"""

from __future__ import annotations

from ._jit import jit
from ...dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, block_diagonal, tangent_products
from .rotor import rotor_events, rotor_jac, rotor_monitor, rotor_rhs


@jit(inline="always")
def _scratch(p, n):
    """(J, dJ/dt) as views of the scratch entries before the last one."""
    end = p.shape[0] - 1
    start = end - n * n - n
    return p[start : start + n * n].reshape((n, n)), p[start + n * n : end]


@jit(RHS_SIG)
def rotor_tangent_rhs(t, Y, p, out):
    n = int(p[p.shape[0] - 1])
    k = Y.shape[0] // n - 1
    y = Y[:n]
    rotor_rhs(t, y, p, out[:n])
    J, dfdt = _scratch(p, n)
    rotor_jac(t, y, p, J, dfdt)
    tangent_products(J, Y, n, k, out)


@jit(JAC_SIG)
def rotor_tangent_jac(t, Y, p, JJ, dfdt_all):
    n = int(p[p.shape[0] - 1])
    k = Y.shape[0] // n - 1
    J, dfdt = _scratch(p, n)
    rotor_jac(t, Y[:n], p, J, dfdt)
    block_diagonal(J, dfdt, n, k, JJ, dfdt_all)


@jit(EVENTS_SIG)
def rotor_tangent_events(t, Y, p, g):
    rotor_events(t, Y[: int(p[p.shape[0] - 1])], p, g)


@jit(MONITOR_SIG)
def rotor_tangent_monitor(t, dt, Y_old, Y_new, p, acc, record):
    n = int(p[p.shape[0] - 1])
    return rotor_monitor(t, dt, Y_old[:n], Y_new[:n], p, acc, record)


KERNELS = (rotor_tangent_rhs, rotor_tangent_jac, rotor_tangent_events, rotor_tangent_monitor)
