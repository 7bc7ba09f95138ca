"""Capone short-bearing film force against independent references.

References used here, none of them the Capone formula itself:

* the classical short-bearing (Ocvirk) closed form for a journal at rest;
* a direct numerical integration over the bearing angle of the short-bearing
  Reynolds pressure with the half-Sommerfeld (Gumbel) condition;
* the exact centre limit ``f = -2 pi (xd, yd)`` (pure squeeze at the centre);
* central finite differences for the analytic Jacobian.

Derivation of the Reynolds reference (the factor is checked against Ocvirk
in ``test_reynolds_reference_reproduces_ocvirk``): the short-bearing Reynolds
equation d/dz(h^3 dp/dz) = 12 mu ((omega/2) dh/dtheta + dh/dt), p = 0 at
z = +-L/2, integrates over z to P(theta) = -(mu L^3 / h^3)((omega/2) h_theta + h_t).
With h = c H, H = 1 - x cos(theta) - y sin(theta), omega = W and
h_t = c W dH/dtau this is P = -(mu W L^3 / (2 c^2)) (H_theta + 2 H_tau) / H^3.
The force on the journal, -R * integral of P (cos, sin) dtheta over the
positive-pressure arc, divided by mu W R L (R/c)^2 (L/(2R))^2 = mu W R L^3/(4 c^2):

    fx = -2 * integral of max(0, -(H_theta + 2 H_tau)) / H^3 * cos(theta) dtheta
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from rotorrub.rotor.models import film_force, film_force_jac


def reynolds_force(x: float, y: float, xd: float, yd: float) -> tuple[float, float]:
    """Gumbel short-bearing force by adaptive quadrature of the Reynolds pressure."""

    def pressure(th: float) -> float:
        c, s = math.cos(th), math.sin(th)
        H = 1.0 - x * c - y * s
        H_th = x * s - y * c
        H_tau = -xd * c - yd * s
        return max(0.0, -(H_th + 2.0 * H_tau)) / H**3

    # The pressure's support ends where (x - 2 yd) sin(th) = (y + 2 xd) cos(th):
    # split the integral there so quad never meets the kink inside a panel.
    th0 = math.atan2(y + 2.0 * xd, x - 2.0 * yd) % (2.0 * math.pi)
    cuts = sorted({0.0, th0, (th0 + math.pi) % (2.0 * math.pi), 2.0 * math.pi})
    fx = fy = 0.0
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        fx += quad(lambda t: pressure(t) * math.cos(t), a, b, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
        fy += quad(lambda t: pressure(t) * math.sin(t), a, b, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    return -2.0 * fx, -2.0 * fy


def ocvirk(e: float) -> tuple[float, float]:
    """(radial, tangential) short-bearing force at rest, tangential 90 deg ahead (+x -> +y)."""
    return -4.0 * e * e / (1.0 - e * e) ** 2, math.pi * e / (1.0 - e * e) ** 1.5


def random_moving_states(n: int, seed: int, emax: float = 0.9) -> np.ndarray:
    rng = np.random.default_rng(seed)
    e = emax * np.sqrt(rng.uniform(0.0, 1.0, n))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    vel = rng.normal(0.0, 0.4, (n, 2))
    return np.column_stack([e * np.cos(phi), e * np.sin(phi), vel])


# ---------------------------------------------------------------- (a) at rest


@pytest.mark.parametrize("e", [0.02, 0.3, 0.6, 0.85, 0.95])
@pytest.mark.parametrize("phi", [0.0, 0.7, math.pi / 2, 2.5, math.pi, 4.0, 5.9])
def test_at_rest_matches_ocvirk(e, phi):
    """Journal at rest at eccentricity e, attitude phi: Ocvirk's radial and tangential force.

    Reference: classical short-bearing closed form, radial -4e^2/(1-e^2)^2 (towards the centre),
    tangential +pi e/(1-e^2)^1.5 along the direction rotated +90 degrees from the displacement.
    """
    fx, fy = film_force(e * math.cos(phi), e * math.sin(phi), 0.0, 0.0)
    n = np.array([math.cos(phi), math.sin(phi)])
    t = np.array([-math.sin(phi), math.cos(phi)])
    F = np.array([fx, fy])
    radial, tangential = ocvirk(e)
    assert F @ n == pytest.approx(radial, rel=1e-12, abs=1e-14)
    assert F @ t == pytest.approx(tangential, rel=1e-12, abs=1e-14)


def test_reynolds_reference_reproduces_ocvirk():
    """The quadrature reference itself against Ocvirk, so its factor -2 is not taken on trust."""
    for e in (0.1, 0.5, 0.8):
        fx, fy = reynolds_force(e, 0.0, 0.0, 0.0)
        radial, tangential = ocvirk(e)
        assert fx == pytest.approx(radial, rel=1e-10)
        assert fy == pytest.approx(tangential, rel=1e-10)


@pytest.mark.parametrize("xd, yd", [(0.3, 0.0), (0.0, -0.7), (0.25, 0.4), (-1.3, 0.2)])
def test_pure_squeeze_at_centre(xd, yd):
    """Centre of the bearing, moving: H = 1 and the Reynolds integral is exactly -2 pi (xd, yd).

    Reference: closed form, fx = -4 * integral over v.n > 0 of (v.n) cos = -2 pi xd (same for y).
    """
    fx, fy = film_force(0.0, 0.0, xd, yd)
    assert fx == pytest.approx(-2.0 * math.pi * xd, rel=1e-12)
    assert fy == pytest.approx(-2.0 * math.pi * yd, rel=1e-12)


# ------------------------------------------------------- (b) moving journals


@pytest.mark.parametrize("state", list(random_moving_states(40, seed=11)))
def test_moving_journal_matches_reynolds_integration(state):
    """Random position (e < 0.9) and velocity: Capone force = Gumbel-Reynolds quadrature.

    Reference: adaptive quadrature of the short-bearing Reynolds pressure (module docstring).
    This is the test that catches the paper's missing square root in G and the sign errors in S.
    """
    x, y, xd, yd = map(float, state)
    ref = np.array(reynolds_force(x, y, xd, yd))
    got = np.array(film_force(x, y, xd, yd))
    scale = np.max(np.abs(ref))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize(
    "state",
    [
        (0.4, 0.0, 0.0, 0.2),  # v = y + 2 xd = 0 with u = x - 2 yd = 0: rho = 0 (half-frequency whirl)
        (0.5, 0.0, 0.0, 0.0),  # v = 0, u > 0: the paper's sign(0) branch (docs/model.md pitfall)
        (-0.5, 0.0, 0.0, 0.0),  # v = 0, u < 0
        (0.3, -0.2, 0.1, 0.0),  # v = 0, u > 0 while moving
        (0.0, 0.6, 0.0, 0.0),  # u = 0, v > 0
        (0.0, -0.6, 0.0, 0.0),  # u = 0, v < 0
        (0.2, 0.1, -0.05, 0.1),  # u = 0 while moving
    ],
)
def test_film_angle_axes_match_reynolds(state):
    """States on the axes of the film-angle atan (u = 0 or v = 0): no wrong branch.

    Reference: Reynolds quadrature. The paper's literal sign() form picks the wrong branch at
    v = 0, u > 0 (docs/model.md section 4).
    """
    ref = np.array(reynolds_force(*state))
    got = np.array(film_force(*state))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * max(1.0, np.max(np.abs(ref))))


# --------------------------------------------------------------- (c) Jacobian


def central_difference_jacobian(x, y, xd, yd, eps=1e-6):
    z = np.array([x, y, xd, yd], dtype=float)
    J = np.empty((2, 4))
    for j in range(4):
        dz = np.zeros(4)
        dz[j] = eps
        fp = np.array(film_force(*(z + dz)))
        fm = np.array(film_force(*(z - dz)))
        J[:, j] = (fp - fm) / (2.0 * eps)
    return J


@pytest.mark.parametrize("state", list(random_moving_states(25, seed=5)))
def test_jacobian_matches_finite_differences(state):
    """Analytic 2x4 film Jacobian against central differences of film_force (and same force)."""
    x, y, xd, yd = map(float, state)
    J = np.full((2, 4), np.nan)
    fx, fy = film_force_jac(x, y, xd, yd, J)
    assert (fx, fy) == pytest.approx(film_force(x, y, xd, yd), rel=1e-14, abs=1e-14)
    Jfd = central_difference_jacobian(x, y, xd, yd)
    np.testing.assert_allclose(J, Jfd, rtol=0, atol=1e-6 * max(1.0, np.max(np.abs(Jfd))))


def test_jacobian_at_centre_at_rest_is_the_linear_limit():
    """At x = y = xd = yd = 0 (0/0 film angle) the Jacobian is the exact limit.

    Reference: the centre limit f = pi (-(y + 2 xd), x - 2 yd), and independently central
    differences of film_force around the centre (f is differentiable there).
    """
    J = np.full((2, 4), np.nan)
    f = film_force_jac(0.0, 0.0, 0.0, 0.0, J)
    assert f == (0.0, 0.0)
    pi = math.pi
    expected = np.array([[0.0, -pi, -2.0 * pi, 0.0], [pi, 0.0, 0.0, -2.0 * pi]])
    np.testing.assert_allclose(J, expected, rtol=0, atol=1e-13)
    np.testing.assert_allclose(central_difference_jacobian(0.0, 0.0, 0.0, 0.0, eps=1e-7), expected, atol=1e-5)


def test_linear_limit_near_centre():
    """A hair off centre the force itself is pi (-(y + 2 xd), x - 2 yd) to first order."""
    rng = np.random.default_rng(3)
    for _ in range(10):
        s = 1e-6 * rng.normal(size=4)
        fx, fy = film_force(*s)
        x, y, xd, yd = s
        lin = np.array([-math.pi * (y + 2 * xd), math.pi * (x - 2 * yd)])
        np.testing.assert_allclose([fx, fy], lin, rtol=0, atol=1e-5 * np.max(np.abs(lin)))


# -------------------------------------------------------- (d) bearing failure


@pytest.mark.parametrize("x, y", [(1.0, 0.0), (0.0, -1.0), (0.6, 0.8 + 1e-15), (1.2, 0.3), (-3.0, 4.0)])
def test_force_is_nan_at_or_beyond_the_bearing_wall(x, y):
    """Journal touching or outside the bearing (x^2 + y^2 >= 1): NaN, never a finite number."""
    assert x * x + y * y >= 1.0
    fx, fy = film_force(x, y, 0.1, -0.2)
    assert math.isnan(fx) and math.isnan(fy)
    J = np.zeros((2, 4))
    fx, fy = film_force_jac(x, y, 0.1, -0.2, J)
    assert math.isnan(fx) and math.isnan(fy)
    assert np.all(np.isnan(J))


def test_force_blows_up_approaching_the_wall():
    """Just inside the wall the force is finite and grows like Ocvirk's 1/(1-e^2)^2."""
    for e in (0.99, 0.999, 0.9999):
        fx, fy = film_force(e, 0.0, 0.0, 0.0)
        assert math.isfinite(fx) and math.isfinite(fy)
        assert fx == pytest.approx(ocvirk(e)[0], rel=1e-9)


def test_bearing_failure_is_reported_by_the_integrator():
    """Eccentricity past the failure threshold ends the run with status 'bearing-failure'.

    Reference: docs/model.md section 4 (a journal at the wall is a physical failure to be reported,
    never a silent number) and section 6 (with the preset bearing the journal runs at
    eccentricity 0.87-0.91). With the failure threshold lowered to 0.5, a run from rest must
    stop and say so, with a finite last state past the threshold.
    """
    from rotorrub.dynamics.integrate import Dopri5, integrate
    from rotorrub.rotor.models import rotor_system
    from rotorrub.rotor.params import load_params

    p = load_params("paper-rigid", max_eccentricity=0.5)
    tr = integrate(rotor_system(p, 255.0), np.zeros(8), Dopri5(rtol=1e-8, atol=1e-10), transient=0, periods=5)
    assert tr.status == "bearing-failure"
    assert tr.t_fail is not None and 0.0 < tr.t_fail < 10 * math.pi
    assert np.all(np.isfinite(tr.y_final))
    e = math.hypot(tr.y_final[4], tr.y_final[6]) * p.h / p.c
    assert 0.5 <= e < 0.6
    # The same run with the real threshold (0.999) goes through: the failure was the threshold.
    ok = integrate(rotor_system(p.replace(max_eccentricity=0.999), 255.0), np.zeros(8),
                   Dopri5(rtol=1e-8, atol=1e-10), transient=0, periods=5)
    assert ok.status == "ok" and 0.5 < ok.acc[1] < 0.999
