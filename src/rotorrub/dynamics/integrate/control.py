"""Step-size control: the PI controller's factor, without library log and exp.

The factor ``0.9 * err**-(k_i) * err_prev**(k_p)`` is computed once per step and
the next step cannot start before it, so its latency adds to every step: the
library's ``log`` and ``exp`` are a noticeable share of a cheap explicit step.
A step-size factor needs no more than a few digits, so here ``log2`` and
``exp2`` are a split of the float into exponent and mantissa and a short
polynomial each:

* :func:`log2_approx`: absolute error <= 4e-7 for positive normal ``x``;
* :func:`exp2_approx`: relative error <= 3e-9 for ``|y| < 1000``.

Together the factor is within 1e-6 of the exact formula (tested), far below
the controller's own safety factor 0.9. The polynomials interpolate
``log2(1 + u)`` (degree 7) and ``2**u`` (degree 6) on ``[0, 1]`` at the
Chebyshev nodes, and are evaluated in Estrin's scheme for a short
dependency chain.
"""

from __future__ import annotations

import math

from llvmlite import ir
from numba import types
from numba.core.extending import intrinsic

from .._jit import jit

_MANTISSA = 0x000FFFFFFFFFFFFF
_ONE_BITS = 0x3FF0000000000000  # the bits of 1.0
_L0, _L1, _L2, _L3 = 3.6856140955962857e-07, 1.4426475487299215, -0.7203160643591242, 0.4720869162441861
_L4, _L5, _L6, _L7 = -0.32196028546169453, 0.18875273773671436, -0.0756513746849366, 0.014440352495035677
_E0, _E1, _E2, _E3 = 1.0000000025307452, 0.6931469327588695, 0.24023045441227275, 0.055480630196851906
_E4, _E5, _E6 = 0.009684186310055553, 0.001239133183697963, 0.00021865784777962315


@intrinsic
def _bits(typingctx, x):
    """The IEEE-754 bits of a float64 as an int64."""
    if x != types.float64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _from_bits(typingctx, n):
    """The float64 whose IEEE-754 bits are the int64 ``n``."""
    if n != types.int64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@jit(inline="always")
def log2_approx(x: float) -> float:
    """``log2(x)`` within 4e-7 (absolute) for positive normal ``x``; meaningless otherwise."""
    b = _bits(x)
    e = (b >> 52) - 1023
    u = _from_bits((b & _MANTISSA) | _ONE_BITS) - 1.0
    u2 = u * u
    u4 = u2 * u2
    p = (_L0 + _L1 * u) + u2 * (_L2 + _L3 * u) + u4 * ((_L4 + _L5 * u) + u2 * (_L6 + _L7 * u))
    return e + p


@jit(inline="always")
def exp2_approx(y: float) -> float:
    """``2**y`` within 3e-9 (relative) for ``|y| < 1000``; meaningless otherwise."""
    k = math.floor(y)
    u = y - k
    u2 = u * u
    u4 = u2 * u2
    q = (_E0 + _E1 * u) + u2 * (_E2 + _E3 * u) + u4 * ((_E4 + _E5 * u) + u2 * _E6)
    return _from_bits(_bits(q) + (int(k) << 52))


@jit(inline="always")
def pi_factor(log2_err: float, log2_err_prev: float, k_i: float, k_p: float) -> float:
    """``0.9 * err**-k_i * err_prev**k_p`` from the base-2 logarithms of the errors (unclamped)."""
    return 0.9 * exp2_approx(k_p * log2_err_prev - k_i * log2_err)
