"""Compiled rotor right-hand side and Jacobian against independent references.

* ``rotor_rhs`` against ``reference_model.reference_rhs``, a plain-Python
  implementation written from docs/model.md sections 2-5 alone, which evaluates the
  SI equations of motion and rescales (the package uses a precomputed
  dimensionless coefficient vector instead).
* ``rotor_jac`` (and its ``dfdt``) against central finite differences of
  ``rotor_rhs``, away from the contact surface where the rub force has a kink.
"""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest
from reference_model import reference_rhs

from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.params import load_params
from rotorrub.rotor.models.model import rotor_model

CASES = [
    # (preset, bearing, speed)
    ("paper-rigid", "oil-film", 255.0),
    ("paper-rigid", "oil-film", 1200.0),
    ("paper-rigid", "rigid", 700.0),
    ("paper-stator", "oil-film", 361.0),
    ("paper-stator", "rigid", 170.0),
]


def seed_of(*key) -> int:
    """Reproducible seed per test case (str hashes are salted per process)."""
    return zlib.crc32(repr(key).encode())


def random_state(rng, params, contact: bool) -> np.ndarray:
    """A random state; disk-stator distance r/h in (1.05, 1.8) if ``contact`` else (0, 0.95).

    The journal sits at eccentricity < 0.9 of the bearing clearance c (state is in units of h).
    """
    n = rotor_model(params).n_states
    y = rng.normal(0.0, 0.6, n)
    if n == 12:
        y[8], y[10] = rng.normal(0.0, 0.05, 2)
    r = rng.uniform(1.05, 1.8) if contact else 0.95 * math.sqrt(rng.uniform())
    phi = rng.uniform(0.0, 2.0 * math.pi)
    xs, ys = (y[8], y[10]) if n == 12 else (0.0, 0.0)
    y[0], y[2] = xs + r * math.cos(phi), ys + r * math.sin(phi)
    e = 0.9 * math.sqrt(rng.uniform())
    psi = rng.uniform(0.0, 2.0 * math.pi)
    y[4], y[6] = e * math.cos(psi) * params.c / params.h, e * math.sin(psi) * params.c / params.h
    y[5], y[7] = rng.normal(0.0, 0.3, 2) * params.c / params.h
    return y


def compiled_rhs(system, t, y):
    out = np.full(y.size, np.nan)
    system.rhs(float(t), np.ascontiguousarray(y, dtype=np.float64), system.p, out)
    return out


def compiled_jac(system, t, y):
    n = y.size
    J = np.full((n, n), np.nan)
    dfdt = np.full(n, np.nan)
    system.jac(float(t), np.ascontiguousarray(y, dtype=np.float64), system.p, J, dfdt)
    return J, dfdt


# ----------------------------------------------------------------- (a) rhs


@pytest.mark.parametrize("preset, bearing, speed", CASES)
@pytest.mark.parametrize("contact", [False, True], ids=["free", "contact"])
def test_rhs_matches_reference_model(preset, bearing, speed, contact):
    """rotor_rhs = reference_rhs (docs/model.md sections 2-5, independent code) at random states."""
    p = load_params(preset, bearing=bearing)
    s = rotor_system(p, speed)
    rng = np.random.default_rng(seed_of(preset, bearing, speed, contact))
    for _ in range(20):
        y = random_state(rng, p, contact)
        tau = rng.uniform(0.0, 4.0 * math.pi)
        ref = reference_rhs(tau, y, p, speed)
        got = compiled_rhs(s, tau, y)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.max(np.abs(ref)))


@pytest.mark.parametrize("preset", ["paper-rigid", "paper-stator"])
def test_rhs_at_rest_initial_state(preset):
    """The default initial state (everything zero, journal exactly at the centre: 0/0 film angle).

    Reference: reference_rhs; at rest the only accelerations are forcing and gravity, so the
    journal row must be exactly -g/(W^2 h) and the film must contribute nothing.
    """
    p = load_params(preset)
    W = 255.0
    s = rotor_system(p, W)
    y = np.zeros(rotor_model(p).n_states)
    got = compiled_rhs(s, 0.0, y)
    np.testing.assert_allclose(got, reference_rhs(0.0, y, p, W), rtol=1e-13, atol=1e-15)
    assert got[7] == pytest.approx(-p.g / (W * W * p.h), rel=1e-14)
    assert got[5] == 0.0


def test_pinned_journal_has_no_dynamics_and_no_influence():
    """bearing='rigid': journal states are ignored (derivatives 0), disk feels the shaft to 0.

    Reference: reference_rhs, which holds the journal at the bearing centre.
    """
    p = load_params("paper-rigid", bearing="rigid")
    s = rotor_system(p, 700.0)
    rng = np.random.default_rng(2)
    y = random_state(rng, p, contact=True)
    y2 = y.copy()
    y2[4:8] = rng.normal(size=4)
    a, b = compiled_rhs(s, 1.0, y), compiled_rhs(s, 1.0, y2)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[4:8], 0.0)
    np.testing.assert_allclose(a, reference_rhs(1.0, y, p, 700.0), rtol=1e-12, atol=1e-14)


def test_rub_force_is_continuous_at_the_clearance():
    """The rub force starts from zero at r = h (docs/model.md section 3): rhs continuous across it."""
    p = load_params("paper-rigid")
    s = rotor_system(p, 255.0)
    rng = np.random.default_rng(4)
    y = random_state(rng, p, contact=False)
    for phi in np.linspace(0.0, 2 * np.pi, 7):
        yi, yo = y.copy(), y.copy()
        yi[0], yi[2] = (1 - 1e-9) * math.cos(phi), (1 - 1e-9) * math.sin(phi)
        yo[0], yo[2] = (1 + 1e-9) * math.cos(phi), (1 + 1e-9) * math.sin(phi)
        np.testing.assert_allclose(compiled_rhs(s, 0.3, yi), compiled_rhs(s, 0.3, yo), rtol=0, atol=1e-7)


# ------------------------------------------------------------ (b) Jacobian


def fd_jacobian(system, t, y, rel=1e-6):
    n = y.size
    J = np.empty((n, n))
    for j in range(n):
        eps = rel * max(1.0, abs(y[j]))
        yp, ym = y.copy(), y.copy()
        yp[j] += eps
        ym[j] -= eps
        J[:, j] = (compiled_rhs(system, t, yp) - compiled_rhs(system, t, ym)) / (2 * eps)
    eps_t = 1e-6
    dfdt = (compiled_rhs(system, t + eps_t, y) - compiled_rhs(system, t - eps_t, y)) / (2 * eps_t)
    return J, dfdt


@pytest.mark.parametrize("preset, bearing, speed", CASES)
@pytest.mark.parametrize("contact", [False, True], ids=["free", "contact"])
def test_jacobian_matches_finite_differences(preset, bearing, speed, contact):
    """rotor_jac and dfdt = central differences of rotor_rhs in y and in tau (r/h >= 1.05 or <= 0.95)."""
    p = load_params(preset, bearing=bearing)
    s = rotor_system(p, speed)
    rng = np.random.default_rng(seed_of(preset, bearing, speed, contact, "jac"))
    for _ in range(10):
        y = random_state(rng, p, contact)
        tau = rng.uniform(0.0, 2.0 * math.pi)
        J, dfdt = compiled_jac(s, tau, y)
        Jfd, dfdt_fd = fd_jacobian(s, tau, y)
        scale = max(1.0, np.max(np.abs(Jfd)))
        np.testing.assert_allclose(J, Jfd, rtol=0, atol=1e-6 * scale)
        np.testing.assert_allclose(dfdt, dfdt_fd, rtol=0, atol=1e-7 * max(1.0, np.max(np.abs(dfdt_fd))))
        if bearing == "rigid":
            np.testing.assert_array_equal(J[4:8, :], 0.0)
            np.testing.assert_array_equal(J[:, 4:8], 0.0)


def test_jacobian_at_rest_initial_state():
    """At the default initial state (journal exactly centred, 0/0 film angle) the Jacobian is finite.

    Reference: central differences of rotor_rhs (the film force is differentiable at the centre at
    rest, docs/model.md section 4).
    """
    p = load_params("paper-rigid")
    s = rotor_system(p, 255.0)
    y = np.zeros(8)
    J, _ = compiled_jac(s, 0.0, y)
    assert np.all(np.isfinite(J))
    Jfd, _ = fd_jacobian(s, 0.0, y, rel=1e-7)
    np.testing.assert_allclose(J, Jfd, rtol=0, atol=1e-5 * np.max(np.abs(Jfd)))
