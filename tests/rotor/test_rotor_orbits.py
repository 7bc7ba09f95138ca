"""Periodic orbits, Floquet multipliers and continuation against independent references. (on the rotor)"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import rotorrub
from rotorrub.rotor.models.model import rotor_model

TWO_PI = 2.0 * math.pi



def test_rotor_largest_multiplier_matches_the_lyapunov_exponent():
    p = rotorrub.load_params("paper-rigid")
    o = rotorrub.rotor_orbit(p, 361.0)
    assert o.status == "ok" and o.stable and o.residual < 1e-7
    m = rotorrub.rotor_lyapunov(p, 361.0, transient=0, periods=200, y0=o.state)
    # per revolution: the exponent of a stable period-1 orbit is log of its largest |multiplier|
    assert abs(math.log(o.max_abs) - m.mle) <= max(4 * m.uncertainty, 0.01), (o.max_abs, m.mle, m.uncertainty)
    # the orbit is a fixed point of the brute-force revolution map too
    r = rotorrub.simulate(p, 361.0, transient=0, periods=3, samples_per_period=0, y0=o.state)
    assert np.max(np.abs(r.poincare - o.state)) < 1e-6



def test_rotor_rub_onset_grazing_against_simulation_from_rest():
    p = rotorrub.load_params("paper-rigid-calibrated")
    br = rotorrub.rotor_branch(p, "speed", start=215.0, to=245.0, step=0.05)
    graz = [b for b in br.bifurcations if b.kind == "grazing"]
    assert len(graz) == 1 and br.branch.status == "ok"
    w = graz[0].value
    # at the grazing point the orbit just touches: largest radius = h
    at = rotorrub.rotor_orbit(p, w, y0=graz[0].state)
    assert at.status == "ok" and abs(at.max_relative_radius - 1.0) < 1e-5
    # brute force from rest: no rub 0.5 rad/s below, rub 0.5 rad/s above
    below = rotorrub.simulate(p, w - 0.5, transient="auto", periods=5, samples_per_period=0)
    above = rotorrub.simulate(p, w + 0.5, transient="auto", periods=5, samples_per_period=0)
    assert below.rub_fraction == 0.0 and above.rub_fraction > 0.0
    # the multipliers are continuous through the kink of the contact force (no saltation needed):
    # their jump over +-d shrinks with d
    jumps = []
    for d in (0.1, 0.01):
        lo = rotorrub.rotor_orbit(p, w - d, y0=at.state)
        hi = rotorrub.rotor_orbit(p, w + d, y0=at.state)
        jumps.append(np.max(np.abs(np.sort_complex(lo.multipliers) - np.sort_complex(hi.multipliers))))
    assert jumps[1] < 0.5 * jumps[0]



def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, timeout=300)



def test_floquet_and_continue_json_contracts(tmp_path):
    res = run_cli("floquet", "--preset", "paper-rigid", "--speed", "361", "--json", "--out", str(tmp_path / "m.png"))
    assert res.returncode == 0, res.stderr
    s = json.loads(res.stdout)
    assert {"speed", "n", "state", "multipliers", "max_abs", "stable", "residual", "status"} <= set(s)
    assert s["status"] == "ok" and s["stable"] and list(s["state"]) == list(rotor_model(rotorrub.load_params("paper-rigid")).states)
    assert "transient from rest" in res.stderr and (tmp_path / "m.png").stat().st_size > 0
    assert abs(max(math.hypot(*m) for m in s["multipliers"]) - s["max_abs"]) < 1e-12
    res = run_cli("continue", "--preset", "paper-rigid", "--param", "speed", "--from", "360", "--to", "380", "--json",
                  "--out", str(tmp_path / "b.png"), "--data", str(tmp_path / "b.nc"), "--store", str(tmp_path / "b.zarr"),
                  "--param2", "mu", "--to2", "0.0185", "--bifurcation", "0", "--curve-out", str(tmp_path / "c.png"))
    assert res.returncode == 0, res.stderr
    c = json.loads(res.stdout)
    assert set(c) >= {"branches", "bifurcations", "curve"}
    # the curve starts at the branch's bifurcation and ends on --to2
    curve = c["curve"]
    assert curve["kind"] == c["bifurcations"][0]["kind"] and curve["status"] == "ok"
    assert abs(curve["points"][0]["value"] - c["bifurcations"][0]["value"]) < 1e-6 * 375
    assert curve["points"][-1]["value2"] == 0.0185 and (tmp_path / "c.png").stat().st_size > 0
    pts = c["branches"][0]["points"]
    assert c["branches"][0]["n"] == 1 and pts[0]["value"] == 360 and pts[-1]["value"] == 380
    assert set(pts[0]) >= {"value", "state", "multipliers", "stable"}
    import xarray as xr

    for path in (tmp_path / "b.nc", tmp_path / "b.zarr"):
        ds = xr.open_zarr(path) if path.suffix == ".zarr" else xr.open_dataset(path)
        assert ds.sizes["point"] == len(pts) and "parameters_json" in ds.attrs
        assert np.allclose(ds["value"].values, [q["value"] for q in pts])



@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["floquet", "--speed", "0"], "--speed"),
        (["floquet", "--speed", "300", "--n", "0"], "--n"),
        (["floquet", "--speed", "300", "--initial", "zz=1"], "--initial"),
        (["continue", "--from", "300", "--to", "300"], "--to"),
        (["continue", "--param", "ks", "--from", "1e6", "--to", "1e7", "--speed", "300"], "ignores ks"),
        (["continue", "--param", "nope", "--from", "1", "--to", "2", "--speed", "300"], "--param"),
        (["continue", "--param", "c", "--from", "1e-4", "--to", "-1", "--speed", "300"], "--to"),
        (["continue", "--from", "300", "--to", "400", "--step", "0"], "--step"),
        (["continue", "--from", "300", "--to", "400", "--to2", "1"], "--param2"),
        (["continue", "--from", "300", "--to", "400", "--param2", "ks", "--to2", "1e7"], "ignores ks"),
        (["continue", "--from", "300", "--to", "400", "--param2", "mu"], "--to2"),
        (["continue", "--from", "300", "--to", "400", "--param2", "mu", "--to2", "0.02", "--map", "m.zarr"], "--curve-out"),
    ],
)
def test_orbit_commands_bad_input_is_one_line_exit_2_before_the_kernels_load(args, needle):
    code = (
        "import sys\nfrom rotorrub.cli.main import main\nrc = main(sys.argv[1:])\n"
        "print(rc, sorted(m for m in sys.modules if m in ('rotorrub.dynamics.integrate.driver', 'rotorrub.rotor.models.rotor')))"
    )
    res = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120)
    assert res.stdout.strip() == "2 []", (res.stdout, res.stderr)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr, res.stderr



def test_rotor_stable_orbit_coexisting_with_the_motion_from_rest():
    """The issue's case: paper-rigid, mu = 0.015, 800 rad/s: chaotic from rest, a stable period-1 orbit at x1 ~ 0.52 h."""
    from rotorrub.rotor.orbits import branch_findings

    p = rotorrub.load_params("paper-rigid", mu=0.015)
    br = rotorrub.rotor_branch(p, "speed", start=700.0, to=800.0, step=0.05, switch=False)  # period-1 from rest at 700
    end = br.branch.points[-1]
    assert end.value == 800.0 and end.stable and abs(end.state[0] - 0.5228) < 2e-3
    ds = rotorrub.sweep(p, "speed", np.array([800.0]), periods=40)
    found = branch_findings(br, ds)
    assert [c["speed"] for c in found["coexisting"]] == [800.0]
    # independently: simulated from the orbit's state the motion stays on it; from rest it does not reach it
    on = rotorrub.simulate(p, 800.0, transient=50, periods=5, samples_per_period=0, y0=end.state)
    assert np.max(np.abs(on.poincare - end.state)) < 1e-5
    assert np.min(np.abs(ds.poincare.sel(state="x1").values - end.state[0])) > 1e-2



def test_rotor_rub_onset_curve_in_speed_and_viscosity_against_simulation():
    from rotorrub.rotor.orbits import rotor_curve

    p = rotorrub.load_params("paper-rigid-calibrated")
    br = rotorrub.rotor_branch(p, "speed", start=225.0, to=236.0, step=0.05)
    g = [b for b in br.bifurcations if b.kind == "grazing"][0]
    c = rotor_curve(p, g, "speed", "mu", to2=0.015, max_points=30)
    assert c.status == "ok" and c.values2[-1] == 0.015 and len(c.points) > 3
    # brute force from rest at the curve's far end: no rub just below the boundary speed, rub just above
    w, mu = c.values[-1], c.values2[-1]
    q = p.replace(mu=mu)
    assert rotorrub.simulate(q, w - 0.3, transient="auto", periods=5, samples_per_period=0).rub_fraction == 0.0
    assert rotorrub.simulate(q, w + 0.3, transient="auto", periods=5, samples_per_period=0).rub_fraction > 0.0



def test_branch_leaving_the_physical_region_stops_at_the_bearing_failure():
    """Lowering the failure threshold below the orbit's journal eccentricity: the branch stops there and says so."""
    from rotorrub.rotor.models.rotor import ACC_MAX_ECC

    p = rotorrub.load_params("paper-rigid")
    br = rotorrub.rotor_branch(p, "max_eccentricity", start=0.999, to=0.05, speed=361.0)
    assert br.branch.status == "bearing-failure" and "stops at" in br.branch.message
    ecc = rotorrub.simulate(p, 361.0, transient=300, periods=5, samples_per_period=0).trajectory.acc[ACC_MAX_ECC]
    assert 0.0 <= br.values[-1] - ecc < 1e-3
    with pytest.raises(rotorrub.ParameterError, match="ignores ks"):
        rotorrub.rotor_branch(p, "ks", start=1e6, to=1e7, speed=361.0)



def test_floquet_from_a_sweep_store_point_and_its_netcdf(tmp_path, capsys):
    import xarray as xr

    from rotorrub.cli.main import main

    p = rotorrub.load_params("paper-rigid")
    store = tmp_path / "bif.zarr"
    from rotorrub.sweeps import Serial

    ds = rotorrub.sweep(p, "speed", np.array([361.0]), periods=20, store=str(store), executor=Serial())
    rc = main(["floquet", "--preset", "paper-rigid", "--speed", "361", "--from-store", str(store), "--json",
               "--data", str(tmp_path / "o.nc")])
    out = capsys.readouterr()
    assert rc == 0, out.err
    s = json.loads(out.out)
    # the sweep ended on the period-1 orbit: Newton starts there and the orbit is its Poincare point
    assert s["status"] == "ok" and s["start"] == "given" and s["newton_steps"] <= 2
    x1 = ds.poincare.sel(state="x1").values.ravel()
    assert np.max(np.abs(x1 - s["state"]["x1"])) < 1e-5
    o = xr.open_dataset(tmp_path / "o.nc")
    assert np.allclose(o["state"].values, list(s["state"].values())) and o.attrs["n"] == 1
    rc = main(["floquet", "--preset", "paper-rigid", "--speed", "362", "--from-store", str(store)])
    assert rc == 2 and "nearest is 361" in capsys.readouterr().err



def test_rotor_period_doubling_bracketed_by_brute_force_simulation():
    """paper-rigid's period doubling near 1125 rad/s: from the orbit nudged along the critical eigenvector,
    plain simulation shows the deviation flipping sign each revolution, growing below the located speed and
    decaying above it, at the multiplier's rate."""
    p = rotorrub.load_params("paper-rigid")
    br = rotorrub.rotor_branch(p, "speed", start=1110.0, to=1140.0, step=0.05, switch=False)
    pd = [b for b in br.bifurcations if b.kind == "period-doubling"]
    assert len(pd) == 1 and 1110 < pd[0].value < 1140
    ratios = {}
    for side, w in (("below", pd[0].value - 2.0), ("above", pd[0].value + 2.0)):
        o = rotorrub.rotor_orbit(p, w, y0=pd[0].state)
        k = int(np.argmin(np.abs(o.multipliers + 1)))
        v = np.real(o.eigenvectors[:, k])
        v /= np.linalg.norm(v)
        r = rotorrub.simulate(p, w, transient=0, periods=8, samples_per_period=0, y0=o.state + 1e-6 * v)
        d = (r.poincare - o.state) @ v
        ratios[side] = float(np.median(d[1:] / d[:-1]))
        assert abs(ratios[side] - o.multipliers[k].real) < 0.03 and abs(o.multipliers[k].imag) < 1e-9
    assert ratios["below"] < -1.0 < ratios["above"] < 0.0



def test_jeffcott_rotor_without_rub_has_the_linear_oscillator_multipliers():
    """Pinned journal, clearance never reached: the disk is a damped linear oscillator in x and y
    (per unit tau: damping c1 / (m1 W), stiffness k / (m1 W^2)), each pair of multipliers in closed form."""
    p = rotorrub.load_params("paper-rigid", bearing="rigid", h=0.01)
    speed = 500.0
    o = rotorrub.rotor_orbit(p, speed)
    assert o.status == "ok" and o.stable and o.max_relative_radius < 1.0
    assert o.multipliers.size == 4  # the pinned journal's four frozen states are left out
    c = p.c1 / (p.m1 * speed)
    k = p.k / (p.m1 * speed**2)
    lam = complex(-c / 2, math.sqrt(k - c * c / 4)) * TWO_PI
    expected = np.sort_complex(np.array([np.exp(lam), np.exp(lam), np.exp(np.conj(lam)), np.exp(np.conj(lam))]))
    assert np.allclose(np.sort_complex(o.multipliers), expected, atol=1e-6)



def test_rotor_fold_curve_in_speed_and_viscosity_against_a_second_branch():
    """paper-rigid's upper fold (hysteresis, ~891 rad/s) traced to mu = 0.0185 ends where a separate
    speed branch at mu = 0.0185 locates its fold."""
    from rotorrub.rotor.orbits import rotor_curve

    p = rotorrub.load_params("paper-rigid")
    br = rotorrub.rotor_branch(p, "speed", start=500.0, to=950.0, step=0.05, switch=False)
    fold = max((b for b in br.bifurcations if b.kind == "fold"), key=lambda b: b.value)
    c = rotor_curve(p, fold, "speed", "mu", to2=0.0185, step=0.1)
    assert c.status == "ok" and c.values2[-1] == 0.0185
    other = rotorrub.rotor_branch(p.replace(mu=0.0185), "speed", start=500.0, to=950.0, step=0.05, switch=False)
    fold2 = max(b.value for b in other.bifurcations if b.kind == "fold")
    assert abs(c.values[-1] - fold2) < 1e-6 * fold2 and abs(c.values[-1] - fold.value) > 1e-2



def test_branch_findings_compare_the_orbit_at_the_sweep_speed_itself():
    """Branch points fall between sweep speeds: where the sweep from rest sits on the period-1 orbit (the calibrated
    preset below 400 rad/s is period-1 from rest), nothing is reported as coexisting, however coarse the grid."""
    from rotorrub.rotor.orbits import branch_findings

    p = rotorrub.load_params("paper-rigid-calibrated")
    br = rotorrub.rotor_branch(p, "speed", start=200.0, to=400.0, switch=False)
    ds = rotorrub.sweep(p, "speed", np.array([213.0, 277.0, 351.0]), periods=20)
    assert (ds.distinct_points.values == 1).all()
    assert branch_findings(br, ds)["coexisting"] == []



def _floquet(argv, capfd):
    from rotorrub.cli.main import main

    code = main(["floquet", *argv, "--json"])
    out, err = capfd.readouterr()
    return code, json.loads(out), err



def test_floquet_exit_code_follows_failure_kind_and_convergence(capfd, monkeypatch):
    """0 an orbit; 3 a bearing failure (the transient from rest, at simulate's trusted tolerance, even with a
    loose --rtol for the shooting); 5 Newton stopping short; 4 a numerical failure. The JSON is printed in
    every case, with ``failure_kind`` and ``converged`` (as simulate's summary)."""
    code, s, _ = _floquet(["--speed", "361"], capfd)
    assert code == 0 and s["status"] == "ok" and s["converged"] is True and s["failure_kind"] is None
    for rtol in ("1e-9", "1e-4"):
        code, s, err = _floquet(["--speed", "361", "--set", "max_eccentricity=0.05", "--rtol", rtol], capfd)
        assert (code, s["status"], s["failure_kind"], s["converged"]) == (3, "bearing-failure", "physical", False), (rtol, err)
        assert "physical failure" in err
    code, s, err = _floquet(["--speed", "800", "--max-iter", "1", "--initial", "x1=0.3"], capfd)
    assert (code, s["status"], s["failure_kind"], s["converged"]) == (5, "not-converged", None, False)
    assert "did not converge" in err

    import rotorrub.rotor.orbits as ro

    real = ro.find_orbit

    def underflow(*args, **kwargs):
        orbit = real(*args, **kwargs)
        orbit.status, orbit.message = "step-underflow", "step size underflow at tau = 1"
        return orbit

    monkeypatch.setattr(ro, "find_orbit", underflow)
    code, s, err = _floquet(["--speed", "361", "--initial", "x1=0.1"], capfd)
    assert (code, s["status"], s["failure_kind"]) == (4, "step-underflow", "numerical") and "numerical failure" in err



def test_continue_over_a_deep_cascade_is_announced_and_a_huge_one_refused(capfd, monkeypatch):
    """--max-period 1000 over 100-2500 rad/s: a cascade of ten periods (1 .. 512), announced before it
    starts; a million points per branch is refused without --yes, one line, exit 2."""
    from rotorrub.cli.main import main
    from rotorrub.rotor.budget import LONG_S, branch_estimate, refusal

    deep = branch_estimate(1, 300, 1000, 8)
    assert deep.seconds > LONG_S and refusal(deep, "x") is None
    assert branch_estimate(1, 300, 1000, 8).revolutions > 100 * branch_estimate(1, 300, 1, 8).revolutions / 2

    import rotorrub.rotor.orbits as ro

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(ro, "run_branch", interrupted)
    stopped = main(["continue", "--from", "100", "--to", "2500", "--max-period", "1000", "--quiet"])
    err = capfd.readouterr().err
    assert stopped == 130 and "rotorrub: estimated" in err and "(Ctrl-C stops it)" in err, err
    assert "Traceback" not in err
    code = main(["continue", "--from", "100", "--to", "2500", "--max-points", "1000000", "--quiet"])
    err = capfd.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--max-points/--max-period/--n: this run needs" in err



def test_orbit_library_refuses_a_dict_a_string_speed_and_a_tolerance_of_one():
    from rotorrub.rotor.orbits import rotor_branch, rotor_orbit, run_orbit
    from rotorrub.rotor.specs.orbits import OrbitSpec

    p = rotorrub.load_params("paper-rigid")
    with pytest.raises(TypeError, match="rotor_orbit: params must be a rotorrub Params, got a dict"):
        rotor_orbit(p.to_dict(), 800.0)
    with pytest.raises(TypeError, match="run_orbit: params must be a rotorrub Params"):
        run_orbit(p.to_dict(), OrbitSpec(speed=800.0))
    with pytest.raises(TypeError, match="rotor_branch: params must be a rotorrub Params"):
        rotor_branch(p.to_dict(), "speed", start=300.0, to=400.0)
    with pytest.raises(rotorrub.ParameterError, match="speed: '800' is not a number"):
        rotor_orbit(p, speed="800")
    with pytest.raises(rotorrub.ParameterError, match="speed: np.True_ is a flag"):
        rotor_orbit(p, np.bool_(True))
    with pytest.raises(rotorrub.ParameterError, match="tol: must be < 1"):
        rotor_orbit(p, 800.0, tol=1e308)
    with pytest.raises(rotorrub.ParameterError, match="tol: must be < 1"):
        rotor_branch(p, "speed", start=300.0, to=400.0, tol=2.0)



def test_orbit_figures_and_data_are_written_atomically(tmp_path, monkeypatch):
    """A write that fails half-way (a full disk) leaves no partial figure or NetCDF file behind."""
    import errno

    import matplotlib
    import xarray as xr

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from rotorrub.files.outputs import OutputError
    from rotorrub.rotor.plots.orbits import plot_multipliers

    def full_disk(self, fname, *args, **kwargs):
        with open(fname, "wb") as f:
            f.write(b"partial")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", full_disk)
    target = tmp_path / "m.png"
    with pytest.raises(OutputError, match="no space left on the device"):
        plot_multipliers(np.array([0.5 + 0.1j]), target)
    assert list(tmp_path.iterdir()) == []

    def partial_netcdf(self, path, *args, **kwargs):
        with open(path, "wb") as f:
            f.write(b"CDF")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", partial_netcdf)
    from rotorrub.cli.main import main

    code = main(["continue", "--from", "300", "--to", "301", "--max-points", "2", "--quiet", "--data", str(tmp_path / "b.nc")])
    assert code == 2 and list(tmp_path.iterdir()) == []

