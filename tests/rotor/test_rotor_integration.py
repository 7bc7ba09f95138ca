"""The compiled integrators (DOPRI5, RODAS, RK4) against independent references. (on the rotor)"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from shared_checks import capped
from reference_model import reference_rhs
from scipy.integrate import solve_ivp

from rotorrub.dynamics.integrate import RK4, Auto, Dop853, Dopri5, Output, Rodas, integrate
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params
from rotorrub.rotor.models.model import rotor_model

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
    tr = integrate(rotor_system(params, speed), np.zeros(rotor_model(params).n_states), Dopri5(rtol=1e-10, atol=1e-12),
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
    per tau, docs/model.md section 8). The stiff component is not yet asymptotic there and its error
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
    y0 = np.zeros(rotor_model(p).n_states)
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

