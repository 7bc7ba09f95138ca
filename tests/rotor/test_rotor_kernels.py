"""The hand-written numerical kernels against numpy and the math library. (on the rotor)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.rotor.models.trig import atan_ratio, sincos


def test_sincos_within_one_ulp_of_the_library():
    rng = np.random.default_rng(0)
    ts = np.concatenate([
        rng.uniform(-10.0, 10.0, 20000),
        rng.uniform(0.0, 1e6, 20000),
        np.arange(-50, 5000) * (math.pi / 2.0),  # the reduction's seams
        np.arange(-50, 5000) * (math.pi / 4.0),
        [0.0, -0.0, 1e-300, 5e-324, 1e6, 1e6 + 0.5, 3e7, -1e9],  # the last three: library fallback
    ])
    worst = 0.0
    for t in ts:
        s, c = sincos(float(t))
        worst = max(worst, abs(s - math.sin(t)), abs(c - math.cos(t)))
    assert worst <= 2.3e-16  # one ulp of a value of size <= 1
    assert math.isnan(sincos(math.nan)[0]) and math.isnan(sincos(math.inf)[1])



def test_atan_ratio_within_two_ulp_of_the_library():
    """atan(num / den) from the reduction on numerator and denominator (den > 0), all five branches."""
    rng = np.random.default_rng(1)
    den = 10.0 ** rng.uniform(-3, 3, 40000)
    q = np.concatenate([
        rng.standard_normal(10000) * 3.0,
        np.tan(rng.uniform(-1.5707, 1.5707, 10000)),
        10.0 ** rng.uniform(-12, 12, 10000) * rng.choice([-1.0, 1.0], 10000),
        np.repeat([7 / 16, 11 / 16, 19 / 16, 39 / 16], 2500) * (1.0 + rng.uniform(-1e-9, 1e-9, 10000)),  # seams
    ])
    worst = 0.0
    for n_, d_ in zip(q * den, den, strict=True):
        exact = math.atan(n_ / d_)
        worst = max(worst, abs(atan_ratio(float(n_), float(d_)) - exact) / abs(exact))
    assert worst <= 4.5e-16  # two ulp
    assert atan_ratio(0.0, 1.0) == 0.0 and atan_ratio(-0.0, 2.0) == 0.0
    assert atan_ratio(1e300, 1e-300) == pytest.approx(math.pi / 2, rel=1e-16)

