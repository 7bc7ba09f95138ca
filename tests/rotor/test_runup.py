"""Run-up and coast-down: the variable-speed model against closed forms, an independent
integration, the constant-speed model, and the command line's contract."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys

import numpy as np
import pytest
from commandline import ctrl_c_delivered
from scipy.integrate import solve_ivp

import rotorrub
from rotorrub.rotor.runup import Constant, Exponential, Linear, Table
from rotorrub.rotor.runup.spectra import full_spectrum
from rotorrub.rotor.runup.tracking import order_table
from rotorrub.rotor.models.model import rotor_model


def steady_jeffcott(speed, *, m1, c1, k, em, r0, beta):
    """Closed-form steady 1X response of the pinned-bearing Jeffcott rotor without rub (the tests' reference).

    ``z = Z exp(i phi)`` with ``Z = (m1 em W^2 + k r0 exp(-i beta)) / (k - m1 W^2 + i c1 W)``:
    a forward circle; returns its radius [m] and the lag of x [deg].
    """
    W = np.asarray(speed, dtype=float)
    Z = (m1 * em * W**2 + k * r0 * np.exp(-1j * beta)) / (k - m1 * W**2 + 1j * c1 * W)
    return np.abs(Z), np.mod(-np.degrees(np.angle(Z)), 360.0)


def jeffcott_params():
    """The classical Jeffcott rotor: journal pinned, clearance far beyond the orbit (no rub)."""
    return rotorrub.load_params("paper-rigid").replace(bearing="rigid", h=0.01)


# ---- the full spectrum and the order tracking on known signals ------------------


@pytest.mark.parametrize("a, b", [(3.0, 1.0), (1.0, 3.0), (2.0, 2.0), (2.5, -0.5)])
def test_full_spectrum_of_an_ellipse_is_exact(a, b):
    """x = a cos wt, y = b sin wt: forward (a+b)/2 at +w, backward |a-b|/2 at -w, nothing else."""
    f0, n_per, periods = 7.0, 64, 5
    dt = 1.0 / (f0 * n_per)
    t = np.arange(n_per * periods) * dt
    z = a * np.cos(2 * np.pi * f0 * t) + 1j * b * np.sin(2 * np.pi * f0 * t)
    for window in ("rect", "hann"):
        fs = full_spectrum(z, dt, window=window)
        assert fs.at(f0) == pytest.approx(abs(a + b) / 2, abs=1e-12)
        assert fs.at(-f0) == pytest.approx(abs(a - b) / 2, abs=1e-12)
    rest = np.abs(np.abs(fs.frequency) - f0) > 1e-9
    assert np.max(full_spectrum(z, dt, window="rect").amplitude[rest]) < 1e-12


def test_order_tracking_of_an_ellipse_in_the_angle_domain():
    """Per-revolution 1X of x = a cos(phi - th), y = b sin(phi - th) + 2X: major semi-axis, circular parts, lag."""
    K, a, b, th, a2 = 32, 3.0, 1.0, math.radians(40.0), 0.4
    phi = 2 * np.pi * (np.arange(4 * K) + 1) / K
    z = a * np.cos(phi - th) + 1j * b * np.sin(phi - th) + a2 * np.exp(2j * phi)
    tab = order_table(z, K, scale=1.0)
    assert np.allclose(tab["amplitude_1x"], max(a, b), atol=1e-12)
    assert np.allclose(tab["forward_1x"], (a + b) / 2, atol=1e-12)
    assert np.allclose(tab["backward_1x"], (a - b) / 2, atol=1e-12)
    assert np.allclose(tab["phase_1x_deg"], 40.0, atol=1e-9)
    assert np.allclose(tab["amplitude_2x"], a2, atol=1e-12)
    assert np.allclose(tab["amplitude_half_x"], 0.0, atol=1e-12)
    assert np.allclose(tab["amplitude_1x_filtered"], max(a, b), atol=1e-12)


def test_tracking_filter_rejects_non_synchronous_whirl():
    """1X of a circle plus a backward whirl at 0.43X: one revolution leaks it, the 16-revolution filter much less."""
    K, a, e = 32, 1.0, 0.8
    phi = 2 * np.pi * (np.arange(400 * K) + 1) / K
    z = a * np.exp(1j * phi) + e * np.exp(-1j * 0.43 * phi)
    tab = order_table(z, K, scale=1.0)
    raw = np.abs(tab["amplitude_1x"] - a)[8:-8]
    filt = np.abs(tab["amplitude_1x_filtered"] - a)[8:-8]
    assert raw.max() > 0.05 and filt.max() < 0.25 * raw.max()


def test_rub_intervals_merge_intermittent_contact():
    """Contact every other revolution is one episode; a persistent change of whirl sense splits it."""
    from rotorrub.rotor.runup.tracking import rub_intervals

    speed = np.arange(100.0, 200.0)
    frac = np.zeros(100)
    frac[10:60:2] = 0.2  # intermittent, forward
    frac[60:80] = 0.5  # continuous, backward
    whirl = np.where(np.arange(100) < 60, 1, -1)
    got = rub_intervals(speed, frac, whirl)
    assert [g[2] for g in got] == ["forward", "backward"]
    assert got[0][0] == 110.0 and got[1][1] == 179.0
    assert 150.0 <= got[0][1] <= 170.0 and got[1][0] == pytest.approx(got[0][1], abs=12)


# ---- profiles ------------------------------------------------------------------


def test_compiled_profiles_match_their_formulas(tmp_path):
    """The kernel's Omega(t), Omega'(t) equal the Python profile's (closed forms; scipy's PCHIP for a table)."""
    from scipy.interpolate import PchipInterpolator

    from rotorrub.rotor.models.runup import parameter_vector, speed_profile

    p = jeffcott_params()
    csv = tmp_path / "prof.csv"
    csv.write_text("time,speed\n0,100\n1,180\n2.5,190\n4,400\n")
    profiles = [Linear(100, 400, rate=75.0), Linear(400, 100, rate=75.0), Exponential(100, 400, tau=1.2), Table.from_csv(csv)]
    for prof in profiles:
        vec = parameter_vector(p, prof.start, prof.block())
        for t in np.linspace(0, prof.duration * 1.1, 37):
            w, wd = speed_profile.py_func(t, vec)
            assert w == pytest.approx(float(prof.speed(t)), rel=1e-12)
            assert wd == pytest.approx(float(prof.acceleration(t)), rel=1e-9, abs=1e-9)
    tab = profiles[-1]
    ref = PchipInterpolator([0, 1, 2.5, 4], [100, 180, 190, 400])
    tt = np.linspace(0, 4, 101)
    assert np.allclose(tab.speed(tt), ref(tt), rtol=1e-13)
    assert np.all(np.diff(tab.speed(tt)) >= 0)  # monotone data, monotone speed (no overshoot)
    assert float(tab.angle(4.0)) == pytest.approx(ref.integrate(0, 4), rel=1e-12)
    exp = profiles[2]
    assert abs(float(exp.speed(exp.duration)) - 400) == pytest.approx(0.4, rel=1e-9)  # ends within 0.1 %


def test_time_state_follows_the_ramp_exactly():
    """Keyphasor k sits at phi = 2 pi k: its time must solve phi(t) = W0 t + a t^2 / 2 (quadratic formula)."""
    W0, W1, rate = 500.0, 520.0, 40.0
    r = rotorrub.runup(jeffcott_params(), Linear(W0, W1, rate=rate), settle=False)
    k = np.arange(1, r.revolutions + 1)
    phi = 2 * np.pi * k
    t_ramp = (-W0 + np.sqrt(W0**2 + 2 * rate * phi)) / rate
    t_exact = np.where(t_ramp < (W1 - W0) / rate, t_ramp, (W1 - W0) / rate + (phi - (W0 + W1) / 2 * (W1 - W0) / rate) / W1)
    assert r.revolutions == math.ceil(Linear(W0, W1, rate=rate).angle(0.5) / (2 * np.pi))
    assert np.max(np.abs(r.keyphasor[:, -1] / W0 - t_exact)) < 1e-8 * t_exact[-1]


@pytest.mark.parametrize("kind", ["exponential", "table", "coast-down"])
def test_time_state_follows_other_profiles(kind, tmp_path):
    """The time at keyphasor k solves phi(t) = 2 pi k for the profile's own closed-form angle (root-found here)."""
    from scipy.optimize import brentq

    if kind == "exponential":
        prof = Exponential(500.0, 560.0, tau=0.05)
    elif kind == "coast-down":
        prof = Exponential(560.0, 500.0, tau=0.05)
    else:
        csv = tmp_path / "t.csv"
        csv.write_text("time,speed\n0,500\n0.1,530\n0.15,531\n0.3,600\n")
        prof = Table.from_csv(csv)
    r = rotorrub.runup(jeffcott_params(), prof, settle=False)
    assert r.revolutions == prof.revolutions
    t_end = 2 * prof.duration + 1.0
    t_exact = np.array([brentq(lambda t, k=k: float(prof.angle(t)) - 2 * np.pi * k, 0.0, t_end, xtol=1e-14) for k in range(1, r.revolutions + 1)])
    assert np.max(np.abs(r.keyphasor[:, -1] / r.speed_ref - t_exact)) < 1e-8 * t_exact[-1]


# ---- the model: constant speed, Jacobian ------------------------------------------


@pytest.mark.parametrize("preset, speed", [("paper-rigid-calibrated", 255.0), ("paper-stator", 170.0)])
def test_constant_profile_reproduces_simulate(preset, speed):
    """A constant profile is the constant-speed model: same keyphasor samples and dense samples as simulate."""
    p = rotorrub.load_params(preset)
    revs, K = 12, 16
    sim = rotorrub.simulate(p, speed, transient=0, periods=revs, samples_per_period=K)
    r = rotorrub.runup(p, Constant(speed, revs * 2 * np.pi / speed * (1 - 1e-12)), settle=False, samples_per_revolution=K)
    n = rotor_model(p).n_states
    scale = np.max(np.abs(sim.poincare[:, [0, 2]]))
    assert r.revolutions == revs and r.status == "ok"
    assert np.max(np.abs(r.keyphasor[:, :n] - sim.poincare)) < 1e-5 * scale
    assert np.max(np.abs(r.dense[:, :n] - sim.time_series)) < 1e-5 * scale
    assert np.allclose(r.time, sim.time, rtol=1e-12)
    assert r.max_relative_radius == pytest.approx(sim.max_relative_radius, rel=1e-5)  # extremes on different steps


def test_full_model_against_an_integration_in_physical_time():
    """Oil film, stator dynamics and rub on a fast ramp, against the dimensional equations of docs/model.md section 2
    written here in physical time t with the shaft angle as a state (dphi/dt = W(t)), integrated by scipy.
    Only the force kernels (film, rub) are shared; every variable-speed term is written independently."""
    from rotorrub.rotor.models.oil_film import film_force
    from rotorrub.rotor.models.rub import rub_force
    from rotorrub.rotor.params.nondim import film_scale
    from rotorrub.rotor.runup import settled_start

    p = rotorrub.load_params("paper-stator")
    W0, W1, rate = 600.0, 700.0, 1000.0
    y0, _ = settled_start(p, W0)
    r = rotorrub.runup(p, Linear(W0, W1, rate=rate), initial=y0, solver=rotorrub.dynamics.integrate.Auto(rtol=1e-10, atol=1e-12))
    assert r.status == "ok" and r.rub_intervals
    h, fs = p.h, film_scale(p)

    def rhs(t, s):
        x1, u1, y1, v1, x2, u2, y2, v2, xs, us, ys, vs, ph = s
        W, Wd = W0 + rate * t, rate
        fx, fy = rub_force((x1 - xs) / h, (y1 - ys) / h, p.f)
        Fx, Fy = p.ks1 * h * fx, p.ks1 * h * fy
        gx, gy = film_force(x2 / p.c, y2 / p.c, u2 / (W * p.c), v2 / (W * p.c))
        px, py = fs * W * gx, fs * W * gy
        cph, sph = math.cos(ph), math.sin(ph)
        a1x = (-p.c1 * u1 - p.k * (x1 - x2) + Fx + p.m1 * p.em * (W * W * cph + Wd * sph) + p.k * p.r0 * math.cos(ph - p.beta)) / p.m1
        a1y = (-p.c1 * v1 - p.k * (y1 - y2) + Fy + p.m1 * p.em * (W * W * sph - Wd * cph) + p.k * p.r0 * math.sin(ph - p.beta)) / p.m1 - p.g
        a2x = (-p.c2 * u2 - 0.5 * p.k * (x2 - x1) + px) / p.m2
        a2y = (-p.c2 * v2 - 0.5 * p.k * (y2 - y1) + py) / p.m2 - p.g
        asx = (-p.cs * us - p.ks * xs - Fx) / p.ms
        asy = (-p.cs * vs - p.ks * ys - Fy) / p.ms - p.g
        return [u1, a1x, v1, a1y, u2, a2x, v2, a2y, us, asx, vs, asy, W]

    s0 = np.concatenate([y0 * np.where(np.arange(12) % 2, h * W0, h), [0.0]])  # d/dtau -> d/dt at W0
    phi = 2 * np.pi * np.arange(1, r.revolutions)  # the last revolution passes the ramp's end
    t_k = (-W0 + np.sqrt(W0**2 + 2 * rate * phi)) / rate
    sol = solve_ivp(rhs, (0, t_k[-1]), s0, method="DOP853", rtol=1e-11, atol=1e-15, t_eval=t_k)
    assert sol.success
    pos = [0, 2, 4, 6, 8, 10]
    ours = r.keyphasor[: len(t_k), pos]
    ref = sol.y[pos].T / h
    err = np.max(np.abs(ours - ref))  # measured 3e-13 h; without the W' unbalance term in rhs: 2e-3 h
    assert err < 1e-5 * np.max(np.abs(ref))
    assert np.max(np.abs(ours - ref)) < 1e-2 * np.max(np.abs(np.diff(ref, axis=0)))  # far below the motion between samples


def test_jacobian_against_finite_differences():
    """The semi-analytic Jacobian (rotor block analytic, time column by a forward difference) against central differences,
    with the oil film, the stator dynamics, contact and a nonzero angular acceleration."""
    from rotorrub.rotor.models.runup import runup_system

    p = rotorrub.load_params("paper-stator")
    sys_ = runup_system(p, 300.0, Exponential(300.0, 900.0, tau=0.3).block())
    rng = np.random.default_rng(3)
    y = np.concatenate([rng.normal(0, 0.3, 12), [5.0]])
    y[0], y[2], y[8], y[10] = 0.9, 0.6, -0.1, 0.05  # disk beyond the clearance relative to the stator
    y[4], y[6] = 0.2, -0.3
    pv = sys_.p.copy()
    J, dfdt = np.zeros((13, 13)), np.zeros(13)
    sys_.jac(0.7, y, pv, J, dfdt)
    f = lambda yy, ph: (lambda o: (sys_.rhs(ph, yy, pv, o), o)[1])(np.zeros(13))  # noqa: E731
    Jn = np.zeros((13, 13))
    for j in range(13):
        d = 1e-6 * max(abs(y[j]), 1.0)
        e = np.zeros(13)
        e[j] = d
        Jn[:, j] = (f(y + e, 0.7) - f(y - e, 0.7)) / (2 * d)
    dn = (f(y, 0.7 + 1e-6) - f(y, 0.7 - 1e-6)) / 2e-6
    assert np.allclose(J, Jn, rtol=1e-5, atol=1e-6 * np.abs(Jn).max())
    assert np.allclose(dfdt, dn, rtol=1e-5, atol=1e-7)
    assert np.abs(J[:, -1]).max() > 1e-3  # the time column is not trivially zero here


def test_bearing_failure_stops_the_run_where_the_journal_reaches_the_limit():
    """A coast-down squeezes the film: with the failure limit below the eccentricity it reaches, the run stops
    with status bearing-failure, keeps only whole revolutions before it, all within the limit, and says where."""
    from rotorrub.rotor.runup import settled_start

    p = rotorrub.load_params("paper-rigid-calibrated")
    y0, _ = settled_start(p, 300.0)  # (settling from rest would pass the limit on its way)
    free = rotorrub.runup(p, Linear(300.0, 100.0, rate=200.0), initial=y0)
    per_rev = (np.hypot(free.dense[:, 4], free.dense[:, 6]) * p.h / p.c).reshape(free.revolutions, -1).max(axis=1)
    assert per_rev.max() > per_rev[:3].max() + 0.01  # the film is squeezed further on the way down
    limit = round(0.5 * (per_rev.max() + per_rev[:3].max()), 4)
    r = rotorrub.runup(p.replace(max_eccentricity=limit), Linear(300.0, 100.0, rate=200.0), initial=y0)
    assert free.status == "ok" and r.status == "bearing-failure"
    assert 0 < r.revolutions < free.revolutions
    ecc = np.hypot(r.dense[:, 4], r.dense[:, 6]) * p.h / p.c
    assert ecc.max() < limit
    s = r.summary(tracking=False)
    assert s["failed_at"]["revolution"] >= r.revolutions and "bearing-failure" in s["message"]
    assert len(r.tracking["speed"]) == r.revolutions and len(r.tracking["amplitude_1x_filtered"]) == r.revolutions
    # A start already past the limit is refused up front (as simulate refuses it), not run.
    with pytest.raises(rotorrub.ParameterError, match="outside the bearing clearance"):
        rotorrub.runup(p.replace(max_eccentricity=0.5 * limit), Linear(300.0, 100.0, rate=200.0), initial=y0)
    # Up to the failure it is the same run as without the limit.
    assert np.allclose(r.keyphasor, free.keyphasor[: r.revolutions], rtol=0, atol=1e-12)


# ---- Jeffcott rotor: slow ramp against its steady closed form, fast ramp against scipy ----


@pytest.mark.parametrize("start, end", [(500.0, 1300.0), (1300.0, 500.0)])
def test_slow_ramp_follows_the_steady_closed_form(start, end):
    """At 20 rad/s^2 the pinned-bearing rotor is quasi-static: 1X amplitude within 1 % and phase within 1 degree
    of the steady response (unbalance + bow) wherever the speed is more than 10 % off resonance."""
    p = jeffcott_params()
    r = rotorrub.runup(p, Linear(start, end, rate=20.0))
    tr = r.tracking
    amp, lag = steady_jeffcott(tr["speed"], m1=p.m1, c1=p.c1, k=p.k, em=p.em, r0=p.r0, beta=p.beta)
    wn = math.sqrt(p.k / p.m1)
    off = np.abs(tr["speed"] / wn - 1) > 0.1
    assert r.status == "ok" and off.sum() > 0.7 * off.size
    assert np.max(np.abs(tr["amplitude_1x"][off] / amp[off] - 1)) < 0.01
    assert np.max(np.abs((tr["phase_1x_deg"][off] - lag[off] + 180) % 360 - 180)) < 1.0
    assert r.rub_intervals == []
    assert tr["speed"][0] == pytest.approx(start, abs=2.0) and tr["speed"][-1] == pytest.approx(end, abs=2.0)


def _scipy_jeffcott_ramp(p, W0, rate, t_end, K):
    """The same linear rotor in physical time (x, y in m), integrated by scipy from its steady state at W0,
    sampled at phi = 2 pi (j + 1) / K and order-tracked per revolution."""

    def rhs(t, s):
        x, vx, y, vy = s
        W = W0 + rate * t
        ph = W0 * t + 0.5 * rate * t * t
        fx = p.m1 * p.em * (W * W * math.cos(ph) + rate * math.sin(ph)) + p.k * p.r0 * math.cos(ph - p.beta)
        fy = p.m1 * p.em * (W * W * math.sin(ph) - rate * math.cos(ph)) + p.k * p.r0 * math.sin(ph - p.beta) - p.m1 * p.g
        return [vx, (fx - p.c1 * vx - p.k * x) / p.m1, vy, (fy - p.c1 * vy - p.k * y) / p.m1]

    Z = (p.m1 * p.em * W0**2 + p.k * p.r0 * np.exp(-1j * p.beta)) / (p.k - p.m1 * W0**2 + 1j * p.c1 * W0)
    sag = -p.m1 * p.g / p.k
    s0 = [Z.real, (1j * W0 * Z).real, Z.imag + sag, (1j * W0 * Z).imag]
    phi_end = W0 * t_end + 0.5 * rate * t_end**2
    n = int(phi_end / (2 * np.pi)) * K
    phi = 2 * np.pi * (np.arange(n) + 1) / K
    t = (-W0 + np.sqrt(W0**2 + 2 * rate * phi)) / rate
    sol = solve_ivp(rhs, (0, t[-1]), s0, method="DOP853", rtol=1e-11, atol=1e-14, t_eval=t)
    z = sol.y[0] + 1j * sol.y[2]
    tab = order_table(z, K, scale=1.0)
    t_mid = t[K // 2 - 1 :: K]
    return tab["amplitude_1x"], W0 + rate * t_mid


def test_fast_ramp_against_an_independent_integration():
    """Through resonance at 2000 rad/s^2: the peak 1X amplitude and its speed equal scipy's integration of the same
    ODE, and both differ from the steady peak: lower, at a higher speed (by the amounts measured here, not only in sign)."""
    p = jeffcott_params()
    W0, W1, rate = 650.0, 1150.0, 2000.0
    K = 32
    r = rotorrub.runup(p, Linear(W0, W1, rate=rate), samples_per_revolution=K)
    tr = r.tracking
    amp_ref, speed_ref = _scipy_jeffcott_ramp(p, W0, rate, (W1 - W0) / rate, K)
    n = min(len(amp_ref), len(tr["speed"]) - 1)  # the last revolution passes the ramp's end (speed held)
    assert np.allclose(tr["speed"][:n], speed_ref[:n], rtol=1e-9)
    assert np.max(np.abs(tr["amplitude_1x"][:n] - amp_ref[:n])) < 1e-5 * amp_ref.max()  # measured: 6e-9
    k, k_ref = int(np.argmax(tr["amplitude_1x"])), int(np.argmax(amp_ref))
    assert tr["amplitude_1x"][k] == pytest.approx(amp_ref[k_ref], rel=1e-5)
    assert abs(tr["speed"][k] - speed_ref[k_ref]) <= rate * 2 * np.pi / W0  # the same revolution (one revolution's speed change)
    w = np.linspace(W0, W1, 20001)
    steady, _ = steady_jeffcott(w, m1=p.m1, c1=p.c1, k=p.k, em=p.em, r0=p.r0, beta=p.beta)
    assert amp_ref[k_ref] < 0.9 * steady.max()  # the passage is too fast to build the full resonance
    assert speed_ref[k_ref] > w[np.argmax(steady)] + 5.0  # and the peak lags behind it


@pytest.mark.parametrize("start, end", [(255.0, 275.0), (275.0, 255.0)])
def test_quasi_static_ramp_follows_the_stable_branch(start, end):
    """With rub (calibrated bearing, period-1 over 255-275 rad/s): a slow run-up and a slow coast-down both follow the
    steady attractor; their keyphasor samples, interpolated to a speed, equal simulate's Poincare point there."""
    p = rotorrub.load_params("paper-rigid-calibrated")
    r = rotorrub.runup(p, Linear(start, end, rate=5.0))
    assert r.status == "ok" and r.rub_intervals  # it rubs all the way
    w = r.profile.speed(r.keyphasor[:, -1] / r.speed_ref)
    order = np.argsort(w)
    for W in (260.0, 270.0):
        steady = rotorrub.simulate(p, W, transient="auto", periods=2, samples_per_period=0)
        assert steady.settled_order == 1
        for i in (0, 2):  # x1, y1
            got = np.interp(W, w[order], r.keyphasor[order, i])
            assert got == pytest.approx(steady.poincare[-1, i], abs=1e-3)


def test_run_up_and_coast_down_show_the_hysteresis_of_the_rub_resonance():
    """Through the rub-stiffened disk resonance the run-up stays on the upper branch and the coast-down on the lower
    one over a band of speeds (a jump each way); outside it they agree. Inside, constant-speed runs started from
    each run's state at that speed settle on two different orbits with the two runs' 1X amplitudes (coexisting
    attractors, not a transient of the ramp)."""
    p = rotorrub.load_params("paper-rigid-calibrated")
    up = rotorrub.runup(p, Linear(880.0, 1050.0, rate=20.0))
    down = rotorrub.runup(p, Linear(1050.0, 880.0, rate=20.0))
    assert up.status == down.status == "ok"

    def at(r, W):
        tr = r.tracking
        o = np.argsort(tr["speed"])
        return float(np.interp(W, tr["speed"][o], tr["amplitude_1x"][o]))

    for W in (890.0, 1000.0, 1040.0):
        assert at(up, W) == pytest.approx(at(down, W), rel=0.01)
    W = 945.0
    assert at(up, W) > 3 * at(down, W)
    K = 32
    for r in (up, down):
        k = int(np.argmin(np.abs(r.profile.speed(r.keyphasor[:, -1] / r.speed_ref) - W)))
        steady = rotorrub.simulate(p, W, transient="auto", periods=4, samples_per_period=K, y0=r.keyphasor[k, : rotor_model(p).n_states])
        assert steady.settled_order == 1
        z = steady.coordinate("x1") + 1j * steady.coordinate("y1")
        amp = float(np.mean(order_table(z, K, scale=p.h)["amplitude_1x"]))
        assert amp == pytest.approx(at(r, W), rel=0.02)  # measured: 0.5 % (upper), 0.07 % (lower)


# ---- command line ------------------------------------------------------------------


def test_cli_json_contract_and_files(tmp_path):
    out, data = tmp_path / "bode.png", tmp_path / "r.nc"
    res = subprocess.run([sys.executable, "-m", "rotorrub", "runup", "--preset", "paper-rigid", "--set", "bearing=rigid", "--set", "h=0.01",
                          "--from", "800", "--to", "900", "--rate", "500", "--kind", "bode", "--out", str(out), "--data", str(data), "--json", "--both"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    for key in ("profile", "duration", "tracking", "rub_intervals", "max_amplitude", "speed_at_max", "status"):
        assert key in doc
    assert "revolutions" in res.stderr
    assert doc["status"] == "ok" and doc["profile"]["kind"] == "linear"
    assert doc["duration"] == pytest.approx(0.2, abs=2 * np.pi / 900)
    assert len(doc["tracking"]) == doc["revolutions"]
    amps = [e["amplitude_1x"] for e in doc["tracking"]]
    assert doc["max_amplitude"] == pytest.approx(max(amps), rel=1e-6)
    assert doc["speed_at_max"] == pytest.approx(doc["tracking"][int(np.argmax(amps))]["speed"], rel=1e-6)
    assert {"speed", "amplitude_1x", "phase_1x_deg"} <= set(doc["tracking"][0])
    import xarray as xr

    ds = xr.open_dataset(data)
    assert ds.sizes["revolution"] == doc["revolutions"] and "parameters_json" in ds.attrs and "rotorrub_version" in ds.attrs
    assert np.allclose(ds["amplitude_1x"].values, amps, rtol=1e-6)
    assert out.stat().st_size > 10_000
    back = doc["reverse"]  # --both: the coast-down from where the run-up ended
    assert back["status"] == "ok" and back["profile"]["direction"] == "down"
    assert back["tracking"][0]["speed"] > back["tracking"][-1]["speed"]
    assert (tmp_path / "r-reverse.nc").is_file()


BAD_INPUTS = [
    (["--from", "100", "--to", "500", "--rate", "0"], "--rate"),
    (["--from", "100", "--to", "500"], "--rate"),
    (["--from", "100", "--to", "100", "--rate", "5"], "--to"),
    (["--from", "500", "--to", "100", "--rate", "5"], "--coast-down"),
    (["--from", "100", "--to", "500", "--rate", "5", "--coast-down"], "--coast-down"),
    (["--from", "-100", "--to", "500", "--rate", "5"], "--from"),
    (["--from", "nan", "--to", "500", "--rate", "5"], "--from"),
    (["--from", "100", "--to", "500", "--profile", "exponential"], "--tau"),
    (["--from", "100", "--to", "500", "--profile", "exponential", "--tau", "-1"], "--tau"),
    (["--from", "100", "--to", "500", "--rate", "5", "--samples-per-rev", "7"], "--samples-per-rev"),
    (["--from", "100", "--to", "500", "--rate", "5", "--out", "x.xyz"], "--out"),
    (["--profile", "nofile.csv"], "--profile"),
    (["--profile", "{csv_time}"], "time must increase"),
    (["--profile", "{csv_nan}"], "speed"),
    (["--profile", "{csv_neg}"], "speed"),
    (["--profile", "{csv_reverse}"], "must not reverse"),
    (["--profile", "{csv_time}", "--from", "100"], "--from"),
    (["--from", "100", "--to", "500", "--rate", "5", "--steady", "bif.zarr"], "--steady"),
    (["--from", "100", "--to", "500", "--rate", "5", "--steady", "/no/such.zarr", "--kind", "keyphasor", "--out", "k.png"], "--steady"),
    (["--from", "100", "--to", "500", "--rate", "5", "--set", "bearing=rigid", "--kind", "centreline", "--out", "c.png"], "--kind"),
]

CHECK_BEFORE_COMPILING = """
import io, json, sys, contextlib
from rotorrub.cli.main import main
cases = json.loads(sys.argv[1])
out = []
for args in cases:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()) as so:
        code = main(["runup", "--preset", "paper-rigid", *args])
    out.append([code, err.getvalue(), so.getvalue()])
compiled = sorted(m for m in sys.modules if m in ("rotorrub.dynamics.integrate.driver", "rotorrub.rotor.models.rotor", "rotorrub.rotor.simulation"))
print(json.dumps({"results": out, "compiled": compiled}))
"""


def test_bad_input_is_one_line_exit_2_before_the_kernels_load(tmp_path):
    csvs = {
        "csv_time": "time,speed\n0,100\n2,200\n1,300\n",
        "csv_nan": "time,speed\n0,100\n1,nan\n2,300\n",
        "csv_neg": "time,speed\n0,100\n1,-5\n2,300\n",
        "csv_reverse": "time,speed\n0,100\n1,300\n2,250\n3,400\n",
    }
    paths = {}
    for name, text in csvs.items():
        paths[name] = str(tmp_path / f"{name}.csv")
        (tmp_path / f"{name}.csv").write_text(text)
    cases = [[a.format(**paths) for a in args] for args, _ in BAD_INPUTS]
    res = subprocess.run([sys.executable, "-c", CHECK_BEFORE_COMPILING, json.dumps(cases)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    assert doc["compiled"] == []
    for (args, needle), (code, err, out) in zip(BAD_INPUTS, doc["results"], strict=True):
        lines = err.strip().splitlines()
        assert code == 2, (args, err)
        assert len(lines) == 1 and needle in lines[0] and "Traceback" not in err, (args, err)
        assert out == ""


def test_bode_overlay_is_the_linear_steady_response_for_any_bearing():
    """The steady line on the run-up's Bode plot is rotorrub.rotor.linear's unbalance response: for the pinned bearing
    it equals the Jeffcott closed form; for the oil film it exists too (the linear issue's model)."""
    from rotorrub.rotor.linear import unbalance_response

    pinned = rotorrub.load_params("paper-rigid", bearing="rigid", h=0.01)
    r = rotorrub.runup(pinned, Linear(500.0, 700.0, rate=2000.0))
    w, amp, lag = r.steady_linear_response(num=50)
    ref_amp, ref_lag = steady_jeffcott(w, m1=pinned.m1, c1=pinned.c1, k=pinned.k, em=pinned.em, r0=pinned.r0,
                                       beta=pinned.beta)
    np.testing.assert_allclose(amp, ref_amp, rtol=1e-9)
    np.testing.assert_allclose(np.mod(lag - ref_lag + 180.0, 360.0) - 180.0, 0.0, atol=1e-6)
    film = rotorrub.load_params("paper-rigid-calibrated")
    rf = rotorrub.runup(film, Linear(300.0, 320.0, rate=2000.0))
    wf, ampf, _ = rf.steady_linear_response(num=5)
    pts = unbalance_response(film, wf).to_dict()["points"]
    np.testing.assert_allclose(ampf, [q["disk_amplitude"] for q in pts], rtol=1e-12)


# ---- bounds: every profile field a usable number, every compiled call bounded -----------------


@pytest.mark.parametrize("make, needle", [
    (lambda: Exponential(100, 200, tau=1e-320), "tau: 1e-320 is a subnormal number"),
    (lambda: Exponential(100, 200, tau=1e308), "tau: 100 -> 200 rad/s would last inf s"),
    (lambda: Exponential(100, 200, tau=1e-300), "tau: 100 -> 200 rad/s in 6.21e-300 s changes the speed by"),
    (lambda: Exponential(100, 200, tau=1e300), "tau: 100 -> 200 rad/s over"),
    (lambda: Linear(100, 200, rate=1e-320), "rate: 1e-320 is a subnormal number"),
    (lambda: Linear(100, 200, rate=1e-300), "more than any run (at most 1e+12)"),
    (lambda: Linear(100, 200, rate=1e308), "a jump, not a run-up"),
    (lambda: Linear(1e-320, 200, rate=5), "from: 1e-320 rad/s is a subnormal number"),
    (lambda: Linear(100, 2e6, rate=5), "to: 2e+06 rad/s is beyond any rotor"),
    (lambda: Linear(True, 200, rate=5), "from: True is a flag, not a speed"),
    (lambda: Linear("100", 200, rate=5), "from: '100' is not a number"),
    (lambda: Linear(100, 200, rate=True), "rate: True is not a number"),
    (lambda: Linear(100, 200, rate="20"), "rate: '20' is not a number"),
    (lambda: Exponential(100, 200, tau=np.bool_(True)), "tau: True is not a number"),
    (lambda: Constant(100, True), "duration: must be a finite number > 0, got True"),
    (lambda: Constant(100, 1e300), "duration: 100 -> 100 rad/s over 1e+300 s is"),
    (lambda: Table([0, 1], [True, False]), "profile: the speed column must hold numbers, got bool"),
    (lambda: Table(["0", "1"], [100, 200]), "profile: the time column must hold numbers"),
    (lambda: Table([0.0, 1e-320], [100.0, 200.0]), "within 1e-320 s at rows 1-2"),
    (lambda: Table([0.0, 1e300, 1.7e308], [100.0, 200.0, 300.0]), "more than any run"),
    (lambda: Table([0.0, 1.0, 2.0], [100.0, 1e-320, 300.0]), "profile: speed 1e-320 at row 2 is no shaft speed"),
])
def test_profiles_refuse_what_is_no_run_up(make, needle):
    """A flag or a text for a number, a subnormal value, a field whose duration, revolution count or relative
    acceleration overflows: refused on construction, naming the field (which the command line spells as its option)."""
    with pytest.raises(rotorrub.ParameterError) as info:
        make()
    assert needle in str(info.value)
    assert "np.float64" not in str(info.value)


def test_csv_errors_show_plain_numbers(tmp_path):
    """The row at fault is quoted as people write numbers (nan, 1.5), not as numpy's repr (np.float64(nan))."""
    bad = tmp_path / "bad.csv"
    for text, needle in (("time,speed\n0,100\n1,nan\n2,300\n", "speed nan at row 2"),
                         ("time,speed\n0,100\n1,-1.5\n2,300\n", "speed -1.5 at row 2")):
        bad.write_text(text)
        with pytest.raises(rotorrub.ParameterError) as info:
            Table.from_csv(bad)
        assert needle in str(info.value) and "np." not in str(info.value)


def test_runup_refuses_a_dict_as_simulate_does():
    p = rotorrub.load_params("paper-rigid")
    with pytest.raises(TypeError, match=r"runup: params must be a rotorrub Params, got a dict; build it with rotorrub.load_params"):
        rotorrub.runup(p.to_dict(), Linear(200.0, 210.0, rate=50.0))
    from rotorrub.rotor.runup import run_runup
    from rotorrub.rotor.specs.runup import RunupSpec

    with pytest.raises(TypeError, match="runup: params must be a rotorrub Params"):
        run_runup({"m1": 32.0}, RunupSpec(profile=Linear(200.0, 210.0, rate=50.0)))


def test_every_compiled_call_is_bounded_and_retaken_shorter(monkeypatch):
    """No call of the compiled loop takes more than MAX_STEPS_PER_CALL trial steps: with the bound lowered
    far below the usual chunk, the run is cut into shorter calls and gives the same run (to the tolerance);
    with it below what one revolution needs, the run ends as a numerical failure (max-steps), not a hang."""
    import rotorrub.rotor.runup.run as rr

    p = rotorrub.load_params("paper-rigid-calibrated")
    prof = Linear(300.0, 330.0, rate=20.0)
    free = rotorrub.runup(p, prof)
    calls = []
    plain = rr.integrate

    def spy(*args, **kwargs):
        tr = plain(*args, **kwargs)
        calls.append((kwargs["periods"], tr.n_accepted + tr.n_rejected, tr.status))
        return tr

    monkeypatch.setattr(rr, "integrate", spy)
    monkeypatch.setattr(rr, "MAX_STEPS_PER_CALL", 3000)
    cut = rotorrub.runup(p, prof)
    assert cut.status == "ok" and cut.revolutions == free.revolutions
    assert max(steps for _, steps, _ in calls) <= 3000
    assert len(calls) > 3 * free.revolutions * free.steps_per_revolution / 50_000  # cut finer than the usual chunks
    np.testing.assert_allclose(cut.keyphasor, free.keyphasor, rtol=0, atol=1e-6)
    calls.clear()
    monkeypatch.setattr(rr, "MAX_STEPS_PER_CALL", 100)  # one revolution takes about 600
    stuck = rotorrub.runup(p, prof)
    assert stuck.status == "max-steps" and stuck.failure_kind == "numerical" and stuck.revolutions == 0
    assert max(steps for _, steps, _ in calls) <= 100
    assert "max-steps" in stuck.summary(tracking=False)["message"]


# ---- failures are results: failure_kind and the exit code of simulate ------------------------------

COAST = ["runup", "--preset", "paper-rigid-calibrated", "--from", "300", "--to", "100", "--coast-down", "--rate", "200", "--quiet"]


@pytest.mark.parametrize("extra, code, kind, stage", [
    (["--set", "max_eccentricity=0.94"], 3, "physical", "profile"),  # the squeezed film of the coast-down
    (["--set", "max_eccentricity=0.05"], 3, "physical", "start"),  # the constant-speed start fails already
    (["--set", "max_eccentricity=0.94", "--rtol", "1e-4"], 4, "numerical", "profile"),  # at a loose tolerance: possibly numerical
    (["--method", "rk4", "--rk4-steps", "8"], 4, "numerical", "start"),
])
def test_a_failed_run_up_is_a_result_with_its_exit_code(extra, code, kind, stage, tmp_path, capfd):
    from rotorrub.cli.main import main

    fig, data = tmp_path / "f.png", tmp_path / "f.nc"
    assert main([*COAST, *extra, "--json", "--out", str(fig), "--data", str(data)]) == code
    out, err = capfd.readouterr()
    doc = json.loads(out)
    assert doc["status"] != "ok" and doc["failure_kind"] == kind and doc["failed_at"]["stage"] == stage
    assert doc["message"].startswith(("physical" if kind == "physical" else ("numerical", "possibly numerical")))
    assert (doc["revolutions"] == 0) == (stage == "start") and doc["start"]["status"] == ("ok" if stage == "profile" else doc["status"])
    assert "Traceback" not in err and doc["message"] in err
    assert fig.stat().st_size > 1000  # a figure that says what failed
    import xarray as xr

    with xr.open_dataset(data) as ds:
        assert ds.attrs["failure_kind"] == kind and ds.attrs["status"] == doc["status"]
    assert main([*COAST, *extra]) == code  # the same code without --json
    assert doc["status"] in capfd.readouterr().out


def test_an_ok_run_up_exits_0_with_failure_kind_null(capfd):
    from rotorrub.cli.main import main

    assert main(["runup", "--preset", "paper-rigid-calibrated", "--from", "300", "--to", "310", "--rate", "50", "--quiet", "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert doc["status"] == "ok" and doc["failure_kind"] is None and "failed_at" not in doc


# ---- budget and outputs: refused before computing ----------------------------------------------


def test_runup_estimate_counts_samples_revolutions_the_way_back_and_the_start():
    from rotorrub.rotor.budget import RUNUP_S_PER_REV, runup_estimate

    one = runup_estimate(1000, 32, 8)
    assert one.memory_bytes == pytest.approx(4 * 1000 * 32 * 9 * 8, rel=0.1)
    assert runup_estimate(1000, 64, 8).memory_bytes == pytest.approx(2 * one.memory_bytes, rel=0.05)
    both = runup_estimate(1000, 32, 8, reverse_revolutions=1000)
    assert both.memory_bytes == pytest.approx(2 * one.memory_bytes) and both.seconds == pytest.approx(2 * one.seconds)
    settled = runup_estimate(1000, 32, 8, settle_revolutions=501)
    assert settled.seconds > one.seconds and settled.revolutions == 1501
    assert one.seconds >= 1000 * RUNUP_S_PER_REV


@pytest.mark.parametrize("args, options", [
    (["--from", "100", "--to", "200", "--rate", "1e-6"], "--from/--to/--rate/--samples-per-rev:"),
    (["--from", "100", "--to", "200", "--rate", "20", "--samples-per-rev", "100000000"], "--from/--to/--rate/--samples-per-rev:"),
    (["--from", "100", "--to", "200", "--profile", "exponential", "--tau", "1e7", "--both"], "--from/--to/--tau/--samples-per-rev/--both:"),
    (["--profile", "{long}"], "--profile/--samples-per-rev:"),
])
def test_huge_run_ups_are_refused_unless_yes(args, options, tmp_path, capfd):
    from rotorrub.cli.main import main

    long_csv = tmp_path / "long.csv"
    long_csv.write_text("time,speed\n0,100\n1e9,200\n")  # 1e9 s: 2.4e10 revolutions
    assert main(["runup", *[a.format(long=long_csv) for a in args]]) == 2
    out, err = capfd.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1, err
    assert lines[0].startswith(f"rotorrub: error: {options} this run needs") and "pass --yes" in lines[0]


def test_a_long_run_up_is_announced_with_its_estimate(monkeypatch, capfd):
    from rotorrub.cli.main import main
    from rotorrub.rotor import budget

    argv = ["runup", "--preset", "paper-rigid-calibrated", "--from", "300", "--to", "310", "--rate", "50", "--quiet"]
    assert main(argv) == 0
    short = capfd.readouterr().err
    assert "integrating" in short and "estimated" not in short
    monkeypatch.setattr(budget, "LONG_S", 0.0)  # every run is "long" now
    assert main(argv) == 0
    line = [ln for ln in capfd.readouterr().err.splitlines() if "integrating" in ln]
    assert len(line) == 1 and "estimated" in line[0] and "of memory" in line[0] and "Ctrl-C stops it" in line[0]


@pytest.mark.parametrize("option, path", [("--out", "/proc/x.png"), ("--data", "/proc/x.nc")])
def test_an_output_no_file_can_be_made_in_is_refused_before_computing(option, path, capfd, monkeypatch):
    """/proc passes os.access for root; a file is tried there before the run, not after it."""
    import rotorrub.rotor.runup.run as rr
    from rotorrub.cli.main import main

    monkeypatch.setattr(rr, "run_runup", lambda *a, **k: pytest.fail("the run started"))
    assert main(["runup", "--from", "300", "--to", "310", "--rate", "50", option, path]) == 2
    lines = capfd.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"rotorrub: error: {option}: ") and "'/proc'" in lines[0]


def _full_disk(real):
    import errno

    def write(self_or_fig, target, *args, **kwargs):
        with open(target, "wb") as f:
            f.write(b"half a file")
        raise OSError(errno.ENOSPC, "No space left on device")

    return write


def test_figure_and_netcdf_are_written_atomically(tmp_path, monkeypatch):
    """A full disk while writing leaves the old file as it was (and one OutputError naming the path)."""
    import xarray as xr
    from matplotlib.figure import Figure

    from rotorrub.files.outputs import OutputError

    r = rotorrub.runup(jeffcott_params(), Linear(500.0, 520.0, rate=2000.0))
    fig, data = tmp_path / "r.png", tmp_path / "r.nc"
    for path in (fig, data):
        path.write_bytes(b"old")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _full_disk(xr.Dataset.to_netcdf))
    monkeypatch.setattr(Figure, "savefig", _full_disk(Figure.savefig))
    with pytest.raises(OutputError, match="r.nc"):
        r.to_netcdf(data)
    with pytest.raises(OutputError, match="r.png"):
        r.plot(fig, kind="bode")
    assert fig.read_bytes() == b"old" and data.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.nc", "r.png"]  # no temporary left


# ---- Ctrl-C and SIGTERM stop a run-up ------------------------------------------------------------


@pytest.mark.parametrize("signum, code", [(2, 130), (15, 143)])  # SIGINT, SIGTERM
def test_ctrl_c_and_sigterm_stop_a_long_run_up(signum, code):
    """A run-up of about 10^5 revolutions (a minute or more): the signal, sent once it integrates, ends it with one
    line and 128 + the signal's number, as for simulate. (How long the signal waits, one compiled call of at most
    MAX_STEPS_PER_CALL trial steps, is a measurement, not checked here.)"""
    import threading

    proc = subprocess.Popen([sys.executable, "-m", "rotorrub", "runup", "--preset", "paper-rigid-calibrated", "--from", "300",
                             "--to", "400", "--rate", "0.05", "--samples-per-rev", "8"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=ctrl_c_delivered)
    err = bytearray()
    started = threading.Event()

    import re

    def read() -> None:
        while chunk := proc.stderr.read1(4096):
            err.extend(chunk)
            # The bar has counted a few hundred revolutions: several compiled calls have returned, the run integrates.
            if any(int(done) >= 200 for done in re.findall(rb"\| *([0-9]+)/[0-9]+ \[", err)):
                started.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert started.wait(600), bytes(err).decode()  # a first run compiles the kernels (minutes)
        assert proc.poll() is None, bytes(err).decode()
        proc.send_signal(signum)
        proc.wait(timeout=600)  # a guard against a hang, not a measurement
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    reader.join(5)
    text = bytes(err).decode()
    assert proc.returncode == code, (text[-2000:], "signals blocked in the test process:", signal.pthread_sigmask(signal.SIG_BLOCK, []))
    assert "Traceback" not in text and ("interrupted" if code == 130 else "terminated") in text


def test_parameters_that_cannot_be_scaled_are_refused_before_the_run(capfd, monkeypatch):
    """--set h=1e-320: the dimensionless equations overflow at the run's lowest speed; one line, exit 2, nothing run."""
    import rotorrub.rotor.runup.run as rr
    from rotorrub.cli.main import main

    monkeypatch.setattr(rr, "run_runup", lambda *a, **k: pytest.fail("the run started"))
    assert main(["runup", "--from", "300", "--to", "100", "--coast-down", "--rate", "50", "--set", "h=1e-320"]) == 2
    lines = capfd.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rotorrub: error: --") and "Traceback" not in lines[0]
