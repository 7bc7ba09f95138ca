"""``sincos(t)`` for the forcing terms, faster than the library's by skipping what these arguments never need.

The right-hand side evaluates ``cos t`` and ``sin t`` six times per DOPRI5
step, and glibc's ``sincos`` (correctly rounded, any argument) is a fifth of
its cost. Here: Cody-Waite reduction by pi/2 with a 33 + 53 bit split
(exact products for ``|k| < 2**20``) and fdlibm's minimax kernels on
``[-pi/4, pi/4]``; error <= 1 ulp for ``|t| <= 1e6`` (tested against ``math``).
Larger arguments (a million radians: 160,000 shaft revolutions) go to the
library.
"""

from __future__ import annotations

import math

from .._jit import jit

_INV_PIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e00  # first 33 bits of pi/2
_PIO2_1T = 6.07710050650619224932e-11  # pi/2 - _PIO2_1
_REDUCE_MAX = 1.0e6

# fdlibm k_sin.c / k_cos.c
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


# Not inlined, and without the package's "reassoc": reassociating
# (t - k p1) - k p1t into t - k (p1 + p1t) would undo the reduction.
@jit(fastmath={"contract"})
def sincos(t: float) -> tuple[float, float]:
    """``(sin t, cos t)``, within 1 ulp of the library's for ``|t| <= 1e6``."""
    if not abs(t) <= _REDUCE_MAX:
        return math.sin(t), math.cos(t)
    k = round(t * _INV_PIO2)
    r = (t - k * _PIO2_1) - k * _PIO2_1T
    z = r * r
    s = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    c = 1.0 - 0.5 * z + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
    q = int(k) & 3
    if q == 0:
        return s, c
    if q == 1:
        return c, -s
    if q == 2:
        return -s, -c
    return -c, s
