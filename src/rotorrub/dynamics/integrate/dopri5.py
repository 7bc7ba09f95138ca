"""Dormand-Prince 5(4) step (explicit, FSAL), coefficients of Hairer's DOPRI5.

Error estimate of order 4 (step-size exponent 1/5); ``f1`` at the step end is
the seventh stage and starts the next step, so an accepted step costs six
right-hand-side evaluations.
"""

from __future__ import annotations

import math

from .._jit import jit
from .dense import hermite

C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
A71, A73, A74, A75, A76 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
E1, E3, E4, E5, E6, E7 = 71 / 57600, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40
# Dense output (Hairer's CONTD5): the weights of the stages in the quartic term.
D1, D3, D4, D5 = -12715105075 / 11282082432, 87487479700 / 32700410799, -10690763975 / 1880347072, 701980252875 / 199316789632
D6, D7 = -1453857185 / 822651844, 69997945 / 29380423


@jit(inline="always")
def dopri5_step(rhs, p, t, y, f0, h, k2, k3, k4, k5, k6, ytmp, y1, f1, rtol, atol):
    """One trial step from ``(t, y)``; writes ``y1``, ``f1``; returns the error's mean square (see :mod:`.norms`).

    On return ``ytmp`` and ``k6`` hold the sixth stage (state and slope) for
    :func:`stiffness_ratio`.

    Each stage state is written with the newest slope added last, so that
    only one multiply-add waits for the right-hand side just evaluated; and
    the reciprocal error scales are taken before the last evaluation, which
    they do not depend on. The stages are a chain of dependent evaluations:
    what is not on it runs in their shadow.
    """
    n = y.shape[0]
    a21 = h * A21
    a31, a32 = h * A31, h * A32
    a41, a42, a43 = h * A41, h * A42, h * A43
    a51, a52, a53, a54 = h * A51, h * A52, h * A53, h * A54
    a61, a62, a63, a64, a65 = h * A61, h * A62, h * A63, h * A64, h * A65
    a71, a73, a74, a75, a76 = h * A71, h * A73, h * A74, h * A75, h * A76
    e1, e3, e4, e5, e6, e7 = h * E1, h * E3, h * E4, h * E5, h * E6, h * E7
    for i in range(n):
        ytmp[i] = y[i] + a21 * f0[i]
    rhs(t + C2 * h, ytmp, p, k2)
    for i in range(n):
        ytmp[i] = (y[i] + a31 * f0[i]) + a32 * k2[i]
    rhs(t + C3 * h, ytmp, p, k3)
    for i in range(n):
        ytmp[i] = (y[i] + a41 * f0[i] + a42 * k2[i]) + a43 * k3[i]
    rhs(t + C4 * h, ytmp, p, k4)
    for i in range(n):
        ytmp[i] = (y[i] + a51 * f0[i] + a52 * k2[i] + a53 * k3[i]) + a54 * k4[i]
    rhs(t + C5 * h, ytmp, p, k5)
    for i in range(n):
        ytmp[i] = (y[i] + a61 * f0[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i]) + a65 * k5[i]
    rhs(t + h, ytmp, p, k6)
    for i in range(n):
        y1[i] = (y[i] + a71 * f0[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i]) + a76 * k6[i]
    # k2 (not needed by the last stages) takes the reciprocal scales, then the error.
    for i in range(n):
        k2[i] = 1.0 / (atol + rtol * max(abs(y[i]), abs(y1[i])))
    rhs(t + h, y1, p, f1)
    s = 0.0
    for i in range(n):
        r = ((e1 * f0[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i]) + e7 * f1[i]) * k2[i]
        s += r * r
    return s / n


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


@jit(inline="always")
def dopri5_dense(theta, h, y, f0, k3, k4, k5, k6, y1, f1, out):
    """DOPRI5's continuous extension of order 4 at ``t + theta h``, written into ``out``.

    Hairer's CONTD5: the cubic Hermite interpolant of the step ends plus
    ``theta^2 (1 - theta)^2 h sum_j d_j k_j`` over the stages that
    :func:`dopri5_step` left in ``k3 .. k6`` (and ``f0``, ``f1``). No further
    evaluation; its error is O(h^5), against O(h^4) for the Hermite alone.
    """
    hermite(theta, h, y, f0, y1, f1, out)
    w = h * (theta * (1.0 - theta)) ** 2
    for i in range(y.shape[0]):
        out[i] += w * (D1 * f0[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * f1[i])
