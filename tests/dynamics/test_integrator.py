"""The compiled integrators (DOPRI5, RODAS, RK4) against independent references."""

from __future__ import annotations

import dataclasses
import math

import numba as nb
import numpy as np
import pytest
from shared_checks import capped
from scipy.integrate import solve_ivp

from rotorrub.dynamics.integrate import RK4, Auto, Dop853, Dopri5, Output, Rodas, integrate
from rotorrub.dynamics.system import JAC_SIG, RHS_SIG, System

TWO_PI = 2.0 * math.pi



def observed_order(errors, steps):
    """Least-squares slope of -log(error) against log(number of steps)."""
    return -np.polyfit(np.log(steps), np.log(errors), 1)[0]






def test_dop853_takes_the_steps_of_scipys_dop853():
    """Same method, same error estimate, same exponent: about as many evaluations as scipy's DOP853.

    A forced Van der Pol oscillator (smooth, no events), 20 periods, rtol 1e-6 / 1e-8 / 1e-10,
    atol 1e-3 rtol, with plain I control (``pi_beta=0``, scipy's and the default of Hairer's
    code). The controllers then differ only in their bounds (growth <= 5 here, <= 10 in scipy),
    so the counts agree closely (measured: +1.9 %, +0.3 %, -0.1 %), and the errors against a
    tight reference are of the same size.
    """
    def f(t, y):
        return [y[1], (1 - y[0] ** 2) * y[1] - y[0] + 0.3 * math.cos(t)]

    s = System(rhs=vdp_rhs, jac=None, p=np.zeros(1), state_names=("x", "v"), name="forced Van der Pol")
    y0 = np.array([2.0, 0.0])
    t_end = 20 * TWO_PI
    ref = solve_ivp(f, (0, t_end), y0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    for rtol in (1e-6, 1e-8, 1e-10):
        sp = solve_ivp(f, (0, t_end), y0, method="DOP853", rtol=rtol, atol=1e-3 * rtol)
        tr = integrate(s, y0, Dop853(rtol=rtol, atol=1e-3 * rtol, pi_beta=0.0), transient=0, periods=20)
        assert tr.ok
        assert abs(tr.n_rhs / sp.nfev - 1.0) < 0.05
        err, err_sp = np.max(np.abs(tr.y_final - ref)), np.max(np.abs(sp.y[:, -1] - ref))
        assert err < 5.0 * err_sp + 1e-12



ZETA, OMEGA0, FORCE, OMEGA = 0.05, 1.0, 0.7, 1.3



@nb.njit(RHS_SIG, cache=True)
def oscillator_rhs(t, y, p, out):
    """x'' + 2 zeta w0 x' + w0^2 x = F cos(w t); p = (zeta, w0, F, w)."""
    out[0] = y[1]
    out[1] = -2.0 * p[0] * p[1] * y[1] - p[1] * p[1] * y[0] + p[2] * math.cos(p[3] * t)



@nb.njit(JAC_SIG, cache=True)
def oscillator_jac(t, y, p, J, dfdt):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -p[1] * p[1]
    J[1, 1] = -2.0 * p[0] * p[1]
    dfdt[0] = 0.0
    dfdt[1] = -p[2] * p[3] * math.sin(p[3] * t)



@nb.njit(RHS_SIG, cache=True)
def vdp_rhs(t, y, p, out):
    out[0] = y[1]
    out[1] = (1.0 - y[0] * y[0]) * y[1] - y[0] + 0.3 * math.cos(t)



def oscillator_system():
    return System(rhs=oscillator_rhs, jac=oscillator_jac, p=np.array([ZETA, OMEGA0, FORCE, OMEGA]),
                  state_names=("x", "v"), period=TWO_PI / OMEGA, name="forced damped oscillator")



def oscillator_exact(t, t0, x0, v0):
    """Closed form: steady response Re(X e^{i w t}) plus the decaying free motion from (t0, x0, v0)."""
    t = np.asarray(t, dtype=float)
    X = FORCE / (OMEGA0**2 - OMEGA**2 + 2j * ZETA * OMEGA0 * OMEGA)

    def xp(s):
        return (X * np.exp(1j * OMEGA * s)).real

    def vp(s):
        return (1j * OMEGA * X * np.exp(1j * OMEGA * s)).real

    wd = OMEGA0 * math.sqrt(1.0 - ZETA**2)
    sig = ZETA * OMEGA0
    c1 = x0 - xp(t0)
    c2 = (v0 - vp(t0) + sig * c1) / wd
    s = t - t0
    decay = np.exp(-sig * s)
    free = c1 * np.cos(wd * s) + c2 * np.sin(wd * s)
    dfree = wd * (-c1 * np.sin(wd * s) + c2 * np.cos(wd * s))
    x = xp(t) + decay * free
    v = vp(t) + decay * (dfree - sig * free)
    return np.stack([x, v], axis=-1)



X0, V0, T0 = 0.2, -0.1, 0.4



@pytest.mark.parametrize("solver", [Dopri5(rtol=1e-10, atol=1e-12), Dop853(rtol=1e-10, atol=1e-12),
                                    Rodas(rtol=1e-10, atol=1e-12)], ids=["dopri5", "dop853", "rodas"])
def test_generic_system_matches_exact_solution(solver):
    """A user-compiled System (not the rotor): samples at t0 + n T and dense output are exact.

    Reference: closed-form solution of the forced damped oscillator, period 2 pi / w, t0 = 0.4.
    Dense output within 1e-8 for all three (measured: DOPRI5 1e-10 with its extension of order 4,
    DOP853 5e-12 with its extension of order 7, RODAS 2e-10 with the cubic Hermite interpolant
    of the step ends; DOP853 with that Hermite interpolant measured 4e-5, its steps at rtol 1e-10
    being a quarter period long here).
    """
    s = oscillator_system()
    tr = integrate(s, np.array([X0, V0]), solver, transient=3, periods=5, output=Output(samples_per_period=10), t0=T0)
    assert tr.ok
    period = TWO_PI / OMEGA
    np.testing.assert_allclose(tr.sample_t, T0 + period * np.arange(4, 9), rtol=1e-15)
    np.testing.assert_allclose(tr.samples, oscillator_exact(tr.sample_t, T0, X0, V0), rtol=0, atol=1e-8)
    np.testing.assert_allclose(tr.dense, oscillator_exact(tr.dense_t, T0, X0, V0), rtol=0, atol=1e-8)



def test_dop853_dense_output_matches_scipys_on_one_step():
    """One DOP853 step of the forced Van der Pol oscillator, interpolated at 9 interior points.

    Reference: scipy's ``DOP853`` (its own implementation of Hairer's continuous extension) from
    the same state with the same first step, accepted by both at loose tolerances. Same method,
    same coefficients: the interpolants agree to rounding (1e-13), while the cubic Hermite
    interpolant of the step ends differs by ~1e-3 at this step size.
    """
    from scipy.integrate import DOP853

    def f(t, y):
        return np.array([y[1], (1 - y[0] ** 2) * y[1] - y[0] + 0.3 * math.cos(t)])

    h, t0, y0 = 0.6, 0.25, np.array([1.5, -0.4])
    s = System(rhs=vdp_rhs, jac=None, p=np.zeros(1), state_names=("x", "v"), period=h, name="forced Van der Pol")
    tr = integrate(s, y0, Dop853(rtol=1e-2, atol=1e-2, h0=h, hmax_per_period=1.0), transient=0, periods=1,
                   output=Output(samples_per_period=10), t0=t0)
    assert tr.ok and tr.n_accepted == 1 and tr.n_rejected == 0
    sp = DOP853(f, t0, y0, t0 + h, first_step=h, rtol=1e-2, atol=1e-2)
    sp.step()
    assert sp.status == "finished" and sp.t == t0 + h
    np.testing.assert_allclose(tr.y_final, sp.y, rtol=0, atol=1e-14)
    interior = tr.dense_t[:-1]
    ours = tr.dense[:-1]
    theirs = sp.dense_output()(interior).T
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-13)
    assert np.max(np.abs(ours - f_hermite(interior, t0, h, y0, f(t0, y0), sp.y, f(t0 + h, sp.y)))) > 1e-4



def f_hermite(t, t0, h, y0, f0, y1, f1):
    """Cubic Hermite interpolant of the step ends (independent of the package's)."""
    s = ((t - t0) / h)[:, None]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * y0 + h10 * h * f0 + h01 * y1 + h11 * h * f1



@pytest.mark.parametrize("method, expected", [("dopri5", 5.0), ("dop853", 8.0), ("rodas", 4.0)])
def test_dense_output_converges_with_the_order_of_its_interpolant(method, expected):
    """Dense output between the steps: DOPRI5 and DOP853 as fast as their steps, RODAS as a cubic.

    Reference: the closed form of the forced damped oscillator; uniform steps (20..160 per
    period, 8..32 for DOP853), interpolated at 7 points per period (none on a step end). DOPRI5's
    extension of order 4 and DOP853's of order 7 have local errors O(h^5) and O(h^8), the cubic
    Hermite interpolant (RODAS) O(h^4). Measured: 5.01, 8.09, 3.88.
    """
    s = oscillator_system()
    cls = {"dopri5": Dopri5, "dop853": Dop853, "rodas": Rodas}[method]
    N = [8, 10, 12, 16, 20, 24, 32] if method == "dop853" else [20, 28, 40, 57, 80, 113, 160]
    errs, steps = [], []
    for n in N:
        tr = integrate(s, np.array([X0, V0]), capped(cls, False)(int(n)), transient=0, periods=3,
                       output=Output(samples_per_period=7), t0=T0)
        errs.append(np.max(np.abs(tr.dense - oscillator_exact(tr.dense_t, T0, X0, V0))))
        steps.append(tr.n_accepted)
    errs = np.array(errs)
    assert errs.min() > 1e-14
    assert abs(observed_order(errs, np.array(steps)) - expected) < 0.5



@pytest.mark.parametrize("solver", [Rodas(rtol=1e-9, atol=1e-11), Auto(rtol=1e-9, atol=1e-11)], ids=["rodas", "auto"])
def test_system_without_jacobian_uses_finite_differences(solver):
    """jac=None: the implicit method runs on a forward-difference Jacobian and stays accurate.

    Reference: the same closed form; the analytic-Jacobian run takes about as many steps.
    """
    s = dataclasses.replace(oscillator_system(), jac=None)
    tr = integrate(s, np.array([X0, V0]), solver, transient=3, periods=5, t0=T0)
    assert tr.ok
    np.testing.assert_allclose(tr.samples, oscillator_exact(tr.sample_t, T0, X0, V0), rtol=0, atol=1e-7)
    ref = integrate(oscillator_system(), np.array([X0, V0]), solver, transient=3, periods=5, t0=T0)
    assert tr.n_accepted <= 1.2 * ref.n_accepted + 5
    if isinstance(solver, Rodas):
        assert tr.n_rhs > ref.n_rhs  # the differences cost n + 2 evaluations per Jacobian



@pytest.mark.parametrize("method, expected", [("rk4", 4.0), ("dopri5", 5.0), ("dop853", 8.0), ("rodas", 4.0)])
def test_classical_orders_on_a_smooth_problem(method, expected):
    """No kink: every method shows its classical order (RK4 4, DOPRI5 5, DOP853 8, RODAS 4 with df/dt).

    Reference: the closed form; observed order from uniform steps 20..160 per period (8..32 for
    DOP853, which reaches 4e-13 at 32), asserted within 0.3 of the classical order (0.5 for
    DOPRI5 and DOP853, whose local slopes scatter more on such problems: 4.7-5.3). Measured:
    RK4 3.94, DOPRI5 4.95, DOP853 8.23, RODAS 4.00.
    """
    s = oscillator_system()
    make = {"rk4": lambda N: RK4(steps_per_period=N), "dopri5": capped(Dopri5, False),
            "dop853": capped(Dop853, False), "rodas": capped(Rodas, False)}[method]
    N = np.array([8, 10, 12, 16, 20, 24, 32] if method == "dop853" else [20, 28, 40, 57, 80, 113, 160])
    errs, steps = [], []
    for n in N:
        tr = integrate(s, np.array([X0, V0]), make(int(n)), transient=0, periods=3, t0=T0)
        errs.append(np.max(np.abs(tr.samples[-1] - oscillator_exact(tr.sample_t[-1], T0, X0, V0))))
        steps.append(tr.n_accepted)
    errs = np.array(errs)
    assert errs.min() > 1e-13
    margin = 0.5 if method in ("dopri5", "dop853") else 0.3
    assert abs(observed_order(errs, np.array(steps)) - expected) < margin



def test_auto_explicit_choice_is_checked():
    with pytest.raises(ValueError, match="explicit"):
        Auto(explicit="rk45")
    with pytest.raises(ValueError, match="pi_beta"):
        Dop853(pi_beta=-0.1)

