"""Error norm shared by the adaptive methods.

Steps return the *mean square* of the scaled error, ``err2 = err**2``: the
accept test ``err2 <= 1`` needs no square root, and the step-size controller
takes the logarithm anyway (``log err = log(err2) / 2``), so the root is
never on the step's critical path.
"""

from __future__ import annotations

from .._jit import jit


@jit(inline="always")
def error_norm2(err, y0, y1, rtol, atol):
    """Mean square of ``err_i / (atol + rtol * max(|y0_i|, |y1_i|))``; a step passes when <= 1."""
    s = 0.0
    n = y0.shape[0]
    for i in range(n):
        sc = atol + rtol * max(abs(y0[i]), abs(y1[i]))
        r = err[i] / sc
        s += r * r
    return s / n
