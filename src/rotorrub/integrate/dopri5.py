"""Dormand-Prince 5(4) step (explicit, FSAL), coefficients of Hairer's DOPRI5.

Error estimate of order 4 (step-size exponent 1/5); ``f1`` at the step end is
the seventh stage and starts the next step, so an accepted step costs six
right-hand-side evaluations.
"""

from __future__ import annotations

import math

from .._jit import jit
from .norms import error_norm

ORDER_EMBEDDED = 4

C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
A71, A73, A74, A75, A76 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
E1, E3, E4, E5, E6, E7 = 71 / 57600, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40


@jit(inline="always")
def dopri5_step(rhs, p, t, y, f0, h, k2, k3, k4, k5, k6, ytmp, y1, f1, rtol, atol):
    """One trial step from ``(t, y)``; writes ``y1``, ``f1``; returns the error norm.

    On return ``ytmp`` and ``k6`` hold the sixth stage (state and slope) for
    :func:`stiffness_ratio`."""
    n = y.shape[0]
    for i in range(n):
        ytmp[i] = y[i] + h * A21 * f0[i]
    rhs(t + C2 * h, ytmp, p, k2)
    for i in range(n):
        ytmp[i] = y[i] + h * (A31 * f0[i] + A32 * k2[i])
    rhs(t + C3 * h, ytmp, p, k3)
    for i in range(n):
        ytmp[i] = y[i] + h * (A41 * f0[i] + A42 * k2[i] + A43 * k3[i])
    rhs(t + C4 * h, ytmp, p, k4)
    for i in range(n):
        ytmp[i] = y[i] + h * (A51 * f0[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
    rhs(t + C5 * h, ytmp, p, k5)
    for i in range(n):
        ytmp[i] = y[i] + h * (A61 * f0[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
    rhs(t + h, ytmp, p, k6)
    for i in range(n):
        y1[i] = y[i] + h * (A71 * f0[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i])
    rhs(t + h, y1, p, f1)
    # k2 (not needed by the last stages) takes the error estimate, so that
    # ytmp keeps the sixth stage's state for stiffness detection.
    for i in range(n):
        k2[i] = h * (E1 * f0[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * f1[i])
    return error_norm(k2, y, y1, rtol, atol)


@jit(inline="always")
def stiffness_ratio(h, y1, ytmp, f1, k6):
    """Hairer's estimate of ``h * |lambda|`` from the last two stages (both at t + h).

    Values near or above 3.3 mean the step is limited by stability, not accuracy.
    """
    num = 0.0
    den = 0.0
    for i in range(y1.shape[0]):
        num += (f1[i] - k6[i]) ** 2
        den += (y1[i] - ytmp[i]) ** 2
    return h * math.sqrt(num / den) if den > 0.0 else 0.0
