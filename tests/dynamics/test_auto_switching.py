"""AUTO's stiffness switching with hysteresis, on a problem with a closed-form solution.

The Prothero-Robinson equation y' = -lam(t) (y - cos t) - sin t has the solution
y = cos t from y(0) = 1 whatever lam(t) is, so the stiffness can be switched on and
off at will without changing the answer. Here lam(t) = L s(t) with
s = ((1 + cos(k t)) / 2)**8 (k stiff pulses per period 2 pi) until t1, and lam = L
from t1 on. References: the closed form (accuracy), the pulse count of the problem
(switches), RODAS alone on the same problem (cost), and the explicit method's
stability bound in closed form (the lasting stiffness must be handed to RODAS).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import pytest

from rotorrub.dynamics.integrate import Auto, Dop853, Rodas, integrate
from rotorrub.dynamics.system import JAC_SIG, RHS_SIG, System

TWO_PI = 2.0 * math.pi


@nb.njit(RHS_SIG, cache=True)
def pulsed_rhs(t, y, p, out):
    """p = (L, k, t1)."""
    s = (0.5 + 0.5 * math.cos(p[1] * t)) ** 8
    if t >= p[2]:
        s = 1.0
    out[0] = -p[0] * s * (y[0] - math.cos(t)) - math.sin(t)


@nb.njit(JAC_SIG, cache=True)
def pulsed_jac(t, y, p, J, dfdt):
    c = 0.5 + 0.5 * math.cos(p[1] * t)
    s = c**8
    ds = -4.0 * p[1] * math.sin(p[1] * t) * c**7
    if t >= p[2]:
        s = 1.0
        ds = 0.0
    J[0, 0] = -p[0] * s
    dfdt[0] = -p[0] * ds * (y[0] - math.cos(t)) - p[0] * s * math.sin(t) - math.cos(t)


L_STIFF, PULSES_PER_PERIOD, PULSED_PERIODS, STIFF_PERIODS = 1e4, 32, 3, 3


def pulsed_system() -> System:
    return System(rhs=pulsed_rhs, jac=pulsed_jac, p=np.array([L_STIFF, PULSES_PER_PERIOD, PULSED_PERIODS * TWO_PI]),
                  state_names=("y",), name="pulsed Prothero-Robinson")


@pytest.fixture(scope="module")
def runs():
    s = pulsed_system()
    n = PULSED_PERIODS + STIFF_PERIODS
    return {sol.name: integrate(s, np.array([1.0]), sol, transient=0, periods=n)
            for sol in (Auto(rtol=1e-7, atol=1e-9), Rodas(rtol=1e-7, atol=1e-9), Dop853(rtol=1e-7, atol=1e-9))}


def test_auto_is_accurate_whatever_it_switches(runs):
    """Every method keeps the closed form to 10 x rtol at the period ends (measured 4e-9 to 1.3e-8)."""
    for name, tr in runs.items():
        assert tr.ok, name
        assert np.max(np.abs(tr.samples[:, 0] - np.cos(tr.sample_t))) < 10 * 1e-7, name


def test_auto_does_not_follow_every_pulse(runs):
    """96 stiff pulses: switching on each would mean ~2 switches per pulse (the rule before the
    hysteresis made 193); a switch that did not pay makes the next one harder, so AUTO switches
    at most once per 8 pulses, and costs at most 1.5x the evaluations of RODAS alone (the better
    of the two methods here: DOP853 needs ~12x more)."""
    auto, rodas, dop853 = runs["auto"], runs["rodas"], runs["dop853"]
    assert rodas.n_rhs < dop853.n_rhs  # the premise: RODAS is the better method on this problem
    assert 1 <= auto.n_switches <= PULSES_PER_PERIOD * PULSED_PERIODS / 8
    assert auto.n_rhs <= 1.5 * rodas.n_rhs


def test_auto_hands_lasting_stiffness_to_rodas(runs):
    """From t1 on lam = L: stability-limited, DOP853 needs at least L * (time) / 6.1 steps (its
    real stability bound |h lam| <= ~6.1) there alone; AUTO, on RODAS, takes a fraction of that."""
    explicit_floor = L_STIFF * STIFF_PERIODS * TWO_PI / 6.1
    assert runs["dop853"].n_accepted > explicit_floor  # the premise, measured
    assert runs["auto"].n_accepted < 0.5 * explicit_floor
    assert runs["auto"].n_stiff_steps > 0.5 * runs["auto"].n_accepted
