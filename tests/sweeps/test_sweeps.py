"""Sweeps: grids, the Zarr store, resume, executors, continuation, failures.

Physics reference: the pinned-journal Jeffcott rotor without rub, whose
period-1 orbit is known in closed form at every speed (tests/test_jeffcott.py).
Machinery references: the same sweep run serially, in a process pool and on
a real distributed.LocalCluster must give identical numbers; an interrupted
and resumed store must equal an uninterrupted one.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from commandline import own_lines
from reference_model import closed_form

from rotorrub.dynamics.integrate import Auto, Settle
from rotorrub.rotor.params import ParameterError, load_params
from rotorrub.rotor.simulation import simulate
from rotorrub.sweeps import (
    Axis,
    DaskCluster,
    LocalPool,
    Serial,
    StoreError,
    SweepSpec,
    parse_range,
    parse_span,
    run_sweep,
    sweep,
)

FAST = {"transient": 20, "periods": 6, "solver": Auto(rtol=1e-6, atol=1e-8)}


# ------------------------------------------------------------------ grids
def test_speed_range_includes_stop_on_the_grid():
    np.testing.assert_array_equal(parse_range("100:1000:1"), np.arange(100, 1001, 1.0))
    assert parse_range("100:1000:3")[-1] == 1000.0
    assert parse_range("100:1001:3")[-1] == 1000.0
    assert parse_range("0.1:0.3:0.1").size == 3  # no float drift drops the end point
    assert parse_range("5:5:1").tolist() == [5.0]


@pytest.mark.parametrize("text, fragment", [("1000:100:1", "backwards"), ("100:1000:0", "STEP must be > 0"),
                                            ("100:1000", "START:STOP:STEP"), ("a:1:1", "not a number"),
                                            ("1:nan:1", "finite")])
def test_bad_speed_ranges_are_named(text, fragment):
    with pytest.raises(ParameterError, match=fragment):
        parse_range(text, "--speeds")


def test_spans_linear_and_log():
    np.testing.assert_allclose(parse_span("1e6:1e10", 5, log=True), [1e6, 1e7, 1e8, 1e9, 1e10])
    np.testing.assert_allclose(parse_span("0:1", 3), [0, 0.5, 1])
    for text, num, log in (("1e10:1e6", 5, True), ("0:1e6", 5, True), ("1:2", 0, False), ("1:2:0.5", 3, True)):
        with pytest.raises(ParameterError):
            parse_span(text, num, log)


def test_axis_checks_name_and_order():
    with pytest.raises(ParameterError, match="unknown sweep parameter"):
        Axis("kss", np.array([1.0, 2.0]))
    with pytest.raises(ParameterError, match="strictly increasing"):
        Axis("ks", np.array([2.0, 1.0]))
    with pytest.raises(ParameterError, match="speed"):
        Axis("speed", np.array([0.0, 1.0]))


def test_spec_refuses_invalid_parameter_values_and_missing_speed():
    p = load_params("paper-stator")
    with pytest.raises(ParameterError, match="ks"):
        SweepSpec(params=p, axis=Axis("ks", np.array([-1.0, 1e6])), solver=FAST["solver"], speed=300.0)
    with pytest.raises(ParameterError, match="fixed shaft speed"):
        SweepSpec(params=p, axis=Axis("ks", np.array([1e6, 1e7])), solver=FAST["solver"])
    with pytest.raises(ParameterError, match="continuation"):
        SweepSpec(params=p, axis=Axis("speed", np.array([300.0])), solver=FAST["solver"], continuation="sideways")
    # The exponent's uncertainty needs >= 20 revolutions: refused here, not in a worker mid-sweep.
    with pytest.raises(ParameterError, match="lyapunov_periods"):
        SweepSpec(params=p, axis=Axis("speed", np.array([300.0])), solver=FAST["solver"], lyapunov_periods=10)
    with pytest.raises(ParameterError, match="unused with stator = rigid"):
        SweepSpec(params=load_params("paper-rigid"), axis=Axis("ks", np.array([1e6, 1e7])), solver=FAST["solver"],
                  speed=300.0)


# ------------------------------------------------------------------ physics
def test_bifurcation_of_the_linear_jeffcott_rotor_is_its_closed_form():
    """Pinned journal, no rub: every speed settles on period 1, at the closed-form point.

    Also checks the amplitude record: max = min = |orbit| (a circle about the sag point,
    so max - min = 2 * sag).
    """
    p = load_params("paper-rigid", bearing="rigid", h=0.01)
    speeds = np.array([300.0, 500.0, 700.0, 1000.0, 1500.0])
    ds = sweep(p, "speed", speeds, transient=4000, settle=Settle(tol=1e-9), periods=3,
               solver=Auto(rtol=1e-10, atol=1e-13), executor=Serial())
    assert (ds.status.values == 0).all()
    assert (ds.settled_order.values == 1).all() and (ds.transient_used.values < 4000).all()
    assert (ds.distinct_points.values == 1).all()
    for k, W in enumerate(speeds):
        tau = 2 * np.pi * (ds.transient_used.values[k] + np.arange(1, 4))
        exact, amp, sag = closed_form(p, W, tau)
        np.testing.assert_allclose(ds.poincare.values[k, :, :4], exact, atol=1e-6 * (amp + sag))
        assert ds.max_amplitude.values[k] == pytest.approx(amp + sag, rel=1e-3)
        assert ds.min_amplitude.values[k] == pytest.approx(abs(amp - sag), rel=1e-3, abs=1e-3 * amp)
        assert ds.rub_fraction.values[k] == 0.0


def test_sweep_point_equals_simulate_at_that_speed():
    p = load_params("paper-rigid")
    ds = sweep(p, "speed", [361.0, 900.0], executor=Serial(), **FAST)
    for k, W in enumerate([361.0, 900.0]):
        r = simulate(p, W, transient=20, periods=6, solver=FAST["solver"], samples_per_period=0)
        np.testing.assert_array_equal(ds.poincare.values[k], r.poincare)
        assert ds.rub_fraction.values[k] == r.rub_fraction


def test_failed_points_are_recorded_and_the_sweep_goes_on():
    """A bearing-failure limit below the journal's excursion fails those points only."""
    p = load_params("paper-rigid")
    ds = sweep(p, "max_eccentricity", [0.01, 0.02, 0.99, 0.995], speed=700.0, executor=Serial(), **FAST)
    status = ds.status.values.tolist()
    assert status[:2] == [1, 1] and status[2:] == [0, 0]  # 1 = bearing-failure
    assert np.isnan(ds.poincare.values[:2]).all() and np.isfinite(ds.poincare.values[2:]).all()
    assert (ds.distinct_points.values[:2] == -1).all()
    assert "bearing-failure" in ds.status.attrs["flag_meanings"]


# ------------------------------------------------------------------ executors
@pytest.fixture(scope="module")
def serial_reference():
    p = load_params("paper-rigid")
    return p, sweep(p, "speed", np.arange(880.0, 890.0), block=3, executor=Serial(), **FAST)


def test_process_pool_gives_identical_results(serial_reference):
    p, ref = serial_reference
    pool = LocalPool(2)
    try:
        ds = sweep(p, "speed", np.arange(880.0, 890.0), block=3, executor=pool, **FAST)
    finally:
        pool.close()
    xr.testing.assert_identical(ds, ref)


def test_dask_local_cluster_gives_identical_results(serial_reference):
    from distributed import LocalCluster

    p, ref = serial_reference
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        ex = DaskCluster(cluster.scheduler_address)
        try:
            assert ex.workers == 2
            ds = sweep(p, "speed", np.arange(880.0, 890.0), block=3, executor=ex, **FAST)
        finally:
            ex.close()
    xr.testing.assert_identical(ds, ref)


# ------------------------------------------------------------------ store and resume
class StopAfter(Serial):
    """An executor interrupted (as by Ctrl-C) after some blocks."""

    def __init__(self, blocks: int) -> None:
        self.blocks = blocks

    def imap_unordered(self, fn, tasks):
        for n, task in enumerate(tasks):
            if n == self.blocks:
                raise KeyboardInterrupt
            yield fn(task)


def _arrays(path):
    ds = xr.open_zarr(path, consolidated=False)
    return ds.load()


def test_interrupted_sweep_resumes_to_the_uninterrupted_store(tmp_path):
    p = load_params("paper-rigid")
    speeds = np.arange(700.0, 714.0)
    full = tmp_path / "full.zarr"
    part = tmp_path / "part.zarr"
    sweep(p, "speed", speeds, block=4, store=full, executor=Serial(), **FAST)
    with pytest.raises(KeyboardInterrupt):
        sweep(p, "speed", speeds, block=4, store=part, executor=StopAfter(2), **FAST)
    partial = _arrays(part)
    assert (partial.status.values[:8] == 0).all() and (partial.status.values[8:] == -1).all()
    assert np.isnan(partial.poincare.values[8:]).all()
    counted = []

    class Counting(Serial):
        def imap_unordered(self, fn, tasks):
            for task in tasks:
                counted.append(task.indices)
                yield fn(task)

    run = run_sweep(_spec_like(p, speeds), part, resume=True, executor=Counting())
    assert sorted(i for idx in counted for i in idx) == list(range(8, 14))  # only the missing blocks
    assert run.computed_points == 6
    xr.testing.assert_identical(_arrays(part), _arrays(full))


def _spec_like(p, speeds):
    return SweepSpec(params=p, axis=Axis("speed", speeds), solver=FAST["solver"], transient=FAST["transient"],
                     periods=FAST["periods"], settle=None, block=4)


def test_store_refuses_other_settings_and_overwrites_only_when_asked(tmp_path):
    p = load_params("paper-rigid")
    speeds = np.arange(700.0, 704.0)
    path = tmp_path / "s.zarr"
    sweep(p, "speed", speeds, block=4, store=path, executor=Serial(), **FAST)
    with pytest.raises(StoreError, match="exists"):
        sweep(p, "speed", speeds, block=4, store=path, executor=Serial(), **FAST)
    with pytest.raises(StoreError, match=r"parameters\.mu"):
        sweep(p.replace(mu=0.02), "speed", speeds, block=4, store=path, resume=True, executor=Serial(), **FAST)
    with pytest.raises(StoreError, match="periods"):
        sweep(p, "speed", speeds, block=4, store=path, resume=True, executor=Serial(),
              **{**FAST, "periods": 7})
    with pytest.raises(StoreError, match="values_sha256"):
        sweep(p, "speed", speeds + 0.5, block=4, store=path, resume=True, executor=Serial(), **FAST)
    with pytest.raises(StoreError, match="does not exist"):
        sweep(p, "speed", speeds, store=tmp_path / "none.zarr", resume=True, executor=Serial(), **FAST)
    again = sweep(p, "speed", speeds, block=4, store=path, resume=True, executor=Serial(), **FAST)  # nothing to do
    assert (again.status.values == 0).all()
    sweep(p, "speed", speeds, block=4, store=path, overwrite=True, executor=Serial(), **FAST)


def test_store_records_parameters_and_settings(tmp_path):
    p = load_params("paper-rigid")
    ds = sweep(p, "speed", [700.0], store=tmp_path / "a.zarr", executor=Serial(), **FAST)
    meta = json.loads(ds.attrs["sweep_json"])
    assert meta["parameters"] == p.to_dict()
    assert meta["solver"]["rtol"] == 1e-6 and meta["periods"] == 6 and meta["transient"] == 20
    assert ds.attrs["param_ks1"] == p.ks1 and "rotorrub_version" in ds.attrs
    assert list(ds.poincare.dims) == ["speed", "sample", "state"]
    assert [str(s) for s in ds.state.values] == ["x1", "dx1", "y1", "dy1", "x2", "dx2", "y2", "dy2"]
    assert ds.speed.attrs["units"] == "rad/s"


# ------------------------------------------------------------------ continuation
def test_up_continuation_follows_the_previous_final_state():
    """Within a block each point starts where the previous one ended; a block starts `lead` points early."""
    p = load_params("paper-rigid")
    speeds = np.arange(700.0, 706.0)
    ds = sweep(p, "speed", speeds, continuation="up", block=3, lead=1, executor=Serial(), **FAST)
    opts = {"transient": 20, "periods": 6, "solver": FAST["solver"], "samples_per_period": 0}
    # block 2 = speeds[3:6], lead point speeds[2] from rest, then chained
    y = simulate(p, speeds[2], **opts).trajectory.y_final
    for k in (3, 4, 5):
        r = simulate(p, speeds[k], y0=y, **opts)
        np.testing.assert_array_equal(ds.poincare.values[k], r.poincare)
        y = r.trajectory.y_final


def test_both_directions_have_a_direction_dimension():
    p = load_params("paper-rigid")
    ds = sweep(p, "speed", np.arange(700.0, 704.0), continuation="both", block=2, executor=Serial(), **FAST)
    assert ds.poincare.dims == ("speed", "direction", "sample", "state")
    assert [str(d) for d in ds.direction.values] == ["up", "down"]
    assert (ds.status.values == 0).all()


def test_two_parameter_map_dims():
    p = load_params("paper-stator")
    ds = sweep(p, "speed", [700.0, 701.0], param2="ks", values2=[1e7, 1e9], log2=True, executor=Serial(), **FAST)
    assert ds.poincare.dims == ("speed", "ks", "sample", "state")
    assert ds.ks.attrs["scale"] == "log" and ds.ks.attrs["units"] == "N/m"
    assert (ds.status.values == 0).all() and ds.poincare.shape[-1] == 12
    from rotorrub.rotor.plots import plot_map

    for by_regime in (False, True):
        mesh = plot_map(ds, by_regime=by_regime).axes[0].collections[0]
        assert mesh.get_array().size == 4  # one cell per (speed, ks)
        # On the log axis each ks lies at the geometric centre of its cell (not shifted by linear midpoints).
        y_edges = np.unique(mesh.get_coordinates()[:, 0, 1])
        np.testing.assert_allclose(np.sqrt(y_edges[:-1] * y_edges[1:]), [1e7, 1e9], rtol=1e-12)
        x_edges = np.unique(mesh.get_coordinates()[0, :, 0])
        np.testing.assert_allclose(0.5 * (x_edges[:-1] + x_edges[1:]), [700.0, 701.0], rtol=1e-12)


# ------------------------------------------------------------------ CLI
def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, **kw)


@pytest.mark.parametrize("args, fragment", [
    (["--speeds", "1000:100:1"], "backwards"),
    (["--speeds", "100:200:0"], "STEP"),
    (["--param", "kss", "--values", "1:2", "--num", "2", "--speed", "300"], "unknown sweep parameter"),
    (["--speeds", "100:200:10", "--resume"], "--resume needs --store"),
    (["--param", "ks", "--values", "1e6:1e9", "--num", "3"], "fixed shaft speed"),
    (["--speeds", "100:200:10", "--transient", "soon"], "--transient"),
    ([], "nothing to sweep"),
    (["--param", "ks", "--values", "1e6:1e9", "--num", "3", "--speed", "300"], "unused with stator = rigid"),
    (["--param", "ks", "--values", "1e6:3e6:1e6", "--num", "5", "--speed", "300"], "not both"),
    (["--param", "ks", "--values", "1e6:3e6", "--speed", "300"], "--num N"),
    (["--speeds", "100:120:10", "--scheduler", "notanaddress"], "--scheduler"),
    (["--speeds", "100:120:10", "--out", "fig.xyz"], "cannot write a .xyz figure"),
    (["--speeds", "100:120:10", "--block", "0"], "--block"),
    (["--speeds", "100:120:10", "--continuation", "up"], "No such option '--continuation'"),  # renamed --follow outright
])
def test_cli_bad_input_is_one_line_exit_2(args, fragment):
    res = _cli("bifurcation", "--quiet", *args)
    assert res.returncode == 2, res.stderr
    assert fragment in res.stderr and len(own_lines(res.stderr)) == 1 and "Traceback" not in res.stderr


def test_cli_bifurcation_json_figure_and_store(tmp_path):
    out = tmp_path / "bif.png"
    store = tmp_path / "bif.zarr"
    amp = tmp_path / "amp.png"
    res = _cli("bifurcation", "--speeds", "700:703:1", "--transient", "20", "--periods", "5", "--workers", "1",
               "--store", str(store), "--out", str(out), "--amplitude", str(amp), "--json")
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout)
    assert summary["status_counts"] == {"ok": 4} and summary["grid"][0]["size"] == 4
    assert summary["store"] == str(store) and summary["wall_s"] > 0
    assert out.stat().st_size > 10_000 and amp.stat().st_size > 10_000
    res = _cli("bifurcation", "--speeds", "700:703:1", "--transient", "20", "--periods", "5", "--store", str(store), "--quiet")
    assert res.returncode == 2 and "--resume" in res.stderr
    res = _cli("bifurcation", "--speeds", "700:703:1", "--transient", "20", "--periods", "5", "--store", str(store),
               "--resume", "--set", "mu=0.02", "--quiet")
    assert res.returncode == 2 and "other settings" in res.stderr and "mu" in res.stderr
    res = _cli("plot", str(store), "--out", str(tmp_path / "again.png"), "--kind", "amplitude")
    assert res.returncode == 0 and (tmp_path / "again.png").exists()


# The command line with its executor holding after two blocks are written: the sweep cannot finish
# before the test kills or interrupts it, however fast the machine (no race, no skip).
HOLD_AFTER_TWO_BLOCKS = """
import sys, time
import rotorrub.sweeps.executors as ex
from rotorrub.cli.main import main

cls = getattr(ex, sys.argv[1])
real = cls.imap_unordered

def imap_unordered(self, fn, tasks):
    for i, result in enumerate(real(self, fn, tasks)):
        yield result  # the sweep writes it before asking for the next one
        while i >= 1:
            time.sleep(0.05)

cls.imap_unordered = imap_unordered
sys.exit(main(sys.argv[2:]))
"""


def test_kill_minus_9_then_resume_equals_an_uninterrupted_run(tmp_path):
    """A real kill -9 mid-sweep: the store keeps the finished blocks, --resume completes it identically."""
    args = ["bifurcation", "--speeds", "300:339:1", "--transient", "10", "--periods", "5", "--block", "4",
            "--workers", "1", "--quiet"]
    full = tmp_path / "full.zarr"
    assert _cli(*args, "--store", str(full)).returncode == 0
    part = tmp_path / "part.zarr"
    proc = subprocess.Popen([sys.executable, "-c", HOLD_AFTER_TWO_BLOCKS, "Serial", *args, "--store", str(part)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 600  # a guard against a hang, not a measurement
    done = 0
    while time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
        try:
            done = int((xr.open_zarr(part, consolidated=False).status.values >= 0).sum())
        except Exception:  # store not created yet, or being created
            continue
        if done >= 8:
            break
    assert proc.poll() is None and done >= 8  # held after two blocks, so it is still running
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    status = xr.open_zarr(part, consolidated=False).status.values
    assert (status >= 0).sum() == 8  # the two whole blocks written before the hold
    res = _cli(*args, "--store", str(part), "--resume", "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["computed_this_run"] == status.size - (status >= 0).sum()
    xr.testing.assert_identical(_arrays(part), _arrays(full))


def test_plots_draw_every_finite_point():
    from rotorrub.rotor.plots import plot_amplitude, plot_bifurcation, plot_map

    p = load_params("paper-rigid")
    ds = sweep(p, "speed", [700.0, 900.0], executor=Serial(), **FAST)
    fig = plot_bifurcation(ds, "x1")
    offsets = fig.axes[0].collections[0].get_offsets()
    assert len(offsets) == np.isfinite(ds.poincare.sel(state="x1").values).sum()
    plot_amplitude(ds)
    with pytest.raises(ValueError, match="two-parameter"):
        plot_map(ds)
    assert math.isfinite(float(ds.max_amplitude.max()))


def test_ctrl_c_exits_130_with_one_line_and_keeps_the_finished_blocks(tmp_path):
    """Ctrl-C reaches the whole process group (parent and pool workers), as in a terminal."""
    store = tmp_path / "c.zarr"
    cmd = [sys.executable, "-c", HOLD_AFTER_TWO_BLOCKS, "LocalPool", "bifurcation", "--speeds", "300:339:1", "--transient", "20",
           "--periods", "10", "--block", "4", "--workers", "2", "--store", str(store), "--quiet"]

    def own_group():
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        os.setsid()

    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=own_group)
    deadline = time.time() + 600  # a guard against a hang, not a measurement
    while time.time() < deadline and proc.poll() is None:
        time.sleep(0.3)
        try:
            if (xr.open_zarr(store, consolidated=False).status.values >= 0).sum() >= 8:
                break
        except Exception:  # not created yet
            continue
    assert proc.poll() is None  # held after two blocks, so it is still running
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    # our one line comes last; under heavy load a library may add a warning line before it, which we tolerate
    assert err.strip().splitlines()[-1] == f"rotorrub: interrupted; the finished blocks are in {str(store)!r}: rerun the same command with --resume", err
    status = xr.open_zarr(store, consolidated=False).status.values
    assert (status >= 0).sum() >= 8 and (status >= 0).sum() % 4 == 0


POOL_SCRIPT = """
import time
from rotorrub.sweeps.executors import LocalPool

if __name__ == "__main__":
    pool = LocalPool(2)
    for _ in pool.imap_unordered(time.sleep, [0.1, 0.1]):
        pass
    print("ready", flush=True)
    time.sleep(120)
"""


def _descendants(pid: int) -> set[int]:
    parents = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents[int(stat.parent.name)] = int(fields[1])
    out, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - out
        out |= frontier
    return out


def _alive(pid: int) -> bool:
    """Running (a zombie has ended; only its entry waits for its parent to collect it)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_pool_workers_end_when_the_parent_is_killed(tmp_path):
    """kill -9 of a sweep leaves no idle worker processes behind (they used to wait for ever)."""
    script = tmp_path / "pool.py"
    script.write_text(POOL_SCRIPT)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "ready"
        children = _descendants(proc.pid)
        assert len(children) >= 2  # the forkserver and its workers
        proc.kill()
        proc.wait()
        deadline = time.monotonic() + 120  # a guard against a hang: the loop ends as soon as they are gone
        while time.monotonic() < deadline and any(_alive(c) for c in children):
            time.sleep(0.2)
        left = [c for c in children if _alive(c)]
        assert not left, f"processes left behind: {left}"
    finally:
        proc.kill()
