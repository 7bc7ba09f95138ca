"""Error norm shared by the adaptive methods."""

from __future__ import annotations

import math

from .._jit import jit


@jit(inline="always")
def error_norm(err, y0, y1, rtol, atol):
    """RMS of ``err_i / (atol + rtol * max(|y0_i|, |y1_i|))``; a step passes when <= 1."""
    s = 0.0
    n = y0.shape[0]
    for i in range(n):
        sc = atol + rtol * max(abs(y0[i]), abs(y1[i]))
        r = err[i] / sc
        s += r * r
    return math.sqrt(s / n)
