"""Classical fourth-order Runge-Kutta step (fixed step: the method of the cited studies).

No error estimate: accuracy is the caller's business (a refinement study).
"""

from __future__ import annotations

from .._jit import jit


@jit(inline="always")
def rk4_step(rhs, p, t, y, f0, h, k2, k3, k4, ytmp, y1, f1):
    """One step from ``(t, y)`` with ``f0 = f(t, y)``; writes ``y1`` and ``f1 = f(t+h, y1)``."""
    n = y.shape[0]
    half = 0.5 * h
    for i in range(n):
        ytmp[i] = y[i] + half * f0[i]
    rhs(t + half, ytmp, p, k2)
    for i in range(n):
        ytmp[i] = y[i] + half * k2[i]
    rhs(t + half, ytmp, p, k3)
    for i in range(n):
        ytmp[i] = y[i] + h * k3[i]
    rhs(t + h, ytmp, p, k4)
    for i in range(n):
        y1[i] = y[i] + h / 6.0 * (f0[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    rhs(t + h, y1, p, f1)
