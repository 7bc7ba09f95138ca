"""Linear rotordynamics against independent references.

References: the Ocvirk short bearing in closed form (equilibrium, Sommerfeld
number); the short-bearing stiffness and damping coefficients of Friswell,
Penny, Garvey & Lees, *Dynamics of Rotating Machines* (Cambridge University
Press 2010), section 5.5 (the same closed forms are coded in ROSS,
``ross/fluid_flow/fluid_flow_coefficients.py``, ``force_type="short"``);
the Jeffcott rotor on a pinned bearing in closed form; and the nonlinear
simulation of the model itself (a second method) for the unbalance response
and for the stability threshold.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr
from scipy.optimize import brentq

import rotorrub
import rotorrub.rotor.linear as lin
from rotorrub.rotor.linear.equilibrium import static_coefficients
from rotorrub.rotor.models.rotor import rotor_rhs
from rotorrub.rotor.models.model import rotor_model

CAL = "paper-rigid-calibrated"


def ocvirk(p, speed):
    """Eccentricity and attitude angle [rad] from the issue's closed form: W = scale eps/(1-eps^2)^2 sqrt(16 eps^2 + pi^2 (1-eps^2))."""
    load = (p.m2 + p.m1 / 2) * p.g
    scale = p.mu * speed * p.R * p.L * (p.R / p.c) ** 2 * (p.L / (2 * p.R)) ** 2
    eps = brentq(lambda e: scale * e / (1 - e * e) ** 2 * math.sqrt(16 * e * e + math.pi**2 * (1 - e * e)) - load, 1e-12, 1 - 1e-12, xtol=1e-16)
    return eps, math.atan(math.pi * math.sqrt(1 - eps * eps) / (4 * eps))


@pytest.mark.parametrize("preset", [CAL, "paper-stator-calibrated"])
@pytest.mark.parametrize("speed", [150.0, 600.0, 2500.0])
def test_equilibrium_is_the_ocvirk_short_bearing(preset, speed):
    p = rotorrub.load_params(preset)
    eq = lin.equilibrium(p, speed)
    eps, psi = ocvirk(p, speed)
    assert eq.eccentricity == pytest.approx(eps, rel=1e-10)
    assert eq.attitude_deg == pytest.approx(math.degrees(psi), abs=1e-7)
    # The journal lies psi ahead of the load line (-y) in the sense of rotation (+x towards +y).
    assert eq.journal[0] == pytest.approx(eps * p.c * math.sin(psi), rel=1e-9)
    assert eq.journal[1] == pytest.approx(-eps * p.c * math.cos(psi), rel=1e-9)
    # Shaft statics: the disk hangs m1 g / k below the journal; the stator sags ms g / ks on its spring.
    assert eq.disk[1] - eq.journal[1] == pytest.approx(-p.m1 * p.g / p.k, rel=1e-9)
    assert eq.disk[0] == pytest.approx(eq.journal[0], abs=1e-15)
    if p.stator == "dynamic":
        assert eq.stator[1] == pytest.approx(-p.ms * p.g / p.ks, rel=1e-9)
    # Classic short-bearing Sommerfeld relation S = (D/L)^2 (1-eps^2)^2 / (pi eps sqrt(pi^2 (1-eps^2) + 16 eps^2)).
    som = (2 * p.R / p.L) ** 2 * (1 - eps**2) ** 2 / (math.pi * eps * math.sqrt(math.pi**2 * (1 - eps**2) + 16 * eps**2))
    assert eq.sommerfeld == pytest.approx(som, rel=1e-9)
    assert eq.min_film_thickness == pytest.approx(p.c * (1 - eps), rel=1e-9)
    # And it is a rest point of the model itself (rub-free, unforced): every acceleration vanishes.
    f = np.zeros(rotor_model(p).n_states)
    rotor_rhs(0.0, eq.state, static_coefficients(p, speed), f)
    assert np.max(np.abs(f)) < 1e-12


def test_disk_touching_the_stator_at_rest_is_flagged():
    # paper-rigid (docs/model.md section 6): at 100 rad/s the journal sits at e/c ~ 0.91 and the disk presses into the stator.
    p = rotorrub.load_params("paper-rigid")
    assert lin.equilibrium(p, 100.0).touches_stator
    assert lin.equilibrium(p, 100.0).relative_radius > 1.0
    assert not lin.equilibrium(rotorrub.load_params(CAL), 100.0).touches_stator


def friswell_short_bearing(load, eps, c, omega):
    """Friswell et al. (2010), section 5.5: short-bearing K [N/m] and C [N s/m], load W along -y, rotation +x -> +y."""
    pi = math.pi
    h0 = 1.0 / (pi**2 * (1 - eps**2) + 16 * eps**2) ** 1.5
    a, b = load / c, load / (c * omega)
    s = math.sqrt(1 - eps**2)
    K = a * h0 * np.array([
        [4 * (pi**2 * (2 - eps**2) + 16 * eps**2), pi * (pi**2 * (1 - eps**2) ** 2 - 16 * eps**4) / (eps * s)],
        [-pi * (pi**2 * (1 - eps**2) * (1 + 2 * eps**2) + 32 * eps**2 * (1 + eps**2)) / (eps * s),
         4 * (pi**2 * (1 + 2 * eps**2) + 32 * eps**2 * (1 + eps**2) / (1 - eps**2))],
    ])
    cxy = -8 * (pi**2 * (1 + 2 * eps**2) - 16 * eps**2)
    C = b * h0 * np.array([
        [2 * pi * s * (pi**2 * (1 + 2 * eps**2) - 16 * eps**2) / eps, cxy],
        [cxy, 2 * pi * (pi**2 * (1 - eps**2) ** 2 + 48 * eps**2) / (eps * s)],
    ])
    return K, C


@pytest.mark.parametrize("speed", [100.0, 400.0, 1500.0, 4000.0, 20000.0])
def test_bearing_coefficients_match_the_short_bearing_literature(speed):
    p = rotorrub.load_params(CAL)
    eq = lin.equilibrium(p, speed)
    bc = lin.bearing_coefficients(eq)
    K, C = friswell_short_bearing(eq.load, eq.eccentricity, p.c, speed)
    np.testing.assert_allclose(bc.K, K, rtol=1e-9, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(bc.C, C, rtol=1e-9, atol=1e-9 * np.abs(C).max())


def test_pinned_bearing_is_the_jeffcott_rotor():
    p = rotorrub.load_params(CAL).replace(bearing="rigid")
    speeds = np.arange(200.0, 1501.0, 50.0)
    r = lin.campbell(p, speeds)
    sigma = p.c1 / (2 * p.m1)
    wd = math.sqrt(p.k / p.m1 - sigma**2)
    for pt in r.points:
        assert pt.coefficients is None and pt.equilibrium.eccentricity is None
        assert sorted(m.whirl for m in pt.modes) == ["backward", "forward"]
        for m in pt.modes:
            assert m.lam.real == pytest.approx(-sigma, rel=1e-9)
            assert m.lam.imag == pytest.approx(wd, rel=1e-12)
            assert m.log_decrement == pytest.approx(2 * math.pi * sigma / wd, rel=1e-9)
    assert r.threshold is None
    assert r.critical_speeds == pytest.approx([wd], rel=1e-9)
    d = r.to_dict()
    assert d["points"][0]["sommerfeld"] is None and d["points"][0]["coefficients"] is None


def test_dynamic_stator_adds_its_own_mode():
    p = rotorrub.load_params("paper-stator-calibrated").replace(bearing="rigid")
    pt = lin.modal_point(p, 500.0)
    sigma = p.cs / (2 * p.ms)
    ws = math.sqrt(p.ks / p.ms - sigma**2)
    stator = [m for m in pt.modes if m.participation["stator"] > 0.99]
    assert len(stator) == 2 and {m.whirl for m in stator} == {"forward", "backward"}
    for m in stator:
        assert m.lam == pytest.approx(complex(-sigma, ws), rel=1e-9)


def test_whirl_direction_from_the_eigenvector():
    # The film's cross-coupling (kyx < 0 < ... ) drives a forward whirl: the oil-whirl mode at the threshold is forward,
    # at a fraction of the running speed below 1/2 (oil whip locked to the rotor's own mode).
    p = rotorrub.load_params(CAL)
    r = lin.campbell(p, np.arange(1000.0, 2501.0, 100.0))
    th = r.threshold
    assert th is not None and th.whirl == "forward" and 0 < th.frequency_ratio < 0.5
    # Refined to 0.1 rad/s: the largest real part changes sign across [th - 0.05, th + 0.05].
    assert lin.modal_point(p, th.speed - 0.05).max_real < 0 < lin.modal_point(p, th.speed + 0.05).max_real


def jeffcott_amplitude(p, w):
    wn = math.sqrt(p.k / p.m1)
    zeta = p.c1 / (2 * math.sqrt(p.k * p.m1))
    rr = w / wn
    return p.em * rr**2 / math.hypot(1 - rr**2, 2 * zeta * rr), math.degrees(math.atan2(2 * zeta * rr, 1 - rr**2))


def test_pinned_unbalance_response_and_amplification_factor_are_the_jeffcott_closed_form():
    p = rotorrub.load_params(CAL).replace(bearing="rigid", r0=0.0)
    speeds = np.arange(500.0, 1300.0, 20.0)
    r = lin.unbalance_response(p, speeds, operating=(1000.0, 1200.0))
    for pt in r.points:
        amp, lag = jeffcott_amplitude(p, pt.speed)
        assert pt.semi_axis("disk") == pytest.approx(amp, rel=1e-9)
        assert pt.phase_deg("disk") == pytest.approx(lag, abs=1e-7)
        assert pt.semi_axis("journal") == 0.0 and pt.phase_deg("journal") is None
    # Exact half-power points of the closed form, found here independently.
    wn = math.sqrt(p.k / p.m1)
    zeta = p.c1 / (2 * math.sqrt(p.k * p.m1))
    r_peak = 1 / math.sqrt(1 - 2 * zeta**2)
    peak = jeffcott_amplitude(p, r_peak * wn)[0]
    g = lambda rr: jeffcott_amplitude(p, rr * wn)[0] - peak / math.sqrt(2)  # noqa: E731
    r1, r2 = brentq(g, 0.5, r_peak), brentq(g, r_peak, 2.0)
    assert len(r.peaks) == 1
    k = r.peaks[0]
    assert k.speed == pytest.approx(r_peak * wn, rel=1e-6)
    assert k.amplification_factor == pytest.approx(r_peak / (r2 - r1), rel=1e-6)
    assert k.amplification_factor == pytest.approx(1 / (2 * zeta), rel=0.02)
    assert k.separation_margin == pytest.approx(100 * (1000.0 - k.speed) / 1000.0, rel=1e-9)
    # API 617's required margin for a peak below the operating range, from the exact AF.
    assert k.required_margin((1000.0, 1200.0)) == pytest.approx(17 * (1 - 1 / (r_peak / (r2 - r1) - 1.5)), rel=1e-5)


def test_bow_response_is_the_jeffcott_closed_form():
    # Bow alone: k r0 e^{-i beta} on the disk, X = k r0 e^{-i beta} / (k - m1 W^2 + i c1 W).
    p = rotorrub.load_params(CAL).replace(bearing="rigid", em=0.0)
    for w in (300.0, 880.0, 1500.0):
        pt = lin.response_point(p, w)
        x = p.k * p.r0 * np.exp(-1j * p.beta) / (p.k - p.m1 * w * w + 1j * p.c1 * w)
        X, Y = pt.amplitudes["disk"]
        assert X == pytest.approx(x, rel=1e-9) and Y == pytest.approx(-1j * x, rel=1e-9)
        assert pt.semi_axis("disk") == pytest.approx(abs(x), rel=1e-9)


def first_harmonic(series, tau):
    """Complex amplitude of the e^{i tau} component over whole periods."""
    return 2.0 * np.mean(series * np.exp(-1j * tau))


def test_linear_response_matches_the_nonlinear_simulation():
    # A small unbalance, no bow, far from the clearance: the nonlinear model's 1X orbit is the linear one.
    p = rotorrub.load_params(CAL).replace(em=1e-6, r0=0.0)
    speed = 400.0
    lr = lin.response_point(p, speed)
    assert lr.max_relative_radius() < 0.8
    sim = rotorrub.simulate(p, speed, transient=120, periods=10, samples_per_period=64, y0=lr.equilibrium.state)
    assert sim.status == "ok" and sim.rub_fraction == 0.0
    tau = sim.tau
    for body, (ix, iy) in (("disk", (0, 2)), ("journal", (4, 6))):
        X = first_harmonic(sim.time_series[:, ix], tau) * p.h
        Y = first_harmonic(sim.time_series[:, iy], tau) * p.h
        ax = abs(X + 1j * Y) / 2 + abs(np.conj(X) + 1j * np.conj(Y)) / 2
        lag = (-math.degrees(np.angle((X + 1j * Y) / 2))) % 360
        assert ax == pytest.approx(lr.semi_axis(body), rel=0.01), body
        assert lag == pytest.approx(lr.phase_deg(body), abs=0.5), body


def envelope_growth_per_rev(sim, eq_state, window):
    """Slope of log(max |position deviation| per window of revolutions) over the second half [1/revolution]."""
    dev = sim.time_series[:, [0, 2, 4, 6]] - eq_state[[0, 2, 4, 6]]
    r = np.sqrt(np.sum(dev**2, axis=1))
    revs = sim.tau / (2 * np.pi)
    n = int(revs[-1] - revs[0]) // window
    starts = revs[0] + window * np.arange(n)
    env = np.array([r[(revs >= a) & (revs < a + window)].max() for a in starts])
    half = n // 2
    return np.polyfit(starts[half:], np.log(env[half:]), 1)[0]


@pytest.mark.parametrize("factor", [0.9, 1.1])
def test_threshold_separates_decay_from_growth_in_the_nonlinear_model(factor):
    p = rotorrub.load_params(CAL).replace(em=0.0, r0=0.0)
    th = lin.campbell(p, np.arange(1500.0, 1901.0, 50.0)).threshold
    speed = factor * th.speed
    mp = lin.modal_point(p, speed)
    predicted = 2 * math.pi * mp.max_real / speed  # per revolution
    y0 = mp.equilibrium.state.copy()
    y0[4] += 0.01 * p.c / p.h  # a small disturbance of the journal (1 % of the bearing clearance)
    sim = rotorrub.simulate(p, speed, transient=0, periods=80, samples_per_period=32, y0=y0)
    assert sim.status == "ok"
    measured = envelope_growth_per_rev(sim, mp.equilibrium.state, window=4)
    assert np.sign(measured) == np.sign(predicted) == (1 if factor > 1 else -1)
    assert measured == pytest.approx(predicted, rel=0.15)
    # The surviving motion whirls the way the eigenvector says: the journal's deviation turns from +x towards +y.
    assert max(mp.modes, key=lambda m: m.lam.real).whirl == "forward"
    late = sim.tau >= sim.tau[-1] - 20 * 2 * np.pi
    dx, dy = (sim.time_series[late, i] - mp.equilibrium.state[i] for i in (4, 6))
    vx, vy = sim.time_series[late, 5], sim.time_series[late, 7]
    assert np.mean(dx * vy - dy * vx) > 0


def test_overloaded_bearing_is_reported_with_the_speed():
    p = rotorrub.load_params(CAL).replace(mu=1e-5)
    assert lin.equilibrium(p, 50.0).eccentricity > 0.997  # close to the wall, still carried
    with pytest.raises(lin.EquilibriumError, match="no equilibrium at 5 rad/s") as exc:
        lin.campbell(p, [5.0, 100.0])
    assert exc.value.speed == 5.0
    assert f"the lowest speed it carries it at is {lin.minimum_speed(p):.4g} rad/s" in str(exc.value)
    # The lowest feasible speed it names is where the Ocvirk eccentricity reaches max_eccentricity.
    w = lin.minimum_speed(p)
    assert ocvirk(p, w * 1.0001)[0] < p.max_eccentricity < ocvirk(p, w * 0.9999)[0]


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, timeout=300)


def test_campbell_cli_json_contract_and_files(tmp_path):
    fig, nc = tmp_path / "c.png", tmp_path / "c.nc"
    res = run_cli("campbell", "--preset", CAL, "--speeds", "1500:1900:50", "--json", "--out", str(fig), "--data", str(nc))
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert set(out) == {"points", "threshold", "critical_speeds"}
    assert set(out["threshold"]) == {"speed", "whirl_frequency", "frequency_ratio"}
    pt = out["points"][0]
    assert set(pt) == {"speed", "eccentricity", "attitude_deg", "sommerfeld", "coefficients", "eigenvalues", "whirl", "log_decrement", "stable"}
    assert set(pt["coefficients"]) == {"kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"}
    assert len(pt["eigenvalues"]) == len(pt["whirl"]) == len(pt["log_decrement"])
    api = lin.campbell(rotorrub.load_params(CAL), np.arange(1500.0, 1901.0, 50.0)).to_dict()
    assert out["threshold"]["speed"] == pytest.approx(api["threshold"]["speed"], abs=1e-9)
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ds = xr.open_dataset(nc)
    assert ds["kxy"].attrs["units"] == "N/m" and ds["eigenvalue_real"].attrs["units"] == "1/s"
    assert json.loads(ds.attrs["parameters_json"])["c"] == pytest.approx(7e-5)
    ds.close()


def test_response_cli_json_contract(tmp_path):
    res = run_cli("response", "--preset", CAL, "--set", "bearing=rigid", "--set", "r0=0", "--speeds", "600:1200:20",
                  "--operating", "1000:1100", "--json", "--data", str(tmp_path / "r.nc"))
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert set(out) == {"points", "peaks", "clearance_speed"}
    assert set(out["points"][0]) == {"speed", "disk_amplitude", "disk_phase_deg", "journal_amplitude", "journal_phase_deg"}
    assert set(out["peaks"][0]) == {"speed", "amplification_factor", "separation_margin"}
    assert out["peaks"][0]["separation_margin"] > 0
    assert xr.open_dataset(tmp_path / "r.nc")["disk_amplitude"].attrs["units"] == "m"


CHECK_BEFORE_KERNELS = """
import sys
from rotorrub.cli.main import main
code = main(sys.argv[1:])
loaded = sorted(m for m in sys.modules if m in ("rotorrub.rotor.models.rotor", "rotorrub.rotor.linear", "rotorrub.rotor.simulation"))
print(code, loaded)
"""


@pytest.mark.parametrize("args, needle", [
    (("campbell", "--speeds", "100:50:10"), "--speeds: the range runs backwards"),
    (("campbell", "--speeds", "0:100:10"), "--speeds: must be a finite number > 0"),
    (("campbell", "--speeds", "abc"), "--speeds: expected START:STOP:STEP"),
    (("campbell", "--speeds", "100:200:10", "--set", "k=-1"), "k: must be > 0"),
    (("campbell", "--speeds", "100:200:10", "--out", "x.nope"), "--out: cannot write a .nope figure"),
    (("campbell", "--speeds", "100:200:10", "--set", "bearing=rigid", "--hopf"), "--hopf: a pinned bearing"),
    (("response", "--speeds", "100:200:10", "--operating", "5"), "--operating: expected A:B"),
    (("response", "--speeds", "100:200:10", "--operating", "2000:1000"), "--operating: need 0 < A <= B"),
    (("response", "--speeds", "100:200:10", "--data", "/no/such/dir/r.nc"), "--data: folder"),
])
def test_bad_input_is_one_line_exit_2_before_the_kernels_load(args, needle):
    res = subprocess.run([sys.executable, "-c", CHECK_BEFORE_KERNELS, *args], capture_output=True, text=True, timeout=120)
    assert res.stdout.strip() == "2 []", (res.stdout, res.stderr)
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr, res.stderr


def test_missing_equilibrium_is_one_line_naming_the_speed():
    res = run_cli("campbell", "--speeds", "5:100:5", "--set", "mu=1e-5", "--quiet")
    assert res.returncode == 2 and res.stdout == ""
    lines = [ln for ln in res.stderr.splitlines() if ln.strip() and not ln.startswith("rotorrub: compiling") and "kernels ready" not in ln]
    assert len(lines) == 1 and "--speeds: no equilibrium at 5 rad/s" in lines[0] and "Traceback" not in res.stderr, res.stderr


@pytest.mark.parametrize("h", [None, 1e-2])
def test_hopf_at_the_threshold_is_subcritical_in_the_nonlinear_model(h):
    # h = 1 cm keeps the disk off the stator: the film alone decides. Subcritical means the whirl orbit found
    # just above the threshold coexists with the (linearly stable) equilibrium below it.
    p = rotorrub.load_params(CAL) if h is None else rotorrub.load_params(CAL).replace(h=h)
    th = lin.campbell(p, np.arange(1600.0, 1801.0, 100.0)).threshold.speed
    hc = lin.hopf_character(p, th)
    assert hc.kind == "subcritical"
    assert lin.modal_point(p, (1 - hc.below) * th).stable and hc.amplitude_below > 0.1
    # No small orbit: doubling the distance above the threshold leaves the amplitude (not sqrt(2) times it).
    a1, a2 = (hc.amplitudes_above[d] for d in sorted(hc.amplitudes_above))
    assert a2 / a1 == pytest.approx(1.0, abs=0.1)
    assert (max(hc.rub_above.values()) > 0.5) == (h is None)


def test_hopf_character_refuses_revolutions_for_the_transient():
    """Renamed outright (CHANGELOG.md): a transient is a count of revolutions everywhere, ``transient=``."""
    with pytest.raises(TypeError, match="revolutions"):
        lin.hopf_character(rotorrub.load_params(CAL), 1700.0, revolutions=600)


def test_summary_and_report_section_agree_with_the_results(tmp_path):
    p = rotorrub.load_params(CAL)
    speeds = np.arange(1000.0, 2401.0, 100.0)
    s = lin.summary(p, speeds)
    json.dumps(s, allow_nan=False)  # JSON-ready
    c = lin.campbell(p, speeds)
    assert s["threshold"] == c.to_dict()["threshold"] and s["critical_speeds"] == c.critical_speeds
    # The preset's unbalance (em = 0.05 mm) drives the journal's linear orbit through the 0.07 mm clearance: flagged.
    assert s["beyond_bearing_wall"] and not lin.summary(p.replace(em=1e-6, r0=0.0), speeds)["beyond_bearing_wall"]
    md = lin.report_section({"cal": p}, speeds, figures=tmp_path, bands={"cal": [(1000.0, 1500.0, "period-1"), (1800.0, 2000.0, "quasi-periodic")]},
                            rub_onsets={"cal": 230.8})
    assert md.startswith("## Linear rotordynamics") and f"{s['threshold']['speed']:.1f}" in md
    assert "below the stability threshold" in md and "above the stability threshold" in md and "230.8" in md
    assert (tmp_path / "campbell-cal.png").stat().st_size > 10_000 and (tmp_path / "response-cal.png").stat().st_size > 10_000


@pytest.mark.parametrize("speed", [300.0, 1200.0, 2500.0])
def test_eigenvalues_equal_the_classical_assembly_from_the_bearing_coefficients(speed):
    # A second route to the same eigenvalues: M q'' + C q' + K q = 0 assembled by hand in SI from docs/model.md section 2
    # (disk k, journal k/2, dampers c1, c2) plus the film's -K d - C d' on the journal, q = (x1, y1, x2, y2).
    p = rotorrub.load_params(CAL)
    mp = lin.modal_point(p, speed)
    Kb, Cb = mp.coefficients.K, mp.coefficients.C
    M = np.diag([p.m1, p.m1, p.m2, p.m2])
    I2 = np.eye(2)
    K = np.block([[p.k * I2, -p.k * I2], [-p.k / 2 * I2, p.k / 2 * I2 + Kb]])
    C = np.block([[p.c1 * I2, 0 * I2], [0 * I2, p.c2 * I2 + Cb]])
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    ref = sorted((z for z in lam if z.imag >= -1e-9 * abs(z)), key=lambda z: (round(z.imag, 6), z.real))
    got = sorted((m.lam for m in mp.modes), key=lambda z: (round(z.imag, 6), z.real))
    assert len(got) == len(ref)
    np.testing.assert_allclose(np.array(got), np.array(ref), rtol=1e-8, atol=1e-8 * max(abs(z) for z in ref))


# ---- library input, atomic writes ----------------------------------------------------------------


def test_linear_library_refuses_a_dict_a_flag_and_an_impossible_speed():
    from rotorrub.rotor.params import ParameterError

    p = rotorrub.load_params("paper-rigid")
    for fn, name in ((lin.campbell, "campbell"), (lin.unbalance_response, "unbalance_response")):
        with pytest.raises(TypeError, match=f"{name}: params must be a rotorrub Params, got a dict"):
            fn(p.to_dict(), [300.0, 400.0])
    from rotorrub.rotor.linear.campbell import run_campbell
    from rotorrub.rotor.linear.response import run_response
    from rotorrub.rotor.specs.linear import CampbellSpec, ResponseSpec

    with pytest.raises(TypeError, match="run_campbell: params must be a rotorrub Params"):
        run_campbell(p.to_dict(), CampbellSpec(speeds=[300.0]))
    with pytest.raises(TypeError, match="run_response: params must be a rotorrub Params"):
        run_response(p.to_dict(), ResponseSpec(speeds=[300.0]))
    with pytest.raises(ParameterError, match="speeds: True is a flag, not a speed"):
        lin.campbell(p, [True])
    with pytest.raises(ParameterError, match="speeds: np.True_ is a flag"):
        lin.unbalance_response(p, np.array([np.bool_(True)], dtype=object))
    with pytest.raises(ParameterError, match="speeds: '300' is not a number"):
        lin.campbell(p, ["300"])
    with pytest.raises(ParameterError, match="speeds: 1e\\+300 rad/s is beyond any rotor"):
        lin.campbell(p, np.arange(1e300, 1.01e301, 1e300))


def test_linear_results_are_written_atomically(tmp_path, monkeypatch):
    """A NetCDF or figure write that fails half-way (a full disk) leaves nothing behind, not a partial file."""
    import errno

    from matplotlib.figure import Figure

    from rotorrub.files.outputs import OutputError

    r = lin.campbell(rotorrub.load_params(CAL), [1500.0, 1600.0])

    def partial(self, path, *args, **kwargs):
        with open(path, "wb") as f:
            f.write(b"partial")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", partial)
    monkeypatch.setattr(Figure, "savefig", partial)
    with pytest.raises(OutputError, match="no space left on the device"):
        r.to_netcdf(tmp_path / "c.nc")
    with pytest.raises(OutputError, match="no space left on the device"):
        r.plot(tmp_path / "c.png")
    assert list(tmp_path.iterdir()) == []
