"""Sweeps (`bifurcation`, `classify`) of finite-element machines over speed or a value of the machine.

References, each independent of the sweep code on a machine:
(a) the paper's Jeffcott rotor (the compiled `paper-rigid` model, its own sweep) against the same rotor written as a
    finite-element machine (preset fe-paper-rigid, a different model: Craig-Bampton coordinates, its own kernels),
    compared in physical units at the same speeds, within the integrator's tolerance; the same for a sweep of the
    machine's friction (rub.0.friction) against the Jeffcott rotor's (f), and each point of a machine's sweep over
    one of its values against a single run of the machine loaded with that value (--set);
(b) an uninterrupted sweep against an interrupted and resumed one (the same blocks, by another path), and a
    resume on another machine refused;
(c) bad input refused in one line, exit 2.
"""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest
import xarray as xr

from rotorrub.rotor.fe.files import load_machine
from rotorrub.rotor.models.model import rotor_model
from rotorrub.sweeps import Serial, run_sweep, sweep
from rotorrub.sweeps.grid import Axis
from rotorrub.sweeps.plan import SweepSpec
from rotorrub.sweeps.store import StoreError
from rotorrub.dynamics.integrate import make_solver

from commandline import own_lines, run

TIGHT = ["--rtol", "1e-10", "--atol", "1e-12"]
# The machine's disk is node 1 and its journal node 0 (node 2 by symmetry); the Jeffcott rotor's are 1 and 2.
FE_STATES = ["x1", "dx1", "y1", "dy1", "x0", "dx0", "y0", "dy0"]
JEFFCOTT_STATES = ["x1", "dx1", "y1", "dy1", "x2", "dx2", "y2", "dy2"]


def _physical(ds: xr.Dataset, names: list[str], h: float) -> np.ndarray:
    """Poincare samples in physical units: lengths in m, derivatives d/dtau in m per radian (tau = Omega t in both
    models, so the common factor Omega to m/s is left out)."""
    return np.asarray(ds.poincare.sel(state=names).values) * h


# ---- (a) the paper's Jeffcott rotor as a machine ---------------------------------------------------------------


@pytest.mark.parametrize("command", ["bifurcation", "classify"])
def test_machine_sweep_gives_the_jeffcott_rotor_sweep(tmp_path, capsys, command):
    """A sweep of fe-paper-rigid, through the process pool (the machine pickled to the workers), against
    paper-rigid's, serial: the same Poincare samples, amplitudes, period, regime, rub and whirl."""
    common = ["--speeds", "100:360:65", "--transient", "100", "--periods", "10", *TIGHT, "--quiet"]
    fe_store, jeff_store = tmp_path / "fe.zarr", tmp_path / "jeff.zarr"
    code, out, err = run(capsys, command, "--preset", "fe-paper-rigid", *common, "--workers", "2", "--block", "2",
                         "--store", str(fe_store), "--json")
    assert code == 0, err
    fe_out = json.loads(out)
    code, out, err = run(capsys, command, "--preset", "paper-rigid", *common, "--workers", "1", "--store", str(jeff_store),
                         "--json")
    assert code == 0, err
    jeff_out = json.loads(out)
    fe, jeff = xr.open_zarr(fe_store).load(), xr.open_zarr(jeff_store).load()
    assert (fe.status.values == 0).all() and (jeff.status.values == 0).all()
    h_fe = rotor_model(load_machine("fe-paper-rigid")).h
    h_jeff = float(jeff.attrs["param_h"])
    assert float(fe.attrs["h"]) == h_fe
    a, b = _physical(fe, FE_STATES, h_fe), _physical(jeff, JEFFCOTT_STATES, h_jeff)
    assert np.max(np.abs(a - b)) < 1e-7 * h_jeff  # the simulate comparison's bound (test_fe_machine.py), per point
    for name in ("max_relative_radius", "max_amplitude", "min_amplitude"):
        assert np.allclose(fe[name].values, jeff[name].values, rtol=0, atol=1e-7), name
    assert np.allclose(fe.rub_fraction.values, jeff.rub_fraction.values, rtol=0, atol=1e-5)
    for name in ("distinct_points", "period", "regime", "rub", "whirl"):
        assert (fe[name].values == jeff[name].values).all(), name
    if command == "classify":
        assert [(r["regime"], r["period"], r["rub"], r["whirl"]) for r in fe_out["points"]] == \
               [(r["regime"], r["period"], r["rub"], r["whirl"]) for r in jeff_out["points"]]
    else:
        assert fe_out["status_counts"] == jeff_out["status_counts"] == {"ok": 5}
    assert (fe.rub_fraction.values[1:] > 0).all()  # the comparison covers rubbing points
    # The store records the machine that made it, and which rub station the figures follow.
    assert fe.attrs["machine"] == "preset fe-paper-rigid" and fe.attrs["rub_node"] == 1 and fe.attrs["rub_coordinate"] == "x1"
    recorded = json.loads(fe.attrs["machine_json"])
    assert recorded == json.loads(json.dumps(load_machine("fe-paper-rigid").describe()))
    assert recorded["rubs"][0]["friction"] == 0.1 and [f["node"] for f in recorded["films"]] == [0, 2]


# ---- (a') a machine's own value as the axis: --param rub.0.friction ... -------------------------------------------


FRICTIONS = ["--values", "0.05:0.25", "--num", "3", "--speed", "300", "--transient", "100", "--periods", "10", *TIGHT,
             "--workers", "1", "--quiet"]


def test_machine_friction_sweep_gives_the_jeffcott_friction_sweep(tmp_path, capsys):
    """--param rub.0.friction of fe-paper-rigid against --param f of paper-rigid (the Jeffcott rotor's own friction
    axis, another model and another override path): the same Poincare samples in physical units at each value; the
    store records the machine's axis as the Jeffcott rotor's store records its own."""
    fe_store, jeff_store = tmp_path / "fe.zarr", tmp_path / "jeff.zarr"
    code, out, err = run(capsys, "bifurcation", "--preset", "fe-paper-rigid", "--param", "rub.0.friction", *FRICTIONS,
                         "--store", str(fe_store), "--json")
    assert code == 0, err
    summary = json.loads(out)
    assert summary["grid"] == [{"name": "rub.0.friction", "size": 3, "first": 0.05, "last": 0.25, "log": False, "unit": "-"}]
    code, _, err = run(capsys, "bifurcation", "--preset", "paper-rigid", "--param", "f", *FRICTIONS, "--store", str(jeff_store))
    assert code == 0, err
    fe, jeff = xr.open_zarr(fe_store).load(), xr.open_zarr(jeff_store).load()
    assert (fe.status.values == 0).all() and (jeff.status.values == 0).all()
    assert fe.poincare.dims[0] == "rub.0.friction" and fe.attrs["swept"] == "rub.0.friction" and jeff.attrs["swept"] == "f"
    assert list(fe["rub.0.friction"].values) == list(jeff["f"].values) == list(np.linspace(0.05, 0.25, 3))
    assert fe["rub.0.friction"].attrs == jeff["f"].attrs == {"units": "-", "scale": "linear"}
    assert fe.attrs["speed"] == jeff.attrs["speed"] == 300.0
    h = float(jeff.attrs["param_h"])
    a, b = _physical(fe, FE_STATES, float(fe.attrs["h"])), _physical(jeff, JEFFCOTT_STATES, h)
    assert np.max(np.abs(a - b)) < 1e-7 * h
    assert (fe.rub_fraction.values > 0).all()  # friction acts only in contact: every point rubs
    # the friction changes the motion (the comparison is not of one orbit three times)
    x = fe.poincare.sel(state="x1").values[:, 0]
    assert np.min(np.abs(np.diff(x))) > 1e-3
    # the fingerprint a resume compares holds the axis (a resume with other values is refused, naming the axis)
    assert json.loads(fe.attrs["sweep_json"])["axes"][0]["name"] == "rub.0.friction"
    code, _, err = run(capsys, "bifurcation", "--preset", "fe-paper-rigid", "--param", "rub.0.friction", *FRICTIONS,
                       "--store", str(fe_store), "--resume")
    assert code == 0, err
    other = [*FRICTIONS]
    other[1] = "0.05:0.3"
    code, _, err = run(capsys, "bifurcation", "--preset", "fe-paper-rigid", "--param", "rub.0.friction", *other,
                       "--store", str(fe_store), "--resume")
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "axes[0].last: store has 0.25, this run 0.3" in lines[0], err
    # classify continues the store (its Poincare samples kept): the table reads the friction as given
    code, out, err = run(capsys, "classify", "--preset", "fe-paper-rigid", "--param", "rub.0.friction", *FRICTIONS,
                         "--store", str(fe_store))
    assert code == 0, err
    code, jeff_table, err = run(capsys, "classify", "--preset", "paper-rigid", "--param", "f", *FRICTIONS,
                                "--store", str(jeff_store))
    assert code == 0, err
    assert out == jeff_table and out.startswith("0.05") and out.splitlines()[-1].split()[0].endswith("0.25"), out


def test_each_point_of_a_friction_sweep_is_the_simulate_run_with_that_set(tmp_path, capsys):
    """Each grid point against `simulate --set rub.0.friction=V` (the machine loaded afresh with the value, one run)."""
    store = tmp_path / "fe.zarr"
    code, _, err = run(capsys, "bifurcation", "--preset", "fe-paper-rigid", "--param", "rub.0.friction", *FRICTIONS,
                       "--store", str(store))
    assert code == 0, err
    ds = xr.open_zarr(store).load()
    for k, value in enumerate(ds["rub.0.friction"].values):
        data = tmp_path / f"s{k}.nc"
        code, _, err = run(capsys, "simulate", "--preset", "fe-paper-rigid", "--set", f"rub.0.friction={float(value)!r}",
                           "--speed", "300", "--transient", "100", "--periods", "10", "--samples-per-period", "16", *TIGHT,
                           "--data", str(data))
        assert code == 0, err
        with xr.open_dataset(data) as single:
            assert list(single.state.values) == list(ds.state.values)
            assert np.max(np.abs(single.poincare.values - ds.poincare.values[k])) < 1e-9


@pytest.mark.parametrize("key, values", [("bearing.0.kxx", [5e6, 2e7, 8e7]), ("disk.1.m", [1.0, 3.0]),
                                         ("rub.0.clearance", [1e-5, 2e-5])])
def test_machine_sweep_over_a_rotor_key_builds_each_point_as_set_does(key, values):
    """A rotor's key (a bearing coefficient, a disk mass) and a rub's: each point of the sweep equals a simulation of
    the machine loaded with that --set value (load_machine, the file read again)."""
    from rotorrub.rotor.simulation import simulate

    m = load_machine("fe-two-disk-rub")
    ds = sweep(m, key, values, speed=100.0, block=2, executor=Serial(), **FAST)
    assert (ds.status.values == 0).all() and ds.attrs["swept"] == key
    for k, v in enumerate(values):
        single = simulate(load_machine("fe-two-disk-rub", {key: repr(v)}), 100.0, transient=FAST["transient"],
                          periods=FAST["periods"], samples_per_period=16, solver=FAST["solver"])
        assert np.max(np.abs(single.poincare - ds.poincare.values[k])) < 1e-9
    assert not np.allclose(ds.poincare.values[0], ds.poincare.values[-1])  # the key changes the motion


def _with_dynamic_stator(tmp_path):
    """fe-paper-rigid with paper-stator's stator (Table 2) on its rub station (as tests/rotor/test_fe_runup.py)."""
    from importlib.resources import files

    text = (files("rotorrub.rotor.fe") / "presets" / "fe-paper-rigid.toml").read_text()
    assert text.count('stator = "rigid"') == 1
    f = tmp_path / "fe-paper-stator.toml"
    f.write_text(text.replace('stator = "rigid"', "[rub.stator]\nmass = 10.0\nstiffness = 7.5e6\ndamping = 2100.0"))
    return f


def test_machine_design_gives_the_jeffcott_design(tmp_path, capsys):
    """`design` on the paper's machine with a dynamic stator, over its default rub.0.stator.stiffness, against `design`
    on paper-stator over ks: the same map's Poincare samples (stator states too) in physical units, the same answer."""
    common = ["--speeds", "250:370:60", "--values", "5e6:2e7", "--num", "2", "--transient", "100", "--periods", "10",
              "--lyapunov-periods", "20", *TIGHT, "--workers", "1", "--quiet", "--json"]
    fe_store, jeff_store = tmp_path / "fe.zarr", tmp_path / "jeff.zarr"
    code, out, err = run(capsys, "design", "--params", str(_with_dynamic_stator(tmp_path)), *common, "--store", str(fe_store))
    assert code == 0, err
    fe_out = json.loads(out)
    code, out, err = run(capsys, "design", "--preset", "paper-stator", *common, "--store", str(jeff_store))
    assert code == 0, err
    jeff_out = json.loads(out)
    assert [{("ks" if k == "rub.0.stator.stiffness" else k): v for k, v in c.items()} for c in fe_out["by_value"]] \
        == jeff_out["by_value"]
    assert fe_out["answer"].replace("rub.0.stator.stiffness", "ks") == jeff_out["answer"]
    fe, jeff = xr.open_zarr(fe_store).load(), xr.open_zarr(jeff_store).load()
    assert fe.poincare.dims[:2] == ("speed", "rub.0.stator.stiffness") and fe["rub.0.stator.stiffness"].attrs["units"] == "N/m"
    assert (fe.status.values == 0).all() and (jeff.status.values == 0).all()
    h = float(jeff.attrs["param_h"])
    a = _physical(fe, FE_STATES + ["xs1", "dxs1", "ys1", "dys1"], float(fe.attrs["h"]))
    b = _physical(jeff, JEFFCOTT_STATES + ["xs", "dxs", "ys", "dys"], h)
    assert np.max(np.abs(a - b)) < 1e-7 * h
    assert (fe.regime.values == jeff.regime.values).all() and (fe.rub_fraction.values > 0).all()
    # the stator's stiffness changes the motion at every speed (the comparison is not of one machine twice)
    xs = np.abs(fe.poincare.sel(state="xs1").values).max(axis=-1)
    assert np.min(np.abs(xs[:, 1] - xs[:, 0])) > 1e-3, xs


def test_a_value_that_changes_the_machines_states_is_refused_naming_the_point():
    """A lower cut-off keeps fewer modes (28 states instead of 36 on fe-two-disk-rub): one store layout cannot hold
    both, so the spec refuses the sweep before any point runs, naming the first such value."""
    from rotorrub.dynamics.errors import ParameterError

    m = load_machine("fe-two-disk-rub")
    assert len(rotor_model(m).states) == 36 and len(rotor_model(m.replace(cutoff=3000.0)).states) == 28
    with pytest.raises(ParameterError, match=r"^cutoff = 3000: the machine has 28 states there, not its 36"):
        SweepSpec(params=m, axis=Axis("cutoff", np.array([3000.0, 10000.0])), speed=100.0, **FAST)
    SweepSpec(params=m, axis=Axis("cutoff", np.array([9000.0, 10000.0])), speed=100.0, **FAST)  # the same modes: taken


# ---- (b) resume ---------------------------------------------------------------------------------------------------


class StopAfter(Serial):
    """An executor interrupted (as by Ctrl-C) after some blocks."""

    def __init__(self, blocks: int) -> None:
        self.blocks = blocks

    def imap_unordered(self, fn, tasks):
        for n, task in enumerate(tasks):
            if n == self.blocks:
                raise KeyboardInterrupt
            yield fn(task)


FAST = dict(transient=30, settle=None, periods=5, solver=make_solver("auto", rtol=1e-7, atol=1e-9))


def test_interrupted_machine_sweep_resumes_to_the_uninterrupted_store(tmp_path):
    m = load_machine("fe-two-disk-rub")
    speeds = np.array([90.0, 100.0, 105.0, 110.0])
    full, part = tmp_path / "full.zarr", tmp_path / "part.zarr"
    sweep(m, "speed", speeds, block=2, store=full, executor=Serial(), **FAST)
    with pytest.raises(KeyboardInterrupt):
        sweep(m, "speed", speeds, block=2, store=part, executor=StopAfter(1), **FAST)
    partial = xr.open_zarr(part, consolidated=False).load()
    assert (partial.status.values[:2] == 0).all() and (partial.status.values[2:] == -1).all()
    again = load_machine("fe-two-disk-rub")  # another object of the same machine, pickled to the worker afresh
    rotor_model(again)  # its cache filled: it must still pickle
    assert pickle.loads(pickle.dumps(again)) == again
    spec = SweepSpec(params=again, axis=Axis("speed", speeds), block=2, **FAST)
    resumed = run_sweep(spec, part, resume=True, executor=Serial())
    assert resumed.computed_points == 2
    a, b = xr.open_zarr(part, consolidated=False).load(), xr.open_zarr(full, consolidated=False).load()
    xr.testing.assert_identical(a, b)
    assert (a.status.values == 0).all() and a.attrs["rub_node"] == 3
    # Another machine (one rub value changed) is refused, naming the value.
    other = load_machine("fe-two-disk-rub", {"rub.0.friction": "0.2"})
    with pytest.raises(StoreError, match=r"parameters\.rubs\[0\]\.friction: store has 0\.1, this run 0\.2"):
        sweep(other, "speed", speeds, block=2, store=part, resume=True, executor=Serial(), **FAST)


def test_interrupted_sweep_of_a_machine_value_resumes_to_the_uninterrupted_store(tmp_path):
    m = load_machine("fe-two-disk-rub")
    values = np.array([0.0, 0.05, 0.1, 0.15])
    full, part = tmp_path / "full.zarr", tmp_path / "part.zarr"
    sweep(m, "rub.0.friction", values, speed=100.0, block=2, store=full, executor=Serial(), **FAST)
    with pytest.raises(KeyboardInterrupt):
        sweep(m, "rub.0.friction", values, speed=100.0, block=2, store=part, executor=StopAfter(1), **FAST)
    spec = SweepSpec(params=load_machine("fe-two-disk-rub"), axis=Axis("rub.0.friction", values), speed=100.0, block=2, **FAST)
    assert run_sweep(spec, part, resume=True, executor=Serial()).computed_points == 2
    a, b = xr.open_zarr(part, consolidated=False).load(), xr.open_zarr(full, consolidated=False).load()
    xr.testing.assert_identical(a, b)
    assert (a.status.values == 0).all() and a.attrs["swept"] == "rub.0.friction"


def test_machine_sweep_on_dask_equals_the_serial_one():
    """The machine pickled to Dask workers (their cache rebuilt there): the same Dataset as in this process."""
    from distributed import LocalCluster

    from rotorrub.sweeps import DaskCluster

    m = load_machine("fe-two-disk-rub")
    speeds = np.array([90.0, 110.0])
    ref = sweep(m, "speed", speeds, block=1, executor=Serial(), **FAST)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        ex = DaskCluster(cluster.scheduler_address)
        try:
            ds = sweep(m, "speed", speeds, block=1, executor=ex, **FAST)
        finally:
            ex.close()
    xr.testing.assert_identical(ds, ref)
    assert (ds.status.values == 0).all()


def test_resume_on_another_machine_is_one_line(tmp_path, capsys):
    store = tmp_path / "s.zarr"
    common = ["--speeds", "90:100:10", "--transient", "20", "--periods", "4", "--workers", "1", "--quiet", "--store", str(store)]
    code, _, err = run(capsys, "bifurcation", "--preset", "fe-two-disk-rub", *common, "--out", str(tmp_path / "b.png"),
                       "--amplitude", str(tmp_path / "a.png"))
    assert code == 0, err
    assert (tmp_path / "b.png").stat().st_size > 0 and (tmp_path / "a.png").stat().st_size > 0
    for args, needle in ((["--preset", "fe-two-disk-rub", "--set", "rub.0.stiffness=2e7"], "parameters.rubs[0].stiffness"),
                         (["--preset", "fe-two-disk-rub", "--set", "disk.0.m=3"], "parameters.rotor.disks[0].m"),
                         (["--preset", "fe-paper-rigid"], "made with another rotor: finite-element machine 'preset "
                                                          "fe-two-disk-rub', this run finite-element machine 'preset fe-paper-rigid'"),
                         (["--preset", "paper-rigid"], "this run the Jeffcott rotor")):
        code, out, err = run(capsys, "bifurcation", *args, *common, "--resume")
        lines = own_lines(err)
        assert code == 2 and len(lines) == 1 and needle in lines[0], err
    code, _, err = run(capsys, "bifurcation", "--preset", "fe-two-disk-rub", *common, "--resume")
    assert code == 0, err
    code, out, err = run(capsys, "plot", str(store), "--out", str(tmp_path / "p.png"))  # by default the rub node's x3
    assert code == 0, err
    code, out, err = run(capsys, "plot", str(store), "--coord", "x1", "--out", str(tmp_path / "p.png"))  # node 1: modal
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "unknown state 'x1'" in lines[0], err


# ---- (c) bad input ------------------------------------------------------------------------------------------------


BAD = [
    (["--set", "rub.0.clearance=0"], "rub.0.clearance: must be > 0"),
    (["--set", "rub.4.friction=0.1"], "the machine has 1 rub entry"),
    (["--set", "film.0.mu=-1"], "film.0.mu: must be > 0"),
    (["--param", "rub.0.clearance", "--values", "0:1e-4", "--num", "3", "--speed", "300"],
     "--values rub.0.clearance: must be > 0, got 0.0"),
    (["--param", "rub.0.friction", "--values", "-0.1:0.2", "--num", "3", "--speed", "300"],
     "--values rub.0.friction: must be >= 0, got -0.1"),
    (["--param", "film.0.max_eccentricity", "--values", "0.5:1.5", "--num", "3", "--speed", "300"],
     "--values film.0.max_eccentricity: must lie in (0, 1), got 1.5"),
    (["--param", "rub.4.friction", "--values", "0.1:0.2", "--num", "3", "--speed", "300"],
     "--param: rub.4.friction: the machine has 1 rub entry"),
    (["--param", "rub.0.stator.stiffness", "--values", "1e6:1e7", "--num", "3", "--speed", "300"],
     "--param: rub.0.stator.stiffness: rub 0 has a rigid stator; give it a stator table"),
    (["--param", "disk.5.m", "--values", "1:2", "--num", "3", "--speed", "300"], "--param: disk.5.m: the rotor has"),
    (["--param", "rub.0.frction", "--values", "0.1:0.2", "--num", "3", "--speed", "300"],
     "--param: 'rub.0.frction' is not a numeric value of a finite-element machine"),
    (["--param", "f", "--values", "0.1:0.2", "--num", "3", "--speed", "300"],
     "--param: 'f' is not a numeric value of a finite-element machine"),
    (["--param", "reduction", "--values", "0:1", "--num", "2", "--speed", "300"],
     "--param: 'reduction' is not a numeric value"),
    (["--param", "rub.0.friction", "--values", "0.1:0.2", "--num", "3"], "sweeping 'rub.0.friction' needs a fixed shaft speed"),
]


@pytest.mark.parametrize("command, args, needle", [("bifurcation", a, n) for a, n in BAD] + [("classify", a, n) for a, n in BAD]
                         + [("bifurcation", ["--coord", "x7"], "--coord: unknown state 'x7'")])
def test_bad_machine_sweeps_are_one_line_exit_2(capsys, command, args, needle):
    base = [] if "--param" in args else ["--speeds", "300:400:50"]
    code, _, err = run(capsys, command, "--preset", "fe-paper-rigid", *base, *args, "--quiet")
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and needle in lines[0], err


@pytest.mark.parametrize("args, needle", [
    (["--preset", "fe-paper-rigid"], "--param: preset fe-paper-rigid has a rigid stator at its first rub station, so the "
                                     "default design parameter rub.0.stator.stiffness has nothing to vary; give that [[rub]]"),
    (["--preset", "fe-two-disk"], "--param: preset fe-two-disk has no rub station"),
    (["--preset", "fe-paper-rigid", "--param", "rub.0.stator.stiffness"], "--param: rub.0.stator.stiffness: rub 0 has a rigid stator"),
    (["--preset", "fe-paper-rigid", "--param", "rub.0.stiffness", "--values", "-1:1e7"], "--values rub.0.stiffness: must be > 0, got -1.0"),
    (["--preset", "fe-paper-rigid", "--param", "ks"], "--param: 'ks' is not a numeric value of a finite-element machine"),
])
def test_bad_machine_design_is_one_line_exit_2(capsys, args, needle):
    code, _, err = run(capsys, "design", "--speeds", "300:360:30", "--values", "5e6:1e7", "--num", "2", *args, "--quiet")
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and needle in lines[0], err


def test_bad_machine_file_in_a_sweep_is_one_line_exit_2(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text('rotor = "fe-two-disk"\n[[rub]]\nnode = 3\nclearance = -1e-5\nstiffness = 1e7\n')
    code, _, err = run(capsys, "bifurcation", "--params", str(f), "--speeds", "90:100:10", "--quiet")
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "rub 0: clearance must be > 0" in lines[0], err
