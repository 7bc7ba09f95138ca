"""Branch switching at branch points, and every bifurcation located to 1e-10 relative without ``jac=``.

Systems: the Duffing oscillator x'' + 0.2x' + x + x^3 = cos(w t) continued in w (its two folds), and the
Ueda oscillator x'' + 0.1x' + x^3 = B cos t continued in B: its symmetric orbit (x(t + pi) = -x(t)), the
symmetry-breaking pitchfork, the symmetric branch's two folds, and the asymmetric branch reached by switching
there, with its period-doubling cascade 1 -> 2 -> 4 -> 8.

Reference (independent of rotorrub's shooting): each bifurcation's defining system solved directly with scipy
(tests/orbit_reference.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from orbit_reference import reference_duffing_fold, reference_ueda, ueda_variational
from scipy.integrate import solve_ivp

from rotorrub.dynamics.orbits import continue_branch, find_orbit

TWO_PI = 2.0 * math.pi
RTOL = 1e-10


def ueda(t, y, p):
    return np.array([y[1], -0.1 * y[1] - y[0] ** 3 + p[0] * np.cos(t)])


def duffing_tau(t, y, p):  # in tau = w t (period 2 pi), y = (x, dx/dtau)
    w = p[0]
    return np.array([y[1], (-0.2 * w * y[1] - y[0] - y[0] ** 3 + np.cos(t)) / (w * w)])


# ---- the tests ----------------------------------------------------------------------------------
def test_duffing_folds_to_1e_10_without_jac():
    br = continue_branch(duffing_tau, [0.3, 0.0], [0.5], param=0, to=2.5, period=TWO_PI, step=0.05)
    assert br.status == "ok", br.message
    folds = [b for b in br.bifurcations if b.kind == "fold"]
    assert len(folds) == 2
    for f in folds:
        assert f.located
        w = f.value
        ref = reference_duffing_fold(f.state[0], f.state[1] * w, w)  # dx/dt = w dx/dtau
        assert abs(w - ref) <= RTOL * abs(ref), (w, ref, abs(w - ref) / ref)


@pytest.fixture(scope="module")
def symmetric_start():
    o = find_orbit(ueda, [2.717, 0.438], [6.5], period=TWO_PI)
    assert o.ok
    half = solve_ivp(ueda_variational, (0.0, math.pi), np.concatenate([o.state, np.eye(2).ravel()]), method="DOP853",
                     rtol=1e-12, atol=1e-13, args=(6.5,)).y[:2, -1]
    assert np.max(np.abs(half + o.state)) < 1e-8  # x(t + pi) = -x(t): the symmetric orbit
    return o.state


def test_ueda_symmetric_branch_point_and_folds_to_1e_10(symmetric_start):
    br = continue_branch(ueda, symmetric_start, [6.5], param=0, to=20.0, period=TWO_PI, max_points=300, switch=False)
    assert br.status == "ok", br.message
    kinds = [(b.kind, b.value) for b in br.bifurcations]
    assert [k for k, _ in kinds] == ["branch-point", "fold", "fold"], kinds
    for b in br.bifurcations:
        assert b.located
        ref, _ = reference_ueda("branch-point" if b.kind == "branch-point" else "symmetric-fold", b.state, b.value)
        assert abs(b.value - ref) <= RTOL * abs(ref), (b.kind, b.value, ref, abs(b.value - ref) / ref)


def test_ueda_asymmetric_branch_and_its_cascade_by_switching_at_the_branch_point(symmetric_start):
    br = continue_branch(ueda, symmetric_start, [6.5], param=0, to=17.0, period=TWO_PI, max_points=60, max_period=8)
    bp = br.bifurcations[0]
    assert bp.kind == "branch-point"
    assert len(br.children) == 1  # the asymmetric pair: one of the two mirror images is followed
    asym = br.children[0]
    assert asym.n == 1 and asym.points[0].value == bp.value
    pds = {b.n: b for b in br.all_bifurcations() if b.kind == "period-doubling"}
    assert sorted(pds) == [1, 2, 4, 8]
    for n, b in pds.items():
        assert b.located
        ref, _ = reference_ueda("period-doubling", b.state, b.value, n=n)
        assert abs(b.value - ref) <= RTOL * abs(ref), (n, b.value, ref, abs(b.value - ref) / ref)


def test_a_pitchfork_met_from_the_asymmetric_side_is_reported_and_switched():
    a = find_orbit(ueda, [4.0, 0.29], [16.0], period=TWO_PI)  # the asymmetric orbit
    br = continue_branch(ueda, a.state, [16.0], param=0, to=17.0, period=TWO_PI, step=0.005, max_period=1)
    bps = [b for b in br.bifurcations if b.kind == "branch-point"]
    assert len(bps) == 1 and "on an arm" in br.message
    ref, _ = reference_ueda("branch-point", bps[0].state, bps[0].value)
    assert abs(bps[0].value - ref) <= RTOL * ref, (bps[0].value, ref, abs(bps[0].value - ref) / ref)
    assert br.children and max(br.children[0].values) == 17.0  # the symmetric branch, followed on to the end


def test_ueda_lower_branch_point_and_the_asymmetric_folds_by_switching(symmetric_start):
    """Down from B = 6.5: the symmetric orbit breaks symmetry at B = 2.2864; the asymmetric pair born there
    folds twice (3.566 and 3.085: a hysteresis loop) and doubles at 4.876 before it leaves the interval."""
    br = continue_branch(ueda, symmetric_start, [6.5], param=0, to=1.0, period=TWO_PI, max_period=1)
    assert br.status == "ok" and br.values[-1] == 1.0, br.message
    assert [b.kind for b in br.bifurcations] == ["branch-point"]
    assert len(br.children) == 1
    asym = br.children[0]
    assert [b.kind for b in asym.bifurcations] == ["fold", "fold", "period-doubling"]
    for b in br.bifurcations + asym.bifurcations:
        assert b.located
        kind = "branch-point" if b.kind == "branch-point" else b.kind
        ref, _ = reference_ueda(kind, b.state, b.value)
        assert abs(b.value - ref) <= RTOL * abs(ref), (b.kind, b.value, ref, abs(b.value - ref) / ref)
