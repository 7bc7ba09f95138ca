"""Finite-difference Jacobian, for systems given without an analytic one."""

from __future__ import annotations

import math

from .._jit import jit

SQRT_EPS = math.sqrt(2.220446049250313e-16)


@jit
def fd_jacobian(rhs, p, t, y, J, dfdt, f_y, ytmp, ftmp):
    """Forward differences: ``J[:, j] = (f(t, y + d e_j) - f(t, y)) / d``, ``d = sqrt(eps) max(|y_j|, 1)``.

    ``f_y`` is ``rhs(t, y)`` (written here); ``dfdt`` likewise in t. Costs
    ``n + 2`` evaluations of ``rhs``; the error is ``O(sqrt(eps))`` relative,
    which a Rosenbrock method tolerates as a (slightly) inexact Jacobian at
    the price of its order.
    """
    n = y.shape[0]
    rhs(t, y, p, f_y)
    for i in range(n):
        ytmp[i] = y[i]
    for j in range(n):
        d = SQRT_EPS * max(abs(y[j]), 1.0)
        ytmp[j] = y[j] + d
        rhs(t, ytmp, p, ftmp)
        for i in range(n):
            J[i, j] = (ftmp[i] - f_y[i]) / d
        ytmp[j] = y[j]
    dt = SQRT_EPS * max(abs(t), 1.0)
    rhs(t + dt, y, p, ftmp)
    for i in range(n):
        dfdt[i] = (ftmp[i] - f_y[i]) / dt
    return n + 2
