"""Lyapunov exponents: generic estimators against published and exact values, and on the rotor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.lyapunov import N_BATCHES, batch_standard_error, max_lyapunov


def lorenz(t, y, p):
    return np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])



def lorenz_jac(t, y, p):
    return np.array([[-p[0], p[0], 0.0], [p[1] - y[2], -1.0, -y[0]], [y[1], y[0], -p[2]]])



def rossler(t, y, p):
    return np.array([-y[1] - y[2], y[0] + p[0] * y[1], p[1] + y[2] * (y[0] - p[2])])



def henon(y, p):
    return np.array([1.0 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]])



def henon_jac(y, p):
    return np.array([[-2.0 * p[0] * y[0], 1.0], [p[1], 0.0]])



def oscillator(t, y, p):
    return np.array([y[1], -2.0 * p[0] * p[1] * y[1] - p[1] ** 2 * y[0] + np.cos(t)])



LORENZ = {"y0": [1.0, 1.0, 1.0], "p": [10.0, 28.0, 8.0 / 3.0], "t_total": 1000.0, "t_transient": 50.0}



@pytest.mark.parametrize("jac", [None, lorenz_jac], ids=["complex-step", "analytic-jacobian"])
def test_lorenz_matches_sprott(jac):
    r = max_lyapunov(lorenz, jac=jac, **LORENZ)
    assert r.mle == pytest.approx(0.9056, rel=0.02)
    assert 0 < r.uncertainty < 0.02 and r.status == "ok"
    assert r.running.size == 1000 and r.times[-1] == pytest.approx(1000.0)



def test_lorenz_spectrum_by_qr():
    r = max_lyapunov(lorenz, jac=lorenz_jac, n_exponents=3, **LORENZ)
    l1, l2, l3 = r.exponents
    assert l1 == pytest.approx(0.9056, rel=0.02)
    assert abs(l2) < 0.02
    assert l3 == pytest.approx(-14.5723, rel=0.01)
    assert sum(r.exponents) == pytest.approx(-(10.0 + 1.0 + 8.0 / 3.0), rel=1e-3)  # trace of J: volume contraction



def test_benettin_cross_check_on_lorenz():
    r = max_lyapunov(lorenz, estimator="benettin", **LORENZ)
    assert r.mle == pytest.approx(0.9056, rel=0.03)



def test_rossler_matches_sprott():
    # t 20000: at 5000 the batch-means error (~0.002) is half the 5% and the estimate moves by that with the seed
    r = max_lyapunov(rossler, [1.0, 1.0, 0.0], [0.2, 0.2, 5.7], 20000.0, t_transient=100.0, interval=5.0)
    assert r.mle == pytest.approx(0.0714, rel=0.05)
    assert abs(r.mle - 0.0714) < 3 * r.uncertainty + 1e-3



@pytest.mark.parametrize("jac", [None, henon_jac], ids=["differences", "analytic"])
def test_henon_map_matches_sprott(jac):
    r = max_lyapunov(henon, [0.1, 0.1], [1.4, 0.3], 100_000, t_transient=100, discrete=True, jac=jac)
    assert r.mle == pytest.approx(0.4192, rel=0.02)
    r2 = max_lyapunov(henon, [0.1, 0.1], [1.4, 0.3], 20_000, t_transient=100, discrete=True, jac=jac, n_exponents=2)
    assert sum(r2.exponents) == pytest.approx(math.log(0.3), rel=1e-6)  # |det J| = b



@pytest.mark.parametrize("estimator", ["tangent", "benettin"])
def test_forced_damped_oscillator_is_exactly_minus_zeta_omega(estimator):
    """The tangent norm in (x, v) wobbles within a cycle by a bounded factor (about w), so
    the estimate over a time T is exact up to log(w) / T."""
    zeta, w = 0.1, 1.5
    T = 2000.0
    r = max_lyapunov(oscillator, [0.3, 0.0], [zeta, w], T, t_transient=10.0, interval=2 * np.pi, estimator=estimator)
    assert r.mle == pytest.approx(-zeta * w, abs=math.log(w) / T)
    assert r.estimator == estimator and r.summary()["estimator"] == estimator
    assert not hasattr(r, "method") and "method" not in r.summary()



def test_batch_standard_error_of_white_noise():
    """Of white noise the batch-means error is the standard error of the mean, 1/sqrt(N).

    One estimate from b (N_BATCHES) batches scatters by ~1/sqrt(2(b-1)); the mean of 400
    independent estimates is within 2 % of 1/sqrt(N) (5 sigma), and their
    spread matches the chi distribution's within 25 %.
    """
    rng = np.random.default_rng(3)
    n = 20_000
    est = np.array([batch_standard_error(rng.standard_normal(n)) for _ in range(400)])
    b = N_BATCHES
    c4 = math.sqrt(2 / (b - 1)) * math.gamma(b / 2) / math.gamma((b - 1) / 2)  # E[s] = c4 sigma
    assert est.mean() == pytest.approx(c4 / math.sqrt(n), rel=0.02)
    assert est.std() / est.mean() == pytest.approx(math.sqrt(1 - c4**2) / c4, rel=0.25)



# ------------------------------------------------------------------ Poincare sections of autonomous flows
def vanderpol(t, y, p):
    return np.array([y[1], p[0] * (1 - y[0] ** 2) * y[1] - y[0]])



def test_section_of_a_limit_cycle_is_one_point_on_the_plane():
    """Van der Pol (mu = 1): the limit cycle crosses x = 0 upwards at one point, the same every cycle,
    and the crossings are one period apart (T = 6.6633, the known period for mu = 1)."""
    from rotorrub.dynamics.poincare import distinct_points
    from rotorrub.dynamics.section import poincare_section

    P = poincare_section(vanderpol, [0.5, 0.0], [1.0], normal=[1.0, 0.0], direction=1, n_points=20, t_transient=50.0)
    assert P.shape == (20, 2)
    assert np.abs(P[:, 0]).max() < 1e-8
    assert distinct_points(P, 1e-7) == 1
    assert P[0, 1] > 0  # dx/dt = y: an upward crossing of x = 0 has y > 0

