"""Motion classification: period detection, the 0-1 test, the rules, rub type and whirl."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.classify import classify_motion, poincare_period, zero_one_test


def cycle(n, reps=40, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    base = rng.standard_normal((n, 3))
    return np.tile(base, (reps, 1)) + noise * rng.standard_normal((n * reps, 3))



@pytest.mark.parametrize("n", [1, 2, 3, 7, 16])
def test_period_of_exact_cycles(n):
    assert poincare_period(cycle(n)) == n



def test_period_within_tolerance_and_not_beyond():
    assert poincare_period(cycle(4, noise=1e-5)) == 4
    assert poincare_period(cycle(4, noise=1e-2)) == 0
    assert poincare_period(cycle(17)) == 0  # above max_period
    theta = 2 * np.pi * (np.sqrt(5) - 1) / 2 * np.arange(200)
    assert poincare_period(np.c_[np.cos(theta), np.sin(theta)]) == 0  # quasi-periodic rotation



def logistic(r: float, n: int, x0: float = 0.3, skip: int = 1000) -> np.ndarray:
    x = x0
    for _ in range(skip):
        x = r * x * (1.0 - x)
    out = np.empty(n)
    for i in range(n):
        x = r * x * (1.0 - x)
        out[i] = x
    return out



def test_zero_one_test_separates_chaos_from_regular_motion():
    # Gottwald & Melbourne (2004, 2009) show the logistic map: K ~ 1 at r = 3.97 (chaotic),
    # K ~ 0 in the period-3 window (r = 3.83) and at the period-4 r = 3.55.
    assert zero_one_test(logistic(3.97, 1000)) > 0.9
    assert zero_one_test(logistic(4.0, 2000)) > 0.9
    assert abs(zero_one_test(logistic(3.83, 1000))) < 0.1
    assert abs(zero_one_test(logistic(3.55, 1000))) < 0.1
    theta = 2 * np.pi * (np.sqrt(5) - 1) / 2 * np.arange(2000)
    torus = np.cos(theta) + 0.3 * np.cos(2 * theta)
    assert abs(zero_one_test(torus)) < 0.1
    # the oscillatory term removes the offset: a shifted torus is as regular
    assert abs(zero_one_test(torus + 5.0)) < 0.1



def test_zero_one_test_period_n_regular_and_period_1_undefined():
    rng = np.random.default_rng(3)
    for N in (400, 1000):  # 400: the shortest series the test accepts
        for n in (2, 3, 4, 5, 7):  # period 3 and 5 have resonant c inside (pi/5, 4 pi/5): the median discards them
            x = np.tile(rng.uniform(0.2, 1.0, n), N // n + 1)[:N]
            assert abs(zero_one_test(x + 1e-9 * rng.standard_normal(x.size))) < 0.1, (N, n)
    # why the minimum: at N = 100 a period-3 cycle reads as chaos
    assert zero_one_test(np.tile([0.2, 0.9, 0.5], 34)[:100], min_samples=100) > 0.5
    # period 1 at round-off level: the walk is driven by noise only, and pure noise reads as "chaotic"
    noise = rng.standard_normal(1000)
    assert zero_one_test(noise) > 0.9
    assert math.isnan(zero_one_test(0.4 + 1e-10 * noise))
    assert math.isnan(zero_one_test(np.ones(200)))
    assert math.isnan(zero_one_test(logistic(3.97, 399)))  # too few samples
    assert zero_one_test(logistic(3.97, 400)) > 0.9



def test_zero_one_test_matches_a_direct_transcription_of_the_formulas():
    # loops over the published definitions (p_c, q_c, M_c, V_osc, D_c, correlation, median)
    x = logistic(3.9, 120)
    rng = np.random.default_rng(0)
    cs = rng.uniform(np.pi / 5, 4 * np.pi / 5, 7)
    N, ncut = x.size, x.size // 10
    Ks = []
    for c in cs:
        p = [sum(x[j] * math.cos((j + 1) * c) for j in range(k + 1)) for k in range(N)]
        q = [sum(x[j] * math.sin((j + 1) * c) for j in range(k + 1)) for k in range(N)]
        D = []
        for n in range(1, ncut + 1):
            M = sum((p[j + n] - p[j]) ** 2 + (q[j + n] - q[j]) ** 2 for j in range(N - n)) / (N - n)
            D.append(M - x.mean() ** 2 * (1 - math.cos(n * c)) / (1 - math.cos(c)))
        Ks.append(np.corrcoef(np.arange(1, ncut + 1), D)[0, 1])
    assert zero_one_test(x, n_c=7, seed=0, min_samples=100) == pytest.approx(float(np.median(Ks)), abs=1e-9)



def test_rules():
    assert classify_motion(cycle(3)) == ("period-n", 3)
    theta = 2 * np.pi * (np.sqrt(5) - 1) / 2 * np.arange(200)
    torus = np.c_[np.cos(theta), np.sin(theta), 0.3 * np.cos(2 * theta)]  # a closed curve, visited quasi-periodically
    cloud = np.random.default_rng(1).standard_normal((200, 2))  # an area
    assert classify_motion(torus) == ("non-periodic", 0)
    assert classify_motion(cloud, mle=0.3, uncertainty=0.02) == ("chaotic", 0)
    assert classify_motion(torus, mle=0.01, uncertainty=0.02) == ("quasi-periodic", 0)
    assert classify_motion(torus, mle=0.004, uncertainty=0.0) == ("quasi-periodic", 0)  # the floor
    assert classify_motion(torus, mle=-0.5, uncertainty=0.02) == ("unsettled", 0)  # still contracting
    assert classify_motion(cloud, mle=0.01, uncertainty=0.02) == ("unsettled", 0)  # exponent zero, but not on a curve



def test_section_dimension_tells_a_curve_from_an_area():
    from rotorrub.dynamics.classify import section_dimension

    theta = 2 * np.pi * (np.sqrt(5) - 1) / 2 * np.arange(400)
    assert section_dimension(np.c_[np.cos(theta), np.sin(theta)]) == pytest.approx(1.0, abs=0.2)
    assert section_dimension(np.random.default_rng(0).random((400, 2))) == pytest.approx(2.0, abs=0.25)
    y, pts = np.array([0.1, 0.1]), []
    for i in range(1400):  # Henon attractor: correlation dimension 1.2 (Grassberger & Procaccia 1983: 1.21)
        y = np.array([1 - 1.4 * y[0] ** 2 + y[1], 0.3 * y[0]])
        if i >= 1000:
            pts.append(y)
    assert section_dimension(np.array(pts)) == pytest.approx(1.21, abs=0.15)

