"""Exact tangents for a user's plain right-hand side, against hand-written Jacobians.

References: the analytic Jacobians of the Duffing, Ueda and Lorenz systems
(the Jacobian and the monodromy matrix from ``jac=`` must agree with the
default's to rounding), the Ueda branch with ``jac=`` (the default must run
it through as well), and a compilation counter (a second call with the same
function compiles nothing).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import pytest

from rotorrub.dynamics.integrate import Dopri5
from rotorrub.dynamics.lyapunov import max_lyapunov
from rotorrub.dynamics.maps import Flow, monodromy
from rotorrub.dynamics.orbits import continue_branch, find_orbit
from rotorrub.dynamics.tangent import compilations, system_from_function

TWO_PI = 2.0 * math.pi


def duffing(t, y, p):
    return np.array([y[1], -p[0] * y[1] - y[0] - y[0] ** 3 + p[1] * np.cos(p[2] * t)])


def duffing_jac(t, y, p):
    return np.array([[0.0, 1.0], [-1.0 - 3.0 * y[0] ** 2, -p[0]]])


def ueda(t, y, p):
    return np.array([y[1], -0.1 * y[1] - y[0] ** 3 + p[0] * np.cos(t)])


def ueda_jac(t, y, p):
    return np.array([[0.0, 1.0], [-3.0 * y[0] ** 2, -0.1]])


def lorenz(t, y, p):
    return np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])


def lorenz_jac(t, y, p):
    return np.array([[-p[0], p[0], 0.0], [p[1] - y[2], -1.0, -y[0]], [y[1], y[0], -p[2]]])


CASES = [
    (duffing, duffing_jac, [0.3, -0.2], [0.2, 1.0, 1.2], TWO_PI / 1.2),
    (ueda, ueda_jac, [2.5, 0.0], [12.0], TWO_PI),
    (lorenz, lorenz_jac, [1.0, 1.0, 20.0], [10.0, 28.0, 8.0 / 3.0], 0.5),
]


@pytest.mark.parametrize("f, jac, y0, p, period", CASES, ids=["duffing", "ueda", "lorenz"])
def test_default_jacobian_and_monodromy_are_the_analytic_ones(f, jac, y0, p, period):
    exact, y = system_from_function(f, y0, p, jac=jac, period=period)
    default, _ = system_from_function(f, y0, p, period=period)
    assert default.derivatives == "complex-step" and exact.derivatives == "analytic"
    rng = np.random.default_rng(3)
    n = y.size
    for _ in range(5):
        yy = np.ascontiguousarray(y + rng.standard_normal(n))
        Ja, Jd = np.empty((n, n)), np.empty((n, n))
        exact.jac(0.7, yy, exact.p, Ja, np.empty(n))
        default.jac(0.7, yy, default.p, Jd, np.empty(n))
        assert np.abs(Jd - Ja).max() <= 1e-14 * max(1.0, np.abs(Ja).max())
    Ma = monodromy(Flow(exact).stroboscopic(exact.period), y).V
    Md = monodromy(Flow(default).stroboscopic(default.period), y).V
    assert np.abs(Md - Ma).max() <= 1e-12 * np.abs(Ma).max()


def test_non_analytic_right_hand_sides_fall_back_to_central_differences_and_say_why():
    def duffing_abs(t, y, p):  # y0 |y0|^2 = y0^3: smooth, but abs strips the complex step
        return np.array([y[1], -0.2 * y[1] - y[0] - y[0] * abs(y[0]) ** 2 + np.cos(t)])

    hidden_abs = nb.njit(lambda x: abs(x))

    def duffing_hidden(t, y, p):  # the non-analytic call sits in a helper the name check cannot read
        return np.array([y[1], -0.2 * y[1] - y[0] - y[0] * hidden_abs(y[0]) ** 2 + np.cos(t)])

    def duffing_math(t, y, p):  # math.cos takes no complex argument
        return np.array([y[1], -0.2 * y[1] - y[0] - y[0] ** 3 + math.cos(t + 0.0 * y[0])])

    exact, y = system_from_function(duffing, [0.3, -0.2], [0.2, 1.0, 1.0], jac=duffing_jac, period=TWO_PI)
    Ma = monodromy(Flow(exact).stroboscopic(exact.period), y).V
    for f, why in ((duffing_abs, "abs"), (duffing_hidden, "differs from central differences"),
                   (duffing_math, "does not compile for a complex state")):
        s, _ = system_from_function(f, [0.3, -0.2], [0.2, 1.0, 1.0], period=TWO_PI)
        assert s.derivatives == "central-difference" and why in s.derivatives_note and s.jvp is None
        # eps^(2/3) products: the monodromy to well below the integrator's tolerance
        assert np.abs(monodromy(Flow(s).stroboscopic(s.period), y).V - Ma).max() <= 1e-8 * np.abs(Ma).max()


@pytest.mark.parametrize("guess", [[0.89, -1.29], [3.3, -0.85]], ids=["stable", "saddle"])
def test_ueda_branch_runs_through_without_jac_as_with_it(guess):
    start = find_orbit(ueda, guess, [12.0], period=TWO_PI)
    assert start.ok
    for b in (12.47, 13.31, 14.02):  # forward-difference tangents: Newton stalled at 14.02 from the saddle
        assert find_orbit(ueda, start.state, [b], period=TWO_PI).ok
    plain = continue_branch(ueda, start.state, [12.0], param=0, to=15.0, period=TWO_PI)
    exact = continue_branch(ueda, start.state, [12.0], param=0, to=15.0, period=TWO_PI, jac=ueda_jac)
    assert plain.status == "ok" and plain.values[-1] == 15.0, plain.message
    assert exact.status == "ok" and exact.values[-1] == 15.0
    assert np.abs(plain.states[-1] - exact.states[-1]).max() < 1e-8
    kinds = [(b.kind, b.value) for b in plain.all_bifurcations()]
    ref = [(b.kind, b.value) for b in exact.all_bifurcations()]
    assert [k for k, _ in kinds] == [k for k, _ in ref]
    assert all(abs(a - b) < 1e-7 * abs(b) for (_, a), (_, b) in zip(kinds, ref, strict=True))


def test_a_second_call_with_the_same_function_compiles_nothing():
    def spring(t, y, p):
        return np.array([y[1], -p[0] * y[1] - y[0] + np.cos(t)])

    first = compilations()
    max_lyapunov(spring, [0.1, 0.0], [0.3], 20.0, interval=TWO_PI)
    find_orbit(spring, [0.1, 0.0], [0.3], period=TWO_PI)
    continue_branch(spring, [0.1, 0.0], [0.3], param=0, to=0.4, period=TWO_PI, max_points=3)
    compiled = compilations() - first
    assert compiled >= 2  # the system and (at least) its tangent system
    again = compilations()
    max_lyapunov(spring, [0.2, 0.0], [0.25], 20.0, interval=TWO_PI)
    find_orbit(spring, [0.2, 0.0], [0.25], period=TWO_PI)
    continue_branch(spring, [0.2, 0.0], [0.25], param=0, to=0.4, period=TWO_PI, max_points=3)
    assert compilations() == again


def test_a_failure_mid_branch_ends_it_with_its_status_and_where():
    def breaks(t, y, p):  # a damped linear orbit until p0 = 1.5, beyond it a finite-time blow-up
        g = 1e3 * y[0] ** 3 if p[0] > 1.5 else 0.0 * y[0]
        return np.array([y[1], -y[0] - 0.2 * y[1] + np.cos(t) + g])

    br = continue_branch(breaks, [0.0, 0.0], [1.0], param=0, to=2.0, period=TWO_PI, step=0.1, switch=False)
    assert br.status != "ok" and "stops at" in br.message
    stop = float(br.message.rsplit("stops at ", 1)[1])
    assert stop == pytest.approx(br.values[-1], rel=1e-9) and 1.4 < stop <= 1.5
    tiny = continue_branch(breaks, [0.0, 0.0], [1.0], param=0, to=2.0, period=TWO_PI, solver=Dopri5(max_steps=5))
    assert tiny.status == "max-steps" and "no orbit found at the start" in tiny.message and not tiny.points


def test_a_branch_that_cannot_close_on_its_end_value_says_so():
    def refuse_end(v):  # a model that accepts values past the end but not the end itself
        if v == 1.4:
            raise ValueError("refused")
        return np.array([v])

    def spring(t, y, p):
        return np.array([y[1], -y[0] - 0.2 * y[1] + p[0] * np.cos(t)])

    br = continue_branch(spring, [0.0, 0.0], [1.0], param=refuse_end, start=1.0, to=1.4, period=TWO_PI, step=0.1,
                         switch=False)
    assert br.status == "invalid-parameter" and "end value 1.4" in br.message
    assert f"stops at {br.values[-1]:.10g}" in br.message and br.values[-1] < 1.4


SPRING_SOURCE = """
def spring(t, y, p):
    return np.array([y[1], -p[0] * y[1] - STIFFNESS * y[0] + np.cos(t)])
"""


def define_spring(stiffness: float):
    """A new function object from the same source each call (as a notebook cell run again)."""
    namespace = {"np": np, "STIFFNESS": stiffness}
    exec(SPRING_SOURCE, namespace)
    return namespace["spring"]


def test_the_same_source_defined_again_compiles_nothing_and_a_changed_global_compiles_afresh():
    first = define_spring(1.0)
    a = max_lyapunov(first, [0.1, 0.0], [0.3], 20.0, interval=TWO_PI)
    again = compilations()
    second = define_spring(1.0)
    assert second is not first
    b = max_lyapunov(second, [0.1, 0.0], [0.3], 20.0, interval=TWO_PI)
    assert compilations() == again
    assert b.mle == a.mle
    stiffer = define_spring(4.0)  # numba freezes the global: this must compile its own
    system, y0 = system_from_function(stiffer, [0.1, 0.0], [0.3])
    assert compilations() > again
    out = np.empty(2)
    system.rhs(0.0, y0, system.p, out)
    assert out[1] == pytest.approx(-4.0 * 0.1 + 1.0)
