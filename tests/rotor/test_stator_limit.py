"""Stiff stator limit: the dynamic-stator model tends to the rigid-stator model as ks -> infinity.

References: the paper's own validation (its section 4 and Fig. 19: with ks = 7.5e10 N/m the
stator-dynamics model reproduces the rigid-stator results), and the first-order perturbation
argument behind it: the stator moves by O(contact force / ks), so the Poincare points of the
two models differ by C / ks + O(1/ks^2). At 255 rad/s both models settle on a stable period-1
orbit with contact (docs/model.md section 8: ~20 periods to 1e-12; 60 are used here).
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorrub.dynamics.integrate import Dopri5, integrate
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params

W = 255.0
TRANSIENT = 60
PERIODS = 4
SOLVER = Dopri5(rtol=1e-10, atol=1e-12)


@pytest.fixture(scope="module")
def rigid():
    s = rotor_system(load_params("paper-rigid"), W)
    tr = integrate(s, np.zeros(8), SOLVER, transient=TRANSIENT, periods=PERIODS)
    assert tr.ok
    return tr


def stator_run(ks):
    p = load_params("paper-stator", ks=ks)
    y0 = np.zeros(12)
    y0[10] = -p.ms * p.g / p.ks / p.h  # stator starts at its static sag
    tr = integrate(rotor_system(p, W), y0, SOLVER, transient=TRANSIENT, periods=PERIODS)
    assert tr.ok
    return tr


@pytest.fixture(scope="module")
def stiff():
    return {ks: stator_run(ks) for ks in (7.5e9, 7.5e10)}


def test_rigid_reference_is_periodic_with_contact(rigid):
    """The comparison is made on a settled period-1 orbit that does rub."""
    assert np.max(np.abs(rigid.samples - rigid.samples[0])) < 1e-9
    assert rigid.acc[2] > 0.0 and rigid.acc[0] > 1.0


def test_fig19_stiff_stator_reproduces_rigid_poincare_points(rigid, stiff):
    """ks = 7.5e10 N/m (Fig. 19): disk and journal Poincare points equal the rigid ones within 1e-3."""
    tr = stiff[7.5e10]
    diff = np.max(np.abs(tr.samples[:, :8] - rigid.samples))
    assert diff < 1e-3
    assert np.max(np.abs(tr.samples[:, 8:])) < 1e-3  # the stator hardly moves (lengths / h)
    assert tr.acc[2] == pytest.approx(rigid.acc[2], rel=1e-3)  # same time in contact


def test_difference_shrinks_like_one_over_ks(rigid, stiff):
    """Ten times stiffer, ten times closer: first-order perturbation in 1/ks."""
    d9 = np.max(np.abs(stiff[7.5e9].samples[:, :8] - rigid.samples))
    d10 = np.max(np.abs(stiff[7.5e10].samples[:, :8] - rigid.samples))
    assert d10 > 1e-8  # well above the integration error, so the ratio means something
    assert 8.0 < d9 / d10 < 12.0
