"""Single-speed analysis: diagnostics against independent recomputation, spectrum against known signals."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import rotorrub
from rotorrub.dynamics.spectrum import amplitude_spectrum


@pytest.fixture(scope="module")
def run255():
    p = rotorrub.load_params("paper-rigid")
    return rotorrub.simulate(p, 255.0, transient=40, periods=8, samples_per_period=256)


def test_spectrum_of_known_signal():
    """Two sinusoids on bins: the amplitude-corrected Hann spectrum reads their amplitudes."""
    spp, periods, speed = 64, 32, 300.0
    tau = 2 * np.pi * np.arange(spp * periods) / spp
    sig = 0.7 * np.cos(tau) + 0.2 * np.sin(0.5 * tau + 0.3) + 5.0
    sp = amplitude_spectrum(sig, spp, speed)
    i1 = np.argmin(abs(sp.order - 1.0))
    ih = np.argmin(abs(sp.order - 0.5))
    assert sp.amplitude[i1] == pytest.approx(0.7, rel=1e-9)
    assert sp.amplitude[ih] == pytest.approx(0.2, rel=1e-9)
    assert sp.hz[i1] == pytest.approx(speed / (2 * np.pi))
    assert sp.amplitude[0] < 1e-12  # mean removed


def test_dense_output_meets_poincare_samples(run255):
    """Every samples_per_period-th dense point is the state at tau = 2 pi n itself."""
    r = run255
    ts = r.time_series[r.samples_per_period - 1 :: r.samples_per_period]
    np.testing.assert_allclose(ts, r.poincare, rtol=0, atol=1e-13)
    np.testing.assert_allclose(r.trajectory.sample_t, 2 * np.pi * (40 + np.arange(1, 9)), rtol=0, atol=1e-9)


def test_diagnostics_against_dense_samples(run255):
    """Rub fraction, max radius and film thickness recomputed from the dense time series."""
    r, p = run255, run255.params
    ts = r.time_series
    radius = np.hypot(ts[:, 0], ts[:, 2])
    # The monitor sees every accepted step, so it bounds the dense samples from above, closely.
    assert r.max_relative_radius >= radius.max() - 1e-9
    assert r.max_relative_radius == pytest.approx(radius.max(), abs=2e-3)
    assert r.rub_fraction == pytest.approx(np.mean(radius > 1.0), abs=3.0 / r.samples_per_period)
    ecc = np.hypot(ts[:, 4], ts[:, 6]) * p.h / p.c
    assert r.min_film_thickness <= p.c * (1 - ecc.max()) + 1e-12
    assert r.min_film_thickness == pytest.approx(p.c * (1 - ecc.max()), rel=1e-2)
    assert r.status == "ok" and r.message is None


def test_period_one_orbit_has_one_poincare_point(run255):
    """docs/model.md section 8: from rest the motion at 255 rad/s settles on a period-1 orbit."""
    assert run255.distinct_poincare_points() == 1
    sp = run255.spectrum("x1")
    a = sp.amplitude
    is_peak = (a[1:-1] > a[:-2]) & (a[1:-1] > a[2:]) & (a[1:-1] > 1e-3 * a.max())
    peaks = sp.order[1:-1][is_peak]
    assert len(peaks) >= 2 and np.allclose(peaks, np.round(peaks))  # only harmonics of the running speed


def test_netcdf_round_trip(run255, tmp_path):
    path = tmp_path / "r.nc"
    run255.to_netcdf(path)
    ds = xr.open_dataset(path)
    np.testing.assert_array_equal(ds["poincare"].values, run255.poincare)
    assert ds.attrs["speed"] == 255.0 and ds.attrs["status"] == "ok"
    assert json.loads(ds.attrs["parameters_json"]) == run255.params.to_dict()
    assert float(ds["time"][-1]) == pytest.approx(2 * np.pi * 48 / 255.0)
    ds.close()


def test_pinned_bearing_keeps_journal_slots_at_zero():
    p = rotorrub.load_params("paper-rigid", bearing="rigid", h=0.01)
    r = rotorrub.simulate(p, 500.0, transient=5, periods=3, y0=np.r_[0.0, 0.0, 0.0, 0.0, 0.3, 0.1, 0.2, 0.0])
    assert np.all(r.poincare[:, 4:8] == 0.0)
    assert r.rub_fraction == 0.0 and np.isnan(r.min_film_thickness)


def test_bad_api_input():
    p = rotorrub.load_params("paper-rigid")
    for kwargs in ({"speed": 0.0}, {"speed": -3.0}, {"speed": "fast"}, {"speed": 100.0, "periods": 0},
                   {"speed": 100.0, "transient": -1}, {"speed": 100.0, "y0": np.zeros(12)}):
        with pytest.raises(rotorrub.ParameterError):
            rotorrub.simulate(p, **kwargs)


def test_integrate_in_chunks_refuses_dense_per_period():
    """Renamed outright (CHANGELOG.md): ``samples_per_period=``, as ``simulate`` and ``--samples-per-period`` spell it."""
    from rotorrub.rotor.simulation import default_solver, integrate_in_chunks

    with pytest.raises(TypeError, match="dense_per_period"):
        integrate_in_chunks(None, np.zeros(8), default_solver(), transient=2, periods=2, dense_per_period=4)
    with pytest.raises(TypeError, match="samples_per_period"):
        integrate_in_chunks(None, np.zeros(8), default_solver(), transient=2, periods=2)


def test_rk4_beyond_its_stability_bound_reports_a_blow_up():
    """Fixed-step RK4 on the stiff film at 30 rad/s with 400 steps per revolution goes unstable.

    Its state becomes NaN (it has no error test to reject a step), and the run must say so:
    status blow-up with the time, never "ok" with NaN samples (what it said before this check).
    """
    from rotorrub.dynamics.integrate import RK4

    p = rotorrub.load_params("paper-rigid")
    r = rotorrub.simulate(p, 30.0, transient=20, periods=5, solver=RK4(steps_per_period=400))
    assert r.status == "blow-up"
    assert 0.0 < r.trajectory.t_fail < 25 * 2 * np.pi and "left all bounds" in r.message
    assert np.isnan(r.poincare).all()
    summary = r.summary()
    assert summary["status"] == "blow-up" and summary["failed_at"] == pytest.approx(r.trajectory.t_fail)
    json.dumps(summary, allow_nan=False)
