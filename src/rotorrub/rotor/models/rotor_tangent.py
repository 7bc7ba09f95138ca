"""Cached tangent-system kernels of the rotor (see :mod:`rotorrub.dynamics.tangent`).

State ``Y = (y, v_1, ..., v_k)``; the parameter vector is
:func:`rotorrub.dynamics.tangent.tangent_parameters`'s: the rotor's, then
``n^2 + n`` scratch entries (the Jacobian and dJ/dt of the current call,
used by the tangent system's own Jacobian), then ``n`` (8 or 12).
Module-level functions calling the rotor's kernels directly, so numba
caches them on disk like every other kernel. They allocate nothing: the
state part is a view of ``Y`` and ``f`` is written straight into ``out``.

The tangent products never form the Jacobian: ``J v`` is the rotor's rows
multiplied out (:func:`~.rotor.jvp_with`) with the film force's exact
directional derivative (forward mode, :mod:`.oil_film`). What all vectors
share (the rub force's 2x2 Jacobian, the film's primal intermediates) is
computed once per call. With ``k >= FILM_COLUMNS_FROM`` vectors the film's
four Jacobian columns (four directions) are cheaper than ``k`` directions,
so they are taken once and applied to each vector; both are exact.
"""

from __future__ import annotations

from ._jit import jit
from ...dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, block_diagonal
from .rotor import film_direction, jvp_with, rotor_events, rotor_jac, rotor_monitor, rotor_rhs, tangent_parts

FILM_COLUMNS_FROM = 4  # the film force has four inputs: its full Jacobian costs four directional derivatives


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
    parts = tangent_parts(y, p)
    film = parts[4]
    if k < FILM_COLUMNS_FROM:
        for j in range(1, k + 1):
            v = Y[j * n : (j + 1) * n]
            fj = film_direction(film, y, p, v[4], v[6], v[5], v[7])
            jvp_with(parts, fj, p, v, out[j * n : (j + 1) * n], n)
        return
    # film coordinates (x, y, xd, yd) are the states (4, 6, 5, 7)
    cx = film_direction(film, y, p, 1.0, 0.0, 0.0, 0.0)
    cy = film_direction(film, y, p, 0.0, 1.0, 0.0, 0.0)
    cxd = film_direction(film, y, p, 0.0, 0.0, 1.0, 0.0)
    cyd = film_direction(film, y, p, 0.0, 0.0, 0.0, 1.0)
    for j in range(1, k + 1):
        v = Y[j * n : (j + 1) * n]
        fx = cx[0] * v[4] + cy[0] * v[6] + cxd[0] * v[5] + cyd[0] * v[7]
        fy = cx[1] * v[4] + cy[1] * v[6] + cxd[1] * v[5] + cyd[1] * v[7]
        jvp_with(parts, (fx, fy), p, v, out[j * n : (j + 1) * n], n)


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
