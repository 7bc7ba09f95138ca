"""The hand-written numerical kernels against numpy and the math library."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.integrate.control import exp2_approx, log2_approx, pi_factor
from rotorrub.dynamics.integrate.linalg import factor_iteration_matrix, solve_iteration_matrix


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



def test_step_size_factor_powers():
    """The controller's log2 / exp2 stand-ins meet their stated bounds, and the PI factor is within 1e-6."""
    rng = np.random.default_rng(2)
    xs = 10.0 ** rng.uniform(-20.0, 3.0, 20000)
    assert max(abs(log2_approx(float(x)) - math.log2(x)) for x in xs) <= 4e-7
    ys = np.concatenate([rng.uniform(-70.0, 10.0, 20000), np.arange(-60.0, 10.0)])  # and integers
    assert max(abs(exp2_approx(float(y)) / 2.0**y - 1.0) for y in ys) <= 3e-9
    k_i, k_p = 0.2 - 0.75 * 0.04, 0.04
    for err in 10.0 ** rng.uniform(-10.0, 0.0, 2000):
        for err_prev in (1e-4, 0.3, 1.0):
            exact = 0.9 * err**-k_i * err_prev**k_p
            got = pi_factor(math.log2(err), math.log2(err_prev), k_i, k_p)
            assert got == pytest.approx(exact, rel=1e-6)

