"""Pinned journal, no rub: the disk is a linear Jeffcott rotor with a closed-form orbit.

With the journal held at the bearing centre (``bearing="rigid"``) and a clearance
h = 10 mm that the disk never reaches, docs/model.md section 2 reduces to

    m1 x'' + c1 x' + k x = m1 em W^2 cos(W t) + k r0 cos(W t - beta)
    m1 y'' + c1 y' + k y = m1 em W^2 sin(W t) + k r0 sin(W t - beta) - m1 g

With z = x + i y this is m1 z'' + c1 z' + k z = (m1 em W^2 + k r0 e^{-i beta}) e^{i W t} - i m1 g,
whose steady state is

    z(t) = A e^{i W t} - i m1 g / k,   A = (m1 em W^2 + k r0 e^{-i beta}) / (k - m1 W^2 + i c1 W).

Free motion decays as exp(-c1 t / (2 m1)) = exp(-c1 tau / (2 m1 W)); the transient
below is chosen from that rate so that a start from rest has decayed by 1e-11.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.integrate import Dopri5, Output, Rodas, integrate
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params

from reference_model import closed_form

H = 0.01  # rub clearance [m], far beyond the orbit
OMEGA_N = math.sqrt(2.5e7 / 32.0)  # 883.9 rad/s, the disk's critical speed with the journal pinned


def settle_periods(p, W, factor=1e-11):
    rate_per_period = 2.0 * math.pi * p.c1 / (2.0 * p.m1 * W)
    return int(math.ceil(math.log(1.0 / factor) / rate_per_period))


@pytest.mark.parametrize("W", [300.0, 700.0, OMEGA_N, 1000.0, 2000.0])
def test_poincare_and_dense_orbit_match_closed_form(W):
    """Poincare samples and dense output from rest vs the closed-form Jeffcott steady state.

    Reference: closed form above (module docstring). Also checks the orbit never reached the
    clearance (so no rub force acted) and that near the critical speed the response is the
    resonant one (|A| = unbalance + bow force over c1 W).
    """
    p = load_params("paper-rigid", bearing="rigid", h=H)
    s = rotor_system(p, W)
    T = settle_periods(p, W)
    tr = integrate(s, np.zeros(8), Dopri5(rtol=1e-11, atol=1e-14), transient=T, periods=4, output=Output(samples_per_period=16))
    assert tr.ok
    exact, amp, sag = closed_form(p, W, tr.sample_t)
    scale = amp + sag
    np.testing.assert_allclose(tr.sample_t, 2 * np.pi * (T + np.arange(1, 5)), rtol=1e-15)
    np.testing.assert_allclose(tr.samples[:, :4], exact, rtol=0, atol=1e-8 * scale)
    np.testing.assert_array_equal(tr.samples[:, 4:], 0.0)  # pinned journal

    dense_exact, _, _ = closed_form(p, W, tr.dense_t)
    # cubic Hermite dense output: error ~ h^4/384 |y''''| ~ 1e-8 for the ~200-500 steps per period taken here
    np.testing.assert_allclose(tr.dense[:, :4], dense_exact, rtol=0, atol=1e-7 * scale)

    assert tr.acc[0] < 1.0  # max |disk| / h: never touched the stator
    assert tr.acc[2] == 0.0  # no time in contact
    if W == OMEGA_N:
        resonant = abs(p.m1 * p.em * W**2 + p.k * p.r0 * np.exp(-1j * p.beta)) / (p.c1 * W) / p.h
        assert amp == pytest.approx(resonant, rel=1e-12)
        radius = np.hypot(tr.samples[:, 0], tr.samples[:, 2] + sag)
        np.testing.assert_allclose(radius, resonant, rtol=1e-7)


def test_rodas_on_the_jeffcott_rotor():
    """Same closed form with the Rosenbrock method (uses the analytic Jacobian and df/dtau)."""
    p = load_params("paper-rigid", bearing="rigid", h=H)
    W = 700.0
    T = settle_periods(p, W)
    tr = integrate(rotor_system(p, W), np.zeros(8), Rodas(rtol=1e-10, atol=1e-14), transient=T, periods=3)
    assert tr.ok
    exact, amp, sag = closed_form(p, W, tr.sample_t)
    np.testing.assert_allclose(tr.samples[:, :4], exact, rtol=0, atol=1e-7 * (amp + sag))


def test_start_on_the_steady_orbit_stays_on_it():
    """Started exactly on the closed-form orbit at tau = 0, the disk never leaves it.

    Reference: closed form. No transient to wait for, so any mismatch in the equations shows at once.
    """
    p = load_params("paper-rigid", bearing="rigid", h=H)
    W = 500.0
    y0 = np.zeros(8)
    y0[:4] = closed_form(p, W, 0.0)[0]
    tr = integrate(rotor_system(p, W), y0, Dopri5(rtol=1e-11, atol=1e-14), transient=0, periods=5, output=Output(samples_per_period=8))
    exact, amp, sag = closed_form(p, W, tr.dense_t)
    np.testing.assert_allclose(tr.dense[:, :4], exact, rtol=0, atol=1e-7 * (amp + sag))
