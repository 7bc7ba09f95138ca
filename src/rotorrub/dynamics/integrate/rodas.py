"""RODAS: stiffly accurate Rosenbrock method of order 4(3), six stages.

Hairer & Wanner, *Solving ODEs II* (1996), coefficients of ``rodas.f``
(METH = 1) in the formulation of Numerical Recipes' ``StepperRoss``: with
``A = I/(gamma h) - J`` each stage solves

    A k_i = f(t + c_i h, y + sum_j a_ij k_j) + h d_i df/dt + sum_j (c_ij / h) k_j

and ``y1 = y + a51 k1 + a52 k2 + a53 k3 + a54 k4 + k5 + k6``; ``k6`` is the
error estimate (order 3, step-size exponent 1/4). The method is L-stable, so
the stiff oil-film mode limits accuracy, not the step. It needs the exact
Jacobian ``J`` and ``df/dt``: with an approximate one it loses its order.
An accepted step costs six right-hand-side evaluations (the last is ``f1``,
which starts the next step), one Jacobian, one LU and six solves.
"""

from __future__ import annotations

from .._jit import jit
from .linalg import factor_iteration_matrix, solve_iteration_matrix
from .norms import error_norm2

GAM = 0.25
C2, C3, C4 = 0.386, 0.21, 0.63
D1, D2, D3, D4 = 0.25, -0.1043, 0.1035, -0.3620000000000023e-01
A21 = 0.1544e01
A31, A32 = 0.9466785280815826, 0.2557011698983284
A41, A42, A43 = 0.3314825187068521e01, 0.2896124015972201e01, 0.9986419139977817
A51, A52, A53, A54 = 0.1221224509226641e01, 0.6019134481288629e01, 0.1253708332932087e02, -0.6878860361058950
C21 = -0.56688e01
C31, C32 = -0.2430093356833875e01, -0.2063599157091915
C41, C42, C43 = -0.1073529058151375, -0.9594562251023355e01, -0.2047028614809616e02
C51, C52, C53, C54 = 0.7496443313967647e01, -0.1024680431464352e02, -0.3399990352819905e02, 0.1170890893206160e02
C61, C62, C63, C64, C65 = (
    0.8083246795921522e01,
    -0.7981132988064893e01,
    -0.3152159432874371e02,
    0.1631930543123136e02,
    -0.6058818238834054e01,
)


@jit(inline="always")
def rodas_step(rhs, p, t, y, f0, h, J, dfdt, lu, piv, second_order, work, k1, k2, k3, k4, k5, k6, ytmp, y1, f1, rtol, atol):
    """One trial step; ``J``, ``dfdt`` evaluated at ``(t, y)`` by the caller.

    Writes ``y1`` and ``f1``; returns the error's mean square (see :mod:`.norms`), or ``1e300`` if
    the iteration matrix is singular: finite, so the caller treats it as a failed error test and
    retries with a fifth of the step (the smallest factor of its controller). With
    ``second_order`` the linear algebra uses the reduced system of
    :func:`.linalg.factor_iteration_matrix` (``lu`` is then n/2 x n/2).
    """
    n = y.shape[0]
    gh = GAM * h
    if not factor_iteration_matrix(J, gh, lu, piv, second_order):
        return 1e300
    inv_h = 1.0 / h

    for i in range(n):
        k1[i] = f0[i] + h * D1 * dfdt[i]
    solve_iteration_matrix(J, gh, lu, piv, k1, second_order, work)

    for i in range(n):
        ytmp[i] = y[i] + A21 * k1[i]
    rhs(t + C2 * h, ytmp, p, k2)
    for i in range(n):
        k2[i] += h * D2 * dfdt[i] + C21 * k1[i] * inv_h
    solve_iteration_matrix(J, gh, lu, piv, k2, second_order, work)

    for i in range(n):
        ytmp[i] = y[i] + A31 * k1[i] + A32 * k2[i]
    rhs(t + C3 * h, ytmp, p, k3)
    for i in range(n):
        k3[i] += h * D3 * dfdt[i] + (C31 * k1[i] + C32 * k2[i]) * inv_h
    solve_iteration_matrix(J, gh, lu, piv, k3, second_order, work)

    for i in range(n):
        ytmp[i] = y[i] + A41 * k1[i] + A42 * k2[i] + A43 * k3[i]
    rhs(t + C4 * h, ytmp, p, k4)
    for i in range(n):
        k4[i] += h * D4 * dfdt[i] + (C41 * k1[i] + C42 * k2[i] + C43 * k3[i]) * inv_h
    solve_iteration_matrix(J, gh, lu, piv, k4, second_order, work)

    for i in range(n):
        ytmp[i] = y[i] + A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]
    rhs(t + h, ytmp, p, k5)
    for i in range(n):
        k5[i] += (C51 * k1[i] + C52 * k2[i] + C53 * k3[i] + C54 * k4[i]) * inv_h
    solve_iteration_matrix(J, gh, lu, piv, k5, second_order, work)

    for i in range(n):
        ytmp[i] += k5[i]
    rhs(t + h, ytmp, p, k6)
    for i in range(n):
        k6[i] += (C61 * k1[i] + C62 * k2[i] + C63 * k3[i] + C64 * k4[i] + C65 * k5[i]) * inv_h
    solve_iteration_matrix(J, gh, lu, piv, k6, second_order, work)

    for i in range(n):
        y1[i] = ytmp[i] + k6[i]
    rhs(t + h, y1, p, f1)
    return error_norm2(k6, y, y1, rtol, atol)

