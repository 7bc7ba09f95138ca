"""Transients that end when the Poincare samples repeat (``--transient auto``).

References: closed-form steady states of a forced damped linear oscillator
forced at 1/n of the sampling frequency, whose stroboscopic map has a period-n
orbit exactly, and whose free motion decays by the known factor
rho = exp(-2 pi zeta w0) per sampling period.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import pytest

from rotorrub.dynamics.integrate import Dopri5, Settle, integrate
from rotorrub.dynamics.integrate.settle import history_length, settled_period_n
from rotorrub.dynamics.system import RHS_SIG, System

ZETA, W0, F = 0.02, 1.7, 1.0
RHO = math.exp(-2.0 * math.pi * ZETA * W0)  # decay of the free motion per sampling period 2 pi


@nb.njit(RHS_SIG, cache=True)
def forced_rhs(t, y, p, out):
    """x'' + 2 zeta w0 x' + w0^2 x = F cos(w t); p = (zeta, w0, F, w)."""
    out[0] = y[1]
    out[1] = -2.0 * p[0] * p[1] * y[1] - p[1] * p[1] * y[0] + p[2] * math.cos(p[3] * t)


def system(w: float) -> System:
    return System(rhs=forced_rhs, jac=None, p=np.array([ZETA, W0, F, w]), state_names=("x", "v"), period=2 * math.pi)


def steady(w: float, t: np.ndarray) -> np.ndarray:
    X = F / (W0**2 - w**2 + 2j * ZETA * W0 * w)
    e = X * np.exp(1j * w * np.asarray(t))
    return np.stack([e.real, (1j * w * e).real], axis=-1)


SOLVER = Dopri5(rtol=1e-11, atol=1e-13)


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_settles_on_the_known_period_within_the_stated_bound(n):
    """Forcing at 1/n of the sampling rate: the transient ends on period n, close to the exact orbit.

    The module's promise: the remaining distance is at most tol * S * r / (1 - r), r = RHO**n the
    contraction over the n periods compared (factor 3 for the max norm of a spiralling decay).
    """
    w = 1.0 / n
    tol = 1e-6
    tr = integrate(system(w), np.array([1.0, 0.0]), SOLVER, transient=3000, periods=4 * n, settle=Settle(tol=tol))
    assert tr.ok
    assert tr.settled_order == n
    assert 0 < tr.transient < 3000
    exact = steady(w, tr.sample_t)
    scale = np.abs(tr.samples).max()
    r = RHO**n
    assert np.abs(tr.samples - exact).max() <= 3 * tol * scale * r / (1 - r)
    # the samples repeat with period n (and not with a shorter one unless n == 1)
    np.testing.assert_allclose(tr.samples[n:], tr.samples[:-n], atol=10 * tol * scale)
    if n > 1:
        assert np.abs(tr.samples[1:] - tr.samples[:-1]).max() > 1e-2 * scale


def test_tighter_tolerance_waits_longer_and_lands_closer():
    w = 0.5
    runs = [integrate(system(w), np.array([1.0, 0.0]), SOLVER, transient=5000, periods=4, settle=Settle(tol=tol))
            for tol in (1e-4, 1e-8)]
    errs = [np.abs(t.samples - steady(w, t.sample_t)).max() for t in runs]
    assert runs[0].transient < runs[1].transient
    assert errs[1] < 1e-3 * errs[0]
    # decay per period is RHO: 4 decades more take about log(1e4) / -log(RHO) periods more
    expected = math.log(1e4) / -math.log(RHO)
    assert runs[1].transient - runs[0].transient == pytest.approx(expected, rel=0.25)


def test_quasi_periodic_motion_never_settles():
    """Forcing at an irrational frequency: samples never repeat, the transient runs its full length."""
    tr = integrate(system(math.sqrt(2.0)), np.array([1.0, 0.0]), SOLVER, transient=300, periods=3, settle=Settle())
    assert tr.transient == 300 and tr.settled_order == 0


def test_period_above_max_order_is_not_claimed():
    tr = integrate(system(1.0 / 5), np.array([1.0, 0.0]), SOLVER, transient=800, periods=3, settle=Settle(max_order=4))
    assert tr.transient == 800 and tr.settled_order == 0


def test_min_transient_is_respected():
    tr = integrate(system(1.0), np.array([0.0, 0.0]), SOLVER, transient=800, periods=3, settle=Settle(tol=1e-3, min_transient=300))
    assert tr.settled_order == 1 and tr.transient >= 300


def test_settled_order_on_a_ring_buffer_that_wrapped():
    """The compiled check reads the ring buffer across its wrap-around."""
    size = history_length(16)
    hist = np.zeros((size, 2))
    cycle = np.array([[0.3, 1.0], [-0.5, 0.2], [0.9, -0.7]])
    count = 5 * size + 2  # the buffer has wrapped several times
    for j in range(1, count + 1):
        hist[(j - 1) % size] = cycle[j % 3] * (1 + 1e-9 * (j % 2))
    assert settled_period_n(hist, count, 16, 1e-6) == 3
    assert settled_period_n(hist, count, 2, 1e-6) == 0  # period 3 is above max_order 2
    assert settled_period_n(hist, count, 16, 1e-12) == 6  # the 1e-9 alternation resolved: 6 = lcm(3, 2)
    assert settled_period_n(hist, count, 16, 1e-10) == 0  # period 3 within 100 tol: ambiguous, not claimed as 6
    assert settled_period_n(hist, 10, 16, 1e-6) == 0  # too few samples for a period-3 window


def test_settle_rejects_bad_settings():
    for bad in ({"tol": 0.0}, {"tol": 2.0}, {"max_order": 0}, {"min_transient": -1}):
        with pytest.raises(ValueError):
            Settle(**bad)
