"""The shooting runs' one-run kernels (:mod:`rotorrub.dynamics.orbits.kernels`) against the separate runs.

For a plain right-hand side, a continuation Newton step integrates the state, the monodromy and the
parameter column ``dP/dp . d`` in one compiled run. References: the same map's separate path (state and
monodromy from the tangent system of :mod:`rotorrub.dynamics.maps`, no parameter column), and for the
parameter column an independent ``solve_ivp`` (DOP853) of the Ueda variational equations with the
hand-written ``df/dB = (0, cos t)``; all at tight tolerances, so that 1e-10 is the kernels' agreement and
not the integration error.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from rotorrub.dynamics.integrate import Dop853
from rotorrub.dynamics.orbits import continue_branch, find_orbit
from rotorrub.dynamics.orbits.maps import make_map

TWO_PI = 2.0 * math.pi


def ueda(t, y, p):
    return np.array([y[1], -0.1 * y[1] - y[0] ** 3 + p[0] * np.cos(t)])


def ueda_jac(t, y, p):
    return np.array([[0.0, 1.0], [-3.0 * y[0] ** 2, -0.1]])


def _reference(y: np.ndarray, b: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P(y), M and dP/dB of the Ueda map over 2 pi from its variational equations (scipy)."""

    def rhs(t, u):
        x, v = u[0], u[1]
        J = np.array([[0.0, 1.0], [-3.0 * x * x, -0.1]])
        V = u[2:6].reshape(2, 2)
        w = u[6:8]
        return np.concatenate([[v, -0.1 * v - x**3 + b * math.cos(t)], (J @ V).ravel(),
                               J @ w + np.array([0.0, math.cos(t)])])

    u0 = np.concatenate([y, np.eye(2).ravel(), np.zeros(2)])
    s = solve_ivp(rhs, (0.0, TWO_PI), u0, method="DOP853", rtol=1e-13, atol=1e-14)
    u = s.y[:, -1]
    return u[:2], u[2:6].reshape(2, 2), u[6:8]


def test_one_run_state_monodromy_and_parameter_column_agree_with_the_separate_runs_to_1e_10():
    solver = Dop853(rtol=1e-13, atol=1e-14)
    for b, guess in ((6.5, [2.717, 0.438]), (12.0, [0.89, -1.29])):
        y = find_orbit(ueda, guess, [b], period=TWO_PI).state
        pmap, y, p = make_map(ueda, y, [b], period=TWO_PI, solver=solver)
        assert pmap.has_sensitivity
        one = pmap(y, p, monodromy=True, direction=np.array([1.0]))
        separate = pmap(y, p, monodromy=True)
        assert one.ok and separate.ok and separate.dp is None
        assert np.abs(one.value - separate.value).max() <= 1e-10 * max(1.0, np.abs(separate.value).max())
        assert np.abs(one.monodromy - separate.monodromy).max() <= 1e-10 * np.abs(separate.monodromy).max()
        P, M, dP = _reference(y, b)
        assert np.abs(one.value - P).max() <= 1e-10 * max(1.0, np.abs(P).max())
        assert np.abs(one.monodromy - M).max() <= 1e-10 * np.abs(M).max()
        assert np.abs(one.dp - dP).max() <= 1e-10 * np.abs(dP).max()


def test_a_user_jacobian_keeps_the_separate_runs():
    pmap, y, p = make_map(ueda, [2.717, 0.438], [6.5], period=TWO_PI, jac=ueda_jac)
    assert not pmap.has_sensitivity
    assert pmap(y, p, monodromy=True, direction=np.array([1.0])).dp is None


def duffing_tau(t, y, p):  # x'' + 0.2x' + x + x^3 = cos(w t) in tau = w t (period 2 pi), y = (x, dx/dtau)
    w = p[0]
    return np.array([y[1], (-0.2 * w * y[1] - y[0] - y[0] ** 3 + np.cos(t)) / (w * w)])


def duffing_tau_jac(t, y, p):
    w = p[0]
    return np.array([[0.0, 1.0], [(-1.0 - 3.0 * y[0] ** 2) / (w * w), -0.2 / w]])


def test_the_branch_from_one_run_finds_the_bifurcations_of_the_separate_runs_to_1e_10():
    """Duffing from w = 0.5 to 2.5 (two folds): plain f (one-run kernels) against jac= (the monodromy from the
    user's Jacobian, dF/dm from differences of trajectories); both locate each fold with trial points at
    rtol 1e-12, so their values agree to well within 1e-10."""
    kw = dict(param=0, to=2.5, period=TWO_PI, step=0.05)
    plain = continue_branch(duffing_tau, [0.3, 0.0], [0.5], **kw)
    exact = continue_branch(duffing_tau, [0.3, 0.0], [0.5], jac=duffing_tau_jac, **kw)
    # Both march with state-only chord steps; plain forms dF/dm in its runs with the monodromy, exact differences
    # trajectories for it (one state run more per point at least).
    assert plain.state_runs + len(exact.points) <= exact.state_runs
    a = [(b.kind, b.value) for b in plain.all_bifurcations()]
    b = [(b.kind, b.value) for b in exact.all_bifurcations()]
    assert [k for k, _ in a] == [k for k, _ in b] == ["fold", "fold"]
    for (_, va), (_, vb) in zip(a, b, strict=True):
        assert abs(va - vb) <= 1e-10 * abs(vb), (va, vb)
