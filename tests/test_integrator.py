"""The compiled integrators (DOPRI5, RODAS, RK4) against independent references.

References used:

* scipy's ``solve_ivp(method="DOP853")`` at rtol = atol = 1e-13 driving the independent
  ``reference_model.reference_rhs`` (plain Python, written from MODEL.md), restarted
  at every contact crossing (terminal events), so scipy never steps over the kink;
* the theory of convergence orders: a method of order q keeps it only if no step
  straddles the kink of the right-hand side. The rub force is continuous with a
  jump in its derivative, so y is C^1 with a jump in y''. A step straddling the
  kink at a fraction s of the step integrates max(0, t - t*) inexactly, an error
  homogeneous of degree 2 in (h, s h): local error O(h^2) at a fixed number of
  crossings per period, hence a *global* order 2 (noisy, as s varies with h).
  With the step ends placed on the kink the classical orders return
  (DOPRI5 5, RODAS 4);
* closed-form solutions of a forced damped linear oscillator, compiled by the test
  as a generic ``rotorrub.dynamics.system.System`` (the integrator is not rotor specific).
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numba as nb
import numpy as np
import pytest
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).parent))
from reference_model import reference_rhs

from rotorrub.dynamics.integrate import RK4, Auto, Dop853, Dopri5, Output, Rodas, integrate
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params
from rotorrub.dynamics.system import JAC_SIG, RHS_SIG, System

TWO_PI = 2.0 * math.pi


def scipy_piecewise(params, speed, y0, t_ends, rtol=1e-12, atol=1e-12):
    """DOP853 on reference_rhs, restarted exactly on every disk-stator contact crossing.

    Each leg ends on a zero of r^2 - 1 (terminal event, direction chosen from the side the
    trajectory is on, so the restart point itself is never taken for a new crossing) or on the
    requested time. Returns the states at ``t_ends`` and the number of crossings.
    """
    rigid_stator = params.stator == "rigid"

    def gap(t, y):
        dx = y[0] - (0.0 if rigid_stator else y[8])
        dy = y[2] - (0.0 if rigid_stator else y[10])
        return dx * dx + dy * dy - 1.0

    def f(t, y):
        return reference_rhs(t, y, params, speed)

    t, y = 0.0, np.array(y0, dtype=float)
    inside = gap(t, y) <= 0.0
    out, crossings = [], 0
    for t_end in t_ends:
        while t < t_end:
            def event(t, y):
                return gap(t, y)

            event.terminal = True
            event.direction = 1.0 if inside else -1.0
            sol = solve_ivp(f, (t, t_end), y, method="DOP853", rtol=rtol, atol=atol, events=event)
            assert sol.status >= 0, sol.message
            if sol.status == 1:
                t, y = float(sol.t_events[0][0]), sol.y_events[0][0]
                inside = not inside
                crossings += 1
            else:
                t, y = float(sol.t[-1]), sol.y[:, -1]
        out.append(y.copy())
    return np.array(out), crossings


def settled_state(params, speed, transient):
    """A state on (or near) the attractor, used only as an initial condition."""
    tr = integrate(rotor_system(params, speed), np.zeros(params.n_states), Dopri5(rtol=1e-10, atol=1e-12),
                   transient=transient, periods=1)
    assert tr.ok
    return tr.samples[0].copy()


@pytest.fixture(scope="module")
def case255():
    """paper-rigid at 255 rad/s (period-1 with rub, stiff film): scipy reference over 3 periods.

    At rtol = atol = 1e-13 it agrees with the compiled DOPRI5 at rtol 1e-13 to 3e-13 (and with
    scipy at 1e-12 to 4e-12), which bounds its own error for the order study below.
    """
    p = load_params("paper-rigid")
    y0 = settled_state(p, 255.0, 20)
    ref, crossings = scipy_piecewise(p, 255.0, y0, [TWO_PI, 2 * TWO_PI, 3 * TWO_PI], rtol=1e-13, atol=1e-13)
    assert crossings >= 6  # enters and leaves contact every period
    return p, y0, ref


@pytest.fixture(scope="module")
def case700_pinned():
    """Pinned journal at 700 rad/s, h = 0.11 mm: non-stiff Jeffcott rotor rubbing ~3/4 of the time."""
    p = load_params("paper-rigid", bearing="rigid")
    y0 = settled_state(p, 700.0, 80)
    ref, crossings = scipy_piecewise(p, 700.0, y0, [TWO_PI, 2 * TWO_PI], rtol=1e-13, atol=1e-13)
    assert crossings == 4
    return p, y0, ref


# ------------------------------------------------------- (a) against scipy


@pytest.mark.parametrize("solver", [Dopri5(rtol=1e-10, atol=1e-12), Dop853(rtol=1e-10, atol=1e-12),
                                    Rodas(rtol=1e-10, atol=1e-12)], ids=["dopri5", "dop853", "rodas"])
def test_compiled_methods_match_scipy_dop853(case255, solver):
    """State after 1, 2, 3 periods with contact equals scipy DOP853 (rtol = atol = 1e-13) within 1e-9.

    Both sides are global errors of tolerance-controlled runs; 1e-9 is ten times the compiled
    rtol (measured: DOPRI5 1.6e-11, RODAS 1.1e-11).
    """
    p, y0, ref = case255
    tr = integrate(rotor_system(p, 255.0), y0, solver, transient=0, periods=3)
    assert tr.ok and tr.n_events >= 6
    np.testing.assert_allclose(tr.samples, ref, rtol=0, atol=1e-9)


# -------------------------------------------------- (b) convergence orders


def observed_order(errors, steps):
    """Least-squares slope of -log(error) against log(number of steps)."""
    return -np.polyfit(np.log(steps), np.log(errors), 1)[0]


def uniform_step_study(system, y0, ref_end, make_solver, steps_per_period, periods=2):
    errs, steps = [], []
    for N in steps_per_period:
        tr = integrate(system, y0, make_solver(int(N)), transient=0, periods=periods)
        assert tr.ok
        errs.append(np.max(np.abs(tr.samples[-1] - ref_end)))
        steps.append(tr.n_accepted)
    return np.array(errs), np.array(steps)


def capped(cls, locate):
    """An adaptive method forced to (nearly) uniform steps: tolerance never binds, hmax does.

    The tolerance 1e3 is beyond what the solver objects accept from a user (rtol <= 1e-2: it
    controls nothing); an order study wants exactly that, so it is set past the validation.
    """
    def make(N):
        solver = cls(hmax_per_period=1.0 / N, locate_events=locate)
        object.__setattr__(solver, "rtol", 1e3)
        object.__setattr__(solver, "atol", 1e3)
        return solver

    return make


N_LOCATED = np.geomspace(60, 300, 9)  # DOPRI5 with location reaches ~1e-11 at 300 steps/period
N_WIDE = np.geomspace(60, 2000, 25)  # order-2 errors are noisy: fit over a factor 33
N_RODAS = np.geomspace(60, 600, 12)  # RODAS (order 4) reaches ~7e-11 at 600 steps per period


def test_dopri5_with_event_location_keeps_order_5(case700_pinned):
    """DOPRI5 with step ends on the contact surface: observed order 5 +- 0.5 on a rubbing orbit.

    Measured 5.05 (N = 60..300 steps per period, errors 6e-8..2e-11).
    """
    p, y0, ref = case700_pinned
    s = rotor_system(p, 700.0)
    errs, steps = uniform_step_study(s, y0, ref[-1], capped(Dopri5, True), N_LOCATED)
    assert errs.min() > 1e-12  # above the reference's own error
    assert abs(observed_order(errs, steps) - 5.0) < 0.5


def test_dop853_with_event_location_keeps_its_high_order(case700_pinned):
    """DOP853 with step ends on the contact surface: observed order > 7 on the rubbing orbit.

    The surface is located on the cubic Hermite interpolant and the step retaken until it ends on
    the zero (:mod:`rotorrub.dynamics.integrate.driver`), so no step straddles the kink. Measured 8.4
    (N = 10..30 steps per period, errors 3e-8..2e-11; at 40 the error meets the reference's
    7e-13). With a single retake the crossing stayed off by the interpolant's error: errors
    4e-8 at N = 20, 400 times larger. Without location the error stays above 1e-6.
    """
    p, y0, ref = case700_pinned
    s = rotor_system(p, 700.0)
    N = np.geomspace(10, 30, 7)
    errs, steps = uniform_step_study(s, y0, ref[-1], capped(Dop853, True), N)
    assert errs.min() > 1e-12  # above the reference's own error
    assert observed_order(errs, steps) > 7.0
    raw, _ = uniform_step_study(s, y0, ref[-1], capped(Dop853, False), N)
    assert raw.min() > 1e-8 > errs[-3:].max()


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


@pytest.mark.parametrize("method", ["dopri5", "rodas", "rk4"])
def test_without_event_location_order_drops_to_2(case700_pinned, method):
    """Steps straddling the kink: observed order ~2 whatever the method's order (theory above).

    Asserted 1.3 < q < 3.0, i.e. clearly below 4/5 and consistent with 2 given the scatter of a
    fit over kink positions that vary with h (measured: DOPRI5 1.95, RODAS 1.82, RK4 2.22).
    """
    p, y0, ref = case700_pinned
    s = rotor_system(p, 700.0)
    make = {"dopri5": capped(Dopri5, False), "rodas": capped(Rodas, False),
            "rk4": lambda N: RK4(steps_per_period=N)}[method]
    errs, steps = uniform_step_study(s, y0, ref[-1], make, N_WIDE)
    q = observed_order(errs, steps)
    assert 1.3 < q < 3.0


def test_event_location_gains_orders_of_magnitude(case700_pinned):
    """At equal (uniform) step count DOPRI5 with location is >= 100x more accurate (measured 300-4600x).

    Theory: h^5 against h^2 at N = 150..300 steps per period."""
    p, y0, ref = case700_pinned
    s = rotor_system(p, 700.0)
    N = np.array([150, 200, 300])
    e_loc, _ = uniform_step_study(s, y0, ref[-1], capped(Dopri5, True), N)
    e_raw, _ = uniform_step_study(s, y0, ref[-1], capped(Dopri5, False), N)
    assert np.all(e_raw > 100.0 * e_loc)


def order4_spread(errs, steps):
    """max / min of err * steps^4: ~1-2 for a method converging at order 4, huge if not."""
    c = errs * steps.astype(float) ** 4
    return c.max() / c.min()


def test_rodas_with_event_location_keeps_order_4(case700_pinned):
    """RODAS with step ends on the contact surface should keep its order 4.

    Asserted: fitted order > 3.5 and err * steps^4 constant within a factor 10 over N = 60..600
    steps per period (with a correct Jacobian the errors run 8e-7..7e-11, far above the
    reference's ~1e-12).

    This guards the driver's one-sided Jacobian at a located surface. Without it (Jacobian
    taken at the step's start point, which lies within the interpolant's error of the surface
    on either side) a step could get the rub Jacobian of the wrong side; a Rosenbrock step
    with a wrong Jacobian is only first-order accurate locally, and the measured order was
    1.6, with errors jumping between ~1e-10 and ~1e-7 from one N to the next.
    """
    p, y0, ref = case700_pinned
    s = rotor_system(p, 700.0)
    errs, steps = uniform_step_study(s, y0, ref[-1], capped(Rodas, True), N_RODAS)
    assert observed_order(errs, steps) > 3.5
    assert order4_spread(errs, steps) < 10.0


def test_dopri5_order_on_the_stiff_oil_film_orbit(case255):
    """Full model at 255 rad/s (oil film, rub): DOPRI5 with location converges at order ~5.

    3500-7000 steps per period: h |lambda| = 0.9-0.44 for the film's fastest eigenvalue (~ -495
    per tau, MODEL.md section 8). The stiff component is not yet asymptotic there and its error
    falls faster than h^5, so the slope approaches 5 from above (measured 5.47; 5.7 on
    2500-5000). Asserted 4.5 < q < 6.0: order 5, and far from the order 2 of an unlocated kink.
    Smallest error 3.5e-12, ten times the reference's uncertainty (3e-13).
    """
    p, y0, ref = case255
    s = rotor_system(p, 255.0)
    errs, steps = uniform_step_study(s, y0, ref[0], capped(Dopri5, True), np.geomspace(3500, 7000, 7), periods=1)
    assert errs.min() > 3e-12
    assert 4.5 < observed_order(errs, steps) < 6.0


def tolerance_sweep(system, y0, ref_end, locate, rtols, periods=2):
    rows = []
    for rtol in rtols:
        tr = integrate(system, y0, Dopri5(rtol=rtol, atol=1e-2 * rtol, locate_events=locate),
                       transient=0, periods=periods)
        assert tr.ok
        rows.append((tr.n_accepted, np.max(np.abs(tr.samples[-1] - ref_end))))
    return np.array(rows)


def test_adaptive_dopri5_work_precision(case700_pinned):
    """Adaptive DOPRI5, rtol 1e-5..1e-11: with location error ~ steps^-5 and tracks rtol;
    without it the error is much larger at the same tolerance.

    Theory: with location, local error ~ rtol per step and steps ~ rtol^(-1/5), so error vs
    steps has slope 5 (asserted 4.4-5.6; measured 5.18) and global error ~ rtol (asserted
    error < 5 rtol; measured 1.0-2.1 rtol). Without location the controller catches part of the
    kink error through rejections (so the work-precision slope only drops to ~4.1, measured,
    not asserted) but leaves the error uncontrolled: geometric-mean error ratio at
    rtol <= 1e-7 measured 37, asserted > 5.
    """
    p, y0, ref = case700_pinned
    s = rotor_system(p, 700.0)
    rtols = np.geomspace(1e-5, 1e-11, 13)
    loc = tolerance_sweep(s, y0, ref[-1], True, rtols)
    raw = tolerance_sweep(s, y0, ref[-1], False, rtols)
    assert 4.4 < observed_order(loc[:, 1], loc[:, 0]) < 5.6
    assert np.all(loc[:, 1] < 5.0 * rtols)
    tight = rtols <= 1e-7
    ratio = np.exp(np.mean(np.log(raw[tight, 1] / loc[tight, 1])))
    assert ratio > 5.0


# ------------------------------------------------- (c) exact sample times


def test_poincare_samples_are_at_exactly_two_pi_n(case255):
    """Samples are the state at tau = 2 pi n: equal to scipy legs that *end* at 2 pi n.

    Resolving power: the state moves by |dy/dtau| ~ 1 per unit tau, so agreement to 1e-9 pins the
    sample time to ~1e-9. Shifting the reference by 1e-6 in tau must break the agreement.
    """
    p, y0, ref = case255
    s = rotor_system(p, 255.0)
    tr = integrate(s, y0, Dopri5(rtol=1e-11, atol=1e-13), transient=0, periods=3, output=Output(samples_per_period=7))
    np.testing.assert_array_equal(tr.sample_t, TWO_PI * np.arange(1, 4))
    np.testing.assert_allclose(tr.samples, ref, rtol=0, atol=1e-9)
    # the last dense point of each period is the sample itself
    np.testing.assert_allclose(tr.dense[6::7], tr.samples, rtol=0, atol=1e-14)

    speed = np.max(np.abs(reference_rhs(TWO_PI, ref[0], p, 255.0)))
    shifted = ref[0] + 1e-6 * reference_rhs(TWO_PI, ref[0], p, 255.0)
    assert np.max(np.abs(tr.samples[0] - shifted)) > 0.5e-6 * speed


def test_samples_after_a_transient_equal_a_run_stopped_there(case255):
    """transient=T, periods=P gives at row i the state of a run from tau=0 that stops at 2pi(T+i+1).

    Reference: scipy legs ending at those times (first three periods), and a compiled run with
    t0 shifted so that the sample times are 2 pi n + t0.
    """
    p, y0, ref = case255
    s = rotor_system(p, 255.0)
    tr = integrate(s, y0, Dopri5(rtol=1e-11, atol=1e-13), transient=1, periods=2)
    np.testing.assert_array_equal(tr.sample_t, TWO_PI * np.array([2.0, 3.0]))
    np.testing.assert_allclose(tr.samples, ref[1:], rtol=0, atol=1e-9)


# --------------------------------------------------- (d) rejected steps


def test_few_rejections_with_contact_location_at_361():
    """361 rad/s (chaotic, rubbing ~85% of the time): rejected + event-retaken trials < 10% of steps.

    Measured 299 rejections in 66,487 accepted steps (0.45%), 123 located crossings.
    """
    p = load_params("paper-rigid")
    tr = integrate(rotor_system(p, 361.0), np.zeros(8), Dopri5(rtol=1e-8, atol=1e-10, locate_events=True),
                   transient=30, periods=30)
    assert tr.ok
    assert tr.n_events > 30 and tr.acc[2] > 0.0  # it does cross the contact surface, often
    assert tr.n_rejected < 0.1 * tr.n_accepted


# ------------------------------------- generic system with exact solution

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


@pytest.mark.parametrize("preset, overrides", [("paper-rigid", {}), ("paper-stator", {}), ("paper-rigid", {"bearing": "rigid", "h": 0.01})])
def test_reduced_second_order_solve_matches_full_lu(preset, overrides):
    """RODAS's half-size linear solve for (position, velocity) pairs against the full n x n LU.

    Same method, two independent linear-algebra paths: the trajectories must agree to
    rounding amplified over a few periods (a wrong reduction changes the stages at O(1)).
    """
    p = load_params(preset, **overrides)
    s = rotor_system(p, 150.0)
    assert s.second_order
    full = dataclasses.replace(s, second_order=False)
    sol = Rodas(rtol=1e-10, atol=1e-12)
    y0 = np.zeros(p.n_states)
    a = integrate(s, y0, sol, transient=0, periods=4)
    b = integrate(full, y0, sol, transient=0, periods=4)
    assert a.status == b.status == "ok"
    np.testing.assert_allclose(a.samples, b.samples, rtol=0, atol=1e-9)


@pytest.mark.parametrize("explicit", ["dop853", "dopri5"])
def test_auto_hands_the_stiff_film_to_rodas(explicit):
    """AUTO at 100 rad/s (stiff oil film) runs a large share of its steps with RODAS and stays accurate;
    at 1500 rad/s (film not stiff) it never leaves the explicit method.

    Reference: RODAS at rtol 1e-11 over the same 5 periods from rest. Measured (rtol 1e-7):
    DOP853 part 51 % RODAS steps, 11 switches, error 4e-8; DOPRI5 part 40 %, 9 switches, 5e-8.
    """
    p = load_params("paper-rigid")
    y0 = np.zeros(8)
    ref = integrate(rotor_system(p, 100.0), y0, Rodas(rtol=1e-11, atol=1e-13), transient=0, periods=5)
    low = integrate(rotor_system(p, 100.0), y0, Auto(rtol=1e-7, atol=1e-9, explicit=explicit), transient=0, periods=5)
    assert low.ok and low.n_switches >= 2 and low.n_stiff_steps > 0.25 * low.n_accepted
    np.testing.assert_allclose(low.samples, ref.samples, rtol=0, atol=1e-6)
    high = integrate(rotor_system(p, 1500.0), y0, Auto(rtol=1e-7, atol=1e-9, explicit=explicit), transient=0, periods=5)
    assert high.ok and high.n_switches == 0 and high.n_stiff_steps == 0


def test_auto_explicit_choice_is_checked():
    with pytest.raises(ValueError, match="explicit"):
        Auto(explicit="rk45")
    with pytest.raises(ValueError, match="pi_beta"):
        Dop853(pi_beta=-0.1)
