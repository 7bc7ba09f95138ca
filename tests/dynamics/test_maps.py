"""Flows and their maps (rotorrub.dynamics.maps) against closed forms: monodromy matrices, return maps, times."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from rotorrub.dynamics.integrate import Dop853
from rotorrub.dynamics.maps import ExplicitMap, Flow, monodromy


def forced_oscillator(t, y, p):
    # x'' + 2 zeta w x' + w^2 x = cos(t): forcing period 2 pi
    return np.array([y[1], -2.0 * p[0] * p[1] * y[1] - p[1] ** 2 * y[0] + math.cos(t)])



def test_stroboscopic_map_monodromy_is_the_matrix_exponential():
    """For a linear forced flow y' = A y + b(t), the period map's Jacobian is exp(A T) (any start)."""
    zeta, w = 0.1, 1.7
    flow = Flow(forced_oscillator, [0.3, -0.2], [zeta, w], period=2 * math.pi)
    step = monodromy(flow.stroboscopic(solver=Dop853(rtol=1e-11, atol=1e-13)), flow.y0)
    A = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    assert step.ok
    np.testing.assert_allclose(step.V, expm(2 * math.pi * A), atol=1e-9)
    lam = np.linalg.eigvals(step.V)
    wd = w * math.sqrt(1 - zeta**2)
    assert sorted(np.abs(lam)) == pytest.approx([math.exp(-zeta * w * 2 * math.pi)] * 2, rel=1e-8)
    assert sorted(np.angle(lam)) == pytest.approx(sorted([math.remainder(wd * 2 * math.pi, 2 * math.pi) * s for s in (-1, 1)]),
                                                  abs=1e-8)



def test_stroboscopic_map_iterates_like_the_integrator_over_several_periods():
    flow = Flow(forced_oscillator, [0.3, -0.2], [0.1, 1.7], period=2 * math.pi)
    m, y0 = flow.stroboscopic(solver=Dop853(rtol=1e-11, atol=1e-13)), flow.y0
    three = m.iterate(y0, steps=3)
    one = y0
    t = 0.0
    for _ in range(3):
        s = m.iterate(one, t)
        one, t = s.y, s.t
    assert three.t == pytest.approx(6 * math.pi) and t == pytest.approx(6 * math.pi)
    np.testing.assert_allclose(three.y, one, atol=1e-10)



def test_explicit_map_tangent_is_the_henon_jacobian():
    a, b = 1.4, 0.3
    henon = lambda y, p: np.array([1 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]])  # noqa: E731
    y = np.array([0.2, 0.1])
    exact = np.array([[-2 * a * y[0], 1.0], [b, 0.0]])
    with_fd = monodromy(ExplicitMap(henon, y, [a, b]), y)
    with_jac = monodromy(ExplicitMap(henon, y, [a, b], jac=lambda y, p: np.array([[-2 * p[0] * y[0], 1.0], [p[1], 0.0]])), y)
    np.testing.assert_allclose(with_jac.V, exact, atol=1e-15)
    np.testing.assert_allclose(with_fd.V, exact, atol=1e-6)
    assert with_fd.y == pytest.approx([1 - a * 0.04 + 0.1, b * 0.2])



def test_explicit_map_reports_divergence_as_blow_up():
    step = ExplicitMap(lambda y, p: 10.0 * y * y, [2.0]).iterate(np.array([2.0]), steps=500)
    assert step.status == "blow-up" and not step.ok



def test_section_map_of_a_spiral_contracts_by_the_closed_form():
    """y' = [[-a, -w], [w, -a]] y returns to the half-line y2 = 0, y1 > 0 after 2 pi / w: r -> r exp(-2 pi a / w)."""
    a, w = 0.05, 1.3
    spiral = lambda t, y, p: np.array([-p[0] * y[0] - p[1] * y[1], p[1] * y[0] - p[0] * y[1]])  # noqa: E731
    m = Flow(spiral, [1.0, 0.0], [a, w]).section(normal=[0.0, 1.0], offset=0.0, direction=1)
    step = monodromy(m, np.array([1.0, 0.0]))
    factor = math.exp(-2 * math.pi * a / w)
    assert step.ok
    assert step.y == pytest.approx([factor, 0.0], abs=1e-9)
    assert step.V[0, 0] == pytest.approx(factor, rel=1e-6)  # along the section
    assert step.V[1, 0] == pytest.approx(0.0, abs=1e-6)  # returns stay on the plane

