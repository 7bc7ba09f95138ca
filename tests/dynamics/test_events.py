"""Events as a list and the output specification (rotorrub.dynamics.integrate.output), against closed forms."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import pytest

from rotorrub.dynamics.integrate import RK4, Crossing, Dop853, Dopri5, Output, Plane, Rodas, integrate
from rotorrub.dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, System

PERIODS = 3  # of 2 pi



@nb.njit(RHS_SIG, cache=True)
def oscillator_rhs(t, y, p, out):
    out[0] = y[1]
    out[1] = -y[0]



@nb.njit(JAC_SIG, cache=True)
def oscillator_jac(t, y, p, J, dfdt):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -1.0
    J[1, 1] = 0.0
    dfdt[0] = 0.0
    dfdt[1] = 0.0



@nb.njit(EVENTS_SIG, cache=True)
def oscillator_events(t, y, p, g):
    g[0] = y[0] - 0.5  # x = 1/2
    g[1] = y[0] + 0.5  # x = -1/2



def oscillator(events: bool = True) -> System:
    return System(rhs=oscillator_rhs, jac=oscillator_jac, p=np.zeros(1), state_names=("x", "v"),
                  events=oscillator_events if events else System.events, n_events=2 if events else 0,
                  period=2 * math.pi, name="harmonic oscillator")



def _times(t0: float, step: float, until: float) -> np.ndarray:
    n = int(math.floor((until - t0) / step)) + 1
    return t0 + step * np.arange(n)



ALL_UP = _times(5 * math.pi / 3, 2 * math.pi, PERIODS * 2 * math.pi)  # x = 1/2, x increasing



ALL_DOWN = _times(math.pi / 3, 2 * math.pi, PERIODS * 2 * math.pi)  # x = 1/2, x decreasing



V_LEVEL = 0.3  # the plane (0, 1) . y = 0.3: v = -sin t = 0.3 at t = pi + asin(0.3) and 2 pi - asin(0.3), ...



V_CROSS = np.sort(np.concatenate([_times(math.pi + math.asin(V_LEVEL), 2 * math.pi, PERIODS * 2 * math.pi),
                                  _times(2 * math.pi - math.asin(V_LEVEL), 2 * math.pi, PERIODS * 2 * math.pi)]))



@pytest.mark.parametrize("solver", [Dopri5(rtol=1e-10, atol=1e-12), Dop853(rtol=1e-10, atol=1e-12), Rodas(rtol=1e-9, atol=1e-11)],
                         ids=["dopri5", "dop853", "rodas"])
def test_several_events_in_one_run_are_each_located_and_recorded(solver):
    """The system's two events and a plane of the output: each crossing at its closed-form time, on its surface."""
    out = Output(crossings=(
        Crossing(0, direction=+1),
        Crossing(1, direction=0),
        Crossing(Plane((0.0, 1.0), V_LEVEL), direction=0),
    ))
    tr = integrate(oscillator(), np.array([1.0, 0.0]), solver, transient=0, periods=PERIODS, output=out)
    assert tr.ok
    t_up, y_up = tr.crossings(0)
    np.testing.assert_allclose(t_up, ALL_UP, atol=1e-7)
    np.testing.assert_allclose(y_up[:, 0], 0.5, atol=1e-8)
    assert (y_up[:, 1] > 0).all()  # increasing x
    t_half, y_half = tr.crossings(1)  # x = -1/2 both ways: t = 2 pi / 3, 4 pi / 3 each period
    expected = np.sort(np.concatenate([_times(2 * math.pi / 3, 2 * math.pi, 6 * math.pi), _times(4 * math.pi / 3, 2 * math.pi, 6 * math.pi)]))
    np.testing.assert_allclose(t_half, expected, atol=1e-7)
    np.testing.assert_allclose(y_half[:, 0], -0.5, atol=1e-8)
    t_v, y_v = tr.crossings(2)  # the plane is event 2, after the system's two
    np.testing.assert_allclose(t_v, V_CROSS, atol=1e-7)
    np.testing.assert_allclose(np.abs(y_v[:, 0]), math.sqrt(1 - V_LEVEL**2), atol=1e-8)
    np.testing.assert_allclose(y_v[:, 1], V_LEVEL, atol=1e-9)
    assert np.all(np.diff(tr.crossing_t) > 0)  # one list, in time order
    # Every event is located, recorded or not: the x = 1/2 downward crossings were retaken too.
    assert tr.n_events >= len(ALL_UP) + len(ALL_DOWN) + len(expected) + len(V_CROSS)



def test_recording_an_event_does_not_change_the_trajectory():
    """The system's events are located (and refined onto their zeros) whether recorded or not: the same steps, bit for bit."""
    solver = Dopri5(rtol=1e-9, atol=1e-11)
    plain = integrate(oscillator(), np.array([1.0, 0.0]), solver, transient=0, periods=PERIODS)
    recorded = integrate(oscillator(), np.array([1.0, 0.0]), solver, transient=0, periods=PERIODS,
                         output=Output(crossings=(Crossing(0), Crossing(1))))
    assert plain.crossing_t.size == 0 and recorded.crossing_t.size == 4 * PERIODS
    assert recorded.n_accepted == plain.n_accepted and recorded.n_rhs == plain.n_rhs and recorded.n_events == plain.n_events
    np.testing.assert_array_equal(recorded.y_final, plain.y_final)
    np.testing.assert_array_equal(recorded.samples, plain.samples)



@nb.njit(MONITOR_SIG, cache=True)
def straddle_monitor(t, dt, y_old, y_new, p, acc, record):
    """acc[0]: the largest overshoot of a step whose ends lie on both sides of x = 1/2 (0 if none straddles)."""
    g_old = y_old[0] - 0.5
    g_new = y_new[0] - 0.5
    if g_old * g_new < 0.0:
        acc[0] = max(acc[0], min(abs(g_old), abs(g_new)))
    return 0



def test_a_step_ends_on_the_kink_not_next_to_it():
    """A zero found on the step's Hermite interpolant is off by that interpolant's error (~1e-6 of x on DOP853's
    long steps here); the retaken step is checked again, so no accepted step crosses x = 1/2 by more than the
    event tolerance (1e-9 of a period in time, |v| <= 1: 7e-9 in x)."""
    system = System(rhs=oscillator_rhs, jac=oscillator_jac, p=np.zeros(1), state_names=("x", "v"), events=oscillator_events,
                    n_events=2, monitor=straddle_monitor, acc_init=(0.0,), period=2 * math.pi)
    for solver in (Dop853(rtol=1e-6, atol=1e-9), Dopri5(rtol=1e-6, atol=1e-9), Rodas(rtol=1e-6, atol=1e-9)):
        tr = integrate(system, np.array([1.0, 0.0]), solver, transient=0, periods=PERIODS)
        assert tr.ok and tr.n_events >= 4 * PERIODS
        assert tr.acc[0] < 2e-8, (solver, tr.acc[0])



def test_a_stopping_crossing_ends_the_run_with_status_done():
    out = Output(crossings=(Crossing(Plane((0.0, 1.0)), direction=+1, max_points=2, stop=True),))
    tr = integrate(oscillator(events=False), np.array([1.0, 0.0]), Dopri5(rtol=1e-10, atol=1e-12), transient=0, periods=PERIODS,
                   output=out)
    # v = -sin t increases through 0 at t = pi, 3 pi.
    assert tr.status == "done"
    np.testing.assert_allclose(tr.crossing_t, [math.pi, 3 * math.pi], atol=1e-8)
    assert 3 * math.pi - 1e-8 <= tr.t_end < 3 * math.pi + 0.2  # at the end of the step that holds the crossing
    assert np.isnan(tr.samples[-1]).all()  # stopped before the last period



def test_a_start_on_the_plane_is_not_a_crossing():
    out = Output(crossings=(Crossing(Plane((0.0, 1.0)), direction=0, max_points=1),))
    tr = integrate(oscillator(events=False), np.array([1.0, 1e-18]), Dopri5(rtol=1e-10, atol=1e-12), transient=0, periods=1,
                   output=out)
    assert tr.crossing_t == pytest.approx([math.pi], abs=1e-8)



def test_without_event_location_a_crossing_is_the_interpolant_at_the_zero():
    """RK4 never retakes a step: a crossing is found on the step's cubic Hermite interpolant (error O(h^4))."""
    out = Output(crossings=(Crossing(0),))
    for steps, tol in ((64, 2e-5), (256, 1e-7)):
        tr = integrate(oscillator(), np.array([1.0, 0.0]), RK4(steps_per_period=steps), transient=0, periods=PERIODS, output=out)
        assert tr.ok and tr.n_events == 0
        t, y = tr.crossings(0)
        np.testing.assert_allclose(t, np.sort(np.concatenate([ALL_UP, ALL_DOWN])), atol=tol)
        np.testing.assert_allclose(y[:, 0], 0.5, atol=tol)



def test_crossings_are_recorded_only_after_the_transient():
    out = Output(crossings=(Crossing(0, direction=-1),))
    tr = integrate(oscillator(), np.array([1.0, 0.0]), Dopri5(rtol=1e-10, atol=1e-12), transient=1, periods=2, output=out)
    np.testing.assert_allclose(tr.crossings(0)[0], ALL_DOWN[1:], atol=1e-7)



@pytest.mark.parametrize("solver", [Dopri5(rtol=1e-4, atol=1e-6), Rodas(rtol=1e-4, atol=1e-6)], ids=["dopri5", "rodas"])
def test_extremes_are_those_of_the_interpolant_not_of_the_step_ends(solver):
    """Loose tolerance, few steps a period: the step ends miss x's extremes, the interpolant's extremes do not."""
    tr = integrate(oscillator(events=False), np.array([0.0, 1.0]), solver, transient=0, periods=PERIODS,
                   output=Output(samples_per_period=0, extremes=True))
    assert tr.ok and tr.extremes.shape == (2, 2)
    steps_per_period = tr.n_accepted / PERIODS
    step_end_miss = 1.0 - math.cos(math.pi / steps_per_period)  # the worst a sampling at the step ends can do
    assert steps_per_period < 40 and step_end_miss > 3e-3
    np.testing.assert_allclose(tr.extremes[0], [-1.0, -1.0], atol=2e-3)
    np.testing.assert_allclose(tr.extremes[1], [1.0, 1.0], atol=2e-3)
    assert np.abs(np.abs(tr.extremes) - 1.0).max() < 0.5 * step_end_miss
    assert integrate(oscillator(events=False), np.array([0.0, 1.0]), solver, transient=0, periods=1).extremes is None



def test_bad_output_specifications_are_refused():
    with pytest.raises(ValueError, match="event"):
        integrate(oscillator(), np.array([1.0, 0.0]), Dopri5(), transient=0, periods=1, output=Output(crossings=(Crossing(2),)))
    with pytest.raises(ValueError, match="twice"):
        Output(crossings=(Crossing(0), Crossing(0))).event_tables(2, 2)
    with pytest.raises(ValueError, match="normal"):
        integrate(oscillator(), np.array([1.0, 0.0]), Dopri5(), transient=0, periods=1,
                  output=Output(crossings=(Crossing(Plane((1.0, 0.0, 0.0))),)))
    with pytest.raises(ValueError, match="normal"):
        Plane((0.0, 0.0))
    with pytest.raises(ValueError, match="direction"):
        Crossing(0, direction=2)
    with pytest.raises(ValueError, match="max_points"):
        Crossing(0, max_points=0)
    with pytest.raises(ValueError, match="samples_per_period"):
        Output(samples_per_period=-1)



def test_the_removed_keyword_spellings_are_refused():
    """Renamed outright (CHANGELOG.md): ``integrate(dense_per_period=K)`` is ``output=Output(samples_per_period=K)``,
    ``poincare_section(transient=T)`` is ``t_transient=T``."""
    from rotorrub.dynamics.section import poincare_section

    with pytest.raises(TypeError, match="dense_per_period"):
        integrate(oscillator(), np.array([1.0, 0.0]), Dopri5(), transient=0, periods=2, dense_per_period=8)
    with pytest.raises(TypeError, match="transient"):
        poincare_section(lambda t, y, p: -y, [1.0, 0.0], normal=[0.0, 1.0], n_points=3, transient=1.0)

