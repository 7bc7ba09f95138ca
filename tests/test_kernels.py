"""The hand-written numerical kernels against numpy and the math library."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.integrate.linalg import factor_iteration_matrix, solve_iteration_matrix
from rotorrub.models.trig import sincos


def _second_order_jacobian(rng, m):
    """A random J = [[0, D], [K, C]] in the interleaved (q, v) layout, one frozen coordinate."""
    n = 2 * m
    J = np.zeros((n, n))
    for i in range(m):
        J[2 * i, 2 * i + 1] = 0.0 if i == m - 1 else 1.0
        for j in range(m):
            J[2 * i + 1, 2 * j] = rng.normal() * 50.0
            J[2 * i + 1, 2 * j + 1] = rng.normal() * 5.0
    return J


@pytest.mark.parametrize("m", [1, 4, 6, 11])
@pytest.mark.parametrize("second_order", [False, True])
def test_iteration_matrix_solve_matches_numpy(m, second_order):
    """(I/gh - J) x = b solved by the factor/solve pair equals numpy's dense solve."""
    rng = np.random.default_rng(m + 10 * second_order)
    if second_order:
        J = _second_order_jacobian(rng, m)
        n = 2 * m
    else:
        n = m
        J = rng.normal(size=(n, n)) * 20.0
    lu = np.zeros((m, m))
    piv = np.zeros(m, dtype=np.int64)
    work = np.empty(m)
    for gh in (1e-3, 0.05, 2.0):
        assert factor_iteration_matrix(J, gh, lu, piv, second_order)
        A = np.eye(n) / gh - J
        for _ in range(3):
            b = rng.normal(size=n)
            x = b.copy()
            solve_iteration_matrix(J, gh, lu, piv, x, second_order, work)
            expect = np.linalg.solve(A, b)
            assert np.allclose(x, expect, rtol=1e-10, atol=1e-12 * np.abs(expect).max())


def test_singular_iteration_matrix_is_reported():
    J = np.eye(3) * 10.0  # I/gh - J = 0 at gh = 0.1
    lu = np.zeros((3, 3))
    assert not factor_iteration_matrix(J, 0.1, lu, np.zeros(3, dtype=np.int64), False)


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
