"""The cubic Hermite interpolant of a step: dense output of RODAS and RK4, and where events are located.

Every method in this package has the same cubic Hermite interpolant on a
step ``[t0, t0 + h]`` from ``y0, f0 = f(t0, y0)`` and ``y1, f1 = f(t1, y1)``
(all methods have ``f1`` anyway: it starts the next step). Its error is
O(h^4), but it matches the step's end exactly: events are located on it
for every method (:mod:`.events`), and a step retaken to end on a zero is
checked again on its own interpolant, whose error near its end vanishes
like the square of the distance, so the retakes converge onto the zero
(:mod:`.driver`). Dense output uses it
for RODAS and RK4; DOPRI5 and DOP853 have their own continuous extensions
(:func:`.dopri5.dopri5_dense`, :func:`.dop853.dop853_dense_prepare`).
"""

from __future__ import annotations

import numpy as np

from .._jit import jit


@jit(inline="always")
def hermite(theta: float, h: float, y0: np.ndarray, f0: np.ndarray, y1: np.ndarray, f1: np.ndarray, out: np.ndarray) -> None:
    """Cubic Hermite interpolant at ``t0 + theta*h`` written into ``out``."""
    a = theta - 1.0
    b = 1.0 - 2.0 * theta
    for i in range(y0.shape[0]):
        dy = y1[i] - y0[i]
        out[i] = (1.0 - theta) * y0[i] + theta * y1[i] + theta * a * (b * dy + a * h * f0[i] + theta * h * f1[i])
