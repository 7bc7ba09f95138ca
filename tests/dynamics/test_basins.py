"""Basins of attraction (rotorrub.dynamics.basins, rotorrub.rotor.basins, ``rotorrub basins``)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numba as nb
import numpy as np
import pytest
from shared_checks import same_assignment

from rotorrub.dynamics.basins import (
    FAILED,
    UNRESOLVED,
    MapperSettings,
    assign,
    basin_entropy,
    basin_fractions,
    box_starts,
    continue_fractions,
    grid_starts,
    perturbed_starts,
    stability,
    status_counts,
)
from rotorrub.dynamics.integrate import Dopri5
from rotorrub.dynamics.system import RHS_SIG, System

DATA = Path(__file__).parents[1] / "data"



SOLVER = Dopri5(rtol=1e-9, atol=1e-11)



@nb.njit(RHS_SIG, cache=True)
def double_well_rhs(t, y, p, out):
    """x'' + delta x' - x + x^3 = 0; p = (delta,)."""
    out[0] = y[1]
    out[1] = -p[0] * y[1] + y[0] - y[0] ** 3



@nb.njit(RHS_SIG, cache=True)
def duffing_rhs(t, y, p, out):
    """x'' + delta x' + x + beta x^3 = F cos(omega t); p = (delta, beta, F, omega)."""
    out[0] = y[1]
    out[1] = -p[0] * y[1] - y[0] - p[1] * y[0] ** 3 + p[2] * math.cos(p[3] * t)



@nb.njit(RHS_SIG, cache=True)
def linear_rhs(t, y, p, out):
    """x'' + 2 zeta w0 x' + w0^2 x = F cos(t); p = (zeta, w0, F)."""
    out[0] = y[1]
    out[1] = -2.0 * p[0] * p[1] * y[1] - p[1] * p[1] * y[0] + p[2] * math.cos(t)



def double_well(delta: float = 0.25) -> System:
    # Autonomous: the "period" is only the sampling interval of the map.
    return System(rhs=double_well_rhs, jac=None, p=np.array([delta]), state_names=("x", "v"), period=2 * math.pi)



REF = json.loads((DATA / "duffing_basin_reference.json").read_text())



def duffing(omega: float = REF["omega"]) -> System:
    p = np.array([REF["delta"], REF["beta"], REF["F"], omega])
    return System(rhs=duffing_rhs, jac=None, p=p, state_names=("x", "v"), period=2 * math.pi / omega)



ZETA, W0, F = 0.05, 1.6, 1.0



def linear() -> System:
    return System(rhs=linear_rhs, jac=None, p=np.array([ZETA, W0, F]), state_names=("x", "v"), period=2 * math.pi)



def test_double_well_symmetric_grid_gives_exact_halves():
    g = np.linspace(-2.0, 2.0, 10)  # even: the origin (on the separatrix) is not a start
    starts, shape = grid_starts(np.zeros(2), [(0, g), (1, g)])
    res = assign(double_well, SOLVER, starts)
    assert len(res.attractors) == 2
    pts = sorted(a.points[0, 0] for a in res.attractors)
    assert all(a.period == 1 for a in res.attractors)
    np.testing.assert_allclose(pts, [-1.0, 1.0], atol=1e-5)  # the stable equilibria x = +-1
    fr = basin_fractions(res.labels, res.ids)
    assert [fr[i].fraction for i in res.ids] == [0.5, 0.5]
    assert fr[UNRESOLVED].count == 0 and fr[FAILED].count == 0
    assert sum(f.fraction for f in fr.values()) == pytest.approx(1.0)
    # Pointwise symmetry: the start (-x, -v) goes to the other well.
    img = res.labels.reshape(shape)
    assert np.all(img != img[::-1, ::-1])



def test_random_fractions_within_their_standard_error():
    starts = box_starts(np.zeros(2), [(0, -2.0, 2.0), (1, -2.0, 2.0)], 200, seed=3)
    res = assign(double_well, SOLVER, starts)
    fr = basin_fractions(res.labels, res.ids)
    for i in res.ids:
        assert fr[i].uncertainty == pytest.approx(math.sqrt(fr[i].fraction * (1 - fr[i].fraction) / 200))
        assert abs(fr[i].fraction - 0.5) <= 3 * fr[i].uncertainty  # exact 1/2 by symmetry



def _reference_labels():
    n = REF["grid"]["x"][2]
    return np.array([c == "L" for c in REF["labels"]]).reshape(n, n)



def _large_id(res, omega: float = REF["omega"]) -> int:
    """The attractor whose stroboscopic point has the larger harmonic amplitude sqrt(x^2 + (v / omega)^2)."""
    amp = {a.id: float(np.hypot(a.points[0, 0], a.points[0, 1] / omega)) for a in res.attractors}
    return max(amp, key=amp.get)



def test_forced_duffing_coarse_grid_against_the_fine_reference():
    lo, hi, n = REF["grid"]["x"]
    fine = np.linspace(lo, hi, n)
    take = np.arange(0, n, 7)  # a coarse subgrid of the reference grid: 15 x 15 starts
    starts, shape = grid_starts(np.zeros(2), [(0, fine[take]), (1, fine[take])])
    res = assign(duffing, SOLVER, starts)
    assert len(res.attractors) == 2 and all(a.period == 1 for a in res.attractors)
    large = _large_id(res)
    amp = sorted(float(np.hypot(a.points[0, 0], a.points[0, 1] / REF["omega"])) for a in res.attractors)
    # The stroboscopic amplitudes bracket the reference's orbit peaks (small below large).
    assert amp[0] < 1.2 < amp[1]
    mine = (res.labels == large).reshape(shape)
    ref = _reference_labels()[np.ix_(take, take)]
    # Same start, same orbit: at most 2 % of the starts (boundary points) may differ.
    assert np.mean(mine != ref) <= 0.02
    f_coarse = float(mine.mean())
    se = math.sqrt(f_coarse * (1 - f_coarse) / mine.size)
    assert abs(f_coarse - REF["fraction_large"]) <= 3 * se
    assert res.labels.min() > 0  # nothing unresolved or failed



def test_damped_linear_oscillator_one_attractor_at_the_closed_form_orbit():
    starts = box_starts(np.zeros(2), [(0, -3.0, 3.0), (1, -3.0, 3.0)], 30, seed=1)
    res = assign(linear, SOLVER, starts)
    assert len(res.attractors) == 1
    fr = basin_fractions(res.labels, res.ids)
    assert fr[res.ids[0]].fraction == 1.0 and fr[res.ids[0]].uncertainty == 0.0
    X = F / (W0**2 - 1.0 + 2j * ZETA * W0)  # steady state X e^{it}, sampled at t = 2 pi k
    exact = np.array([X.real, (1j * X).real])
    att = res.attractors[0]
    assert att.period == 1
    rho = math.exp(-2 * math.pi * ZETA * W0)  # free decay per period: the settle test's bound
    bound = 3 * 1e-6 * max(np.abs(exact).max(), 1.0) * rho / (1 - rho)
    assert np.abs(att.points[0] - exact).max() <= bound



@nb.njit(RHS_SIG, cache=True)
def ueda_rhs(t, y, p, out):
    """x'' + k x' + x^3 = B cos(t); p = (k, B)."""
    out[0] = y[1]
    out[1] = -p[0] * y[1] - y[0] ** 3 + p[1] * math.cos(t)



def ueda() -> System:
    # Ueda's chaotic ("Japanese") attractor, k = 0.05, B = 7.5 (Ueda 1979): a strange attractor.
    return System(rhs=ueda_rhs, jac=None, p=np.array([0.05, 7.5]), state_names=("x", "v"), period=2 * math.pi)



def test_a_chaotic_attractor_is_one_cloud_with_and_without_the_early_stop():
    """Every start on Ueda's attractor: one cloud (never split in two by sampling it twice), fraction 1."""
    starts = box_starts(np.zeros(2), [(0, -4.0, 4.0), (1, -6.0, 6.0)], 12, seed=0)
    early = assign(ueda, SOLVER, starts)
    full = assign(ueda, SOLVER, starts, MapperSettings(early_stop=False))
    for res in (early, full):
        assert len(res.attractors) == 1 and res.attractors[0].period == 0
        assert res.attractors[0].regime == "non-periodic"  # a strange attractor, not a torus
        assert np.all(res.labels == res.ids[0])
    assert early.periods.mean() < full.periods.mean() / 3



@nb.njit(RHS_SIG, cache=True)
def torus_rhs(t, y, p, out):
    """x'' + 2 zeta x' + x = G cos(w2 t) beside z' = z - z^3; p = (zeta, G, w2)."""
    out[0] = y[1]
    out[1] = -2.0 * p[0] * y[1] - y[0] + p[1] * math.cos(p[2] * t)
    out[2] = y[2] - y[2] ** 3



GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0  # the most irrational rotation number



NEAR_THIRD = 1.0 / 3.0 + math.sqrt(2.0) / 400.0  # the rotor's case at 2170 rad/s: three slow arcs



def two_tori(w2: float) -> System:
    # Sampled at 2 pi, the incommensurate forcing w2 leaves a closed curve (an ellipse, below) at each of the
    # stable z = +-1: two distinct tori, the basin of each the half space of its sign of z.
    return System(rhs=torus_rhs, jac=None, p=np.array([0.1, 1.0, w2]), state_names=("x", "v", "z"), period=2 * math.pi)



def golden_tori() -> System:
    return two_tori(GOLDEN)



def near_third_tori() -> System:
    return two_tori(NEAR_THIRD)



@pytest.mark.parametrize("system, w2", [(golden_tori, GOLDEN), (near_third_tori, NEAR_THIRD)])
def test_two_tori_are_two_quasi_periodic_attractors_with_and_without_the_early_stop(system, w2):
    starts = box_starts(np.zeros(3), [(0, -2.0, 2.0), (1, -2.0, 2.0), (2, -1.0, 1.0)], 12, seed=1)
    early = assign(system, SOLVER, starts)
    full = assign(system, SOLVER, starts, MapperSettings(early_stop=False))
    # Steady state x = A cos(w2 t - phi): the stroboscopic points lie on x^2 / A^2 + v^2 / (A w2)^2 = 1.
    amp = 1.0 / math.hypot(1.0 - w2 ** 2, 0.2 * w2)
    for res in (early, full):
        assert [a.regime for a in res.attractors] == ["quasi-periodic"] * 2
        assert all(a.period == 0 and a.quasi_periodic for a in res.attractors)
        for a in res.attractors:
            np.testing.assert_allclose((a.points[:, 0] / amp) ** 2 + (a.points[:, 1] / (amp * w2)) ** 2, 1.0, atol=1e-6)
            np.testing.assert_allclose(np.abs(a.points[:, 2]), 1.0, atol=1e-9)
        side = {a.id: np.sign(a.points[0, 2]) for a in res.attractors}
        assert np.array_equal([side[int(v)] for v in res.labels], np.sign(starts[:, 2]))  # each start to its own torus
        fr = basin_fractions(res.labels, res.ids)
        assert fr[UNRESOLVED].count == 0 and fr[FAILED].count == 0
    assert same_assignment(early, full)
    assert early.periods.mean() < full.periods.mean() / 3  # later starts stop early on the known torus



def test_the_torus_test_tells_an_invariant_circle_from_a_thin_strange_attractor():
    """Henon's attractor (a = 1.4, b = 0.3) has a section dimension of ~1.2, below the curve threshold of 1.5, like a
    circle; the 0-1 test (K ~ 1) tells it from the rigid rotation of a circle by the golden angle (K ~ 0)."""
    from rotorrub.dynamics.basins.mapper import _quasi_periodic
    from rotorrub.dynamics.classify import CURVE_DIMENSION, section_dimension

    x, y, henon = 0.1, 0.1, []
    for i in range(1400):
        x, y = 1.0 - 1.4 * x * x + y, 0.3 * x
        if i >= 1000:
            henon.append((x, y))
    henon = np.array(henon)
    angle = 2 * math.pi * GOLDEN * np.arange(400)
    circle = np.c_[np.cos(angle), np.sin(angle)]
    assert section_dimension(henon) < CURVE_DIMENSION and section_dimension(circle) < CURVE_DIMENSION
    assert _quasi_periodic(circle, MapperSettings()) and not _quasi_periodic(henon, MapperSettings())






@pytest.mark.parametrize("system, span, n", [(double_well, 2.0, 6), (duffing, 3.0, 6)])
def test_early_stop_never_changes_the_assignment(system, span, n):
    g = np.linspace(-span, span, n)
    starts, _ = grid_starts(np.zeros(2), [(0, g), (1, g)])
    early = assign(system, SOLVER, starts)
    full = assign(system, SOLVER, starts, MapperSettings(early_stop=False))
    assert np.all(full.periods == 600)
    assert len(early.attractors) == len(full.attractors)
    assert same_assignment(early, full)
    assert early.periods.sum() < full.periods.sum() / 3



def test_basin_entropy_of_a_straight_boundary():
    img = np.ones((20, 20), dtype=int)
    img[:, 7:] = 2  # boundary 2 pixels into the second column of 5-pixel boxes
    e = basin_entropy(img, eps=5)
    h = -(0.4 * math.log(0.4) + 0.6 * math.log(0.6))
    assert e.boxes == 16 and e.boundary_boxes == 4
    assert e.boundary == pytest.approx(h) and e.basin == pytest.approx(h / 4)
    assert not e.fractal_boundary  # ln 2 is the most a two-outcome box can have
    # A box-aligned boundary has no mixed box.
    img[:, 5:] = 2
    img[:, :5] = 1
    assert basin_entropy(img, eps=5).basin == 0.0
    with pytest.raises(ValueError, match="eps"):
        basin_entropy(img, eps=0)



def test_basin_stability_small_kicks_return_large_ones_do_not():
    g = np.linspace(-2.0, 2.0, 6)
    res = assign(double_well, SOLVER, grid_starts(np.zeros(2), [(0, g), (1, g)])[0])
    right = next(a for a in res.attractors if a.points[0, 0] > 0)
    # Energy E = v^2/2 - x^2/2 + x^4/4 is -1/4 at the well's bottom and 0 at the saddle; kicks of
    # 0.1 keep E < 0, and damping only lowers it: every one returns (closed form).
    kicks = perturbed_starts(right, 0.1, 40, seed=2)
    again = assign(double_well, SOLVER, kicks, known=list(res.attractors))
    assert stability(again.labels, right.id).fraction == 1.0
    big = perturbed_starts(right, 2.5, 60, seed=2)
    again = assign(double_well, SOLVER, big, known=list(res.attractors))
    st = stability(again.labels, right.id)
    assert 0.0 < st.fraction < 1.0



def test_continuation_follows_the_large_orbit_until_it_disappears():
    """Harmonic balance of the hardening Duffing puts the jump-down of the large orbit between
    omega = 2.5 and 3 for these parameters (A^2 [(1 + 3/4 A^2 - w^2)^2 + (delta w)^2] = F^2 has
    three roots at 1.8 and 2.2 and one at 3.2); the large orbit keeps its id while it exists."""
    g = np.linspace(-3.0, 3.0, 6)
    starts, _ = grid_starts(np.zeros(2), [(0, g), (1, g)])

    def three_roots(w):
        # A^2 = s: s [(1 + 0.75 s - w^2)^2 + (0.1 w)^2] = 1, cubic in s
        c = [0.5625, 1.5 * (1 - w * w), (1 - w * w) ** 2 + (0.1 * w) ** 2, -1.0]
        return sum(1 for r in np.roots(c) if abs(r.imag) < 1e-9 and r.real > 0)

    omegas = [1.8, 2.2, 3.2]
    assert [three_roots(w) for w in omegas] == [3, 3, 1]
    steps = continue_fractions(duffing, omegas, SOLVER, starts)
    counts = [len(s.assignment.attractors) for s in steps]
    assert counts == [2, 2, 1]
    large = [_large_id(s.assignment, w) for s, w in zip(steps[:2], omegas[:2], strict=True)]
    assert large[0] == large[1]  # matched from one omega to the next
    assert large[0] not in steps[2].assignment.ids  # and gone after the jump


@nb.njit(RHS_SIG, cache=True)
def blow_up_rhs(t, y, p, out):
    """x' = x^2 (x -> infinity at t = 1/x0), v' = 0."""
    out[0] = y[0] * y[0]
    out[1] = 0.0


def blow_up() -> System:
    return System(rhs=blow_up_rhs, jac=None, p=np.zeros(1), state_names=("x", "v"), period=2 * math.pi)



def test_a_block_where_every_start_fails_is_reported_not_raised():
    """x' = x^2 from x0 in [1, 2] leaves the finite numbers before t = 1: no attractor, every start 'failed'."""
    starts = box_starts(np.zeros(2), [(0, 1.0, 2.0)], 12, seed=3)
    res = assign(blow_up, SOLVER, starts)
    assert res.attractors == [] and np.all(res.labels == FAILED)
    fr = basin_fractions(res.labels, res.ids)[FAILED]
    assert fr.fraction == 1.0 and fr.uncertainty == 0.0
    assert fr.low == pytest.approx(12 / (12 + 1.959963984540054 ** 2)) and fr.high == 1.0  # Wilson at f = 1: n / (n + z^2)
    assert status_counts(res.labels, res.status) == {"blow-up": 12}
