"""Continuation of autonomous limit cycles and the switch onto them at a Hopf point, on systems with known answers."""

import math

import numpy as np
import pytest

from rotorrub.dynamics.maps import Flow
from rotorrub.dynamics.orbits import continue_cycle, continue_from_hopf, find_limit_cycle, locate_hopf


def normal_form(t, y, p):
    # z' = (mu + i omega) z + a z |z|^2 in Cartesian form: cycle r = sqrt(-mu / a), period 2 pi / omega
    r2 = y[0] ** 2 + y[1] ** 2
    return np.array([p[0] * y[0] - p[1] * y[1] + p[2] * y[0] * r2, p[1] * y[0] + p[0] * y[1] + p[2] * y[1] * r2])


def quintic(t, y, p):
    # r' = r (mu + r^2 - r^4), theta' = omega: subcritical Hopf at 0, cycles mu = r^4 - r^2, fold at mu = -1/4 (r^2 = 1/2)
    r2 = y[0] ** 2 + y[1] ** 2
    g = p[0] + r2 - r2 * r2
    return np.array([g * y[0] - p[1] * y[1], p[1] * y[0] + g * y[1]])


def brusselator(t, y, p):
    # x' = a - (b + 1) x + x^2 y, y' = b x - x^2 y: equilibrium (a, b / a), supercritical Hopf at b = 1 + a^2, omega = a
    return np.array([p[0] - (p[1] + 1.0) * y[0] + y[0] ** 2 * y[1], p[1] * y[0] - y[0] ** 2 * y[1]])


def transverse(t, y, p):
    """The unit circle in (x, y) at frequency omega = p[1] for every nu = p[0]; about it the deviation w = (r - 1, z) obeys
    w' = R S R^T w + psi J w + (k omega / 2) J w, R = R(k theta / 2), S = diag(nu, d): multipliers (-1)^k e^{nu T}, (-1)^k e^{d T}
    (psi = 0), or e^{(nu +- i psi) T} (k = 0, d = nu). p = (nu, omega, k, psi, d)."""
    nu, om, k, psi, d = p[0], p[1], p[2], p[3], p[4]
    r = np.sqrt(y[0] ** 2 + y[1] ** 2)  # np, not math: analytic, so the tangents are exact by the complex step
    u, z = r - 1.0, y[2]
    c = (1.0 - k) + k * y[0] / r  # cos(k theta), k in {0, 1}
    s = k * y[1] / r
    h, q = 0.5 * (nu + d), 0.5 * (nu - d)
    rot = psi + 0.5 * k * om
    du = h * u + q * (c * u + s * z) - rot * z
    dz = h * z + q * (s * u - c * z) + rot * u
    return np.array([-om * y[1] + y[0] / r * du, om * y[0] + y[1] / r * du, dz])


@pytest.mark.parametrize("a", [-1.0, 1.0])
def test_hopf_normal_form_both_signs_closed_form(a):
    omega = 2.0
    flow = Flow(normal_form, [0.0, 0.0], [-0.3, omega, a])
    h = locate_hopf(flow, [0.0, 0.0], 0, 0.5)
    assert h is not None and h.located and abs(h.value) < 1e-12
    assert h.omega == pytest.approx(omega, rel=1e-12) and h.crossing == pytest.approx(1.0, rel=1e-6)
    assert h.l1 == pytest.approx(2 * a / omega, rel=1e-5)  # Kuznetsov's normalisation <q, q> = 1
    expected = "supercritical" if a < 0 else "subcritical"
    br = continue_from_hopf(flow, h, 0, (-0.5, 0.5), step=0.05)
    assert h.kind == expected and br.character == expected
    assert br.status == "ok" and len(br.points) >= 5 and abs(br.values[-1]) == 0.5  # out to the end of the interval
    mu = br.values
    assert np.all(mu * a < 0)  # a < 0: mu > 0, the side where the equilibrium is unstable
    assert np.max(np.abs(br.amplitudes - np.sqrt(-mu / a))) < 1e-6
    assert np.max(np.abs(br.periods - 2 * math.pi / omega)) < 1e-8
    # The radial multiplier: d/dr (mu r + a r^3) = -2 mu on the cycle; the trivial one is 1.
    radial = np.array([pt.multipliers[0].real for pt in br.points])
    assert np.max(np.abs(radial - np.exp(-2 * mu * 2 * math.pi / omega))) < 1e-6
    assert max(abs(pt.trivial - 1.0) for pt in br.points) < 1e-7
    assert all(pt.stable == (a < 0) for pt in br.points)
    assert br.bifurcations == []


def test_subcritical_hopf_cycles_fold_at_minus_a_quarter():
    flow = Flow(quintic, [0.0, 0.0], [-0.1, 1.0])
    h = locate_hopf(flow, [0.0, 0.0], 0, 0.3, steps=4)
    assert abs(h.value) < 1e-12 and h.l1 == pytest.approx(2.0, rel=1e-5) and h.kind == "subcritical"
    br = continue_from_hopf(flow, h, 0, (-0.5, 0.1), step=0.05)
    assert br.character == "subcritical"
    folds = [b for b in br.bifurcations if b.kind == "fold"]
    assert len(folds) == 1 and folds[0].located and abs(folds[0].value + 0.25) < 1e-10
    r2 = br.amplitudes ** 2
    assert np.max(np.abs(br.values - (r2 * r2 - r2))) < 1e-7  # every cycle on mu = r^4 - r^2
    # Unstable below the fold's radius, stable above it; the branch goes on to the interval's end.
    for pt in br.points:
        if abs(pt.amplitude ** 2 - 0.5) > 1e-3:
            assert pt.stable == (pt.amplitude ** 2 > 0.5)
    assert br.values[-1] == pytest.approx(0.1) and br.amplitudes[-1] > 1.0


def test_continuing_a_given_cycle_agrees_with_find_limit_cycle():
    # The quintic's large cycle from mu = -0.2 to the fold and back (without the Hopf start), and van der Pol in mu.
    flow = Flow(quintic, [1.0, 0.0], [-0.2, 1.0])
    r = math.sqrt((1 + math.sqrt(1 - 0.8)) / 2)
    br = continue_cycle(flow, [1.02 * r, 0.0], 6.0, 0, -0.3, step=0.05)
    assert br.status == "ok" and [b.kind for b in br.bifurcations] == ["fold"]
    assert abs(br.bifurcations[0].value + 0.25) < 1e-10 and br.values[-1] == pytest.approx(-0.2)  # back at the start

    def vdp(t, y, p):
        return np.array([y[1], p[0] * (1 - y[0] ** 2) * y[1] - y[0]])

    c = find_limit_cycle(vdp, [2.0, 0.0], [1.0], period=6.5)
    br = continue_cycle(Flow(vdp, [2.0, 0.0], [1.0]), c.state, c.period, 0, 2.0, step=0.1)
    assert br.status == "ok" and br.values[0] == pytest.approx(1.0) and br.values[-1] == pytest.approx(2.0)
    assert abs(br.periods[0] - 6.663286859323130) < 1e-8
    ref = find_limit_cycle(vdp, br.points[-1].state, [2.0], period=br.periods[-1] * 1.01)
    assert ref.ok and abs(br.periods[-1] - ref.period) < 1e-8
    assert all(pt.stable for pt in br.points) and br.bifurcations == []


def test_brusselator_supercritical_hopf_at_one_plus_a_squared():
    a = 1.0
    flow = Flow(brusselator, [a, 1.5], [a, 1.5])
    h = locate_hopf(flow, [a, 1.5], 1, 3.0, steps=6)
    assert abs(h.value - (1 + a * a)) < 1e-11 and h.omega == pytest.approx(a, rel=1e-9)
    assert h.kind == "supercritical"
    br = continue_from_hopf(flow, h, 1, (1.5, 2.6), step=0.05)
    assert br.character == "supercritical" and br.status == "ok" and br.values[-1] == pytest.approx(2.6)
    assert all(pt.stable for pt in br.points) and np.all(np.diff(br.amplitudes) > 0)
    # Near the Hopf point the period is 2 pi / omega and the radius grows like sqrt(b - b_H).
    assert br.periods[0] == pytest.approx(2 * math.pi / a, rel=1e-3)


@pytest.mark.parametrize("k, psi, d, kind", [(1.0, 0.0, -1.0, "period-doubling"), (0.0, 0.0, -1.0, "branch-point"),
                                             (0.0, 0.3, None, "neimark-sacker")])
def test_cycle_bifurcations_from_the_nontrivial_multipliers(k, psi, d, kind):
    omega = 1.0
    p = np.array([-0.2, omega, k, psi, -1.0 if d is None else d])
    if d is None:
        p_of = lambda nu: np.array([nu, omega, k, psi, nu])  # noqa: E731
        param, start = p_of, -0.2
    else:
        param, start = 0, None
    flow = Flow(transverse, [1.0, 0.0, 0.0], p)
    br = continue_cycle(flow, [1.0, 0.0, 0.0], 2 * math.pi / omega, param, 0.3, start=start, step=0.1)
    assert br.status == "ok" and br.values[-1] == pytest.approx(0.3)
    assert [b.kind for b in br.bifurcations] == [kind]
    b = br.bifurcations[0]
    assert b.located and abs(b.value) < 1e-10
    if kind == "period-doubling":
        assert np.min(np.abs(b.multipliers + 1.0)) < 1e-8
    if kind == "neimark-sacker":
        assert b.frequency == pytest.approx(psi / omega, rel=1e-6)
    assert np.max(np.abs(br.periods - 2 * math.pi / omega)) < 1e-8


def test_a_forced_flow_is_refused():
    with pytest.raises(ValueError, match="autonomous"):
        continue_cycle(Flow(normal_form, [1.0, 0.0], [0.1, 1.0, -1.0], period=1.0), [1.0, 0.0], 6.0, 0, 0.5)
