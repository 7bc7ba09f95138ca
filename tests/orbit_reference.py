"""The independent reference for the Duffing and Ueda bifurcations (tests and benchmarks/continuation_auto.py).

Each bifurcation's defining system solved directly with scipy (``fsolve``, xtol 1e-14) on ``solve_ivp``
(DOP853, rtol 1e-13, atol 1e-14) with the variational equations from the analytic Jacobian, nothing of
rotorrub's shooting:
  * fold:              P(y) - y = 0,            det(M - I) = 0      (P: the period map, M = dP/dy)
  * period doubling:   P^n(y) - y = 0,          det(M_n + I) = 0
  * symmetric fold:    G(y) - y = 0,            det(DG - I) = 0     (G(y) = -phi_pi(y): the half-period map
  * symmetry breaking: G(y) - y = 0,            det(DG + I) = 0      composed with the symmetry; P = G o G)
Systems: the Duffing oscillator x'' + 0.2x' + x + x^3 = cos(w t) in w, the Ueda oscillator
x'' + 0.1x' + x^3 = B cos t in B. The unknowns (y, parameter) start at a given estimate (a located point);
the defining systems are regular there. The determinant is divided by 1 + max|M| so that its residual is
measured against the size of the matrix it is computed from (over several periods M's entries reach ~30, and
its rounding ~1e-10, which the unscaled test would count against the solution).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

TWO_PI = 2.0 * math.pi


def ueda_variational(t, u, b):
    x, v = u[0], u[1]
    V = u[2:].reshape(2, 2)
    J = np.array([[0.0, 1.0], [-3.0 * x * x, -0.1]])
    return np.concatenate([[v, -0.1 * v - x ** 3 + b * math.cos(t)], (J @ V).ravel()])


def duffing_variational(t, u, w):
    x, v = u[0], u[1]
    V = u[2:].reshape(2, 2)
    J = np.array([[0.0, 1.0], [-1.0 - 3.0 * x * x, -0.2]])
    return np.concatenate([[v, -0.2 * v - x - x ** 3 + math.cos(w * t)], (J @ V).ravel()])


def _flow(rhs, y, q, t_end):
    s = solve_ivp(rhs, (0.0, t_end), np.concatenate([y, np.eye(2).ravel()]), method="DOP853", rtol=1e-13,
                  atol=1e-14, args=(q,))
    return s.y[:2, -1], s.y[2:, -1].reshape(2, 2)


def _solve(eqs, guess):
    x, info, ier, msg = fsolve(eqs, guess, xtol=1e-14, full_output=True)
    if not np.max(np.abs(eqs(x))) < 1e-10:
        raise ArithmeticError(f"the reference did not converge: {msg}")
    return x


def reference_ueda(kind, y, b, n=1):
    """The Ueda bifurcation of ``kind`` near the orbit ``y`` at B = ``b`` (period n): (B, y)."""
    def eqs(u):
        yy, bb = u[:2], u[2]
        if kind in ("symmetric-fold", "branch-point"):
            e, V = _flow(ueda_variational, yy, bb, math.pi)
            e, V = -e, -V
            sign = -1.0 if kind == "symmetric-fold" else 1.0
        else:
            e, V = _flow(ueda_variational, yy, bb, TWO_PI * n)
            sign = -1.0 if kind == "fold" else 1.0
        return np.concatenate([e - yy, [np.linalg.det(V + sign * np.eye(2)) / (1.0 + np.max(np.abs(V)))]])

    u = _solve(eqs, np.concatenate([y, [b]]))
    return u[2], u[:2]


def reference_duffing_fold(x0, v0, w):
    """The Duffing fold near (x, dx/dt) = (x0, v0) at w (original time t, period 2 pi / w)."""
    def eqs(u):
        e, V = _flow(duffing_variational, u[:2], u[2], TWO_PI / u[2])
        return np.concatenate([e - u[:2], [np.linalg.det(V - np.eye(2)) / (1.0 + np.max(np.abs(V)))]])

    return _solve(eqs, np.array([x0, v0, w]))[2]
