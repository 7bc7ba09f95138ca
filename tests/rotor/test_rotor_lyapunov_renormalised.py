"""The rotor's Lyapunov exponents with the renormalisation inside the compiled loop, against the per-interval loop.

The generic half (the samples, a linear oscillator's exact spectrum) is tests/dynamics/test_lyapunov_renormalised.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorrub
from rotorrub.dynamics.lyapunov import map_lyapunov
from rotorrub.dynamics.maps import Flow
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params
from shared_checks import PerInterval


@pytest.mark.parametrize("speed, k, periods", [(361.0, 1, 200), (361.0, 3, 200), (900.0, 1, 500)])
def test_rotor_exponents_unchanged_against_the_per_interval_loop(speed, k, periods):
    """361 rad/s is periodic (the estimate converges, so the two agree closely); 900 rad/s is chaotic (within 3 sigma)."""
    params = load_params("paper-rigid")
    y = rotorrub.simulate(params, speed, transient=200, periods=1, samples_per_period=0).trajectory.y_final
    system = rotor_system(params, speed)
    smap = Flow(system).stroboscopic(system.period)
    new = map_lyapunov(smap, y, intervals=periods, k=k)
    old = map_lyapunov(PerInterval(smap), y, intervals=periods, k=k)
    assert new.status == old.status == "ok"
    sigma = math.hypot(new.uncertainty, old.uncertainty)
    np.testing.assert_allclose(new.exponents, old.exponents, rtol=0.0, atol=3.0 * sigma + 1e-4)
    np.testing.assert_allclose(new.samples[0], old.samples[0], rtol=1e-6, atol=1e-9)  # the same first interval
