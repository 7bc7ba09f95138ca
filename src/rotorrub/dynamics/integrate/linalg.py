"""Small dense linear algebra for the Rosenbrock stages and stiffness detection (n <= a few dozen).

Hand-written because LAPACK through numba allocates on every call, which
costs more than the arithmetic at these sizes.
"""

from __future__ import annotations

import math


from .._jit import jit


@jit(inline="always")
def _lu_factor(a, piv, n):
    """In-place LU with partial pivoting of the leading n x n of ``a``; False if singular.

    On return ``a`` holds the unit lower factor L below the diagonal, the
    upper factor U above it, and ``1 / U[i, i]`` on the diagonal, so that
    :func:`_lu_solve` multiplies where back substitution would divide (its
    divisions form a dependency chain; a Rosenbrock step makes six solves
    in a row).
    """
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            v = abs(a[i, k])
            if v > big:
                big = v
                p = i
        if big == 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, n):
            a[i, k] *= inv
            lik = a[i, k]
            if lik != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= lik * a[k, j]
        a[k, k] = inv
    return True


@jit(inline="always")
def _lu_solve(lu, piv, b, n):
    """Solve in place: ``b <- A^{-1} b`` with the factors from :func:`_lu_factor`."""
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= lu[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= lu[i, j] * b[j]
        b[i] = s * lu[i, i]


@jit
def spectral_radius(J, v, w):
    """Power-iteration estimate of the largest |eigenvalue| of ``J`` (``v``, ``w`` scratch).

    Uses the growth over two products per iteration, which also settles for a
    dominant complex pair. Good to a factor ~1.5, enough to choose a method.
    """
    n = J.shape[0]
    for i in range(n):
        v[i] = 1.0 + 0.1 * i
    rho = 0.0
    for _ in range(6):
        nv = 0.0
        for i in range(n):
            nv += v[i] * v[i]
        nv = math.sqrt(nv)
        if nv == 0.0:
            return 0.0
        for i in range(n):
            v[i] /= nv
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += J[i, j] * v[j]
            w[i] = s
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += J[i, j] * w[j]
            v[i] = s
        nv2 = 0.0
        for i in range(n):
            nv2 += v[i] * v[i]
        rho = math.sqrt(math.sqrt(nv2))
    return rho


@jit(inline="always")
def _factor(J, gh, lu, piv, second_order, m):
    inv_gh = 1.0 / gh
    if second_order:
        for i in range(m):
            for j in range(m):
                lu[i, j] = -J[2 * i + 1, 2 * j + 1] - gh * J[2 * i + 1, 2 * j] * J[2 * j, 2 * j + 1]
            lu[i, i] += inv_gh
    else:
        for i in range(m):
            for j in range(m):
                lu[i, j] = -J[i, j]
            lu[i, i] += inv_gh
    return _lu_factor(lu, piv, m)


@jit(inline="always")
def _solve(J, gh, lu, piv, b, second_order, work, m):
    if not second_order:
        _lu_solve(lu, piv, b, m)
        return
    for i in range(m):
        s = b[2 * i + 1]
        for j in range(m):
            s += gh * J[2 * i + 1, 2 * j] * b[2 * j]
        work[i] = s
    _lu_solve(lu, piv, work, m)
    for i in range(m):
        b[2 * i] = gh * (b[2 * i] + J[2 * i, 2 * i + 1] * work[i])
        b[2 * i + 1] = work[i]


# The public kernels call a sized body with a constant size where the size
# is one of the rotor's (m = 4: rigid stator, 6: stator dynamics): with a
# constant trip count the compiler unrolls the short loops completely,
# which makes a RODAS step markedly cheaper.


@jit
def factor_iteration_matrix(J, gh, lu, piv, second_order):
    """Factor ``A = I/gh - J`` (``gh = gamma * h``) into ``lu``, ``piv``; False if singular.

    With ``second_order`` the state is interleaved pairs ``(q_i, v_i)`` whose
    rows read ``dq_i/dt = d_i v_i`` (``d_i`` = 1, or 0 for a frozen
    coordinate): then ``J = [[0, D], [K, C]]`` and the velocity half solves
    ``(I/gh - C - gh K D) kv = bv + gh K bq`` with ``kq = gh (bq + D kv)``,
    so ``lu`` is the (n/2 x n/2) matrix of that reduced system: an eighth of
    the factorisation and a quarter of each solve.
    """
    m = lu.shape[0]
    if m == 4:
        return _factor(J, gh, lu, piv, second_order, 4)
    if m == 6:
        return _factor(J, gh, lu, piv, second_order, 6)
    return _factor(J, gh, lu, piv, second_order, m)


@jit
def solve_iteration_matrix(J, gh, lu, piv, b, second_order, work):
    """Solve ``A x = b`` in place with the factors of :func:`factor_iteration_matrix`."""
    m = lu.shape[0]
    if m == 4:
        _solve(J, gh, lu, piv, b, second_order, work, 4)
    elif m == 6:
        _solve(J, gh, lu, piv, b, second_order, work, 6)
    else:
        _solve(J, gh, lu, piv, b, second_order, work, m)
