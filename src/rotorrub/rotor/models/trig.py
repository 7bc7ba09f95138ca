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

from ._jit import jit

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


# fdlibm s_atan.c: atan(t) = t - t z P(z) on |t| <= 7/16, z = t^2, with P's coefficients
_AT = (
    3.33333333333329318027e-01, -1.99999999998764832476e-01, 1.42857142725034663711e-01,
    -1.11111104054623557880e-01, 9.09088713343650656196e-02, -7.69187620504482999495e-02,
    6.66107313738753120669e-02, -5.83357013379057348645e-02, 4.97687799461593236017e-02,
    -3.65315727442169155270e-02, 1.62858201153657823623e-02,
)  # fmt: skip
_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7, _A8, _A9, _A10 = _AT
_ATAN_HALF = 4.63647609000806093515e-01  # atan(1/2)
_ATAN_ONE = 7.85398163397448278999e-01  # atan(1)
_ATAN_3HALF = 9.82793723247329054082e-01  # atan(3/2)
_HALF_PI = 1.57079632679489655800e00


@jit(inline="always")
def atan_ratio(num: float, den: float) -> float:
    """``atan(num / den)`` for ``den > 0``, finite ``num``: within 2 ulp of the library's.

    fdlibm's reduction to ``|t| <= 7/16`` around 0, 1/2, 1, 3/2 and infinity,
    written on numerator and denominator: each branch divides once, straight
    from ``num`` and ``den``, so the quotient is never formed first. The
    polynomial is evaluated in Estrin's scheme (depth 5 instead of fdlibm's
    Horner depth 11). This is the tail of the film force's critical path
    (sqrt -> divide -> atan), which bounds the right-hand side's latency.
    """
    b = abs(num)
    if b < 0.4375 * den:
        t = b / den
        hi = 0.0
    elif b < 0.6875 * den:
        t = (2.0 * b - den) / (2.0 * den + b)
        hi = _ATAN_HALF
    elif b < 1.1875 * den:
        t = (b - den) / (b + den)
        hi = _ATAN_ONE
    elif b < 2.4375 * den:
        t = (b - 1.5 * den) / (den + 1.5 * b)
        hi = _ATAN_3HALF
    else:
        t = -den / b
        hi = _HALF_PI
    z = t * t
    w = z * z
    w2 = w * w
    p = (_A0 + _A1 * z) + w * (_A2 + _A3 * z) + w2 * ((_A4 + _A5 * z) + w * (_A6 + _A7 * z)) + (w2 * w2) * (
        (_A8 + _A9 * z) + w * _A10
    )
    r = hi + (t - (t * z) * p)
    return math.copysign(r, num)
