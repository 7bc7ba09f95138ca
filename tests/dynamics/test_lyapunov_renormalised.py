"""The tangent method's renormalisation in compiled code against the per-interval loop it replaced.

:func:`~rotorrub.dynamics.lyapunov.map_lyapunov` on a flow's
:class:`~rotorrub.dynamics.maps.StroboscopicMap` re-orthonormalises the
tangent vectors inside the integrator (``integrate(..., orthonormalise=k)``)
instead of one integrator call and one numpy QR per interval. The loop it
replaced is still what every other map gets, so wrapping the map in a plain
:class:`~rotorrub.dynamics.maps.DiscreteMap` runs main's method for
comparison: the same exponents within the estimator's uncertainty.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.integrate import Dop853, integrate
from rotorrub.dynamics.lyapunov import map_lyapunov
from rotorrub.dynamics.maps import Flow
from rotorrub.dynamics.tangent import tangent_system
from shared_checks import PerInterval

TWO_PI = 2.0 * math.pi


def oscillator(t, y, p):
    return np.array([y[1], -2.0 * p[0] * p[1] * y[1] - p[1] ** 2 * y[0] + np.cos(t)])


def test_the_samples_hold_the_vectors_before_their_renormalisation():
    """Interval by interval: the vectors sampled at each end are what one interval from orthonormal ones gives."""
    flow = Flow(oscillator, [0.1, 0.0], [0.1, 1.3], period=TWO_PI)
    smap = flow.stroboscopic(solver=Dop853(rtol=1e-11, atol=1e-13))
    q = np.linalg.qr(np.random.default_rng(2).standard_normal((2, 2)))[0]
    run = smap.renormalised(np.array([0.1, 0.0]), 0.0, q, 6)
    assert run.ok and run.samples.shape == (6, 6)
    y, V, t = np.array([0.1, 0.0]), q, 0.0
    for row in run.samples:
        step = smap.iterate(y, t, V=V)
        np.testing.assert_allclose(row[:2], step.y, rtol=1e-8, atol=1e-10)
        np.testing.assert_allclose(row[2:].reshape(2, 2).T, step.V, rtol=1e-8, atol=1e-10)
        Q, R = np.linalg.qr(row[2:].reshape(2, 2).T)
        y, V, t = row[:2], Q * np.sign(np.diag(R)), step.t  # continue from the sample, as the compiled loop does


def test_the_damped_oscillators_spectrum_is_exact_both_ways():
    """Linear, so the exponents' sum is the trace, -2 zeta omega, exactly (each tends to -zeta omega), either way.

    Not chaotic: the two loops give the same numbers to the integration's tolerance.
    """
    zeta, omega = 0.1, 1.3
    smap = Flow(oscillator, [0.1, 0.0], [zeta, omega], period=TWO_PI).stroboscopic()
    new, old = (map_lyapunov(m, [0.1, 0.0], intervals=40, k=2) for m in (smap, PerInterval(smap)))
    assert sum(new.exponents) == pytest.approx(-2.0 * zeta * omega, rel=1e-7)
    np.testing.assert_allclose(new.exponents, -zeta * omega, rtol=0.02)
    np.testing.assert_allclose(new.exponents, old.exponents, rtol=1e-7)


def test_orthonormalise_must_split_the_state():
    system = Flow(oscillator, [0.1, 0.0], [0.1, 1.3], period=TWO_PI).system
    with pytest.raises(ValueError, match="orthonormalise"):
        integrate(tangent_system(system, 1), np.zeros(4), Dop853(), transient=0, periods=1, orthonormalise=2)
