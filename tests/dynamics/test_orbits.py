"""Periodic orbits, Floquet multipliers and continuation against independent references."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.dynamics.orbits import continue_branch, find_orbit

TWO_PI = 2.0 * math.pi



def oscillator(t, y, p):
    return np.array([y[1], -2.0 * p[0] * p[1] * y[1] - p[1] ** 2 * y[0] + p[2] * np.cos(t)])



def oscillator_jac(t, y, p):
    return np.array([[0.0, 1.0], [-p[1] ** 2, -2.0 * p[0] * p[1]]])



@pytest.mark.parametrize("jac", [None, oscillator_jac])
def test_forced_linear_oscillator_multipliers_and_orbit_in_closed_form(jac):
    zeta, omega, force = 0.1, 1.7, 1.0
    o = find_orbit(oscillator, [0.0, 0.0], [zeta, omega, force], period=TWO_PI, jac=jac)
    assert o.status == "ok" and o.stable
    lam = (-zeta * omega + 1j * omega * math.sqrt(1 - zeta**2)) * TWO_PI
    expected = np.sort_complex(np.array([np.exp(lam), np.exp(np.conj(lam))]))
    assert np.allclose(np.sort_complex(o.multipliers), expected, rtol=0, atol=1e-7)
    # x = Re(A e^{it}) with A = F / (omega^2 - 1 + 2 i zeta omega): x(0) = Re A, x'(0) = -Im A
    A = force / complex(omega**2 - 1.0, 2.0 * zeta * omega)
    assert np.allclose(o.state, [A.real, -A.imag], atol=1e-7)
    # a linear map: Newton lands in one step from rest
    assert o.iterations == 1 and o.residual < 1e-8



def duffing(t, y, p):
    # tau = w t: w^2 x'' + 2 zeta w x' + x + beta x^3 = F cos(tau); forcing period 2 pi in tau
    w = p[0]
    return np.array([y[1], (p[3] * np.cos(t) - 2.0 * p[1] * w * y[1] - y[0] - p[2] * y[0] ** 3) / (w * w)])



def test_hardening_duffing_folds_bound_the_hysteresis_of_a_brute_force_sweep():
    from rotorrub.dynamics.integrate import Dopri5, Output, integrate
    from rotorrub.dynamics.orbits.maps import make_map

    p = [0.5, 0.05, 1.0, 0.1]
    br = continue_branch(duffing, [0.1, 0.0], p, param=0, to=2.0, period=TWO_PI, step=0.05)
    folds = sorted(b.value for b in br.bifurcations if b.kind == "fold")
    assert len(folds) == 2 and br.status == "ok"
    lower, upper = folds
    # between the folds the branch is unstable (a saddle), outside stable
    mid = (br.values > lower + 1e-3) & (br.values < upper - 1e-3) & ~br.stable
    assert mid.any()
    # brute force: sweep w up and down, each point from the previous end state, amplitude = max |x| per period
    system = make_map(duffing, [0.1, 0.0], p, period=TWO_PI)[0].system
    solver = Dopri5(rtol=1e-8, atol=1e-10)

    def sweep(ws):
        y = np.array([0.1, 0.0])
        amp = []
        for w in ws:
            s = type(system)(**{**system.__dict__, "p": np.array([w, 0.05, 1.0, 0.1])})
            tr = integrate(s, y, solver, transient=150, periods=1, output=Output(samples_per_period=64))
            y = tr.y_final
            amp.append(np.max(np.abs(tr.dense[:, 0])))
        return np.array(amp)

    grid = np.arange(1.0, 1.40, 0.0125)
    up, down = sweep(grid), sweep(grid[::-1])[::-1]
    jump_up = np.argmax(up[:-1] - up[1:])  # the up sweep falls off the upper fold
    jump_down = np.argmax(down[:-1] - down[1:])  # the down sweep climbs at the lower fold
    assert up[jump_up] - up[jump_up + 1] > 0.3 and down[jump_down] - down[jump_down + 1] > 0.3
    assert grid[jump_up] <= upper <= grid[jump_up + 1]
    assert grid[jump_down] <= lower <= grid[jump_down + 1]
    # the lower fold's curve in (w, F) ends where a one-parameter branch at that F locates its fold
    from rotorrub.dynamics.orbits import continue_curve

    fold = min((b for b in br.bifurcations if b.kind == "fold"), key=lambda b: b.value)
    curve = continue_curve(duffing, None, p, bifurcation=fold, param=0, param2=3, to2=0.07, period=TWO_PI)
    assert curve.status == "ok" and curve.values2[-1] == 0.07
    other = continue_branch(duffing, [0.1, 0.0], [0.5, 0.05, 1.0, 0.07], param=0, to=2.0, period=TWO_PI, step=0.05)
    lower_007 = min(b.value for b in other.bifurcations if b.kind == "fold")
    assert abs(curve.values[-1] - lower_007) < 1e-6 * lower_007
    assert all(abs(np.max(np.abs(q.multipliers)) - 1.0) < 1e-5 for q in curve.points)  # a multiplier at +1 all along



def logistic(y, p):
    return np.array([p[0] * y[0] * (1.0 - y[0])])



def test_logistic_fixed_point_and_period_doubling_cascade():
    o = find_orbit(logistic, [0.5], [2.8], discrete=True)
    assert abs(o.state[0] - (1 - 1 / 2.8)) < 1e-8 and abs(o.multipliers[0] - (2 - 2.8)) < 1e-6
    br = continue_branch(logistic, [0.6], [2.5], param=0, to=3.5, discrete=True, step=0.05)
    pd = [b for b in br.all_bifurcations() if b.kind == "period-doubling"]
    assert [b.n for b in pd] == [1, 2]
    assert abs(pd[0].value - 3.0) <= 1e-6 * 3.0
    assert abs(pd[1].value - (1 + math.sqrt(6))) <= 1e-6 * (1 + math.sqrt(6))
    # the switched branch holds the 2-cycle: x = (r + 1 +- sqrt((r + 1)(r - 3))) / (2 r)
    two = br.children[0]
    assert two.n == 2
    r = two.values[1:]
    x = two.states[1:, 0]
    disc = np.sqrt((r + 1) * (r - 3))
    closed = np.minimum(np.abs(x - (r + 1 + disc) / (2 * r)), np.abs(x - (r + 1 - disc) / (2 * r)))
    assert np.max(closed) < 1e-7
    # stable between the doublings, unstable beyond (multiplier of the 2-cycle: 4 + 2r - r^2)
    stable = two.stable[1:]
    assert np.all(stable[(r > 3.01) & (r < 3.44)])
    assert not np.any(stable[r > 3.46])



def test_henon_fixed_point_doubles_at_three_quarters_one_minus_b_squared():
    b = 0.3

    def henon(y, p):
        return np.array([1.0 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]])

    def henon_jac(y, p):
        return np.array([[-2.0 * p[0] * y[0], 1.0], [p[1], 0.0]])

    for jac in (None, henon_jac):
        br = continue_branch(henon, [0.5, 0.15], [0.1, b], param=0, to=0.6, discrete=True, step=0.05, jac=jac)
        pd = [x for x in br.bifurcations if x.kind == "period-doubling"]
        a_pd = 3 * (1 - b) ** 2 / 4
        assert len(pd) == 1 and abs(pd[0].value - a_pd) <= 1e-6 * a_pd
        x_star = ((b - 1) + math.sqrt((1 - b) ** 2 + 4 * a_pd)) / (2 * a_pd)
        assert abs(pd[0].state[0] - x_star) < 1e-6
        assert min(abs(pd[0].multipliers + 1)) < 1e-5



def test_start_far_from_any_orbit_is_not_converged_with_the_residual():
    # the logistic map at r = 3.2 from outside [0, 1] diverges: a clear status, no exception
    o = find_orbit(logistic, [5.0], [3.2], discrete=True, max_iter=5)
    assert o.status in ("not-converged", "blow-up") and not o.stable
    with pytest.raises(ValueError, match="period"):
        find_orbit(oscillator, [0.0, 0.0], [0.1, 1.0, 1.0])



def test_delayed_logistic_map_neimark_sacker_at_r_2_with_frequency_one_sixth():
    # x' = r x (1 - y), y' = x: fixed point 1 - 1/r, Jacobian [[1, 1 - r], [1, 0]]: |mu|^2 = r - 1, trace 1
    def delayed(y, p):
        return np.array([p[0] * y[0] * (1.0 - y[1]), y[0]])

    br = continue_branch(delayed, [0.4, 0.4], [1.5], param=0, to=2.3, discrete=True, step=0.05)
    ns = [b for b in br.bifurcations if b.kind == "neimark-sacker"]
    assert len(ns) == 1 and abs(ns[0].value - 2.0) <= 2e-6
    assert abs(ns[0].frequency - 1.0 / 6.0) < 1e-6
    assert np.allclose(np.abs(ns[0].multipliers), 1.0, atol=1e-6)
    assert not [b for b in br.bifurcations if b.kind in ("fold", "period-doubling")]



def test_henon_period_doubling_curve_in_a_b_plane_is_three_quarters_one_minus_b_squared():
    from rotorrub.dynamics.orbits import continue_curve

    def henon(y, p):
        return np.array([1.0 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]])

    br = continue_branch(henon, [0.5, 0.15], [0.1, 0.3], param=0, to=0.6, discrete=True, step=0.05)
    pd = [x for x in br.bifurcations if x.kind == "period-doubling"][0]
    c = continue_curve(henon, None, [pd.value, 0.3], bifurcation=pd, param=0, param2=1, to2=-0.2, discrete=True,
                       max_points=400)
    assert c.status == "ok" and c.values2[0] == 0.3 and c.values2[-1] == -0.2
    assert np.max(np.abs(c.values - 3 * (1 - c.values2) ** 2 / 4)) < 1e-6
    with pytest.raises(ValueError, match="branch points"):
        continue_curve(henon, [0.5, 0.15], [0.3, 0.3], kind="branch-point", to2=0.1, discrete=True)



def test_fold_curve_of_a_quadratic_map_is_a_equals_minus_b_squared_over_four():
    from rotorrub.dynamics.orbits import continue_curve

    def g(y, p):  # fixed points x^2 - b x - a = 0: fold where b^2 + 4 a = 0, at x = b / 2
        return np.array([y[0] + p[0] + p[1] * y[0] - y[0] ** 2])

    br = continue_branch(g, [0.7], [0.5, 0.0], param=0, to=-0.5, discrete=True, step=0.05)
    fold = [b for b in br.bifurcations if b.kind == "fold"]
    assert len(fold) == 1 and abs(fold[0].value) < 1e-9
    c = continue_curve(g, None, [fold[0].value, 0.0], bifurcation=fold[0], param=0, param2=1, to2=1.0, discrete=True)
    assert c.status == "ok" and c.values2[-1] == 1.0 and len(c.points) > 3
    assert np.max(np.abs(c.values + c.values2**2 / 4)) < 1e-8
    assert np.max(np.abs(c.states[:, 0] - c.values2 / 2)) < 1e-6



def test_autonomous_limit_cycles_hopf_normal_form_closed_form_and_van_der_pol_period():
    from rotorrub.dynamics.orbits import find_limit_cycle

    lam, omega, b = 0.5, 1.0, 0.3

    def hopf(t, y, p):
        # polar form r' = r (lam - r^2), theta' = omega + b r^2: cycle r = sqrt(lam), T = 2 pi / (omega + b lam)
        r2 = y[0] ** 2 + y[1] ** 2
        w = p[1] + p[2] * r2
        return np.array([y[0] * (p[0] - r2) - y[1] * w, y[1] * (p[0] - r2) + y[0] * w])

    c = find_limit_cycle(hopf, [1.0, 0.0], [lam, omega, b], period=6.0)
    T = TWO_PI / (omega + b * lam)
    assert c.status == "ok" and c.stable and abs(c.period - T) < 1e-9
    assert abs(math.hypot(*c.state) - math.sqrt(lam)) < 1e-9
    assert abs(c.multipliers[c.trivial] - 1.0) < 1e-7
    assert abs(c.nontrivial[0] - math.exp(-2 * lam * T)) < 1e-8  # radial: d/dr r (lam - r^2) = -2 lam
    # Van der Pol, mu = 1: period 6.663286859323130 (published reference value)
    vdp = find_limit_cycle(lambda t, y, p: np.array([y[1], p[0] * (1 - y[0] ** 2) * y[1] - y[0]]), [2.0, 0.0], [1.0],
                           period=6.5)
    assert vdp.status == "ok" and abs(vdp.period - 6.663286859323130) < 1e-8



def test_period_doubling_bubble_is_followed_once_and_ends_where_it_rejoins():
    """x' = -(1 + g) x + x^3, g = 0.1 - l^2: x = 0 doubles at l = -+sqrt(0.1); the 2-cycle x^2 = g joins both."""

    def g(y, p):
        return np.array([-(1.0 + 0.1 - p[0] ** 2) * y[0] + y[0] ** 3])

    br = continue_branch(g, [0.0], [-1.0], param=0, to=1.0, discrete=True, step=0.05)
    pd = [b for b in br.bifurcations if b.kind == "period-doubling"]
    assert [round(b.value, 6) for b in pd] == [round(-math.sqrt(0.1), 6), round(math.sqrt(0.1), 6)]
    assert len(br.children) == 1 and br.values[-1] == 1.0
    bubble = br.children[0]
    assert bubble.n == 2 and "rejoins" in bubble.message
    ends = [b for b in bubble.bifurcations if b.kind == "branch-point"]
    assert len(ends) == 1 and abs(ends[0].value - math.sqrt(0.1)) < 1e-6
    # on the 2-cycle x^2 = g to the Newton tolerance (1e-8 on the residual: |x^2 - g| up to ~2e-8, 1.2e-8
    # measured since the doubling it starts from is located to 1e-12); the last point lies beside the
    # pitchfork, where M - I of the 2-fold map vanishes and the Newton tolerance is amplified
    lam, x = bubble.values[:-1], bubble.states[:-1, 0]
    assert np.max(np.abs(x**2 - (0.1 - lam**2))) < 2e-8
    assert abs(bubble.states[-1, 0] ** 2 - (0.1 - bubble.values[-1] ** 2)) < 1e-6

