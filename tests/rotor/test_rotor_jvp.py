"""The rotor's Jacobian-vector products (the tangent equations' film force in forward mode) against the full Jacobian.

``J v`` is never formed from ``J`` in the tangent equations: these tests hold
it to the analytic Jacobian (itself checked against central differences in
``test_oil_film``) times the vector, to rounding, at random states inside
the bearing, at the film's ``rho = 0`` limit, for every stator and bearing
model and for numbers of vectors on both sides of
``rotor_tangent.FILM_COLUMNS_FROM`` (the film's columns taken once).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.tangent import tangent_parameters, tangent_system
from rotorrub.rotor.models import rotor_system
from rotorrub.rotor.models.oil_film import film_force_and_jac, film_force_jvp
from rotorrub.rotor.models.rotor import rotor_jac, rotor_jvp
from rotorrub.rotor.models.rotor_tangent import FILM_COLUMNS_FROM
from rotorrub.rotor.params import load_params
from rotorrub.rotor.params.nondim import I_HC

RTOL = 1e-12  # rounding: the two are different orders of the same operations


def moving_states(n: int, seed: int, emax: float = 0.9) -> np.ndarray:
    rng = np.random.default_rng(seed)
    e = emax * np.sqrt(rng.uniform(0.0, 1.0, n))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    return np.column_stack([e * np.cos(phi), e * np.sin(phi), rng.normal(0.0, 0.4, (n, 2))])


def close(a: np.ndarray, b: np.ndarray, scale: float) -> None:
    np.testing.assert_allclose(a, b, rtol=0.0, atol=RTOL * max(1.0, scale))


@pytest.mark.parametrize("state", list(moving_states(40, seed=11)))
def test_film_jvp_is_the_jacobian_times_the_direction(state):
    x, y, xd, yd = map(float, state)
    _, _, J = film_force_and_jac(x, y, xd, yd)
    J = np.asarray(J).reshape(2, 4)
    rng = np.random.default_rng(int(abs(x) * 1e6))
    for v in rng.standard_normal((3, 4)):
        close(np.array(film_force_jvp(x, y, xd, yd, *v)), J @ v, float(np.abs(J).max() * np.abs(v).max()))


@pytest.mark.parametrize("state", [(0.0, 0.0, 0.0, 0.0), (0.3, 0.0, 0.0, 0.15), (0.0, -0.5, 0.25, 0.0)])
def test_film_jvp_at_rho_zero_uses_the_jacobians_limit(state):
    """``rho = 0`` (u = x - 2 yd = 0 and v = y + 2 xd = 0): the film angle is 0/0, the Jacobian's limit applies.

    At the centre at rest it is the exact linear limit; off the centre (a
    set of measure zero) the full Jacobian's one-sided limit is not finite
    (its 1e-300 stand-in underflows), and the product is the same NaN.
    """
    _, _, J = film_force_and_jac(*state)
    J = np.asarray(J).reshape(2, 4)
    v = np.array([0.3, -0.7, 1.1, 0.2])
    got, want = np.array(film_force_jvp(*state, *v)), J @ v
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    assert np.all(np.isfinite(got)) == (state == (0.0, 0.0, 0.0, 0.0))
    ok = np.isfinite(want)
    close(got[ok], want[ok], float(np.nanmax(np.abs(J))) if ok.any() else 1.0)


def test_film_jvp_is_nan_outside_the_bearing():
    assert all(math.isnan(c) for c in film_force_jvp(0.8, 0.7, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0))


def rotor_cases():
    yield "rigid stator, oil film", load_params("paper-rigid"), 361.0
    yield "dynamic stator, oil film", load_params("paper-stator"), 900.0
    yield "rigid stator, pinned journal", load_params("paper-rigid", bearing="rigid"), 600.0


def random_rotor_states(p: np.ndarray, n: int, count: int, seed: int) -> np.ndarray:
    """Random states with the journal inside the bearing (film eccentricity < 0.9), the disk anywhere (in contact or not)."""
    rng = np.random.default_rng(seed)
    Y = rng.normal(0.0, 1.5, (count, n))
    for row, film in zip(Y, moving_states(count, seed + 1), strict=True):
        row[[4, 6, 5, 7]] = film / p[I_HC]  # the film's coordinates are the journal's states times h / c
    return Y


@pytest.mark.parametrize("label, params, speed", list(rotor_cases()), ids=lambda c: c if isinstance(c, str) else "")
def test_rotor_jvp_is_the_jacobian_times_the_vector(label, params, speed):
    system = rotor_system(params, speed)
    n = system.n_states
    p = system.p
    rng = np.random.default_rng(3)
    J, dfdt, out = np.empty((n, n)), np.empty(n), np.empty(n)
    for y in random_rotor_states(p, n, 25, seed=5):
        y = np.ascontiguousarray(y)
        rotor_jac(0.4, y, p, J, dfdt)
        if not np.all(np.isfinite(J)):
            continue  # a drawn state outside the bearing: nothing to compare
        for v in rng.standard_normal((3, n)):
            rotor_jvp(0.4, y, p, np.ascontiguousarray(v), out)
            close(out, J @ v, float(np.abs(J).max() * np.abs(v).max()))


@pytest.mark.parametrize("k", sorted({1, 2, FILM_COLUMNS_FROM - 1, FILM_COLUMNS_FROM, FILM_COLUMNS_FROM + 2}))
@pytest.mark.parametrize("label, params, speed", list(rotor_cases()), ids=lambda c: c if isinstance(c, str) else "")
def test_rotor_tangent_equations_are_f_and_j_times_each_vector(label, params, speed, k):
    """The compiled tangent right-hand side with ``k`` vectors: ``(f(y), J v_1, ..., J v_k)``."""
    system = rotor_system(params, speed)
    n = system.n_states
    aug = tangent_system(system, k)
    pa = np.ascontiguousarray(tangent_parameters(system, system.p))
    rng = np.random.default_rng(k)
    J, dfdt, f = np.empty((n, n)), np.empty(n), np.empty(n)
    checked = 0
    for y in random_rotor_states(system.p, n, 10, seed=20 + k):
        y = np.ascontiguousarray(y)
        system.jac(0.7, y, system.p, J, dfdt)
        if not np.all(np.isfinite(J)):
            continue
        V = rng.standard_normal((n, k))
        Y = np.ascontiguousarray(np.concatenate([y, V.T.ravel()]))
        out = np.empty(n * (k + 1))
        aug.rhs(0.7, Y, pa, out)
        system.rhs(0.7, y, system.p, f)
        np.testing.assert_array_equal(out[:n], f)
        close(out[n:].reshape(k, n).T, J @ V, float(np.abs(J).max() * np.abs(V).max()))
        checked += 1
    assert checked >= 5
